//! The one error type of the crate.

use core::fmt;

/// Which point of a construction an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Point {
    /// The input pose with this index.
    Pose(usize),
    /// The inner control point `A_{segment, index}` (index 1 or 3) of Algorithm 1.
    Control {
        /// The segment (QB-curve) number `i`.
        segment: usize,
        /// 1 or 3: the second index of `A_{i,1}` or `A_{i,3}`.
        index: usize,
    },
    /// The pose inserted in the last interval when the number of intervals is odd
    /// (see [`crate::construct::algorithm1`]).
    Inserted,
}

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Point::Pose(i) => write!(f, "pose {i}"),
            Point::Control { segment, index } => {
                write!(f, "control point A_({segment},{index})")
            }
            Point::Inserted => f.write_str("the pose inserted in the last interval"),
        }
    }
}

/// How two poses are related when their Study points are conjugate (Theorem 2 (a)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Relation {
    /// The relative displacement is (nearly) the identity: the poses coincide.
    Coincident,
    /// The relative displacement is (nearly) a pure rotation.
    PureRotation,
    /// The relative displacement is (nearly) a pure translation.
    PureTranslation,
    /// A control point of the construction, not a pose, is involved.
    Construction,
}

/// Which kinematic image was asked for or rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum ImageKind {
    /// Study's quadric `M6` in `P^7` (general spatial data).
    Study,
    /// The sphere `S^3` (all poses turn about one common point).
    Sphere,
    /// The hypercylinder `Z^3` (all poses are planar with one common plane).
    Cylinder,
}

impl fmt::Display for ImageKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ImageKind::Study => "Study's quadric M6",
            ImageKind::Sphere => "the sphere S^3",
            ImageKind::Cylinder => "the hypercylinder Z^3",
        })
    }
}

/// Everything that can go wrong, for every function of the crate.
///
/// `Copy`, no allocation, and each variant says what is wrong and with which item (pose
/// index, parameter index, joint). Numbers are carried as `f64` whatever the scalar.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An entry of pose `pose` is NaN or infinite.
    NonFinitePose {
        /// Index of the pose (0 for a single pose).
        pose: usize,
    },
    /// The last row of pose `pose`'s matrix is not `(0, 0, 0, 1)` within tolerance.
    NotAffine {
        /// Index of the pose.
        pose: usize,
        /// The largest deviation from `(0, 0, 0, 1)`.
        deviation: f64,
    },
    /// The rotation block of pose `pose` is not orthonormal (scaled or sheared).
    NotOrthonormal {
        /// Index of the pose.
        pose: usize,
        /// The largest entry of `|Rᵀ R - E|`.
        deviation: f64,
    },
    /// The rotation block of pose `pose` has determinant -1: a mirror, not a displacement.
    Mirrored {
        /// Index of the pose.
        pose: usize,
    },
    /// A tolerance is negative, NaN, infinite, or (for rigidity) 1/2 or more.
    InvalidTolerance {
        /// The value given.
        value: f64,
    },
    /// A result is too large for the scalar type (for example a twist at parameters spaced
    /// closer than the type can resolve).
    Overflow,
    /// A vector handed in as a rotation axis or quaternion is zero or not finite.
    InvalidRotation,
    /// The point lies on the exceptional 3-space `G^u` (`a0 = a1 = a2 = a3 = 0`): it has no
    /// preimage under Study's mapping (eq. (7)).
    OnExceptionalSpace,
    /// The coordinates of a Study point are NaN, infinite or all zero.
    InvalidStudyPoint,
    /// The point does not satisfy the quadric equation (6) within tolerance.
    NotOnQuadric {
        /// `|<a, a>| / |a|²`.
        residual: f64,
    },
    /// Too few poses for the construction.
    TooFewPoses {
        /// How many were given.
        got: usize,
        /// How many are needed at least.
        need: usize,
    },
    /// The number of parameters differs from the number of poses (or a buffer has the wrong
    /// length).
    LengthMismatch {
        /// The length expected.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// Parameter `index` is NaN or infinite.
    NonFiniteParameter {
        /// Index of the parameter.
        index: usize,
    },
    /// The parameters are not strictly increasing at `index` (`t[index] <= t[index - 1]`).
    ParametersNotIncreasing {
        /// Index of the first offending parameter.
        index: usize,
    },
    /// A design parameter of Algorithm 1 step 2 is outside its open interval
    /// `t_{2i+1} < s_{i,3} < t_{2i+2} < s_{i+1,1} < t_{2i+3}` or not finite.
    DesignParameterOutOfRange {
        /// The joint `i` (between segments `i` and `i + 1`).
        joint: usize,
        /// 3 for `s_{i,3}`, 1 for `s_{i+1,1}`.
        which: usize,
        /// The value given.
        value: f64,
    },
    /// A condition of (17) fails: the two points are conjugate on the quadric
    /// (`<a, b> ≈ 0`), so the conic or QB-curve through them degenerates.
    Conjugate {
        /// The first point.
        first: Point,
        /// The second point.
        second: Point,
        /// What that means for the two poses (Theorem 2 (a)).
        relation: Relation,
    },
    /// The data do not fit the kinematic image that was requested.
    ImageMismatch {
        /// The image requested.
        image: ImageKind,
        /// The pose that is furthest from fitting.
        pose: usize,
    },
    /// All poses have the same orientation (pure translations relative to each other): they
    /// lie in one generator of every kinematic image and no conic through them exists.
    PureTranslations,
    /// Evaluation parameter outside the parameter range of the motion (or not finite).
    ParameterOutOfRange {
        /// The value given.
        value: f64,
    },
    /// The caller's storage is too small (no-allocation construction).
    CapacityExceeded {
        /// How many items are needed.
        needed: usize,
        /// How many fit.
        capacity: usize,
    },
    /// The motion swings away between the poses: in segment `segment` its speed reaches
    /// `ratio` times the chord (see [`crate::Quality`] and
    /// [`crate::MotionOptions::max_speed_ratio`]).
    MotionSwings {
        /// The segment concerned.
        segment: usize,
        /// Its speed ratio.
        ratio: f64,
        /// `true` if the relative screws of the segment's three poses change handedness
        /// (the weights `<a_i, a_j>` have mixed signs), the usual cause; the loop is then a
        /// property of Algorithm 1 on these data, not of the sampling.
        handedness_changes: bool,
        /// The parameter of the witness: a point where the speed ratio is `ratio`.
        parameter: f64,
    },
    /// The motion's curve evaluates to (numerically) the zero vector at the parameter: its
    /// coefficients cancel there, and the pose is undefined.
    CurveVanishes,
    /// Segment `segment` does not reproduce its poses to `sqrt(ε)/10` in this scalar type:
    /// the data are too ill-conditioned for it (use f64, or spread the parameters and poses).
    LostPrecision {
        /// The segment concerned.
        segment: usize,
    },
    /// Saved data are malformed, of an unknown format or version, or do not match the motion
    /// they claim to describe (a tampered or truncated file).
    InvalidData {
        /// What is wrong.
        reason: &'static str,
    },
    /// The built curve passes through (or numerically too close to) the exceptional 3-space
    /// `G^u` inside a segment: the motion would escape to infinity there.
    CurveMeetsExceptionalSpace {
        /// The segment concerned.
        segment: usize,
    },
    /// A closed (periodic) motion was asked for, but the last pose is not the first: their
    /// Study points (`|p| = 1`, in the data's unit of length) are `distance` apart.
    NotClosed {
        /// The distance of the two Study points.
        distance: f64,
    },
    /// The options of a construction contradict each other or the data.
    InvalidOptions {
        /// What is wrong.
        reason: &'static str,
    },
    /// The swing check ([`crate::MotionOptions`]' `max_speed_ratio`) could neither prove
    /// that segment `segment`'s speed ratio stays within the limit nor find a point where it
    /// exceeds it, within its depth and budget of subdivisions: the motion is rejected, never
    /// accepted on an undecided verdict. Its speed ratio near `parameter` is at most `bound`
    /// and within rounding of the limit (or the limit is NaN).
    SpeedRatioUndecided {
        /// The segment concerned.
        segment: usize,
        /// The middle of the subinterval left undecided.
        parameter: f64,
        /// The upper bound of the speed ratio left there.
        bound: f64,
    },
    /// Retiming limits that bound nothing or are not positive and finite
    /// ([`crate::RetimeLimits`]).
    InvalidLimits {
        /// What is wrong.
        reason: &'static str,
    },
    /// The limits cannot be met along the motion near the path parameter `parameter`
    /// (for example, the motion's own speed at an end exceeds them), or the retiming found no
    /// time law that meets them ([`crate::retime`]).
    RetimeInfeasible {
        /// What could not be met.
        reason: &'static str,
        /// The motion's (path) parameter where it failed.
        parameter: f64,
    },
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Relation::Coincident => "the poses coincide",
            Relation::PureRotation => "they differ by a pure rotation",
            Relation::PureTranslation => "they differ by a pure translation",
            Relation::Construction => "the points of the construction are conjugate",
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NonFinitePose { pose } => write!(f, "pose {pose} has a NaN or infinite entry"),
            Error::NotAffine { pose, deviation } => write!(
                f,
                "pose {pose}: the last row is not (0, 0, 0, 1) (deviation {deviation:.3e})"
            ),
            Error::NotOrthonormal { pose, deviation } => write!(
                f,
                "pose {pose}: the rotation block is not orthonormal (|R^T R - E| = {deviation:.3e}); \
                 scaled or sheared matrices are not rigid motions"
            ),
            Error::Mirrored { pose } => write!(
                f,
                "pose {pose}: the rotation block has determinant -1 (a mirror, not a direct displacement)"
            ),
            Error::InvalidRotation => f.write_str("rotation axis or quaternion is zero or not finite"),
            Error::InvalidTolerance { value } => {
                write!(f, "tolerance {value} is not a valid tolerance (it must be finite and non-negative; for rigidity below 1/2)")
            }
            Error::Overflow => f.write_str("the result overflows the scalar type"),
            Error::OnExceptionalSpace => f.write_str(
                "the point lies on the exceptional 3-space G^u (a0 = a1 = a2 = a3 = 0) and has no preimage",
            ),
            Error::InvalidStudyPoint => {
                f.write_str("Study coordinates are NaN, infinite or all zero")
            }
            Error::NotOnQuadric { residual } => write!(
                f,
                "the point is not on Study's quadric, eq. (6) (relative residual {residual:.3e})"
            ),
            Error::TooFewPoses { got, need } => {
                write!(f, "too few poses: got {got}, need at least {need}")
            }
            Error::LengthMismatch { expected, got } => {
                write!(f, "length mismatch: expected {expected}, got {got}")
            }
            Error::NonFiniteParameter { index } => {
                write!(f, "parameter {index} is NaN or infinite")
            }
            Error::ParametersNotIncreasing { index } => write!(
                f,
                "parameters must increase strictly: t[{index}] <= t[{}]",
                index.saturating_sub(1)
            ),
            Error::DesignParameterOutOfRange { joint, which, value } => {
                let (name, lo, hi) = if which == 3 {
                    (
                        alloc_free_name(joint, 3, 0),
                        2 * joint + 1,
                        2 * joint + 2,
                    )
                } else {
                    (alloc_free_name(joint, 1, 1), 2 * joint + 2, 2 * joint + 3)
                };
                write!(
                    f,
                    "design parameter {name} = {value} at joint {joint} must lie strictly between t[{lo}] and t[{hi}]"
                )
            }
            Error::Conjugate { first, second, relation } => write!(
                f,
                "{first} and {second} are conjugate on the quadric (<a, b> = 0, condition (17)): {relation}"
            ),
            Error::ImageMismatch { image, pose } => write!(
                f,
                "the poses do not fit {image} (pose {pose} is furthest off)"
            ),
            Error::PureTranslations => f.write_str(
                "all poses have the same orientation (pure translations): they are conjugate on every kinematic image",
            ),
            Error::ParameterOutOfRange { value } => write!(
                f,
                "evaluation parameter {value} is outside the motion's parameter range or not finite"
            ),
            Error::CapacityExceeded { needed, capacity } => write!(
                f,
                "storage too small: {needed} segments needed, room for {capacity}"
            ),
            Error::MotionSwings { segment, ratio, handedness_changes, parameter } => {
                write!(
                    f,
                    "segment {segment} of the motion swings away between the poses: its speed reaches {ratio:.1} times the chord (at t = {parameter})"
                )?;
                if handedness_changes {
                    f.write_str(
                        "; the relative screws of its poses change handedness (the weights <a_i, a_j> of Study's quadric change sign), where Algorithm 1 builds a loop",
                    )?;
                }
                if handedness_changes {
                    f.write_str("; the paper's construction cannot avoid that loop (denser poses do not help where the handedness changes): accept it with a larger max_speed_ratio, or use the cubic construction")
                } else {
                    f.write_str("; the motion moves much faster there than the spacing of the poses suggests: if the parameters are spaced very unevenly for the poses, try chord-length parameters; if consecutive poses are nearly a half turn apart, add poses between them; or accept it with a larger max_speed_ratio")
                }
            }
            Error::CurveVanishes => f.write_str(
                "the motion's curve vanishes numerically at this parameter: its coefficients cancel and the pose is undefined",
            ),
            Error::LostPrecision { segment } => write!(
                f,
                "segment {segment} does not reproduce its poses in this precision: the data are too ill-conditioned (use f64 or spread the parameters)"
            ),
            Error::InvalidData { reason } => write!(f, "invalid saved motion: {reason}"),
            Error::CurveMeetsExceptionalSpace { segment } => write!(
                f,
                "segment {segment} passes through the exceptional 3-space G^u: the motion escapes to infinity"
            ),
            Error::SpeedRatioUndecided { segment, parameter, bound } => write!(
                f,
                "the swing check of segment {segment} is undecided: near t = {parameter} its speed ratio is at most {bound:.3}, but it could be proved neither within the limit nor above it (a ratio within rounding of max_speed_ratio): rejected; raise or lower max_speed_ratio slightly"
            ),
            Error::NotClosed { distance } => write!(
                f,
                "a periodic motion needs the last pose equal to the first, but their Study points are {distance:.3e} apart: append the first pose, or choose other end conditions"
            ),
            Error::InvalidOptions { reason } => write!(f, "invalid options: {reason}"),
            Error::InvalidLimits { reason } => write!(f, "invalid retiming limits: {reason}"),
            Error::RetimeInfeasible { reason, parameter } => write!(
                f,
                "retiming failed near the motion's parameter t = {parameter}: {reason}"
            ),
        }
    }
}

/// `s_{i,3}` or `s_{i+1,1}` as text without allocating.
fn alloc_free_name(joint: usize, which: usize, offset: usize) -> DesignName {
    DesignName {
        segment: joint + offset,
        which,
    }
}

struct DesignName {
    segment: usize,
    which: usize,
}

impl fmt::Display for DesignName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "s_({},{})", self.segment, self.which)
    }
}

impl core::error::Error for Error {}

/// `Result<T, Error>`.
pub type Result<T> = core::result::Result<T, Error>;

//! The serialised forms of the crate's values (feature `serde`).
//!
//! A pose is saved as its 4x4 matrix and validated on loading like any input. A motion is
//! saved with everything it was built from (poses, parameters, options) and its segments;
//! loading rebuilds it and checks that the rebuilt segments are bit for bit the saved ones,
//! so a tampered, truncated or foreign file is an error, never a different motion.
//!
//! The motion's form (`format = "study-motion"`, `version = 1`) is also the Python
//! package's JSON schema, documented in `docs/motion-format.md`.

#[cfg(feature = "alloc")]
use crate::motion::motion_spline::MotionSpline;
#[cfg(feature = "alloc")]
use crate::{Continuity, ImageChoice, ImageKind, MotionCurve};
use crate::{Displacement, Error, Real, Segment};
#[cfg(feature = "alloc")]
use alloc::{string::String, vec::Vec};
use serde::{Deserialize, Serialize};

#[cfg(feature = "alloc")]
/// The format tag of a saved motion.
pub const MOTION_FORMAT: &str = "study-motion";
#[cfg(feature = "alloc")]
/// The version of the saved motion's schema.
pub const MOTION_VERSION: u32 = 1;

/// A pose as saved: the usual matrix `[[R, p], [0, 0, 0, 1]]`.
#[derive(Serialize, Deserialize)]
#[serde(transparent)]
pub struct PoseForm<T> {
    /// Row-major 4x4 matrix.
    pub matrix: [[T; 4]; 4],
}

impl<T: Real> From<Displacement<T>> for PoseForm<T> {
    fn from(d: Displacement<T>) -> Self {
        Self {
            matrix: d.to_matrix(),
        }
    }
}

impl<T: Real> TryFrom<PoseForm<T>> for Displacement<T> {
    type Error = Error;
    fn try_from(f: PoseForm<T>) -> Result<Self, Error> {
        Displacement::from_matrix(&f.matrix)
    }
}

/// One Bézier piece as saved: its interval and the coefficients `C(4, i) b_i`.
#[derive(Serialize, Deserialize, PartialEq)]
pub struct PieceForm<T> {
    /// Start of the interval.
    pub start: T,
    /// End of the interval.
    pub end: T,
    /// `C(4, i) b_i`, `i = 0 … 4`, Study coordinates.
    pub coefficients: [[T; 8]; 5],
}

/// A segment as saved.
#[derive(Serialize, Deserialize, PartialEq)]
pub struct SegmentForm<T> {
    /// `(t_{2i}, t_{2i+1}, t_{2i+2})`.
    pub knots: [T; 3],
    /// The two Bézier pieces.
    pub pieces: [PieceForm<T>; 2],
    /// The paper's control points `A_{i,0} … A_{i,4}`.
    pub control_points: [[T; 8]; 5],
}

impl<T: Real> From<Segment<T>> for SegmentForm<T> {
    fn from(s: Segment<T>) -> Self {
        SegmentForm::from(&s)
    }
}

impl<T: Real> TryFrom<SegmentForm<T>> for Segment<T> {
    type Error = Error;
    fn try_from(f: SegmentForm<T>) -> Result<Self, Error> {
        let finite = |x: &T| x.is_finite();
        let k = f.knots;
        if !(k.iter().all(finite) && k[0] < k[1] && k[1] < k[2]) {
            return Err(Error::InvalidData {
                reason: "segment knots must be finite and increasing",
            });
        }
        let ok = |p: &PieceForm<T>, a: T, b: T| {
            p.start == a && p.end == b && p.coefficients.iter().flatten().all(finite)
        };
        if !(ok(&f.pieces[0], k[0], k[1])
            && ok(&f.pieces[1], k[1], k[2])
            && f.control_points.iter().flatten().all(finite))
        {
            return Err(Error::InvalidData {
                reason: "segment pieces must cover its knots with finite coefficients",
            });
        }
        let piece = |p: &PieceForm<T>| crate::Quartic {
            start: p.start,
            end: p.end,
            inv_span: T::ONE / (p.end - p.start),
            weighted: p.coefficients,
        };
        Ok(Segment {
            knots: k,
            pieces: [piece(&f.pieces[0]), piece(&f.pieces[1])],
            control_points: f.control_points,
        })
    }
}

impl<T: Real> From<&Segment<T>> for SegmentForm<T> {
    fn from(s: &Segment<T>) -> Self {
        let piece = |k: usize| PieceForm {
            start: s.pieces[k].start,
            end: s.pieces[k].end,
            coefficients: s.pieces[k].weighted,
        };
        Self {
            knots: s.knots,
            pieces: [piece(0), piece(1)],
            control_points: s.control_points,
        }
    }
}

#[cfg(feature = "alloc")]
/// A motion as saved (schema version 1).
#[derive(Serialize, Deserialize)]
pub struct MotionForm<T> {
    /// Always [`MOTION_FORMAT`].
    pub format: String,
    /// Always [`MOTION_VERSION`].
    pub version: u32,
    /// The kinematic image used.
    pub image: ImageKind,
    /// The poses.
    pub poses: Vec<PoseForm<T>>,
    /// Their parameters.
    pub params: Vec<T>,
    /// Options: continuity of the defaults.
    pub continuity: Continuity,
    /// Options: user design parameters per joint, or none.
    pub design_parameters: Option<Vec<[T; 2]>>,
    /// Options: the poses of the end control points, or none.
    pub end_poses: Option<[PoseForm<T>; 2]>,
    /// Options: the image requested.
    pub image_choice: ImageChoice,
    /// Options: tolerance of the conditions (17).
    pub tolerance: T,
    /// Options: tolerance of the image recognition.
    pub image_tolerance: T,
    /// Options: the speed-ratio limit, or none.
    pub max_speed_ratio: Option<T>,
    /// The segments (checked against the rebuilt motion on loading).
    pub segments: Vec<SegmentForm<T>>,
}

#[cfg(feature = "alloc")]
impl<T: Real> From<MotionSpline<T>> for MotionForm<T> {
    fn from(m: MotionSpline<T>) -> Self {
        let spec = &m.spec;
        Self {
            format: String::from(MOTION_FORMAT),
            version: MOTION_VERSION,
            image: m.image(),
            poses: spec.poses.iter().map(|p| PoseForm::from(*p)).collect(),
            params: m.params().to_vec(),
            continuity: spec.continuity,
            design_parameters: spec.design_parameters.clone(),
            end_poses: spec
                .end_poses
                .map(|e| [PoseForm::from(e[0]), PoseForm::from(e[1])]),
            image_choice: spec.image,
            tolerance: spec.tolerance,
            image_tolerance: spec.image_tolerance,
            max_speed_ratio: spec.max_speed_ratio,
            segments: m.segments().iter().map(SegmentForm::from).collect(),
        }
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> TryFrom<MotionForm<T>> for MotionSpline<T> {
    type Error = Error;
    fn try_from(f: MotionForm<T>) -> Result<Self, Error> {
        if f.format != MOTION_FORMAT {
            return Err(Error::InvalidData {
                reason: "not a study-motion file (format tag)",
            });
        }
        if f.version != MOTION_VERSION {
            return Err(Error::InvalidData {
                reason: "unsupported study-motion schema version",
            });
        }
        let poses = f
            .poses
            .into_iter()
            .enumerate()
            .map(|(i, p)| {
                Displacement::from_matrix_with_tolerance(
                    &p.matrix,
                    crate::default_rigidity_tolerance(),
                    i,
                )
            })
            .collect::<Result<Vec<_>, Error>>()?;
        let end_poses = match f.end_poses {
            Some([a, b]) => Some([Displacement::try_from(a)?, Displacement::try_from(b)?]),
            None => None,
        };
        let options = crate::MotionOptions {
            continuity: f.continuity,
            design_parameters: f.design_parameters.as_deref(),
            end_poses,
            image: f.image_choice,
            tolerance: f.tolerance,
            image_tolerance: f.image_tolerance,
            max_speed_ratio: f.max_speed_ratio,
        };
        let m = MotionSpline::new(&poses, Some(&f.params), &options)?;
        if m.image() != f.image {
            return Err(Error::InvalidData {
                reason: "the saved image differs from the rebuilt motion's",
            });
        }
        if m.segments().len() != f.segments.len() {
            return Err(Error::InvalidData {
                reason: "the number of saved segments differs from the rebuilt motion's",
            });
        }
        for (a, b) in m.segments().iter().zip(&f.segments) {
            if SegmentForm::from(a) != *b {
                return Err(Error::InvalidData {
                    reason: "the saved segments differ from the rebuilt motion's (tampered file)",
                });
            }
        }
        Ok(m)
    }
}

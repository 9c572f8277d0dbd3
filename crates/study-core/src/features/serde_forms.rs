//! The serialised forms of the crate's values (feature `serde`).
//!
//! A pose is saved as its 4x4 matrix and validated on loading like any input. A motion is
//! saved with everything it was built from (poses, parameters, options) and its segments;
//! loading rebuilds it and checks that the rebuilt segments are bit for bit the saved ones,
//! so a tampered, truncated or foreign file is an error, never a different motion.
//!
//! The motion's form (`format = "study-motion"`, `version = 2`: the construction is saved as
//! `method`, `"cubic"` or `"qb"`) is also the Python package's JSON schema, documented in
//! `docs/motion-format.md`. Version 1 files (the paper's construction only, no `method`)
//! still load.

#[cfg(feature = "alloc")]
use crate::motion::motion_spline::MotionSpline;
#[cfg(feature = "alloc")]
use crate::motion::motion_spline::OwnedConstruction;
#[cfg(feature = "alloc")]
use crate::{Continuity, CubicOptions, ImageChoice, ImageKind, MotionCurve, QbOptions};
use crate::{Displacement, Error, Method, Real, Segment};
#[cfg(feature = "alloc")]
use alloc::{string::String, vec::Vec};
use serde::{Deserialize, Serialize};

#[cfg(feature = "alloc")]
/// The format tag of a saved motion.
pub const MOTION_FORMAT: &str = "study-motion";
#[cfg(feature = "alloc")]
/// The version of the saved motion's schema written (version 1 is read too).
pub const MOTION_VERSION: u32 = 2;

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
    /// The construction's control points: the paper's `A_{i,0} … A_{i,4}`, or the cubic's
    /// Bézier points `b_0 … b_3` and a zero point.
    pub control_points: [[T; 8]; 5],
    /// The construction (absent in version 1: `"qb"`).
    #[serde(default = "qb")]
    pub method: Method,
}

fn qb() -> Method {
    Method::Qb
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
        if f.method == crate::Method::Cubic {
            // The pieces of a cubic are rebuilt from its control points, as constructed.
            let c = [&f.pieces[0].coefficients, &f.pieces[1].coefficients];
            return Segment::cubic(&f.control_points, k, c);
        }
        let piece = |p: &PieceForm<T>| crate::Quartic {
            start: p.start,
            end: p.end,
            inv_span: T::ONE / (p.end - p.start),
            weighted: p.coefficients,
            cubic: false,
        };
        Ok(Segment {
            knots: k,
            pieces: [piece(&f.pieces[0]), piece(&f.pieces[1])],
            control_points: f.control_points,
            method: f.method,
        })
    }
}

impl<T: Real> From<&Segment<T>> for SegmentForm<T> {
    fn from(s: &Segment<T>) -> Self {
        let coefficients = s.saved_coefficients();
        let piece = |k: usize| PieceForm {
            start: s.pieces[k].start,
            end: s.pieces[k].end,
            coefficients: coefficients[k],
        };
        Self {
            knots: s.knots,
            pieces: [piece(0), piece(1)],
            control_points: s.control_points,
            method: s.method,
        }
    }
}

#[cfg(feature = "alloc")]
/// A motion as saved (schema version 2; version 1 files load as the paper's construction).
#[derive(Serialize, Deserialize)]
pub struct MotionForm<T> {
    /// Always [`MOTION_FORMAT`].
    pub format: String,
    /// [`MOTION_VERSION`] (or 1).
    pub version: u32,
    /// The construction (absent in version 1: `"qb"`).
    #[serde(default = "qb")]
    pub method: Method,
    /// The kinematic image used.
    pub image: ImageKind,
    /// The poses.
    pub poses: Vec<PoseForm<T>>,
    /// Their parameters.
    pub params: Vec<T>,
    /// Cubic options: the end conditions and the closure tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cubic: Option<CubicOptions<T>>,
    /// Qb options: continuity of the defaults.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuity: Option<Continuity>,
    /// Qb options: user design parameters per joint, or none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_parameters: Option<Vec<[T; 2]>>,
    /// Qb options: the poses of the end control points, or none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_poses: Option<[PoseForm<T>; 2]>,
    /// Qb options: the image requested.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_choice: Option<ImageChoice>,
    /// Qb options: tolerance of the conditions (17).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<T>,
    /// Qb options: tolerance of the image recognition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_tolerance: Option<T>,
    /// The speed-ratio limit, or none.
    pub max_speed_ratio: Option<T>,
    /// The segments (checked against the rebuilt motion on loading).
    pub segments: Vec<SegmentForm<T>>,
}

#[cfg(feature = "alloc")]
impl<T: Real> From<MotionSpline<T>> for MotionForm<T> {
    fn from(m: MotionSpline<T>) -> Self {
        let spec = &m.spec;
        let mut form = Self {
            format: String::from(MOTION_FORMAT),
            version: MOTION_VERSION,
            method: m.method(),
            image: m.image(),
            poses: spec.poses.iter().map(|p| PoseForm::from(*p)).collect(),
            params: m.params().to_vec(),
            cubic: None,
            continuity: None,
            design_parameters: None,
            end_poses: None,
            image_choice: None,
            tolerance: None,
            image_tolerance: None,
            max_speed_ratio: spec.max_speed_ratio,
            segments: m.segments().iter().map(SegmentForm::from).collect(),
        };
        match &spec.construction {
            OwnedConstruction::Cubic(o) => form.cubic = Some(*o),
            OwnedConstruction::Qb {
                continuity,
                design_parameters,
                end_poses,
                image,
                tolerance,
                image_tolerance,
            } => {
                form.continuity = Some(*continuity);
                form.design_parameters.clone_from(design_parameters);
                form.end_poses = end_poses.map(|e| [PoseForm::from(e[0]), PoseForm::from(e[1])]);
                form.image_choice = Some(*image);
                form.tolerance = Some(*tolerance);
                form.image_tolerance = Some(*image_tolerance);
            }
        }
        form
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
        if f.version != MOTION_VERSION && f.version != 1 {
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
        let qb_given = f.continuity.is_some()
            || f.design_parameters.is_some()
            || end_poses.is_some()
            || f.image_choice.is_some()
            || f.tolerance.is_some()
            || f.image_tolerance.is_some();
        let construction = match f.method {
            Method::Cubic => {
                if qb_given {
                    return Err(Error::InvalidData {
                        reason: "a cubic motion has no options of the qb construction",
                    });
                }
                crate::Construction::Cubic(f.cubic.ok_or(Error::InvalidData {
                    reason: "a cubic motion needs its cubic options",
                })?)
            }
            Method::Qb => {
                if f.cubic.is_some() {
                    return Err(Error::InvalidData {
                        reason: "a qb motion has no cubic options",
                    });
                }
                let d = QbOptions::default();
                crate::Construction::Qb(QbOptions {
                    continuity: f.continuity.ok_or(Error::InvalidData {
                        reason: "a qb motion needs its continuity",
                    })?,
                    design_parameters: f.design_parameters.as_deref(),
                    end_poses,
                    image: f.image_choice.unwrap_or(d.image),
                    tolerance: f.tolerance.unwrap_or(d.tolerance),
                    image_tolerance: f.image_tolerance.unwrap_or(d.image_tolerance),
                })
            }
        };
        let options = crate::MotionOptions {
            construction,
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

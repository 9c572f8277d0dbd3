//! The exception classes and the mapping of every core [`Error`] onto them.
//!
//! ```text
//! ValueError
//! └── StudyError                  any error of the core
//!     ├── PoseError               a pose is not a direct rigid displacement, too few poses
//!     ├── StudyPointError         Study coordinates without a pose (NaN, zero, on G^u, off M6)
//!     ├── ParameterError          bad parameters t_i, design parameters, evaluation outside
//!     ├── DegenerateError         conditions (17) fail (conjugate points, pure translations),
//!     │                           or the built motion swings away (loops) between the poses
//!     ├── ImageError              the data do not fit the kinematic image asked for
//!     └── FormatError             a saved motion that cannot be loaded: not JSON, not the
//!                                 study-motion schema, or tampered with (docs/motion-format.md)
//! ```
//! The message is the core's `Display` text. Every exception carries `kind` (the core's
//! variant name, e.g. `"NotOrthonormal"`) and `index` (the pose, parameter, joint or segment
//! index the error names, or the batch item, or `None`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use study_core::{Error, Point};

pyo3::create_exception!(
    study_kinematics,
    StudyError,
    PyValueError,
    "Base class of the errors of study_kinematics (a ValueError)."
);
pyo3::create_exception!(
    study_kinematics,
    PoseError,
    StudyError,
    "A pose is not a direct rigid displacement (NaN, last row, scaled, sheared or mirrored rotation), or too few poses."
);
pyo3::create_exception!(
    study_kinematics,
    StudyPointError,
    StudyError,
    "Study coordinates that describe no pose: NaN, all zero, on the exceptional 3-space G^u, or off Study's quadric."
);
pyo3::create_exception!(
    study_kinematics,
    ParameterError,
    StudyError,
    "Bad parameters: non-finite or non-increasing t_i, wrong counts, design parameters out of range, evaluation outside [t_0, t_n]."
);
pyo3::create_exception!(
    study_kinematics,
    DegenerateError,
    StudyError,
    "A degenerate configuration: conditions (17) fail (conjugate points on the quadric), the motion swings away between the poses (max_speed_ratio; kind SpeedRatioUndecided when the certified check could not decide), or it meets G^u."
);
pyo3::create_exception!(
    study_kinematics,
    ImageError,
    StudyError,
    "The poses do not fit the kinematic image that was asked for (sphere or cylinder)."
);

pyo3::create_exception!(
    study_kinematics,
    FormatError,
    StudyError,
    "A saved motion that cannot be loaded: not JSON, not the study-motion schema (format, version, fields), or segments that differ from the rebuilt motion (a tampered or truncated file). Bad poses or parameters in a file raise PoseError, ParameterError, ... as in construction."
);

/// The exception class of a core error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// `StudyError` itself.
    Base,
    /// `PoseError`.
    Pose,
    /// `StudyPointError`.
    StudyPoint,
    /// `ParameterError`.
    Parameter,
    /// `DegenerateError`.
    Degenerate,
    /// `ImageError`.
    Image,
    /// `FormatError`.
    Format,
}

/// Class, variant name and the index the error names (if any).
#[must_use]
pub fn classify(e: &Error) -> (Class, &'static str, Option<usize>) {
    match *e {
        Error::NonFinitePose { pose } => (Class::Pose, "NonFinitePose", Some(pose)),
        Error::NotAffine { pose, .. } => (Class::Pose, "NotAffine", Some(pose)),
        Error::NotOrthonormal { pose, .. } => (Class::Pose, "NotOrthonormal", Some(pose)),
        Error::Mirrored { pose } => (Class::Pose, "Mirrored", Some(pose)),
        Error::InvalidRotation => (Class::Pose, "InvalidRotation", None),
        Error::TooFewPoses { .. } => (Class::Pose, "TooFewPoses", None),
        Error::OnExceptionalSpace => (Class::StudyPoint, "OnExceptionalSpace", None),
        Error::InvalidStudyPoint => (Class::StudyPoint, "InvalidStudyPoint", None),
        Error::NotOnQuadric { .. } => (Class::StudyPoint, "NotOnQuadric", None),
        Error::LengthMismatch { .. } => (Class::Parameter, "LengthMismatch", None),
        Error::NonFiniteParameter { index } => {
            (Class::Parameter, "NonFiniteParameter", Some(index))
        }
        Error::ParametersNotIncreasing { index } => {
            (Class::Parameter, "ParametersNotIncreasing", Some(index))
        }
        Error::DesignParameterOutOfRange { joint, .. } => {
            (Class::Parameter, "DesignParameterOutOfRange", Some(joint))
        }
        Error::ParameterOutOfRange { .. } => (Class::Parameter, "ParameterOutOfRange", None),
        Error::Conjugate {
            first: Point::Pose(i),
            ..
        } => (Class::Degenerate, "Conjugate", Some(i)),
        Error::Conjugate { .. } => (Class::Degenerate, "Conjugate", None),
        Error::PureTranslations => (Class::Degenerate, "PureTranslations", None),
        Error::CurveMeetsExceptionalSpace { segment } => (
            Class::Degenerate,
            "CurveMeetsExceptionalSpace",
            Some(segment),
        ),
        Error::ImageMismatch { pose, .. } => (Class::Image, "ImageMismatch", Some(pose)),
        Error::MotionSwings { segment, .. } => (Class::Degenerate, "MotionSwings", Some(segment)),
        Error::SpeedRatioUndecided { segment, .. } => {
            (Class::Degenerate, "SpeedRatioUndecided", Some(segment))
        }
        Error::InvalidData { .. } => (Class::Format, "InvalidData", None),
        Error::CapacityExceeded { .. } => (Class::Base, "CapacityExceeded", None),
        Error::NotClosed { .. } => (Class::Pose, "NotClosed", None),
        Error::InvalidOptions { .. } => (Class::Base, "InvalidOptions", None),
        Error::InvalidLimits { .. } => (Class::Parameter, "InvalidLimits", None),
        Error::RetimeInfeasible { .. } => (Class::Degenerate, "RetimeInfeasible", None),
        // The core's enum is non-exhaustive: a new variant is still a StudyError.
        _ => (Class::Base, "StudyError", None),
    }
}

/// A core error as a Python exception, message `prefix` + the core's `Display` text.
///
/// `item` is the batch item that failed, used as `index` when the error names none.
pub fn to_py(py: Python<'_>, e: &Error, prefix: &str, item: Option<usize>) -> PyErr {
    let (class, kind, index) = classify(e);
    let msg = format!("{prefix}{e}");
    let err = match class {
        Class::Base => StudyError::new_err(msg),
        Class::Pose => PoseError::new_err(msg),
        Class::StudyPoint => StudyPointError::new_err(msg),
        Class::Parameter => ParameterError::new_err(msg),
        Class::Degenerate => DegenerateError::new_err(msg),
        Class::Image => ImageError::new_err(msg),
        Class::Format => FormatError::new_err(msg),
    };
    let value = err.value(py);
    // Attribute failures cannot happen on a fresh exception; ignore them rather than mask
    // the real error.
    let _ = value.setattr("kind", kind);
    let _ = value.setattr("index", index.or(item));
    let _ = value.setattr("other_index", other_index(e));
    err
}

/// The second pose an error names (the other of two conjugate poses), if any.
#[must_use]
pub fn other_index(e: &Error) -> Option<usize> {
    match *e {
        Error::Conjugate {
            second: Point::Pose(j),
            ..
        } => Some(j),
        _ => None,
    }
}

/// A file that is not a saved motion at all (not JSON, missing or mistyped fields): a
/// `FormatError` of kind `"InvalidData"`, like the core's [`Error::InvalidData`], with the
/// reader's message (which names the line and column).
pub fn format_error(py: Python<'_>, reader_message: &str) -> PyErr {
    let err = FormatError::new_err(format!("invalid saved motion: {reader_message}"));
    let value = err.value(py);
    let _ = value.setattr("kind", "InvalidData");
    let _ = value.setattr("index", py.None());
    let _ = value.setattr("other_index", py.None());
    err
}

/// An error of an item of a batch: `ParameterError` etc. with `index` = the item, and the
/// message prefixed by `name[i]: ` when the core's text does not name the item itself.
pub fn item_error(py: Python<'_>, e: &Error, name: &str, item: usize, batch: bool) -> PyErr {
    let names_index = classify(e).2.is_some();
    if batch && !names_index {
        to_py(py, e, &format!("{name}[{item}]: "), Some(item))
    } else {
        to_py(py, e, "", Some(item))
    }
}

/// Register the classes on the module, with class-level defaults `kind = None`,
/// `index = None`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    for (name, ty) in [
        ("StudyError", py.get_type::<StudyError>()),
        ("PoseError", py.get_type::<PoseError>()),
        ("StudyPointError", py.get_type::<StudyPointError>()),
        ("ParameterError", py.get_type::<ParameterError>()),
        ("DegenerateError", py.get_type::<DegenerateError>()),
        ("ImageError", py.get_type::<ImageError>()),
        ("FormatError", py.get_type::<FormatError>()),
    ] {
        if name == "StudyError" {
            ty.setattr("kind", py.None())?;
            ty.setattr("index", py.None())?;
            ty.setattr("other_index", py.None())?;
        }
        m.add(name, ty)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use study_core::{Point, Relation};

    #[test]
    fn every_variant_has_a_class() {
        let cases = [
            (Error::NonFinitePose { pose: 2 }, Class::Pose),
            (
                Error::NotAffine {
                    pose: 1,
                    deviation: 0.5,
                },
                Class::Pose,
            ),
            (
                Error::NotOrthonormal {
                    pose: 1,
                    deviation: 0.5,
                },
                Class::Pose,
            ),
            (Error::Mirrored { pose: 3 }, Class::Pose),
            (Error::InvalidRotation, Class::Pose),
            (Error::TooFewPoses { got: 2, need: 3 }, Class::Pose),
            (Error::OnExceptionalSpace, Class::StudyPoint),
            (Error::InvalidStudyPoint, Class::StudyPoint),
            (Error::NotOnQuadric { residual: 0.1 }, Class::StudyPoint),
            (
                Error::LengthMismatch {
                    expected: 1,
                    got: 2,
                },
                Class::Parameter,
            ),
            (Error::NonFiniteParameter { index: 1 }, Class::Parameter),
            (
                Error::ParametersNotIncreasing { index: 1 },
                Class::Parameter,
            ),
            (
                Error::DesignParameterOutOfRange {
                    joint: 0,
                    which: 3,
                    value: 9.0,
                },
                Class::Parameter,
            ),
            (Error::ParameterOutOfRange { value: 9.0 }, Class::Parameter),
            (
                Error::Conjugate {
                    first: Point::Pose(0),
                    second: Point::Pose(2),
                    relation: Relation::PureRotation,
                },
                Class::Degenerate,
            ),
            (Error::PureTranslations, Class::Degenerate),
            (
                Error::CurveMeetsExceptionalSpace { segment: 1 },
                Class::Degenerate,
            ),
            (
                Error::ImageMismatch {
                    image: study_core::ImageKind::Sphere,
                    pose: 4,
                },
                Class::Image,
            ),
            (
                Error::SpeedRatioUndecided {
                    segment: 1,
                    parameter: 2.5,
                    bound: 25.0,
                },
                Class::Degenerate,
            ),
            (Error::InvalidData { reason: "tampered" }, Class::Format),
            (
                Error::CapacityExceeded {
                    needed: 2,
                    capacity: 1,
                },
                Class::Base,
            ),
        ];
        for (e, class) in cases {
            let (c, kind, _) = classify(&e);
            assert_eq!(c, class, "{e:?}");
            assert!(format!("{e:?}").starts_with(kind), "{e:?} vs {kind}");
        }
    }
}

//! Construction options, parameters and names as Python spells them.

use crate::convert::{read, shape_text, to_numpy};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use study_core::{
    Continuity, CubicOptions, End, ImageChoice, ImageKind, Method, ParameterRule, Twist,
};

pub(crate) fn image_name(kind: ImageKind) -> &'static str {
    match kind {
        ImageKind::Sphere => "sphere",
        ImageKind::Cylinder => "cylinder",
        _ => "study",
    }
}

pub(crate) fn continuity_name(c: Continuity) -> &'static str {
    match c {
        Continuity::Gc1 => "GC1",
        _ => "C1",
    }
}

pub(crate) fn parse_continuity(s: &str) -> PyResult<Continuity> {
    match s.to_ascii_uppercase().as_str() {
        "C1" => Ok(Continuity::C1),
        "GC1" => Ok(Continuity::Gc1),
        _ => Err(PyValueError::new_err(format!(
            "continuity must be \"C1\" or \"GC1\", got {s:?}"
        ))),
    }
}

pub(crate) fn parse_image(s: &str) -> PyResult<ImageChoice> {
    match s.to_ascii_lowercase().as_str() {
        "auto" => Ok(ImageChoice::Auto),
        "study" => Ok(ImageChoice::Study),
        "sphere" => Ok(ImageChoice::Sphere),
        "cylinder" => Ok(ImageChoice::Cylinder),
        _ => Err(PyValueError::new_err(format!(
            "image must be \"auto\", \"study\", \"sphere\" or \"cylinder\", got {s:?}"
        ))),
    }
}

pub(crate) fn parse_frame(s: &str) -> PyResult<bool> {
    match s {
        "spatial" => Ok(false),
        "body" => Ok(true),
        _ => Err(PyValueError::new_err(format!(
            "frame must be \"spatial\" or \"body\", got {s:?}"
        ))),
    }
}

pub(crate) fn positive_tolerance(name: &str, v: Option<f64>, default: f64) -> PyResult<f64> {
    match v {
        None => Ok(default),
        Some(t) if t >= 0.0 && t.is_finite() => Ok(t),
        Some(t) => Err(PyValueError::new_err(format!(
            "{name} must be a finite number >= 0, got {t}"
        ))),
    }
}

pub(crate) fn parse_method(s: &str) -> PyResult<Method> {
    match s.to_ascii_lowercase().as_str() {
        "cubic" => Ok(Method::Cubic),
        "qb" => Ok(Method::Qb),
        _ => Err(PyValueError::new_err(format!(
            "method must be \"cubic\" or \"qb\", got {s:?}"
        ))),
    }
}

/// One end condition: a name or a spatial twist of six numbers.
pub(crate) fn parse_end(e: &Bound<'_, PyAny>) -> PyResult<End<f64>> {
    if e.is_instance_of::<PyString>() {
        let s: String = e.extract()?;
        return match s.to_ascii_lowercase().as_str() {
            "not-a-knot" => Ok(End::NotAKnot),
            "natural" => Ok(End::Natural),
            "rest" => Ok(End::Rest),
            "periodic" => Ok(End::Periodic),
            _ => Err(PyValueError::new_err(format!(
                "an end condition must be \"not-a-knot\", \"natural\", \"rest\", \"periodic\" or a twist of shape (6,), got {s:?}"
            ))),
        };
    }
    let t = read(e, "ends")?;
    if t.shape != [6] || !t.data.iter().all(|v| v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "a twist end condition must be 6 finite numbers (wx, wy, wz, vx, vy, vz), got shape {}",
            shape_text(&t.shape)
        )));
    }
    let d = &t.data;
    Ok(End::Twist(Twist {
        angular: [d[0], d[1], d[2]],
        linear: [d[3], d[4], d[5]],
    }))
}

/// `ends`: one condition for both ends, or a pair `(start, end)`.
pub(crate) fn parse_ends(e: &Bound<'_, PyAny>) -> PyResult<CubicOptions<f64>> {
    if e.is_instance_of::<PyString>() {
        return Ok(CubicOptions::with_ends(parse_end(e)?));
    }
    if let Ok(pair) = e.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        let (a, b) = (parse_end(&pair.0)?, parse_end(&pair.1)?);
        return Ok(CubicOptions {
            start: a,
            end: b,
            ..CubicOptions::default()
        });
    }
    Err(PyValueError::new_err(
        "ends must be an end condition or a pair (start, end) of them",
    ))
}

pub(crate) fn end_to_py<'py>(py: Python<'py>, e: End<f64>) -> PyResult<Bound<'py, PyAny>> {
    Ok(match e {
        End::NotAKnot => PyString::new(py, "not-a-knot").into_any(),
        End::Natural => PyString::new(py, "natural").into_any(),
        End::Rest => PyString::new(py, "rest").into_any(),
        End::Periodic => PyString::new(py, "periodic").into_any(),
        End::Twist(t) => to_numpy(py, vec![6], t.to_array().to_vec())?.into_any(),
    })
}

/// `params` as given: an array, `None`, `"uniform"` or `"chord"`.
pub(crate) fn parameter_rule(
    params: Option<&Bound<'_, PyAny>>,
    length_scale: f64,
) -> PyResult<(ParameterRule<f64>, Option<Vec<f64>>)> {
    Ok(match params {
        None => (ParameterRule::Uniform, None),
        Some(p) if p.is_none() => (ParameterRule::Uniform, None),
        Some(p) if p.is_instance_of::<PyString>() => {
            let s: String = p.extract()?;
            match s.as_str() {
                "uniform" => (ParameterRule::Uniform, None),
                "chord" => {
                    if !(length_scale > 0.0 && length_scale.is_finite()) {
                        return Err(PyValueError::new_err(format!(
                            "length_scale must be a finite number > 0, got {length_scale}"
                        )));
                    }
                    (ParameterRule::ChordLength { length_scale }, None)
                }
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "params must be an array of shape (N,), None, \"uniform\" or \"chord\", got {s:?}"
                    )));
                }
            }
        }
        Some(p) => {
            let t = read(p, "params")?;
            if t.shape.len() != 1 {
                return Err(PyValueError::new_err(format!(
                    "expected params of shape (N,), got {}",
                    shape_text(&t.shape)
                )));
            }
            (ParameterRule::Uniform, Some(t.data))
        }
    })
}

//! Python bindings of `study-core`: the `study_kinematics._core` extension module.
//!
//! Thin by design: conversion and validation of numpy input ([`convert`]), error mapping
//! ([`errors`]), GIL release around every computation, and no mathematics: every number is
//! computed by `study-core`.
use pyo3::prelude::*;

mod convert;
mod errors;
mod eval;
mod functions;
mod motion;
mod options;
mod retime;
mod segment;

/// The extension module `study_kinematics._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(functions::study_from_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(functions::matrix_from_study, m)?)?;
    m.add_function(wrap_pyfunction!(functions::normalize, m)?)?;
    m.add_function(wrap_pyfunction!(functions::quadric_residual, m)?)?;
    m.add_function(wrap_pyfunction!(functions::bilinear, m)?)?;
    m.add_function(wrap_pyfunction!(functions::multiply, m)?)?;
    m.add_function(wrap_pyfunction!(functions::conjugate, m)?)?;
    m.add_function(wrap_pyfunction!(functions::e_conjugate, m)?)?;
    m.add_function(wrap_pyfunction!(functions::transform_points, m)?)?;
    m.add_function(wrap_pyfunction!(functions::change_frames, m)?)?;
    m.add_function(wrap_pyfunction!(functions::is_conjugate, m)?)?;
    m.add_function(wrap_pyfunction!(functions::study_from_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(functions::quaternion_from_study, m)?)?;
    m.add_function(wrap_pyfunction!(functions::study_from_dual_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(functions::dual_quaternion_from_study, m)?)?;
    m.add_class::<motion::PyMotionSpline>()?;
    m.add_class::<segment::PySegment>()?;
    m.add_class::<retime::PyRetimed>()?;
    m.add_function(wrap_pyfunction!(retime::retime, m)?)?;
    m.add_function(wrap_pyfunction!(retime::reparametrize, m)?)?;
    Ok(())
}

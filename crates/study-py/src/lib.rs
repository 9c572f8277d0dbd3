//! Python bindings of `study-core`: the `study_kinematics._core` extension module.
//!
//! Thin by design: conversion, validation, error mapping and GIL release; no mathematics.
use pyo3::prelude::*;

/// The extension module `study_kinematics._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

//! `monolayer._core`: the Python bindings of the `monolayer` engine.
//!
//! A thin layer: every number is computed by the Rust library, exactly as the CLI and the scenes
//! compute it. Arrays cross as numpy `float64` arrays (copied once each way); structured results
//! (shape summaries, run results, measurements) cross as the JSON the library already writes,
//! decoded by Python's `json` module, so that their fields are those of `docs/data.md`.
//! Long calls (disorder generation, relaxations, protocols, scenes) release the interpreter.
//! The Python package `monolayer` (python/monolayer/) wraps these calls with typed signatures;
//! their documentation is in its docstrings and in `docs/python.md`.

mod model;
mod scenes;
mod tissue;

use monolayer::error::StateError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// Bad input (a field out of its range, a malformed file) becomes `ValueError`, naming the field;
/// anything else (a relaxation that blew up, an I/O failure) `RuntimeError`.
pub(crate) fn py_err(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    if e.chain().any(|c| c.is::<StateError>() || c.is::<serde_json::Error>() || c.is::<toml::de::Error>()) {
        PyValueError::new_err(message)
    } else {
        PyRuntimeError::new_err(message)
    }
}

/// A state error (a field out of its range, a malformed tissue) as `ValueError`.
pub(crate) fn state_err(e: StateError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A serialisable value as the Python object `json.loads` makes of it.
pub(crate) fn to_py<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The engine's provenance: crate version, physics version and git revision it was built from.
#[pyfunction]
fn version() -> (String, u32, String) {
    let (crate_version, git) = monolayer::provenance::code_version();
    (crate_version.to_string(), monolayer::cache::PHYSICS_VERSION, git.to_string())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<tissue::PyTissue>()?;
    m.add_class::<model::PyModel>()?;
    m.add_function(wrap_pyfunction!(scenes::run, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::run_scene, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::cached_run, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::scene_key, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::sweep_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(scenes::export_vtu, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}

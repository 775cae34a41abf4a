//! Scenes, sweeps and runs: stages run on a tissue, scene files run through the cache, VTK export.

use crate::model::PyModel;
use crate::tissue::PyTissue;
use crate::{py_err, state_err, to_py};
use monolayer::dynamics::Silent;
use monolayer::scene::{Procedure, Protocol, Scene, Stage};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// Runs `stages` (a JSON list of scene stages) and then `protocol` (a JSON scene protocol, or
/// none) on a copy of `tissue` with `model`: the engine of every scene. Returns the final tissue,
/// the run's result (the fields of a cached run, docs/data.md) and, with `every` > 0, the time
/// series of its stages as CSV text (a row every `every` steps; `monolayer run --series`).
#[pyfunction]
#[pyo3(signature = (tissue, model, stages, protocol = None, seed = 0, every = 0))]
#[allow(clippy::type_complexity)]
pub(crate) fn run<'py>(
    py: Python<'py>,
    tissue: &PyTissue,
    model: &PyModel,
    stages: &str,
    protocol: Option<&str>,
    seed: u64,
    every: u64,
) -> PyResult<(PyTissue, Bound<'py, PyAny>, Option<String>)> {
    let stages: Vec<Stage> = serde_json::from_str(stages).map_err(|e| PyValueError::new_err(format!("stages: {e}")))?;
    let protocol: Option<Protocol> =
        protocol.map(serde_json::from_str).transpose().map_err(|e| PyValueError::new_err(format!("protocol: {e}")))?;
    let procedure =
        Procedure { seed, rescale_h0: None, model: &model.spec, stages: &stages, protocol: protocol.as_ref() };
    procedure.validate().map_err(state_err)?;
    let start = tissue.inner.clone();
    let names = procedure.components(start.h0()).map_err(state_err)?;
    let (result, series) = py
        .detach(|| {
            if every == 0 {
                procedure.run(start, &mut Silent).map(|r| (r, None))
            } else {
                let mut recorder = monolayer::dynamics::TimeSeries::new(every, names);
                procedure.run(start, &mut recorder).and_then(|r| Ok((r, Some(recorder.to_csv()?))))
            }
        })
        .map_err(py_err)?;
    let end = result.state.clone().into_computed_tissue().map_err(state_err)?;
    Ok((PyTissue { inner: end }, to_py(py, &result)?, series))
}

/// A scene from its TOML text, or from its JSON (a plan line's last field), validated, its state
/// files pinned: relative paths relative to `base` (the scene file's folder), else to the working
/// directory.
fn parse_scene(text: &str, base: Option<PathBuf>) -> PyResult<Scene> {
    let text = monolayer::io_util::without_bom(text);
    let mut scene = if text.trim_start().starts_with('{') {
        let scene: Scene =
            serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("invalid scene: {e}")))?;
        scene.validate().map_err(state_err)?;
        scene
    } else {
        Scene::from_toml(text).map_err(py_err)?
    };
    scene.pin_state_files(base.as_deref()).map_err(|e| PyValueError::new_err(format!("{e:#}")))?;
    Ok(scene)
}

/// Runs a scene (TOML or JSON text) through the run cache at `cache` (served from it when it
/// holds the run, unless `force`); returns the scene's cache key, its result and its final
/// tissue.
#[pyfunction]
#[pyo3(signature = (scene, cache, force = false, base = None))]
pub(crate) fn run_scene<'py>(
    py: Python<'py>,
    scene: &str,
    cache: PathBuf,
    force: bool,
    base: Option<PathBuf>,
) -> PyResult<(String, Bound<'py, PyAny>, PyTissue)> {
    let scene = parse_scene(scene, base)?;
    let cache = monolayer::cache::RunCache::new(cache);
    cache.check_writable().map_err(py_err)?;
    let (result, _) = py.detach(|| cache.run(&scene, force)).map_err(py_err)?;
    let end = result.state.clone().into_computed_tissue().map_err(state_err)?;
    Ok((monolayer::cache::RunCache::key(&scene), to_py(py, &result)?, PyTissue { inner: end }))
}

/// The cached run of key `key` in `cache`: its scene (TOML), result and final tissue.
#[pyfunction]
pub(crate) fn cached_run<'py>(
    py: Python<'py>,
    key: &str,
    cache: PathBuf,
) -> PyResult<(String, Bound<'py, PyAny>, PyTissue)> {
    let cache = monolayer::cache::RunCache::new(cache);
    let (scene, result) = cache.get_by_key(key).map_err(py_err)?;
    let end = result.state.clone().into_computed_tissue().map_err(state_err)?;
    Ok((scene.to_toml(), to_py(py, &result)?, PyTissue { inner: end }))
}

/// The cache key of a scene (TOML or JSON text): where `run_scene` stores it.
#[pyfunction]
#[pyo3(signature = (scene, base = None))]
pub(crate) fn scene_key(scene: &str, base: Option<PathBuf>) -> PyResult<String> {
    let scene = parse_scene(scene, base)?;
    Ok(monolayer::cache::RunCache::key(&scene))
}

/// The points of a scene (TOML or JSON text) with a `[sweep]` table, or its one scene: for each,
/// the swept values (a JSON object, field → value) and the scene as TOML.
fn parse_sweep(text: &str, base: Option<PathBuf>) -> PyResult<Vec<monolayer::scene::sweep::SweepPoint>> {
    let text = monolayer::io_util::without_bom(text);
    let table: toml::Table = if text.trim_start().starts_with('{') {
        serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("invalid scene: {e}")))?
    } else {
        toml::from_str(text).map_err(|e| PyValueError::new_err(format!("invalid scene: {e}")))?
    };
    let mut points =
        monolayer::scene::sweep::scenes_from_table(table).map_err(|e| PyValueError::new_err(format!("{e:#}")))?;
    for p in &mut points {
        p.scene.pin_state_files(base.as_deref()).map_err(|e| PyValueError::new_err(format!("{e:#}")))?;
    }
    Ok(points)
}

/// The scenes of a sweep: `(values as JSON text, scene as TOML)` per point, in the sweep's order.
#[pyfunction]
#[pyo3(signature = (scene, base = None))]
pub(crate) fn sweep_scenes(scene: &str, base: Option<PathBuf>) -> PyResult<Vec<(String, String)>> {
    parse_sweep(scene, base)?
        .iter()
        .map(|p| {
            let values: serde_json::Map<String, serde_json::Value> = p
                .values
                .iter()
                .map(|(f, v)| {
                    Ok((f.clone(), serde_json::to_value(v).map_err(|e| PyValueError::new_err(e.to_string()))?))
                })
                .collect::<PyResult<_>>()?;
            Ok((serde_json::Value::Object(values).to_string(), p.scene.to_toml()))
        })
        .collect()
}

/// Runs every scene of a sweep through the run cache with `jobs` threads and returns their
/// table (`monolayer run --table`'s rows, with a provenance header) as CSV text.
#[pyfunction]
#[pyo3(signature = (scene, cache, jobs = 2, force = false, base = None))]
pub(crate) fn run_sweep(
    py: Python<'_>,
    scene: &str,
    cache: PathBuf,
    jobs: usize,
    force: bool,
    base: Option<PathBuf>,
) -> PyResult<String> {
    if jobs == 0 {
        return Err(PyValueError::new_err("jobs = 0: at least one thread runs the scenes (allowed: >= 1)"));
    }
    let points = parse_sweep(scene, base)?;
    let scenes: Vec<Scene> = points.iter().map(|p| p.scene.clone()).collect();
    let cache = monolayer::cache::RunCache::new(cache);
    cache.check_writable().map_err(py_err)?;
    let results = py.detach(|| cache.run_all(&scenes, jobs, force, &|_, _| {})).map_err(py_err)?;
    let keys: Vec<String> = scenes.iter().map(monolayer::cache::RunCache::key).collect();
    let prov = monolayer::provenance::Provenance::new(
        "python run_sweep",
        serde_json::json!({"scene": scene, "scenes": scenes.len()}),
    );
    let table = monolayer::scene::sweep::table_csv(&points, &keys, &results).map_err(|e| py_err(e.into()))?;
    Ok(prov.csv_header() + &table)
}

/// Writes `tissue` as VTK XML (.vtu) at `path`, with per-cell energies when `model` (3D) is given.
#[pyfunction]
#[pyo3(signature = (tissue, path, model = None, ascii = false))]
pub(crate) fn export_vtu(tissue: &PyTissue, path: PathBuf, model: Option<&PyModel>, ascii: bool) -> PyResult<()> {
    if path.extension().is_none_or(|e| e != "vtu") {
        return Err(PyValueError::new_err(format!("path {}: the file name must end in .vtu", path.display())));
    }
    monolayer::io_util::check_output_file("path", &path).map_err(py_err)?;
    let energies = match model {
        Some(m) => m.spec.cell_energies(&tissue.inner).map_err(state_err)?,
        None => None,
    };
    let params = model.map(|m| &m.spec);
    let prov = monolayer::provenance::Provenance::new(
        "python export_vtu",
        serde_json::json!({"model": params, "source": "python"}),
    )
    .to_json();
    let encoding = if ascii { monolayer::vtk::Encoding::Ascii } else { monolayer::vtk::Encoding::Binary };
    let doc = monolayer::vtk::vtu(&tissue.inner, energies.as_deref(), &prov, None, encoding);
    monolayer::io_util::write_atomic(&path, &doc).map_err(py_err)
}

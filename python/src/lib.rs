//! `monolayer._core`: the Python bindings of the `monolayer` engine.
//!
//! A thin layer: every number is computed by the Rust library, exactly as the CLI and the scenes
//! compute it. Arrays cross as numpy `float64` arrays (copied once each way); structured results
//! (shape summaries, run results, measurements) cross as the JSON the library already writes,
//! decoded by Python's `json` module, so that their fields are those of `docs/data.md`.
//! Long calls (disorder generation, relaxations, protocols, scenes) release the interpreter.
//! The Python package `monolayer` (python/monolayer/) wraps these calls with typed signatures;
//! their documentation is in its docstrings and in `docs/python.md`.

use monolayer::dynamics::Silent;
use monolayer::error::StateError;
use monolayer::scene::{ModelSpec, Procedure, Protocol, Scene, Stage};
use monolayer::terms::{Evaluation, Model};
use monolayer::{HoneycombSpec, Tissue};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::PathBuf;
use std::sync::Mutex;

/// Bad input (a field out of its range, a malformed file) becomes `ValueError`, naming the field;
/// anything else (a relaxation that blew up, an I/O failure) `RuntimeError`.
fn py_err(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    if e.chain().any(|c| c.is::<StateError>() || c.is::<serde_json::Error>() || c.is::<toml::de::Error>()) {
        PyValueError::new_err(message)
    } else {
        PyRuntimeError::new_err(message)
    }
}

fn state_err(e: StateError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A serialisable value as the Python object `json.loads` makes of it.
fn to_py<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A tissue: the periodic box, vertex columns (apical and basal points) and cells.
#[pyclass(name = "Tissue", module = "monolayer._core", from_py_object)]
#[derive(Clone)]
struct PyTissue {
    inner: Tissue,
}

#[pymethods]
impl PyTissue {
    /// A regular honeycomb of `nx × ny` cells at height `h0`, each coordinate perturbed uniformly
    /// by up to `jitter` (drawn with `seed`).
    #[staticmethod]
    #[pyo3(signature = (nx, ny, h0 = 1.5, jitter = 0.0, seed = 0))]
    fn honeycomb(nx: usize, ny: usize, h0: f64, jitter: f64, seed: u64) -> PyResult<Self> {
        let inner = monolayer::honeycomb(&HoneycombSpec { nx, ny, h0, jitter, seed }).map_err(state_err)?;
        Ok(Self { inner })
    }

    /// A disordered (or, at small `sigma`, ordered) tissue from line-tension noise with T1s
    /// (docs/model.md §4); returns the tissue and the generation's report.
    #[staticmethod]
    #[pyo3(signature = (nx, ny, sigma = 0.35, seed = 1, time = 1000.0, dt = 1e-3, h0 = 1.5, tau = 1.0, kv = 100.0))]
    #[allow(clippy::too_many_arguments)]
    fn disorder<'py>(
        py: Python<'py>,
        nx: usize,
        ny: usize,
        sigma: f64,
        seed: u64,
        time: f64,
        dt: f64,
        h0: f64,
        tau: f64,
        kv: f64,
    ) -> PyResult<(Self, Bound<'py, PyAny>)> {
        let spec = monolayer::protocols::DisorderSpec {
            sigma,
            time,
            dt,
            h0,
            tau,
            kv,
            ..monolayer::protocols::DisorderSpec::paper(nx, ny, seed)
        };
        let (inner, report) =
            py.detach(|| monolayer::protocols::generate_disorder(&spec, &mut Silent)).map_err(py_err)?;
        Ok((Self { inner }, to_py(py, &report)?))
    }

    /// Reads a state file (JSON, as `monolayer honeycomb`, `disorder` and `relax` write).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self { inner: monolayer::state::load_state(&path).map_err(py_err)? })
    }

    /// Writes the tissue as a state file (atomically); `provenance` is any JSON-serialisable
    /// object stored beside it.
    #[pyo3(signature = (path, provenance = None))]
    fn save(&self, path: PathBuf, provenance: Option<&str>) -> PyResult<()> {
        let prov = provenance
            .map(serde_json::from_str::<serde_json::Value>)
            .transpose()
            .map_err(|e| PyValueError::new_err(format!("provenance: {e}")))?;
        monolayer::io_util::check_output_file("path", &path).map_err(py_err)?;
        monolayer::state::save_state(&path, &self.inner, prov).map_err(py_err)
    }

    /// Number of cells.
    #[getter]
    fn n_cells(&self) -> usize {
        self.inner.n_cells()
    }

    /// Number of vertex columns (an apical and a basal point each).
    #[getter]
    fn n_columns(&self) -> usize {
        self.inner.n_columns()
    }

    /// Number of junctions (lateral faces).
    #[getter]
    fn n_junctions(&self) -> usize {
        self.inner.n_junctions()
    }

    /// The height h0 (apical layer at z = h0, basal at z = 0).
    #[getter]
    fn h0(&self) -> f64 {
        self.inner.h0()
    }

    /// The periodic box's sides (Lx, Ly).
    #[getter]
    fn box_size(&self) -> (f64, f64) {
        let b = self.inner.periodic_box();
        (b.lx, b.ly)
    }

    /// The vertex columns as an `(n_columns, 4)` array of (x_a, y_a, x_b, y_b), a copy.
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat = self.inner.columns().as_flattened();
        PyArray1::from_slice(py, flat).reshape([self.inner.n_columns(), 4])
    }

    /// Replaces the vertex columns (same shape as [`columns`]); the topology is kept, points
    /// are wrapped into the box.
    fn set_columns(&mut self, columns: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let n = self.inner.n_columns();
        if columns.shape() != [n, 4] {
            return Err(PyValueError::new_err(format!(
                "columns has shape {:?}, the tissue needs ({n}, 4)",
                columns.shape()
            )));
        }
        let view = columns.as_array();
        if view.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err("columns holds a non-finite coordinate (allowed: finite numbers)"));
        }
        for (c, row) in self.inner.columns_mut().iter_mut().zip(view.rows()) {
            *c = [row[0], row[1], row[2], row[3]];
        }
        self.inner.wrap();
        Ok(())
    }

    /// Each cell's vertex columns, in order around the cell, as a list of `uint32` arrays.
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.inner.cells().iter().map(|c| PyArray1::from_slice(py, c)))
    }

    /// Each junction's line tension γ (an `(n_junctions,)` array, a copy), or None if the tissue
    /// carries none; a model with `line_tension=True` adds `Σ γ (l_a + l_b)`.
    #[getter]
    fn junction_tensions<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.junction_tensions().map(|g| PyArray1::from_slice(py, g))
    }

    /// Sets one line tension γ per junction (in the order of `junction_lengths`), or None to
    /// drop them.
    #[setter]
    fn set_junction_tensions(&mut self, tensions: Option<PyReadonlyArray1<'_, f64>>) -> PyResult<()> {
        let g = match tensions {
            None => None,
            Some(a) => {
                let v = a.as_array().to_vec();
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(PyValueError::new_err(
                        "junction_tensions holds a non-finite value (allowed: finite numbers)",
                    ));
                }
                Some(v)
            }
        };
        let n = self.inner.n_junctions();
        self.inner.set_junction_tensions(g).map_err(|_| {
            PyValueError::new_err(format!("junction_tensions: the tissue has {n} junctions, one tension each"))
        })
    }

    /// Each junction's apical and basal edge lengths, an `(n_junctions, 2)` array.
    fn junction_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let lengths = monolayer::dynamics::junction_edge_lengths(&self.inner);
        PyArray1::from_slice(py, lengths.as_flattened()).reshape([lengths.len(), 2])
    }

    /// Per-cell geometry as a dict of arrays: sides, apical and basal perimeter and area,
    /// lateral area, volume, q_a, q_b (the reference formulas of `monolayer::geometry`).
    fn cell_geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let cells = monolayer::geometry::measure_all(&self.inner);
        let d = pyo3::types::PyDict::new(py);
        let col = |f: &dyn Fn(&monolayer::geometry::CellGeometry) -> f64| -> Vec<f64> { cells.iter().map(f).collect() };
        let sides: Vec<u32> = cells.iter().map(|c| c.sides as u32).collect();
        d.set_item("sides", PyArray1::from_slice(py, &sides))?;
        d.set_item("apical_perimeter", PyArray1::from_slice(py, &col(&|c| c.apical_perimeter)))?;
        d.set_item("basal_perimeter", PyArray1::from_slice(py, &col(&|c| c.basal_perimeter)))?;
        d.set_item("apical_area", PyArray1::from_slice(py, &col(&|c| c.apical_area)))?;
        d.set_item("basal_area", PyArray1::from_slice(py, &col(&|c| c.basal_area)))?;
        d.set_item("lateral_area", PyArray1::from_slice(py, &col(&|c| c.lateral_area)))?;
        d.set_item("volume", PyArray1::from_slice(py, &col(&|c| c.volume)))?;
        d.set_item("qa", PyArray1::from_slice(py, &col(&|c| c.apical_shape_index())))?;
        d.set_item("qb", PyArray1::from_slice(py, &col(&|c| c.basal_shape_index())))?;
        Ok(d)
    }

    /// The shape summary (mean ± sd of q_a, q_b and volume, ρ, side histogram) as a dict.
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &monolayer::observables::ShapeSummary::of(&self.inner))
    }

    /// The tissue in the state file's JSON form.
    fn to_json(&self) -> PyResult<String> {
        let file = monolayer::state::StateFile::from_tissue(&self.inner, None);
        serde_json::to_string(&file).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        let (lx, ly) = self.box_size();
        format!(
            "Tissue({} cells, {} columns, {} junctions, h0 = {}, box {lx:.6} × {ly:.6})",
            self.inner.n_cells(),
            self.inner.n_columns(),
            self.inner.n_junctions(),
            self.inner.h0()
        )
    }
}

/// A model: which energy terms act, with their parameters (a scene's `[model]` table).
#[pyclass(name = "Model", module = "monolayer._core")]
struct PyModel {
    spec: ModelSpec,
    /// The built terms for the last height evaluated, with their workspace, reused across calls
    /// (rebuilt when a tissue of another height comes).
    built: Mutex<Option<(f64, Model, Evaluation)>>,
}

impl PyModel {
    /// Evaluates `tissue` with the model built for its height, then hands the evaluation to `f`.
    fn with_evaluation<T>(&self, tissue: &Tissue, f: impl FnOnce(&Model, &Evaluation) -> T) -> PyResult<T> {
        let mut guard = self.built.lock().map_err(|_| PyRuntimeError::new_err("the model's workspace is poisoned"))?;
        self.spec.check_tissue(tissue).map_err(state_err)?;
        let h0 = tissue.h0();
        if guard.as_ref().is_none_or(|(h, _, _)| *h != h0) {
            let model = self.spec.build(h0).map_err(state_err)?;
            *guard = Some((h0, model, Evaluation::default()));
        }
        let (_, model, eval) = guard.as_mut().expect("built above");
        model.evaluate(tissue, eval);
        Ok(f(model, eval))
    }
}

impl PyModel {
    /// Evaluates `tissue`, writes the forces into a new `(n_columns, 4)` array and hands the
    /// evaluation to `f` as well.
    fn evaluate_into_array<'py, T>(
        &self,
        py: Python<'py>,
        tissue: &PyTissue,
        f: impl FnOnce(&Model, &Evaluation) -> T,
    ) -> PyResult<(T, Bound<'py, PyArray2<f64>>)> {
        let out = PyArray2::<f64>::zeros(py, [tissue.inner.n_columns(), 4], false);
        let value = {
            let mut rw = out.readwrite();
            let dst = rw.as_slice_mut().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            self.with_evaluation(&tissue.inner, |m, e| {
                for (d, g) in dst.iter_mut().zip(e.gradient.as_flattened()) {
                    *d = -g;
                }
                f(m, e)
            })?
        };
        Ok((value, out))
    }
}

#[pymethods]
impl PyModel {
    /// The 3D model (or, with `ape_2d`, the matched 2D APE model on the apical layer) at target
    /// shape index `qa0`, perimeter modulus `kp` and volume modulus `kv`; `small_angle` adds the
    /// auxiliary small-angle repulsion with its default parameters; `qa0_cells` (one value per
    /// cell) gives every cell its own target (a mixed tissue; 3D only); `line_tension` adds
    /// the tissue's junction tensions `Σ γ (l_a + l_b)`; `terms` enables optional terms by name
    /// with their parameters (`{"basal_perimeter": {"kpb": 10.0, "qb0": 3.8}}`, as a scene's
    /// `[model.terms]`; left-out parameters take their defaults).
    #[new]
    #[pyo3(signature = (qa0, kp = 10.0, kv = 100.0, ape_2d = false, small_angle = false, qa0_cells = None, line_tension = false, terms = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        qa0: f64,
        kp: f64,
        kv: f64,
        ape_2d: bool,
        small_angle: bool,
        qa0_cells: Option<PyReadonlyArray1<'_, f64>>,
        line_tension: bool,
        terms: Option<std::collections::BTreeMap<String, std::collections::BTreeMap<String, f64>>>,
    ) -> PyResult<Self> {
        let terms = monolayer::terms::catalog::with_defaults(terms.unwrap_or_default());
        let spec = ModelSpec {
            kp,
            kv,
            qa0,
            small_angle: small_angle.then(monolayer::scene::AngleSpec::default),
            ape_2d,
            qa0_cells: qa0_cells.map(|a| a.as_array().to_vec()),
            line_tension,
            terms,
        };
        // Every range a scene checks, before any work: a model at h0 = 1 builds iff the
        // parameters are valid (the height is checked with the tissue).
        spec.build(1.0).map_err(state_err)?;
        Ok(Self { spec, built: Mutex::new(None) })
    }

    /// Target apical shape index q_a0.
    #[getter]
    fn qa0(&self) -> f64 {
        self.spec.qa0
    }

    /// Apical perimeter modulus k_p.
    #[getter]
    fn kp(&self) -> f64 {
        self.spec.kp
    }

    /// Volume modulus k_V.
    #[getter]
    fn kv(&self) -> f64 {
        self.spec.kv
    }

    /// Whether this is the matched 2D APE model.
    #[getter]
    fn ape_2d(&self) -> bool {
        self.spec.ape_2d
    }

    /// Whether the small-angle repulsion acts.
    #[getter]
    fn small_angle(&self) -> bool {
        self.spec.small_angle.is_some()
    }

    /// Each cell's own target shape index, if the model has them.
    #[getter]
    fn qa0_cells<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.spec.qa0_cells.as_ref().map(|q| PyArray1::from_slice(py, q))
    }

    /// Whether the junctions' line tensions act.
    #[getter]
    fn line_tension(&self) -> bool {
        self.spec.line_tension
    }

    /// The optional terms enabled, each with every parameter (defaults filled in).
    #[getter]
    fn terms(&self) -> std::collections::BTreeMap<String, std::collections::BTreeMap<String, f64>> {
        self.spec.terms.clone()
    }

    /// The energy of every cell per component (3D model): a dict of `(n_cells,)` arrays that sum
    /// to the component energies (`lateral` half of each lateral face, `perimeter`, `volume`,
    /// `line_tension` half of each junction's; the small-angle term is not per cell).
    fn cell_energies<'py>(&self, py: Python<'py>, tissue: &PyTissue) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let energies = self.spec.cell_energies(&tissue.inner).map_err(state_err)?.ok_or_else(|| {
            PyValueError::new_err("cell_energies: the 2D APE model's energies are not split by cell here")
        })?;
        let d = pyo3::types::PyDict::new(py);
        for (name, w) in energies {
            d.set_item(name, PyArray1::from_slice(py, &w))?;
        }
        Ok(d)
    }

    /// The scene `[model]` table this model is, as JSON.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The names of the energy components the model reports, in order.
    fn components(&self, tissue: &PyTissue) -> PyResult<Vec<String>> {
        self.with_evaluation(&tissue.inner, |m, e| m.reported_energies(e).into_iter().map(|(k, _)| k).collect())
    }

    /// The reported energy w of the tissue (the small-angle guard excluded, docs/model.md §2).
    fn energy(&self, tissue: &PyTissue) -> PyResult<f64> {
        self.with_evaluation(&tissue.inner, |_, e| e.reported)
    }

    /// The reported energy per component, as a dict.
    fn energies(&self, tissue: &PyTissue) -> PyResult<Vec<(String, f64)>> {
        self.with_evaluation(&tissue.inner, |m, e| m.reported_energies(e))
    }

    /// The forces −∂w/∂(x_a, y_a, x_b, y_b) on every vertex column, an `(n_columns, 4)` array
    /// (the force of every acting term, the small-angle guard included).
    fn forces<'py>(&self, py: Python<'py>, tissue: &PyTissue) -> PyResult<Bound<'py, PyArray2<f64>>> {
        Ok(self.evaluate_into_array(py, tissue, |_, _| ())?.1)
    }

    /// Energy, energy per component and forces in one evaluation.
    #[allow(clippy::type_complexity)]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        tissue: &PyTissue,
    ) -> PyResult<(f64, Vec<(String, f64)>, Bound<'py, PyArray2<f64>>)> {
        let ((w, parts), forces) = self.evaluate_into_array(py, tissue, |m, e| (e.reported, m.reported_energies(e)))?;
        Ok((w, parts, forces))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(qa0={}, kp={}, kv={}, ape_2d={}, small_angle={})",
            self.spec.qa0,
            self.spec.kp,
            self.spec.kv,
            if self.spec.ape_2d { "True" } else { "False" },
            if self.spec.small_angle.is_some() { "True" } else { "False" }
        )
    }
}

/// Runs `stages` (a JSON list of scene stages) and then `protocol` (a JSON scene protocol, or
/// none) on a copy of `tissue` with `model`: the engine of every scene. Returns the final tissue,
/// the run's result (the fields of a cached run, docs/data.md) and, with `every` > 0, the time
/// series of its stages as CSV text (a row every `every` steps; `monolayer run --series`).
#[pyfunction]
#[pyo3(signature = (tissue, model, stages, protocol = None, seed = 0, every = 0))]
#[allow(clippy::type_complexity)]
fn run<'py>(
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
                procedure.run(start, &mut recorder).map(|r| (r, Some(recorder.to_csv())))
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
fn run_scene<'py>(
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
fn cached_run<'py>(py: Python<'py>, key: &str, cache: PathBuf) -> PyResult<(String, Bound<'py, PyAny>, PyTissue)> {
    let cache = monolayer::cache::RunCache::new(cache);
    let (scene, result) = cache.get_by_key(key).map_err(py_err)?;
    let end = result.state.clone().into_computed_tissue().map_err(state_err)?;
    Ok((scene.to_toml(), to_py(py, &result)?, PyTissue { inner: end }))
}

/// The cache key of a scene (TOML or JSON text): where `run_scene` stores it.
#[pyfunction]
#[pyo3(signature = (scene, base = None))]
fn scene_key(scene: &str, base: Option<PathBuf>) -> PyResult<String> {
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
fn sweep_scenes(scene: &str, base: Option<PathBuf>) -> PyResult<Vec<(String, String)>> {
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
fn run_sweep(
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
    Ok(prov.csv_header() + &monolayer::scene::sweep::table_csv(&points, &keys, &results))
}

/// Writes `tissue` as VTK XML (.vtu) at `path`, with per-cell energies when `model` (3D) is given.
#[pyfunction]
#[pyo3(signature = (tissue, path, model = None, ascii = false))]
fn export_vtu(tissue: &PyTissue, path: PathBuf, model: Option<&PyModel>, ascii: bool) -> PyResult<()> {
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

/// The engine's provenance: crate version, physics version and git revision it was built from.
#[pyfunction]
fn version() -> (String, u32, String) {
    let (crate_version, git) = monolayer::provenance::code_version();
    (crate_version.to_string(), monolayer::cache::PHYSICS_VERSION, git.to_string())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTissue>()?;
    m.add_class::<PyModel>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_scene, m)?)?;
    m.add_function(wrap_pyfunction!(cached_run, m)?)?;
    m.add_function(wrap_pyfunction!(scene_key, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(export_vtu, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}

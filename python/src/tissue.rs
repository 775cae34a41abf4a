//! `Tissue`: a state (box, columns, cells) and what can be measured on it.

use crate::{py_err, state_err, to_py};
use monolayer::dynamics::Silent;
use monolayer::{HoneycombSpec, Tissue};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::PathBuf;

/// A tissue: the periodic box, vertex columns (apical and basal points) and cells.
#[pyclass(name = "Tissue", module = "monolayer._core", from_py_object)]
#[derive(Clone)]
pub(crate) struct PyTissue {
    pub(crate) inner: Tissue,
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
        let lengths = monolayer::geometry::junction_edge_lengths(&self.inner);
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

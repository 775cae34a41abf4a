//! `Model`: the energy terms of a scene's `[model]` table, evaluated on tissues.

use crate::state_err;
use crate::tissue::PyTissue;
use monolayer::scene::ModelSpec;
use monolayer::terms::{Evaluation, Model};
use monolayer::Tissue;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::Mutex;

/// A model: which energy terms act, with their parameters (a scene's `[model]` table).
#[pyclass(name = "Model", module = "monolayer._core")]
pub(crate) struct PyModel {
    pub(crate) spec: ModelSpec,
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
        for (component, w) in energies {
            d.set_item(component.name(), PyArray1::from_slice(py, &w))?;
        }
        Ok(d)
    }

    /// The scene `[model]` table this model is, as JSON.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The names of the energy components the model reports, in order.
    fn components(&self, tissue: &PyTissue) -> PyResult<Vec<String>> {
        self.with_evaluation(&tissue.inner, |m, e| {
            m.reported_energies(e).components().map(|c| c.name().to_string()).collect()
        })
    }

    /// The reported energy w of the tissue (the small-angle guard excluded, docs/model.md §2).
    fn energy(&self, tissue: &PyTissue) -> PyResult<f64> {
        self.with_evaluation(&tissue.inner, |_, e| e.reported)
    }

    /// The reported energy per component, as a dict.
    fn energies(&self, tissue: &PyTissue) -> PyResult<Vec<(String, f64)>> {
        self.with_evaluation(&tissue.inner, |m, e| named(&m.reported_energies(e)))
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
        let ((w, parts), forces) =
            self.evaluate_into_array(py, tissue, |m, e| (e.reported, named(&m.reported_energies(e))))?;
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

/// Energies keyed by their components' names, as Python reads them.
fn named(energies: &monolayer::terms::Energies) -> Vec<(String, f64)> {
    energies.iter().map(|(c, e)| (c.name().to_string(), e)).collect()
}

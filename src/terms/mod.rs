//! Energy terms and the model that sums them.
//!
//! A [`Model`] is the list of terms a scene enables (HOOMD-style): a term that is not in the list
//! is never evaluated. Every term returns its own energy, so every evaluation reports energy per
//! term; a term may be excluded from the *reported* energy (the small-angle guard, docs/model.md §2) while
//! still acting in the dynamics.
//!
//! Gradients are exact and analytic; each term is checked against central finite differences in
//! `tests/suite/gradients.rs`.

mod apical_area;
mod apicobasal;
pub mod catalog;
mod lateral;
mod line_tension;
mod perimeter;
mod small_angle;
mod volume;
mod workspace;

pub use apical_area::ApicalAreaElasticity;
pub use apicobasal::ApicobasalKernel;
pub use lateral::LateralTension;
pub use line_tension::LineTension;
pub use perimeter::{ApicalPerimeterElasticity, BasalPerimeter, BasalPerimeterElasticity, CellPerimeterElasticity};
pub use small_angle::SmallAngleRepulsion;
pub use volume::VolumeElasticity;
pub use workspace::{jslot, CellRows, Element, JunctionBlock, Lane, Workspace};

use crate::geometry::CellGeometry;
use crate::simd_kernel;
use crate::state::{Tissue, LANES};
use std::fmt::Debug;

/// One component of the energy, as the paper names it; its [`Component::name`] is the key under
/// which outputs report it, and the name it is written and read as in every serialized result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    /// Lateral surface tension `Σ γ_l A_l` (the basal side's tension included, docs/model.md §2).
    Lateral,
    /// Apical perimeter elasticity `Σ k_p (p_a − p0)²`.
    Perimeter,
    /// Volume elasticity `Σ k_V (V − 1)²`.
    Volume,
    /// The auxiliary small-angle repulsion at sharp apical corners.
    SmallAngle,
    /// Apical area elasticity of the matched 2D APE model.
    Area,
    /// Junction line tension of the disorder protocol.
    LineTension,
    /// Basal perimeter elasticity `Σ k_pb (p_b − p_b0)²` (an optional term).
    BasalPerimeter,
}

impl Component {
    /// Every component, in declaration order.
    pub const ALL: [Component; 7] = [
        Component::Lateral,
        Component::Perimeter,
        Component::Volume,
        Component::SmallAngle,
        Component::Area,
        Component::LineTension,
        Component::BasalPerimeter,
    ];

    /// The key in outputs: `lateral`, `perimeter`, `volume`, `small_angle`, `area`,
    /// `line_tension`, `basal_perimeter`.
    pub fn name(self) -> &'static str {
        match self {
            Component::Lateral => "lateral",
            Component::Perimeter => "perimeter",
            Component::Volume => "volume",
            Component::SmallAngle => "small_angle",
            Component::Area => "area",
            Component::LineTension => "line_tension",
            Component::BasalPerimeter => "basal_perimeter",
        }
    }
}

impl std::fmt::Display for Component {
    /// Its [`Component::name`].
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// An energy split by component, in a model's order: what a run, a stage and a protocol report.
/// Written and read as a list of `[name, value]` pairs (`[["lateral", 1.2], …]`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(transparent)]
pub struct Energies(pub Vec<(Component, f64)>);

impl Energies {
    /// The energy of `component`, if the model has it.
    pub fn get(&self, component: Component) -> Option<f64> {
        self.0.iter().find(|(c, _)| *c == component).map(|(_, e)| *e)
    }

    /// The components, in order.
    pub fn components(&self) -> impl Iterator<Item = Component> + '_ {
        self.0.iter().map(|(c, _)| *c)
    }

    /// The energies, in order.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.0.iter().map(|(_, e)| *e)
    }

    /// `(component, energy)` pairs, in order.
    pub fn iter(&self) -> impl Iterator<Item = (Component, f64)> + '_ {
        self.0.iter().copied()
    }
}

/// One additive term of the energy `w`.
pub trait EnergyTerm: Debug + Send + Sync {
    /// The components the term's energy is reported as: one per component; a fused term
    /// reports several.
    fn components(&self) -> &'static [Component];

    /// Whether the term counts in the reported (physical) energy. Auxiliary terms that only guard
    /// the dynamics (the small-angle repulsion) return `false`.
    fn reported(&self) -> bool {
        true
    }

    /// The element the term acts on; the model calls the matching block method only.
    fn element(&self) -> Element;

    /// For junction terms: adds `∂w/∂` of the block's face corners to `grad` and returns the
    /// energy of each lane (padding lanes must give 0).
    fn junction_block(&self, block: &JunctionBlock, grad: &mut [Lane; 8]) -> Lane {
        let _ = (block, grad);
        [0.0; crate::state::LANES]
    }

    /// For cell terms: adds `∂w/∂` of the block's rows to `grad` and returns the energy of each
    /// lane (masked: padding lanes must give 0). `scratch` holds at least one row per side.
    fn cell_block(&self, cells: &CellRows, grad: &mut [[Lane; 4]], scratch: &mut [[Lane; 4]]) -> Lane {
        let _ = (cells, grad, scratch);
        [0.0; crate::state::LANES]
    }

    /// For cell terms: whether the term screens blocks with [`EnergyTerm::may_act`] (default
    /// `false`). When every cell term of a model does, the model gathers each block's apical rows
    /// first, and gathers, computes and scatters only the blocks some term may act on.
    fn screens_blocks(&self) -> bool {
        false
    }

    /// For cell terms that screen blocks: `false` only when the block certainly adds nothing (zero
    /// energy in every lane, zero gradient), judged from its apical rows `x_a, y_a` per lane
    /// (relative to each lane cell's first basal point, as in [`CellRows`]; padding lanes are
    /// zero). Skipping a block that would add only zeros leaves every bit of the result as it is,
    /// so the screen changes the cost only.
    fn may_act(&self, apical: &[[Lane; 2]]) -> bool {
        let _ = apical;
        true
    }

    /// For whole-tissue terms (fused kernels that organise their own passes): adds `∇w` to `grad`
    /// and writes the energy of each component into `energies` (one per [`EnergyTerm::components`]).
    fn tissue(&self, tissue: &Tissue, ws: &mut Workspace, grad: &mut [[f64; 4]], energies: &mut [f64]) {
        let _ = (tissue, ws, grad);
        energies.fill(0.0);
    }

    /// The term's energy in every cell, one list per component of [`EnergyTerm::components`]
    /// (in cell order; each sums to the component's energy), from the cells' reference geometry
    /// (`cells[c]` is cell c's, [`crate::geometry::measure_cell`]): what the VTK export and
    /// `monolayer export` write per cell. `None` for a term whose energy is not split by cell
    /// (the 2D model's terms).
    fn cell_energies(&self, tissue: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        let _ = (tissue, cells);
        None
    }
}

/// Parameters of the 3D apicobasal model, docs/model.md §2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MonolayerParams {
    /// Apical perimeter modulus `k_p` (default 10).
    pub kp: f64,
    /// Volume modulus `k_V` (default 100).
    pub kv: f64,
    /// Apical target shape index `q_a0`; the target perimeter is `p_a0 = q_a0 / sqrt(h0)`.
    pub qa0: f64,
}

/// The paper's apical perimeter modulus `k_p` (docs/model.md §2), the default everywhere.
pub const PAPER_KP: f64 = 10.0;

/// The paper's volume modulus `k_V` (docs/model.md §2), the default everywhere.
pub const PAPER_KV: f64 = 100.0;

impl Default for MonolayerParams {
    fn default() -> Self {
        Self { kp: PAPER_KP, kv: PAPER_KV, qa0: 3.0 }
    }
}

impl MonolayerParams {
    /// Target apical perimeter `p_a0 = q_a0 / sqrt(h0)`.
    pub fn target_perimeter(&self, h0: f64) -> f64 {
        self.qa0 / h0.sqrt()
    }

    /// Checks every parameter's range, naming the field: `k_p` and `k_V` in [0, [`MAX_MODULUS`]],
    /// `q_a0` in [0, [`MAX_QA0`]], so that every energy of a valid state is finite.
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        use crate::error::StateError::OutOfRange;
        for (field, value, max, allowed) in [
            ("kp", self.kp, MAX_MODULUS, MODULUS_ALLOWED),
            ("kv", self.kv, MAX_MODULUS, MODULUS_ALLOWED),
            ("qa0", self.qa0, MAX_QA0, SHAPE_ALLOWED),
        ] {
            if !(value.is_finite() && (0.0..=max).contains(&value)) {
                return Err(OutOfRange { field, value, allowed });
            }
        }
        Ok(())
    }
}

/// The largest modulus `k_p` or `k_V` a model accepts: 10⁴ times the paper's `k_V` = 100; a
/// stiffer term makes any explicit step that resolves the others unstable.
pub const MAX_MODULUS: f64 = 1e6;

/// A modulus's allowed range in words (0 to [`MAX_MODULUS`]), for messages.
pub const MODULUS_ALLOWED: &str = "a number from 0 to 1e6";

/// A target shape index's allowed range in words (0 to [`MAX_QA0`]), for messages.
pub const SHAPE_ALLOWED: &str = "a number from 0 to 100 (the regular hexagon's is 3.72)";

/// The largest target shape index `q_a0` a model accepts: a perimeter 100 times the square root of
/// the area (the regular hexagon's is 3.72, the paper's grid ends at 4.0).
pub const MAX_QA0: f64 = 100.0;

/// Parameters of the matched 2D APE model (docs/model.md §2, paper Eq. 3) on the apical layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApeParams {
    /// Perimeter modulus `k_p`.
    pub kp: f64,
    /// Target perimeter `p0' = p_a0 − h0/(4 k_p)`.
    pub p0: f64,
    /// Area modulus `k_a = k_V h0²`.
    pub ka: f64,
    /// Target area `a0 = 1/h0`.
    pub a0: f64,
}

impl ApeParams {
    /// The APE parameters that make a right-prism 3D tissue at height `h0` have energy
    /// `w_APE + C` (requires `k_p > 0`).
    pub fn matched(p: &MonolayerParams, h0: f64) -> Self {
        Self { kp: p.kp, p0: p.target_perimeter(h0) - h0 / (4.0 * p.kp), ka: p.kv * h0 * h0, a0: 1.0 / h0 }
    }

    /// The constant `C = N_c k_p (p_a0² − p0'²)` of paper Eq. 3.
    pub fn constant(p: &MonolayerParams, h0: f64, n_cells: usize) -> f64 {
        let pa0 = p.target_perimeter(h0);
        let p0 = Self::matched(p, h0).p0;
        n_cells as f64 * p.kp * (pa0 * pa0 - p0 * p0)
    }
}

/// Energy and gradient of one evaluation.
#[derive(Clone, Debug, Default)]
pub struct Evaluation {
    /// Energy of each term, in the model's order.
    pub term_energies: Vec<f64>,
    /// Sum of all terms (what the dynamics minimises).
    pub total: f64,
    /// Sum of the reported terms only.
    pub reported: f64,
    /// `∇w` in the layout of [`Tissue::columns`]; forces are `−gradient`.
    pub gradient: Vec<[f64; 4]>,
}

impl Evaluation {
    /// Largest in-plane force on any single point (apical or basal), `max_i |F_i|`.
    pub fn max_force(&self) -> f64 {
        max_point_norm(&self.gradient)
    }
}

simd_kernel! {
/// `max` over points of the Euclidean norm of their in-plane vectors (apical and basal separately).
pub fn max_point_norm(v: &[[f64; 4]]) -> f64 {
    // Lane-wise maxima (which the compiler vectorises; `f64::max` in one chain it cannot), then
    // their maximum: the maximum is exact, so the order does not matter. A NaN anywhere gives NaN.
    let mut m = [0.0f64; LANES];
    let mut nan = false;
    let mut take = |l: usize, g: &[f64; 4]| {
        let a = g[0] * g[0] + g[1] * g[1];
        let b = g[2] * g[2] + g[3] * g[3];
        let x = if a > b { a } else { b };
        nan |= a.is_nan() | b.is_nan();
        m[l] = if x > m[l] { x } else { m[l] };
    };
    let chunks = v.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            take(l, &c[l]);
        }
    }
    for (l, g) in rest.iter().enumerate() {
        take(l, g);
    }
    if nan {
        return f64::NAN;
    }
    m.iter().fold(0.0f64, |a, &b| a.max(b)).sqrt()
}
}

/// The energy of a simulation: a list of terms.
#[derive(Debug, Default)]
pub struct Model {
    terms: Vec<Box<dyn EnergyTerm>>,
    /// Index of each term's first component in the energy list.
    offsets: Vec<usize>,
    components: Vec<Component>,
    junction_terms: Vec<usize>,
    cell_terms: Vec<usize>,
    /// Whether every cell term screens blocks ([`EnergyTerm::screens_blocks`]).
    cells_screened: bool,
    tissue_terms: Vec<usize>,
    ws: Workspace,
    acc: Vec<Lane>,
}

impl Model {
    /// A model with no terms.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a term.
    pub fn with(mut self, term: impl EnergyTerm + 'static) -> Self {
        self.push(Box::new(term));
        self
    }

    /// Adds a boxed term.
    pub fn push(&mut self, term: Box<dyn EnergyTerm>) {
        let i = self.terms.len();
        match term.element() {
            Element::Junction => self.junction_terms.push(i),
            Element::Cell => {
                self.cells_screened = term.screens_blocks() && (self.cell_terms.is_empty() || self.cells_screened);
                self.cell_terms.push(i);
            }
            Element::Tissue => self.tissue_terms.push(i),
        }
        let parts = term.components();
        assert!(
            matches!(term.element(), Element::Tissue) || parts.len() == 1,
            "block terms report exactly one component"
        );
        self.offsets.push(self.components.len());
        self.components.extend_from_slice(parts);
        self.terms.push(term);
    }

    /// Removes the last term added (a stage's own term, such as a noisy stage's line tensions)
    /// and returns it.
    pub fn pop(&mut self) -> Option<Box<dyn EnergyTerm>> {
        let term = self.terms.pop()?;
        let i = self.terms.len();
        for list in [&mut self.junction_terms, &mut self.cell_terms, &mut self.tissue_terms] {
            list.retain(|&k| k != i);
        }
        self.cells_screened =
            !self.cell_terms.is_empty() && self.cell_terms.iter().all(|&k| self.terms[k].screens_blocks());
        let offset = self.offsets.pop().expect("one offset per term");
        self.components.truncate(offset);
        Some(term)
    }

    /// The 3D model of docs/model.md §2: lateral tension, apical perimeter elasticity and volume
    /// elasticity, as the fused [`ApicobasalKernel`]. A term whose modulus is zero is left out
    /// (and so costs nothing): the model then falls back to the separate terms.
    pub fn monolayer(p: &MonolayerParams, h0: f64) -> Self {
        if p.kp > 0.0 && p.kv > 0.0 {
            return Self::new().with(ApicobasalKernel {
                lateral: LateralTension::default(),
                perimeter: ApicalPerimeterElasticity { kp: p.kp, p0: p.target_perimeter(h0) },
                volume: VolumeElasticity { kv: p.kv, v0: 1.0 },
            });
        }
        Self::separate(p, h0)
    }

    /// The 3D model as three separate terms (the reference the fused kernel is tested against).
    pub fn separate(p: &MonolayerParams, h0: f64) -> Self {
        let mut m = Self::new().with(LateralTension::default());
        if p.kp > 0.0 {
            m = m.with(ApicalPerimeterElasticity { kp: p.kp, p0: p.target_perimeter(h0) });
        }
        if p.kv > 0.0 {
            m = m.with(VolumeElasticity { kv: p.kv, v0: 1.0 });
        }
        m
    }

    /// The matched 2D APE model on the apical layer (basal points feel no force).
    pub fn ape_2d(p: &ApeParams) -> Self {
        Self::new()
            .with(ApicalPerimeterElasticity { kp: p.kp, p0: p.p0 })
            .with(ApicalAreaElasticity { ka: p.ka, a0: p.a0 })
    }

    /// The terms, in evaluation order.
    pub fn terms(&self) -> &[Box<dyn EnergyTerm>] {
        &self.terms
    }

    /// Names of the energy components, in the order of [`Evaluation::term_energies`].
    pub fn term_names(&self) -> Vec<&'static str> {
        self.components.iter().map(|c| c.name()).collect()
    }

    /// The energy components, in the order of [`Evaluation::term_energies`].
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// Energy of every component of the reported terms (auxiliary terms such as the small-angle
    /// guard left out), in the model's order.
    pub fn reported_energies(&self, eval: &Evaluation) -> Energies {
        let mut out = Vec::new();
        for (ti, term) in self.terms.iter().enumerate().filter(|(_, t)| t.reported()) {
            let o = self.offsets[ti];
            for (k, c) in term.components().iter().enumerate() {
                out.push((*c, eval.term_energies[o + k]));
            }
        }
        Energies(out)
    }

    /// The energy of every cell per component of the reported terms, in the model's order (each
    /// list in cell order, summing to the component's energy; [`EnergyTerm::cell_energies`]), or
    /// `None` if a reported term's energy is not split by cell.
    pub fn cell_energies(&self, tissue: &Tissue) -> Option<Vec<(Component, Vec<f64>)>> {
        let cells: Vec<CellGeometry> =
            (0..tissue.n_cells()).map(|c| crate::geometry::measure_cell(tissue, c)).collect();
        let mut out = Vec::new();
        for term in self.terms.iter().filter(|t| t.reported()) {
            let per_cell = term.cell_energies(tissue, &cells)?;
            out.extend(term.components().iter().copied().zip(per_cell));
        }
        Some(out)
    }

    /// Energy of every component, auxiliary terms included, in the model's order.
    pub fn energies(&self, eval: &Evaluation) -> Energies {
        Energies(self.components.iter().copied().zip(eval.term_energies.iter().copied()).collect())
    }

    /// Energy of a component in an evaluation, or 0 if the model does not contain it.
    pub fn term_energy(&self, eval: &Evaluation, component: Component) -> f64 {
        self.components.iter().zip(&eval.term_energies).filter(|(c, _)| **c == component).map(|(_, e)| e).sum()
    }

    /// Evaluates energy and gradient into `out` (buffers are reused).
    ///
    /// Junction blocks, then cell blocks, each gathered once for all terms acting on it; per-lane
    /// energies are accumulated per term and summed in a fixed order, so the result has the same
    /// bits on every run.
    pub fn evaluate(&mut self, tissue: &Tissue, out: &mut Evaluation) {
        let n = tissue.n_columns();
        out.gradient.clear();
        out.gradient.resize(n, [0.0; 4]);
        self.acc.clear();
        self.acc.resize(self.components.len(), [0.0; LANES]);
        let topo = tissue.topology();
        let h0 = tissue.h0();
        if !self.junction_terms.is_empty() {
            for (index, js) in topo.junctions.chunks(LANES).enumerate() {
                let mut pos = [[0.0; LANES]; 8];
                workspace::gather_junctions(tissue, js, &mut pos);
                let mut g = [[0.0; LANES]; 8];
                let block = JunctionBlock { index, len: js.len(), pos: &pos, h0, tissue };
                for &ti in &self.junction_terms {
                    let e = self.terms[ti].junction_block(&block, &mut g);
                    add_lanes(&mut self.acc[self.offsets[ti]], &e);
                }
                workspace::scatter_junctions(js, &g, &mut out.gradient);
            }
        }
        if !self.cell_terms.is_empty() {
            for block in &topo.cell_blocks {
                if self.cells_screened {
                    let apical = self.ws.gather_apical(tissue, block);
                    if !self.cell_terms.iter().any(|&ti| self.terms[ti].may_act(apical)) {
                        continue;
                    }
                }
                let (mask, ws) = self.ws.gather_cells(tissue, block);
                let (rows, grad, scratch) = ws.cell_buffers();
                let cells = CellRows { pos: rows, mask: &mask, h0, block };
                for &ti in &self.cell_terms {
                    let e = self.terms[ti].cell_block(&cells, grad, scratch);
                    add_lanes(&mut self.acc[self.offsets[ti]], &e);
                }
                self.ws.scatter_cells(tissue, block, &mut out.gradient);
            }
        }
        out.term_energies.clear();
        out.term_energies.extend(self.acc.iter().map(workspace::lane_total));
        for &ti in &self.tissue_terms {
            let (o, k) = (self.offsets[ti], self.terms[ti].components().len());
            self.terms[ti].tissue(tissue, &mut self.ws, &mut out.gradient, &mut out.term_energies[o..o + k]);
        }
        out.total = 0.0;
        out.reported = 0.0;
        for (ti, term) in self.terms.iter().enumerate() {
            let (o, k) = (self.offsets[ti], term.components().len());
            for e in &out.term_energies[o..o + k] {
                out.total += e;
                if term.reported() {
                    out.reported += e;
                }
            }
        }
    }

    /// A fresh evaluation.
    pub fn evaluation(&mut self, tissue: &Tissue) -> Evaluation {
        let mut e = Evaluation::default();
        self.evaluate(tissue, &mut e);
        e
    }
}

#[inline]
fn add_lanes(acc: &mut Lane, e: &Lane) {
    for l in 0..LANES {
        acc[l] += e[l];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A component is written and read as its output name, so that energies serialize as the
    /// `[name, value]` pairs every stored result holds.
    #[test]
    fn components_serialize_as_their_names() {
        for c in Component::ALL {
            assert_eq!(serde_json::to_string(&c).unwrap(), format!("\"{}\"", c.name()));
            assert_eq!(c.to_string(), c.name());
        }
        let e = Energies(vec![(Component::Lateral, 1.5), (Component::Volume, 0.25)]);
        let text = serde_json::to_string(&e).unwrap();
        assert_eq!(text, r#"[["lateral",1.5],["volume",0.25]]"#);
        let named: Vec<(String, f64)> = serde_json::from_str(&text).unwrap();
        assert_eq!(named, vec![("lateral".to_string(), 1.5), ("volume".to_string(), 0.25)]);
        assert_eq!(serde_json::from_str::<Energies>(&text).unwrap(), e);
        assert_eq!(e.get(Component::Volume), Some(0.25));
        assert_eq!(e.get(Component::Perimeter), None);
        assert!(serde_json::from_str::<Energies>(r#"[["elastic",1.0]]"#).is_err());
    }
}

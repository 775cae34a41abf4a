//! Perimeter elasticity: apical `w_p = Σ_cells k_p (p_a − p_a0)²` (the model's actomyosin term)
//! and the optional basal one `Σ_cells k_pb (p_b − p_b0)²`, on one kernel.

use super::catalog::{DescribedTerm, Parameter, Values};
use super::{CellRows, Component, Element, EnergyTerm, Lane};
use crate::geometry::CellGeometry;
use crate::simd_kernel;
use crate::state::{Tissue, LANES};

/// The rows of a cell block a perimeter is measured on: `x, y` of the apical ring (0, 1) or of
/// the basal ring (2, 3).
const APICAL: usize = 0;
const BASAL: usize = 2;

/// Apical perimeter elasticity (docs/model.md §2), the actomyosin term.
///
/// ```text
/// w_p = Σ_cells k_p (p_a − p_0)²,   p_a = Σ_k |a_{k+1} − a_k|,   ∂p_a/∂a_k = e_{k−1} − e_k
/// ```
///
/// with `e_k` the unit vector of apical edge `k → k+1`. Evaluated on cell blocks, eight cells of
/// equal side count at a time. The 2D APE model uses the same term with target `p0'`
/// (see [`crate::terms::ApeParams`]).
///
/// ```
/// use monolayer::{honeycomb, HoneycombSpec, terms::{ApicalPerimeterElasticity, Model}};
/// let t = honeycomb(&HoneycombSpec::regular(4, 4, 1.5)).unwrap();
/// let l0 = monolayer::hexagon_edge(1.5);
/// let e = Model::new().with(ApicalPerimeterElasticity { kp: 10.0, p0: 6.0 * l0 + 0.1 }).evaluation(&t);
/// assert!((e.total - 16.0 * 10.0 * 0.01).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApicalPerimeterElasticity {
    /// Modulus `k_p`.
    pub kp: f64,
    /// Target perimeter `p_0`.
    pub p0: f64,
}

impl EnergyTerm for ApicalPerimeterElasticity {
    fn components(&self) -> &'static [Component] {
        &[Component::Perimeter]
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], scratch: &mut [[Lane; 4]]) -> Lane {
        perimeter_block(c.pos, c.mask, grad, scratch, APICAL, self.kp, &[self.p0; LANES])
    }

    fn cell_energies(&self, _: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        Some(vec![cells.iter().map(|g| self.kp * (g.apical_perimeter - self.p0).powi(2)).collect()])
    }
}

/// Apical perimeter elasticity with a target perimeter of each cell's own (a mixed tissue: each
/// cell's `q_a0`), `w_p = Σ_c k_p (p_a,c − p_0,c)²`; the same kernel as
/// [`ApicalPerimeterElasticity`], which it equals bit for bit when every target is the same.
#[derive(Clone, Debug, PartialEq)]
pub struct CellPerimeterElasticity {
    /// Modulus `k_p`.
    pub kp: f64,
    /// Target perimeter of every cell, by its index in the tissue (T1s keep cell indices).
    pub p0: Vec<f64>,
}

impl EnergyTerm for CellPerimeterElasticity {
    fn components(&self) -> &'static [Component] {
        &[Component::Perimeter]
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], scratch: &mut [[Lane; 4]]) -> Lane {
        // Padding lanes (masked out) take 0; a cell beyond the list (refused before a run) NaN.
        let p0: Lane = std::array::from_fn(|l| match c.block.cells[l] {
            u32::MAX => 0.0,
            cell => self.p0.get(cell as usize).copied().unwrap_or(f64::NAN),
        });
        perimeter_block(c.pos, c.mask, grad, scratch, APICAL, self.kp, &p0)
    }

    fn cell_energies(&self, _: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        let p0 = |c: usize| self.p0.get(c).copied().unwrap_or(f64::NAN);
        Some(vec![cells.iter().enumerate().map(|(c, g)| self.kp * (g.apical_perimeter - p0(c)).powi(2)).collect()])
    }
}

/// Basal perimeter elasticity `w_pb = Σ_cells k_pb (p_b − p_b0)²`: the basal ring's own
/// contractility, which the paper's model leaves to the lateral tension (an optional term,
/// `[model.terms.basal_perimeter]`, off unless a scene enables it). The same kernel as
/// [`ApicalPerimeterElasticity`] on the basal rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BasalPerimeterElasticity {
    /// Modulus `k_pb`.
    pub kpb: f64,
    /// Target basal perimeter `p_b0`.
    pub p0: f64,
}

impl EnergyTerm for BasalPerimeterElasticity {
    fn components(&self) -> &'static [Component] {
        &[Component::BasalPerimeter]
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], scratch: &mut [[Lane; 4]]) -> Lane {
        perimeter_block(c.pos, c.mask, grad, scratch, BASAL, self.kpb, &[self.p0; LANES])
    }

    fn cell_energies(&self, _: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        Some(vec![cells.iter().map(|g| self.kpb * (g.basal_perimeter - self.p0).powi(2)).collect()])
    }
}

/// [`BasalPerimeterElasticity`] as a scene enables it: modulus `kpb` and target basal shape
/// index `qb0`, the target perimeter `p_b0 = q_b0 / sqrt(h0)` (a right prism's basal area is
/// `1/h0`, as its apical one).
#[derive(Clone, Copy, Debug)]
pub struct BasalPerimeter;

impl BasalPerimeter {
    fn target(values: &Values, h0: f64) -> f64 {
        values.get("qb0") / h0.sqrt()
    }
}

impl DescribedTerm for BasalPerimeter {
    fn meaning(&self) -> &'static str {
        "Basal perimeter elasticity `w_pb = Σ_cells k_pb (p_b − p_b0)²` with `p_b0 = q_b0 / sqrt(h0)`: \
         a contractile basal ring of its own, beside the lateral tension that the paper's model \
         gives the basal side."
    }

    fn component(&self) -> Component {
        Component::BasalPerimeter
    }

    fn parameters(&self) -> &'static [Parameter] {
        &[
            Parameter {
                name: "kpb",
                meaning: "basal perimeter modulus k_pb (the paper's apical k_p by default)",
                unit: "energy",
                default: Some(super::PAPER_KP),
                min: 0.0,
                max: super::MAX_MODULUS,
                allowed: super::MODULUS_ALLOWED,
            },
            Parameter {
                name: "qb0",
                meaning: "target basal shape index q_b0",
                unit: "dimensionless",
                default: None,
                min: 0.0,
                max: super::MAX_QA0,
                allowed: super::SHAPE_ALLOWED,
            },
        ]
    }

    fn build(&self, values: &Values, h0: f64) -> Box<dyn EnergyTerm> {
        Box::new(BasalPerimeterElasticity { kpb: values.get("kpb"), p0: Self::target(values, h0) })
    }
}

simd_kernel! {
    /// Perimeter energy and gradient of one cell block, of the ring in rows `x = layer`,
    /// `y = layer + 1`; `unit` receives the edge unit vectors.
    fn perimeter_block(pos: &[[Lane; 4]], mask: &Lane, grad: &mut [[Lane; 4]], unit: &mut [[Lane; 4]], layer: usize, kp: f64, p0: &Lane) -> Lane {
        // At most 2, so that the row indices are in bounds without a check in the loops.
        let x = layer.min(BASAL);
        let y = x + 1;
        let n = pos.len();
        let (grad, unit) = (&mut grad[..n], &mut unit[..n]);
        let mut p: Lane = [0.0; LANES];
        for k in 0..n {
            let kn = if k + 1 == n { 0 } else { k + 1 };
            for l in 0..LANES {
                let dx = pos[kn][x][l] - pos[k][x][l];
                let dy = pos[kn][y][l] - pos[k][y][l];
                let len = (dx * dx + dy * dy).sqrt();
                let inv = 1.0 / len.max(f64::MIN_POSITIVE);
                unit[k][0][l] = dx * inv;
                unit[k][1][l] = dy * inv;
                p[l] += len;
            }
        }
        let mut energy = [0.0; LANES];
        let mut f: Lane = [0.0; LANES];
        for l in 0..LANES {
            let d = p[l] - p0[l];
            energy[l] = mask[l] * kp * d * d;
            f[l] = 2.0 * kp * d;
        }
        for k in 0..n {
            let kp = if k == 0 { n - 1 } else { k - 1 };
            for l in 0..LANES {
                grad[k][x][l] += f[l] * (unit[kp][0][l] - unit[k][0][l]);
                grad[k][y][l] += f[l] * (unit[kp][1][l] - unit[k][1][l]);
            }
        }
        energy
    }
}

#[cfg(test)]
mod cell_target_tests {
    use super::*;
    use crate::terms::Model;
    use crate::{honeycomb, HoneycombSpec};

    /// The same target for every cell is the scalar term, bit for bit; a cell's own target moves
    /// only that cell's energy.
    #[test]
    fn per_cell_targets_reduce_to_the_scalar_term() {
        let t = honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 2 }).unwrap();
        let scalar = Model::new().with(ApicalPerimeterElasticity { kp: 10.0, p0: 3.1 }).evaluation(&t);
        let mut p0 = vec![3.1; t.n_cells()];
        let cells = Model::new().with(CellPerimeterElasticity { kp: 10.0, p0: p0.clone() }).evaluation(&t);
        assert_eq!(scalar.total.to_bits(), cells.total.to_bits());
        assert_eq!(scalar.gradient, cells.gradient);
        p0[5] = 3.3;
        let moved = Model::new().with(CellPerimeterElasticity { kp: 10.0, p0 }).evaluation(&t);
        let p5 = crate::geometry::measure_cell(&t, 5).apical_perimeter;
        let expected = cells.total - 10.0 * (p5 - 3.1).powi(2) + 10.0 * (p5 - 3.3).powi(2);
        assert!((moved.total - expected).abs() < 1e-12, "{} vs {expected}", moved.total);
    }
}

//! Apical area elasticity: `w_a = Σ_cells k_a (a_a − a0)²` (the 2D APE model's area term).

use super::{CellRows, Component, Element, EnergyTerm, Lane};
use crate::simd_kernel;
use crate::state::LANES;

/// Area elasticity of the apical polygons, used by the matched 2D APE model (docs/model.md §2).
///
/// ```text
/// w_a = Σ_cells k_a (a − a0)²,   a = ½ Σ_k a_k × a_{k+1},   ∂a/∂a_k = ½ (a_{k+1} − a_{k−1})^⊥
/// ```
///
/// ```
/// use monolayer::{honeycomb, HoneycombSpec, terms::{ApicalAreaElasticity, Model}};
/// let t = honeycomb(&HoneycombSpec::regular(4, 4, 2.0)).unwrap();
/// let e = Model::new().with(ApicalAreaElasticity { ka: 400.0, a0: 0.4 }).evaluation(&t);
/// assert!((e.total - 16.0 * 400.0 * 0.01).abs() < 1e-9); // every area is 1/h0 = 0.5
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApicalAreaElasticity {
    /// Modulus `k_a`.
    pub ka: f64,
    /// Target area `a0`.
    pub a0: f64,
}

impl EnergyTerm for ApicalAreaElasticity {
    fn components(&self) -> &'static [Component] {
        &[Component::Area]
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], _: &mut [[Lane; 4]]) -> Lane {
        area_block(c.pos, c.mask, grad, self.ka, self.a0)
    }
}

simd_kernel! {
    /// Apical area energy and gradient of one cell block.
    fn area_block(pos: &[[Lane; 4]], mask: &Lane, grad: &mut [[Lane; 4]], ka: f64, a0: f64) -> Lane {
        let n = pos.len();
        let grad = &mut grad[..n];
        let mut twice: Lane = [0.0; LANES];
        for k in 0..n {
            let (p, q) = (&pos[k], &pos[if k + 1 == n { 0 } else { k + 1 }]);
            for l in 0..LANES {
                twice[l] += p[0][l] * q[1][l] - p[1][l] * q[0][l];
            }
        }
        let mut energy = [0.0; LANES];
        let mut f: Lane = [0.0; LANES];
        for l in 0..LANES {
            let d = 0.5 * twice[l] - a0;
            energy[l] = mask[l] * ka * d * d;
            f[l] = ka * d; // 2 k_a d · ½
        }
        for k in 0..n {
            let prev = &pos[if k == 0 { n - 1 } else { k - 1 }];
            let next = &pos[if k + 1 == n { 0 } else { k + 1 }];
            for l in 0..LANES {
                grad[k][0][l] += f[l] * (next[1][l] - prev[1][l]);
                grad[k][1][l] += f[l] * (prev[0][l] - next[0][l]);
            }
        }
        energy
    }
}

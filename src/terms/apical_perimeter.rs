//! Apical perimeter elasticity: `w_p = Σ_cells k_p (p_a − p_a0)²`.

use super::{CellRows, Component, Element, EnergyTerm, Lane};
use crate::simd_kernel;
use crate::state::LANES;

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
        perimeter_block(c.pos, c.mask, grad, scratch, self.kp, self.p0)
    }
}

simd_kernel! {
    /// Perimeter energy and gradient of one cell block; `unit` receives the edge unit vectors.
    fn perimeter_block(pos: &[[Lane; 4]], mask: &Lane, grad: &mut [[Lane; 4]], unit: &mut [[Lane; 4]], kp: f64, p0: f64) -> Lane {
        let n = pos.len();
        let (grad, unit) = (&mut grad[..n], &mut unit[..n]);
        let mut p: Lane = [0.0; LANES];
        for k in 0..n {
            let kn = if k + 1 == n { 0 } else { k + 1 };
            for l in 0..LANES {
                let dx = pos[kn][0][l] - pos[k][0][l];
                let dy = pos[kn][1][l] - pos[k][1][l];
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
            let d = p[l] - p0;
            energy[l] = mask[l] * kp * d * d;
            f[l] = 2.0 * kp * d;
        }
        for k in 0..n {
            let kp = if k == 0 { n - 1 } else { k - 1 };
            for l in 0..LANES {
                grad[k][0][l] += f[l] * (unit[kp][0][l] - unit[k][0][l]);
                grad[k][1][l] += f[l] * (unit[kp][1][l] - unit[k][1][l]);
            }
        }
        energy
    }
}

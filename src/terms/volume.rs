//! Volume elasticity: `w_v = Σ_cells k_V (v − v0)²`.

use super::{CellRows, Component, Element, EnergyTerm, Lane};
use crate::geometry::CellGeometry;
use crate::simd_kernel;
use crate::state::{Tissue, LANES};

/// Volume elasticity (docs/model.md §2), near-incompressibility of the cells.
///
/// Because every vertex lies on one of the two planes, the face-centre triangulation encloses the
/// prismatoid volume (docs/model.md §1), which in 2D cross products reads
///
/// ```text
/// v = (h0/6) Σ_k ( a_k × m_{k+1} + b_k × n_{k+1} ),   m = a + ½ b,   n = b + ½ a
/// ```
///
/// so `∂v/∂a_k = (h0/6)·(m_{k+1} − m_{k−1})^⊥` and `∂v/∂b_k = (h0/6)·(n_{k+1} − n_{k−1})^⊥` with
/// `(x, y)^⊥ = (y, −x)`. Coordinates are relative to each cell's first basal point.
///
/// ```
/// use monolayer::{honeycomb, HoneycombSpec, terms::{VolumeElasticity, Model}};
/// let t = honeycomb(&HoneycombSpec::regular(4, 4, 1.5)).unwrap();
/// let e = Model::new().with(VolumeElasticity { kv: 100.0, v0: 0.9 }).evaluation(&t);
/// assert!((e.total - 16.0 * 100.0 * 0.01).abs() < 1e-10); // every volume is 1
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeElasticity {
    /// Modulus `k_V`.
    pub kv: f64,
    /// Target volume (1 in the model's units).
    pub v0: f64,
}

impl EnergyTerm for VolumeElasticity {
    fn components(&self) -> &'static [Component] {
        &[Component::Volume]
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], _: &mut [[Lane; 4]]) -> Lane {
        volume_block(c.pos, c.mask, grad, c.h0 / 6.0, self.kv, self.v0)
    }

    fn cell_energies(&self, _: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        Some(vec![cells.iter().map(|g| self.kv * (g.volume - self.v0).powi(2)).collect()])
    }
}

simd_kernel! {
    /// Volume energy and gradient of one cell block.
    fn volume_block(pos: &[[Lane; 4]], mask: &Lane, grad: &mut [[Lane; 4]], h6: f64, kv: f64, v0: f64) -> Lane {
        let n = pos.len();
        let grad = &mut grad[..n];
        let mut twice6: Lane = [0.0; LANES];
        for k in 0..n {
            let (p, q) = (&pos[k], &pos[if k + 1 == n { 0 } else { k + 1 }]);
            for l in 0..LANES {
                let (mx, my) = (q[0][l] + 0.5 * q[2][l], q[1][l] + 0.5 * q[3][l]);
                let (nx, ny) = (q[2][l] + 0.5 * q[0][l], q[3][l] + 0.5 * q[1][l]);
                twice6[l] += (p[0][l] * my - p[1][l] * mx) + (p[2][l] * ny - p[3][l] * nx);
            }
        }
        let mut energy = [0.0; LANES];
        let mut f: Lane = [0.0; LANES];
        for l in 0..LANES {
            let d = h6 * twice6[l] - v0;
            energy[l] = mask[l] * kv * d * d;
            f[l] = 2.0 * kv * d * h6;
        }
        for k in 0..n {
            let prev = &pos[if k == 0 { n - 1 } else { k - 1 }];
            let next = &pos[if k + 1 == n { 0 } else { k + 1 }];
            for l in 0..LANES {
                let dax = next[0][l] - prev[0][l];
                let day = next[1][l] - prev[1][l];
                let dbx = next[2][l] - prev[2][l];
                let dby = next[3][l] - prev[3][l];
                // m_{k+1} − m_{k−1} and n_{k+1} − n_{k−1}, rotated by −90°.
                grad[k][0][l] += f[l] * (day + 0.5 * dby);
                grad[k][1][l] -= f[l] * (dax + 0.5 * dbx);
                grad[k][2][l] += f[l] * (dby + 0.5 * day);
                grad[k][3][l] -= f[l] * (dbx + 0.5 * dax);
            }
        }
        energy
    }
}

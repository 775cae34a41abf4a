//! Fluctuating line tension: `w_l = Σ_junctions γ_k (l_a + l_b)`.

use super::jslot::*;
use super::{Component, Element, EnergyTerm, JunctionBlock, Lane};
use crate::geometry::CellGeometry;
use crate::simd_kernel;
use crate::state::{Tissue, LANES};

/// Line tension on apical and basal edges with one tension `γ_k` per junction (docs/model.md §2), the
/// driving term of disorder generation. The tensions are tissue state
/// ([`Tissue::junction_tensions`](crate::Tissue::junction_tensions)) so that they follow junctions through T1 transitions and are
/// saved with the state; their Ornstein–Uhlenbeck dynamics lives in [`crate::dynamics`]. A tissue
/// without tensions contributes nothing.
///
/// ```text
/// w_l = Σ_k γ_k ( |a_j − a_i| + |b_j − b_i| )
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineTension;

impl EnergyTerm for LineTension {
    fn components(&self) -> &'static [Component] {
        &[Component::LineTension]
    }

    fn element(&self) -> Element {
        Element::Junction
    }

    fn junction_block(&self, b: &JunctionBlock, grad: &mut [Lane; 8]) -> Lane {
        let Some(gamma) = b.tissue.junction_tensions() else { return [0.0; LANES] };
        let mut gl = [0.0; LANES];
        let start = b.index * LANES;
        gl[..b.len].copy_from_slice(&gamma[start..start + b.len]);
        tension_block(b.pos, &gl, grad)
    }

    /// Half of each of the cell's junctions' `γ (l_a + l_b)` (a junction borders two cells);
    /// zero without tensions.
    fn cell_energies(&self, tissue: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        let mut w = vec![0.0; cells.len()];
        if let Some(gamma) = tissue.junction_tensions() {
            let lengths = crate::geometry::junction_edge_lengths(tissue);
            for ((j, g), [la, lb]) in tissue.topology().junctions.iter().zip(gamma).zip(lengths) {
                for c in j.cells {
                    w[c as usize] += 0.5 * g * (la + lb);
                }
            }
        }
        Some(vec![w])
    }
}

simd_kernel! {
    /// Apical and basal edge lengths weighted by `γ`, and their gradients.
    fn tension_block(p: &[Lane; 8], gamma: &Lane, g: &mut [Lane; 8]) -> Lane {
        let mut energy = [0.0; LANES];
        for l in 0..LANES {
            let (ax, ay) = (p[QAX][l] - p[PAX][l], p[QAY][l] - p[PAY][l]);
            let (bx, by) = (p[QBX][l] - p[PBX][l], p[QBY][l] - p[PBY][l]);
            let la = (ax * ax + ay * ay).sqrt();
            let lb = (bx * bx + by * by).sqrt();
            energy[l] = gamma[l] * (la + lb);
            let fa = gamma[l] / la.max(f64::MIN_POSITIVE);
            let fb = gamma[l] / lb.max(f64::MIN_POSITIVE);
            g[PAX][l] -= fa * ax;
            g[PAY][l] -= fa * ay;
            g[QAX][l] += fa * ax;
            g[QAY][l] += fa * ay;
            g[PBX][l] -= fb * bx;
            g[PBY][l] -= fb * by;
            g[QBX][l] += fb * bx;
            g[QBY][l] += fb * by;
        }
        energy
    }
}

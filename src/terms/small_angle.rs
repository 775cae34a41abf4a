//! Small-angle repulsion on apical corners, the self-overlap guard of the Supplement (Eq. S5).

use super::{CellRows, Component, Element, EnergyTerm, Lane};
use crate::simd_kernel;
use crate::state::LANES;

/// Small-angle repulsion (docs/model.md §2): at every apical corner of every cell,
///
/// ```text
/// w_α = Σ_cells Σ_corners k_α · H(α0 − α) · cos α,   cos α = e₁·e₂ / (|e₁||e₂|)
/// ```
///
/// with `e₁`, `e₂` the two apical edges of the cell that start at the corner, α ∈ [0, π] their
/// unsigned angle. Only corners sharper than `α0` contribute (`cos α > cos α0`), pushing their edges
/// apart. It is auxiliary: it acts in the dynamics but is never part of the reported energy.
///
/// **Continuity.** The paper's form jumps by `k_α cos α0` whenever a corner crosses `α0`, so the
/// total energy would not decrease monotonically along the flow and the Euler stability guard
/// would mistake a few closing corners for an instability. This term therefore evaluates
/// `k_α H(α0 − α) (cos α − cos α0)`: the same force everywhere (a constant per active corner), a
/// continuous energy. The difference never reaches a reported energy, which excludes this term.
///
/// **Vanishing edges.** The force on the far end of an edge of length ℓ is `k_α sin α / ℓ`: it
/// diverges as an apical edge shrinks to nothing, and the angle of a zero-length edge has no
/// meaning. An apical edge can do so while its junction is still too long to merge (the T1
/// criterion is the mean `(l_a + l_b)/2`): measured on the disordered 144-cell tissue at
/// q_a0 = 3.95, an apical edge of 2·10⁻⁵ beside a basal one of 0.026 gave |F| ≈ 2·10³ and
/// stopped Euler at every Δt down to 3·10⁻⁵. Corners with an edge shorter than `min_edge`
/// (default 0.01, the T1 threshold) are therefore inactive; the energy jumps by at most
/// `k_α (1 − cos α0)` = 1.2·10⁻³ there, and the force stays below `k_α sin α0 / min_edge`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmallAngleRepulsion {
    k_alpha: f64,
    alpha0: f64,
    min_edge: f64,
    /// `cos α0`, taken once: every cell block needs it.
    cos0: f64,
}

impl SmallAngleRepulsion {
    /// The term with modulus `k_α`, threshold angle `α0` and shortest active edge `min_edge`.
    pub fn new(k_alpha: f64, alpha0: f64, min_edge: f64) -> Self {
        Self { k_alpha, alpha0, min_edge, cos0: alpha0.cos() }
    }

    /// Modulus `k_α` (default 1).
    pub fn k_alpha(&self) -> f64 {
        self.k_alpha
    }

    /// Threshold angle `α0` (default 0.05).
    pub fn alpha0(&self) -> f64 {
        self.alpha0
    }

    /// Corners with an apical edge shorter than this are inactive (default 0.01).
    pub fn min_edge(&self) -> f64 {
        self.min_edge
    }
}

impl Default for SmallAngleRepulsion {
    fn default() -> Self {
        Self::new(1.0, 0.05, 0.01)
    }
}

impl EnergyTerm for SmallAngleRepulsion {
    fn components(&self) -> &'static [Component] {
        &[Component::SmallAngle]
    }

    fn reported(&self) -> bool {
        false
    }

    fn element(&self) -> Element {
        Element::Cell
    }

    fn screens_blocks(&self) -> bool {
        true
    }

    fn may_act(&self, apical: &[[Lane; 2]]) -> bool {
        any_corner_may_act(apical, self.cos0)
    }

    fn cell_block(&self, c: &CellRows, grad: &mut [[Lane; 4]], _: &mut [[Lane; 4]]) -> Lane {
        angle_block(c.pos, c.mask, grad, self.k_alpha, self.cos0, self.min_edge * self.min_edge)
    }
}

/// Whether any lane's corner at row `k` (of `n` rows) passes the conservative screen.
///
/// For α0 < π/2 (`cos α0 > 0`; otherwise every corner passes): a corner can only be active if
/// its edges point the same way, `e₁·e₂ > 0`, and `(e₁·e₂)² > 0.99 cos²α0 |e₁|²|e₂|²` (the exact
/// test is `cos α > cos α0`; the 1 % covers its rounding). Almost every corner fails it, at the
/// cost of a few multiplications instead of a square root and three divisions per corner.
#[inline(always)]
fn row_may_act<const R: usize>(pos: &[[Lane; R]], k: usize, cos0: f64) -> bool {
    if cos0 <= 0.0 {
        return true;
    }
    let n = pos.len();
    let kp = if k == 0 { n - 1 } else { k - 1 };
    let kn = if k + 1 == n { 0 } else { k + 1 };
    let screen = 0.99 * cos0 * cos0;
    let mut any = false;
    for l in 0..LANES {
        let e1 = [pos[kp][0][l] - pos[k][0][l], pos[kp][1][l] - pos[k][1][l]];
        let e2 = [pos[kn][0][l] - pos[k][0][l], pos[kn][1][l] - pos[k][1][l]];
        let (q1, q2) = (e1[0] * e1[0] + e1[1] * e1[1], e2[0] * e2[0] + e2[1] * e2[1]);
        let dot = e1[0] * e2[0] + e1[1] * e2[1];
        // `&`, not `&&`: branch-free, so the lanes vectorise.
        any |= (dot > 0.0) & (dot * dot > screen * (q1 * q2));
    }
    any
}

simd_kernel! {
    /// Whether any corner of a cell block passes [`row_may_act`]'s screen: a block where none
    /// does has no active corner, zero energy and zero gradient.
    fn any_corner_may_act(pos: &[[Lane; 2]], cos0: f64) -> bool {
        // A loop, not `Iterator::any`: a closure would not inherit the kernel's target features.
        for k in 0..pos.len() {
            if row_may_act(pos, k, cos0) {
                return true;
            }
        }
        false
    }
}

simd_kernel! {
    /// Small-angle repulsion energy and gradient of one cell block.
    fn angle_block(pos: &[[Lane; 4]], mask: &Lane, grad: &mut [[Lane; 4]], k_alpha: f64, cos0: f64, q_min: f64) -> Lane {
        let n = pos.len();
        let grad = &mut grad[..n];
        let mut energy = [0.0; LANES];
        for k in 0..n {
            // A row of corners that all fail the screen would add only zeros: it is skipped.
            if !row_may_act(pos, k, cos0) {
                continue;
            }
            let kp = if k == 0 { n - 1 } else { k - 1 };
            let kn = if k + 1 == n { 0 } else { k + 1 };
            for l in 0..LANES {
                let e1 = [pos[kp][0][l] - pos[k][0][l], pos[kp][1][l] - pos[k][1][l]];
                let e2 = [pos[kn][0][l] - pos[k][0][l], pos[kn][1][l] - pos[k][1][l]];
                let (q1, q2) = (e1[0] * e1[0] + e1[1] * e1[1], e2[0] * e2[0] + e2[1] * e2[1]);
                let inv = 1.0 / (q1 * q2).sqrt().max(f64::MIN_POSITIVE);
                let cos = (e1[0] * e2[0] + e1[1] * e2[1]) * inv;
                // Active corners only; padding lanes and (nearly) vanishing edges are masked out.
                // (q_min = min_edge² ≥ 0, so this also excludes zero-length edges.)
                let active = cos > cos0 && q1 > q_min && q2 > q_min;
                let w = if active { k_alpha * mask[l] } else { 0.0 };
                energy[l] += w * (cos - cos0);
                let (c1, c2) = (cos / q1.max(f64::MIN_POSITIVE), cos / q2.max(f64::MIN_POSITIVE));
                let g1 = [w * (e2[0] * inv - c1 * e1[0]), w * (e2[1] * inv - c1 * e1[1])];
                let g2 = [w * (e1[0] * inv - c2 * e2[0]), w * (e1[1] * inv - c2 * e2[1])];
                for d in 0..2 {
                    grad[kp][d][l] += g1[d];
                    grad[kn][d][l] += g2[d];
                    grad[k][d][l] -= g1[d] + g2[d];
                }
            }
        }
        energy
    }
}

//! Lateral surface tension: `w_lat = Σ_cells ½·a_l = Σ_junctions A_face`.

use super::jslot::*;
use super::{Element, EnergyTerm, JunctionBlock, Lane};
use crate::simd_kernel;
use crate::state::LANES;

/// Lateral surface tension (SPEC §2, the `½ a_l` term).
///
/// Each junction's lateral face `(a_i, a_j, b_j, b_i)` is shared by its two cells, so the sum of
/// `½ a_l` over cells is the sum of the face areas over junctions:
///
/// ```text
/// w_lat = Γ · Σ_junctions Σ_{m=1..4} ½ |(r_m − c) × (r_{m+1} − c)|,   c = ¼ Σ_m r_m
/// ```
///
/// with the face triangulated about its centre `c`. With apical points at `z = h0`, basal at `z = 0`
/// and `c_z = h0/2`, each triangle's doubled area is `R = sqrt(α|s|² + z²)`, `α = h0²/4`, where `s`
/// is a 2D difference (top, bottom) or sum (sides) of the in-plane offsets `u = r − c` and `z` their
/// 2D cross product; the kernel works only with these 2D quantities.
///
/// ```
/// use monolayer::{honeycomb, HoneycombSpec, terms::{LateralTension, Model}};
/// let t = honeycomb(&HoneycombSpec::regular(4, 4, 1.5)).unwrap();
/// let e = Model::new().with(LateralTension::default()).evaluation(&t);
/// // Regular prisms: every face is an l0 × h0 rectangle, 3 junctions per cell.
/// let l0 = monolayer::hexagon_edge(1.5);
/// assert!((e.total - 16.0 * 3.0 * l0 * 1.5).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LateralTension {
    /// Lateral surface tension `Γ` (1 in the model's units).
    pub tension: f64,
}

impl Default for LateralTension {
    fn default() -> Self {
        Self { tension: 1.0 }
    }
}

impl EnergyTerm for LateralTension {
    fn components(&self) -> &'static [&'static str] {
        &["lateral"]
    }

    fn element(&self) -> Element {
        Element::Junction
    }

    fn junction_block(&self, b: &JunctionBlock, grad: &mut [Lane; 8]) -> Lane {
        face_block(b.pos, grad, 0.25 * b.h0 * b.h0, self.tension)
    }
}

/// Smallest doubled triangle area the gradient divides by: `R_FLOOR⁴` stays a normal number.
const R_FLOOR: f64 = 1e-60;

simd_kernel! {
    /// Face areas (times `Γ`) and their gradients for one block of junctions, dispatched.
    fn face_block(p: &[Lane; 8], g: &mut [Lane; 8], alpha: f64, tension: f64) -> Lane {
        face_lanes(p, g, alpha, tension)
    }
}

/// Face areas (times `Γ`) and their gradients for one block of junctions, branch-free over lanes;
/// adds the gradient to `g` and returns the energy per lane. Padding lanes are all-zero faces:
/// `R = 0` there, and so is every product below. Inlined into every kernel that needs faces.
#[inline(always)]
pub(crate) fn face_lanes(p: &[Lane; 8], g: &mut [Lane; 8], alpha: f64, tension: f64) -> Lane {
    let half_tension = 0.5 * tension;
    let mut energy = [0.0; LANES];
    for l in 0..LANES {
        let cx = 0.25 * ((p[PAX][l] + p[QAX][l]) + (p[QBX][l] + p[PBX][l]));
        let cy = 0.25 * ((p[PAY][l] + p[QAY][l]) + (p[QBY][l] + p[PBY][l]));
        // In-plane offsets from the face centre, in quad order P_a, Q_a, Q_b, P_b.
        let (u1x, u1y) = (p[PAX][l] - cx, p[PAY][l] - cy);
        let (u2x, u2y) = (p[QAX][l] - cx, p[QAY][l] - cy);
        let (u3x, u3y) = (p[QBX][l] - cx, p[QBY][l] - cy);
        let (u4x, u4y) = (p[PBX][l] - cx, p[PBY][l] - cy);
        // Triangle m spans (u_m, u_{m+1}); s is a difference on the top and bottom, a sum on the sides.
        let (s1x, s1y) = (u1x - u2x, u1y - u2y);
        let (s2x, s2y) = (u2x + u3x, u2y + u3y);
        let (s3x, s3y) = (u3x - u4x, u3y - u4y);
        let (s4x, s4y) = (u4x + u1x, u4y + u1y);
        let z1 = u1x * u2y - u1y * u2x;
        let z2 = u2x * u3y - u2y * u3x;
        let z3 = u3x * u4y - u3y * u4x;
        let z4 = u4x * u1y - u4y * u1x;
        let r1 = (alpha * (s1x * s1x + s1y * s1y) + z1 * z1).sqrt();
        let r2 = (alpha * (s2x * s2x + s2y * s2y) + z2 * z2).sqrt();
        let r3 = (alpha * (s3x * s3x + s3y * s3y) + z3 * z3).sqrt();
        let r4 = (alpha * (s4x * s4x + s4y * s4y) + z4 * z4).sqrt();
        energy[l] = half_tension * ((r1 + r2) + (r3 + r4));
        // dA/dR = 1/2 per triangle. One division serves all four reciprocals (division is the
        // kernel's bottleneck); the floor keeps the product finite, and a degenerate triangle
        // (R = 0) has s = z = 0, so its floored weight multiplies zeros.
        let (f1, f2, f3, f4) = (r1.max(R_FLOOR), r2.max(R_FLOOR), r3.max(R_FLOOR), r4.max(R_FLOOR));
        let (p12, p34) = (f1 * f2, f3 * f4);
        let inv = half_tension / (p12 * p34);
        let w1 = inv * (f2 * p34);
        let w2 = inv * (f1 * p34);
        let w3 = inv * (f4 * p12);
        let w4 = inv * (f3 * p12);
        let (a1, a2, a3, a4) = (alpha * w1, alpha * w2, alpha * w3, alpha * w4);
        let (c1, c2, c3, c4) = (z1 * w1, z2 * w2, z3 * w3, z4 * w4);
        // ∂/∂u_i with u_i independent; ∂z(u,v)/∂u = (v_y, −v_x), ∂z(u,v)/∂v = (−u_y, u_x).
        let g1x = a1 * s1x + a4 * s4x + c1 * u2y - c4 * u4y;
        let g1y = a1 * s1y + a4 * s4y - c1 * u2x + c4 * u4x;
        let g2x = -a1 * s1x + a2 * s2x - c1 * u1y + c2 * u3y;
        let g2y = -a1 * s1y + a2 * s2y + c1 * u1x - c2 * u3x;
        let g3x = a2 * s2x + a3 * s3x - c2 * u2y + c3 * u4y;
        let g3y = a2 * s2y + a3 * s3y + c2 * u2x - c3 * u4x;
        let g4x = -a3 * s3x + a4 * s4x - c3 * u3y + c4 * u1y;
        let g4y = -a3 * s3y + a4 * s4y + c3 * u3x - c4 * u1x;
        // The centre is the mean of the four points: subtract the mean of the partials.
        let mx = 0.25 * ((g1x + g2x) + (g3x + g4x));
        let my = 0.25 * ((g1y + g2y) + (g3y + g4y));
        g[PAX][l] += g1x - mx;
        g[PAY][l] += g1y - my;
        g[QAX][l] += g2x - mx;
        g[QAY][l] += g2y - my;
        g[QBX][l] += g3x - mx;
        g[QBY][l] += g3y - my;
        g[PBX][l] += g4x - mx;
        g[PBY][l] += g4y - my;
    }
    energy
}

//! Lateral surface tension: `w_lat = Σ_cells ½·a_l = Σ_junctions A_face`.

use super::jslot::*;
use super::{Component, Element, EnergyTerm, JunctionBlock, Lane};
use crate::geometry::CellGeometry;
use crate::simd_kernel;
use crate::state::{Tissue, LANES};

/// Lateral surface tension (docs/model.md §2, the `½ a_l` term).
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
    fn components(&self) -> &'static [Component] {
        &[Component::Lateral]
    }

    fn element(&self) -> Element {
        Element::Junction
    }

    fn junction_block(&self, b: &JunctionBlock, grad: &mut [Lane; 8]) -> Lane {
        face_block(b.pos, grad, 0.25 * b.h0 * b.h0, self.tension)
    }

    /// Half of each cell's lateral faces' area times the tension: each face is shared by two
    /// cells.
    fn cell_energies(&self, _: &Tissue, cells: &[CellGeometry]) -> Option<Vec<Vec<f64>>> {
        Some(vec![cells.iter().map(|g| 0.5 * self.tension * g.lateral_area).collect()])
    }
}

/// `a·b + c` with one rounding. The face and the fused kernel's sums of products use it: fewer
/// operations (the kernels are bound by their count) and one rounding instead of two, the same at
/// every SIMD level (see [`crate::simd`]).
#[inline(always)]
pub(crate) fn fma(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// `a·b − c` with one rounding.
#[inline(always)]
pub(crate) fn fms(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, -c)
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
///
/// It is [`face_weights`] ([`face_roots`] then [`weights_from_roots`]) followed by
/// [`face_gradient`], which a kernel may also run in separate passes with identical results (the
/// x86 kernels compute the roots, which carry the latency of the square roots, in their first
/// pass).
#[inline(always)]
pub(crate) fn face_lanes(p: &[Lane; 8], g: &mut [Lane; 8], alpha: f64, tension: f64) -> Lane {
    let (weights, energy) = face_weights(p, alpha, tension);
    face_gradient(p, &weights, g, alpha);
    energy
}

/// The in-plane offsets `u_m` of a face's corners from its centre, in quad order P_a, Q_a, Q_b, P_b.
#[inline(always)]
fn face_offsets(p: &[Lane; 8], l: usize) -> [[f64; 2]; 4] {
    let cx = 0.25 * ((p[PAX][l] + p[QAX][l]) + (p[QBX][l] + p[PBX][l]));
    let cy = 0.25 * ((p[PAY][l] + p[QAY][l]) + (p[QBY][l] + p[PBY][l]));
    [
        [p[PAX][l] - cx, p[PAY][l] - cy],
        [p[QAX][l] - cx, p[QAY][l] - cy],
        [p[QBX][l] - cx, p[QBY][l] - cy],
        [p[PBX][l] - cx, p[PBY][l] - cy],
    ]
}

/// Triangle `m` of a face spans `(u_m, u_{m+1})`: its `s` (a difference on the top and bottom, a
/// sum on the sides) and its `z = u_m × u_{m+1}`.
#[inline(always)]
fn face_triangles(u: &[[f64; 2]; 4]) -> ([[f64; 2]; 4], [f64; 4]) {
    let [[u1x, u1y], [u2x, u2y], [u3x, u3y], [u4x, u4y]] = *u;
    let s = [[u1x - u2x, u1y - u2y], [u2x + u3x, u2y + u3y], [u3x - u4x, u3y - u4y], [u4x + u1x, u4y + u1y]];
    let z = [fms(u1x, u2y, u1y * u2x), fms(u2x, u3y, u2y * u3x), fms(u3x, u4y, u3y * u4x), fms(u4x, u1y, u4y * u1x)];
    (s, z)
}

/// Every lane's face energy `Γ/2 Σ R_m` and the weights `w_m = (Γ/2)/R_m` (floored) of its four
/// triangles: the square roots and the one division of [`face_lanes`].
#[inline(always)]
pub(crate) fn face_weights(p: &[Lane; 8], alpha: f64, tension: f64) -> ([Lane; 4], Lane) {
    let (r, energy) = face_roots(p, alpha, tension);
    (weights_from_roots(&r, tension), energy)
}

/// Every lane's face energy `Γ/2 Σ R_m` and its four doubled triangle areas `R_m`.
#[inline(always)]
pub(crate) fn face_roots(p: &[Lane; 8], alpha: f64, tension: f64) -> ([Lane; 4], Lane) {
    let half_tension = 0.5 * tension;
    let (mut r, mut energy) = ([[0.0; LANES]; 4], [0.0; LANES]);
    for l in 0..LANES {
        let (s, z) = face_triangles(&face_offsets(p, l));
        for m in 0..4 {
            r[m][l] = fma(alpha, fma(s[m][0], s[m][0], s[m][1] * s[m][1]), z[m] * z[m]).sqrt();
        }
        energy[l] = half_tension * ((r[0][l] + r[1][l]) + (r[2][l] + r[3][l]));
    }
    (r, energy)
}

/// The weights `w_m = (Γ/2)/R_m` of a block's triangles from their [`face_roots`].
#[inline(always)]
pub(crate) fn weights_from_roots(r: &[Lane; 4], tension: f64) -> [Lane; 4] {
    let half_tension = 0.5 * tension;
    let mut w = [[0.0; LANES]; 4];
    for l in 0..LANES {
        // dA/dR = 1/2 per triangle. One division serves all four reciprocals (division is the
        // kernel's bottleneck); the floor keeps the product finite, and a degenerate triangle
        // (R = 0) has s = z = 0, so its floored weight multiplies zeros.
        let (f1, f2, f3, f4) = (r[0][l].max(R_FLOOR), r[1][l].max(R_FLOOR), r[2][l].max(R_FLOOR), r[3][l].max(R_FLOOR));
        let (p12, p34) = (f1 * f2, f3 * f4);
        let inv = half_tension / (p12 * p34);
        w[0][l] = inv * (f2 * p34);
        w[1][l] = inv * (f1 * p34);
        w[2][l] = inv * (f4 * p12);
        w[3][l] = inv * (f3 * p12);
    }
    w
}

/// Adds every lane's face gradient to `g`, from the [`face_weights`] of the same block.
#[inline(always)]
pub(crate) fn face_gradient(p: &[Lane; 8], w: &[Lane; 4], g: &mut [Lane; 8], alpha: f64) {
    for l in 0..LANES {
        let u = face_offsets(p, l);
        let (s, z) = face_triangles(&u);
        let [[u1x, u1y], [u2x, u2y], [u3x, u3y], [u4x, u4y]] = u;
        let [[s1x, s1y], [s2x, s2y], [s3x, s3y], [s4x, s4y]] = s;
        let [z1, z2, z3, z4] = z;
        let (w1, w2, w3, w4) = (w[0][l], w[1][l], w[2][l], w[3][l]);
        let (a1, a2, a3, a4) = (alpha * w1, alpha * w2, alpha * w3, alpha * w4);
        let (c1, c2, c3, c4) = (z1 * w1, z2 * w2, z3 * w3, z4 * w4);
        // ∂/∂u_i with u_i independent; ∂z(u,v)/∂u = (v_y, −v_x), ∂z(u,v)/∂v = (−u_y, u_x).
        let g1x = fma(a1, s1x, fma(a4, s4x, fms(c1, u2y, c4 * u4y)));
        let g1y = fma(a1, s1y, fma(a4, s4y, fms(c4, u4x, c1 * u2x)));
        let g2x = fms(a2, s2x, fma(a1, s1x, fms(c1, u1y, c2 * u3y)));
        let g2y = fms(a2, s2y, fma(a1, s1y, fms(c2, u3x, c1 * u1x)));
        let g3x = fma(a2, s2x, fma(a3, s3x, fms(c3, u4y, c2 * u2y)));
        let g3y = fma(a2, s2y, fma(a3, s3y, fms(c2, u2x, c3 * u4x)));
        let g4x = fms(a4, s4x, fma(a3, s3x, fms(c3, u3y, c4 * u1y)));
        let g4y = fms(a4, s4y, fma(a3, s3y, fms(c4, u1x, c3 * u3x)));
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
}

//! The lane arithmetic of the fused kernel that its portable and x86 passes share, inlined into
//! both so that their results are bit-identical.

use crate::state::LANES;
use crate::terms::jslot::*;
use crate::terms::lateral::{fma, fms};
use crate::terms::Lane;

/// The eight corner coordinates of a block shifted into a cell frame `(fx, fy)`.
#[inline(always)]
fn in_frame(p: &[Lane; 8], l: usize, fx: f64, fy: f64) -> [f64; 8] {
    [
        p[PAX][l] + fx,
        p[PAY][l] + fy,
        p[QAX][l] + fx,
        p[QAY][l] + fy,
        p[QBX][l] + fx,
        p[QBY][l] + fy,
        p[PBX][l] + fx,
        p[PBY][l] + fy,
    ]
}

/// Apical lengths and the two volume contributions of one junction block; inlined into every
/// kernel that needs them.
#[inline(always)]
pub(super) fn lengths_and_volumes_lanes(p: &[Lane; 8], f: &[Lane; 4], len: &mut Lane, t0: &mut Lane, t1: &mut Lane) {
    for l in 0..LANES {
        let (dx, dy) = (p[QAX][l] - p[PAX][l], p[QAY][l] - p[PAY][l]);
        len[l] = fma(dx, dx, dy * dy).sqrt();
        // Side 0 runs P → Q: t = a_P × m_Q + b_P × n_Q.
        let [apx, apy, aqx, aqy, bqx, bqy, bpx, bpy] = in_frame(p, l, f[0][l], f[1][l]);
        let (mqx, mqy, nqx, nqy) = (fma(0.5, bqx, aqx), fma(0.5, bqy, aqy), fma(0.5, aqx, bqx), fma(0.5, aqy, bqy));
        t0[l] = fms(apx, mqy, apy * mqx) + fms(bpx, nqy, bpy * nqx);
        // Side 1 runs Q → P: t = a_Q × m_P + b_Q × n_P.
        let [apx, apy, aqx, aqy, bqx, bqy, bpx, bpy] = in_frame(p, l, f[2][l], f[3][l]);
        let (mpx, mpy, npx, npy) = (fma(0.5, bpx, apx), fma(0.5, bpy, apy), fma(0.5, apx, bpx), fma(0.5, apy, bpy));
        t1[l] = fms(aqx, mpy, aqy * mpx) + fms(bqx, npy, bqy * npx);
    }
}

/// Smallest length the perimeter gradient divides by.
const LEN_FLOOR: f64 = 1e-300;

/// Adds the perimeter and volume gradients of a block to `g`, which holds its face gradient
/// (the second half of [`super::portable`]'s `faces_and_gradients`; inlined into every kernel that needs them).
#[inline(always)]
pub(super) fn perimeter_and_volume_gradients(
    p: &[Lane; 8],
    frames: &[Lane; 4],
    len: &Lane,
    coef: &[Lane; 3],
    g: &mut [Lane; 8],
) {
    for l in 0..LANES {
        // Perimeter: ∂l_a/∂a_Q = e = −∂l_a/∂a_P, shared by both cells.
        let f = coef[0][l] / len[l].max(LEN_FLOOR);
        let (ex, ey) = (f * (p[QAX][l] - p[PAX][l]), f * (p[QAY][l] - p[PAY][l]));
        g[QAX][l] += ex;
        g[QAY][l] += ey;
        g[PAX][l] -= ex;
        g[PAY][l] -= ey;
        // Volume. In cell k's frame every corner moves by f_k, so m = a + ½b and n = b + ½a move
        // by 1.5 f_k, and the two cells' gradients (side 0: X = P, Y = Q; side 1 the reverse)
        // combine into one linear form: ∂/∂a_P = (V m_Q + F)^⊥, ∂/∂b_P = (V n_Q + F)^⊥,
        // ∂/∂a_Q = −(V m_P + F)^⊥, ∂/∂b_Q = −(V n_P + F)^⊥ with V = V_0 − V_1,
        // F = 1.5 (V_0 f_0 − V_1 f_1) and (x, y)^⊥ = (y, −x). Being linear in the coordinates,
        // it loses nothing to the frames' cancellation that the volumes themselves would.
        let (v0, v1) = (coef[1][l], coef[2][l]);
        let dv = v0 - v1;
        let fx = 1.5 * fms(v0, frames[0][l], v1 * frames[2][l]);
        let fy = 1.5 * fms(v0, frames[1][l], v1 * frames[3][l]);
        let (apx, apy, aqx, aqy) = (p[PAX][l], p[PAY][l], p[QAX][l], p[QAY][l]);
        let (bpx, bpy, bqx, bqy) = (p[PBX][l], p[PBY][l], p[QBX][l], p[QBY][l]);
        let (mqx, mqy, nqx, nqy) = (fma(0.5, bqx, aqx), fma(0.5, bqy, aqy), fma(0.5, aqx, bqx), fma(0.5, aqy, bqy));
        let (mpx, mpy, npx, npy) = (fma(0.5, bpx, apx), fma(0.5, bpy, apy), fma(0.5, apx, bpx), fma(0.5, apy, bpy));
        let gap = [fma(dv, mqy, fy), -fma(dv, mqx, fx)];
        let gbp = [fma(dv, nqy, fy), -fma(dv, nqx, fx)];
        let gaq = [-fma(dv, mpy, fy), fma(dv, mpx, fx)];
        let gbq = [-fma(dv, npy, fy), fma(dv, npx, fx)];
        g[PAX][l] += gap[0];
        g[PAY][l] += gap[1];
        g[PBX][l] += gbp[0];
        g[PBY][l] += gbp[1];
        g[QAX][l] += gaq[0];
        g[QAY][l] += gaq[1];
        g[QBX][l] += gbq[0];
        g[QBY][l] += gbq[1];
    }
}

//! The three terms of the 3D model fused into one junction-centric kernel.

use super::jslot::*;
use super::lateral::{face_lanes, fma, fms};
use super::{
    ApicalPerimeterElasticity, Component, Element, EnergyTerm, Lane, LateralTension, VolumeElasticity, Workspace,
};
use crate::simd_kernel;
use crate::state::{Junction, Tissue, Topology, LANES};

/// Lateral tension, apical perimeter elasticity and volume elasticity (docs/model.md §2) in one kernel,
/// the model of every figure; energies are reported per component as by the separate terms
/// ([`LateralTension`], [`ApicalPerimeterElasticity`], [`VolumeElasticity`]), which it matches to
/// rounding (tested).
///
/// Everything is computed junction by junction, so no cell ring is ever gathered:
///
/// 1. per junction block (vectorised): the apical length `l_a` and the junction's two prismatoid
///    volume contributions `t = a_X × m_Y + b_X × n_Y` (`m = a + ½b`, `n = b + ½a`), one per cell,
///    each in that cell's frame (origin at the cell's reference point, see [`Junction::frames`]);
/// 2. per cell (scalar, fixed order): `p_a = Σ l_a`, `v = (h0/6) Σ t`, the energies and the
///    tensions `2 k_p (p_a − p_0)` and `2 k_V (v − 1)·h0/6`;
/// 3. per junction block (vectorised): the lateral face, then `∂p_a/∂a = ∓ e` and
///    `∂t/∂a_X = m_Y^⊥`, `∂t/∂b_X = n_Y^⊥`, `∂t/∂a_Y = −m_X^⊥`, `∂t/∂b_Y = −n_X^⊥` weighted by the
///    two cells' tensions, scattered once.
///
/// On x86 CPUs with AVX2 or AVX-512 the same arithmetic runs in vector passes that load and
/// scatter whole blocks in registers (`apicobasal_x86.rs`, about 1.6 × faster on AVX-512), and
/// moves the faces' square roots into pass 1; the results are bit-identical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApicobasalKernel {
    /// The lateral term.
    pub lateral: LateralTension,
    /// The apical perimeter term.
    pub perimeter: ApicalPerimeterElasticity,
    /// The volume term.
    pub volume: VolumeElasticity,
}

/// Per-junction data of the fused kernel, kept between evaluations to avoid reallocation.
#[derive(Debug, Default)]
pub(crate) struct FusedBuffers {
    /// Face corners (8 slots) per junction block; the cell frames are read from the topology.
    pub(super) corners: Vec<[Lane; 8]>,
    /// Apical length per junction.
    pub(super) len: Vec<Lane>,
    /// Volume contributions: blocks of side 0, then blocks of side 1 from
    /// [`Topology::side_stride`].
    pub(super) t: Vec<Lane>,
    /// Per cell: perimeter tension and volume tension.
    pub(super) cell: Vec<[f64; 2]>,
    /// Per junction block: the tensions of both cells, per lane.
    pub(super) coef: Vec<[Lane; 3]>,
    /// Per cell: `p_a − p_0` and `v − v_0` (x86 passes, for the energies in cell order).
    pub(super) dev: Vec<[f64; 2]>,
    /// Per junction block: the lateral faces' doubled triangle areas `R_m` (x86 passes).
    pub(super) roots: Vec<[Lane; 4]>,
}

impl EnergyTerm for ApicobasalKernel {
    fn components(&self) -> &'static [Component] {
        &[Component::Lateral, Component::Perimeter, Component::Volume]
    }

    fn element(&self) -> Element {
        Element::Tissue
    }

    fn tissue(&self, t: &Tissue, ws: &mut Workspace, grad: &mut [[f64; 4]], energies: &mut [f64]) {
        let topo = t.topology();
        let cols = t.columns();
        let nb = topo.junctions.len().div_ceil(LANES);
        // Volume contributions: side 0 of every junction block, then side 1, `side_stride` apart.
        let stride = topo.side_stride as usize / LANES;
        let buf = &mut ws.fused;
        buf.corners.resize(nb, [[0.0; LANES]; 8]);
        buf.len.resize(nb, [0.0; LANES]);
        buf.t.resize(2 * stride, [0.0; LANES]);
        let (kp, p0) = (self.perimeter.kp, self.perimeter.p0);
        let (kv, v0, h6) = (self.volume.kv, self.volume.v0, t.h0() / 6.0);
        let h0 = t.h0();
        let (alpha, tension) = (0.25 * h0 * h0, self.lateral.tension);
        buf.cell.resize(topo.n_cells(), [0.0; 2]);
        #[cfg(target_arch = "x86_64")]
        if crate::simd::level() >= crate::simd::SimdLevel::Avx2 {
            use crate::simd::SimdLevel;
            buf.dev.resize(topo.n_cells(), [0.0; 2]);
            buf.roots.resize(nb, [[0.0; LANES]; 4]);
            let passes = super::apicobasal_x86::Passes {
                cols,
                topo,
                buf,
                faces: (alpha, tension),
                perimeter: (kp, p0),
                volume: (kv, v0, h6),
            };
            // SAFETY: the level is only reported when the CPU has its instruction set, and every
            // buffer was sized from `topo`, the topology of `cols` and of `grad`.
            let lateral = unsafe {
                match crate::simd::level() {
                    SimdLevel::Avx512 => passes.avx512(grad),
                    _ => passes.avx2(grad),
                }
            };
            // The energies in cell order, as the portable cell pass sums them.
            let (mut ep, mut ev) = (0.0, 0.0);
            for &[dp, dv] in &ws.fused.dev {
                ep += kp * dp * dp;
                ev += kv * dv * dv;
            }
            energies[0] = super::workspace::lane_total(&lateral);
            energies[1] = ep;
            energies[2] = ev;
            return;
        }
        // Pass 1: lengths and volume contributions.
        buf.coef.resize(nb, [[0.0; LANES]; 3]);
        let (t0, t1) = buf.t.split_at_mut(stride);
        pass_one(cols, topo, &mut buf.corners, &mut buf.len, t0, t1);
        // Cell pass: perimeters, volumes, energies, tensions.
        let (len, tv) = (buf.len.as_flattened(), buf.t.as_flattened());
        let side_offset = topo.side_stride as usize;
        let (mut ep, mut ev) = (0.0, 0.0);
        for (c, tension) in buf.cell.iter_mut().enumerate() {
            let (mut p, mut s) = (0.0, 0.0);
            for e in topo.ring(c) {
                let j = topo.ring_junction[e] as usize;
                p += len[j];
                s += tv[j + side_offset * topo.ring_side[e] as usize];
            }
            let (dp, dv) = (p - p0, h6 * s - v0);
            ep += kp * dp * dp;
            ev += kv * dv * dv;
            *tension = [2.0 * kp * dp, 2.0 * kv * dv * h6];
        }
        // Pass 2: faces and all gradients.
        let lateral = pass_two(topo, &buf.corners, &buf.len, &buf.cell, &mut buf.coef, grad, alpha, tension);
        energies[0] = super::workspace::lane_total(&lateral);
        energies[1] = ep;
        energies[2] = ev;
    }
}

/// Face corners of a block of junctions.
#[inline]
fn gather(cols: &[[f64; 4]], js: &[Junction], pos: &mut [Lane; 8]) {
    // Padding lanes of a last, partial block are zeroed: the buffers persist between
    // evaluations, and a lane left from a tissue with more junctions (e.g. before a T1 merge)
    // would otherwise add a stale face to the lateral energy.
    if js.len() < LANES {
        for row in pos.iter_mut() {
            row[js.len()..].fill(0.0);
        }
    }
    for (l, j) in js.iter().enumerate() {
        super::workspace::write_corners(cols, j, l, pos);
    }
}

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

/// Pass 1 over all junction blocks: gather, then apical lengths and volume contributions.
///
/// Everything is gathered before anything is computed: the gather writes lanes with scalar
/// stores, and a vector load of a block whose stores are still in flight cannot be forwarded.
/// Kept out of line: inlined into its caller it measured ~40% slower.
#[inline(never)]
fn pass_one(
    cols: &[[f64; 4]],
    topo: &Topology,
    pos: &mut [[Lane; 8]],
    len: &mut [Lane],
    t0: &mut [Lane],
    t1: &mut [Lane],
) {
    for (b, js) in topo.junctions.chunks(LANES).enumerate() {
        gather(cols, js, &mut pos[b]);
    }
    for (b, (p, jl)) in pos.iter().zip(&topo.junction_lanes).enumerate() {
        lengths_and_volumes(p, &jl.frames, &mut len[b], &mut t0[b], &mut t1[b]);
    }
}

/// Pass 2 over all junction blocks: both cells' tensions per lane, then faces, gradients and
/// the scatter. Returns the lateral energy per lane. Out of line, as [`pass_one`].
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn pass_two(
    topo: &Topology,
    pos: &[[Lane; 8]],
    len: &[Lane],
    cell: &[[f64; 2]],
    coef: &mut [[Lane; 3]],
    grad: &mut [[f64; 4]],
    alpha: f64,
    tension: f64,
) -> Lane {
    let junctions = &topo.junctions;
    for (c, js) in coef.iter_mut().zip(junctions.chunks(LANES)) {
        if js.len() < LANES {
            for row in c.iter_mut() {
                row[js.len()..].fill(0.0);
            }
        }
        for (l, j) in js.iter().enumerate() {
            let (c0, c1) = (cell[j.cells[0] as usize], cell[j.cells[1] as usize]);
            c[0][l] = c0[0] + c1[0];
            c[1][l] = c0[1];
            c[2][l] = c1[1];
        }
    }
    let mut lateral = [0.0; LANES];
    for (b, js) in junctions.chunks(LANES).enumerate() {
        // −0 is the identity of addition (+0 is not, for −0), so the compiler drops the face
        // gradient's first additions onto it.
        let mut g = [[-0.0; LANES]; 8];
        let frames = &topo.junction_lanes[b].frames;
        let e = faces_and_gradients(&pos[b], frames, &len[b], &coef[b], &mut g, alpha, tension);
        for l in 0..LANES {
            lateral[l] += e[l];
        }
        super::workspace::scatter_junctions(js, &g, grad);
    }
    lateral
}

simd_kernel! {
/// Apical lengths and the two volume contributions of one junction block, dispatched.
fn lengths_and_volumes(p: &[Lane; 8], f: &[Lane; 4], len: &mut Lane, t0: &mut Lane, t1: &mut Lane) {
    lengths_and_volumes_lanes(p, f, len, t0, t1)
}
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

simd_kernel! {
/// Lateral faces, and the perimeter and volume gradients of one junction block, with
/// `coef = [k_0 + k_1 (perimeter tensions), V_0, V_1 (volume tensions)]` per lane.
fn faces_and_gradients(
    p: &[Lane; 8],
    frames: &[Lane; 4],
    len: &Lane,
    coef: &[Lane; 3],
    g: &mut [Lane; 8],
    alpha: f64,
    tension: f64,
) -> Lane {
    let energy = face_lanes(p, g, alpha, tension);
    perimeter_and_volume_gradients(p, frames, len, coef, g);
    energy
}
}

/// Adds the perimeter and volume gradients of a block to `g`, which holds its face gradient
/// (the second half of [`faces_and_gradients`]; inlined into every kernel that needs them).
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

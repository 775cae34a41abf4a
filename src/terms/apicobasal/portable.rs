//! The portable passes of the fused kernel: junction blocks gathered lane by lane, the arithmetic
//! of [`super::lanes`] dispatched to the widest instruction set the build allows.

use super::lanes::{lengths_and_volumes_lanes, perimeter_and_volume_gradients};
use crate::simd_kernel;
use crate::state::{Junction, Topology, LANES};
use crate::terms::lateral::face_lanes;
use crate::terms::Lane;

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
        crate::terms::workspace::write_corners(cols, j, l, pos);
    }
}

/// Pass 1 over all junction blocks: gather, then apical lengths and volume contributions.
///
/// Everything is gathered before anything is computed: the gather writes lanes with scalar
/// stores, and a vector load of a block whose stores are still in flight cannot be forwarded.
/// Kept out of line: inlined into its caller it measured ~40% slower.
#[inline(never)]
pub(super) fn pass_one(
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
pub(super) fn pass_two(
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
        crate::terms::workspace::scatter_junctions(js, &g, grad);
    }
    lateral
}

simd_kernel! {
/// Apical lengths and the two volume contributions of one junction block, dispatched.
fn lengths_and_volumes(p: &[Lane; 8], f: &[Lane; 4], len: &mut Lane, t0: &mut Lane, t1: &mut Lane) {
    lengths_and_volumes_lanes(p, f, len, t0, t1)
}
}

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

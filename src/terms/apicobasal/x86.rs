//! The x86 passes of the fused [`ApicobasalKernel`](super::ApicobasalKernel), for CPUs with
//! AVX-512 F/DQ/VL or AVX2 (baseline CPUs use the portable passes).
//!
//! The arithmetic is the portable passes' own functions, inlined lane for lane and in the same
//! order, so the results are bit-identical (tested in `tests/simd_levels.rs`, and checked across
//! builds with `examples/kernel_bits.rs`). What changes is how data moves, which was half of the
//! portable kernel's time. The passes are written once, over [`Movers`], the instruction set's
//! way of moving a block's data:
//!
//! - the columns of a junction block (one 32-byte row each) and the two cells' tensions are
//!   loaded as rows and transposed in registers, from the lane-layout indices of
//!   [`JunctionLanes`]; shifts are loaded as vectors, and the cell frames are read from the
//!   topology where they are used instead of being copied per block. The portable gather writes every
//!   lane with a scalar store, and a vector load of lanes still in the store buffer stalls;
//! - the per-cell sums of the cell pass run over cell blocks, eight cells at a time, each lane
//!   adding its ring's entries in ring order as the scalar loop does;
//! - the faces' square roots ([`face_roots`]) move from pass 2 to pass 1, where they overlap the
//!   loads of the following blocks instead of lengthening pass 2's chain (the one division that
//!   turns them into weights, [`weights_from_roots`], stays in pass 2, where the divider is idle);
//! - a junction block's gradient is transposed in registers so that each junction adds its two
//!   columns' four components with one 256-bit add each, in junction order as before.

use super::buffers::FusedBuffers;
use super::lanes::{lengths_and_volumes_lanes, perimeter_and_volume_gradients};
use crate::state::{JunctionLanes, Topology, LANES};
use crate::terms::lateral::{face_gradient, face_roots, weights_from_roots};
use crate::terms::Lane;
use std::arch::x86_64::*;

/// How an instruction set moves a block's data between memory and lanes. Every method is a
/// pure data movement (loads, shuffles, and for [`Movers::scatter`] additions in a fixed order),
/// so any two implementations give the same bits.
///
/// # Safety
/// Each method may only run on a CPU with the implementation's instruction set, with every
/// `base + offset[l]` (padding lanes included, whose offset is 0) in bounds of one allocation.
trait Movers {
    /// Lane `l`: the column whose coordinates start at `base + offset[l]`, as rows
    /// `x_a, y_a, x_b, y_b`; lanes outside `mask` are 0.
    unsafe fn columns(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 4];
    /// Lane `l`: the pair at `base + offset[l]`, as two rows; lanes outside `mask` are 0.
    unsafe fn pairs(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 2];
    /// Lane `l`: `base[offset[l]]`; lanes outside `mask` are 0.
    unsafe fn gather(base: *const f64, offset: &[u32; LANES], mask: u8) -> Lane;
    /// Adds a junction block's gradient `g` to the columns at `gbase`, junction by junction in
    /// lane order and, per junction, first column then second, as the portable scatter does.
    unsafe fn scatter(gbase: *mut f64, jl: &JunctionLanes, g: &[Lane; 8]);
}

/// Pass 1: gathers every junction block's face corners into `pos`, and computes the
/// apical lengths, both volume contributions, and the lateral faces' energies and doubled
/// triangle areas [`face_roots`] (into `roots`, which pass 2 turns into the weights). Returns
/// the lateral energy per lane.
///
/// The face roots belong to pass 2 but need nothing from the cell pass. Here, their square
/// roots overlap the loads of the following blocks; in pass 2 they sat on the critical path
/// (moving two or all four of them back to pass 2 measured 1.2–1.3 × slower overall).
///
/// # Safety
/// As [`Movers`]; `topo` must be the topology of `cols`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn pass_one<M: Movers>(
    cols: &[[f64; 4]],
    topo: &Topology,
    pos: &mut [[Lane; 8]],
    len: &mut [Lane],
    t0: &mut [Lane],
    t1: &mut [Lane],
    roots: &mut [[Lane; 4]],
    (alpha, tension): (f64, f64),
) -> Lane {
    use crate::terms::jslot::*;
    assert_eq!(cols.len(), topo.column_degree.len(), "columns and topology disagree");
    let base: *const f64 = cols.as_ptr().cast();
    let mut lateral = [0.0; LANES];
    for (b, jl) in topo.junction_lanes.iter().enumerate() {
        let p = &mut pos[b];
        let m = jl.mask;
        [p[PAX], p[PAY], p[PBX], p[PBY]] = M::columns(base, &jl.col_offset[0], m);
        let [ax, ay, bx, by] = M::columns(base, &jl.col_offset[1], m);
        let [sx, sy] = &jl.shift;
        for l in 0..LANES {
            p[QAX][l] = ax[l] + sx[l];
            p[QAY][l] = ay[l] + sy[l];
            p[QBX][l] = bx[l] + sx[l];
            p[QBY][l] = by[l] + sy[l];
        }
        lengths_and_volumes_lanes(p, &jl.frames, &mut len[b], &mut t0[b], &mut t1[b]);
        let e;
        (roots[b], e) = face_roots(p, alpha, tension);
        for l in 0..LANES {
            lateral[l] += e[l];
        }
    }
    lateral
}

/// Cell pass: per cell, `p_a = Σ l_a` and `s = Σ t` over the ring in ring order, then the tensions
/// `[2 k_p (p_a − p_0), 2 k_V (v − v0)·h0/6]` into `cell` and `[p_a − p_0, v − v0]` into `dev`.
///
/// # Safety
/// As [`Movers`]; `len` and `tv` must be the flattened pass-1 buffers of `topo` (`LANES` values
/// per junction block; both sides' volume contributions, [`Topology::side_stride`] apart).
#[inline(always)]
unsafe fn cell_pass<M: Movers>(
    topo: &Topology,
    len: &[f64],
    tv: &[f64],
    cell: &mut [[f64; 2]],
    dev: &mut [[f64; 2]],
    (kp, p0): (f64, f64),
    (kv, v0, h6): (f64, f64, f64),
) {
    let n = LANES * topo.junction_lanes.len();
    let stride = topo.side_stride as usize;
    assert!(len.len() >= n && tv.len() >= 2 * stride && stride >= n, "pass-1 buffers shorter than the topology");
    assert!(cell.len() == topo.n_cells() && dev.len() == topo.n_cells());
    for block in &topo.cell_blocks {
        let mut mask = 0u8;
        for (l, &c) in block.cells.iter().enumerate() {
            mask |= u8::from(c != u32::MAX) << l;
        }
        let r0 = block.row_start as usize;
        let rows = r0..r0 + block.sides as usize;
        let (mut pa, mut sa) = ([0.0; LANES], [0.0; LANES]);
        for (js, ss) in topo.slot_junction[rows.clone()].iter().zip(&topo.slot_side_junction[rows]) {
            let (l_a, t) = (M::gather(len.as_ptr(), js, mask), M::gather(tv.as_ptr(), ss, mask));
            for l in 0..LANES {
                pa[l] += l_a[l];
                sa[l] += t[l];
            }
        }
        for (l, &c) in block.cells.iter().enumerate() {
            if c != u32::MAX {
                let (dp, dv) = (pa[l] - p0, h6 * sa[l] - v0);
                cell[c as usize] = [2.0 * kp * dp, 2.0 * kv * dv * h6];
                dev[c as usize] = [dp, dv];
            }
        }
    }
}

/// Pass 2: per junction block, both cells' tensions, the face gradient from the pass-1 roots,
/// the perimeter and volume gradients, and the scatter onto the columns in junction order.
///
/// # Safety
/// As [`Movers`]; `topo` must be the topology of the columns `grad` belongs to, `pos`, `roots`
/// and `len` its pass-1 buffers and `cell` one pair per cell.
#[inline(always)]
unsafe fn pass_two<M: Movers>(
    topo: &Topology,
    pos: &[[Lane; 8]],
    roots: &[[Lane; 4]],
    len: &[Lane],
    cell: &[[f64; 2]],
    grad: &mut [[f64; 4]],
    (alpha, tension): (f64, f64),
) {
    assert_eq!(grad.len(), topo.column_degree.len());
    assert_eq!(cell.len(), topo.n_cells());
    let cbase: *const f64 = cell.as_ptr().cast();
    let gbase: *mut f64 = grad.as_mut_ptr().cast();
    for (b, jl) in topo.junction_lanes.iter().enumerate() {
        let m = jl.mask;
        let [k0, v0] = M::pairs(cbase, &jl.cell_offset[0], m);
        let [k1, v1] = M::pairs(cbase, &jl.cell_offset[1], m);
        let mut coef = [[0.0; LANES], v0, v1];
        for l in 0..LANES {
            coef[0][l] = k0[l] + k1[l];
        }
        // −0 is the identity of addition (+0 is not, for −0), so the compiler drops the face
        // gradient's first additions onto it.
        let mut g = [[-0.0; LANES]; 8];
        face_gradient(&pos[b], &weights_from_roots(&roots[b], tension), &mut g, alpha);
        perimeter_and_volume_gradients(&pos[b], &jl.frames, &len[b], &coef, &mut g);
        M::scatter(gbase, jl, &g);
    }
}

/// The three passes of one evaluation; see [`super::ApicobasalKernel`] for the buffers.
pub(super) struct Passes<'a> {
    /// The columns.
    pub cols: &'a [[f64; 4]],
    /// Their topology.
    pub topo: &'a Topology,
    /// The kernel's buffers.
    pub buf: &'a mut FusedBuffers,
    /// `α = h0²/4` and the lateral tension.
    pub faces: (f64, f64),
    /// `k_p`, `p_0`.
    pub perimeter: (f64, f64),
    /// `k_V`, `v_0`, `h0/6`.
    pub volume: (f64, f64, f64),
}

/// Defines a [`Passes`] method that runs the three passes with `Movers` type `$m`, each pass
/// compiled for `$features` and kept out of line: inlined into one function, the passes share a
/// register allocation and measured 10 % slower (as the portable `pass_one` did, 40 %). The
/// wrappers repeat the passes' argument lists because target features cannot vary with a generic
/// parameter; passing [`Passes`] itself to the passes instead measured 10 % slower in pass 1.
macro_rules! isa_passes {
    ($(#[$doc:meta])* $run:ident, $m:ty, $features:literal) => {
        $(#[$doc])*
        pub(super) unsafe fn $run(self, grad: &mut [[f64; 4]]) -> Lane {
            #[target_feature(enable = $features)]
            #[inline(never)]
            #[allow(clippy::too_many_arguments)]
            unsafe fn one(
                cols: &[[f64; 4]],
                topo: &Topology,
                pos: &mut [[Lane; 8]],
                len: &mut [Lane],
                t0: &mut [Lane],
                t1: &mut [Lane],
                roots: &mut [[Lane; 4]],
                faces: (f64, f64),
            ) -> Lane {
                pass_one::<$m>(cols, topo, pos, len, t0, t1, roots, faces)
            }
            #[target_feature(enable = $features)]
            #[inline(never)]
            unsafe fn cells(
                topo: &Topology,
                len: &[f64],
                tv: &[f64],
                cell: &mut [[f64; 2]],
                dev: &mut [[f64; 2]],
                perimeter: (f64, f64),
                volume: (f64, f64, f64),
            ) {
                cell_pass::<$m>(topo, len, tv, cell, dev, perimeter, volume)
            }
            #[target_feature(enable = $features)]
            #[inline(never)]
            unsafe fn two(
                topo: &Topology,
                pos: &[[Lane; 8]],
                roots: &[[Lane; 4]],
                len: &[Lane],
                cell: &[[f64; 2]],
                grad: &mut [[f64; 4]],
                faces: (f64, f64),
            ) {
                pass_two::<$m>(topo, pos, roots, len, cell, grad, faces)
            }
            let b = self.buf;
            let stride = self.topo.side_stride as usize / LANES;
            let (t0, t1) = b.t.split_at_mut(stride);
            let lateral = one(self.cols, self.topo, &mut b.corners, &mut b.len, t0, t1, &mut b.roots, self.faces);
            let (len, tv) = (b.len.as_flattened(), b.t.as_flattened());
            cells(self.topo, len, tv, &mut b.cell, &mut b.dev, self.perimeter, self.volume);
            two(self.topo, &b.corners, &b.roots, &b.len, &b.cell, grad, self.faces);
            lateral
        }
    };
}

impl Passes<'_> {
    isa_passes!(
        /// Runs the passes with AVX-512 F/DQ/VL, adding the gradient to `grad`; returns the
        /// lateral energy per lane and leaves the per-cell `[p_a − p_0, v − v_0]` in `buf.dev`.
        ///
        /// # Safety
        /// The CPU must have AVX-512 F/DQ/VL, and every buffer must be sized from `topo`, the
        /// topology of `cols` and of `grad`.
        avx512,
        Avx512,
        "avx512f,avx512dq,avx512vl,fma"
    );
    isa_passes!(
        /// As [`Passes::avx512`], with AVX2.
        ///
        /// # Safety
        /// The CPU must have AVX2; buffers as for [`Passes::avx512`].
        avx2,
        Avx2,
        "avx2,fma"
    );
}

/// A lane row as a vector.
#[inline(always)]
unsafe fn ld512(v: &Lane) -> __m512d {
    _mm512_loadu_pd(v.as_ptr())
}

/// A vector as a lane row.
#[inline(always)]
unsafe fn put512(v: __m512d) -> Lane {
    let mut out = [0.0; LANES];
    _mm512_storeu_pd(out.as_mut_ptr(), v);
    out
}

/// AVX-512: a block is one 8-lane vector.
struct Avx512;

impl Movers for Avx512 {
    #[inline(always)]
    unsafe fn columns(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 4] {
        // z[l] = (column l | column l + 4).
        let z = [
            two_columns(base, offset, 0),
            two_columns(base, offset, 1),
            two_columns(base, offset, 2),
            two_columns(base, offset, 3),
        ];
        // (x_a, x_b) and (y_a, y_b) of lanes (0, 1 | 4, 5) and of (2, 3 | 6, 7).
        let (x01, y01) = (_mm512_unpacklo_pd(z[0], z[1]), _mm512_unpackhi_pd(z[0], z[1]));
        let (x23, y23) = (_mm512_unpacklo_pd(z[2], z[3]), _mm512_unpackhi_pd(z[2], z[3]));
        let (a, b) = (_mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15));
        [
            put512(_mm512_maskz_permutex2var_pd(mask, x01, a, x23)),
            put512(_mm512_maskz_permutex2var_pd(mask, y01, a, y23)),
            put512(_mm512_maskz_permutex2var_pd(mask, x01, b, x23)),
            put512(_mm512_maskz_permutex2var_pd(mask, y01, b, y23)),
        ]
    }

    #[inline(always)]
    unsafe fn pairs(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 2] {
        let (a, b) = (four_pairs(base, offset, 0), four_pairs(base, offset, 4));
        let even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14);
        let odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
        [put512(_mm512_maskz_permutex2var_pd(mask, a, even, b)), put512(_mm512_maskz_permutex2var_pd(mask, a, odd, b))]
    }

    #[inline(always)]
    unsafe fn gather(base: *const f64, offset: &[u32; LANES], mask: u8) -> Lane {
        let idx = _mm256_loadu_si256(offset.as_ptr().cast());
        put512(_mm512_mask_i32gather_pd::<8>(_mm512_setzero_pd(), mask, idx, base))
    }

    #[inline(always)]
    unsafe fn scatter(gbase: *mut f64, jl: &JunctionLanes, g: &[Lane; 8]) {
        use crate::terms::jslot::*;
        // Transpose rows (P_ax, P_ay, P_bx, P_by, Q_ax, Q_ay, Q_bx, Q_by) × lanes into one
        // vector per lane: its low half is column P's gradient, its high half column Q's.
        let r = [
            ld512(&g[PAX]),
            ld512(&g[PAY]),
            ld512(&g[PBX]),
            ld512(&g[PBY]),
            ld512(&g[QAX]),
            ld512(&g[QAY]),
            ld512(&g[QBX]),
            ld512(&g[QBY]),
        ];
        // t[2i + o]: rows 2i and 2i + 1 paired, for lanes o, o + 2, o + 4, o + 6.
        let t = [
            _mm512_unpacklo_pd(r[0], r[1]),
            _mm512_unpackhi_pd(r[0], r[1]),
            _mm512_unpacklo_pd(r[2], r[3]),
            _mm512_unpackhi_pd(r[2], r[3]),
            _mm512_unpacklo_pd(r[4], r[5]),
            _mm512_unpackhi_pd(r[4], r[5]),
            _mm512_unpacklo_pd(r[6], r[7]),
            _mm512_unpackhi_pd(r[6], r[7]),
        ];
        let lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
        let hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
        let first = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
        let second = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
        let mut per_lane = [_mm512_setzero_pd(); LANES];
        for o in 0..2 {
            // Column P's and column Q's pairs of lanes (o, o + 4) and (o + 2, o + 6).
            let p0 = _mm512_permutex2var_pd(t[o], lo, t[2 + o]);
            let p2 = _mm512_permutex2var_pd(t[o], hi, t[2 + o]);
            let q0 = _mm512_permutex2var_pd(t[4 + o], lo, t[6 + o]);
            let q2 = _mm512_permutex2var_pd(t[4 + o], hi, t[6 + o]);
            per_lane[o] = _mm512_permutex2var_pd(p0, first, q0);
            per_lane[o + 4] = _mm512_permutex2var_pd(p0, second, q0);
            per_lane[o + 2] = _mm512_permutex2var_pd(p2, first, q2);
            per_lane[o + 6] = _mm512_permutex2var_pd(p2, second, q2);
        }
        for (l, v) in per_lane.iter().enumerate().take(jl.mask.count_ones() as usize) {
            add4(gbase.add(jl.col_offset[0][l] as usize), _mm512_castpd512_pd256(*v));
            add4(gbase.add(jl.col_offset[1][l] as usize), _mm512_extractf64x4_pd::<1>(*v));
        }
    }
}

/// Columns `l` and `l + 4` of a block side by side.
#[inline(always)]
unsafe fn two_columns(base: *const f64, offset: &[u32; LANES], l: usize) -> __m512d {
    let lo = _mm256_loadu_pd(base.add(offset[l] as usize));
    _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo), _mm256_loadu_pd(base.add(offset[l + 4] as usize)))
}

/// Pairs `l .. l + 4` of a block side by side.
#[inline(always)]
unsafe fn four_pairs(base: *const f64, offset: &[u32; LANES], l: usize) -> __m512d {
    let (lo, hi) = (two_pairs(base, offset[l], offset[l + 1]), two_pairs(base, offset[l + 2], offset[l + 3]));
    _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo), hi)
}

/// Pairs at offsets `i` and `j` side by side.
#[inline(always)]
unsafe fn two_pairs(base: *const f64, i: u32, j: u32) -> __m256d {
    let lo = _mm_loadu_pd(base.add(i as usize));
    _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(lo), _mm_loadu_pd(base.add(j as usize)))
}

/// `*p[0..4] += v`.
#[inline(always)]
unsafe fn add4(p: *mut f64, v: __m256d) {
    _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), v));
}

/// AVX2: a block is two 4-lane vectors, lanes 0–3 and 4–7.
struct Avx2;

/// The four values at `base + offset`.
#[inline(always)]
unsafe fn ld256(base: *const f64, offset: u32) -> __m256d {
    _mm256_loadu_pd(base.add(offset as usize))
}

/// Lanes `h .. h + 4` of row `k` of `g`.
#[inline(always)]
unsafe fn half(g: &[Lane; 8], k: usize, h: usize) -> __m256d {
    _mm256_loadu_pd(g[k][h..].as_ptr())
}

/// All-ones in the lanes of `mask >> shift` (four of them), zero elsewhere.
#[inline(always)]
unsafe fn lane_mask4(mask: u8, shift: usize) -> __m256d {
    let bit = |k: usize| -i64::from((mask >> (shift + k)) & 1);
    _mm256_castsi256_pd(_mm256_setr_epi64x(bit(0), bit(1), bit(2), bit(3)))
}

/// The 4 × 4 transpose of rows `r`.
#[inline(always)]
unsafe fn transpose4(r: [__m256d; 4]) -> [__m256d; 4] {
    let (t0, t1) = (_mm256_unpacklo_pd(r[0], r[1]), _mm256_unpackhi_pd(r[0], r[1]));
    let (t2, t3) = (_mm256_unpacklo_pd(r[2], r[3]), _mm256_unpackhi_pd(r[2], r[3]));
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

impl Movers for Avx2 {
    #[inline(always)]
    unsafe fn columns(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 4] {
        let mut out = [[0.0; LANES]; 4];
        for h in [0, 4] {
            let r = [
                ld256(base, offset[h]),
                ld256(base, offset[h + 1]),
                ld256(base, offset[h + 2]),
                ld256(base, offset[h + 3]),
            ];
            let m = lane_mask4(mask, h);
            for (o, v) in out.iter_mut().zip(transpose4(r)) {
                _mm256_storeu_pd(o[h..].as_mut_ptr(), _mm256_and_pd(v, m));
            }
        }
        out
    }

    #[inline(always)]
    unsafe fn pairs(base: *const f64, offset: &[u32; LANES], mask: u8) -> [Lane; 2] {
        let mut out = [[0.0; LANES]; 2];
        for h in [0, 4] {
            // (pair h | pair h + 2) and (pair h + 1 | pair h + 3): unpacking gives lanes in order.
            let a = two_pairs(base, offset[h], offset[h + 2]);
            let b = two_pairs(base, offset[h + 1], offset[h + 3]);
            let m = lane_mask4(mask, h);
            _mm256_storeu_pd(out[0][h..].as_mut_ptr(), _mm256_and_pd(_mm256_unpacklo_pd(a, b), m));
            _mm256_storeu_pd(out[1][h..].as_mut_ptr(), _mm256_and_pd(_mm256_unpackhi_pd(a, b), m));
        }
        out
    }

    #[inline(always)]
    unsafe fn gather(base: *const f64, offset: &[u32; LANES], mask: u8) -> Lane {
        // Scalar loads: AVX2 gathers are slow on several CPUs that lack AVX-512.
        let mut out = [0.0; LANES];
        for (l, o) in out.iter_mut().enumerate() {
            if mask & (1 << l) != 0 {
                *o = *base.add(offset[l] as usize);
            }
        }
        out
    }

    #[inline(always)]
    unsafe fn scatter(gbase: *mut f64, jl: &JunctionLanes, g: &[Lane; 8]) {
        use crate::terms::jslot::*;
        let n = jl.mask.count_ones() as usize;
        for h in [0, 4] {
            // Per lane: column P's gradient, and column Q's.
            let p = transpose4([half(g, PAX, h), half(g, PAY, h), half(g, PBX, h), half(g, PBY, h)]);
            let q = transpose4([half(g, QAX, h), half(g, QAY, h), half(g, QBX, h), half(g, QBY, h)]);
            for k in 0..4.min(n.saturating_sub(h)) {
                add4(gbase.add(jl.col_offset[0][h + k] as usize), p[k]);
                add4(gbase.add(jl.col_offset[1][h + k] as usize), q[k]);
            }
        }
    }
}

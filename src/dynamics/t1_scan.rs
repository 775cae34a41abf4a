//! The T1 criterion's scan of the junctions' lengths (docs/model.md §3), and the lengths
//! themselves.

use crate::geometry::squared_edge_lengths;
use crate::state::Tissue;

/// `ℓ = (l_a + l_b)/2` of every junction.
pub fn junction_lengths(t: &Tissue) -> Vec<f64> {
    let mut out = Vec::new();
    fill_junction_lengths(t, &mut out);
    out
}

/// [`junction_lengths`] into a reused buffer.
fn fill_junction_lengths(t: &Tissue, out: &mut Vec<f64>) {
    out.clear();
    out.extend((0..t.n_junctions()).map(|j| junction_length(t, j)));
}

/// The T1 criterion's scan of the junctions, which skips the junctions that certainly stay far
/// from the threshold.
///
/// Each step it gives `ℓ = (l_a + l_b)/2` of every junction that could be below the threshold
/// and `+∞` for the others, and the merge candidates, the junctions with `ℓ < threshold` and
/// `ℓ < ℓ_prev` (short and shrinking), in junction order. `+∞` in place of a length `ℓ ≥
/// threshold` changes no decision, now or as the next step's `ℓ_prev` (`ℓ < threshold ≤ ℓ_prev`
/// either way), so the merges are those of the exact lengths.
///
/// - A **full scan** computes `l_a²` and `l_b²` of every junction; a junction with
///   `l_a² > 4.0001 threshold²` (or the same for `l_b`) has `ℓ ≥ l_a/2 > threshold` and gets `+∞`
///   without two square roots. It records the positions and every junction's `max(l_a², l_b²)`.
/// - A **partial scan** first finds `M`, the farthest any point (apical or basal) has moved since
///   the full scan. A junction's two ends moved by at most `M` each, so its longer edge is still
///   longer than `max(l_a, l_b) − 2M`; where that exceeds `2.00003 threshold` (above the full
///   scan's `√4.0001 = 2.000025`, and with a relative margin of 10⁻¹² for rounding) the junction
///   gets `+∞` without reading its columns, and the rest are computed as by the full scan.
///
/// A full scan is made on the first step, after any topology change (the tissue's
/// [`Tissue::topology_revision`]), and once `2M` exceeds [`RESCAN_DISTANCE`].
#[derive(Clone, Debug, Default)]
pub(super) struct T1Scan {
    /// Positions at the last full scan.
    snapshot: Vec<[f64; 4]>,
    /// Per junction, `max(l_a², l_b²)` at the last full scan.
    far2: Vec<f64>,
    /// The topology revision of the last full scan, if it still describes the junctions.
    revision: Option<u64>,
    /// Full scans so far.
    full_scans: u64,
}

/// Partial scans go on until the points have moved so far since the last full scan that
/// `2M` exceeds this (a twelfth of a hexagon edge at h0 = 1.5): only junctions shorter than
/// about `2·threshold + 2M` are then computed each step.
const RESCAN_DISTANCE: f64 = 0.05;

impl T1Scan {
    /// This step's lengths into `len` and merge candidates into `candidates`, against the
    /// previous lengths `prev` (a junction without one, made outside the hook, is no candidate).
    pub(super) fn lengths_and_candidates(
        &mut self,
        t: &Tissue,
        threshold: f64,
        prev: &[f64],
        len: &mut Vec<f64>,
        candidates: &mut Vec<Option<u32>>,
    ) {
        let (cols, junctions) = (t.columns(), &t.topology().junctions);
        len.resize(junctions.len(), 0.0);
        candidates.clear();
        let current = self.revision == Some(t.topology_revision())
            && self.snapshot.len() == cols.len()
            && self.far2.len() == junctions.len();
        let moved = if current { max_displacement(cols, &self.snapshot) } else { f64::INFINITY };
        if 2.0 * moved <= RESCAN_DISTANCE {
            let reach = 2.00003 * threshold + 2.0 * moved;
            let bound2 = reach * reach * (1.0 + 1e-12);
            t1_scan_partial(cols, junctions, threshold, prev, &self.far2, bound2, len, candidates);
        } else {
            self.far2.resize(junctions.len(), 0.0);
            t1_scan_full(cols, junctions, threshold, prev, &mut self.far2, len, candidates);
            self.snapshot.clear();
            self.snapshot.extend_from_slice(cols);
            self.revision = Some(t.topology_revision());
            self.full_scans += 1;
        }
    }
}

/// `ℓ` of one junction from its squared lengths, `+∞` beyond the full scan's screen, and the
/// candidate test.
#[inline(always)]
fn scan_one(
    j: usize,
    [a2, b2]: [f64; 2],
    threshold: f64,
    prev: &[f64],
    l: &mut f64,
    candidates: &mut Vec<Option<u32>>,
) {
    let screen = 4.0001 * threshold * threshold;
    // `|`, not `||`: both comparisons are cheap, and nearly every junction passes both.
    if (a2 > screen) | (b2 > screen) {
        *l = f64::INFINITY;
        return;
    }
    *l = mean_length(a2, b2);
    if *l < threshold && prev.get(j).is_some_and(|&p| *l < p) {
        candidates.push(Some(j as u32));
    }
}

crate::simd_kernel! {
    /// The full scan of [`T1Scan`], compiled for the CPU's vector width.
    fn t1_scan_full(
        cols: &[[f64; 4]],
        junctions: &[crate::state::Junction],
        threshold: f64,
        prev: &[f64],
        far2: &mut [f64],
        len: &mut [f64],
        candidates: &mut Vec<Option<u32>>,
    ) {
        for (j, ((junction, l), f)) in junctions.iter().zip(len.iter_mut()).zip(far2.iter_mut()).enumerate() {
            let [a2, b2] = squared_edge_lengths(cols, junction);
            *f = a2.max(b2);
            scan_one(j, [a2, b2], threshold, prev, l, candidates);
        }
    }
}

crate::simd_kernel! {
    /// The partial scan of [`T1Scan`]: junctions whose recorded `max(l_a², l_b²)` exceeds
    /// `bound2` are certainly far.
    #[allow(clippy::too_many_arguments)]
    fn t1_scan_partial(
        cols: &[[f64; 4]],
        junctions: &[crate::state::Junction],
        threshold: f64,
        prev: &[f64],
        far2: &[f64],
        bound2: f64,
        len: &mut [f64],
        candidates: &mut Vec<Option<u32>>,
    ) {
        for (j, ((junction, l), &f)) in junctions.iter().zip(len.iter_mut()).zip(far2).enumerate() {
            if f > bound2 {
                *l = f64::INFINITY;
                continue;
            }
            scan_one(j, squared_edge_lengths(cols, junction), threshold, prev, l, candidates);
        }
    }
}

crate::simd_kernel! {
    /// The farthest any point (apical or basal) of `cols` is from its place in `snapshot`.
    fn max_displacement(cols: &[[f64; 4]], snapshot: &[[f64; 4]]) -> f64 {
        // Lane-wise maxima over blocks of points, then their maximum (exact, in any order); the
        // largest squared distance of a point is that of its apical or its basal end.
        const L: usize = crate::state::LANES;
        let mut m = [0.0f64; L];
        let mut nan = false;
        let mut take = |l: usize, p: &[f64; 4], q: &[f64; 4]| {
            let d: [f64; 4] = std::array::from_fn(|i| p[i] - q[i]);
            let (a, b) = (d[0] * d[0] + d[1] * d[1], d[2] * d[2] + d[3] * d[3]);
            let x = if a > b { a } else { b };
            nan |= a.is_nan() | b.is_nan();
            m[l] = if x > m[l] { x } else { m[l] };
        };
        let n = cols.len().min(snapshot.len());
        let (cols, snapshot) = (&cols[..n], &snapshot[..n]);
        let (pc, qc) = (cols.chunks_exact(L), snapshot.chunks_exact(L));
        let (pr, qr) = (pc.remainder(), qc.remainder());
        for (p, q) in pc.zip(qc) {
            for l in 0..L {
                take(l, &p[l], &q[l]);
            }
        }
        for (l, (p, q)) in pr.iter().zip(qr).enumerate() {
            take(l, p, q);
        }
        if nan {
            return f64::INFINITY;
        }
        m.iter().fold(0.0f64, |a, &b| a.max(b)).sqrt()
    }
}

/// `ℓ = (l_a + l_b)/2` from the squared lengths. Out of line and cold: the T1 scan calls it for
/// the few junctions near the threshold, and as a call it stays a branch the CPU predicts,
/// where inlined the compiler would take both square roots of every junction and select.
/// (Also [`junction_length`]'s formula, outside the scan.)
#[cold]
#[inline(never)]
fn mean_length(a2: f64, b2: f64) -> f64 {
    0.5 * (a2.sqrt() + b2.sqrt())
}

/// `ℓ = (l_a + l_b)/2` of junction `j`.
pub(super) fn junction_length(t: &Tissue, j: usize) -> f64 {
    let [a2, b2] = squared_edge_lengths(t.columns(), &t.topology().junctions[j]);
    mean_length(a2, b2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::T1Settings;
    use crate::{honeycomb, HoneycombSpec};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    /// The partial scans make the decisions of full scans, step by step, while every point
    /// wanders (mostly by little, now and then far), a few junctions shrink through the
    /// threshold, and some of them merge (a topology change the scan must notice).
    #[test]
    fn partial_scans_decide_as_full_scans() {
        let mut t = honeycomb(&HoneycombSpec { nx: 8, ny: 8, h0: 1.5, jitter: 0.02, seed: 3 }).unwrap();
        let threshold = T1Settings::default().threshold;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut kept = T1Scan::default();
        let (mut prev_kept, mut prev_full) = (junction_lengths(&t), junction_lengths(&t));
        let (mut len, mut cand_kept, mut cand_full) = (Vec::new(), Vec::new(), Vec::new());
        let (mut partial, mut full, mut decided, mut merged) = (0, 0, 0, 0);
        for step in 0..600 {
            // Shrink a few junctions: pull the second column of each towards the first.
            for j in [5usize, 40, 77, 120, 150, 181] {
                if let Some(junction) = t.topology().junctions.get(j).copied() {
                    let p = t.columns()[junction.cols[0] as usize];
                    let q = &mut t.columns_mut()[junction.cols[1] as usize];
                    for d in 0..4 {
                        let target = p[d] - junction.shift[d % 2];
                        q[d] = target + 0.985 * (q[d] - target);
                    }
                }
            }
            let sd = if step % 97 == 0 { 0.03 } else { 5e-5 };
            for c in t.columns_mut() {
                for x in c.iter_mut() {
                    *x += sd * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng);
                }
            }
            let before = kept.full_scans;
            kept.lengths_and_candidates(&t, threshold, &prev_kept, &mut len, &mut cand_kept);
            if kept.full_scans == before {
                partial += 1;
            } else {
                full += 1;
            }
            std::mem::swap(&mut prev_kept, &mut len);
            T1Scan::default().lengths_and_candidates(&t, threshold, &prev_full, &mut len, &mut cand_full);
            std::mem::swap(&mut prev_full, &mut len);
            assert_eq!(cand_kept, cand_full, "step {step}");
            for (j, (&k, &f)) in prev_kept.iter().zip(&prev_full).enumerate() {
                assert!(k == f || (k == f64::INFINITY && f >= threshold), "step {step}, junction {j}: {k} against {f}");
            }
            decided += cand_full.len();
            // Merge the first candidate now and then; both chains carry their lengths along.
            if let Some(&Some(j)) = cand_full.first() {
                if step % 3 == 0 {
                    if let Ok((_, edit)) = t.merge_junction(j as usize, 0.0) {
                        edit.apply(&mut prev_kept, |j| junction_length(&t, j));
                        edit.apply(&mut prev_full, |j| junction_length(&t, j));
                        merged += 1;
                    }
                }
            }
        }
        // The test saw what it is about: mostly partial scans, some full ones, candidates, merges.
        assert!(partial > 400 && full > 5 && decided > 10 && merged > 2, "{partial} {full} {decided} {merged}");
    }

    /// The partial scan's margin is twice the largest displacement M: a junction whose two ends
    /// both move towards each other by M shrinks by 2M. Here a junction 0.045 long at the full
    /// scan (above `2.00003·threshold + M`, below `2.00003·threshold + 2M` for M = 0.02) closes to
    /// 0.005 when both its columns move by 0.02: a partial scan (no full one: `2M` = 0.04 is below
    /// the rescan distance) must find it a merge candidate, as a full scan does. A margin of `+M`
    /// would have skipped it.
    #[test]
    fn the_partial_scan_margin_is_twice_the_largest_displacement() {
        let mut t = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.0, seed: 0 }).unwrap();
        let threshold = T1Settings::default().threshold;
        let j = 0usize;
        let junction = t.topology().junctions[j];
        let (a, b) = (junction.cols[0] as usize, junction.cols[1] as usize);
        // Place both columns (apical and basal points alike) symmetrically about the junction's
        // midpoint, `length` apart along it.
        let place = |t: &mut Tissue, length: f64| {
            let (p, q) = (t.columns()[a], t.columns()[b]);
            let d = [q[0] + junction.shift[0] - p[0], q[1] + junction.shift[1] - p[1]];
            let n = d[0].hypot(d[1]);
            let u = [d[0] / n, d[1] / n];
            let mid = [p[0] + 0.5 * d[0], p[1] + 0.5 * d[1]];
            let cols = t.columns_mut();
            for k in 0..2 {
                for side in [0, 2] {
                    cols[a][side + k] = mid[k] - 0.5 * length * u[k];
                    cols[b][side + k] = mid[k] + 0.5 * length * u[k] - junction.shift[k];
                }
            }
        };
        place(&mut t, 0.045);
        let mut scan = T1Scan::default();
        let (mut len, mut candidates) = (Vec::new(), Vec::new());
        let prev = junction_lengths(&t);
        scan.lengths_and_candidates(&t, threshold, &prev, &mut len, &mut candidates);
        assert_eq!(scan.full_scans, 1);
        let m = 0.02;
        let far = scan.far2[j].sqrt();
        assert!(far > 2.00003 * threshold + m && far < 2.00003 * threshold + 2.0 * m, "{far}");
        place(&mut t, 0.045 - 2.0 * m);
        let moved = max_displacement(t.columns(), &scan.snapshot);
        assert!((moved - m).abs() < 1e-12, "{moved}");
        let prev = len.clone();
        scan.lengths_and_candidates(&t, threshold, &prev, &mut len, &mut candidates);
        assert_eq!(scan.full_scans, 1, "a partial scan");
        let (mut full_len, mut full_candidates) = (Vec::new(), Vec::new());
        T1Scan::default().lengths_and_candidates(&t, threshold, &prev, &mut full_len, &mut full_candidates);
        assert_eq!(full_candidates, vec![Some(j as u32)]);
        assert_eq!(candidates, full_candidates, "the partial scan decides as the full one");
        assert!((len[j] - 0.005).abs() < 1e-12, "{}", len[j]);
    }
}

//! Exactness on disordered tissues: every energy term, the fused kernel and the full model
//! against central finite differences and against the reference geometry, on a tissue made by
//! the disorder protocol with cells of 3 to 9 sides (every block width the kernels compile), and
//! with 4-fold columns: junctions with a 4-fold column at one end and at both ends, in the
//! locally edited layout a T1 leaves and in the canonical one. The small-angle term is checked
//! across both of its switches (the threshold angle α0 and the shortest active edge) against an
//! independent evaluation from the cells' corners.

use crate::common;
use common::gradient_error;
use monolayer::geometry::{measure_all, prismatoid_volume};
use monolayer::protocols::{generate_disorder, DisorderSpec};
use monolayer::terms::*;
use monolayer::Tissue;
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;

/// The disordered 144-cell tissue (σ = 0.35, t = 50, seed 3: cells of 4 to 9 sides).
fn disordered() -> Tissue {
    let spec = DisorderSpec { time: 50.0, ..DisorderSpec::paper(12, 12, 3) };
    generate_disorder(&spec, &mut monolayer::dynamics::Silent).unwrap().0
}

/// Side counts present (index = sides).
fn side_histogram(t: &Tissue) -> Vec<usize> {
    let mut h = vec![0; 12];
    for r in t.cells() {
        h[r.len()] += 1;
    }
    h
}

/// Whether both ends of junction `j` are 3-fold.
fn three_fold(t: &Tissue, j: usize) -> bool {
    t.topology().junctions[j].cols.iter().all(|&c| t.topology().column_degree[c as usize] == 3)
}

/// The disordered tissue with a triangle (a 4-sided cell merged down to 3 sides), and 4-fold
/// columns such that some junctions have a 4-fold column at one end and one junction at both.
fn with_four_folds(mut t: Tissue) -> Tissue {
    // A 4-sided cell loses a side: a triangle and a 4-fold column.
    let square = t.cells().iter().position(|r| r.len() == 4).expect("a 4-sided cell");
    let sides: Vec<usize> = (0..t.n_junctions())
        .filter(|&j| t.topology().junctions[j].cells.contains(&(square as u32)) && three_fold(&t, j))
        .collect();
    let merged = sides.into_iter().any(|j| t.merge_junction(j, 0.0).is_ok());
    assert!(merged, "no junction of the 4-sided cell merged");
    // A junction (w, x) from a 4-fold column w to a 3-fold x: merge a junction (x, y) so that x
    // is 4-fold as well.
    let degree = |t: &Tissue, c: u32| t.topology().column_degree[c as usize];
    'outer: for j in 0..t.n_junctions() {
        let [a, b] = t.topology().junctions[j].cols;
        let x = match (degree(&t, a), degree(&t, b)) {
            (4, 3) => b,
            (3, 4) => a,
            _ => continue,
        };
        for k in 0..t.n_junctions() {
            if k != j
                && t.topology().junctions[k].cols.contains(&x)
                && three_fold(&t, k)
                && t.merge_junction(k, 0.0).is_ok()
            {
                break 'outer;
            }
        }
    }
    t
}

/// Moves every point by up to ±0.002 (seeded), so no point sits at a relaxed position.
fn jiggle(mut t: Tissue, seed: u64) -> Tissue {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for c in t.columns_mut() {
        for x in c.iter_mut() {
            *x += rng.random_range(-0.002..0.002);
        }
    }
    t
}

/// The tissues every check runs on, with what they hold.
fn tissues() -> Vec<(&'static str, Tissue)> {
    let base = disordered();
    let edited = jiggle(with_four_folds(base.clone()), 2);
    let mut canonical = edited.clone();
    canonical.canonicalize();
    vec![("disordered", jiggle(base, 1)), ("4-fold, edited layout", edited), ("4-fold, canonical layout", canonical)]
}

#[test]
fn the_tissues_hold_every_side_count_and_four_fold_junctions() {
    let ts = tissues();
    let h = side_histogram(&ts[0].1);
    assert!((4..=9).all(|s| h[s] > 0), "disordered: sides {h:?}");
    for (name, t) in &ts[1..] {
        let h = side_histogram(t);
        assert!((3..=9).all(|s| h[s] > 0), "{name}: sides {h:?}");
        let deg = &t.topology().column_degree;
        let ends = |j: &monolayer::state::Junction| j.cols.iter().filter(|&&c| deg[c as usize] == 4).count();
        let junctions = &t.topology().junctions;
        assert!(junctions.iter().any(|j| ends(j) == 1), "{name}: no junction with one 4-fold end");
        assert!(junctions.iter().any(|j| ends(j) == 2), "{name}: no junction with two 4-fold ends");
    }
    assert!(!ts[1].1.is_canonical() && ts[2].1.is_canonical(), "the edited layout is a T1's, not a compile's");
}

const TOL: f64 = 1e-6;

/// Difference step. The disordered tissue has apical edges down to 7·10⁻⁴, where the
/// small-angle energy curves sharply: the central-difference error there scales as h² (measured:
/// 2.1·10⁻⁴, 2.1·10⁻⁶, 2.2·10⁻⁸ of the largest force at h = 10⁻⁵, 10⁻⁶, 10⁻⁷), so h = 10⁻⁷.
const H: f64 = 1e-7;

fn check(term: impl EnergyTerm + Clone + 'static) {
    for (name, t) in tissues() {
        let err = gradient_error(term.clone(), &t, H);
        assert!(err <= TOL, "{}: {name}: relative gradient error {err:.3e} > {TOL:.0e}", term.components()[0].name());
    }
}

#[test]
fn every_term_gradient_on_disordered_tissues() {
    check(LateralTension { tension: 1.3 });
    check(ApicalPerimeterElasticity { kp: 10.0, p0: 3.1 });
    check(VolumeElasticity { kv: 100.0, v0: 1.0 });
    check(ApicalAreaElasticity { ka: 225.0, a0: 0.6 });
    // Every corner active (α0 = π, no shortest edge): the smooth branch everywhere.
    check(SmallAngleRepulsion::new(1.0, PI, 0.0));
    check(ApicobasalKernel {
        lateral: LateralTension { tension: 1.0 },
        perimeter: ApicalPerimeterElasticity { kp: 10.0, p0: 3.2 },
        volume: VolumeElasticity { kv: 100.0, v0: 1.0 },
    });
}

#[test]
fn line_tension_and_full_model_gradients_on_disordered_tissues() {
    for (name, t) in tissues() {
        assert!(t.junction_tensions().is_some(), "{name}: the disorder tissue carries its tensions");
        let err = gradient_error(LineTension, &t, H);
        assert!(err <= TOL, "line tension: {name}: {err:.3e}");
        for qa0 in [3.0, 3.95] {
            let model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0 }, t.h0());
            let err = common::model_gradient_error(
                model.with(LineTension).with(SmallAngleRepulsion::new(1.0, PI, 0.0)),
                &t,
                H,
            );
            assert!(err <= TOL, "full model at q_a0 = {qa0}: {name}: {err:.3e}");
        }
    }
}

#[test]
fn kernels_match_the_reference_geometry_on_disordered_tissues() {
    for (name, t) in tissues() {
        let cells = measure_all(&t);
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{name}: {what}: {a} vs {b}")
        };
        let lateral: f64 = cells.iter().map(|c| 0.5 * c.lateral_area).sum();
        close(Model::new().with(LateralTension::default()).evaluation(&t).total, lateral, "lateral area");
        let v2: f64 = cells.iter().map(|c| c.volume * c.volume).sum();
        close(Model::new().with(VolumeElasticity { kv: 1.0, v0: 0.0 }).evaluation(&t).total, v2, "Σ v²");
        let p2: f64 = cells.iter().map(|c| c.apical_perimeter * c.apical_perimeter).sum();
        close(Model::new().with(ApicalPerimeterElasticity { kp: 1.0, p0: 0.0 }).evaluation(&t).total, p2, "Σ p²");
        let a2: f64 = cells.iter().map(|c| c.apical_area * c.apical_area).sum();
        close(Model::new().with(ApicalAreaElasticity { ka: 1.0, a0: 0.0 }).evaluation(&t).total, a2, "Σ a²");
        // The fused kernel is the sum of its three terms.
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.8 };
        close(
            Model::monolayer(&p, t.h0()).evaluation(&t).total,
            Model::separate(&p, t.h0()).evaluation(&t).total,
            "fused",
        );
        for (c, g) in cells.iter().enumerate() {
            assert!((prismatoid_volume(&t, c) - g.volume).abs() < 1e-13, "{name}: cell {c} prismatoid volume");
        }
        // The apical and basal polygons tile the box.
        let bx = t.periodic_box();
        close(cells.iter().map(|c| c.apical_area).sum(), bx.area(), "apical tiling");
        close(cells.iter().map(|c| c.basal_area).sum(), bx.area(), "basal tiling");
    }
}

/// Every apical corner of every cell: `(cos α, shorter of its two edges)`.
fn corners(t: &Tissue) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for c in 0..t.n_cells() {
        let p: Vec<[f64; 4]> = t.cell_points(c).collect();
        let n = p.len();
        for i in 0..n {
            let (a, b, z) = (p[i], p[(i + 1) % n], p[(i + n - 1) % n]);
            let e1 = [b[0] - a[0], b[1] - a[1]];
            let e2 = [z[0] - a[0], z[1] - a[1]];
            let (l1, l2) = (e1[0].hypot(e1[1]), e2[0].hypot(e2[1]));
            out.push(((e1[0] * e2[0] + e1[1] * e2[1]) / (l1 * l2), l1.min(l2)));
        }
    }
    out
}

/// A threshold in the middle of the widest gap of `values` near their `q`-quantile, and the gap.
fn threshold_in_gap(mut values: Vec<f64>, q: f64) -> (f64, f64) {
    values.sort_by(f64::total_cmp);
    let k = (q * values.len() as f64) as usize;
    let (lo, hi) = (k.saturating_sub(20), (k + 20).min(values.len() - 1));
    let i = (lo..hi).max_by(|&a, &b| (values[a + 1] - values[a]).total_cmp(&(values[b + 1] - values[b]))).unwrap();
    (0.5 * (values[i] + values[i + 1]), values[i + 1] - values[i])
}

/// Across both switches: α0 and `min_edge` set so that some corners are active, some are too
/// wide, and some sharp ones are off because an edge is shorter than `min_edge`. The kernel's
/// energy must equal the sum over the active corners evaluated here from the corners alone, and
/// its gradient must match central differences (no corner is within the difference step of a
/// switch).
#[test]
fn small_angle_switches_at_alpha0_and_min_edge() {
    for (name, t) in tissues() {
        let cs = corners(&t);
        let (cos0, angle_gap) = threshold_in_gap(cs.iter().map(|c| c.0).collect(), 0.7);
        let (min_edge, edge_gap) = threshold_in_gap(cs.iter().map(|c| c.1).collect(), 0.2);
        assert!(angle_gap > 1e-5 && edge_gap > 1e-5, "{name}: gaps {angle_gap:e}, {edge_gap:e}");
        let alpha0 = cos0.acos();
        let active: Vec<&(f64, f64)> = cs.iter().filter(|c| c.0 > cos0 && c.1 >= min_edge).collect();
        let sharp_but_short = cs.iter().filter(|c| c.0 > cos0 && c.1 < min_edge).count();
        let wide = cs.iter().filter(|c| c.0 <= cos0).count();
        assert!(
            active.len() > 50 && sharp_but_short > 20 && wide > 50,
            "{name}: {} {sharp_but_short} {wide}",
            active.len()
        );
        let k_alpha = 1.7;
        let reference: f64 = active.iter().map(|c| k_alpha * (c.0 - cos0)).sum();
        let term = SmallAngleRepulsion::new(k_alpha, alpha0, min_edge);
        let kernel = Model::new().with(term).evaluation(&t).total;
        assert!((kernel - reference).abs() <= 1e-11 * reference, "{name}: kernel {kernel} vs corners {reference}");
        let err = gradient_error(term, &t, H);
        assert!(err <= TOL, "{name}: small-angle gradient across the switches: {err:.3e}");
    }
}

//! The cost study at `smoke` (CI's small version of `figures/quick/cost.svg`): the trends the study
//! rests on are monotone, the Euler stability limit agrees with 2/λ_max where the model is smooth,
//! and the Pareto front is the set of undominated points.

use monolayer::analysis::pareto::pareto_front;
use monolayer::cache::RunCache;
use monolayer::figures::figure;
use monolayer::scene::Integrator;
use monolayer::studies::cost::{knobs, points, stability_limits, Point};
use monolayer::studies::Preset;
use monolayer::studies::RunSet;

fn by_knob<'a>(points: &'a [Point], name: &str) -> Vec<&'a Point> {
    points.iter().filter(|p| p.knob == name).collect()
}

/// Errors strictly fall along the knob's points (ordered from cheap to accurate). Every error is
/// positive except perhaps the most accurate point's: an observable quadratic in the residual (the
/// energy at a FIRE tolerance of 1e-8 differs from the reference's by ~1e-16 per cell) may agree
/// with the reference to the last bit there.
fn assert_falls(points: &[&Point], observables: &[usize], what: &str) {
    for &k in observables {
        let e: Vec<f64> = points.iter().map(|p| p.error[k]).collect();
        let (last, rest) = e.split_last().expect("a knob has points");
        assert!(rest.iter().all(|x| x.is_finite() && *x > 0.0), "{what}: observable {k}: {e:?}");
        assert!(last.is_finite() && *last >= 0.0, "{what}: observable {k}: {e:?}");
        assert!(e.windows(2).all(|w| w[1] < w[0]), "{what}: error of observable {k} does not fall: {e:?}");
    }
}

#[test]
fn smoke_study_trends_are_monotone_and_the_stability_limit_matches_the_hessian() {
    let dir = std::env::temp_dir().join(format!("monolayer-cost-{}", std::process::id()));
    let cache = RunCache::new(&dir);
    let def = figure("cost").unwrap();
    let parts = (def.parts)(Preset::Smoke);
    let scenes = parts.scenes();
    let results = cache.run_all(&scenes, 2, false, &|_, _| {}).unwrap();
    let inputs = RunSet { preset: Preset::Smoke, parts: &parts, scenes: &scenes, results: &results, cache: &cache };
    let pts = points(&inputs).unwrap();
    super::figures::assert_prints(def.id, &(def.render)(&inputs).unwrap().svg);
    let names: Vec<&str> = knobs(Preset::Smoke).iter().map(|k| k.name).collect();
    assert_eq!(names, ["Euler Δt (t = 20)", "relaxation time", "FIRE tolerance"]);
    // q_a, q_b and the energy per cell (ρ cannot change at fixed topology: its error is 0), and
    // the two Lewis slopes where Δt is not the knob: they are defined on the disordered scene
    // alone (the ordered one has hexagons only), whose Δt = 4e-3 run restarts at 2e-3 and then
    // equals the 2e-3 run.
    let qa_qb_w = [0, 1, 3];
    let with_lewis = [0, 1, 3, 4, 5];
    // Δt = 4e-3 … 5e-4 against 1e-4: first-order convergence of Euler at a fixed time.
    let dt = by_knob(&pts, names[0]);
    assert_falls(&dt, &qa_qb_w, "Euler Δt");
    let ratio = dt[2].error[3] / dt[3].error[3];
    assert!((1.5..3.0).contains(&ratio), "halving Δt should about halve the error of w: ratio {ratio}");
    // t = 2 … 20 against t = 80: q_a, q_b and w/N fall strictly. The Lewis slopes are fits over
    // the side classes, which approach their limit without being monotone in t (measured at
    // PHYSICS_VERSION 5: errors 2.4e-4, 3.6e-4, 2.0e-4, 4.3e-5): the longest relaxation is the
    // most accurate, and they fall strictly along the FIRE tolerance below.
    let relax = by_knob(&pts, names[1]);
    assert_falls(&relax, &qa_qb_w, "relaxation time");
    for k in [4, 5] {
        let e: Vec<f64> = relax.iter().map(|p| p.error[k]).collect();
        let best = e.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(*e.last().unwrap() == best && best > 0.0, "relaxation time: Lewis error {k}: {e:?}");
    }
    // FIRE tolerance 1e-2 … 1e-8 against 1e-11, each run converged to its tolerance.
    let fire = by_knob(&pts, names[2]);
    assert_falls(&fire, &with_lewis, "FIRE tolerance");
    for p in &fire {
        assert!(p.diagnostics.fire_residual.unwrap() <= p.protocol.fire.unwrap(), "{p:?}");
    }
    for p in &pts {
        assert_eq!(p.error[2], 0.0, "ρ changed at fixed topology: {p:?}");
        assert!(p.wall_seconds > 0.0, "every point timed");
    }
    // The ordered tissue (no angle term, no short edges): Euler's limit is 2/λ_max within the
    // ladder's factor √2.
    let limits = stability_limits(&inputs).unwrap();
    let (_, ordered) = limits.iter().find(|(n, _)| n.starts_with("ordered")).unwrap();
    let predicted = 2.0 / ordered.lambda_max;
    assert!(
        ordered.measured <= 1.05 * predicted && ordered.unstable >= 0.95 * predicted,
        "stable {} / unstable {} vs 2/λ_max {predicted}",
        ordered.measured,
        ordered.unstable
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_pareto_front_keeps_exactly_the_undominated_points() {
    let pts = [(1.0, 5.0), (2.0, 3.0), (2.5, 4.0), (3.0, 1.0), (4.0, 1.0), (0.5, 9.0), (5.0, 0.5)];
    let front = pareto_front(&pts);
    assert_eq!(front, vec![(0.5, 9.0), (1.0, 5.0), (2.0, 3.0), (3.0, 1.0), (5.0, 0.5)]);
    for p in &pts {
        let dominated = pts.iter().any(|q| q.0 <= p.0 && q.1 <= p.1 && q != p);
        assert_eq!(!dominated, front.contains(p), "{p:?}");
    }
}

/// The mechanics half at `smoke`: on one prepared tissue, the errors of G and of the mean barrier
/// fall with the Euler relaxation time and with the FIRE tolerance, FIRE converges to each
/// tolerance (closing edges held), and every point is timed and finite.
#[test]
fn smoke_mechanics_study_errors_fall_with_relaxation_time_and_fire_tolerance() {
    use monolayer::studies::cost_mechanics as cm;
    let dir = std::env::temp_dir().join(format!("monolayer-cost-mech-{}", std::process::id()));
    let cache = RunCache::new(&dir);
    let def = figure("cost_mechanics").unwrap();
    let parts = (def.parts)(Preset::Smoke);
    let scenes = parts.scenes();
    let results = cache.run_all(&scenes, 2, false, &|_, _| {}).unwrap();
    let inputs = RunSet { preset: Preset::Smoke, parts: &parts, scenes: &scenes, results: &results, cache: &cache };
    let (pts, reference) = cm::points(&inputs).unwrap();
    super::figures::assert_prints(def.id, &(def.render)(&inputs).unwrap().svg);
    let g = reference.values[0][0][0];
    assert!(g > 100.0, "G/w0 at 3.95 is of order 300 (Fig. 3b): {g}");
    assert!(reference.diagnostics.0 <= 1e-10, "the reference is converged: {}", reference.diagnostics.0);
    // G (observable 0) and the mean barrier (3) along the FIRE tolerance; the mean barrier along
    // the Euler relaxation time. Euler's G is not monotone in t: Euler chatters where an edge
    // closes (its residual max|F| rises from 0.20 at t = 10 to 0.42 at t = 20), which puts a
    // floor under its error (measured at PHYSICS_VERSION 5: 18.8, 9.3, 2.6, 1.3, 2.9 w0 for
    // t = 1 … 20); it must fall at least five-fold from t = 1 to its best point at t ≥ 10.
    let euler_g: Vec<f64> = pts.iter().filter(|p| p.knob == "Euler relaxation time").map(|p| p.error[0]).collect();
    let best_late = euler_g[3..].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        euler_g[0] > 5.0 * best_late && euler_g.windows(2).take(3).all(|w| w[1] < w[0]),
        "Euler G error {euler_g:?}"
    );
    for (knob, n, observables) in [("Euler relaxation time", 5, &[3][..]), ("FIRE tolerance", 4, &[0, 3][..])] {
        let pts: Vec<&cm::Point> = pts.iter().filter(|p| p.knob == knob).collect();
        assert_eq!(pts.len(), n);
        for &k in observables {
            let e: Vec<f64> = pts.iter().map(|p| p.error[k]).collect();
            assert!(e.windows(2).all(|w| w[1] < w[0]) && e[n - 1] > 0.0, "{knob}: error of observable {k}: {e:?}");
        }
    }
    for p in pts.iter().filter(|p| p.knob == "FIRE tolerance") {
        let Integrator::Fire { ftol, .. } = p.protocol.relax else { panic!("{p:?}") };
        assert!(p.diagnostics.0 <= ftol, "FIRE converged to its tolerance: {p:?}");
    }
    for p in &pts {
        assert!(p.wall_seconds > 0.0 && p.diagnostics.0.is_finite(), "{p:?}");
        assert!(p.error.iter().all(|x| x.is_finite()), "{p:?}");
        assert!(p.noise.iter().all(|x| *x == 0.0), "one seed, one tissue: no noise: {p:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

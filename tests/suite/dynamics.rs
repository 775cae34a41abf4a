//! Euler and FIRE: same minimum, FIRE far cheaper, blow-up reported as an error naming Δt.

use crate::common;
use common::jittered;
use monolayer::dynamics::*;
use monolayer::error::DynamicsError;
use monolayer::geometry::measure_all;
use monolayer::terms::{Model, MonolayerParams};

fn model(qa0: f64) -> Model {
    Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0 }, 1.5)
}

#[test]
fn euler_and_fire_reach_the_same_minimum_and_fire_is_far_cheaper() {
    for qa0 in [3.0, 3.5] {
        let start = jittered(6, 6, 1.5, 0.05, 3);
        let (mut a, mut b) = (start.clone(), start);
        let s = EulerSettings { dt: 1e-3, time: 100.0, guard: StabilityGuard::default() };
        let re = euler(&mut a, &mut model(qa0), &s, &mut NoHook, &mut Silent).unwrap();
        let rf = fire(&mut b, &mut model(qa0), &FireSettings::with_ftol(1e-9), &mut Silent).unwrap();
        assert!(re.max_force < 1e-7, "euler not relaxed: {}", re.max_force);
        assert!(rf.max_force <= 1e-9);
        assert!((re.energy - rf.energy).abs() < 1e-9 * re.energy, "{} vs {}", re.energy, rf.energy);
        // Below q = 3.72 the minimum is the regular honeycomb (up to a translation): compare shapes.
        for (ga, gb) in measure_all(&a).iter().zip(measure_all(&b).iter()) {
            assert!((ga.apical_shape_index() - gb.apical_shape_index()).abs() < 1e-6);
            assert!((ga.volume - gb.volume).abs() < 1e-8);
        }
        assert!(
            rf.evaluations * 20 < re.evaluations,
            "FIRE {} evaluations vs Euler {}",
            rf.evaluations,
            re.evaluations
        );
    }
}

#[test]
fn euler_energy_never_rises_without_noise() {
    struct Watch(f64, u64);
    impl Observer for Watch {
        fn observe(&mut self, _: u64, _: f64, e: &monolayer::terms::Evaluation) {
            if e.total > self.0 + 1e-12 * self.0.abs() {
                self.1 += 1;
            }
            self.0 = e.total;
        }
    }
    let mut t = jittered(6, 6, 1.5, 0.08, 4);
    let mut w = Watch(f64::INFINITY, 0);
    let s = EulerSettings { dt: 1e-3, time: 20.0, guard: StabilityGuard::default() };
    euler(&mut t, &mut model(3.9), &s, &mut NoHook, &mut w).unwrap();
    assert_eq!(w.1, 0, "energy rose in {} steps", w.1);
}

#[test]
fn euler_beyond_the_stability_limit_is_an_error_naming_dt() {
    let mut t = jittered(6, 6, 1.5, 0.05, 5);
    let s = EulerSettings { dt: 0.05, time: 100.0, guard: StabilityGuard::default() };
    let err = euler(&mut t, &mut model(3.0), &s, &mut NoHook, &mut Silent).unwrap_err();
    assert!(matches!(err, DynamicsError::Unstable { dt, .. } if dt == 0.05), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("Δt = 0.05") && msg.contains("reduce Δt"), "{msg}");
}

#[test]
fn fire_out_of_budget_is_an_error() {
    let mut t = jittered(6, 6, 1.5, 0.05, 6);
    let s = FireSettings { max_steps: 10, ..FireSettings::with_ftol(1e-12) };
    let err = fire(&mut t, &mut model(3.0), &s, &mut Silent).unwrap_err();
    assert!(matches!(err, DynamicsError::NotConverged { steps: 10, .. }), "{err:?}");
    assert!(err.to_string().contains("above the tolerance 1.0e-12"));
}

/// A FIRE run says why it ended, with the state and force it reached: the step budget, the
/// caller's watch, or convergence; the same run through `fire` is the not-converged error.
#[test]
fn fire_reports_why_it_ended() {
    let start = jittered(6, 6, 1.5, 0.05, 6);
    let (mut a, mut b, mut c) = (start.clone(), start.clone(), start.clone());
    let budget = FireSettings { max_steps: 10, ..FireSettings::with_ftol(1e-12) };
    let r = fire_watched(&mut a, &mut model(3.0), &budget, &mut Silent, &[], &mut |_, _| false).unwrap();
    assert_eq!((r.termination, r.report.steps), (Termination::StepLimit, 10));
    assert!(r.report.max_force > 1e-12 && r.report.max_force.is_finite());
    let plain = fire(&mut b, &mut model(3.0), &budget, &mut Silent).unwrap_err();
    assert!(
        matches!(plain, DynamicsError::NotConverged { steps: 10, max_force, .. } if max_force == r.report.max_force)
    );
    assert_eq!(a.columns(), b.columns(), "both end in the same state");
    let stopped =
        fire_watched(&mut c, &mut model(3.0), &FireSettings::with_ftol(1e-9), &mut Silent, &[], &mut |step, _| {
            step == 7
        })
        .unwrap();
    assert_eq!((stopped.termination, stopped.report.steps), (Termination::Stopped, 7));
    let mut d = start.clone();
    let done =
        fire_watched(&mut d, &mut model(3.0), &FireSettings::with_ftol(1e-6), &mut Silent, &[], &mut |_, _| false)
            .unwrap();
    assert_eq!(done.termination, Termination::Converged);
    assert!(done.report.max_force <= 1e-6);
}

#[test]
fn same_input_same_bits() {
    let run = || {
        let mut t = jittered(6, 6, 1.5, 0.05, 7);
        fire(&mut t, &mut model(3.9), &FireSettings::with_ftol(1e-8), &mut Silent).unwrap();
        t.columns().to_vec()
    };
    let (a, b) = (run(), run());
    assert!(a.iter().flatten().zip(b.iter().flatten()).all(|(x, y)| x.to_bits() == y.to_bits()));
}

/// On a 4 × 4 tissue a T1 resolution can need a ring that winds around the periodic box: the
/// resolution waits (the column stays 4-fold) instead of aborting the run, and the tissue handed
/// on is valid. With this seed the run meets such resolutions (16 479 attempts wait in all).
#[test]
fn tiny_tissues_postpone_resolutions_the_box_cannot_hold() {
    let spec =
        monolayer::protocols::DisorderSpec { time: 1000.0, ..monolayer::protocols::DisorderSpec::paper(4, 4, 1) };
    let (tissue, report) = monolayer::protocols::generate_disorder(&spec, &mut monolayer::dynamics::Silent).unwrap();
    assert!(report.t1_count > 1000, "{report:?}");
    let state = monolayer::state::StateFile::from_tissue(&tissue, None);
    assert!(state.spare_columns.is_empty());
    state.into_tissue().expect("a valid tissue");
}

/// The Lanczos λ_max of the stability analysis is the largest eigenvalue of the whole Hessian:
/// on a relaxed 4 × 4 tissue (128 coordinates) the dense finite-difference Hessian, symmetrised
/// and diagonalised by nalgebra, has the same largest eigenvalue to 10⁻⁶; the iteration
/// resolves it in fewer products than coordinates; and a budget too small for the tolerance is
/// an error that names the setting.
#[test]
fn the_lanczos_lambda_max_is_the_largest_eigenvalue_of_the_dense_hessian() {
    use monolayer::analysis::stability::{lambda_max, LanczosSettings};
    let mut t = jittered(4, 4, 1.5, 0.05, 2);
    let mut m = model(3.8);
    fire(&mut t, &mut m, &FireSettings::with_ftol(1e-9), &mut Silent).unwrap();
    let n = 4 * t.n_columns();
    let eps = 1e-6;
    let mut dense = nalgebra::DMatrix::zeros(n, n);
    for i in 0..n {
        let mut grad_at = |sign: f64| {
            let mut s = t.clone();
            s.columns_mut()[i / 4][i % 4] += sign * eps;
            m.evaluation(&s).gradient.concat()
        };
        let (gp, gm) = (grad_at(1.0), grad_at(-1.0));
        for j in 0..n {
            dense[(j, i)] = (gp[j] - gm[j]) / (2.0 * eps);
        }
    }
    let asymmetry = (&dense - dense.transpose()).abs().max() / dense.abs().max();
    assert!(asymmetry < 1e-6, "the finite-difference Hessian is not symmetric: {asymmetry:e}");
    let exact = nalgebra::SymmetricEigen::new((&dense + dense.transpose()) / 2.0).eigenvalues.max();
    let settings = LanczosSettings::default();
    let l = lambda_max(&t, &mut m, &settings).unwrap();
    assert!((l.value - exact).abs() <= 1e-6 * exact, "Lanczos {} vs dense {exact}", l.value);
    assert!(l.residual <= settings.tolerance * l.value && l.iterations < n, "{l:?} ({n} coordinates)");
    let short = LanczosSettings { max_iterations: 3, ..settings };
    let e = lambda_max(&t, &mut m, &short).unwrap_err();
    assert_eq!(e.iterations, 3);
    assert!(e.to_string().contains("LanczosSettings.max_iterations"), "{e}");
}

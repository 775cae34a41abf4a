//! Hard cases stay numerically stable (each is also `monolayer hard-case NAME`).

use crate::common;
use monolayer::dynamics::*;
use monolayer::error::DynamicsError;
use monolayer::protocols::hard_cases::{hard_case, HARD_CASES};
use monolayer::terms::{Model, MonolayerParams};
use serde_json::Value;

fn run(name: &str) -> Value {
    hard_case(name).unwrap().run(1).unwrap()
}

/// No NaN, no inverted cell, volumes in [0.9, 1.1].
fn assert_healthy(h: &Value, what: &str) {
    assert_eq!(h["finite"], true, "{what}: {h}");
    assert!(h["min_area"].as_f64().unwrap() > 0.0, "{what}: {h}");
    let (lo, hi) = (h["min_volume"].as_f64().unwrap(), h["max_volume"].as_f64().unwrap());
    assert!(lo >= 0.9 && hi <= 1.1, "{what}: volumes in [{lo}, {hi}]");
}

#[test]
fn large_target_shape_index_with_and_without_the_angle_term() {
    let r = run("large-qa0");
    let (without, with) = (&r["without_angle_term"], &r["with_angle_term"]);
    assert_healthy(without, "q_a0 = 4.2 without the angle term");
    assert_healthy(with, "q_a0 = 4.2 with the angle term");
    let (n0, n1) = (without["self_overlapping"].as_u64().unwrap(), with["self_overlapping"].as_u64().unwrap());
    eprintln!("self-overlapping apical polygons at q_a0 = 4.2: {n0} without, {n1} with the angle term");
    assert!(n0 > 0, "the case should produce overlaps without the guard");
    assert!(2 * n1 < n0, "the angle term removes most overlaps: {n1} vs {n0}");
}

#[test]
fn perimeter_modulus_down_to_a_thousandth() {
    let r = run("soft-perimeter");
    let runs = r["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 5);
    for h in runs {
        assert_healthy(h, &format!("k_p = {}", h["kp"]));
    }
}

#[test]
fn four_fold_column_held_through_a_fixed_topology_relaxation() {
    let h = run("held-four-fold");
    assert_healthy(&h, "held 4-fold column");
    assert_eq!(h["four_fold_before"], 1);
    assert_eq!(h["four_fold_after"], 1);
}

#[test]
fn many_simultaneous_t1s() {
    let h = run("simultaneous-t1s");
    assert_healthy(&h, "simultaneous T1s");
    assert_eq!(h["merged_in_one_step"], 144, "{h}");
    assert_eq!(h["four_fold_left"], 0);
    assert!(h["t1s_total"].as_u64().unwrap() >= 144);
}

#[test]
fn euler_beyond_the_limit_is_reported_not_computed() {
    let h = run("euler-beyond-limit");
    assert_eq!(h["detected"], true);
    assert!(h["error"].as_str().unwrap().contains("Δt = 0.01"));
}

#[test]
fn an_instability_growing_from_rest_is_caught_by_the_energy_rise() {
    // From a relaxed tissue the forces are ~1e-10, so no single step moves far: the growing
    // oscillation must be recognised from the energy before it becomes garbage.
    let mut t = common::jittered(8, 8, 1.5, 0.05, 3);
    let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.0 }, 1.5);
    fire(&mut t, &mut model, &FireSettings::with_ftol(1e-10), &mut Silent).unwrap();
    let s = EulerSettings { dt: 0.03, time: 10.0, guard: StabilityGuard::default() };
    let err = euler(&mut t, &mut model, &s, &mut NoHook, &mut Silent).unwrap_err();
    match &err {
        DynamicsError::Unstable { reason, step, .. } => {
            assert!(reason.contains("energy rose"), "{err}");
            assert!(*step > 5, "caught at step {step}");
        }
        other => panic!("{other:?}"),
    }
    assert!(t.columns().iter().flatten().all(|x| x.is_finite()));
}

#[test]
fn every_case_is_listed_with_a_description() {
    assert_eq!(HARD_CASES.len(), 5);
    assert!(HARD_CASES.iter().all(|c| !c.about.is_empty()));
    assert!(hard_case("nonsense").unwrap_err().to_string().contains("large-qa0"));
}

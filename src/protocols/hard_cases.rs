//! Hard cases that must stay numerically stable (issue: "hard cases stay numerically stable").
//!
//! Each is a named scene with a fixed protocol, runnable as `monolayer hard-case NAME`, and
//! asserted in `tests/suite/hard_cases.rs`. Reports are JSON so that the CLI and the tests read the same
//! numbers.

use super::{generate_disorder, DisorderSpec};
use crate::dynamics::{euler, EulerSettings, Silent, StabilityGuard, StepHook, T1Settings, TissueDynamics};
use crate::error::DynamicsError;
use crate::geometry::measure_all;
use crate::observables::{self_overlapping_cells, ShapeSummary};
use crate::state::{honeycomb, HoneycombSpec, Tissue};
use crate::terms::{Model, MonolayerParams, SmallAngleRepulsion, PAPER_KP, PAPER_KV};
use anyhow::{bail, Result};
use serde_json::{json, Value};

/// A named hard case.
#[derive(Clone, Copy, Debug)]
pub struct HardCase {
    /// Name on the command line.
    pub name: &'static str,
    /// What it checks.
    pub about: &'static str,
    run: fn(u64) -> Result<Value>,
}

impl HardCase {
    /// Runs the case with a seed.
    pub fn run(&self, seed: u64) -> Result<Value> {
        (self.run)(seed)
    }
}

/// Every hard case.
pub const HARD_CASES: &[HardCase] = &[
    HardCase {
        name: "large-qa0",
        about: "q_a0 = 4.2 from a disordered start with T1s, with and without the small-angle term: no NaN, \
                no inverted cell, volumes in [0.9, 1.1], self-overlaps counted",
        run: large_qa0,
    },
    HardCase {
        name: "soft-perimeter",
        about: "k_p from 10 down to 0.001 at q_a0 = 3.9 with T1s: finite, volumes kept",
        run: soft_perimeter,
    },
    HardCase {
        name: "held-four-fold",
        about: "a 4-fold column held through a whole fixed-topology relaxation",
        run: held_four_fold,
    },
    HardCase {
        name: "simultaneous-t1s",
        about: "many junctions below the T1 threshold in the same step",
        run: simultaneous_t1s,
    },
    HardCase {
        name: "euler-beyond-limit",
        about: "Euler at Δt = 0.01 (beyond the stability limit): reported as an error naming Δt",
        run: euler_beyond_limit,
    },
];

/// Looks a case up by name.
pub fn hard_case(name: &str) -> Result<&'static HardCase> {
    match HARD_CASES.iter().find(|c| c.name == name) {
        Some(c) => Ok(c),
        None => bail!(
            "unknown hard case {name:?}; the cases are: {}",
            HARD_CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Cell-level sanity of a tissue: the worst numbers a hard case reports.
fn health(t: &Tissue, model: &mut Model) -> Value {
    let cells = measure_all(t);
    let e = model.evaluation(t);
    let vmin = cells.iter().map(|g| g.volume).fold(f64::INFINITY, f64::min);
    let vmax = cells.iter().map(|g| g.volume).fold(f64::NEG_INFINITY, f64::max);
    let amin = cells.iter().map(|g| g.apical_area.min(g.basal_area)).fold(f64::INFINITY, f64::min);
    json!({
        "finite": e.total.is_finite() && e.max_force().is_finite()
            && t.columns().iter().flatten().all(|x| x.is_finite()),
        "energy": e.reported,
        "max_force": e.max_force(),
        "min_volume": vmin,
        "max_volume": vmax,
        "min_area": amin,
        "self_overlapping": self_overlapping_cells(t),
        "rho": ShapeSummary::of(t).rho,
    })
}

fn disordered_start(seed: u64) -> Result<Tissue> {
    Ok(generate_disorder(&DisorderSpec { time: 30.0, ..DisorderSpec::paper(12, 12, seed) }, &mut Silent)?.0)
}

fn relax_with_t1s(t: &mut Tissue, model: &mut Model, time: f64) -> Result<u64> {
    let mut d = TissueDynamics::new(Some(T1Settings::default()), None, 0);
    let s = EulerSettings { dt: 1e-3, time, guard: StabilityGuard::default() };
    Ok(euler(t, model, &s, &mut d, &mut Silent)?.events)
}

fn large_qa0(seed: u64) -> Result<Value> {
    let start = disordered_start(seed)?;
    let p = MonolayerParams { kp: PAPER_KP, kv: PAPER_KV, qa0: 4.2 };
    let mut out = json!({"qa0": 4.2, "time": 50.0});
    for (key, angle) in [("without_angle_term", false), ("with_angle_term", true)] {
        let mut t = start.clone();
        let mut model = Model::monolayer(&p, t.h0());
        if angle {
            model = model.with(SmallAngleRepulsion::default());
        }
        let t1s = relax_with_t1s(&mut t, &mut model, 50.0)?;
        let mut h = health(&t, &mut model);
        h["t1s"] = json!(t1s);
        out[key] = h;
    }
    Ok(out)
}

fn soft_perimeter(seed: u64) -> Result<Value> {
    let start = disordered_start(seed)?;
    let mut runs = Vec::new();
    for kp in [10.0, 1.0, 0.1, 0.01, 0.001] {
        let mut t = start.clone();
        let mut model = Model::monolayer(&MonolayerParams { kp, kv: PAPER_KV, qa0: 3.9 }, t.h0());
        let t1s = relax_with_t1s(&mut t, &mut model, 20.0)?;
        let mut h = health(&t, &mut model);
        h["kp"] = json!(kp);
        h["t1s"] = json!(t1s);
        runs.push(h);
    }
    Ok(json!({"qa0": 3.9, "time": 20.0, "runs": runs}))
}

fn held_four_fold(seed: u64) -> Result<Value> {
    // As the mechanics preparation does: relax with T1s first and resolve what is pending, then
    // contract one junction and hold the 4-fold column through a fixed-topology Euler relaxation.
    // (FIRE is not used here: at fixed topology a junction that wants to vanish has its minimum
    // at the cusp ℓ = 0 of |ℓ|, where no force tolerance can be met.)
    let mut t = disordered_start(seed)?;
    let mut model = Model::monolayer(&MonolayerParams { kp: PAPER_KP, kv: PAPER_KV, qa0: 3.95 }, t.h0());
    let mut d = TissueDynamics::new(Some(T1Settings::default()), None, 0);
    let s = EulerSettings { dt: 1e-3, time: 20.0, guard: StabilityGuard::default() };
    euler(&mut t, &mut model, &s, &mut d, &mut Silent)?;
    d.resolve_all(&mut t)?;
    let merged = (0..t.n_junctions()).any(|j| t.merge_junction(j, 0.0).is_ok());
    assert!(merged, "a relaxed disordered tissue has a mergeable junction");
    let four = t.column_cells().iter().filter(|c| c.len() == 4).count();
    let r = euler(&mut t, &mut model, &s, &mut crate::dynamics::NoHook, &mut Silent)?;
    let mut h = health(&t, &mut model);
    h["four_fold_before"] = json!(four);
    h["four_fold_after"] = json!(t.column_cells().iter().filter(|c| c.len() == 4).count());
    h["euler_steps"] = json!(r.steps);
    Ok(h)
}

/// Moves both ends of junction `k` along the junction so that its length becomes `len`, in both
/// layers (for right prisms).
fn set_junction_length(t: &mut Tissue, k: usize, len: f64) {
    let j = t.topology().junctions[k];
    let (p, q) = (t.columns()[j.cols[0] as usize], t.columns()[j.cols[1] as usize]);
    let (dx, dy) = (q[0] + j.shift[0] - p[0], q[1] + j.shift[1] - p[1]);
    let l = (dx * dx + dy * dy).sqrt();
    let (ux, uy) = (dx / l, dy / l);
    let (mx, my) = (p[0] + 0.5 * dx, p[1] + 0.5 * dy);
    let half = 0.5 * len;
    let (a, b) = ([mx - half * ux, my - half * uy], [mx + half * ux - j.shift[0], my + half * uy - j.shift[1]]);
    t.columns_mut()[j.cols[0] as usize] = [a[0], a[1], a[0], a[1]];
    t.columns_mut()[j.cols[1] as usize] = [b[0], b[1], b[0], b[1]];
}

fn simultaneous_t1s(_seed: u64) -> Result<Value> {
    // Every vertical junction of a honeycomb (no two share a column) is put at ℓ = 0.012 when
    // the T1 bookkeeping records lengths, then at 0.008, and the step hook runs on that state (a
    // step of zero displacement: an Euler step from here would first push the crushed junctions
    // apart): all 144 are short and shrinking at once and merge in one step. Euler with T1s then
    // resolves them t4 later and relaxes the new tiling.
    let mut t = honeycomb(&HoneycombSpec::regular(12, 12, 1.5))?;
    let cols = t.columns().to_vec();
    let vertical: Vec<usize> = (0..t.n_junctions())
        .filter(|&k| {
            let j = t.topology().junctions[k];
            (cols[j.cols[1] as usize][0] + j.shift[0] - cols[j.cols[0] as usize][0]).abs() < 1e-9
        })
        .collect();
    for &k in &vertical {
        set_junction_length(&mut t, k, 0.012);
    }
    let mut d = TissueDynamics::new(Some(T1Settings::default()), None, 0);
    d.init(&mut t);
    for &k in &vertical {
        set_junction_length(&mut t, k, 0.008);
    }
    let merged = d.after_step(&mut t, 0.0, 1e-3)?;
    let mut model = Model::monolayer(&MonolayerParams { kp: PAPER_KP, kv: PAPER_KV, qa0: 3.7 }, 1.5);
    let s = EulerSettings { dt: 1e-3, time: 5.0, guard: StabilityGuard::default() };
    euler(&mut t, &mut model, &s, &mut d, &mut Silent)?;
    let mut h = health(&t, &mut model);
    h["short_junctions"] = json!(vertical.len());
    h["merged_in_one_step"] = json!(merged);
    h["t1s_total"] = json!(d.t1_count());
    h["four_fold_left"] = json!(d.four_fold().len());
    h["sides"] = json!(ShapeSummary::of(&t).side_histogram);
    Ok(h)
}

fn euler_beyond_limit(seed: u64) -> Result<Value> {
    let mut t = honeycomb(&HoneycombSpec { nx: 12, ny: 12, h0: 1.5, jitter: 0.05, seed })?;
    let mut model = Model::monolayer(&MonolayerParams { kp: PAPER_KP, kv: PAPER_KV, qa0: 3.0 }, 1.5);
    let s = EulerSettings { dt: 0.01, time: 100.0, guard: StabilityGuard::default() };
    match euler(&mut t, &mut model, &s, &mut crate::dynamics::NoHook, &mut Silent) {
        Err(e @ DynamicsError::Unstable { .. }) => Ok(json!({"detected": true, "error": e.to_string()})),
        Err(e) => Ok(json!({"detected": true, "error": e.to_string()})),
        Ok(r) => Ok(json!({"detected": false, "max_force": r.max_force})),
    }
}

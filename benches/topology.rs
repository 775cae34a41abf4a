//! What the dynamics costs beyond the force kernel:
//!
//! - `t1_event/N`: one T1 (merge of a junction into a 4-fold column and its resolution, the
//!   topology edited locally) on an `N`-cell jittered honeycomb, in steady state (the same
//!   junction flipping back and forth); flat in `N`;
//! - `disorder/N`: the disorder protocol (σ = 0.35, T1s, OU line tensions, Euler Δt = 10⁻³) for
//!   a time 0.2 on an already disordered tissue (made with t = 10 from the honeycomb), per
//!   iteration; 576 and 2304 cells;
//! - `step/1024`: one whole Euler step of the shape protocol (the 3D model with the small-angle
//!   term, T1s on) on a disordered 1024-cell tissue: position update, T1 checks, evaluation.
//!   Compare with `forces/1024` in `benches/forces.rs`.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use monolayer::dynamics::{
    EulerSettings, EulerStepper, LineTensionNoise, Silent, StabilityGuard, T1Settings, TissueDynamics,
};
use monolayer::protocols::{generate_disorder, DisorderSpec};
use monolayer::terms::{LateralTension, LineTension, Model, MonolayerParams, SmallAngleRepulsion, VolumeElasticity};
use monolayer::{honeycomb, HoneycombSpec, Tissue};
use std::hint::black_box;

fn t1_event(c: &mut Criterion) {
    let mut group = c.benchmark_group("t1_event");
    for n in [12usize, 32, 64] {
        let mut t = honeycomb(&HoneycombSpec { nx: n, ny: n, h0: 1.5, jitter: 0.02, seed: 1 }).unwrap();
        // Steady state: the junction made by the previous T1 (the last one) goes through a T1
        // again, which restores the previous topology; every iteration is one whole T1 (merge
        // and resolution) on a tissue whose buffers are already grown.
        let (ff, _) = t.merge_junction(t.n_junctions() / 2, 0.0).unwrap();
        t.resolve_four_fold(&ff, 1e-3, &mut || 0.0).unwrap();
        group.bench_function(BenchmarkId::from_parameter(n * n), |b| {
            b.iter(|| {
                let (ff, _) = t.merge_junction(t.n_junctions() - 1, 0.0).unwrap();
                black_box(t.resolve_four_fold(&ff, 1e-3, &mut || 0.0).unwrap())
            })
        });
    }
    group.finish();
}

/// A disordered tissue of `n × n` cells (t = 10 from the honeycomb) and the dynamics that made
/// it, ready to go on.
fn disordered(n: usize) -> (Tissue, TissueDynamics) {
    let spec = DisorderSpec { time: 10.0, ..DisorderSpec::paper(n, n, 1) };
    let (tissue, _) = generate_disorder(&spec, &mut Silent).unwrap();
    let noise = LineTensionNoise { sigma: spec.sigma, tau: spec.tau };
    let mut d = TissueDynamics::new(Some(T1Settings::default()), Some(noise), 2);
    let mut t = tissue;
    d.init(&mut t);
    (t, d)
}

fn disorder(c: &mut Criterion) {
    let mut group = c.benchmark_group("disorder");
    group.sample_size(10);
    for n in [24usize, 48] {
        let (tissue, dynamics) = disordered(n);
        let settings = EulerSettings { dt: 1e-3, time: 0.2, guard: StabilityGuard::default() };
        group.bench_function(BenchmarkId::from_parameter(n * n), |b| {
            b.iter_batched_ref(
                || (tissue.clone(), dynamics.clone()),
                |(t, d)| {
                    let mut model = Model::new()
                        .with(LateralTension::default())
                        .with(VolumeElasticity { kv: 100.0, v0: 1.0 })
                        .with(LineTension);
                    black_box(monolayer::dynamics::euler(t, &mut model, &settings, d, &mut Silent).unwrap())
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

fn step(c: &mut Criterion) {
    let (mut tissue, _) = disordered(32);
    let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.81 };
    let mut model = Model::monolayer(&p, 1.5).with(SmallAngleRepulsion::default());
    let mut hook = TissueDynamics::new(Some(T1Settings::default()), None, 1);
    let settings = EulerSettings { dt: 1e-3, time: f64::MAX, guard: StabilityGuard::default() };
    let mut stepper = EulerStepper::new(&mut tissue, &mut model, &settings, &mut hook).unwrap();
    c.bench_function("step/1024", |b| b.iter(|| black_box(stepper.step(&mut tissue, &mut model, &mut hook).unwrap())));
}

criterion_group!(benches, t1_event, step, disorder);
criterion_main!(benches);

//! The linear-response shear modulus of a relaxed 1024-cell 3D tissue (32 × 32, h0 = 1.5,
//! q_a0 = 3.95; a honeycomb jittered by 0.05 with seed 1 and relaxed by FIRE to 10⁻⁸, closing
//! edges held): G alone (Hessian by differences, shear derivatives, pinned Cholesky) and with the
//! zero modes counted at three thresholds (six Bunch–Kaufman factorisations more); and the
//! Hessian alone. Criterion of docs/performance.md: G of a 1024-cell 3D state in ≤ 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
use monolayer::analysis::hessian::{held_edges, hessian, HessianSettings, Motions};
use monolayer::analysis::linear_response::{linear_response, LinearResponseSettings};
use monolayer::dynamics::Integrator;
use monolayer::dynamics::{relax_fixed, Constraint};
use monolayer::terms::{Model, MonolayerParams};
use monolayer::{honeycomb, HoneycombSpec};
use std::hint::black_box;

fn linear_response_1024(c: &mut Criterion) {
    let mut tissue = honeycomb(&HoneycombSpec { nx: 32, ny: 32, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
    let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.95 }, 1.5);
    let fire = Integrator::Fire { ftol: 1e-8, max_steps: 1_000_000, allow_unconverged: false };
    relax_fixed(&mut tissue, &mut model, &fire, Constraint::Free).unwrap();
    let ties = held_edges(&tissue, Constraint::Free);
    let mut group = c.benchmark_group("linear_response_1024");
    group.sample_size(10);
    let without = LinearResponseSettings { zero_modes: false, ..LinearResponseSettings::default() };
    group.bench_function("modulus", |b| {
        b.iter(|| black_box(linear_response(&tissue, &mut model, &ties, Constraint::Free, &without).unwrap().g))
    });
    let with = LinearResponseSettings::default();
    group.bench_function("modulus_and_zero_modes", |b| {
        b.iter(|| black_box(linear_response(&tissue, &mut model, &ties, Constraint::Free, &with).unwrap().g))
    });
    let motions = Motions::new(&tissue, &ties, Constraint::Free);
    group.bench_function("hessian", |b| {
        b.iter(|| black_box(hessian(&tissue, &mut model, &motions, &HessianSettings::default()).probes))
    });
    group.finish();
}

criterion_group!(benches, linear_response_1024);
criterion_main!(benches);

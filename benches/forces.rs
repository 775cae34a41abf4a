//! Energy + forces of the full 3D model (lateral, perimeter, volume) on perturbed honeycombs:
//! 12 × 12 (the mechanics tissue) and 32 × 32 (the paper's tissue), h0 = 1.5, jitter 0.05, seed 1.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use monolayer::terms::{Evaluation, Model, MonolayerParams};
use monolayer::{honeycomb, HoneycombSpec};
use std::hint::black_box;

fn forces(c: &mut Criterion) {
    let mut group = c.benchmark_group("forces");
    for n in [12usize, 32] {
        let tissue = honeycomb(&HoneycombSpec { nx: n, ny: n, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.81 }, 1.5);
        let mut eval = Evaluation::default();
        group.bench_with_input(BenchmarkId::from_parameter(n * n), &tissue, |b, t| {
            b.iter(|| {
                model.evaluate(black_box(t), &mut eval);
                black_box(eval.total)
            })
        });
    }
    group.finish();
}

/// Each term alone on the 1024-cell tissue: where the time goes.
fn terms(c: &mut Criterion) {
    use monolayer::terms::*;
    let tissue = honeycomb(&HoneycombSpec { nx: 32, ny: 32, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
    let mut group = c.benchmark_group("terms_1024");
    let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.81 };
    let models: Vec<(&str, Model)> = vec![
        ("fused", Model::monolayer(&p, 1.5)),
        ("separate", Model::separate(&p, 1.5)),
        ("lateral", Model::new().with(LateralTension::default())),
        ("perimeter", Model::new().with(ApicalPerimeterElasticity { kp: 10.0, p0: 3.1 })),
        ("volume", Model::new().with(VolumeElasticity { kv: 100.0, v0: 1.0 })),
    ];
    for (name, mut model) in models {
        let mut eval = Evaluation::default();
        group.bench_function(name, |b| {
            b.iter(|| {
                model.evaluate(black_box(&tissue), &mut eval);
                black_box(eval.total)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, forces, terms);
criterion_main!(benches);

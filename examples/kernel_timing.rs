//! Wall time of one energy+force evaluation of the 1024-cell benchmark tissue (the criterion
//! `forces/1024` input), for comparing builds on a noisy shared machine: 300 batches of 100
//! evaluations, printing the minimum, 10th percentile and median per evaluation. Run two builds
//! alternately and compare minima; `MONOLAYER_SIMD` caps the SIMD level.
//! `cargo run --release --example kernel_timing`
use monolayer::terms::*;
use monolayer::{honeycomb, HoneycombSpec};
use std::time::Instant;
fn main() {
    let tissue = honeycomb(&HoneycombSpec { nx: 32, ny: 32, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
    let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.81 }, 1.5);
    let mut eval = Evaluation::default();
    let mut best = f64::INFINITY;
    let mut all = vec![];
    for _ in 0..300 {
        let t = Instant::now();
        for _ in 0..100 {
            model.evaluate(&tissue, &mut eval);
        }
        let dt = t.elapsed().as_secs_f64() / 100.0 * 1e6;
        best = best.min(dt);
        all.push(dt);
    }
    all.sort_by(|a, b| a.partial_cmp(b).unwrap());
    println!("min {:.1} p10 {:.1} median {:.1} us", best, all[30], all[150]);
}

//! Runs N energy+force evaluations of the 1024-cell benchmark tissue (for profilers and for the
//! callgrind instruction budget): `cargo run --release --example kernel_loop -- N [terms]`, with
//! `terms` one of `all` (default), `lateral`, `perimeter`, `volume`.
use monolayer::terms::*;
use monolayer::{honeycomb, HoneycombSpec};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let which = args.next().unwrap_or_else(|| "all".into());
    let tissue = honeycomb(&HoneycombSpec { nx: 32, ny: 32, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
    let mut model = match which.as_str() {
        "lateral" => Model::new().with(LateralTension::default()),
        "perimeter" => Model::new().with(ApicalPerimeterElasticity { kp: 10.0, p0: 3.1 }),
        "volume" => Model::new().with(VolumeElasticity { kv: 100.0, v0: 1.0 }),
        _ => Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.81 }, 1.5),
    };
    let mut eval = Evaluation::default();
    let mut acc = 0.0;
    for _ in 0..n {
        model.evaluate(&tissue, &mut eval);
        acc += eval.total;
    }
    println!("{n} evaluations ({which}), mean energy {:.12}", acc / n as f64);
}

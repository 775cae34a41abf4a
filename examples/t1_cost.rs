//! Cost of the T1 bookkeeping pieces on a 1024-cell tissue: `cargo run --release --example t1_cost`.
use monolayer::{honeycomb, HoneycombSpec};
use std::time::Instant;
fn main() {
    let mut t = honeycomb(&HoneycombSpec { nx: 32, ny: 32, h0: 1.5, jitter: 0.02, seed: 1 }).unwrap();
    let n = 200;
    let s = Instant::now();
    for _ in 0..n {
        t.recompile().unwrap();
    }
    println!("recompile      {:8.1} µs", s.elapsed().as_secs_f64() * 1e6 / n as f64);
    let s = Instant::now();
    for _ in 0..n {
        std::hint::black_box(t.column_cells());
    }
    println!("column_cells   {:8.1} µs", s.elapsed().as_secs_f64() * 1e6 / n as f64);
    let s = Instant::now();
    for _ in 0..n {
        std::hint::black_box(monolayer::dynamics::junction_lengths(&t));
    }
    println!("lengths        {:8.1} µs", s.elapsed().as_secs_f64() * 1e6 / n as f64);
    let s = Instant::now();
    let mut k = 0;
    for i in 0..n {
        if let Ok((ff, _)) = t.merge_junction((i * 37) % t.n_junctions(), 0.0) {
            t.resolve_four_fold(&ff, 0.001, &mut || 0.0).unwrap();
            k += 1;
        }
    }
    println!("merge+resolve  {:8.1} µs per T1 ({k} T1s)", s.elapsed().as_secs_f64() * 1e6 / k as f64);
}

//! Every vector width gives the same bits (one test per process: the level is global).

mod common;
use common::jittered;
use monolayer::simd::{set_level, SimdLevel};
use monolayer::terms::*;

#[test]
fn all_simd_levels_give_identical_bits() {
    let mut t = jittered(7, 8, 1.5, 0.1, 42);
    let g: Vec<f64> = (0..t.n_junctions()).map(|k| (k as f64 * 1.3).cos() * 0.3).collect();
    t.set_junction_tensions(Some(g)).unwrap();
    let mut results = Vec::new();
    for cap in [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512] {
        let used = set_level(cap);
        let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.9 }, 1.5)
            .with(SmallAngleRepulsion { k_alpha: 1.0, alpha0: 2.0, min_edge: 0.01 })
            .with(LineTension)
            .with(ApicalAreaElasticity { ka: 225.0, a0: 0.66 });
        let e = model.evaluation(&t);
        let bits: Vec<u64> = e.term_energies.iter().chain(e.gradient.iter().flatten()).map(|x| x.to_bits()).collect();
        results.push((used, bits));
    }
    eprintln!("levels exercised: {:?}", results.iter().map(|r| r.0).collect::<Vec<_>>());
    for (level, bits) in &results[1..] {
        assert_eq!(bits, &results[0].1, "{level:?} differs from baseline");
    }
}

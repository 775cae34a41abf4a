//! Every vector width gives the same bits (one test per process: the level is global).
//!
//! On a CPU with AVX-512 this compares the fused kernel's AVX-512 passes (masked loads, in-register
//! transposes, vectorised cell sums) with the portable passes; on one without, the levels it has.

mod common;
use common::jittered;
use monolayer::simd::{set_level, SimdLevel};
use monolayer::terms::*;
use monolayer::Tissue;

/// Bits of every term energy and gradient component.
fn bits(e: &Evaluation) -> Vec<u64> {
    e.term_energies.iter().chain(e.gradient.iter().flatten()).map(|x| x.to_bits()).collect()
}

/// The tissues: a full last junction block and a partial one, a tissue with a 4-fold column (its
/// two former neighbours are 5-sided, so cell blocks of two side counts), junction tensions, and a
/// disordered tissue with every side count from 4 to 9.
fn tissues() -> Vec<(&'static str, Tissue)> {
    let mut tense = jittered(7, 8, 1.5, 0.1, 42);
    let g: Vec<f64> = (0..tense.n_junctions()).map(|k| (k as f64 * 1.3).cos() * 0.3).collect();
    tense.set_junction_tensions(Some(g)).unwrap();
    let mut merged = jittered(12, 12, 1.2, 0.08, 7);
    merged.merge_junction(17, 0.0).unwrap();
    let partial = jittered(5, 4, 2.0, 0.1, 3);
    assert_ne!(partial.n_junctions() % monolayer::state::LANES, 0, "the last block must be partial");
    assert_eq!(tense.n_junctions() % monolayer::state::LANES, 0, "the last block must be full");
    // A disorder-protocol tissue: cells of 4 to 9 sides, so every cell-block width, and tensions.
    let spec =
        monolayer::protocols::DisorderSpec { time: 50.0, ..monolayer::protocols::DisorderSpec::paper(12, 12, 3) };
    let disordered = monolayer::protocols::generate_disorder(&spec, &mut monolayer::dynamics::Silent).unwrap().0;
    assert!((4..=9).all(|s| disordered.cells().iter().any(|r| r.len() == s)));
    vec![
        ("7x8 with tensions", tense),
        ("12x12 with a 4-fold column", merged),
        ("5x4", partial),
        ("disordered 12x12, 4 to 9 sides", disordered),
    ]
}

#[test]
fn all_simd_levels_give_identical_bits() {
    let tissues = tissues();
    let mut results = Vec::new();
    for cap in [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512] {
        let used = set_level(cap);
        let model = || {
            Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.9 }, 1.5)
                .with(SmallAngleRepulsion::new(1.0, 2.0, 0.01))
                .with(LineTension)
                .with(ApicalAreaElasticity { ka: 225.0, a0: 0.66 })
        };
        let mut per_tissue = Vec::new();
        // One model for all tissues in turn (its buffers shrink from 12 × 12 to 5 × 4, so stale
        // padding lanes would show), and a fresh model per tissue.
        let mut shared = model();
        for (name, t) in &tissues {
            let fresh = model().evaluation(t);
            let reused = shared.evaluation(t);
            assert_eq!(bits(&fresh), bits(&reused), "{used:?}, {name}: a reused model differs from a fresh one");
            assert!(fresh.gradient.iter().flatten().all(|x| x.is_finite()));
            per_tissue.push(bits(&fresh));
        }
        results.push((used, per_tissue));
    }
    // Said plainly (CI prints this line): a level this CPU lacks is capped to a lower one, and
    // then it is not compared.
    let mut distinct: Vec<SimdLevel> = results.iter().map(|r| r.0).collect();
    distinct.dedup();
    let missing: Vec<SimdLevel> =
        [SimdLevel::Avx2, SimdLevel::Avx512].into_iter().filter(|l| !distinct.contains(l)).collect();
    println!(
        "simd levels compared bit for bit: {distinct:?}{}",
        if missing.is_empty() { String::new() } else { format!("; not on this CPU, not compared: {missing:?}") }
    );
    for (level, per_tissue) in &results[1..] {
        for ((name, _), (b, base)) in tissues.iter().zip(per_tissue.iter().zip(&results[0].1)) {
            assert_eq!(b, base, "{level:?} differs from baseline on {name}");
        }
    }
}

//! Prints one hash of the energies and forces of the full model (and of the model with every
//! optional term) on each given state file, at every SIMD level the CPU has: the check that a
//! kernel change is bit-identical. Run it before and after the change and compare the lines:
//! `cargo run --release --example kernel_bits -- STATE.json ...`.
use monolayer::simd::{set_level, SimdLevel};
use monolayer::terms::*;

/// FNV-1a over the bits of every term energy and every gradient component.
fn hash(e: &Evaluation) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for x in e.term_energies.iter().chain(e.gradient.iter().flatten()) {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    h
}

fn main() -> anyhow::Result<()> {
    for path in std::env::args().skip(1) {
        let mut t = monolayer::state::load_state(std::path::Path::new(&path))?;
        let h0 = t.h0();
        for cap in [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512] {
            let used = set_level(cap);
            let params = MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.9 };
            let plain = Model::monolayer(&params, h0).evaluation(&t);
            let g: Vec<f64> = (0..t.n_junctions()).map(|k| (k as f64 * 1.3).cos() * 0.3).collect();
            t.set_junction_tensions(Some(g))?;
            let full = Model::monolayer(&params, h0)
                .with(SmallAngleRepulsion::new(1.0, 2.0, 0.01))
                .with(LineTension)
                .evaluation(&t);
            t.set_junction_tensions(None)?;
            println!("{path} {used:?}: monolayer {:016x} full {:016x}", hash(&plain), hash(&full));
        }
    }
    Ok(())
}

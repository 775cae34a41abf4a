//! FIRE on a prepared mechanics tissue, and the cusp it used to stall at (diagnostic, see
//! `relax_fixed` and `docs/findings.md`, Mechanics).
//!
//! Takes the cached `quick` preparation of the disordered tissue at q_a0 (default 3.95; run
//! `monolayer figure fig3` first), minimises it at fixed topology with FIRE to 10⁻⁸ (closing
//! apical, basal and mid-height edges held), compares the energy with Euler Δt = 10⁻³ for t = 50
//! and 1000 from the same start, and reports the point with the largest raw force (on a held
//! edge, the constraint's force): its junctions' apical, basal lengths and the one-sided
//! directional derivatives of each term along that force, which differ at a cusp.
//! Measured here at 3.95: FIRE converges in 7249 steps; Euler stays 9.3·10⁻⁴ (t = 50) and
//! 6.4·10⁻⁴ (t = 1000) above its energy; the cusp is in the lateral term.
//!
//! `cargo run --release --example fire_stall [QA0]`

use monolayer::cache::RunCache;
use monolayer::dynamics::{relax_fixed, Constraint};
use monolayer::scene::Integrator;
use monolayer::studies::mech::MechanicsSweep;
use monolayer::studies::Preset;

fn main() -> anyhow::Result<()> {
    let qa0: f64 = std::env::args().nth(1).map_or(Ok(3.95), |s| s.parse())?;
    let scene = MechanicsSweep::DISORDERED.preparation(Preset::Quick, qa0);
    let cache = RunCache::new("cache");
    let prepared = cache.get(&scene).ok_or_else(|| anyhow::anyhow!("run `monolayer figure fig3` first"))?;
    let mut tissue = prepared.state.into_tissue()?;
    let mut model = scene.model.build(tissue.h0())?;
    let start = tissue.clone();
    let how = Integrator::Fire { ftol: 1e-8, max_steps: 200_000, allow_unconverged: true };
    let r = relax_fixed(&mut tissue, &mut model, &how, Constraint::Free)?;
    println!("FIRE: {} steps, max |F| = {:.4e}, tied edges {}", r.steps, r.max_force, r.tied);
    let w_fire = model.evaluation(&tissue).total;
    for time in [50.0, 1000.0] {
        let mut e = start.clone();
        relax_fixed(&mut e, &mut model, &Integrator::Euler { dt: 1e-3, time }, Constraint::Free)?;
        println!("Euler t = {time}: w − w_FIRE = {:+.4e}", model.evaluation(&e).total - w_fire);
    }
    let e = model.evaluation(&tissue);
    let g = &e.gradient;
    let (mut best, mut bf) = ((0, 0), 0.0);
    for (c, gc) in g.iter().enumerate() {
        for layer in 0..2 {
            let f = gc[2 * layer].hypot(gc[2 * layer + 1]);
            if f > bf {
                (best, bf) = ((c, layer), f);
            }
        }
    }
    let (col, layer) = best;
    println!("largest force {bf:.4e} on column {col}, {}", if layer == 0 { "apical" } else { "basal" });
    let lengths = monolayer::geometry::junction_edge_lengths(&tissue);
    for (j, jn) in tissue.topology().junctions.iter().enumerate() {
        if jn.cols.contains(&(col as u32)) {
            println!(
                "  junction {j} cols {:?} cells {:?}: apical {:.4e}, basal {:.4e}",
                jn.cols, jn.cells, lengths[j][0], lengths[j][1]
            );
        }
    }
    // One-sided derivatives along the unit force direction of that point.
    let o = 2 * layer;
    let d = [-g[col][o] / bf, -g[col][o + 1] / bf];
    let mut w = |s: f64| {
        let mut u = tissue.clone();
        u.columns_mut()[col][o] += s * d[0];
        u.columns_mut()[col][o + 1] += s * d[1];
        model.evaluation(&u).term_energies
    };
    let w0 = w(0.0);
    for h in [1e-4, 1e-5, 1e-6, 1e-7] {
        let (wp, wm) = (w(h), w(-h));
        let fwd: Vec<String> = wp.iter().zip(&w0).map(|(a, b)| format!("{:+.4e}", (a - b) / h)).collect();
        let bwd: Vec<String> = wm.iter().zip(&w0).map(|(a, b)| format!("{:+.4e}", (b - a) / h)).collect();
        println!("  h {h:.0e}: dw/ds per term forward {fwd:?}, backward {bwd:?}");
    }
    Ok(())
}

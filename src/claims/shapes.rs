//! Claims 1–5: the shapes, the energy against the 2D model, the Lewis law (docs/model.md §8).

use super::{hexagon_index, stats, Check, Checks, Evidence, RunKey, SEEDS, Z};
use crate::analysis::statistics::{first_upward_crossing, sign_changes, SeedStats};
use crate::observables::lewis_laws;
use crate::scene::{RunResult, TissueSource};
use crate::studies::mech::response_of;
use crate::studies::sweep::{self, ShapeSweep};
use crate::terms::{ApeParams, MonolayerParams};
use anyhow::{anyhow, Result};

/// Claim 1, on the seed ensemble. As the paper states it: q_b − q_a resolved above 0 at every
/// q_a0 up to 3.5 and q_a − q_b from 3.95 on ([`Z`] se of the per-seed differences); the
/// seed-mean q_a − q_b changes sign once over the grid, where it crosses zero (per seed, by
/// linear interpolation) lies within 0.05 (half the paper's q_a0 step: "≈ 3.81") plus [`Z`] se
/// of 3.81; from 3.95 on |q_a − q_a0| < 0.02 ("q_a follows q_a0": at its target to a fifth of
/// the grid step). Beyond: the crossing at 3.81 within [`Z`] se alone.
pub(super) fn claim_1(ev: &Evidence) -> Result<Checks> {
    let dis = ShapeSweep::DISORDERED;
    let grid = sweep::grid(ev.preset);
    let mut c = Vec::new();
    let mut curves = vec![Vec::new(); SEEDS.len()];
    let mut mean_curve = Vec::new();
    for &q in &grid {
        let runs = ev.shapes(dis, q)?;
        let (qa, qb): (Vec<f64>, Vec<f64>) = runs.iter().map(|r| (r.shape.qa.mean, r.shape.qb.mean)).unzip();
        let d = SeedStats::paired(&qa, &qb);
        for (curve, x) in curves.iter_mut().zip(&d.values) {
            curve.push((q, *x));
        }
        mean_curve.push(d.mean);
        if q <= 3.5 {
            c.push(Check::resolved_above(format!("q_b − q_a at q_a0 = {q}"), &SeedStats::paired(&qb, &qa)));
        } else if q >= 3.95 {
            c.push(Check::resolved_above(format!("q_a − q_b at q_a0 = {q}"), &d));
            let off = stats(&qa, |x| (x - q).abs());
            c.push(Check::below(format!("|q_a − q_a0| at q_a0 = {q} (seed mean)"), off.mean, 0.02).seeds(&off));
        }
    }
    let changes = sign_changes(&mean_curve) as f64;
    c.push(Check::above("sign changes of the seed-mean q_a − q_b over the grid (at least one)", changes, 0.5));
    c.push(Check::below("sign changes of the seed-mean q_a − q_b over the grid (at most one)", changes, 1.5));
    let crossing = SeedStats::of(curves.iter().map(|k| first_upward_crossing(k).unwrap_or(f64::NAN)).collect());
    c.push(
        Check::below(
            format!(
                "|q× − 3.81|, q× where q_a − q_b turns positive (seed mean {:.4}; bound 0.05 + {Z} se)",
                crossing.mean
            ),
            (crossing.mean - 3.81).abs(),
            0.05 + Z * crossing.se,
        )
        .seeds(&crossing),
    );
    let beyond = vec![Check::below(
        format!("|q× − 3.81| (seed mean {:.4}; bound {Z} se)", crossing.mean),
        (crossing.mean - 3.81).abs(),
        Z * crossing.se,
    )
    .seeds(&crossing)];
    Ok((c, beyond))
}

/// Claim 2, on the seed ensemble of the ordered tissue. As the paper states it: up to 3.72 both
/// indices within 10⁻⁴ of the hexagon's on every seed (the regular honeycomb, to the
/// relaxation's accuracy); from 3.81 on q_a − q_b resolved above 0. Beyond: resolved at the grid
/// points between 3.72 and 3.81 as well (the symmetry broken right above 3.72).
pub(super) fn claim_2(ev: &Evidence) -> Result<Checks> {
    let (ord, hex) = (ShapeSweep::ORDERED, hexagon_index());
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    for q in sweep::grid(ev.preset) {
        let runs = ev.shapes(ord, q)?;
        let (qa, qb): (Vec<f64>, Vec<f64>) = runs.iter().map(|r| (r.shape.qa.mean, r.shape.qb.mean)).unzip();
        if q <= 3.72 {
            let off = stats(&runs, |r| (r.shape.qa.mean - hex).abs().max((r.shape.qb.mean - hex).abs()));
            let worst = off.max();
            c.push(Check::below(format!("max |q − 3.7224| at q_a0 = {q} (every seed)"), worst, 1e-4).seeds(&off));
        } else if q >= 3.81 {
            c.push(Check::resolved_above(format!("q_a − q_b at q_a0 = {q}"), &SeedStats::paired(&qa, &qb)));
        } else {
            beyond.push(Check::resolved_above(format!("q_a − q_b at q_a0 = {q}"), &SeedStats::paired(&qa, &qb)));
        }
    }
    Ok((c, beyond))
}

/// Claim 3 (Fig. 1 f, g: the heights' mean shape indices "collapsing well"). As the paper states
/// it: at every q_a0, h0 = 1 and h0 = 2 move the seed mean of q_a and of q_b (seed-paired
/// against h0 = 1.5, each height relaxed from the same initial tissue) by less than the
/// cell-to-cell standard deviation of that index at h0 = 1.5 (the spread Fig. 1 d draws as its
/// band: the heights' distributions of shape indices coincide to within their width). Beyond:
/// by less than the seed-to-seed standard deviation of the mean, the precision of 1024-cell seed
/// ensembles.
pub(super) fn claim_3(ev: &Evidence) -> Result<Checks> {
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    for q in sweep::grid(ev.preset) {
        let at = |h0: f64| ev.shapes(ShapeSweep { h0, ..ShapeSweep::DISORDERED }, q);
        let reference = at(1.5)?;
        for h0 in [1.0, 2.0] {
            let runs = at(h0)?;
            for (name, index) in [("q_a", 0), ("q_b", 1)] {
                let of = |r: &&RunResult| if index == 0 { r.shape.qa.mean } else { r.shape.qb.mean };
                let spread = |r: &&RunResult| if index == 0 { r.shape.qa.sd } else { r.shape.qb.sd };
                let (x, x_ref) = (stats(&runs, of), stats(&reference, of));
                let d = SeedStats::paired(&x.values, &x_ref.values);
                let cells = stats(&reference, spread);
                c.push(
                    Check::below(
                        format!(
                            "|mean {name}(h0 = {h0}) − {name}(h0 = 1.5)| at q_a0 = {q} (bound: sd over cells at h0 = 1.5)"
                        ),
                        d.mean.abs(),
                        cells.mean,
                    )
                    .seeds(&d),
                );
                beyond.push(height_collapse(name, h0, q, &x, &x_ref));
            }
        }
    }
    Ok((c, beyond))
}

/// A height collapse at one q_a0 (claims 3 and 9): the seed-paired difference of `x` at height
/// `h0` from `x_ref` at h0 = 1.5 below the seed-to-seed sd of `x_ref`.
pub(super) fn height_collapse(name: &str, h0: f64, q: f64, x: &SeedStats, x_ref: &SeedStats) -> Check {
    let d = SeedStats::paired(&x.values, &x_ref.values);
    Check::below(
        format!("|mean {name}(h0 = {h0}) − {name}(h0 = 1.5)| at q_a0 = {q} (bound: seed sd at h0 = 1.5)"),
        d.mean.abs(),
        x_ref.sd,
    )
    .seeds(&d)
}

/// The relative rounding of an energy summed over 1024 cells and three terms in double precision
/// is about 10⁻¹³; "equal" energies of relaxed states agree to this bound (a decade above it).
pub const EQUAL_ENERGY: f64 = 1e-12;

/// The force below which a polished state counts as relaxed for claim 4's equality: its energy is
/// then within about F²/λ of the minimum, below [`EQUAL_ENERGY`] unless a mode is softer than
/// 10⁻⁸ (the Newton polish aims at 10⁻¹¹).
pub const POLISHED_FORCE: f64 = 1e-9;

/// Claim 4, seed-paired (the 2D and 3D runs of a seed relax the same initial tissue). As the
/// paper states it: disordered, the 3D energy per cell below the 2D one (same protocol, constant
/// C added), resolved ([`Z`] se of the per-seed relative gaps) at q_a0 = 1.5–3 and 3.95–4, and
/// below it on every seed at every q_a0 between; ordered, equal to the exact hexagon up to 3.72
/// on every seed to [`EQUAL_ENERGY`] after a relaxation shown to reach its minimum (the shape
/// run's end relaxed by FIRE and Newton to max|F| ≤ [`POLISHED_FORCE`], [`polished_ordered`]),
/// and resolved below the exact 2D value above. Beyond: the figures' runs themselves (Euler for
/// the shape protocol's time) equal to the hexagon to 10⁻⁹.
pub(super) fn claim_4(ev: &Evidence) -> Result<Checks> {
    let per_cell = |r: &RunResult| r.energy / r.state.cells.len() as f64;
    let (dis, ord) = (ShapeSweep::DISORDERED, ShapeSweep::ORDERED);
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    for q in sweep::grid(ev.preset) {
        let (r3, r2) = (ev.shapes(dis, q)?, ev.shapes(ShapeSweep::APE_2D, q)?);
        let p = MonolayerParams { kp: crate::terms::PAPER_KP, kv: crate::terms::PAPER_KV, qa0: q };
        let gap = SeedStats::of(
            r3.iter()
                .zip(&r2)
                .map(|(r3, r2)| {
                    let n = r2.state.cells.len();
                    let w2 = per_cell(r2) + ApeParams::constant(&p, r2.state.h0, n) / n as f64;
                    (w2 - per_cell(r3)) / w2
                })
                .collect(),
        );
        // "Lower at small and large q_a0" resolved from the noise; "never above" everywhere between.
        if [1.5, 2.0, 2.5, 3.0, 3.95, 4.0].contains(&q) {
            c.push(Check::resolved_above(format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q}"), &gap));
        } else {
            let least = gap.min();
            c.push(
                Check::above(
                    format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q} (never above: every seed)"),
                    least,
                    0.0,
                )
                .seeds(&gap),
            );
        }
    }
    for q in sweep::grid(ev.preset) {
        let (mut gaps, mut polished, mut forces) = (Vec::new(), Vec::new(), Vec::new());
        for &seed in &SEEDS {
            let (s, r3) = ev.run(RunKey::Shape(ShapeSweep { seed, ..ord }, q))?;
            let TissueSource::Disorder(d) = &s.tissue else {
                return Err(anyhow!("the ordered sweep starts from a disorder-protocol tissue"));
            };
            let w2 = sweep::ordered_ape_energy_per_cell(&s.model, d.nx, d.ny, r3.state.h0)?;
            gaps.push((w2 - per_cell(r3)) / w2);
            if q <= 3.72 {
                let lr = response_of(ev.of(RunKey::PolishedOrdered(seed, q))?)?;
                let w3 = lr.reference.iter().sum::<f64>() / lr.cells as f64;
                polished.push((w2 - w3) / w2);
                forces.push(lr.response.residual_force);
            }
        }
        let gap = SeedStats::of(gaps);
        let worst = |g: &SeedStats| g.values.iter().map(|x| x.abs()).fold(f64::NEG_INFINITY, f64::max);
        if q <= 3.72 {
            let (polished, forces) = (SeedStats::of(polished), SeedStats::of(forces));
            c.push(
                Check::below(
                    format!("max|F| of the polished ordered state, q_a0 = {q} (every seed)"),
                    forces.max(),
                    POLISHED_FORCE,
                )
                .seeds(&forces),
            );
            c.push(
                Check::below(
                    format!("|W_2D − W_3D|/W_2D, ordered, polished, q_a0 = {q} (every seed)"),
                    worst(&polished),
                    EQUAL_ENERGY,
                )
                .seeds(&polished),
            );
            beyond.push(
                Check::below(
                    format!("|W_2D − W_3D|/W_2D, ordered, the shape run's end, q_a0 = {q} (every seed)"),
                    worst(&gap),
                    1e-9,
                )
                .seeds(&gap),
            );
        } else {
            c.push(Check::resolved_above(format!("(W_2D − W_3D)/W_2D, ordered, q_a0 = {q}"), &gap));
        }
    }
    Ok((c, beyond))
}

/// Claim 5, on the seed ensemble: the Lewis-law slopes resolved apical > 0 and basal < 0 at 3.0,
/// apical < 0 and basal > 0 at 3.95; at 3.81 the seed-mean slopes below a quarter of their size
/// at 3.0 ("almost flat"); the seed-mean apical n0 within half a side of 3 at 1.5 and,
/// interpolated linearly between the grid points around 2.1, of 2 there ("n0 ≈ 3, ≈ 2": the
/// nearest integer). Nothing beyond.
pub(super) fn claim_5(ev: &Evidence) -> Result<Checks> {
    let dis = ShapeSweep::DISORDERED;
    let law = |q: f64| -> Result<(SeedStats, SeedStats, SeedStats)> {
        let laws = ev
            .shapes(dis, q)?
            .iter()
            .map(|r| Ok(lewis_laws(&r.state.clone().into_computed_tissue()?)))
            .collect::<Result<Vec<_>>>()?;
        Ok((stats(&laws, |l| l.0.slope), stats(&laws, |l| l.1.slope), stats(&laws, |l| l.0.n0)))
    };
    let (a3, b3, _) = law(3.0)?;
    let (a95, b95, _) = law(3.95)?;
    let (a81, b81, _) = law(3.81)?;
    let n15 = law(1.5)?.2;
    let mut c = vec![
        Check::resolved_above("apical slope at q_a0 = 3", &a3),
        Check::resolved_below("basal slope at q_a0 = 3", &b3),
        Check::resolved_below("apical slope at q_a0 = 3.95", &a95),
        Check::resolved_above("basal slope at q_a0 = 3.95", &b95),
        Check::below("|apical slope at 3.81| / |apical slope at 3| (seed means)", (a81.mean / a3.mean).abs(), 0.25)
            .seeds(&a81),
        Check::below("|basal slope at 3.81| / |basal slope at 3| (seed means)", (b81.mean / b3.mean).abs(), 0.25)
            .seeds(&b81),
        Check::below("|apical n0 − 3| at q_a0 = 1.5 (seed mean)", (n15.mean - 3.0).abs(), 0.5).seeds(&n15),
    ];
    let grid = sweep::grid(ev.preset);
    let lo = grid.iter().cloned().filter(|&q| q <= 2.1).fold(f64::NAN, f64::max);
    let hi = grid.iter().cloned().filter(|&q| q >= 2.1).fold(f64::NAN, f64::min);
    if lo.is_finite() && hi.is_finite() {
        let (n_lo, n_hi) = (law(lo)?.2, law(hi)?.2);
        let n = if hi > lo { n_lo.mean + (n_hi.mean - n_lo.mean) * (2.1 - lo) / (hi - lo) } else { n_lo.mean };
        c.push(Check::below(
            format!("|apical n0 − 2| at q_a0 = 2.1 (seed means at {lo} and {hi})"),
            (n - 2.0).abs(),
            0.5,
        ));
    }
    Ok((c, Vec::new()))
}

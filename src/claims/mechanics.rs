//! Claims 6–11: the shear modulus, the T1 barriers, the ordered tissue and the 2D contrast
//! (docs/model.md §8).

use super::shapes::height_collapse;
use super::{stats, Check, Checks, Evidence, RunKey, COLLAPSE_GRID, HEIGHTS, RIGIDITY_THRESHOLD, SEEDS, Z};
use crate::analysis::statistics::{line_fit, relative_spread, SeedStats};
use crate::observables::median;
use crate::protocols::linear_response::LinearResponseResult;
use crate::protocols::mechanics::ShearResult;
use crate::studies::mech::{
    self, barrier_of, barrier_prefactor, barrier_stats, MechanicsSweep, PerimeterCollapse, T1Relation,
};
use crate::studies::rigidity::{classed_barriers, s0_of, Criterion, Transition, G_CELL_THRESHOLD};
use crate::terms::Component;
use anyhow::{Context, Result};

/// Claim 6, at h0 = 1.5 on the disordered 3D tissue's seed ensemble. As the paper states it
/// ("an optimal ξ corresponding to an energy minimum rather than a range of deformations that
/// would give the same minimal energy"): Δw(ξ) at 3.95 has at most one local minimum on every
/// seed and a curvature G resolved by every seed's fit; at every q_a0 the seed-mean G is finite
/// (above the solid threshold [`RIGIDITY_THRESHOLD`] w0 and resolved above [`Z`] se) and every
/// seed's fit resolves it (G above 5 fit standard errors); above 3.81 the seed-mean G is nearly
/// constant (relative spread over the grid points above 3.81 below 10 %), its perimeter and
/// volume parts vanish (each below 5 % of G, where at 3.0 the perimeter part is more than half
/// of G) and the lateral part stays finite (resolved above 0). Beyond: the minimum inside the
/// strains sampled (±3 %) on every seed; the linear-response G at every q_a0 finite with no zero
/// mode but the translations on every seed, and the fit's G equal to it within [`Z`] se of the
/// seed-paired relative difference.
pub(super) fn claim_6(ev: &Evidence) -> Result<Checks> {
    let (p, w0, d3) = (ev.preset, crate::units::w0(1.5), MechanicsSweep::DISORDERED);
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    let minima = stats(&ev.shears(d3, 3.95)?, |sh| local_minima(sh) as f64);
    c.push(
        Check::below("local minima of Δw(ξ) at q_a0 = 3.95 (at most one, every seed)", minima.max(), 1.5)
            .seeds(&minima),
    );
    beyond.push(
        Check::above("local minima of Δw(ξ) inside ±3 % at q_a0 = 3.95 (at least one, every seed)", minima.min(), 0.5)
            .seeds(&minima),
    );
    let mut above = Vec::new();
    for q in mech::grid(p) {
        let sh = ev.shears(d3, q)?;
        let g = stats(&sh, |s| s.fit.g / w0);
        c.extend(finite_modulus(q, &g, &sh));
        // A model without the term has no such part: NaN, which fails every check.
        let part = |c: Component| stats(&sh, |s| s.term_fit(c).map_or(f64::NAN, |f| f.g) / w0);
        if q == 3.0 {
            c.push(Check::above(
                "G_p / G at q_a0 = 3 (seed means; the part that vanishes above 3.81)",
                part(Component::Perimeter).mean / g.mean,
                0.5,
            ));
        }
        if q > 3.81 {
            let (gp, gv) = (part(Component::Perimeter), part(Component::Volume));
            c.push(
                Check::below(format!("|G_p| / G at q_a0 = {q} (seed means)"), gp.mean.abs() / g.mean, 0.05).seeds(&gp),
            );
            c.push(
                Check::below(format!("|G_v| / G at q_a0 = {q} (seed means)"), gv.mean.abs() / g.mean, 0.05).seeds(&gv),
            );
            c.push(Check::resolved_above(format!("lateral part G_l/w0 at q_a0 = {q}"), &part(Component::Lateral)));
            above.push(g.mean);
        }
        let lr = ev.responses(d3, q)?;
        beyond.extend(response_solid(q, "", &lr));
        let rel = SeedStats::of(sh.iter().zip(&lr).map(|(s, r)| (s.fit.g - r.response.g) / r.response.g).collect());
        beyond.push(
            Check::below(
                format!("|G_fit − G_LR| / G_LR at q_a0 = {q} (seed mean; bound {Z} se)"),
                rel.mean.abs(),
                Z * rel.se,
            )
            .seeds(&rel),
        );
    }
    if above.len() > 1 {
        c.push(Check::below(
            "relative spread of the seed-mean G over the q_a0 above 3.81",
            relative_spread(&above),
            0.1,
        ));
    }
    Ok((c, beyond))
}

/// The linear-response checks of a solid at one q_a0 (beyond the paper, claims 6 and 10): on
/// every seed G/(N w0) above [`G_CELL_THRESHOLD`] and no zero or negative mode but the
/// translations.
fn response_solid(q: f64, tissue: &str, lr: &[&LinearResponseResult]) -> [Check; 2] {
    let w0 = crate::units::w0(1.5);
    let g = stats(lr, |r| r.response.g / (w0 * r.cells as f64));
    let extra = stats(lr, |r| r.response.zero_modes.as_ref().map_or(f64::NAN, |z| (z.floppy() + z.negative) as f64));
    [
        Check::above(format!("linear-response G/(N w0){tissue} at q_a0 = {q} (every seed)"), g.min(), G_CELL_THRESHOLD)
            .seeds(&g),
        Check::below(
            format!("zero and negative modes beyond the translations{tissue} at q_a0 = {q} (every seed)"),
            extra.max(),
            0.5,
        )
        .seeds(&extra),
    ]
}

/// "G is finite" at one q_a0, from the seed ensemble's G/w0 and shear results: the seed mean
/// above the solid threshold [`RIGIDITY_THRESHOLD`] and resolved above [`Z`] se, and every
/// seed's fit resolving G (above 5 fit standard errors).
fn finite_modulus(q: f64, g: &SeedStats, sh: &[&ShearResult]) -> [Check; 3] {
    let resolved = stats(sh, |s| s.fit.g / s.fit.se_g);
    let least = resolved.min();
    [
        Check::above(format!("G/w0 at q_a0 = {q} (seed mean; solid threshold)"), g.mean, RIGIDITY_THRESHOLD).seeds(g),
        Check::resolved_above(format!("G/w0 at q_a0 = {q}"), g),
        Check::above(format!("G / its fit's standard error at q_a0 = {q} (every seed)"), least, 5.0).seeds(&resolved),
    ]
}

/// The number of interior local minima of Δw(ξ) over the strains, in order of ξ.
fn local_minima(sh: &ShearResult) -> usize {
    let mut pts: Vec<(f64, f64)> = sh.points.iter().map(|p| (p.xi, p.dw)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.windows(3).filter(|w| w[1].1 < w[0].1 && w[1].1 < w[2].1).count()
}

/// Claim 7 at 3.95: δw > 0 on every junction whose T1 could be carried out (at least half of the
/// sample), the mean barrier above 0.1 w0 (h0 = 1.5); at every height δw is roughly quadratic in
/// l (the log–log slope of δw/w0 against l/l0 within 3 standard errors plus 0.25 of 2); and the
/// prefactors `δw/w0 ÷ (l/l0)²` of the three heights agree within 3 combined standard errors,
/// while the unscaled prefactors `δw ÷ l²` differ by more than 50 %. Nothing beyond.
pub(super) fn claim_7(ev: &Evidence) -> Result<Checks> {
    let w0 = crate::units::w0(1.5);
    let b = barrier_of(ev.of(RunKey::Barrier(MechanicsSweep::DISORDERED, 1, 3.95))?)?;
    let done: Vec<_> = b.junctions.iter().filter(|j| j.refused.is_none()).collect();
    let min = done.iter().map(|j| j.dw4).fold(f64::INFINITY, f64::min);
    let (mean, _) = barrier_stats(b, None);
    let mut c = vec![
        Check::above(
            "fraction of sampled junctions carried through the T1",
            done.len() as f64 / b.junctions.len().max(1) as f64,
            0.5,
        ),
        Check::above("smallest δw/w0 at q_a0 = 3.95", min / w0, 0.0),
        Check::above("mean δw/w0 at q_a0 = 3.95", mean / w0, 0.1),
    ];
    let (mut scaled, mut raw) = (Vec::new(), Vec::new());
    for h0 in HEIGHTS {
        let (l0, w0) = (crate::units::l0(h0), crate::units::w0(h0));
        let b = barrier_of(ev.of(RunKey::Barrier(MechanicsSweep { h0, ..MechanicsSweep::DISORDERED }, 1, 3.95))?)?;
        let (pts, prefactor, prefactor_se) = barrier_prefactor(b, h0);
        c.push(Check::above(
            format!("junctions with δw > 0 at h0 = {h0} (3 needed for a slope)"),
            pts.len() as f64,
            2.5,
        ));
        if pts.len() < 3 {
            continue;
        }
        let (slope, se) = line_fit(&pts.iter().map(|&(l, d)| (l.ln(), d.ln())).collect::<Vec<_>>());
        c.push(Check::below(
            format!("|log–log slope of δw on l − 2| at h0 = {h0} (slope {slope:.3}, bound 3 se + 0.25)"),
            (slope - 2.0).abs(),
            3.0 * se + 0.25,
        ));
        scaled.push((h0, prefactor, prefactor_se));
        raw.push(prefactor * w0 / (l0 * l0));
    }
    for i in 0..scaled.len() {
        for j in i + 1..scaled.len() {
            let ((hi, ai, si), (hj, aj, sj)) = (scaled[i], scaled[j]);
            c.push(Check::below(
                format!("|prefactor δw/w0 ÷ (l/l0)², h0 = {hi} − h0 = {hj}| (bound 3 combined se)"),
                (ai - aj).abs(),
                3.0 * si.hypot(sj),
            ));
        }
    }
    c.push(Check::above("relative spread of the unscaled prefactors δw ÷ l² over h0", relative_spread(&raw), 0.5));
    Ok((c, Vec::new()))
}

/// Completed T1s a relation needs (three points for a rank correlation to mean anything).
pub const MIN_COMPLETED: usize = 3;

/// Claim 8 (Fig. S7: "the final energy after completing the T1 transition and the length of the
/// new junction also follow the relations of the pure surface tension model"). As the paper
/// states it, at 3.95 and every height, on the T1s that completed (`l' > 0.05 l0`; the others'
/// new junction closed again, counted beyond): the lateral-tension relation
/// `w' − w = δw (1 − l'²/l²)` (each junction's barrier on both sides of the 4-fold column, δw ∝ l²)
/// followed by the junctions, their median residual within 10 % of the span of w' − w (what
/// Fig. S7 a resolves by eye; the median, because "follow" is said of the cloud of points, and one
/// junction's prediction carries its own δw/l² over to the new junction amplified by (l'/l)²), in
/// both the lateral-tension model (k_p = 0) and the full model, with l' falling (rank correlation
/// < −0.8) and w' − w rising (> 0.8) with l, and the mean l + l' of the two models within 15 %
/// (0.2 l0 of ~1.4 l0, an eighth of Fig. S7 b's span). Beyond: every completed junction within
/// 10 % of the span (the largest residual); one prefactor `Ā = ⟨δw/l²⟩` for every junction,
/// incomplete T1s included (10 % of the span in the lateral-tension model, 30 % in the full one),
/// and at least half of the sample completing its T1. A relation needs at least
/// [`MIN_COMPLETED`] completed T1s (a smaller sample, as `quick`'s 8 junctions can give, fails
/// that count, and its relation's checks measure an infinite or undefined residual).
pub(super) fn claim_8(ev: &Evidence) -> Result<Checks> {
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    for h0 in HEIGHTS {
        let s = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
        let (full_b, lateral_b) =
            (barrier_of(ev.of(RunKey::Barrier(s, 1, 3.95))?)?, barrier_of(ev.of(RunKey::LateralBarrier(s, 3.95))?)?);
        let (full, lateral) = (T1Relation::completed(full_b, h0)?, T1Relation::completed(lateral_b, h0)?);
        for (name, r) in [("lateral-tension", &lateral), ("full", &full)] {
            c.push(Check::above(
                format!("completed T1s, {name} model, h0 = {h0} ({MIN_COMPLETED} needed for a relation)"),
                r.junctions as f64,
                MIN_COMPLETED as f64 - 0.5,
            ));
            c.push(Check::below(
                format!(
                    "completed T1s: median |w' − w − δw (1 − l'²/l²)| / span, {name} model, h0 = {h0} ({} junctions)",
                    r.junctions
                ),
                r.own_median / r.span,
                0.1,
            ));
            beyond.push(Check::below(
                format!("completed T1s: largest |w' − w − δw (1 − l'²/l²)| / span, {name} model, h0 = {h0}"),
                r.own_residual / r.span,
                0.1,
            ));
            c.push(Check::below(
                format!("completed T1s: rank correlation of l' with l, {name} model, h0 = {h0}"),
                r.rank_new_length,
                -0.8,
            ));
            c.push(Check::above(
                format!("completed T1s: rank correlation of w' − w with l, {name} model, h0 = {h0}"),
                r.rank_energy,
                0.8,
            ));
        }
        c.push(Check::below(
            format!("|mean (l + l') full / lateral-tension − 1|, h0 = {h0}"),
            (full.length_sum / lateral.length_sum - 1.0).abs(),
            0.15,
        ));
        let (full_all, lateral_all) = (T1Relation::of(full_b, h0)?, T1Relation::of(lateral_b, h0)?);
        for (name, r, margin) in [("lateral-tension", &lateral_all, 0.1), ("full", &full_all, 0.3)] {
            beyond.push(Check::below(
                format!("every T1: |w' − w − Ā (l² − l'²)| / span, one Ā, {name} model, h0 = {h0}"),
                r.residual / r.span,
                margin,
            ));
            beyond.push(Check::above(
                format!("fraction of the T1s that complete, {name} model, h0 = {h0}"),
                1.0 - r.incomplete as f64 / r.junctions as f64,
                0.5,
            ));
        }
    }
    Ok((c, beyond))
}

/// Claim 9, on the seed ensemble (each height prepared from the same initial tissue): h0 times the
/// perimeter parts of G and of the mean barrier, less their values at 4.0, are positive (seed
/// means) at 3.0 and 3.4; h0 = 1 and h0 = 2 move their seed means by less than the seed-to-seed
/// standard deviation at h0 = 1.5 (the rule of claim 3), while the parts themselves (not
/// multiplied by h0) differ between h0 = 1 and 2, resolved by [`Z`] se of the paired differences.
/// Nothing beyond.
pub(super) fn claim_9(ev: &Evidence) -> Result<Checks> {
    // collapse[height][seed]
    let collapse = HEIGHTS
        .iter()
        .map(|&h0| {
            let m = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
            let sh = COLLAPSE_GRID.iter().map(|&q| ev.shears(m, q)).collect::<Result<Vec<_>>>()?;
            let b = COLLAPSE_GRID.iter().map(|&q| ev.barriers(m, q)).collect::<Result<Vec<_>>>()?;
            (0..SEEDS.len())
                .map(|k| {
                    let sh: Vec<_> = sh.iter().map(|v| v[k]).collect();
                    let b: Vec<_> = b.iter().map(|v| v[k]).collect();
                    PerimeterCollapse::of(h0, &COLLAPSE_GRID, &sh, &b)
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    let reference = HEIGHTS.iter().position(|&h| h == 1.5).context("h0 = 1.5 among the heights")?;
    let mut c = Vec::new();
    for (k, q) in COLLAPSE_GRID[..2].iter().enumerate() {
        for (name, part) in [("h0 ΔG_p", 0), ("h0 Δ⟨δw_p⟩", 1)] {
            let at = |h: usize| stats(&collapse[h], |x| if part == 0 { x.modulus[k] } else { x.barrier[k] });
            let least = (0..HEIGHTS.len()).map(|h| at(h).mean).fold(f64::INFINITY, f64::min);
            c.push(Check::above(format!("smallest seed-mean {name} over h0 at q_a0 = {q}"), least, 0.0));
            let x_ref = at(reference);
            for (h, h0) in HEIGHTS.iter().enumerate().filter(|&(h, _)| h != reference) {
                c.push(height_collapse(name, *h0, *q, &at(h), &x_ref));
            }
        }
        let raw = |h: usize| stats(&collapse[h], |x| x.modulus[k] / HEIGHTS[h]);
        c.push(Check::resolved_above(
            format!("ΔG_p(h0 = 1) − ΔG_p(h0 = 2), not rescaled, at q_a0 = {q}"),
            &SeedStats::paired(&raw(0).values, &raw(HEIGHTS.len() - 1).values),
        ));
    }
    Ok((c, Vec::new()))
}

/// Claim 10, on the ordered tissue's seed ensemble. As the paper states it: at every q_a0 of the
/// grid the seed-mean G is finite (above the solid threshold and resolved above [`Z`] se) and
/// every seed's fit resolves it (G above 5 fit standard errors); at 3.95 δw > 0 on every junction
/// carried through the T1 on every seed, and at least half of each seed's sample is carried
/// through. Beyond: the linear-response G finite, with no zero mode but the translations, at
/// every q_a0 on every seed.
pub(super) fn claim_10(ev: &Evidence) -> Result<Checks> {
    let (p, w0, o) = (ev.preset, crate::units::w0(1.5), MechanicsSweep::ORDERED);
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    for q in mech::grid(p) {
        let sh = ev.shears(o, q)?;
        let g = stats(&sh, |s| s.fit.g / w0);
        c.extend(finite_modulus(q, &g, &sh));
        beyond.extend(response_solid(q, ", ordered", &ev.responses(o, q)?));
    }
    let barriers = ev.barriers(o, 3.95)?;
    let done = stats(&barriers, |b| {
        b.junctions.iter().filter(|j| j.refused.is_none()).count() as f64 / b.junctions.len().max(1) as f64
    });
    let smallest = stats(&barriers, |b| {
        b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| j.dw4).fold(f64::INFINITY, f64::min) / w0
    });
    c.push(
        Check::above("fraction of sampled junctions carried through the T1 (every seed)", done.min(), 0.5).seeds(&done),
    );
    c.push(Check::above("smallest δw/w0 at q_a0 = 3.95 (every seed)", smallest.min(), 0.0).seeds(&smallest));
    Ok((c, beyond))
}

/// A barrier below this (in w0) counts as vanished in absolute terms (beyond the paper): a
/// thousandth of the 3D model's barriers (0.2–0.3 w0 above 3.81).
pub const VANISHED_BARRIER: f64 = 1e-3;

/// "Vanish" as a figure of the barrier against q_a0 shows it (Fig. 3 d, linear axis): below 1 %
/// of its value deep in the solid phase (3.6), where a linear axis no longer tells it from zero.
pub const VANISHED_FRACTION: f64 = 0.01;

/// The median of the barriers δw/w0 of a run's carried-through junctions.
fn median_barrier(b: &crate::protocols::mechanics::BarrierResult, w0: f64) -> f64 {
    let mut v: Vec<f64> = b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| j.dw4 / w0).collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// Claim 11, the contrast with the matched 2D APE model (its G and T1 barriers vanish near
/// s0 ≈ 3.81–3.9, "as in the 2D literature"), on the claims' tissues with the field's
/// measurements. As stated: the linear-response G_2D above half of G_3D at 3.0 (seed mean), and
/// G_2D/(N w0) below [`G_CELL_THRESHOLD`] on every seed from 3.95 on; the transition s0* of the
/// bisections (on G and on the zero modes) within 3.81–3.9, widened by the bisection's half-width
/// and [`Z`] se of the tissues; the typical 2D barrier of the T1s the transition governs vanished
/// at 3.95 (the median below [`VANISHED_FRACTION`] of its value at 3.6, over the T1s whose cells
/// become polygons that can still take the target shape, pentagons or more: a T1 that makes a
/// square, smallest shape index 4 > s0 = 3.904, costs energy in a floppy tissue too), the
/// typical 3D one not (median above 0.1 w0, claim 7's scale). Beyond: the same ratio over every
/// junction; the median 2D barrier at 3.95 below [`VANISHED_BARRIER`] w0 in
/// absolute terms, and the mean 2D barrier at 3.95 below 30 % of the 3D one (both set by the T1s
/// that must make a polygon whose smallest shape index exceeds s0, a pentagon's cells a square:
/// the extension figure `ext_barriers_2d`) and below a third of its own at 3.6; s0* at the
/// literature's 3.81 within the bisection's half-width and [`Z`] se.
pub(super) fn claim_11(ev: &Evidence) -> Result<Checks> {
    let p = ev.preset;
    let (d3, d2) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D);
    let (mut c, mut beyond) = (Vec::new(), Vec::new());
    let w0 = crate::units::w0(1.5);
    for q in mech::grid(p) {
        let (g3, g2) = (ev.responses(d3, q)?, ev.responses(d2, q)?);
        if q == 3.0 {
            let ratio = SeedStats::of(g3.iter().zip(&g2).map(|(a, b)| b.response.g / a.response.g).collect());
            c.push(Check::above("linear-response G_2D / G_3D at q_a0 = 3 (seed mean)", ratio.mean, 0.5).seeds(&ratio));
        }
        if q >= 3.95 {
            let g = stats(&g2, |r| r.response.g / (w0 * r.cells as f64));
            c.push(
                Check::below(
                    format!("linear-response G_2D/(N w0) at q_a0 = {q} (every seed)"),
                    g.max(),
                    G_CELL_THRESHOLD,
                )
                .seeds(&g),
            );
        }
    }
    for crit in Criterion::ALL {
        let ts: Vec<&Transition> = ev.transitions().iter().filter(|t| t.criterion == crit).collect();
        let s = SeedStats::of(ts.iter().map(|t| t.s0_star().unwrap_or(f64::NAN)).collect());
        let half = ts.iter().map(|t| t.half_width().unwrap_or(f64::NAN)).fold(0.0, f64::max);
        let m = half + Z * s.se;
        let name = crit.name();
        c.push(
            Check::above(
                format!("transition s0* on {name} (seed mean {:.4}; bound 3.81 − half-width − {Z} se)", s.mean),
                s.mean,
                3.81 - m,
            )
            .seeds(&s),
        );
        c.push(
            Check::below(
                format!("transition s0* on {name} (seed mean {:.4}; bound 3.9 + half-width + {Z} se)", s.mean),
                s.mean,
                3.9 + m,
            )
            .seeds(&s),
        );
        beyond.push(
            Check::below(
                format!("|s0* − 3.81 (Bi et al. 2015)| on {name} (bound half-width + {Z} se)"),
                (s.mean - 3.81).abs(),
                m,
            )
            .seeds(&s),
        );
    }
    let (b3, b2, b2_low) = (
        barrier_of(ev.of(RunKey::Barrier(d3, 1, 3.95))?)?,
        barrier_of(ev.of(RunKey::Barrier(d2, 1, 3.95))?)?,
        barrier_of(ev.of(RunKey::Barrier(d2, 1, 3.6))?)?,
    );
    let (median2, median2_low) = (median_barrier(b2, w0), median_barrier(b2_low, w0));
    // The T1s the rigidity transition governs: those whose cells can still take their target
    // shape once they lose the edge (the formed polygon's smallest shape index below s0 at 3.95).
    let s0 = s0_of(3.95);
    let governed = |q: f64| -> Result<(f64, usize, usize)> {
        let (s, r) = ev.run(RunKey::Barrier(d2, 1, q))?;
        let all = classed_barriers(s, r)?;
        let mut v: Vec<f64> = all.iter().filter(|b| b.formed_index < s0 && b.dw4.is_finite()).map(|b| b.dw4).collect();
        let n = v.len();
        Ok((median(&mut v), n, all.len()))
    };
    let ((g2, n2, of2), (g2_low, _, _)) = (governed(3.95)?, governed(3.6)?);
    c.push(Check::below(
        format!(
            "median δw_2D at q_a0 = 3.95 / at 3.6, T1s forming a pentagon or more (shape index below s0 = {s0:.3}; {n2} of {of2} junctions)"
        ),
        g2 / g2_low,
        VANISHED_FRACTION,
    ));
    beyond.push(Check::below(
        "median δw_2D at q_a0 = 3.95 / median δw_2D at 3.6, every junction",
        median2 / median2_low,
        VANISHED_FRACTION,
    ));
    c.push(Check::above("median δw_3D/w0 at q_a0 = 3.95", median_barrier(b3, w0), 0.1));
    let (m3, m2, m2_low) = (barrier_stats(b3, None).0, barrier_stats(b2, None).0, barrier_stats(b2_low, None).0);
    beyond.push(Check::below("median δw_2D/w0 at q_a0 = 3.95", median2, VANISHED_BARRIER));
    beyond.push(Check::below("mean δw_2D / mean δw_3D at q_a0 = 3.95", m2 / m3, 0.3));
    beyond.push(Check::below("mean δw_2D at 3.95 / mean δw_2D at 3.6", m2 / m2_low, 1.0 / 3.0));
    Ok((c, beyond))
}

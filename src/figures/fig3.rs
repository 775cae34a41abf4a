//! Fig. 3: the 3D tissue is solid at every q_a0, the matched 2D APE model is not.
//! (a) Δw/w0 vs ξ at q_a0 = 3.95 with the harmonic fit; (b) G/w0 vs q_a0 for h0 = 1, 1.5, 2, and
//! the 2D APE model (h0 = 1.5, dashed); (c) T1 barriers δw/w0 vs l/l0 at 3.95 for the three
//! heights; (d) mean ± sd of δw/w0 vs q_a0 (h0 = 1.5) and the 2D model's mean.
//!
//! Runs: [`crate::studies::mech`] shear and barrier sweeps at three heights, and both in 2D. Lengths over
//! `l0 = sqrt(2/(3√3 h0))`, energies over `w0 = l0 h0`, per height.

use super::fig1fg::HEIGHT_MARKS;
use super::mech_rows::{Barrier, MeanBarrier, Modulus, ShearPoint};
use super::print::{
    draw_panel, entries, log_range, spans_decades, Mark, Panel, Reference, Series, Sheet, APICAL, BASAL, MODEL_2D,
    TWO_COLUMNS,
};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::analysis::statistics::SeedStats;
use crate::protocols::mechanics::ShearResult;
use crate::scene::RunResult;
use crate::studies::mech::{barrier_of, barrier_prefactor, barrier_stats, grid, shear_of, MechanicsSweep};
use crate::studies::{PartRuns, Parts, RunSet, ENSEMBLE_SEEDS};
use crate::table::to_csv;
use crate::units::{l0, w0};
use anyhow::Result;
use plotters::prelude::*;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig3",
    about: "Fig. 3: pure-shear Δw at 3.95 (a), G vs q_a0 (b), T1 barriers vs l at 3.95 (c), mean barrier vs q_a0 (d); b, d beside the 2D APE model",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The heights and their colours.
pub const HEIGHTS: [(f64, RGBColor); 3] = super::fig1fg::HEIGHTS;

/// The sweeps in scene order: three 3D heights, then the 2D model.
pub fn sweeps() -> Vec<MechanicsSweep> {
    let mut v: Vec<MechanicsSweep> =
        HEIGHTS.iter().map(|&(h0, _)| MechanicsSweep { h0, ..MechanicsSweep::DISORDERED }).collect();
    v.push(MechanicsSweep::APE_2D);
    v
}

/// The sweeps whose G panel b draws over [`ENSEMBLE_SEEDS`] (seed 1 is the sweep's own run): the
/// 3D tissue at h0 = 1.5 and the 2D model, on the tissues claims 6 and 11 read.
fn ensemble_sweeps() -> [MechanicsSweep; 2] {
    [MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D]
}

fn parts(preset: Preset) -> Parts {
    let g = grid(preset);
    let mut parts = mechanics_parts(preset, &sweeps());
    for s in ensemble_sweeps() {
        for &seed in &ENSEMBLE_SEEDS[1..] {
            let scenes = g.iter().map(|&q| s.shear_with(&s.seeded(preset, seed), q)).collect();
            parts = parts.part(ensemble_part(&s, seed), scenes);
        }
    }
    parts
}

/// The label of a sweep's pure-shear runs on another tissue than seed 1's.
fn ensemble_part(s: &MechanicsSweep, seed: u64) -> String {
    format!("{}, seed {seed}", shear_part(s))
}

/// The parts of a mechanics figure (Fig. 3, S6–S10): every sweep's pure-shear runs over the
/// grid ([`shear_part`]), then every sweep's T1-barrier runs ([`barrier_part`]).
pub(super) fn mechanics_parts(preset: Preset, sweeps: &[MechanicsSweep]) -> Parts {
    let g = grid(preset);
    let shears = sweeps.iter().map(|s| (shear_part(s), g.iter().map(|&q| s.shear(preset, q)).collect()));
    let barriers = sweeps.iter().map(|s| (barrier_part(s), g.iter().map(|&q| s.barrier(preset, q)).collect()));
    shears.chain(barriers).fold(Parts::new(), |parts, (label, scenes)| parts.part(label, scenes))
}

/// The label of a sweep's pure-shear runs.
pub(super) fn shear_part(s: &MechanicsSweep) -> String {
    format!("pure shear, {}", label(s))
}

/// The label of a sweep's T1-barrier runs.
pub(super) fn barrier_part(s: &MechanicsSweep) -> String {
    format!("T1 barriers, {}", label(s))
}

fn label(s: &MechanicsSweep) -> String {
    if s.ape_2d {
        format!("2D APE, h_0 = {}", s.h0)
    } else {
        format!("3D, h_0 = {}", s.h0)
    }
}

/// A sweep's colour and mark: each height its own (their curves collapse), the 2D model dashed.
fn style(s: &MechanicsSweep) -> (RGBColor, Mark) {
    match HEIGHTS.iter().position(|h| h.0 == s.h0) {
        _ if s.ape_2d => (MODEL_2D, Mark::DashedHollow),
        Some(k) => (HEIGHTS[k].1, HEIGHT_MARKS[k]),
        None => (BLACK, Mark::Line),
    }
}

/// The model column of the CSV.
fn model(s: &MechanicsSweep) -> &'static str {
    if s.ape_2d {
        "2d_ape"
    } else {
        "3d"
    }
}

fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let d = (hi - lo).max(1e-12) * pad;
    (lo - d, hi + d)
}

/// Panels a and b: Δw(ξ) at 3.95 for h0 = 1.5 with its fit, G/w0 per sweep; and their tables.
struct Shears {
    moduli: Vec<Series>,
    /// The relaxed Δw(ξ) and the fit's curve.
    pure_shear: [Vec<(f64, f64)>; 2],
    /// Points of the tissue ensembles drawn on a log axis (mean > 0) whose bar reaches zero
    /// (mean − sd ≤ 0).
    unbarred: usize,
    a: Vec<ShearPoint>,
    b: Vec<Modulus>,
}

/// Panels c and d: the barriers against length at 3.95 (with claim 7's guide), the mean ± sd
/// against q_a0 at h0 = 1.5; and their tables.
struct Barriers {
    scatter: Vec<Series>,
    means: Vec<Series>,
    c: Vec<Barrier>,
    d: Vec<MeanBarrier>,
}

/// The shear sweeps' series (panels a, b): every sweep on seed 1's tissue with the fit's
/// standard error, but those of `ensembles` (their runs on the other seeds of
/// [`ENSEMBLE_SEEDS`], in that order), drawn as the mean ± sd over the tissues.
fn shear_series(
    sw: &[MechanicsSweep],
    shears: &[PartRuns],
    ensembles: &[(MechanicsSweep, Vec<Vec<&RunResult>>)],
) -> Result<Shears> {
    // One table per panel (docs/data.md).
    let (mut table_a, mut table_b) = (Vec::new(), Vec::new());
    // (b) G/w0 and (a) Δw(ξ) at 3.95 for h0 = 1.5.
    let mut moduli: Vec<Series> = Vec::new();
    let mut pure_shear = [Vec::new(), Vec::new()];
    let mut unbarred = 0;
    for (s, (sc, rs)) in sw.iter().zip(shears) {
        let u = w0(s.h0);
        let (mut pts, mut se) = (Vec::new(), Vec::new());
        for (scene, r) in sc.iter().zip(rs) {
            let sh = shear_of(r)?;
            let q = scene.model.qa0;
            let row = modulus(s, scene.seed, q, sh);
            pts.push((q, row.g_over_w0));
            se.push(row.g_se_over_w0);
            table_b.push(row);
            if q == 3.95 && *s == MechanicsSweep::DISORDERED {
                for p in &sh.points {
                    let row = ShearPoint { model: model(s), h0: s.h0, qa0: q, xi: p.xi, dw_over_w0: p.dw / u };
                    pure_shear[0].push((row.xi, row.dw_over_w0));
                    table_a.push(row);
                }
                let f = sh.fit;
                pure_shear[1] = (0..=60)
                    .map(|k| {
                        let xi = 0.97 + 0.001 * k as f64;
                        (xi, (f.g * (xi - f.xi0).powi(2) / 2.0 + f.w_tilde) / u)
                    })
                    .collect();
            }
        }
        let (color, mark) = style(s);
        let Some((_, others)) = ensembles.iter().find(|(e, _)| e == s) else {
            moduli.push(Series::new(label(s), color, mark, pts).errors(se));
            continue;
        };
        // G on every tissue: seed 1's (above), then the others', point by point.
        let mut per_tissue: Vec<Vec<f64>> = pts.iter().map(|p| vec![p.1]).collect();
        for (&seed, rs) in ENSEMBLE_SEEDS[1..].iter().zip(others) {
            anyhow::ensure!(
                rs.len() == sc.len(),
                "seed {seed} of {} has {} runs, not {}",
                label(s),
                rs.len(),
                sc.len()
            );
            for ((scene, r), g) in sc.iter().zip(rs).zip(&mut per_tissue) {
                let row = modulus(s, seed, scene.model.qa0, shear_of(r)?);
                g.push(row.g_over_w0);
                table_b.push(row);
            }
        }
        let stats: Vec<SeedStats> = per_tissue.into_iter().map(SeedStats::of).collect();
        unbarred += stats.iter().filter(|st| st.mean > 0.0 && st.mean - st.sd <= 0.0).count();
        let mean = pts.iter().zip(&stats).map(|(p, st)| (p.0, st.mean)).collect();
        let name = format!("{}, {} tissues", label(s), ENSEMBLE_SEEDS.len());
        moduli.push(Series::new(name, color, mark, mean).errors(stats.iter().map(|st| st.sd).collect()));
    }
    Ok(Shears { moduli, pure_shear, unbarred, a: table_a, b: table_b })
}

/// Panel b's row of a sweep's shear run on the tissue of `seed` at `qa0`.
fn modulus(s: &MechanicsSweep, seed: u64, qa0: f64, sh: &ShearResult) -> Modulus {
    let u = w0(s.h0);
    Modulus { model: model(s), h0: s.h0, seed, qa0, g_over_w0: sh.fit.g / u, g_se_over_w0: sh.fit.se_g / u }
}

/// The barrier sweeps' series (panels c, d).
fn barrier_series(sw: &[MechanicsSweep], barriers: &[PartRuns]) -> Result<Barriers> {
    let (mut table_c, mut table_d) = (Vec::new(), Vec::new());
    // (c) δw/w0 vs l/l0 at 3.95, (d) mean ± sd vs q_a0 at h0 = 1.5 and 2D.
    let (mut scatter, mut means) = (Vec::new(), Vec::new());
    let mut guide = None;
    for (s, (sc, rs)) in sw.iter().zip(barriers) {
        let (u, l) = (w0(s.h0), l0(s.h0));
        let (mut m, mut sds) = (Vec::new(), Vec::new());
        for (scene, r) in sc.iter().zip(rs) {
            let b = barrier_of(r)?;
            let q = scene.model.qa0;
            let (mean, sd) = barrier_stats(b, None);
            let row =
                MeanBarrier { model: model(s), h0: s.h0, qa0: q, mean_dw4_over_w0: mean / u, sd_dw4_over_w0: sd / u };
            m.push((q, row.mean_dw4_over_w0));
            sds.push(row.sd_dw4_over_w0);
            table_d.push(row);
            if q == 3.95 && !s.ape_2d {
                let first = table_c.len();
                table_c.extend(b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| Barrier {
                    model: model(s),
                    h0: s.h0,
                    qa0: q,
                    l_over_l0: j.length / l,
                    dw4_over_w0: j.dw4 / u,
                }));
                let pts: Vec<(f64, f64)> = table_c[first..].iter().map(|r| (r.l_over_l0, r.dw4_over_w0)).collect();
                let color = style(s).0;
                let mark = if s.h0 == 1.5 { Mark::Hollow } else { Mark::Points };
                scatter.push(Series::new(label(s), color, mark, pts));
                if *s == MechanicsSweep::DISORDERED {
                    guide = Some(barrier_prefactor(b, s.h0).1);
                }
            }
        }
        if s.h0 == 1.5 {
            let (color, name) = if s.ape_2d { (MODEL_2D, "2D APE") } else { (APICAL, "3D") };
            let mark = if s.ape_2d { Mark::LineHollow } else { Mark::Line };
            means.push(Series::new(format!("{name}, h_0 = 1.5, mean"), color, mark, m).band(sds));
        }
    }
    // Claim 7: δw roughly quadratic in l; the guide is the claim's prefactor at h0 = 1.5.
    if let Some(a) = guide {
        let hi = scatter.iter().flat_map(|s| s.points.iter().map(|p| p.0)).fold(0.0, f64::max);
        let curve = (0..=40).map(|k| hi * k as f64 / 40.0).map(|x| (x, a * x * x)).collect();
        let grey = RGBColor(120, 120, 120);
        scatter.push(Series::new(
            format!("{a:.3} (l/l_0)^2 (h_0 = 1.5 mean prefactor)"),
            grey,
            Mark::DashedRule,
            curve,
        ));
    }
    Ok(Barriers { scatter, means, c: table_c, d: table_d })
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let g = grid(preset);
    let sw = sweeps();
    let shears = sw.iter().map(|s| inputs.part(&shear_part(s))).collect::<Result<Vec<_>>>()?;
    let barriers = sw.iter().map(|s| inputs.part(&barrier_part(s))).collect::<Result<Vec<_>>>()?;
    let ensembles = ensemble_sweeps()
        .into_iter()
        .map(|s| {
            let others = ENSEMBLE_SEEDS[1..].iter().map(|&seed| Ok(inputs.part(&ensemble_part(&s, seed))?.1));
            Ok((s, others.collect::<Result<Vec<_>>>()?))
        })
        .collect::<Result<Vec<_>>>()?;
    let Shears { moduli, pure_shear, unbarred, a: table_a, b: table_b } = shear_series(&sw, &shears, &ensembles)?;
    let Barriers { scatter, means, c: table_c, d: table_d } = barrier_series(&sw, &barriers)?;
    let [relaxed, fit] = pure_shear;
    let x = (g[0] - 0.05, g[g.len() - 1] + 0.05);
    let a = vec![
        Series::new("relaxed at fixed topology", BASAL, Mark::Points, relaxed),
        Series::new("harmonic fit", APICAL, Mark::DashedRule, fit),
    ];
    // G and the mean barrier span decades between the 3D and the 2D model (2D G ~ 10⁻⁸ w0
    // against 3D ~ 300 w0 at 3.95): log axes for panels b and d.
    let frame = |series: &[Series], log: bool, x: Option<(f64, f64)>| {
        let pts = || series.iter().flat_map(|c| c.points.iter().copied());
        let log_y = log && spans_decades(pts().map(|p| p.1));
        let xr = x.unwrap_or_else(|| range(pts().map(|p| p.0), 0.08));
        let ys: Vec<f64> = series.iter().flat_map(Series::y_extent).collect();
        let yr = if log_y { log_range(ys.into_iter()) } else { range(ys.into_iter().chain([0.0]), 0.1) };
        (xr, yr, log_y)
    };
    let q = "target shape index q_a^0";
    let panels = [
        (
            "a",
            "pure shear, q_a^0 = 3.95, h_0 = 1.5",
            "elongation ξ",
            "Δw/w_0",
            frame(&a, false, Some((0.965, 1.035))),
            &a,
            false,
        ),
        ("b", "shear modulus", q, "G/w_0", frame(&moduli, true, Some(x)), &moduli, true),
        (
            "c",
            "T1 barriers, q_a^0 = 3.95",
            "junction length l/l_0",
            "δw/w_0",
            frame(&scatter, false, None),
            &scatter,
            false,
        ),
        ("d", "mean T1 barrier", q, "mean δw/w_0", frame(&means, true, Some(x)), &means, true),
    ];
    let refs = Reference::shape_lines();
    let dropped = means
        .iter()
        .flat_map(|s| s.points.iter().zip(s.band.iter().flatten()))
        .filter(|(p, b)| p.1 - *b <= 0.0)
        .count();
    let mut notes = vec![format!(
        "b: bars: standard error of the harmonic fit on seed 1's tissue; for the {} tissues, standard deviation \
         over them; d: bands: standard deviation over the junctions",
        ENSEMBLE_SEEDS.len()
    )];
    let below = moduli.iter().flat_map(|s| &s.points).filter(|p| p.1 <= 0.0).count();
    if below > 0 && panels[1].4 .2 {
        let (n, lie) = if below == 1 { ("point", "lies") } else { ("points", "lie") };
        notes.push(format!("b: {below} {n} with G ≤ 0 {lie} below the log axis (its value is in the table)"));
    }
    // A bar that would reach zero runs to the log axis's floor: say how many.
    if unbarred > 0 && panels[1].4 .2 {
        notes.push(format!(
            "b: at {unbarred} {} mean − sd ≤ 0 (G consistent with zero): the bar runs to the axis floor",
            if unbarred == 1 { "point" } else { "points" }
        ));
    }
    if dropped > 0 && panels[3].4 .2 {
        let n = if dropped == 1 { "point" } else { "points" };
        notes.push(format!("d: at {dropped} {n} mean − sd ≤ 0: the band is cut at the log axis's floor"));
    }
    let legend = entries(a.iter().chain(&moduli).chain(&scatter).chain(&means), &refs);
    let sheet = Sheet { width_in: TWO_COLUMNS, panels_in: 5.0, grid: (2, 2), legend, notes };
    let svg = sheet.render(|areas| {
        for (area, (letter, title, xd, yd, (xr, yr, log_y), series, refs_on)) in areas.iter().zip(panels) {
            let panel = Panel::new(letter, xd, yd, xr, yr).title(title).log_y(log_y);
            draw_panel(area, &panel, series, if refs_on { &refs } else { &[] }).map_err(plot_error)?;
        }
        Ok(())
    })?;
    Ok(Rendered::tables(
        svg,
        [("a", to_csv(&table_a)?), ("b", to_csv(&table_b)?), ("c", to_csv(&table_c)?), ("d", to_csv(&table_d)?)],
    ))
}

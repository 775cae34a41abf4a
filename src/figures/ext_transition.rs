//! Extension figure (not a panel of the paper): the matched 2D APE model's rigidity transition
//! as the tissue grows ([`crate::studies::rigidity`]). (a) The linear-response G per cell at
//! every state the bisections evaluated, against the 2D model's own target shape index s0;
//! (b) the zero modes beyond the translations, per degree of freedom; (c) the transition s0* of
//! every tissue against its number of cells, on both criteria, with the mean ± standard error
//! per size, beside the literature's p0* ≈ 3.81 (Bi et al. 2015) and the 3.8–3.9 the paper
//! quotes for later studies (Merkel et al. 2019 among them).

use super::print::row_figure;
use super::print::{draw_panel, entries, Mark, Panel, Reference, Series, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::analysis::statistics::SeedStats;
use crate::scene::{RunResult, Scene};
use crate::studies::rigidity::{s0_of, Criterion, RigidityStudy, Transition, G_CELL_THRESHOLD};
use crate::studies::{Adaptive, Parts, RunSet};
use crate::table::to_csv;
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "ext_transition_2d",
    about: "Extension: the 2D APE model's rigidity transition in s0 on 144-1024-cell tissues, by bisection on the linear-response G and on the zero modes (adaptive)",
    parts,
    render,
    timed: false,
    adaptive: Some(Adaptive { next, expected }),
};

/// The runs, each found by its scene.
fn parts(preset: Preset) -> Parts {
    RigidityStudy::of(preset).transition_scenes().into()
}

fn next(preset: Preset, lookup: &dyn Fn(&Scene) -> Option<RunResult>) -> Result<Vec<Scene>> {
    RigidityStudy::of(preset).next_runs(lookup)
}

/// One representative scene (the bracket's middle) per midpoint of every tissue's bisections.
/// The two criteria's bisections share their runs where they agree, as they did on every state of
/// the `converged` study (40 midpoints per size after four rounds: one per tissue and round).
fn expected(preset: Preset) -> Vec<Scene> {
    RigidityStudy::of(preset).expected_midpoints()
}

/// The colour of a tissue size.
pub fn size_color(side: usize) -> RGBColor {
    match side {
        12 => RGBColor(40, 90, 200),
        24 => RGBColor(200, 60, 40),
        32 => RGBColor(30, 140, 60),
        48 => RGBColor(130, 60, 160),
        _ => RGBColor(90, 90, 90),
    }
}

/// A colour halfway to white.
pub fn lighter(c: RGBColor) -> RGBColor {
    let half = |v: u8| v + (255 - v) / 2;
    RGBColor(half(c.0), half(c.1), half(c.2))
}

/// The legend label of p0* = 3.81 (vertical in a, b; horizontal in c).
const BI_LABEL: &str = "p_0^* = 3.81 (Bi et al. 2015)";

/// The literature's transition of the disordered 2D vertex model (Bi et al., Nat. Phys. 11,
/// 1074 (2015)).
pub const P0_STAR_BI: f64 = 3.81;

/// The statistics of one size's transitions on one criterion: the tissues whose bracket held it.
pub fn size_stats(ts: &[Transition], side: usize, c: Criterion) -> Option<SeedStats> {
    let v: Vec<f64> =
        ts.iter().filter(|t| t.side == side && t.criterion == c).filter_map(Transition::s0_star).collect();
    (!v.is_empty()).then(|| SeedStats::of(v))
}

/// A row of `ext_transition_2d_points.csv`: one state a bisection evaluated (docs/data.md).
#[derive(Default, Serialize)]
struct PointRow {
    side: usize,
    cells: usize,
    seed: u64,
    qa0: f64,
    s0: f64,
    g_over_w0: f64,
    g_per_cell_over_w0: f64,
    floppy_modes: usize,
    dof: usize,
    negative_modes: usize,
    constraints: usize,
    residual_force: f64,
    energy_per_cell: f64,
    rounds: usize,
}

/// A row of `ext_transition_2d_tissues.csv`: one tissue's bisection on one criterion; a bound
/// the bracket lacks is an empty cell.
#[derive(Default, Serialize)]
struct TissueRow {
    side: usize,
    cells: usize,
    seed: u64,
    criterion: &'static str,
    qa0_solid: Option<f64>,
    qa0_floppy: Option<f64>,
    s0_star: Option<f64>,
    half_width: Option<f64>,
    evaluations: usize,
}

/// A row of `ext_transition_2d_sizes.csv`: one size's transitions on one criterion; the
/// statistics are empty cells when no bracket held it.
#[derive(Default, Serialize)]
struct SizeRow {
    cells: usize,
    criterion: &'static str,
    tissues: usize,
    bracketed: usize,
    s0_mean: Option<f64>,
    s0_sd: Option<f64>,
    s0_se: Option<f64>,
    qa0_mean: Option<f64>,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let st = RigidityStudy::of(inputs.preset);
    let lookup = |s: &Scene| inputs.scenes.iter().position(|x| x == s).map(|k| inputs.results[k].clone());
    let ts = st.transitions(&lookup)?;
    // Every distinct state (the two criteria share most), by tissue.
    let mut points: Vec<(usize, u64, crate::studies::rigidity::Point)> = Vec::new();
    for t in &ts {
        for p in &t.evaluated {
            if !points.iter().any(|(side, seed, q)| *side == t.side && *seed == t.seed && q.qa0 == p.qa0) {
                points.push((t.side, t.seed, p.clone()));
            }
        }
    }
    points.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.qa0.total_cmp(&b.2.qa0)));
    let point_rows: Vec<PointRow> = points
        .iter()
        .map(|&(side, seed, ref p)| PointRow {
            side,
            cells: p.cells,
            seed,
            qa0: p.qa0,
            s0: p.s0,
            g_over_w0: p.g,
            g_per_cell_over_w0: p.g_per_cell,
            floppy_modes: p.floppy_modes,
            dof: p.dof,
            negative_modes: p.negative,
            constraints: p.constraints,
            residual_force: p.residual_force,
            energy_per_cell: p.energy_per_cell,
            rounds: p.rounds,
        })
        .collect();
    let tissues: Vec<TissueRow> = ts
        .iter()
        .map(|t| TissueRow {
            side: t.side,
            cells: t.side * t.side,
            seed: t.seed,
            criterion: t.criterion.name(),
            qa0_solid: t.solid,
            qa0_floppy: t.floppy,
            s0_star: t.s0_star(),
            half_width: t.half_width(),
            evaluations: t.evaluated.len(),
        })
        .collect();
    let mut sizes = Vec::new();
    for &side in &st.sides {
        for c in Criterion::ALL {
            let n = ts.iter().filter(|t| t.side == side && t.criterion == c).count();
            let s = size_stats(&ts, side, c);
            sizes.push(SizeRow {
                cells: side * side,
                criterion: c.name(),
                tissues: n,
                bracketed: s.as_ref().map_or(0, |s| s.values.len()),
                s0_mean: s.as_ref().map(|s| s.mean),
                s0_sd: s.as_ref().map(|s| s.sd),
                s0_se: s.as_ref().map(|s| s.se),
                qa0_mean: s.as_ref().map(|s| s.mean + crate::studies::rigidity::s0_offset(1.5, 10.0)),
            });
        }
    }
    let svg = draw(&st, &ts, &points)?;
    Ok(Rendered::tables(
        svg,
        [("points", to_csv(&point_rows)?), ("tissues", to_csv(&tissues)?), ("sizes", to_csv(&sizes)?)],
    ))
}

/// Width and height of the figure's panels in inches (the legend strip below them adds its own).
const SIZE: (f64, f64) = (TWO_COLUMNS, 2.4);

/// Panel c: s0* per tissue and criterion, the size means ± se, and the literature's lines; with
/// the panel's range of N.
fn transition_series(st: &RigidityStudy, ts: &[Transition]) -> (Vec<Series>, (f64, f64)) {
    let n_of = |side: usize| (side * side) as f64;
    let mut c = Vec::new();
    for (k, crit) in Criterion::ALL.iter().enumerate() {
        let shift = if k == 0 { 0.985 } else { 1.015 };
        for &side in &st.sides {
            let mine: Vec<&Transition> = ts.iter().filter(|t| t.side == side && t.criterion == *crit).collect();
            c.push(Series::new(
                "",
                lighter(size_color(side)),
                if k == 0 { Mark::Points } else { Mark::Hollow },
                mine.iter().filter_map(|t| t.s0_star()).map(|s| (n_of(side) * shift, s)).collect(),
            ));
        }
        let means: Vec<(f64, SeedStats)> =
            st.sides.iter().filter_map(|&side| size_stats(ts, side, *crit).map(|s| (n_of(side) * shift, s))).collect();
        c.push(
            Series::new(
                match crit {
                    Criterion::Modulus => "G > 0: mean ± se",
                    Criterion::ZeroModes => "no zero modes: mean ± se",
                },
                BLACK,
                if k == 0 { Mark::Line } else { Mark::DashedHollow },
                means.iter().map(|(n, s)| (*n, s.mean)).collect(),
            )
            .errors(means.iter().map(|(_, s)| s.se).collect()),
        );
    }
    let (n_lo, n_hi) = (0.0, n_of(*st.sides.last().unwrap_or(&12)) * 1.15);
    for (y, label, dash) in [(P0_STAR_BI, BI_LABEL, (4, 3)), (3.9, "3.9: the upper end of later 2D studies", (0, 0))] {
        c.push(Series::new(
            label,
            if dash.0 == 4 { BLACK } else { RGBColor(100, 100, 100) },
            if dash.0 == 4 { Mark::DashedRule } else { Mark::Rule },
            vec![(n_lo, y), (n_hi, y)],
        ));
    }
    (c, (n_lo, n_hi))
}

fn draw(
    st: &RigidityStudy,
    ts: &[Transition],
    points: &[(usize, u64, crate::studies::rigidity::Point)],
) -> Result<String> {
    let (lo, hi) = (s0_of(st.bracket.0) - 0.01, s0_of(st.bracket.1) + 0.01);
    let bi = || Reference { x: P0_STAR_BI, label: BI_LABEL.into(), dash: (4, 3), color: BLACK };
    // (a) G per cell, floppy states at the floor.
    let floor = 1e-10;
    let mut a = Vec::new();
    let mut b = Vec::new();
    for &side in &st.sides {
        let pts: Vec<&crate::studies::rigidity::Point> = points.iter().filter(|p| p.0 == side).map(|p| &p.2).collect();
        let label = format!("N = {}", side * side);
        let (relaxed, creeping): (Vec<&crate::studies::rigidity::Point>, Vec<_>) =
            pts.iter().partition(|p| p.relaxed());
        a.push(Series::new(
            label.clone(),
            size_color(side),
            Mark::Hollow,
            relaxed.iter().map(|p| (p.s0, p.g_per_cell.max(floor))).collect(),
        ));
        a.push(Series::new(
            "",
            size_color(side),
            Mark::Points,
            creeping.iter().map(|p| (p.s0, p.g_per_cell.max(floor))).collect(),
        ));
        b.push(Series::new(
            "",
            size_color(side),
            Mark::Hollow,
            pts.iter().map(|p| (p.s0, p.floppy_modes as f64 / p.dof as f64)).collect(),
        ));
    }
    a.push(Series::new(
        "solid threshold",
        RGBColor(120, 120, 120),
        Mark::DashedRule,
        vec![(lo, G_CELL_THRESHOLD), (hi, G_CELL_THRESHOLD)],
    ));
    let g_max = points.iter().map(|p| p.2.g_per_cell).fold(1.0, f64::max);
    let f_max = points.iter().map(|p| p.2.floppy_modes as f64 / p.2.dof as f64).fold(0.05, f64::max);
    // (c) s0* per tissue and the size means.
    let (c, (n_lo, n_hi)) = transition_series(st, ts);
    let s_vals = ts.iter().filter_map(Transition::s0_star);
    let (s_lo, s_hi) = s_vals.fold((3.78f64, 3.92f64), |(l, h), v| (l.min(v - 0.01), h.max(v + 0.01)));
    let legend = entries(a.iter().chain(&c), &[bi()]);
    let unrelaxed = format!(
        "filled: not relaxed to a minimum in {} rounds of FIRE and Newton (counts as floppy)",
        crate::protocols::linear_response::ROUNDS
    );
    let notes = [
        "a, b: every state the bisections evaluated; G/(N w_0) ≤ 10⁻¹⁰ drawn at 10⁻¹⁰",
        unrelaxed.as_str(),
        "c: one marker per tissue and criterion (filled: G, open: zero modes), offset in N for legibility",
    ];
    let svg = row_figure(SIZE.0, SIZE.1, 3, &legend, &notes, |panels| {
        draw_panel(
            &panels[0],
            &Panel::new("a", "target shape index s_0 (2D)", "G/(N w_0)", (lo, hi), (floor / 3.0, g_max * 3.0))
                .log_y(true),
            &a,
            &[bi()],
        )
        .map_err(plot_error)?;
        draw_panel(
            &panels[1],
            &Panel::new("b", "target shape index s_0 (2D)", "zero modes / coordinates", (lo, hi), (0.0, f_max * 1.15)),
            &b,
            &[bi()],
        )
        .map_err(plot_error)?;
        draw_panel(&panels[2], &Panel::new("c", "cells N", "transition s_0^*", (n_lo, n_hi), (s_lo, s_hi)), &c, &[])
            .map_err(plot_error)?;
        Ok(())
    })?;
    Ok(svg)
}

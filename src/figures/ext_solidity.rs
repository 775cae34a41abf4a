//! Extension figure (not a panel of the paper): the 3D model's rigidity as the tissue grows
//! ([`crate::studies::rigidity`]). (a) The linear-response G per cell against q_a0 for N = 144,
//! 576 and 1024 cells (mean ± sd over the tissues), beside the matched 2D APE model's on the same
//! tissues; (b) the held edges' constraints per cell of the 3D states (the edges at their cusp,
//! docs/model.md §3); (c) the 3D G per cell against N at the study's lowest, middle and highest
//! q_a0: if it fell with N, a large tissue would be floppy.

use super::ext_transition::size_color;
use super::print::row_figure;
use super::print::{draw_panel, entries, Mark, Panel, Series, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::analysis::statistics::SeedStats;
use crate::studies::mech::response_of;
use crate::studies::rigidity::{Point, RigidityStudy};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "ext_solidity_3d",
    about: "Extension: the 3D model's linear-response G per cell and held edges at q_a0 = 3.9-4.5 on 144-1024-cell tissues, beside the 2D model's",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The runs, each a part labelled by its model, tissue and q_a0.
fn parts(preset: Preset) -> Parts {
    RigidityStudy::of(preset).solidity_parts()
}

/// G/(N w0) values below this are drawn at it (a floppy state's G is rounding).
const FLOOR: f64 = 1e-10;

/// A row of `ext_solidity_3d.csv`: one tissue's linear response at one q_a0 (docs/data.md).
#[derive(Default, Serialize)]
struct ResponseRow {
    model: &'static str,
    side: usize,
    cells: usize,
    seed: u64,
    qa0: f64,
    s0: f64,
    g_over_w0: f64,
    g_per_cell_over_w0: f64,
    floppy_modes: usize,
    negative_modes: usize,
    dof: usize,
    constraints: usize,
    held_apical: usize,
    held_basal: usize,
    held_mid: usize,
    collapsed: usize,
    residual_force: f64,
    solve: &'static str,
}

/// Per (model, side) the points over seeds at each q_a0.
type PointsBySize = Vec<(bool, usize, Vec<Vec<Point>>)>;

/// The table of the per-tissue points, and the points per (model, side) over seeds at each q_a0.
fn response_rows(inputs: &RunSet, st: &RigidityStudy) -> Result<(Vec<ResponseRow>, PointsBySize)> {
    let mut table = Vec::new();
    // rows[(model, side)][q index] = points over seeds.
    let mut rows: PointsBySize = Vec::new();
    for &side in &st.sides {
        for ape in [false, true] {
            let mut per_q = Vec::new();
            for &q in &st.grid_3d {
                let mut v = Vec::new();
                for &seed in &st.seeds_3d {
                    let r = response_of(inputs.only(&RigidityStudy::solidity_label(ape, side, seed, q))?)?;
                    let p = Point::of(q, 1.5, r);
                    let h = r.response.held;
                    table.push(ResponseRow {
                        model: if ape { "2d_ape" } else { "3d" },
                        side,
                        cells: p.cells,
                        seed,
                        qa0: q,
                        s0: p.s0,
                        g_over_w0: p.g,
                        g_per_cell_over_w0: p.g_per_cell,
                        floppy_modes: p.floppy_modes,
                        negative_modes: p.negative,
                        dof: p.dof,
                        constraints: h.constraints,
                        held_apical: h.apical,
                        held_basal: h.basal,
                        held_mid: h.mid,
                        collapsed: h.collapsed,
                        residual_force: p.residual_force,
                        solve: match r.response.solve {
                            crate::analysis::linear_response::Solve::Cholesky => "cholesky",
                            crate::analysis::linear_response::Solve::Regularised { .. } => "regularised",
                        },
                    });
                    v.push(p);
                }
                per_q.push(v);
            }
            rows.push((ape, side, per_q));
        }
    }
    Ok((table, rows))
}

/// The three panels (a: G per cell, b: held-edge constraints per cell, c: G per cell against N)
/// and the legend.
fn draw(st: &RigidityStudy, [a, b, c]: [&[Series]; 3]) -> Result<String> {
    let q_lo = st.grid_3d[0] - 0.05;
    let q_hi = st.grid_3d[st.grid_3d.len() - 1] + 0.05;
    let g_max = a.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold(1.0, f64::max);
    let h_max = b.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold(0.05, f64::max);
    let c_max = c.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold(0.1, f64::max);
    let (n_lo, n_hi) = (0.0, (st.sides[st.sides.len() - 1].pow(2)) as f64 * 1.15);
    let legend = entries(a.iter().chain(c), &[]);
    let notes = [
        "a, b: mean ± sd over the tissues, the sizes side by side; b: the held edges' independent constraints per cell",
    ];
    let svg = row_figure(TWO_COLUMNS, 2.4, 3, &legend, &notes, |panels| {
        draw_panel(
            &panels[0],
            &Panel::new(
                "a",
                "target shape index q_a^0",
                "G/(N w_0) (≤ 10⁻¹⁰ at 10⁻¹⁰)",
                (q_lo, q_hi),
                (FLOOR / 3.0, g_max * 3.0),
            )
            .log_y(true),
            a,
            &[],
        )
        .map_err(plot_error)?;
        draw_panel(
            &panels[1],
            &Panel::new(
                "b",
                "target shape index q_a^0",
                "held-edge constraints per cell (3D)",
                (q_lo, q_hi),
                (0.0, h_max * 1.3),
            ),
            b,
            &[],
        )
        .map_err(plot_error)?;
        draw_panel(&panels[2], &Panel::new("c", "cells N", "G/(N w_0) (3D)", (n_lo, n_hi), (0.0, c_max * 1.3)), c, &[])
            .map_err(plot_error)?;
        Ok(())
    })?;
    Ok(svg)
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let st = RigidityStudy::of(inputs.preset);
    let (table, rows) = response_rows(inputs, &st)?;
    let stats = |v: &[Point], f: &dyn Fn(&Point) -> f64| SeedStats::of(v.iter().map(f).collect());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    // Sizes side by side at each q_a0 (their curves would hide each other).
    let offset = |side: usize| {
        let k = st.sides.iter().position(|&s| s == side).unwrap_or(0) as f64;
        0.008 * (k - 0.5 * (st.sides.len() as f64 - 1.0))
    };
    for (ape, side, per_q) in &rows {
        let dx = offset(*side);
        let g: Vec<SeedStats> = per_q.iter().map(|v| stats(v, &|p| p.g_per_cell.max(FLOOR))).collect();
        let label = format!("{} N = {}", if *ape { "2D," } else { "3D," }, side * side);
        a.push(
            Series::new(
                label.clone(),
                size_color(*side),
                if *ape { Mark::DashedHollow } else { Mark::Line },
                st.grid_3d.iter().zip(&g).map(|(&q, s)| (q + dx, s.mean)).collect(),
            )
            .errors(g.iter().map(|s| s.sd).collect()),
        );
        if !ape {
            let held: Vec<SeedStats> =
                per_q.iter().map(|v| stats(v, &|p| p.constraints as f64 / p.cells as f64)).collect();
            b.push(
                Series::new(
                    String::new(),
                    size_color(*side),
                    Mark::Line,
                    st.grid_3d.iter().zip(&held).map(|(&q, s)| (q + dx, s.mean)).collect(),
                )
                .errors(held.iter().map(|s| s.sd).collect()),
            );
        }
    }
    let picks: Vec<usize> = {
        let n = st.grid_3d.len();
        let mut v = vec![0, n / 2, n - 1];
        v.dedup();
        v
    };
    let shades = [RGBColor(30, 30, 30), RGBColor(110, 110, 110), RGBColor(170, 120, 40)];
    let c: Vec<Series> = picks
        .iter()
        .zip(shades)
        .map(|(&k, color)| {
            let pts: Vec<(f64, SeedStats)> = rows
                .iter()
                .filter(|r| !r.0)
                .map(|(_, side, per_q)| ((side * side) as f64, stats(&per_q[k], &|p| p.g_per_cell)))
                .collect();
            Series {
                label: format!("3D, q_a^0 = {}", st.grid_3d[k]),
                color,
                points: pts.iter().map(|(n, s)| (*n, s.mean)).collect(),
                errors: Some(pts.iter().map(|(_, s)| s.sd).collect()),
                band: None,
                radii: None,
                mark: Mark::Line,
            }
        })
        .collect();
    let svg = draw(&st, [&a, &b, &c])?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

//! Fig. S5: (a) the Lewis law at q_a0 = 3.81, where the mean areas barely depend on n; (b) the
//! fitted n0 of the apical and basal sides vs q_a0 (the paper: apical n0 ≈ 2 near q_a0 ≈ 2.1
//! and ≈ 3 near 1.5). n0 diverges where the law is flat; panel b shows `−2 ≤ n0 ≤ 14` and panel
//! c (not in the paper) the fitted slope `1/(6 − n0)`, which stays finite; the CSV has every value.
//!
//! Runs: [`ShapeSweep::DISORDERED`] over the shape grid (Fig. 1 d's sweep).

use super::print::{draw_panel, entries, Mark, Panel, Reference, Series, Sheet, APICAL, BASAL, TWO_COLUMNS};
use super::{lewis, plot_error, FigureDef, Preset, Rendered};
use crate::studies::sweep::{grid, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::{Context, Result};
use plotters::prelude::RGBColor;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "figS5",
    about: "Fig. S5: Lewis law at q_a0 = 3.81 (a); Lewis n0 of both sides vs q_a0 (b)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The runs, each found by its scene.
fn parts(preset: Preset) -> Parts {
    ShapeSweep::DISORDERED.scenes(preset, &grid(preset)).into()
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let (scenes, results) = inputs.part("")?;
    let mut table = Vec::new();
    let mut panel_a = None;
    let (mut apical, mut basal) = (Vec::new(), Vec::new());
    for (s, r) in scenes.iter().zip(results) {
        let q = s.model.qa0;
        let (series, n0) = lewis::rows(&mut table, q, r)?;
        let (a, b) = lewis::laws(r)?;
        apical.push((q, a.n0, a.slope));
        basal.push((q, b.n0, b.slope));
        if q == 3.81 {
            panel_a = Some((series, n0));
        }
    }
    let panel_a = panel_a.context("the sweep has no run at q_a0 = 3.81")?;
    let (lo, hi) = (-2.0, 14.0);
    let keep = |v: &[(f64, f64, f64)]| -> Vec<(f64, f64)> {
        v.iter().filter(|p| p.1 >= lo && p.1 <= hi).map(|p| (p.0, p.1)).collect()
    };
    let slopes = |v: &[(f64, f64, f64)]| -> Vec<(f64, f64)> { v.iter().map(|p| (p.0, p.2)).collect() };
    let g = grid(preset);
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let grey = RGBColor(120, 120, 120);
    let n0 = vec![
        Series::new("", APICAL, Mark::Line, keep(&apical)),
        Series::new("", BASAL, Mark::Line, keep(&basal)),
        Series::new("n_0 = 2 and 3", grey, Mark::DashedRule, vec![(x.0, 2.0), (x.1, 2.0)]),
        Series::new("", grey, Mark::DashedRule, vec![(x.0, 3.0), (x.1, 3.0)]),
    ];
    let slope =
        vec![Series::new("", APICAL, Mark::Line, slopes(&apical)), Series::new("", BASAL, Mark::Line, slopes(&basal))];
    let (slo, shi) = apical.iter().chain(&basal).fold((0f64, 0f64), |(l, h), p| (l.min(p.2), h.max(p.2)));
    let pad = 0.1 * (shi - slo).max(1e-3);
    let refs = Reference::shape_lines();
    let mut legend = entries(panel_a.0.iter().chain(&n0), &refs);
    legend.extend(lewis::disc_entries());
    let omitted = apical.iter().chain(&basal).filter(|p| !(lo..=hi).contains(&p.1)).count();
    let notes = vec![
        lewis::NOTE.into(),
        format!("b: n_0 outside −2 … 14 not drawn ({omitted} values, where the law is flat and n_0 diverges); c: the fitted slope 1/(6 − n_0), which stays finite (not in the paper)"),
    ];
    let sheet = Sheet { width_in: TWO_COLUMNS, panels_in: 2.6, grid: (1, 3), legend, notes };
    let svg = sheet.render(|areas| {
        lewis::panel(&areas[0], "a", &lewis::title(3.81, panel_a.1), &panel_a.0)?;
        let b = Panel::new("b", "target shape index q_a^0", "Lewis-law n_0", x, (lo, hi));
        draw_panel(&areas[1], &b, &n0, &refs).map_err(plot_error)?;
        let c = Panel::new("c", "target shape index q_a^0", "fitted slope 1/(6 − n_0)", x, (slo - pad, shi + pad));
        draw_panel(&areas[2], &c, &slope, &refs).map_err(plot_error)?;
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

//! Shared rendering of the tiling figures (Fig. 1 b, c; S1; S2): for each panel the apical
//! (top) and basal (bottom) plane of the relaxed tissue, cells coloured by side count.

use super::plot::{side_legend, tiling_panel, tiling_window, Layer};
use super::plot_error;
use super::Rendered;
use crate::scene::RunResult;
use anyhow::Result;
use plotters::prelude::*;
use std::fmt::Write;

/// One panel: its letter, its caption, and the run it shows.
pub struct TilingPanel<'a> {
    /// Panel letter as in the paper.
    pub letter: &'a str,
    /// Caption (parameters).
    pub caption: String,
    /// The run whose end state is drawn.
    pub result: &'a RunResult,
    /// The scene's q_a0.
    pub qa0: f64,
}

/// SVG and CSV of a tiling figure. The CSV has one row per panel: its shape summary, side-count
/// histogram (n = 3 … 10) and self-overlapping cells.
pub fn render(panels: &[TilingPanel]) -> Result<Rendered> {
    let mut csv = String::from(
        "panel,qa0,cells,rho,qa_mean,qa_sd,qb_mean,qb_sd,self_overlapping,inverted,n3,n4,n5,n6,n7,n8,n9,n10,energy\n",
    );
    let mut tissues = Vec::new();
    for p in panels {
        let r = p.result;
        let h = |n: usize| r.shape.side_histogram.get(n).copied().unwrap_or(0);
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.letter,
            p.qa0,
            r.state.cells.len(),
            r.shape.rho,
            r.shape.qa.mean,
            r.shape.qa.sd,
            r.shape.qb.mean,
            r.shape.qb.sd,
            r.self_overlapping,
            r.shape.inverted,
            h(3),
            h(4),
            h(5),
            h(6),
            h(7),
            h(8),
            h(9),
            h(10),
            r.energy
        )?;
        tissues.push(r.state.clone().into_computed_tissue()?);
    }
    let (w, h) = tiling_window(&tissues[0]);
    let col_w = 420u32;
    let tile_h = (col_w as f64 * h / w).round() as u32;
    let mut svg = String::new();
    {
        let size = (col_w * panels.len() as u32, 2 * (tile_h + 30) + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (body, legend) = root.split_vertically(size.1 - 40);
        let cols = body.split_evenly((1, panels.len()));
        for ((col, p), t) in cols.iter().zip(panels).zip(&tissues) {
            let (top, bottom) = col.split_vertically(tile_h + 30);
            tiling_panel(&top, &format!("{}  {} — apical", p.letter, p.caption), t, Layer::Apical, (w, h))
                .map_err(plot_error)?;
            tiling_panel(&bottom, "basal", t, Layer::Basal, (w, h)).map_err(plot_error)?;
        }
        side_legend(&legend).map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(Rendered::one(svg, csv))
}

//! Shared rendering of the tiling figures (Fig. 1 b, c; S1; S2): for each panel the apical
//! (top) and basal (bottom) plane of the relaxed tissue, cells coloured by side count.

use super::plot_error;
use super::print::{side_entries, tiling_panel, tiling_window, Layer, Sheet, TWO_COLUMNS};
use super::Rendered;
use crate::scene::RunResult;
use anyhow::Result;
use serde::Serialize;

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

/// A row of a tiling figure's table: one panel's tissue (docs/data.md).
#[derive(Default, Serialize)]
struct TilingRow<'a> {
    panel: &'a str,
    qa0: f64,
    cells: usize,
    rho: f64,
    qa_mean: f64,
    qa_sd: f64,
    qb_mean: f64,
    qb_sd: f64,
    self_overlapping: usize,
    inverted: usize,
    n3: usize,
    n4: usize,
    n5: usize,
    n6: usize,
    n7: usize,
    n8: usize,
    n9: usize,
    n10: usize,
    energy: f64,
}

/// SVG and CSV of a tiling figure. The CSV has one row per panel: its shape summary, side-count
/// histogram (n = 3 … 10) and self-overlapping cells.
pub fn render(panels: &[TilingPanel]) -> Result<Rendered> {
    let mut table = Vec::new();
    let mut tissues = Vec::new();
    for p in panels {
        let r = p.result;
        let h = |n: usize| r.shape.side_histogram.get(n).copied().unwrap_or(0);
        table.push(TilingRow {
            panel: p.letter,
            qa0: p.qa0,
            cells: r.state.cells.len(),
            rho: r.shape.rho,
            qa_mean: r.shape.qa.mean,
            qa_sd: r.shape.qa.sd,
            qb_mean: r.shape.qb.mean,
            qb_sd: r.shape.qb.sd,
            self_overlapping: r.self_overlapping,
            inverted: r.shape.inverted,
            n3: h(3),
            n4: h(4),
            n5: h(5),
            n6: h(6),
            n7: h(7),
            n8: h(8),
            n9: h(9),
            n10: h(10),
            energy: r.energy,
        });
        tissues.push(r.state.clone().into_computed_tissue()?);
    }
    let (w, h) = tiling_window(&tissues[0]);
    // Columns of a two-column figure (at most 2.3 in each), apical above basal.
    let col_in = (TWO_COLUMNS / panels.len() as f64).min(2.3);
    let tile_in = col_in * h / w + 0.22;
    let overlaps = panels.iter().any(|p| p.result.self_overlapping > 0);
    let mut notes = vec!["cells coloured by their number of sides n; a part of the periodic tissue".to_string()];
    if overlaps {
        let counts: Vec<String> =
            panels.iter().map(|p| format!("{} {}", p.letter, p.result.self_overlapping)).collect();
        notes.push(format!("self-overlapping apical polygons in the whole tissue: {}", counts.join(", ")));
    }
    let sheet = Sheet {
        width_in: col_in * panels.len() as f64,
        panels_in: 2.0 * tile_in,
        grid: (2, panels.len()),
        legend: side_entries(tissues.iter().flat_map(|t| (0..t.n_cells()).map(|c| t.cell_points(c).count())), overlaps),
        notes,
    };
    let svg = sheet.render(|areas| {
        let (top, bottom) = areas.split_at(panels.len());
        for (((a, b), p), t) in top.iter().zip(bottom).zip(panels).zip(&tissues) {
            tiling_panel(a, p.letter, &format!("{}: apical", p.caption), t, Layer::Apical, (w, h))
                .map_err(plot_error)?;
            tiling_panel(b, "", "basal", t, Layer::Basal, (w, h)).map_err(plot_error)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

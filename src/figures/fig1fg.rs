//! Fig. 1 f, g: collapse of the mean apical (f) and basal (g) shape indices of the disordered
//! tissue for cell heights h0 = 1, 1.5 and 2 at equal q_a0 (docs/model.md §8 claim 3).
//!
//! Runs: [`ShapeSweep::DISORDERED`] over the shape grid at each height; the initial tissue is the
//! h0 = 1.5 one rescaled in plane by `sqrt(1.5/h0)` (docs/model.md §4), and h0 = 1.5 is Fig. 1 d's sweep.

use super::fig1de::ShapeColumns;
use super::print::{draw_panel, entries, Mark, Panel, Reference, Series, Sheet, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::studies::sweep::{grid, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1fg",
    about: "Fig. 1 f, g: mean q_a (f) and q_b (g) vs q_a0 for h0 = 1, 1.5, 2",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// How each height's curve is drawn: the curves collapse onto each other, so each keeps a mark
/// of its own that shows through the others.
pub const HEIGHT_MARKS: [Mark; 3] = [Mark::Line, Mark::LineHollow, Mark::DashedHollow];

/// The heights and their colours.
pub const HEIGHTS: [(f64, RGBColor); 3] =
    [(1.0, RGBColor(230, 130, 20)), (1.5, RGBColor(30, 30, 30)), (2.0, RGBColor(20, 150, 150))];

fn sweep(h0: f64) -> ShapeSweep {
    ShapeSweep { h0, ..ShapeSweep::DISORDERED }
}

/// The label of a height's sweep.
fn part(h0: f64) -> String {
    format!("h_0 = {h0}")
}

fn parts(preset: Preset) -> Parts {
    HEIGHTS.iter().fold(Parts::new(), |parts, &(h0, _)| parts.part(part(h0), sweep(h0).scenes(preset, &grid(preset))))
}

/// A row of `fig1fg.csv`: one relaxed tissue (docs/data.md).
#[derive(Default, Serialize)]
struct Row {
    h0: f64,
    #[serde(flatten)]
    shape: ShapeColumns,
    inverted: usize,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let g = grid(inputs.preset);
    let (mut rows, mut apical, mut basal) = (Vec::new(), Vec::new(), Vec::new());
    for (&(h0, color), mark) in HEIGHTS.iter().zip(HEIGHT_MARKS) {
        let (sc, rs) = inputs.part(&part(h0))?;
        let first = rows.len();
        rows.extend(sc.iter().zip(rs).map(|(s, r)| Row {
            h0,
            shape: ShapeColumns::of(s, r),
            inverted: r.shape.inverted,
        }));
        let (a, b) =
            rows[first..].iter().map(|r| ((r.shape.qa0, r.shape.qa_mean), (r.shape.qa0, r.shape.qb_mean))).unzip();
        let label = format!("h_0 = {h0}");
        apical.push(Series::new(label.clone(), color, mark, a));
        basal.push(Series::new(label, color, mark, b));
    }
    let ys = apical.iter().chain(&basal).flat_map(|c| c.points.iter().map(|p| p.1));
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let y = ((lo - 0.05).min(3.6), (hi + 0.05).max(4.0));
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let (d0, d1) = (x.0.max(y.0), x.1.min(y.1));
    for v in [&mut apical, &mut basal] {
        v.insert(0, Series::new("q = q_a^0", BLACK, Mark::Thick, vec![(d0, d0), (d1, d1)]));
    }
    let refs = Reference::shape_lines();
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 2.7,
        grid: (1, 2),
        legend: entries(&apical, &refs),
        notes: vec!["disordered initial tissue; means over cells".into()],
    };
    let panels = [("f", "mean apical shape index q_a", &apical), ("g", "mean basal shape index q_b", &basal)];
    let svg = sheet.render(|areas| {
        for (area, (letter, y_desc, series)) in areas.iter().zip(panels) {
            let panel = Panel::new(letter, "target shape index q_a^0", y_desc, x, y);
            draw_panel(area, &panel, series, &refs).map_err(plot_error)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&rows)?))
}

//! Fig. 1 d, e: mean cell-shape index of the apical and basal sides vs the apical target shape
//! index, for a disordered (d) and an ordered (e) initial tissue; shaded: standard deviation over
//! cells; dashed at 3.72, dotted at 3.81; thick black q = q_a0 (docs/model.md §6).
//!
//! Runs: [`ShapeSweep::DISORDERED`] and [`ShapeSweep::ORDERED`] over the shape grid (presets in
//! [`crate::studies::sweep`]); the small-angle term is on for the disordered tissue only, as in the paper.

use super::print::{draw_panel, entries, Area, Mark, Panel, Reference, Series, Sheet, APICAL, BASAL, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::scene::{RunResult, Scene};
use crate::studies::sweep::{grid, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use plotters::prelude::BLACK;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1de",
    about: "Fig. 1 d, e: mean ± sd of q_a, q_b vs q_a0, disordered (d) and ordered (e)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

const SWEEPS: [(&str, ShapeSweep); 2] = [("disordered", ShapeSweep::DISORDERED), ("ordered", ShapeSweep::ORDERED)];

/// One part per sweep, labelled as its tissue.
fn parts(preset: Preset) -> Parts {
    SWEEPS.iter().fold(Parts::new(), |parts, (label, s)| parts.part(*label, s.scenes(preset, &grid(preset))))
}

/// Points `(x, mean, sd)` of a band.
pub(super) type BandPoints = Vec<(f64, f64, f64)>;

/// The shape columns of a relaxed tissue's row (the tables of Fig. 1 d–g, S3 and S4): q_a0,
/// the mean and standard deviation over cells of q_a and q_b, and ρ.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub(super) struct ShapeColumns {
    pub qa0: f64,
    pub qa_mean: f64,
    pub qa_sd: f64,
    pub qb_mean: f64,
    pub qb_sd: f64,
    pub rho: f64,
}

impl ShapeColumns {
    /// The shape of a run's relaxed tissue.
    pub fn of(s: &Scene, r: &RunResult) -> Self {
        let sh = &r.shape;
        Self {
            qa0: s.model.qa0,
            qa_mean: sh.qa.mean,
            qa_sd: sh.qa.sd,
            qb_mean: sh.qb.mean,
            qb_sd: sh.qb.sd,
            rho: sh.rho,
        }
    }
}

/// The shape-index bands `(apical, basal)` of rows' shape columns: `(q_a0, mean, sd)`.
pub(super) fn bands<'a>(rows: impl Iterator<Item = &'a ShapeColumns>) -> (BandPoints, BandPoints) {
    rows.map(|c| ((c.qa0, c.qa_mean, c.qa_sd), (c.qa0, c.qb_mean, c.qb_sd))).unzip()
}

/// The y range that holds every band, and at least 3.6–4.0.
pub(super) fn band_range<'a>(bands: impl Iterator<Item = &'a (f64, f64, f64)>) -> (f64, f64) {
    let (lo, hi) = bands
        .flat_map(|&(_, m, s)| [m - s, m + s])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    ((lo - 0.05).min(3.6), (hi + 0.05).max(4.0))
}

/// The series of a shape-index panel (Fig. 1 d, e; S3; S4): the paper's thick `q = q_a^0`, and
/// the apical and basal means with their standard deviation over cells as bands (the basal
/// markers open and larger, so that a basal curve on the apical one stays visible).
pub(super) fn shape_series(apical: &BandPoints, basal: &BandPoints, x: (f64, f64), y: (f64, f64)) -> Vec<Series> {
    let (lo, hi) = (x.0.max(y.0), x.1.min(y.1));
    let means = |b: &BandPoints| b.iter().map(|p| (p.0, p.1)).collect();
    let sds = |b: &BandPoints| b.iter().map(|p| p.2).collect();
    vec![
        Series::new("q = q_a^0", BLACK, Mark::Thick, vec![(lo, lo), (hi, hi)]),
        Series::new("apical q_a", APICAL, Mark::Line, means(apical)).band(sds(apical)),
        Series::new("basal q_b", BASAL, Mark::LineHollow, means(basal)).band(sds(basal)),
    ]
}

/// A shape-index panel: [`shape_series`] (and any `extra` series) with the paper's lines at 3.72
/// and 3.81.
pub(super) fn shape_panel(
    area: &Area,
    (letter, title): (&str, &str),
    (x, y): ((f64, f64), (f64, f64)),
    series: &[Series],
) -> Result<()> {
    let panel = Panel::new(letter, "target shape index q_a^0", "mean shape index", x, y).title(title);
    draw_panel(area, &panel, series, &Reference::shape_lines()).map_err(plot_error)
}

/// The note under every shape-index figure.
pub(super) const SHAPE_NOTE: &str = "lines: means over cells; bands: standard deviation over cells";

/// A row of `fig1de.csv`: one relaxed tissue (docs/data.md).
#[derive(Default, Serialize)]
struct Row {
    tissue: &'static str,
    #[serde(flatten)]
    shape: ShapeColumns,
    energy: f64,
    t1s: u64,
    self_overlapping: usize,
    inverted: usize,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let g = grid(preset);
    let mut rows = Vec::new();
    for (tissue, _) in SWEEPS {
        let (sc, rs) = inputs.part(tissue)?;
        rows.extend(sc.iter().zip(rs).map(|(s, r)| Row {
            tissue,
            shape: ShapeColumns::of(s, r),
            energy: r.energy,
            t1s: r.t1_count,
            self_overlapping: r.self_overlapping,
            inverted: r.shape.inverted,
        }));
    }
    let panels: Vec<(&str, (BandPoints, BandPoints))> = SWEEPS
        .iter()
        .map(|(tissue, _)| (*tissue, bands(rows.iter().filter(|r| r.tissue == *tissue).map(|r| &r.shape))))
        .collect();
    let y = band_range(panels.iter().flat_map(|(_, (a, b))| a.iter().chain(b)));
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let series: Vec<Vec<Series>> = panels.iter().map(|(_, (a, b))| shape_series(a, b, x, y)).collect();
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 2.7,
        grid: (1, 2),
        legend: entries(&series[0], &Reference::shape_lines()),
        notes: vec![SHAPE_NOTE.into()],
    };
    let svg = sheet.render(|areas| {
        for ((area, (label, _)), (letter, s)) in areas.iter().zip(&panels).zip(["d", "e"].into_iter().zip(&series)) {
            shape_panel(area, (letter, &format!("{label} initial tissue")), (x, y), s)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&rows)?))
}

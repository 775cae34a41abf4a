//! Fig. S3: mean apical and basal shape indices vs q_a0 for k_p = 1, 0.1, 0.01, 0.001, for the
//! disordered (a–d) and the ordered (e–h) tissue; shaded: standard deviation over cells.
//!
//! Runs: [`ShapeSweep::DISORDERED`] and [`ShapeSweep::ORDERED`] with each k_p over the coarse
//! grid ([`crate::studies::sweep::coarse_grid`]: every 0.5 plus 3.72, 3.81, 3.95 at `quick`).

use super::fig1de::{band_range, bands, shape_panel, shape_series, ShapeColumns, SHAPE_NOTE};
use super::print::{entries, Reference, Series, Sheet, TWO_COLUMNS};
use super::{FigureDef, Preset, Rendered};
use crate::studies::sweep::{coarse_grid, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "figS3",
    about: "Fig. S3: mean q_a, q_b vs q_a0 for k_p = 1, 0.1, 0.01, 0.001, disordered (a-d) and ordered (e-h)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The perimeter moduli of the panels.
pub const KP: [f64; 4] = [1.0, 0.1, 0.01, 0.001];

fn sweeps() -> Vec<(&'static str, ShapeSweep)> {
    let mut out = Vec::new();
    for (label, base) in [("disordered", ShapeSweep::DISORDERED), ("ordered", ShapeSweep::ORDERED)] {
        out.extend(KP.iter().map(|&kp| (label, ShapeSweep { kp, ..base })));
    }
    out
}

/// The label of a sweep: its tissue and k_p.
fn part(tissue: &str, sweep: &ShapeSweep) -> String {
    format!("{tissue}, k_p = {}", sweep.kp)
}

fn parts(preset: Preset) -> Parts {
    sweeps()
        .iter()
        .fold(Parts::new(), |parts, (tissue, s)| parts.part(part(tissue, s), s.scenes(preset, &coarse_grid(preset))))
}

/// A row of `figS3.csv`: one relaxed tissue (docs/data.md).
#[derive(Default, Serialize)]
struct Row {
    tissue: &'static str,
    kp: f64,
    #[serde(flatten)]
    shape: ShapeColumns,
    t1s: u64,
    inverted: usize,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let g = coarse_grid(preset);
    let (mut rows, mut panels) = (Vec::new(), Vec::new());
    for (tissue, sweep) in sweeps() {
        let (sc, rs) = inputs.part(&part(tissue, &sweep))?;
        let first = rows.len();
        rows.extend(sc.iter().zip(rs).map(|(s, r)| Row {
            tissue,
            kp: sweep.kp,
            shape: ShapeColumns::of(s, r),
            t1s: r.t1_count,
            inverted: r.shape.inverted,
        }));
        panels.push((tissue, sweep.kp, bands(rows[first..].iter().map(|r| &r.shape))));
    }
    let y = band_range(panels.iter().flat_map(|(_, _, (a, b))| a.iter().chain(b)));
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let series: Vec<Vec<Series>> = panels.iter().map(|(_, _, (a, b))| shape_series(a, b, x, y)).collect();
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 4.2,
        grid: (2, 4),
        legend: entries(&series[0], &Reference::shape_lines()),
        notes: vec![format!("a–d: disordered, e–h: ordered initial tissue; {SHAPE_NOTE}")],
    };
    let letters = ["a", "b", "c", "d", "e", "f", "g", "h"];
    let svg = sheet.render(|areas| {
        for (((area, (_, kp, _)), s), letter) in areas.iter().zip(&panels).zip(&series).zip(letters) {
            shape_panel(area, (letter, &format!("k_p = {kp}")), (x, y), s)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&rows)?))
}

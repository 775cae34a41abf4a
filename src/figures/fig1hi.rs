//! Fig. 1 h, i: energy per cell of the 3D tissue against the matched 2D APE model (paper Eq. 3:
//! `k_p' = k_p`, `p0' = p_a0 − h0/(4 k_p)`, `k_a = k_V h0²`, `a0 = 1/h0`, plus the constant
//! `C = N_c k_p (p_a0² − p0'²)`), for a disordered (h) and an ordered (i) tissue. The lower
//! panels show the difference `w_3D − w_2D` per cell (docs/model.md §8 claim 4: never positive).
//!
//! - Disordered: the 2D APE model is simulated from the same initial tissue's apical layer, with
//!   its own T1s and the same protocol (the small-angle term is a 3D auxiliary and is off in 2D).
//! - Ordered: the 2D energy is exact. A regular hexagonal tiling at fixed box has perimeter
//!   `p_hex = sqrt(8√3 a0)` per cell; while `p0' ≤ p_hex` the regular lattice is the 2D
//!   minimum (its energy is evaluated by the suite's own 2D model on the regular honeycomb); above,
//!   every cell can reach its target perimeter and area and the 2D energy is its lower bound C.
//!   The switch is at `q_a0 = 3.7224 + h0^{3/2}/(4 k_p)` (3.768 at the default parameters), not
//!   exactly at 3.72: the offset is the `h0/(4 k_p)` of `p0'`.
//!
//! Runs: [`ShapeSweep::DISORDERED`] and [`ShapeSweep::ORDERED`] (shared with Fig. 1 d, e) and the
//! disordered sweep in the 2D model.

use super::print::{draw_panel, entries, Mark, Panel, Reference, Series, Sheet, APICAL, BASAL, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::studies::sweep::{grid, ordered_ape_energy_per_cell, ShapeSweep};
use crate::studies::{Parts, RunSet};
use crate::terms::ApeParams;
use anyhow::Result;
use plotters::prelude::{RGBColor, BLACK};
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1hi",
    about: "Fig. 1 h, i: energy of the 3D tissue vs the matched 2D APE model, disordered (h), ordered (i)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The parts: the 3D disordered sweep, the matched 2D APE model on the same tissue, the 3D
/// ordered sweep.
const PARTS: [(&str, ShapeSweep); 3] = [
    ("3D, disordered", ShapeSweep::DISORDERED),
    ("2D APE, disordered", ShapeSweep::APE_2D),
    ("3D, ordered", ShapeSweep::ORDERED),
];

fn parts(preset: Preset) -> Parts {
    let g = grid(preset);
    PARTS.iter().fold(Parts::new(), |parts, (label, s)| parts.part(*label, s.scenes(preset, &g)))
}

/// `(q_a0, w_3D, w_2D)` per cell.
type EnergyPoints = Vec<(f64, f64, f64)>;

/// A row of `fig1hi.csv`: one relaxed tissue's energies per cell (docs/data.md).
#[derive(Default, Serialize)]
struct Row {
    tissue: &'static str,
    qa0: f64,
    w3d_per_cell: f64,
    w2d_per_cell: f64,
    c_per_cell: f64,
    /// `simulated` (the 2D APE run's energy) or `exact` (the ordered honeycomb's, computed).
    w2d_source: &'static str,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let g = grid(preset);
    let [d3, d2, o3] = PARTS.map(|(label, _)| inputs.part(label));
    let (d3, d2, o3) = (d3?, d2?, o3?);
    let mut table = Vec::new();
    for ((s, r3), r2) in d3.0.iter().zip(d3.1).zip(d2.1) {
        let n = r3.state.cells.len();
        let c = ApeParams::constant(&s.model.params(), r3.state.h0, n) / n as f64;
        table.push(Row {
            tissue: "disordered",
            qa0: s.model.qa0,
            w3d_per_cell: r3.energy / n as f64,
            w2d_per_cell: r2.energy / n as f64 + c,
            c_per_cell: c,
            w2d_source: "simulated",
        });
    }
    for (s, r3) in o3.0.iter().zip(o3.1) {
        let n = r3.state.cells.len();
        let spec = match &s.tissue {
            crate::scene::TissueSource::Disorder(d) => *d,
            _ => unreachable!("the ordered sweep starts from a disorder-protocol tissue"),
        };
        table.push(Row {
            tissue: "ordered",
            qa0: s.model.qa0,
            w3d_per_cell: r3.energy / n as f64,
            w2d_per_cell: ordered_ape_energy_per_cell(&s.model, spec.nx, spec.ny, r3.state.h0)?,
            c_per_cell: ApeParams::constant(&s.model.params(), r3.state.h0, n) / n as f64,
            w2d_source: "exact",
        });
    }
    let rows: Vec<(&str, EnergyPoints)> = ["disordered", "ordered"]
        .into_iter()
        .map(|t| (t, table.iter().filter(|r| r.tissue == t).map(|r| (r.qa0, r.w3d_per_cell, r.w2d_per_cell)).collect()))
        .collect();
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let refs = Reference::shape_lines();
    // Top row: both energies; bottom row: their difference (claim 4: never positive).
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    for (k, (_, pts)) in rows.iter().enumerate() {
        // The exact 2D energy (the ordered honeycomb's, computed) dashed beside the simulated one.
        let (two_d, mark) = if k == 0 {
            ("2D APE + C (simulated)", Mark::LineHollow)
        } else {
            ("2D APE + C (exact)", Mark::DashedHollow)
        };
        top.push(vec![
            Series::new("3D model", APICAL, Mark::Line, pts.iter().map(|p| (p.0, p.1)).collect()),
            Series::new(two_d, BASAL, mark, pts.iter().map(|p| (p.0, p.2)).collect()),
        ]);
        let diff = pts.iter().map(|p| (p.0, p.1 - p.2)).collect();
        bottom.push(vec![
            Series::new("", RGBColor(150, 150, 150), Mark::Rule, vec![(x.0, 0.0), (x.1, 0.0)]),
            Series::new("(w_{3D} − w_{2D})/N_c", BLACK, Mark::Line, diff),
        ]);
    }
    let range = |v: &[Series], at_least: f64| {
        let ys = v.iter().flat_map(|s| s.points.iter().map(|p| p.1));
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        let pad = 0.06 * (hi - lo).max(at_least);
        (lo - pad, hi + pad)
    };
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 4.6,
        grid: (2, 2),
        legend: entries(top.iter().flatten().chain(bottom.iter().flatten()), &refs),
        notes: vec!["lower panels: 3D minus 2D per cell (never positive: claim 4); the 2D APE model with the matched parameters of Eq. (3), plus its constant C".into()],
    };
    let titles = ["disordered initial tissue", "ordered initial tissue"];
    let svg = sheet.render(|areas| {
        for (k, letter) in ["h", "i"].into_iter().enumerate() {
            let panel =
                Panel::new(letter, "target shape index q_a^0", "energy per cell w/N_c", x, range(&top[k], 1e-3))
                    .title(titles[k]);
            draw_panel(&areas[k], &panel, &top[k], &refs).map_err(plot_error)?;
            let panel = Panel::new("", "target shape index q_a^0", "3D minus 2D, per cell", x, range(&bottom[k], 1e-3));
            draw_panel(&areas[k + 2], &panel, &bottom[k], &refs).map_err(plot_error)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

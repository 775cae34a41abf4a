//! Fig. S4: mean apical and basal shape indices vs q_a0 for three initial tissues with
//! fractions of non-hexagonal cells ρ ≈ 0.35 (a), 0.46 (b) and 0.58 (c); the panels show the σ
//! that made each tissue and its measured ρ.
//!
//! The paper does not state its σ values. They are calibrated per preset
//! ([`crate::studies::presets::ShapePreset::disorder_levels`]), because ρ
//! depends on σ, on the disorder time and (through sample noise) on the tissue: at `quick` and
//! `smoke` on the 144-cell, t = 100 protocol with seed 1 (measured ρ = 0.361, 0.465, 0.569 for
//! σ = 0.19, 0.25, 0.4 up to `PHYSICS_VERSION` 3; the last-bit changes of version 4 left the
//! first two tissues unchanged and gave 0.625 for σ = 0.4, a different T1 history of the same
//! noise; σ = 0.16, 0.17, 0.18, 0.2 gave 0.028, 0.069, 0.153, 0.424: ρ rises
//! steeply once rearrangements set in); at `converged` and `paper` on the paper's tissue itself
//! (`monolayer disorder --nx 32 --ny 32 --sigma S --seed 1`: 1024 cells, t = 1000, the tissue
//! the figure starts from), where ρ = 0.3389 (σ = 0.19), 0.3271 (0.192), 0.3652 (0.195),
//! 0.3867 (0.2), 0.4307 (0.25), 0.4619 (0.27), 0.4990 (0.28), 0.5752 (0.4), beside the
//! disordered tissue's σ = 0.35 → 0.5576: hence σ = 0.19, 0.27, 0.4 (ρ = 0.339, 0.462, 0.575).
//! Below σ ≈ 0.2 one tissue's ρ is not monotone in σ (0.192 gives less than 0.19): each σ
//! gives another T1 history, so the calibration picks the measured tissue nearest the target
//! rather than interpolating. The figure reports the ρ it got.
//!
//! Runs: [`ShapeSweep::DISORDERED`] with each σ over the coarse grid.

use super::fig1de::{band_range, bands, shape_panel, shape_series, ShapeColumns, SHAPE_NOTE};
use super::print::{entries, Mark, Reference, Series, Sheet, TWO_COLUMNS};
use super::{FigureDef, Preset, Rendered};
use crate::studies::sweep::{coarse_grid, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use plotters::prelude::BLACK;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "figS4",
    about: "Fig. S4: mean q_a, q_b vs q_a0 for initial disorder ρ ≈ 0.35, 0.46, 0.58",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// `(target ρ, σ)` of the three panels at a preset
/// ([`crate::studies::presets::ShapePreset::disorder_levels`]).
pub fn levels(preset: Preset) -> [(f64, f64); 3] {
    preset.spec().shape.disorder_levels
}

/// The label of a level's sweep.
fn part(sigma: f64) -> String {
    format!("σ = {sigma}")
}

fn parts(preset: Preset) -> Parts {
    levels(preset).iter().fold(Parts::new(), |parts, &(_, sigma)| {
        parts.part(part(sigma), ShapeSweep { sigma, ..ShapeSweep::DISORDERED }.scenes(preset, &coarse_grid(preset)))
    })
}

/// A row of `figS4.csv`: one relaxed tissue (docs/data.md).
#[derive(Default, Serialize)]
struct Row {
    sigma: f64,
    initial_rho: f64,
    #[serde(flatten)]
    shape: ShapeColumns,
    t1s: u64,
    inverted: usize,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let g = coarse_grid(preset);
    let (mut rows, mut panels) = (Vec::new(), Vec::new());
    for &(_, sigma) in &levels(preset) {
        let (sc, rs) = inputs.part(&part(sigma))?;
        let rho0 = rs[0].initial.rho;
        // Runs with inverted cells (left out of the means) are marked on the panel.
        let inverted: Vec<(f64, f64)> = sc
            .iter()
            .zip(&rs)
            .filter(|(_, r)| r.shape.inverted > 0)
            .map(|(s, r)| (s.model.qa0, r.shape.qb.mean))
            .collect();
        let first = rows.len();
        rows.extend(sc.iter().zip(rs).map(|(s, r)| Row {
            sigma,
            initial_rho: r.initial.rho,
            shape: ShapeColumns::of(s, r),
            t1s: r.t1_count,
            inverted: r.shape.inverted,
        }));
        panels.push((sigma, rho0, inverted, bands(rows[first..].iter().map(|r| &r.shape))));
    }
    let y = band_range(panels.iter().flat_map(|(_, _, _, (a, b))| a.iter().chain(b)));
    let x = (g[0] - 0.1, g[g.len() - 1] + 0.1);
    let series: Vec<Vec<Series>> = panels
        .iter()
        .map(|(_, _, inverted, (a, b))| {
            let mut v = shape_series(a, b, x, y);
            if !inverted.is_empty() {
                let label = "run with inverted cells (left out of its means)";
                v.push(Series::new(label, BLACK, Mark::Hollow, inverted.clone()));
            }
            v
        })
        .collect();
    let targets = levels(preset);
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 2.5,
        grid: (1, 3),
        legend: entries(series.iter().flatten(), &Reference::shape_lines()),
        notes: vec![format!(
            "ρ: initial fraction of non-hexagonal cells as measured (target ρ ≈ {}, {}, {}); {SHAPE_NOTE}",
            targets[0].0, targets[1].0, targets[2].0
        )],
    };
    let svg = sheet.render(|areas| {
        for (((area, (sigma, rho0, _, _)), s), letter) in areas.iter().zip(&panels).zip(&series).zip(["a", "b", "c"]) {
            shape_panel(area, (letter, &format!("ρ = {rho0:.2} (σ = {sigma})")), (x, y), s)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&rows)?))
}

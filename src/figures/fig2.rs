//! Fig. 2: the Lewis law. Mean apical and basal cell areas (over the mean area) vs the number of
//! sides n at q_a0 = 3 (a) and 3.95 (b), with standard-deviation bars, disc areas proportional
//! to the frequency of n, and the fits `A(n)/Ā = (n − n0)/(6 − n0)` excluding n = 4
//! ([`crate::observables::LewisLaw`]).
//!
//! Runs: two scenes of [`ShapeSweep::DISORDERED`] (shared with Fig. 1 d).

use super::print::{entries, Sheet, TWO_COLUMNS};
use super::{lewis, FigureDef, Preset, Rendered};
use crate::studies::sweep::{at_label, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig2",
    about: "Fig. 2: Lewis law, mean apical and basal area vs n at q_a0 = 3 (a) and 3.95 (b), with fits",
    parts,
    render,
    timed: false,
    adaptive: None,
};

const QA0: [f64; 2] = [3.0, 3.95];

/// The runs, one part per panel.
fn parts(preset: Preset) -> Parts {
    ShapeSweep::DISORDERED.parts_at(preset, &QA0)
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let mut table = Vec::new();
    let mut panels = Vec::new();
    for &q in &QA0 {
        panels.push((q, lewis::rows(&mut table, q, inputs.only(&at_label(q))?)?));
    }
    let mut legend = entries(&panels[0].1 .0, &[]);
    legend.extend(lewis::disc_entries());
    let sheet = Sheet { width_in: TWO_COLUMNS, panels_in: 2.7, grid: (1, 2), legend, notes: vec![lewis::NOTE.into()] };
    let svg = sheet.render(|areas| {
        for ((area, (q, series)), letter) in areas.iter().zip(&panels).zip(["a", "b"]) {
            lewis::panel(area, letter, &lewis::title(*q, series.1), &series.0)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

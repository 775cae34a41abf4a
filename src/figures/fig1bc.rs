//! Fig. 1 b, c: the apical (top) and basal (bottom) planes of the disordered tissue relaxed at
//! q_a0 = 3 (b) and 3.95 (c), cells coloured by side count. Below 3.81 the apical tiling looks
//! solid-like and the basal one fluid-like; at 3.95 the roles swap.
//!
//! Runs: two scenes of [`ShapeSweep::DISORDERED`] (shared with Fig. 1 d).

use super::tilings::{render as render_tilings, TilingPanel};
use super::{FigureDef, Preset, Rendered};
use crate::studies::sweep::{at_label, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1bc",
    about: "Fig. 1 b, c: apical and basal tilings of the disordered tissue at q_a0 = 3 and 3.95",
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
    let panels = QA0
        .iter()
        .zip(["b", "c"])
        .map(|(&q, letter)| {
            Ok(TilingPanel { letter, caption: format!("q_a^0 = {q}"), result: inputs.only(&at_label(q))?, qa0: q })
        })
        .collect::<Result<Vec<_>>>()?;
    render_tilings(&panels)
}

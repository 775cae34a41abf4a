//! Fig. S1: the disordered tissue at q_a0 = 3.95 relaxed without (a) and with (b) the auxiliary
//! small-angle repulsion, which prevents most self-overlapping cells; the CSV counts the cells
//! whose apical polygon intersects itself.
//!
//! Runs: [`ShapeSweep::DISORDERED`] at 3.95 (shared with Fig. 1) and the same without the term.

use super::tilings::{render as render_tilings, TilingPanel};
use super::{FigureDef, Preset, Rendered};
use crate::studies::sweep::ShapeSweep;
use crate::studies::{Parts, RunSet};
use anyhow::Result;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "figS1",
    about: "Fig. S1: tilings at q_a0 = 3.95 without (a) and with (b) the small-angle term; overlap counts",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The panels: without and with the small-angle term.
const PANELS: [(&str, &str); 2] = [("a", "without"), ("b", "with")];

/// The runs, one part per panel, labelled by its letter.
fn parts(preset: Preset) -> Parts {
    let without = ShapeSweep { small_angle: false, ..ShapeSweep::DISORDERED };
    Parts::new()
        .part(PANELS[0].0, vec![without.scene(preset, 3.95)])
        .part(PANELS[1].0, vec![ShapeSweep::DISORDERED.scene(preset, 3.95)])
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let panels: Vec<TilingPanel> = PANELS
        .iter()
        .map(|&(letter, what)| {
            let caption = format!("{what} small-angle term");
            Ok(TilingPanel { letter, caption, result: inputs.only(letter)?, qa0: 3.95 })
        })
        .collect::<Result<_>>()?;
    render_tilings(&panels)
}

//! Fig. S2: tilings of (a) the disordered tissue at q_a0 = 3.81, where cells are nearly
//! prismatic, and of the ordered tissue at 3 (b) and 3.95 (c), the latter two without the
//! small-angle term (as in the paper).
//!
//! Runs: shared with Fig. 1 d, e.

use super::tilings::{render as render_tilings, TilingPanel};
use super::{FigureDef, Preset, Rendered};
use crate::studies::sweep::ShapeSweep;
use crate::studies::{Parts, RunSet};
use anyhow::Result;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "figS2",
    about: "Fig. S2: tilings, disordered at q_a0 = 3.81 (a), ordered at 3 (b) and 3.95 (c)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

const PANELS: [(&str, &str, bool, f64); 3] =
    [("a", "disordered", false, 3.81), ("b", "ordered", true, 3.0), ("c", "ordered", true, 3.95)];

/// The runs, one part per panel, labelled by its letter.
fn parts(preset: Preset) -> Parts {
    PANELS.iter().fold(Parts::new(), |parts, &(letter, _, ordered, q)| {
        let sweep = if ordered { ShapeSweep::ORDERED } else { ShapeSweep::DISORDERED };
        parts.part(letter, vec![sweep.scene(preset, q)])
    })
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let panels: Vec<TilingPanel> = PANELS
        .iter()
        .map(|&(letter, what, _, q)| {
            Ok(TilingPanel { letter, caption: format!("{what}, q_a^0 = {q}"), result: inputs.only(letter)?, qa0: q })
        })
        .collect::<Result<_>>()?;
    render_tilings(&panels)
}

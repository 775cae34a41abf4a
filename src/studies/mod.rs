//! The paper's studies as seeded scenes: the presets, the shape-relaxation sweeps and the
//! mechanics sweeps, built in one place for every consumer (the figures render their results,
//! the claims evaluate them, `plan` and `slurm` list them), so that the run cache serves one run
//! to all of them.

pub mod mech;
pub mod sweep;

use serde::{Deserialize, Serialize};

/// Fidelity preset (docs/model.md §7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Seconds: for tests.
    Smoke,
    /// Minutes on a 2-core laptop: smaller tissue, coarser grid, shorter runs.
    Quick,
    /// The paper's scale (its tissues, q_a0 grids, junction samples and disorder time), each
    /// relaxation run to measured convergence instead of for the paper's fixed times.
    Converged,
    /// The paper's protocol exactly (for a cluster: `plan`, `slurm`).
    Paper,
}

impl Preset {
    /// The preset's name on the command line (`smoke`, `quick`, `paper`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Smoke => "smoke",
            Preset::Quick => "quick",
            Preset::Converged => "converged",
            Preset::Paper => "paper",
        }
    }
}

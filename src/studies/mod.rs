//! The paper's studies as seeded scenes: the presets, the shape-relaxation sweeps and the
//! mechanics sweeps, built in one place for every consumer (the figures render their results,
//! the claims evaluate them, `plan` and `slurm` list them), so that the run cache serves one run
//! to all of them.

pub mod cost;
pub mod cost_mechanics;
pub mod cost_study;
pub mod mech;
pub mod presets;
pub mod rigidity;
pub mod sweep;

use crate::cache::RunCache;
use crate::scene::{RunResult, Scene};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

/// A preset's scenes with their results (in the same order) and the cache they came from (for
/// the wall times a cost study reads): what a figure renders and a study measures.
pub struct RunSet<'a> {
    /// The preset.
    pub preset: Preset,
    /// The scenes (a figure's, as its `scenes` function listed them).
    pub scenes: &'a [Scene],
    /// Their results.
    pub results: &'a [RunResult],
    /// The cache.
    pub cache: &'a RunCache,
}

impl<'a> RunSet<'a> {
    /// The result of one of the scenes.
    pub fn result(&self, s: &Scene) -> Result<&'a RunResult> {
        let i = self.scenes.iter().position(|x| x == s).with_context(|| format!("no run of {}", s.describe()))?;
        Ok(&self.results[i])
    }
}

/// The seeds of a cost study's ensembles at a study preset (both halves; the mechanics half's
/// knob points use the first): one at `smoke`, three otherwise.
pub fn study_seeds(preset: Preset) -> Vec<u64> {
    match preset {
        Preset::Smoke => vec![1],
        _ => vec![1, 2, 3],
    }
}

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

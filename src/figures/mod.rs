//! Figures: each a module that names the seeded scenes it needs at a preset and renders SVG from
//! their results. Runs go through the [`RunCache`], so a figure reuses every run another figure
//! (or an interrupted attempt) already finished.
//!
//! | id | content | module |
//! | --- | --- | --- |
//! | `fig1de` | Fig. 1 d, e: mean ± sd of q_a, q_b vs q_a0, disordered and ordered | [`fig1de`] |
//!
//! The other figures of SPEC §6 are not implemented yet.

pub mod fig1de;
mod plot;

use crate::cache::RunCache;
use crate::provenance::Provenance;
use crate::scene::{RunResult, Scene};
use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Fidelity preset (SPEC §7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Seconds: for tests.
    Smoke,
    /// Minutes on a 2-core laptop: smaller tissue, coarser grid, shorter runs.
    Quick,
    /// The paper's protocol exactly.
    Paper,
}

/// A figure's renderer: `(svg, csv body)` from its scenes and their results, in the same order.
pub type Render = fn(Preset, &[Scene], &[RunResult]) -> Result<(String, String)>;

/// One figure of the suite.
pub struct FigureDef {
    /// Identifier (`monolayer figure ID`).
    pub id: &'static str,
    /// What it shows.
    pub about: &'static str,
    /// The scenes it needs at a preset.
    pub scenes: fn(Preset) -> Vec<Scene>,
    /// Renders the figure.
    pub render: Render,
}

/// Every figure.
pub const FIGURES: &[FigureDef] = &[fig1de::FIGURE];

/// Looks a figure up by id.
pub fn figure(id: &str) -> Result<&'static FigureDef> {
    match FIGURES.iter().find(|f| f.id == id) {
        Some(f) => Ok(f),
        None => bail!(
            "unknown figure {id:?}; the figures are: {}",
            FIGURES.iter().map(|f| f.id).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Computes (or loads) a figure's runs and writes `OUT/<id>.svg` and `OUT/<id>.csv`, the CSV
/// headed by `#` lines of provenance. Returns the two paths.
pub fn make_figure(
    def: &FigureDef,
    preset: Preset,
    cache: &RunCache,
    jobs: usize,
    force: bool,
    out: &Path,
    on_done: &(dyn Fn() + Sync),
) -> Result<(PathBuf, PathBuf)> {
    let start = std::time::Instant::now();
    let scenes = (def.scenes)(preset);
    let results = cache.run_all(&scenes, jobs, force, on_done)?;
    let (svg, csv) = (def.render)(preset, &scenes, &results)?;
    let prov = Provenance::new(
        def.id,
        serde_json::json!({
            "preset": preset,
            "runs": scenes.len(),
            "scene_keys": scenes.iter().map(RunCache::key).collect::<Vec<_>>(),
            "seeds": scenes.iter().map(|s| s.seed).collect::<Vec<_>>(),
            "wall_seconds": start.elapsed().as_secs_f64(),
        }),
    );
    let header: String = serde_json::to_string_pretty(&prov)?.lines().map(|l| format!("# {l}\n")).collect();
    let (svg_path, csv_path) = (out.join(format!("{}.svg", def.id)), out.join(format!("{}.csv", def.id)));
    crate::io_util::write_atomic(&svg_path, svg.as_bytes())?;
    crate::io_util::write_atomic(&csv_path, format!("{header}{csv}").as_bytes())?;
    Ok((svg_path, csv_path))
}

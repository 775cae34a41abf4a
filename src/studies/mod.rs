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

use crate::cache::{RunCache, Runs, Served};
use crate::scene::{RunResult, Scene};
use anyhow::Result;
use serde::{Deserialize, Serialize};

/// A figure's or study's runs in labelled parts (a sweep, a σ level, a protocol): a renderer
/// finds each part's scenes and results by its label ([`RunSet::part`]), never by position in
/// the flat list, and the job graph (run, `plan`, `slurm`, cost estimates) reads the flat list
/// ([`Parts::scenes`]), where a run that two parts share (a cost study's reference on seed 1 and
/// its knob's) is listed once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parts {
    /// Every run once, in the order the parts first list them.
    scenes: Vec<Scene>,
    /// Each part's label and its runs, as indices into `scenes`.
    parts: Vec<(String, Vec<usize>)>,
}

impl Parts {
    /// No runs.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the part `label`. Labels are unique within one set: a repeated label is a
    /// programming error of the figure that builds it.
    pub fn part(mut self, label: impl Into<String>, scenes: Vec<Scene>) -> Self {
        let label = label.into();
        assert!(self.parts.iter().all(|(l, _)| *l != label), "part {label:?} named twice");
        let runs = scenes.into_iter().map(|s| list_once(&mut self.scenes, s)).collect();
        self.parts.push((label, runs));
        self
    }

    /// Every run once, part after part.
    pub fn scenes(&self) -> Vec<Scene> {
        self.scenes.clone()
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.scenes.len()
    }

    /// Whether there are no runs.
    pub fn is_empty(&self) -> bool {
        self.scenes.is_empty()
    }

    /// The parts' labels, in order.
    pub fn labels(&self) -> impl Iterator<Item = &str> {
        self.parts.iter().map(|(l, _)| l.as_str())
    }
}

/// The index of `scene` in `scenes`, where it is appended unless it is there already: a run that
/// two lists of a study name is one run.
pub fn list_once(scenes: &mut Vec<Scene>, scene: Scene) -> usize {
    scenes.iter().position(|x| *x == scene).unwrap_or_else(|| {
        scenes.push(scene);
        scenes.len() - 1
    })
}

/// Runs that need no labels (a figure of one part): one part labelled `""`.
impl From<Vec<Scene>> for Parts {
    fn from(scenes: Vec<Scene>) -> Self {
        Parts::new().part("", scenes)
    }
}

/// A preset's scenes with their results (in the same order) and the cache they came from (for
/// the wall times a cost study reads): what a figure renders and a study measures.
pub struct RunSet<'a> {
    /// The preset.
    pub preset: Preset,
    /// The labelled parts the scenes start with (an adaptive figure's later rounds follow them).
    pub parts: &'a Parts,
    /// The scenes: those of `parts` ([`Parts::scenes`]), then any an adaptive figure added.
    pub scenes: &'a [Scene],
    /// Their results.
    pub results: &'a [RunResult],
    /// The cache.
    pub cache: &'a RunCache,
}

/// One part's runs: its scenes and their results, in the order the part lists them.
pub type PartRuns<'a> = (Vec<&'a Scene>, Vec<&'a RunResult>);

impl<'a> RunSet<'a> {
    /// The result of the part `label`, a part of one run.
    pub fn only(&self, label: &str) -> Result<&'a RunResult> {
        match self.part(label)?.1[..] {
            [one] => Ok(one),
            ref many => anyhow::bail!("part {label:?} has {} runs, not one", many.len()),
        }
    }

    /// The scenes and results of the part `label` of [`RunSet::parts`], in the order the part
    /// lists them.
    pub fn part(&self, label: &str) -> Result<PartRuns<'a>> {
        let Some((_, runs)) = self.parts.parts.iter().find(|(l, _)| l == label) else {
            anyhow::bail!("no part {label:?}; the parts are {:?}", self.parts.labels().collect::<Vec<_>>())
        };
        anyhow::ensure!(
            self.results.len() == self.scenes.len()
                && self.scenes.get(..self.parts.len()) == Some(&self.parts.scenes[..]),
            "the runs are not those the parts list"
        );
        Ok(runs.iter().map(|&i| (&self.scenes[i], &self.results[i])).unzip())
    }
}

/// A look-up of the results found so far (`None` for a run not made yet).
pub type Lookup<'a> = &'a dyn Fn(&Scene) -> Option<RunResult>;

/// The runs of a target that depend on earlier runs' results (a bisection), round by round.
#[derive(Clone, Copy)]
pub struct Adaptive {
    /// The runs needed next, given the results found so far; empty when the target has every
    /// run it needs.
    pub next: fn(Preset, Lookup) -> Result<Vec<Scene>>,
    /// For cost estimates before any run: one representative scene per run the adaptive rounds
    /// are expected to add (repeats allowed).
    pub expected: fn(Preset) -> Vec<Scene>,
}

/// What a target of `figure`, `claims`, `plan` and `slurm` needs run at a preset: a figure
/// ([`crate::figures::FigureDef::target`]) or the claims report ([`crate::claims::TARGET`]).
/// Building its runs ([`Target::gather`]), listing them for a cluster and estimating their cost
/// ([`crate::plan`]) all read it.
#[derive(Clone, Copy)]
pub struct Target {
    /// Its name on the command line (`fig3`, `claims`).
    pub id: &'static str,
    /// The runs it needs before any result, in labelled parts.
    pub parts: fn(Preset) -> Parts,
    /// The runs that depend on those results, if any.
    pub adaptive: Option<Adaptive>,
}

impl Target {
    /// The scenes of its parts at a preset, part after part (an adaptive target's first round).
    pub fn scenes(&self, preset: Preset) -> Vec<Scene> {
        (self.parts)(preset).scenes()
    }

    /// The next round of its adaptive runs given `lookup` (none for a target without).
    pub fn next_runs(&self, preset: Preset, lookup: Lookup) -> Result<Vec<Scene>> {
        match &self.adaptive {
            Some(a) => (a.next)(preset, lookup),
            None => Ok(Vec::new()),
        }
    }

    /// For cost estimates: the runs its adaptive rounds are expected to add.
    pub fn expected_runs(&self, preset: Preset) -> Vec<Scene> {
        self.adaptive.as_ref().map(|a| (a.expected)(preset)).unwrap_or_default()
    }

    /// Its runs, computed through `cache` or only read from it: its parts' scenes, then each
    /// round of [`Target::next_runs`] given the results so far, until a round asks for
    /// nothing; the scenes in the order they were added and their results.
    pub fn gather(
        &self,
        preset: Preset,
        cache: &RunCache,
        runs: Runs,
        on_done: &(dyn Fn(&Scene, Served) + Sync),
    ) -> Result<(Vec<Scene>, Vec<RunResult>)> {
        let mut scenes = self.scenes(preset);
        let mut results = runs.results(cache, &scenes, on_done, |missing| {
            anyhow::anyhow!(missing_runs_message(&[self.id], preset, cache, missing, scenes.len()))
        })?;
        if self.adaptive.is_none() {
            return Ok((scenes, results));
        }
        loop {
            let lookup = |s: &Scene| scenes.iter().position(|x| x == s).map(|k| results[k].clone());
            let fresh: Vec<Scene> =
                self.next_runs(preset, &lookup)?.into_iter().filter(|s| !scenes.contains(s)).collect();
            if fresh.is_empty() {
                return Ok((scenes, results));
            }
            let more = runs.results(cache, &fresh, on_done, |missing| {
                anyhow::anyhow!(
                    "{missing} of the {} runs the next round of {}'s bisections needs are not in the cache {}; \
                     list them with `monolayer plan {} --preset {} --cache {}`",
                    fresh.len(),
                    self.id,
                    cache.root().display(),
                    self.id,
                    preset.name(),
                    cache.root().display()
                )
            })?;
            scenes.extend(fresh);
            results.extend(more);
        }
    }
}

/// The error of a cache-only build that lacks runs: how many, and the command that lists them.
pub fn missing_runs_message(ids: &[&str], preset: Preset, cache: &RunCache, missing: usize, total: usize) -> String {
    let preset = preset.name();
    format!(
        "{missing} of the {total} runs of {} at preset {preset} are not in the cache {}; list them with \
         `monolayer plan {} --preset {preset} --cache {} -o plan.txt`",
        ids.join(", "),
        cache.root().display(),
        ids.join(" "),
        cache.root().display()
    )
}

/// The tissues (seeds of the disorder protocol and of the runs) of every seed ensemble of the
/// claims and of Fig. 3 b: the figures' tissue (1) and the next two.
pub const ENSEMBLE_SEEDS: [u64; 3] = [1, 2, 3];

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny run's result, its energy set to `tag` so that each result can be told apart.
    fn result(tag: f64) -> RunResult {
        let scene = Scene::from_toml(
            "[tissue]\nkind = \"honeycomb\"\nnx = 3\nny = 4\nh0 = 1.5\n[model]\nqa0 = 3.8\n\
             [[stages]]\nintegrator = { kind = \"euler\", dt = 0.001, time = 0.001 }\n",
        )
        .unwrap();
        let tissue = scene.tissue.build().unwrap();
        RunResult { energy: tag, ..scene.run_from(tissue, &mut crate::dynamics::Silent).unwrap() }
    }

    #[test]
    fn a_run_two_parts_share_is_one_run_and_each_part_finds_its_own() {
        let s = |q: f64| sweep::ShapeSweep::DISORDERED.scene(Preset::Smoke, q);
        let parts = Parts::new().part("low", vec![s(3.0), s(3.5)]).part("high", vec![s(3.5), s(4.0)]);
        assert_eq!(parts.scenes(), vec![s(3.0), s(3.5), s(4.0)]);
        assert_eq!(parts.len(), 3);
        let scenes = parts.scenes();
        let results: Vec<RunResult> = [30.0, 35.0, 40.0].map(result).to_vec();
        let cache = RunCache::new(std::env::temp_dir().join("monolayer-parts-test"));
        let set = RunSet { preset: Preset::Smoke, parts: &parts, scenes: &scenes, results: &results, cache: &cache };
        let energies = |label: &str| set.part(label).unwrap().1.iter().map(|r| r.energy).collect::<Vec<_>>();
        assert_eq!(energies("low"), [30.0, 35.0]);
        assert_eq!(energies("high"), [35.0, 40.0]);
        assert_eq!(set.part("high").unwrap().0, vec![&scenes[1], &scenes[2]]);
        assert!(set.part("middle").unwrap_err().to_string().contains("the parts are [\"low\", \"high\"]"));
        assert!(set.only("low").unwrap_err().to_string().contains("has 2 runs, not one"));
        // Runs that are not the parts' are refused.
        let swapped = [scenes[1].clone(), scenes[0].clone(), scenes[2].clone()];
        let set = RunSet { scenes: &swapped, ..set };
        assert!(set.part("low").unwrap_err().to_string().contains("not those the parts list"));
    }
}

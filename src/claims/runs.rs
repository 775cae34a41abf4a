//! The runs the claims read, each named by a [`RunKey`] (what it is in the paper's studies: the
//! sweep, the tissue's seed, q_a0), and the [`Evidence`] that holds their results by key.
//!
//! The key list is the one source of the claims' scenes: [`scenes`] builds each key's scene once
//! (the job graph, `plan` and `slurm` read them), and [`Evidence`] pairs the keys with the
//! results in the same order, so a claim asks for `RunKey::Shear(MechanicsSweep::DISORDERED, 2,
//! 3.95)` and never rebuilds a scene to find its result.

use super::{COLLAPSE_GRID, HEIGHTS, SEEDS};
use crate::protocols::linear_response::LinearResponseResult;
use crate::protocols::mechanics::{BarrierResult, ShearResult};
use crate::scene::{Integrator, Protocol, RunResult, Scene, TissueSource};
use crate::studies::mech::{self, barrier_of, response_of, shear_of, MechanicsSweep};
use crate::studies::rigidity::{RigidityStudy, Transition};
use crate::studies::sweep::{self, ShapeSweep};
use crate::studies::{list_once, Adaptive, Parts, Preset, Target};
use anyhow::{anyhow, Result};

/// One run a claim reads, named by what it is: its study, the tissue (seed of the disorder
/// protocol and of the run) and q_a0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunKey {
    /// A shape sweep's relaxation at q_a0 (the sweep carries its seed).
    Shape(ShapeSweep, f64),
    /// A mechanics sweep's pure shear at q_a0 on the tissue of a seed.
    Shear(MechanicsSweep, u64, f64),
    /// A mechanics sweep's T1 barriers at q_a0 on the tissue of a seed.
    Barrier(MechanicsSweep, u64, f64),
    /// The lateral-tension model's T1 barriers on a mechanics sweep's tissue (seed 1) prepared
    /// at q_a0 ([`MechanicsSweep::lateral_barrier`]).
    LateralBarrier(MechanicsSweep, f64),
    /// A mechanics sweep's linear response at q_a0 on the tissue of a seed.
    Response(MechanicsSweep, u64, f64),
    /// The ordered shape run at q_a0 on the tissue of a seed, relaxed to its minimum
    /// ([`polished_ordered`]).
    PolishedOrdered(u64, f64),
}

impl RunKey {
    /// The scene of this run at a preset.
    pub fn scene(self, preset: Preset) -> Scene {
        match self {
            RunKey::Shape(sweep, qa0) => sweep.scene(preset, qa0),
            RunKey::Shear(m, seed, qa0) => m.shear_with(&m.seeded(preset, seed), qa0),
            RunKey::Barrier(m, seed, qa0) => m.barrier_with(&m.seeded(preset, seed), qa0),
            RunKey::LateralBarrier(m, qa0) => m.lateral_barrier(preset, qa0),
            RunKey::Response(m, seed, qa0) => m.response_with(&m.seeded(preset, seed), qa0),
            RunKey::PolishedOrdered(seed, qa0) => polished_ordered(preset, seed, qa0),
        }
    }
}

/// Every run the claims read at a preset, keyed, in the order their scenes are listed: the
/// mechanics runs of Fig. 3, S7, S9 and S10 first (the barrier runs are the longest, and the
/// shape runs fill the threads around them), then their seed ensembles, the shape sweeps of
/// Fig. 1 d–i on every seed of [`SEEDS`], the linear response of the mechanics tissues and the
/// ordered tissue's polished relaxations up to 3.72. A run may be listed under two keys (seed
/// 1's ensemble runs are the figures' runs); its scene is listed once.
pub fn keys(p: Preset) -> Vec<RunKey> {
    use RunKey::*;
    let (d3, d2, o) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D, MechanicsSweep::ORDERED);
    let mut k: Vec<RunKey> =
        mech::grid(p).iter().flat_map(|&q| [Shear(d3, 1, q), Shear(d2, 1, q), Shear(o, 1, q)]).collect();
    k.extend([
        Barrier(d3, 1, 3.6),
        Barrier(d3, 1, 3.95),
        Barrier(d2, 1, 3.6),
        Barrier(d2, 1, 3.95),
        Barrier(o, 1, 3.95),
    ]);
    for h0 in HEIGHTS {
        let h = MechanicsSweep { h0, ..d3 };
        for q in COLLAPSE_GRID {
            k.extend([Shear(h, 1, q), Barrier(h, 1, q)]);
        }
        k.extend([Barrier(h, 1, 3.95), LateralBarrier(h, 3.95)]);
    }
    for &seed in &SEEDS[1..] {
        for m in [d3, o] {
            k.extend(mech::grid(p).iter().map(|&q| Shear(m, seed, q)));
        }
        k.push(Barrier(o, seed, 3.95));
        for h0 in HEIGHTS {
            let h = MechanicsSweep { h0, ..d3 };
            for q in COLLAPSE_GRID {
                k.extend([Shear(h, seed, q), Barrier(h, seed, q)]);
            }
        }
    }
    for seed in SEEDS {
        for sw in ensemble_shape_sweeps() {
            k.extend(sweep::grid(p).into_iter().map(|q| Shape(ShapeSweep { seed, ..sw }, q)));
        }
    }
    for m in [d3, o, d2] {
        for seed in SEEDS {
            k.extend(mech::grid(p).iter().map(|&q| Response(m, seed, q)));
        }
    }
    let polished: Vec<f64> = sweep::grid(p).into_iter().filter(|&q| q <= 3.72).collect();
    for seed in SEEDS {
        k.extend(polished.iter().map(|&q| PolishedOrdered(seed, q)));
    }
    k
}

/// The shape sweeps evaluated on the seed ensemble: the disordered tissue at every height, the
/// ordered one, and the matched 2D model (claim 4's seed-paired comparison).
fn ensemble_shape_sweeps() -> Vec<ShapeSweep> {
    let mut v: Vec<ShapeSweep> = HEIGHTS.iter().map(|&h0| ShapeSweep { h0, ..ShapeSweep::DISORDERED }).collect();
    v.extend([ShapeSweep::ORDERED, ShapeSweep::APE_2D]);
    v
}

/// The claims' runs before any result: the scenes of [`keys`], each once, then both ends of
/// the 2D bisections' bracket; and for every key the index of its scene.
struct Listing {
    scenes: Vec<Scene>,
    keyed: Vec<(RunKey, usize)>,
}

impl Listing {
    fn of(preset: Preset) -> Self {
        let mut scenes: Vec<Scene> = Vec::new();
        let keyed = keys(preset).into_iter().map(|k| (k, list_once(&mut scenes, k.scene(preset)))).collect();
        for s in transition_study(preset).transition_scenes() {
            list_once(&mut scenes, s);
        }
        Self { scenes, keyed }
    }
}

/// The scenes the claims need at a preset before any result (see [`next_runs`] for the rest):
/// those of [`keys`], each once, then both ends of the 2D bisections' bracket.
pub fn scenes(preset: Preset) -> Vec<Scene> {
    Listing::of(preset).scenes
}

/// The 2D transition's bisections on the claims' tissues: the mechanics tissue (144 cells) of
/// every seed of [`SEEDS`], with the bracket and tolerance of the preset's study.
pub fn transition_study(preset: Preset) -> RigidityStudy {
    RigidityStudy { sides: vec![12], seeds: SEEDS.to_vec(), ..RigidityStudy::of(preset) }
}

/// The runs the claims need next, given the results found so far: the bisections' next states
/// (empty when every bisection has finished).
pub fn next_runs(preset: Preset, lookup: &dyn Fn(&Scene) -> Option<RunResult>) -> Result<Vec<Scene>> {
    transition_study(preset).next_runs(lookup)
}

/// For cost estimates: one representative scene (the bracket's middle) per midpoint every
/// bisection of the claims is expected to evaluate.
pub fn expected_runs(preset: Preset) -> Vec<Scene> {
    transition_study(preset).expected_midpoints()
}

/// The claims report as a target of `claims`, `plan` and `slurm`: the runs of [`scenes`], then
/// the bisections' rounds ([`next_runs`], [`expected_runs`]).
pub const TARGET: Target = Target {
    id: "claims",
    parts: |preset| Parts::from(scenes(preset)),
    adaptive: Some(Adaptive { next: next_runs, expected: expected_runs }),
};

/// FIRE to 10⁻¹⁰ then Newton: the relaxation that settles whether the ordered tissue reaches the
/// hexagon below 3.72 ([`polished_ordered`]).
pub fn polish_relaxation() -> Integrator {
    Integrator::Fire { ftol: 1e-10, max_steps: 1_000_000, allow_unconverged: true }
}

/// Claim 4's ordered states relaxed to their minimum: the end state of the ordered shape run at
/// q_a0 (every seed), relaxed at fixed topology by [`polish_relaxation`] and Newton's method to
/// max|F| ≤ 10⁻¹¹ ([`Protocol::LinearResponse`], which also counts its zero modes).
pub fn polished_ordered(preset: Preset, seed: u64, qa0: f64) -> Scene {
    let shape = ShapeSweep { seed, ..ShapeSweep::ORDERED }.scene(preset, qa0);
    Scene {
        seed,
        tissue: TissueSource::Relaxed { scene: Box::new(shape.clone()) },
        rescale_h0: None,
        model: shape.model,
        stages: Vec::new(),
        protocol: Some(Protocol::LinearResponse { relax: polish_relaxation() }),
    }
}

/// A run a claim needs that its preset does not have (the preset's grid lacks the state the claim
/// is about): the claim is reported as not evaluated at that preset, the others are evaluated.
#[derive(Clone, Debug)]
pub struct NotInPreset {
    /// The preset.
    pub preset: Preset,
    /// The run, described ([`Scene::describe`]).
    pub run: String,
}

impl std::fmt::Display for NotInPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the `{}` preset has no run {}", self.preset.name(), self.run)
    }
}

impl std::error::Error for NotInPreset {}

/// The claims' runs with their results, found by key, and the 2D transitions they hold.
pub struct Evidence<'a> {
    pub(super) preset: Preset,
    keyed: Vec<(RunKey, usize)>,
    scenes: &'a [Scene],
    results: &'a [RunResult],
    transitions: Vec<Transition>,
}

impl<'a> Evidence<'a> {
    /// Pairs the claims' runs with their results: `scenes` must begin with the claims' scenes
    /// at `preset` ([`scenes`], as [`Target::gather`] returns them; the bisections' rounds and
    /// any other runs follow), `results` in the same order. Replays the 2D bisections on them (an
    /// error if one lacks a run).
    pub fn new(preset: Preset, scenes: &'a [Scene], results: &'a [RunResult]) -> Result<Self> {
        if scenes.len() != results.len() {
            return Err(anyhow!("{} scenes but {} results", scenes.len(), results.len()));
        }
        let listing = Listing::of(preset);
        if !scenes.starts_with(&listing.scenes) {
            return Err(anyhow!(
                "the runs do not begin with the claims' {} runs at `{}`",
                listing.scenes.len(),
                preset.name()
            ));
        }
        // The bisections find their states by scene: they choose them from earlier results.
        let lookup = |s: &Scene| scenes.iter().position(|x| x == s).map(|k| results[k].clone());
        let transitions = transition_study(preset).transitions(&lookup)?;
        Ok(Self { preset, keyed: listing.keyed, scenes, results, transitions })
    }

    /// The 2D transitions on the claims' tissues (both criteria).
    pub fn transitions(&self) -> &[Transition] {
        &self.transitions
    }

    /// The scene and result of the run `key`, or a [`NotInPreset`] error if the preset's runs
    /// lack it.
    pub fn run(&self, key: RunKey) -> Result<(&'a Scene, &'a RunResult)> {
        match self.keyed.iter().find(|(k, _)| *k == key) {
            Some(&(_, i)) => Ok((&self.scenes[i], &self.results[i])),
            None => {
                Err(anyhow::Error::new(NotInPreset { preset: self.preset, run: key.scene(self.preset).describe() }))
            }
        }
    }

    /// The result of the run `key` (see [`Evidence::run`]).
    pub fn of(&self, key: RunKey) -> Result<&'a RunResult> {
        Ok(self.run(key)?.1)
    }

    /// A shape sweep's runs at `qa0` on every tissue of [`SEEDS`].
    pub fn shapes(&self, s: ShapeSweep, qa0: f64) -> Result<Vec<&'a RunResult>> {
        SEEDS.iter().map(|&seed| self.of(RunKey::Shape(ShapeSweep { seed, ..s }, qa0))).collect()
    }

    /// A mechanics sweep's shear runs at `qa0` on every tissue of [`SEEDS`].
    pub fn shears(&self, m: MechanicsSweep, qa0: f64) -> Result<Vec<&'a ShearResult>> {
        SEEDS.iter().map(|&seed| shear_of(self.of(RunKey::Shear(m, seed, qa0))?)).collect()
    }

    /// A mechanics sweep's barrier runs at `qa0` on every tissue of [`SEEDS`].
    pub fn barriers(&self, m: MechanicsSweep, qa0: f64) -> Result<Vec<&'a BarrierResult>> {
        SEEDS.iter().map(|&seed| barrier_of(self.of(RunKey::Barrier(m, seed, qa0))?)).collect()
    }

    /// A mechanics sweep's linear-response runs at `qa0` on every tissue of [`SEEDS`].
    pub fn responses(&self, m: MechanicsSweep, qa0: f64) -> Result<Vec<&'a LinearResponseResult>> {
        SEEDS.iter().map(|&seed| response_of(self.of(RunKey::Response(m, seed, qa0))?)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_names_one_listed_scene_and_the_evidence_refuses_other_runs() {
        let p = Preset::Smoke;
        let listing = Listing::of(p);
        // Every scene once; every key's scene at its index; every scene but the bracket's ends
        // named by a key.
        for (i, s) in listing.scenes.iter().enumerate() {
            assert_eq!(listing.scenes.iter().position(|x| x == s), Some(i), "{} listed twice", s.describe());
        }
        for &(k, i) in &listing.keyed {
            assert_eq!(k.scene(p), listing.scenes[i], "{k:?}");
        }
        let bracket = transition_study(p).transition_scenes();
        for (i, s) in listing.scenes.iter().enumerate() {
            assert!(listing.keyed.iter().any(|&(_, j)| j == i) || bracket.contains(s), "{} has no key", s.describe());
        }
        // Seed 1's ensemble shear is the figures' shear run: two keys, one scene.
        let d3 = MechanicsSweep::DISORDERED;
        let q = mech::grid(p)[0];
        let at = |k: RunKey| listing.keyed.iter().find(|(x, _)| *x == k).map(|&(_, i)| i);
        assert!(at(RunKey::Shear(d3, 1, q)).is_some() && at(RunKey::Shear(d3, 2, q)) != at(RunKey::Shear(d3, 1, q)));
        // Runs that are not the claims' (here: in another order) are refused before any lookup.
        let mut scenes = listing.scenes.clone();
        scenes.swap(0, 1);
        let results: Vec<RunResult> = Vec::new();
        assert!(Evidence::new(p, &scenes, &results).is_err());
        let err = Evidence::new(p, &scenes[..0], &results).err().unwrap().to_string();
        assert!(err.contains("do not begin with the claims'"), "{err}");
    }
}

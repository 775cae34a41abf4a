//! What accuracy costs in time for the mechanics protocols (docs/cost-study.md, Fig. 3 and
//! S6–S10): the mechanics half of the study in [`super::cost`] (its figure `cost_mechanics`
//! renders it: `crate::figures`).
//!
//! Scenes: the disordered 144-cell tissue at h0 = 1.5 and q_a0 = 3.6 and 3.95, pure shear (13
//! strains) and T1 barriers (8 sampled junctions). Observables: the shear modulus G and its
//! perimeter and volume parts G_p and G_v (the parts the paper calls "the limit of the numerical
//! accuracy" at large q_a0, Fig. S6 h, i), and the mean barrier δw, all over w0.
//!
//! The *reference* is the exact fixed-topology minimum, found by FIRE to max |F| ≤ 10⁻¹⁰ with
//! closing edges held ([`crate::dynamics::relax_fixed`]), on the paper's preparation
//! with the shape study's Δt (disorder t_d = 1000, the T1 stage Euler Δt = 10⁻³ for t = 1000,
//! then Euler at fixed topology for t = 1000), over three seeds. The paper's own relaxation,
//! Euler for t = 1000 per stage, is a point of the relaxation-time knob: Euler converges slowly
//! along the soft modes and chatters at every cusp (a closing apical, basal or mid-height edge),
//! so it is not the reference. At fixed topology Euler's end point does not depend on Δt, only
//! on how far it gets in time t (the "Euler Δt" knob measures this), so the paper's Δt = 10⁻⁴
//! would buy nothing here at ten times the cost.
//!
//! The *knobs* change only the fixed-topology relaxations of the shear and barrier protocols, on
//! the reference preparation of seed 1: Euler relaxation time per stage, Euler Δt at t = 20, and
//! FIRE to a force tolerance. Every knob point starts from the same prepared tissue and contracts
//! the same junctions, so its error is deterministic: no seed noise. The *presets* (`smoke`,
//! `quick`) change the preparation too (shorter disorder generation and T1 stage), so their
//! tissues differ from the reference's: they are compared over the three seeds, with the standard
//! error of the seed-paired differences as the noise.
//!
//! Wall time per scene is what the cache recorded for everything a G and a mean δw at one q_a0
//! cost: the disorder tissue, the preparation, the shear and the barrier runs (single thread,
//! measured in process).
//!
//! | study preset | reference | knobs | seeds (reference, presets) |
//! | --- | --- | --- | --- |
//! | `quick` | above | Euler t = 10 … 1000; Δt = 10⁻⁴ … 4·10⁻³ at t = 20; FIRE 10⁻² … 10⁻⁸ | 3 |
//! | `smoke` | t_d = 10, T1 stage t = 5, FIRE 10⁻¹⁰, 5 strains, 2 junctions, q_a0 = 3.95 | Euler t = 1 … 20; FIRE 10⁻² … 10⁻⁸ | 1 |
//! | `paper` | as `quick` | as `quick` | 3 |

use super::cost_study::{self, CostStudy};
use super::mech::{barrier_of, barrier_stats, shear_of, MechanicsProtocol, MechanicsSweep};
use super::{study_seeds, Parts, Preset, RunSet};
use crate::protocols::mechanics::ShearResult;
use crate::scene::{Integrator, RunResult, Scene};
use crate::terms::Component;
use crate::units::w0;
use anyhow::{Context, Result};

/// The study's scenes: (name, q_a0); the disordered 3D sweep at h0 = 1.5.
pub fn study_scenes(preset: Preset) -> Vec<(&'static str, f64)> {
    match preset {
        Preset::Smoke => vec![("disordered 3.95", 3.95)],
        _ => vec![("disordered 3.6", 3.6), ("disordered 3.95", 3.95)],
    }
}

/// Euler for time `time` at step `dt` (a knob's relaxation).
pub fn euler(dt: f64, time: f64) -> Integrator {
    Integrator::Euler { dt, time }
}

/// FIRE to the force tolerance `ftol` (a knob's relaxation; a stall is recorded, not an error).
pub fn fire(ftol: f64) -> Integrator {
    Integrator::Fire { ftol, max_steps: 1_000_000, allow_unconverged: true }
}

/// The reference's relaxation: FIRE to 10⁻¹⁰ (a stall would show as its residual in the CSV).
pub fn exact() -> Integrator {
    fire(1e-10)
}

/// The Δt-halving allowance of the study's preparations: 2, the allowance its committed tables
/// were computed with. Every run of the study completes within it, and a completed run is the
/// same under any allowance that lets it complete ([`crate::dynamics::HALVINGS`]), so its
/// results are those of the presets' protocols.
pub const STUDY_HALVINGS: u32 = 2;

/// The reference protocol of a study preset with seed 1 (see the module table).
pub fn reference(preset: Preset) -> MechanicsProtocol {
    match preset {
        Preset::Smoke => MechanicsProtocol {
            seed: 1,
            disorder_time: 10.0,
            t1_stage: euler(1e-3, 5.0),
            preparation_relax: euler(1e-3, 20.0),
            relax: exact(),
            strains: crate::studies::mech::strains(Preset::Smoke),
            junctions: 2,
            halvings: STUDY_HALVINGS,
        },
        Preset::Quick | Preset::Converged | Preset::Paper => MechanicsProtocol {
            seed: 1,
            disorder_time: 1000.0,
            t1_stage: euler(1e-3, 1000.0),
            preparation_relax: euler(1e-3, 1000.0),
            relax: exact(),
            strains: crate::studies::mech::strains(Preset::Quick),
            junctions: 8,
            halvings: STUDY_HALVINGS,
        },
    }
}

/// One knob: the reference (seed 1) with its fixed-topology relaxation replaced, from cheap to
/// expensive.
pub type Knob = cost_study::Knob<MechanicsProtocol>;

/// A knob from its relaxations: each applied to the reference.
fn knob(preset: Preset, name: &'static str, relaxations: &[Integrator]) -> Knob {
    let r = reference(preset);
    Knob { name, points: relaxations.iter().map(|&i| with_relax(&r, i)).collect(), reference: r }
}

/// The knobs of a study preset.
pub fn knobs(preset: Preset) -> Vec<Knob> {
    match preset {
        Preset::Smoke => vec![
            knob(preset, "Euler relaxation time", &[1.0, 2.0, 5.0, 10.0, 20.0].map(|t| euler(1e-3, t))),
            knob(preset, "FIRE tolerance", &[1e-2, 1e-4, 1e-6, 1e-8].map(fire)),
        ],
        Preset::Quick | Preset::Converged | Preset::Paper => vec![
            knob(
                preset,
                "Euler relaxation time",
                &[10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0].map(|t| euler(1e-3, t)),
            ),
            knob(preset, "Euler Δt (t = 20)", &[4e-3, 2e-3, 5e-4, 1e-4].map(|dt| euler(dt, 20.0))),
            knob(preset, "FIRE tolerance", &[1e-2, 1e-4, 1e-6, 1e-8].map(fire)),
        ],
    }
}

/// The presets placed on the plots: their own whole protocol, seed 1 (seeds vary per run).
pub fn preset_protocols(preset: Preset) -> Vec<(&'static str, MechanicsProtocol)> {
    match preset {
        Preset::Smoke => vec![],
        Preset::Quick | Preset::Converged | Preset::Paper => {
            let d = MechanicsSweep::DISORDERED;
            let at = |p| MechanicsProtocol { halvings: STUDY_HALVINGS, ..d.protocol(p) };
            vec![("smoke", at(Preset::Smoke)), ("quick", at(Preset::Quick))]
        }
    }
}

/// The protocol on another seed's tissue.
pub fn with_seed(p: &MechanicsProtocol, seed: u64) -> MechanicsProtocol {
    MechanicsProtocol { seed, ..p.clone() }
}

/// The protocol with another fixed-topology relaxation (what a knob changes).
pub fn with_relax(p: &MechanicsProtocol, relax: Integrator) -> MechanicsProtocol {
    MechanicsProtocol { relax, ..p.clone() }
}

/// The runs of one protocol over the given seeds: per study scene and seed, shear then barrier.
pub fn protocol_scenes(preset: Preset, p: &MechanicsProtocol, seeds: &[u64]) -> Vec<Scene> {
    let sweep = MechanicsSweep::DISORDERED;
    let mut out = Vec::new();
    for (_, q) in study_scenes(preset) {
        for &s in seeds {
            let ps = with_seed(p, s);
            out.push(sweep.shear_with(&ps, q));
            out.push(sweep.barrier_with(&ps, q));
        }
    }
    out
}

/// The study's runs at a study preset ([`cost_study::parts`]).
pub fn parts(preset: Preset) -> Parts {
    cost_study::parts::<MechanicsCostStudy, 4>(preset)
}

/// Every scene of the study at a study preset.
pub fn scenes(preset: Preset) -> Vec<Scene> {
    parts(preset).scenes()
}

/// The observables: name, label.
pub const OBSERVABLES: [(&str, &str); 4] =
    [("G", "G/w_0"), ("G_p", "G_p/w_0"), ("G_v", "G_v/w_0"), ("dw", "mean δw/w_0")];

/// The position of a component among a shear result's terms, or an error naming it.
pub fn term(sh: &ShearResult, c: Component) -> Result<usize> {
    sh.term_index(c).with_context(|| format!("no {} term", c.name()))
}

fn observe(shear: &RunResult, barrier: &RunResult) -> Result<[f64; 4]> {
    let u = w0(1.5);
    let sh = shear_of(shear)?;
    let (p, v) = (term(sh, Component::Perimeter)?, term(sh, Component::Volume)?);
    let (dw, _) = barrier_stats(barrier_of(barrier)?, None);
    Ok([sh.fit.g / u, sh.term_fits[p].g / u, sh.term_fits[v].g / u, dw / u])
}

/// A protocol's measured values: `[scene][observable][seed]`, its cost per scene (disorder,
/// preparation, shear, barrier) and the largest force left by its relaxations.
pub type Measured = cost_study::Measured<MechanicsProtocol, ResidualForce, 4>;

/// One point of the study: a protocol's error per observable against the reference (no seed
/// noise for knob points, which share the reference's tissue).
pub type Point = cost_study::Point<MechanicsProtocol, ResidualForce, 4>;

/// The largest max |F| left by any fixed-topology relaxation of a protocol's shear and barrier
/// runs (the reference state's, every strained state's, every barrier's 4-fold and after states).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResidualForce(pub f64);

/// The mechanics half of the cost study as a [`CostStudy`]: knobs on seed 1, presets on all
/// study seeds.
pub struct MechanicsCostStudy;

impl CostStudy<4> for MechanicsCostStudy {
    type Protocol = MechanicsProtocol;
    type Diagnostics = ResidualForce;

    fn knobs(preset: Preset) -> Vec<Knob> {
        knobs(preset)
    }

    fn knob_seeds(_: Preset) -> Vec<u64> {
        vec![1]
    }

    fn presets(preset: Preset) -> Vec<(&'static str, MechanicsProtocol)> {
        preset_protocols(preset)
    }

    fn protocol_scenes(preset: Preset, p: &MechanicsProtocol, seeds: &[u64]) -> Vec<Scene> {
        protocol_scenes(preset, p, seeds)
    }

    fn measure(inputs: &RunSet, p: &MechanicsProtocol, seeds: &[u64]) -> Result<Measured> {
        measure(inputs, p, seeds)
    }
}

/// A protocol's ensemble over `seeds`, from the study's runs.
pub fn measure(inputs: &RunSet, p: &MechanicsProtocol, seeds: &[u64]) -> Result<Measured> {
    // Per scene, a (shear, barrier) pair on every seed in turn.
    let (scenes, results) = inputs.part(&cost_study::part_label(p, seeds))?;
    let mut values: Vec<[Vec<f64>; 4]> = Vec::new();
    let mut residual: f64 = 0.0;
    for chunk in results.chunks(2 * seeds.len()) {
        let mut v: [Vec<f64>; 4] = Default::default();
        for pair in chunk.chunks(2) {
            let (sh, ba) = (pair[0], pair[1]);
            for (k, x) in observe(sh, ba)?.into_iter().enumerate() {
                v[k].push(x);
            }
            let s = shear_of(sh)?;
            let b = barrier_of(ba)?;
            residual = s
                .points
                .iter()
                .map(|q| q.relaxation.max_force)
                .chain([s.reference_relaxation.max_force])
                .chain(
                    b.junctions
                        .iter()
                        .filter(|j| j.refused.is_none())
                        .flat_map(|j| [j.four_fold.max_force, j.after.max_force]),
                )
                .fold(residual, f64::max);
        }
        values.push(v);
    }
    let mut wall = 0.0;
    for pair in scenes.chunks(2) {
        wall += inputs.cache.cost_seconds(pair[0]).context("a study run without a recorded wall time")?;
        wall += inputs.cache.wall_seconds(pair[1]).context("a study run without a recorded wall time")?;
    }
    Ok(Measured {
        protocol: p.clone(),
        values,
        wall_seconds: wall / (scenes.len() / 2) as f64,
        diagnostics: ResidualForce(residual),
    })
}

/// A label of a relaxation for legends and the CSV.
pub fn relax_label(i: &Integrator) -> String {
    match *i {
        Integrator::Euler { dt, time } => format!("Euler dt={dt:e} t={time}"),
        Integrator::Fire { ftol, .. } => format!("FIRE ftol={ftol:e}"),
    }
}

/// Every point of the study: knob points against the reference's seed 1, presets against the
/// reference over all seeds. Also returns the reference's measurement over all seeds.
pub fn points(inputs: &RunSet) -> Result<(Vec<Point>, Measured)> {
    let reference_all = measure(inputs, &reference(inputs.preset), &study_seeds(inputs.preset))?;
    Ok((cost_study::points::<MechanicsCostStudy, 4>(inputs)?, reference_all))
}

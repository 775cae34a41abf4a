//! What accuracy costs in time (docs/cost-study.md): the cost study, the evidence for the presets'
//! choices (its figure `cost` renders it: `crate::figures`).
//!
//! The study runs the shape-relaxation scenes the figures rest on (disordered tissue at
//! q_a0 = 3.0, 3.81, 3.95; ordered at 3.95) under many *protocols* — tissue size, disorder time,
//! relaxation time, Euler Δt, and Euler followed by FIRE at a force tolerance — each over an
//! ensemble of seeds, because T1s make single trajectories chaotic: an observable's error is the
//! ensemble mean's distance from the reference's, with the standard error of both as the noise
//! floor, and a point whose error is within twice its noise is *noise-limited*. Wall time is what
//! the cache recorded for each run (single thread, measured in process; runs execute two at a
//! time on the 2-core machine) plus the disorder generation it needs, per scene. The figure plots
//! error vs wall time per observable with the Pareto front and the presets; the CSV lists every
//! point. The Euler stability limit is measured on the reference end states (the largest Δt of a
//! √2 ladder that stays stable for 2000 fixed-topology steps) and compared with `2/λ_max` of the
//! Hessian, λ_max by a Lanczos iteration on finite-difference Hessian-vector products.
//!
//! Scale per preset of the study (the runs are ordinary scenes, cached and plannable):
//!
//! | study preset | reference | knobs | seeds |
//! | --- | --- | --- | --- |
//! | `quick` | the paper protocol on 12 × 12 cells (t_d = 1000, t = 1000, Δt = 10⁻³) | see [`knobs`] | 3 |
//! | `paper` | the paper protocol on 32 × 32 cells | the same knobs around it | 3 |
//! | `smoke` | fixed topology (no T1s) on 12 × 12, so that the trends are deterministic | Δt, t, FIRE tolerance | 1 |
//!
//! The tissue-size knob compares sizes at the `quick` protocol against 32 × 32 at the same
//! protocol (a 144-cell reference cannot measure finite-size error).

use super::cost_study::{self, CostStudy};
use super::sweep::ShapeSweep;
use super::{study_seeds, Parts, Preset, RunSet};
use crate::analysis::stability::{lambda_max, stability_limit, LanczosSettings, StabilityLimit};
use crate::scene::{Integrator, RunResult, Scene, Stage};
use anyhow::{Context, Result};

/// One protocol of the study: everything that sets a shape relaxation's cost and accuracy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Protocol {
    /// Cells per side (the tissue has `cells²` cells).
    pub cells: usize,
    /// Disorder-generation time t_d of the initial tissue.
    pub disorder_time: f64,
    /// Euler relaxation time t.
    pub relax_time: f64,
    /// Euler Δt.
    pub dt: f64,
    /// T1 transitions during the Euler relaxation.
    pub t1: bool,
    /// FIRE at fixed topology to this force tolerance after the Euler stage, if set.
    pub fire: Option<f64>,
}

impl Protocol {
    /// The paper's protocol (docs/model.md §3) on `cells × cells`.
    pub const fn paper(cells: usize) -> Self {
        Self { cells, disorder_time: 1000.0, relax_time: 1000.0, dt: 1e-3, t1: true, fire: None }
    }

    /// A short label for legends and the CSV.
    pub fn label(&self) -> String {
        let mut s =
            format!("N={} td={} t={} dt={:e}", self.cells * self.cells, self.disorder_time, self.relax_time, self.dt);
        if !self.t1 {
            s.push_str(" frozen");
        }
        if let Some(f) = self.fire {
            s.push_str(&format!(" fire={f:e}"));
        }
        s
    }

    /// The scene of one study scene (sweep and q_a0) and seed under this protocol.
    pub fn scene(&self, sweep: &ShapeSweep, qa0: f64, seed: u64) -> Scene {
        let mut s = ShapeSweep { seed, ..*sweep }.scene(Preset::Paper, qa0);
        if let crate::scene::TissueSource::Disorder(d) = &mut s.tissue {
            d.nx = self.cells;
            d.ny = self.cells;
            d.time = self.disorder_time;
        }
        let stage = &mut s.stages[0];
        stage.integrator = Integrator::Euler { dt: self.dt, time: self.relax_time };
        if self.dt > 1e-3 {
            // Above the paper's Δt a run may need several restarts at Δt/2 (their cost counts).
            stage.halvings = 4;
        }
        if !self.t1 {
            stage.t1 = None;
        }
        if let Some(ftol) = self.fire {
            stage.resolve_four_fold = self.t1;
            s.stages.push(Stage {
                integrator: Integrator::Fire { ftol, max_steps: 200_000, allow_unconverged: false },
                t1: None,
                noise: None,
                resolve_four_fold: false,
                halvings: 0,
                allow_unconverged: true,
            });
        }
        s
    }
}

/// The study's scenes: (name, sweep, q_a0).
pub fn study_scenes(preset: Preset) -> Vec<(&'static str, ShapeSweep, f64)> {
    let d = ShapeSweep::DISORDERED;
    let o = ShapeSweep::ORDERED;
    match preset {
        Preset::Smoke => vec![("disordered 3.81", d, 3.81), ("ordered 3.95", o, 3.95)],
        _ => vec![
            ("disordered 3.0", d, 3.0),
            ("disordered 3.81", d, 3.81),
            ("disordered 3.95", d, 3.95),
            ("ordered 3.95", o, 3.95),
        ],
    }
}

/// One knob of the study: its protocols and the protocol its errors are measured against.
pub type Knob = cost_study::Knob<Protocol>;

/// The knobs at a study preset (see the module table).
pub fn knobs(preset: Preset) -> Vec<Knob> {
    match preset {
        Preset::Smoke => {
            // Fixed topology from a short disorder: every trend is deterministic.
            let base = Protocol { cells: 12, disorder_time: 10.0, relax_time: 20.0, dt: 1e-3, t1: false, fire: None };
            let dt_ref = Protocol { dt: 1e-4, ..base };
            vec![
                Knob {
                    name: "Euler Δt (t = 20)",
                    points: [4e-3, 2e-3, 1e-3, 5e-4].iter().map(|&dt| Protocol { dt, ..base }).collect(),
                    reference: dt_ref,
                },
                Knob {
                    name: "relaxation time",
                    points: [2.0, 5.0, 10.0, 20.0].iter().map(|&t| Protocol { relax_time: t, ..base }).collect(),
                    reference: Protocol { relax_time: 80.0, ..base },
                },
                Knob {
                    name: "FIRE tolerance",
                    points: [1e-2, 1e-4, 1e-6, 1e-8]
                        .iter()
                        .map(|&f| Protocol { relax_time: 1.0, fire: Some(f), ..base })
                        .collect(),
                    reference: Protocol { relax_time: 1.0, fire: Some(1e-11), ..base },
                },
            ]
        }
        Preset::Quick | Preset::Converged | Preset::Paper => {
            let n = if preset == Preset::Quick { 12 } else { 32 };
            let reference = Protocol::paper(n);
            let quick = Protocol { disorder_time: 100.0, relax_time: 100.0, ..Protocol::paper(n) };
            vec![
                Knob {
                    name: "relaxation time",
                    points: [10.0, 30.0, 100.0, 300.0, 2000.0]
                        .iter()
                        .map(|&t| Protocol { relax_time: t, ..reference })
                        .collect(),
                    reference,
                },
                Knob {
                    name: "Euler Δt (t = 1000)",
                    points: [2e-3, 4e-3].iter().map(|&dt| Protocol { dt, ..reference }).collect(),
                    reference,
                },
                Knob {
                    name: "Euler Δt (t = 100)",
                    points: [1e-4, 3e-4, 1e-3, 3e-3, 1e-2]
                        .iter()
                        .map(|&dt| Protocol { dt, relax_time: 100.0, ..reference })
                        .collect(),
                    reference,
                },
                Knob {
                    name: "disorder time",
                    points: [10.0, 100.0].iter().map(|&td| Protocol { disorder_time: td, ..reference }).collect(),
                    reference,
                },
                Knob {
                    name: "Euler t = 10 then FIRE",
                    points: [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
                        .iter()
                        .map(|&f| Protocol { relax_time: 10.0, fire: Some(f), ..reference })
                        .collect(),
                    reference,
                },
                Knob {
                    name: "tissue size (quick protocol)",
                    points: [12, 16, 24].iter().map(|&c| Protocol { cells: c, ..quick }).collect(),
                    reference: Protocol { cells: 32, ..quick },
                },
            ]
        }
    }
}

/// The presets' protocols placed on the study's plots (measured against the study's reference).
pub fn preset_protocols(preset: Preset) -> Vec<(&'static str, Protocol)> {
    match preset {
        Preset::Smoke => vec![],
        Preset::Quick | Preset::Converged | Preset::Paper => {
            let n = if preset == Preset::Quick { 12 } else { 32 };
            // The shape protocols of `smoke` and `quick` (their disorder and relaxation times) on
            // the study's tissue.
            [Preset::Smoke, Preset::Quick]
                .map(|p| {
                    let s = &p.spec().shape;
                    (
                        p.name(),
                        Protocol {
                            disorder_time: s.disorder_time,
                            relax_time: s.relaxation_time,
                            ..Protocol::paper(n)
                        },
                    )
                })
                .to_vec()
        }
    }
}

/// The scenes of one protocol over `seeds`: study scene × seed, scene-major.
pub fn protocol_scenes(preset: Preset, p: &Protocol, seeds: &[u64]) -> Vec<Scene> {
    let mut out = Vec::new();
    for (_, sweep, q) in study_scenes(preset) {
        for &seed in seeds {
            out.push(p.scene(&sweep, q, seed));
        }
    }
    out
}

/// The label of the runs the stability limits are measured on ([`stability_limits`]).
pub const STABILITY_PART: &str = "stability: the reference on seed 1";

/// The study's runs at a study preset ([`cost_study::parts`]), and the study reference's run of
/// each study scene on seed 1 ([`STABILITY_PART`], runs the study has already).
pub fn parts(preset: Preset) -> Parts {
    let parts = cost_study::parts::<ShapeCostStudy, N_OBSERVABLES>(preset);
    let Some(first) = knobs(preset).into_iter().next() else { return parts };
    let stability = study_scenes(preset).into_iter().map(|(_, sweep, q)| first.reference.scene(&sweep, q, 1)).collect();
    parts.part(STABILITY_PART, stability)
}

/// Every scene of the study at a study preset.
pub fn scenes(preset: Preset) -> Vec<Scene> {
    parts(preset).scenes()
}

/// Number of observables of the study.
pub const N_OBSERVABLES: usize = 6;

/// The observables the study measures: name, label. The Lewis laws enter through their fitted
/// slope `s = 1/(6 − n0)` ([`crate::observables::LewisLaw`]), not n0 itself: near q_a0 = 3.81 the
/// law is almost flat, `s → 0`, and n0 = 6 − 1/s diverges, so an error in n0 would measure
/// nothing but its distance from the flat law.
pub const OBSERVABLES: [(&str, &str); N_OBSERVABLES] = [
    ("qa", "mean q_a"),
    ("qb", "mean q_b"),
    ("rho", "ρ"),
    ("w", "w/N_c"),
    ("lewis_a", "apical Lewis slope"),
    ("lewis_b", "basal Lewis slope"),
];

/// The observables of a run; a Lewis slope is NaN on a tissue of hexagons only (no law).
fn observe(r: &RunResult) -> Result<[f64; N_OBSERVABLES]> {
    let n = r.state.cells.len().max(1) as f64;
    let (apical, basal) = crate::observables::lewis_laws(&r.state.clone().into_computed_tissue()?);
    Ok([r.shape.qa.mean, r.shape.qb.mean, r.shape.rho, r.energy / n, apical.slope, basal.slope])
}

/// How a protocol's runs went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunDiagnostics {
    /// Runs that fell back to a smaller Δt (restarts after the stability guard tripped).
    pub halved: usize,
    /// Largest final force of the FIRE stages (`None` without FIRE).
    pub fire_residual: Option<f64>,
}

/// A protocol's measured ensemble: per study scene, each observable per seed; its mean wall time
/// per scene (runs plus the disorder tissues they need, divided by the runs).
pub type Measured = cost_study::Measured<Protocol, RunDiagnostics, N_OBSERVABLES>;

/// One point of the study: a protocol's error per observable against a reference.
pub type Point = cost_study::Point<Protocol, RunDiagnostics, N_OBSERVABLES>;

/// The shape half of the cost study as a [`CostStudy`]: every knob's protocols on all study seeds.
pub struct ShapeCostStudy;

impl CostStudy<N_OBSERVABLES> for ShapeCostStudy {
    type Protocol = Protocol;
    type Diagnostics = RunDiagnostics;

    fn knobs(preset: Preset) -> Vec<Knob> {
        knobs(preset)
    }

    fn knob_seeds(preset: Preset) -> Vec<u64> {
        study_seeds(preset)
    }

    fn presets(preset: Preset) -> Vec<(&'static str, Protocol)> {
        preset_protocols(preset)
    }

    fn protocol_scenes(preset: Preset, p: &Protocol, seeds: &[u64]) -> Vec<Scene> {
        protocol_scenes(preset, p, seeds)
    }

    fn measure(inputs: &RunSet, p: &Protocol, seeds: &[u64]) -> Result<Measured> {
        measure(inputs, p, seeds)
    }
}

/// A protocol's ensemble over `seeds`, from the study's runs.
pub fn measure(inputs: &RunSet, p: &Protocol, seeds: &[u64]) -> Result<Measured> {
    let (scenes, results) = inputs.part(&cost_study::part_label(p, seeds))?;
    let n_seeds = seeds.len();
    let mut values: Vec<[Vec<f64>; N_OBSERVABLES]> = Vec::new();
    for chunk in results.chunks(n_seeds) {
        let obs = chunk.iter().map(|r| observe(r)).collect::<Result<Vec<_>>>()?;
        values.push(std::array::from_fn(|k| obs.iter().map(|o| o[k]).collect()));
    }
    let mut wall = 0.0;
    let mut tissues: Vec<&crate::scene::TissueSource> = Vec::new();
    for s in &scenes {
        wall += inputs.cache.wall_seconds(s).context("a study run without a recorded wall time")?;
        if !tissues.contains(&&s.tissue) {
            tissues.push(&s.tissue);
            wall += inputs.cache.tissue_wall_seconds(&s.tissue).unwrap_or(0.0);
        }
    }
    let halved =
        results.iter().filter(|r| r.stages.first().and_then(|st| st.dt).is_some_and(|dt| dt < p.dt * 0.99)).count();
    let fire_residual =
        p.fire.map(|_| results.iter().filter_map(|r| r.stages.last()).map(|st| st.max_force).fold(0.0, f64::max));
    Ok(Measured {
        protocol: *p,
        values,
        wall_seconds: wall / scenes.len() as f64,
        diagnostics: RunDiagnostics { halved, fire_residual },
    })
}

/// Every point of the study at a preset: knob points against their references, then the presets
/// against the study's reference (the first knob's).
pub fn points(inputs: &RunSet) -> Result<Vec<Point>> {
    cost_study::points::<ShapeCostStudy, N_OBSERVABLES>(inputs)
}

/// The stability limit on each study scene's reference end state (seed 1).
pub fn stability_limits(inputs: &RunSet) -> Result<Vec<(&'static str, StabilityLimit)>> {
    let preset = inputs.preset;
    if knobs(preset).is_empty() {
        return Ok(vec![]);
    }
    let (scenes, results) = inputs.part(STABILITY_PART)?;
    let mut out = Vec::new();
    for (((name, _, _), scene), r) in study_scenes(preset).into_iter().zip(scenes).zip(results) {
        let tissue = r.state.clone().into_computed_tissue()?;
        let mut model = scene.model.build(tissue.h0())?;
        let mut limit = stability_limit(&tissue, &mut model)?;
        if scene.model.small_angle.is_some() {
            let smooth = crate::scene::ModelSpec { small_angle: None, ..scene.model.clone() };
            limit.lambda_max_smooth =
                Some(lambda_max(&tissue, &mut smooth.build(tissue.h0())?, &LanczosSettings::default())?.value);
        }
        out.push((name, limit));
    }
    Ok(out)
}

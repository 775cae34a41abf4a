//! What accuracy costs in time for the mechanics protocols (docs/cost-study.md, Fig. 3 and S6–S10): the
//! figure `cost_mechanics`, the mechanics half of the study in [`super::cost`].
//!
//! Scenes: the disordered 144-cell tissue at h0 = 1.5 and q_a0 = 3.6 and 3.95, pure shear (13
//! strains) and T1 barriers (8 sampled junctions). Observables: the shear modulus G and its
//! perimeter and volume parts G_p and G_v (the parts the paper calls "the limit of the numerical
//! accuracy" at large q_a0, Fig. S6 h, i), and the mean barrier δw, all over w0.
//!
//! The *reference* is the exact fixed-topology minimum, found by FIRE to max |F| ≤ 10⁻¹⁰ with
//! closing edges held ([`crate::protocols::mechanics::relax_fixed`]), on the paper's preparation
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

use super::cost::{front_curve, log_span, preset_curve};
use super::plot::{xy_panel, Axes, Curve, Style};
use super::{plot_error, FigureDef, Inputs, Preset, Rendered};
use crate::protocols::mechanics::{w0, ShearResult};
use crate::scene::{Integrator, RunResult, Scene};
use crate::studies::mech::{barrier_of, barrier_stats, shear_of, MechanicsProtocol, MechanicsSweep};
use crate::terms::Component;
use anyhow::{Context, Result};
use plotters::prelude::*;

/// The study's scenes: (name, q_a0); the disordered 3D sweep at h0 = 1.5.
pub fn study_scenes(preset: Preset) -> Vec<(&'static str, f64)> {
    match preset {
        Preset::Smoke => vec![("disordered 3.95", 3.95)],
        _ => vec![("disordered 3.6", 3.6), ("disordered 3.95", 3.95)],
    }
}

/// Seeds of the reference and preset ensembles (knob points use the first).
pub fn seeds(preset: Preset) -> Vec<u64> {
    match preset {
        Preset::Smoke => vec![1],
        _ => vec![1, 2, 3],
    }
}

fn euler(dt: f64, time: f64) -> Integrator {
    Integrator::Euler { dt, time }
}

fn fire(ftol: f64) -> Integrator {
    Integrator::Fire { ftol, max_steps: 1_000_000, allow_unconverged: true }
}

/// The reference's relaxation: FIRE to 10⁻¹⁰ (a stall would show as its residual in the CSV).
fn exact() -> Integrator {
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

/// One knob: its relaxations, from cheap to expensive, applied to the reference (seed 1).
#[derive(Clone, Debug)]
pub struct Knob {
    /// Name (legend, CSV).
    pub name: &'static str,
    /// The fixed-topology relaxations of the shear and barrier protocols.
    pub relaxations: Vec<Integrator>,
}

/// The knobs of a study preset.
pub fn knobs(preset: Preset) -> Vec<Knob> {
    match preset {
        Preset::Smoke => vec![
            Knob {
                name: "Euler relaxation time",
                relaxations: [1.0, 2.0, 5.0, 10.0, 20.0].map(|t| euler(1e-3, t)).to_vec(),
            },
            Knob { name: "FIRE tolerance", relaxations: [1e-2, 1e-4, 1e-6, 1e-8].map(fire).to_vec() },
        ],
        Preset::Quick | Preset::Converged | Preset::Paper => vec![
            Knob {
                name: "Euler relaxation time",
                relaxations: [10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0].map(|t| euler(1e-3, t)).to_vec(),
            },
            Knob {
                name: "Euler Δt (t = 20)",
                relaxations: [4e-3, 2e-3, 5e-4, 1e-4].map(|dt| euler(dt, 20.0)).to_vec(),
            },
            Knob { name: "FIRE tolerance", relaxations: [1e-2, 1e-4, 1e-6, 1e-8].map(fire).to_vec() },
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

fn with_seed(p: &MechanicsProtocol, seed: u64) -> MechanicsProtocol {
    MechanicsProtocol { seed, ..p.clone() }
}

fn with_relax(p: &MechanicsProtocol, relax: Integrator) -> MechanicsProtocol {
    MechanicsProtocol { relax, ..p.clone() }
}

/// The runs of one protocol over the given seeds: per study scene and seed, shear then barrier.
fn protocol_scenes(preset: Preset, p: &MechanicsProtocol, seeds: &[u64]) -> Vec<Scene> {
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

/// Every protocol of the study with the seeds it runs at, in a stable order: the reference, the
/// knob points, the presets.
pub fn protocols(preset: Preset) -> Vec<(MechanicsProtocol, Vec<u64>)> {
    let r = reference(preset);
    let mut out = vec![(r.clone(), seeds(preset))];
    for k in knobs(preset) {
        for &i in &k.relaxations {
            out.push((with_relax(&r, i), vec![1]));
        }
    }
    for (_, p) in preset_protocols(preset) {
        out.push((p, seeds(preset)));
    }
    out
}

fn scenes(preset: Preset) -> Vec<Scene> {
    protocols(preset).iter().flat_map(|(p, s)| protocol_scenes(preset, p, s)).collect()
}

/// The mechanics cost study.
pub const FIGURE: FigureDef = FigureDef {
    id: "cost_mechanics",
    about:
        "What accuracy costs in time, mechanics: error of G, G_p, G_v and mean δw vs wall time, Pareto front, presets",
    scenes,
    render,
    timed: true,
};

/// The observables: name, label.
pub const OBSERVABLES: [(&str, &str); 4] =
    [("G", "G/w₀"), ("G_p", "perimeter part G_p/w₀"), ("G_v", "volume part G_v/w₀"), ("dw", "mean δw/w₀")];

fn term(sh: &ShearResult, c: Component) -> Result<usize> {
    sh.term_index(c).with_context(|| format!("no {} term", c.name()))
}

fn observe(shear: &RunResult, barrier: &RunResult) -> Result<[f64; 4]> {
    let u = w0(1.5);
    let sh = shear_of(shear)?;
    let (p, v) = (term(sh, Component::Perimeter)?, term(sh, Component::Volume)?);
    let (dw, _) = barrier_stats(barrier_of(barrier)?, None);
    Ok([sh.fit.g / u, sh.term_fits[p].g / u, sh.term_fits[v].g / u, dw / u])
}

/// A protocol's measured values: `[scene][observable][seed]`, its cost per scene and the largest
/// force left by its relaxations.
#[derive(Clone, Debug)]
pub struct Measured {
    /// `[scene][observable][seed]`.
    pub values: Vec<[Vec<f64>; 4]>,
    /// Mean wall seconds per scene (disorder, preparation, shear, barrier).
    pub wall_seconds: f64,
    /// Largest max |F| left by any fixed-topology relaxation of the shear and barrier runs.
    pub residual: f64,
}

fn result<'a>(inputs: &'a Inputs, s: &Scene) -> Result<&'a RunResult> {
    let i = inputs.scenes.iter().position(|x| x == s).context("a study scene is missing")?;
    Ok(&inputs.results[i])
}

fn measure(inputs: &Inputs, p: &MechanicsProtocol, seeds: &[u64]) -> Result<Measured> {
    let preset = inputs.preset;
    let scenes = protocol_scenes(preset, p, seeds);
    let mut values: Vec<[Vec<f64>; 4]> = Vec::new();
    let mut residual: f64 = 0.0;
    for chunk in scenes.chunks(2 * seeds.len()) {
        let mut v: [Vec<f64>; 4] = Default::default();
        for pair in chunk.chunks(2) {
            let (sh, ba) = (result(inputs, &pair[0])?, result(inputs, &pair[1])?);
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
        wall += inputs.cache.cost_seconds(&pair[0]).context("a study run without a recorded wall time")?;
        wall += inputs.cache.wall_seconds(&pair[1]).context("a study run without a recorded wall time")?;
    }
    Ok(Measured { values, wall_seconds: wall / (scenes.len() / 2) as f64, residual })
}

/// One point of the study: a protocol's error per observable against the reference.
#[derive(Clone, Debug)]
pub struct Point {
    /// Knob name, or the preset's name.
    pub knob: String,
    /// The protocol's fixed-topology relaxation.
    pub relax: Integrator,
    /// Wall seconds per scene.
    pub wall_seconds: f64,
    /// Per observable: RMS over scenes of the mean over seeds of the difference from the
    /// reference.
    pub error: [f64; 4],
    /// Per observable: RMS over scenes of the standard error of the seed-paired differences
    /// (zero for knob points, which share the reference's tissue).
    pub noise: [f64; 4],
    /// See [`Measured::residual`].
    pub residual: f64,
}

fn point(knob: &str, relax: Integrator, m: &Measured, reference: &Measured) -> Point {
    let mut error = [0.0; 4];
    let mut noise = [0.0; 4];
    for k in 0..4 {
        (error[k], noise[k]) = super::cost::paired_error(
            m.values.iter().zip(&reference.values).map(|(a, b)| (a[k].as_slice(), b[k].as_slice())),
        );
    }
    Point { knob: knob.into(), relax, wall_seconds: m.wall_seconds, error, noise, residual: m.residual }
}

/// A label of a relaxation for legends and the CSV.
pub fn relax_label(i: &Integrator) -> String {
    match *i {
        Integrator::Euler { dt, time } => format!("Euler dt={dt:e} t={time}"),
        Integrator::Fire { ftol, .. } => format!("FIRE ftol={ftol:e}"),
    }
}

/// Every point of the study: knob points against the reference's seed 1, presets against the
/// reference over all seeds. Also returns the reference's measurement.
pub fn points(inputs: &Inputs) -> Result<(Vec<Point>, Measured)> {
    let preset = inputs.preset;
    let r = reference(preset);
    let reference_all = measure(inputs, &r, &seeds(preset))?;
    let reference_one = measure(inputs, &r, &[1])?;
    let mut out = Vec::new();
    for k in knobs(preset) {
        for &i in &k.relaxations {
            out.push(point(k.name, i, &measure(inputs, &with_relax(&r, i), &[1])?, &reference_one));
        }
    }
    for (name, p) in preset_protocols(preset) {
        out.push(point(name, p.relax, &measure(inputs, &p, &seeds(preset))?, &reference_all));
    }
    Ok((out, reference_all))
}

const KNOB_COLORS: [RGBColor; 3] = [RGBColor(200, 60, 40), RGBColor(40, 90, 200), RGBColor(60, 150, 70)];

fn render(inputs: &Inputs) -> Result<Rendered> {
    use std::fmt::Write as _;
    let preset = inputs.preset;
    let (points, refm) = points(inputs)?;
    let mut csv = String::from("knob,relaxation,wall_seconds,max_residual_force");
    for (name, _) in OBSERVABLES {
        write!(csv, ",err_{name},noise_{name}")?;
    }
    csv.push('\n');
    for p in &points {
        write!(csv, "{},{},{},{}", p.knob, relax_label(&p.relax), p.wall_seconds, p.residual)?;
        for k in 0..4 {
            write!(csv, ",{},{}", p.error[k], p.noise[k])?;
        }
        csv.push('\n');
    }
    writeln!(
        csv,
        "reference,{},{},{},,,,,,,,",
        relax_label(&reference(preset).relax),
        refm.wall_seconds,
        refm.residual
    )?;
    let mut references = String::from("scene,seed");
    for (name, _) in OBSERVABLES {
        write!(references, ",reference_{name}")?;
    }
    references.push('\n');
    for ((name, _), v) in study_scenes(preset).iter().zip(&refm.values) {
        for (i, s) in seeds(preset).iter().enumerate() {
            write!(references, "{name},{s}")?;
            for x in v {
                write!(references, ",{}", x[i])?;
            }
            references.push('\n');
        }
    }

    // Δw_p(ξ) and Δw_v(ξ) at the largest q_a0, seed 1: the reference, and on its tissue quick's
    // relaxation, the paper's relaxation time and a loose FIRE tolerance (those of them the
    // study preset has).
    let (qname, q) = *study_scenes(preset).last().context("no study scene")?;
    let r = reference(preset);
    let mut shown: Vec<(String, Integrator, RGBColor)> = vec![("reference".into(), r.relax, BLACK)];
    let wanted = [euler(1e-3, 50.0), euler(1e-3, 1000.0), fire(1e-4)];
    let all: Vec<Integrator> = knobs(preset).into_iter().flat_map(|k| k.relaxations).collect();
    for (i, w) in wanted.iter().enumerate() {
        if all.contains(w) {
            shown.push((relax_label(w), *w, KNOB_COLORS[i % KNOB_COLORS.len()]));
        }
    }
    let mut terms = String::from("scene,relaxation,term,xi,dw_over_w0\n");
    let u = w0(1.5);
    let mut term_curves: [Vec<Curve>; 2] = Default::default();
    for (label, relax, color) in &shown {
        let scene = MechanicsSweep::DISORDERED.shear_with(&with_relax(&r, *relax), q);
        let sh = shear_of(result(inputs, &scene)?)?;
        for (slot, c) in [Component::Perimeter, Component::Volume].into_iter().enumerate() {
            let (t, name) = (term(sh, c)?, c.name());
            let pts: Vec<(f64, f64)> = sh.points.iter().map(|p| (p.xi, p.dw_terms[t] / u)).collect();
            for (x, y) in &pts {
                writeln!(terms, "{qname},{},{name},{x},{y}", relax_label(relax))?;
            }
            term_curves[slot].push(Curve { label: label.clone(), color: *color, points: pts, style: Style::Line });
        }
    }

    let log = |x: f64| x.max(1e-300).log10();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1500, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let areas = root.split_evenly((2, 3));
        let x_range = log_span(points.iter().map(|p| log(p.wall_seconds)), 0.2, (-2.0, 2.0));
        for (k, (name, label)) in OBSERVABLES.iter().enumerate() {
            // The reference's own size of the observable (RMS over scenes, seed mean): where an
            // error is above it, the observable is not resolved.
            let size =
                (refm.values.iter().map(|v| (v[k].iter().sum::<f64>() / v[k].len() as f64).powi(2)).sum::<f64>()
                    / refm.values.len().max(1) as f64)
                    .sqrt();
            let y_range = log_span(
                points.iter().map(|p| log(p.error[k])).chain([log(size)]).filter(|y| *y > -299.0),
                0.3,
                (-1.0, 0.0),
            );
            let mut curves = Vec::new();
            for (i, kn) in knobs(preset).iter().enumerate() {
                let pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.knob == kn.name)
                    .map(|p| (log(p.wall_seconds), log(p.error[k])))
                    .filter(|p| p.1 > -299.0)
                    .collect();
                curves.push(Curve {
                    label: if k == 0 { kn.name.to_string() } else { String::new() },
                    color: KNOB_COLORS[i % KNOB_COLORS.len()],
                    points: pts,
                    style: Style::Line,
                });
            }
            if size > 0.0 {
                curves.push(Curve {
                    label: if k == 1 { "|reference value|".into() } else { String::new() },
                    color: RGBColor(150, 150, 150),
                    points: vec![(x_range.0, log(size)), (x_range.1, log(size))],
                    style: Style::Dashed,
                });
            }
            let noise: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.noise[k] > 0.0)
                .map(|p| (log(p.wall_seconds), log(2.0 * p.noise[k])))
                .collect();
            curves.push(Curve {
                label: if k == 1 && !noise.is_empty() { "2 × seed noise of a preset".into() } else { String::new() },
                color: RGBColor(180, 180, 180),
                points: noise,
                style: Style::Points,
            });
            let all: Vec<(f64, f64)> = points.iter().map(|p| (p.wall_seconds, p.error[k])).collect();
            curves.push(front_curve(&all, k == 0));
            for (pname, _) in preset_protocols(preset) {
                if let Some(p) = points.iter().find(|p| p.knob == pname) {
                    curves.push(preset_curve(pname, p.wall_seconds, p.error[k], k == 0));
                }
            }
            let title = format!("{}   error of {label} ({} study)", (b'a' + k as u8) as char, preset.name());
            let axes = Axes {
                title: &title,
                x_desc: "log₁₀ wall time per scene [s]",
                y_desc: &format!("log₁₀ |Δ {name}|"),
                x_range,
                y_range,
                reference_lines: false,
                legend: SeriesLabelPosition::LowerLeft,
                log_y: false,
            };
            xy_panel(&areas[k], &axes, &curves).map_err(plot_error)?;
        }
        for (slot, name) in [Component::Perimeter, Component::Volume].map(Component::name).iter().enumerate() {
            let curves = &term_curves[slot];
            let ys: Vec<f64> = curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).collect();
            let (lo, hi) = (
                ys.iter().copied().fold(f64::INFINITY, f64::min),
                ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            let pad = 0.05 * (hi - lo).max(1e-12);
            let title = format!("{}   Δw of the {name} term, qₐ⁰ = {q}, seed 1", (b'e' + slot as u8) as char);
            let axes = Axes {
                title: &title,
                x_desc: "ξ",
                y_desc: "Δw/w₀",
                x_range: (0.965, 1.035),
                y_range: (lo - pad, hi + pad),
                reference_lines: false,
                legend: SeriesLabelPosition::UpperMiddle,
                log_y: false,
            };
            xy_panel(&areas[4 + slot], &axes, curves).map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(Rendered::tables(svg, [("", csv), ("reference", references), ("terms", terms)]))
}

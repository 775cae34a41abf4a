//! The figure `cost_mechanics`: error against wall time of G, G_p, G_v and the mean barrier per
//! relaxation knob of the mechanics cost study ([`crate::studies::cost_mechanics`],
//! docs/cost-study.md), with the presets.

use super::cost::{front_curve, log_span, preset_curve, CostPanel, PerObservable};
use super::print::{Mark, Series};
use super::{FigureDef, Rendered};
use crate::scene::Integrator;
use crate::studies::cost_mechanics::*;
use crate::studies::mech::{shear_of, MechanicsSweep};
use crate::studies::{study_seeds, RunSet};
use crate::table::to_csv;
use crate::terms::Component;
use crate::units::w0;
use anyhow::{Context, Result};
use plotters::prelude::*;
use serde::Serialize;

/// The mechanics cost study.
pub const FIGURE: FigureDef = FigureDef {
    id: "cost_mechanics",
    about:
        "What accuracy costs in time, mechanics: error of G, G_p, G_v and mean δw vs wall time, Pareto front, presets",
    parts,
    render,
    timed: true,
    adaptive: None,
};

const KNOB_COLORS: [RGBColor; 3] = [RGBColor(200, 60, 40), RGBColor(40, 90, 200), RGBColor(60, 150, 70)];

/// The relaxations of panels e, f: colours apart from the knobs' of a–d, which share the legend.
const TERM_COLORS: [RGBColor; 3] = [RGBColor(130, 70, 170), RGBColor(225, 140, 20), RGBColor(120, 90, 60)];

/// A row of `cost_mechanics.csv`: one study point (errors and noise per observable), or the
/// reference with its wall time (docs/data.md).
#[derive(Serialize)]
struct CostRow {
    knob: String,
    relaxation: String,
    wall_seconds: f64,
    max_residual_force: f64,
    #[serde(flatten)]
    errors: PerObservable<4, 2>,
}

/// The header's row (a table's header comes from `Default` when it has no rows).
impl Default for CostRow {
    fn default() -> Self {
        Self {
            knob: String::new(),
            relaxation: String::new(),
            wall_seconds: 0.0,
            max_residual_force: 0.0,
            errors: PerObservable::err_noise(OBSERVABLES, None),
        }
    }
}

/// A row of `cost_mechanics_reference.csv`: the reference's observables on one scene and seed.
#[derive(Serialize)]
struct ReferenceRow {
    scene: &'static str,
    seed: u64,
    #[serde(flatten)]
    values: PerObservable<4, 1>,
}

impl Default for ReferenceRow {
    fn default() -> Self {
        Self { scene: "", seed: 0, values: PerObservable { names: OBSERVABLES, prefixes: ["reference"], values: None } }
    }
}

/// The cost table (one row per study point, then the reference) and the reference's values per
/// scene and seed.
fn tables(preset: crate::studies::Preset, points: &[Point], refm: &Measured) -> (Vec<CostRow>, Vec<ReferenceRow>) {
    let mut cost: Vec<CostRow> = points
        .iter()
        .map(|p| CostRow {
            knob: p.knob.clone(),
            relaxation: relax_label(&p.protocol.relax),
            wall_seconds: p.wall_seconds,
            max_residual_force: p.diagnostics.0,
            errors: PerObservable::err_noise(OBSERVABLES, Some([p.error, p.noise])),
        })
        .collect();
    cost.push(CostRow {
        knob: "reference".into(),
        relaxation: relax_label(&reference(preset).relax),
        wall_seconds: refm.wall_seconds,
        max_residual_force: refm.diagnostics.0,
        errors: PerObservable::err_noise(OBSERVABLES, None),
    });
    let mut references = Vec::new();
    for ((scene, _), v) in study_scenes(preset).into_iter().zip(&refm.values) {
        for (i, &seed) in study_seeds(preset).iter().enumerate() {
            let at_seed: [f64; 4] = std::array::from_fn(|k| v[k][i]);
            references.push(ReferenceRow {
                scene,
                seed,
                values: PerObservable { names: OBSERVABLES, prefixes: ["reference"], values: Some([at_seed]) },
            });
        }
    }
    (cost, references)
}

/// A row of `cost_mechanics_terms.csv`: one strain's perimeter or volume part of Δw under one
/// relaxation.
#[derive(Default, Serialize)]
struct TermRow {
    scene: String,
    relaxation: String,
    term: &'static str,
    xi: f64,
    dw_over_w0: f64,
}

/// The label of panels e, f's shear runs.
const TERMS_PART: &str = "terms: shear at the largest q_a0, seed 1";

/// Panels e, f's relaxations (legend label, integrator, colour): the reference, and on its tissue
/// quick's relaxation, the paper's relaxation time and a loose FIRE tolerance (those of them the
/// study preset has).
fn shown(preset: crate::studies::Preset) -> Vec<(String, Integrator, RGBColor)> {
    let mut shown: Vec<(String, Integrator, RGBColor)> = vec![("reference".into(), reference(preset).relax, BLACK)];
    let wanted = [euler(1e-3, 50.0), euler(1e-3, 1000.0), fire(1e-4)];
    let all: Vec<Integrator> = knobs(preset).into_iter().flat_map(|k| k.points.into_iter().map(|p| p.relax)).collect();
    for (i, w) in wanted.iter().enumerate() {
        if all.contains(w) {
            shown.push((relax_label(w), *w, TERM_COLORS[i % TERM_COLORS.len()]));
        }
    }
    shown
}

/// The study's runs, and panels e, f's shear runs ([`TERMS_PART`]: at the largest q_a0 on seed 1
/// by each of [`shown`]'s relaxations, runs the study has already).
fn parts(preset: crate::studies::Preset) -> crate::studies::Parts {
    let r = reference(preset);
    let q = study_scenes(preset).last().map_or(f64::NAN, |&(_, q)| q);
    let terms = shown(preset)
        .iter()
        .map(|(_, relax, _)| MechanicsSweep::DISORDERED.shear_with(&with_relax(&r, *relax), q))
        .collect();
    crate::studies::cost_mechanics::parts(preset).part(TERMS_PART, terms)
}

/// Δw_p(ξ) and Δw_v(ξ) of scene `qname` for panels e and f, with their table.
fn term_series(inputs: &RunSet, qname: &str) -> Result<(Vec<TermRow>, [Vec<Series>; 2])> {
    let shown = shown(inputs.preset);
    let (_, runs) = inputs.part(TERMS_PART)?;
    let mut terms = Vec::new();
    let u = w0(1.5);
    let mut term_curves: [Vec<Series>; 2] = Default::default();
    for ((label, relax, color), run) in shown.iter().zip(runs) {
        let sh = shear_of(run)?;
        for (slot, c) in [Component::Perimeter, Component::Volume].into_iter().enumerate() {
            let (t, name) = (term(sh, c)?, c.name());
            let first = terms.len();
            terms.extend(sh.points.iter().map(|p| TermRow {
                scene: qname.to_string(),
                relaxation: relax_label(relax),
                term: name,
                xi: p.xi,
                dw_over_w0: p.dw_terms[t] / u,
            }));
            let pts: Vec<(f64, f64)> = terms[first..].iter().map(|r| (r.xi, r.dw_over_w0)).collect();
            // The reference in large open marks, so that the relaxations that lie on it show.
            let mark = if *color == BLACK { Mark::LineHollow } else { Mark::Line };
            term_curves[slot].push(Series::new(label.clone(), *color, mark, pts));
        }
    }

    Ok((terms, term_curves))
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let (points, refm) = points(inputs)?;
    let (csv, references) = tables(preset, &points, &refm);
    let (qname, q) = *study_scenes(preset).last().context("no study scene")?;
    let (terms, mut term_curves) = term_series(inputs, qname)?;
    let log = |x: f64| x.max(1e-300).log10();
    let mut panels: Vec<CostPanel> = Vec::new();
    {
        let x_range = log_span(points.iter().map(|p| log(p.wall_seconds)), 0.2, (-2.0, 2.0));
        for (k, (_, label)) in OBSERVABLES.iter().enumerate() {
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
                curves.push(Series::new(
                    if k == 0 { kn.name.to_string() } else { String::new() },
                    KNOB_COLORS[i % KNOB_COLORS.len()],
                    Mark::Line,
                    pts,
                ));
            }
            if size > 0.0 {
                curves.push(Series::new(
                    if k == 1 { "|reference value|".into() } else { String::new() },
                    RGBColor(150, 150, 150),
                    Mark::DashedRule,
                    vec![(x_range.0, log(size)), (x_range.1, log(size))],
                ));
            }
            let noise: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.noise[k] > 0.0)
                .map(|p| (log(p.wall_seconds), log(2.0 * p.noise[k])))
                .collect();
            curves.push(Series::new(
                if k == 1 && !noise.is_empty() { "2 × seed noise of a preset".into() } else { String::new() },
                RGBColor(180, 180, 180),
                Mark::Points,
                noise,
            ));
            let all: Vec<(f64, f64)> = points.iter().map(|p| (p.wall_seconds, p.error[k])).collect();
            curves.push(front_curve(&all, k == 0));
            for (pname, _) in preset_protocols(preset) {
                if let Some(p) = points.iter().find(|p| p.knob == pname) {
                    curves.push(preset_curve(pname, p.wall_seconds, p.error[k], k == 0));
                }
            }
            panels.push((
                label.to_string(),
                "log_{10} wall time [s]".into(),
                "log_{10} |error|".into(),
                x_range,
                y_range,
                curves,
            ));
        }
        for (slot, name) in [Component::Perimeter, Component::Volume].map(Component::name).iter().enumerate() {
            let curves = std::mem::take(&mut term_curves[slot]);
            let ys: Vec<f64> = curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).collect();
            let (lo, hi) = (
                ys.iter().copied().fold(f64::INFINITY, f64::min),
                ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            let pad = 0.05 * (hi - lo).max(1e-12);
            let title = format!("{name} term, q_a^0 = {q}, seed 1");
            let y = format!("Δw_{}/w_0", if slot == 0 { "p" } else { "v" });
            panels.push((title, "elongation ξ".into(), y, (0.965, 1.035), (lo - pad, hi + pad), curves));
        }
    }
    let note = format!(
        "a–d: errors of the {} study against its reference, over its seeds, against the wall time per scene; \
         e, f: the per-term energy change of the shear",
        preset.name()
    );
    let svg = super::cost::draw(&panels, 4.4, (2, 3), &note)?;
    Ok(Rendered::tables(svg, [("", to_csv(&csv)?), ("reference", to_csv(&references)?), ("terms", to_csv(&terms)?)]))
}

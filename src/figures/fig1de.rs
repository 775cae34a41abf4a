//! Fig. 1 d, e: mean cell-shape index of the apical and basal sides vs the apical target shape
//! index, for a disordered (d) and an ordered (e) initial tissue; shaded: standard deviation over
//! cells; dashed at 3.72, dotted at 3.81; thick black q = q_a0 (SPEC §6).
//!
//! Protocol (SPEC §5, shape relaxation): the initial tissue of SPEC §4 (σ = 0.35 disordered,
//! σ = 0.05 ordered), k_p = 10, k_V = 100, h0 = 1.5, Euler Δt = 10⁻³ with T1s on; the small-angle
//! term is on for the disordered tissue and off for the ordered one.
//!
//! | preset | tissue | disorder t | relaxation t | q_a0 grid |
//! | --- | --- | --- | --- | --- |
//! | `paper` | 32 × 32 | 1000 | 1000 | 1.5–4.0 step 0.1, 3.72, 3.81, 3.95 (29) |
//! | `quick` | 12 × 12 | 100 | 100 | 1.5–4.0 step 0.25, 3.72, 3.81, 3.95 (14) |
//! | `smoke` | 12 × 12 | 10 | 5 | 3.0, 3.5, 3.81, 3.95 |
//!
//! What `quick` trades (a smaller, less disordered-in-time tissue; relaxation t = 100 instead of
//! 1000) is not yet measured against `paper`: that is the cost study's job.

use super::plot::{shape_index_panel, Band, APICAL, BASAL};
use super::{FigureDef, Preset};
use crate::dynamics::T1Settings;
use crate::protocols::DisorderSpec;
use crate::scene::{AngleSpec, Integrator, ModelSpec, RunResult, Scene, Stage, TissueSource};
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::fmt::Write;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1de",
    about: "Fig. 1 d, e: mean ± sd of q_a, q_b vs q_a0, disordered (d) and ordered (e)",
    scenes,
    render,
};

fn grid(preset: Preset) -> Vec<f64> {
    let mut q: Vec<f64> = match preset {
        Preset::Paper => (0..=25).map(|k| 1.5 + 0.1 * k as f64).collect(),
        Preset::Quick => (0..=10).map(|k| 1.5 + 0.25 * k as f64).collect(),
        Preset::Smoke => vec![3.0, 3.5],
    };
    q.extend([3.72, 3.81, 3.95]);
    // Round to the grid's printed precision so that keys do not depend on float accumulation.
    let mut q: Vec<f64> = q.into_iter().map(|x| (x * 100.0).round() / 100.0).collect();
    q.sort_by(f64::total_cmp);
    q.dedup();
    q
}

/// `(label, disorder spec, small-angle term)` of the two panels.
fn tissues(preset: Preset) -> [(&'static str, DisorderSpec, bool); 2] {
    let (n, t) = match preset {
        Preset::Paper => (32, 1000.0),
        Preset::Quick => (12, 100.0),
        Preset::Smoke => (12, 10.0),
    };
    let disordered = DisorderSpec { time: t, ..DisorderSpec::paper(n, n, 1) };
    let ordered = DisorderSpec { sigma: 0.05, ..disordered };
    [("disordered", disordered, true), ("ordered", ordered, false)]
}

fn relaxation_time(preset: Preset) -> f64 {
    match preset {
        Preset::Paper => 1000.0,
        Preset::Quick => 100.0,
        Preset::Smoke => 5.0,
    }
}

fn scenes(preset: Preset) -> Vec<Scene> {
    let mut out = Vec::new();
    for (_, spec, angle) in tissues(preset) {
        for &qa0 in &grid(preset) {
            out.push(Scene {
                seed: 1,
                tissue: TissueSource::Disorder(spec),
                rescale_h0: None,
                model: ModelSpec {
                    kp: 10.0,
                    kv: 100.0,
                    qa0,
                    small_angle: angle.then_some(AngleSpec { k_alpha: 1.0, alpha0: 0.05 }),
                    ape_2d: false,
                },
                stages: vec![Stage {
                    integrator: Integrator::Euler { dt: 1e-3, time: relaxation_time(preset) },
                    t1: Some(T1Settings::default()),
                    resolve_four_fold: false,
                    halvings: 2,
                }],
            });
        }
    }
    out
}

fn render(preset: Preset, scenes: &[Scene], results: &[RunResult]) -> Result<(String, String)> {
    let n = grid(preset).len();
    let mut csv = String::from("tissue,qa0,qa_mean,qa_sd,qb_mean,qb_sd,rho,energy,t1s,self_overlapping\n");
    let mut panels = Vec::new();
    for (i, (label, _, _)) in tissues(preset).iter().enumerate() {
        let part = i * n..(i + 1) * n;
        let (mut apical, mut basal) = (Vec::new(), Vec::new());
        for (s, r) in scenes[part.clone()].iter().zip(&results[part]) {
            let q = s.model.qa0;
            apical.push((q, r.shape.qa.mean, r.shape.qa.sd));
            basal.push((q, r.shape.qb.mean, r.shape.qb.sd));
            writeln!(
                csv,
                "{label},{q},{},{},{},{},{},{},{},{}",
                r.shape.qa.mean,
                r.shape.qa.sd,
                r.shape.qb.mean,
                r.shape.qb.sd,
                r.shape.rho,
                r.energy,
                r.t1_count,
                r.self_overlapping
            )?;
        }
        panels.push((*label, apical, basal));
    }
    let all = panels.iter().flat_map(|(_, a, b)| a.iter().chain(b)).flat_map(|&(_, m, s)| [m - s, m + s]);
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let y = ((lo - 0.05).min(3.6), (hi + 0.05).max(4.0));
    let x = (grid(preset)[0] - 0.1, grid(preset)[n - 1] + 0.1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let areas = root.split_evenly((1, 2));
        for ((area, (label, apical, basal)), letter) in areas.iter().zip(panels).zip(["d", "e"]) {
            let bands = [
                Band { label: "apical qₐ", color: APICAL, points: apical },
                Band { label: "basal q_b", color: BASAL, points: basal },
            ];
            shape_index_panel(area, &format!("{letter}   {label} ({preset:?} preset)"), x, y, &bands)
                .map_err(|e| anyhow!("{e}"))?;
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    Ok((svg, csv))
}

//! Extension figure (not a panel of the paper): the paper's verbatim mechanics protocol (every
//! fixed-topology relaxation by explicit Euler at Δt = 10⁻⁴ for t = 1000) against the suite's FIRE
//! with held edges (to max|F| ≤ 10⁻⁶), on the same prepared tissue (the paper's preparation:
//! Euler Δt = 10⁻⁴, t = 1000 with T1s, then the same at fixed topology) at q_a0 = 3.95, h0 = 1.5:
//! the pure shear at all 13 strains and the T1 barriers of 8 junctions. (a) Δw(ξ) of both with
//! their harmonic fits; (b) each junction's δw. The table compares every observable.
//!
//! | preset | Euler protocol | junctions |
//! | --- | --- | --- |
//! | `converged`, `paper` | Δt = 10⁻⁴, t = 1000 (the paper's, preparation included) | 8 |
//! | `quick` | Δt = 10⁻⁴, t = 100 | 4 |
//! | `smoke` | the smoke protocol (Δt = 10⁻³, t = 2) | 2 |

use super::print::row_figure;
use super::print::{draw_panel, entries, scientific, Mark, Panel, Series, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::dynamics::Integrator;
use crate::studies::mech::{barrier_of, shear_of, MechanicsProtocol, MechanicsSweep};
use crate::studies::presets::FIRE_RELAXATION;
use crate::studies::{Parts, RunSet};
use crate::terms::Component;
use crate::units::{l0, w0};
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "ext_verbatim",
    about: "Extension: the paper's verbatim mechanics protocol (Euler dt = 1e-4, t = 1000) against FIRE with held edges at q_a0 = 3.95, every observable",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The q_a0 of the comparison.
pub const QA0: f64 = 3.95;

/// The Euler protocol of a preset (the module table), seed 1.
pub fn euler_protocol(preset: Preset) -> MechanicsProtocol {
    match preset {
        Preset::Converged | Preset::Paper => MechanicsProtocol { junctions: 8, ..MechanicsProtocol::of(Preset::Paper) },
        Preset::Quick => {
            let e = Integrator::Euler { dt: 1e-4, time: 100.0 };
            MechanicsProtocol {
                junctions: 4,
                t1_stage: e,
                preparation_relax: e,
                relax: e,
                ..MechanicsProtocol::of(Preset::Quick)
            }
        }
        Preset::Smoke => MechanicsProtocol { junctions: 2, ..MechanicsProtocol::of(Preset::Smoke) },
    }
}

/// The same preparation, every protocol relaxation by FIRE with held edges.
pub fn fire_protocol(preset: Preset) -> MechanicsProtocol {
    MechanicsProtocol { relax: FIRE_RELAXATION, ..euler_protocol(preset) }
}

/// Euler's shear and barrier runs, then FIRE's, each a part of its own.
fn parts(preset: Preset) -> Parts {
    let d = MechanicsSweep::DISORDERED;
    let (e, f) = (euler_protocol(preset), fire_protocol(preset));
    Parts::new()
        .part("euler shear", vec![d.shear_with(&e, QA0)])
        .part("euler barrier", vec![d.barrier_with(&e, QA0)])
        .part("fire shear", vec![d.shear_with(&f, QA0)])
        .part("fire barrier", vec![d.barrier_with(&f, QA0)])
}

/// A row of `ext_verbatim.csv`: one observable by both protocols (docs/data.md).
#[derive(Default, Serialize)]
struct Comparison {
    observable: String,
    euler: f64,
    fire: f64,
    difference: f64,
    relative_difference: f64,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let (se, be) = (shear_of(inputs.only("euler shear")?)?, barrier_of(inputs.only("euler barrier")?)?);
    let (sf, bf) = (shear_of(inputs.only("fire shear")?)?, barrier_of(inputs.only("fire barrier")?)?);
    let (u, l) = (w0(1.5), l0(1.5));
    // Relative to FIRE's value; for Δw(ξ), which passes through 0, to FIRE's largest |Δw|.
    let dw_scale = sf.points.iter().map(|p| p.dw.abs()).fold(0.0, f64::max) / u;
    let mut table = Vec::new();
    let mut row = |observable: String, euler: f64, fire: f64| -> Result<()> {
        let scale = if observable.starts_with("dw_over_w0_at_xi") { dw_scale } else { fire.abs() };
        let difference = euler - fire;
        table.push(Comparison { observable, euler, fire, difference, relative_difference: difference / scale });
        Ok(())
    };
    row("G_over_w0".into(), se.fit.g / u, sf.fit.g / u)?;
    row("G_se_over_w0".into(), se.fit.se_g / u, sf.fit.se_g / u)?;
    row("xi0".into(), se.fit.xi0, sf.fit.xi0)?;
    for c in [Component::Lateral, Component::Perimeter, Component::Volume] {
        let (a, b) = (se.term_fit(c), sf.term_fit(c));
        if let (Some(a), Some(b)) = (a, b) {
            row(format!("G_{}_over_w0", c.name()), a.g / u, b.g / u)?;
        }
    }
    for (pe, pf) in se.points.iter().zip(&sf.points) {
        row(format!("dw_over_w0_at_xi_{}", pe.xi), pe.dw / u, pf.dw / u)?;
    }
    let mean = |b: &crate::protocols::mechanics::BarrierResult| crate::studies::mech::barrier_stats(b, None).0;
    row("mean_dw4_over_w0".into(), mean(be) / u, mean(bf) / u)?;
    for (je, jf) in be.junctions.iter().zip(&bf.junctions) {
        anyhow::ensure!(je.junction == jf.junction, "the two protocols sampled other junctions");
        let j = je.junction;
        row(format!("dw4_over_w0_junction_{j}"), je.dw4 / u, jf.dw4 / u)?;
        row(format!("dw_after_over_w0_junction_{j}"), je.dw_after / u, jf.dw_after / u)?;
        row(format!("new_length_over_l0_junction_{j}"), je.new_length / l, jf.new_length / l)?;
        row(format!("length_over_l0_junction_{j}"), je.length / l, jf.length / l)?;
    }
    let fit_curve = |s: &crate::protocols::mechanics::ShearResult| -> Vec<(f64, f64)> {
        let (lo, hi) = (s.points[0].xi, s.points[s.points.len() - 1].xi);
        (0..=60)
            .map(|k| {
                let xi = lo + (hi - lo) * k as f64 / 60.0;
                (xi, (s.fit.g * (xi - s.fit.xi0).powi(2) / 2.0 + s.fit.w_tilde) / u)
            })
            .collect()
    };
    let (euler, fire) = (RGBColor(200, 60, 40), RGBColor(40, 90, 200));
    let euler_label = match euler_protocol(inputs.preset).relax {
        Integrator::Euler { dt, time } => format!("Euler, Δt = {}, t = {time} per relaxation", scientific(dt)),
        Integrator::Fire { .. } => "FIRE".to_string(),
    };
    let a = vec![
        Series::new(euler_label, euler, Mark::Points, se.points.iter().map(|p| (p.xi, p.dw / u)).collect()),
        Series::new(
            "FIRE to max|F| ≤ 10⁻⁶, held edges",
            fire,
            Mark::Hollow,
            sf.points.iter().map(|p| (p.xi, p.dw / u)).collect(),
        ),
        Series::new("harmonic fits", euler, Mark::Rule, fit_curve(se)),
        Series::new("", fire, Mark::DashedRule, fit_curve(sf)),
    ];
    let done = |b: &crate::protocols::mechanics::BarrierResult| -> Vec<(f64, f64)> {
        b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| (j.length / l, j.dw4 / u)).collect()
    };
    let b = vec![Series::new("", euler, Mark::Points, done(be)), Series::new("", fire, Mark::Hollow, done(bf))];
    let range = |v: &[Series], k: usize| {
        let it = v.iter().flat_map(|s| s.points.iter().map(move |p| if k == 0 { p.0 } else { p.1 }));
        let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        let pad = 0.08 * (hi - lo).max(1e-9);
        (lo - pad, hi + pad)
    };
    let legend = entries(&a, &[]);
    let svg = row_figure(TWO_COLUMNS, 2.3, 2, &legend, &[], |panels| {
        let (xa, ya) = (range(&a, 0), range(&a, 1));
        draw_panel(&panels[0], &Panel::new("a", "elongation ξ", "Δw/w_0", xa, ya), &a, &[]).map_err(plot_error)?;
        let (xb, yb) = (range(&b, 0), range(&b, 1));
        draw_panel(
            &panels[1],
            &Panel::new("b", "junction length l/l_0", "T1 barrier δw/w_0", xb, (yb.0.min(0.0), yb.1)),
            &b,
            &[],
        )
        .map_err(plot_error)?;
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}

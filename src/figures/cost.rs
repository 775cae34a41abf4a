//! The figure `cost`: error against wall time per observable of the cost study
//! ([`crate::studies::cost`], docs/cost-study.md), the Pareto front, the presets and the Euler
//! stability limits.

use super::print::{draw_panel, entries, Mark, Panel, Series, Sheet, TWO_COLUMNS};
use super::{plot_error, FigureDef, Rendered};
use crate::analysis::pareto::pareto_front;
use crate::studies::cost::*;
use crate::studies::{study_seeds, RunSet};
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The cost study.
pub const FIGURE: FigureDef = FigureDef {
    id: "cost",
    about: "What accuracy costs in time: error of q_a, q_b, ρ and w per cell vs wall time, Pareto front, presets",
    parts: crate::studies::cost::parts,
    render,
    timed: true,
    adaptive: None,
};

/// A plot range over `values` (log₁₀ numbers), out to whole decades plus `pad`; `fallback` when
/// there is no finite value.
pub(super) fn log_span(values: impl Iterator<Item = f64> + Clone, pad: f64, fallback: (f64, f64)) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min).floor() - pad;
    let hi = values.fold(f64::NEG_INFINITY, f64::max).ceil() + pad;
    if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        fallback
    }
}

/// The Pareto front of `(wall seconds, error)` points as a dashed curve in log₁₀ coordinates.
pub(super) fn front_curve(points: &[(f64, f64)], labelled: bool) -> Series {
    let log = |x: f64| x.max(1e-300).log10();
    Series::new(
        if labelled { "Pareto front".into() } else { String::new() },
        BLACK,
        Mark::DashedRule,
        pareto_front(points).into_iter().map(|(x, y)| (log(x), log(y))).collect(),
    )
}

/// A preset's point (`smoke` or `quick`) in log₁₀ coordinates, in the presets' colours.
pub(super) fn preset_curve(name: &str, wall_seconds: f64, error: f64, labelled: bool) -> Series {
    let log = |x: f64| x.max(1e-300).log10();
    let color = if name == "quick" { RGBColor(220, 0, 120) } else { RGBColor(0, 170, 170) };
    let label = if labelled { format!("{name} preset") } else { String::new() };
    Series::new(label, color, Mark::Points, vec![(log(wall_seconds), log(error))])
}

/// A panel of a cost figure: title, x and y descriptions, x and y ranges, series.
pub(super) type CostPanel = (String, String, String, (f64, f64), (f64, f64), Vec<Series>);

const KNOB_COLORS: [RGBColor; 7] = [
    RGBColor(200, 60, 40),
    RGBColor(40, 90, 200),
    RGBColor(120, 170, 230),
    RGBColor(60, 150, 70),
    RGBColor(150, 80, 170),
    RGBColor(230, 150, 30),
    RGBColor(90, 90, 90),
];

/// Columns named after a study's observables, `PREFIX_NAME` for each prefix in turn per
/// observable (`err_q_a,noise_q_a,…`); empty cells without values.
pub(super) struct PerObservable<const N: usize, const K: usize> {
    /// The observables' (name, label).
    pub names: [(&'static str, &'static str); N],
    /// The column prefixes.
    pub prefixes: [&'static str; K],
    /// Per prefix, the observables' values.
    pub values: Option<[[f64; N]; K]>,
}

impl<const N: usize> PerObservable<N, 2> {
    /// A study point's error and noise columns (`err_NAME`, `noise_NAME`), empty without values.
    pub fn err_noise(names: [(&'static str, &'static str); N], values: Option<[[f64; N]; 2]>) -> Self {
        Self { names, prefixes: ["err", "noise"], values }
    }
}

impl<const N: usize, const K: usize> Serialize for PerObservable<N, K> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = ser.serialize_map(Some(N * K))?;
        for (i, (name, _)) in self.names.iter().enumerate() {
            for (k, prefix) in self.prefixes.iter().enumerate() {
                map.serialize_entry(&format!("{prefix}_{name}"), &self.values.map(|v| v[k][i]))?;
            }
        }
        map.end()
    }
}

/// A row of `cost.csv`: one study point (errors and noise per observable), or a knob's
/// reference with its wall time (docs/data.md).
#[derive(Serialize)]
struct CostRow {
    knob: String,
    protocol: String,
    against_study_reference: Option<bool>,
    wall_seconds: f64,
    halved_runs: Option<usize>,
    fire_residual: Option<f64>,
    #[serde(flatten)]
    errors: PerObservable<N_OBSERVABLES, 2>,
}

/// The header's row (a table's header comes from `Default` when it has no rows).
impl Default for CostRow {
    fn default() -> Self {
        Self {
            knob: String::new(),
            protocol: String::new(),
            against_study_reference: None,
            wall_seconds: 0.0,
            halved_runs: None,
            fire_residual: None,
            errors: PerObservable::err_noise(OBSERVABLES, None),
        }
    }
}

/// The cost table: one row per study point, then each knob's reference with its wall time.
fn cost_table(inputs: &RunSet, points: &[Point]) -> Result<Vec<CostRow>> {
    let preset = inputs.preset;
    let mut rows: Vec<CostRow> = points
        .iter()
        .map(|p| CostRow {
            knob: p.knob.clone(),
            protocol: p.protocol.label(),
            against_study_reference: Some(p.against_study_reference),
            wall_seconds: p.wall_seconds,
            halved_runs: Some(p.diagnostics.halved),
            fire_residual: p.diagnostics.fire_residual,
            errors: PerObservable::err_noise(OBSERVABLES, Some([p.error, p.noise])),
        })
        .collect();
    for k in knobs(preset) {
        rows.push(CostRow {
            knob: format!("reference of {}", k.name),
            protocol: k.reference.label(),
            against_study_reference: None,
            wall_seconds: measure(inputs, &k.reference, &study_seeds(inputs.preset))?.wall_seconds,
            halved_runs: None,
            fire_residual: None,
            errors: PerObservable::err_noise(OBSERVABLES, None),
        });
    }
    Ok(rows)
}

/// A row of `cost_stability.csv`: one study scene's measured Euler limit beside `2/λ_max`.
#[derive(Default, Serialize)]
struct StabilityRow {
    scene: &'static str,
    euler_dt_stable: f64,
    euler_dt_unstable: f64,
    lambda_max: f64,
    two_over_lambda_max: f64,
    lambda_max_without_angle_term: Option<f64>,
    shortest_edge: f64,
    lanczos_steps: usize,
}

/// The Euler stability table: per study scene the measured limit beside `2/λ_max`.
fn stability_table(limits: &[(&'static str, crate::analysis::stability::StabilityLimit)]) -> Vec<StabilityRow> {
    limits
        .iter()
        .map(|(scene, l)| StabilityRow {
            scene,
            euler_dt_stable: l.measured,
            euler_dt_unstable: l.unstable,
            lambda_max: l.lambda_max,
            two_over_lambda_max: 2.0 / l.lambda_max,
            lambda_max_without_angle_term: l.lambda_max_smooth,
            shortest_edge: l.shortest_edge,
            lanczos_steps: l.lanczos_steps,
        })
        .collect()
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let preset = inputs.preset;
    let points = points(inputs)?;
    let limits = stability_limits(inputs)?;
    let csv = cost_table(inputs, &points)?;
    let stability = stability_table(&limits);
    let log = |x: f64| x.max(1e-300).log10();
    let mut panels: Vec<CostPanel> = Vec::new();
    {
        let knob_names: Vec<&str> = knobs(preset).iter().map(|k| k.name).collect();
        let x_range = log_span(points.iter().map(|p| log(p.wall_seconds)), 0.2, (-2.0, 2.0));
        for (k, (_, label)) in OBSERVABLES.iter().enumerate() {
            // An observable no knob changes (ρ at fixed topology) has no finite log error.
            let y_range = log_span(points.iter().map(|p| log(p.error[k])).filter(|y| *y > -299.0), 0.3, (-1.0, 0.0));
            let mut curves = Vec::new();
            for (i, kn) in knob_names.iter().enumerate() {
                let pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.knob == *kn && p.error[k] > 0.0)
                    .map(|p| (log(p.wall_seconds), log(p.error[k])))
                    .collect();
                curves.push(Series::new(
                    if k == 0 { kn.to_string() } else { String::new() },
                    KNOB_COLORS[i % KNOB_COLORS.len()],
                    Mark::Line,
                    pts,
                ));
            }
            let noise: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.noise[k] > 0.0)
                .map(|p| (log(p.wall_seconds), log(2.0 * p.noise[k])))
                .collect();
            curves.push(Series::new(
                if k == 0 { "2 × noise of the point".into() } else { String::new() },
                RGBColor(180, 180, 180),
                Mark::Points,
                noise,
            ));
            let all: Vec<(f64, f64)> =
                points.iter().filter(|p| p.against_study_reference).map(|p| (p.wall_seconds, p.error[k])).collect();
            curves.push(front_curve(&all, k == 0));
            for (pname, _) in preset_protocols(preset) {
                if let Some(p) = points.iter().find(|p| p.knob == pname && p.error[k] > 0.0) {
                    curves.push(preset_curve(pname, p.wall_seconds, p.error[k], true));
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
        // Stability: the measured limit against 2/λ_max, one point per study scene (the CSV has
        // λ_max without the angle term too).
        let pts: Vec<(&str, (f64, f64))> = limits
            .iter()
            .filter(|(_, l)| l.lambda_max > 0.0 && l.measured > 0.0)
            .map(|(name, l)| (*name, (log(2.0 / l.lambda_max), log(l.measured))))
            .collect();
        let (lo, hi) = log_span(pts.iter().flat_map(|(_, p)| [p.0, p.1]), 0.2, (-4.0, 0.0));
        // A solid rule and open marks: the dashed line and the filled marks are the Pareto front
        // and the knobs of a–f, which share the legend.
        let mut curves = vec![Series::new("measured = 2/λ_{max}", BLACK, Mark::Rule, vec![(lo, lo), (hi, hi)])];
        for (i, (name, p)) in pts.iter().enumerate() {
            curves.push(Series::new(name.to_string(), KNOB_COLORS[i % KNOB_COLORS.len()], Mark::Hollow, vec![*p]));
        }
        let title = "Euler stability limit".to_string();
        let (xd, yd) = ("log_{10} 2/λ_{max} (Lanczos)".into(), "log_{10} largest stable Δt".into());
        panels.push((title, xd, yd, (lo, hi), (lo, hi), curves));
    }
    let note = format!(
        "a–f: errors of the {} study against its reference, over its seeds, against the wall time per scene; \
         a knob that leaves ρ exact (error 0) drops the front in c off the axis; g: the √2 ladder of Δt (disordered 3.81 and 3.95 coincide)",
        preset.name()
    );
    let svg = draw(&panels, 3.8, (2, 4), &note)?;
    Ok(Rendered::tables(svg, [("", crate::table::to_csv(&csv)?), ("stability", crate::table::to_csv(&stability)?)]))
}

/// A cost figure: its panels (lettered in order) on a `grid` across the two-column width,
/// `panels_in` high, one legend and the `note` below.
pub(super) fn draw(panels: &[CostPanel], panels_in: f64, grid: (usize, usize), note: &str) -> Result<String> {
    let legend = entries(panels.iter().flat_map(|p| &p.5), &[]);
    let sheet = Sheet { width_in: TWO_COLUMNS, panels_in, grid, legend, notes: vec![note.into()] };
    let letters = ["a", "b", "c", "d", "e", "f", "g", "h", "i"];
    sheet.render(|areas| {
        for ((area, (title, xd, yd, xr, yr, series)), letter) in areas.iter().zip(panels).zip(letters) {
            let panel = Panel::new(letter, xd, yd, *xr, *yr).title(title);
            draw_panel(area, &panel, series, &[]).map_err(plot_error)?;
        }
        Ok(())
    })
}

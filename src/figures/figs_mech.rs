//! The Supplement's mechanics figures, drawn from the Fig. 3 runs (S6–S9) and from the ordered
//! tissue's sweeps (S10). Energies over w0, lengths over l0 (per height).
//!
//! - S6: per-term Δw vs ξ at q_a0 = 3.6 (a–c) and 3.95 (d–f), per-term moduli vs q_a0 (g–i).
//! - S7: after the T1 completes, (w' − w)/w0 (a) and l'/l0 (b) vs l/l0 at 3.95, three heights.
//! - S8: per-term δw vs l/l0 at 3.6 (a–c) and 3.95 (d–f), per-term mean δw vs q_a0 (g–i).
//! - S9: the perimeter parts of G (a) and of the mean δw (b) times h0, with their value at
//!   q_a0 = 4 subtracted, for three heights (SPEC §8 claim 9).
//! - S10: the ordered tissue's G (a) and mean δw (b) vs q_a0 (claim 10).

use super::fig3::{sweeps, HEIGHTS};
use super::mech::{barrier_of, barrier_stats, grid, shear_of, MechanicsSweep};
use super::plot::{xy_panel, Axes, Curve, Style, APICAL, BASAL};
use super::sweep::chunks;
use super::{plot_error, FigureDef, Inputs, Preset};
use crate::protocols::mechanics::{l0, w0, BarrierResult, ShearResult};
use crate::scene::{RunResult, Scene};
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::fmt::Write;

/// Fig. S6.
pub const FIGURE_S6: FigureDef = FigureDef {
    id: "figS6",
    about: "Fig. S6: per-term Δw vs ξ at q_a0 = 3.6 and 3.95, per-term shear moduli vs q_a0",
    scenes: fig3_scenes,
    render: render_s6,
    timed: false,
};
/// Fig. S7.
pub const FIGURE_S7: FigureDef = FigureDef {
    id: "figS7",
    about: "Fig. S7: energy change (w' - w) and new junction length l' after the T1 vs l, at 3.95",
    scenes: fig3_scenes,
    render: render_s7,
    timed: false,
};
/// Fig. S8.
pub const FIGURE_S8: FigureDef = FigureDef {
    id: "figS8",
    about: "Fig. S8: per-term T1 barriers vs l at q_a0 = 3.6 and 3.95, per-term mean barriers vs q_a0",
    scenes: fig3_scenes,
    render: render_s8,
    timed: false,
};
/// Fig. S9.
pub const FIGURE_S9: FigureDef = FigureDef {
    id: "figS9",
    about: "Fig. S9: h0-scaled perimeter parts of G and of the mean barrier, value at q_a0 = 4 subtracted",
    scenes: fig3_scenes,
    render: render_s9,
    timed: false,
};
/// Fig. S10.
pub const FIGURE_S10: FigureDef = FigureDef {
    id: "figS10",
    about: "Fig. S10: ordered tissue, shear modulus and mean T1 barrier vs q_a0",
    scenes: s10_scenes,
    render: render_s10,
    timed: false,
};

fn fig3_scenes(preset: Preset) -> Vec<Scene> {
    (super::fig3::FIGURE.scenes)(preset)
}

/// The shear and barrier results of the Fig. 3 runs, per sweep (3D heights, then 2D).
struct Mech<'a> {
    sweeps: Vec<MechanicsSweep>,
    grid: Vec<f64>,
    shear: Vec<Vec<&'a ShearResult>>,
    barrier: Vec<Vec<&'a BarrierResult>>,
}

impl<'a> Mech<'a> {
    fn of(preset: Preset, scenes: &'a [Scene], results: &'a [RunResult], sweeps: Vec<MechanicsSweep>) -> Result<Self> {
        let g = grid(preset);
        let parts = chunks(scenes, results, g.len());
        let (s, b) = parts.split_at(sweeps.len());
        let shear =
            s.iter().map(|(_, rs)| rs.iter().map(shear_of).collect::<Result<Vec<_>>>()).collect::<Result<_>>()?;
        let barrier =
            b.iter().map(|(_, rs)| rs.iter().map(barrier_of).collect::<Result<Vec<_>>>()).collect::<Result<_>>()?;
        Ok(Self { sweeps, grid: g, shear, barrier })
    }

    fn at(&self, q: f64) -> Result<usize> {
        self.grid.iter().position(|&x| x == q).with_context(|| format!("q_a0 = {q} is not on the grid"))
    }
}

fn color_of(s: &MechanicsSweep) -> RGBColor {
    if s.ape_2d {
        BLACK
    } else {
        HEIGHTS.iter().find(|h| h.0 == s.h0).map_or(BLACK, |h| h.1)
    }
}

fn name_of(s: &MechanicsSweep) -> String {
    if s.ape_2d {
        format!("2D APE, h₀ = {}", s.h0)
    } else {
        format!("3D, h₀ = {}", s.h0)
    }
}

/// A padded range of `values` (and of 0 when `with_zero`).
fn range(values: impl Iterator<Item = f64>, with_zero: bool) -> (f64, f64) {
    let zero = if with_zero { Some(0.0) } else { None };
    let (lo, hi) = values.chain(zero).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let d = (hi - lo).max(1e-12) * 0.1;
    (lo - d, hi + d)
}

/// Draws `panels` (title, x label, y label, curves, reference lines) on a grid of `rows × cols`.
#[allow(clippy::type_complexity)]
fn draw(
    size: (u32, u32),
    rows: usize,
    cols: usize,
    preset: Preset,
    panels: Vec<(String, &str, &str, Vec<Curve>, bool)>,
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        for (area, (title, xd, yd, curves, refs)) in root.split_evenly((rows, cols)).iter().zip(panels) {
            let pts = || curves.iter().flat_map(|c| c.points.iter().copied());
            let (xr, yr) = (range(pts().map(|p| p.0), false), range(pts().map(|p| p.1), true));
            let xr = if refs { (xr.0.min(3.7), xr.1.max(3.85)) } else { xr };
            let title = format!("{title} ({preset:?})");
            let axes = Axes {
                title: &title,
                x_desc: xd,
                y_desc: yd,
                x_range: xr,
                y_range: yr,
                reference_lines: refs,
                legend: SeriesLabelPosition::UpperRight,
            };
            xy_panel(area, &axes, &curves).map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

const LETTERS: [&str; 9] = ["a", "b", "c", "d", "e", "f", "g", "h", "i"];

fn render_s6(inputs: &Inputs) -> Result<(String, String)> {
    let (preset, scenes, results) = (inputs.preset, inputs.scenes, inputs.results);
    let m = Mech::of(preset, scenes, results, sweeps())?;
    let k = m.sweeps.iter().position(|s| *s == MechanicsSweep::DISORDERED).context("h0 = 1.5 sweep")?;
    let u = w0(1.5);
    let terms = m.shear[k][0].terms.clone();
    let mut csv = String::from("panel,model,h0,qa0,term,x,y,y_err\n");
    let mut panels = Vec::new();
    let mut letter = LETTERS.iter();
    for q in [3.6, 3.95] {
        let sh = m.shear[k][m.at(q)?];
        for (t, term) in terms.iter().enumerate() {
            let pts: Vec<(f64, f64)> = sh.points.iter().map(|p| (p.xi, p.dw_terms[t] / u)).collect();
            for p in &pts {
                writeln!(csv, "dw,3d,1.5,{q},{term},{},{},", p.0, p.1)?;
            }
            let f = sh.term_fits[t];
            let fit: Vec<(f64, f64)> = (0..=60)
                .map(|i| 0.97 + 0.001 * i as f64)
                .map(|xi| (xi, (f.g * (xi - f.xi0).powi(2) / 2.0 + f.w_tilde) / u))
                .collect();
            let curves = vec![
                Curve { label: "relaxed".into(), color: BASAL, points: pts, style: Style::Points },
                Curve { label: "harmonic fit".into(), color: APICAL, points: fit, style: Style::Dashed },
            ];
            let title = format!("{}   {term}, qₐ⁰ = {q}", letter.next().expect("9 panels"));
            panels.push((title, "elongation ξ", "Δw/w₀", curves, false));
        }
    }
    for (t, term) in terms.iter().enumerate() {
        let mut curves = Vec::new();
        for (s, sh) in m.sweeps.iter().zip(&m.shear).filter(|(s, _)| !s.ape_2d) {
            let u = w0(s.h0);
            let pts: Vec<(f64, f64)> = m.grid.iter().zip(sh).map(|(&q, r)| (q, r.term_fits[t].g / u)).collect();
            for ((q, g), r) in pts.iter().zip(sh) {
                writeln!(csv, "modulus,3d,{},{q},{term},{q},{g},{}", s.h0, r.term_fits[t].se_g / u)?;
            }
            curves.push(Curve { label: name_of(s), color: color_of(s), points: pts, style: Style::Line });
        }
        let title = format!("{}   G of the {term} term", letter.next().expect("9 panels"));
        panels.push((title, "target shape index qₐ⁰", "G/w₀", curves, true));
    }
    Ok((draw((1500, 1200), 3, 3, preset, panels)?, csv))
}

fn render_s7(inputs: &Inputs) -> Result<(String, String)> {
    let (preset, scenes, results) = (inputs.preset, inputs.scenes, inputs.results);
    let m = Mech::of(preset, scenes, results, sweeps())?;
    let i = m.at(3.95)?;
    let mut csv = String::from("model,h0,l_over_l0,dw_after_over_w0,new_l_over_l0,dw4_over_w0\n");
    let (mut energy, mut length) = (Vec::new(), Vec::new());
    for (s, b) in m.sweeps.iter().zip(&m.barrier).filter(|(s, _)| !s.ape_2d) {
        let (u, l) = (w0(s.h0), l0(s.h0));
        let js: Vec<_> = b[i].junctions.iter().filter(|j| j.refused.is_none()).collect();
        for j in &js {
            writeln!(csv, "3d,{},{},{},{},{}", s.h0, j.length / l, j.dw_after / u, j.new_length / l, j.dw4 / u)?;
        }
        let e = js.iter().map(|j| (j.length / l, j.dw_after / u)).collect();
        let n = js.iter().map(|j| (j.length / l, j.new_length / l)).collect();
        energy.push(Curve { label: name_of(s), color: color_of(s), points: e, style: Style::Points });
        length.push(Curve { label: name_of(s), color: color_of(s), points: n, style: Style::Points });
    }
    let panels = vec![
        ("a   after the T1, qₐ⁰ = 3.95".to_string(), "junction length l/l₀", "(w′ − w)/w₀", energy, false),
        ("b   new junction, qₐ⁰ = 3.95".to_string(), "junction length l/l₀", "l′/l₀", length, false),
    ];
    Ok((draw((1200, 520), 1, 2, preset, panels)?, csv))
}

fn render_s8(inputs: &Inputs) -> Result<(String, String)> {
    let (preset, scenes, results) = (inputs.preset, inputs.scenes, inputs.results);
    let m = Mech::of(preset, scenes, results, sweeps())?;
    let k = m.sweeps.iter().position(|s| *s == MechanicsSweep::DISORDERED).context("h0 = 1.5 sweep")?;
    let (u, l) = (w0(1.5), l0(1.5));
    let terms = m.barrier[k][0].terms.clone();
    let mut csv = String::from("panel,model,h0,qa0,term,x,y,y_err\n");
    let mut panels = Vec::new();
    let mut letter = LETTERS.iter();
    for q in [3.6, 3.95] {
        let b = m.barrier[k][m.at(q)?];
        for (t, term) in terms.iter().enumerate() {
            let pts: Vec<(f64, f64)> = b
                .junctions
                .iter()
                .filter(|j| j.refused.is_none())
                .map(|j| (j.length / l, j.dw4_terms[t] / u))
                .collect();
            for p in &pts {
                writeln!(csv, "barrier,3d,1.5,{q},{term},{},{},", p.0, p.1)?;
            }
            let curves = vec![Curve { label: "junctions".into(), color: BASAL, points: pts, style: Style::Points }];
            let title = format!("{}   δw of the {term} term, qₐ⁰ = {q}", letter.next().expect("9 panels"));
            panels.push((title, "junction length l/l₀", "δw/w₀", curves, false));
        }
    }
    for (t, term) in terms.iter().enumerate() {
        let mut curves = Vec::new();
        for (s, b) in m.sweeps.iter().zip(&m.barrier).filter(|(s, _)| !s.ape_2d) {
            let u = w0(s.h0);
            let pts: Vec<(f64, f64, f64)> = m
                .grid
                .iter()
                .zip(b)
                .map(|(&q, r)| {
                    let (mean, sd) = barrier_stats(r, Some(t));
                    (q, mean / u, sd / u)
                })
                .collect();
            for p in &pts {
                writeln!(csv, "mean,3d,{},{},{term},{},{},{}", s.h0, p.0, p.0, p.1, p.2)?;
            }
            let points = pts.iter().map(|p| (p.0, p.1)).collect();
            curves.push(Curve { label: name_of(s), color: color_of(s), points, style: Style::Line });
        }
        let title = format!("{}   mean δw of the {term} term", letter.next().expect("9 panels"));
        panels.push((title, "target shape index qₐ⁰", "δw/w₀", curves, true));
    }
    Ok((draw((1500, 1200), 3, 3, preset, panels)?, csv))
}

fn render_s9(inputs: &Inputs) -> Result<(String, String)> {
    let (preset, scenes, results) = (inputs.preset, inputs.scenes, inputs.results);
    let m = Mech::of(preset, scenes, results, sweeps())?;
    // The reference is the grid's largest q_a0: 4 at `paper` and `quick` (3.95 at `smoke`).
    let four = m.grid.len() - 1;
    let mut csv = String::from("quantity,h0,qa0,h0_times_part_minus_value_at_4\n");
    let (mut g_curves, mut b_curves) = (Vec::new(), Vec::new());
    for ((s, sh), b) in m.sweeps.iter().zip(&m.shear).zip(&m.barrier).filter(|((s, _), _)| !s.ape_2d) {
        let u = w0(s.h0);
        let p = sh[0].terms.iter().position(|t| t == "perimeter").context("perimeter term")?;
        let g4 = sh[four].term_fits[p].g / u;
        let b4 = barrier_stats(b[four], Some(p)).0 / u;
        let gs: Vec<(f64, f64)> =
            m.grid.iter().zip(sh).map(|(&q, r)| (q, s.h0 * (r.term_fits[p].g / u - g4))).collect();
        let bs: Vec<(f64, f64)> =
            m.grid.iter().zip(b).map(|(&q, r)| (q, s.h0 * (barrier_stats(r, Some(p)).0 / u - b4))).collect();
        for (q, v) in &gs {
            writeln!(csv, "G_p,{},{q},{v}", s.h0)?;
        }
        for (q, v) in &bs {
            writeln!(csv, "dw_p,{},{q},{v}", s.h0)?;
        }
        g_curves.push(Curve { label: name_of(s), color: color_of(s), points: gs, style: Style::Line });
        b_curves.push(Curve { label: name_of(s), color: color_of(s), points: bs, style: Style::Line });
    }
    let panels = vec![
        ("a   h₀ (G_p − G_p(4))".to_string(), "target shape index qₐ⁰", "h₀ ΔG_p/w₀", g_curves, true),
        ("b   h₀ (δw_p − δw_p(4))".to_string(), "target shape index qₐ⁰", "h₀ Δδw_p/w₀", b_curves, true),
    ];
    Ok((draw((1200, 520), 1, 2, preset, panels)?, csv))
}

fn s10_scenes(preset: Preset) -> Vec<Scene> {
    let g = grid(preset);
    let o = MechanicsSweep::ORDERED;
    g.iter().map(|&q| o.shear(preset, q)).chain(g.iter().map(|&q| o.barrier(preset, q))).collect()
}

fn render_s10(inputs: &Inputs) -> Result<(String, String)> {
    let (preset, scenes, results) = (inputs.preset, inputs.scenes, inputs.results);
    let m = Mech::of(preset, scenes, results, vec![MechanicsSweep::ORDERED])?;
    let u = w0(1.5);
    let mut csv = String::from("qa0,g_over_w0,g_se_over_w0,mean_dw_over_w0,sd_dw_over_w0\n");
    let (mut g, mut b) = (Vec::new(), Vec::new());
    for ((&q, sh), br) in m.grid.iter().zip(&m.shear[0]).zip(&m.barrier[0]) {
        let (mean, sd) = barrier_stats(br, None);
        writeln!(csv, "{q},{},{},{},{}", sh.fit.g / u, sh.fit.se_g / u, mean / u, sd / u)?;
        g.push((q, sh.fit.g / u));
        b.push((q, mean / u));
    }
    let panels = vec![
        (
            "a   shear modulus, ordered".to_string(),
            "target shape index qₐ⁰",
            "G/w₀",
            vec![Curve { label: "3D, h₀ = 1.5".into(), color: APICAL, points: g, style: Style::Line }],
            true,
        ),
        (
            "b   mean T1 barrier, ordered".to_string(),
            "target shape index qₐ⁰",
            "δw/w₀",
            vec![Curve { label: "3D, h₀ = 1.5".into(), color: APICAL, points: b, style: Style::Line }],
            true,
        ),
    ];
    Ok((draw((1200, 520), 1, 2, preset, panels)?, csv))
}

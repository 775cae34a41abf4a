//! The Supplement's mechanics figures, drawn from the Fig. 3 runs (S6–S9) and from the ordered
//! tissue's sweeps (S10). Energies over w0 (but in S9), lengths over l0 (per height).
//!
//! - S6: per-term Δw vs ξ at q_a0 = 3.6 (a–c) and 3.95 (d–f), per-term moduli vs q_a0 (g–i).
//! - S7: after the T1 completes, (w' − w)/w0 (a) and l'/l0 (b) vs l/l0 at 3.95, three heights,
//!   each beside the lateral-tension model (k_p = 0) started from the same tissue and junctions
//!   ([`MechanicsSweep::lateral_barrier`]); (c) the lateral-tension relation
//!   `w' − w = Ā (l² − l'²)` ([`T1Relation`], docs/model.md §8 claim 8).
//! - S8: per-term δw vs l/l0 at 3.6 (a–c) and 3.95 (d–f), per-term mean δw vs q_a0 (g–i).
//! - S9: for three heights, h0 times the perimeter parts, in the model's energy unit (not over
//!   w0, see [`PerimeterCollapse`]): Δw_p(ξ) at 3.6 (a), G_p with its value at q_a0 = 4
//!   subtracted (b), δw_p per junction at 3.6 (c), the mean δw_p with its value at 4 subtracted
//!   (d) (docs/model.md §8 claim 9).
//! - S10: the ordered tissue's G (a) and mean δw (b) vs q_a0 (claim 10).

use super::fig1fg::HEIGHT_MARKS;
use super::fig3::{barrier_part, mechanics_parts, shear_part, sweeps, HEIGHTS};
use super::mech_rows::{
    AfterT1, S10Row, S9Barrier, S9MeanBarrier, S9Modulus, S9Shear, TermBarrier, TermMeanBarrier, TermModulus,
    TermShearPoint,
};
use super::print::{
    draw_panel, entries, log_range, spans_decades, Mark, Panel, Reference, Series, Sheet, APICAL, BASAL, MODEL_2D,
    TWO_COLUMNS,
};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::protocols::mechanics::{BarrierResult, ShearResult};
use crate::studies::mech::{barrier_of, barrier_stats, grid, shear_of, MechanicsSweep, PerimeterCollapse, T1Relation};
use crate::studies::{Parts, RunSet};
use crate::table::to_csv;
use crate::terms::Component;
use crate::units::{l0, w0};
use anyhow::{Context, Result};
use plotters::prelude::*;

/// Fig. S6.
pub const FIGURE_S6: FigureDef = FigureDef {
    id: "figS6",
    about: "Fig. S6: per-term Δw vs ξ at q_a0 = 3.6 and 3.95, per-term shear moduli vs q_a0",
    parts: fig3_parts,
    render: render_s6,
    timed: false,
    adaptive: None,
};
/// Fig. S7.
pub const FIGURE_S7: FigureDef = FigureDef {
    id: "figS7",
    about: "Fig. S7: energy change (w' - w) and new junction length l' after the T1 vs l, at 3.95",
    parts: s7_parts,
    render: render_s7,
    timed: false,
    adaptive: None,
};
/// Fig. S8.
pub const FIGURE_S8: FigureDef = FigureDef {
    id: "figS8",
    about: "Fig. S8: per-term T1 barriers vs l at q_a0 = 3.6 and 3.95, per-term mean barriers vs q_a0",
    parts: fig3_parts,
    render: render_s8,
    timed: false,
    adaptive: None,
};
/// Fig. S9.
pub const FIGURE_S9: FigureDef = FigureDef {
    id: "figS9",
    about: "Fig. S9: h0-scaled perimeter parts of G and of the mean barrier, value at q_a0 = 4 subtracted",
    parts: fig3_parts,
    render: render_s9,
    timed: false,
    adaptive: None,
};
/// Fig. S10.
pub const FIGURE_S10: FigureDef = FigureDef {
    id: "figS10",
    about: "Fig. S10: ordered tissue, shear modulus and mean T1 barrier vs q_a0",
    parts: s10_parts,
    render: render_s10,
    timed: false,
    adaptive: None,
};

/// Fig. 3's shear and barrier sweeps on seed 1's tissues (not its panel b's tissue ensembles).
fn fig3_parts(preset: Preset) -> Parts {
    mechanics_parts(preset, &sweeps())
}

/// The shear and barrier results of the Fig. 3 runs, per sweep (3D heights, then 2D).
struct Mech<'a> {
    sweeps: Vec<MechanicsSweep>,
    grid: Vec<f64>,
    shear: Vec<Vec<&'a ShearResult>>,
    barrier: Vec<Vec<&'a BarrierResult>>,
}

impl<'a> Mech<'a> {
    fn of(inputs: &RunSet<'a>, sweeps: Vec<MechanicsSweep>) -> Result<Self> {
        let results = |label: String| inputs.part(&label).map(|(_, rs)| rs);
        let shear = sweeps
            .iter()
            .map(|s| results(shear_part(s))?.into_iter().map(shear_of).collect::<Result<Vec<_>>>())
            .collect::<Result<_>>()?;
        let barrier = sweeps
            .iter()
            .map(|s| results(barrier_part(s))?.into_iter().map(barrier_of).collect::<Result<Vec<_>>>())
            .collect::<Result<_>>()?;
        Ok(Self { sweeps, grid: grid(inputs.preset), shear, barrier })
    }

    fn at(&self, q: f64) -> Result<usize> {
        self.grid.iter().position(|&x| x == q).with_context(|| format!("q_a0 = {q} is not on the grid"))
    }
}

fn color_of(s: &MechanicsSweep) -> RGBColor {
    if s.ape_2d {
        MODEL_2D
    } else {
        HEIGHTS.iter().find(|h| h.0 == s.h0).map_or(BLACK, |h| h.1)
    }
}

fn name_of(s: &MechanicsSweep) -> String {
    if s.ape_2d {
        format!("2D APE, h_0 = {}", s.h0)
    } else {
        format!("3D, h_0 = {}", s.h0)
    }
}

/// How a sweep's curve is drawn: each height with a mark of its own, as in Fig. 1 f, g, since
/// the heights' curves collapse; the 2D model dashed.
fn mark_of(s: &MechanicsSweep) -> Mark {
    if s.ape_2d {
        Mark::DashedHollow
    } else {
        HEIGHTS.iter().position(|h| h.0 == s.h0).map_or(Mark::Line, |k| HEIGHT_MARKS[k])
    }
}

/// A scatter's mark per sweep: filled and open alternating.
fn points_of(s: &MechanicsSweep) -> Mark {
    match HEIGHTS.iter().position(|h| h.0 == s.h0) {
        Some(1) => Mark::Hollow,
        _ => Mark::Points,
    }
}

/// A padded range of `values` (and of 0 when `with_zero`).
fn range(values: impl Iterator<Item = f64>, with_zero: bool) -> (f64, f64) {
    let zero = if with_zero { Some(0.0) } else { None };
    let (lo, hi) = values.chain(zero).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let d = (hi - lo).max(1e-12) * 0.1;
    (lo - d, hi + d)
}

/// One panel of a figure: letter, title, axis labels, series, whether it draws the 3.72/3.81
/// lines, and whether its y axis is logarithmic where the values span decades.
struct Plot {
    letter: &'static str,
    title: String,
    x: String,
    y: String,
    series: Vec<Series>,
    refs: bool,
    log_y: bool,
}

impl Plot {
    fn new(
        letter: &'static str,
        title: impl Into<String>,
        (x, y): (&str, impl Into<String>),
        series: Vec<Series>,
        refs: bool,
    ) -> Self {
        Self { letter, title: title.into(), x: x.into(), y: y.into(), series, refs, log_y: false }
    }

    /// A log y axis where the values span decades (moduli and mean barriers across the
    /// transition).
    fn log(self) -> Self {
        Self { log_y: true, ..self }
    }
}

/// Draws `panels` on a grid of `rows × cols` across the two-column width, `panels_in` high,
/// with one legend below and the `notes`; a log panel's values ≤ 0 (not drawable) are counted
/// in a note.
fn draw(panels_in: f64, (rows, cols): (usize, usize), panels: Vec<Plot>, mut notes: Vec<String>) -> Result<String> {
    let mut frames = Vec::new();
    for p in &panels {
        let pts = || p.series.iter().flat_map(|c| c.points.iter().copied());
        let xr = range(pts().map(|p| p.0), false);
        let log_y = p.log_y && spans_decades(pts().map(|p| p.1));
        let ys: Vec<f64> = p.series.iter().flat_map(Series::y_extent).collect();
        let yr = if log_y { log_range(ys.into_iter()) } else { range(ys.into_iter(), true) };
        let xr = if p.refs { (xr.0.min(3.7), xr.1.max(3.85)) } else { xr };
        let dropped = if log_y { pts().filter(|q| q.1 <= 0.0).count() } else { 0 };
        if dropped > 0 {
            notes.push(format!("{}: {dropped} values ≤ 0 not drawn on the log axis (in the CSV)", p.letter));
        }
        frames.push((xr, yr, log_y));
    }
    let refs = Reference::shape_lines();
    let with_refs = panels.iter().any(|p| p.refs);
    let legend = entries(panels.iter().flat_map(|p| &p.series), if with_refs { &refs } else { &[] });
    let sheet = Sheet { width_in: TWO_COLUMNS, panels_in, grid: (rows, cols), legend, notes };
    sheet.render(|areas| {
        for ((area, p), (xr, yr, log_y)) in areas.iter().zip(&panels).zip(frames) {
            let panel = Panel::new(p.letter, &p.x, &p.y, xr, yr).title(&p.title).log_y(log_y);
            draw_panel(area, &panel, &p.series, if p.refs { &refs } else { &[] }).map_err(plot_error)?;
        }
        Ok(())
    })
}

const LETTERS: [&str; 9] = ["a", "b", "c", "d", "e", "f", "g", "h", "i"];

/// The paper's symbol of a term's part of a quantity: `G_a`, `G_p`, `G_v` for the lateral
/// (area), perimeter and volume terms (Fig. S6, S8), other terms by name.
fn symbol(term: Component) -> String {
    match term {
        Component::Lateral => "a".into(),
        Component::Perimeter => "p".into(),
        Component::Volume => "v".into(),
        t => format!("{{{}}}", t.name().replace('_', " ")),
    }
}

fn render_s6(inputs: &RunSet) -> Result<Rendered> {
    let _preset = inputs.preset;
    let m = Mech::of(inputs, sweeps())?;
    let k = m.sweeps.iter().position(|s| *s == MechanicsSweep::DISORDERED).context("h0 = 1.5 sweep")?;
    let u = w0(1.5);
    let terms = m.shear[k][0].terms.clone();
    let (mut table_dw, mut table_g) = (Vec::new(), Vec::new());
    let mut panels = Vec::new();
    let mut letter = LETTERS.into_iter();
    for q in [3.6, 3.95] {
        let sh = m.shear[k][m.at(q)?];
        for (t, term) in terms.iter().enumerate() {
            let first = table_dw.len();
            table_dw.extend(sh.points.iter().map(|p| TermShearPoint {
                model: "3d",
                h0: 1.5,
                qa0: q,
                term: term.name(),
                xi: p.xi,
                dw_over_w0: p.dw_terms[t] / u,
            }));
            let pts: Vec<(f64, f64)> = table_dw[first..].iter().map(|r| (r.xi, r.dw_over_w0)).collect();
            let f = sh.term_fits[t];
            let fit: Vec<(f64, f64)> = (0..=60)
                .map(|i| 0.97 + 0.001 * i as f64)
                .map(|xi| (xi, (f.g * (xi - f.xi0).powi(2) / 2.0 + f.w_tilde) / u))
                .collect();
            let series = vec![
                Series::new("relaxed at fixed topology (h_0 = 1.5)", BASAL, Mark::Points, pts),
                Series::new("harmonic fit", APICAL, Mark::DashedRule, fit),
            ];
            let sym = symbol(*term);
            let l = letter.next().expect("9 panels");
            panels.push(Plot::new(
                l,
                format!("{term}, q_a^0 = {q}"),
                ("elongation ξ", format!("Δw_{sym}/w_0")),
                series,
                false,
            ));
        }
    }
    for (t, term) in terms.iter().enumerate() {
        let mut series = Vec::new();
        for (s, sh) in m.sweeps.iter().zip(&m.shear).filter(|(s, _)| !s.ape_2d) {
            let u = w0(s.h0);
            let first = table_g.len();
            table_g.extend(m.grid.iter().zip(sh).map(|(&q, r)| TermModulus {
                model: "3d",
                h0: s.h0,
                qa0: q,
                term: term.name(),
                g_over_w0: r.term_fits[t].g / u,
                g_se_over_w0: r.term_fits[t].se_g / u,
            }));
            let pts: Vec<(f64, f64)> = table_g[first..].iter().map(|r| (r.qa0, r.g_over_w0)).collect();
            let se = table_g[first..].iter().map(|r| r.g_se_over_w0).collect();
            series.push(Series::new(name_of(s), color_of(s), mark_of(s), pts).errors(se));
        }
        let sym = symbol(*term);
        let l = letter.next().expect("9 panels");
        panels.push(
            Plot::new(l, format!("{term} term"), ("target shape index q_a^0", format!("G_{sym}/w_0")), series, true)
                .log(),
        );
    }
    let notes = vec!["bars: standard error of the harmonic fit".into()];
    let svg = draw(6.3, (3, 3), panels, notes)?;
    Ok(Rendered::tables(svg, [("dw", to_csv(&table_dw)?), ("modulus", to_csv(&table_g)?)]))
}

/// The Fig. 3 runs, then the lateral-tension model's barriers at 3.95 on each height's tissue.
/// The label of the lateral-tension model's barriers at 3.95, one run per 3D height.
const LATERAL_PART: &str = "T1 barriers, lateral-tension model at 3.95";

fn s7_parts(preset: Preset) -> Parts {
    fig3_parts(preset).part(LATERAL_PART, lateral_sweeps().map(|s| s.lateral_barrier(preset, 3.95)).collect())
}

/// The 3D sweeps (three heights) whose tissues the lateral-tension model is run on.
fn lateral_sweeps() -> impl Iterator<Item = MechanicsSweep> {
    sweeps().into_iter().filter(|s| !s.ape_2d)
}

fn render_s7(inputs: &RunSet) -> Result<Rendered> {
    let m = Mech::of(inputs, sweeps())?;
    let (_, laterals) = inputs.part(LATERAL_PART)?;
    let i = m.at(3.95)?;
    let mut table = Vec::new();
    let (mut energy, mut length, mut relation) = (Vec::new(), Vec::new(), Vec::new());
    let mut span: (f64, f64) = (0.0, 0.0);
    for (k, (s, b)) in m.sweeps.iter().zip(&m.barrier).filter(|(s, _)| !s.ape_2d).enumerate() {
        let lateral = barrier_of(laterals[k])?;
        let color = color_of(s);
        for (model, r, mark) in [("3d", b[i], Mark::Points), ("lateral", lateral, Mark::Hollow)] {
            let rel = T1Relation::of(r, s.h0)?;
            for (p, j) in rel.points.iter().zip(r.junctions.iter().filter(|j| j.refused.is_none())) {
                table.push(AfterT1 {
                    model,
                    h0: s.h0,
                    l_over_l0: p[0],
                    dw_after_over_w0: p[2],
                    new_l_over_l0: p[1],
                    dw4_over_w0: j.dw4 / w0(s.h0),
                    relation_over_w0: p[3],
                });
                span = (span.0.min(p[2]).min(p[3]), span.1.max(p[2]).max(p[3]));
            }
            let label = match model {
                "3d" => name_of(s),
                _ => format!("k_p = 0 (lateral tension), h_0 = {}", s.h0),
            };
            let pts = |f: fn(&[f64; 4]) -> (f64, f64)| rel.points.iter().map(f).collect();
            energy.push(Series::new(label.clone(), color, mark, pts(|p| (p[0], p[2]))));
            length.push(Series::new(label.clone(), color, mark, pts(|p| (p[0], p[1]))));
            relation.push(Series::new(label, color, mark, pts(|p| (p[3], p[2]))));
        }
    }
    relation.push(Series::new(
        "w′ − w = Ā(l^2 − l′^2)",
        BLACK,
        Mark::DashedRule,
        vec![(span.0, span.0), (span.1, span.1)],
    ));
    let panels = vec![
        Plot::new("a", "after the T1, q_a^0 = 3.95", ("junction length l/l_0", "(w′ − w)/w_0"), energy, false),
        Plot::new("b", "new junction, q_a^0 = 3.95", ("junction length l/l_0", "l′/l_0"), length, false),
        Plot::new("c", "the relation, Ā = ⟨δw/l^2⟩ per run", ("Ā(l^2 − l′^2)/w_0", "(w′ − w)/w_0"), relation, false),
    ];
    let notes =
        vec!["l, l′: the junction's length before and after the T1; w, w′: the energies before and after".into()];
    Ok(Rendered::one(draw(2.5, (1, 3), panels, notes)?, to_csv(&table)?))
}

fn render_s8(inputs: &RunSet) -> Result<Rendered> {
    let _preset = inputs.preset;
    let m = Mech::of(inputs, sweeps())?;
    let k = m.sweeps.iter().position(|s| *s == MechanicsSweep::DISORDERED).context("h0 = 1.5 sweep")?;
    let (u, l) = (w0(1.5), l0(1.5));
    let terms = m.barrier[k][0].terms.clone();
    let (mut table_b, mut table_m) = (Vec::new(), Vec::new());
    let mut panels = Vec::new();
    let mut letter = LETTERS.into_iter();
    for q in [3.6, 3.95] {
        let b = m.barrier[k][m.at(q)?];
        for (t, term) in terms.iter().enumerate() {
            let first = table_b.len();
            table_b.extend(b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| TermBarrier {
                model: "3d",
                h0: 1.5,
                qa0: q,
                term: term.name(),
                l_over_l0: j.length / l,
                dw4_over_w0: j.dw4_terms[t] / u,
            }));
            let pts: Vec<(f64, f64)> = table_b[first..].iter().map(|r| (r.l_over_l0, r.dw4_over_w0)).collect();
            let series = vec![Series::new("junctions (h_0 = 1.5)", BASAL, Mark::Points, pts)];
            let l = letter.next().expect("9 panels");
            let y = format!("δw_{}/w_0", symbol(*term));
            panels.push(Plot::new(l, format!("{term}, q_a^0 = {q}"), ("junction length l/l_0", y), series, false));
        }
    }
    for (t, term) in terms.iter().enumerate() {
        let mut curves = Vec::new();
        for (s, b) in m.sweeps.iter().zip(&m.barrier).filter(|(s, _)| !s.ape_2d) {
            let u = w0(s.h0);
            let first = table_m.len();
            table_m.extend(m.grid.iter().zip(b).map(|(&q, r)| {
                let (mean, sd) = barrier_stats(r, Some(t));
                TermMeanBarrier {
                    model: "3d",
                    h0: s.h0,
                    qa0: q,
                    term: term.name(),
                    mean_dw4_over_w0: mean / u,
                    sd_dw4_over_w0: sd / u,
                }
            }));
            let points = table_m[first..].iter().map(|r| (r.qa0, r.mean_dw4_over_w0)).collect();
            let sd = table_m[first..].iter().map(|r| r.sd_dw4_over_w0).collect();
            curves.push(Series::new(name_of(s), color_of(s), mark_of(s), points).band(sd));
        }
        let l = letter.next().expect("9 panels");
        let y = format!("mean δw_{}/w_0", symbol(*term));
        panels.push(Plot::new(l, format!("{term} term"), ("target shape index q_a^0", y), curves, true).log());
    }
    let notes = vec!["g–i: bands: standard deviation over the junctions".into()];
    let svg = draw(6.3, (3, 3), panels, notes)?;
    Ok(Rendered::tables(svg, [("barrier", to_csv(&table_b)?), ("mean", to_csv(&table_m)?)]))
}

fn render_s9(inputs: &RunSet) -> Result<Rendered> {
    let _preset = inputs.preset;
    let m = Mech::of(inputs, sweeps())?;
    let i = m.at(3.6)?;
    let (mut table_a, mut table_b, mut table_c, mut table_d) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut dw, mut g_curves, mut dj, mut b_curves) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for ((s, sh), b) in m.sweeps.iter().zip(&m.shear).zip(&m.barrier).filter(|((s, _), _)| !s.ape_2d) {
        let (label, color, h0) = (name_of(s), color_of(s), s.h0);
        let p = sh[i].term_index(Component::Perimeter).context("perimeter term")?;
        let a: Vec<(f64, f64)> = sh[i].points.iter().map(|pt| (pt.xi, h0 * pt.dw_terms[p])).collect();
        let l = l0(h0);
        let c: Vec<(f64, f64)> = b[i]
            .junctions
            .iter()
            .filter(|j| j.refused.is_none())
            .map(|j| (j.length / l, h0 * j.dw4_terms[p]))
            .collect();
        let col = PerimeterCollapse::of(h0, &m.grid, sh, b)?;
        let gs: Vec<(f64, f64)> = m.grid.iter().copied().zip(col.modulus.iter().copied()).collect();
        let bs: Vec<(f64, f64)> = m.grid.iter().copied().zip(col.barrier.iter().copied()).collect();
        table_a.extend(a.iter().map(|&(xi, h0_dw_p)| S9Shear { h0, qa0: 3.6, xi, h0_dw_p }));
        table_b.extend(gs.iter().map(|&(qa0, h0_delta_g_p)| S9Modulus { h0, qa0, h0_delta_g_p }));
        table_c.extend(c.iter().map(|&(l_over_l0, h0_dw4_p)| S9Barrier { h0, qa0: 3.6, l_over_l0, h0_dw4_p }));
        table_d.extend(bs.iter().map(|&(qa0, h0_delta_mean_dw4_p)| S9MeanBarrier { h0, qa0, h0_delta_mean_dw4_p }));
        let mark = mark_of(s);
        dw.push(Series::new(label.clone(), color, mark, a));
        g_curves.push(Series::new(label.clone(), color, mark, gs));
        dj.push(Series::new(label.clone(), color, points_of(s), c));
        b_curves.push(Series::new(label, color, mark, bs));
    }
    let q = "target shape index q_a^0";
    let panels = vec![
        Plot::new("a", "q_a^0 = 3.6", ("elongation ξ", "h_0 Δw_p"), dw, false),
        Plot::new("b", "h_0 [G_p − G_p(q_a^0 = 4)]", (q, "h_0 ΔG_p"), g_curves, true),
        Plot::new("c", "q_a^0 = 3.6", ("junction length l/l_0", "h_0 δw_p"), dj, false),
        Plot::new("d", "h_0 [⟨δw_p⟩ − ⟨δw_p⟩(q_a^0 = 4)]", (q, "h_0 Δ⟨δw_p⟩"), b_curves, true),
    ];
    let notes = vec!["perimeter parts times h_0 in the model's energy unit (not over w_0): they collapse".into()];
    let svg = draw(4.8, (2, 2), panels, notes)?;
    Ok(Rendered::tables(
        svg,
        [("a", to_csv(&table_a)?), ("b", to_csv(&table_b)?), ("c", to_csv(&table_c)?), ("d", to_csv(&table_d)?)],
    ))
}

fn s10_parts(preset: Preset) -> Parts {
    mechanics_parts(preset, &[MechanicsSweep::ORDERED])
}

fn render_s10(inputs: &RunSet) -> Result<Rendered> {
    let _preset = inputs.preset;
    let m = Mech::of(inputs, vec![MechanicsSweep::ORDERED])?;
    let u = w0(1.5);
    let table: Vec<S10Row> = m
        .grid
        .iter()
        .zip(&m.shear[0])
        .zip(&m.barrier[0])
        .map(|((&qa0, sh), br)| {
            let (mean, sd) = barrier_stats(br, None);
            S10Row {
                qa0,
                g_over_w0: sh.fit.g / u,
                g_se_over_w0: sh.fit.se_g / u,
                mean_dw_over_w0: mean / u,
                sd_dw_over_w0: sd / u,
            }
        })
        .collect();
    let g = table.iter().map(|r| (r.qa0, r.g_over_w0)).collect();
    let g_se = table.iter().map(|r| r.g_se_over_w0).collect();
    let b = table.iter().map(|r| (r.qa0, r.mean_dw_over_w0)).collect();
    let b_sd = table.iter().map(|r| r.sd_dw_over_w0).collect();
    let q = "target shape index q_a^0";
    let panels = vec![
        Plot::new(
            "a",
            "shear modulus",
            (q, "G/w_0"),
            vec![Series::new("3D, h_0 = 1.5, ordered initial tissue", APICAL, Mark::Line, g).errors(g_se)],
            true,
        )
        .log(),
        Plot::new(
            "b",
            "mean T1 barrier",
            (q, "mean δw/w_0"),
            vec![Series::new("3D, h_0 = 1.5, ordered initial tissue", APICAL, Mark::Line, b).band(b_sd)],
            true,
        )
        .log(),
    ];
    let notes =
        vec!["a: bars: standard error of the harmonic fit; b: band: standard deviation over the junctions".into()];
    Ok(Rendered::one(draw(2.6, (1, 2), panels, notes)?, to_csv(&table)?))
}

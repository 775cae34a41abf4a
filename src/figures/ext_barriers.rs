//! Extension figure (not a panel of the paper): the T1 barriers of the 2D APE model and the 3D
//! model on the mechanics tissue over the mechanics grid extended to q_a0 = 4.6
//! ([`crate::studies::rigidity`]), every 2D barrier classed by the polygon its junction's two
//! cells become at the 4-fold column. A polygon of n sides cannot have a shape index below the
//! regular n-gon's (pentagon 3.812, square 4.000, triangle 4.559), so while s0 is below that the
//! 2D model must pay to make it, floppy or not. (a) The fraction of barriers below
//! [`BARRIER_FLOOR`] w0 per q_a0, the 2D ones by formed polygon; (b) the median barrier of each
//! model and the largest 2D one; (c) every 2D barrier.

use super::print::row_figure;
use super::print::{draw_panel, entries, Mark, Panel, Reference, Series, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::studies::rigidity::{classed_barriers, regular_shape_index, s0_offset, ClassedBarrier, RigidityStudy};
use crate::studies::{Parts, RunSet};
use crate::table::to_csv;
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "ext_barriers_2d",
    about: "Extension: T1 barriers of the 2D APE and 3D models to q_a0 = 4.6, the 2D ones classed by the polygon the T1 makes",
    parts,
    render,
    timed: false,
    adaptive: None,
};

/// The runs, each found by its scene.
fn parts(preset: Preset) -> Parts {
    RigidityStudy::of(preset).barrier_scenes().into()
}

/// A barrier below this (in w0) counts as vanished: 10⁻³ of the 3D model's smallest mean
/// barrier above 3.81 (about 0.27 w0 at `quick`, docs/findings.md) and far above the
/// relaxations' energy error.
pub const BARRIER_FLOOR: f64 = 1e-3;

/// Barriers below this are drawn at it on log axes.
const DRAW_FLOOR: f64 = 1e-9;

/// The classes of formed polygons: (label, table name, smallest sides, largest sides, colour).
const CLASSES: [(&str, &str, usize, usize, RGBColor); 4] = [
    ("2D, makes a triangle", "3", 3, 3, RGBColor(130, 60, 160)),
    ("2D, makes a square", "4", 4, 4, RGBColor(235, 150, 30)),
    ("2D, makes a pentagon", "5", 5, 5, RGBColor(210, 70, 60)),
    ("2D, makes a hexagon or more", "6+", 6, usize::MAX, RGBColor(40, 90, 200)),
];

/// A row of `ext_barriers_2d_junctions.csv`: one classed barrier (docs/data.md).
#[derive(Default, Serialize)]
struct JunctionRow {
    model: &'static str,
    seed: u64,
    qa0: f64,
    s0: f64,
    junction: usize,
    sides_0: usize,
    sides_1: usize,
    formed: usize,
    formed_index: f64,
    dw4_over_w0: f64,
}

impl JunctionRow {
    fn of(b: &ClassedBarrier) -> Self {
        Self {
            model: b.model,
            seed: b.seed,
            qa0: b.qa0,
            s0: b.s0,
            junction: b.junction,
            sides_0: b.sides[0],
            sides_1: b.sides[1],
            formed: b.formed,
            formed_index: b.formed_index,
            dw4_over_w0: b.dw4,
        }
    }
}

/// A row of `ext_barriers_2d_summary.csv`: the barriers of one model and class of T1 at one
/// q_a0.
#[derive(Default, Serialize)]
struct SummaryRow {
    model: &'static str,
    qa0: f64,
    s0: f64,
    /// The side count of the polygon the T1 forms, or `all`.
    formed: &'static str,
    barriers: usize,
    median: f64,
    q1: f64,
    q3: f64,
    fraction_below_floor: f64,
    largest: f64,
}

impl SummaryRow {
    /// The median, quartiles, fraction below the floor and largest of a model's barriers `v`
    /// (finite, not empty) at one q_a0.
    fn of(model: &'static str, qa0: f64, formed: &'static str, mut v: Vec<f64>) -> Self {
        v.sort_by(f64::total_cmp);
        let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
        let below = v.iter().filter(|&&x| x < BARRIER_FLOOR).count() as f64 / v.len() as f64;
        Self {
            model,
            qa0,
            s0: qa0 - s0_offset(1.5, 10.0),
            formed,
            barriers: v.len(),
            median: q(0.5),
            q1: q(0.25),
            q3: q(0.75),
            fraction_below_floor: below,
            largest: v[v.len() - 1],
        }
    }
}

/// The three panels (a: fractions below the floor, b: medians and the 2D largest, c: every 2D
/// barrier by class) over the q_a0 `grid`, up to `top`, with the reference lines and the legend.
fn draw(grid: &[f64], top: f64, [a, med, c]: [&[Series]; 3], refs: &dyn Fn() -> Vec<Reference>) -> Result<String> {
    let (q_lo, q_hi) = (grid[0] - 0.05, grid[grid.len() - 1] + 0.08);
    let legend = entries(a.iter().chain(med), &refs());
    let svg = row_figure(TWO_COLUMNS, 2.4, 3, &legend, &[], |panels| {
        draw_panel(
            &panels[0],
            &Panel::new(
                "a",
                "target shape index q_a^0",
                "fraction of barriers below 10⁻³ w_0",
                (q_lo, q_hi),
                (-0.02, 1.25),
            ),
            a,
            &[],
        )
        .map_err(plot_error)?;
        draw_panel(
            &panels[1],
            &Panel::new(
                "b",
                "target shape index q_a^0",
                "δw/w_0 (≤ 10⁻⁹ at 10⁻⁹)",
                (q_lo, q_hi),
                (DRAW_FLOOR / 3.0, top * 5.0),
            )
            .log_y(true),
            med,
            &refs(),
        )
        .map_err(plot_error)?;
        draw_panel(
            &panels[2],
            &Panel::new(
                "c",
                "target shape index q_a^0",
                "2D barrier δw/w_0 (≤ 10⁻⁹ at 10⁻⁹)",
                (q_lo, q_hi),
                (DRAW_FLOOR / 3.0, top * 5.0),
            )
            .log_y(true),
            c,
            &refs(),
        )
        .map_err(plot_error)?;
        Ok(())
    })?;
    Ok(svg)
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let st = RigidityStudy::of(inputs.preset);
    let mut all: Vec<ClassedBarrier> = Vec::new();
    let (scenes, results) = inputs.part("")?;
    for (s, r) in scenes.into_iter().zip(results) {
        all.extend(classed_barriers(s, r)?);
    }
    let junctions: Vec<JunctionRow> = all.iter().map(JunctionRow::of).collect();
    let grid = st.barrier_grid();
    let mut summary_table = Vec::new();
    let of = |model: &str, q: f64, lo: usize, hi: usize| -> Vec<f64> {
        all.iter()
            .filter(|b| b.model == model && b.qa0 == q && b.formed >= lo && b.formed <= hi && b.dw4.is_finite())
            .map(|b| b.dw4)
            .collect()
    };
    let (mut a, mut med) = (Vec::new(), Vec::new());
    for (label, class, lo, hi, color) in CLASSES {
        let mut pts = Vec::new();
        for &q in &grid {
            let v = of("2d_ape", q, lo, hi);
            if v.is_empty() {
                continue;
            }
            let row = SummaryRow::of("2d_ape", q, class, v);
            pts.push((q, row.fraction_below_floor));
            summary_table.push(row);
        }
        a.push(Series::new(label, color, Mark::Line, pts));
    }
    for (model, label, color, mark) in
        [("2d_ape", "2D", RGBColor(40, 40, 40), Mark::DashedHollow), ("3d", "3D", RGBColor(30, 140, 60), Mark::Line)]
    {
        let (mut frac, mut m, mut top) = (Vec::new(), Vec::new(), Vec::new());
        for &q in &grid {
            let v = of(model, q, 0, usize::MAX);
            if v.is_empty() {
                continue;
            }
            let row = SummaryRow::of(model, q, "all", v);
            frac.push((q, row.fraction_below_floor));
            m.push((q, row.median.max(DRAW_FLOOR)));
            top.push((q, row.largest.max(DRAW_FLOOR)));
            summary_table.push(row);
        }
        a.push(Series::new(format!("{label}, every junction (a, b: median)"), color, mark, frac));
        med.push(Series::new(format!("{label}, every junction (a, b: median)"), color, mark, m));
        if model == "2d_ape" {
            med.push(Series::new("2D: the largest barrier (b)", RGBColor(210, 70, 60), Mark::Hollow, top));
        }
    }
    let c: Vec<Series> = CLASSES
        .iter()
        .enumerate()
        .map(|(k, &(_, _, lo, hi, color))| {
            Series::new(
                String::new(),
                color,
                Mark::Points,
                all.iter()
                    .filter(|b| b.model == "2d_ape" && b.formed >= lo && b.formed <= hi && b.dw4.is_finite())
                    .map(|b| (b.qa0 + 0.008 * (k as f64 - 1.5), b.dw4.max(DRAW_FLOOR)))
                    .collect(),
            )
        })
        .collect();
    let off = s0_offset(1.5, 10.0);
    let refs = || -> Vec<Reference> {
        [(5, "s_0 = 3.81, pentagon", (4, 3)), (4, "s_0 = 4, square", (1, 3)), (3, "s_0 = 4.56, triangle", (8, 3))]
            .into_iter()
            .map(|(n, label, dash)| Reference {
                x: regular_shape_index(n) + off,
                label: label.into(),
                dash,
                color: BLACK,
            })
            .collect()
    };
    let top = all.iter().map(|b| b.dw4).filter(|x| x.is_finite()).fold(1.0, f64::max);
    let svg = draw(&grid, top, [&a, &med, &c], &refs)?;
    Ok(Rendered::tables(svg, [("junctions", to_csv(&junctions)?), ("summary", to_csv(&summary_table)?)]))
}

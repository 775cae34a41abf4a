//! Shared Lewis-law data and panel of Fig. 2 and S5: per run, the law on each side, its CSV rows
//! and its series (means with standard-deviation bars, disc areas proportional to the
//! frequency of n, and the fit, as the paper draws them).

use super::plot_error;
use super::print::{draw_panel, Area, Entry, Key, Mark, Panel, Series, APICAL, BASAL};
use crate::observables::{lewis_laws, LewisLaw};
use crate::scene::RunResult;
use anyhow::Result;
use serde::Serialize;

/// A row of the Lewis tables (`fig2.csv`, `figS5.csv`): the cells with n sides on one side of
/// one run, their area relative to the side's mean, and the side's fitted law (docs/data.md).
#[derive(Default, Serialize)]
pub struct LewisRow {
    qa0: f64,
    side: &'static str,
    n: usize,
    count: usize,
    area_mean: f64,
    area_sd: f64,
    n0: f64,
    slope: f64,
}

/// The apical and basal Lewis laws of a run's end state.
pub fn laws(r: &RunResult) -> Result<(LewisLaw, LewisLaw)> {
    Ok(lewis_laws(&r.state.clone().into_computed_tissue()?))
}

/// Disc radius (pixels) of a side count held by `fraction` of the cells: area ∝ frequency.
fn radius(fraction: f64) -> f64 {
    (16.0 * fraction.sqrt()).max(1.5)
}

/// The disc-size key of the legend: 10 % and 40 % of the cells.
pub fn disc_entries() -> Vec<Entry> {
    [0.1, 0.4]
        .iter()
        .map(|&f| Entry {
            label: format!("{:.0} % of the cells", 100.0 * f),
            color: plotters::prelude::RGBColor(110, 110, 110),
            key: Key::Disc(radius(f).round() as u32),
            marker: None,
            band: false,
        })
        .collect()
}

/// Appends the table rows of one run and returns the plotted series: per side the fit line, the
/// means with bars and the discs, sides offset a little so that their bars do not overlap.
/// Also the fitted n0 of the two sides.
pub fn rows(table: &mut Vec<LewisRow>, qa0: f64, r: &RunResult) -> Result<(Vec<Series>, [f64; 2])> {
    let (a, b) = laws(r)?;
    let n0 = [a.n0, b.n0];
    let mut out = Vec::new();
    let ns = a.by_sides.iter().chain(&b.by_sides).map(|p| p.sides as f64);
    let (lo, hi) = ns.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), n| (l.min(n), h.max(n)));
    for (k, (side, law, color)) in [("apical", a, APICAL), ("basal", b, BASAL)].into_iter().enumerate() {
        let total: usize = law.by_sides.iter().map(|p| p.count).sum();
        for p in &law.by_sides {
            let m = p.relative_area;
            table.push(LewisRow {
                qa0,
                side,
                n: p.sides,
                count: p.count,
                area_mean: m.mean,
                area_sd: m.sd,
                n0: law.n0,
                slope: law.slope,
            });
        }
        let off = if k == 0 { -0.08 } else { 0.08 };
        let fit = [lo - 0.5, hi + 0.5].map(|n| (n, 1.0 + law.slope * (n - 6.0)));
        out.push(Series::new("", color, Mark::Rule, fit.to_vec()));
        let pts = law.by_sides.iter().map(|p| (p.sides as f64 + off, p.relative_area.mean)).collect();
        out.push(
            Series::new(side, color, Mark::Points, pts)
                .errors(law.by_sides.iter().map(|p| p.relative_area.sd).collect())
                .radii(law.by_sides.iter().map(|p| radius(p.count as f64 / total.max(1) as f64)).collect()),
        );
    }
    Ok((out, n0))
}

/// A panel title: its q_a0, and the two fitted n0 where they are finite numbers a reader can
/// use (where the law is flat, n0 runs off to ±∞ and the CSV holds it).
pub fn title(qa0: f64, [a, b]: [f64; 2]) -> String {
    if a.abs() < 50.0 && b.abs() < 50.0 {
        format!("q_a^0 = {qa0}; n_0 = {a:.1}, {b:.1}").replace('-', "−")
    } else {
        format!("q_a^0 = {qa0}")
    }
}

/// A Lewis-law panel: relative area against n with its letter and title.
pub fn panel(area: &Area, letter: &str, title: &str, series: &[Series]) -> Result<()> {
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (nlo, nhi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), n| (l.min(n), h.max(n)));
    let bars = series.iter().filter_map(|s| s.errors.as_ref().map(|e| (s, e)));
    let ys = bars.flat_map(|(s, e)| s.points.iter().zip(e).flat_map(|(p, e)| [p.1 - e, p.1 + e]));
    let (ylo, yhi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| (l.min(y), h.max(y)));
    let x = ((nlo + 0.4).round() - 0.7, (nhi - 0.4).round() + 0.7);
    let p =
        Panel::new(letter, "number of sides n", "mean area A(n)/Ā", x, ((ylo - 0.05).min(0.6), (yhi + 0.05).max(1.4)))
            .title(title);
    draw_panel(area, &p, series, &[]).map_err(plot_error)
}

/// The note under a Lewis-law figure.
pub const NOTE: &str = "bars: standard deviation over the cells with n sides; disc area ∝ frequency of n; lines: Lewis-law fits A(n)/Ā = (n − n_0)/(6 − n_0), n = 4 excluded; n_0 apical, basal";

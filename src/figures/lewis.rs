//! Shared Lewis-law data of Fig. 2 and S5: per run, the law on each side and its CSV rows.

use super::plot::{LewisSeries, APICAL, BASAL};
use crate::observables::{lewis_laws, LewisLaw};
use crate::scene::RunResult;
use anyhow::Result;
use std::fmt::Write;

/// CSV header of the Lewis rows.
pub const HEADER: &str = "qa0,side,n,count,area_mean,area_sd,n0,slope\n";

/// The apical and basal Lewis laws of a run's end state.
pub fn laws(r: &RunResult) -> Result<(LewisLaw, LewisLaw)> {
    Ok(lewis_laws(&r.state.clone().into_computed_tissue()?))
}

/// Appends the CSV rows of one run and returns the two plotted series.
pub fn rows(csv: &mut String, qa0: f64, r: &RunResult) -> Result<Vec<LewisSeries>> {
    let (a, b) = laws(r)?;
    let mut out = Vec::new();
    for (side, law, color) in [("apical", a, APICAL), ("basal", b, BASAL)] {
        for p in &law.by_sides {
            let m = p.relative_area;
            writeln!(csv, "{qa0},{side},{},{},{},{},{},{}", p.sides, p.count, m.mean, m.sd, law.n0, law.slope)?;
        }
        out.push(LewisSeries {
            label: format!("{side}, n₀ = {:.2}", law.n0),
            color,
            points: law.by_sides.iter().map(|p| (p.sides, p.count, p.relative_area.mean, p.relative_area.sd)).collect(),
            slope: law.slope,
        });
    }
    Ok(out)
}

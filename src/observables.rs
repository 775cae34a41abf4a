//! Reduced observables of a tissue: the numbers the figures plot and the snapshots guard.

use crate::geometry::{measure_all, CellGeometry};
use crate::state::Tissue;
use serde::{Deserialize, Serialize};

/// Mean and standard deviation (population, over cells).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub sd: f64,
}

impl MeanSd {
    /// Mean and population standard deviation of `xs` (two-pass, fixed order).
    pub fn of(xs: impl Iterator<Item = f64> + Clone) -> Self {
        let n = xs.clone().count() as f64;
        let mean = xs.clone().sum::<f64>() / n;
        let var = xs.map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
        Self { mean, sd: var.sqrt() }
    }
}

/// Cell-shape summary of a tissue (SPEC §5, shape relaxation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeSummary {
    /// Apical shape index `q_a` over cells.
    pub qa: MeanSd,
    /// Basal shape index `q_b` over cells.
    pub qb: MeanSd,
    /// Cell volume over cells.
    pub volume: MeanSd,
    /// Non-hexagonal fraction ρ.
    pub rho: f64,
    /// Number of cells with each side count (index = sides).
    pub side_histogram: Vec<usize>,
}

impl ShapeSummary {
    /// Measures the tissue.
    pub fn of(t: &Tissue) -> Self {
        Self::from_cells(&measure_all(t))
    }

    /// Summarises measured cells.
    pub fn from_cells(cells: &[CellGeometry]) -> Self {
        let max_sides = cells.iter().map(|c| c.sides).max().unwrap_or(0);
        let mut hist = vec![0; max_sides + 1];
        for c in cells {
            hist[c.sides] += 1;
        }
        let non_hex = cells.iter().filter(|c| c.sides != 6).count();
        Self {
            qa: MeanSd::of(cells.iter().map(CellGeometry::apical_shape_index)),
            qb: MeanSd::of(cells.iter().map(CellGeometry::basal_shape_index)),
            volume: MeanSd::of(cells.iter().map(|c| c.volume)),
            rho: non_hex as f64 / cells.len() as f64,
            side_histogram: hist,
        }
    }
}

/// Number of cells whose apical polygon intersects itself (non-adjacent edges cross): the
/// self-overlap observable of Fig. S1.
pub fn self_overlapping_cells(t: &Tissue) -> usize {
    (0..t.n_cells())
        .filter(|&c| {
            let pts: Vec<[f64; 2]> = t.cell_points(c).map(|p| [p[0], p[1]]).collect();
            polygon_self_intersects(&pts)
        })
        .count()
}

/// Whether any two non-adjacent edges of a closed polygon properly intersect.
pub fn polygon_self_intersects(p: &[[f64; 2]]) -> bool {
    let n = p.len();
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                return true;
            }
        }
    }
    false
}

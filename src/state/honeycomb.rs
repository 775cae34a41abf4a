//! The regular honeycomb every protocol starts from.

use super::{PeriodicBox, Tissue};
use crate::error::StateError;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// Edge of the regular hexagon of unit volume at height `h0`: `l0 = sqrt(2 / (3·sqrt(3)·h0))`.
pub fn hexagon_edge(h0: f64) -> f64 {
    (2.0 / (3.0 * 3f64.sqrt() * h0)).sqrt()
}

/// A honeycomb tissue: `nx × ny` regular hexagonal prisms of unit volume at height `h0`,
/// optionally with every coordinate perturbed uniformly in `±jitter` (seeded ChaCha8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoneycombSpec {
    /// Cells along x (at least 3).
    pub nx: usize,
    /// Rows of cells along y (even, at least 4).
    pub ny: usize,
    /// Tissue height.
    pub h0: f64,
    /// Half-width of the uniform perturbation of every coordinate.
    pub jitter: f64,
    /// Seed of the perturbation.
    pub seed: u64,
}

impl HoneycombSpec {
    /// An unperturbed honeycomb.
    pub fn regular(nx: usize, ny: usize, h0: f64) -> Self {
        Self { nx, ny, h0, jitter: 0.0, seed: 0 }
    }
}

/// The most cells a tissue may have: 2²⁰ (1024 × 1024, about a gigabyte of compiled topology and
/// kernel buffers; the paper's largest tissue has 1024 cells).
pub const MAX_CELLS: usize = 1 << 20;

impl HoneycombSpec {
    /// Checks every field: nx ≥ 3, ny even ≥ 4, nx·ny ≤ `MAX_CELLS` (2²⁰), h0 in [`super::H0_RANGE`],
    /// 0 ≤ jitter < l0/4. Nothing is allocated before this passes.
    pub fn validate(&self) -> Result<(), StateError> {
        let HoneycombSpec { nx, ny, h0, jitter, .. } = *self;
        if nx < 3 {
            return Err(StateError::OutOfRange { field: "nx", value: nx as f64, allowed: "an integer >= 3" });
        }
        if ny < 4 || ny % 2 != 0 {
            return Err(StateError::OutOfRange { field: "ny", value: ny as f64, allowed: "an even integer >= 4" });
        }
        if nx.checked_mul(ny).is_none_or(|n| n > MAX_CELLS) {
            return Err(StateError::OutOfRange {
                field: "nx × ny",
                value: nx as f64 * ny as f64,
                allowed: "at most 2^20 = 1048576 cells",
            });
        }
        super::tissue::check_h0("h0", h0)?;
        let l0 = hexagon_edge(h0);
        if !(jitter.is_finite() && (0.0..0.25 * l0).contains(&jitter)) {
            return Err(StateError::OutOfRange { field: "jitter", value: jitter, allowed: "0 <= jitter < l0/4" });
        }
        Ok(())
    }
}

/// Builds the honeycomb of `spec`: pointy-top hexagons, box `L_x = n_x·sqrt(3)·l0`,
/// `L_y = n_y·1.5·l0`, cells numbered row by row, rings counter-clockwise.
pub fn honeycomb(spec: &HoneycombSpec) -> Result<Tissue, StateError> {
    spec.validate()?;
    let HoneycombSpec { nx, ny, h0, jitter, seed } = *spec;
    let l0 = hexagon_edge(h0);
    let w = 3f64.sqrt() * l0;
    let bx = PeriodicBox::new(nx as f64 * w, ny as f64 * 1.5 * l0);
    // An offset keeps every vertex off the box edges so that wrapping is unambiguous.
    let (ox, oy) = (0.25 * w, 0.5 * l0);
    let key_scale = 1e-3 * l0;
    let mut index: BTreeMap<(i64, i64), u32> = BTreeMap::new();
    let mut columns: Vec<[f64; 4]> = Vec::with_capacity(2 * nx * ny);
    let mut cells = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let cx = (i as f64 + 0.5 + 0.5 * (j % 2) as f64) * w + ox;
            let cy = (j as f64 + 0.5) * 1.5 * l0 + oy;
            let mut ring = Vec::with_capacity(6);
            for k in 0..6 {
                let theta = std::f64::consts::PI / 6.0 + k as f64 * std::f64::consts::PI / 3.0;
                let x = (cx + l0 * theta.cos()).rem_euclid(bx.lx);
                let y = (cy + l0 * theta.sin()).rem_euclid(bx.ly);
                let key = ((x / key_scale).round() as i64, (y / key_scale).round() as i64);
                let id = *index.entry(key).or_insert_with(|| {
                    columns.push([x, y, x, y]);
                    (columns.len() - 1) as u32
                });
                ring.push(id);
            }
            cells.push(ring);
        }
    }
    if jitter > 0.0 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for v in columns.iter_mut().flatten() {
            *v += rng.random_range(-jitter..=jitter);
        }
    }
    Tissue::new(bx, h0, columns, cells)
}

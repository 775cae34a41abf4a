//! JSON state files.
//!
//! Layout: `{"box": [Lx, Ly], "h0": h, "columns": [[xa, ya, xb, yb], ...], "cells": [[c0, c1, ...], ...]}`
//! with rings counter-clockwise seen from +z. Optional `"junction_tensions"` holds one γ per junction
//! in the order the topology lists them; optional `"spare_columns"` lists the columns no cell uses
//! (spares of pending 4-fold columns), any other unused column is refused. Unknown fields (provenance, notes) are kept out of the
//! physics and ignored on load.

use super::{PeriodicBox, Tissue};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The serialised form of a tissue.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateFile {
    /// `[Lx, Ly]`.
    #[serde(rename = "box")]
    pub bbox: [f64; 2],
    /// Tissue height.
    pub h0: f64,
    /// Vertex columns `[x_a, y_a, x_b, y_b]`.
    pub columns: Vec<[f64; 4]>,
    /// Cell rings, counter-clockwise from +z.
    pub cells: Vec<Vec<u32>>,
    /// Columns no cell uses: the spares of pending 4-fold columns (a state saved between a T1's
    /// merge and its resolution). Any other unused column is refused on load.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spare_columns: Vec<u32>,
    /// Optional per-junction line tensions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub junction_tensions: Option<Vec<f64>>,
    /// Free-form provenance written by the suite (ignored on load).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

impl StateFile {
    /// The state of a tissue, with optional provenance. Junction tensions are written in the
    /// order of a compiled topology (the order loading gives them), whatever local topology
    /// edits did to the tissue's own order.
    pub fn from_tissue(t: &Tissue, provenance: Option<serde_json::Value>) -> Self {
        if !t.is_canonical() {
            let mut c = t.clone();
            c.canonicalize();
            return Self::from_tissue(&c, provenance);
        }
        let bx = t.periodic_box();
        Self {
            bbox: [bx.lx, bx.ly],
            h0: t.h0(),
            columns: t.columns().to_vec(),
            cells: t.cells().to_vec(),
            spare_columns: unused_columns(t.n_columns(), t.cells()),
            junction_tensions: t.junction_tensions().map(<[f64]>::to_vec),
            provenance,
        }
    }

    /// Validates and builds the tissue: see [`Tissue::new`], and every column is used by a cell
    /// or listed in [`StateFile::spare_columns`], not both.
    pub fn into_tissue(self) -> Result<Tissue, crate::error::StateError> {
        use crate::error::StateError;
        if self.cells.is_empty() {
            return Err(StateError::NoCells);
        }
        let n = self.columns.len();
        let mut listed = vec![false; n];
        for &s in &self.spare_columns {
            match listed.get_mut(s as usize) {
                None => return Err(StateError::BadSpare { column: s as usize, reason: "does not exist" }),
                Some(true) => return Err(StateError::BadSpare { column: s as usize, reason: "is listed twice" }),
                Some(l) => *l = true,
            }
        }
        // (Out-of-range ring entries are named by Tissue::new.)
        if self.cells.iter().flatten().all(|&k| (k as usize) < n) {
            let unused = unused_columns(n, &self.cells);
            let mut is_unused = vec![false; n];
            for &k in &unused {
                is_unused[k as usize] = true;
            }
            if let Some(&s) = self.spare_columns.iter().find(|&&s| !is_unused[s as usize]) {
                return Err(StateError::BadSpare {
                    column: s as usize,
                    reason: "is used by a cell, so it is not a spare",
                });
            }
            if let Some(&k) = unused.iter().find(|&&k| !listed[k as usize]) {
                return Err(StateError::UnusedColumn { column: k as usize });
            }
        }
        let mut t = Tissue::new(PeriodicBox::new(self.bbox[0], self.bbox[1]), self.h0, self.columns, self.cells)?;
        t.set_junction_tensions(self.junction_tensions)?;
        Ok(t)
    }
}

/// The columns no ring uses, in increasing order.
fn unused_columns(n_columns: usize, cells: &[Vec<u32>]) -> Vec<u32> {
    let mut used = vec![false; n_columns];
    for &k in cells.iter().flatten() {
        if let Some(u) = used.get_mut(k as usize) {
            *u = true;
        }
    }
    (0..n_columns as u32).filter(|&k| !used[k as usize]).collect()
}

/// Reads and validates a state file.
pub fn load_state(path: &Path) -> Result<Tissue> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading state file {}", path.display()))?;
    let file: StateFile =
        serde_json::from_str(&text).with_context(|| format!("parsing state file {}", path.display()))?;
    file.into_tissue().with_context(|| format!("invalid state file {}", path.display()))
}

/// Writes a state file atomically (temporary file in the same folder, then rename).
pub fn save_state(path: &Path, tissue: &Tissue, provenance: Option<serde_json::Value>) -> Result<()> {
    let file = StateFile::from_tissue(tissue, provenance);
    let text = serde_json::to_string(&file)?;
    crate::io_util::write_atomic(path, text.as_bytes())
}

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
            spare_columns: (0..t.n_columns() as u32).filter(|&k| t.topology().column_degree[k as usize] == 0).collect(),
            junction_tensions: t.junction_tensions().map(<[f64]>::to_vec),
            provenance,
        }
    }

    /// Validates and builds the tissue: see [`Tissue::new`], and every column is used by a cell
    /// or listed in [`StateFile::spare_columns`], not both.
    pub fn into_tissue(self) -> Result<Tissue, crate::error::StateError> {
        self.build(Tissue::new)
    }

    /// [`StateFile::into_tissue`] for a state the engine computed (a run's end state from the
    /// cache), which may hold cells squeezed through zero area: see [`Tissue::from_computed`].
    pub fn into_computed_tissue(self) -> Result<Tissue, crate::error::StateError> {
        self.build(Tissue::from_computed)
    }

    fn build(
        self,
        tissue: impl FnOnce(PeriodicBox, f64, Vec<[f64; 4]>, Vec<Vec<u32>>) -> Result<Tissue, crate::error::StateError>,
    ) -> Result<Tissue, crate::error::StateError> {
        use crate::error::StateError;
        let spares = self.spare_columns;
        let mut t = tissue(PeriodicBox::new(self.bbox[0], self.bbox[1]), self.h0, self.columns, self.cells)?;
        // A column's degree is the number of cells using it.
        let degree = &t.topology().column_degree;
        let mut listed = vec![false; degree.len()];
        for &s in &spares {
            let k = s as usize;
            let fault = match degree.get(k) {
                None => Some("does not exist"),
                Some(_) if listed[k] => Some("is listed twice"),
                Some(&d) if d > 0 => Some("is used by a cell, so it is not a spare"),
                Some(_) => None,
            };
            if let Some(reason) = fault {
                return Err(StateError::BadSpare { column: k, reason });
            }
            listed[k] = true;
        }
        if let Some(k) = (0..degree.len()).find(|&k| degree[k] == 0 && !listed[k]) {
            return Err(StateError::UnusedColumn { column: k });
        }
        t.set_junction_tensions(self.junction_tensions)?;
        Ok(t)
    }
}

/// Reads and validates a state file.
pub fn load_state(path: &Path) -> Result<Tissue> {
    Ok(load_state_with_provenance(path)?.0)
}

/// Reads and validates a state file, and returns its provenance too (the command and model that
/// wrote it, if the suite did).
pub fn load_state_with_provenance(path: &Path) -> Result<(Tissue, Option<serde_json::Value>)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading state file {}", path.display()))?;
    parse_state(&text, path)
}

/// Parses and validates the text of the state file at `path` (named in errors), and returns its
/// provenance too.
pub fn parse_state(text: &str, path: &Path) -> Result<(Tissue, Option<serde_json::Value>)> {
    let json = crate::io_util::without_bom(text);
    let mut file: StateFile =
        serde_json::from_str(json).with_context(|| format!("parsing state file {}", path.display()))?;
    let provenance = file.provenance.take();
    let tissue = file.into_tissue().with_context(|| format!("invalid state file {}", path.display()))?;
    Ok((tissue, provenance))
}

/// Writes a state file atomically (temporary file in the same folder, then rename).
pub fn save_state(path: &Path, tissue: &Tissue, provenance: Option<serde_json::Value>) -> Result<()> {
    let file = StateFile::from_tissue(tissue, provenance);
    let text = serde_json::to_string(&file)?;
    crate::io_util::write_atomic(path, text.as_bytes())
}

//! Paired apical–basal T1 transitions through 4-fold columns (docs/model.md §3), as operations on the
//! tissue's rings. When to perform them is the dynamics' business ([`crate::dynamics::TissueDynamics`]).
//!
//! A junction `u → v` (cell `c0` on its left, `c1` on its right, `e_u` and `e_v` the third cells
//! at its two ends) **merges** into one 4-fold column: `u` is kept at the midpoints of the old
//! apical and basal edges, `v` becomes a spare; `c0` and `c1` lose a side. Around the 4-fold
//! column the cells are, counter-clockwise, `c0, e_u, c1, e_v`. It **resolves** into the new
//! topology: `e_u` and `e_v` become neighbours through a new junction `w1 → w2` (`w1 = u` stays in
//! `c0`, `w2` = the spare goes to `c1`), whose basal points lie `split` apart along the normal of
//! the old junction, centred on the 4-fold basal point, each apical point keeping the 4-fold
//! column's apical–basal offset. `e_u` and `e_v` gain a side: 6,6,6,6 → 5,5,7,7.

use super::{JunctionEdit, Tissue};
use crate::error::StateError;
use serde::{Deserialize, Serialize};

/// A 4-fold column waiting to be resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FourFold {
    /// The 4-fold column (`u` of the merged junction).
    pub column: u32,
    /// The spare column (`v`), unused until the resolution reuses it.
    pub spare: u32,
    /// `[c0, c1]`: the cells the old junction separated.
    pub separated: [u32; 2],
    /// `[e_u, e_v]`: the cells that become neighbours at resolution.
    pub joined: [u32; 2],
    /// Unit normal of the old junction pointing into `c0` (left of `u → v`, basal edge).
    pub normal: [f64; 2],
    /// Time of the merge.
    pub since: f64,
}

/// Why a junction was not merged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum T1Refusal {
    /// An end of the junction is already 4-fold (or otherwise not 3-fold).
    #[error("junction {0}: an end is not a 3-fold column")]
    NotThreeFold(usize),
    /// A cell would be left with fewer than 3 sides.
    #[error("junction {junction}: cell {cell} has only 3 sides")]
    Triangle {
        /// Junction index.
        junction: usize,
        /// The triangular cell.
        cell: u32,
    },
    /// The cells at the two ends coincide (tiny periodic tissues).
    #[error("junction {0}: the same cell sits at both ends")]
    SameEnds(usize),
    /// The merged rings would not be a valid tissue (a ring winding around a small periodic box).
    #[error("junction {junction}: the merge would leave an invalid tissue: {reason}")]
    Geometry {
        /// Junction index.
        junction: usize,
        /// What the topology compiler refused.
        reason: crate::error::StateError,
    },
}

impl Tissue {
    /// Cells incident to every column (in ring order of the cells).
    pub fn column_cells(&self) -> Vec<Vec<u32>> {
        let mut cc = vec![Vec::with_capacity(3); self.n_columns()];
        for (c, ring) in self.cells().iter().enumerate() {
            for &col in ring {
                cc[col as usize].push(c as u32);
            }
        }
        cc
    }

    /// Merges junction `j` into a 4-fold column at time `t`. Junction tensions, if present, follow
    /// their junctions. Returns the 4-fold record and how the junction list changed (junction `j`
    /// removed, the last junction taking its index). The topology is edited locally: the cost
    /// does not depend on the tissue's size.
    pub fn merge_junction(&mut self, j: usize, t: f64) -> Result<(FourFold, JunctionEdit), T1Refusal> {
        let topo = self.topology();
        let jn = topo.junctions[j];
        let [u, v] = jn.cols;
        let [c0, c1] = jn.cells;
        if topo.column_degree[u as usize] != 3 || topo.column_degree[v as usize] != 3 {
            return Err(T1Refusal::NotThreeFold(j));
        }
        for c in [c0, c1] {
            if self.cells()[c as usize].len() <= 3 {
                return Err(T1Refusal::Triangle { junction: j, cell: c });
            }
        }
        // In c0's ring the edge u → v is junction j: the edge entering u is shared with e_u, the
        // edge leaving v with e_v.
        let ring = topo.ring(c0 as usize);
        let n = ring.len();
        let k = ring.clone().position(|e| topo.ring_junction[e] == j as u32).expect("c0 holds junction j");
        let other = |e: usize| {
            let jj = topo.junctions[topo.ring_junction[e] as usize];
            if jj.cells[0] == c0 {
                jj.cells[1]
            } else {
                jj.cells[0]
            }
        };
        let (eu, ev) = (other(ring.start + (k + n - 1) % n), other(ring.start + (k + 1) % n));
        if eu == ev || eu == c1 || ev == c1 {
            return Err(T1Refusal::SameEnds(j));
        }
        // Geometry: u moves to the midpoints; the normal points into c0 (left of u → v).
        let (pu, pv) = (self.columns()[u as usize], self.columns()[v as usize]);
        let s = jn.shift;
        let (bx, by) = (pv[2] + s[0] - pu[2], pv[3] + s[1] - pu[3]);
        let bl = bx.hypot(by).max(f64::MIN_POSITIVE);
        let normal = [-by / bl, bx / bl];
        let merged = [
            0.5 * (pu[0] + pv[0] + s[0]),
            0.5 * (pu[1] + pv[1] + s[1]),
            0.5 * (pu[2] + pv[2] + s[0]),
            0.5 * (pu[3] + pv[3] + s[1]),
        ];
        let mut edits = Vec::with_capacity(3);
        for c in [c0, c1] {
            let mut r = self.cells()[c as usize].clone();
            r.retain(|&x| x != v);
            edits.push((c, r));
        }
        let r = self.cells()[ev as usize].iter().map(|&x| if x == v { u } else { x }).collect();
        edits.push((ev, r));
        let rename = |k: (u32, u32)| {
            if k.0 == v {
                (u, k.1)
            } else if k.1 == v {
                (k.0, u)
            } else {
                k
            }
        };
        // A refused edit changes nothing (see `edit_rings`); it happens only in tissues so small that
        // a cell's ring can wind around the box.
        let edit = self
            .edit_rings(edits, &rename, &[(u, merged)])
            .map_err(|reason| T1Refusal::Geometry { junction: j, reason })?;
        let ff = FourFold { column: u, spare: v, separated: [c0, c1], joined: [eu, ev], normal, since: t };
        Ok((ff, edit))
    }

    /// Resolves a 4-fold column into the new topology (module docs). The new junction is
    /// appended to the junction list; its tension, if the tissue has tensions, is drawn with
    /// `fresh`. The topology is edited locally, as by [`Tissue::merge_junction`].
    pub fn resolve_four_fold(
        &mut self,
        ff: &FourFold,
        split: f64,
        fresh: &mut dyn FnMut() -> f64,
    ) -> Result<JunctionEdit, StateError> {
        let (w, w2) = (ff.column, ff.spare);
        let [_, c1] = ff.separated;
        let [eu, ev] = ff.joined;
        // c1's neighbours of w: their junctions move to w2.
        let mut ring1 = self.cells()[c1 as usize].clone();
        let k = ring1.iter().position(|&x| x == w).expect("c1 holds the 4-fold column");
        let n1 = ring1.len();
        let (before, after) = (ring1[(k + n1 - 1) % n1], ring1[(k + 1) % n1]);
        ring1[k] = w2;
        let mut ring_u = self.cells()[eu as usize].clone();
        let ku = ring_u.iter().position(|&x| x == w).expect("e_u holds the 4-fold column");
        ring_u.insert(ku, w2);
        let mut ring_v = self.cells()[ev as usize].clone();
        let kv = ring_v.iter().position(|&x| x == w).expect("e_v holds the 4-fold column");
        ring_v.insert(kv + 1, w2);
        let edits = vec![(c1, ring1), (eu, ring_u), (ev, ring_v)];
        let p = self.columns()[w as usize];
        let h = 0.5 * split;
        let (ox, oy) = (p[0] - p[2], p[1] - p[3]);
        let b1 = [p[2] + h * ff.normal[0], p[3] + h * ff.normal[1]];
        let b2 = [p[2] - h * ff.normal[0], p[3] - h * ff.normal[1]];
        let rename = move |k: (u32, u32)| {
            let other = if k.0 == w {
                k.1
            } else if k.1 == w {
                k.0
            } else {
                return k;
            };
            if other == before || other == after {
                if k.0 == w {
                    (w2, k.1)
                } else {
                    (k.0, w2)
                }
            } else {
                k
            }
        };
        let edit = self.edit_rings(
            edits,
            &rename,
            &[(w, [b1[0] + ox, b1[1] + oy, b1[0], b1[1]]), (w2, [b2[0] + ox, b2[1] + oy, b2[0], b2[1]])],
        )?;
        let n = self.n_junctions();
        if let Some(g) = self.junction_tensions_mut() {
            for k in n - edit.created as usize..n {
                g[k] = fresh();
            }
        }
        Ok(edit)
    }

    /// Live columns: those some cell uses (spares of 4-fold columns are not).
    pub fn live_columns(&self) -> usize {
        self.column_cells().iter().filter(|c| !c.is_empty()).count()
    }
}

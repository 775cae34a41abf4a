//! Local edits of a compiled [`Topology`]: a change of a few cells' rings (a T1 merge or the
//! resolution of a 4-fold column) updates only what those cells and their junctions touch, so
//! its cost does not grow with the tissue.
//!
//! What an edit keeps and what it changes is stated at [`Topology`]; [`Topology::verify`] checks
//! the result against a fresh compile.

use super::{JunctionLanes, PeriodicBox, Topology, LANES};
use crate::error::StateError;

/// How an edit changed the junction list, for replaying it on per-junction data (line
/// tensions, previous lengths). Junctions not named here keep their index.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct JunctionEdit {
    /// Indices removed, in the order of removal; each removal takes the then last junction into
    /// the freed index (`Vec::swap_remove`).
    pub removed: Vec<u32>,
    /// Number of new junctions, appended after the removals.
    pub created: u32,
}

impl JunctionEdit {
    /// Replays the edit on per-junction data: the removals as `swap_remove`s, then one
    /// `fresh(index)` per new junction, in index order.
    pub fn apply<T>(&self, data: &mut Vec<T>, mut fresh: impl FnMut(usize) -> T) {
        for &j in &self.removed {
            data.swap_remove(j as usize);
        }
        for _ in 0..self.created {
            let i = data.len();
            data.push(fresh(i));
        }
    }

    /// Where a junction that had index `j` before the edit is now (`None`: removed).
    pub fn follow(&self, mut j: u32, n_before: usize) -> Option<u32> {
        let mut n = n_before as u32;
        for &r in &self.removed {
            n -= 1;
            if j == r {
                return None;
            }
            if j == n {
                j = r;
            }
        }
        Some(j)
    }
}

/// An unordered column pair: the identity of a junction across an edit.
fn key((a, b): (u32, u32)) -> (u32, u32) {
    (a.min(b), a.max(b))
}

impl Topology {
    /// Updates the topology after the rings of the cells `edited` changed (`cells` holds every
    /// cell's new ring, `columns` the new positions). `rename` maps an old junction's column pair
    /// to its name after the edit (a merge renames the spare column to the 4-fold one). Old
    /// junctions of the edited cells whose renamed pair is no longer an edge are removed; edges
    /// of edited cells that were no junction are new junctions.
    ///
    /// The edit is validated before anything changes ([`Topology::check_edit`]): on an error the
    /// topology is untouched.
    pub(crate) fn edit_cells(
        &mut self,
        bx: &PeriodicBox,
        columns: &[[f64; 4]],
        cells: &[Vec<u32>],
        edited: &[u32],
        rename: &dyn Fn((u32, u32)) -> (u32, u32),
    ) -> Result<JunctionEdit, StateError> {
        self.check_edit(bx, columns, cells, edited, rename)?;
        // The edited cells' junctions under their new names, and the edges the new rings have.
        let mut old = self.renamed_junctions(edited, rename);
        let wanted = |k: (u32, u32)| {
            edited.iter().any(|&c| {
                let r = &cells[c as usize];
                (0..r.len()).any(|i| key((r[i], r[(i + 1) % r.len()])) == k)
            })
        };
        let mut gone: Vec<u32> = old.iter().filter(|&&(k, _)| !wanted(k)).map(|&(_, j)| j).collect();
        gone.sort_unstable_by(|a, b| b.cmp(a));
        let mut edit = JunctionEdit { removed: Vec::with_capacity(gone.len()), created: 0 };
        self.remove_junctions(gone, &mut old, &mut edit);
        self.rewrite_rings(bx, columns, cells, edited);
        // Every edge of an edited ring: the renamed old junction, or a new one.
        let mut touched: Vec<u32> = Vec::with_capacity(old.len() + 2);
        for &c in edited {
            let c = c as usize;
            for e in self.ring(c) {
                if self.ring_junction[e] != u32::MAX {
                    continue;
                }
                let (a, b) = (self.ring_col[e], self.ring_col[self.next_entry(c, e)]);
                let existing = old.iter().find(|&&(k, _)| k == key((a, b))).map(|&(_, j)| j);
                let found = self.partner_candidates(&old, key((a, b)), edited).into_iter().find_map(|d| {
                    let d = d as usize;
                    self.ring(d)
                        .find(|&f| self.ring_col[f] == b && self.ring_col[self.next_entry(d, f)] == a)
                        .map(|f| (d, f))
                });
                let (d, f) = found.expect("checked");
                let j = match existing {
                    Some(j) => j,
                    None => {
                        self.junctions.push(Default::default());
                        self.junction_entry.push([0; 2]);
                        if self.junctions.len() > LANES * self.junction_lanes.len() {
                            self.junction_lanes.push(JunctionLanes::default());
                        }
                        edit.created += 1;
                        self.junctions.len() as u32 - 1
                    }
                };
                // As compiled: the lower-index cell is side 0 and names the columns in its order.
                let (cells2, cols, entry) = if c < d { ([c, d], [a, b], [e, f]) } else { ([d, c], [b, a], [f, e]) };
                let jn = &mut self.junctions[j as usize];
                jn.cells = cells2.map(|x| x as u32);
                jn.cols = cols;
                self.junction_entry[j as usize] = entry.map(|x| x as u32);
                for (s, &x) in entry.iter().enumerate() {
                    self.ring_junction[x] = j;
                    self.ring_side[x] = s as u8;
                }
                touched.push(j);
            }
        }
        let mut rows_to_write: Vec<u32> = edited.to_vec();
        for &j in &touched {
            self.derive_junction(bx, j as usize).expect("checked");
            self.write_junction_lane(j as usize);
            rows_to_write.extend_from_slice(&self.junctions[j as usize].cells);
        }
        // Cells whose side count changed move to a lane of a block of their new side count.
        for &c in edited {
            self.place_cell(c as usize);
        }
        if self.junctions.len() > self.side_stride as usize {
            // Outgrown: every volume slot moves (rare: junction counts change by a few per T1).
            self.side_stride = Self::stride_for(self.junctions.len());
            rows_to_write = (0..self.n_cells() as u32).collect();
        }
        rows_to_write.sort_unstable();
        rows_to_write.dedup();
        for c in rows_to_write {
            self.write_cell_rows(c as usize);
        }
        Ok(edit)
    }

    /// Removes junctions `gone` (in decreasing order), each by moving the last junction into its
    /// place, renaming it in `old` too; records them in `edit`.
    fn remove_junctions(&mut self, gone: Vec<u32>, old: &mut Vec<((u32, u32), u32)>, edit: &mut JunctionEdit) {
        for r in gone {
            old.retain(|&(_, s)| s != r);
            let last = self.junctions.len() as u32 - 1;
            if r != last {
                self.move_junction(last as usize, r as usize);
                for entry in old.iter_mut() {
                    if entry.1 == last {
                        entry.1 = r;
                    }
                }
            }
            self.clear_junction_lane(last as usize);
            self.junctions.pop();
            self.junction_entry.pop();
            if self.junctions.len() == LANES * (self.junction_lanes.len() - 1) {
                self.junction_lanes.pop();
            }
            edit.removed.push(r);
        }
    }

    /// The edited rings written afresh (moved to the end of the flat arrays if they outgrew
    /// their room), walked for images and reference points; their entries' junctions cleared.
    fn rewrite_rings(&mut self, bx: &PeriodicBox, columns: &[[f64; 4]], cells: &[Vec<u32>], edited: &[u32]) {
        for &c in edited {
            let c = c as usize;
            for e in self.ring(c) {
                self.column_degree[self.ring_col[e] as usize] -= 1;
                self.ring_junction[e] = u32::MAX;
                self.ring_side[e] = 0;
            }
            let ring = &cells[c];
            if ring.len() > self.ring_cap[c] as usize {
                let (start, cap) = (self.ring_col.len(), ring.len() + 2);
                self.ring_col.resize(start + cap, 0);
                self.ring_image.resize(start + cap, [0; 2]);
                self.ring_shift.resize(start + cap, [0.0; 2]);
                self.ring_junction.resize(start + cap, u32::MAX);
                self.ring_side.resize(start + cap, 0);
                self.ring_start[c] = start as u32;
                self.ring_cap[c] = cap as u32;
            }
            self.ring_len[c] = ring.len() as u32;
            let s = self.ring_start[c] as usize;
            self.ring_col[s..s + ring.len()].copy_from_slice(ring);
            for &col in ring {
                self.column_degree[col as usize] += 1;
            }
            self.walk_ring(bx, columns, c).expect("checked");
        }
    }

    /// Validates an edit (see [`Topology::edit_cells`]) without changing anything: every edited
    /// ring long enough, in range, not repeating a column, not winding; every edge of an edited
    /// ring paired with the reverse edge of another cell (an edited one, or a cell of the old
    /// junction it renames) that agrees on its periodic image.
    pub(crate) fn check_edit(
        &self,
        bx: &PeriodicBox,
        columns: &[[f64; 4]],
        cells: &[Vec<u32>],
        edited: &[u32],
        rename: &dyn Fn((u32, u32)) -> (u32, u32),
    ) -> Result<(), StateError> {
        let n_cols = columns.len();
        let mut images: Vec<Vec<[i32; 2]>> = Vec::with_capacity(edited.len());
        for &c in edited {
            let ring = &cells[c as usize];
            if ring.len() < 3 {
                return Err(StateError::ShortRing { cell: c as usize, len: ring.len() });
            }
            if let Some(&col) = ring.iter().find(|&&col| col as usize >= n_cols) {
                return Err(StateError::ColumnOutOfRange { cell: c as usize, column: col as usize, n_columns: n_cols });
            }
            images.push(ring_images(bx, columns, c as usize, ring)?);
        }
        // A cell's ring and images as the edit leaves them.
        let ring_after = |d: u32| -> (Vec<u32>, Vec<[i32; 2]>) {
            match edited.iter().position(|&x| x == d) {
                Some(i) => (cells[d as usize].clone(), images[i].clone()),
                None => {
                    let r = self.ring(d as usize);
                    (self.ring_col[r.clone()].to_vec(), self.ring_image[r].to_vec())
                }
            }
        };
        let old = self.renamed_junctions(edited, rename);
        for (i, &c) in edited.iter().enumerate() {
            let ring = &cells[c as usize];
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                let img_here = sub_i(images[i][(k + 1) % ring.len()], images[i][k]);
                let mut partner = None;
                for &d in &self.partner_candidates(&old, key((a, b)), edited) {
                    let (r, img) = ring_after(d);
                    if let Some(f) = (0..r.len()).find(|&f| r[f] == b && r[(f + 1) % r.len()] == a) {
                        partner = Some((d, sub_i(img[f], img[(f + 1) % r.len()])));
                        break;
                    }
                }
                let Some((d, img_there)) = partner else {
                    return Err(StateError::UnpairedJunction { cell: c as usize, from: a as usize, to: b as usize });
                };
                if d == c {
                    return Err(StateError::SelfNeighbour { cell: c as usize, from: a as usize, to: b as usize });
                }
                if img_here != img_there {
                    return Err(StateError::InconsistentImages {
                        cell: c as usize,
                        other: d as usize,
                        from: a as usize,
                        to: b as usize,
                    });
                }
            }
        }
        Ok(())
    }

    /// The junctions of the edited cells' rings, each once, with their column pairs renamed.
    fn renamed_junctions(&self, edited: &[u32], rename: &dyn Fn((u32, u32)) -> (u32, u32)) -> Vec<((u32, u32), u32)> {
        let mut old: Vec<((u32, u32), u32)> = Vec::with_capacity(8 * edited.len());
        for &c in edited {
            for e in self.ring(c as usize) {
                let j = self.ring_junction[e];
                if !old.iter().any(|&(_, s)| s == j) {
                    old.push((key(rename(tuple(self.junctions[j as usize].cols))), j));
                }
            }
        }
        old
    }

    /// The cells that may hold the reverse of an edited ring's edge `k`: the cells of the old
    /// junction it renames, or else the edited cells (a new junction joins two edited cells).
    fn partner_candidates(&self, old: &[((u32, u32), u32)], k: (u32, u32), edited: &[u32]) -> Vec<u32> {
        match old.iter().find(|&&(o, _)| o == k) {
            Some(&(_, j)) => self.junctions[j as usize].cells.to_vec(),
            None => edited.to_vec(),
        }
    }

    /// Moves junction `from` to index `to` (whose junction is being removed): its entry, the
    /// ring entries that name it, its lane, and its cells' block rows.
    fn move_junction(&mut self, from: usize, to: usize) {
        self.junctions[to] = self.junctions[from];
        self.junction_entry[to] = self.junction_entry[from];
        for e in self.junction_entry[to] {
            self.ring_junction[e as usize] = to as u32;
        }
        self.write_junction_lane(to);
        for c in self.junctions[to].cells {
            self.write_cell_rows(c as usize);
        }
    }

    /// Puts cell `c` into a block lane of its side count if its current block has another one:
    /// the lowest free lane of such a block, or a new block.
    fn place_cell(&mut self, c: usize) {
        let sides = self.ring_len[c];
        let [b, l] = self.cell_lane[c];
        if self.cell_blocks[b as usize].sides == sides {
            return;
        }
        self.clear_cell_lane(b as usize, l as usize);
        self.free_lanes.entry(self.cell_blocks[b as usize].sides).or_default().insert([b, l]);
        let free = self.free_lanes.entry(sides).or_default();
        let lane = match free.pop_first() {
            Some(lane) => lane,
            None => {
                let nb = self.push_cell_block(sides) as u32;
                let free = self.free_lanes.entry(sides).or_default();
                free.extend((1..LANES as u32).map(|l| [nb, l]));
                [nb, 0]
            }
        };
        self.cell_blocks[lane[0] as usize].cells[lane[1] as usize] = c as u32;
        self.cell_lane[c] = lane;
    }

    /// Checks this topology against a fresh compile of the same rings: the same junctions (as
    /// column pairs with their cells, images and shifts) and rings (columns, images, junction
    /// pairs), the same column degrees, and every derived layout consistent with its source
    /// (junction lanes with the junctions, every cell in exactly one lane of a block of its side
    /// count whose rows are its ring, frames equal to ring shift minus reference point). Returns
    /// the first disagreement found.
    pub fn verify(&self, bx: &PeriodicBox, columns: &[[f64; 4]], cells: &[Vec<u32>]) -> Result<(), String> {
        let fresh = Topology::compile(bx, columns, cells).map_err(|e| format!("the rings do not compile: {e}"))?;
        if fresh.junctions.len() != self.junctions.len() {
            return Err(format!("{} junctions, a compile has {}", self.junctions.len(), fresh.junctions.len()));
        }
        if fresh.column_degree != self.column_degree {
            return Err("column degrees differ from a compile".into());
        }
        self.verify_junctions(&fresh)?;
        self.verify_cells(&fresh)?;
        self.verify_cell_lanes()
    }

    /// [`Topology::verify`]'s junctions: the same as a compile's, their entries, frames and lanes,
    /// and the padding lanes empty.
    fn verify_junctions(&self, fresh: &Topology) -> Result<(), String> {
        let mut by_pair = std::collections::HashMap::new();
        for (i, j) in fresh.junctions.iter().enumerate() {
            by_pair.insert(j.cols, i);
        }
        for (i, j) in self.junctions.iter().enumerate() {
            let Some(&k) = by_pair.get(&j.cols) else {
                return Err(format!("junction {i} {:?} is not in a compile", j.cols));
            };
            let f = fresh.junctions[k];
            if (f.cells, f.image, f.shift) != (j.cells, j.image, j.shift) {
                return Err(format!("junction {i}: {j:?}, a compile has {f:?}"));
            }
            for s in 0..2 {
                let e = self.junction_entry[i][s] as usize;
                let c = j.cells[s] as usize;
                if !self.ring(c).contains(&e) || self.ring_junction[e] != i as u32 || self.ring_side[e] != s as u8 {
                    return Err(format!("junction {i} side {s}: entry {e} does not name it"));
                }
                let col = if s == 0 { j.cols[0] } else { j.cols[1] };
                if self.ring_col[e] != col {
                    return Err(format!("junction {i} side {s}: entry {e} is column {}", self.ring_col[e]));
                }
                let sh = self.ring_shift[e];
                let back = if s == 0 { [0.0; 2] } else { j.shift };
                let r = self.references[c];
                let want = [sh[0] - back[0] - r[0], sh[1] - back[1] - r[1]];
                if want != j.frames[s] {
                    return Err(format!("junction {i} side {s}: frame {:?}, expected {want:?}", j.frames[s]));
                }
            }
            let lanes = &self.junction_lanes[i / LANES];
            let l = i % LANES;
            let lane_ok = (0..2).all(|s| {
                lanes.col_offset[s][l] == 4 * j.cols[s]
                    && lanes.cell_offset[s][l] == 2 * j.cells[s]
                    && lanes.shift[s][l] == j.shift[s]
                    && lanes.frames[2 * s][l] == j.frames[s][0]
                    && lanes.frames[2 * s + 1][l] == j.frames[s][1]
            }) && lanes.mask & (1 << l) != 0;
            if !lane_ok {
                return Err(format!("junction {i}: its lane disagrees with it"));
            }
        }
        if self.junction_lanes.len() != self.junctions.len().div_ceil(LANES) {
            return Err(format!(
                "{} junction blocks for {} junctions",
                self.junction_lanes.len(),
                self.junctions.len()
            ));
        }
        for i in self.junctions.len()..LANES * self.junction_lanes.len() {
            let lanes = &self.junction_lanes[i / LANES];
            let l = i % LANES;
            let zero = (0..2).all(|s| lanes.col_offset[s][l] == 0 && lanes.cell_offset[s][l] == 0)
                && (0..4).all(|r| lanes.frames[r][l] == 0.0);
            if lanes.mask & (1 << l) != 0 || !zero {
                return Err(format!("padding lane {i} is not empty"));
            }
        }
        if !(self.side_stride as usize).is_multiple_of(LANES)
            || (self.side_stride as usize) < LANES * self.junction_lanes.len()
        {
            return Err(format!("side stride {} too small", self.side_stride));
        }
        Ok(())
    }

    /// [`Topology::verify`]'s cells: rings as a compile's, reference points finite, and each
    /// cell's block rows its ring.
    fn verify_cells(&self, fresh: &Topology) -> Result<(), String> {
        for c in 0..self.n_cells() {
            let (mine, theirs) = (self.ring(c), fresh.ring(c));
            if mine.len() != theirs.len() {
                return Err(format!("cell {c}: {} sides, a compile has {}", mine.len(), theirs.len()));
            }
            for (e, f) in mine.clone().zip(theirs) {
                let j = self.junctions[self.ring_junction[e] as usize].cols;
                let jf = fresh.junctions[fresh.ring_junction[f] as usize].cols;
                if self.ring_col[e] != fresh.ring_col[f] || self.ring_image[e] != fresh.ring_image[f] || j != jf {
                    return Err(format!("cell {c}: ring entry {e} differs from a compile"));
                }
            }
            let r = self.references[c];
            if !(r[0].is_finite() && r[1].is_finite()) {
                return Err(format!("cell {c}: reference point {r:?}"));
            }
            let [b, l] = self.cell_lane[c].map(|v| v as usize);
            let block = &self.cell_blocks[b];
            if block.cells[l] != c as u32 || block.sides as usize != mine.len() {
                return Err(format!("cell {c}: its lane {b}/{l} does not hold it"));
            }
            for (k, e) in mine.enumerate() {
                let row = block.row_start as usize + k;
                let j = self.ring_junction[e];
                if self.slot_col[row][l] != self.ring_col[e]
                    || self.slot_shift[row][l] != self.ring_shift[e]
                    || self.slot_junction[row][l] != j
                    || self.slot_side_junction[row][l] != j + self.side_stride * self.ring_side[e] as u32
                {
                    return Err(format!("cell {c}: block row {row} differs from its ring"));
                }
            }
        }
        Ok(())
    }

    /// [`Topology::verify`]'s cell blocks: padding lanes empty and listed as free, every occupied
    /// lane recorded by its cell.
    fn verify_cell_lanes(&self) -> Result<(), String> {
        let dummy = self.column_degree.len() as u32;
        let mut lanes_used = 0;
        for (b, block) in self.cell_blocks.iter().enumerate() {
            for (l, &c) in block.cells.iter().enumerate() {
                if c == u32::MAX {
                    let rows = block.row_start as usize..(block.row_start + block.sides) as usize;
                    if !rows.into_iter().all(|r| self.slot_col[r][l] == dummy && self.slot_shift[r][l] == [0.0; 2]) {
                        return Err(format!("padding lane {b}/{l} is not empty"));
                    }
                    if !self.free_lanes.get(&block.sides).is_some_and(|f| f.contains(&[b as u32, l as u32])) {
                        return Err(format!("padding lane {b}/{l} is not listed as free"));
                    }
                } else {
                    lanes_used += 1;
                    if self.cell_lane[c as usize] != [b as u32, l as u32] {
                        return Err(format!("cell {c} sits in lane {b}/{l} but is recorded elsewhere"));
                    }
                }
            }
        }
        if lanes_used != self.n_cells() {
            return Err(format!("{lanes_used} occupied lanes for {} cells", self.n_cells()));
        }
        Ok(())
    }
}

fn tuple(c: [u32; 2]) -> (u32, u32) {
    (c[0], c[1])
}

fn sub_i(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The images of a ring's entries relative to its first, by the minimum-image convention on the
/// basal points (the walk of every compile and edit), refusing rings that repeat a column in a row
/// or wind around the torus.
pub(super) fn ring_images(
    bx: &PeriodicBox,
    columns: &[[f64; 4]],
    c: usize,
    ring: &[u32],
) -> Result<Vec<[i32; 2]>, StateError> {
    let mut out = Vec::with_capacity(ring.len());
    let mut image = [0i32; 2];
    for k in 0..ring.len() {
        let col = ring[k];
        if k > 0 {
            let (prev, cur) = (columns[ring[k - 1] as usize], columns[col as usize]);
            let jump = bx.image_of([cur[2] - prev[2], cur[3] - prev[3]]);
            image = [image[0] - jump[0], image[1] - jump[1]];
        }
        if ring[(k + 1) % ring.len()] == col {
            return Err(StateError::RepeatedColumn { cell: c, column: col as usize });
        }
        out.push(image);
    }
    let (last, first) = (columns[ring[ring.len() - 1] as usize], columns[ring[0] as usize]);
    let jump = bx.image_of([first[2] - last[2], first[3] - last[3]]);
    if image[0] - jump[0] != 0 || image[1] - jump[1] != 0 {
        return Err(StateError::WindingRing { cell: c });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use crate::state::{honeycomb, HoneycombSpec};

    #[test]
    fn a_refused_edit_changes_nothing() {
        let mut t = honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 3 }).unwrap();
        t.set_junction_tensions(Some((0..t.n_junctions()).map(|j| j as f64).collect())).unwrap();
        let before = t.clone();
        // Dropping a column from one cell alone leaves its neighbours' edges unpaired.
        let mut ring = t.cells()[0].clone();
        let dropped = ring.remove(0);
        let err = t.edit_rings(vec![(0, ring)], &|k| k, &[(dropped, [9.0; 4])]).unwrap_err();
        assert!(matches!(err, crate::error::StateError::UnpairedJunction { cell: 0, .. }), "{err}");
        // A ring repeating a column is refused before anything is paired.
        let mut ring = t.cells()[1].clone();
        ring.insert(1, ring[0]);
        let err = t.edit_rings(vec![(1, ring)], &|k| k, &[]).unwrap_err();
        assert!(matches!(err, crate::error::StateError::RepeatedColumn { cell: 1, .. }), "{err}");
        assert_eq!(t.cells(), before.cells());
        assert_eq!(t.columns(), before.columns());
        assert_eq!(t.topology().junctions, before.topology().junctions);
        assert_eq!(t.junction_tensions(), before.junction_tensions());
        assert!(t.is_canonical());
        t.topology().verify(&t.periodic_box(), t.columns(), t.cells()).unwrap();
    }

    #[test]
    fn junction_edits_replay_on_per_junction_data() {
        let edit = super::JunctionEdit { removed: vec![2, 0], created: 1 };
        let mut v: Vec<u32> = (0..5).collect();
        edit.apply(&mut v, |i| 100 + i as u32);
        // remove 2: [0, 1, 4, 3]; remove 0: [3, 1, 4]; then one new at index 3.
        assert_eq!(v, vec![3, 1, 4, 103]);
        assert_eq!(edit.follow(4, 5), Some(2));
        assert_eq!(edit.follow(3, 5), Some(0));
        assert_eq!(edit.follow(2, 5), None);
        assert_eq!(edit.follow(0, 5), None);
        assert_eq!(edit.follow(1, 5), Some(1));
    }
}

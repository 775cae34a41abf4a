//! The compiled topology: junctions and cell rings in the flat layout the force kernel reads.

use super::PeriodicBox;
use crate::error::StateError;

/// A junction: the edge between two vertex columns shared by two cells. Its lateral face is the
/// quadrilateral `(a_i, a_j, b_j, b_i)` with `i = cols[0]`, `j = cols[1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Junction {
    /// The two columns, in the order `cells[0]` traverses them counter-clockwise.
    pub cols: [u32; 2],
    /// `cells[0]` runs `cols[0] → cols[1]`, `cells[1]` runs `cols[1] → cols[0]`.
    pub cells: [u32; 2],
    /// Box image of `cols[1]` relative to `cols[0]`: the unwrapped second column is
    /// `r[cols[1]] + shift`.
    pub image: [i32; 2],
    /// `image` as a vector in the current box.
    pub shift: [f64; 2],
    /// For each side `s` (cell `cells[s]`): the offset that takes the junction's coordinates
    /// (`r[cols[0]]`, `r[cols[1]] + shift`) into that cell's frame, whose origin is the cell's
    /// reference point (its mean basal point when the topology was compiled). Small cell-frame
    /// coordinates keep every digit of the volume sums.
    pub frames: [[f64; 2]; 2],
}

/// Junctions and cell rings in flat arrays, the layout the force kernel reads.
///
/// Ring entry `e` of cell `c` (for `e` in [`Topology::ring`]`(c)`) is column `ring_col[e]`,
/// unwrapped into the cell's frame by `ring_shift[e]` (relative to the ring's first entry, whose
/// shift is zero); the edge from entry `e` to the next entry is junction `ring_junction[e]`.
///
/// A topology is made whole by [`Topology::compile`] and then kept up to date, event by event, by
/// local edits (`topology_edit.rs`): a T1 touches a handful of cells and junctions and costs the
/// same at any tissue size. A compiled topology is *canonical*: junctions in order of first
/// appearance walking cells and rings in order, cells grouped into blocks by side count in cell
/// order, every cell's reference point its current mean basal point. Local edits keep every
/// invariant of that layout but not its order: a removed junction's slot is taken by the last
/// junction, a new junction is appended, a cell whose side count changes moves to a free lane of
/// a block of its new side count (or a new block), and only the edited cells get new reference
/// points. [`Topology::verify`] checks an edited topology against a fresh compile.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// All junctions (dense: no holes).
    pub junctions: Vec<Junction>,
    /// Flat ring entry at which each junction's directed edge starts in each of its cells:
    /// `[entry of cols[0] in cells[0], entry of cols[1] in cells[1]]`.
    pub junction_entry: Vec<[u32; 2]>,
    /// Start of each cell's ring in the flat ring arrays.
    pub ring_start: Vec<u32>,
    /// Side count of each cell (its ring occupies `ring_start[c] .. ring_start[c] + ring_len[c]`).
    pub ring_len: Vec<u32>,
    /// Entries reserved for each cell's ring from `ring_start[c]` (at least `ring_len[c]`); a ring
    /// that outgrows its room moves to the end of the flat arrays. Unused entries have
    /// `ring_junction == u32::MAX`.
    pub ring_cap: Vec<u32>,
    /// Each cell's reference point: the origin of its frame (see [`Junction::frames`]).
    pub references: Vec<[f64; 2]>,
    /// Column of each ring entry.
    pub ring_col: Vec<u32>,
    /// Box image of each ring entry relative to the ring's first entry.
    pub ring_image: Vec<[i32; 2]>,
    /// `ring_image` as vectors in the current box.
    pub ring_shift: Vec<[f64; 2]>,
    /// Junction of the edge leaving each ring entry (`u32::MAX` for unused entries).
    pub ring_junction: Vec<u32>,
    /// Side of that junction the ring entry's cell is on (0: `cells[0]`, 1: `cells[1]`).
    pub ring_side: Vec<u8>,
    /// Cells grouped into lane blocks of equal side count (see [`CellBlock`]).
    pub cell_blocks: Vec<CellBlock>,
    /// Block and lane of every cell in [`Topology::cell_blocks`].
    pub cell_lane: Vec<[u32; 2]>,
    /// Free lanes of partly filled cell blocks, by side count, lowest block first (filled
    /// before a new block is made).
    pub free_lanes: std::collections::BTreeMap<u32, std::collections::BTreeSet<[u32; 2]>>,
    /// Column of every (row, lane) slot of the cell blocks (block `b` owns rows
    /// `cell_blocks[b].row_start ..` `+ sides`); padding lanes name the dummy column `n_columns`, whose gradient
    /// row the kernel discards, so gathers and scatters need no branches.
    pub slot_col: Vec<[u32; LANES]>,
    /// Periodic shift of every slot (zero for padding).
    pub slot_shift: Vec<[[f64; 2]; LANES]>,
    /// Number of cells at every column (3 in a regular tissue, 4 at a 4-fold column, 0 for a
    /// spare column).
    pub column_degree: Vec<u32>,
    /// The junctions in blocks of [`LANES`], in lane layout (see [`JunctionLanes`]).
    pub junction_lanes: Vec<JunctionLanes>,
    /// For every (row, lane) slot of the cell blocks: the junction leaving that ring entry
    /// (0 for padding).
    pub slot_junction: Vec<[u32; LANES]>,
    /// For every slot: where the junction's volume contribution to the slot's cell sits in a
    /// per-junction array holding all side-0 contributions, then all side-1 contributions:
    /// `j + side · side_stride` (0 for padding).
    pub slot_side_junction: Vec<[u32; LANES]>,
    /// Room per side in per-junction arrays of both sides: a multiple of [`LANES`], at least the
    /// junction count, with slack so that junction counts changing by T1s rarely outgrow it.
    pub side_stride: u32,
}

/// [`LANES`] consecutive junctions in structure-of-arrays layout, so that a kernel loads their
/// indices, shifts and frames as vectors instead of walking [`Junction`]s. Padding lanes of the
/// last block are zero and outside [`JunctionLanes::mask`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JunctionLanes {
    /// `4 · cols[s]` per lane: where each column's first coordinate sits in the flat column array.
    pub col_offset: [[u32; LANES]; 2],
    /// `2 · cells[s]` per lane: where each cell's first value sits in a flat per-cell array of pairs.
    pub cell_offset: [[u32; LANES]; 2],
    /// [`Junction::shift`], x then y.
    pub shift: [[f64; LANES]; 2],
    /// [`Junction::frames`]: side 0 x, y, then side 1 x, y.
    pub frames: [[f64; LANES]; 4],
    /// Bit `l` is set for a real lane `l`.
    pub mask: u8,
}

/// Number of lanes of the kernel's structure-of-arrays blocks.
pub const LANES: usize = 8;

/// Up to [`LANES`] cells with the same number of sides, processed side by side by the cell terms:
/// row `k` of the block holds the `k`-th ring entry of every lane's cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellBlock {
    /// Side count shared by the block's cells.
    pub sides: u32,
    /// First row of the block in [`Topology::slot_col`].
    pub row_start: u32,
    /// The cells, `u32::MAX` for padding lanes.
    pub cells: [u32; LANES],
}

/// The cells at every column (its out-degree in the directed edge set), the rings checked for at
/// least 3 columns, each an index below `n_cols`.
fn column_degrees(cells: &[Vec<u32>], n_cols: usize) -> Result<Vec<u32>, StateError> {
    let mut degree = vec![0u32; n_cols];
    for (c, ring) in cells.iter().enumerate() {
        if ring.len() < 3 {
            return Err(StateError::ShortRing { cell: c, len: ring.len() });
        }
        for &col in ring {
            if col as usize >= n_cols {
                return Err(StateError::ColumnOutOfRange { cell: c, column: col as usize, n_columns: n_cols });
            }
            degree[col as usize] += 1;
        }
    }
    Ok(degree)
}

impl Topology {
    /// Builds the junction list and ring images from the cells' rings.
    ///
    /// Images are found by walking each ring with the minimum-image convention on the basal points,
    /// which requires every edge to be shorter than half the box; apical and basal points of one
    /// column always share an image.
    pub fn compile(bx: &PeriodicBox, columns: &[[f64; 4]], cells: &[Vec<u32>]) -> Result<Self, StateError> {
        let n_cols = columns.len();
        let total: usize = cells.iter().map(Vec::len).sum();
        let mut topo = Topology {
            junctions: Vec::with_capacity(total / 2),
            junction_entry: Vec::with_capacity(total / 2),
            ring_start: Vec::with_capacity(cells.len()),
            ring_len: Vec::with_capacity(cells.len()),
            ring_cap: Vec::with_capacity(cells.len()),
            references: Vec::with_capacity(cells.len()),
            ring_col: Vec::with_capacity(total),
            ring_image: Vec::with_capacity(total),
            ring_shift: Vec::with_capacity(total),
            ring_junction: vec![u32::MAX; total],
            ring_side: vec![0; total],
            ..Topology::default()
        };
        let degree = column_degrees(cells, n_cols)?;
        // Directed edges in flat buckets by start column (CSR): (to, flat ring entry). Columns have
        // a handful of edges, so a scan of the bucket is the fastest exact lookup.
        let mut bucket_start = Vec::with_capacity(n_cols + 1);
        bucket_start.push(0u32);
        for d in &degree {
            bucket_start.push(bucket_start.last().unwrap() + d);
        }
        let mut fill: Vec<u32> = bucket_start[..n_cols].to_vec();
        let mut directed = vec![(u32::MAX, u32::MAX); total];
        for (c, ring) in cells.iter().enumerate() {
            let start = topo.ring_col.len();
            topo.ring_start.push(start as u32);
            topo.ring_len.push(ring.len() as u32);
            topo.ring_cap.push(ring.len() as u32);
            topo.ring_col.extend_from_slice(ring);
            topo.ring_image.resize(start + ring.len(), [0; 2]);
            topo.ring_shift.resize(start + ring.len(), [0.0; 2]);
            topo.references.push([0.0; 2]);
            topo.walk_ring(bx, columns, c)?;
            for k in 0..ring.len() {
                let (col, next) = (ring[k], ring[(k + 1) % ring.len()]);
                let b = bucket_start[col as usize] as usize..fill[col as usize] as usize;
                if let Some(&(_, entry)) = directed[b].iter().find(|&&(to, _)| to == next) {
                    // The ring entry's cell: the last ring that starts at or before it.
                    let first = topo.ring_start.partition_point(|&s| s <= entry) - 1;
                    return Err(StateError::DuplicateEdge { first, cell: c, from: col as usize, to: next as usize });
                }
                directed[fill[col as usize] as usize] = (next, (start + k) as u32);
                fill[col as usize] += 1;
            }
        }
        // Owner cell of every ring entry.
        let mut entry_cell = vec![0u32; total];
        for c in 0..cells.len() {
            for e in topo.ring(c) {
                entry_cell[e] = c as u32;
            }
        }
        // Pair every directed edge with its reverse.
        for c in 0..cells.len() {
            for k in topo.ring(c) {
                if topo.ring_junction[k] != u32::MAX {
                    continue;
                }
                let next = topo.next_entry(c, k);
                let (u, v) = (topo.ring_col[k], topo.ring_col[next]);
                let b = bucket_start[v as usize] as usize..bucket_start[v as usize + 1] as usize;
                let Some(rk) = directed[b].iter().find(|&&(to, _)| to == u).map(|&(_, e)| e as usize) else {
                    return Err(StateError::UnpairedJunction { cell: c, from: u as usize, to: v as usize });
                };
                let other = entry_cell[rk] as usize;
                if other == c {
                    return Err(StateError::SelfNeighbour { cell: c, from: u as usize, to: v as usize });
                }
                let j = topo.junctions.len() as u32;
                topo.junctions.push(Junction { cols: [u, v], cells: [c as u32, other as u32], ..Junction::default() });
                topo.junction_entry.push([k as u32, rk as u32]);
                topo.ring_junction[k] = j;
                topo.ring_junction[rk] = j;
                topo.ring_side[rk] = 1;
            }
        }
        for j in 0..topo.junctions.len() {
            topo.derive_junction(bx, j)?;
        }
        topo.column_degree = degree;
        topo.build_cell_blocks();
        topo.side_stride = Self::stride_for(topo.junctions.len());
        topo.build_junction_lanes();
        Ok(topo)
    }

    /// Room per side for `n` junctions: whole blocks, with slack of one block per 64 and at
    /// least one (see [`Topology::side_stride`]).
    pub(super) fn stride_for(n: usize) -> u32 {
        let blocks = n.div_ceil(LANES);
        (LANES * (blocks + 1 + blocks / 64)) as u32
    }

    /// Walks cell `c`'s ring (already in `ring_col`) with the minimum-image convention on the
    /// basal points: images and shifts relative to the ring's first entry, and the cell's
    /// reference point, the mean of its unwrapped basal points. Refuses rings that repeat a
    /// column in a row or wind around the torus.
    pub(super) fn walk_ring(&mut self, bx: &PeriodicBox, columns: &[[f64; 4]], c: usize) -> Result<(), StateError> {
        let r = self.ring(c);
        let images = super::topology_edit::ring_images(bx, columns, c, &self.ring_col[r.clone()])?;
        let mut m = [0.0; 2];
        for (e, image) in r.clone().zip(images) {
            self.ring_image[e] = image;
            self.ring_shift[e] = bx.shift(image);
            let p = columns[self.ring_col[e] as usize];
            m[0] += p[2] + self.ring_shift[e][0];
            m[1] += p[3] + self.ring_shift[e][1];
        }
        let n = r.len() as f64;
        self.references[c] = [m[0] / n, m[1] / n];
        Ok(())
    }

    /// Fills junction `j`'s image, shift and frames from its cells' rings (its `cols`, `cells`
    /// and [`Topology::junction_entry`] must be set), refusing images the two cells disagree on.
    pub(super) fn derive_junction(&mut self, bx: &PeriodicBox, j: usize) -> Result<(), StateError> {
        let jn = self.junctions[j];
        let [c, other] = jn.cells.map(|c| c as usize);
        let [k, rk] = self.junction_entry[j].map(|e| e as usize);
        let (next, rnext) = (self.next_entry(c, k), self.next_entry(other, rk));
        let img_here = sub_i(self.ring_image[next], self.ring_image[k]);
        let img_there = sub_i(self.ring_image[rk], self.ring_image[rnext]);
        if img_here != img_there {
            let [u, v] = jn.cols.map(|c| c as usize);
            return Err(StateError::InconsistentImages { cell: c, other, from: u, to: v });
        }
        let shift = bx.shift(img_here);
        let (r0, r1) = (self.references[c], self.references[other]);
        let (s0, s1) = (self.ring_shift[k], self.ring_shift[rk]);
        self.junctions[j] = Junction {
            image: img_here,
            shift,
            frames: [[s0[0] - r0[0], s0[1] - r0[1]], [s1[0] - shift[0] - r1[0], s1[1] - shift[1] - r1[1]]],
            ..jn
        };
        Ok(())
    }

    /// The ring entry after entry `e` of cell `c`.
    #[inline]
    pub fn next_entry(&self, c: usize, e: usize) -> usize {
        if e + 1 == (self.ring_start[c] + self.ring_len[c]) as usize {
            self.ring_start[c] as usize
        } else {
            e + 1
        }
    }

    /// Fills [`Topology::junction_lanes`], [`Topology::slot_junction`] and
    /// [`Topology::slot_side_junction`] from the junctions and the cell blocks.
    pub(super) fn build_junction_lanes(&mut self) {
        self.junction_lanes = vec![JunctionLanes::default(); self.junctions.len().div_ceil(LANES)];
        for j in 0..self.junctions.len() {
            self.write_junction_lane(j);
        }
        let rows = self.slot_col.len();
        self.slot_junction = vec![[0; LANES]; rows];
        self.slot_side_junction = vec![[0; LANES]; rows];
        for c in 0..self.n_cells() {
            self.write_cell_rows(c);
        }
    }

    /// Writes junction `j` into its lane of [`Topology::junction_lanes`] (which must hold it).
    pub(super) fn write_junction_lane(&mut self, j: usize) {
        let jn = self.junctions[j];
        let (b, l) = (&mut self.junction_lanes[j / LANES], j % LANES);
        for s in 0..2 {
            b.col_offset[s][l] = 4 * jn.cols[s];
            b.cell_offset[s][l] = 2 * jn.cells[s];
            b.shift[s][l] = jn.shift[s];
            b.frames[2 * s][l] = jn.frames[s][0];
            b.frames[2 * s + 1][l] = jn.frames[s][1];
        }
        b.mask |= 1 << l;
    }

    /// Makes lane `j` of [`Topology::junction_lanes`] a padding lane (zero, outside the mask).
    pub(super) fn clear_junction_lane(&mut self, j: usize) {
        let (b, l) = (&mut self.junction_lanes[j / LANES], j % LANES);
        for s in 0..2 {
            b.col_offset[s][l] = 0;
            b.cell_offset[s][l] = 0;
            b.shift[s][l] = 0.0;
            b.frames[2 * s][l] = 0.0;
            b.frames[2 * s + 1][l] = 0.0;
        }
        b.mask &= !(1 << l);
    }

    /// Writes cell `c`'s ring into the rows of its block lane ([`Topology::cell_lane`]): columns,
    /// shifts, junctions and volume slots.
    pub(super) fn write_cell_rows(&mut self, c: usize) {
        let [b, l] = self.cell_lane[c].map(|v| v as usize);
        let r0 = self.cell_blocks[b].row_start as usize;
        for (k, e) in self.ring(c).enumerate() {
            let j = self.ring_junction[e];
            self.slot_col[r0 + k][l] = self.ring_col[e];
            self.slot_shift[r0 + k][l] = self.ring_shift[e];
            self.slot_junction[r0 + k][l] = j;
            self.slot_side_junction[r0 + k][l] = j + self.side_stride * self.ring_side[e] as u32;
        }
    }

    /// Makes lane `l` of cell block `b` a padding lane: the dummy column, zero shifts and slots.
    pub(super) fn clear_cell_lane(&mut self, b: usize, l: usize) {
        let block = &mut self.cell_blocks[b];
        block.cells[l] = u32::MAX;
        let rows = block.row_start as usize..(block.row_start + block.sides) as usize;
        let dummy = self.column_degree.len() as u32;
        for r in rows {
            self.slot_col[r][l] = dummy;
            self.slot_shift[r][l] = [0.0; 2];
            self.slot_junction[r][l] = 0;
            self.slot_side_junction[r][l] = 0;
        }
    }

    /// Appends an empty (all-padding) cell block of `sides` rows; returns its index.
    pub(super) fn push_cell_block(&mut self, sides: u32) -> usize {
        let row_start = self.slot_col.len() as u32;
        let dummy = self.column_degree.len() as u32;
        for _ in 0..sides {
            self.slot_col.push([dummy; LANES]);
            self.slot_shift.push([[0.0; 2]; LANES]);
            self.slot_junction.push([0; LANES]);
            self.slot_side_junction.push([0; LANES]);
        }
        self.cell_blocks.push(CellBlock { sides, row_start, cells: [u32::MAX; LANES] });
        self.cell_blocks.len() - 1
    }

    /// Groups cells by side count (stable in cell index) into blocks of [`LANES`] cells.
    fn build_cell_blocks(&mut self) {
        // Counting sort by side count, stable in cell index.
        let max_sides = self.ring_len.iter().copied().max().unwrap_or(0) as usize;
        let mut first = vec![0usize; max_sides + 2];
        for &len in &self.ring_len {
            first[len as usize + 1] += 1;
        }
        for k in 1..first.len() {
            first[k] += first[k - 1];
        }
        let mut order = vec![0u32; self.n_cells()];
        for c in 0..self.n_cells() {
            let slot = &mut first[self.ring_len[c] as usize];
            order[*slot] = c as u32;
            *slot += 1;
        }
        self.cell_lane = vec![[0; 2]; self.n_cells()];
        let mut i = 0;
        while i < order.len() {
            let sides = self.ring_len[order[i] as usize];
            let b = self.push_cell_block(sides);
            let mut l = 0;
            while l < LANES && i < order.len() && self.ring_len[order[i] as usize] == sides {
                self.cell_blocks[b].cells[l] = order[i];
                self.cell_lane[order[i] as usize] = [b as u32, l as u32];
                l += 1;
                i += 1;
            }
            if l < LANES {
                self.free_lanes.entry(sides).or_default().extend((l..LANES).map(|l| [b as u32, l as u32]));
            }
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.ring_len.len()
    }

    /// Flat ring-entry range of cell `c`.
    #[inline]
    pub fn ring(&self, c: usize) -> std::ops::Range<usize> {
        let s = self.ring_start[c] as usize;
        s..s + self.ring_len[c] as usize
    }
}

#[inline]
fn sub_i(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

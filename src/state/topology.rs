//! The compiled topology: junctions and cell rings in the flat layout the force kernel reads.

use super::PeriodicBox;
use crate::error::StateError;

/// A junction: the edge between two vertex columns shared by two cells. Its lateral face is the
/// quadrilateral `(a_i, a_j, b_j, b_i)` with `i = cols[0]`, `j = cols[1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// Junctions and cell rings in compressed (CSR) form.
///
/// Ring entry `e` of cell `c` (for `e` in `ring_start[c]..ring_start[c+1]`) is column `ring_col[e]`,
/// unwrapped into the cell's frame by `ring_shift[e]` (relative to the ring's first entry, whose
/// shift is zero); the edge from entry `e` to the next entry is junction `ring_junction[e]`.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// All junctions, in order of first appearance walking cells and rings in order.
    pub junctions: Vec<Junction>,
    /// Start of each cell's ring in the flat arrays (length `n_cells + 1`).
    pub ring_start: Vec<u32>,
    /// Column of each ring entry.
    pub ring_col: Vec<u32>,
    /// Box image of each ring entry relative to the ring's first entry.
    pub ring_image: Vec<[i32; 2]>,
    /// `ring_image` as vectors in the current box.
    pub ring_shift: Vec<[f64; 2]>,
    /// Junction of the edge leaving each ring entry.
    pub ring_junction: Vec<u32>,
    /// Side of that junction the ring entry's cell is on (0: `cells[0]`, 1: `cells[1]`).
    pub ring_side: Vec<u8>,
    /// Cells grouped into lane blocks of equal side count (see [`CellBlock`]).
    pub cell_blocks: Vec<CellBlock>,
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
    /// per-junction array holding all side-0 contributions, then all side-1 contributions, each
    /// padded to whole blocks: `j + side · LANES · junction_lanes.len()` (0 for padding).
    pub slot_side_junction: Vec<[u32; LANES]>,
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
            ring_start: Vec::with_capacity(cells.len() + 1),
            ring_col: Vec::with_capacity(total),
            ring_image: Vec::with_capacity(total),
            ring_shift: Vec::with_capacity(total),
            ring_junction: vec![u32::MAX; total],
            ring_side: vec![0; total],
            cell_blocks: Vec::new(),
            slot_col: Vec::new(),
            slot_shift: Vec::new(),
            column_degree: Vec::new(),
            junction_lanes: Vec::new(),
            slot_junction: Vec::new(),
            slot_side_junction: Vec::new(),
        };
        // Validate, and count the cells at every column (its out-degree in the directed edge set).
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
        // Directed edges in flat buckets by start column (CSR): (to, flat ring entry). Columns have
        // a handful of edges, so a scan of the bucket is the fastest exact lookup.
        let mut bucket_start = Vec::with_capacity(n_cols + 1);
        bucket_start.push(0u32);
        for d in &degree {
            bucket_start.push(bucket_start.last().unwrap() + d);
        }
        let mut fill: Vec<u32> = bucket_start[..n_cols].to_vec();
        let mut directed = vec![(u32::MAX, u32::MAX); total];
        topo.ring_start.push(0);
        for (c, ring) in cells.iter().enumerate() {
            let start = topo.ring_col.len();
            let mut image = [0i32; 2];
            for k in 0..ring.len() {
                let col = ring[k];
                if k > 0 {
                    let prev = columns[ring[k - 1] as usize];
                    let cur = columns[col as usize];
                    let d = [cur[2] - prev[2], cur[3] - prev[3]];
                    let jump = bx.image_of(d);
                    image = [image[0] - jump[0], image[1] - jump[1]];
                }
                topo.ring_col.push(col);
                topo.ring_image.push(image);
                topo.ring_shift.push(bx.shift(image));
                let next = ring[(k + 1) % ring.len()];
                if next == col {
                    return Err(StateError::RepeatedColumn { cell: c, column: col as usize });
                }
                let b = bucket_start[col as usize] as usize..fill[col as usize] as usize;
                if directed[b].iter().any(|&(to, _)| to == next) {
                    return Err(StateError::DuplicateEdge { cell: c, from: col as usize, to: next as usize });
                }
                directed[fill[col as usize] as usize] = (next, (start + k) as u32);
                fill[col as usize] += 1;
            }
            // The ring must close without winding around the torus.
            let last = columns[*ring.last().unwrap() as usize];
            let first = columns[ring[0] as usize];
            let jump = bx.image_of([first[2] - last[2], first[3] - last[3]]);
            if image[0] - jump[0] != 0 || image[1] - jump[1] != 0 {
                return Err(StateError::WindingRing { cell: c });
            }
            topo.ring_start.push(topo.ring_col.len() as u32);
        }
        // Each cell's reference point: the mean of its unwrapped basal points.
        let references: Vec<[f64; 2]> = (0..cells.len())
            .map(|c| {
                let r = topo.ring(c);
                let n = r.len() as f64;
                let mut m = [0.0; 2];
                for e in r {
                    let p = columns[topo.ring_col[e] as usize];
                    m[0] += p[2] + topo.ring_shift[e][0];
                    m[1] += p[3] + topo.ring_shift[e][1];
                }
                [m[0] / n, m[1] / n]
            })
            .collect();
        // Owner cell of every ring entry.
        let mut entry_cell = vec![0u32; total];
        for c in 0..cells.len() {
            for e in topo.ring(c) {
                entry_cell[e] = c as u32;
            }
        }
        // Pair every directed edge with its reverse.
        for c in 0..cells.len() {
            let (s, e) = (topo.ring_start[c] as usize, topo.ring_start[c + 1] as usize);
            for k in s..e {
                if topo.ring_junction[k] != u32::MAX {
                    continue;
                }
                let next = if k + 1 == e { s } else { k + 1 };
                let (u, v) = (topo.ring_col[k], topo.ring_col[next]);
                let b = bucket_start[v as usize] as usize..bucket_start[v as usize + 1] as usize;
                let Some(rk) = directed[b].iter().find(|&&(to, _)| to == u).map(|&(_, e)| e as usize) else {
                    return Err(StateError::UnpairedJunction { cell: c, from: u as usize, to: v as usize });
                };
                let other = entry_cell[rk] as usize;
                if other == c {
                    return Err(StateError::SelfNeighbour { cell: c, from: u as usize, to: v as usize });
                }
                let (os, oe) = (topo.ring_start[other] as usize, topo.ring_start[other + 1] as usize);
                let rnext = if rk + 1 == oe { os } else { rk + 1 };
                let img_here = sub_i(topo.ring_image[next], topo.ring_image[k]);
                let img_there = sub_i(topo.ring_image[rk], topo.ring_image[rnext]);
                if img_here != img_there {
                    return Err(StateError::InconsistentImages { cell: c, other, from: u as usize, to: v as usize });
                }
                let j = topo.junctions.len() as u32;
                topo.ring_junction[k] = j;
                topo.ring_junction[rk] = j;
                topo.ring_side[rk] = 1;
                let shift = bx.shift(img_here);
                let (r0, r1) = (references[c], references[other]);
                let (s0, s1) = (topo.ring_shift[k], topo.ring_shift[rk]);
                topo.junctions.push(Junction {
                    cols: [u, v],
                    cells: [c as u32, other as u32],
                    image: img_here,
                    shift,
                    frames: [[s0[0] - r0[0], s0[1] - r0[1]], [s1[0] - shift[0] - r1[0], s1[1] - shift[1] - r1[1]]],
                });
            }
        }
        topo.build_cell_blocks(n_cols);
        topo.build_junction_lanes();
        topo.column_degree = degree;
        Ok(topo)
    }

    /// Fills [`Topology::junction_lanes`], [`Topology::slot_junction`] and
    /// [`Topology::slot_side_junction`] from the junctions and the cell blocks.
    fn build_junction_lanes(&mut self) {
        self.junction_lanes = self
            .junctions
            .chunks(LANES)
            .map(|js| {
                let mut b = JunctionLanes::default();
                for (l, j) in js.iter().enumerate() {
                    for s in 0..2 {
                        b.col_offset[s][l] = 4 * j.cols[s];
                        b.cell_offset[s][l] = 2 * j.cells[s];
                        b.shift[s][l] = j.shift[s];
                        b.frames[2 * s][l] = j.frames[s][0];
                        b.frames[2 * s + 1][l] = j.frames[s][1];
                    }
                    b.mask |= 1 << l;
                }
                b
            })
            .collect();
        let side_stride = (LANES * self.junction_lanes.len()) as u32;
        let (mut by_junction, mut by_side) = (Vec::new(), Vec::new());
        for block in &self.cell_blocks {
            for k in 0..block.sides {
                let (mut j_row, mut s_row) = ([0; LANES], [0; LANES]);
                for (l, &c) in block.cells.iter().enumerate() {
                    if c != u32::MAX {
                        let e = (self.ring_start[c as usize] + k) as usize;
                        j_row[l] = self.ring_junction[e];
                        s_row[l] = self.ring_junction[e] + side_stride * self.ring_side[e] as u32;
                    }
                }
                by_junction.push(j_row);
                by_side.push(s_row);
            }
        }
        self.slot_junction = by_junction;
        self.slot_side_junction = by_side;
    }

    /// Groups cells by side count (stable in cell index) into blocks of [`LANES`] cells.
    fn build_cell_blocks(&mut self, n_cols: usize) {
        // Counting sort by side count, stable in cell index.
        let max_sides = (0..self.n_cells()).map(|c| self.ring(c).len()).max().unwrap_or(0);
        let mut first = vec![0usize; max_sides + 2];
        for c in 0..self.n_cells() {
            first[self.ring(c).len() + 1] += 1;
        }
        for k in 1..first.len() {
            first[k] += first[k - 1];
        }
        let mut order = vec![0u32; self.n_cells()];
        for c in 0..self.n_cells() {
            let slot = &mut first[self.ring(c).len()];
            order[*slot] = c as u32;
            *slot += 1;
        }
        let mut i = 0;
        while i < order.len() {
            let sides = self.ring(order[i] as usize).len();
            let mut cells = [u32::MAX; LANES];
            let mut l = 0;
            while l < LANES && i < order.len() && self.ring(order[i] as usize).len() == sides {
                cells[l] = order[i];
                l += 1;
                i += 1;
            }
            let row_start = self.slot_col.len() as u32;
            for k in 0..sides {
                let mut row = [u32::MAX; LANES];
                for (lane, &c) in cells.iter().enumerate() {
                    if c != u32::MAX {
                        row[lane] = self.ring_start[c as usize] + k as u32;
                    }
                }
                self.slot_col.push(row.map(|e| if e == u32::MAX { n_cols as u32 } else { self.ring_col[e as usize] }));
                self.slot_shift.push(row.map(|e| if e == u32::MAX { [0.0; 2] } else { self.ring_shift[e as usize] }));
            }
            self.cell_blocks.push(CellBlock { sides: sides as u32, row_start, cells });
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.ring_start.len() - 1
    }

    /// Flat ring-entry range of cell `c`.
    #[inline]
    pub fn ring(&self, c: usize) -> std::ops::Range<usize> {
        self.ring_start[c] as usize..self.ring_start[c + 1] as usize
    }
}

#[inline]
fn sub_i(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

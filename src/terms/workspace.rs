//! Lane blocks: the layout in which the terms see the tissue.
//!
//! One evaluation walks the tissue block by block. A **junction block** is [`LANES`] junctions
//! (lane = junction) with the four corners of each lateral face; a **cell block** is up to
//! [`LANES`] cells of equal side count (lane = cell, row `k` = the `k`-th ring entry). Each block is
//! gathered into small buffers that stay in L1, every term of the model that acts on that element
//! runs branch-free arithmetic over whole lanes (which the compiler vectorises), and the block's
//! gradient is scattered to the columns at once. Element kinds that no term acts on are never
//! gathered.

use crate::state::{CellBlock, Tissue, LANES};
use std::any::Any;

/// One value per lane.
pub type Lane = [f64; LANES];

/// One row of a cell block: `x_a, y_a, x_b, y_b` per lane.
pub type Row = [Lane; 4];

/// The element a term acts on (tyssue's effector convention).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// Junctions: the term sees every lateral face `(P_a, Q_a, Q_b, P_b)`.
    Junction,
    /// Cells: the term sees every cell's apical and basal rings.
    Cell,
    /// The whole tissue: a fused kernel that organises its own passes.
    Tissue,
}

/// Junction block coordinate slots: the face `(P_a, Q_a, Q_b, P_b)` of junction `P → Q`.
pub mod jslot {
    /// Apical x of the first column.
    pub const PAX: usize = 0;
    /// Apical y of the first column.
    pub const PAY: usize = 1;
    /// Apical x of the second column (unwrapped).
    pub const QAX: usize = 2;
    /// Apical y of the second column (unwrapped).
    pub const QAY: usize = 3;
    /// Basal x of the second column (unwrapped).
    pub const QBX: usize = 4;
    /// Basal y of the second column (unwrapped).
    pub const QBY: usize = 5;
    /// Basal x of the first column.
    pub const PBX: usize = 6;
    /// Basal y of the first column.
    pub const PBY: usize = 7;
}

/// A junction block as a term sees it.
#[derive(Debug)]
pub struct JunctionBlock<'a> {
    /// Block index: lanes are junctions `LANES·index ..`.
    pub index: usize,
    /// Number of real lanes (the last block may be partial; padding lanes are all-zero faces).
    pub len: usize,
    /// Face corners, see [`jslot`].
    pub pos: &'a [Lane; 8],
    /// Tissue height.
    pub h0: f64,
    /// The tissue, for per-junction data such as line tensions.
    pub tissue: &'a Tissue,
}

/// A cell block as a term sees it.
#[derive(Debug)]
pub struct CellRows<'a> {
    /// Rows `x_a, y_a, x_b, y_b` per lane, relative to each lane cell's first basal point.
    pub pos: &'a [[Lane; 4]],
    /// 1 for a real lane, 0 for padding (padding rings are all zero).
    pub mask: &'a Lane,
    /// Tissue height.
    pub h0: f64,
    /// The block's layout.
    pub block: &'a CellBlock,
}

/// Reusable per-block buffers.
#[derive(Default)]
pub struct Workspace {
    rows: Vec<[Lane; 4]>,
    row_grad: Vec<[Lane; 4]>,
    /// Apical rows of one cell block, for the terms' screens.
    apical: Vec<[Lane; 2]>,
    /// Per-row scratch for the cell terms (edge unit vectors and the like).
    pub(crate) scratch: Vec<[Lane; 4]>,
    /// Buffers a term keeps between evaluations, one of each type ([`Workspace::buffers_of`]).
    term_buffers: Vec<Box<dyn Any + Send + Sync>>,
}

impl std::fmt::Debug for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workspace")
            .field("rows", &self.rows.len())
            .field("scratch", &self.scratch.len())
            .field("term_buffers", &self.term_buffers.len())
            .finish()
    }
}

/// Gathers junction block `index` (junctions `js`) of the tissue.
#[inline]
pub(crate) fn gather_junctions(t: &Tissue, js: &[crate::state::Junction], pos: &mut [Lane; 8]) {
    let cols = t.columns();
    for (l, j) in js.iter().enumerate() {
        write_corners(cols, j, l, pos);
    }
}

/// Writes lane `l` of the face corners (slots of [`jslot`]) of junction `j` into `pos[..8]`,
/// the second column unwrapped by the junction's periodic shift.
#[inline(always)]
pub(crate) fn write_corners(cols: &[[f64; 4]], j: &crate::state::Junction, l: usize, pos: &mut [Lane]) {
    use jslot::*;
    let p = cols[j.cols[0] as usize];
    let q = cols[j.cols[1] as usize];
    pos[PAX][l] = p[0];
    pos[PAY][l] = p[1];
    pos[PBX][l] = p[2];
    pos[PBY][l] = p[3];
    pos[QAX][l] = q[0] + j.shift[0];
    pos[QAY][l] = q[1] + j.shift[1];
    pos[QBX][l] = q[2] + j.shift[0];
    pos[QBY][l] = q[3] + j.shift[1];
}

/// Adds a junction block's gradient to the columns.
#[inline]
pub(crate) fn scatter_junctions(js: &[crate::state::Junction], g: &[Lane; 8], grad: &mut [[f64; 4]]) {
    use jslot::*;
    for (l, j) in js.iter().enumerate() {
        let p = &mut grad[j.cols[0] as usize];
        p[0] += g[PAX][l];
        p[1] += g[PAY][l];
        p[2] += g[PBX][l];
        p[3] += g[PBY][l];
        let q = &mut grad[j.cols[1] as usize];
        q[0] += g[QAX][l];
        q[1] += g[QAY][l];
        q[2] += g[QBX][l];
        q[3] += g[QBY][l];
    }
}

impl Workspace {
    /// The buffers of type `T` a term keeps between evaluations (created empty on first use), so
    /// that each term owns the layout of its scratch and the workspace knows none of them.
    pub(crate) fn buffers_of<T: Default + Send + Sync + 'static>(&mut self) -> &mut T {
        let slot = match self.term_buffers.iter().position(|b| b.is::<T>()) {
            Some(slot) => slot,
            None => {
                self.term_buffers.push(Box::new(T::default()));
                self.term_buffers.len() - 1
            }
        };
        self.term_buffers[slot].downcast_mut().expect("the slot was found or made for T")
    }

    /// Gathers cell block `block` and zeroes its row gradient; returns the lane mask.
    ///
    /// Coordinates are taken relative to each lane cell's first basal point, so that cells far
    /// from the origin keep every digit of their areas and volumes.
    pub(crate) fn gather_cells(&mut self, t: &Tissue, block: &CellBlock) -> (Lane, &mut Self) {
        let n = block.sides as usize;
        self.row_grad.clear();
        self.row_grad.resize(n, [[0.0; LANES]; 4]);
        if self.scratch.len() < n {
            self.scratch.resize(n, [[0.0; LANES]; 4]);
        }
        let mut mask = [0.0; LANES];
        for l in 0..LANES {
            mask[l] = if block.cells[l] == u32::MAX { 0.0 } else { 1.0 };
        }
        gather_rows(t, block, &mut self.rows);
        (mask, self)
    }

    /// Gathers the apical rows of cell block `block`, with the values [`Workspace::gather_cells`]
    /// gives them (padding lanes zero).
    pub(crate) fn gather_apical(&mut self, t: &Tissue, block: &CellBlock) -> &[[Lane; 2]] {
        gather_rows(t, block, &mut self.apical);
        &self.apical
    }

    /// The gathered rows, their gradient and the scratch rows.
    pub(crate) fn cell_buffers(&mut self) -> (&[Row], &mut [Row], &mut [Row]) {
        (&self.rows, &mut self.row_grad, &mut self.scratch)
    }

    /// Adds the current cell block's gradient to the columns (padding lanes are dropped). A block
    /// whose gradient is all zero (the small-angle term with corners that pass its screen but are
    /// not active) is skipped: a column's gradient starts at +0 and sums of additions never make
    /// it −0, so adding ±0 would leave every bit as it is.
    pub(crate) fn scatter_cells(&self, t: &Tissue, block: &CellBlock, grad: &mut [[f64; 4]]) {
        if self.row_grad.iter().all(|r| r.iter().all(|c| c.iter().all(|&x| x == 0.0))) {
            return;
        }
        let topo = t.topology();
        let r0 = block.row_start as usize;
        let n = block.sides as usize;
        for (g, scol) in self.row_grad.iter().zip(&topo.slot_col[r0..r0 + n]) {
            for l in 0..LANES {
                if let Some(c) = grad.get_mut(scol[l] as usize) {
                    c[0] += g[0][l];
                    c[1] += g[1][l];
                    c[2] += g[2][l];
                    c[3] += g[3][l];
                }
            }
        }
    }
}

/// The first `R` coordinates (`x_a, y_a[, x_b, y_b]`) of cell block `block`'s rows into `rows`,
/// relative to each lane cell's first basal point. Padding lanes name the dummy column
/// `n_columns`: they read zeros (and their gradient is dropped by the scatter).
#[inline]
fn gather_rows<const R: usize>(t: &Tissue, block: &CellBlock, rows: &mut Vec<[Lane; R]>) {
    let topo = t.topology();
    let cols = t.columns();
    let (r0, n) = (block.row_start as usize, block.sides as usize);
    rows.resize(n, [[0.0; LANES]; R]);
    let origin = topo.slot_col[r0].map(|c| cols.get(c as usize).map_or([0.0; 2], |p| [p[2], p[3]]));
    let slots = topo.slot_col[r0..r0 + n].iter().zip(&topo.slot_shift[r0..r0 + n]);
    for (row, (scol, sshift)) in rows.iter_mut().zip(slots) {
        for l in 0..LANES {
            let p = cols.get(scol[l] as usize).copied().unwrap_or([0.0; 4]);
            let s = [sshift[l][0] - origin[l][0], sshift[l][1] - origin[l][1]];
            for d in 0..R {
                row[d][l] = p[d] + s[d % 2];
            }
        }
    }
}

/// Sum of the lanes in a fixed order.
#[inline]
pub(crate) fn lane_total(v: &Lane) -> f64 {
    // Pairwise in a fixed order, for any power-of-two lane count.
    let mut w = *v;
    let mut n = LANES;
    while n > 1 {
        n /= 2;
        for l in 0..n {
            w[l] += w[l + n];
        }
    }
    w[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A term's buffers persist between calls, one per type, each created empty on first use.
    #[test]
    fn each_type_of_buffers_is_kept_apart_and_persists() {
        let mut ws = Workspace::default();
        ws.buffers_of::<Vec<f64>>().push(1.5);
        ws.buffers_of::<Vec<u32>>().extend([7, 8]);
        assert_eq!(ws.buffers_of::<Vec<f64>>(), &vec![1.5]);
        assert_eq!(ws.buffers_of::<Vec<u32>>(), &vec![7, 8]);
        assert_eq!(ws.term_buffers.len(), 2);
    }
}

//! The tissue: a periodic monolayer of polyhedral cells built on vertex columns.

use super::{PeriodicBox, Topology};
use crate::error::StateError;

/// A monolayer of `N_c` cells in a periodic box.
///
/// Every cell is a polyhedron with an apical polygon on `z = h0`, a basal polygon on `z = 0` and
/// one lateral quadrilateral per junction (docs/model.md §1). The unit of motion is a vertex column
/// `[x_a, y_a, x_b, y_b]`; cells are rings of column indices, counter-clockwise seen from +z.
///
/// The rings are the source of truth; [`Topology`] is derived from them: compiled whole when a
/// tissue is built, wrapped or rescaled, and edited locally by T1 transitions, so the force
/// kernel always reads a flat, consistent layout and a T1 costs the same at any tissue size.
///
/// A tissue is *canonical* when its topology is as [`Topology::compile`] makes it from the rings
/// and positions (see [`Tissue::canonicalize`]); a tissue loaded from a state file is canonical,
/// and so is every tissue a protocol hands on, so that a run continued in memory and one
/// continued from a saved state give the same bits.
#[derive(Clone, Debug)]
pub struct Tissue {
    bx: PeriodicBox,
    h0: f64,
    columns: Vec<[f64; 4]>,
    cells: Vec<Vec<u32>>,
    tensions: Option<Vec<f64>>,
    topo: Topology,
    canonical: bool,
    /// Counts the topology's changes (see [`Tissue::topology_revision`]).
    revision: u64,
}

impl Tissue {
    /// Builds and validates a tissue: at least one cell, ring indices in range, rings of at least
    /// three columns, every junction shared by exactly two cells, rings
    /// counter-clockwise on both sides, `h0` in [`H0_RANGE`], box sides `> 0`, every coordinate
    /// finite, every basal point within [`MAX_BOXES_OUTSIDE`] box lengths of the box and every
    /// apical point less than half a box from its basal point.
    pub fn new(bx: PeriodicBox, h0: f64, columns: Vec<[f64; 4]>, cells: Vec<Vec<u32>>) -> Result<Self, StateError> {
        Self::build(bx, h0, columns, cells, true)
    }

    /// Builds a tissue the engine itself computed (a run's end state, read back from a cache entry
    /// whose digest it verified) with every check of [`Tissue::new`] except the orientation of the
    /// polygons: the dynamics can squeeze a cell's polygon through zero area (measured: the
    /// 1024-cell tissue of seed 3 relaxed at q_a0 = 1.5 ends with one inverted cell), and such a
    /// cell is a result to measure ([`crate::observables::ShapeSummary::inverted`]), not a bad
    /// input. The rings' combinatorics (junctions shared by two cells in opposite directions)
    /// are checked as always.
    pub fn from_computed(
        bx: PeriodicBox,
        h0: f64,
        columns: Vec<[f64; 4]>,
        cells: Vec<Vec<u32>>,
    ) -> Result<Self, StateError> {
        Self::build(bx, h0, columns, cells, false)
    }

    fn build(
        bx: PeriodicBox,
        h0: f64,
        columns: Vec<[f64; 4]>,
        cells: Vec<Vec<u32>>,
        oriented: bool,
    ) -> Result<Self, StateError> {
        check_h0("h0", h0)?;
        box_side("box[0] (Lx)", bx.lx)?;
        box_side("box[1] (Ly)", bx.ly)?;
        if let Some(v) = columns.iter().flatten().find(|v| !v.is_finite()) {
            return Err(StateError::OutOfRange { field: "columns", value: *v, allowed: "finite numbers" });
        }
        if cells.is_empty() {
            return Err(StateError::NoCells);
        }
        check_column_positions(&bx, &columns)?;
        if oriented {
            check_ring_orientation(&bx, &columns, &cells)?;
        }
        // A column no ring uses is allowed here: it is the spare of a pending 4-fold column (a
        // tissue between a T1's merge and its resolution). State files list such columns.
        let topo = Topology::compile(&bx, &columns, &cells)?;
        let tissue = Self { bx, h0, columns, cells, tensions: None, topo, canonical: true, revision: 0 };
        if oriented {
            for c in 0..tissue.n_cells() {
                let area = tissue.apical_area(c);
                if area.is_nan() || area <= 0.0 {
                    return Err(StateError::Clockwise { cell: c, area });
                }
            }
        }
        Ok(tissue)
    }

    /// A number that changes whenever the topology does (a T1 edit, a recompile, new rings), so
    /// that whoever keeps data per junction can tell whether its junction list is still this one.
    pub fn topology_revision(&self) -> u64 {
        self.revision
    }

    /// The periodic box.
    pub fn periodic_box(&self) -> PeriodicBox {
        self.bx
    }

    /// The tissue height `h0` (apical plane at `z = h0`, basal at `z = 0`).
    pub fn h0(&self) -> f64 {
        self.h0
    }

    /// Vertex columns `[x_a, y_a, x_b, y_b]`.
    pub fn columns(&self) -> &[[f64; 4]] {
        &self.columns
    }

    /// Mutable vertex columns. Moving points keeps the topology valid as long as no edge grows
    /// beyond half the box; the stored periodic images stay attached to the columns.
    pub fn columns_mut(&mut self) -> &mut [[f64; 4]] {
        &mut self.columns
    }

    /// The cells' rings of column indices, counter-clockwise seen from +z.
    pub fn cells(&self) -> &[Vec<u32>] {
        &self.cells
    }

    /// The compiled topology the kernel reads.
    pub fn topology(&self) -> &Topology {
        &self.topo
    }

    /// Number of cells `N_c`.
    pub fn n_cells(&self) -> usize {
        self.cells.len()
    }

    /// Number of vertex columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// Number of junctions.
    pub fn n_junctions(&self) -> usize {
        self.topo.junctions.len()
    }

    /// Per-junction line tensions `γ_k`, if the tissue carries them.
    pub fn junction_tensions(&self) -> Option<&[f64]> {
        self.tensions.as_deref()
    }

    /// Sets per-junction line tensions (one per junction, in [`Topology::junctions`] order).
    pub fn set_junction_tensions(&mut self, gamma: Option<Vec<f64>>) -> Result<(), StateError> {
        if let Some(g) = &gamma {
            if g.len() != self.n_junctions() {
                return Err(StateError::JunctionDataLength {
                    field: "junction_tensions",
                    len: g.len(),
                    expected: self.n_junctions(),
                });
            }
        }
        self.tensions = gamma;
        Ok(())
    }

    /// Mutable line tensions, if present.
    pub fn junction_tensions_mut(&mut self) -> Option<&mut [f64]> {
        self.tensions.as_deref_mut()
    }

    /// Moves every column into the box (by its basal point) and recompiles the periodic images.
    pub fn wrap(&mut self) {
        let bx = self.bx;
        for col in &mut self.columns {
            let sx = bx.lx * (col[2] / bx.lx).floor();
            let sy = bx.ly * (col[3] / bx.ly).floor();
            col[0] -= sx;
            col[2] -= sx;
            col[1] -= sy;
            col[3] -= sy;
        }
        self.recompile().expect("wrapping cannot change a valid topology");
    }

    /// Maps box and points by `x → sx·x`, `y → sy·y` (pure shear is `sx = ξ`, `sy = 1/ξ`; the
    /// height rescaling of docs/model.md §4 is `sx = sy`). Periodic images are unchanged; the compiled
    /// topology is rebuilt for the new box.
    pub fn scale_in_plane(&mut self, sx: f64, sy: f64) {
        self.bx = PeriodicBox::new(self.bx.lx * sx, self.bx.ly * sy);
        for col in &mut self.columns {
            col[0] *= sx;
            col[2] *= sx;
            col[1] *= sy;
            col[3] *= sy;
        }
        self.recompile().expect("an affine map keeps a valid topology valid");
    }

    /// Moves every basal point onto its apical point: right prisms. The 2D APE model lives on the
    /// apical layer; keeping the basal layer a copy lets it reuse the column machinery (T1
    /// lengths `ℓ = (l_a + l_b)/2` become the apical lengths). Periodic images are unchanged.
    pub fn make_prismatic(&mut self) {
        for col in &mut self.columns {
            col[2] = col[0];
            col[3] = col[1];
        }
    }

    /// Changes the tissue height to `h0` (the planes move; in-plane points stay).
    pub fn set_h0(&mut self, h0: f64) -> Result<(), StateError> {
        check_h0("h0", h0)?;
        self.h0 = h0;
        Ok(())
    }

    /// Rebuilds the compiled topology from the rings and the current positions (a full compile:
    /// the tissue becomes canonical). Junction tensions follow their junctions (by column pair)
    /// into the compiled order.
    pub fn recompile(&mut self) -> Result<(), StateError> {
        let topo = Topology::compile(&self.bx, &self.columns, &self.cells)?;
        if let Some(g) = &self.tensions {
            let index: std::collections::HashMap<[u32; 2], usize> =
                self.topo.junctions.iter().enumerate().map(|(i, j)| (j.cols, i)).collect();
            let carried = topo
                .junctions
                .iter()
                .map(|j| {
                    let i = index.get(&j.cols).or_else(|| index.get(&[j.cols[1], j.cols[0]]));
                    g[*i.expect("a recompile keeps every junction")]
                })
                .collect();
            self.tensions = Some(carried);
        }
        self.topo = topo;
        self.canonical = true;
        self.revision += 1;
        Ok(())
    }

    /// Whether the topology is as a full compile makes it (see the type's docs).
    pub fn is_canonical(&self) -> bool {
        self.canonical
    }

    /// Makes the tissue canonical (a full compile, see [`Tissue::recompile`]) if local topology
    /// edits left it otherwise; a no-op on a canonical tissue. Protocols call it where they hand
    /// a tissue on, so that what continues in memory equals what a state file reloads.
    pub fn canonicalize(&mut self) {
        if !self.canonical {
            self.recompile().expect("locally edited topologies stay valid");
        }
    }

    /// Replaces the rings (a topology change) and recompiles. Junction tensions, if any, must be
    /// supplied for the new junction list.
    pub fn set_cells(&mut self, cells: Vec<Vec<u32>>, tensions: Option<Vec<f64>>) -> Result<(), StateError> {
        let topo = Topology::compile(&self.bx, &self.columns, &cells)?;
        self.cells = cells;
        self.topo = topo;
        self.canonical = true;
        self.revision += 1;
        self.tensions = None;
        self.set_junction_tensions(tensions)
    }

    /// Moves the named columns, replaces the rings of some cells and edits the topology locally
    /// ([`Topology`]'s local edits; `rename` names old junctions after the edit). Junction
    /// tensions follow the edit; new junctions get tension 0 (the caller draws fresh ones). A refused
    /// edit changes nothing: the old rings and positions are restored and the error returned.
    pub(super) fn edit_rings(
        &mut self,
        edits: Vec<(u32, Vec<u32>)>,
        rename: &dyn Fn((u32, u32)) -> (u32, u32),
        moves: &[(u32, [f64; 4])],
    ) -> Result<super::JunctionEdit, StateError> {
        let old_positions: Vec<(u32, [f64; 4])> = moves.iter().map(|&(c, _)| (c, self.columns[c as usize])).collect();
        for &(c, p) in moves {
            self.columns[c as usize] = p;
        }
        let mut edited: Vec<u32> = edits.iter().map(|e| e.0).collect();
        edited.sort_unstable();
        edited.dedup();
        let mut old = Vec::with_capacity(edits.len());
        for (c, ring) in edits {
            old.push((c, std::mem::replace(&mut self.cells[c as usize], ring)));
        }
        match self.topo.edit_cells(&self.bx, &self.columns, &self.cells, &edited, rename) {
            Ok(edit) => {
                self.revision += 1;
                if let Some(g) = self.tensions.as_mut() {
                    edit.apply(g, |_| 0.0);
                }
                self.canonical = false;
                Ok(edit)
            }
            Err(e) => {
                for (c, ring) in old.into_iter().rev() {
                    self.cells[c as usize] = ring;
                }
                for (c, p) in old_positions.into_iter().rev() {
                    self.columns[c as usize] = p;
                }
                Err(e)
            }
        }
    }

    /// Unwrapped apical and basal points of cell `c`'s ring, in the cell's own frame.
    pub fn cell_points(&self, c: usize) -> impl Iterator<Item = [f64; 4]> + '_ {
        self.topo.ring(c).map(move |e| {
            let p = self.columns[self.topo.ring_col[e] as usize];
            let s = self.topo.ring_shift[e];
            [p[0] + s[0], p[1] + s[1], p[2] + s[0], p[3] + s[1]]
        })
    }

    /// Signed (shoelace) apical area of cell `c`.
    pub fn apical_area(&self, c: usize) -> f64 {
        crate::geometry::shoelace(self.cell_points(c).map(|p| [p[0], p[1]]))
    }
}

/// The tissue heights the suite accepts, `[10⁻³, 10³]`: cells have unit volume, so their area is
/// `1/h0`, and beyond these bounds a cell is a needle or a sheet a million times wider than tall,
/// far outside the model's regime (the paper uses 1 to 2), where lengths lose their digits.
pub const H0_RANGE: (f64, f64) = (1e-3, 1e3);

/// Checks a tissue height against [`H0_RANGE`], naming `field`.
pub fn check_h0(field: &'static str, h0: f64) -> Result<(), StateError> {
    if h0.is_finite() && (H0_RANGE.0..=H0_RANGE.1).contains(&h0) {
        Ok(())
    } else {
        Err(StateError::OutOfRange { field, value: h0, allowed: "between 0.001 and 1000 (cell area is 1/h0)" })
    }
}

/// The longest box side a state may have: 2²⁰ cells (the most a tissue may have) of the largest
/// area (1/h0 = 1000) span 3.3·10⁴ in a square box.
pub const MAX_BOX_SIDE: f64 = 1e6;

fn box_side(field: &'static str, v: f64) -> Result<(), StateError> {
    if v.is_finite() && v > 0.0 && v <= MAX_BOX_SIDE {
        Ok(())
    } else {
        Err(StateError::OutOfRange { field, value: v, allowed: "a length > 0 and at most 1e6" })
    }
}

/// How far outside the box, in box lengths, a basal point may lie. Runs never wrap their points
/// (see [`PeriodicBox`]), so a long run may carry some a box length or so outside it; a point
/// hundreds of box lengths away is a corrupted coordinate, and would cost the minimum-image
/// arithmetic its precision.
pub const MAX_BOXES_OUTSIDE: f64 = 100.0;

/// Refuses basal points far outside the box and apical points half a box or more from their own
/// basal point (the column's image is its basal point's, so such a column has no meaning).
fn check_column_positions(bx: &PeriodicBox, columns: &[[f64; 4]]) -> Result<(), StateError> {
    let l = [bx.lx, bx.ly];
    for (k, p) in columns.iter().enumerate() {
        for axis in 0..2 {
            let basal = p[2 + axis];
            if basal < -MAX_BOXES_OUTSIDE * l[axis] || basal > (MAX_BOXES_OUTSIDE + 1.0) * l[axis] {
                return Err(StateError::ColumnOutsideBox { column: k, axis, value: basal, length: l[axis] });
            }
            let tilt = p[axis] - basal;
            if tilt.abs() >= 0.5 * l[axis] {
                return Err(StateError::TiltedColumn { column: k, axis, offset: tilt, length: l[axis] });
            }
        }
    }
    Ok(())
}

/// Refuses a ring whose basal polygon, unwrapped by minimum images from point to point, is
/// clockwise or degenerate, naming that cell; without this check a reversed ring shows up as an
/// edge its neighbour traverses in the same direction, and the neighbour would be blamed.
fn check_ring_orientation(bx: &PeriodicBox, columns: &[[f64; 4]], cells: &[Vec<u32>]) -> Result<(), StateError> {
    for (c, ring) in cells.iter().enumerate() {
        if ring.len() < 3 || ring.iter().any(|&k| k as usize >= columns.len()) {
            continue; // the compiler names these faults
        }
        // Unwrapped basal points relative to the ring's first one.
        let (mut x, mut y) = (0.0, 0.0);
        let mut twice_area = 0.0;
        for k in 1..=ring.len() {
            let (p, q) = (columns[ring[k - 1] as usize], columns[ring[k % ring.len()] as usize]);
            let d = bx.min_image([q[2] - p[2], q[3] - p[3]]);
            let (nx, ny) = (x + d[0], y + d[1]);
            twice_area += x * ny - nx * y;
            (x, y) = (nx, ny);
        }
        // The unwrapped ring need not close where it began (a winding ring): the compiler names
        // that fault, and the shoelace sum above is then not an area.
        let closes = x.abs() < 0.5 * bx.lx && y.abs() < 0.5 * bx.ly;
        if closes && (twice_area.is_nan() || twice_area <= 0.0) {
            return Err(StateError::Clockwise { cell: c, area: 0.5 * twice_area });
        }
    }
    Ok(())
}

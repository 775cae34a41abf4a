//! Tissue state: the periodic box, vertex columns, cells and their compiled topology.

mod honeycomb;
mod io;
mod periodic_box;
mod t1;
mod tissue;
mod topology;
mod topology_edit;

pub use honeycomb::{hexagon_edge, honeycomb, HoneycombSpec, MAX_CELLS};
pub use io::{load_state, load_state_with_provenance, parse_state, save_state, StateFile};
pub use periodic_box::PeriodicBox;
pub use t1::{FourFold, T1Refusal};
pub use tissue::{check_h0, Tissue, H0_RANGE, MAX_BOXES_OUTSIDE, MAX_BOX_SIDE};
pub use topology::{CellBlock, Junction, JunctionLanes, Topology, LANES};
pub use topology_edit::JunctionEdit;

/// Index of the apical x coordinate in a column `[x_a, y_a, x_b, y_b]`.
pub const XA: usize = 0;
/// Index of the apical y coordinate.
pub const YA: usize = 1;
/// Index of the basal x coordinate.
pub const XB: usize = 2;
/// Index of the basal y coordinate.
pub const YB: usize = 3;

//! The fused kernel's scratch: per-junction and per-cell data kept between evaluations.

use crate::terms::Lane;

/// Per-junction data of the fused kernel, kept between evaluations to avoid reallocation.
#[derive(Debug, Default)]
pub(super) struct FusedBuffers {
    /// Face corners (8 slots) per junction block; the cell frames are read from the topology.
    pub(super) corners: Vec<[Lane; 8]>,
    /// Apical length per junction.
    pub(super) len: Vec<Lane>,
    /// Volume contributions: blocks of side 0, then blocks of side 1 from
    /// [`Topology::side_stride`].
    pub(super) t: Vec<Lane>,
    /// Per cell: perimeter tension and volume tension.
    pub(super) cell: Vec<[f64; 2]>,
    /// Per junction block: the tensions of both cells, per lane.
    pub(super) coef: Vec<[Lane; 3]>,
    /// Per cell: `p_a − p_0` and `v − v_0` (x86 passes, for the energies in cell order).
    pub(super) dev: Vec<[f64; 2]>,
    /// Per junction block: the lateral faces' doubled triangle areas `R_m` (x86 passes).
    pub(super) roots: Vec<[Lane; 4]>,
}

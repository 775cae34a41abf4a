//! Error types with messages that name the offending field, cell or parameter.

use thiserror::Error;

/// A number as a message shows it: plainly from 10⁻⁴ to 10⁶ (`0.35`, `1000`), in e-notation
/// beyond (`1e308`, `1e-300`), so that no message spells out three hundred digits.
pub fn shown(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A tissue state that violates the model's invariants.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StateError {
    /// A cell ring with fewer than three columns.
    #[error("cell {cell}: ring has {len} columns, at least 3 are required")]
    ShortRing {
        /// Cell index.
        cell: usize,
        /// Ring length found.
        len: usize,
    },
    /// A ring entry that is not a column index.
    #[error("cell {cell}: column index {column} is out of range (the state has {n_columns} columns, valid indices 0..={max})", max = n_columns.saturating_sub(1))]
    ColumnOutOfRange {
        /// Cell index.
        cell: usize,
        /// Offending index.
        column: usize,
        /// Number of columns in the state.
        n_columns: usize,
    },
    /// The same column twice in a row in a ring.
    #[error("cell {cell}: column {column} appears twice in a row in the ring")]
    RepeatedColumn {
        /// Cell index.
        cell: usize,
        /// Column index.
        column: usize,
    },
    /// A directed edge used by two cells in the same direction.
    #[error("cells {first} and {cell} both traverse edge {from} -> {to}: one of the two rings is out of order (rings must all be counter-clockwise seen from +z, so that the two cells of a junction traverse it in opposite directions)")]
    DuplicateEdge {
        /// The cell that traversed the edge first.
        first: usize,
        /// Cell index.
        cell: usize,
        /// First column.
        from: usize,
        /// Second column.
        to: usize,
    },
    /// An edge with no neighbouring cell on the other side.
    #[error("cell {cell}: junction {from}-{to} belongs to this cell only; every junction must be shared by exactly two cells")]
    UnpairedJunction {
        /// Cell index.
        cell: usize,
        /// First column.
        from: usize,
        /// Second column.
        to: usize,
    },
    /// A cell that borders itself across the periodic box.
    #[error("cell {cell}: junction {from}-{to} has this cell on both sides (box too small for the tissue?)")]
    SelfNeighbour {
        /// Cell index.
        cell: usize,
        /// First column.
        from: usize,
        /// Second column.
        to: usize,
    },
    /// Two cells disagree on the periodic image of a junction.
    #[error("cells {cell} and {other}: junction {from}-{to} has inconsistent periodic images (an edge longer than half the box?)")]
    InconsistentImages {
        /// Cell index.
        cell: usize,
        /// The neighbouring cell.
        other: usize,
        /// First column.
        from: usize,
        /// Second column.
        to: usize,
    },
    /// A ring that winds around the torus.
    #[error("cell {cell}: ring winds around the periodic box (an edge longer than half the box?)")]
    WindingRing {
        /// Cell index.
        cell: usize,
    },
    /// A ring that is clockwise (or degenerate) seen from +z.
    #[error("cell {cell}: the ring is clockwise or degenerate seen from +z (signed area {area:.6e}); rings must be counter-clockwise")]
    Clockwise {
        /// Cell index.
        cell: usize,
        /// Signed apical area.
        area: f64,
    },
    /// A basal point far outside the box.
    #[error("column {column}: basal {coord} = {value:e} lies more than {limit} box lengths ({length}) outside the box; wrap the points into the box", coord = ["x_b", "y_b"][*axis], limit = crate::state::MAX_BOXES_OUTSIDE)]
    ColumnOutsideBox {
        /// Column index.
        column: usize,
        /// 0 for x, 1 for y.
        axis: usize,
        /// The coordinate.
        value: f64,
        /// The box length along that axis.
        length: f64,
    },
    /// An apical point half a box or more from its basal point.
    #[error("column {column}: the apical point is {offset:e} from the basal point along {coord}, half the box ({half}) or more; a column's apical and basal points must be closer", coord = ["x", "y"][*axis], half = 0.5 * length)]
    TiltedColumn {
        /// Column index.
        column: usize,
        /// 0 for x, 1 for y.
        axis: usize,
        /// `x_a - x_b` or `y_a - y_b`.
        offset: f64,
        /// The box length along that axis.
        length: f64,
    },
    /// A column no cell uses and the state file does not list as a spare.
    #[error("column {column} is used by no cell; remove it, or list it in spare_columns if it is the spare of a pending 4-fold column")]
    UnusedColumn {
        /// Column index.
        column: usize,
    },
    /// A listed spare column that a cell uses, or that does not exist.
    #[error("spare_columns: column {column} {reason}")]
    BadSpare {
        /// Column index.
        column: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A tissue without cells.
    #[error("the tissue has no cells; a state needs at least one cell")]
    NoCells,
    /// A parameter outside its allowed range.
    #[error("{field} = {} is out of range: {allowed}", shown(*value))]
    OutOfRange {
        /// Field name as the user writes it.
        field: &'static str,
        /// Value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// An optional term's parameter outside its allowed range (`field` is its path,
    /// `model.terms.TERM.PARAMETER`).
    #[error("{field} = {} is out of range: {allowed}", shown(*value))]
    TermOutOfRange {
        /// The parameter's path as the user writes it.
        field: String,
        /// Value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// An optional term or parameter that does not exist, or a required parameter left out.
    #[error("{field}: {problem}")]
    TermField {
        /// The path as the user writes it (`model.terms.TERM[.PARAMETER]`).
        field: String,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// A per-junction array whose length does not match the junction count.
    #[error("{field} has {len} entries, the tissue has {expected} junctions")]
    JunctionDataLength {
        /// Field name.
        field: &'static str,
        /// Entries given.
        len: usize,
        /// Junctions in the tissue.
        expected: usize,
    },
}

/// A relaxation that cannot go on: instability, non-finite numbers, or exhausted budget.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    /// A non-finite energy or force.
    #[error(
        "{integrator}: non-finite {what} at step {step} (t = {t:.6}, Δt = {dt}); the step is unstable — reduce Δt"
    )]
    NonFinite {
        /// Integrator name.
        integrator: &'static str,
        /// "energy" or "force".
        what: &'static str,
        /// Step index.
        step: u64,
        /// Simulation time.
        t: f64,
        /// Time step.
        dt: f64,
    },
    /// An Euler step that is beyond the stability limit.
    #[error("euler: unstable at Δt = {dt} (step {step}, t = {t:.6}): {reason}; reduce Δt below the stability limit")]
    Unstable {
        /// Time step.
        dt: f64,
        /// Step index.
        step: u64,
        /// Simulation time.
        t: f64,
        /// What was seen.
        reason: String,
    },
    /// A 4-fold column that cannot be resolved in its periodic box.
    #[error("T1: the 4-fold column {column} cannot be resolved: {reason} (a tissue of a few cells across is too small for its T1s: use more cells)")]
    Unresolvable {
        /// The 4-fold column.
        column: u32,
        /// What the topology compiler refused.
        reason: StateError,
    },
    /// FIRE ran out of iterations before reaching the force tolerance.
    #[error("fire: max |force| = {max_force:.3e} after {steps} steps, above the tolerance {ftol:.1e} (raise --max-steps or loosen --ftol)")]
    NotConverged {
        /// Iterations done.
        steps: u64,
        /// Final max force.
        max_force: f64,
        /// Requested tolerance.
        ftol: f64,
    },
}

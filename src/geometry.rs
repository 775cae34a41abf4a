//! Reference geometry: cell perimeters, areas, lateral areas and volumes (docs/model.md §1).
//!
//! These functions are written for clarity with plain 3D vector algebra: they are the
//! independent reference the optimised force kernel ([`crate::terms`]) is tested against, and
//! they serve the observables, which are evaluated once per output rather than once per step.

use crate::state::Tissue;

/// Signed (shoelace) area of a closed planar polygon, positive when counter-clockwise.
/// Coordinates are taken relative to the first point to avoid cancellation far from the origin.
pub fn shoelace(points: impl IntoIterator<Item = [f64; 2]>) -> f64 {
    let mut it = points.into_iter();
    let Some(p0) = it.next() else { return 0.0 };
    let mut prev = [0.0, 0.0];
    let mut twice = 0.0;
    for p in it {
        let cur = [p[0] - p0[0], p[1] - p0[1]];
        twice += prev[0] * cur[1] - prev[1] * cur[0];
        prev = cur;
    }
    0.5 * twice
}

/// Perimeter of a closed polygon.
pub fn polygon_perimeter(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n).map(|k| dist2(points[k], points[(k + 1) % n])).sum()
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

/// Mean of a set of 3D points: the face centre of the triangulation.
pub fn centre(points: &[[f64; 3]]) -> [f64; 3] {
    let n = points.len() as f64;
    let mut c = [0.0; 3];
    for p in points {
        for d in 0..3 {
            c[d] += p[d];
        }
    }
    [c[0] / n, c[1] / n, c[2] / n]
}

/// Area of a (possibly non-planar) face triangulated about its centre: one triangle per edge.
pub fn face_area(points: &[[f64; 3]]) -> f64 {
    let c = centre(points);
    let n = points.len();
    (0..n).map(|k| 0.5 * norm3(cross3(sub3(points[k], c), sub3(points[(k + 1) % n], c)))).sum()
}

/// Signed volume contribution `Σ det[r_k, r_{k+1}, c] / 6` of an outward-oriented face
/// triangulated about its centre (divergence theorem).
pub fn face_volume(points: &[[f64; 3]]) -> f64 {
    let c = centre(points);
    let n = points.len();
    (0..n).map(|k| dot3(points[k], cross3(points[(k + 1) % n], c)) / 6.0).sum()
}

/// Lateral face of junction `(i → j)`: the quad `(a_i, a_j, b_j, b_i)` in 3D.
pub fn lateral_quad(ai: [f64; 2], aj: [f64; 2], bj: [f64; 2], bi: [f64; 2], h0: f64) -> [[f64; 3]; 4] {
    [[ai[0], ai[1], h0], [aj[0], aj[1], h0], [bj[0], bj[1], 0.0], [bi[0], bi[1], 0.0]]
}

/// Everything docs/model.md §1 measures on one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellGeometry {
    /// Number of sides (junctions).
    pub sides: usize,
    /// Apical perimeter `p_a`.
    pub apical_perimeter: f64,
    /// Basal perimeter `p_b`.
    pub basal_perimeter: f64,
    /// Apical area `a_a` (shoelace).
    pub apical_area: f64,
    /// Basal area `a_b` (shoelace).
    pub basal_area: f64,
    /// Total lateral area `a_l` (face-centre triangulation of every lateral quad).
    pub lateral_area: f64,
    /// Volume by the divergence theorem over the triangulated surface.
    pub volume: f64,
}

impl CellGeometry {
    /// Apical shape index `q_a = p_a / sqrt(a_a)`.
    pub fn apical_shape_index(&self) -> f64 {
        self.apical_perimeter / self.apical_area.sqrt()
    }

    /// Basal shape index `q_b = p_b / sqrt(a_b)`.
    pub fn basal_shape_index(&self) -> f64 {
        self.basal_perimeter / self.basal_area.sqrt()
    }
}

/// Measures cell `c` of the tissue with the reference (3D, unoptimised) formulas.
pub fn measure_cell(t: &Tissue, c: usize) -> CellGeometry {
    let h = t.h0();
    let pts: Vec<[f64; 4]> = t.cell_points(c).collect();
    // Work relative to the first basal point: the volume formula is translation-invariant only up
    // to rounding, and absolute coordinates of order L lose digits.
    let o = [pts[0][2], pts[0][3]];
    let a: Vec<[f64; 2]> = pts.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect();
    let b: Vec<[f64; 2]> = pts.iter().map(|p| [p[2] - o[0], p[3] - o[1]]).collect();
    let n = a.len();
    let top: Vec<[f64; 3]> = a.iter().map(|p| [p[0], p[1], h]).collect();
    let bottom_rev: Vec<[f64; 3]> = b.iter().rev().map(|p| [p[0], p[1], 0.0]).collect();
    let mut lateral_area = 0.0;
    let mut volume = face_volume(&top) + face_volume(&bottom_rev);
    for k in 0..n {
        let kn = (k + 1) % n;
        let quad = lateral_quad(a[k], a[kn], b[kn], b[k], h);
        lateral_area += face_area(&quad);
        // Outward orientation of the lateral face of a counter-clockwise ring.
        volume += face_volume(&[quad[1], quad[0], quad[3], quad[2]]);
    }
    CellGeometry {
        sides: n,
        apical_perimeter: polygon_perimeter(&a),
        basal_perimeter: polygon_perimeter(&b),
        apical_area: shoelace(a.iter().copied()),
        basal_area: shoelace(b.iter().copied()),
        lateral_area,
        volume,
    }
}

/// Measures every cell.
pub fn measure_all(t: &Tissue) -> Vec<CellGeometry> {
    (0..t.n_cells()).map(|c| measure_cell(t, c)).collect()
}

/// Prismatoid volume `v = (h0/6)·(A_a + A_b + 4·A_m)` of cell `c` (docs/model.md §1), with `A_m` the
/// shoelace area of the ring of midpoints. Equal to the triangulated volume to rounding.
pub fn prismatoid_volume(t: &Tissue, c: usize) -> f64 {
    let pts: Vec<[f64; 4]> = t.cell_points(c).collect();
    let aa = shoelace(pts.iter().map(|p| [p[0], p[1]]));
    let ab = shoelace(pts.iter().map(|p| [p[2], p[3]]));
    let am = shoelace(pts.iter().map(|p| [0.5 * (p[0] + p[2]), 0.5 * (p[1] + p[3])]));
    t.h0() / 6.0 * (aa + ab + 4.0 * am)
}

/// Squared apical and basal lengths of a junction.
#[inline(always)]
pub fn squared_edge_lengths(cols: &[[f64; 4]], j: &crate::state::Junction) -> [f64; 2] {
    let (p, q) = (cols[j.cols[0] as usize], cols[j.cols[1] as usize]);
    // Apical and basal x, y at once (written as one 4-vector, which the compiler keeps in one
    // register): `(q + shift) − p`.
    let s = [j.shift[0], j.shift[1], j.shift[0], j.shift[1]];
    let d: [f64; 4] = std::array::from_fn(|i| q[i] + s[i] - p[i]);
    let sq = d.map(|x| x * x);
    [sq[0] + sq[1], sq[2] + sq[3]]
}

/// Apical and basal lengths of a junction.
#[inline]
pub fn edge_lengths(cols: &[[f64; 4]], j: &crate::state::Junction) -> [f64; 2] {
    squared_edge_lengths(cols, j).map(f64::sqrt)
}

/// Apical and basal edge lengths `[l_a, l_b]` of every junction, in junction order.
pub fn junction_edge_lengths(t: &Tissue) -> Vec<[f64; 2]> {
    t.topology().junctions.iter().map(|j| edge_lengths(t.columns(), j)).collect()
}

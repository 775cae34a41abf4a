//! The Hessian of the energy at a relaxed state, in the motions the state admits, and the
//! derivatives of the energy along the pure shear of docs/model.md §5: the inputs of the
//! linear-response shear modulus ([`super::linear_response`]).
//!
//! **Motions.** A vertex column has an apical and a basal point, each moving in the plane. Two
//! things tie points to others. The 2D APE model keeps the basal layer a copy of the apical one.
//! And a *held edge* ([`Tie`], left by the fixed-topology relaxation of
//! [`crate::dynamics::relax_fixed`]) keeps the offset between its two points: an
//! edge whose energy minimum is the cusp at zero length, where the energy rises linearly as the
//! edge opens. For small deformations such an edge is a bilateral constraint (no infinitesimal
//! strain opens it; FIRE releases a tie the force pulls open), so the linear response is that of
//! the constrained system. [`Motions`] eliminates the dependent points and writes every point's
//! displacement as a combination of *free points*; the reduced coordinates are the free points'
//! x and y, `u = B z`.
//!
//! **Hessian.** `K = Bᵀ ∇²w B` by central differences of the exact gradient along the reduced
//! coordinates, extrapolated (Richardson) from the steps h and 2h, so that the error is O(h⁴)
//! and rounding O(ε |∇w| / h). Coordinates whose gradient rows do not overlap are probed at once
//! (Curtis, Powell and Reid): a greedy colouring of the free points by the cells they touch, so
//! that a 1024-cell tissue takes a few hundred gradient evaluations, not 16 000. The step is a
//! hundredth of the shortest open edge (at most 10⁻⁴): an edge's curvature grows as 1/ℓ.
//!
//! **Shear.** Along the affine pure shear `x → ξx, y → y/ξ` of box and points (the protocol's
//! map), the stress `∂w/∂ξ`, the affine modulus `∂²w/∂ξ²` and the mixed derivative
//! `Ξ = Bᵀ ∂(∇w)/∂ξ`, by central differences in ξ with the same extrapolation. The affine map
//! scales every edge in proportion, so these derivatives are smooth however short an edge is.

use crate::dynamics::{Constraint, Layer, Tie};
use crate::state::Tissue;
use crate::terms::{Evaluation, Model};
use faer::sparse::{SparseColMat, Triplet};
use std::collections::BTreeMap;

/// An edge shorter than this is taken to be held ([`held_edges`]): the fixed-topology relaxation
/// holds closing edges at [`crate::dynamics::HELD`] = 10⁻⁹, and an edge it leaves
/// open ends longer than [`crate::dynamics::CLOSING`] or is held.
pub const HELD_DETECTED: f64 = 1e-6;

/// The held edges of a state, counted by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct HeldEdges {
    /// Held apical edges.
    pub apical: usize,
    /// Held basal edges.
    pub basal: usize,
    /// Held mid-height crossings (the junction's two columns cross at z = h0/2).
    pub mid: usize,
    /// Junctions held on both sides: 4-fold columns in all but name.
    pub collapsed: usize,
    /// Independent constraints per in-plane axis that the held edges (and, for the 2D model,
    /// the basal copy) remove from the motions.
    pub constraints: usize,
}

/// The edges of `tissue` shorter than [`HELD_DETECTED`], as the ties that hold them: apical and
/// basal edges, and mid-height crossings of junctions neither of whose edges is held. For the
/// 2D model (`Constraint::Prismatic`) only apical edges (the basal layer is a copy).
pub fn held_edges(tissue: &Tissue, constraint: Constraint) -> Vec<Tie> {
    let prismatic = constraint.is_prismatic();
    let cols = tissue.columns();
    let mut out = Vec::new();
    for j in &tissue.topology().junctions {
        let (p, q) = (cols[j.cols[0] as usize], cols[j.cols[1] as usize]);
        let d = |o: usize| [q[o] - p[o] + j.shift[0], q[o + 1] - p[o + 1] + j.shift[1]];
        let (a, b) = (d(0), d(2));
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let short = |v: [f64; 2]| v[0].hypot(v[1]) < HELD_DETECTED;
        let (ha, hb) = (short(a), !prismatic && short(b));
        if ha {
            out.push(Tie { cols: j.cols, layer: Layer::Apical });
        }
        if hb {
            out.push(Tie { cols: j.cols, layer: Layer::Basal });
        }
        if !prismatic && !ha && !hb && short(mid) {
            out.push(Tie { cols: j.cols, layer: Layer::Mid });
        }
    }
    out
}

/// The shortest open edge of a state: apical, basal and mid-height offsets of every junction,
/// those shorter than [`HELD_DETECTED`] (held) left out.
pub fn shortest_open_edge(tissue: &Tissue) -> f64 {
    let cols = tissue.columns();
    let mut shortest = f64::INFINITY;
    for j in &tissue.topology().junctions {
        let (p, q) = (cols[j.cols[0] as usize], cols[j.cols[1] as usize]);
        let d = |o: usize| [q[o] - p[o] + j.shift[0], q[o + 1] - p[o + 1] + j.shift[1]];
        let (a, b) = (d(0), d(2));
        for v in [a, b, [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]] {
            let l = v[0].hypot(v[1]);
            if l >= HELD_DETECTED {
                shortest = shortest.min(l);
            }
        }
    }
    shortest
}

/// The motions a state admits (see the module docs): every in-plane point `2·column + side`
/// (side 0 apical, 1 basal) as a combination of free points, the same for both axes.
#[derive(Clone, Debug)]
pub struct Motions {
    /// Per point, its displacement as `(free point index, weight)` pairs (empty: fixed, a column
    /// no cell uses).
    expr: Vec<Vec<(u32, f64)>>,
    /// The point id of every free point, increasing.
    free: Vec<u32>,
    /// Per free point, the points whose displacement it enters, with the weight.
    moves: Vec<Vec<(u32, f64)>>,
    /// The held edges and the constraints.
    held: HeldEdges,
    /// Whether the basal layer is a copy of the apical one (2D APE model).
    prismatic: bool,
}

impl Motions {
    /// The motions of `tissue` with the edges of `ties` held; `Constraint::Prismatic` ties every basal point
    /// to its apical point. Columns no cell uses (the spare of a pending 4-fold column) do not move.
    pub fn new(tissue: &Tissue, ties: &[Tie], constraint: Constraint) -> Self {
        let prismatic = constraint.is_prismatic();
        let n_points = 2 * tissue.n_columns();
        let mut used = vec![false; tissue.n_columns()];
        for ring in tissue.cells() {
            for &c in ring {
                used[c as usize] = true;
            }
        }
        // Gaussian elimination over the points: `basis[p]` is point p's combination of the
        // points not eliminated so far (itself, to begin with).
        let mut basis: Vec<BTreeMap<u32, f64>> = (0..n_points as u32)
            .map(|p| if used[p as usize / 2] { BTreeMap::from([(p, 1.0)]) } else { BTreeMap::new() })
            .collect();
        let mut users: Vec<Vec<u32>> = (0..n_points as u32).map(|p| vec![p]).collect();
        let mut constraints = 0;
        let mut rows: Vec<Vec<(u32, f64)>> = Vec::new();
        if prismatic {
            rows.extend((0..tissue.n_columns() as u32).map(|c| vec![(2 * c + 1, 1.0), (2 * c, -1.0)]));
        }
        for t in ties {
            let (p, q) = (2 * t.cols[0], 2 * t.cols[1]);
            let row = match t.layer {
                Layer::Apical => vec![(q, 1.0), (p, -1.0)],
                Layer::Basal => vec![(q + 1, 1.0), (p + 1, -1.0)],
                Layer::Mid => vec![(q, 1.0), (q + 1, 1.0), (p, -1.0), (p + 1, -1.0)],
            };
            rows.push(row);
        }
        // The prism's constraints come first; only the ties' count as held-edge constraints.
        let n_prism = if prismatic { tissue.n_columns() } else { 0 };
        for (k, row) in rows.iter().enumerate() {
            let mut comb: BTreeMap<u32, f64> = BTreeMap::new();
            for &(p, c) in row {
                for (&b, &w) in &basis[p as usize] {
                    *comb.entry(b).or_default() += c * w;
                }
            }
            comb.retain(|_, v| v.abs() > 1e-12);
            // Pivot: the largest coefficient, the later point on ties (the basal point of a
            // prism, the second column of a tie).
            let Some((&pivot, &cp)) = comb.iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()).then(a.0.cmp(b.0)))
            else {
                continue; // dependent on the constraints before it
            };
            if k >= n_prism {
                constraints += 1;
            }
            let replacement: Vec<(u32, f64)> =
                comb.iter().filter(|(&b, _)| b != pivot).map(|(&b, &c)| (b, -c / cp)).collect();
            for user in std::mem::take(&mut users[pivot as usize]) {
                let e = &mut basis[user as usize];
                let Some(w) = e.remove(&pivot) else { continue };
                for &(b, c) in &replacement {
                    let v = e.entry(b).or_default();
                    *v += w * c;
                    if !users[b as usize].contains(&user) {
                        users[b as usize].push(user);
                    }
                }
                e.retain(|_, v| v.abs() > 1e-12);
            }
        }
        // The points left are those never eliminated: each is its own combination.
        let free: Vec<u32> = (0..n_points as u32).filter(|&p| basis[p as usize].get(&p) == Some(&1.0)).collect();
        let mut index = vec![u32::MAX; n_points];
        for (k, &p) in free.iter().enumerate() {
            index[p as usize] = k as u32;
        }
        let expr: Vec<Vec<(u32, f64)>> =
            basis.iter().map(|e| e.iter().map(|(&b, &w)| (index[b as usize], w)).collect::<Vec<_>>()).collect();
        debug_assert!(
            expr.iter().flatten().all(|&(k, _)| k != u32::MAX),
            "every point is a combination of free points"
        );
        let mut moves = vec![Vec::new(); free.len()];
        for (p, e) in expr.iter().enumerate() {
            for &(k, w) in e {
                moves[k as usize].push((p as u32, w));
            }
        }
        let mut held = HeldEdges { constraints, ..HeldEdges::default() };
        for t in ties {
            match t.layer {
                Layer::Apical => held.apical += 1,
                Layer::Basal => held.basal += 1,
                Layer::Mid => held.mid += 1,
            }
        }
        held.collapsed = ties
            .iter()
            .filter(|t| t.layer == Layer::Apical && ties.contains(&Tie { layer: Layer::Basal, ..**t }))
            .count();
        Self { expr, free, moves, held, prismatic }
    }

    /// Reduced coordinates: x and y of every free point (`2k`, `2k + 1`).
    pub fn dof(&self) -> usize {
        2 * self.free.len()
    }

    /// Number of free points.
    pub fn free_points(&self) -> usize {
        self.free.len()
    }

    /// The held edges and constraints.
    pub fn held(&self) -> HeldEdges {
        self.held
    }

    /// Whether the basal layer follows the apical one.
    pub fn prismatic(&self) -> bool {
        self.prismatic
    }

    /// `Bᵀ g`: a full gradient (layout of [`Tissue::columns`]) in reduced coordinates.
    pub fn reduce(&self, g: &[[f64; 4]]) -> Vec<f64> {
        let mut out = vec![0.0; self.dof()];
        for (k, m) in self.moves.iter().enumerate() {
            let (mut x, mut y) = (0.0, 0.0);
            for &(p, w) in m {
                let (c, side) = (p as usize / 2, 2 * (p as usize % 2));
                x += w * g[c][side];
                y += w * g[c][side + 1];
            }
            out[2 * k] = x;
            out[2 * k + 1] = y;
        }
        out
    }

    /// `B z`: reduced coordinates as a full displacement (layout of [`Tissue::columns`]).
    pub fn expand(&self, z: &[f64]) -> Vec<[f64; 4]> {
        let mut out = vec![[0.0; 4]; self.expr.len() / 2];
        for (p, e) in self.expr.iter().enumerate() {
            let (c, side) = (p / 2, 2 * (p % 2));
            for &(k, w) in e {
                out[c][side] += w * z[2 * k as usize];
                out[c][side + 1] += w * z[2 * k as usize + 1];
            }
        }
        out
    }

    /// The largest force on a free point (the norm of its reduced gradient pair): the force
    /// left in the motions the state admits.
    pub fn max_force(&self, g: &[[f64; 4]]) -> f64 {
        let r = self.reduce(g);
        r.chunks(2).map(|v| v[0].hypot(v[1])).fold(0.0, f64::max)
    }

    /// Per free point, the free points whose reduced gradient its motion can change: those that
    /// move points of a cell it moves points of (every term is a sum over cells and junctions,
    /// and a junction's two columns share its two cells). Sorted; symmetric.
    fn rows(&self, tissue: &Tissue) -> Vec<Vec<u32>> {
        let mut cells_of_column: Vec<Vec<u32>> = vec![Vec::new(); tissue.n_columns()];
        for (c, ring) in tissue.cells().iter().enumerate() {
            for &k in ring {
                cells_of_column[k as usize].push(c as u32);
            }
        }
        // Per cell, the free points that move any of its points.
        let free_of_cell: Vec<Vec<u32>> = tissue
            .cells()
            .iter()
            .map(|ring| {
                let mut v: Vec<u32> = ring
                    .iter()
                    .flat_map(|&c| [2 * c as usize, 2 * c as usize + 1])
                    .flat_map(|p| self.expr[p].iter().map(|e| e.0))
                    .collect();
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect();
        self.moves
            .iter()
            .map(|m| {
                let mut v: Vec<u32> = m
                    .iter()
                    .flat_map(|&(p, _)| cells_of_column[p as usize / 2].iter())
                    .flat_map(|&c| free_of_cell[c as usize].iter().copied())
                    .collect();
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect()
    }
}

/// How [`hessian`] takes its differences.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HessianSettings {
    /// The largest step along a coordinate.
    pub max_step: f64,
    /// The step as a fraction of the shortest open edge, when that is smaller.
    pub edge_fraction: f64,
}

impl Default for HessianSettings {
    fn default() -> Self {
        Self { max_step: 1e-4, edge_fraction: 1e-2 }
    }
}

/// The reduced Hessian `K = Bᵀ ∇²w B` of a state, symmetrised, with how it was measured.
#[derive(Clone, Debug)]
pub struct Hessian {
    /// K, both triangles stored (reduced coordinates of [`Motions`]).
    pub matrix: SparseColMat<usize, f64>,
    /// The step h of the central differences.
    pub step: f64,
    /// Probes (each four gradient evaluations, at ±h and ±2h).
    pub probes: usize,
    /// `max |K_ij − K_ji| / max |K_ij|` before symmetrisation: the differences' error.
    pub asymmetry: f64,
}

/// Moves the points of `tissue` to `x0 + s·d` for the entries of `d` (`(column, slot, value)`).
fn displace(tissue: &mut Tissue, x0: &[[f64; 4]], d: &[(usize, usize, f64)], s: f64) {
    let cols = tissue.columns_mut();
    for &(c, k, v) in d {
        cols[c][k] = x0[c][k] + s * v;
    }
}

/// `(4 D(h) − D(2h))/3` of the central differences `D(h) = (f(h) − f(−h))/2h`, given
/// `f(±h)` and `f(±2h)`: the derivative with an O(h⁴) error.
fn richardson(plus: f64, minus: f64, plus2: f64, minus2: f64, h: f64) -> f64 {
    let d1 = (plus - minus) / (2.0 * h);
    let d2 = (plus2 - minus2) / (4.0 * h);
    (4.0 * d1 - d2) / 3.0
}

/// The reduced Hessian of `model` at `tissue` in the motions `m` (see the module docs).
pub fn hessian(tissue: &Tissue, model: &mut Model, m: &Motions, s: &HessianSettings) -> Hessian {
    let h = s.max_step.min(s.edge_fraction * shortest_open_edge(tissue));
    let rows = m.rows(tissue);
    let n = m.free.len();
    // Greedy colouring: free points share a probe when no row is changed by two of them.
    let mut colour = vec![usize::MAX; n];
    let mut taken: Vec<Vec<bool>> = Vec::new();
    for f in 0..n {
        let c = (0..taken.len()).find(|&c| rows[f].iter().all(|&r| !taken[c][r as usize])).unwrap_or_else(|| {
            taken.push(vec![false; n]);
            taken.len() - 1
        });
        for &r in &rows[f] {
            taken[c][r as usize] = true;
        }
        colour[f] = c;
    }
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); taken.len()];
    for (f, &c) in colour.iter().enumerate() {
        members[c].push(f);
    }
    let x0 = tissue.columns().to_vec();
    let mut t = tissue.clone();
    let mut eval = Evaluation::default();
    // Column j = 2f + axis of K: its entries, by row.
    let mut columns: Vec<Vec<(u32, f64)>> = vec![Vec::new(); 2 * n];
    let mut probes = 0;
    for group in &members {
        for axis in 0..2 {
            let d: Vec<(usize, usize, f64)> = group
                .iter()
                .flat_map(|&f| m.moves[f].iter().map(move |&(p, w)| (p as usize / 2, 2 * (p as usize % 2) + axis, w)))
                .collect();
            let mut at = |s: f64| {
                displace(&mut t, &x0, &d, s);
                model.evaluate(&t, &mut eval);
                m.reduce(&eval.gradient)
            };
            let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
            displace(&mut t, &x0, &d, 0.0);
            probes += 1;
            for &f in group {
                let col = &mut columns[2 * f + axis];
                for &r in &rows[f] {
                    for beta in 0..2 {
                        let i = 2 * r as usize + beta;
                        col.push((i as u32, richardson(p1[i], m1[i], p2[i], m2[i], h)));
                    }
                }
            }
        }
    }
    // Symmetrise: K_ij and K_ji were measured by different probes.
    let lookup = |cols: &[Vec<(u32, f64)>], j: usize, i: u32| -> f64 {
        let c = &cols[j];
        c.binary_search_by_key(&i, |e| e.0).map_or(0.0, |k| c[k].1)
    };
    let (mut biggest, mut worst) = (0.0f64, 0.0f64);
    let mut triplets = Vec::with_capacity(columns.iter().map(Vec::len).sum());
    for (j, col) in columns.iter().enumerate() {
        for &(i, v) in col {
            let w = lookup(&columns, i as usize, j as u32);
            biggest = biggest.max(v.abs());
            worst = worst.max((v - w).abs());
            triplets.push(Triplet::new(i as usize, j, 0.5 * (v + w)));
        }
    }
    let dof = 2 * n;
    let matrix = SparseColMat::try_new_from_triplets(dof, dof, &triplets).expect("distinct sorted entries");
    Hessian { matrix, step: h, probes, asymmetry: if biggest > 0.0 { worst / biggest } else { 0.0 } }
}

/// The energy's derivatives along the affine pure shear `x → ξx, y → y/ξ` at ξ = 1.
#[derive(Clone, Debug, PartialEq)]
pub struct ShearDerivatives {
    /// `∂w/∂ξ` (the shear stress times the area, in the protocol's variable).
    pub stress: f64,
    /// `∂²w/∂ξ²` along the affine map: the modulus without relaxation.
    pub affine: f64,
    /// `Ξ = Bᵀ ∂(∇w)/∂ξ`: how the affine shear loads each reduced coordinate.
    pub mixed: Vec<f64>,
    /// The step in ξ.
    pub step: f64,
}

/// The derivatives of [`ShearDerivatives`] by central differences in ξ with steps `step` and
/// `2·step`, extrapolated.
pub fn shear_derivatives(tissue: &Tissue, model: &mut Model, m: &Motions, step: f64) -> ShearDerivatives {
    let mut at = |xi: f64| -> (f64, Vec<f64>) {
        let mut t = tissue.clone();
        if xi != 1.0 {
            t.scale_in_plane(xi, 1.0 / xi);
        }
        let e = model.evaluation(&t);
        (e.total, m.reduce(&e.gradient))
    };
    let h = step;
    let (w0, _) = at(1.0);
    let ((wp, gp), (wm, gm)) = (at(1.0 + h), at(1.0 - h));
    let ((wp2, gp2), (wm2, gm2)) = (at(1.0 + 2.0 * h), at(1.0 - 2.0 * h));
    let a1 = (wp - 2.0 * w0 + wm) / (h * h);
    let a2 = (wp2 - 2.0 * w0 + wm2) / (4.0 * h * h);
    ShearDerivatives {
        stress: richardson(wp, wm, wp2, wm2, h),
        affine: (4.0 * a1 - a2) / 3.0,
        mixed: (0..gp.len()).map(|i| richardson(gp[i], gm[i], gp2[i], gm2[i], h)).collect(),
        step,
    }
}

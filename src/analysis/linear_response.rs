//! The linear-response shear modulus of a relaxed state, and its zero modes.
//!
//! At a relaxed state of fixed topology, an affine pure shear `x → ξx, y → y/ξ` of box and points
//! followed by the relaxation of every point changes the energy by `½ G (ξ − 1)²` to second
//! order, with
//!
//! `G = ∂²w/∂ξ² − Ξᵀ K⁺ Ξ`,
//!
//! the affine modulus less the non-affine relaxation (Lutsko 1989; Maloney and Lemaître, PRE 74,
//! 016118 (2006)), as the vertex-model literature computes it (Bi et al., Nat. Phys. 11, 1074
//! (2015); Merkel et al., PNAS 116, 6560 (2019); the dynamical matrix of Sussman's cellGPU).
//! `K` is the reduced Hessian and `Ξ` the mixed derivative of [`super::hessian`]: both in the
//! motions the state admits, held edges as constraints. `G` is the protocol's: the whole tissue's
//! `d²w/dξ²` at ξ = 1 (extensive; the harmonic fit of the pure-shear protocol estimates the same
//! curvature from finite strains). For an isotropic solid the shear modulus per area is
//! `μ = G / (4A)`.
//!
//! **The solve.** `K` always has two zero modes, the translations, which `Ξ` does not load (the
//! net force stays zero under any strain). One free point is pinned (its two coordinates
//! removed), which takes them out without changing the minimum, and the rest is a sparse
//! Cholesky factorisation (faer). A state with more zero modes (floppy) or a mode below −τ has
//! no Cholesky factor: `Ξᵀ K⁺ Ξ` is then taken from `K + τ I`, τ the zero-mode threshold, and
//! `K + τ/4 I`, extrapolated linearly to τ = 0 ([`Solve::Regularised`]): the pseudo-inverse on
//! the modes above τ, which Ξ alone loads (a floppy mode costs no energy under any strain).
//!
//! **Zero modes** are counted by Sylvester's law of inertia: the number of eigenvalues of `K`
//! below σ is the number of negative pivots of an `L B Lᵀ` (Bunch–Kaufman) factorisation of
//! `K − σ I` (faer's supernodal factorisation, pivoting within supernodes). The threshold is
//! relative to the median diagonal entry of `K`, a vertex's stiffness, and the count is repeated
//! at two more thresholds ([`LinearResponseSettings::other_thresholds`]) so that a threshold
//! reaching into the soft modes shows. On the 144- and 576-cell states of the `quick` studies
//! every 3D state counts the translations alone at 10⁻⁵, 10⁻⁷ and 10⁻⁹; solid 2D states next to
//! the transition have up to several hundred soft modes between 10⁻⁷ and 10⁻⁵ (the softening
//! at the transition) and none below 10⁻⁷; floppy ones have one or two of their zero modes
//! between 10⁻⁹ and 10⁻⁷ (the differences' and the relaxation's error): 10⁻⁷ separates the
//! classes (docs/findings.md).

use super::hessian::{hessian, shear_derivatives, HeldEdges, HessianSettings, Motions};
use crate::dynamics::{Constraint, Tie};
use crate::state::Tissue;
use crate::terms::Model;
use faer::sparse::{SparseColMat, Triplet};
use serde::{Deserialize, Serialize};

/// How [`linear_response`] measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearResponseSettings {
    /// The Hessian's differences.
    pub hessian: HessianSettings,
    /// The step in ξ of the shear derivatives.
    pub strain_step: f64,
    /// Count the zero modes (two more factorisations per threshold).
    pub zero_modes: bool,
    /// Eigenvalues of K below this times the median diagonal of K count as zero.
    pub zero_threshold: f64,
    /// Further relative thresholds at which the modes are counted too (the count's sensitivity).
    pub other_thresholds: [f64; 2],
}

impl Default for LinearResponseSettings {
    fn default() -> Self {
        Self {
            hessian: HessianSettings::default(),
            strain_step: 1e-3,
            zero_modes: true,
            zero_threshold: 1e-7,
            other_thresholds: [1e-5, 1e-9],
        }
    }
}

/// How `G` was solved for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Solve {
    /// The pinned Hessian is positive definite: a Cholesky factorisation.
    Cholesky,
    /// `K + τ I` and `K + τ/4 I`, extrapolated to τ = 0 (a floppy state, or one with a slightly
    /// negative mode): the modes below τ are dropped.
    Regularised {
        /// τ: the absolute zero-mode threshold, or a multiple of ten of it for a state with a
        /// mode below −τ/4.
        tau: f64,
    },
}

/// The zero modes of a state's reduced Hessian.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZeroModes {
    /// The median diagonal entry of K: a vertex's stiffness, the scale of the thresholds.
    pub scale: f64,
    /// The threshold, relative to `scale`.
    pub threshold: f64,
    /// Eigenvalues in `(−t, t)`, t = threshold × scale.
    pub zero: usize,
    /// Eigenvalues at or below −t (the state is not a minimum in these directions).
    pub negative: usize,
    /// The zero modes every state has: the two translations.
    pub trivial: usize,
    /// `(relative threshold, eigenvalues in (−t, t))` at the other thresholds.
    pub other: Vec<(f64, usize)>,
}

impl ZeroModes {
    /// Zero modes beyond the translations: the floppiness.
    pub fn floppy(&self) -> usize {
        self.zero.saturating_sub(self.trivial)
    }
}

/// The linear response of a relaxed state to pure shear.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearResponse {
    /// `G = ∂²w/∂ξ² − Ξᵀ K⁺ Ξ`, the whole tissue (see the module docs).
    pub g: f64,
    /// The affine part `∂²w/∂ξ²`.
    pub affine: f64,
    /// The non-affine relaxation `Ξᵀ K⁺ Ξ`.
    pub nonaffine: f64,
    /// `∂w/∂ξ`: the residual shear stress of the state (times its area).
    pub stress: f64,
    /// Reduced degrees of freedom (x and y of every free point).
    pub dof: usize,
    /// The held edges, counted, and the constraints they make.
    pub held: HeldEdges,
    /// The largest force on a free point at the state.
    pub residual_force: f64,
    /// Step of the Hessian's differences.
    pub hessian_step: f64,
    /// Step in ξ of the shear derivatives.
    pub strain_step: f64,
    /// Probes the Hessian took.
    pub probes: usize,
    /// The Hessian's relative asymmetry before symmetrisation.
    pub asymmetry: f64,
    /// `max |K t| / max |K|` for the translations t: the differences' error on an exact zero mode.
    pub translation_residual: f64,
    /// How G was solved for.
    pub solve: Solve,
    /// The zero modes, if counted.
    pub zero_modes: Option<ZeroModes>,
}

/// The linear response of `tissue` (relaxed at fixed topology with the edges of `ties` held;
/// `Constraint::Prismatic` for the 2D APE model, whose basal layer copies the apical one) under `model`.
pub fn linear_response(
    tissue: &Tissue,
    model: &mut Model,
    ties: &[Tie],
    constraint: Constraint,
    s: &LinearResponseSettings,
) -> anyhow::Result<LinearResponse> {
    let motions = Motions::new(tissue, ties, constraint);
    anyhow::ensure!(motions.free_points() >= 2, "the state has no free points to relax");
    let residual_force = motions.max_force(&model.evaluation(tissue).gradient);
    let k = hessian(tissue, model, &motions, &s.hessian);
    let shear = shear_derivatives(tissue, model, &motions, s.strain_step);
    let translation_residual = translation_residual(&k.matrix);
    let zero_modes = if s.zero_modes { Some(zero_modes(&k.matrix, s)?) } else { None };
    let singular = zero_modes.as_ref().is_some_and(|z| z.floppy() > 0 || z.negative > 0);
    let cholesky = if singular { None } else { pinned_solve(&k.matrix, &shear.mixed) };
    let dot = |x: &[f64]| -> f64 { shear.mixed.iter().zip(x).map(|(a, b)| a * b).sum() };
    let (nonaffine, solve) = match cholesky {
        Some(x) => (dot(&x), Solve::Cholesky),
        None => {
            // Ξᵀ (K + τ I)⁻¹ Ξ = Ξᵀ K⁺ Ξ − c τ + O(τ²) when Ξ does not load the modes below τ:
            // extrapolated from τ and τ/4 to τ = 0. τ starts at the zero-mode threshold and grows
            // tenfold until K + τ/4 I is positive definite (beyond the threshold only for a state
            // with a mode below −τ, which the zero-mode count reports as negative).
            let tau0 = s.zero_threshold * median_diagonal(&k.matrix);
            let (nonaffine, tau) = (0..SHIFTS)
                .find_map(|j| {
                    let tau = tau0 * 10f64.powi(j);
                    let x1 = shifted_solve(&k.matrix, &shear.mixed, tau)?;
                    let x4 = shifted_solve(&k.matrix, &shear.mixed, 0.25 * tau)?;
                    Some(((4.0 * dot(&x4) - dot(&x1)) / 3.0, tau))
                })
                .ok_or_else(|| {
                    anyhow::anyhow!("the Hessian is not positive definite even with a shift of {tau0:e} × 10^{SHIFTS}")
                })?;
            (nonaffine, Solve::Regularised { tau })
        }
    };
    Ok(LinearResponse {
        g: shear.affine - nonaffine,
        affine: shear.affine,
        nonaffine,
        stress: shear.stress,
        dof: motions.dof(),
        held: motions.held(),
        residual_force,
        hessian_step: k.step,
        strain_step: s.strain_step,
        probes: k.probes,
        asymmetry: k.asymmetry,
        translation_residual,
        solve,
        zero_modes,
    })
}

/// The median of K's diagonal.
pub fn median_diagonal(k: &SparseColMat<usize, f64>) -> f64 {
    let mut d: Vec<f64> = (0..k.ncols()).map(|j| entry(k, j, j)).collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// `K[i, j]` (0 where not stored).
fn entry(k: &SparseColMat<usize, f64>, i: usize, j: usize) -> f64 {
    let rows = k.row_idx_of_col_raw(j);
    rows.binary_search(&i).map_or(0.0, |p| k.val_of_col(j)[p])
}

/// `max |K t| / max |K|` over the two translations t (every free point moved alike).
fn translation_residual(k: &SparseColMat<usize, f64>) -> f64 {
    let mut worst = 0.0f64;
    let mut biggest = 0.0f64;
    for axis in 0..2 {
        let mut kt = vec![0.0; k.nrows()];
        for j in (axis..k.ncols()).step_by(2) {
            for (&i, &v) in k.row_idx_of_col_raw(j).iter().zip(k.val_of_col(j)) {
                kt[i] += v;
                biggest = biggest.max(v.abs());
            }
        }
        worst = kt.iter().fold(worst, |w, x| w.max(x.abs()));
    }
    if biggest > 0.0 {
        worst / biggest
    } else {
        0.0
    }
}

/// `K` with `shift` subtracted on the diagonal and the rows and columns `drop` removed (the
/// others renumbered in order).
fn modified(k: &SparseColMat<usize, f64>, shift: f64, drop: &[usize]) -> SparseColMat<usize, f64> {
    let n = k.ncols();
    let mut new = vec![usize::MAX; n];
    let mut m = 0;
    for (i, v) in new.iter_mut().enumerate() {
        if !drop.contains(&i) {
            *v = m;
            m += 1;
        }
    }
    let mut triplets = Vec::with_capacity(k.compute_nnz() + n);
    for j in 0..n {
        if new[j] == usize::MAX {
            continue;
        }
        let mut diagonal = false;
        for (&i, &v) in k.row_idx_of_col_raw(j).iter().zip(k.val_of_col(j)) {
            if new[i] == usize::MAX {
                continue;
            }
            let v = if i == j {
                diagonal = true;
                v - shift
            } else {
                v
            };
            triplets.push(Triplet::new(new[i], new[j], v));
        }
        if !diagonal && shift != 0.0 {
            triplets.push(Triplet::new(new[j], new[j], -shift));
        }
    }
    SparseColMat::try_new_from_triplets(m, m, &triplets).expect("a valid pattern")
}

/// `K⁻¹ b` with the first free point's coordinates pinned (0, 1 removed; their solution 0), by
/// Cholesky; `None` if the pinned K is not positive definite.
fn pinned_solve(k: &SparseColMat<usize, f64>, b: &[f64]) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve as _;
    let kp = modified(k, 0.0, &[0, 1]);
    let llt = kp.sp_cholesky(faer::Side::Lower).ok()?;
    let rhs = faer::Mat::<f64>::from_fn(b.len() - 2, 1, |i, _| b[i + 2]);
    let x = llt.solve(&rhs);
    let mut out = vec![0.0; b.len()];
    for i in 0..b.len() - 2 {
        out[i + 2] = x[(i, 0)];
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Tenfold shifts tried before a regularised solve gives up.
const SHIFTS: i32 = 12;

/// The Newton step `δ = −K⁺ g` in reduced coordinates: the pinned Cholesky solve, or, when the
/// pinned K is not positive definite, `−(K + τ I)⁻¹ g` with τ from 10⁻⁷ of the median diagonal
/// up, tenfold, until `K + τ I` is (a Levenberg–Marquardt step: it leaves zero modes alone and,
/// where K has a negative mode, still goes downhill). `None` if nothing factorises.
pub fn newton_step(k: &SparseColMat<usize, f64>, g: &[f64]) -> Option<Vec<f64>> {
    let minus: Vec<f64> = g.iter().map(|x| -x).collect();
    let tau0 = 1e-7 * median_diagonal(k);
    pinned_solve(k, &minus).or_else(|| (0..SHIFTS).find_map(|j| shifted_solve(k, &minus, tau0 * 10f64.powi(j))))
}

/// `(K + τ I)⁻¹ b` by Cholesky; `None` if `K + τ I` is not positive definite.
fn shifted_solve(k: &SparseColMat<usize, f64>, b: &[f64], tau: f64) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve as _;
    let llt = modified(k, -tau, &[]).sp_cholesky(faer::Side::Lower).ok()?;
    let rhs = faer::Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
    let x = llt.solve(&rhs);
    let out: Vec<f64> = (0..b.len()).map(|i| x[(i, 0)]).collect();
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The number of eigenvalues of the symmetric `k` below `sigma`: the negative pivots of the
/// Bunch–Kaufman factorisation `P (K − σ I) Pᵀ = L B Lᵀ` (Sylvester's law of inertia; a 2 × 2
/// block of B with a negative determinant holds one negative eigenvalue, one with a positive
/// determinant two of its diagonal's sign).
pub fn eigenvalues_below(k: &SparseColMat<usize, f64>, sigma: f64) -> usize {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::sparse::linalg::cholesky::{
        factorize_symbolic_cholesky, supernodal::SupernodalIntranodeLbltRef, CholeskySymbolicParams,
        SymbolicCholeskyRaw, SymmetricOrdering,
    };
    use faer::sparse::linalg::SupernodalThreshold;
    let a = modified(k, sigma, &[]);
    let n = a.nrows();
    // The supernodal factorisation pivots (within supernodes); the simplicial one would not.
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
        ..Default::default()
    };
    let symbolic = factorize_symbolic_cholesky(a.symbolic(), faer::Side::Lower, SymmetricOrdering::Amd, params)
        .expect("the symbolic factorisation of a square pattern");
    let mut values = vec![0.0; symbolic.len_val()];
    let mut subdiag = vec![0.0; n];
    let (mut fwd, mut inv) = (vec![0usize; n], vec![0usize; n]);
    let mut mem =
        MemBuffer::new(symbolic.factorize_numeric_intranode_lblt_scratch::<f64>(faer::Par::Seq, Default::default()));
    symbolic.factorize_numeric_intranode_lblt(
        &mut values,
        &mut subdiag,
        &mut fwd,
        &mut inv,
        a.as_ref(),
        faer::Side::Lower,
        faer::Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    );
    let SymbolicCholeskyRaw::Supernodal(sn) = symbolic.raw() else {
        unreachable!("the factorisation is forced supernodal")
    };
    // SAFETY: `fwd` and `inv` are the permutation and its inverse the factorisation wrote.
    let perm = unsafe { faer::perm::PermRef::new_unchecked(&fwd, &inv, n) };
    let factor = SupernodalIntranodeLbltRef::new(sn, &values, &subdiag, perm);
    let mut negative = 0;
    for s in 0..sn.n_supernodes() {
        let node = factor.supernode(s);
        let (start, d) = (node.start(), node.val());
        let mut j = 0;
        while j < d.ncols() {
            let off = subdiag[start + j];
            if off == 0.0 {
                negative += usize::from(d[(j, j)] < 0.0);
                j += 1;
            } else {
                let (p, r) = (d[(j, j)], d[(j + 1, j + 1)]);
                negative += if p * r - off * off < 0.0 {
                    1
                } else if p < 0.0 {
                    2
                } else {
                    0
                };
                j += 2;
            }
        }
    }
    negative
}

/// Counts K's zero modes at the thresholds of `s`.
fn zero_modes(k: &SparseColMat<usize, f64>, s: &LinearResponseSettings) -> anyhow::Result<ZeroModes> {
    let scale = median_diagonal(k);
    anyhow::ensure!(scale > 0.0, "the Hessian's median diagonal is {scale}: no stiffness to measure against");
    let count = |rel: f64| {
        let t = rel * scale;
        let below_minus = eigenvalues_below(k, -t);
        (eigenvalues_below(k, t) - below_minus, below_minus)
    };
    let (zero, negative) = count(s.zero_threshold);
    let other = s.other_thresholds.iter().map(|&rel| (rel, count(rel).0)).collect();
    Ok(ZeroModes { scale, threshold: s.zero_threshold, zero, negative, trivial: 2, other })
}

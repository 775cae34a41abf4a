//! The explicit Euler stability limit at a relaxed state: measured on a ladder of Δt and
//! predicted from the Hessian's largest eigenvalue.

use crate::dynamics::{euler, EulerSettings, NoHook, Silent, StabilityGuard};
use crate::state::Tissue;
use crate::terms::Model;
use anyhow::Result;
use rand::{Rng, SeedableRng};

/// The Euler stability limit at a relaxed state: measured on a √2 ladder of Δt (2000
/// fixed-topology steps each, unstable when the guard trips) and predicted as `2/λ_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityLimit {
    /// Largest stable Δt of the ladder.
    pub measured: f64,
    /// The first unstable Δt of the ladder.
    pub unstable: f64,
    /// Largest Hessian eigenvalue ([`lambda_max`], resolved to 10⁻⁸ relative).
    pub lambda_max: f64,
    /// The Hessian-vector products the Lanczos iteration took to resolve it.
    pub lanczos_steps: usize,
    /// Shortest apical or basal junction edge of the state: the curvature of an edge's length
    /// grows as 1/ℓ, so short edges make λ_max large without a linear instability (the cusp at
    /// ℓ = 0 bounds what Euler does there).
    pub shortest_edge: f64,
    /// The same without the small-angle term, if the model has it: that term is one-sided (it
    /// vanishes beyond its threshold angle), so its stiffness makes Euler chatter rather than
    /// diverge, and the limit Euler meets is the rest of the model's.
    pub lambda_max_smooth: Option<f64>,
}

/// How [`lambda_max`] resolves the Hessian's largest eigenvalue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LanczosSettings {
    /// Converged when the Ritz value's residual bound `β_m |s_m|` is at most this times the
    /// value: the true eigenvalue is then within that relative distance.
    pub tolerance: f64,
    /// At most this many Hessian-vector products.
    pub max_iterations: usize,
    /// Seed of the starting vector (`rand_chacha`).
    pub seed: u64,
    /// Step `ε` of the central differences along a unit vector.
    pub epsilon: f64,
}

impl Default for LanczosSettings {
    fn default() -> Self {
        Self { tolerance: 1e-8, max_iterations: 400, seed: 1, epsilon: 1e-6 }
    }
}

/// The largest eigenvalue of the energy's Hessian, with how it was resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HessianEigenvalue {
    /// The largest Ritz value.
    pub value: f64,
    /// Its residual bound `‖H y − θ y‖ = β_m |s_m|` (y the Ritz vector).
    pub residual: f64,
    /// Hessian-vector products used.
    pub iterations: usize,
}

/// The Lanczos iteration did not resolve λ_max within its budget.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "λ_max not resolved: after {iterations} Lanczos steps (LanczosSettings.max_iterations) the residual bound is \
     {residual:.3e}, above the tolerance {tolerance:e} × λ = {value:.6e}"
)]
pub struct LanczosNotConverged {
    /// Steps taken.
    pub iterations: usize,
    /// The largest Ritz value reached.
    pub value: f64,
    /// Its residual bound.
    pub residual: f64,
    /// The relative tolerance asked for.
    pub tolerance: f64,
}

/// Largest eigenvalue of the energy's Hessian at `tissue`, by the Lanczos iteration with full
/// reorthogonalisation on central finite-difference Hessian-vector products
/// `H v ≈ (∇E(x + εv) − ∇E(x − εv))/(2ε)`.
///
/// After `m` steps the tridiagonal `T_m` (α on the diagonal, β beside it) is diagonalised with
/// nalgebra's symmetric eigen-solver; its largest eigenvalue θ, with unit eigenvector `s`, has
/// the residual `β_m |s_m|`, a bound on the distance to an eigenvalue of H. The iteration stops
/// when that bound is at most `tolerance · θ`, or when the Krylov space is exhausted (`β_m` at
/// rounding level: θ is then exact up to the finite differences). The algebraically largest
/// eigenvalue is the one that limits a gradient-descent step; zero modes (translations) and
/// negative ones do not. Sums run in a fixed order, so the result is the same bits at every run.
pub fn lambda_max(
    tissue: &Tissue,
    model: &mut Model,
    settings: &LanczosSettings,
) -> Result<HessianEigenvalue, LanczosNotConverged> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
    let n = 4 * tissue.n_columns();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let normalised = |mut v: Vec<f64>| {
        let norm = dot(&v, &v).sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        v
    };
    let eps = settings.epsilon;
    let mut t = tissue.clone();
    let mut hessian_times = |v: &[f64]| -> Vec<f64> {
        let mut grad_at = |sign: f64| {
            for (c, (x, d)) in t.columns_mut().iter_mut().zip(tissue.columns().iter().zip(v.chunks_exact(4))) {
                for k in 0..4 {
                    c[k] = x[k] + sign * eps * d[k];
                }
            }
            model.evaluation(&t).gradient
        };
        let (gp, gm) = (grad_at(1.0), grad_at(-1.0));
        gp.iter().flatten().zip(gm.iter().flatten()).map(|(a, b)| (a - b) / (2.0 * eps)).collect()
    };
    let mut basis = vec![normalised((0..n).map(|_| rng.random::<f64>() - 0.5).collect())];
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut last = HessianEigenvalue { value: 0.0, residual: f64::INFINITY, iterations: 0 };
    for m in 1..=settings.max_iterations.min(n) {
        let q = &basis[m - 1];
        let mut w = hessian_times(q);
        alpha.push(dot(q, &w));
        // Against every earlier vector, twice: the three-term recurrence alone loses
        // orthogonality as soon as a Ritz value converges.
        for _ in 0..2 {
            for b in &basis {
                let d = dot(b, &w);
                w.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let b_m = dot(&w, &w).sqrt();
        let tri = nalgebra::DMatrix::from_fn(m, m, |i, j| match i.abs_diff(j) {
            0 => alpha[i],
            1 => beta[i.min(j)],
            _ => 0.0,
        });
        let eig = nalgebra::SymmetricEigen::new(tri);
        let top = (0..m).fold(0, |k, i| if eig.eigenvalues[i] > eig.eigenvalues[k] { i } else { k });
        let theta = eig.eigenvalues[top];
        last = HessianEigenvalue { value: theta, residual: b_m * eig.eigenvectors[(m - 1, top)].abs(), iterations: m };
        let exhausted = b_m <= 1e-12 * theta.abs().max(f64::MIN_POSITIVE);
        if last.residual <= settings.tolerance * theta.abs() || exhausted || m == n {
            return Ok(last);
        }
        beta.push(b_m);
        basis.push(w.into_iter().map(|x| x / b_m).collect());
    }
    Err(LanczosNotConverged {
        iterations: last.iterations,
        value: last.value,
        residual: last.residual,
        tolerance: settings.tolerance,
    })
}

/// Measures the stability limit (see [`StabilityLimit`]).
pub fn stability_limit(tissue: &Tissue, model: &mut Model) -> Result<StabilityLimit> {
    let lambda = lambda_max(tissue, model, &LanczosSettings::default())?;
    let mut measured = 0.0;
    let mut dt = 1e-3;
    loop {
        let mut t = tissue.clone();
        let s = EulerSettings { dt, time: 2000.0 * dt, guard: StabilityGuard::default() };
        match euler(&mut t, model, &s, &mut NoHook, &mut Silent) {
            Ok(_) => measured = dt,
            Err(crate::error::DynamicsError::Unstable { .. }) => break,
            Err(e) => return Err(e.into()),
        }
        dt *= std::f64::consts::SQRT_2;
        if dt > 1.0 {
            break;
        }
    }
    Ok(StabilityLimit {
        measured,
        unstable: measured * std::f64::consts::SQRT_2,
        lambda_max: lambda.value,
        lanczos_steps: lambda.iterations,
        shortest_edge: crate::geometry::junction_edge_lengths(tissue)
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min),
        lambda_max_smooth: None,
    })
}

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
    /// Largest Hessian eigenvalue (power iteration, 200 finite-difference products).
    pub lambda_max: f64,
    /// Shortest apical or basal junction edge of the state: the curvature of an edge's length
    /// grows as 1/ℓ, so short edges make λ_max large without a linear instability (the cusp at
    /// ℓ = 0 bounds what Euler does there).
    pub shortest_edge: f64,
    /// The same without the small-angle term, if the model has it: that term is one-sided (it
    /// vanishes beyond its threshold angle), so its stiffness makes Euler chatter rather than
    /// diverge, and the limit Euler meets is the rest of the model's.
    pub lambda_max_smooth: Option<f64>,
}

/// Largest eigenvalue of the energy's Hessian at `tissue`, by power iteration on central
/// finite-difference Hessian-vector products (`ε = 1e-6` along a unit vector).
pub fn lambda_max(tissue: &Tissue, model: &mut Model, iterations: usize, seed: u64) -> f64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = tissue.n_columns();
    let mut v: Vec<[f64; 4]> = (0..n).map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5)).collect();
    let norm = |v: &[[f64; 4]]| v.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    let eps = 1e-6;
    let mut lambda = 0.0;
    let mut t = tissue.clone();
    for _ in 0..iterations {
        let nv = norm(&v);
        v.iter_mut().flatten().for_each(|x| *x /= nv);
        let mut grad_at = |sign: f64| {
            for (c, (x, d)) in t.columns_mut().iter_mut().zip(tissue.columns().iter().zip(&v)) {
                for k in 0..4 {
                    c[k] = x[k] + sign * eps * d[k];
                }
            }
            model.evaluation(&t).gradient
        };
        let (gp, gm) = (grad_at(1.0), grad_at(-1.0));
        let hv: Vec<[f64; 4]> =
            gp.iter().zip(&gm).map(|(a, b)| std::array::from_fn(|k| (a[k] - b[k]) / (2.0 * eps))).collect();
        lambda = v.iter().flatten().zip(hv.iter().flatten()).map(|(a, b)| a * b).sum::<f64>();
        v = hv;
    }
    lambda
}

/// Measures the stability limit (see [`StabilityLimit`]).
pub fn stability_limit(tissue: &Tissue, model: &mut Model) -> Result<StabilityLimit> {
    let lambda = lambda_max(tissue, model, 200, 1);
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
        lambda_max: lambda,
        shortest_edge: crate::dynamics::junction_edge_lengths(tissue)
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min),
        lambda_max_smooth: None,
    })
}

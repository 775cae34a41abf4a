//! FIRE 2.0 minimisation (Bitzek et al., PRL 97, 170201 (2006); Guénolé et al., Comput. Mater.
//! Sci. 175, 109584 (2020)), semi-implicit Euler variant with unit masses.

use super::{check_finite, report, Observer, RelaxReport};
use crate::error::DynamicsError;
use crate::state::Tissue;
use crate::terms::{Evaluation, Model};

/// FIRE parameters; the defaults are those of Guénolé et al. 2020, Table 1, with time steps
/// suited to this model (Euler is stable to Δt ≈ 10⁻², inertial dynamics to ≈ 10⁻¹).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FireSettings {
    /// Stop when max |F| on any point is at most this.
    pub ftol: f64,
    /// Iteration budget.
    pub max_steps: u64,
    /// Initial time step.
    pub dt_start: f64,
    /// Largest time step.
    pub dt_max: f64,
    /// Smallest time step.
    pub dt_min: f64,
    /// Steps with `P > 0` before Δt may grow.
    pub n_delay: u32,
    /// Consecutive `P ≤ 0` steps that abort.
    pub n_negative_max: u32,
    /// Δt growth factor.
    pub f_inc: f64,
    /// Δt shrink factor.
    pub f_dec: f64,
    /// Initial mixing α.
    pub alpha_start: f64,
    /// α decay factor.
    pub f_alpha: f64,
}

impl Default for FireSettings {
    fn default() -> Self {
        Self {
            ftol: 1e-8,
            max_steps: 1_000_000,
            dt_start: 0.01,
            dt_max: 0.05,
            dt_min: 2e-4,
            n_delay: 20,
            n_negative_max: 2000,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.25,
            f_alpha: 0.99,
        }
    }
}

impl FireSettings {
    /// Default settings with the given force tolerance.
    pub fn with_ftol(ftol: f64) -> Self {
        Self { ftol, ..Self::default() }
    }

    /// Checks the settings, naming the field.
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        use crate::error::StateError::OutOfRange;
        if !(self.ftol.is_finite() && self.ftol > 0.0) {
            return Err(OutOfRange { field: "ftol", value: self.ftol, allowed: "a finite number > 0" });
        }
        if !(self.dt_start > 0.0 && self.dt_min > 0.0 && self.dt_min <= self.dt_start && self.dt_start <= self.dt_max) {
            return Err(OutOfRange {
                field: "dt_start",
                value: self.dt_start,
                allowed: "0 < dt_min <= dt_start <= dt_max",
            });
        }
        Ok(())
    }
}

/// Minimises the energy at fixed topology until max |F| ≤ `ftol`.
pub fn fire(
    tissue: &mut Tissue,
    model: &mut Model,
    s: &FireSettings,
    observer: &mut dyn Observer,
) -> Result<RelaxReport, DynamicsError> {
    fire_tied(tissue, model, s, observer, &[])
}

/// Points of one layer that move as one body: a closed apical or basal edge (see
/// [`crate::protocols::mechanics::relax_fixed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Tie {
    /// The two columns.
    pub cols: [u32; 2],
    /// 0: apical points, 1: basal points.
    pub layer: usize,
}

/// The clusters of tied points: `(layer, columns)`, columns ascending, from the ties by
/// union-find. Built once per minimisation (the ties do not change within one).
fn tie_clusters(ties: &[Tie]) -> Vec<(usize, Vec<u32>)> {
    use std::collections::BTreeMap;
    fn root(p: &BTreeMap<u32, u32>, x: u32) -> u32 {
        let mut r = x;
        while let Some(&q) = p.get(&r) {
            if q == r {
                break;
            }
            r = q;
        }
        r
    }
    let mut out = Vec::new();
    for layer in 0..2 {
        let mut parent: BTreeMap<u32, u32> = BTreeMap::new();
        for t in ties.iter().filter(|t| t.layer == layer) {
            for c in t.cols {
                parent.entry(c).or_insert(c);
            }
            let (a, b) = (root(&parent, t.cols[0]), root(&parent, t.cols[1]));
            if a != b {
                parent.insert(a.max(b), a.min(b));
            }
        }
        let mut clusters: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
        for &c in parent.keys() {
            clusters.entry(root(&parent, c)).or_default().push(c);
        }
        out.extend(clusters.into_values().map(|m| (layer, m)));
    }
    out
}

/// Replaces the gradient of every cluster of tied points by the cluster mean, so that tied
/// points (starting at rest) get identical velocities and keep their offsets.
fn apply_ties(grad: &mut [[f64; 4]], clusters: &[(usize, Vec<u32>)]) {
    for (layer, members) in clusters {
        let o = 2 * layer;
        let mut sum = [0.0; 2];
        for &c in members {
            sum[0] += grad[c as usize][o];
            sum[1] += grad[c as usize][o + 1];
        }
        let k = members.len() as f64;
        for &c in members {
            grad[c as usize][o] = sum[0] / k;
            grad[c as usize][o + 1] = sum[1] / k;
        }
    }
}

/// [`fire`] with some points tied into rigid clusters (their gradients averaged): the
/// minimisation is then over the positions that keep every tie's offset.
pub fn fire_tied(
    tissue: &mut Tissue,
    model: &mut Model,
    s: &FireSettings,
    observer: &mut dyn Observer,
    ties: &[Tie],
) -> Result<RelaxReport, DynamicsError> {
    let n = tissue.n_columns();
    let mut v = vec![[0.0f64; 4]; n];
    let clusters = tie_clusters(ties);
    let mut eval = Evaluation::default();
    model.evaluate(tissue, &mut eval);
    apply_ties(&mut eval.gradient, &clusters);
    check_finite("fire", &eval, 0, 0.0, s.dt_start)?;
    let (mut dt, mut alpha) = (s.dt_start, s.alpha_start);
    let (mut n_pos, mut n_neg) = (0u32, 0u32);
    let mut time = 0.0;
    let mut steps = 0u64;
    let mut evaluations = 1u64;
    while eval.max_force() > s.ftol {
        if steps >= s.max_steps {
            return Err(DynamicsError::NotConverged { steps, max_force: eval.max_force(), ftol: s.ftol });
        }
        steps += 1;
        // Power P = F·v with F = −∇w.
        let p: f64 = -dot(&eval.gradient, &v);
        if p > 0.0 {
            n_pos += 1;
            n_neg = 0;
            if n_pos > s.n_delay {
                dt = (dt * s.f_inc).min(s.dt_max);
                alpha *= s.f_alpha;
            }
        } else {
            n_pos = 0;
            n_neg += 1;
            if n_neg > s.n_negative_max {
                return Err(DynamicsError::NotConverged { steps, max_force: eval.max_force(), ftol: s.ftol });
            }
            if steps >= u64::from(s.n_delay) {
                if dt * s.f_dec >= s.dt_min {
                    dt *= s.f_dec;
                }
                alpha = s.alpha_start;
            }
            // Step back half a step and stop.
            for (x, vi) in tissue.columns_mut().iter_mut().zip(&mut v) {
                for d in 0..4 {
                    x[d] -= 0.5 * dt * vi[d];
                    vi[d] = 0.0;
                }
            }
        }
        // Semi-implicit Euler with FIRE mixing.
        for (vi, g) in v.iter_mut().zip(&eval.gradient) {
            for d in 0..4 {
                vi[d] -= dt * g[d];
            }
        }
        let vnorm = dot(&v, &v).sqrt();
        let fnorm = dot(&eval.gradient, &eval.gradient).sqrt();
        let mix = if fnorm > 0.0 { alpha * vnorm / fnorm } else { 0.0 };
        for ((x, vi), g) in tissue.columns_mut().iter_mut().zip(&mut v).zip(&eval.gradient) {
            for d in 0..4 {
                vi[d] = (1.0 - alpha) * vi[d] - mix * g[d];
                x[d] += dt * vi[d];
            }
        }
        time += dt;
        model.evaluate(tissue, &mut eval);
        apply_ties(&mut eval.gradient, &clusters);
        evaluations += 1;
        check_finite("fire", &eval, steps, time, dt)?;
        observer.observe(steps, time, &eval);
    }
    Ok(report("fire", model, &eval, steps, evaluations, time, 0))
}

fn dot(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3]).sum()
}

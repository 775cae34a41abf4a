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
        if self.max_steps == 0 {
            return Err(OutOfRange { field: "max_steps", value: 0.0, allowed: "at least 1 (the iteration budget)" });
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

/// A held junction edge: a linear constraint that keeps the offset between two columns' points
/// fixed while the rest of the tissue relaxes (see
/// [`crate::dynamics::relax_fixed`]).
///
/// - [`Layer::Apical`]: the apical points move as one (a closed apical edge);
/// - [`Layer::Basal`]: the basal points move as one (a closed basal edge);
/// - [`Layer::Mid`]: the *mid-height* points `(apical + basal)/2` move as one. The two columns
///   then cross at mid-height: the lateral face is twisted so that its two lateral edges meet at
///   the face centre, where two of its four triangles have zero area and the lateral energy has a
///   cusp (the third kind of closing edge, besides the apical and the basal one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tie {
    /// The two columns.
    pub cols: [u32; 2],
    /// Which of their points are held together.
    pub layer: Layer,
}

/// The points of a column pair a [`Tie`] holds together.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// The apical points.
    Apical,
    /// The basal points.
    Basal,
    /// The mid-height points `(apical + basal)/2`.
    Mid,
}

impl Layer {
    /// The sides (0 apical, 1 basal) whose points it involves.
    pub fn sides(self) -> &'static [usize] {
        match self {
            Layer::Apical => &[0],
            Layer::Basal => &[1],
            Layer::Mid => &[0, 1],
        }
    }

    /// The weights `(w_a, w_b)` of the apical and basal points in the held point.
    pub fn weights(self) -> (f64, f64) {
        match self {
            Layer::Apical => (1.0, 0.0),
            Layer::Basal => (0.0, 1.0),
            Layer::Mid => (0.5, 0.5),
        }
    }
}

impl Tie {
    /// The sides (0 apical, 1 basal) whose points the tie involves.
    pub fn sides(&self) -> &'static [usize] {
        self.layer.sides()
    }
}

/// The ties as an orthonormal basis of constraint normals, the same for both in-plane axes:
/// sparse rows over the variables `2·column + side` (side 0 apical, 1 basal). Dependent ties (a
/// cycle, or apical, basal and mid-height of one junction) add nothing. Built once per
/// minimisation (the ties do not change within one).
fn tie_basis(ties: &[Tie]) -> Vec<Vec<(usize, f64)>> {
    use std::collections::BTreeMap;
    let mut basis: Vec<BTreeMap<usize, f64>> = Vec::new();
    for t in ties {
        let (p, q) = (2 * t.cols[0] as usize, 2 * t.cols[1] as usize);
        let mut row: BTreeMap<usize, f64> = BTreeMap::new();
        for &side in t.sides() {
            *row.entry(q + side).or_default() += 1.0;
            *row.entry(p + side).or_default() -= 1.0;
        }
        let norm0 = row.values().map(|x| x * x).sum::<f64>().sqrt();
        // Gram–Schmidt, twice for orthogonality to rounding.
        for _ in 0..2 {
            for b in &basis {
                let d: f64 = b.iter().map(|(k, x)| x * row.get(k).copied().unwrap_or(0.0)).sum();
                for (k, x) in b {
                    *row.entry(*k).or_default() -= d * x;
                }
            }
        }
        let norm = row.values().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-9 * norm0 {
            row.values_mut().for_each(|x| *x /= norm);
            row.retain(|_, x| *x != 0.0);
            basis.push(row);
        }
    }
    basis.into_iter().map(|b| b.into_iter().collect()).collect()
}

/// Projects the gradient onto the motions that keep every tie: removes its component along each
/// constraint normal, per in-plane axis. For rigid ties alone this replaces a cluster's gradients
/// by their mean, so tied points (starting at rest) keep their offsets.
fn apply_ties(grad: &mut [[f64; 4]], basis: &[Vec<(usize, f64)>]) {
    for row in basis {
        for axis in 0..2 {
            let at = |v: usize| (v / 2, 2 * (v % 2) + axis);
            let d: f64 = row
                .iter()
                .map(|&(v, x)| {
                    let (c, k) = at(v);
                    x * grad[c][k]
                })
                .sum();
            for &(v, x) in row {
                let (c, k) = at(v);
                grad[c][k] -= d * x;
            }
        }
    }
}

/// [`fire`] with some junction edges held ([`Tie`]: their gradients projected onto the motions
/// that keep every tie): the minimisation is then over the positions that keep every tie's offset.
pub fn fire_tied(
    tissue: &mut Tissue,
    model: &mut Model,
    s: &FireSettings,
    observer: &mut dyn Observer,
    ties: &[Tie],
) -> Result<RelaxReport, DynamicsError> {
    fire_watched(tissue, model, s, observer, ties, &mut |_, _| false)?.converged(s.ftol)
}

/// Why a FIRE minimisation ended. Only `Converged` reached the force tolerance; the others end
/// with the state and force reached, for the caller to judge (a stall can be a result).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// max |F| ≤ the force tolerance.
    Converged,
    /// The step budget `max_steps` ran out.
    StepLimit,
    /// `n_negative_max` uphill steps in a row: FIRE stalls.
    Stalled,
    /// The caller's watch asked to stop ([`fire_watched`]).
    Stopped,
}

/// A FIRE minimisation's end: its report (steps, energies, max |F| reached) and why it ended.
#[derive(Clone, Debug, PartialEq)]
pub struct FireRun {
    /// The report at the end.
    pub report: RelaxReport,
    /// Why it ended.
    pub termination: Termination,
}

impl FireRun {
    /// The report if the run converged; otherwise [`DynamicsError::NotConverged`] with the steps
    /// and force reached (the error the CLI exits with, status 3).
    pub fn converged(self, ftol: f64) -> Result<RelaxReport, DynamicsError> {
        match self.termination {
            Termination::Converged => Ok(self.report),
            _ => Err(DynamicsError::NotConverged { steps: self.report.steps, max_force: self.report.max_force, ftol }),
        }
    }
}

/// [`fire_tied`] that also asks `stop(step, tissue)` after every step and ends, as
/// [`Termination::Stopped`], when it says so: the caller changes the problem (e.g. holds an edge
/// that is closing) and starts again. It returns every end as a [`FireRun`]; errors are failures
/// only (a non-finite energy or force).
pub fn fire_watched(
    tissue: &mut Tissue,
    model: &mut Model,
    s: &FireSettings,
    observer: &mut dyn Observer,
    ties: &[Tie],
    stop: &mut dyn FnMut(u64, &Tissue) -> bool,
) -> Result<FireRun, DynamicsError> {
    let n = tissue.n_columns();
    let mut v = vec![[0.0f64; 4]; n];
    let clusters = tie_basis(ties);
    let mut eval = Evaluation::default();
    model.evaluate(tissue, &mut eval);
    apply_ties(&mut eval.gradient, &clusters);
    let mut fmax = check_finite("fire", &eval, 0, 0.0, s.dt_start)?;
    observer.observe(0, 0.0, &eval);
    observer.observe_tissue(0, 0.0, tissue);
    let (mut dt, mut alpha) = (s.dt_start, s.alpha_start);
    let (mut n_pos, mut n_neg) = (0u32, 0u32);
    let mut time = 0.0;
    let mut steps = 0u64;
    let mut evaluations = 1u64;
    while fmax > s.ftol {
        if steps >= s.max_steps {
            return Ok(end(Termination::StepLimit, model, &eval, steps, evaluations, time));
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
                return Ok(end(Termination::Stalled, model, &eval, steps, evaluations, time));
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
        fmax = check_finite("fire", &eval, steps, time, dt)?;
        observer.observe(steps, time, &eval);
        observer.observe_tissue(steps, time, tissue);
        if fmax > s.ftol && stop(steps, tissue) {
            return Ok(end(Termination::Stopped, model, &eval, steps, evaluations, time));
        }
    }
    Ok(end(Termination::Converged, model, &eval, steps, evaluations, time))
}

/// The end of a FIRE run at the last evaluation.
fn end(termination: Termination, model: &Model, eval: &Evaluation, steps: u64, evaluations: u64, time: f64) -> FireRun {
    FireRun { report: report(super::IntegratorKind::Fire, model, eval, steps, evaluations, time, 0), termination }
}

fn dot(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3]).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The projection removes every tie's component exactly (apical, basal and mid-height ties,
    /// with a dependent one), is idempotent, and reduces to the cluster mean for rigid ties.
    #[test]
    fn tie_projection_keeps_every_held_offset() {
        let ties = [
            Tie { cols: [0, 1], layer: Layer::Apical },
            Tie { cols: [1, 2], layer: Layer::Apical },
            Tie { cols: [2, 3], layer: Layer::Mid },
            Tie { cols: [2, 3], layer: Layer::Basal },
            // Dependent: apical and basal of (2, 3) follow from mid-height and basal.
            Tie { cols: [2, 3], layer: Layer::Apical },
        ];
        let basis = tie_basis(&ties);
        assert_eq!(basis.len(), 4, "the dependent tie adds nothing");
        let mut g: Vec<[f64; 4]> = (0..5).map(|c| std::array::from_fn(|k| ((c * 4 + k) as f64 * 0.7).sin())).collect();
        apply_ties(&mut g, &basis);
        for axis in 0..2 {
            // Rate of change of each held offset under the motion −g.
            assert!((g[1][axis] - g[0][axis]).abs() < 1e-15);
            assert!((g[2][axis] - g[1][axis]).abs() < 1e-15);
            assert!((g[3][2 + axis] - g[2][2 + axis]).abs() < 1e-15);
            let mid = |c: usize| 0.5 * (g[c][axis] + g[c][2 + axis]);
            assert!((mid(3) - mid(2)).abs() < 1e-15);
        }
        let once = g.clone();
        apply_ties(&mut g, &basis);
        assert!(g.iter().flatten().zip(once.iter().flatten()).all(|(a, b)| (a - b).abs() < 1e-15));
        // Rigid ties alone: the apical gradients of a cluster become their mean.
        let mut h: Vec<[f64; 4]> = vec![[1.0, 2.0, 5.0, 6.0], [3.0, -2.0, 7.0, 8.0], [0.0; 4]];
        apply_ties(&mut h, &tie_basis(&ties[..1]));
        assert!((h[0][0] - 2.0).abs() < 1e-15 && (h[1][0] - 2.0).abs() < 1e-15 && h[0][1].abs() < 1e-15);
        assert_eq!((h[0][2], h[1][2]), (5.0, 7.0), "basal points untouched");
    }

    /// The Gram–Schmidt tie basis is the orthogonal factorisation of the constraint rows: on 60
    /// seeded ties among 25 columns (cycles, dependent layers and repeats among them) its rows are
    /// orthonormal to 10⁻¹⁴, as many as the rank nalgebra's SVD finds, and the projector onto
    /// the held motions equals the one from the SVD's row space to 10⁻¹².
    #[test]
    fn the_tie_basis_spans_the_constraint_rows_as_an_svd_does() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n_cols = 25u32;
        let ties: Vec<Tie> = (0..60)
            .map(|_| {
                let a = rng.random_range(0..n_cols);
                let b = (a + rng.random_range(1..4)) % n_cols;
                let layer = [Layer::Apical, Layer::Basal, Layer::Mid][rng.random_range(0..3)];
                Tie { cols: [a, b], layer }
            })
            .collect();
        let n = 2 * n_cols as usize;
        let constraints = nalgebra::DMatrix::from_fn(ties.len(), n, |i, v| {
            let t = &ties[i];
            t.sides()
                .iter()
                .map(|&side| {
                    f64::from(u8::from(v == 2 * t.cols[1] as usize + side))
                        - f64::from(u8::from(v == 2 * t.cols[0] as usize + side))
                })
                .sum()
        });
        let basis = tie_basis(&ties);
        let b =
            nalgebra::DMatrix::from_fn(basis.len(), n, |i, v| basis[i].iter().find(|e| e.0 == v).map_or(0.0, |e| e.1));
        let gram = &b * b.transpose() - nalgebra::DMatrix::identity(basis.len(), basis.len());
        assert!(gram.abs().max() < 1e-14, "rows not orthonormal: {:e}", gram.abs().max());
        let svd = constraints.clone().svd(false, true);
        let top = svd.singular_values.max();
        let rank = svd.singular_values.iter().filter(|&&x| x > 1e-9 * top).count();
        assert_eq!(basis.len(), rank, "one basis row per independent tie");
        let v_t = svd.v_t.unwrap();
        let rows: Vec<usize> =
            (0..svd.singular_values.len()).filter(|&k| svd.singular_values[k] > 1e-9 * top).collect();
        let v = v_t.select_rows(&rows);
        let gap = (b.transpose() * &b - v.transpose() * &v).abs().max();
        assert!(gap < 1e-12, "projectors differ by {gap:e}");
        assert!(rank < ties.len(), "the sample has dependent ties");
    }
}

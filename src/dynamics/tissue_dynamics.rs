//! What happens between integration steps: T1 transitions and line-tension noise (docs/model.md §3–4).

use super::t1_scan::{junction_length, junction_lengths, T1Scan};
use super::StepHook;
use crate::error::{DynamicsError, StateError};
use crate::state::{FourFold, JunctionEdit, Tissue};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// T1 parameters (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct T1Settings {
    /// Merge a junction when `ℓ = (l_a + l_b)/2` falls below this and decreased since the
    /// previous step. Unit: length. Allowed: > 0 and at most 0.5.
    pub threshold: f64,
    /// Lifetime of a 4-fold column before it resolves. Unit: time. Allowed: >= 0.
    pub t4: f64,
    /// Distance of the two new basal points at resolution. Unit: length. Allowed: > 0 and below
    /// `threshold`.
    pub split: f64,
}

impl Default for T1Settings {
    fn default() -> Self {
        Self { threshold: 0.01, t4: 0.02, split: 0.001 }
    }
}

impl T1Settings {
    /// Checks the ranges, naming the field (`t1.threshold`, `t1.t4`, `t1.split`).
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        use crate::error::StateError::OutOfRange;
        if !(self.threshold.is_finite() && self.threshold > 0.0 && self.threshold <= MAX_T1_THRESHOLD) {
            return Err(OutOfRange {
                field: "t1.threshold",
                value: self.threshold,
                allowed:
                    "a length > 0 and at most 0.5 (a unit-area hexagon's edge is 0.62: a threshold near it merges \
                          every junction)",
            });
        }
        if !(self.t4.is_finite() && self.t4 >= 0.0) {
            return Err(OutOfRange { field: "t1.t4", value: self.t4, allowed: "a finite time >= 0" });
        }
        if !(self.split.is_finite() && self.split > 0.0 && self.split < self.threshold) {
            return Err(OutOfRange {
                field: "t1.split",
                value: self.split,
                allowed: "a finite length > 0 and below t1.threshold (else the new junction merges again at once)",
            });
        }
        Ok(())
    }
}

/// The longest T1 threshold a run accepts (the paper's is 0.01).
pub const MAX_T1_THRESHOLD: f64 = 0.5;

/// Ornstein–Uhlenbeck line tensions, `dγ = −γ/τ dt + sqrt(2σ²/τ) dW` (docs/model.md §2), each
/// junction's γ adding `γ (l_a + l_b)` to the energy while they act. A tissue that carries no
/// tensions starts from the stationary distribution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LineTensionNoise {
    /// Stationary standard deviation σ of the tensions (0.35 makes the paper's disordered
    /// tissue). Unit: tension (the lateral tension's). Allowed: 0 to 10.
    pub sigma: f64,
    /// Correlation time τ_m. Unit: time. Allowed: > 0 and at most 10⁶.
    #[serde(default = "one")]
    pub tau: f64,
}

fn one() -> f64 {
    1.0
}

impl LineTensionNoise {
    /// Checks the ranges, naming the field (`noise.sigma`, `noise.tau`).
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        use crate::error::StateError::OutOfRange;
        if !(self.sigma.is_finite() && (0.0..=10.0).contains(&self.sigma)) {
            return Err(OutOfRange { field: "noise.sigma", value: self.sigma, allowed: "a tension from 0 to 10" });
        }
        if !(self.tau.is_finite() && self.tau > 0.0 && self.tau <= 1e6) {
            return Err(OutOfRange { field: "noise.tau", value: self.tau, allowed: "a time > 0 and at most 1e6" });
        }
        Ok(())
    }
}

/// The between-steps dynamics of a scene: T1s if `t1` is set, OU line tensions if `noise` is set.
/// Each is computed only when enabled.
///
/// Random numbers (initial and fresh tensions, noise increments) come from one ChaCha8 stream
/// seeded by the scene, drawn in junction order: the same scene and seed give the same bits.
#[derive(Clone, Debug)]
pub struct TissueDynamics {
    t1: Option<T1Settings>,
    noise: Option<LineTensionNoise>,
    rng: ChaCha8Rng,
    four_fold: Vec<FourFold>,
    prev_len: Vec<f64>,
    /// This step's junction lengths (kept to reuse its allocation).
    len: Vec<f64>,
    /// This step's merge candidates (kept to reuse its allocation).
    candidates: Vec<Option<u32>>,
    scan: T1Scan,
    t1_count: u64,
    initialised: bool,
}

impl TissueDynamics {
    /// Dynamics with the given effects and seed.
    pub fn new(t1: Option<T1Settings>, noise: Option<LineTensionNoise>, seed: u64) -> Self {
        Self {
            t1,
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
            four_fold: Vec::new(),
            prev_len: Vec::new(),
            len: Vec::new(),
            candidates: Vec::new(),
            scan: T1Scan::default(),
            t1_count: 0,
            initialised: false,
        }
    }

    /// Prepares a tissue: with noise, draws `γ(0) ~ N(0, σ²)` on every junction unless the tissue
    /// already carries tensions; with T1s, records the junction lengths. Integrators call it
    /// through [`StepHook::start`]; calling it again re-records the lengths.
    pub fn init(&mut self, tissue: &mut Tissue) {
        if let Some(n) = self.noise {
            if tissue.junction_tensions().is_none() {
                let g: Vec<f64> = (0..tissue.n_junctions()).map(|_| n.sigma * self.normal()).collect();
                tissue.set_junction_tensions(Some(g)).expect("one tension per junction");
            }
        }
        if self.t1.is_some() {
            self.prev_len = junction_lengths(tissue);
        }
        self.initialised = true;
    }

    /// T1 transitions so far (merges; a step's event count adds the resolutions).
    pub fn t1_count(&self) -> u64 {
        self.t1_count
    }

    /// The 4-fold columns waiting to resolve.
    pub fn four_fold(&self) -> &[FourFold] {
        &self.four_fold
    }

    /// Adopts 4-fold columns made elsewhere (e.g. by a T1-barrier protocol).
    pub fn push_four_fold(&mut self, ff: FourFold) {
        self.four_fold.push(ff);
    }

    /// Resolves every 4-fold column now, whatever its age (docs/model.md §5: every 4-fold column resolved).
    pub fn resolve_all(&mut self, tissue: &mut Tissue) -> Result<usize, DynamicsError> {
        let pending = std::mem::take(&mut self.four_fold);
        let n = pending.len();
        for ff in &pending {
            self.resolve(tissue, ff).map_err(|reason| DynamicsError::Unresolvable { column: ff.column, reason })?;
        }
        Ok(n)
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// Resolves one 4-fold column; a resolution the topology refuses (a ring that would wind
    /// around a small periodic box) changes nothing and draws no noise.
    fn resolve(&mut self, tissue: &mut Tissue, ff: &FourFold) -> Result<(), StateError> {
        let split = self.t1.map_or(T1Settings::default().split, |s| s.split);
        let sigma = self.noise.map_or(0.0, |n| n.sigma);
        let rng = &mut self.rng;
        let mut fresh = || sigma * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
        let edit = tissue.resolve_four_fold(ff, split, &mut fresh)?;
        self.follow_edit(tissue, &edit);
        Ok(())
    }

    /// Carries the previous lengths through a topology edit: a new junction's previous length is
    /// its current one (it cannot be shrinking yet).
    fn follow_edit(&mut self, tissue: &Tissue, edit: &JunctionEdit) {
        if self.t1.is_none() {
            return;
        }
        edit.apply(&mut self.prev_len, |j| junction_length(tissue, j));
    }

    fn t1_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64, s: T1Settings) -> u64 {
        // Resolve the 4-fold columns whose time is up.
        let (due, keep): (Vec<FourFold>, Vec<FourFold>) =
            std::mem::take(&mut self.four_fold).into_iter().partition(|f| t - f.since >= s.t4 - 1e-9 * dt);
        self.four_fold = keep;
        let mut resolved = 0;
        for ff in due {
            // A resolution the box cannot hold waits: the column stays 4-fold and is tried again
            // at the next step (only tissues of a few cells across come here).
            match self.resolve(tissue, &ff) {
                Ok(()) => resolved += 1,
                Err(_) => self.four_fold.push(ff),
            }
        }
        // Merge junctions that are short and shrinking.
        let mut candidates = std::mem::take(&mut self.candidates);
        self.scan.lengths_and_candidates(tissue, s.threshold, &self.prev_len, &mut self.len, &mut candidates);
        std::mem::swap(&mut self.prev_len, &mut self.len);
        let mut merges = 0;
        for i in 0..candidates.len() {
            // A merge moves the last junction into the merged one's index: follow the rest.
            let Some(j) = candidates[i] else { continue };
            if let Ok((ff, edit)) = tissue.merge_junction(j as usize, t) {
                let n_before = self.prev_len.len();
                self.follow_edit(tissue, &edit);
                for c in &mut candidates[i + 1..] {
                    *c = c.and_then(|c| edit.follow(c, n_before));
                }
                self.four_fold.push(ff);
                merges += 1;
            }
        }
        self.t1_count += merges;
        self.candidates = candidates;
        merges + resolved
    }
}

impl StepHook for TissueDynamics {
    fn start(&mut self, tissue: &mut Tissue) {
        if !self.initialised {
            self.init(tissue);
        }
    }

    fn after_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64) -> Result<u64, DynamicsError> {
        self.start(tissue);
        if let Some(n) = self.noise {
            // Euler–Maruyama with the simulation step: γ ← γ − γ/τ Δt + sqrt(2σ²Δt/τ) ξ.
            let decay = dt / n.tau;
            let kick = (2.0 * n.sigma * n.sigma * dt / n.tau).sqrt();
            if let Some(g) = tissue.junction_tensions_mut() {
                for g in g.iter_mut() {
                    let x: f64 = StandardNormal.sample(&mut self.rng);
                    *g += -*g * decay + kick * x;
                }
            }
        }
        match self.t1 {
            Some(s) => Ok(self.t1_step(tissue, t, dt, s)),
            None => Ok(0),
        }
    }

    fn injects_energy(&self) -> bool {
        self.noise.is_some()
    }
}

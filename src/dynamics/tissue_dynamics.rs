//! What happens between integration steps: T1 transitions and line-tension noise (docs/model.md §3–4).

use super::StepHook;
use crate::error::DynamicsError;
use crate::state::{FourFold, JunctionEdit, Tissue};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// T1 parameters (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct T1Settings {
    /// Merge a junction when `ℓ = (l_a + l_b)/2` falls below this and decreased since the
    /// previous step (default 0.01).
    pub threshold: f64,
    /// Lifetime of a 4-fold column before it resolves (default 0.02).
    pub t4: f64,
    /// Distance of the two new basal points at resolution (default 0.001).
    pub split: f64,
}

impl Default for T1Settings {
    fn default() -> Self {
        Self { threshold: 0.01, t4: 0.02, split: 0.001 }
    }
}

/// Ornstein–Uhlenbeck line tensions, `dγ = −γ/τ dt + sqrt(2σ²/τ) dW` (docs/model.md §2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineTensionNoise {
    /// Stationary standard deviation σ.
    pub sigma: f64,
    /// Correlation time τ_m (default 1).
    pub tau: f64,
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
            self.resolve(tissue, ff);
        }
        Ok(n)
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    fn resolve(&mut self, tissue: &mut Tissue, ff: &FourFold) {
        let split = self.t1.map_or(T1Settings::default().split, |s| s.split);
        let sigma = self.noise.map_or(0.0, |n| n.sigma);
        let rng = &mut self.rng;
        let mut fresh = || sigma * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
        let edit = tissue.resolve_four_fold(ff, split, &mut fresh).expect("a recorded 4-fold column resolves");
        self.follow_edit(tissue, &edit);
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
        let resolved = due.len() as u64;
        for ff in &due {
            self.resolve(tissue, ff);
        }
        // Merge junctions that are short and shrinking.
        fill_t1_lengths(tissue, s.threshold, &mut self.len);
        let mut candidates: Vec<Option<u32>> = self
            .len
            .iter()
            .zip(&self.prev_len)
            .enumerate()
            .filter(|(_, (&l, &p))| l < s.threshold && l < p)
            .map(|(j, _)| Some(j as u32))
            .collect();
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

/// `ℓ = (l_a + l_b)/2` of every junction.
pub fn junction_lengths(t: &Tissue) -> Vec<f64> {
    let mut out = Vec::new();
    fill_junction_lengths(t, &mut out);
    out
}

/// [`junction_lengths`] into a reused buffer.
fn fill_junction_lengths(t: &Tissue, out: &mut Vec<f64>) {
    out.clear();
    out.extend((0..t.n_junctions()).map(|j| junction_length(t, j)));
}

/// The lengths the T1 criterion compares, into a reused buffer: `ℓ = (l_a + l_b)/2` of every
/// junction that could be below `threshold`, and `+∞` for the others. A junction with
/// `l_a² > 4.0001 threshold²` (or the same for `l_b`) has `ℓ ≥ l_a/2 > threshold`, so it is no
/// candidate now, and as a previous length `+∞` and its true value give the same decision
/// (`ℓ < threshold ≤ ℓ_prev`): the merges are those of the exact lengths, without two square
/// roots per junction and step.
fn fill_t1_lengths(t: &Tissue, threshold: f64, out: &mut Vec<f64>) {
    let screen = 4.0001 * threshold * threshold;
    let cols = t.columns();
    out.clear();
    out.extend(t.topology().junctions.iter().map(|j| {
        let [a2, b2] = squared_edge_lengths(cols, j);
        if a2 > screen || b2 > screen {
            f64::INFINITY
        } else {
            0.5 * (a2.sqrt() + b2.sqrt())
        }
    }));
}

/// `ℓ = (l_a + l_b)/2` of junction `j`.
fn junction_length(t: &Tissue, j: usize) -> f64 {
    let [la, lb] = edge_lengths(t.columns(), &t.topology().junctions[j]);
    0.5 * (la + lb)
}

/// Squared apical and basal lengths of a junction.
#[inline]
fn squared_edge_lengths(cols: &[[f64; 4]], j: &crate::state::Junction) -> [f64; 2] {
    let (p, q) = (cols[j.cols[0] as usize], cols[j.cols[1] as usize]);
    let (ax, ay) = (q[0] + j.shift[0] - p[0], q[1] + j.shift[1] - p[1]);
    let (bx, by) = (q[2] + j.shift[0] - p[2], q[3] + j.shift[1] - p[3]);
    [ax * ax + ay * ay, bx * bx + by * by]
}

/// Apical and basal lengths of a junction.
#[inline]
fn edge_lengths(cols: &[[f64; 4]], j: &crate::state::Junction) -> [f64; 2] {
    squared_edge_lengths(cols, j).map(f64::sqrt)
}

/// Apical and basal edge lengths `[l_a, l_b]` of every junction, in junction order.
pub fn junction_edge_lengths(t: &Tissue) -> Vec<[f64; 2]> {
    t.topology().junctions.iter().map(|j| edge_lengths(t.columns(), j)).collect()
}

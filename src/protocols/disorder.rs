//! Initial tissues (docs/model.md §4): disorder from line-tension fluctuations with T1s.

use crate::dynamics::{
    euler, with_halvings, EulerSettings, LineTensionNoise, Observer, StabilityGuard, T1Settings, TissueDynamics,
    HALVINGS,
};
use crate::error::StateError;
use crate::observables::ShapeSummary;
use crate::state::{honeycomb, HoneycombSpec, Tissue};
use crate::terms::{LateralTension, LineTension, Model, VolumeElasticity};
use serde::{Deserialize, Serialize};

/// Disorder generation: from the regular honeycomb, lateral tension and volume elasticity
/// (`k_p = 0`), OU line tensions of strength σ, T1s on, Euler for `time`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DisorderSpec {
    /// Cells along x. Unit: count. Allowed: >= 3 (at most 2²⁰ cells in all).
    pub nx: usize,
    /// Rows along y. Unit: count. Allowed: even, >= 4.
    pub ny: usize,
    /// Height h0 of the generation (the paper generates at 1.5 and rescales with `rescale_h0`).
    /// Unit: length. Allowed: 10⁻³ to 10³.
    #[serde(default = "generation_h0")]
    pub h0: f64,
    /// Stationary σ of the line tensions: 0.35 disordered (ρ ≈ 0.54 on 1024 cells), 0.05 ordered.
    /// Unit: tension. Allowed: >= 0.
    #[serde(default = "paper_sigma")]
    pub sigma: f64,
    /// Correlation time τ_m of the tensions. Unit: time. Allowed: > 0.
    #[serde(default = "paper_tau")]
    pub tau: f64,
    /// Volume modulus k_V of the generation. Unit: energy. Allowed: > 0 and at most 10⁶.
    #[serde(default = "paper_kv")]
    pub kv: f64,
    /// Run time t_d. Unit: time. Allowed: as an Euler stage's `time`.
    #[serde(default = "paper_time")]
    pub time: f64,
    /// Euler step Δt. Unit: time. Allowed: > 0.
    #[serde(default = "paper_dt")]
    pub dt: f64,
    /// Seed of the noise (ChaCha8). Allowed: 0 to 2⁶⁴ − 1.
    #[serde(default)]
    pub seed: u64,
    /// T1 parameters (the paper's when absent).
    #[serde(default)]
    pub t1: T1Settings,
}

// The paper's generation (docs/model.md §4), each default's one home.
fn generation_h0() -> f64 {
    1.5
}
fn paper_sigma() -> f64 {
    0.35
}
fn paper_tau() -> f64 {
    1.0
}
fn paper_kv() -> f64 {
    crate::terms::PAPER_KV
}
fn paper_time() -> f64 {
    1000.0
}
fn paper_dt() -> f64 {
    1e-3
}

impl DisorderSpec {
    /// The paper's disordered tissue of `nx × ny` cells (σ = 0.35).
    pub fn paper(nx: usize, ny: usize, seed: u64) -> Self {
        Self {
            nx,
            ny,
            h0: generation_h0(),
            sigma: paper_sigma(),
            tau: paper_tau(),
            kv: paper_kv(),
            time: paper_time(),
            dt: paper_dt(),
            seed,
            t1: T1Settings::default(),
        }
    }

    /// Checks the ranges, naming the field.
    pub fn validate(&self) -> Result<(), StateError> {
        use StateError::OutOfRange;
        if !(self.sigma.is_finite() && self.sigma >= 0.0) {
            return Err(OutOfRange { field: "sigma", value: self.sigma, allowed: "a finite number >= 0" });
        }
        if !(self.tau.is_finite() && self.tau > 0.0) {
            return Err(OutOfRange { field: "tau", value: self.tau, allowed: "a finite number > 0" });
        }
        if !(self.kv.is_finite() && self.kv > 0.0 && self.kv <= crate::terms::MAX_MODULUS) {
            return Err(OutOfRange {
                field: "kv",
                value: self.kv,
                allowed: "a number > 0 (the volume term keeps cells from collapsing) and at most 1e6",
            });
        }
        self.t1.validate()?;
        HoneycombSpec::regular(self.nx, self.ny, self.h0).validate()?;
        EulerSettings { dt: self.dt, time: self.time, guard: StabilityGuard::default() }.validate()
    }
}

/// What a disorder run produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DisorderReport {
    /// T1 transitions during the run.
    pub t1_count: u64,
    /// 4-fold columns still pending at the end (resolved before the tissue is returned).
    pub resolved_at_end: usize,
    /// Shape summary of the final tissue (ρ, side histogram, …).
    pub shape: ShapeSummary,
    /// The Euler step the run completed with (`dt`, or a halving of it, see
    /// [`HALVINGS`]).
    #[serde(default)]
    pub dt: f64,
}

/// Runs the disorder protocol; if the Euler stability guard trips, it starts again at Δt/2, up to
/// [`HALVINGS`] times (the Δt used is in the report). Pending 4-fold columns at the end are resolved, so the returned
/// tissue has 3-fold columns only; its junction tensions are kept in the state. The returned
/// tissue is canonical ([`Tissue::canonicalize`]).
pub fn generate_disorder(spec: &DisorderSpec, observer: &mut dyn Observer) -> anyhow::Result<(Tissue, DisorderReport)> {
    spec.validate()?;
    let mut model =
        Model::new().with(LateralTension::default()).with(VolumeElasticity { kv: spec.kv, v0: 1.0 }).with(LineTension);
    let noise = (spec.sigma > 0.0).then_some(LineTensionNoise { sigma: spec.sigma, tau: spec.tau });
    // As scene stages do: restart from the start at Δt/2 (measured: σ = 0.2–0.4 on 1024 cells
    // tripped the step guard once at Δt = 10⁻³, max|F| = 213 at t = 288).
    let start = honeycomb(&HoneycombSpec::regular(spec.nx, spec.ny, spec.h0))?;
    let ((mut tissue, mut dynamics), dt) = with_halvings(spec.dt, HALVINGS, |dt| {
        let mut tissue = start.clone();
        let mut dynamics = TissueDynamics::new(Some(spec.t1), noise, spec.seed);
        dynamics.init(&mut tissue);
        let settings = EulerSettings { dt, time: spec.time, guard: StabilityGuard::default() };
        euler(&mut tissue, &mut model, &settings, &mut dynamics, observer)?;
        Ok((tissue, dynamics))
    })?;
    let resolved_at_end = dynamics.resolve_all(&mut tissue)?;
    // Handed on canonical: the same bits whether the next run continues in memory or reloads it.
    tissue.canonicalize();
    let report =
        DisorderReport { t1_count: dynamics.t1_count(), resolved_at_end, shape: ShapeSummary::of(&tissue), dt };
    Ok((tissue, report))
}

/// Rescales a tissue made at one height to `h0`: x and y by `sqrt(h_old / h0)` (docs/model.md §4:
/// `sqrt(1.5/h0)` from the generation height), which keeps every volume.
pub fn rescale_height(tissue: &mut Tissue, h0: f64) -> Result<(), StateError> {
    let f = (tissue.h0() / h0).sqrt();
    tissue.set_h0(h0)?;
    tissue.scale_in_plane(f, f);
    Ok(())
}

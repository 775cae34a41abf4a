//! The shape-relaxation sweeps shared by Fig. 1, 2 and S1–S5 (docs/model.md §5): one scene per target
//! shape index, built identically wherever a figure needs it, so that the run cache serves a run
//! to every figure that plots it (Fig. 2 and S5 reuse the Fig. 1 d sweep, Fig. 1 b, c and S2
//! its end states).
//!
//! What each preset runs (tissue, times, q_a0 grids) is data in [`super::presets`].
//!
//! Every relaxation is Euler at Δt = 10⁻³ with T1s on (restarted at Δt/2, up to
//! [`crate::dynamics::HALVINGS`] times, if the stability guard trips; a completed run is the same
//! whatever the allowance); k_p = 10, k_V = 100, h0 = 1.5 unless a sweep says otherwise. The
//! σ = 0.4, q_a0 = 3.5 run of Fig. S4 at `quick` needs five halvings: an apical edge closes
//! while its junction is too long to merge, and then chatters through zero length, where the
//! perimeter force flips; each flip raises the energy by about Δt·|F|² (|F| ≈ 7–37 there). That
//! is bounded, not an instability (the energy keeps falling between flips), but at
//! Δt ≥ 6.25·10⁻⁵ it exceeds the guard's allowance of 10⁻⁴ of the energy; the run completes at
//! Δt = 3.125·10⁻⁵.

//! What `quick` trades, as measured by the cost study ([`super::cost`], `figures/quick/cost.csv`
//! and `docs/cost-study.md`: four study scenes × 3 seeds, errors of ensemble means, ± the standard
//! error of the seed-paired differences):
//!
//! - relaxation t = 100 (paper 1000): |Δq_a| = 9·10⁻⁵, |Δq_b| = 2·10⁻⁵, Δρ = 0, |Δw/N| = 3·10⁻⁵
//!   against t = 1000, at 57 % of the wall time (disorder generation included);
//! - Δt = 10⁻³: a smaller Δt changes the T1 sequence (|Δq_a| = 1.8·10⁻³ at 10⁻⁴, about twice its
//!   noise) at 1.7 times the cost; Δt = 3·10⁻³ needs restarts in 8 of 12 runs;
//! - disorder t_d = 100 (paper 1000): the dominant error of the preset, |Δq_a| = 3.2·10⁻³ ±
//!   1.6·10⁻³, |Δq_b| = 5.9·10⁻³ ± 4.9·10⁻³, Δρ = 0.024 ± 0.027, |Δw/N| = 0.046 ± 0.023, for a
//!   10 times cheaper scene (2.4 s against 23.5 s for the paper protocol on the same 144 cells);
//! - 12 × 12 cells (paper 32 × 32): against 1024 cells at the quick protocol, |Δq_a| = 4.3·10⁻³ ±
//!   5.0·10⁻³, |Δq_b| = 5.0·10⁻³ ± 1.0·10⁻², |Δw/N| = 0.012 ± 0.056 at 1/7 of the time.

use super::Preset;
use crate::dynamics::T1Settings;
use crate::protocols::DisorderSpec;
use crate::scene::{AngleSpec, Integrator, ModelSpec, Scene, Stage, TissueSource};
use crate::state::{honeycomb, HoneycombSpec};
use crate::terms::{ApeParams, Model};
use anyhow::Result;

/// σ of the disordered initial tissue (ρ ≈ 0.54 on 1024 cells).
pub const SIGMA_DISORDERED: f64 = 0.35;
/// σ of the ordered initial tissue (too small for rearrangements).
pub const SIGMA_ORDERED: f64 = 0.05;

/// One shape-relaxation sweep over q_a0: everything but q_a0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeSweep {
    /// σ of the line-tension noise that made the initial tissue (docs/model.md §4).
    pub sigma: f64,
    /// Cell height (the initial tissue is made at 1.5 and rescaled, docs/model.md §4).
    pub h0: f64,
    /// Apical perimeter modulus.
    pub kp: f64,
    /// The auxiliary small-angle repulsion (on for disordered tissues in the paper, off for
    /// ordered ones and for Fig. S1 a).
    pub small_angle: bool,
    /// The matched 2D APE model instead of the 3D one (Fig. 1 h).
    pub ape_2d: bool,
    /// Seed of the initial tissue's disorder protocol and of the relaxation (the figures use 1;
    /// the seed ensembles, [`crate::studies::ENSEMBLE_SEEDS`], the next ones too).
    pub seed: u64,
}

impl ShapeSweep {
    /// The paper's disordered sweep (Fig. 1 d).
    pub const DISORDERED: Self = Self {
        sigma: SIGMA_DISORDERED,
        h0: 1.5,
        kp: crate::terms::PAPER_KP,
        small_angle: true,
        ape_2d: false,
        seed: 1,
    };
    /// The paper's ordered sweep (Fig. 1 e), without the angle term.
    pub const ORDERED: Self = Self { sigma: SIGMA_ORDERED, small_angle: false, ..Self::DISORDERED };
    /// The matched 2D APE model on the disordered tissue (Fig. 1 h), without the angle term.
    pub const APE_2D: Self = Self { ape_2d: true, small_angle: false, ..Self::DISORDERED };

    /// Whether the initial tissue is the ordered one.
    pub fn is_ordered(&self) -> bool {
        self.sigma < 0.1
    }

    /// The initial tissue's disorder protocol at a preset (generated at h0 = 1.5).
    pub fn disorder(&self, preset: Preset) -> DisorderSpec {
        let s = &preset.spec().shape;
        let n = s.cells_per_side;
        DisorderSpec { time: s.disorder_time, sigma: self.sigma, ..DisorderSpec::paper(n, n, self.seed) }
    }

    /// The scene at one q_a0.
    pub fn scene(&self, preset: Preset, qa0: f64) -> Scene {
        Scene {
            seed: self.seed,
            tissue: TissueSource::Disorder(self.disorder(preset)),
            rescale_h0: (self.h0 != 1.5).then_some(self.h0),
            model: ModelSpec {
                kp: self.kp,
                kv: crate::terms::PAPER_KV,
                qa0,
                small_angle: self.small_angle.then_some(AngleSpec { k_alpha: 1.0, alpha0: 0.05, min_edge: 0.01 }),
                ape_2d: self.ape_2d,
                qa0_cells: None,
                line_tension: false,
                terms: Default::default(),
            },
            stages: vec![Stage {
                integrator: Integrator::Euler { dt: 1e-3, time: relaxation_time(preset) },
                t1: Some(T1Settings::default()),
                noise: None,
                resolve_four_fold: false,
                halvings: crate::dynamics::HALVINGS,
                allow_unconverged: false,
            }],
            protocol: None,
        }
    }

    /// The scenes over a grid, in grid order.
    pub fn scenes(&self, preset: Preset, grid: &[f64]) -> Vec<Scene> {
        grid.iter().map(|&q| self.scene(preset, q)).collect()
    }

    /// Its runs at the q_a0 values `qa0s`, each a part of its own labelled [`at_label`].
    pub fn parts_at(&self, preset: Preset, qa0s: &[f64]) -> super::Parts {
        qa0s.iter().fold(super::Parts::new(), |parts, &q| parts.part(at_label(q), vec![self.scene(preset, q)]))
    }
}

pub use super::presets::CONVERGED_RELAXATION_TIME;

/// Relaxation time per preset ([`super::presets::ShapePreset::relaxation_time`]).
pub fn relaxation_time(preset: Preset) -> f64 {
    preset.spec().shape.relaxation_time
}

/// The q_a0 grid of the shape sweeps (docs/model.md §6; [`super::presets::ShapePreset::grid`]).
pub fn grid(preset: Preset) -> Vec<f64> {
    preset.spec().shape.grid.values()
}

/// The coarser grid of the many-sweep figures (S3, S4; [`super::presets::ShapePreset::coarse_grid`]).
pub fn coarse_grid(preset: Preset) -> Vec<f64> {
    preset.spec().shape.coarse_grid.values()
}

/// The label of a sweep's run at `qa0` among the parts of [`ShapeSweep::parts_at`].
pub fn at_label(qa0: f64) -> String {
    format!("q_a0 = {qa0}")
}

/// The 2D APE energy per cell (constant C included) of the ordered tissue: the regular
/// hexagonal lattice while its perimeter exceeds the target, else the lower bound C.
pub fn ordered_ape_energy_per_cell(model: &crate::scene::ModelSpec, nx: usize, ny: usize, h0: f64) -> Result<f64> {
    let p = model.params();
    let ape = ApeParams::matched(&p, h0);
    let tissue = honeycomb(&HoneycombSpec { nx, ny, h0, jitter: 0.0, seed: 0 })?;
    let n = tissue.n_cells() as f64;
    let c = ApeParams::constant(&p, h0, tissue.n_cells()) / n;
    let p_hex = (8.0 * 3f64.sqrt() / h0).sqrt();
    Ok(if ape.p0 <= p_hex { Model::ape_2d(&ape).evaluation(&tissue).reported / n + c } else { c })
}

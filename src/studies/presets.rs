//! What each preset means, as data: one [`PresetSpec`] per [`Preset`] holds the tissues, times,
//! integrators, q_a0 grids and samples of the shape sweeps, the mechanics sweeps and the
//! rigidity study. The studies read their settings from here, and the preset tables of
//! `docs/figures.md` are produced from it ([`shape_table`], [`mechanics_table`]; a test checks
//! that the documented tables are these).

use super::Preset;
use crate::scene::Integrator;

/// A q_a0 grid: evenly spaced values and extra ones, each rounded to 0.01 (so that scene keys
/// do not depend on how the values were accumulated), sorted, without repeats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grid {
    /// `from + step · k` for k = 0, …, `last`, then `extra`.
    Steps {
        /// The first value.
        from: f64,
        /// The spacing.
        step: f64,
        /// The last k.
        last: u32,
        /// Values added to the steps.
        extra: &'static [f64],
    },
    /// These values.
    List(&'static [f64]),
}

impl Grid {
    /// The grid's values, rounded to 0.01, ascending, without repeats.
    pub fn values(&self) -> Vec<f64> {
        let mut q: Vec<f64> = match *self {
            Grid::Steps { from, step, last, extra } => {
                (0..=last).map(|k| from + step * k as f64).chain(extra.iter().copied()).collect()
            }
            Grid::List(values) => values.to_vec(),
        };
        q = q.into_iter().map(hundredths).collect();
        q.sort_by(f64::total_cmp);
        q.dedup();
        q
    }

    /// The grid in words: `1.5–4.0 step 0.25, 3.72, 3.81, 3.95 (14)`.
    pub fn describe(&self) -> String {
        let n = self.values().len();
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
        match *self {
            Grid::Steps { from, step, last, extra } => {
                let to = hundredths(from + step * last as f64);
                let extra = if extra.is_empty() { String::new() } else { format!(", {}", list(extra)) };
                format!("{from:?}–{to:?} step {step}{extra} ({n})")
            }
            Grid::List(values) => format!("{} ({n})", list(values)),
        }
    }
}

/// `x` rounded to 0.01, as every grid value is.
fn hundredths(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// The shape sweeps of a preset (Fig. 1 b–i, 2, S1–S5; `studies::sweep`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapePreset {
    /// Cells per side of the disordered initial tissue (`n × n` cells).
    pub cells_per_side: usize,
    /// Duration `t_d` of the disorder protocol that makes the initial tissue.
    pub disorder_time: f64,
    /// Duration of the relaxation at each q_a0 (Euler, Δt = 10⁻³, with T1s).
    pub relaxation_time: f64,
    /// The q_a0 grid of the shape figures.
    pub grid: Grid,
    /// The coarser q_a0 grid of the many-sweep figures (S3, S4).
    pub coarse_grid: Grid,
    /// `(ρ, σ)` of Fig. S4's three initial tissues: the fraction ρ of non-hexagonal cells the
    /// paper names and the line-tension noise σ calibrated to give it at this preset's tissue
    /// (the calibration is in `figures/figs4.rs`).
    pub disorder_levels: [(f64, f64); 3],
}

/// The mechanics sweeps of a preset (Fig. 3, S6–S10; `studies::mech`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MechanicsPreset {
    /// Duration `t_d` of the disorder protocol that makes the initial tissue.
    pub disorder_time: f64,
    /// Δt of the preparation's T1 stage.
    pub t1_dt: f64,
    /// Duration of the preparation's T1 stage.
    pub t1_time: f64,
    /// Every fixed-topology relaxation of the 3D model (preparation, strained states, T1
    /// states).
    pub relaxation: Integrator,
    /// The same for the matched 2D APE model.
    pub relaxation_2d: Integrator,
    /// Junctions sampled by the T1-barrier protocol.
    pub junctions: usize,
    /// Strains ξ of the pure-shear protocol, evenly spaced over 0.97–1.03.
    pub strains: usize,
    /// The q_a0 grid of the mechanics figures.
    pub grid: Grid,
}

/// The rigidity study of a preset (the extension figures; `studies::rigidity`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidityPreset {
    /// Cells per side of the 2D tissues of the finite-size scaling.
    pub sides: &'static [usize],
    /// Disorder seeds of the 2D tissues, per size.
    pub seeds: &'static [u64],
    /// Disorder seeds of the 3D tissues.
    pub seeds_3d: &'static [u64],
    /// q_a0 of the 3D linear response.
    pub grid_3d: &'static [f64],
    /// Width in q_a0 at which a 2D tissue's bisection stops.
    pub tolerance: f64,
    /// q_a0 beyond the mechanics grid at which the barrier study goes on.
    pub barrier_extension: &'static [f64],
}

/// What a preset means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PresetSpec {
    /// The preset.
    pub preset: Preset,
    /// What it is for, in words.
    pub purpose: &'static str,
    /// Its shape sweeps.
    pub shape: ShapePreset,
    /// Its mechanics sweeps.
    pub mechanics: MechanicsPreset,
    /// Its rigidity study.
    pub rigidity: RigidityPreset,
}

/// The `converged` preset's relaxation time with T1s, measured at the paper's size with
/// `examples/relaxation_convergence.rs` on the 1024-cell tissue (t_d = 1000): against t = 1000,
/// mean q_a and q_b are within 1.0·10⁻³ at t = 100 for q_a0 = 3.0, 3.6, 3.81, 3.95
/// (within 10⁻⁷ below 3.7), a fifth or less of the seed-to-seed difference of 5·10⁻³–1.5·10⁻²
/// between two 1024-cell tissues; t = 300 is within 10⁻⁵.
pub const CONVERGED_RELAXATION_TIME: f64 = 100.0;

/// FIRE to max|F| ≤ 10⁻⁶ with closing edges held: the relaxation of the 3D mechanics tissues at
/// `quick` and `converged`. Measured by the mechanics cost study (`studies::cost_mechanics`, on
/// the reference tissue at q_a0 = 3.6 and 3.95, `docs/cost-study.md`): errors ΔG = 0.018 w0,
/// ΔG_p = 0.025 w0, ΔG_v = 0.006 w0, Δ mean δw = 10⁻¹⁰ w0 against FIRE 10⁻¹⁰ (the G errors are
/// another held-edge set at some strains, the same at 10⁻⁸), at the cost of Euler t = 10, whose
/// errors are 0.87, 0.06, 0.012 and 2·10⁻³ w0; the paper's Euler t = 1000 is off by 0.06, 0.03,
/// 0.005 and 9·10⁻⁶ w0 at 6 times the cost.
pub const FIRE_RELAXATION: Integrator = Integrator::Fire { ftol: 1e-6, max_steps: 1_000_000, allow_unconverged: false };

/// FIRE to max|F| ≤ 10⁻⁶ for at most 2·10⁵ steps per round, ending unconverged if it must: the
/// `quick` and `converged` relaxation of the matched 2D APE model. Above its transition the 2D
/// tissue is floppy (zero energy with zero modes, where FIRE converges slowly): its T1-barrier
/// states at 3.95 reach 2.4·10⁻⁵ after 10⁶ steps. The force reached is in every relaxation's
/// report.
pub const FIRE_RELAXATION_2D: Integrator = Integrator::Fire { ftol: 1e-6, max_steps: 200_000, allow_unconverged: true };

/// The paper's fixed-topology relaxation, Euler Δt = 10⁻⁴ for t = 1000.
const PAPER_RELAXATION: Integrator = Integrator::Euler { dt: 1e-4, time: 1000.0 };

/// The seconds-long relaxation of `smoke`.
const SMOKE_RELAXATION: Integrator = Integrator::Euler { dt: 1e-3, time: 2.0 };

/// The extra q_a0 of every shape grid: the regular hexagon's 3.72, the 2D transition's 3.81 and
/// the paper's 3.95.
const SHAPE_EXTRA: &[f64] = &[3.72, 3.81, 3.95];

/// The paper's shape grid, 1.5–4.0 step 0.1 and [`SHAPE_EXTRA`].
const PAPER_SHAPE_GRID: Grid = Grid::Steps { from: 1.5, step: 0.1, last: 25, extra: SHAPE_EXTRA };

/// Fig. S4's `(ρ, σ)` on the 144-cell, t = 100 tissue (`quick`, `smoke`).
const SMALL_TISSUE_LEVELS: [(f64, f64); 3] = [(0.35, 0.19), (0.46, 0.25), (0.58, 0.4)];

/// Fig. S4's `(ρ, σ)` on the paper's tissue, calibrated on it (1024 cells, t = 1000, seed 1;
/// `src/figures/figs4.rs` gives the measurements).
const PAPER_LEVELS: [(f64, f64); 3] = [(0.35, 0.19), (0.46, 0.27), (0.58, 0.4)];

/// The paper's mechanics grid, 3.0–4.0 step 0.1 and 3.95.
const PAPER_MECHANICS_GRID: Grid = Grid::Steps { from: 3.0, step: 0.1, last: 10, extra: &[3.95] };

/// The rigidity study at the paper's scale.
const PAPER_RIGIDITY: RigidityPreset = RigidityPreset {
    sides: &[12, 24, 32],
    seeds: &[1, 2, 3, 4, 5, 6, 7, 8, 9, 10],
    seeds_3d: &[1, 2, 3],
    grid_3d: &[3.9, 3.95, 4.0, 4.1, 4.2, 4.3, 4.4, 4.5],
    tolerance: 0.005,
    barrier_extension: &[4.1, 4.2, 4.3, 4.4, 4.5, 4.6],
};

/// `smoke`.
pub const SMOKE: PresetSpec = PresetSpec {
    preset: Preset::Smoke,
    purpose: "seconds; the golden snapshots",
    shape: ShapePreset {
        cells_per_side: 12,
        disorder_time: 10.0,
        relaxation_time: 5.0,
        grid: Grid::Steps { from: 3.0, step: 0.5, last: 1, extra: SHAPE_EXTRA },
        coarse_grid: Grid::List(&[3.0, 3.81, 3.95]),
        disorder_levels: SMALL_TISSUE_LEVELS,
    },
    mechanics: MechanicsPreset {
        disorder_time: 10.0,
        t1_dt: 1e-3,
        t1_time: 5.0,
        relaxation: SMOKE_RELAXATION,
        relaxation_2d: SMOKE_RELAXATION,
        junctions: 4,
        strains: 5,
        grid: Grid::List(&[3.6, 3.95]),
    },
    rigidity: RigidityPreset {
        sides: &[6],
        seeds: &[1, 2],
        seeds_3d: &[1],
        grid_3d: &[3.95, 4.3],
        tolerance: 0.04,
        barrier_extension: &[4.3],
    },
};

/// `quick`.
pub const QUICK: PresetSpec = PresetSpec {
    preset: Preset::Quick,
    purpose: "minutes on a laptop; the default",
    shape: ShapePreset {
        cells_per_side: 12,
        disorder_time: 100.0,
        relaxation_time: 100.0,
        grid: Grid::Steps { from: 1.5, step: 0.25, last: 10, extra: SHAPE_EXTRA },
        coarse_grid: Grid::Steps { from: 1.5, step: 0.5, last: 5, extra: SHAPE_EXTRA },
        disorder_levels: SMALL_TISSUE_LEVELS,
    },
    mechanics: MechanicsPreset {
        disorder_time: 100.0,
        t1_dt: 1e-3,
        t1_time: 100.0,
        relaxation: FIRE_RELAXATION,
        relaxation_2d: FIRE_RELAXATION_2D,
        junctions: 8,
        strains: 13,
        grid: Grid::List(&[3.0, 3.4, 3.6, 3.8, 3.95, 4.0]),
    },
    rigidity: RigidityPreset {
        sides: &[12, 24],
        seeds: &[1, 2, 3],
        seeds_3d: &[1, 2, 3],
        grid_3d: &[3.9, 3.95, 4.0, 4.2, 4.5],
        tolerance: 0.005,
        barrier_extension: &[4.2, 4.4, 4.6],
    },
};

/// `converged`.
pub const CONVERGED: PresetSpec = PresetSpec {
    preset: Preset::Converged,
    purpose: "the paper's scale relaxed to measured convergence: the committed figures",
    shape: ShapePreset {
        cells_per_side: 32,
        disorder_time: 1000.0,
        relaxation_time: CONVERGED_RELAXATION_TIME,
        grid: PAPER_SHAPE_GRID,
        coarse_grid: PAPER_SHAPE_GRID,
        disorder_levels: PAPER_LEVELS,
    },
    mechanics: MechanicsPreset {
        disorder_time: 1000.0,
        t1_dt: 1e-3,
        t1_time: CONVERGED_RELAXATION_TIME,
        relaxation: FIRE_RELAXATION,
        relaxation_2d: FIRE_RELAXATION_2D,
        junctions: 44,
        strains: 13,
        grid: PAPER_MECHANICS_GRID,
    },
    rigidity: PAPER_RIGIDITY,
};

/// `paper`.
pub const PAPER: PresetSpec = PresetSpec {
    preset: Preset::Paper,
    purpose: "the paper's protocol verbatim, for a cluster",
    shape: ShapePreset {
        cells_per_side: 32,
        disorder_time: 1000.0,
        relaxation_time: 1000.0,
        grid: PAPER_SHAPE_GRID,
        coarse_grid: PAPER_SHAPE_GRID,
        disorder_levels: PAPER_LEVELS,
    },
    mechanics: MechanicsPreset {
        disorder_time: 1000.0,
        t1_dt: 1e-4,
        t1_time: 1000.0,
        relaxation: PAPER_RELAXATION,
        relaxation_2d: PAPER_RELAXATION,
        junctions: 44,
        strains: 13,
        grid: PAPER_MECHANICS_GRID,
    },
    rigidity: PAPER_RIGIDITY,
};

/// Every preset, from the cheapest.
pub const PRESETS: [&PresetSpec; 4] = [&SMOKE, &QUICK, &CONVERGED, &PAPER];

impl Preset {
    /// What the preset means.
    pub fn spec(self) -> &'static PresetSpec {
        match self {
            Preset::Smoke => &SMOKE,
            Preset::Quick => &QUICK,
            Preset::Converged => &CONVERGED,
            Preset::Paper => &PAPER,
        }
    }
}

/// An integrator in words: `Euler Δt = 0.001, t = 100`, `FIRE to max|F| ≤ 1e-6`.
fn integrator_words(i: &Integrator) -> String {
    match *i {
        Integrator::Euler { dt, time } => format!("Euler Δt = {dt:e}, t = {time}"),
        Integrator::Fire { ftol, max_steps, allow_unconverged } => {
            let budget = if allow_unconverged {
                format!(" (at most {max_steps:e} steps per round, may end above it)")
            } else {
                String::new()
            };
            format!("FIRE to max\\|F\\| ≤ {ftol:e}{budget}")
        }
    }
}

/// The Markdown table of the presets' shape sweeps (in `docs/figures.md`).
pub fn shape_table() -> String {
    let mut out = String::from(
        "| preset | tissue | disorder t | relaxation t | q_a0 grid | S3, S4 grid | S4: σ for ρ = 0.35, 0.46, 0.58 |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for p in PRESETS.iter().rev() {
        let s = &p.shape;
        out.push_str(&format!(
            "| `{}` | {n} × {n} | {} | {} | {} | {} | {} |\n",
            p.preset.name(),
            s.disorder_time,
            s.relaxation_time,
            s.grid.describe(),
            s.coarse_grid.describe(),
            s.disorder_levels.map(|(_, sigma)| sigma.to_string()).join(", "),
            n = s.cells_per_side,
        ));
    }
    out
}

/// The Markdown table of the presets' mechanics sweeps (in `docs/figures.md`).
pub fn mechanics_table() -> String {
    let mut out = String::from(
        "| preset | disorder t | T1 stage | fixed-topology relaxations, 3D | 2D | junctions | strains | q_a0 grid |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for p in PRESETS.iter().rev() {
        let m = &p.mechanics;
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            p.preset.name(),
            m.disorder_time,
            integrator_words(&Integrator::Euler { dt: m.t1_dt, time: m.t1_time }),
            integrator_words(&m.relaxation),
            if m.relaxation_2d == m.relaxation { "as 3D".to_string() } else { integrator_words(&m.relaxation_2d) },
            m.junctions,
            m.strains,
            m.grid.describe(),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grids are the values the studies ran with before they were data (a scene key holds
    /// every q_a0 bit for bit).
    #[test]
    fn grids_give_the_values_written_out() {
        assert_eq!(SMOKE.shape.grid.values(), vec![3.0, 3.5, 3.72, 3.81, 3.95]);
        assert_eq!(QUICK.shape.coarse_grid.values(), vec![1.5, 2.0, 2.5, 3.0, 3.5, 3.72, 3.81, 3.95, 4.0]);
        let paper = PAPER.shape.grid.values();
        assert_eq!((paper.len(), paper[1], paper[25], paper[28]), (29, 1.6, 3.81, 4.0));
        assert_eq!(PAPER.mechanics.grid.values(), vec![3.0, 3.1, 3.2, 3.3, 3.4, 3.5, 3.6, 3.7, 3.8, 3.9, 3.95, 4.0]);
        assert_eq!(QUICK.shape.grid.describe(), "1.5–4.0 step 0.25, 3.72, 3.81, 3.95 (14)");
        for p in PRESETS {
            assert_eq!(p.preset.spec(), p);
            assert_eq!(p.shape.disorder_levels.map(|l| l.0), [0.35, 0.46, 0.58], "the paper's ρ");
        }
    }
}

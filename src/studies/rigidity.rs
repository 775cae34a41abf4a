//! Extension studies of the paper's central contrast, measured as the field measures rigidity
//! (docs/model.md §9; not panels of the paper): the linear-response shear modulus and the zero
//! modes of relaxed states ([`crate::protocols::linear_response`]).
//!
//! - **The 2D transition as the tissue grows**: the matched 2D APE model on disordered
//!   tissues of N = 144, 576, 1024 cells (each prepared as the mechanics tissue: line-tension
//!   noise σ = 0.3 for t_d, then the mechanics preparation at q_a0), its rigidity transition
//!   located per tissue by bisection in q_a0, reported in the 2D model's own target shape index
//!   `s0 = q_a0 − h0^{3/2}/(4 k_p)` ([`s0_offset`]), once on G (solid while
//!   `G/(N w0) >` [`G_CELL_THRESHOLD`]) and once on the zero modes (solid while the Hessian has
//!   no eigenvalue below the zero-mode threshold but the two translations). Next to the
//!   transition the two differ: the soft end of the spectrum reaches down to zero there before G
//!   vanishes, and the relaxation slows (rounds of FIRE and Newton, reported with each state).
//! - **3D solidity as the tissue grows**: the 3D model's G per cell and its held edges at
//!   q_a0 = 3.9 … 4.5 on the same tissues, beside the 2D model's.
//! - **The 2D barriers explained**: the T1 barriers of both models on the mechanics tissue over
//!   the mechanics grid extended to q_a0 = 4.6, each junction classed by the polygon its two
//!   cells become at the 4-fold column ([`formed_polygon`]).
//!
//! | preset | sizes (cells) | tissues for the transition | tissues for 3D | 3D grid | bracket, tolerance |
//! | --- | --- | --- | --- | --- | --- |
//! | `converged`, `paper` | 144, 576, 1024 | 10 each | 3 each | 3.9, 3.95, 4.0, 4.1 … 4.5 | q_a0 ∈ [3.75, 4.07], ±0.005 |
//! | `quick` | 144, 576 | 3 each | 3 each | 3.9, 3.95, 4.0, 4.2, 4.5 | as `converged` |
//! | `smoke` | 36 | 2 | 1 | 3.95, 4.3 | q_a0 ∈ [3.75, 4.07], ±0.04 |
//!
//! The bisection's bracket is in q_a0 so that every evaluated q_a0 lies on a 0.01 grid (the two
//! criteria and all tissues share runs through the cache); in s0 it is [3.704, 4.024] at
//! h0 = 1.5, k_p = 10. The bisection is *adaptive*: which q_a0 it evaluates next depends on the
//! results so far, so the runs are listed round by round ([`RigidityStudy::next_runs`]).

use super::mech::{barrier_of, grid, response_of, MechanicsSweep};
use super::Preset;
use crate::protocols::linear_response::LinearResponseResult;
use crate::scene::{RunResult, Scene};
use anyhow::{Context, Result};
use serde::Serialize;

/// `h0^{3/2}/(4 k_p)`: the matched 2D model's target shape index is `s0 = q_a0 −` this
/// (docs/model.md §2: `p0' √a0 = (q_a0/√h0 − h0/(4k_p))/√h0`).
pub fn s0_offset(h0: f64, kp: f64) -> f64 {
    h0.powf(1.5) / (4.0 * kp)
}

/// s0 at q_a0 for the mechanics tissues (h0 = 1.5, k_p = 10).
pub fn s0_of(qa0: f64) -> f64 {
    qa0 - s0_offset(MechanicsSweep::APE_2D.h0, 10.0)
}

/// `G/(N w0)` above which a 2D state counts as solid on the modulus criterion. Measured on the
/// `quick` study's 144- and 576-cell tissues (`figures/quick/ext_transition_2d_points.csv`): the
/// relaxed solid states next to the transition have 8.7·10⁻³ or more per cell and no zero mode,
/// the floppy ones 5.7·10⁻⁸ or less with hundreds of zero modes, so any threshold between
/// classifies them alike, as the zero-mode criterion does; 10⁻⁴ is two decades below the one and
/// three above the other.
pub const G_CELL_THRESHOLD: f64 = 1e-4;

/// The smallest shape index a polygon of `n` sides can have: the regular one's,
/// `√(4 n tan(π/n))` (triangle 4.559, square 4.000, pentagon 3.812, hexagon 3.722).
pub fn regular_shape_index(n: usize) -> f64 {
    let n = n as f64;
    (4.0 * n * (std::f64::consts::PI / n).tan()).sqrt()
}

/// Sides of the smaller polygon that junction `j`'s two cells become when it contracts to a
/// 4-fold column (each loses the junction's edge): `min(n₀, n₁) − 1`.
pub fn formed_polygon(tissue: &crate::state::Tissue, j: usize) -> usize {
    let cells = tissue.topology().junctions[j].cells;
    let n = |c: u32| tissue.cells()[c as usize].len();
    n(cells[0]).min(n(cells[1])) - 1
}

/// The sizes, tissues and grids of the studies at a preset (the module table).
#[derive(Clone, Debug, PartialEq)]
pub struct RigidityStudy {
    /// The preset.
    pub preset: Preset,
    /// Cells along each side of the tissues.
    pub sides: Vec<usize>,
    /// Seeds of the tissues the 2D transition is located on, per size.
    pub seeds: Vec<u64>,
    /// Seeds of the tissues of the 3D solidity study, per size.
    pub seeds_3d: Vec<u64>,
    /// q_a0 of the 3D solidity study.
    pub grid_3d: Vec<f64>,
    /// The bisection's bracket in q_a0: solid below, floppy above.
    pub bracket: (f64, f64),
    /// The bisection stops when the bracket is at most twice this wide.
    pub tolerance: f64,
}

/// What decides "solid" in a bisection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// `G/(N w0) >` [`G_CELL_THRESHOLD`].
    Modulus,
    /// No zero mode of the Hessian beyond the two translations (at the default threshold).
    ZeroModes,
}

impl Criterion {
    /// Both criteria.
    pub const ALL: [Criterion; 2] = [Criterion::Modulus, Criterion::ZeroModes];

    /// Its name in tables (`modulus`, `zero_modes`).
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Modulus => "modulus",
            Criterion::ZeroModes => "zero_modes",
        }
    }

    /// Whether the state counts as solid: a minimum the relaxation reached (max|F| ≤
    /// [`RELAXED_FORCE`], no eigenvalue below −threshold) that is rigid on the criterion: on the
    /// modulus, `G/(N w0) >` [`G_CELL_THRESHOLD`]; on the zero modes, no eigenvalue of K below the
    /// threshold but the two translations. A state still going downhill after every round of
    /// FIRE and Newton (next to the transition, where the energy creeps down a landscape of soft
    /// modes) has no rigid minimum to measure and counts as floppy on both.
    pub fn solid(self, p: &Point) -> bool {
        p.relaxed()
            && p.negative == 0
            && match self {
                Criterion::Modulus => p.g_per_cell > G_CELL_THRESHOLD,
                Criterion::ZeroModes => p.floppy_modes == 0,
            }
    }
}

/// The force at or below which a state counts as relaxed to its minimum ([`Criterion::solid`]):
/// the Newton polish reaches 10⁻¹¹ wherever it converges; states it leaves above 10⁻⁸ are still
/// going downhill.
pub const RELAXED_FORCE: f64 = 1e-8;

/// One linear-response state of a study, reduced to what the tables show.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Point {
    /// q_a0 of the run.
    pub qa0: f64,
    /// s0 of the 2D model at that q_a0.
    pub s0: f64,
    /// Cells.
    pub cells: usize,
    /// `G/w0`, the whole tissue.
    pub g: f64,
    /// `G/(N w0)`.
    pub g_per_cell: f64,
    /// Zero modes beyond the translations.
    pub floppy_modes: usize,
    /// Modes below −threshold (0 at a minimum).
    pub negative: usize,
    /// Reduced degrees of freedom.
    pub dof: usize,
    /// Held edges' independent constraints.
    pub constraints: usize,
    /// Junctions held on both sides.
    pub collapsed: usize,
    /// Largest force left after the Newton polish.
    pub residual_force: f64,
    /// The reported energy per cell of the relaxed state (the 2D model's without its constant C:
    /// zero where every cell reaches its target perimeter and area).
    pub energy_per_cell: f64,
    /// Rounds of FIRE and Newton the relaxation took.
    pub rounds: usize,
}

impl Point {
    /// Whether the relaxation reached a minimum (max|F| ≤ [`RELAXED_FORCE`]).
    pub fn relaxed(&self) -> bool {
        self.residual_force <= RELAXED_FORCE
    }

    /// The point of a linear-response result at `qa0` and height `h0`.
    pub fn of(qa0: f64, h0: f64, r: &LinearResponseResult) -> Self {
        let w0 = crate::units::w0(h0);
        let lr = &r.response;
        let z = lr.zero_modes.as_ref();
        Self {
            qa0,
            s0: s0_of(qa0),
            cells: r.cells,
            g: lr.g / w0,
            g_per_cell: lr.g / (w0 * r.cells as f64),
            floppy_modes: z.map_or(0, |z| z.floppy()),
            negative: z.map_or(0, |z| z.negative),
            dof: lr.dof,
            constraints: lr.held.constraints,
            collapsed: lr.held.collapsed,
            residual_force: lr.residual_force,
            energy_per_cell: r.reference.iter().sum::<f64>() / r.cells as f64,
            rounds: r.newton.rounds,
        }
    }
}

/// One tissue's bisection: every state it evaluated (in order) and the bracket it ended with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Transition {
    /// Cells along a side.
    pub side: usize,
    /// Seed of the tissue.
    pub seed: u64,
    /// The criterion.
    pub criterion: Criterion,
    /// The largest q_a0 found solid (`None`: the bracket's lower end is already floppy).
    pub solid: Option<f64>,
    /// The smallest q_a0 found floppy (`None`: the upper end is still solid).
    pub floppy: Option<f64>,
    /// The states evaluated, in order.
    pub evaluated: Vec<Point>,
}

impl Transition {
    /// The transition in s0: the final bracket's midpoint, if the bracket held it.
    pub fn s0_star(&self) -> Option<f64> {
        Some(s0_of(0.5 * (self.solid? + self.floppy?)))
    }

    /// Half the final bracket's width.
    pub fn half_width(&self) -> Option<f64> {
        Some(0.5 * (self.floppy? - self.solid?))
    }
}

/// What a finished bisection found: every state it evaluated (in order) and its final bracket.
#[derive(Clone, Debug, PartialEq)]
pub struct Bracket {
    /// The states evaluated, in order.
    pub evaluated: Vec<Point>,
    /// The largest q_a0 found solid (`None`: the bracket's lower end is already floppy).
    pub solid: Option<f64>,
    /// The smallest q_a0 found floppy (`None`: the upper end is still solid).
    pub floppy: Option<f64>,
}

/// A bisection's state: finished, or waiting for the states at some q_a0.
#[derive(Clone, Debug, PartialEq)]
pub enum Progress {
    /// Finished.
    Done(Bracket),
    /// The q_a0 whose states it needs next.
    Needs(Vec<f64>),
}

/// One bisection on a 0.01 grid in q_a0 (see the module docs), replayed on the states `point`
/// knows (`None`: not run yet): both ends of `bracket` first, then midpoints until the bracket is
/// at most `2 tolerance` wide. A lower end already floppy, or an upper end still solid, ends it
/// with that side of the bracket open.
pub fn bisect(
    bracket: (f64, f64),
    tolerance: f64,
    criterion: Criterion,
    point: &dyn Fn(f64) -> Result<Option<Point>>,
) -> Result<Progress> {
    let (lo, hi) = bracket;
    let (Some(p_lo), Some(p_hi)) = (point(lo)?, point(hi)?) else {
        return Ok(Progress::Needs(vec![lo, hi]));
    };
    let (solid_lo, solid_hi) = (criterion.solid(&p_lo), criterion.solid(&p_hi));
    let mut evaluated = vec![p_lo, p_hi];
    if !solid_lo {
        return Ok(Progress::Done(Bracket { evaluated, solid: None, floppy: Some(lo) }));
    }
    if solid_hi {
        return Ok(Progress::Done(Bracket { evaluated, solid: Some(hi), floppy: None }));
    }
    let (mut solid, mut floppy) = (lo, hi);
    while floppy - solid > 2.0 * tolerance + 1e-9 {
        let mid = round4(0.5 * (solid + floppy));
        let Some(p) = point(mid)? else { return Ok(Progress::Needs(vec![mid])) };
        if criterion.solid(&p) {
            solid = mid;
        } else {
            floppy = mid;
        }
        evaluated.push(p);
    }
    Ok(Progress::Done(Bracket { evaluated, solid: Some(solid), floppy: Some(floppy) }))
}

/// One tissue's bisection: finished, or waiting for runs at some q_a0.
enum TissueProgress {
    Done(Transition),
    Needs(Vec<f64>),
}

/// q_a0 rounded to 10⁻⁴ (scenes reproducible by hand).
fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

impl RigidityStudy {
    /// The study at a preset.
    pub fn of(preset: Preset) -> Self {
        let r = &preset.spec().rigidity;
        Self {
            preset,
            sides: r.sides.to_vec(),
            seeds: r.seeds.to_vec(),
            seeds_3d: r.seeds_3d.to_vec(),
            grid_3d: r.grid_3d.to_vec(),
            bracket: (3.75, 4.07),
            tolerance: r.tolerance,
        }
    }

    /// The 2D model's linear-response scene on tissue (`side`, `seed`) at q_a0.
    pub fn response_2d(&self, side: usize, seed: u64, qa0: f64) -> Scene {
        let s = MechanicsSweep { side, ..MechanicsSweep::APE_2D };
        s.response_with(&s.seeded(self.preset, seed), qa0)
    }

    /// The 3D model's linear-response scene on tissue (`side`, `seed`) at q_a0.
    pub fn response_3d(&self, side: usize, seed: u64, qa0: f64) -> Scene {
        let s = MechanicsSweep { side, ..MechanicsSweep::DISORDERED };
        s.response_with(&s.seeded(self.preset, seed), qa0)
    }

    /// The runs the transition study needs before any result: both ends of every tissue's bracket.
    pub fn transition_scenes(&self) -> Vec<Scene> {
        let mut out = Vec::new();
        for &side in &self.sides {
            for &seed in &self.seeds {
                out.push(self.response_2d(side, seed, self.bracket.0));
                out.push(self.response_2d(side, seed, self.bracket.1));
            }
        }
        out
    }

    /// For cost estimates: one representative scene (the bracket's middle) per midpoint each
    /// tissue's bisections evaluate, the two criteria sharing their runs (as they do wherever
    /// they agree).
    pub fn expected_midpoints(&self) -> Vec<Scene> {
        let mid = 0.5 * (self.bracket.0 + self.bracket.1);
        let mut out = Vec::new();
        for &side in &self.sides {
            for &seed in &self.seeds {
                out.extend(std::iter::repeat_n(self.response_2d(side, seed, mid), self.midpoints()));
            }
        }
        out
    }

    /// Midpoints every bisection evaluates after its two ends.
    pub fn midpoints(&self) -> usize {
        let mut width = self.bracket.1 - self.bracket.0;
        let mut k = 0;
        while width > 2.0 * self.tolerance + 1e-9 {
            width *= 0.5;
            k += 1;
        }
        k
    }

    /// One tissue's bisection, replayed on the results `lookup` has (see [`bisect`]).
    fn bisect_tissue(
        &self,
        side: usize,
        seed: u64,
        criterion: Criterion,
        lookup: &dyn Fn(&Scene) -> Option<RunResult>,
    ) -> Result<TissueProgress> {
        let h0 = MechanicsSweep::APE_2D.h0;
        let point = |q: f64| -> Result<Option<Point>> {
            match lookup(&self.response_2d(side, seed, q)) {
                None => Ok(None),
                Some(r) => Ok(Some(Point::of(q, h0, response_of(&r).context("a linear-response run")?))),
            }
        };
        Ok(match bisect(self.bracket, self.tolerance, criterion, &point)? {
            Progress::Done(Bracket { evaluated, solid, floppy }) => {
                TissueProgress::Done(Transition { side, seed, criterion, solid, floppy, evaluated })
            }
            Progress::Needs(q) => TissueProgress::Needs(q),
        })
    }

    /// Every bisection task: (side, seed, criterion).
    fn tasks(&self) -> Vec<(usize, u64, Criterion)> {
        let mut out = Vec::new();
        for &side in &self.sides {
            for &seed in &self.seeds {
                for c in Criterion::ALL {
                    out.push((side, seed, c));
                }
            }
        }
        out
    }

    /// The runs the bisections need next, given the results found so far (empty when every
    /// bisection has finished): the adaptive part of the transition study.
    pub fn next_runs(&self, lookup: &dyn Fn(&Scene) -> Option<RunResult>) -> Result<Vec<Scene>> {
        let mut out: Vec<Scene> = Vec::new();
        for (side, seed, c) in self.tasks() {
            if let TissueProgress::Needs(qs) = self.bisect_tissue(side, seed, c, lookup)? {
                for q in qs {
                    let s = self.response_2d(side, seed, q);
                    if !out.contains(&s) {
                        out.push(s);
                    }
                }
            }
        }
        Ok(out)
    }

    /// Every bisection, finished on the results of `lookup` (an error if any still needs a run).
    pub fn transitions(&self, lookup: &dyn Fn(&Scene) -> Option<RunResult>) -> Result<Vec<Transition>> {
        self.tasks()
            .into_iter()
            .map(|(side, seed, c)| match self.bisect_tissue(side, seed, c, lookup)? {
                TissueProgress::Done(t) => Ok(t),
                TissueProgress::Needs(q) => anyhow::bail!(
                    "the bisection of the {side} × {side} tissue of seed {seed} ({}) still needs its run(s) at q_a0 = {q:?}: {}",
                    c.name(),
                    self.response_2d(side, seed, q[0]).describe()
                ),
            })
            .collect()
    }

    /// The runs of the 3D solidity study: the 3D and 2D models' linear response at every q_a0 of
    /// [`Self::grid_3d`] on every size and tissue of [`Self::seeds_3d`], each a part labelled
    /// [`Self::solidity_label`].
    pub fn solidity_parts(&self) -> super::Parts {
        let mut parts = super::Parts::new();
        for &side in &self.sides {
            for &seed in &self.seeds_3d {
                for &q in &self.grid_3d {
                    parts = parts
                        .part(Self::solidity_label(false, side, seed, q), vec![self.response_3d(side, seed, q)])
                        .part(Self::solidity_label(true, side, seed, q), vec![self.response_2d(side, seed, q)]);
                }
            }
        }
        parts
    }

    /// The label of one run of [`Self::solidity_parts`]: the model (the matched 2D one if
    /// `ape_2d`), the tissue's side and seed, and q_a0.
    pub fn solidity_label(ape_2d: bool, side: usize, seed: u64, qa0: f64) -> String {
        format!("{} {side}x{side} seed {seed} q_a0 {qa0}", if ape_2d { "2d_ape" } else { "3d" })
    }

    /// q_a0 of the barrier study: the mechanics grid and, beyond it, 4.1 to 4.6 (`smoke`: the
    /// smoke grid and 4.3).
    pub fn barrier_grid(&self) -> Vec<f64> {
        let mut q = grid(self.preset);
        q.extend_from_slice(self.preset.spec().rigidity.barrier_extension);
        q
    }

    /// Seeds of the barrier study at a q_a0: the figures' tissue (seed 1) everywhere, and seeds 2
    /// and 3 from q_a0 = 3.8 on (where the 2D barriers vanish, and beyond); seed 1 alone at `smoke`.
    pub fn barrier_seeds(&self, qa0: f64) -> Vec<u64> {
        if self.preset == Preset::Smoke || qa0 < 3.8 {
            vec![1]
        } else {
            vec![1, 2, 3]
        }
    }

    /// The barrier runs of both models on the mechanics tissue (3D then 2D at each q_a0 and seed).
    pub fn barrier_scenes(&self) -> Vec<Scene> {
        let mut out = Vec::new();
        for q in self.barrier_grid() {
            for seed in self.barrier_seeds(q) {
                for m in [MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D] {
                    out.push(m.barrier_with(&m.seeded(self.preset, seed), q));
                }
            }
        }
        out
    }
}

/// One sampled junction's T1 barrier, classed (the rows of the barrier study).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClassedBarrier {
    /// `3d` or `2d_ape`.
    pub model: &'static str,
    /// Seed of the tissue.
    pub seed: u64,
    /// q_a0.
    pub qa0: f64,
    /// The 2D model's s0 at that q_a0.
    pub s0: f64,
    /// Junction index in the reference state.
    pub junction: usize,
    /// Sides of its two cells in the reference state.
    pub sides: [usize; 2],
    /// Sides of the smaller polygon they become at the 4-fold column.
    pub formed: usize,
    /// That polygon's smallest shape index ([`regular_shape_index`]).
    pub formed_index: f64,
    /// `δw/w0` (NaN if the contraction was refused).
    pub dw4: f64,
}

/// Every sampled junction of a barrier run (scene `s`, result `r`), classed.
pub fn classed_barriers(s: &Scene, r: &RunResult) -> Result<Vec<ClassedBarrier>> {
    let b = barrier_of(r)?;
    let tissue = r.state.clone().into_computed_tissue()?;
    let w0 = crate::units::w0(tissue.h0());
    let model = if s.model.ape_2d { "2d_ape" } else { "3d" };
    b.junctions
        .iter()
        .map(|j| {
            let cells = tissue.topology().junctions[j.junction].cells;
            let n = |c: u32| tissue.cells()[c as usize].len();
            let formed = formed_polygon(&tissue, j.junction);
            Ok(ClassedBarrier {
                model,
                seed: s.seed,
                qa0: s.model.qa0,
                s0: s0_of(s.model.qa0),
                junction: j.junction,
                sides: [n(cells[0]), n(cells[1])],
                formed,
                formed_index: regular_shape_index(formed),
                dw4: if j.refused.is_some() { f64::NAN } else { j.dw4 / w0 },
            })
        })
        .collect()
}

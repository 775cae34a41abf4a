//! Relaxation at fixed topology: Euler for a time, or FIRE to a force tolerance with the edges
//! that close held at a short length (the mechanics protocols' relaxation of every deformed
//! state, docs/model.md §5), and a scene's FIRE stage built on it ([`FireStage`]).

use super::{
    fire_watched, Constraint, EulerSettings, EulerStage, EulerStageRun, FireSettings, Integrator, Layer, Observer,
    RelaxReport, Silent, StabilityGuard, Termination, Tie, HALVINGS,
};
use crate::state::Tissue;
use crate::terms::Model;
use serde::{Deserialize, Serialize};

/// Edges shorter than this, left by a FIRE relaxation that stalls, are taken to be closing
/// (see [`relax_fixed`]); the T1 threshold.
pub const CLOSING: f64 = 0.01;

/// Length at which a closing edge is held (not zero: the kernels need a direction).
pub const HELD: f64 = 1e-9;

/// What a fixed-topology relaxation did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FixedRelaxation {
    /// Largest force left (on held points: the force projected onto the motions that keep every
    /// held edge).
    pub max_force: f64,
    /// Steps taken (all rounds).
    pub steps: u64,
    /// Junctions held closed on both sides (4-fold columns in all but name).
    pub collapsed: usize,
    /// Edges held closed (apical, basal and mid-height counted apart), at length [`HELD`].
    pub tied: usize,
    /// The Euler Δt used (`None` for FIRE).
    pub dt: Option<f64>,
    /// FIRE: the largest force pulling a held edge open, over the edges kept held because, once
    /// released, they closed again (their minimum lies at a separation below [`CLOSING`], on the
    /// flank of the cusp, whose curvature FIRE's steps do not resolve). The energy is then above
    /// the minimum by less than `opening × CLOSING`. Zero when no such edge is left.
    #[serde(default)]
    pub opening: f64,
}

/// A fixed-topology relaxation. `Constraint::Prismatic` keeps the basal layer a copy of the apical one
/// (2D APE model).
///
/// **Closing edges (FIRE).** At fixed topology an edge that "wants" to vanish has its energy
/// minimum on the boundary, length 0, where the lateral and perimeter energies (∝ length) have a
/// cusp: no state has zero force, and FIRE stalls with the two points chattering around each
/// other. (Euler, run for a fixed time as in the paper, chatters too, with an energy error of
/// order `F²Δt`.) In the 3D model this happens on one side alone as well: an apical edge closing
/// while its basal partner stays open; and at mid-height: two columns crossing there, so that
/// the lateral face is twisted and two of its four triangles have zero area (measured: the stall
/// of FIRE at |F| ≈ 0.1–0.4 on prepared disordered tissues at q_a0 = 3.95, `cargo run --release
/// --example fire_stall`). So an edge shorter than [`CLOSING`] (apical, basal and mid-height
/// apart) that keeps shrinking while FIRE runs (looked at every 500 steps), and every such edge
/// when FIRE stalls, is closed to [`HELD`] about its midpoint and held
/// ([`crate::dynamics::fire_watched`]: a linear constraint keeps its offset), and FIRE goes on.
/// A junction held on both sides is a 4-fold column in all but name. The tied problem is smooth, so FIRE converges; the
/// energy differs from the boundary minimum by at most `|F| · HELD`. At convergence every tie is
/// checked: if the force pulls its points apart (by more than `ftol`), the tie is released and
/// FIRE resumes, so a short edge that wants to stay open is not kept closed; a tie released once
/// that closes again stays held, its pull reported as [`FixedRelaxation::opening`]. Up to 16
/// rounds ([`MAX_ROUNDS`]); a stall without short edges is an error, unless the integrator allows ending unconverged
/// (`allow_unconverged`), when the state reached is returned with its `max_force`.
/// [`relax_fixed_to_end`] returns every end with its [`FixedTermination`] instead.
pub fn relax_fixed(
    tissue: &mut Tissue,
    model: &mut Model,
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<FixedRelaxation> {
    let (relaxation, termination) = relax_fixed_to_end(tissue, model, how, constraint)?;
    match termination.error() {
        Some(e) if !how.allows_unconverged() => Err(e),
        _ => Ok(relaxation),
    }
}

/// One FIRE stage of a scene: the fixed-topology relaxation ([`relax_fixed`]) under a
/// constraint, its FIRE iterations shown to an observer that watches minimisers
/// ([`Observer::observes_minimisers`]), its end reported as the stage's [`RelaxReport`]. A
/// scene's FIRE stages run through [`FireStage::run`], as its Euler stages run through
/// [`EulerStage::run`].
#[derive(Clone, Copy, Debug)]
pub struct FireStage {
    /// Which stage of its caller this is (what [`Observer::stage_started`] is told).
    pub index: usize,
    /// The relaxation; an integrator that allows an unconverged end keeps the report of the
    /// state FIRE left.
    pub integrator: Integrator,
    /// The stage accepts an unconverged end: it reports the state reached, its whole force
    /// and the step budget spent.
    pub allow_unconverged: bool,
    /// What the points are held to.
    pub constraint: Constraint,
}

impl FireStage {
    /// Runs the stage on `tissue`; an end short of convergence is an error
    /// ([`FixedTermination::error`]) unless the stage or its integrator accepts it.
    pub fn run(
        &self,
        tissue: &mut Tissue,
        model: &mut Model,
        observer: &mut dyn Observer,
    ) -> anyhow::Result<RelaxReport> {
        observer.stage_started(self.index, 0);
        let (r, end) = if observer.observes_minimisers() {
            let (r, end, _) = relax_fixed_observed(tissue, model, &self.integrator, self.constraint, observer)?;
            (r, end)
        } else {
            relax_fixed_to_end(tissue, model, &self.integrator, self.constraint)?
        };
        let eval = model.evaluation(tissue);
        let r = match end.error() {
            None => r,
            Some(_) if self.integrator.allows_unconverged() => r,
            Some(_) if self.allow_unconverged => {
                let steps = match self.integrator {
                    Integrator::Fire { max_steps, .. } => max_steps,
                    Integrator::Euler { .. } => 0,
                };
                FixedRelaxation { max_force: eval.max_force(), steps, ..Default::default() }
            }
            Some(e) => return Err(e),
        };
        let events = (r.collapsed + r.tied) as u64;
        let report = super::report(super::IntegratorKind::Fire, model, &eval, r.steps, r.steps + 1, 0.0, events);
        // The force that counts is the projected one (see FixedRelaxation::max_force).
        Ok(RelaxReport { max_force: r.max_force, ..report })
    }
}

/// Why a fixed-topology relaxation ([`relax_fixed_to_end`]) ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FixedTermination {
    /// FIRE reached `ftol` with every held edge settled; Euler ran its time.
    Converged,
    /// FIRE ended above `ftol` (out of steps or stalled) with no short edge left to hold: the
    /// last round's steps and force.
    NotConverged {
        /// Steps of the last round.
        steps: u64,
        /// Its largest force (projected onto the held motions).
        max_force: f64,
        /// The tolerance asked for.
        ftol: f64,
    },
    /// Edges kept closing and opening for [`MAX_ROUNDS`] rounds; the relaxation's `max_force`
    /// is then the unprojected force of the state reached.
    Cycling,
}

impl FixedTermination {
    /// The error of an end short of convergence: [`crate::error::DynamicsError::NotConverged`]
    /// (the CLI's exit status 3) or the cycling message; `None` when converged.
    pub fn error(&self) -> Option<anyhow::Error> {
        match *self {
            FixedTermination::Converged => None,
            FixedTermination::NotConverged { steps, max_force, ftol } => {
                Some(crate::error::DynamicsError::NotConverged { steps, max_force, ftol }.into())
            }
            FixedTermination::Cycling => Some(anyhow::anyhow!(
                "fixed-topology relaxation: edges kept closing and opening after {MAX_ROUNDS} rounds"
            )),
        }
    }
}

/// Rounds of FIRE, each ended by convergence or a stall, that [`relax_fixed_to_end`] runs at most.
pub const MAX_ROUNDS: usize = 16;

/// [`relax_fixed`] that returns every end of the relaxation with why it ended; errors are
/// failures only (a non-finite energy or force, an unstable Euler step at every Δt).
pub fn relax_fixed_to_end(
    tissue: &mut Tissue,
    model: &mut Model,
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<(FixedRelaxation, FixedTermination)> {
    relax_fixed_holding(tissue, model, how, constraint).map(|(r, end, _)| (r, end))
}

/// [`relax_fixed_to_end`] that also returns the edges held at the end (none for Euler).
pub fn relax_fixed_holding(
    tissue: &mut Tissue,
    model: &mut Model,
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<(FixedRelaxation, FixedTermination, Vec<Tie>)> {
    relax_fixed_observed(tissue, model, how, constraint, &mut Silent)
}

/// An observer's view of FIRE rounds as one run: steps and time go on from round to round, and
/// a later round's step 0 (the previous round's last state) is not seen twice.
struct Rounds<'a> {
    inner: &'a mut dyn Observer,
    steps: u64,
    time: f64,
}

impl Observer for Rounds<'_> {
    fn observe(&mut self, step: u64, t: f64, eval: &crate::terms::Evaluation) {
        if step > 0 || self.steps == 0 {
            self.inner.observe(self.steps + step, self.time + t, eval);
        }
    }

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        if step > 0 || self.steps == 0 {
            self.inner.observe_tissue(self.steps + step, self.time + t, tissue);
        }
    }
}

/// [`relax_fixed_holding`] with an observer of its FIRE iterations (an Euler relaxation is not
/// observed).
pub fn relax_fixed_observed(
    tissue: &mut Tissue,
    model: &mut Model,
    how: &Integrator,
    constraint: Constraint,
    observer: &mut dyn Observer,
) -> anyhow::Result<(FixedRelaxation, FixedTermination, Vec<Tie>)> {
    let mut out = FixedRelaxation::default();
    let (ftol, max_steps) = match *how {
        Integrator::Euler { dt, time } => {
            // At fixed topology a closing edge makes the energy non-monotone at its cusp (Euler
            // chatters there with rises of order F²Δt: measured after a 2D T1 resolution whose
            // new junction closes again), which is not an instability: the energy-rise check is
            // off, the step-size and finiteness checks stay. A step that is too large restarts
            // with Δt halved (up to [`HALVINGS`] times), as in scene stages.
            let guard = StabilityGuard { max_rise: 0.0, ..StabilityGuard::default() };
            let stage = EulerStage::fixed(EulerSettings { dt, time, guard }, HALVINGS, constraint);
            let EulerStageRun { report: r, dt: dt_used, .. } = stage.run(tissue, model, &mut Silent)?;
            let relaxation = FixedRelaxation { max_force: r.max_force, steps: r.steps, dt: Some(dt_used), ..out };
            return Ok((relaxation, FixedTermination::Converged, Vec::new()));
        }
        Integrator::Fire { ftol, max_steps, .. } => (ftol, max_steps),
    };
    let settings = FireSettings { ftol, max_steps, ..FireSettings::default() };
    let mut ties: Vec<Tie> = Vec::new();
    let mut released: Vec<Tie> = Vec::new();
    let mut rounds = 0;
    let mut seen = Rounds { inner: observer, steps: 0, time: 0.0 };
    while rounds < MAX_ROUNDS {
        // Watch for edges closing during the run, so that they are held when they get short
        // rather than after a whole stalled run (see `ClosingWatch`).
        let mut watch = ClosingWatch::default();
        let run = {
            let (ties, released) = (&ties, &released);
            let mut stop = |step: u64, t: &Tissue| watch.check(step, t, ties, released, constraint);
            fire_watched(tissue, model, &settings, &mut seen, ties, &mut stop)
        };
        if let Ok(r) = &run {
            seen.steps += r.report.steps;
            seen.time += r.report.time;
        }
        constraint.apply(tissue);
        let run = run?;
        let report = &run.report;
        match run.termination {
            Termination::Converged => {
                rounds += 1;
                out.steps += report.steps;
                out.max_force = report.max_force;
                let pulled = opening_ties(tissue, model, &ties, ftol);
                // A tie released once that closed again stays held (see `opening`).
                let opening: Vec<Tie> = pulled.iter().map(|p| p.0).filter(|t| !released.contains(t)).collect();
                if opening.is_empty() {
                    let opening = pulled.iter().map(|p| p.1).fold(0.0, f64::max);
                    return Ok((FixedRelaxation { opening, ..held(out, &ties) }, FixedTermination::Converged, ties));
                }
                ties.retain(|t| !opening.contains(t));
                released.extend(opening);
            }
            // Stopped by the watch, or out of steps or stalled with an edge the watch saw closing.
            _ if !watch.closing.is_empty() => {
                // Not a round: every such stop holds at least one more edge, and released
                // edges are not watched, so this happens a bounded number of times.
                out.steps += report.steps;
                close_short_edges(tissue, &mut ties, constraint, Some(&watch.closing));
            }
            Termination::StepLimit | Termination::Stalled | Termination::Stopped => {
                rounds += 1;
                out.steps += report.steps;
                if close_short_edges(tissue, &mut ties, constraint, None) == 0 {
                    let end = FixedTermination::NotConverged { steps: report.steps, max_force: report.max_force, ftol };
                    return Ok((FixedRelaxation { max_force: report.max_force, ..held(out, &ties) }, end, ties));
                }
            }
        }
    }
    let max_force = model.evaluation(tissue).max_force();
    Ok((FixedRelaxation { max_force, ..held(out, &ties) }, FixedTermination::Cycling, ties))
}

/// Steps between two looks of [`ClosingWatch`].
const WATCH_EVERY: u64 = 500;

/// Spots edges that are closing while FIRE runs: an edge (apical, basal or mid-height, not held
/// and never released) shorter than [`CLOSING`] that was shorter at each of the last two looks,
/// [`WATCH_EVERY`] steps apart. Without it a closing edge is only held once FIRE has stalled
/// for its whole step budget (measured: 10⁶ steps on every T1 barrier of the ordered tissue,
/// whose new junction shrinks back slowly). A short edge that grows (a junction just split at
/// 10⁻³) is not flagged; one flagged wrongly is released at convergence like any other tie.
#[derive(Debug, Default)]
struct ClosingWatch {
    /// Lengths of the short edges at the last two looks (newest last).
    seen: [Vec<(Tie, f64)>; 2],
    /// The edges flagged at the last look.
    closing: Vec<Tie>,
}

impl ClosingWatch {
    fn check(&mut self, step: u64, t: &Tissue, ties: &[Tie], released: &[Tie], constraint: Constraint) -> bool {
        if !step.is_multiple_of(WATCH_EVERY) {
            return false;
        }
        let now: Vec<(Tie, f64)> = short_edges(t, ties, constraint)
            .into_iter()
            .filter(|e| !released.contains(&e.0))
            .map(|e| (e.0, e.2))
            .collect();
        let before = |k: usize, tie: &Tie| self.seen[k].iter().find(|e| e.0 == *tie).map(|e| e.1);
        self.closing = now
            .iter()
            .filter(|(tie, l)| match (before(1, tie), before(0, tie)) {
                (Some(l1), Some(l0)) => *l < l1 && l1 < l0,
                _ => false,
            })
            .map(|e| e.0)
            .collect();
        self.seen.swap(0, 1);
        self.seen[1] = now;
        !self.closing.is_empty()
    }
}

/// `out` with the counts of held edges and junctions of `ties`.
fn held(out: FixedRelaxation, ties: &[Tie]) -> FixedRelaxation {
    let collapsed =
        ties.iter().filter(|t| t.layer == Layer::Apical && ties.contains(&Tie { layer: Layer::Basal, ..**t })).count();
    FixedRelaxation { tied: ties.len(), collapsed, ..out }
}

/// The image offset of column `b` seen from column `a` across a junction between them.
fn junction_shift(tissue: &Tissue, cols: [u32; 2]) -> Option<[f64; 2]> {
    tissue.topology().junctions.iter().find_map(|j| {
        if j.cols == cols {
            Some(j.shift)
        } else if j.cols == [cols[1], cols[0]] {
            Some([-j.shift[0], -j.shift[1]])
        } else {
            None
        }
    })
}

/// The offset that a tie holds, from its first column to its second (unwrapped): apical,
/// basal or mid-height points.
fn tie_offset(cols: &[[f64; 4]], pair: [u32; 2], s: [f64; 2], layer: Layer) -> [f64; 2] {
    let (p, q) = (cols[pair[0] as usize], cols[pair[1] as usize]);
    let (wa, wb) = layer.weights();
    [wa * (q[0] - p[0]) + wb * (q[2] - p[2]) + s[0], wa * (q[1] - p[1]) + wb * (q[3] - p[3]) + s[1]]
}

/// Ties whose points the forces pull apart: the energy falls, faster than `ftol` per unit
/// length, when the held offset grows along itself.
fn opening_ties(tissue: &Tissue, model: &mut Model, ties: &[Tie], ftol: f64) -> Vec<(Tie, f64)> {
    if ties.is_empty() {
        return Vec::new();
    }
    let g = model.evaluation(tissue).gradient;
    let cols = tissue.columns();
    ties.iter()
        .filter_map(|t| {
            let Some(s) = junction_shift(tissue, t.cols) else { return Some((*t, f64::INFINITY)) };
            let (a, b) = (t.cols[0] as usize, t.cols[1] as usize);
            let u = tie_offset(cols, t.cols, s, t.layer);
            let l = (u[0] * u[0] + u[1] * u[1]).sqrt().max(f64::MIN_POSITIVE);
            // Gradient of b's held points minus a's: the mid-height point moves by half of each.
            let rel_grad = |k: usize| match t.layer {
                Layer::Apical => g[b][k] - g[a][k],
                Layer::Basal => g[b][k + 2] - g[a][k + 2],
                Layer::Mid => 0.5 * (g[b][k] + g[b][k + 2] - g[a][k] - g[a][k + 2]),
            };
            // Forces are −∇w: opening lowers the energy when the relative force points along u.
            let rel = -(rel_grad(0) * u[0] + rel_grad(1) * u[1]) / l;
            (rel > ftol).then_some((*t, rel))
        })
        .collect()
}

/// Closes every edge shorter than [`CLOSING`] that is not tied yet to [`HELD`] about its
/// midpoint and ties it; returns how many. Apical and basal edges move one layer's two points;
/// a mid-height edge (the columns crossing at mid-height, see [`Tie`]) moves both points of each
/// column by the same amount, which keeps the apical and basal lengths' difference; it is only
/// closed where neither of its junction's edges is held (if one is, the other layer closing is
/// the same event and has its own check).
fn close_short_edges(tissue: &mut Tissue, ties: &mut Vec<Tie>, constraint: Constraint, only: Option<&[Tie]>) -> usize {
    let mut fresh = 0;
    for (tie, s, _) in short_edges(tissue, ties, constraint) {
        if only.is_some_and(|o| !o.contains(&tie)) {
            continue;
        }
        // Closing the apical or basal edge of a junction earlier in this loop settles its
        // mid-height one.
        if tie.layer == Layer::Mid && layer_held(ties, tie.cols) {
            continue;
        }
        let (pair, layer) = (tie.cols, tie.layer);
        let d = tie_offset(tissue.columns(), pair, s, layer);
        let len = d[0].hypot(d[1]);
        let u = if len > 0.0 { [d[0] / len, d[1] / len] } else { [1.0, 0.0] };
        // Move the first column's held points by +δ and the second's by −δ so that the
        // offset becomes HELD·u: δ = (d − HELD·u)/2.
        let delta = [0.5 * (d[0] - HELD * u[0]), 0.5 * (d[1] - HELD * u[1])];
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        let cols = tissue.columns_mut();
        for &side in tie.sides() {
            let o = 2 * side;
            cols[a][o] += delta[0];
            cols[a][o + 1] += delta[1];
            cols[b][o] -= delta[0];
            cols[b][o + 1] -= delta[1];
        }
        ties.push(tie);
        fresh += 1;
    }
    constraint.apply(tissue);
    fresh
}

/// The edges shorter than [`CLOSING`] that no tie holds, with their junction's periodic shift
/// and length: apical and basal (the apical only when prismatic) and mid-height, the latter
/// only where neither layer of its junction is held.
fn short_edges(tissue: &Tissue, ties: &[Tie], constraint: Constraint) -> Vec<(Tie, [f64; 2], f64)> {
    let lengths = crate::geometry::junction_edge_lengths(tissue);
    let mut out = Vec::new();
    for (j, [la, lb]) in tissue.topology().junctions.iter().zip(lengths) {
        let (pair, s) = (j.cols, j.shift);
        let mid = {
            let m = tie_offset(tissue.columns(), pair, s, Layer::Mid);
            m[0].hypot(m[1])
        };
        for (layer, l) in [(Layer::Apical, la), (Layer::Basal, lb), (Layer::Mid, mid)] {
            if constraint.is_prismatic() && layer != Layer::Apical {
                continue; // the basal layer of the 2D model is a copy
            }
            let tie = Tie { cols: pair, layer };
            if l >= CLOSING || ties.contains(&tie) {
                continue;
            }
            if layer == Layer::Mid && layer_held(ties, pair) {
                continue;
            }
            out.push((tie, s, l));
        }
    }
    out
}

/// Whether the apical or the basal edge of junction `pair` is held.
fn layer_held(ties: &[Tie], pair: [u32; 2]) -> bool {
    ties.contains(&Tie { cols: pair, layer: Layer::Apical }) || ties.contains(&Tie { cols: pair, layer: Layer::Basal })
}

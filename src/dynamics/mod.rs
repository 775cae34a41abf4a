//! Dynamics: overdamped explicit Euler and the FIRE minimiser.
//!
//! Integrators are separate from the energy (a [`crate::terms::Model`]) and from what happens
//! between steps (a [`StepHook`]: T1 transitions, line-tension noise), so a scene assembles only
//! the pieces its protocol needs. Both integrators detect blow-up and report it as a
//! [`DynamicsError`] that names Δt instead of writing garbage.

mod euler;
mod fire;
mod fixed;
mod integrator;
mod series;
mod stage;
mod t1_scan;
mod tissue_dynamics;

pub use euler::{euler, with_halvings, EulerSettings, EulerStepper, StabilityGuard, HALVINGS, MAX_EULER_STEPS};
pub use fire::{fire, fire_tied, fire_watched, FireRun, FireSettings, Layer, Termination, Tie};
pub use fixed::{
    relax_fixed, relax_fixed_holding, relax_fixed_observed, relax_fixed_to_end, FireStage, FixedRelaxation,
    FixedTermination, CLOSING, HELD, MAX_ROUNDS,
};
pub use integrator::Integrator;
pub use series::{SeriesRow, TimeSeries};
pub use stage::{Constraint, EulerStage, EulerStageRun};
pub use t1_scan::junction_lengths;
pub use tissue_dynamics::{LineTensionNoise, T1Settings, TissueDynamics};

use crate::error::DynamicsError;
use crate::state::Tissue;
use crate::terms::{Energies, Evaluation};

/// Which integrator a relaxation ran (written `"euler"` or `"fire"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Explicit Euler.
    Euler,
    /// FIRE.
    Fire,
}

impl IntegratorKind {
    /// `"euler"` or `"fire"`.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Euler => "euler",
            IntegratorKind::Fire => "fire",
        }
    }
}

impl std::fmt::Display for IntegratorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a relaxation did.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RelaxReport {
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Steps taken.
    pub steps: u64,
    /// Energy-and-force evaluations done.
    pub evaluations: u64,
    /// Simulated time (Euler) or accumulated FIRE time.
    pub time: f64,
    /// Reported energy at the end (auxiliary terms excluded).
    pub energy: f64,
    /// Energy per term at the end, in the model's order.
    pub term_energies: Energies,
    /// Largest in-plane force on a point at the end.
    pub max_force: f64,
    /// Topology events reported by the step hook (merges and resolutions of 4-fold columns);
    /// for FIRE stages of a scene, the closing edges held closed (see
    /// [`crate::dynamics::relax_fixed`]).
    pub events: u64,
    /// The Euler time step used (`None` for FIRE).
    #[serde(default)]
    pub dt: Option<f64>,
}

/// Work done between integration steps: noise updates, topology changes.
pub trait StepHook {
    /// Called once before the first step (records the state the hook compares against).
    fn start(&mut self, tissue: &mut Tissue) {
        let _ = tissue;
    }

    /// Called after every position update at time `t` (after the step); returns the number of
    /// topology events it performed (each a discontinuity of the energy). It may change the
    /// tissue's topology.
    fn after_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64) -> Result<u64, DynamicsError>;

    /// Whether the hook injects energy (noise), which disables the monotone-energy check.
    fn injects_energy(&self) -> bool {
        false
    }
}

/// The hook that does nothing: fixed topology, no noise.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoHook;

impl StepHook for NoHook {
    fn after_step(&mut self, _: &mut Tissue, _: f64, _: f64) -> Result<u64, DynamicsError> {
        Ok(0)
    }
}

impl<H: StepHook + ?Sized> StepHook for &mut H {
    fn start(&mut self, tissue: &mut Tissue) {
        (**self).start(tissue)
    }

    fn after_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64) -> Result<u64, DynamicsError> {
        (**self).after_step(tissue, t, dt)
    }

    fn injects_energy(&self) -> bool {
        (**self).injects_energy()
    }
}

/// A hook that keeps the tissue prismatic (basal layer = apical layer, see
/// [`Tissue::make_prismatic`]) before delegating to `inner`: the 2D APE model, whose energy
/// depends on the apical points only, with T1s decided on apical lengths.
#[derive(Debug, Clone)]
pub struct Prismatic<H>(pub H);

impl<H: StepHook> StepHook for Prismatic<H> {
    fn start(&mut self, tissue: &mut Tissue) {
        tissue.make_prismatic();
        self.0.start(tissue);
    }

    fn after_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64) -> Result<u64, DynamicsError> {
        tissue.make_prismatic();
        self.0.after_step(tissue, t, dt)
    }

    fn injects_energy(&self) -> bool {
        self.0.injects_energy()
    }
}

/// Receives progress from an integrator (progress bars, trajectory writers).
pub trait Observer {
    /// Called every step with the step index, time and the fresh evaluation (by Euler runs also
    /// at step 0, with the evaluation of the initial state).
    fn observe(&mut self, step: u64, t: f64, eval: &Evaluation);

    /// Called by Euler runs with the tissue: at step 0 before the first step, then after every
    /// step (each after [`Observer::observe`] of the same step). Default: nothing.
    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        let _ = (step, t, tissue);
    }

    /// Whether the observer follows minimisers too: a scene's FIRE stages then call
    /// [`Observer::observe`] and [`Observer::observe_tissue`] at every FIRE iteration (from 0,
    /// counted on over the rounds that release and hold closing edges), with FIRE's own
    /// (fictitious) time. Default: no (a FIRE stage reports its end only).
    fn observes_minimisers(&self) -> bool {
        false
    }

    /// Called by a scene when attempt `attempt` (0, then one per Δt halving) of its stage
    /// `stage` starts: what an observer kept from an earlier attempt of the stage is void.
    fn stage_started(&mut self, stage: usize, attempt: u32) {
        let _ = (stage, attempt);
    }

    /// Called by a scene when its stage `stage` has ended, with the tissue it hands on.
    fn stage_ended(&mut self, stage: usize, tissue: &Tissue) {
        let _ = (stage, tissue);
    }
}

/// Two observers attached to one run (a progress bar and a trajectory writer, say): each call
/// goes to the first, then to the second; nest pairs for more.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, step: u64, t: f64, eval: &Evaluation) {
        self.0.observe(step, t, eval);
        self.1.observe(step, t, eval);
    }

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        self.0.observe_tissue(step, t, tissue);
        self.1.observe_tissue(step, t, tissue);
    }

    fn observes_minimisers(&self) -> bool {
        self.0.observes_minimisers() || self.1.observes_minimisers()
    }

    fn stage_started(&mut self, stage: usize, attempt: u32) {
        self.0.stage_started(stage, attempt);
        self.1.stage_started(stage, attempt);
    }

    fn stage_ended(&mut self, stage: usize, tissue: &Tissue) {
        self.0.stage_ended(stage, tissue);
        self.1.stage_ended(stage, tissue);
    }
}

/// An observer lent to a run.
impl<O: Observer + ?Sized> Observer for &mut O {
    fn observe(&mut self, step: u64, t: f64, eval: &Evaluation) {
        (**self).observe(step, t, eval);
    }

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        (**self).observe_tissue(step, t, tissue);
    }

    fn observes_minimisers(&self) -> bool {
        (**self).observes_minimisers()
    }

    fn stage_started(&mut self, stage: usize, attempt: u32) {
        (**self).stage_started(stage, attempt);
    }

    fn stage_ended(&mut self, stage: usize, tissue: &Tissue) {
        (**self).stage_ended(stage, tissue);
    }
}

/// The observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;

impl Observer for Silent {
    fn observe(&mut self, _: u64, _: f64, _: &Evaluation) {}
}

/// Checks an evaluation for a non-finite energy or force; returns its largest force.
pub(crate) fn check_finite(
    integrator: &'static str,
    eval: &Evaluation,
    step: u64,
    t: f64,
    dt: f64,
) -> Result<f64, DynamicsError> {
    if !eval.total.is_finite() {
        return Err(DynamicsError::NonFinite { integrator, what: "energy", step, t, dt });
    }
    let max_force = eval.max_force();
    if !max_force.is_finite() {
        return Err(DynamicsError::NonFinite { integrator, what: "force", step, t, dt });
    }
    Ok(max_force)
}

pub(crate) fn report(
    integrator: IntegratorKind,
    model: &crate::terms::Model,
    eval: &Evaluation,
    steps: u64,
    evaluations: u64,
    time: f64,
    events: u64,
) -> RelaxReport {
    RelaxReport {
        integrator,
        steps,
        evaluations,
        time,
        energy: eval.reported,
        term_energies: model.energies(eval),
        max_force: eval.max_force(),
        events,
        dt: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{honeycomb, HoneycombSpec};

    /// Records what it is told, as `(name, call, step)`, into a shared log.
    struct Log<'a>(&'static str, &'a std::cell::RefCell<Vec<(&'static str, &'static str, u64)>>, bool);

    impl Observer for Log<'_> {
        fn observe(&mut self, step: u64, _: f64, _: &Evaluation) {
            self.1.borrow_mut().push((self.0, "observe", step));
        }
        fn observe_tissue(&mut self, step: u64, _: f64, _: &Tissue) {
            self.1.borrow_mut().push((self.0, "tissue", step));
        }
        fn observes_minimisers(&self) -> bool {
            self.2
        }
        fn stage_started(&mut self, stage: usize, _: u32) {
            self.1.borrow_mut().push((self.0, "started", stage as u64));
        }
        fn stage_ended(&mut self, stage: usize, _: &Tissue) {
            self.1.borrow_mut().push((self.0, "ended", stage as u64));
        }
    }

    /// A pair of observers (one of them lent) hears every call of an Euler run, the first before
    /// the second, and follows minimisers when either does.
    #[test]
    fn a_pair_of_observers_hears_every_call_in_order() {
        let mut t = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let mut model = crate::terms::Model::monolayer(&crate::terms::MonolayerParams::default(), t.h0());
        let log = std::cell::RefCell::new(Vec::new());
        let mut second = Log("b", &log, false);
        let mut pair = (Log("a", &log, false), &mut second);
        assert!(!pair.observes_minimisers());
        let s = EulerSettings { dt: 1e-3, time: 3e-3, guard: StabilityGuard::default() };
        euler(&mut t, &mut model, &s, &mut NoHook, &mut pair).unwrap();
        pair.stage_ended(0, &t);
        let calls = log.borrow().clone();
        let mut want = Vec::new();
        for step in 0..=3 {
            want.extend([("a", "observe", step), ("b", "observe", step), ("a", "tissue", step), ("b", "tissue", step)]);
        }
        want.extend([("a", "ended", 0), ("b", "ended", 0)]);
        assert_eq!(calls, want);
        assert!((Log("a", &log, false), Log("b", &log, true)).observes_minimisers());
    }

    /// An Euler stage with noise adds the line tension term for its duration only, runs the same
    /// bits as the integrator called by hand with the same hook, tells its observer of each
    /// attempt, and leaves a prismatic tissue prismatic.
    #[test]
    fn an_euler_stage_is_the_integrator_with_its_term_hook_and_constraint() {
        let start = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let params = crate::terms::MonolayerParams::default();
        let noise = LineTensionNoise { sigma: 0.3, tau: 1.0 };
        let settings = EulerSettings { dt: 1e-3, time: 0.05, guard: StabilityGuard::default() };
        let stage = EulerStage {
            index: 2,
            settings,
            t1: Some(T1Settings::default()),
            noise: Some(noise),
            seed: 7,
            halvings: 3,
            constraint: Constraint::Free,
        };
        let mut model = crate::terms::Model::monolayer(&params, start.h0());
        let components = model.components().to_vec();
        let log = std::cell::RefCell::new(Vec::new());
        let mut t = start.clone();
        let run = stage.run(&mut t, &mut model, &mut Log("s", &log, false)).unwrap();
        assert_eq!(model.components(), components.as_slice(), "the noise's term is gone after the stage");
        assert!(run.report.term_energies.get(crate::terms::Component::LineTension).is_some());
        assert_eq!(log.borrow()[0], ("s", "started", 2));
        assert_eq!(run.dt, 1e-3);

        let mut by_hand = start.clone();
        let mut m = crate::terms::Model::monolayer(&params, start.h0()).with(crate::terms::LineTension);
        let mut hook = TissueDynamics::new(Some(T1Settings::default()), Some(noise), 7);
        let r = euler(&mut by_hand, &mut m, &settings, &mut hook, &mut Silent).unwrap();
        assert_eq!(r, run.report);
        assert_eq!(by_hand.columns(), t.columns());

        let mut prism = start.clone();
        prism.make_prismatic();
        let mut m = crate::terms::Model::monolayer(&params, start.h0());
        let fixed = EulerStage::fixed(settings, 0, Constraint::Prismatic);
        fixed.run(&mut prism, &mut m, &mut Silent).unwrap();
        assert!(prism.columns().iter().all(|c| c[0] == c[2] && c[1] == c[3]), "the basal layer follows the apical one");
    }
}

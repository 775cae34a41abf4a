//! The Euler stage: overdamped dynamics for a time with the T1 transitions, line-tension noise
//! and constraint a caller asks for, restarted at half the step when the stability guard stops
//! it. A scene's Euler stages, `monolayer relax --integrator euler` and the fixed-topology
//! relaxation's Euler variant all run through [`EulerStage::run`]; the caller attaches its
//! observers (progress, time series, trajectory frames) and owns what happens around the stage.

use super::{euler, with_halvings, EulerSettings, NoHook, Observer, Prismatic, RelaxReport, StepHook};
use super::{LineTensionNoise, T1Settings, TissueDynamics};
use crate::error::DynamicsError;
use crate::state::Tissue;
use crate::terms::Model;

/// What the points of a relaxation are held to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Constraint {
    /// Apical and basal points move freely (the 3D model).
    #[default]
    Free,
    /// The basal layer is kept a copy of the apical one, every cell a right prism (the matched
    /// 2D APE model, whose energy depends on the apical points only; T1s are decided on apical
    /// lengths).
    Prismatic,
}

impl Constraint {
    /// The constraint of a model: prismatic for the 2D APE model, free otherwise.
    pub fn of_ape_2d(ape_2d: bool) -> Self {
        if ape_2d {
            Constraint::Prismatic
        } else {
            Constraint::Free
        }
    }

    /// Whether the basal layer is kept a copy of the apical one.
    pub fn is_prismatic(self) -> bool {
        self == Constraint::Prismatic
    }

    /// Puts a tissue under the constraint (a prismatic tissue's basal layer copied from its
    /// apical one; a free tissue is left as it is).
    pub fn apply(self, tissue: &mut Tissue) {
        if self.is_prismatic() {
            tissue.make_prismatic();
        }
    }
}

/// One Euler stage: its step and time, topology changes, noise and constraint.
#[derive(Clone, Copy, Debug)]
pub struct EulerStage {
    /// Which stage of its caller this is (what [`Observer::stage_started`] is told).
    pub index: usize,
    /// Δt, the time to run and the stability guard.
    pub settings: EulerSettings,
    /// T1 transitions, if the stage has them.
    pub t1: Option<T1Settings>,
    /// Line-tension noise, if the stage has it: the junction line tension term acts while the
    /// stage runs, and only then.
    pub noise: Option<LineTensionNoise>,
    /// Seed of the noise.
    pub seed: u64,
    /// How many times Δt may be halved when the stability guard stops the stage (each attempt
    /// from the stage's start).
    pub halvings: u32,
    /// What the points are held to.
    pub constraint: Constraint,
}

/// What an Euler stage did.
#[derive(Debug)]
pub struct EulerStageRun {
    /// The integrator's report of the attempt that completed.
    pub report: RelaxReport,
    /// The Δt it completed at.
    pub dt: f64,
    /// The T1 and noise dynamics as the stage left them (its T1 count and 4-fold columns), if
    /// the stage had either.
    pub dynamics: Option<TissueDynamics>,
}

impl EulerStage {
    /// A stage at fixed topology without noise: Euler for `settings.time`.
    pub fn fixed(settings: EulerSettings, halvings: u32, constraint: Constraint) -> Self {
        Self { index: 0, settings, t1: None, noise: None, seed: 0, halvings, constraint }
    }

    /// Runs the stage on `tissue` with `model` (the noise's line tension term added for its
    /// duration), `observer` told of every attempt ([`Observer::stage_started`]) and step; the
    /// tissue ends under the stage's constraint. An attempt the stability guard stops restarts
    /// from the stage's initial tissue at half the step, at most `halvings` times.
    pub fn run(
        &self,
        tissue: &mut Tissue,
        model: &mut Model,
        observer: &mut dyn Observer,
    ) -> Result<EulerStageRun, DynamicsError> {
        let start = tissue.clone();
        let mut attempt = 0;
        let ((report, dynamics), dt) = with_halvings(self.settings.dt, self.halvings, |dt| {
            observer.stage_started(self.index, attempt);
            attempt += 1;
            *tissue = start.clone();
            self.attempt(dt, tissue, model, observer)
        })?;
        self.constraint.apply(tissue);
        Ok(EulerStageRun { report, dt, dynamics })
    }

    /// One attempt at step `dt`.
    fn attempt(
        &self,
        dt: f64,
        tissue: &mut Tissue,
        model: &mut Model,
        observer: &mut dyn Observer,
    ) -> Result<(RelaxReport, Option<TissueDynamics>), DynamicsError> {
        let s = EulerSettings { dt, ..self.settings };
        let mut dynamics =
            (self.t1.is_some() || self.noise.is_some()).then(|| TissueDynamics::new(self.t1, self.noise, self.seed));
        let mut frozen = NoHook;
        let hook: &mut dyn StepHook = match dynamics.as_mut() {
            Some(d) => d,
            None => &mut frozen,
        };
        if self.noise.is_some() {
            model.push(Box::new(crate::terms::LineTension));
        }
        let report = match self.constraint {
            Constraint::Free => euler(tissue, model, &s, hook, observer),
            Constraint::Prismatic => euler(tissue, model, &s, &mut Prismatic(hook), observer),
        };
        if self.noise.is_some() {
            model.pop();
        }
        Ok((report?, dynamics))
    }
}

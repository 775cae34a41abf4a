//! Overdamped explicit Euler: `r ← r − Δt ∇w`.

use super::{check_finite, report, Observer, RelaxReport, StepHook};
use crate::error::DynamicsError;
use crate::state::Tissue;
use crate::terms::{Evaluation, Model};

/// How an Euler run recognises that Δt is beyond the stability limit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StabilityGuard {
    /// Largest displacement of any point in one step (`Δt·max|F|`) before the step is declared
    /// unstable. Default 0.2 (0.4 hexagon edges at h0 = 1.5): a bound against garbage only, since
    /// legitimately violent starts (many simultaneous T1s, a new q_a0) reach forces of ~10².
    pub max_step: f64,
    /// Without noise the energy of a stable Euler run decreases, and an unstable one grows
    /// exponentially: the run is declared unstable when the energy exceeds its lowest value since
    /// the last topology event by more than `max_rise·max(1, |w_min|)`. Default 1e-4, far above
    /// the bounded chattering of a discontinuous force (the small-angle term at its threshold
    /// angle, ~3e-6) and passed within steps by a genuine instability. 0 disables the check.
    pub max_rise: f64,
}

impl Default for StabilityGuard {
    fn default() -> Self {
        Self { max_step: 0.2, max_rise: 1e-4 }
    }
}

/// Settings of an Euler run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerSettings {
    /// Time step Δt.
    pub dt: f64,
    /// Total time `t`; the run takes `round(t/Δt)` steps.
    pub time: f64,
    /// Blow-up detection.
    pub guard: StabilityGuard,
}

/// The suite's Δt-halving allowance: an Euler integration the stability guard stops restarts at
/// Δt/2 up to this many times (down to Δt/64). The default of scene stages, and the allowance of
/// disorder generation and of fixed-topology relaxations. A run the guard never stops is the same
/// whatever the allowance, and a completed run is the same under any allowance that lets it
/// complete, so the allowance decides only whether a run completes. Six are needed by a σ = 0.4
/// shape run at `quick` (an apical edge that chatters through zero length, `studies::sweep`) and
/// by the seed-2 mechanics tissue at h0 = 1, q_a0 = 3.4 at `quick` (unstable at Δt = 2.5·10⁻⁴
/// in the T1 stage).
pub const HALVINGS: u32 = 6;

/// Runs `attempt` at `dt`; each time the stability guard stops it ([`DynamicsError::Unstable`]),
/// runs it again at half the previous step, at most `halvings` more times, and returns its result
/// with the step it completed at. `attempt` starts from its own initial state each time: the
/// Δt-halving restart of scene stages, disorder generation and fixed-topology relaxations. A run
/// the guard never stops is unchanged.
pub fn with_halvings<T>(
    dt: f64,
    halvings: u32,
    mut attempt: impl FnMut(f64) -> Result<T, DynamicsError>,
) -> Result<(T, f64), DynamicsError> {
    let mut dt_used = dt;
    let mut left = halvings;
    loop {
        match attempt(dt_used) {
            Ok(r) => return Ok((r, dt_used)),
            Err(DynamicsError::Unstable { .. }) if left > 0 => {
                dt_used *= 0.5;
                left -= 1;
            }
            Err(e) => return Err(e),
        }
    }
}

/// The most steps one Euler run may take (10¹⁰: about a day of a 1024-cell step here; the
/// paper's longest relaxation is 10⁷ steps).
pub const MAX_EULER_STEPS: u64 = 10_000_000_000;

impl EulerSettings {
    /// Checks Δt and t, naming the field.
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        use crate::error::StateError::OutOfRange;
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(OutOfRange { field: "dt", value: self.dt, allowed: "a finite number > 0" });
        }
        if !(self.time.is_finite() && self.time >= 0.0) {
            return Err(OutOfRange { field: "t", value: self.time, allowed: "a finite number >= 0" });
        }
        if self.time > 0.0 && self.time < 0.5 * self.dt {
            return Err(OutOfRange { field: "t", value: self.time, allowed: "0, or at least half of dt (one step)" });
        }
        if self.time / self.dt > MAX_EULER_STEPS as f64 {
            return Err(OutOfRange {
                field: "t",
                value: self.time,
                allowed: "at most 10^10 steps of dt (t/dt <= 1e10)",
            });
        }
        Ok(())
    }

    /// Number of steps the run takes.
    pub fn steps(&self) -> u64 {
        (self.time / self.dt).round() as u64
    }
}

/// The state of an Euler run between steps: the evaluation at the current positions (which the
/// next step moves along), the step count and the stability guard's memory. [`euler`] owns the
/// loop; a caller that wants single steps (a benchmark, an interactive viewer) drives
/// [`EulerStepper::step`] itself.
#[derive(Debug)]
pub struct EulerStepper {
    settings: EulerSettings,
    check_rise: bool,
    eval: Evaluation,
    /// `eval`'s largest force.
    max_force: f64,
    step: u64,
    lowest: f64,
    events: u64,
}

impl EulerStepper {
    /// Starts a run: the hook's `start`, then the first evaluation.
    pub fn new(
        tissue: &mut Tissue,
        model: &mut Model,
        settings: &EulerSettings,
        hook: &mut dyn StepHook,
    ) -> Result<Self, DynamicsError> {
        let check_rise = settings.guard.max_rise > 0.0 && !hook.injects_energy();
        hook.start(tissue);
        let mut eval = Evaluation::default();
        model.evaluate(tissue, &mut eval);
        let max_force = check_finite("euler", &eval, 0, 0.0, settings.dt)?;
        let lowest = eval.total;
        Ok(Self { settings: *settings, check_rise, eval, max_force, step: 0, lowest, events: 0 })
    }

    /// One step: move every point by `−Δt ∇w`, run the hook (noise, T1s), evaluate once (that
    /// evaluation serves both the stability checks and the next step). Returns the hook's
    /// topology events.
    pub fn step(
        &mut self,
        tissue: &mut Tissue,
        model: &mut Model,
        hook: &mut dyn StepHook,
    ) -> Result<u64, DynamicsError> {
        let (dt, guard) = (self.settings.dt, self.settings.guard);
        self.step += 1;
        let (step, eval) = (self.step, &mut self.eval);
        let t = step as f64 * dt;
        let disp = dt * self.max_force;
        if disp > guard.max_step {
            return Err(DynamicsError::Unstable {
                dt,
                step,
                t,
                reason: format!(
                    "a point would move {disp:.3e} in one step (limit {:.3e}); max |F| = {:.3e}",
                    guard.max_step, self.max_force
                ),
            });
        }
        descend(tissue.columns_mut(), &eval.gradient, dt);
        let step_events = hook.after_step(tissue, t, dt)?;
        self.events += step_events;
        model.evaluate(tissue, eval);
        self.max_force = check_finite("euler", eval, step, t, dt)?;
        if step_events > 0 {
            // A topology change moves the energy by a jump of its own: measure rises afresh.
            self.lowest = eval.total;
        } else if self.check_rise {
            self.lowest = self.lowest.min(eval.total);
            let lowest = self.lowest;
            if eval.total - lowest > guard.max_rise * lowest.abs().max(1.0) {
                return Err(DynamicsError::Unstable {
                    dt,
                    step,
                    t,
                    reason: format!(
                        "energy rose from its minimum {lowest:.10e} to {:.10e} without noise or topology change",
                        eval.total
                    ),
                });
            }
        }
        Ok(step_events)
    }

    /// The evaluation at the current positions.
    pub fn evaluation(&self) -> &Evaluation {
        &self.eval
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Simulated time so far.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.settings.dt
    }

    /// What the run did so far.
    pub fn report(&self, model: &Model) -> RelaxReport {
        let mut r =
            report(super::IntegratorKind::Euler, model, &self.eval, self.step, self.step + 1, self.time(), self.events);
        r.dt = Some(self.settings.dt);
        r
    }
}

crate::simd_kernel! {
    /// `r ← r − Δt ∇w` for every point (the same bits at every vector width: no contraction).
    fn descend(cols: &mut [[f64; 4]], grad: &[[f64; 4]], dt: f64) {
        for (col, g) in cols.iter_mut().zip(grad) {
            for d in 0..4 {
                col[d] -= dt * g[d];
            }
        }
    }
}

/// Integrates `dr/dt = −∇w` with explicit Euler for `settings.time`.
///
/// After every step the hook runs (noise, T1s), then energy and forces are evaluated once; that
/// evaluation serves both the stability checks and the next step, so a step costs exactly one
/// kernel call.
pub fn euler(
    tissue: &mut Tissue,
    model: &mut Model,
    settings: &EulerSettings,
    hook: &mut dyn StepHook,
    observer: &mut dyn Observer,
) -> Result<RelaxReport, DynamicsError> {
    let mut stepper = EulerStepper::new(tissue, model, settings, hook)?;
    observer.observe(0, 0.0, stepper.evaluation());
    observer.observe_tissue(0, 0.0, tissue);
    for _ in 0..settings.steps() {
        stepper.step(tissue, model, hook)?;
        observer.observe(stepper.steps(), stepper.time(), stepper.evaluation());
        observer.observe_tissue(stepper.steps(), stepper.time(), tissue);
    }
    Ok(stepper.report(model))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unstable(dt: f64) -> DynamicsError {
        DynamicsError::Unstable { dt, step: 1, t: dt, reason: "test".into() }
    }

    /// The retry halves Δt only on the stability guard, at most `halvings` times, and reports the
    /// step it completed at; any other error ends it at once.
    #[test]
    fn with_halvings_restarts_only_on_the_guard() {
        let mut tried = Vec::new();
        let (r, dt) = with_halvings(1.0, 3, |dt| {
            tried.push(dt);
            if dt > 0.3 {
                Err(unstable(dt))
            } else {
                Ok(dt * 10.0)
            }
        })
        .unwrap();
        assert_eq!((tried, r, dt), (vec![1.0, 0.5, 0.25], 2.5, 0.25));
        let mut n = 0;
        let e = with_halvings(1.0, 1, |dt| -> Result<(), _> {
            n += 1;
            Err(unstable(dt))
        });
        assert!(matches!(e, Err(DynamicsError::Unstable { dt, .. }) if dt == 0.5) && n == 2, "{e:?}");
        let mut n = 0;
        let e = with_halvings(1.0, 5, |_| -> Result<(), _> {
            n += 1;
            Err(DynamicsError::NonFinite { integrator: "euler", what: "energy", step: 0, t: 0.0, dt: 1.0 })
        });
        assert!(matches!(e, Err(DynamicsError::NonFinite { .. })) && n == 1);
    }
}

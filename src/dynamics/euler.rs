//! Overdamped explicit Euler: `r ← r − Δt ∇w`.

use super::{check_finite, report, Observer, RelaxReport, StepHook};
use crate::error::DynamicsError;
use crate::state::Tissue;
use crate::terms::{Evaluation, Model};

/// How an Euler run recognises that Δt is beyond the stability limit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StabilityGuard {
    /// Largest displacement of any point in one step (`Δt·max|F|`) before the step is declared
    /// unstable. Default 0.05, a tenth of the hexagon edge at h0 = 1.5.
    pub max_step: f64,
    /// Consecutive energy rises (beyond rounding, `1e-10·max(1, |w|)`) that mark an unstable,
    /// oscillating integration when no noise is injected; a step with a topology event restarts
    /// the count. Default 5; 0 disables the check.
    pub rises: u32,
}

impl Default for StabilityGuard {
    fn default() -> Self {
        Self { max_step: 0.05, rises: 5 }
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
        Ok(())
    }

    /// Number of steps the run takes.
    pub fn steps(&self) -> u64 {
        (self.time / self.dt).round() as u64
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
    let dt = settings.dt;
    let n_steps = settings.steps();
    let guard = settings.guard;
    let check_rises = guard.rises > 0 && !hook.injects_energy();
    let mut eval = Evaluation::default();
    model.evaluate(tissue, &mut eval);
    check_finite("euler", &eval, 0, 0.0, dt)?;
    let mut events = 0;
    let mut rises = 0u32;
    let mut rise_from = eval.total;
    for step in 1..=n_steps {
        let t = step as f64 * dt;
        let disp = dt * eval.max_force();
        if disp > guard.max_step {
            return Err(DynamicsError::Unstable {
                dt,
                step,
                t,
                reason: format!(
                    "a point would move {disp:.3e} in one step (limit {:.3e}); max |F| = {:.3e}",
                    guard.max_step,
                    eval.max_force()
                ),
            });
        }
        for (col, g) in tissue.columns_mut().iter_mut().zip(&eval.gradient) {
            col[0] -= dt * g[0];
            col[1] -= dt * g[1];
            col[2] -= dt * g[2];
            col[3] -= dt * g[3];
        }
        let step_events = hook.after_step(tissue, t, dt)?;
        events += step_events;
        let previous = eval.total;
        model.evaluate(tissue, &mut eval);
        check_finite("euler", &eval, step, t, dt)?;
        if step_events > 0 {
            // A topology change moves the energy by a jump of its own; count rises afresh.
            rises = 0;
        } else if check_rises {
            if eval.total > previous + 1e-10 * previous.abs().max(1.0) {
                if rises == 0 {
                    rise_from = previous;
                }
                rises += 1;
                if rises >= guard.rises {
                    return Err(DynamicsError::Unstable {
                        dt,
                        step,
                        t,
                        reason: format!(
                            "energy rose for {rises} consecutive steps, from {rise_from:.10e} to {:.10e}",
                            eval.total
                        ),
                    });
                }
            } else {
                rises = 0;
            }
        }
        observer.observe(step, t, &eval);
    }
    Ok(report("euler", model, &eval, n_steps, n_steps + 1, n_steps as f64 * dt, events))
}

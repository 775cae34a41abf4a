//! The integrator a relaxation uses, as scenes and protocols name it: Euler for a time, or FIRE to
//! a force tolerance.

use serde::{Deserialize, Serialize};

/// How a stage integrates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// Explicit Euler for a time.
    Euler {
        /// Time step Δt (the paper's is 10⁻³). Unit: time. Allowed: > 0.
        dt: f64,
        /// Duration. Unit: time. Allowed: 0, or from half a step to 10¹⁰ steps of `dt`.
        time: f64,
    },
    /// FIRE to a force tolerance (fixed topology only).
    Fire {
        /// Tolerance on max |F| (the largest force on any point). Unit: force. Allowed: > 0.
        ftol: f64,
        /// Iteration budget. Unit: count. Allowed: >= 1.
        #[serde(default = "max_steps")]
        max_steps: u64,
        /// In a mechanics protocol's fixed-topology relaxations: a FIRE run that stalls short of
        /// `ftol` (no closing edge left to hold) or spends its budget ends with the state it
        /// reached instead of failing; its `max_force` says how far it got. For the cost study,
        /// where a stall is a result. (Scene stages have their own `allow_unconverged`.)
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        allow_unconverged: bool,
    },
}

impl Integrator {
    /// Checks the settings (Euler's Δt and time, FIRE's tolerance and budget), naming the field.
    pub fn validate(&self) -> Result<(), crate::error::StateError> {
        match *self {
            Integrator::Euler { dt, time } => {
                super::EulerSettings { dt, time, guard: super::StabilityGuard::default() }.validate()
            }
            Integrator::Fire { ftol, max_steps, .. } => {
                super::FireSettings { ftol, max_steps, ..super::FireSettings::default() }.validate()
            }
        }
    }

    /// Whether a fixed-topology relaxation with this integrator may end short of its tolerance
    /// (FIRE's `allow_unconverged`; Euler runs for its time and always ends).
    pub fn allows_unconverged(&self) -> bool {
        matches!(self, Integrator::Fire { allow_unconverged: true, .. })
    }
}

fn max_steps() -> u64 {
    1_000_000
}

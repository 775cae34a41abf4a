//! The linear-response protocol (docs/model.md §5): a prepared tissue relaxed at fixed topology,
//! polished by Newton iterations, then its shear modulus `G = ∂²w/∂ξ² − Ξᵀ K⁺ Ξ` and the zero
//! modes of its Hessian, with the edges the relaxation holds as constraints
//! ([`crate::analysis::linear_response`]).
//!
//! **Newton polish.** FIRE slows down where the Hessian has a soft mode: next to the 2D model's
//! rigidity transition it ends at max|F| ≈ 10⁻⁶ after 2·10⁶ steps (144 cells, s0 = 3.854).
//! The linear response needs the minimum itself, and the Hessian is at hand: Newton steps
//! `K δ = −Bᵀ∇w` in the motions the held edges leave (pinned Cholesky; `K + τ I`, τ as small as
//! makes it positive definite, where K has zero or negative modes), each halved until it lowers
//! the energy (Armijo) and keeps every open edge open, until max|F| ≤ [`NEWTON_FTOL`] or
//! [`NEWTON_ITERATIONS`] steps. Where a step is refused (an open edge would close), FIRE takes
//! over again from there (holding edges as they close), then Newton, for up to [`ROUNDS`]
//! rounds.

use super::mechanics::term_energies;
use crate::analysis::hessian::{held_edges, hessian, shortest_open_edge, HessianSettings, Motions};
use crate::analysis::linear_response::{linear_response, newton_step, LinearResponse, LinearResponseSettings};
use crate::dynamics::{relax_fixed, Constraint, FixedRelaxation, CLOSING};
use crate::dynamics::{Integrator, Tie};
use crate::state::Tissue;
use crate::terms::{Component, Model};
use serde::{Deserialize, Serialize};

/// The force the Newton polish aims for.
pub const NEWTON_FTOL: f64 = 1e-11;

/// Newton steps the polish takes at most (next to the 2D transition the soft mode is quartic
/// rather than harmonic, and Newton converges linearly there).
pub const NEWTON_ITERATIONS: usize = 40;

/// Halvings of a Newton step before it is refused.
const NEWTON_HALVINGS: i32 = 8;

/// Rounds of FIRE and Newton the protocol runs at most.
pub const ROUNDS: usize = 8;

/// What the Newton polish did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NewtonPolish {
    /// The largest force on a free point before it.
    pub initial_force: f64,
    /// ... and after it.
    pub max_force: f64,
    /// Newton steps taken (each one Hessian and one factorisation).
    pub iterations: usize,
    /// Steps refused (the energy not lowered at any halving, or an open edge closing): the
    /// polish stops at the first.
    pub refused: usize,
    /// Rounds of FIRE and Newton (see the module docs; 1 for a state Newton finished at once).
    #[serde(default)]
    pub rounds: usize,
    /// FIRE steps of the rounds after the first relaxation.
    #[serde(default)]
    pub fire_steps: u64,
}

/// Newton iterations on `tissue` in the motions that keep `ties` (see the module docs).
pub fn newton_polish(tissue: &mut Tissue, model: &mut Model, ties: &[Tie], constraint: Constraint) -> NewtonPolish {
    let motions = Motions::new(tissue, ties, constraint);
    let mut e = model.evaluation(tissue);
    let mut f = motions.max_force(&e.gradient);
    let mut out = NewtonPolish { initial_force: f, max_force: f, ..NewtonPolish::default() };
    while f > NEWTON_FTOL && out.iterations < NEWTON_ITERATIONS {
        let g = motions.reduce(&e.gradient);
        let k = hessian(tissue, model, &motions, &HessianSettings::default());
        let Some(step) = newton_step(&k.matrix, &g) else {
            out.refused += 1;
            break;
        };
        let slope: f64 = g.iter().zip(&step).map(|(a, b)| a * b).sum();
        let d = motions.expand(&step);
        let before = shortest_open_edge(tissue).min(CLOSING);
        out.iterations += 1;
        // Backtracking on the energy (Armijo); once the energy's change is below its rounding,
        // on the force.
        let mut accepted = None;
        for halving in 0..NEWTON_HALVINGS {
            let a = 0.5f64.powi(halving);
            let mut t = tissue.clone();
            for (c, v) in t.columns_mut().iter_mut().zip(&d) {
                for k in 0..4 {
                    c[k] += a * v[k];
                }
            }
            let et = model.evaluation(&t);
            let ft = motions.max_force(&et.gradient);
            let dw = et.total - e.total;
            let lower = dw <= 1e-4 * a * slope || (dw.abs() <= 1e-14 * e.total.abs() && ft < f);
            if lower && shortest_open_edge(&t) >= 0.5 * before {
                accepted = Some((t, et, ft));
                break;
            }
        }
        match accepted {
            Some((t, et, ft)) => {
                *tissue = t;
                e = et;
                f = ft;
            }
            None => {
                out.refused += 1;
                break;
            }
        }
    }
    out.max_force = f;
    out
}

/// What the linear-response protocol measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearResponseResult {
    /// The reported terms, in order.
    pub terms: Vec<Component>,
    /// Energy of each term in the relaxed reference state.
    pub reference: Vec<f64>,
    /// How the reference state's relaxation went.
    pub reference_relaxation: FixedRelaxation,
    /// The Newton polish after it.
    pub newton: NewtonPolish,
    /// Cells of the tissue.
    pub cells: usize,
    /// The modulus, the zero modes and how they were measured.
    pub response: LinearResponse,
}

/// Relaxes `reference` at fixed topology with `how` (holding closing edges, as every
/// fixed-topology relaxation does), finds the held edges it left, polishes the minimum by Newton
/// steps and measures the linear response there. `Constraint::Prismatic` for the 2D APE model.
pub fn measure_linear_response(
    reference: &Tissue,
    model: &mut Model,
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<LinearResponseResult> {
    let mut base = reference.clone();
    let reference_relaxation = relax_fixed(&mut base, model, how, constraint)?;
    let polish = |base: &mut Tissue, model: &mut Model| {
        let ties = held_edges(base, constraint);
        newton_polish(base, model, &ties, constraint)
    };
    let mut newton = polish(&mut base, model);
    let (mut rounds, mut fire_steps) = (1, 0);
    while newton.max_force > NEWTON_FTOL && rounds < ROUNDS {
        fire_steps += relax_fixed(&mut base, model, how, constraint)?.steps;
        newton = polish(&mut base, model);
        rounds += 1;
    }
    let newton = NewtonPolish { rounds, fire_steps, ..newton };
    let ties = held_edges(&base, constraint);
    let energies = term_energies(&base, model);
    let response = linear_response(&base, model, &ties, constraint, &LinearResponseSettings::default())?;
    Ok(LinearResponseResult {
        terms: energies.components().collect(),
        reference: energies.values().collect(),
        reference_relaxation,
        newton,
        cells: base.n_cells(),
        response,
    })
}

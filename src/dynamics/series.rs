//! Observables over time: an [`Observer`] that records, every `every` steps of a run's Euler
//! stages, the energy (total and per component), the largest force, the shape summary and the
//! topology changes so far. Minimisers (FIRE) have no trajectory in time and record nothing.

use super::Observer;
use crate::observables::ShapeSummary;
use crate::state::Tissue;
use crate::terms::{Component, Evaluation};

/// One row of a [`TimeSeries`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SeriesRow {
    /// The scene's stage (from 0).
    pub stage: usize,
    /// The step within the stage.
    pub step: u64,
    /// The time within the stage.
    pub t: f64,
    /// Reported energy w (the small-angle guard left out).
    pub energy: f64,
    /// Energy of every component of the model, in [`TimeSeries::components`]' order.
    pub energies: Vec<f64>,
    /// Largest force on any point.
    pub max_force: f64,
    /// The shape summary's mean and sd of q_a.
    pub qa_mean: f64,
    /// sd of q_a over cells.
    pub qa_sd: f64,
    /// Mean q_b.
    pub qb_mean: f64,
    /// sd of q_b over cells.
    pub qb_sd: f64,
    /// Non-hexagonal fraction ρ.
    pub rho: f64,
    /// Topology edits since the run's first row: the tissue's topology revision counter, which
    /// grows with every edit (T1 merges and splits) and stays where the topology does.
    pub topology_changes: u64,
}

/// A time series recorded every `every` steps (steps 0, every, 2·every, … of each stage: Euler
/// steps, or the FIRE iterations of a scene's FIRE stage, [`Observer::observes_minimisers`]).
/// A stage the stability guard restarts with Δt halved drops the rows of its failed attempt.
#[derive(Clone, Debug)]
pub struct TimeSeries {
    every: u64,
    components: Vec<Component>,
    stage: usize,
    stage_rows: usize,
    first_revision: Option<u64>,
    /// The evaluation of the last recorded step: step, time, reported energy, max force, terms.
    last: Option<(u64, f64, f64, f64, Vec<f64>)>,
    rows: Vec<SeriesRow>,
}

impl TimeSeries {
    /// A recorder every `every` steps (at least 1) of a model with these energy components
    /// ([`crate::scene::Procedure::components`]); a component an evaluation lacks (a term only
    /// some stages add, last) is recorded as 0.
    pub fn new(every: u64, components: Vec<Component>) -> Self {
        Self {
            every: every.max(1),
            components,
            stage: 0,
            stage_rows: 0,
            first_revision: None,
            last: None,
            rows: Vec::new(),
        }
    }

    /// The energy components the rows' `energies` list.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The rows recorded.
    pub fn rows(&self) -> &[SeriesRow] {
        &self.rows
    }

    /// The series as a CSV table: `stage, step, t, energy`, one column per component
    /// (`energy_<name>`), `max_force, qa_mean, qa_sd, qb_mean, qb_sd, rho, topology_changes`
    /// ([`crate::table::records_to_csv`]).
    pub fn to_csv(&self) -> Result<String, crate::table::TableError> {
        let mut header: Vec<String> = ["stage", "step", "t", "energy"].map(String::from).to_vec();
        header.extend(self.components.iter().map(|c| format!("energy_{c}")));
        header
            .extend(["max_force", "qa_mean", "qa_sd", "qb_mean", "qb_sd", "rho", "topology_changes"].map(String::from));
        let rows = self
            .rows
            .iter()
            .map(|r| {
                let mut cells = vec![r.stage.to_string(), r.step.to_string(), r.t.to_string(), r.energy.to_string()];
                cells.extend(r.energies.iter().map(f64::to_string));
                cells.extend([r.max_force, r.qa_mean, r.qa_sd, r.qb_mean, r.qb_sd, r.rho].map(|x| x.to_string()));
                cells.push(r.topology_changes.to_string());
                cells
            })
            .collect();
        crate::table::records_to_csv(header, rows)
    }
}

impl Observer for TimeSeries {
    fn observes_minimisers(&self) -> bool {
        true
    }

    fn observe(&mut self, step: u64, t: f64, eval: &Evaluation) {
        if step.is_multiple_of(self.every) {
            // A stage's own last term (a noisy stage's line tensions) is 0 in the other stages.
            let mut terms = eval.term_energies.clone();
            terms.resize(self.components.len(), 0.0);
            self.last = Some((step, t, eval.reported, eval.max_force(), terms));
        }
    }

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        let Some((s, _, energy, max_force, terms)) = self.last.take().filter(|l| l.0 == step) else { return };
        let first = *self.first_revision.get_or_insert(tissue.topology_revision());
        let shape = ShapeSummary::of(tissue);
        self.rows.push(SeriesRow {
            stage: self.stage,
            step: s,
            t,
            energy,
            energies: terms,
            max_force,
            qa_mean: shape.qa.mean,
            qa_sd: shape.qa.sd,
            qb_mean: shape.qb.mean,
            qb_sd: shape.qb.sd,
            rho: shape.rho,
            topology_changes: tissue.topology_revision().saturating_sub(first),
        });
    }

    fn stage_started(&mut self, stage: usize, attempt: u32) {
        if attempt > 0 {
            self.rows.truncate(self.stage_rows);
        } else {
            self.stage_rows = self.rows.len();
        }
        self.stage = stage;
        self.last = None;
    }
}

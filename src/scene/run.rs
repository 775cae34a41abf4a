//! Running a scene: its stages in order from the initial tissue, then its protocol.

use super::*;
use crate::dynamics::{Constraint, EulerSettings, EulerStage, EulerStageRun, FireStage, Observer, StabilityGuard};
use crate::terms::Model;

impl Scene {
    /// Runs the scene from a given initial tissue (see [`crate::cache::RunCache`] for the cached,
    /// shared initial tissues).
    pub fn run_from(&self, tissue: Tissue, observer: &mut dyn Observer) -> Result<RunResult> {
        self.run_with_model(tissue, |h0| Ok(self.model.build(h0)?), observer)
    }

    /// Runs the scene's stages and protocol from a given initial tissue with another energy than
    /// its [`ModelSpec`] builds: `model` makes it for the tissue's height (after any
    /// `rescale_h0`). The scene's `model.ape_2d` still decides whether the basal layer is kept a
    /// copy of the apical one. For energies of one's own, and for the claims tests' wrong models.
    pub fn run_with_model(
        &self,
        tissue: Tissue,
        model: impl FnOnce(f64) -> Result<Model>,
        observer: &mut dyn Observer,
    ) -> Result<RunResult> {
        self.validate()?;
        self.procedure().run_with_model(tissue, model, observer)
    }
}

impl Procedure<'_> {
    /// Runs the stages and the protocol on `tissue` with the model its [`ModelSpec`] builds.
    pub fn run(&self, tissue: Tissue, observer: &mut dyn Observer) -> Result<RunResult> {
        self.run_with_model(tissue, |h0| Ok(self.model.build(h0)?), observer)
    }

    /// Runs the stages and the protocol on `tissue` with the energy `model` makes for the
    /// tissue's height (after any `rescale_h0`); see [`Scene::run_with_model`].
    pub fn run_with_model(
        &self,
        mut tissue: Tissue,
        model: impl FnOnce(f64) -> Result<Model>,
        observer: &mut dyn Observer,
    ) -> Result<RunResult> {
        self.validate()?;
        if let Some(h0) = self.rescale_h0 {
            rescale_height(&mut tissue, h0)?;
        }
        self.model.check_tissue(&tissue)?;
        let constraint = self.constraint();
        constraint.apply(&mut tissue);
        let initial = ShapeSummary::of(&tissue);
        let mut model = model(tissue.h0())?;
        let mut reports = Vec::new();
        let mut topology = TopologyEvents::default();
        for (k, st) in self.stages.iter().enumerate() {
            let report = match st.integrator {
                Integrator::Euler { dt, time } => {
                    self.euler_stage(k, st, (dt, time), &mut tissue, &mut model, observer, &mut topology)?
                }
                Integrator::Fire { .. } => self.fire_stage(k, st, &mut tissue, &mut model, observer)?,
            };
            constraint.apply(&mut tissue);
            observer.stage_ended(k, &tissue);
            reports.push(report);
        }
        let measurement = self.measure(&tissue, &mut model)?;
        let TopologyEvents { t1_count, four_fold } = topology;
        let eval = model.evaluation(&tissue);
        let energies = model.reported_energies(&eval);
        Ok(RunResult {
            initial,
            shape: ShapeSummary::of(&tissue),
            energies,
            energy: eval.reported,
            stages: reports,
            t1_count,
            four_fold,
            self_overlapping: self_overlapping_cells(&tissue),
            state: StateFile::from_tissue(&tissue, None),
            measurement,
        })
    }
}

/// The T1s of a scene's Euler stages, and the 4-fold columns its last such stage left.
#[derive(Default)]
struct TopologyEvents {
    t1_count: u64,
    four_fold: usize,
}

impl Procedure<'_> {
    /// What the points are held to: the 2D APE model acts on the apical layer, its basal layer
    /// kept a copy (prisms); the 3D model's points are free.
    pub fn constraint(&self) -> Constraint {
        Constraint::of_ape_2d(self.model.ape_2d)
    }

    /// Euler stage `k` for `time` at `dt` (halved on the stability guard, each attempt from the
    /// stage's start), with its T1s and noise; the tissue it ends with canonicalised, as a state
    /// file would reload it.
    #[allow(clippy::too_many_arguments)]
    fn euler_stage(
        &self,
        k: usize,
        st: &Stage,
        (dt, time): (f64, f64),
        tissue: &mut Tissue,
        model: &mut Model,
        observer: &mut dyn Observer,
        topology: &mut TopologyEvents,
    ) -> Result<RelaxReport> {
        let stage = EulerStage {
            index: k,
            settings: EulerSettings { dt, time, guard: StabilityGuard::default() },
            t1: st.t1,
            noise: st.noise,
            seed: self.seed,
            halvings: st.halvings,
            constraint: self.constraint(),
        };
        let EulerStageRun { report: r, dynamics, .. } = stage.run(tissue, model, observer)?;
        if let Some(mut d) = dynamics {
            topology.t1_count += d.t1_count();
            if st.resolve_four_fold {
                d.resolve_all(tissue)?;
            } else {
                topology.four_fold = d.four_fold().len();
            }
        }
        // The next stage starts from what a state file would reload.
        tissue.canonicalize();
        Ok(r)
    }

    /// FIRE stage `k` ([`FireStage::run`]): fixed-topology minimisation that holds closing
    /// edges; an unconverged end is an error unless the stage or its integrator accepts it.
    fn fire_stage(
        &self,
        k: usize,
        st: &Stage,
        tissue: &mut Tissue,
        model: &mut Model,
        observer: &mut dyn Observer,
    ) -> Result<RelaxReport> {
        let stage = FireStage {
            index: k,
            integrator: st.integrator,
            allow_unconverged: st.allow_unconverged,
            constraint: self.constraint(),
        };
        stage.run(tissue, model, observer)
    }

    /// The scene's protocol on its final tissue, if it has one.
    fn measure(&self, tissue: &Tissue, model: &mut Model) -> Result<Option<Measurement>> {
        let prism = self.constraint();
        Ok(match self.protocol {
            None => None,
            Some(Protocol::PureShear { strains, relax }) => Some(Measurement::PureShear(
                crate::protocols::mechanics::pure_shear(tissue, model, strains, relax, prism)?,
            )),
            Some(Protocol::T1Barrier { junctions, seed, relax }) => Some(Measurement::T1Barrier(
                crate::protocols::mechanics::t1_barriers(tissue, model, *junctions, *seed, relax, prism)?,
            )),
            Some(Protocol::LinearResponse { relax }) => Some(Measurement::LinearResponse(
                crate::protocols::linear_response::measure_linear_response(tissue, model, relax, prism)?,
            )),
        })
    }
}

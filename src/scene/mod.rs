//! Scenes: complete, serialisable descriptions of one simulation.
//!
//! A scene names its initial tissue, the energy terms and parameters, and a list of stages, each
//! with its integrator and its topology mode (T1s on or frozen). The model built from a scene
//! holds only the terms it enables and each stage computes only the effects it enables: a frozen
//! stage does no T1 bookkeeping, a scene without the angle term never evaluates it. Scenes
//! round-trip through TOML, which is also their cache key (see [`crate::cache`]).
//!
//! ```toml
//! seed = 1
//!
//! [tissue]
//! kind = "honeycomb"
//! nx = 12
//! ny = 12
//! h0 = 1.5
//! jitter = 0.05
//!
//! [model]
//! qa0 = 3.0
//!
//! [[stages]]
//! integrator = { kind = "fire", ftol = 1e-8 }
//! ```

pub mod reference;
mod run;
pub mod sweep;
mod validate;

use crate::dynamics::{FireSettings, RelaxReport, T1Settings};
use crate::error::StateError;
use crate::observables::{self_overlapping_cells, ShapeSummary};
use crate::protocols::{generate_disorder, rescale_height, DisorderSpec};
use crate::state::{honeycomb, HoneycombSpec, StateFile, Tissue};
use crate::terms::catalog::{self, TermTable};
use crate::terms::{ApeParams, Model, MonolayerParams, SmallAngleRepulsion};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Where a scene's tissue comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TissueSource {
    /// A (perturbed) honeycomb.
    Honeycomb {
        /// Cells along x. Unit: count. Allowed: >= 3 (at most 2²⁰ cells in all).
        nx: usize,
        /// Rows along y. Unit: count. Allowed: even, >= 4.
        ny: usize,
        /// Height h0 (the paper's is 1.5). Unit: length. Allowed: 10⁻³ to 10³.
        h0: f64,
        /// Uniform perturbation of every coordinate in ±jitter. Unit: length. Allowed: 0 to a
        /// quarter of the hexagon's edge l0.
        #[serde(default)]
        jitter: f64,
        /// Seed of the perturbation (ChaCha8). Allowed: 0 to 2⁶⁴ − 1.
        #[serde(default)]
        seed: u64,
    },
    /// A disordered or ordered tissue from line-tension noise (docs/model.md §4); cached on its own.
    Disorder(DisorderSpec),
    /// The end state of another scene (e.g. the mechanics preparation shared by the shear and
    /// T1-barrier protocols); served from that scene's cached run.
    Relaxed {
        /// The scene whose final state this is (a whole scene, validated as one).
        scene: Box<Scene>,
    },
    /// A state file (as `monolayer honeycomb`, `disorder`, `relax` and the Python package write):
    /// one's own tissue. The file's SHA-256 is part of the scene, so its cache key follows the
    /// file's content: a changed file is a new scene, never a stale cached run.
    State {
        /// The state file; a relative path in a scene file is relative to that file's folder.
        /// Allowed: a readable state file (docs/scenes.md, *State files*).
        path: std::path::PathBuf,
        /// SHA-256 of the file's bytes. Filled in when a scene file is read without it
        /// ([`Scene::pin_state_files`]); checked when the tissue is built. Allowed: 64
        /// hexadecimal digits, or absent.
        #[serde(default)]
        sha256: String,
    },
}

impl TissueSource {
    /// Builds the tissue (expensive for disorder: prefer [`crate::cache::RunCache::tissue`]).
    pub fn build(&self) -> Result<Tissue> {
        match self {
            TissueSource::Honeycomb { nx, ny, h0, jitter, seed } => {
                Ok(honeycomb(&HoneycombSpec { nx: *nx, ny: *ny, h0: *h0, jitter: *jitter, seed: *seed })?)
            }
            TissueSource::Disorder(spec) => Ok(generate_disorder(spec, &mut crate::dynamics::Silent)?.0),
            TissueSource::Relaxed { scene } => {
                Ok(scene.run_from(scene.tissue.build()?, &mut crate::dynamics::Silent)?.state.into_tissue()?)
            }
            TissueSource::State { path, sha256 } => {
                let bytes = read_state_bytes(path)?;
                let found = crate::io_util::sha256_hex(&bytes);
                if !sha256.is_empty() && *sha256 != found {
                    anyhow::bail!(
                        "tissue.sha256 = {sha256} does not match {} (SHA-256 {found}): the file changed since \
                         the scene named it; remove tissue.sha256 to use the file as it is now (a new scene)",
                        path.display()
                    );
                }
                let text = std::str::from_utf8(&bytes)
                    .map_err(|e| anyhow::anyhow!("{}: not UTF-8 text ({e})", path.display()))?;
                Ok(crate::state::parse_state(text, path)?.0)
            }
        }
    }
}

/// The bytes of a state file a scene names, or an error naming the field and the file.
fn read_state_bytes(path: &std::path::Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| anyhow::anyhow!("tissue.path = {}: {e}", path.display()))
}

/// The small-angle repulsion's parameters, when a scene enables it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AngleSpec {
    /// Modulus `k_α`. Unit: energy. Allowed: >= 0.
    #[serde(default = "one")]
    pub k_alpha: f64,
    /// Threshold angle `α0`. Unit: radian. Allowed: in (0, π).
    #[serde(default = "alpha0")]
    pub alpha0: f64,
    /// Corners with an apical edge shorter than this are inactive (the T1 threshold; see
    /// [`SmallAngleRepulsion`]). Unit: length. Allowed: >= 0.
    #[serde(default = "min_edge")]
    pub min_edge: f64,
}

// The small-angle defaults have one home, the term itself.
fn min_edge() -> f64 {
    SmallAngleRepulsion::default().min_edge()
}
fn one() -> f64 {
    SmallAngleRepulsion::default().k_alpha()
}
fn alpha0() -> f64 {
    SmallAngleRepulsion::default().alpha0()
}

/// The most Δt halvings a stage may ask for.
pub const MAX_HALVINGS: u32 = 20;

impl AngleSpec {
    /// Checks the ranges, naming the field (`model.small_angle.…`).
    pub fn validate(&self) -> Result<(), StateError> {
        if !(self.k_alpha.is_finite() && self.k_alpha >= 0.0) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.k_alpha",
                value: self.k_alpha,
                allowed: "a finite number >= 0",
            });
        }
        if !(self.alpha0.is_finite() && self.alpha0 > 0.0 && self.alpha0 < std::f64::consts::PI) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.alpha0",
                value: self.alpha0,
                allowed: "an angle in (0, π) radians",
            });
        }
        if !(self.min_edge.is_finite() && self.min_edge >= 0.0) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.min_edge",
                value: self.min_edge,
                allowed: "a finite length >= 0",
            });
        }
        Ok(())
    }
}

impl Default for AngleSpec {
    /// The paper's k_α = 1, α0 = 0.05, with corners inactive below the T1 threshold.
    fn default() -> Self {
        let d = SmallAngleRepulsion::default();
        Self { k_alpha: d.k_alpha(), alpha0: d.alpha0(), min_edge: d.min_edge() }
    }
}
fn kp_default() -> f64 {
    crate::terms::PAPER_KP
}
fn kv_default() -> f64 {
    crate::terms::PAPER_KV
}

/// One component's energy of every cell, in cell order ([`ModelSpec::cell_energies`]).
pub type CellEnergy = (&'static str, Vec<f64>);

/// Energy terms and parameters of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Apical perimeter modulus k_p (0 leaves the term out). Unit: energy. Allowed: 0 to 10⁶.
    #[serde(default = "kp_default")]
    pub kp: f64,
    /// Volume modulus k_V. Unit: energy. Allowed: 0 to 10⁶.
    #[serde(default = "kv_default")]
    pub kv: f64,
    /// Apical target shape index q_a0 (the regular hexagon's is 3.72). Unit: dimensionless.
    /// Allowed: 0 to 100.
    pub qa0: f64,
    /// The small-angle repulsion, if enabled (`small_angle = {}` for the paper's parameters).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub small_angle: Option<AngleSpec>,
    /// Simulate the matched 2D APE model (paper Eq. 3, without its constant C) on the apical
    /// layer instead of the 3D model; the basal layer is kept a copy of the apical one. Allowed:
    /// with k_p > 0.
    #[serde(default)]
    pub ape_2d: bool,
    /// Each cell's own apical target shape index (a mixed tissue), in the tissue's cell order;
    /// replaces `qa0` cell by cell. Unit: dimensionless. Allowed: one value from 0 to 100 per cell
    /// of the tissue; 3D model only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qa0_cells: Option<Vec<f64>>,
    /// Add the line tensions `Σ_k γ_k (l_a + l_b)` of the tissue's junctions (its
    /// `junction_tensions`, as a state file, a noisy stage or disorder generation leaves them; none
    /// = no energy) to the energy in every stage.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub line_tension: bool,
    /// Optional terms by name, each a table of its parameters (`[model.terms.basal_perimeter]`;
    /// the section *Optional terms* lists them); left-out parameters take their defaults. 3D
    /// model only.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty", deserialize_with = "terms_with_defaults")]
    pub terms: TermTable,
}

/// Reads `[model.terms]` with every left-out parameter at its default (the canonical form).
fn terms_with_defaults<'de, D: serde::Deserializer<'de>>(d: D) -> Result<TermTable, D::Error> {
    Ok(catalog::with_defaults(TermTable::deserialize(d)?))
}

impl ModelSpec {
    /// The 3D model of these parameters, no other term.
    pub fn from_params(p: MonolayerParams) -> Self {
        Self {
            kp: p.kp,
            kv: p.kv,
            qa0: p.qa0,
            small_angle: None,
            ape_2d: false,
            qa0_cells: None,
            line_tension: false,
            terms: TermTable::new(),
        }
    }

    /// The 3D model's parameters (k_p, k_V, q_a0).
    pub fn params(&self) -> MonolayerParams {
        MonolayerParams { kp: self.kp, kv: self.kv, qa0: self.qa0 }
    }

    /// The model with exactly the enabled terms.
    pub fn build(&self, h0: f64) -> Result<Model, StateError> {
        let p = self.params();
        p.validate()?;
        self.validate_cells()?;
        let mut m = if self.ape_2d {
            if self.kp <= 0.0 {
                return Err(StateError::OutOfRange { field: "model.kp", value: self.kp, allowed: "> 0 with ape_2d" });
            }
            Model::ape_2d(&ApeParams::matched(&p, h0))
        } else if let Some(q) = &self.qa0_cells {
            // One target per cell: the separate terms (the fused kernel takes one target).
            let mut m = Model::new().with(crate::terms::LateralTension::default());
            if self.kp > 0.0 {
                let p0 = q.iter().map(|&qa0| MonolayerParams { qa0, ..p }.target_perimeter(h0)).collect();
                m = m.with(crate::terms::CellPerimeterElasticity { kp: self.kp, p0 });
            }
            if self.kv > 0.0 {
                m = m.with(crate::terms::VolumeElasticity { kv: self.kv, v0: 1.0 });
            }
            m
        } else {
            Model::monolayer(&p, h0)
        };
        if self.line_tension {
            m = m.with(crate::terms::LineTension);
        }
        if let Some(a) = self.small_angle {
            m = m.with(SmallAngleRepulsion::new(a.k_alpha, a.alpha0, a.min_edge));
        }
        for (term, values) in self.optional_terms()? {
            m.push(term.build(&values, h0));
        }
        Ok(m)
    }

    /// The enabled optional terms with their checked values (none with `ape_2d`).
    pub fn optional_terms(&self) -> Result<Vec<(&'static dyn catalog::DescribedTerm, catalog::Values)>, StateError> {
        let terms = catalog::resolve(&self.terms)?;
        if let (true, Some((term, _))) = (self.ape_2d, terms.first()) {
            return Err(StateError::TermField {
                field: format!("model.terms.{}", term.name()),
                problem: "absent with ape_2d (optional terms are for the 3D model)".into(),
            });
        }
        Ok(terms)
    }

    fn validate_cells(&self) -> Result<(), StateError> {
        let Some(q) = &self.qa0_cells else { return Ok(()) };
        if self.ape_2d {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "absent with ape_2d (per-cell targets are for the 3D model)",
            });
        }
        if q.is_empty() || q.len() > crate::state::MAX_CELLS {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "one value per cell (1 to 2^20 values)",
            });
        }
        if let Some(&bad) = q.iter().find(|x| !(x.is_finite() && (0.0..=crate::terms::MAX_QA0).contains(*x))) {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: bad,
                allowed: "values from 0 to 100 (the regular hexagon's q is 3.72)",
            });
        }
        Ok(())
    }

    /// Checks the model against the tissue it acts on: one `qa0_cells` value per cell.
    pub fn check_tissue(&self, tissue: &Tissue) -> Result<(), StateError> {
        match &self.qa0_cells {
            Some(q) if q.len() != tissue.n_cells() => Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "exactly one value per cell of the tissue",
            }),
            _ => Ok(()),
        }
    }

    /// The energy of every cell, per component of the 3D model (`lateral`: half its lateral
    /// faces' area, each face shared by two cells; `perimeter`; `volume`; `line_tension`: half
    /// of each of its junctions' `γ (l_a + l_b)`), in cell order; they sum to the model's
    /// component energies. The small-angle repulsion acts on corners and is left out. `None`
    /// for the 2D APE model.
    pub fn cell_energies(&self, tissue: &Tissue) -> Result<Option<Vec<CellEnergy>>, StateError> {
        use crate::terms::Component;
        if self.ape_2d {
            return Ok(None);
        }
        self.params().validate()?;
        self.validate_cells()?;
        self.check_tissue(tissue)?;
        let h0 = tissue.h0();
        let cells: Vec<_> = (0..tissue.n_cells()).map(|c| crate::geometry::measure_cell(tissue, c)).collect();
        let mut out = vec![(Component::Lateral.name(), cells.iter().map(|g| 0.5 * g.lateral_area).collect())];
        if self.kp > 0.0 {
            let p0 = |c: usize| {
                let qa0 = self.qa0_cells.as_ref().map_or(self.qa0, |q| q[c]);
                MonolayerParams { qa0, ..self.params() }.target_perimeter(h0)
            };
            let w = cells.iter().enumerate().map(|(c, g)| self.kp * (g.apical_perimeter - p0(c)).powi(2)).collect();
            out.push((Component::Perimeter.name(), w));
        }
        if self.kv > 0.0 {
            out.push((Component::Volume.name(), cells.iter().map(|g| self.kv * (g.volume - 1.0).powi(2)).collect()));
        }
        if self.line_tension {
            let mut w = vec![0.0; tissue.n_cells()];
            if let Some(gamma) = tissue.junction_tensions() {
                let lengths = crate::dynamics::junction_edge_lengths(tissue);
                for ((j, g), [la, lb]) in tissue.topology().junctions.iter().zip(gamma).zip(lengths) {
                    for c in j.cells {
                        w[c as usize] += 0.5 * g * (la + lb);
                    }
                }
            }
            out.push((Component::LineTension.name(), w));
        }
        for (term, values) in self.optional_terms()? {
            out.push((term.name(), term.cell_energies(&values, h0, &cells)));
        }
        Ok(Some(out))
    }
}

/// How a stage integrates (its home is [`crate::dynamics`]; re-exported here, where scenes name it).
pub use crate::dynamics::Integrator;

/// One stage of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// The integrator.
    pub integrator: Integrator,
    /// T1 transitions during the stage (Euler only): `t1 = true` for the paper's settings, a
    /// table to change some; absent or `false` = fixed topology.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "t1_field")]
    #[schemars(with = "Option<T1Field>")]
    pub t1: Option<T1Settings>,
    /// Line-tension noise during the stage (Euler only): Ornstein–Uhlenbeck tensions on every
    /// junction, the energy `γ (l_a + l_b)` acting while the stage runs (docs/model.md §2);
    /// absent = none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<crate::dynamics::LineTensionNoise>,
    /// Resolve every pending 4-fold column at the end of the stage.
    #[serde(default)]
    pub resolve_four_fold: bool,
    /// How often an Euler stage that the stability guard stops is restarted from its initial
    /// state with Δt halved. The paper's Δt = 10⁻³ is
    /// beyond the local stability limit when the small-angle term acts on a sharp corner with
    /// short edges (measured at q_a0 = 3.81 on the disordered 144-cell tissue); the Δt used is
    /// in the stage's report. Unit: count. Allowed: 0 to 20.
    #[serde(default = "default_halvings")]
    pub halvings: u32,
    /// A FIRE stage that stalls short of its tolerance ends with the state it reached instead of
    /// failing the run; its report's `max_force` says how far it got. For studies that measure
    /// what a tolerance buys (the cost study), where a stall is a result, not an accident.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub allow_unconverged: bool,
}

fn default_halvings() -> u32 {
    crate::dynamics::HALVINGS
}

/// How a scene may write a stage's `t1`: a switch for the paper's settings, or the settings.
#[derive(Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)] // read by serde and schemars only
enum T1Field {
    /// `true` for the paper's T1 settings, `false` for none.
    Switch(bool),
    /// The settings (each field defaults to the paper's).
    Settings(T1Settings),
}

fn t1_field<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<T1Settings>, D::Error> {
    Ok(match T1Field::deserialize(d)? {
        T1Field::Switch(true) => Some(T1Settings::default()),
        T1Field::Switch(false) => None,
        T1Field::Settings(s) => Some(s),
    })
}

/// A measurement on the scene's final state (docs/model.md §5 mechanics); at fixed topology.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Protocol {
    /// Pure shear `x → ξx, y → y/ξ` at each strain, relaxed, Δw per term, harmonic fit.
    PureShear {
        /// The strains ξ. Unit: dimensionless. Allowed: at least 3, each in (0.5, 2), spread
        /// enough for a harmonic fit (condition number at most 10⁴).
        strains: Vec<f64>,
        /// How every state is relaxed (the reference too).
        relax: Integrator,
    },
    /// T1 barriers of `junctions` junctions drawn with `seed`.
    T1Barrier {
        /// How many junctions. Unit: count. Allowed: 1 to the tissue's number of junctions.
        junctions: usize,
        /// Seed of the draw (ChaCha8). Allowed: 0 to 2⁶⁴ − 1.
        seed: u64,
        /// How every state is relaxed (the reference too).
        relax: Integrator,
    },
    /// The linear-response shear modulus and the zero modes of the relaxed state
    /// ([`crate::protocols::linear_response`]).
    LinearResponse {
        /// How the state is relaxed first (its held edges become constraints).
        relax: Integrator,
    },
}

/// What a [`Protocol`] measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Measurement {
    /// Pure shear.
    PureShear(crate::protocols::mechanics::ShearResult),
    /// T1 barriers.
    T1Barrier(crate::protocols::mechanics::BarrierResult),
    /// Linear response.
    LinearResponse(crate::protocols::linear_response::LinearResponseResult),
}

/// A complete simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Seed of the scene's own random numbers: T1 bookkeeping and line-tension noise of its
    /// stages (ChaCha8). The tissue source's `seed` is another: it makes the initial tissue.
    /// Allowed: 0 to 2⁶⁴ − 1.
    #[serde(default)]
    pub seed: u64,
    /// Initial tissue.
    pub tissue: TissueSource,
    /// Rescale the initial tissue to this height (docs/model.md §4), keeping every cell's
    /// volume, if set. Unit: length. Allowed: 10⁻³ to 10³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rescale_h0: Option<f64>,
    /// Energy terms.
    pub model: ModelSpec,
    /// Stages, run in order.
    #[serde(default)]
    pub stages: Vec<Stage>,
    /// A measurement on the final state, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub protocol: Option<Protocol>,
}

/// What a scene does to its tissue: everything of a [`Scene`] but where the tissue comes from.
/// [`Procedure::run`] applies it to any tissue in memory (a state file's, one made in Python);
/// a scene's own is [`Scene::procedure`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Procedure<'a> {
    /// Seed of the procedure's random numbers (T1 bookkeeping, barrier junction draws).
    pub seed: u64,
    /// Rescale the tissue to this height first, if set.
    pub rescale_h0: Option<f64>,
    /// Energy terms.
    pub model: &'a ModelSpec,
    /// Stages, run in order.
    pub stages: &'a [Stage],
    /// A measurement on the final state, if any.
    pub protocol: Option<&'a Protocol>,
}

/// What a scene produced: the reduced observables and the final state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Shape summary of the initial tissue (after any height rescaling), e.g. its ρ.
    pub initial: ShapeSummary,
    /// Shape summary of the final tissue.
    pub shape: ShapeSummary,
    /// Reported energy per component at the end.
    pub energies: Vec<(String, f64)>,
    /// Reported total energy at the end.
    pub energy: f64,
    /// One report per stage.
    pub stages: Vec<RelaxReport>,
    /// T1 transitions over all stages.
    pub t1_count: u64,
    /// 4-fold columns left at the end.
    pub four_fold: usize,
    /// Cells with self-overlapping apical polygons at the end.
    pub self_overlapping: usize,
    /// The final state.
    pub state: StateFile,
    /// What the scene's protocol measured, if it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement: Option<Measurement>,
}

impl Procedure<'_> {
    /// The energy components its stages evaluate, in the order of their energies: the model's,
    /// then `line_tension` if a stage has noise (that stage adds the term).
    pub fn components(&self, h0: f64) -> Result<Vec<&'static str>, StateError> {
        let mut names = self.model.build(h0)?.term_names();
        if self.stages.iter().any(|s| s.noise.is_some()) {
            names.push(crate::terms::Component::LineTension.name());
        }
        Ok(names)
    }
}

impl Scene {
    /// Parses a scene from TOML; errors name the offending field.
    pub fn from_toml(text: &str) -> Result<Self> {
        let s: Scene = toml::from_str(text).context("invalid scene")?;
        s.validate()?;
        Ok(s)
    }

    /// Pins the state files the scene starts from (its own tissue and, recursively, the scenes
    /// it starts from): a relative `tissue.path` becomes relative to `base` (a scene file's
    /// folder; `None` leaves it relative to the working directory), and a missing
    /// `tissue.sha256` is filled in from the file, so that the cache key follows the content.
    pub fn pin_state_files(&mut self, base: Option<&std::path::Path>) -> Result<()> {
        match &mut self.tissue {
            TissueSource::State { path, sha256 } => {
                if let Some(base) = base.filter(|_| path.is_relative()) {
                    *path = base.join(&*path);
                }
                if sha256.is_empty() {
                    *sha256 = crate::io_util::sha256_hex(&read_state_bytes(path)?);
                }
                Ok(())
            }
            TissueSource::Relaxed { scene } => scene.pin_state_files(base),
            _ => Ok(()),
        }
    }

    /// What the scene does to its tissue.
    pub fn procedure(&self) -> Procedure<'_> {
        Procedure {
            seed: self.seed,
            rescale_h0: self.rescale_h0,
            model: &self.model,
            stages: &self.stages,
            protocol: self.protocol.as_ref(),
        }
    }

    /// Every integrator the scene relaxes with: those of the scene it starts from (recursively),
    /// then its stages', then its protocol's.
    pub fn integrators(&self) -> Vec<Integrator> {
        let mut out = match &self.tissue {
            TissueSource::Relaxed { scene } => scene.integrators(),
            _ => Vec::new(),
        };
        out.extend(self.stages.iter().map(|s| s.integrator));
        if let Some(
            Protocol::PureShear { relax, .. } | Protocol::T1Barrier { relax, .. } | Protocol::LinearResponse { relax },
        ) = &self.protocol
        {
            out.push(*relax);
        }
        out
    }

    /// Whether any stage, the protocol, or a scene this one starts from minimises with FIRE.
    pub fn uses_fire(&self) -> bool {
        self.integrators().iter().any(|i| matches!(i, Integrator::Fire { .. }))
    }

    /// The scene as TOML (the canonical text its cache key hashes).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scene is plain data")
    }

    /// A one-line description for messages: tissue, height and the model's parameters.
    pub fn describe(&self) -> String {
        let tissue = match &self.tissue {
            TissueSource::Honeycomb { nx, ny, jitter, .. } => format!("honeycomb {nx}x{ny}, jitter {jitter}"),
            TissueSource::Disorder(d) => format!("disorder {}x{}, sigma {}, t {}", d.nx, d.ny, d.sigma, d.time),
            TissueSource::Relaxed { scene } => format!("end of [{}]", scene.describe()),
            TissueSource::State { path, .. } => format!("state {}", path.display()),
        };
        let m = &self.model;
        let protocol = match &self.protocol {
            None => String::new(),
            Some(Protocol::PureShear { strains, .. }) => format!(", pure shear at {} strains", strains.len()),
            Some(Protocol::T1Barrier { junctions, .. }) => format!(", T1 barriers of {junctions} junctions"),
            Some(Protocol::LinearResponse { .. }) => ", linear response".to_string(),
        };
        let terms: String = m.terms.keys().map(|t| format!(", {t}")).collect();
        format!(
            "{tissue}, h0 {}, kp {}, kv {}, qa0 {}{}{}{terms}{protocol}",
            self.rescale_h0.map_or("as generated".into(), |h| h.to_string()),
            m.kp,
            m.kv,
            m.qa0,
            if m.small_angle.is_some() { ", small-angle term" } else { "" },
            if m.ape_2d { ", 2D APE" } else { "" }
        )
    }
}

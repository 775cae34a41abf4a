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

mod model;
pub mod reference;
mod run;
pub mod sweep;
mod validate;

use crate::dynamics::{RelaxReport, T1Settings};
use crate::error::StateError;
use crate::observables::{self_overlapping_cells, ShapeSummary};
use crate::protocols::{generate_disorder, rescale_height, DisorderSpec};
use crate::state::{honeycomb, HoneycombSpec, StateFile, Tissue};
use crate::terms::{Component, Energies};
use anyhow::{Context, Result};
pub use model::{AngleSpec, CellEnergy, ModelSpec};
use serde::{Deserialize, Serialize};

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
    /// Its level in the job graph, if a job makes it (a tissue built on the spot, a honeycomb
    /// or a state file, is none): a disorder tissue 0, a scene's end state the level of that
    /// scene's run. A job needs only jobs of lower levels.
    pub fn level(&self) -> Option<u32> {
        match self {
            TissueSource::Honeycomb { .. } | TissueSource::State { .. } => None,
            TissueSource::Disorder(_) => Some(0),
            TissueSource::Relaxed { scene } => Some(scene.level()),
        }
    }

    /// The jobs that make this tissue, innermost first: a disorder tissue or a scene's end
    /// state, then each scene's end state the next one's scene starts from; itself last (none for
    /// a tissue built on the spot).
    pub fn preparations(&self) -> Vec<&TissueSource> {
        let mut chain = Vec::new();
        let mut source = self;
        loop {
            match source {
                TissueSource::Honeycomb { .. } | TissueSource::State { .. } => break,
                TissueSource::Disorder(_) => {
                    chain.push(source);
                    break;
                }
                TissueSource::Relaxed { scene } => {
                    chain.push(source);
                    source = &scene.tissue;
                }
            }
        }
        chain.reverse();
        chain
    }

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

/// The most Δt halvings a stage may ask for.
pub const MAX_HALVINGS: u32 = 20;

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
    pub energies: Energies,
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
    pub fn components(&self, h0: f64) -> Result<Vec<Component>, StateError> {
        let mut components = self.model.build(h0)?.components().to_vec();
        if self.stages.iter().any(|s| s.noise.is_some()) {
            components.push(Component::LineTension);
        }
        Ok(components)
    }
}

impl Scene {
    /// The level of its run in the job graph: one above the job that makes its tissue, 0 for a
    /// tissue built on the spot ([`TissueSource::level`]).
    pub fn level(&self) -> u32 {
        self.tissue.level().map_or(0, |l| l + 1)
    }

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

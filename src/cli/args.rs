//! The arguments of every command, and the checks and look-ups they share.

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use monolayer::terms::{Model, MonolayerParams};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `monolayer honeycomb`.
#[derive(Args)]
pub struct HoneycombArgs {
    /// Cells along x (>= 3).
    #[arg(long, allow_negative_numbers = true, default_value_t = 12)]
    pub nx: usize,
    /// Rows of cells along y (even, >= 4).
    #[arg(long, allow_negative_numbers = true, default_value_t = 12)]
    pub ny: usize,
    /// Tissue height h0.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.5)]
    pub h0: f64,
    /// Perturb every coordinate uniformly in ±J.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub jitter: f64,
    /// Seed of the perturbation (ChaCha8).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
    pub seed: u64,
    /// Output state file.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Arguments of `monolayer disorder`.
#[derive(Args)]
pub struct DisorderArgs {
    /// Cells along x.
    #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
    pub nx: usize,
    /// Rows along y (even).
    #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
    pub ny: usize,
    /// Stationary σ of the line tensions (0.35 disordered, 0.05 ordered).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.35)]
    pub sigma: f64,
    /// Run time.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub t: f64,
    /// Euler time step.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1e-3)]
    pub dt: f64,
    /// Seed of the noise (ChaCha8).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// Rescale the result to this height (generated at h0 = 1.5).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.5)]
    pub h0: f64,
    /// Output state file.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Arguments of `monolayer scene`.
#[derive(Args)]
pub struct SceneArgs {
    /// Scene files (a sweep prints every point).
    #[arg(required_unless_present_any = ["schema", "reference"])]
    pub files: Vec<PathBuf>,
    /// Print the JSON Schema of a scene file.
    #[arg(long, conflicts_with_all = ["files", "reference"])]
    pub schema: bool,
    /// Print the scene reference (Markdown: every field's type, default, unit and allowed
    /// range; `docs/scene-reference.md`).
    #[arg(long, conflicts_with = "files")]
    pub reference: bool,
}

/// Arguments of `monolayer run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scene files (a file with a `[sweep]` table stands for every scene of its sweep).
    pub scenes: Vec<PathBuf>,
    /// Scene file (the same as a positional one; may repeat).
    #[arg(long = "scene")]
    pub scene: Vec<PathBuf>,
    /// A plan written by `monolayer plan` or `monolayer slurm`.
    #[arg(long, requires = "index", conflicts_with_all = ["scenes", "scene"])]
    pub plan: Option<PathBuf>,
    /// The plan line to execute (from 0; comment lines do not count).
    #[arg(long, requires = "plan")]
    pub index: Option<usize>,
    /// Cache folder.
    #[arg(long, default_value = "cache")]
    pub cache: PathBuf,
    /// Recompute even if cached.
    #[arg(long, conflicts_with = "plan")]
    pub force: bool,
    /// Parallel runs (results are identical to a serial run).
    #[arg(long, allow_negative_numbers = true, default_value_t = 2)]
    pub jobs: usize,
    /// Print one JSON object per scene (file, key and the run's reduced observables).
    #[arg(long, conflicts_with = "plan")]
    pub json: bool,
    /// Run one scene outside the cache and write its stages as a VTK time series into this
    /// folder (frame_NNNNNN.vtu, trajectory.pvd).
    #[arg(long, conflicts_with_all = ["plan", "force"])]
    pub trajectory: Option<PathBuf>,
    /// Run one scene outside the cache and write observables over time to this CSV file: every
    /// `--every` steps (FIRE: iterations) of its stages, the energy (total and per component), max |F|, mean
    /// and sd of q_a and q_b, ρ and the topology edits so far (docs/data.md).
    #[arg(long, conflicts_with_all = ["plan", "force", "trajectory"])]
    pub series: Option<PathBuf>,
    /// Write one table of the scenes run (a sweep's points with their swept fields) to this CSV
    /// file (docs/data.md, *Sweep tables*).
    #[arg(long, conflicts_with_all = ["plan", "trajectory", "series"])]
    pub table: Option<PathBuf>,
    /// With --trajectory: a frame every this many Euler steps (and each stage's end); with
    /// --series: a row every this many Euler steps.
    #[arg(long, default_value_t = 1000)]
    pub every: u64,
}

/// Arguments of `monolayer plan`.
#[derive(Args)]
pub struct PlanArgs {
    /// Figure ids or groups (`fig1`, `extensions`, `all`), `claims` (the claims report's runs), or
    /// scene files (`*.toml`, sweeps included).
    #[arg(required = true)]
    pub ids: Vec<String>,
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = monolayer::studies::Preset::Quick)]
    pub preset: monolayer::studies::Preset,
    /// Cache folder.
    #[arg(long, default_value = "cache")]
    pub cache: PathBuf,
    /// List every run, cached or not.
    #[arg(long)]
    pub all: bool,
    /// Only the lines of this dependency level (0 first; run the levels in order).
    #[arg(long, allow_negative_numbers = true)]
    pub level: Option<u32>,
    /// Output file (default: standard output).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Arguments of `monolayer slurm`.
#[derive(Args)]
pub struct SlurmArgs {
    /// Figure ids or groups (`fig1`, `extensions`, `all`), `claims` (the claims report's runs), or
    /// scene files (`*.toml`, sweeps included).
    #[arg(required = true)]
    pub ids: Vec<String>,
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = monolayer::studies::Preset::Quick)]
    pub preset: monolayer::studies::Preset,
    /// Cache folder (on a filesystem every node shares).
    #[arg(long, default_value = "cache")]
    pub cache: PathBuf,
    /// Folder of the scripts, the plan and the task logs.
    #[arg(long, default_value = "slurm")]
    pub dir: PathBuf,
    /// Folder the assembly writes the figures to (default: as `figure`, per preset).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Plan every run, cached or not.
    #[arg(long)]
    pub all: bool,
    /// Tasks of one array running at once (`--array=…%MAX`).
    #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
    pub max_parallel: usize,
    /// Tasks per array at most (the cluster's MaxArraySize); longer levels are split.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000)]
    pub max_array: usize,
    /// Wall time per task (SLURM format), instead of the estimate.
    #[arg(long)]
    pub time: Option<String>,
    /// Memory per task.
    #[arg(long, default_value = "1G")]
    pub mem: String,
    /// Safety factor on the estimated time per task.
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    pub safety: f64,
    /// Seconds per cell-evaluation for the estimate (default: calibrated from the cache's
    /// recorded wall times, else 1.5e-7).
    #[arg(long, allow_negative_numbers = true)]
    pub seconds_per_work: Option<f64>,
    /// Partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Account.
    #[arg(long)]
    pub account: Option<String>,
    /// Further #SBATCH option, verbatim (may repeat), e.g. `--sbatch=--qos=short`.
    #[arg(long = "sbatch")]
    pub extra: Vec<String>,
    /// The monolayer binary the tasks run (default: this one).
    #[arg(long)]
    pub binary: Option<PathBuf>,
}

/// Arguments of `monolayer figure`.
#[derive(Args)]
pub struct FigureArgs {
    /// Figure ids, groups (`fig1` = Fig. 1 a–i) or `all`.
    pub ids: Vec<String>,
    /// List the figures, their runs per preset and last build; with an ID, that figure's
    /// scenes at the preset.
    #[arg(long)]
    pub list: bool,
    #[command(flatten)]
    pub build: BuildArgs,
    /// Recompute cached runs.
    #[arg(long, conflicts_with = "cache_only")]
    pub force: bool,
    /// Print one JSON object per figure (its SVG and tables) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `monolayer claims`.
#[derive(Args)]
pub struct ClaimsArgs {
    #[command(flatten)]
    pub build: BuildArgs,
}

/// Arguments of `monolayer hard-case`.
#[derive(Args)]
pub struct HardCaseArgs {
    /// The case; omit to list them.
    pub name: Option<String>,
    /// Seed of the disordered start.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
}

/// Arguments of `monolayer energy`.
#[derive(Args)]
pub struct EnergyArgs {
    /// State file.
    pub state: PathBuf,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print JSON, including the forces −∇w (same layout as `columns`).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `monolayer export`.
#[derive(Args)]
pub struct ExportArgs {
    /// State file (or --scene, or --key).
    pub state: Option<PathBuf>,
    /// A scene file: export the end state of its run in the cache.
    #[arg(long, conflicts_with_all = ["state", "key"])]
    pub scene: Option<PathBuf>,
    /// A run's cache key (a file name in CACHE/runs without .json).
    #[arg(long, conflicts_with = "state")]
    pub key: Option<String>,
    /// Cache folder (with --scene or --key).
    #[arg(long, default_value = "cache")]
    pub cache: PathBuf,
    /// For a state file: the apical target shape index q_a0, which adds per-cell energies.
    /// Without it, the model `relax` recorded in the state's provenance is used, if there is one
    /// (a run's scene supplies its own model).
    #[arg(long, allow_negative_numbers = true)]
    pub qa0: Option<f64>,
    /// For a state file with --qa0: the apical perimeter modulus k_p [default: 10].
    #[arg(long, allow_negative_numbers = true, requires = "qa0")]
    pub kp: Option<f64>,
    /// For a state file with --qa0: the volume modulus k_V [default: 100].
    #[arg(long, allow_negative_numbers = true, requires = "qa0")]
    pub kv: Option<f64>,
    /// Write every array as text instead of compressed binary (about ten times larger).
    #[arg(long)]
    pub ascii: bool,
    /// Output .vtu file.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Arguments of `monolayer relax`.
#[derive(Args)]
pub struct RelaxArgs {
    /// State file.
    pub state: PathBuf,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Euler)]
    pub integrator: IntegratorArg,
    /// Euler time step Δt.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1e-3)]
    pub dt: f64,
    /// Euler relaxation time t.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub t: f64,
    /// FIRE tolerance on max |force| of any point.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1e-8)]
    pub ftol: f64,
    /// FIRE iteration budget.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1_000_000)]
    pub max_steps: u64,
    /// Euler with T1 transitions (the paper's settings: a junction below 0.01 merges into a
    /// 4-fold column that splits 0.001 apart after t = 0.02); 4-fold columns still pending at
    /// the end are split. Without it the topology is fixed.
    #[arg(long)]
    pub t1: bool,
    /// Euler with line-tension noise of this stationary σ: Ornstein–Uhlenbeck tensions on every
    /// junction (docs/model.md §2), their energy γ (l_a + l_b) acting during the run; the
    /// tensions are written with the state. 0 (the default) = none.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub sigma: f64,
    /// With --sigma: the tensions' correlation time τ_m.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub tau: f64,
    /// Seed of the T1 bookkeeping's random choices and of the noise (ChaCha8).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the relaxation as a VTK time series into this folder (frame_NNNNNN.vtu and
    /// trajectory.pvd; Euler only).
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// With --trajectory: a frame every this many steps (and the first and last).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000)]
    pub every: u64,
    /// Print the relaxation's report and the final energies as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Output state file.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// `relax --integrator`: which integrator the command line picks (the scene and protocol
/// integrator with its parameters is `monolayer::dynamics::Integrator`).
#[derive(Clone, Copy, ValueEnum)]
pub enum IntegratorArg {
    Euler,
    Fire,
}

/// Parallel runs asked for with `--jobs`: refused at 0 or above [`MAX_JOBS`], and clamped, with a
/// note on stderr, to the cores this machine has.
pub fn checked_jobs(jobs: usize) -> Result<usize> {
    if jobs == 0 || jobs > MAX_JOBS {
        bail!("--jobs = {jobs} is out of range: 1 to {MAX_JOBS}");
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if jobs > cores {
        eprintln!("--jobs {jobs}: this machine has {cores} cores; running {cores} at a time");
        return Ok(cores);
    }
    Ok(jobs)
}

/// Where a build's runs come from: only the cache, or computed on `--jobs` threads.
pub fn runs_of(cache_only: bool, jobs: usize, force: bool) -> Result<monolayer::cache::Runs> {
    Ok(if cache_only {
        monolayer::cache::Runs::CacheOnly
    } else {
        monolayer::cache::Runs::Compute { jobs: checked_jobs(jobs)?, force }
    })
}

/// The most parallel runs `--jobs` accepts.
pub const MAX_JOBS: usize = 1024;

/// What a build of figures or of the claims report reads and writes.
#[derive(Args)]
pub struct BuildArgs {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = monolayer::studies::Preset::Quick)]
    pub preset: monolayer::studies::Preset,
    /// Cache folder.
    #[arg(long, default_value = "cache")]
    pub cache: PathBuf,
    /// Output folder (default: `figures` for `converged`, `figures/PRESET` for the others, so that
    /// no preset overwrites another's files).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Parallel runs.
    #[arg(long, allow_negative_numbers = true, default_value_t = 2)]
    pub jobs: usize,
    /// Only assemble from the cache (after a cluster run); fail, counting them, if runs are
    /// missing.
    #[arg(long)]
    pub cache_only: bool,
}

#[derive(Args, Clone)]
pub struct ParamArgs {
    /// Apical perimeter modulus k_p.
    #[arg(long, allow_negative_numbers = true, default_value_t = monolayer::terms::PAPER_KP)]
    pub kp: f64,
    /// Volume modulus k_V.
    #[arg(long, allow_negative_numbers = true, default_value_t = monolayer::terms::PAPER_KV)]
    pub kv: f64,
    /// Apical target shape index q_a0 (target perimeter q_a0 / sqrt(h0)).
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    pub qa0: f64,
    /// Add the small-angle repulsion (k_α = 1, α0 = 0.05); acts in the dynamics, never reported.
    #[arg(long)]
    pub small_angle: bool,
    /// Add an optional term, `NAME` or `NAME:PARAM=VALUE,...` (`basal_perimeter:kpb=10,qb0=3.8`;
    /// `monolayer scene --reference` lists the terms); left-out parameters take their defaults.
    #[arg(long = "term", value_name = "TERM", value_parser = parse_term)]
    pub terms: Vec<(String, std::collections::BTreeMap<String, f64>)>,
}

/// One `--term NAME[:PARAM=VALUE,...]`; the names and ranges are checked with the model.
fn parse_term(s: &str) -> Result<(String, std::collections::BTreeMap<String, f64>), String> {
    let (name, rest) = s.split_once(':').unwrap_or((s, ""));
    if name.is_empty() {
        return Err("a term needs a name, as in basal_perimeter:kpb=10,qb0=3.8".into());
    }
    let mut params = std::collections::BTreeMap::new();
    for pair in rest.split(',').filter(|p| !p.is_empty()) {
        let (k, v) = pair.split_once('=').ok_or_else(|| format!("{pair:?}: a parameter is PARAM=VALUE"))?;
        let v: f64 = v.trim().parse().map_err(|_| format!("{k} = {v:?}: not a number"))?;
        if params.insert(k.trim().to_string(), v).is_some() {
            return Err(format!("{k} is given twice"));
        }
    }
    Ok((name.to_string(), params))
}

impl ParamArgs {
    pub fn model(&self, h0: f64) -> Result<(MonolayerParams, Model)> {
        for (i, (name, _)) in self.terms.iter().enumerate() {
            if self.terms[..i].iter().any(|(n, _)| n == name) {
                anyhow::bail!("--term {name} is given twice (give each term once, with all its parameters)");
            }
        }
        let spec = monolayer::scene::ModelSpec {
            kp: self.kp,
            kv: self.kv,
            qa0: self.qa0,
            small_angle: self.small_angle.then(monolayer::scene::AngleSpec::default),
            ape_2d: false,
            qa0_cells: None,
            line_tension: false,
            terms: self.term_table(),
        };
        Ok((spec.params(), spec.build(h0)?))
    }

    /// The `--term` options as a `[model.terms]` table, defaults filled in.
    fn term_table(&self) -> monolayer::terms::catalog::TermTable {
        monolayer::terms::catalog::with_defaults(self.terms.iter().cloned().collect())
    }

    pub fn json(&self) -> serde_json::Value {
        let mut m = json!({"kp": self.kp, "kv": self.kv, "qa0": self.qa0, "small_angle": self.small_angle});
        if !self.terms.is_empty() {
            m["terms"] = json!(self.term_table());
        }
        m
    }
}

/// A scene file, parsed and validated, its state files pinned (relative to the scene file's
/// folder); errors name the file.
pub fn read_scene(path: &std::path::Path) -> Result<monolayer::scene::Scene> {
    let mut points = read_scenes(path)?;
    if points.len() != 1 {
        bail!("{}: a sweep of {} scenes where one scene is needed", path.display(), points.len());
    }
    Ok(points.remove(0).scene)
}

/// The scenes of a scene file: its one scene, or every point of its `[sweep]`; state files
/// pinned relative to the file's folder.
pub fn read_scenes(path: &std::path::Path) -> Result<Vec<monolayer::scene::sweep::SweepPoint>> {
    let text = std::fs::read_to_string(path).map_err(|e| anyhow::anyhow!("reading {}: {e}", path.display()))?;
    let mut points = monolayer::scene::sweep::scenes_from_toml(monolayer::io_util::without_bom(&text))
        .map_err(|e| anyhow::anyhow!("{}: {e:#}", path.display()))?;
    for p in &mut points {
        p.scene.pin_state_files(path.parent()).map_err(|e| anyhow::anyhow!("{}: {e:#}", path.display()))?;
    }
    Ok(points)
}

/// Whether a target names a scene file rather than a figure or a group.
pub fn is_scene_file(id: &str) -> bool {
    id.ends_with(".toml") || std::path::Path::new(id).is_file()
}

/// The figures named by ids and groups, each once, in the order given.
pub fn figure_defs(ids: &[String]) -> Result<Vec<&'static monolayer::figures::FigureDef>> {
    let mut defs: Vec<&'static monolayer::figures::FigureDef> = Vec::new();
    for id in ids {
        for d in monolayer::figures::figures(id)? {
            if !defs.iter().any(|e| e.id == d.id) {
                defs.push(d);
            }
        }
    }
    Ok(defs)
}

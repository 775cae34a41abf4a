//! Plans: the work a set of figures needs, one self-contained line per job, for running beyond one
//! machine (a SLURM job array, `xargs -P`, GNU parallel) on top of the [`RunCache`].
//!
//! A job is either a shared initial tissue (disorder generation, cached under `tissues/`) or one
//! scene run (cached under `runs/`). A job's *level* is its depth in the dependency graph: a
//! disorder tissue and a scene that starts from a honeycomb are level 0, a scene that starts from
//! a level-`l` job is level `l + 1` (a mechanics protocol starts from the end state of its
//! preparation, which starts from a disorder tissue: levels 0, 1, 2). Jobs of one level are
//! independent of each other; running the levels in order never computes anything twice.
//!
//! One plan line is `level <TAB> kind <TAB> key <TAB> JSON`, with `kind` `tissue` or `run` and
//! the JSON the whole tissue source or scene, so a line needs nothing but the binary and the
//! cache folder. Lines starting with `#` are comments (the provenance of the plan). The order is
//! stable: by level, then in the order the figures name their scenes. Parsing a line recomputes
//! its key: a plan made by a build with another crate or physics version is refused, since its
//! results would be stored under keys the assembling build never reads.
//!
//! Executing a line ([`Job::execute`]) stores its result through the cache's atomic rename, so any
//! number of processes may run lines (the same line too) on one shared folder at once: the last
//! rename of identical content wins, and a process killed halfway leaves no finished-looking file.
//! A run whose dependency is missing computes it first, so even an unordered execution is correct
//! (only slower).

use crate::cache::RunCache;
use crate::scene::{Integrator, Protocol, Scene, TissueSource};
use crate::studies::{Preset, Target};
use anyhow::{bail, Context, Result};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::ops::Range;

/// One unit of work: a shared initial tissue or a scene run.
#[derive(Clone, Debug, PartialEq)]
pub enum Job {
    /// A disorder tissue shared by the scenes that start from it.
    Tissue(TissueSource),
    /// A scene run (boxed: a scene is several times a tissue source's size).
    Run(Box<Scene>),
}

/// FIRE has no fixed length: its cost estimate assumes this many evaluations per minimisation
/// (the iteration budget `max_steps` is a bound, not an estimate).
pub const FIRE_EVALUATIONS: u64 = 20_000;

/// The cost of a linear-response measurement beyond its first relaxation, in force evaluations
/// of the tissue: the Hessian's probes, the Newton polish and the sparse factorisations. Measured
/// on 1024 3D cells (`benches/linear_response.rs`): the modulus and the zero modes take 0.59 s,
/// 12 000 evaluations of 50 µs; a Newton step about 0.15 s more.
pub const LINEAR_RESPONSE_EVALUATIONS: u64 = 15_000;

/// Where a run's state lies, for its cost: next to a rigidity transition the relaxations creep
/// along soft modes and take far longer than elsewhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Regime {
    /// Any run: FIRE takes [`FIRE_EVALUATIONS`], a linear response [`LINEAR_RESPONSE_EVALUATIONS`]
    /// more.
    #[default]
    Typical,
    /// A bisection's midpoint (and the preparation it starts from): by construction next to the
    /// transition. FIRE runs its whole budget `max_steps`, and a linear response's relaxation
    /// and polish rounds [`NEAR_TRANSITION_POLISH_BUDGETS`] budgets.
    NearTransition,
}

/// FIRE budgets (`max_steps` each) that a linear response's relaxation and its rounds of FIRE and
/// Newton take next to the transition, for the estimate. Measured at `converged` on the 2D
/// bisections' midpoints (30 states per size): 4.0 budgets on average at 1024 cells, 1.5 at 576,
/// 0.14 at 144; the largest size's, so the estimate bounds the smaller ones' from above. Their
/// preparations' FIRE stages took 1.0 budget on average at 576 and 1024 cells.
pub const NEAR_TRANSITION_POLISH_BUDGETS: u64 = 4;

fn integrator_evaluations(i: &Integrator, regime: Regime) -> u64 {
    match (*i, regime) {
        (Integrator::Euler { dt, time }, _) => (time / dt).round() as u64,
        (Integrator::Fire { max_steps, .. }, Regime::Typical) => max_steps.min(FIRE_EVALUATIONS),
        (Integrator::Fire { max_steps, .. }, Regime::NearTransition) => max_steps,
    }
}

/// Cells of the tissue a source starts from.
fn cells(source: &TissueSource) -> usize {
    match source {
        TissueSource::Honeycomb { nx, ny, .. } => nx * ny,
        TissueSource::Disorder(d) => d.nx * d.ny,
        TissueSource::Relaxed { scene } => cells(&scene.tissue),
        // Read for the estimate only; a file that cannot be read fails the run, not the plan.
        TissueSource::State { .. } => source.build().map_or(0, |t| t.n_cells()),
    }
}

/// Force evaluations a scene performs (stages and protocol), estimated without running it.
pub fn scene_evaluations(scene: &Scene) -> u64 {
    scene_evaluations_in(scene, Regime::Typical)
}

/// [`scene_evaluations`] of a run in `regime`.
pub fn scene_evaluations_in(scene: &Scene, regime: Regime) -> u64 {
    let fire = |i: &Integrator| integrator_evaluations(i, regime);
    let stages: u64 = scene.stages.iter().map(|s| fire(&s.integrator)).sum();
    let protocol = match &scene.protocol {
        None => 0,
        // The reference state and every strained state are relaxed.
        Some(Protocol::PureShear { strains, relax }) => (strains.len() as u64 + 1) * fire(relax),
        // The reference, then per junction the contracted and the resolved state.
        Some(Protocol::T1Barrier { junctions, relax, .. }) => (2 * *junctions as u64 + 1) * fire(relax),
        // The relaxation (and next to the transition the polish rounds), then the Hessian's
        // probes and the factorisations, which cost about as much as LINEAR_RESPONSE_EVALUATIONS
        // force evaluations.
        Some(Protocol::LinearResponse { relax }) => {
            let rounds = match regime {
                Regime::Typical => 1,
                Regime::NearTransition => NEAR_TRANSITION_POLISH_BUDGETS,
            };
            rounds * fire(relax) + LINEAR_RESPONSE_EVALUATIONS
        }
    };
    stages + protocol
}

impl Job {
    /// `tissue` or `run`.
    pub fn kind(&self) -> &'static str {
        match self {
            Job::Tissue(_) => "tissue",
            Job::Run(_) => "run",
        }
    }

    /// The cache key of the job's entry.
    pub fn key(&self) -> String {
        match self {
            Job::Tissue(t) => RunCache::tissue_key(t),
            Job::Run(s) => RunCache::key(s),
        }
    }

    /// A one-line description for messages.
    pub fn describe(&self) -> String {
        match self {
            Job::Tissue(TissueSource::Disorder(d)) => {
                format!("disorder {}x{}, sigma {}, t {}, seed {}", d.nx, d.ny, d.sigma, d.time, d.seed)
            }
            Job::Tissue(t) => format!("{t:?}"),
            Job::Run(s) => s.describe(),
        }
    }

    /// Whether the cache holds the job's finished result.
    pub fn is_cached(&self, cache: &RunCache) -> bool {
        match self {
            Job::Tissue(t) => cache.has_tissue(t),
            Job::Run(s) => cache.get(s).is_some(),
        }
    }

    /// Runs the job through the cache; `true` if it computed, `false` if the result was cached.
    pub fn execute(&self, cache: &RunCache) -> Result<bool> {
        match self {
            Job::Tissue(t) => {
                let cached = cache.has_tissue(t);
                cache.tissue(t, false)?;
                Ok(!cached)
            }
            Job::Run(s) => Ok(!cache.run(s, false)?.1),
        }
    }

    /// Work in cell-evaluations (force evaluations × cells): the unit of the time estimates.
    pub fn work(&self) -> f64 {
        self.work_in(Regime::Typical)
    }

    /// [`Job::work`] of a job in `regime`.
    pub fn work_in(&self, regime: Regime) -> f64 {
        match self {
            Job::Tissue(TissueSource::Disorder(d)) => (d.time / d.dt).round() * (d.nx * d.ny) as f64,
            Job::Tissue(_) => 0.0,
            Job::Run(s) => scene_evaluations_in(s, regime) as f64 * cells(&s.tissue) as f64,
        }
    }

    fn json(&self) -> String {
        match self {
            Job::Tissue(t) => serde_json::to_string(t),
            Job::Run(s) => serde_json::to_string(s),
        }
        .expect("plain data")
    }
}

/// One line of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanLine {
    /// Depth in the dependency graph (see the module docs).
    pub level: u32,
    /// The work.
    pub job: Job,
    /// Where the run lies, for its cost estimate (a parsed line is [`Regime::Typical`]).
    pub regime: Regime,
}

impl PlanLine {
    /// The line's estimated work (cell-evaluations) in its regime.
    pub fn work(&self) -> f64 {
        self.job.work_in(self.regime)
    }
}

/// The jobs a set of figures needs, in a stable order (by level, then as the figures name them).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Plan {
    /// The lines; indices count from 0.
    pub lines: Vec<PlanLine>,
}

impl Plan {
    /// The jobs the scenes need: with `all`, every job; otherwise the scenes missing from the
    /// cache and those of their dependencies that are missing too.
    pub fn for_scenes(scenes: &[Scene], cache: &RunCache, all: bool) -> Self {
        let typical: Vec<(Scene, Regime)> = scenes.iter().map(|s| (s.clone(), Regime::Typical)).collect();
        Self::for_scenes_in(&typical, cache, all)
    }

    /// [`Plan::for_scenes`] with each scene's regime; a run's preparation (the scene its tissue
    /// is the end of) is in the run's regime, a shared disorder tissue in none.
    pub fn for_scenes_in(scenes: &[(Scene, Regime)], cache: &RunCache, all: bool) -> Self {
        let mut seen = BTreeSet::new();
        // A job is listed once, and (without `all`) only if the cache lacks it.
        let mut new = |job: &Job| seen.insert(job.key()) && (all || !job.is_cached(cache));
        let mut lines = Vec::new();
        for (s, regime) in scenes {
            let run = Job::Run(Box::new(s.clone()));
            if !new(&run) {
                continue;
            }
            // The run, then the jobs that make its tissue from the outermost in, up to one that
            // is listed or cached already (what it needs is then listed or not needed); listed
            // innermost first. The stable sort by level below keeps the first-appearance order
            // within a level.
            let mut chain = vec![PlanLine { level: s.level(), job: run, regime: *regime }];
            for source in s.tissue.preparations().into_iter().rev() {
                let level = source.level().unwrap_or_default();
                let line = match source {
                    TissueSource::Relaxed { scene } => {
                        PlanLine { level, job: Job::Run(scene.clone()), regime: *regime }
                    }
                    _ => PlanLine { level, job: Job::Tissue(source.clone()), regime: Regime::Typical },
                };
                if !new(&line.job) {
                    break;
                }
                chain.push(line);
            }
            lines.extend(chain.into_iter().rev());
        }
        lines.sort_by_key(|l| l.level);
        Self { lines }
    }

    /// The jobs the targets (figures, the claims report) need at a preset (see
    /// [`Plan::for_scenes`]); for an adaptive target (a bisection) the runs its next round
    /// needs given what the cache holds.
    pub fn for_targets(targets: &[Target], preset: Preset, cache: &RunCache, all: bool) -> Self {
        Self::for_scenes_in(&known_scenes(targets, preset, cache), cache, all)
    }

    /// Only the lines of one level (indices renumbered from 0).
    pub fn level(&self, level: u32) -> Self {
        Self { lines: self.lines.iter().filter(|l| l.level == level).cloned().collect() }
    }

    /// The levels present and the index range of each, in order.
    pub fn levels(&self) -> Vec<(u32, Range<usize>)> {
        let mut out: Vec<(u32, Range<usize>)> = Vec::new();
        for (i, l) in self.lines.iter().enumerate() {
            match out.last_mut() {
                Some((lv, r)) if *lv == l.level => r.end = i + 1,
                _ => out.push((l.level, i..i + 1)),
            }
        }
        out
    }

    /// Number of lines.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether there is nothing to do.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// Number of scene runs (not counting shared tissues).
    pub fn runs(&self) -> usize {
        self.lines.iter().filter(|l| matches!(l.job, Job::Run(_))).count()
    }

    /// The plan as text: `comments` (each prefixed with `# `), a format line, then one line per job.
    pub fn to_text(&self, comments: &[String]) -> String {
        let mut out = String::new();
        for c in comments {
            let _ = writeln!(out, "# {c}");
        }
        let levels: Vec<String> =
            self.levels().iter().map(|(l, r)| format!("level {l}: lines {}-{}", r.start, r.end - 1)).collect();
        let _ = writeln!(
            out,
            "# {} jobs ({} runs); {}",
            self.len(),
            self.runs(),
            if levels.is_empty() { "nothing to do".into() } else { levels.join(", ") }
        );
        let _ = writeln!(
            out,
            "# line: level<TAB>kind<TAB>key<TAB>JSON; run line I with `monolayer run --plan FILE --index I`"
        );
        for l in &self.lines {
            let _ = writeln!(out, "{}\t{}\t{}\t{}", l.level, l.job.kind(), l.job.key(), l.job.json());
        }
        out
    }

    /// Parses a plan; every line's key is checked against this build.
    pub fn parse(text: &str) -> Result<Self> {
        let mut lines = Vec::new();
        for (n, raw) in text.lines().enumerate() {
            if raw.starts_with('#') || raw.trim().is_empty() {
                continue;
            }
            let ctx = || format!("plan line {} (file line {})", lines.len(), n + 1);
            let mut fields = raw.splitn(4, '\t');
            let (Some(level), Some(kind), Some(key), Some(json)) =
                (fields.next(), fields.next(), fields.next(), fields.next())
            else {
                bail!("{}: expected level<TAB>kind<TAB>key<TAB>JSON", ctx());
            };
            let level: u32 = level.parse().with_context(|| format!("{}: level {level:?}", ctx()))?;
            let job = match kind {
                "tissue" => Job::Tissue(serde_json::from_str(json).with_context(ctx)?),
                "run" => {
                    let s: Scene = serde_json::from_str(json).with_context(ctx)?;
                    s.validate().with_context(ctx)?;
                    Job::Run(Box::new(s))
                }
                other => bail!("{}: kind {other:?}, allowed: tissue, run", ctx()),
            };
            if job.key() != key {
                bail!(
                    "{}: the line does not match its key: key {key}, but this build's key of the job is {} \
                     (crate {}, physics {}); the line was edited by hand, or the plan was made by another \
                     version: make it again with this binary",
                    ctx(),
                    job.key(),
                    env!("CARGO_PKG_VERSION"),
                    crate::cache::PHYSICS_VERSION
                );
            }
            lines.push(PlanLine { level, job, regime: Regime::Typical });
        }
        Ok(Self { lines })
    }

    /// Line `index`, or an error naming the allowed range.
    pub fn line(&self, index: usize) -> Result<&PlanLine> {
        match self.lines.get(index) {
            Some(l) => Ok(l),
            None if self.lines.is_empty() => bail!("--index {index}: the plan has no lines"),
            None => bail!("--index {index} is out of range: the plan has lines 0..={}", self.lines.len() - 1),
        }
    }
}

/// The scenes of the targets known at this point, each with its regime: their parts' scenes
/// ([`Regime::Typical`]), and the next round of each adaptive target given what the cache holds
/// (bisection midpoints: [`Regime::NearTransition`]).
pub fn known_scenes(targets: &[Target], preset: Preset, cache: &RunCache) -> Vec<(Scene, Regime)> {
    let lookup = |s: &Scene| cache.get(s);
    let mut scenes: Vec<(Scene, Regime)> =
        targets.iter().flat_map(|t| t.scenes(preset)).map(|s| (s, Regime::Typical)).collect();
    for t in targets {
        // A bisection replays on the cache; what it cannot replay yet is its next round.
        let next = t.next_runs(preset, &lookup).unwrap_or_default();
        scenes.extend(next.into_iter().map(|s| (s, Regime::NearTransition)));
    }
    scenes
}

/// Work (cell-evaluations) of a run next to a transition and of the preparations its tissue
/// comes from (each midpoint has its own; shared disorder tissues are counted with `scenes`).
fn near_transition_work(scene: &Scene) -> f64 {
    let own = Job::Run(Box::new(scene.clone())).work_in(Regime::NearTransition);
    match &scene.tissue {
        TissueSource::Relaxed { scene } => own + near_transition_work(scene),
        _ => own,
    }
}

/// Work (cell-evaluations) that the adaptive targets add beyond their parts' scenes from an
/// empty cache: their expected runs, next to the transition, with their preparations.
pub fn adaptive_work(targets: &[Target], preset: Preset) -> f64 {
    targets.iter().flat_map(|t| t.expected_runs(preset)).map(|s| near_transition_work(&s)).sum()
}

/// Seconds per cell-evaluation assumed when the cache has nothing to calibrate from: the median
/// [`calibrate`] gave, 1.47e-7 s, over the 40 `quick` runs of Fig. 1 d, e and S10 computed with 2
/// jobs on the development machine (2 shared x86-64 cores), integrator, T1 bookkeeping and
/// protocol overhead included; rounded up.
pub const DEFAULT_SECONDS_PER_WORK: f64 = 1.5e-7;

/// Calibrates seconds per cell-evaluation from the cache: the median over the finished entries
/// that recorded their wall time and took at least a second. `None` if fewer than 3 such entries.
pub fn calibrate(cache: &RunCache) -> Option<f64> {
    let mut rates: Vec<f64> = cache
        .timed_runs()
        .into_iter()
        .filter_map(|(scene, w)| {
            let work = Job::Run(Box::new(scene)).work();
            (w >= 1.0 && work > 0.0).then(|| w / work)
        })
        .collect();
    if rates.len() < 3 {
        return None;
    }
    rates.sort_by(f64::total_cmp);
    Some(rates[rates.len() / 2])
}

//! `monolayer`: the command-line front end of the suite.

use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use monolayer::dynamics::{self, EulerSettings, FireSettings, NoHook, Observer, StabilityGuard};
use monolayer::observables::ShapeSummary;
use monolayer::provenance::Provenance;
use monolayer::state::{load_state, save_state};
use monolayer::terms::{Evaluation, Model, MonolayerParams};
use monolayer::{honeycomb, HoneycombSpec, Tissue};
use serde_json::json;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "monolayer",
    version = concat!(env!("CARGO_PKG_VERSION"), " (git ", env!("MONOLAYER_GIT_REV"), ")"),
    about = "3D apicobasal vertex model of epithelial monolayers",
    after_help = "Exit status: 0 success, 1 error, 2 bad command line, 3 a relaxation did not converge (FIRE out of its budget)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write a regular (optionally perturbed) honeycomb state file.
    Honeycomb {
        /// Cells along x (>= 3).
        #[arg(long, allow_negative_numbers = true, default_value_t = 12)]
        nx: usize,
        /// Rows of cells along y (even, >= 4).
        #[arg(long, allow_negative_numbers = true, default_value_t = 12)]
        ny: usize,
        /// Tissue height h0.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1.5)]
        h0: f64,
        /// Perturb every coordinate uniformly in ±J.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
        jitter: f64,
        /// Seed of the perturbation (ChaCha8).
        #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
        seed: u64,
        /// Output state file.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Generate a disordered (or, at small σ, ordered) initial tissue: line-tension noise with T1s.
    Disorder {
        /// Cells along x.
        #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
        nx: usize,
        /// Rows along y (even).
        #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
        ny: usize,
        /// Stationary σ of the line tensions (0.35 disordered, 0.05 ordered).
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.35)]
        sigma: f64,
        /// Run time.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
        t: f64,
        /// Euler time step.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1e-3)]
        dt: f64,
        /// Seed of the noise (ChaCha8).
        #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
        seed: u64,
        /// Rescale the result to this height (generated at h0 = 1.5).
        #[arg(long, allow_negative_numbers = true, default_value_t = 1.5)]
        h0: f64,
        /// Output state file.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Run scenes (TOML files) through the run cache, in parallel, and print their observables;
    /// or, with `--plan FILE --index I`, exactly one line of a plan (a cluster task).
    Run {
        /// Scene files.
        scenes: Vec<PathBuf>,
        /// Scene file (the same as a positional one; may repeat).
        #[arg(long = "scene")]
        scene: Vec<PathBuf>,
        /// A plan written by `monolayer plan` or `monolayer slurm`.
        #[arg(long, requires = "index", conflicts_with_all = ["scenes", "scene"])]
        plan: Option<PathBuf>,
        /// The plan line to execute (from 0; comment lines do not count).
        #[arg(long, requires = "plan")]
        index: Option<usize>,
        /// Cache folder.
        #[arg(long, default_value = "cache")]
        cache: PathBuf,
        /// Recompute even if cached.
        #[arg(long, conflicts_with = "plan")]
        force: bool,
        /// Parallel runs (results are identical to a serial run).
        #[arg(long, allow_negative_numbers = true, default_value_t = 2)]
        jobs: usize,
        /// Print one JSON object per scene (file, key and the run's reduced observables).
        #[arg(long, conflicts_with = "plan")]
        json: bool,
        /// Run one scene outside the cache and write its stages as a VTK time series into this
        /// folder (frame_NNNNNN.vtu, trajectory.pvd).
        #[arg(long, conflicts_with_all = ["plan", "force"])]
        trajectory: Option<PathBuf>,
        /// With --trajectory: a frame every this many Euler steps (and each stage's end).
        #[arg(long, default_value_t = 1000, requires = "trajectory")]
        every: u64,
    },
    /// List the runs figures need that the cache lacks, one self-contained line each, by level.
    Plan {
        /// Figure ids or groups (`fig1`, `all`).
        #[arg(required = true)]
        ids: Vec<String>,
        /// Fidelity preset.
        #[arg(long, value_enum, default_value_t = monolayer::figures::Preset::Quick)]
        preset: monolayer::figures::Preset,
        /// Cache folder.
        #[arg(long, default_value = "cache")]
        cache: PathBuf,
        /// List every run, cached or not.
        #[arg(long)]
        all: bool,
        /// Only the lines of this dependency level (0 first; run the levels in order).
        #[arg(long, allow_negative_numbers = true)]
        level: Option<u32>,
        /// Output file (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Write a SLURM job array for the runs figures need (plan.txt, array.sbatch, submit.sh).
    Slurm {
        /// Figure ids or groups (`fig1`, `all`).
        #[arg(required = true)]
        ids: Vec<String>,
        /// Fidelity preset.
        #[arg(long, value_enum, default_value_t = monolayer::figures::Preset::Quick)]
        preset: monolayer::figures::Preset,
        /// Cache folder (on a filesystem every node shares).
        #[arg(long, default_value = "cache")]
        cache: PathBuf,
        /// Folder of the scripts, the plan and the task logs.
        #[arg(long, default_value = "slurm")]
        dir: PathBuf,
        /// Folder the assembly writes the figures to (default: as `figure`, per preset).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Plan every run, cached or not.
        #[arg(long)]
        all: bool,
        /// Tasks of one array running at once (`--array=…%MAX`).
        #[arg(long, allow_negative_numbers = true, default_value_t = 32)]
        max_parallel: usize,
        /// Tasks per array at most (the cluster's MaxArraySize); longer levels are split.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1000)]
        max_array: usize,
        /// Wall time per task (SLURM format), instead of the estimate.
        #[arg(long)]
        time: Option<String>,
        /// Memory per task.
        #[arg(long, default_value = "1G")]
        mem: String,
        /// Safety factor on the estimated time per task.
        #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
        safety: f64,
        /// Seconds per cell-evaluation for the estimate (default: calibrated from the cache's
        /// recorded wall times, else 1.5e-7).
        #[arg(long, allow_negative_numbers = true)]
        seconds_per_work: Option<f64>,
        /// Partition.
        #[arg(long)]
        partition: Option<String>,
        /// Account.
        #[arg(long)]
        account: Option<String>,
        /// Further #SBATCH option, verbatim (may repeat), e.g. `--sbatch=--qos=short`.
        #[arg(long = "sbatch")]
        extra: Vec<String>,
        /// The monolayer binary the tasks run (default: this one).
        #[arg(long)]
        binary: Option<PathBuf>,
    },
    /// Compute and render a figure (`--list` shows them).
    Figure {
        /// Figure ids, groups (`fig1` = Fig. 1 a–i) or `all`.
        ids: Vec<String>,
        /// List the figures, their runs per preset and last build; with an ID, that figure's
        /// scenes at the preset.
        #[arg(long)]
        list: bool,
        #[command(flatten)]
        build: BuildArgs,
        /// Recompute cached runs.
        #[arg(long, conflicts_with = "cache_only")]
        force: bool,
        /// Print one JSON object per figure (its SVG and tables) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Check the paper's claims 1–11 on a preset's runs and locate the 2D model's rigidity
    /// transition; writes `claims.md` and `claims.json` beside the preset's figures.
    Claims {
        #[command(flatten)]
        build: BuildArgs,
    },
    /// Run a named hard case (numerical stability scene) and print its JSON report.
    HardCase {
        /// The case; omit to list them.
        name: Option<String>,
        /// Seed of the disordered start.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
        seed: u64,
    },
    /// Print the energy per term, mean shape indices and max |force| of a state.
    Energy {
        /// State file.
        state: PathBuf,
        #[command(flatten)]
        params: ParamArgs,
        /// Print JSON, including the forces −∇w (same layout as `columns`).
        #[arg(long)]
        json: bool,
    },
    /// Write a tissue as VTK XML (.vtu, for ParaView, VisIt, meshio): a state file, or the end
    /// state of a cached run named by its scene file or its key.
    Export {
        /// State file (or --scene, or --key).
        state: Option<PathBuf>,
        /// A scene file: export the end state of its run in the cache.
        #[arg(long, conflicts_with_all = ["state", "key"])]
        scene: Option<PathBuf>,
        /// A run's cache key (a file name in CACHE/runs without .json).
        #[arg(long, conflicts_with = "state")]
        key: Option<String>,
        /// Cache folder (with --scene or --key).
        #[arg(long, default_value = "cache")]
        cache: PathBuf,
        /// For a state file: the apical target shape index q_a0, which adds per-cell energies
        /// (a run's scene supplies its own model).
        #[arg(long, allow_negative_numbers = true)]
        qa0: Option<f64>,
        /// For a state file with --qa0: the apical perimeter modulus k_p.
        #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
        kp: f64,
        /// For a state file with --qa0: the volume modulus k_V.
        #[arg(long, allow_negative_numbers = true, default_value_t = 100.0)]
        kv: f64,
        /// Output .vtu file.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Relax a state with explicit Euler (for a time) or FIRE (to a force tolerance).
    Relax {
        /// State file.
        state: PathBuf,
        #[command(flatten)]
        params: ParamArgs,
        /// Integrator.
        #[arg(long, value_enum, default_value_t = IntegratorArg::Euler)]
        integrator: IntegratorArg,
        /// Euler time step Δt.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1e-3)]
        dt: f64,
        /// Euler relaxation time t.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
        t: f64,
        /// FIRE tolerance on max |force| of any point.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1e-8)]
        ftol: f64,
        /// FIRE iteration budget.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1_000_000)]
        max_steps: u64,
        /// Write the relaxation as a VTK time series into this folder (frame_NNNNNNNN.vtu and
        /// trajectory.pvd; Euler only).
        #[arg(long)]
        trajectory: Option<PathBuf>,
        /// With --trajectory: a frame every this many steps (and the first and last).
        #[arg(long, allow_negative_numbers = true, default_value_t = 1000)]
        every: u64,
        /// Print the relaxation's report and the final energies as one JSON object.
        #[arg(long)]
        json: bool,
        /// Output state file.
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// `relax --integrator`: which integrator the command line picks (the scene and protocol
/// integrator with its parameters is `monolayer::dynamics::Integrator`).
#[derive(Clone, Copy, ValueEnum)]
enum IntegratorArg {
    Euler,
    Fire,
}

/// Parallel runs asked for with `--jobs`: refused at 0 or above [`MAX_JOBS`], and clamped, with a
/// note on stderr, to the cores this machine has.
fn checked_jobs(jobs: usize) -> Result<usize> {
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
fn runs_of(cache_only: bool, jobs: usize, force: bool) -> Result<monolayer::figures::Runs> {
    Ok(if cache_only {
        monolayer::figures::Runs::CacheOnly
    } else {
        monolayer::figures::Runs::Compute { jobs: checked_jobs(jobs)?, force }
    })
}

/// The most parallel runs `--jobs` accepts.
const MAX_JOBS: usize = 1024;

/// What a build of figures or of the claims report reads and writes.
#[derive(Args)]
struct BuildArgs {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = monolayer::figures::Preset::Quick)]
    preset: monolayer::figures::Preset,
    /// Cache folder.
    #[arg(long, default_value = "cache")]
    cache: PathBuf,
    /// Output folder (default: `figures` for `converged`, `figures/PRESET` for the others, so that
    /// no preset overwrites another's files).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Parallel runs.
    #[arg(long, allow_negative_numbers = true, default_value_t = 2)]
    jobs: usize,
    /// Only assemble from the cache (after a cluster run); fail, counting them, if runs are
    /// missing.
    #[arg(long)]
    cache_only: bool,
}

#[derive(Args, Clone, Copy)]
struct ParamArgs {
    /// Apical perimeter modulus k_p.
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    kp: f64,
    /// Volume modulus k_V.
    #[arg(long, allow_negative_numbers = true, default_value_t = 100.0)]
    kv: f64,
    /// Apical target shape index q_a0 (target perimeter q_a0 / sqrt(h0)).
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    qa0: f64,
    /// Add the small-angle repulsion (k_α = 1, α0 = 0.05); acts in the dynamics, never reported.
    #[arg(long)]
    small_angle: bool,
}

impl ParamArgs {
    fn model(&self, h0: f64) -> Result<(MonolayerParams, Model)> {
        let spec = monolayer::scene::ModelSpec {
            kp: self.kp,
            kv: self.kv,
            qa0: self.qa0,
            small_angle: self.small_angle.then(monolayer::scene::AngleSpec::default),
            ape_2d: false,
        };
        Ok((spec.params(), spec.build(h0)?))
    }

    fn json(&self) -> serde_json::Value {
        json!({"kp": self.kp, "kv": self.kv, "qa0": self.qa0, "small_angle": self.small_angle})
    }
}

/// A closed stdout (`monolayer figure --list | head -1`) ends the process quietly, as `cat` and
/// ripgrep do, instead of a panic in `println!`: SIGPIPE gets back its default action, which the
/// Rust runtime replaces by "ignore" at start-up.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Exit status when a relaxation did not converge (FIRE out of its budget), so that scripts can
/// tell it from other errors (1) and from a bad command line (2, clap's).
const EXIT_NOT_CONVERGED: u8 = 3;

fn main() -> std::process::ExitCode {
    quiet_on_closed_pipe();
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("Error: {e:?}");
            let not_converged = e.chain().any(|c| {
                matches!(
                    c.downcast_ref::<monolayer::error::DynamicsError>(),
                    Some(monolayer::error::DynamicsError::NotConverged { .. })
                )
            });
            std::process::ExitCode::from(if not_converged { EXIT_NOT_CONVERGED } else { 1 })
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Honeycomb { nx, ny, h0, jitter, seed, output } => {
            let spec = HoneycombSpec { nx, ny, h0, jitter, seed };
            let t = honeycomb(&spec)?;
            let prov =
                Provenance::new("honeycomb", json!({"nx": nx, "ny": ny, "h0": h0, "jitter": jitter, "seed": seed}));
            save_state(&output, &t, Some(prov.to_json()))?;
            eprintln!("wrote {} ({} cells, {} columns)", output.display(), t.n_cells(), t.n_columns());
        }
        Command::Disorder { nx, ny, sigma, t, dt, seed, h0, output } => {
            monolayer::state::check_h0("h0", h0)?;
            let spec = monolayer::protocols::DisorderSpec {
                sigma,
                time: t,
                dt,
                ..monolayer::protocols::DisorderSpec::paper(nx, ny, seed)
            };
            let mut bar = Bar::steps(EulerSettings { dt, time: t, guard: StabilityGuard::default() }.steps());
            let (mut tissue, report) = monolayer::protocols::generate_disorder(&spec, &mut bar)?;
            bar.bar.finish_and_clear();
            if h0 != spec.h0 {
                monolayer::protocols::rescale_height(&mut tissue, h0)?;
            }
            let mut prov = Provenance::new("disorder", json!({"spec": spec, "rescaled_h0": h0})).to_json();
            prov["report"] = serde_json::to_value(&report)?;
            save_state(&output, &tissue, Some(prov))?;
            println!("t1_count   {}", report.t1_count);
            println!("rho        {:.4}", report.shape.rho);
            println!("sides      {:?}", report.shape.side_histogram);
            eprintln!("wrote {}", output.display());
        }
        Command::Run { plan: Some(plan), index: Some(index), cache, .. } => {
            let text =
                std::fs::read_to_string(&plan).map_err(|e| anyhow::anyhow!("reading {}: {e}", plan.display()))?;
            let parsed =
                monolayer::plan::Plan::parse(&text).map_err(|e| anyhow::anyhow!("{}: {e:#}", plan.display()))?;
            let line = parsed.line(index)?;
            let cache = monolayer::cache::RunCache::new(cache);
            cache.check_writable()?;
            let start = std::time::Instant::now();
            let computed = line.job.execute(&cache)?;
            println!(
                "{} {} {} ({}): {} in {:.1} s",
                line.job.kind(),
                index,
                line.job.key(),
                line.job.describe(),
                if computed { "computed" } else { "already cached" },
                start.elapsed().as_secs_f64()
            );
        }
        Command::Run { scenes, scene, cache, force, jobs, json, trajectory, every, .. } => {
            let files: Vec<PathBuf> = scenes.into_iter().chain(scene).collect();
            if files.is_empty() {
                bail!("no scene given: pass scene files (or --scene FILE), or --plan FILE --index I");
            }
            if let Some(dir) = trajectory {
                let [path] = files.as_slice() else {
                    bail!("--trajectory records one scene; {} were given", files.len());
                };
                let scene = read_scene(path)?;
                let cache = monolayer::cache::RunCache::new(cache);
                cache.check_writable()?;
                let tissue = cache.tissue(&scene.tissue, false)?;
                let params = (!scene.model.ape_2d).then(|| scene.model.params());
                let key = monolayer::cache::RunCache::key(&scene);
                let prov = Provenance::new("run --trajectory", json!({"scene": scene, "key": key})).to_json();
                let mut frames = monolayer::vtk::Trajectory::new(&dir, every, params, prov)?;
                let r = scene.run_from(tissue, &mut frames)?;
                let n = frames.finish()?;
                eprintln!("{n} frames; wrote {}", dir.join("trajectory.pvd").display());
                println!(
                    "{}  key {key}  q_a {:.6}  q_b {:.6}  w {:.10}  T1s {}",
                    path.display(),
                    r.shape.qa.mean,
                    r.shape.qb.mean,
                    r.energy,
                    r.t1_count
                );
                return Ok(());
            }
            let jobs = checked_jobs(jobs)?;
            let parsed = files.iter().map(|p| read_scene(p)).collect::<Result<Vec<_>>>()?;
            let cache = monolayer::cache::RunCache::new(cache);
            cache.check_writable()?;
            let bar = Bar::runs(parsed.len() as u64);
            let results = cache.run_all(&parsed, jobs, force, &|scene, s| bar.run_done(scene, s))?;
            bar.bar.finish_and_clear();
            for ((path, scene), r) in files.iter().zip(&parsed).zip(&results) {
                if json {
                    let out = json!({
                        "scene": path.display().to_string(),
                        "key": monolayer::cache::RunCache::key(scene),
                        "shape": r.shape,
                        "energy": r.energy,
                        "energies": r.energies,
                        "t1_count": r.t1_count,
                        "four_fold": r.four_fold,
                        "self_overlapping": r.self_overlapping,
                        "stages": r.stages,
                        "measurement": r.measurement,
                    });
                    println!("{}", serde_json::to_string(&out)?);
                    continue;
                }
                println!(
                    "{}  key {}  q_a {:.6} ± {:.6}  q_b {:.6} ± {:.6}  ρ {:.4}  w {:.10}  T1s {}",
                    path.display(),
                    monolayer::cache::RunCache::key(scene),
                    r.shape.qa.mean,
                    r.shape.qa.sd,
                    r.shape.qb.mean,
                    r.shape.qb.sd,
                    r.shape.rho,
                    r.energy,
                    r.t1_count
                );
            }
        }
        Command::Plan { ids, preset, cache, all, level, output } => {
            let defs = figure_defs(&ids)?;
            let cache = monolayer::cache::RunCache::new(cache);
            let mut plan = monolayer::plan::Plan::for_figures(&defs, preset, &cache, all);
            if let Some(l) = level {
                plan = plan.level(l);
            }
            let rate = monolayer::plan::calibrate(&cache).unwrap_or(monolayer::plan::DEFAULT_SECONDS_PER_WORK);
            let hours = plan.lines.iter().map(|l| l.job.work()).sum::<f64>() * rate / 3600.0 + 0.0;
            let mut comments = plan_comments(&ids, preset, &cache, all, level);
            comments.push(format!("estimated {hours:.3} core-hours at {rate:.3e} s per cell-evaluation"));
            let text = plan.to_text(&comments);
            match output {
                Some(path) => {
                    monolayer::io_util::write_atomic(&path, text.as_bytes())?;
                    eprintln!(
                        "wrote {} ({} jobs, {} runs, about {hours:.2} core-hours)",
                        path.display(),
                        plan.len(),
                        plan.runs()
                    );
                }
                None => {
                    use std::io::Write;
                    // A closed pipe (`plan … | head`) is not an error.
                    match std::io::stdout().write_all(text.as_bytes()) {
                        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
                        r => r?,
                    }
                }
            }
        }
        Command::Slurm {
            ids,
            preset,
            cache,
            dir,
            output,
            all,
            max_parallel,
            max_array,
            time,
            mem,
            safety,
            seconds_per_work,
            partition,
            account,
            extra,
            binary,
        } => {
            let defs = figure_defs(&ids)?;
            let cache = monolayer::cache::RunCache::new(std::path::absolute(&cache)?);
            let plan = monolayer::plan::Plan::for_figures(&defs, preset, &cache, all);
            let calibrated = monolayer::plan::calibrate(&cache);
            let rate = seconds_per_work.or(calibrated).unwrap_or(monolayer::plan::DEFAULT_SECONDS_PER_WORK);
            let options = monolayer::slurm::SlurmOptions {
                max_parallel,
                max_array,
                time,
                mem,
                safety,
                seconds_per_work: rate,
                partition,
                account,
                extra,
                binary: match binary {
                    Some(b) => std::path::absolute(b)?,
                    None => std::env::current_exe()?,
                },
                cache: cache.root().to_path_buf(),
                figures_out: std::path::absolute(output.unwrap_or_else(|| monolayer::figures::default_output(preset)))?,
                workdir: std::env::current_dir()?,
            };
            let mut comments = plan_comments(&ids, preset, &cache, all, None);
            comments.push(format!(
                "time estimate: {rate:.3e} s per cell-evaluation ({}) x safety {safety} + {} s",
                if seconds_per_work.is_some() {
                    "given"
                } else if calibrated.is_some() {
                    "calibrated from the cache"
                } else {
                    "default"
                },
                monolayer::slurm::MARGIN_SECONDS
            ));
            let files = monolayer::slurm::write_scripts(&dir, &plan, &comments, &ids, preset.name(), &options)?;
            println!("wrote {}, {} and {}", files.plan.display(), files.sbatch.display(), files.submit.display());
            for c in &files.chunks {
                println!(
                    "  level {}: plan lines {}-{} ({} tasks), {} per task",
                    c.level,
                    c.offset,
                    c.offset + c.tasks - 1,
                    c.tasks,
                    c.time
                );
            }
            if plan.is_empty() {
                println!("nothing to compute: every run is in the cache");
            }
            println!("submit:   bash {}", files.submit.display());
            println!("assemble: {}", files.assemble);
        }
        Command::Figure { list: true, ids, build: BuildArgs { preset, .. }, .. } if !ids.is_empty() => {
            // The scenes of figures (or groups) at a preset: cache key and description.
            for def in figure_defs(&ids)? {
                let scenes = (def.scenes)(preset);
                println!("{} at {preset:?}: {} runs", def.id, scenes.len());
                for s in scenes {
                    println!("  {}  {}", monolayer::cache::RunCache::key(&s), s.describe());
                }
            }
        }
        Command::Figure { ids, build: BuildArgs { output, preset, .. }, .. } if ids.is_empty() => {
            let output = output.unwrap_or_else(|| monolayer::figures::default_output(preset));
            use monolayer::figures::{distinct_runs, last_build, Preset, EXTRA, FIGURES, GROUPS};
            let presets = [Preset::Smoke, Preset::Quick, Preset::Converged, Preset::Paper];
            println!("{:<8} {:<28} {:<18} content", "id", "runs smoke/quick/conv./paper", "last build");
            for f in FIGURES.iter().chain(EXTRA) {
                let runs: Vec<String> = presets.iter().map(|&p| (f.scenes)(p).len().to_string()).collect();
                let last = last_build(&output, f.id).map_or("-".into(), |(p, s)| format!("{p}, {s:.0} s"));
                println!("{:<8} {:<28} {:<18} {}", f.id, runs.join(" / "), last, f.about);
            }
            let all: Vec<_> = FIGURES.iter().collect();
            let distinct: Vec<String> = presets.iter().map(|&p| distinct_runs(&all, p).to_string()).collect();
            println!(
                "\nthe paper's figures share runs through the cache: {} distinct runs (smoke/quick/converged/paper)",
                distinct.join(" / ")
            );
            for (g, ids) in GROUPS {
                println!("group {g}: {}", ids.join(", "));
            }
            println!("group all: the paper's figures (not the cost study)");
            println!("last build: preset and wall time from the provenance header of {}/ID.csv", output.display());
        }
        Command::Figure { ids, build: BuildArgs { preset, cache, output, jobs, cache_only }, force, json, .. } => {
            let output = output.unwrap_or_else(|| monolayer::figures::default_output(preset));
            let defs = figure_defs(&ids)?;
            let cache = monolayer::cache::RunCache::new(cache);
            if cache_only {
                // Check every figure first, so that nothing is written unless all can be.
                let scenes: Vec<_> = defs.iter().flat_map(|d| (d.scenes)(preset)).collect();
                if let Err(missing) = cache.get_all(&scenes) {
                    let ids: Vec<&str> = ids.iter().map(String::as_str).collect();
                    bail!(monolayer::figures::missing_runs_message(&ids, preset, &cache, missing, scenes.len()));
                }
            } else {
                cache.check_writable()?;
            }
            let runs = runs_of(cache_only, jobs, force)?;
            let n: usize = defs.iter().map(|d| (d.scenes)(preset).len()).sum();
            let bar = Bar::runs(n as u64);
            for def in defs {
                bar.bar.set_message(def.id);
                let (svg, tables) =
                    monolayer::figures::make_figure(def, preset, &cache, runs, &output, &|scene, s| {
                        bar.run_done(scene, s)
                    })?;
                let tables: Vec<String> = tables.iter().map(|p| p.display().to_string()).collect();
                if json {
                    let line =
                        json!({"figure": def.id, "preset": preset, "svg": svg.display().to_string(), "tables": tables});
                    bar.bar.suspend(|| println!("{line}"));
                } else {
                    bar.bar.suspend(|| println!("wrote {} and {}", svg.display(), tables.join(", ")));
                }
            }
            bar.bar.finish_and_clear();
        }
        Command::Claims { build: BuildArgs { preset, cache, output, jobs, cache_only } } => {
            let output = output.unwrap_or_else(|| monolayer::figures::default_output(preset));
            let cache = monolayer::cache::RunCache::new(cache);
            if !cache_only {
                cache.check_writable()?;
            }
            let runs = runs_of(cache_only, jobs, false)?;
            let bar = Bar::runs(monolayer::claims::scenes(preset).len() as u64);
            let report =
                monolayer::claims::write_report(preset, &cache, runs, &output, &|scene, s| bar.run_done(scene, s))?;
            bar.bar.finish_and_clear();
            for c in &report.claims {
                let n = c.checks.iter().filter(|k| k.holds).count();
                println!(
                    "claim {:>2}: {} ({n}/{} checks)",
                    c.number,
                    if c.holds() { "holds" } else { "FAILS" },
                    c.checks.len()
                );
            }
            for t in &report.transitions {
                println!(
                    "2D rigidity transition, seed {}: {:.4} ± {:.4}",
                    t.seed,
                    t.estimate(),
                    0.5 * (t.floppy - t.solid)
                );
            }
            println!("wrote {} and {}", report.markdown.display(), report.json.display());
        }
        Command::HardCase { name: None, .. } => {
            for c in monolayer::protocols::hard_cases::HARD_CASES {
                println!("{:<20} {}", c.name, c.about);
            }
        }
        Command::HardCase { name: Some(name), seed } => {
            let case = monolayer::protocols::hard_cases::hard_case(&name)?;
            let report = case.run(seed)?;
            let prov = Provenance::new("hard-case", json!({"name": name, "seed": seed}));
            println!("{}", serde_json::to_string_pretty(&json!({"report": report, "provenance": prov}))?);
        }
        Command::Energy { state, params, json } => {
            let t = load_state(&state)?;
            let (_, mut model) = params.model(t.h0())?;
            let eval = model.evaluation(&t);
            print_energy(&t, &model, &eval, json)?;
        }
        Command::Export { state, scene, key, cache, qa0, kp, kv, output } => {
            let (tissue, params, source) = if let Some(path) = state {
                let params = qa0.map(|qa0| MonolayerParams { kp, kv, qa0 });
                if let Some(p) = &params {
                    p.validate()?;
                }
                (load_state(&path)?, params, json!({"state": path.display().to_string()}))
            } else {
                let cache = monolayer::cache::RunCache::new(&cache);
                let (scene, result) = match (scene, key) {
                    (Some(path), _) => {
                        let scene = read_scene(&path)?;
                        let result = cache.get(&scene).ok_or_else(|| {
                            anyhow::anyhow!(
                                "{} has no run in {} (run it first: monolayer run {} --cache {})",
                                path.display(),
                                cache.root().display(),
                                path.display(),
                                cache.root().display()
                            )
                        })?;
                        (scene, result)
                    }
                    (None, Some(key)) => cache.get_by_key(&key)?,
                    (None, None) => bail!("export needs a state file, --scene FILE or --key KEY"),
                };
                let params = (!scene.model.ape_2d).then(|| scene.model.params());
                let source = json!({"run": monolayer::cache::RunCache::key(&scene), "scene": scene});
                (result.state.into_tissue()?, params, source)
            };
            if output.extension().is_none_or(|e| e != "vtu") {
                bail!("--output {}: the file name must end in .vtu", output.display());
            }
            let prov = Provenance::new("export", json!({"source": source, "model": params})).to_json();
            let doc = monolayer::vtk::vtu(&tissue, params.as_ref(), &prov);
            monolayer::io_util::write_atomic(&output, doc.as_bytes())?;
            eprintln!("{} cells; wrote {}", tissue.n_cells(), output.display());
        }
        Command::Relax {
            state,
            params,
            integrator,
            dt,
            t,
            ftol,
            max_steps,
            trajectory,
            every,
            json: as_json,
            output,
        } => {
            let mut tissue = load_state(&state)?;
            let (model_params, mut model) = params.model(tissue.h0())?;
            if trajectory.is_some() && every == 0 {
                bail!("--every 0: a frame needs at least one step between frames (allowed: >= 1)");
            }
            let (report, settings) = match integrator {
                IntegratorArg::Euler => {
                    let s = EulerSettings { dt, time: t, guard: StabilityGuard::default() };
                    s.validate()?;
                    let mut bar = Bar::steps(s.steps());
                    let r = match &trajectory {
                        None => dynamics::euler(&mut tissue, &mut model, &s, &mut NoHook, &mut bar)?,
                        Some(dir) => {
                            let prov = Provenance::new(
                                "relax --trajectory",
                                json!({"input": state.display().to_string(), "model": params.json(), "dt": dt, "t": t}),
                            )
                            .to_json();
                            let mut frames = monolayer::vtk::Trajectory::new(dir, every, Some(model_params), prov)?;
                            let mut stepper = dynamics::EulerStepper::new(&mut tissue, &mut model, &s, &mut NoHook)?;
                            frames.frame(&tissue, 0, 0.0)?;
                            for i in 1..=s.steps() {
                                stepper.step(&mut tissue, &mut model, &mut NoHook)?;
                                bar.observe(i, stepper.time(), stepper.evaluation());
                                if i % every == 0 || i == s.steps() {
                                    frames.frame(&tissue, i, stepper.time())?;
                                }
                            }
                            let n = frames.finish()?;
                            eprintln!("{n} frames; wrote {}", dir.join("trajectory.pvd").display());
                            stepper.report(&model)
                        }
                    };
                    bar.bar.finish_and_clear();
                    (r, json!({"integrator": "euler", "dt": dt, "t": t}))
                }
                IntegratorArg::Fire if trajectory.is_some() => {
                    bail!("--trajectory records Euler steps; use --integrator euler (or export the FIRE result)")
                }
                IntegratorArg::Fire => {
                    let s = FireSettings { ftol, max_steps, ..FireSettings::default() };
                    s.validate()?;
                    let mut bar = Bar::spinner();
                    let r = dynamics::fire(&mut tissue, &mut model, &s, &mut bar)?;
                    bar.bar.finish_and_clear();
                    (r, json!({"integrator": "fire", "ftol": ftol, "settings": s}))
                }
            };
            let mut parameters = json!({"input": state.display().to_string(), "model": params.json()});
            parameters["relaxation"] = settings;
            let mut prov = Provenance::new("relax", parameters).to_json();
            prov["report"] = serde_json::to_value(&report)?;
            save_state(&output, &tissue, Some(prov))?;
            eprintln!(
                "{}: {} steps, {} evaluations, max |F| = {:.3e}; wrote {}",
                report.integrator,
                report.steps,
                report.evaluations,
                report.max_force,
                output.display()
            );
            let eval = model.evaluation(&tissue);
            if as_json {
                let shape = ShapeSummary::of(&tissue);
                let energies: serde_json::Map<String, serde_json::Value> =
                    model.reported_energies(&eval).into_iter().map(|(k, v)| (k, json!(v))).collect();
                let out = json!({
                    "output": output.display().to_string(),
                    "report": report,
                    "energies": energies,
                    "total": eval.reported,
                    "shape": shape,
                    "max_force": eval.max_force(),
                });
                println!("{}", serde_json::to_string(&out)?);
                if !eval.reported.is_finite() {
                    bail!("the energy is not finite");
                }
            } else {
                print_energy(&tissue, &model, &eval, false)?;
            }
        }
    }
    Ok(())
}

/// A scene file, parsed and validated; errors name the file.
fn read_scene(path: &std::path::Path) -> Result<monolayer::scene::Scene> {
    let text = std::fs::read_to_string(path).map_err(|e| anyhow::anyhow!("reading {}: {e}", path.display()))?;
    monolayer::scene::Scene::from_toml(&text).map_err(|e| anyhow::anyhow!("{}: {e:#}", path.display()))
}

/// The figures named by ids and groups, each once, in the order given.
fn figure_defs(ids: &[String]) -> Result<Vec<&'static monolayer::figures::FigureDef>> {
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

/// The provenance lines of a plan.
fn plan_comments(
    ids: &[String],
    preset: monolayer::figures::Preset,
    cache: &monolayer::cache::RunCache,
    all: bool,
    level: Option<u32>,
) -> Vec<String> {
    let (crate_version, git) = monolayer::provenance::code_version();
    vec![
        format!(
            "monolayer plan of {} at preset {}; {}{}",
            ids.join(" "),
            preset.name(),
            if all { "every run" } else { "the runs the cache lacks" },
            level.map_or(String::new(), |l| format!(", level {l} only"))
        ),
        format!(
            "cache {}; crate {crate_version}, physics {}, git {git}",
            cache.root().display(),
            monolayer::cache::PHYSICS_VERSION
        ),
    ]
}

fn print_energy(t: &Tissue, model: &Model, eval: &Evaluation, as_json: bool) -> Result<()> {
    let shape = ShapeSummary::of(t);
    let terms = ["lateral", "perimeter", "volume"];
    if as_json {
        let mut out = serde_json::Map::new();
        for name in terms {
            out.insert(name.into(), json!(model.term_energy(eval, name)));
        }
        out.insert("total".into(), json!(eval.reported));
        out.insert("mean_qa".into(), json!(shape.qa.mean));
        out.insert("mean_qb".into(), json!(shape.qb.mean));
        out.insert("max_force".into(), json!(eval.max_force()));
        let forces: Vec<[f64; 4]> = eval.gradient.iter().map(|g| g.map(|x| -x)).collect();
        out.insert("forces".into(), json!(forces));
        println!("{}", serde_json::to_string(&out)?);
    } else {
        for name in terms {
            println!("{name:<10} {:.12}", model.term_energy(eval, name));
        }
        println!("{:<10} {:.12}", "total", eval.reported);
        println!("{:<10} {:.6}", "mean_qa", shape.qa.mean);
        println!("{:<10} {:.6}", "mean_qb", shape.qb.mean);
        println!("{:<10} {:.3e}", "max_force", eval.max_force());
    }
    if !eval.reported.is_finite() {
        bail!("the energy is not finite");
    }
    Ok(())
}

/// Progress on stderr: a bar on a terminal; elsewhere (SLURM logs, `2> file`) one plain line at
/// most every [`LOG_EVERY`].
struct Bar {
    bar: ProgressBar,
    /// Whether stderr is a log (not a terminal): then every computed run gets a line.
    log: bool,
}

/// How often progress is written when stderr is not a terminal.
const LOG_EVERY: std::time::Duration = std::time::Duration::from_secs(30);

/// A stand-in terminal for non-terminal stderr: keeps the bar's latest line and writes it as a
/// line of its own when [`LOG_EVERY`] has passed since the last one.
#[derive(Debug)]
struct LogLines {
    last: std::sync::Mutex<Option<std::time::Instant>>,
}

impl LogLines {
    fn write(&self, s: &str) {
        let s = s.trim();
        if s.is_empty() {
            return;
        }
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if last.is_none_or(|t| t.elapsed() >= LOG_EVERY) {
            eprintln!("{s}");
            *last = Some(std::time::Instant::now());
        }
    }
}

impl indicatif::TermLike for LogLines {
    fn width(&self) -> u16 {
        160
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        self.write(s);
        Ok(())
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        self.write(s);
        Ok(())
    }
    fn clear_line(&self) -> std::io::Result<()> {
        Ok(())
    }
    fn flush(&self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Bar {
    /// A bar over `n` items of `unit`, drawn for a terminal or logged as lines.
    fn new(n: Option<u64>, unit: &str) -> Self {
        use std::io::IsTerminal;
        let terminal = std::io::stderr().is_terminal();
        let b = match n {
            Some(n) => ProgressBar::new(n),
            None => ProgressBar::new_spinner(),
        };
        if !terminal {
            b.set_draw_target(indicatif::ProgressDrawTarget::term_like_with_hz(
                Box::new(LogLines { last: std::sync::Mutex::new(None) }),
                1,
            ));
        }
        let template = match (n.is_some(), terminal) {
            (true, true) => {
                format!("{{bar:40}} {{pos}}/{{len}} {unit}  {{msg}}  [{{elapsed_precise}} < {{eta_precise}}]")
            }
            (true, false) => format!("{{pos}}/{{len}} {unit}  {{msg}}  [{{elapsed_precise}} < {{eta_precise}}]"),
            (false, _) => format!("{{spinner}} {{pos}} {unit}  {{msg}}  [{{elapsed_precise}}]"),
        };
        b.set_style(ProgressStyle::with_template(&template).expect("valid template"));
        if !terminal {
            // A heartbeat for long runs: the log stand-in writes at most one line per LOG_EVERY.
            b.enable_steady_tick(LOG_EVERY);
        }
        Self { bar: b, log: !terminal }
    }

    /// Counts a finished run; in a log, a computed run gets a line of its own at once.
    fn run_done(&self, scene: &monolayer::scene::Scene, served: monolayer::cache::Served) {
        self.bar.inc(1);
        if self.log && served == monolayer::cache::Served::Computed {
            let elapsed = self.bar.elapsed().as_secs();
            let (h, m, s) = (elapsed / 3600, elapsed / 60 % 60, elapsed % 60);
            eprintln!(
                "run {}/{} finished: {} {}  [{h:02}:{m:02}:{s:02}]",
                self.bar.position(),
                self.bar.length().unwrap_or(0),
                &monolayer::cache::RunCache::key(scene)[..12],
                scene.describe()
            );
        }
    }

    fn steps(n: u64) -> Self {
        Self::new(Some(n), "steps")
    }

    fn runs(n: u64) -> Self {
        Self::new(Some(n), "runs")
    }

    fn spinner() -> Self {
        Self::new(None, "steps")
    }
}

impl Observer for Bar {
    fn observe(&mut self, step: u64, _t: f64, eval: &Evaluation) {
        if step.is_multiple_of(1000) {
            self.bar.set_position(step);
            self.bar.set_message(format!("w = {:.8}  max|F| = {:.2e}", eval.reported, eval.max_force()));
        }
    }
}

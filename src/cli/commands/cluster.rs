//! The commands that plan work for elsewhere: `plan` and `slurm`.

use crate::cli::args::*;
use anyhow::Result;
use monolayer::io_util::{check_output_file, check_output_folder};
use std::path::PathBuf;

/// List the runs figures need that the cache lacks, one self-contained line each, by level.
pub fn plan(a: PlanArgs) -> Result<()> {
    let PlanArgs { ids, preset, cache, all, level, output } = a;
    let targets = targets(&ids)?;
    if let Some(path) = &output {
        check_output_file("--output", path)?;
    }
    let cache = monolayer::cache::RunCache::new(cache);
    cache.check_folder()?;
    let mut plan = targets.plan(preset, &cache, all);
    if let Some(l) = level {
        plan = plan.level(l);
    }
    let rate = monolayer::plan::calibrate(&cache).unwrap_or(monolayer::plan::DEFAULT_SECONDS_PER_WORK);
    let hours = plan.lines.iter().map(|l| l.work()).sum::<f64>() * rate / 3600.0 + 0.0;
    let mut comments = plan_comments(&ids, preset, &cache, all, level);
    comments.push(format!("estimated {hours:.3} core-hours at {rate:.3e} s per cell-evaluation"));
    // What the cached jobs took, against what the estimate says for them (listed with --all).
    let (mut recorded, mut estimate, mut timed) = (0.0, 0.0, 0usize);
    for l in &plan.lines {
        let wall = match &l.job {
            monolayer::plan::Job::Run(s) => cache.wall_seconds(s),
            monolayer::plan::Job::Tissue(t) => cache.tissue_wall_seconds(t),
        };
        if let Some(w) = wall {
            recorded += w;
            estimate += l.work() * rate;
            timed += 1;
        }
    }
    if timed > 0 {
        comments.push(format!(
            "recorded: {:.3} hours of wall time summed over the {timed} cached jobs that timed themselves, \
             against {:.3} core-hours estimated for them (ratio {:.2}; jobs run in parallel on shared cores \
             record more wall time than core time)",
            recorded / 3600.0,
            estimate / 3600.0,
            recorded / estimate
        ));
    }
    let adaptive = monolayer::plan::adaptive_work(&targets.runs, preset) * rate / 3600.0;
    if adaptive > 0.0 {
        comments.push(format!(
            "the bisections add runs round by round as results come in (plan again as a round finishes, or run \
             `monolayer figure`/`claims`, which go on by themselves): about {adaptive:.3} core-hours more from an \
             empty cache"
        ));
    }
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
    Ok(())
}

/// Write a SLURM job array for the runs figures need (plan.txt, array.sbatch, submit.sh).
pub fn slurm(a: SlurmArgs) -> Result<()> {
    let SlurmArgs {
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
    } = a;
    let targets = targets(&ids)?;
    check_output_folder("--dir", &dir)?;
    let cache = monolayer::cache::RunCache::new(std::path::absolute(&cache)?);
    cache.check_folder()?;
    let plan = targets.plan(preset, &cache, all);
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
    let files = monolayer::slurm::write_scripts(&dir, &plan, &comments, &targets.assembly, preset.name(), &options)?;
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
    Ok(())
}

/// What `plan` and `slurm` targets name: figures and groups, the claims report (`claims`), and
/// scene files (sweeps included).
struct Targets {
    /// The figures' and the claims report's runs.
    runs: Vec<monolayer::studies::Target>,
    assembly: monolayer::slurm::Assembly,
    /// The scene files' scenes.
    scenes: Vec<monolayer::scene::Scene>,
}

fn targets(ids: &[String]) -> Result<Targets> {
    let mut assembly = monolayer::slurm::Assembly { claims: ids.iter().any(|i| i == "claims"), ..Default::default() };
    let mut scenes = Vec::new();
    for id in ids.iter().filter(|i| *i != "claims") {
        if is_scene_file(id) {
            let path = PathBuf::from(id);
            scenes.extend(read_scenes(&path)?.into_iter().map(|p| p.scene));
            assembly.scene_files.push(path);
        } else {
            assembly.figures.push(id.clone());
        }
    }
    let mut runs: Vec<monolayer::studies::Target> =
        figure_defs(&assembly.figures)?.iter().map(|d| d.target()).collect();
    if assembly.claims {
        runs.push(monolayer::claims::TARGET);
    }
    Ok(Targets { runs, assembly, scenes })
}

impl Targets {
    /// The jobs of every target (see [`monolayer::plan::Plan::for_scenes_in`]).
    fn plan(
        &self,
        preset: monolayer::studies::Preset,
        cache: &monolayer::cache::RunCache,
        all: bool,
    ) -> monolayer::plan::Plan {
        let mut scenes = monolayer::plan::known_scenes(&self.runs, preset, cache);
        scenes.extend(self.scenes.iter().map(|s| (s.clone(), monolayer::plan::Regime::Typical)));
        monolayer::plan::Plan::for_scenes_in(&scenes, cache, all)
    }
}

/// The provenance lines of a plan.
fn plan_comments(
    ids: &[String],
    preset: monolayer::studies::Preset,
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

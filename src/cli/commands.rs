//! What each command does: one function per command, called by the dispatcher in `main.rs`.

use super::args::*;
use super::progress::Bar;
use anyhow::{bail, Result};
use monolayer::dynamics::{self, EulerSettings, FireSettings, NoHook, Observer, StabilityGuard};
use monolayer::io_util::{check_output_file, check_output_folder};
use monolayer::observables::ShapeSummary;
use monolayer::provenance::Provenance;
use monolayer::state::{load_state, save_state};
use monolayer::terms::{Evaluation, Model, MonolayerParams};
use monolayer::{HoneycombSpec, Tissue};
use serde_json::json;
use std::path::PathBuf;

/// Write a regular (optionally perturbed) honeycomb state file.
pub fn honeycomb(a: HoneycombArgs) -> Result<()> {
    let HoneycombArgs { nx, ny, h0, jitter, seed, output } = a;
    check_output_file("--output", &output)?;
    let spec = HoneycombSpec { nx, ny, h0, jitter, seed };
    let t = monolayer::honeycomb(&spec)?;
    let prov = Provenance::new("honeycomb", json!({"nx": nx, "ny": ny, "h0": h0, "jitter": jitter, "seed": seed}));
    save_state(&output, &t, Some(prov.to_json()))?;
    eprintln!("wrote {} ({} cells, {} columns)", output.display(), t.n_cells(), t.n_columns());
    Ok(())
}

/// Generate a disordered (or, at small σ, ordered) initial tissue: line-tension noise with T1s.
pub fn disorder(a: DisorderArgs) -> Result<()> {
    let DisorderArgs { nx, ny, sigma, t, dt, seed, h0, output } = a;
    check_output_file("--output", &output)?;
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
    Ok(())
}

/// Run scenes (TOML files) through the run cache, in parallel, and print their observables;
/// or, with `--plan FILE --index I`, exactly one line of a plan (a cluster task).
pub fn run(a: RunArgs) -> Result<()> {
    match a {
        RunArgs { plan: Some(plan), index: Some(index), cache, .. } => {
            let text =
                std::fs::read_to_string(&plan).map_err(|e| anyhow::anyhow!("reading {}: {e}", plan.display()))?;
            let parsed =
                monolayer::plan::Plan::parse(&text).map_err(|e| anyhow::anyhow!("{}: {e:#}", plan.display()))?;
            let line = parsed.line(index)?;
            let cache = monolayer::cache::RunCache::new(cache);
            writable_cache(&cache)?;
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
        RunArgs { scenes, scene, cache, force, jobs, json, trajectory, series, table, every, .. } => {
            let files: Vec<PathBuf> = scenes.into_iter().chain(scene).collect();
            if files.is_empty() {
                bail!("no scene given: pass scene files (or --scene FILE), or --plan FILE --index I");
            }
            if (trajectory.is_some() || series.is_some()) && every == 0 {
                bail!("--every 0: a record needs at least one step between records (allowed: >= 1)");
            }
            if let Some(out) = series {
                let [path] = files.as_slice() else {
                    bail!("--series records one scene; {} were given", files.len());
                };
                check_output_file("--series", &out)?;
                let scene = read_scene(path)?;
                let cache = monolayer::cache::RunCache::new(cache);
                writable_cache(&cache)?;
                let tissue = cache.tissue(&scene.tissue, false)?;
                let names = scene.procedure().components(tissue.h0())?;
                let mut recorder = dynamics::TimeSeries::new(every, names);
                let r = scene.run_from(tissue, &mut recorder)?;
                let key = monolayer::cache::RunCache::key(&scene);
                let prov = Provenance::new("run --series", json!({"scene": scene, "key": key, "every": every}));
                let text = prov.csv_header() + &recorder.to_csv();
                monolayer::io_util::write_atomic(&out, text.as_bytes())?;
                eprintln!("{} rows; wrote {}", recorder.rows().len(), out.display());
                print_recorded_run(path, &key, &r);
                return Ok(());
            }
            if let Some(dir) = trajectory {
                let [path] = files.as_slice() else {
                    bail!("--trajectory records one scene; {} were given", files.len());
                };
                let scene = read_scene(path)?;
                let cache = monolayer::cache::RunCache::new(cache);
                writable_cache(&cache)?;
                let tissue = cache.tissue(&scene.tissue, false)?;
                let params = (!scene.model.ape_2d).then(|| scene.model.clone());
                let key = monolayer::cache::RunCache::key(&scene);
                let prov = Provenance::new("run --trajectory", json!({"scene": scene, "key": key})).to_json();
                let mut frames = monolayer::vtk::Trajectory::new(&dir, every, params, prov)?;
                let r = scene.run_from(tissue, &mut frames)?;
                let n = frames.finish()?;
                eprintln!("{n} frames; wrote {}", dir.join("trajectory.pvd").display());
                print_recorded_run(path, &key, &r);
                return Ok(());
            }
            let jobs = checked_jobs(jobs)?;
            if let Some(out) = &table {
                check_output_file("--table", out)?;
            }
            // Every file's scenes (a sweep's points), each labelled `FILE` or `FILE[i]`.
            let mut labels = Vec::new();
            let mut points = Vec::new();
            for path in &files {
                let file_points = read_scenes(path)?;
                let sweep = !file_points.is_empty() && !file_points[0].values.is_empty();
                for (i, p) in file_points.into_iter().enumerate() {
                    labels.push(if sweep { format!("{}[{i}]", path.display()) } else { path.display().to_string() });
                    points.push(p);
                }
            }
            let parsed: Vec<monolayer::scene::Scene> = points.iter().map(|p| p.scene.clone()).collect();
            let cache = monolayer::cache::RunCache::new(cache);
            writable_cache(&cache)?;
            let bar = Bar::runs(parsed.len() as u64);
            let results = cache.run_all(&parsed, jobs, force, &|scene, s| bar.run_done(scene, s))?;
            bar.bar.finish_and_clear();
            let keys: Vec<String> = parsed.iter().map(monolayer::cache::RunCache::key).collect();
            if let Some(out) = &table {
                let prov = Provenance::new(
                    "run --table",
                    json!({"scene_files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>()}),
                );
                let text = prov.csv_header() + &monolayer::scene::sweep::table_csv(&points, &keys, &results);
                monolayer::io_util::write_atomic(out, text.as_bytes())?;
                eprintln!("{} rows; wrote {}", results.len(), out.display());
            }
            for (((label, point), key), r) in labels.iter().zip(&points).zip(&keys).zip(&results) {
                if json {
                    let out = json!({
                        "scene": label,
                        "sweep": point.values.iter().map(|(f, v)| (f.clone(), serde_json::to_value(v).unwrap_or_default())).collect::<serde_json::Map<_, _>>(),
                        "key": key,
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
                    "{label}{}  key {key}  q_a {:.6} ± {:.6}  q_b {:.6} ± {:.6}  ρ {:.4}  w {:.10}  T1s {}",
                    if point.values.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", monolayer::scene::sweep::describe(&point.values))
                    },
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
    }
    Ok(())
}

/// Print a scene file's scenes (canonical TOML, defaults filled in) and keys, or the reference.
pub fn scene(a: SceneArgs) -> Result<()> {
    if a.schema {
        println!("{}", serde_json::to_string_pretty(&monolayer::scene::reference::schema())?);
        return Ok(());
    }
    if a.reference {
        print!("{}", monolayer::scene::reference::markdown());
        return Ok(());
    }
    for path in &a.files {
        let points = read_scenes(path)?;
        for (i, p) in points.iter().enumerate() {
            let label = if p.values.is_empty() {
                path.display().to_string()
            } else {
                format!("{}[{i}] ({})", path.display(), monolayer::scene::sweep::describe(&p.values))
            };
            println!(
                "# {label}
# key {}
{}",
                monolayer::cache::RunCache::key(&p.scene),
                p.scene.to_toml()
            );
        }
    }
    Ok(())
}

/// The line `run --series` and `run --trajectory` print for the scene they recorded.
fn print_recorded_run(path: &std::path::Path, key: &str, r: &monolayer::scene::RunResult) {
    println!(
        "{}  key {key}  q_a {:.6}  q_b {:.6}  w {:.10}  T1s {}",
        path.display(),
        r.shape.qa.mean,
        r.shape.qb.mean,
        r.energy,
        r.t1_count
    );
}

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
    let adaptive = monolayer::plan::adaptive_work(&targets.defs, targets.assembly.claims, preset) * rate / 3600.0;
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

/// Compute and render a figure (`--list` shows them).
pub fn figure(a: FigureArgs) -> Result<()> {
    match a {
        FigureArgs { list: true, ids, build: BuildArgs { preset, .. }, .. } if !ids.is_empty() => {
            // The scenes of figures (or groups) at a preset: cache key and description.
            for def in figure_defs(&ids)? {
                let scenes = (def.scenes)(preset);
                println!("{} at {preset:?}: {} runs", def.id, scenes.len());
                for s in scenes {
                    println!("  {}  {}", monolayer::cache::RunCache::key(&s), s.describe());
                }
            }
        }
        FigureArgs { ids, build: BuildArgs { output, .. }, .. } if ids.is_empty() => {
            use monolayer::figures::{default_output, distinct_runs, last_build, EXTRA, FIGURES, GROUPS};
            use monolayer::studies::Preset;
            let presets = [Preset::Smoke, Preset::Quick, Preset::Converged, Preset::Paper];
            // The last build in the folder given, or in every preset's default folder.
            let folders: Vec<PathBuf> = match &output {
                Some(o) => vec![o.clone()],
                None => presets.iter().map(|&p| default_output(p)).collect(),
            };
            println!("{:<16} {:<28} {:<28} content", "id", "runs smoke/quick/conv./paper", "last build (preset, wall)");
            for f in FIGURES.iter().chain(EXTRA) {
                let runs: Vec<String> = presets.iter().map(|&p| (f.scenes)(p).len().to_string()).collect();
                let builds: Vec<String> =
                    folders.iter().filter_map(|o| last_build(o, f.id)).map(|(p, s)| format!("{p} {s:.0} s")).collect();
                let last = if builds.is_empty() { "-".to_string() } else { builds.join(", ") };
                println!("{:<16} {:<28} {:<28} {}", f.id, runs.join(" / "), last, f.about);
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
            let shown: Vec<String> = folders.iter().map(|o| o.display().to_string()).collect();
            println!("last build: preset and wall time from the provenance header of ID.csv in {}", shown.join(", "));
        }
        FigureArgs { ids, build: BuildArgs { preset, cache, output, jobs, cache_only }, force, json, .. } => {
            let output = output.unwrap_or_else(|| monolayer::figures::default_output(preset));
            let defs = figure_defs(&ids)?;
            check_output_folder("--output", &output)?;
            let cache = monolayer::cache::RunCache::new(cache);
            cache.check_folder()?;
            if cache_only {
                // Check every figure first, so that nothing is written unless all can be.
                let scenes: Vec<_> = defs.iter().flat_map(|d| (d.scenes)(preset)).collect();
                if let Err(missing) = cache.get_all(&scenes) {
                    let ids: Vec<&str> = ids.iter().map(String::as_str).collect();
                    bail!(monolayer::figures::missing_runs_message(&ids, preset, &cache, missing, scenes.len()));
                }
            } else {
                writable_cache(&cache)?;
            }
            let runs = runs_of(cache_only, jobs, force)?;
            let n: usize = defs.iter().map(|d| (d.scenes)(preset).len()).sum();
            // Where the runs and the files go, said before any work (the defaults are relative).
            let shown = |p: &std::path::Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
            eprintln!(
                "{n} runs through the cache {}; figures into {}",
                shown(cache.root()).display(),
                shown(&output).display()
            );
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
    }
    Ok(())
}

/// Check the paper's claims 1–11 on a preset's runs and locate the 2D model's rigidity
/// transition; writes `claims.md` and `claims.json` beside the preset's figures.
pub fn claims(a: ClaimsArgs) -> Result<()> {
    let ClaimsArgs { build: BuildArgs { preset, cache, output, jobs, cache_only } } = a;
    let output = output.unwrap_or_else(|| monolayer::figures::default_output(preset));
    check_output_folder("--output", &output)?;
    let cache = monolayer::cache::RunCache::new(cache);
    cache.check_folder()?;
    if !cache_only {
        writable_cache(&cache)?;
    }
    let runs = runs_of(cache_only, jobs, false)?;
    // The bisections add runs as results come in: the bar counts the runs known before any.
    let bar = Bar::runs(monolayer::claims::scenes(preset).len() as u64);
    let report = monolayer::claims::write_report(preset, &cache, runs, &output, &|scene, s| bar.run_done(scene, s))?;
    bar.bar.finish_and_clear();
    for c in &report.claims {
        if let Some(why) = &c.not_evaluated {
            println!("claim {:>2}: not evaluated at {}: {why}", c.number, preset.name());
            continue;
        }
        let held = |v: &[monolayer::claims::Check]| v.iter().filter(|k| k.holds).count();
        println!(
            "claim {:>2}: {} as the paper states it ({}/{} checks); beyond the paper {}/{} hold",
            c.number,
            if c.holds() { "holds" } else { "FAILS" },
            held(&c.checks),
            c.checks.len(),
            held(&c.beyond),
            c.beyond.len()
        );
    }
    for t in &report.transitions {
        match (t.s0_star(), t.half_width()) {
            (Some(s), Some(h)) => {
                println!("2D rigidity transition, seed {} ({}): s0* = {s:.4} ± {h:.4}", t.seed, t.criterion.name())
            }
            _ => println!("2D rigidity transition, seed {} ({}): outside the bracket", t.seed, t.criterion.name()),
        }
    }
    println!("wrote {} and {}", report.markdown.display(), report.json.display());
    Ok(())
}

/// Run a named hard case (numerical stability scene) and print its JSON report.
pub fn hard_case(a: HardCaseArgs) -> Result<()> {
    match a {
        HardCaseArgs { name: None, .. } => {
            for c in monolayer::protocols::hard_cases::HARD_CASES {
                println!("{:<20} {}", c.name, c.about);
            }
        }
        HardCaseArgs { name: Some(name), seed } => {
            let case = monolayer::protocols::hard_cases::hard_case(&name)?;
            let report = case.run(seed)?;
            let prov = Provenance::new("hard-case", json!({"name": name, "seed": seed}));
            println!("{}", serde_json::to_string_pretty(&json!({"report": report, "provenance": prov}))?);
        }
    }
    Ok(())
}

/// Print the energy per term, mean shape indices and max |force| of a state.
pub fn energy(a: EnergyArgs) -> Result<()> {
    let EnergyArgs { state, params, json } = a;
    let t = load_state(&state)?;
    let (_, mut model) = params.model(t.h0())?;
    let eval = model.evaluation(&t);
    print_energy(&t, &model, &eval, &params, json)?;
    Ok(())
}

/// Write a tissue as VTK XML (.vtu, for ParaView, VisIt, VTK): a state file, or the end
/// state of a cached run named by its scene file or its key.
pub fn export(a: ExportArgs) -> Result<()> {
    let ExportArgs { state, scene, key, cache, qa0, kp, kv, ascii, output } = a;
    check_output_file("--output", &output)?;
    let (tissue, params, source) = if let Some(path) = state {
        let (tissue, prov) = monolayer::state::load_state_with_provenance(&path)?;
        // Without --qa0, the model `relax` recorded in the state's provenance, if it did.
        let (spec, model_from) = match (qa0, prov.as_ref().and_then(recorded_model)) {
            (Some(qa0), _) => {
                let d = MonolayerParams::default();
                let p = MonolayerParams { kp: kp.unwrap_or(d.kp), kv: kv.unwrap_or(d.kv), qa0 };
                (Some(monolayer::scene::ModelSpec::from_params(p)), "command line")
            }
            (None, Some(recorded)) => (Some(recorded), "state provenance"),
            (None, None) => (None, "none"),
        };
        if let Some(spec) = &spec {
            spec.params().validate()?;
            spec.optional_terms()?;
        }
        (tissue, spec, json!({"state": path.display().to_string(), "model_from": model_from}))
    } else {
        if qa0.is_some() {
            bail!("--qa0, --kp and --kv apply to a state file: a run's scene (--scene, --key) supplies its own model");
        }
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
        let params = (!scene.model.ape_2d).then(|| scene.model.clone());
        let source = json!({"run": monolayer::cache::RunCache::key(&scene), "scene": scene});
        (result.state.into_computed_tissue()?, params, source)
    };
    if output.extension().is_none_or(|e| e != "vtu") {
        bail!("--output {}: the file name must end in .vtu", output.display());
    }
    let prov = Provenance::new("export", json!({"source": source, "model": params})).to_json();
    let encoding = if ascii { monolayer::vtk::Encoding::Ascii } else { monolayer::vtk::Encoding::Binary };
    let energies = match &params {
        Some(spec) => spec.cell_energies(&tissue)?,
        None => None,
    };
    let doc = monolayer::vtk::vtu(&tissue, energies.as_deref(), &prov, None, encoding);
    monolayer::io_util::write_atomic(&output, &doc)?;
    eprintln!("{} cells; wrote {}", tissue.n_cells(), output.display());
    Ok(())
}

/// Relax a state with explicit Euler (for a time, with T1s on `--t1`) or FIRE (to a force
/// tolerance, at fixed topology).
pub fn relax(a: RelaxArgs) -> Result<()> {
    let RelaxArgs {
        state,
        params,
        integrator,
        dt,
        t,
        ftol,
        max_steps,
        t1,
        sigma,
        tau,
        seed,
        trajectory,
        every,
        json: as_json,
        output,
    } = a;
    if t1 && matches!(integrator, IntegratorArg::Fire) {
        bail!("--t1 applies to --integrator euler: FIRE minimises at fixed topology (it has no trajectory for T1s)");
    }
    let noise = (sigma != 0.0 || tau != 1.0).then_some(dynamics::LineTensionNoise { sigma, tau });
    if let Some(n) = &noise {
        n.validate().map_err(|e| {
            anyhow::anyhow!("{}", e.to_string().replace("noise.sigma", "--sigma").replace("noise.tau", "--tau"))
        })?;
        if matches!(integrator, IntegratorArg::Fire) {
            bail!("--sigma applies to --integrator euler: noise needs a time, FIRE minimises");
        }
    }
    check_output_file("--output", &output)?;
    if let Some(dir) = &trajectory {
        check_output_folder("--trajectory", dir)?;
    }
    let mut tissue = load_state(&state)?;
    let (model_params, mut model) = params.model(tissue.h0())?;
    if trajectory.is_some() && every == 0 {
        bail!("--every 0: a frame needs at least one step between frames (allowed: >= 1)");
    }
    let mut unconverged = None;
    let mut t1_count = None;
    let (report, settings) = match integrator {
        IntegratorArg::Euler => {
            let s = EulerSettings { dt, time: t, guard: StabilityGuard::default() };
            s.validate()?;
            let mut bar = Bar::steps(s.steps());
            let mut dynamics = (t1 || noise.is_some())
                .then(|| dynamics::TissueDynamics::new(t1.then(dynamics::T1Settings::default), noise, seed));
            if noise.is_some() {
                model.push(Box::new(monolayer::terms::LineTension));
            }
            let mut frozen = NoHook;
            let hook: &mut dyn dynamics::StepHook = match dynamics.as_mut() {
                Some(d) => d,
                None => &mut frozen,
            };
            let r = match &trajectory {
                None => dynamics::euler(&mut tissue, &mut model, &s, hook, &mut bar)?,
                Some(dir) => {
                    let prov = Provenance::new(
                        "relax --trajectory",
                        json!({"input": state.display().to_string(), "model": params.json(), "dt": dt, "t": t}),
                    )
                    .to_json();
                    let mut frames = monolayer::vtk::Trajectory::new(
                        dir,
                        every,
                        Some(monolayer::scene::ModelSpec::from_params(model_params)),
                        prov,
                    )?;
                    let mut stepper = dynamics::EulerStepper::new(&mut tissue, &mut model, &s, &mut *hook)?;
                    frames.frame(&tissue, 0, 0.0)?;
                    for i in 1..=s.steps() {
                        stepper.step(&mut tissue, &mut model, &mut *hook)?;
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
            if noise.is_some() {
                model.pop();
            }
            if let Some(d) = dynamics.as_mut().filter(|_| t1) {
                t1_count = Some(d.t1_count());
                d.resolve_all(&mut tissue)?;
                tissue.canonicalize();
            }
            let t1s = t1.then(|| json!({"settings": dynamics::T1Settings::default()}));
            (r, json!({"integrator": "euler", "dt": dt, "t": t, "t1": t1s, "noise": noise, "seed": seed}))
        }
        IntegratorArg::Fire if trajectory.is_some() => {
            bail!("--trajectory records Euler steps; use --integrator euler (or export the FIRE result)")
        }
        IntegratorArg::Fire => {
            let s = FireSettings { ftol, max_steps, ..FireSettings::default() };
            s.validate()?;
            let mut bar = Bar::spinner();
            let run = dynamics::fire_watched(&mut tissue, &mut model, &s, &mut bar, &[], &mut |_, _| false)?;
            bar.bar.finish_and_clear();
            unconverged = run.clone().converged(ftol).err();
            let ended = format!("{:?}", run.termination).to_lowercase();
            (run.report, json!({"integrator": "fire", "ftol": ftol, "settings": s, "termination": ended}))
        }
    };
    let mut parameters = json!({"input": state.display().to_string(), "model": params.json()});
    parameters["relaxation"] = settings;
    let mut prov = Provenance::new("relax", parameters).to_json();
    prov["report"] = serde_json::to_value(&report)?;
    prov["converged"] = json!(unconverged.is_none());
    prov["t1_count"] = json!(t1_count);
    // A FIRE run out of its budget keeps its work: the state it reached is written, marked
    // unconverged in its provenance, and the command exits with status 3.
    save_state(&output, &tissue, Some(prov))?;
    if let Some(e) = unconverged {
        eprintln!("wrote the unconverged state to {} (\"converged\": false in its provenance)", output.display());
        return Err(e.into());
    }
    eprintln!(
        "{}: {} steps, {} evaluations, max |F| = {:.3e}{}; wrote {}",
        report.integrator,
        report.steps,
        report.evaluations,
        report.max_force,
        t1_count.map_or(String::new(), |n| format!(", {n} T1s")),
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
            "t1_count": t1_count,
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
        print_energy(&tissue, &model, &eval, &params, false)?;
    }
    Ok(())
}

/// What `plan` and `slurm` targets name: figures and groups, the claims report (`claims`), and
/// scene files (sweeps included).
struct Targets {
    defs: Vec<&'static monolayer::figures::FigureDef>,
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
    Ok(Targets { defs: figure_defs(&assembly.figures)?, assembly, scenes })
}

impl Targets {
    /// The jobs of every target (see [`monolayer::plan::Plan::for_scenes_in`]).
    fn plan(
        &self,
        preset: monolayer::studies::Preset,
        cache: &monolayer::cache::RunCache,
        all: bool,
    ) -> monolayer::plan::Plan {
        let mut scenes = monolayer::plan::known_scenes(&self.defs, self.assembly.claims, preset, cache);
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

/// The energies, shapes and largest force of a state, and the model they were computed with (its
/// defaults included, so that no output hides the q_a0 it assumed).
fn print_energy(t: &Tissue, model: &Model, eval: &Evaluation, params: &ParamArgs, as_json: bool) -> Result<()> {
    let shape = ShapeSummary::of(t);
    // Every reported component of the model's terms, in the model's order.
    let terms = model.reported_energies(eval);
    if as_json {
        let mut out = serde_json::Map::new();
        for (name, e) in &terms {
            out.insert(name.clone(), json!(e));
        }
        out.insert("total".into(), json!(eval.reported));
        out.insert("mean_qa".into(), json!(shape.qa.mean));
        out.insert("mean_qb".into(), json!(shape.qb.mean));
        out.insert("max_force".into(), json!(eval.max_force()));
        let forces: Vec<[f64; 4]> = eval.gradient.iter().map(|g| g.map(|x| -x)).collect();
        out.insert("forces".into(), json!(forces));
        out.insert("model".into(), params.json());
        println!("{}", serde_json::to_string(&out)?);
    } else {
        for (name, e) in &terms {
            println!("{name:<10} {e:.12}");
        }
        println!("{:<10} {:.12}", "total", eval.reported);
        println!("{:<10} {:.6}", "mean_qa", shape.qa.mean);
        println!("{:<10} {:.6}", "mean_qb", shape.qb.mean);
        println!("{:<10} {:.3e}", "max_force", eval.max_force());
        println!(
            "{:<10} kp = {}, kv = {}, qa0 = {}{} (set with --kp, --kv, --qa0)",
            "model",
            params.kp,
            params.kv,
            params.qa0,
            if params.small_angle { ", small-angle term" } else { "" }
        );
    }
    if !eval.reported.is_finite() {
        bail!("the energy is not finite");
    }
    Ok(())
}

/// Checks that the cache can be written (creating it) and says where it is if this run created
/// it, so that a command run from another folder does not leave a `cache/` there unannounced.
fn writable_cache(cache: &monolayer::cache::RunCache) -> Result<()> {
    let fresh = !cache.root().exists();
    cache.check_writable()?;
    if fresh {
        let at = std::path::absolute(cache.root()).unwrap_or_else(|_| cache.root().to_path_buf());
        eprintln!("created the run cache {}", at.display());
    }
    Ok(())
}

/// The 3D model a state's provenance records (`relax` writes `parameters.model` with k_p, k_V,
/// q_a0 and its optional terms), if it records one.
fn recorded_model(provenance: &serde_json::Value) -> Option<monolayer::scene::ModelSpec> {
    let m = provenance.get("parameters")?.get("model")?;
    let get = |k: &str| m.get(k).and_then(serde_json::Value::as_f64);
    let mut spec =
        monolayer::scene::ModelSpec::from_params(MonolayerParams { kp: get("kp")?, kv: get("kv")?, qa0: get("qa0")? });
    if let Some(terms) = m.get("terms") {
        spec.terms = monolayer::terms::catalog::with_defaults(serde_json::from_value(terms.clone()).ok()?);
    }
    Some(spec)
}

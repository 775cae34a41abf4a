//! The commands on scene files: `run` and `scene`.

use super::writable_cache;
use crate::cli::args::*;
use crate::cli::progress::Bar;
use anyhow::{bail, Result};
use monolayer::cache::RunCache;
use monolayer::dynamics;
use monolayer::io_util::check_output_file;
use monolayer::provenance::Provenance;
use monolayer::scene::sweep::SweepPoint;
use monolayer::scene::{RunResult, Scene};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Run scenes (TOML files) through the run cache, in parallel, and print their observables;
/// or, with `--plan FILE --index I`, exactly one line of a plan (a cluster task).
pub fn run(a: RunArgs) -> Result<()> {
    if let (Some(plan), Some(index)) = (&a.plan, a.index) {
        return run_plan_line(plan, index, &a.cache);
    }
    let files: Vec<PathBuf> = a.scenes.iter().chain(&a.scene).cloned().collect();
    if files.is_empty() {
        bail!("no scene given: pass scene files (or --scene FILE), or --plan FILE --index I");
    }
    if (a.trajectory.is_some() || a.series.is_some()) && a.every == 0 {
        bail!("--every 0: a record needs at least one step between records (allowed: >= 1)");
    }
    if let Some(out) = &a.series {
        let [path] = files.as_slice() else {
            bail!("--series records one scene; {} were given", files.len());
        };
        return record_series(path, out, &a);
    }
    if let Some(dir) = &a.trajectory {
        let [path] = files.as_slice() else {
            bail!("--trajectory records one scene; {} were given", files.len());
        };
        return record_trajectory(path, dir, &a);
    }
    run_scenes(&files, &a)
}

/// `run --plan FILE --index I`: line `I` of a plan, run into the cache.
fn run_plan_line(plan: &Path, index: usize, cache: &Path) -> Result<()> {
    let text = std::fs::read_to_string(plan).map_err(|e| anyhow::anyhow!("reading {}: {e}", plan.display()))?;
    let parsed = monolayer::plan::Plan::parse(&text).map_err(|e| anyhow::anyhow!("{}: {e:#}", plan.display()))?;
    let line = parsed.line(index)?;
    let cache = RunCache::new(cache.to_path_buf());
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
    Ok(())
}

/// `run --series FILE`: one scene run from its cached tissue with a time series recorded every
/// `--every` steps, written as CSV.
fn record_series(path: &Path, out: &Path, a: &RunArgs) -> Result<()> {
    check_output_file("--series", out)?;
    let scene = read_scene(path)?;
    let cache = RunCache::new(a.cache.clone());
    writable_cache(&cache)?;
    let tissue = cache.tissue(&scene.tissue, false)?;
    let names = scene.procedure().components(tissue.h0())?;
    let mut recorder = dynamics::TimeSeries::new(a.every, names);
    let r = scene.run_from(tissue, &mut recorder)?;
    let key = RunCache::key(&scene);
    let prov = Provenance::new("run --series", json!({"scene": scene, "key": key, "every": a.every}));
    let text = prov.csv_header() + &recorder.to_csv()?;
    monolayer::io_util::write_atomic(out, text.as_bytes())?;
    eprintln!("{} rows; wrote {}", recorder.rows().len(), out.display());
    print_recorded_run(path, &key, &r);
    Ok(())
}

/// `run --trajectory DIR`: one scene run from its cached tissue, a VTK frame every `--every`
/// steps.
fn record_trajectory(path: &Path, dir: &Path, a: &RunArgs) -> Result<()> {
    let scene = read_scene(path)?;
    let cache = RunCache::new(a.cache.clone());
    writable_cache(&cache)?;
    let tissue = cache.tissue(&scene.tissue, false)?;
    let params = (!scene.model.ape_2d).then(|| scene.model.clone());
    let key = RunCache::key(&scene);
    let prov = Provenance::new("run --trajectory", json!({"scene": scene, "key": key})).to_json();
    let mut frames = monolayer::vtk::Trajectory::new(dir, a.every, params, prov)?;
    let r = scene.run_from(tissue, &mut frames)?;
    let n = frames.finish()?;
    eprintln!("{n} frames; wrote {}", dir.join("trajectory.pvd").display());
    print_recorded_run(path, &key, &r);
    Ok(())
}

/// `run FILES`: every file's scenes (a sweep's points), run through the cache in parallel; one
/// line (or JSON object) each, and with `--table` one CSV row each.
fn run_scenes(files: &[PathBuf], a: &RunArgs) -> Result<()> {
    let jobs = checked_jobs(a.jobs)?;
    if let Some(out) = &a.table {
        check_output_file("--table", out)?;
    }
    // Each scene labelled `FILE` or `FILE[i]`.
    let mut labels = Vec::new();
    let mut points = Vec::new();
    for path in files {
        let file_points = read_scenes(path)?;
        let sweep = !file_points.is_empty() && !file_points[0].values.is_empty();
        for (i, p) in file_points.into_iter().enumerate() {
            labels.push(if sweep { format!("{}[{i}]", path.display()) } else { path.display().to_string() });
            points.push(p);
        }
    }
    let parsed: Vec<Scene> = points.iter().map(|p| p.scene.clone()).collect();
    let cache = RunCache::new(a.cache.clone());
    writable_cache(&cache)?;
    let bar = Bar::runs(parsed.len() as u64);
    let results = cache.run_all(&parsed, jobs, a.force, &|scene, s| bar.run_done(scene, s))?;
    bar.bar.finish_and_clear();
    let keys: Vec<String> = parsed.iter().map(RunCache::key).collect();
    if let Some(out) = &a.table {
        let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        let prov = Provenance::new("run --table", json!({ "scene_files": names }));
        let text = prov.csv_header() + &monolayer::scene::sweep::table_csv(&points, &keys, &results)?;
        monolayer::io_util::write_atomic(out, text.as_bytes())?;
        eprintln!("{} rows; wrote {}", results.len(), out.display());
    }
    for (((label, point), key), r) in labels.iter().zip(&points).zip(&keys).zip(&results) {
        if a.json {
            println!("{}", serde_json::to_string(&run_json(label, point, key, r))?);
        } else {
            println!("{}", run_line(label, point, key, r));
        }
    }
    Ok(())
}

/// A run's line of `run --json`.
fn run_json(label: &str, point: &SweepPoint, key: &str, r: &RunResult) -> serde_json::Value {
    let sweep: serde_json::Map<_, _> =
        point.values.iter().map(|(f, v)| (f.clone(), serde_json::to_value(v).unwrap_or_default())).collect();
    json!({
        "scene": label,
        "sweep": sweep,
        "key": key,
        "shape": r.shape,
        "energy": r.energy,
        "energies": r.energies,
        "t1_count": r.t1_count,
        "four_fold": r.four_fold,
        "self_overlapping": r.self_overlapping,
        "stages": r.stages,
        "measurement": r.measurement,
    })
}

/// A run's line of `run`.
fn run_line(label: &str, point: &SweepPoint, key: &str, r: &RunResult) -> String {
    let values = if point.values.is_empty() {
        String::new()
    } else {
        format!(" ({})", monolayer::scene::sweep::describe(&point.values))
    };
    format!(
        "{label}{values}  key {key}  q_a {:.6} ± {:.6}  q_b {:.6} ± {:.6}  ρ {:.4}  w {:.10}  T1s {}",
        r.shape.qa.mean, r.shape.qa.sd, r.shape.qb.mean, r.shape.qb.sd, r.shape.rho, r.energy, r.t1_count
    )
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

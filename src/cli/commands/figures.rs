//! The commands that draw and judge: `figure` and `claims`.

use super::writable_cache;
use crate::cli::args::*;
use crate::cli::progress::Bar;
use anyhow::{bail, Result};
use monolayer::io_util::check_output_folder;
use serde_json::json;
use std::path::PathBuf;

/// Compute and render a figure (`--list` shows them).
pub fn figure(a: FigureArgs) -> Result<()> {
    match a {
        FigureArgs { list: true, ids, build: BuildArgs { preset, .. }, .. } if !ids.is_empty() => {
            // The scenes of figures (or groups) at a preset: cache key and description.
            for def in figure_defs(&ids)? {
                let scenes = def.scenes(preset);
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
                let runs: Vec<String> = presets.iter().map(|&p| f.scenes(p).len().to_string()).collect();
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
                let scenes: Vec<_> = defs.iter().flat_map(|d| d.scenes(preset)).collect();
                if let Err(missing) = cache.get_all(&scenes) {
                    let ids: Vec<&str> = ids.iter().map(String::as_str).collect();
                    bail!(monolayer::studies::missing_runs_message(&ids, preset, &cache, missing, scenes.len()));
                }
            } else {
                writable_cache(&cache)?;
            }
            let runs = runs_of(cache_only, jobs, force)?;
            let n: usize = defs.iter().map(|d| d.scenes(preset).len()).sum();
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
    let bar = Bar::runs(monolayer::claims::TARGET.scenes(preset).len() as u64);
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

//! State files: round trip, and every kind of bad input rejected with the specific message.

use crate::common;
use common::jittered;
use monolayer::state::{load_state, save_state, StateFile};
use monolayer::terms::{Model, MonolayerParams};
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("monolayer-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn error_of(file: &StateFile) -> String {
    let err = file.clone().into_tissue().unwrap_err();
    err.to_string()
}

fn valid() -> StateFile {
    StateFile::from_tissue(&jittered(4, 4, 1.5, 0.05, 1), None)
}

#[test]
fn round_trip_keeps_every_bit() {
    let mut t = jittered(5, 6, 1.5, 0.05, 2);
    let g: Vec<f64> = (0..t.n_junctions()).map(|k| k as f64 * 0.01 - 0.3).collect();
    t.set_junction_tensions(Some(g)).unwrap();
    let path = tmp("round_trip.json");
    save_state(&path, &t, Some(serde_json::json!({"note": "test"}))).unwrap();
    let back = load_state(&path).unwrap();
    assert_eq!(back.cells(), t.cells());
    assert!(back.columns().iter().flatten().zip(t.columns().iter().flatten()).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(back.junction_tensions(), t.junction_tensions());
    let mut m = Model::monolayer(&MonolayerParams::default(), 1.5);
    assert_eq!(m.evaluation(&back).total.to_bits(), m.evaluation(&t).total.to_bits());
}

#[test]
fn ring_index_out_of_range() {
    let mut f = valid();
    f.cells[3][2] = 999;
    let msg = error_of(&f);
    assert!(msg.contains("cell 3") && msg.contains("999") && msg.contains("0..=31"), "{msg}");
}

#[test]
fn ring_too_short() {
    let mut f = valid();
    f.cells[5].truncate(2);
    assert!(error_of(&f).contains("cell 5: ring has 2 columns, at least 3"));
}

#[test]
fn junction_with_one_cell() {
    let mut f = valid();
    f.cells.remove(0);
    let msg = error_of(&f);
    assert!(msg.contains("belongs to this cell only") && msg.contains("exactly two cells"), "{msg}");
}

#[test]
fn clockwise_ring() {
    let mut f = valid();
    f.cells[2].reverse();
    // The reversed cell is named, not the neighbour whose edge it now runs along.
    let msg = error_of(&f);
    assert!(msg.starts_with("cell 2: the ring is clockwise") && msg.contains("counter-clockwise"), "{msg}");
    let mut all = valid();
    for r in &mut all.cells {
        r.reverse();
    }
    assert!(error_of(&all).starts_with("cell 0: the ring is clockwise"));
}

/// A run's end state may hold a cell squeezed through zero area: a state file with one is refused
/// (as an input), while `into_computed_tissue` (for the engine's own end states, which claim 5 and
/// the figures measure) builds it and the shape summary counts the cell as inverted. A reversed
/// ring is refused by both: its junctions no longer pair up.
#[test]
fn computed_states_may_hold_inverted_cells() {
    let mut f = valid();
    let bx = monolayer::PeriodicBox::new(f.bbox[0], f.bbox[1]);
    let ring: Vec<usize> = f.cells[5].iter().map(|&k| k as usize).collect();
    let p0 = [f.columns[ring[0]][2], f.columns[ring[0]][3]];
    let d: Vec<[f64; 2]> =
        ring.iter().map(|&k| bx.min_image([f.columns[k][2] - p0[0], f.columns[k][3] - p0[1]])).collect();
    let c =
        [d.iter().map(|v| v[0]).sum::<f64>() / d.len() as f64, d.iter().map(|v| v[1]).sum::<f64>() / d.len() as f64];
    // Mirrored in x about the centroid (and halved): the basal polygon turns clockwise.
    for (&k, v) in ring.iter().zip(&d) {
        f.columns[k][2] = p0[0] + c[0] - 0.5 * (v[0] - c[0]);
        f.columns[k][3] = p0[1] + c[1] + 0.5 * (v[1] - c[1]);
    }
    assert!(error_of(&f).contains("the ring is clockwise or degenerate"), "{}", error_of(&f));
    let t = f.clone().into_computed_tissue().unwrap();
    let shape = monolayer::observables::ShapeSummary::of(&t);
    assert!(shape.inverted >= 1, "{shape:?}");
    assert!(shape.qa.mean.is_finite() && shape.qb.mean.is_finite());
    let mut reversed = valid();
    reversed.cells[2].reverse();
    assert!(reversed.into_computed_tissue().is_err());
}

/// A coordinate far outside the box, or an apical point half a box from its basal point, is
/// refused naming the column and the coordinate (not as some cell's negative area).
#[test]
fn columns_far_away_are_named() {
    let mut f = valid();
    f.columns[4][2] += 1e6;
    f.columns[4][0] += 1e6;
    let msg = error_of(&f);
    assert!(msg.starts_with("column 4: basal x_b = ") && msg.contains("outside the box"), "{msg}");
    let mut f = valid();
    f.columns[7][3] -= 1e6;
    f.columns[7][1] -= 1e6;
    assert!(error_of(&f).starts_with("column 7: basal y_b = "));
    let mut f = valid();
    f.columns[4][0] += 0.6 * f.bbox[0];
    let msg = error_of(&f);
    assert!(msg.starts_with("column 4: the apical point is") && msg.contains("along x"), "{msg}");
    // A point a box length outside (a long run never wraps) is a valid tissue.
    let mut f = valid();
    let lx = f.bbox[0];
    for c in &mut f.columns {
        c[0] += 1.5 * lx;
        c[2] += 1.5 * lx;
    }
    f.clone().into_tissue().unwrap();
}

/// A column no cell uses is refused unless listed as a spare; spares are checked too; a state
/// saved with a pending 4-fold column lists its spare and loads again.
#[test]
fn unused_columns_must_be_listed_spares() {
    let mut f = valid();
    f.columns.push([0.1, 0.1, 0.1, 0.1]);
    let n = f.columns.len() - 1;
    assert_eq!(error_of(&f), format!("column {n} is used by no cell; remove it, or list it in spare_columns if it is the spare of a pending 4-fold column"));
    f.spare_columns = vec![n as u32];
    f.clone().into_tissue().unwrap();
    f.spare_columns = vec![n as u32, n as u32];
    assert_eq!(error_of(&f), format!("spare_columns: column {n} is listed twice"));
    f.spare_columns = vec![n as u32 + 5];
    assert_eq!(error_of(&f), format!("spare_columns: column {} does not exist", n + 5));
    f.spare_columns = vec![n as u32, 0];
    assert_eq!(error_of(&f), "spare_columns: column 0 is used by a cell, so it is not a spare");
    // A tissue with a pending 4-fold column: its state lists the spare and round-trips.
    let mut t = valid().into_tissue().unwrap();
    let j = (0..t.n_junctions()).next().unwrap();
    t.merge_junction(j, 0.0).unwrap();
    let saved = StateFile::from_tissue(&t, None);
    assert_eq!(saved.spare_columns.len(), 1);
    let back = saved.clone().into_tissue().unwrap();
    assert_eq!(StateFile::from_tissue(&back, None), saved);
}

#[test]
fn bad_numbers_name_the_field() {
    let mut f = valid();
    f.h0 = -1.0;
    assert!(error_of(&f).contains("h0 = -1 is out of range"));
    let mut f = valid();
    f.bbox[0] = 0.0;
    assert!(error_of(&f).contains("box[0] (Lx) = 0"));
    let mut f = valid();
    f.columns[4][1] = f64::NAN;
    assert!(error_of(&f).contains("columns"));
    let mut f = valid();
    f.junction_tensions = Some(vec![0.0; 3]);
    assert!(error_of(&f).contains("junction_tensions has 3 entries, the tissue has 48 junctions"));
}

#[test]
fn cli_rejects_bad_files_clearly_and_writes_nothing() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let bad = tmp("bad.json");
    let mut f = valid();
    f.cells[1][0] = 77;
    std::fs::write(&bad, serde_json::to_string(&f).unwrap()).unwrap();
    let out_path = tmp("never_written.json");
    let out =
        Command::new(exe).args(["relax", bad.to_str().unwrap(), "-o", out_path.to_str().unwrap()]).output().unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("cell 1: column index 77 is out of range"), "{stderr}");
    assert!(!out_path.exists());
    let missing = tmp("missing_field.json");
    std::fs::write(&missing, r#"{"box": [1, 1], "columns": [], "cells": []}"#).unwrap();
    let out = Command::new(exe).args(["energy", missing.to_str().unwrap()]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing field `h0`"));
    let out = Command::new(exe).args(["honeycomb", "--ny", "5", "-o", out_path.to_str().unwrap()]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("ny = 5 is out of range: an even integer >= 4"));
}

#[test]
fn cli_energy_json_reports_every_term_and_the_forces() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let path = tmp("hc.json");
    let ok = Command::new(exe)
        .args(["honeycomb", "--nx", "4", "--ny", "4", "--jitter", "0.05", "--seed", "3", "-o", path.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(ok.success());
    let out = Command::new(exe).args(["energy", path.to_str().unwrap(), "--qa0", "3.9", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = load_state(&path).unwrap();
    let mut m = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.9 }, 1.5);
    let e = m.evaluation(&t);
    assert_eq!(v["total"].as_f64().unwrap(), e.reported);
    let sum = v["lateral"].as_f64().unwrap() + v["perimeter"].as_f64().unwrap() + v["volume"].as_f64().unwrap();
    assert!((sum - e.reported).abs() < 1e-12 * e.reported);
    let forces = v["forces"].as_array().unwrap();
    assert_eq!(forces.len(), t.n_columns());
    assert_eq!(forces[7][2].as_f64().unwrap(), -e.gradient[7][2]);
    assert!(v["mean_qa"].as_f64().unwrap() > 3.0);
    // The model the numbers were computed with, its defaults included.
    assert_eq!(v["model"], serde_json::json!({"kp": 10.0, "kv": 100.0, "qa0": 3.9, "small_angle": false}));
}

/// A 4 × 4 jittered honeycomb state written by the CLI to the temporary file `name`.
fn cli_honeycomb(name: &str) -> std::path::PathBuf {
    let path = tmp(name);
    let out = Command::new(env!("CARGO_BIN_EXE_monolayer"))
        .args(["honeycomb", "--nx", "4", "--ny", "4", "--jitter", "0.05", "--seed", "1", "-o", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    path
}

/// A closed stdout ends the CLI quietly (SIGPIPE's default action, as `cat` and ripgrep), never
/// with a panic in `println!` (exit 101): `figure --list | head -c 0`, and the same for a JSON
/// energy report.
#[test]
fn cli_exits_quietly_when_stdout_is_closed() {
    use std::process::Stdio;
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let path = cli_honeycomb("hc-pipe.json");
    for args in [vec!["figure", "--list"], vec!["energy", path.to_str().unwrap(), "--json"]] {
        let mut child = Command::new(exe).args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take()); // the reader goes away before the first line is written
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_ne!(out.status.code(), Some(101), "{args:?}: {stderr}");
        #[cfg(unix)]
        {
            use std::os::unix::process::ExitStatusExt;
            assert!(out.status.signal() == Some(13) || out.status.success(), "{args:?}: {:?}", out.status);
        }
    }
}

/// Progress shows when stderr is not a terminal (a SLURM log, `2> file`): plain lines, no
/// terminal control codes.
#[test]
fn cli_progress_is_logged_when_stderr_is_not_a_terminal() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let (state, out) = (cli_honeycomb("hc-progress.json"), tmp("hc-progress-relaxed.json"));
    let run = Command::new(exe)
        .args(["relax", state.to_str().unwrap(), "--integrator", "euler", "--t", "2", "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.lines().any(|l| l.contains("/2000 steps")), "{stderr}");
    assert!(!stderr.contains('\u{1b}'), "terminal control codes in a log: {stderr:?}");
}

/// CLI values that make no sense are refused with the field and its range: a relaxation shorter
/// than one step, one of more than 10¹⁰ steps, `--jobs 0`.
#[test]
fn cli_refuses_senseless_values() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let state = cli_honeycomb("hc-senseless.json");
    let out = tmp("never-senseless.json");
    for (args, want) in [
        (vec!["--dt", "0.1", "--t", "0.01"], "t = 0.01 is out of range: 0, or at least half of dt (one step)"),
        (vec!["--t", "1e300"], "is out of range: at most 10^10 steps of dt"),
    ] {
        let mut all = vec!["relax", state.to_str().unwrap(), "--integrator", "euler", "-o", out.to_str().unwrap()];
        all.extend(args);
        let r = Command::new(exe).args(&all).output().unwrap();
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success() && stderr.contains(want), "{all:?}: {stderr}");
        assert!(!out.exists());
    }
    let scene = tmp("senseless.toml");
    std::fs::write(
        &scene,
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/honeycomb-relax.toml")).unwrap(),
    )
    .unwrap();
    let r = Command::new(exe)
        .args(["run", scene.to_str().unwrap(), "--jobs", "0", "--cache", tmp("senseless-cache").to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("--jobs = 0 is out of range: 1 to 1024"), "{stderr}");
}

/// Sizes are bounded before anything is allocated: a huge or overflowing nx·ny is refused with the
/// limit, from the CLI and from a scene, instead of a capacity-overflow panic or an abort.
#[test]
fn huge_tissues_are_refused_before_allocation() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let out = tmp("never-huge.json");
    for (nx, ny) in [("9223372036854775807", "4"), ("100000", "100000"), ("4294967296", "4294967296")] {
        let r = Command::new(exe)
            .args(["honeycomb", "--nx", nx, "--ny", ny, "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success() && stderr.contains("at most 2^20 = 1048576 cells"), "{nx} x {ny}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        let r =
            Command::new(exe).args(["disorder", "--nx", nx, "--ny", ny, "-o", out.to_str().unwrap()]).output().unwrap();
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert!(
            !r.status.success() && stderr.contains("at most 2^20 = 1048576 cells"),
            "disorder {nx} x {ny}: {stderr}"
        );
        assert!(!out.exists());
    }
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/honeycomb-relax.toml")).unwrap();
    let huge = with_nx(&text, "9223372036854775807");
    let err = monolayer::scene::Scene::from_toml(&huge).unwrap_err();
    assert!(format!("{err:#}").contains("at most 2^20 = 1048576 cells"), "{err:#}");
}

/// The scene text with its `nx = …` line set to `nx = VALUE`.
fn with_nx(text: &str, value: &str) -> String {
    text.lines()
        .map(|l| if l.trim_start().starts_with("nx =") { format!("nx = {value}") } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

/// A state without cells is refused naming what is wrong (not run to a NaN energy).
#[test]
fn empty_tissues_are_refused() {
    let mut f = valid();
    f.cells.clear();
    assert_eq!(error_of(&f), "the tissue has no cells; a state needs at least one cell");
}

/// `export`: a state file with and without the model; a cached run by its scene and by its key
/// (the same document but for the provenance's source); a relaxation's trajectory; and bad
/// requests refused with the thing at fault named, writing nothing.
#[test]
fn cli_exports_states_runs_and_trajectories_as_vtk() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let run = |args: &[&str]| Command::new(exe).args(args).output().unwrap();
    let state = cli_honeycomb("hc-export.json");
    let (plain, with_model) = (tmp("plain.vtu"), tmp("model.vtu"));
    assert!(run(&["export", state.to_str().unwrap(), "--ascii", "-o", plain.to_str().unwrap()]).status.success());
    assert!(run(&["export", state.to_str().unwrap(), "--ascii", "--qa0", "3.8", "-o", with_model.to_str().unwrap()])
        .status
        .success());
    let (plain, with_model) = (std::fs::read_to_string(plain).unwrap(), std::fs::read_to_string(with_model).unwrap());
    // 16 cells and two edges of each of the 48 junctions.
    assert!(plain.contains("NumberOfCells=\"112\"") && !plain.contains("energy_volume"));
    assert!(with_model.contains("Name=\"energy_volume\""));
    // A state `relax` wrote carries its model: exported without --qa0, it has the per-cell energies
    // of that model, the same as with the model given.
    let relaxed = tmp("hc-export-relaxed.json");
    let r = run(&["relax", state.to_str().unwrap(), "--qa0", "3.8", "--t", "0.01", "-o", relaxed.to_str().unwrap()]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let (recorded, given) = (tmp("recorded.vtu"), tmp("given.vtu"));
    assert!(run(&["export", relaxed.to_str().unwrap(), "--ascii", "-o", recorded.to_str().unwrap()]).status.success());
    assert!(run(&["export", relaxed.to_str().unwrap(), "--ascii", "--qa0", "3.8", "-o", given.to_str().unwrap()])
        .status
        .success());
    let (recorded, given) = (std::fs::read_to_string(recorded).unwrap(), std::fs::read_to_string(given).unwrap());
    assert!(recorded.contains("state provenance") && given.contains("command line"));
    let data = |doc: &str| doc.split("<CellData").nth(1).unwrap().to_string();
    assert_eq!(data(&recorded), data(&given), "the recorded model's energies differ from the given one's");
    // A cached run, by scene and by key.
    let scene = tmp("export.toml");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/honeycomb-relax.toml"), &scene).unwrap();
    let cache = tmp("export-cache");
    let (s, c) = (scene.to_str().unwrap(), cache.to_str().unwrap());
    let missing = run(&["export", "--scene", s, "--cache", c, "-o", tmp("never.vtu").to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(
        !missing.status.success() && stderr.contains("has no run in") && stderr.contains("monolayer run"),
        "{stderr}"
    );
    assert!(run(&["run", s, "--cache", c]).status.success());
    let (by_scene, by_key) = (tmp("by-scene.vtu"), tmp("by-key.vtu"));
    assert!(run(&["export", "--scene", s, "--cache", c, "--ascii", "-o", by_scene.to_str().unwrap()]).status.success());
    let key = std::fs::read_dir(cache.join("runs")).unwrap().flatten().next().unwrap().path();
    let key = key.file_stem().unwrap().to_str().unwrap().to_string();
    assert!(run(&["export", "--key", &key, "--cache", c, "--ascii", "-o", by_key.to_str().unwrap()]).status.success());
    // The same tissue, arrays and model; the provenance (field data, comment) names the source.
    let body = |p: &PathBuf| std::fs::read_to_string(p).unwrap().split("<Piece").nth(1).unwrap().to_string();
    assert_eq!(body(&by_scene), body(&by_key));
    assert!(body(&by_key).contains("Name=\"energy_lateral\""));
    // Bad requests.
    let never = tmp("never-export.vtu");
    let n = never.to_str().unwrap();
    for (args, want) in [
        (vec!["export", "--key", "zz", "--cache", c, "-o", n], "a key is the hexadecimal name of a file"),
        (vec!["export", "--key", "0123456789abcdef", "--cache", c, "-o", n], "0123456789abcdef.json"),
        (vec!["export", "-o", n], "export needs a state file, --scene FILE or --key KEY"),
        (vec!["export", state.to_str().unwrap(), "-o", "out.json"], "must end in .vtu"),
        (vec!["export", state.to_str().unwrap(), "--qa0=-1", "-o", n], "qa0 = -1 is out of range"),
    ] {
        let r = run(&args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success() && stderr.contains(want), "{args:?}: {stderr}");
        assert!(!never.exists());
    }
    // A trajectory: frames at 0, every 20 steps and the last, listed in the .pvd.
    let dir = tmp("trajectory");
    let out = tmp("relaxed-export.json");
    let r = run(&[
        "relax",
        state.to_str().unwrap(),
        "--qa0",
        "3.8",
        "--t",
        "0.05",
        "--trajectory",
        dir.to_str().unwrap(),
        "--every",
        "20",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let pvd = std::fs::read_to_string(dir.join("trajectory.pvd")).unwrap();
    for (k, step) in [0, 20, 40, 50].iter().enumerate() {
        let frame = format!("frame_{k:06}.vtu");
        assert!(pvd.contains(&frame), "{frame}: {pvd}");
        let text = String::from_utf8_lossy(&std::fs::read(dir.join(&frame)).unwrap()).to_string();
        assert!(text.contains(&format!("\"step\": {step}")), "{frame}");
    }
    assert!(!dir.join("frame_000004.vtu").exists());
    // A scene's stages: Euler frames every 20 steps, then the FIRE stage's end; the run equals the
    // cached one.
    let two = tmp("two-stages.toml");
    std::fs::write(
        &two,
        "seed = 1\n[tissue]\nkind = \"honeycomb\"\nnx = 4\nny = 4\nh0 = 1.5\njitter = 0.05\nseed = 1\n[model]\nqa0 = 3.8\n\
         [[stages]]\nintegrator = { kind = \"euler\", dt = 1e-3, time = 0.05 }\n\
         [[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n",
    )
    .unwrap();
    let scene_dir = tmp("scene-trajectory");
    let r = run(&[
        "run",
        two.to_str().unwrap(),
        "--cache",
        c,
        "--trajectory",
        scene_dir.to_str().unwrap(),
        "--every",
        "20",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let traced = String::from_utf8_lossy(&r.stdout).to_string();
    let pvd = std::fs::read_to_string(scene_dir.join("trajectory.pvd")).unwrap();
    assert_eq!(
        pvd.matches("<DataSet").count(),
        5,
        "steps 0, 20, 40, the Euler stage's end, the FIRE stage's end: {pvd}"
    );
    let last = String::from_utf8_lossy(&std::fs::read(scene_dir.join("frame_000004.vtu")).unwrap()).to_string();
    // The .pvd's times are the simulated times: 0, 0.02, 0.04, the Euler end 0.05 and the FIRE
    // stage's end at the time it started from.
    let times: Vec<f64> =
        pvd.split("timestep=\"").skip(1).map(|t| t.split('"').next().unwrap().parse().unwrap()).collect();
    assert_eq!(times.len(), 5);
    assert!((times[1] - 0.02).abs() < 1e-12 && (times[3] - 0.05).abs() < 1e-12 && times[4] == times[3], "{times:?}");
    assert!(last.contains("\"end_of_stage\": true") && last.contains("\"stage\": 1"));
    let cached = run(&["run", two.to_str().unwrap(), "--cache", c]);
    let cached = String::from_utf8_lossy(&cached.stdout).to_string();
    let energy = |s: &str| s.split("  w ").nth(1).unwrap().split_whitespace().next().unwrap().to_string();
    assert_eq!(energy(&traced), energy(&cached), "{traced} against {cached}");
    let r = run(&[
        "relax",
        state.to_str().unwrap(),
        "--integrator",
        "fire",
        "--trajectory",
        dir.to_str().unwrap(),
        "-o",
        n,
    ]);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--integrator euler"));
}

/// Machine-readable results and exit status: `--version` names the git revision; `relax`, `run`
/// and `figure` print JSON with `--json`; a FIRE relaxation out of its budget exits with 3, a bad
/// file with 1, a bad command line with 2.
#[test]
fn cli_json_results_and_exit_status() {
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let run = |args: &[&str]| Command::new(exe).args(args).output().unwrap();
    let version = run(&["--version"]);
    let version = String::from_utf8_lossy(&version.stdout).to_string();
    assert!(version.contains(env!("CARGO_PKG_VERSION")) && version.contains("(git "), "{version}");
    let state = cli_honeycomb("hc-json.json");
    let out = tmp("relaxed-json.json");
    let (s, o) = (state.to_str().unwrap(), out.to_str().unwrap());
    let r = run(&["relax", s, "--integrator", "fire", "--qa0", "3.8", "--json", "-o", o]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["report"]["integrator"], "fire");
    assert!(v["energies"]["lateral"].as_f64().unwrap() > 0.0 && v["max_force"].as_f64().unwrap() < 1e-7, "{v}");
    let r = run(&[
        "relax",
        s,
        "--integrator",
        "fire",
        "--qa0",
        "3.8",
        "--max-steps",
        "3",
        "-o",
        tmp("never-json.json").to_str().unwrap(),
    ]);
    // Out of its budget, FIRE keeps its work: the state it reached is written, marked unconverged,
    // and the exit status says so.
    assert_eq!(r.status.code(), Some(3), "{}", String::from_utf8_lossy(&r.stderr));
    let kept: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp("never-json.json")).unwrap()).unwrap();
    assert_eq!(kept["provenance"]["converged"], false, "{}", kept["provenance"]);
    assert_eq!(kept["provenance"]["parameters"]["relaxation"]["termination"], "steplimit");
    assert_eq!(kept["provenance"]["report"]["steps"], 3);
    assert_eq!(run(&["energy", tmp("does-not-exist.json").to_str().unwrap()]).status.code(), Some(1));
    assert_eq!(run(&["relax", s, "--no-such-flag"]).status.code(), Some(2));
    // `run --json`: one object per scene.
    let scene = tmp("json.toml");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/honeycomb-relax.toml"), &scene).unwrap();
    let cache = tmp("json-cache");
    let r = run(&["run", scene.to_str().unwrap(), "--cache", cache.to_str().unwrap(), "--json"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert!(v["key"].as_str().unwrap().len() == 64 && v["shape"]["qa"]["mean"].as_f64().is_some(), "{v}");
    // `figure --json`: one object per figure, naming its files.
    let dir = tmp("json-figures");
    let r = run(&[
        "figure",
        "figS10",
        "--preset",
        "smoke",
        "--cache",
        cache.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["figure"], "figS10");
    assert!(std::path::Path::new(v["tables"][0].as_str().unwrap()).is_file(), "{v}");
}

/// Tissue heights far outside the model's regime are refused where they enter, naming `h0`: in a
/// state file and on the command line, not as a jitter error or a failure far downstream.
#[test]
fn extreme_heights_are_refused_naming_h0() {
    for h0 in [1e-300, 1e300, 0.0, -1.0] {
        let mut f = valid();
        f.h0 = h0;
        let msg = error_of(&f);
        assert!(msg.contains("h0 =") && msg.contains("between 0.001 and 1000"), "{h0}: {msg}");
    }
    let exe = env!("CARGO_BIN_EXE_monolayer");
    let out = tmp("never-h0.json");
    let r = Command::new(exe).args(["honeycomb", "--h0", "1e308", "-o", out.to_str().unwrap()]).output().unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && stderr.contains("h0 = ") && !stderr.contains("jitter"), "{stderr}");
    assert!(!out.exists());
}

//! Scenes and the run cache: TOML round trip, only enabled terms, cache hits, no stale entries,
//! parallel = serial.

use monolayer::cache::RunCache;
use monolayer::protocols::DisorderSpec;
use monolayer::scene::*;
use monolayer::terms::Component;

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("monolayer-scenes-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn relax_scene(qa0: f64) -> Scene {
    Scene {
        seed: 1,
        tissue: TissueSource::Honeycomb { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 2 },
        rescale_h0: None,
        model: ModelSpec {
            kp: 10.0,
            kv: 100.0,
            qa0,
            small_angle: None,
            ape_2d: false,
            qa0_cells: None,
            line_tension: false,
            terms: Default::default(),
        },
        stages: vec![Stage {
            integrator: Integrator::Fire { ftol: 1e-9, max_steps: 100_000, allow_unconverged: false },
            t1: None,
            noise: None,
            resolve_four_fold: false,
            halvings: 2,
            allow_unconverged: false,
        }],
        protocol: None,
    }
}

#[test]
fn scenes_round_trip_through_toml() {
    let mut s = relax_scene(3.9);
    s.tissue = TissueSource::Disorder(DisorderSpec { time: 5.0, ..DisorderSpec::paper(12, 12, 3) });
    s.rescale_h0 = Some(2.0);
    s.model.small_angle = Some(AngleSpec { k_alpha: 1.0, alpha0: 0.05, min_edge: 0.01 });
    s.stages.insert(
        0,
        Stage {
            integrator: Integrator::Euler { dt: 1e-3, time: 10.0 },
            t1: Some(monolayer::dynamics::T1Settings::default()),
            noise: None,
            resolve_four_fold: true,
            halvings: 2,
            allow_unconverged: false,
        },
    );
    let text = s.to_toml();
    assert_eq!(Scene::from_toml(&text).unwrap(), s, "{text}");
    let doc = "seed = 1\n[tissue]\nkind = \"honeycomb\"\nnx = 12\nny = 12\nh0 = 1.5\njitter = 0.05\n\n[model]\nqa0 = 3.0\n\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n";
    let parsed = Scene::from_toml(doc).unwrap();
    assert_eq!(parsed.model.kp, 10.0);
    assert_eq!(parsed.model.kv, 100.0);
}

#[test]
fn a_procedure_on_a_tissue_in_memory_is_the_scene_run() {
    // Euler with T1s, then FIRE: the stages a scene runs, applied to the tissue its source
    // builds, without the source.
    let mut scene = relax_scene(3.9);
    scene.seed = 5;
    scene.stages.insert(
        0,
        Stage {
            integrator: Integrator::Euler { dt: 1e-3, time: 2.0 },
            t1: Some(monolayer::dynamics::T1Settings { threshold: 0.01, t4: 0.02, split: 0.001 }),
            noise: None,
            resolve_four_fold: true,
            halvings: 2,
            allow_unconverged: false,
        },
    );
    let tissue = scene.tissue.build().unwrap();
    let by_scene = scene.run_from(tissue.clone(), &mut monolayer::dynamics::Silent).unwrap();
    let by_procedure = scene.procedure().run(tissue, &mut monolayer::dynamics::Silent).unwrap();
    assert_eq!(by_scene, by_procedure);
    // Its checks are the scene's, without the tissue's.
    let empty = Procedure { stages: &[], protocol: None, ..scene.procedure() };
    assert!(empty.validate().unwrap_err().to_string().contains("stages"));
}

#[test]
fn a_scene_starts_from_a_state_file_keyed_by_its_content() {
    let dir = tmpdir("state-source");
    std::fs::create_dir_all(dir.join("tissues")).unwrap();
    let honeycomb = TissueSource::Honeycomb { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 2 };
    let state = dir.join("tissues/mine.json");
    monolayer::state::save_state(&state, &honeycomb.build().unwrap(), None).unwrap();
    let text = relax_scene(3.9).to_toml().replace(
        "[tissue]\nkind = \"honeycomb\"\nnx = 6\nny = 6\nh0 = 1.5\njitter = 0.05\nseed = 2",
        "[tissue]\nkind = \"state\"\npath = \"tissues/mine.json\"",
    );
    assert!(text.contains("kind = \"state\""), "{text}");
    let mut scene = Scene::from_toml(&text).unwrap();
    scene.pin_state_files(Some(&dir)).unwrap();
    let TissueSource::State { path, sha256 } = &scene.tissue else { panic!("{:?}", scene.tissue) };
    assert_eq!(path, &state);
    assert_eq!(*sha256, monolayer::io_util::sha256_hex(&std::fs::read(&state).unwrap()));
    // The same tissue as the honeycomb scene's, the same run.
    let cache = RunCache::new(dir.join("cache"));
    let from_state = cache.run(&scene, false).unwrap().0;
    assert_eq!(from_state.state, cache.run(&relax_scene(3.9), false).unwrap().0.state);
    assert!(scene.describe().starts_with("state "));
    // The key follows the content: another tissue in the same file is another scene ...
    let key = RunCache::key(&scene);
    let other = TissueSource::Honeycomb { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 3 };
    monolayer::state::save_state(&state, &other.build().unwrap(), None).unwrap();
    let mut again = Scene::from_toml(&text).unwrap();
    again.pin_state_files(Some(&dir)).unwrap();
    assert_ne!(RunCache::key(&again), key);
    // ... and the pinned scene refuses the changed file rather than run on it.
    let e = format!("{:#}", scene.tissue.build().unwrap_err());
    assert!(e.contains("tissue.sha256") && e.contains("changed"), "{e}");
    // A missing file names the field and the path; a malformed digest the field.
    let mut missing = Scene::from_toml(&text.replace("tissues/mine.json", "tissues/none.json")).unwrap();
    let e = format!("{:#}", missing.pin_state_files(Some(&dir)).unwrap_err());
    assert!(e.contains("tissue.path") && e.contains("none.json"), "{e}");
    let bad = text.replace("path = \"tissues/mine.json\"", "path = \"tissues/mine.json\"\nsha256 = \"abc\"");
    let e = format!("{:#}", Scene::from_toml(&bad).unwrap_err());
    assert!(e.contains("tissue.sha256"), "{e}");
}

#[test]
fn bad_scenes_name_the_field() {
    let unknown = "[tissue]\nkind = \"honeycomb\"\nnx = 6\nny = 6\nh0 = 1.5\n[model]\nqa0 = 3.0\nkpp = 1.0\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n";
    let msg = format!("{:#}", Scene::from_toml(unknown).unwrap_err());
    assert!(msg.contains("kpp"), "{msg}");
    let bad_dt = "[tissue]\nkind = \"honeycomb\"\nnx = 6\nny = 6\nh0 = 1.5\n[model]\nqa0 = 3.0\n[[stages]]\nintegrator = { kind = \"euler\", dt = -1.0, time = 1.0 }\n";
    assert!(format!("{:#}", Scene::from_toml(bad_dt).unwrap_err()).contains("dt = -1 is out of range"));
    let fire_t1 = "[tissue]\nkind = \"honeycomb\"\nnx = 6\nny = 6\nh0 = 1.5\n[model]\nqa0 = 3.0\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\nt1 = { threshold = 0.01, t4 = 0.02, split = 0.001 }\n";
    assert!(format!("{:#}", Scene::from_toml(fire_t1).unwrap_err()).contains("stages.t1"));
}

#[test]
fn the_model_holds_only_the_enabled_terms() {
    let mut m = relax_scene(3.0).model;
    assert_eq!(m.build(1.5).unwrap().term_names(), vec!["lateral", "perimeter", "volume"]);
    m.kp = 0.0;
    assert_eq!(m.build(1.5).unwrap().term_names(), vec!["lateral", "volume"]);
    m.kp = 10.0;
    m.small_angle = Some(AngleSpec { k_alpha: 1.0, alpha0: 0.05, min_edge: 0.01 });
    assert_eq!(m.build(1.5).unwrap().term_names(), vec!["lateral", "perimeter", "volume", "small_angle"]);
    m.small_angle = None;
    m.ape_2d = true;
    assert_eq!(m.build(1.5).unwrap().term_names(), vec!["perimeter", "area"]);
}

#[test]
fn the_cache_serves_finished_runs_and_never_a_stale_one() {
    let cache = RunCache::new(tmpdir("cache"));
    let s = relax_scene(3.5);
    let (a, hit) = cache.run(&s, false).unwrap();
    assert!(!hit);
    let (b, hit) = cache.run(&s, false).unwrap();
    assert!(hit);
    assert_eq!(a, b);
    // A changed scene has another key and is computed afresh.
    let s2 = relax_scene(3.6);
    assert_ne!(RunCache::key(&s), RunCache::key(&s2));
    assert!(cache.get(&s2).is_none());
    // An entry whose stored scene differs from the request is not served, even under its key.
    let (c, _) = cache.run(&s2, false).unwrap();
    std::fs::copy(cache.run_path(&s2), cache.run_path(&s)).unwrap();
    assert!(cache.get(&s).is_none(), "a mismatched entry was served");
    let (d, hit) = cache.run(&s, false).unwrap();
    assert!(!hit && d == a && d != c);
    // A truncated (interrupted) entry is not served either.
    std::fs::write(cache.run_path(&s), "{\"request\": ").unwrap();
    assert!(cache.get(&s).is_none());
    // --force recomputes.
    let (_, hit) = cache.run(&s, true).unwrap();
    assert!(!hit);
}

/// Rewrites the entry of a cache file with `edit` and seals it again with a valid digest (what
/// a buggy writer could leave), or, with `reseal = false`, as a hand edit that keeps valid JSON.
fn edit_entry(path: &std::path::Path, reseal: bool, edit: impl Fn(&mut serde_json::Value)) {
    let file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut entry = file["entry"].clone();
    edit(&mut entry);
    let text = entry.to_string();
    let digest = if reseal {
        format!("sha256:{}", monolayer::io_util::sha256_hex(text.as_bytes()))
    } else {
        file["digest"].as_str().unwrap().to_string()
    };
    std::fs::write(path, format!("{{\"digest\":\"{digest}\",\"entry\":{text}}}")).unwrap();
}

fn moved_aside(cache: &RunCache) -> usize {
    std::fs::read_dir(cache.root().join("invalid")).map_or(0, |d| d.count())
}

/// The cache serves only what it can verify: an entry edited by hand (valid JSON, stale digest),
/// one in an older format, and a disorder tissue whose state is no valid tissue (with a valid
/// digest) are moved aside to `invalid/` and recomputed, bit for bit; the CLI names the file.
#[test]
fn the_cache_verifies_what_it_serves() {
    let cache = RunCache::new(tmpdir("verify"));
    let s = relax_scene(3.7);
    let (a, _) = cache.run(&s, false).unwrap();
    let path = cache.run_path(&s);
    assert!(std::fs::read_to_string(&path).unwrap().starts_with("{\"digest\":\"sha256:"));
    // A number changed by hand.
    edit_entry(&path, false, |e| e["result"]["energy"] = serde_json::json!(1.0));
    assert!(cache.get(&s).is_none(), "an edited entry was served");
    assert_eq!(moved_aside(&cache), 1);
    assert!(!path.exists());
    let (b, hit) = cache.run(&s, false).unwrap();
    assert!(!hit && b == a);
    // An entry without a digest (another format).
    let file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    std::fs::write(&path, file["entry"].to_string()).unwrap();
    assert!(cache.get(&s).is_none());
    assert_eq!(moved_aside(&cache), 2);
    // A disorder tissue whose state is not a valid tissue: refused, moved aside, made again.
    let src = TissueSource::Disorder(DisorderSpec { time: 0.5, ..DisorderSpec::paper(6, 6, 4) });
    let t = cache.tissue(&src, false).unwrap();
    edit_entry(&cache.tissue_path(&src), true, |e| e["result"]["cells"][3].as_array_mut().unwrap().reverse());
    assert!(!cache.has_tissue(&src));
    assert_eq!(moved_aside(&cache), 3);
    let again = cache.tissue(&src, false).unwrap();
    assert_eq!(again.columns(), t.columns());
    assert!(cache.has_tissue(&src));
    // Through the CLI: the file is named and the run computed again.
    cache.run(&s, false).unwrap();
    let scene_file = cache.root().join("scene.toml");
    std::fs::write(&scene_file, s.to_toml()).unwrap();
    edit_entry(&path, false, |e| e["result"]["t1_count"] = serde_json::json!(7));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_monolayer"))
        .args(["run", scene_file.to_str().unwrap(), "--cache", cache.root().to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "cache entry {} cannot be served: its content does not match its digest",
            path.display()
        )) && stderr.contains("moved to"),
        "{stderr}"
    );
    assert_eq!(cache.get(&s).unwrap(), a);
}

#[test]
fn parallel_runs_equal_serial_runs_bit_for_bit() {
    let scenes: Vec<Scene> = [3.0, 3.4, 3.8, 4.0].iter().map(|&q| relax_scene(q)).collect();
    let serial = RunCache::new(tmpdir("serial")).run_all(&scenes, 1, false, &|_, _| {}).unwrap();
    let parallel = RunCache::new(tmpdir("parallel")).run_all(&scenes, 2, false, &|_, _| {}).unwrap();
    assert_eq!(serial, parallel);
    for (r, s) in serial.iter().zip(&scenes) {
        assert!(r.stages[0].max_force <= 1e-9);
        assert!(r.shape.qa.mean > 3.7 || s.model.qa0 < 3.72);
    }
}

#[test]
fn disorder_tissues_are_made_once_and_shared() {
    let cache = RunCache::new(tmpdir("shared"));
    let src = TissueSource::Disorder(DisorderSpec { time: 2.0, ..DisorderSpec::paper(12, 12, 9) });
    let scenes: Vec<Scene> = [3.0, 3.9]
        .iter()
        .map(|&q| Scene {
            tissue: src.clone(),
            stages: vec![Stage {
                integrator: Integrator::Euler { dt: 1e-3, time: 1.0 },
                t1: None,
                noise: None,
                resolve_four_fold: false,
                halvings: 2,
                allow_unconverged: false,
            }],
            protocol: None,
            ..relax_scene(q)
        })
        .collect();
    cache.run_all(&scenes, 2, false, &|_, _| {}).unwrap();
    let tissues = std::fs::read_dir(cache.root().join("tissues")).unwrap().count();
    assert_eq!(tissues, 1);
    let direct = src.build().unwrap();
    let cached = cache.tissue(&src, false).unwrap();
    assert_eq!(direct.columns(), cached.columns());
}

/// A mechanics scene: its tissue is another scene's end state, served from that scene's cached
/// run; it round-trips through TOML; bad protocol parameters name the field.
#[test]
fn mechanics_scenes_start_from_a_cached_end_state() {
    let prep = relax_scene(3.6);
    let shear = Scene {
        seed: 1,
        tissue: TissueSource::Relaxed { scene: Box::new(prep.clone()) },
        rescale_h0: None,
        model: prep.model.clone(),
        stages: Vec::new(),
        protocol: Some(Protocol::PureShear {
            strains: vec![0.99, 1.0, 1.01],
            relax: Integrator::Fire { ftol: 1e-9, max_steps: 100_000, allow_unconverged: false },
        }),
    };
    assert_eq!(Scene::from_toml(&shear.to_toml()).unwrap(), shear, "{}", shear.to_toml());
    let cache = RunCache::new(tmpdir("mechanics"));
    let r = cache.run_all(std::slice::from_ref(&shear), 1, false, &|_, _| {}).unwrap();
    // The preparation was run once and stored; the shear started from its final state.
    let p = cache.get(&prep).expect("the preparation is cached");
    assert_eq!(r[0].initial, p.shape);
    let Some(Measurement::PureShear(s)) = &r[0].measurement else { panic!("a shear measurement") };
    assert_eq!(s.points.len(), 3);
    assert!(s.fit.g > 0.0 && s.points.iter().all(|q| q.relaxation.max_force <= 1e-9), "{s:?}");
    // Bad inputs.
    let mut bad = shear.clone();
    bad.protocol = Some(Protocol::PureShear {
        strains: vec![1.0],
        relax: Integrator::Fire { ftol: 1e-9, max_steps: 10, allow_unconverged: false },
    });
    assert!(bad.validate().unwrap_err().to_string().contains("protocol.strains"));
    bad.protocol = Some(Protocol::T1Barrier {
        junctions: 0,
        seed: 1,
        relax: Integrator::Fire { ftol: 1e-9, max_steps: 10, allow_unconverged: false },
    });
    assert!(bad.validate().unwrap_err().to_string().contains("protocol.junctions"));
    bad.protocol = None;
    assert!(bad.validate().unwrap_err().to_string().contains("stages"));
}

/// Nested tables are checked like the top level: an unknown field in a disorder tissue table, in
/// a stage's T1 settings or in the small-angle parameters is refused with its name, and every
/// T1, small-angle and disorder parameter out of range is refused naming its field.
#[test]
fn nested_tables_refuse_unknown_fields_and_bad_values() {
    let disorder = "[tissue]\nkind = \"disorder\"\nnx = 12\nny = 12\nh0 = 1.5\nsigma = 0.35\ntau = 1.0\nkv = 100.0\n\
                    time = 10.0\ndt = 1e-3\nseed = 1\nt1 = { threshold = 0.01, t4 = 0.02, split = 0.001 }\n";
    let stage = "[[stages]]\nintegrator = { kind = \"euler\", dt = 1e-3, time = 1.0 }\n";
    let model = "[model]\nqa0 = 3.8\n";
    let scene = |tissue: &str, model: &str, stage: &str| format!("seed = 1\n{tissue}{model}{stage}");
    assert!(Scene::from_toml(&scene(disorder, model, stage)).is_ok());
    for (text, want) in [
        (scene(&disorder.replace("seed = 1\n", "seed = 1\nsigmaa = 0.4\n"), model, stage), "sigmaa"),
        (scene(&disorder.replace("split = 0.001", "split = 0.001, spilt = 2"), model, stage), "spilt"),
        (scene(disorder, "[model]\nqa0 = 3.8\nsmall_angle = { k_alpha = 1.0, alpha_0 = 0.05 }\n", stage), "alpha_0"),
        (scene(&disorder.replace("kv = 100.0", "kv = -1.0"), model, stage), "kv = -1 is out of range"),
        (scene(&disorder.replace("threshold = 0.01", "threshold = nan"), model, stage), "t1.threshold = NaN"),
        (scene(&disorder.replace("t4 = 0.02", "t4 = -1.0"), model, stage), "t1.t4 = -1 is out of range"),
        (scene(&disorder.replace("split = 0.001", "split = 0.05"), model, stage), "t1.split = 0.05 is out of range"),
        (
            scene(disorder, "[model]\nqa0 = 3.8\nsmall_angle = { alpha0 = 4.0 }\n", stage),
            "model.small_angle.alpha0 = 4 is out of range",
        ),
        (
            scene(disorder, "[model]\nqa0 = 3.8\nsmall_angle = { k_alpha = -1.0 }\n", stage),
            "model.small_angle.k_alpha = -1 is out of range",
        ),
        (
            scene(disorder, model, &format!("{stage}t1 = {{ threshold = 0.01, t4 = 0.02, split = -1.0 }}\n")),
            "t1.split = -1 is out of range",
        ),
        (scene(disorder, model, &format!("{stage}halvings = 99\n")), "stages.halvings = 99 is out of range"),
    ] {
        let msg = format!("{:#}", Scene::from_toml(&text).unwrap_err());
        assert!(msg.contains(want), "{want}: {msg}\n{text}");
    }
}

#[test]
fn a_time_series_records_every_stage_at_its_interval() {
    use monolayer::dynamics::TimeSeries;
    let mut scene = relax_scene(3.9);
    scene.stages = vec![
        Stage {
            integrator: Integrator::Euler { dt: 1e-3, time: 1.0 },
            t1: None,
            noise: None,
            resolve_four_fold: false,
            halvings: 2,
            allow_unconverged: false,
        },
        scene.stages[0].clone(),
    ];
    let tissue = scene.tissue.build().unwrap();
    let names = scene.model.build(tissue.h0()).unwrap().components().to_vec();
    let mut series = TimeSeries::new(250, names.clone());
    let r = scene.run_from(tissue.clone(), &mut series).unwrap();
    // Steps 0, 250, …, 1000 of the Euler stage, then the FIRE stage's iterations 0, 250, … (its
    // own time); recording changes nothing of the run.
    let euler: Vec<u64> = series.rows().iter().filter(|row| row.stage == 0).map(|row| row.step).collect();
    assert_eq!(euler, [0, 250, 500, 750, 1000]);
    let fire: Vec<u64> = series.rows().iter().filter(|row| row.stage == 1).map(|row| row.step).collect();
    assert!(fire.len() >= 2 && fire[0] == 0, "{fire:?}");
    assert!(fire.iter().enumerate().all(|(i, &s)| s == 250 * i as u64), "{fire:?}");
    assert!((fire.len() as u64 - 1) * 250 <= r.stages[1].steps, "{fire:?} within {} iterations", r.stages[1].steps);
    assert!(series.rows().iter().all(|row| row.topology_changes == 0));
    assert_eq!(r, scene.run_from(tissue.clone(), &mut monolayer::dynamics::Silent).unwrap());
    let (euler_rows, fire_rows): (Vec<_>, Vec<_>) = series.rows().iter().partition(|row| row.stage == 0);
    assert_eq!(fire_rows[0].energy, euler_rows.last().unwrap().energy, "FIRE starts where Euler ended");
    // The first row is the initial state's energy; without noise the energy only falls; each
    // row's components sum to its total.
    let mut model = scene.model.build(tissue.h0()).unwrap();
    assert_eq!(series.rows()[0].energy, model.evaluation(&tissue).reported);
    assert!(euler_rows.windows(2).all(|w| w[1].energy <= w[0].energy));
    for row in series.rows() {
        assert_eq!(row.energies.len(), names.len());
        let sum: f64 = row.energies.iter().sum();
        assert!((sum - row.energy).abs() <= 1e-12 * row.energy.abs(), "{sum} vs {}", row.energy);
    }
    assert!(r.energy < series.rows()[4].energy);
    let csv = series.to_csv().unwrap();
    assert!(csv.starts_with("stage,step,t,energy,energy_lateral,energy_perimeter,energy_volume,max_force,"));
    assert_eq!(csv.lines().count(), 1 + series.rows().len());
}

/// A noisy Euler stage with T1s, from the regular honeycomb with k_p = 0, is the paper's disorder
/// generation (docs/model.md §4): the same tissue, bit for bit, with its line tensions.
#[test]
fn a_noisy_stage_with_t1s_is_the_disorder_generation() {
    let spec = DisorderSpec { time: 3.0, ..DisorderSpec::paper(6, 6, 7) };
    let (generated, _) = monolayer::protocols::generate_disorder(&spec, &mut monolayer::dynamics::Silent).unwrap();
    let scene = Scene::from_toml(
        r#"
seed = 7
[tissue]
kind = "honeycomb"
nx = 6
ny = 6
h0 = 1.5
[model]
kp = 0.0
qa0 = 3.0
[[stages]]
integrator = { kind = "euler", dt = 0.001, time = 3.0 }
t1 = true
noise = { sigma = 0.35 }
resolve_four_fold = true
"#,
    )
    .unwrap();
    assert_eq!(scene.stages[0].t1, Some(monolayer::dynamics::T1Settings::default()), "t1 = true: the paper's");
    assert_eq!(scene.stages[0].noise.unwrap().tau, 1.0, "tau defaults to 1");
    let r = scene.run_from(scene.tissue.build().unwrap(), &mut monolayer::dynamics::Silent).unwrap();
    assert!(r.t1_count > 0);
    let end = r.state.into_tissue().unwrap();
    assert_eq!(end.columns(), generated.columns());
    assert_eq!(end.junction_tensions(), generated.junction_tensions());
    assert!(end.junction_tensions().is_some());
    // The line tensions acted in the stage only: the run's final energies are the model's.
    assert!(r.energies.get(Component::LineTension).is_none(), "{:?}", r.energies);
    assert!(r.stages[0].term_energies.get(Component::LineTension).is_some());
    // Noise needs a time.
    let fire = scene.to_toml().replace("kind = \"euler\"\ndt = 0.001\ntime = 3.0", "kind = \"fire\"\nftol = 1e-8");
    let err = format!(
        "{:#}",
        Scene::from_toml(&fire.replace("[stages.t1]\nthreshold = 0.01\nt4 = 0.02\nsplit = 0.001\n", "")).unwrap_err()
    );
    assert!(err.contains("stages.noise"), "{err}");
    let err = format!("{:#}", Scene::from_toml(&scene.to_toml().replace("sigma = 0.35", "sigma = -1.0")).unwrap_err());
    assert!(err.contains("noise.sigma = -1"), "{err}");
}

/// `docs/scene-reference.md` is what the code generates (`monolayer scene --reference`), and the
/// defaults it lists are the ones a scene runs with and records in its canonical TOML (its key).
#[test]
fn the_scene_reference_is_current_and_its_defaults_are_applied() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene-reference.md");
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == monolayer::scene::reference::markdown(),
        "docs/scene-reference.md is stale: run `monolayer scene --reference > docs/scene-reference.md`"
    );
    let minimal = Scene::from_toml(
        "[tissue]\nkind = \"disorder\"\nnx = 6\nny = 6\n\n[model]\nqa0 = 3.8\n\n[[stages]]\n\
         integrator = { kind = \"euler\", dt = 0.001, time = 1.0 }\nt1 = {}\n",
    )
    .unwrap();
    assert_eq!(minimal.tissue, TissueSource::Disorder(DisorderSpec::paper(6, 6, 0)));
    assert_eq!((minimal.model.kp, minimal.model.kv), (10.0, 100.0));
    assert_eq!(minimal.stages[0].t1, Some(monolayer::dynamics::T1Settings::default()));
    assert_eq!(minimal.stages[0].halvings, monolayer::dynamics::HALVINGS);
    let canonical = minimal.to_toml();
    for written in ["kp = 10.0", "kv = 100.0", "sigma = 0.35", "time = 1000.0", "threshold = 0.01", "halvings = 6"] {
        assert!(canonical.contains(written), "{written} in\n{canonical}");
    }
    // Written out in full, the scene is the same scene: the same key.
    assert_eq!(RunCache::key(&Scene::from_toml(&canonical).unwrap()), RunCache::key(&minimal));
}

/// A scene's mixed tissue: one q_a0 per cell, checked against the tissue before any work.
#[test]
fn per_cell_targets_must_match_the_tissue() {
    let base = "[tissue]\nkind = \"honeycomb\"\nnx = 4\nny = 4\nh0 = 1.5\njitter = 0.05\n\n[model]\nqa0 = 3.8\nline_tension = true\n\
                QA\n\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-8 }\n";
    let cells = |n: usize| format!("qa0_cells = [{}]", vec!["3.9"; n].join(", "));
    let ok = Scene::from_toml(&base.replace("QA", &cells(16))).unwrap();
    let r = ok.run_from(ok.tissue.build().unwrap(), &mut monolayer::dynamics::Silent).unwrap();
    let uniform = Scene::from_toml(&base.replace("QA", "").replace("qa0 = 3.8", "qa0 = 3.9")).unwrap();
    let u = uniform.run_from(uniform.tissue.build().unwrap(), &mut monolayer::dynamics::Silent).unwrap();
    assert!((r.energy - u.energy).abs() < 1e-9, "{} vs {}", r.energy, u.energy);
    assert_ne!(RunCache::key(&ok), RunCache::key(&uniform));
    let short = Scene::from_toml(&base.replace("QA", &cells(15))).unwrap();
    let err =
        format!("{:#}", short.run_from(short.tissue.build().unwrap(), &mut monolayer::dynamics::Silent).unwrap_err());
    assert!(err.contains("model.qa0_cells = 15"), "{err}");
}

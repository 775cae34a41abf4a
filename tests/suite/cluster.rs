//! Sweeps beyond one process: plan, run one line, collect. The binary itself is driven the way a
//! cluster drives it (`xargs -P 2`, eight concurrent processes on one cache, a killed task), and
//! what it assembles is compared with a build in this process, bit for bit.
//! The same path under a real SLURM is `.ci/slurm-test`.

use monolayer::cache::RunCache;
use monolayer::cache::Runs;
use monolayer::figures::{figure, make_figure};
use monolayer::plan::{Job, Plan};
use monolayer::studies::Preset;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const FIG: &str = "figS10";
const BIN: &str = env!("CARGO_BIN_EXE_monolayer");

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("monolayer-cluster-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn monolayer(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(BIN).current_dir(dir).env_remove("RUST_BACKTRACE").args(args).output().unwrap();
    out
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let out = monolayer(dir, args);
    assert!(out.status.success(), "monolayer {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn plan_lines(path: &Path) -> usize {
    std::fs::read_to_string(path).unwrap().lines().filter(|l| !l.starts_with('#')).count()
}

/// The figure's data without its provenance header.
fn data(csv: &Path) -> String {
    std::fs::read_to_string(csv).unwrap().lines().filter(|l| !l.starts_with('#')).collect::<Vec<_>>().join("\n")
}

/// Reference: the figure built in this process from its own cache; its results as JSON (every
/// float in round-trip form, so equal text is equal bits).
fn local_reference(dir: &Path) -> (String, String, Vec<String>) {
    let cache = RunCache::new(dir.join("local-cache"));
    let def = figure(FIG).unwrap();
    let (svg, tables) = make_figure(
        def,
        Preset::Smoke,
        &cache,
        Runs::Compute { jobs: 2, force: false },
        &dir.join("local"),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(tables.len(), 1, "{FIG} has one table");
    (std::fs::read_to_string(svg).unwrap(), data(&tables[0]), results_json(&cache))
}

fn results_json(cache: &RunCache) -> Vec<String> {
    let scenes = figure(FIG).unwrap().scenes(Preset::Smoke);
    cache.get_all(&scenes).expect("every run cached").iter().map(|r| serde_json::to_string(r).unwrap()).collect()
}

fn assemble_and_compare(dir: &Path, cache: &str, reference: &(String, String, Vec<String>)) {
    ok(dir, &["figure", FIG, "--preset", "smoke", "--cache", cache, "-o", "assembled", "--cache-only"]);
    assert_eq!(data(&dir.join("assembled").join(format!("{FIG}.csv"))), reference.1, "figure data");
    assert_eq!(std::fs::read_to_string(dir.join("assembled").join(format!("{FIG}.svg"))).unwrap(), reference.0);
    assert_eq!(results_json(&RunCache::new(dir.join(cache))), reference.2, "cached results, bit for bit");
    let leftovers: Vec<_> = std::fs::read_dir(dir.join(cache).join("runs"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

/// The local cluster workflow of `docs/cluster.md`: per level, plan the missing lines and run them with
/// `xargs -P 2`; then assemble from the cache only.
#[test]
fn plan_run_collect_with_xargs_equals_a_local_build() {
    let dir = tmpdir("xargs");
    let reference = local_reference(&dir);
    let full = ok(&dir, &["plan", FIG, "--preset", "smoke", "--cache", "cache"]);
    let levels = Plan::parse(&full).unwrap().levels().len();
    assert_eq!(levels, 3, "disorder tissue, preparations, protocols");
    for level in 0..levels {
        let l = level.to_string();
        ok(&dir, &["plan", FIG, "--preset", "smoke", "--cache", "cache", "--level", &l, "-o", "plan.txt"]);
        let n = plan_lines(&dir.join("plan.txt"));
        assert!(n > 0);
        let script =
            format!("seq 0 {} | xargs -P 2 -I{{}} '{BIN}' run --plan plan.txt --index {{}} --cache cache", n - 1);
        let out = Command::new("sh").arg("-c").arg(&script).current_dir(&dir).output().unwrap();
        assert!(out.status.success(), "{script}: {}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(stdout.matches(": computed in").count(), n, "each line computed once: {stdout}");
    }
    let after = ok(&dir, &["plan", FIG, "--preset", "smoke", "--cache", "cache"]);
    assert!(Plan::parse(&after).unwrap().is_empty(), "{after}");
    assemble_and_compare(&dir, "cache", &reference);
}

/// Eight processes at once on one cache, each level's lines given twice (duplicates of one run
/// race on the same entry): the cache is whole and assembles to the local figure.
#[test]
fn eight_concurrent_processes_on_one_cache() {
    let dir = tmpdir("eight");
    let reference = local_reference(&dir);
    ok(&dir, &["plan", FIG, "--preset", "smoke", "--cache", "cache", "-o", "plan.txt"]);
    let plan = Plan::parse(&std::fs::read_to_string(dir.join("plan.txt")).unwrap()).unwrap();
    for (_, range) in plan.levels() {
        // Eight processes over the level's lines, every line at least twice.
        let indices: Vec<usize> = (0..8.max(2 * range.len())).map(|k| range.start + k % range.len()).collect();
        for batch in indices.chunks(8) {
            let children: Vec<_> = batch
                .iter()
                .map(|i| {
                    Command::new(BIN)
                        .current_dir(&dir)
                        .args(["run", "--plan", "plan.txt", "--index", &i.to_string(), "--cache", "cache"])
                        .stdout(std::process::Stdio::null())
                        .stderr(std::process::Stdio::piped())
                        .spawn()
                        .unwrap()
                })
                .collect();
            for c in children {
                let out = c.wait_with_output().unwrap();
                assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            }
        }
    }
    assemble_and_compare(&dir, "cache", &reference);
}

/// A task killed halfway leaves nothing that looks finished; the run then completes normally.
#[test]
fn a_killed_run_leaves_no_finished_entry() {
    let dir = tmpdir("kill");
    // About ten seconds of Euler on a 12 x 12 honeycomb.
    let scene = "seed = 1\n[tissue]\nkind = \"honeycomb\"\nnx = 12\nny = 12\nh0 = 1.5\njitter = 0.05\nseed = 3\n\n\
                 [model]\nqa0 = 3.6\n\n[[stages]]\nintegrator = { kind = \"euler\", dt = 0.001, time = 800.0 }\n";
    std::fs::write(dir.join("long.toml"), scene).unwrap();
    let mut child = Command::new(BIN)
        .current_dir(&dir)
        .args(["run", "--scene", "long.toml", "--cache", "cache", "--jobs", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(child.try_wait().unwrap().is_none(), "the run finished before it could be killed");
    child.kill().unwrap();
    child.wait().unwrap();
    let parsed = monolayer::scene::Scene::from_toml(scene).unwrap();
    let cache = RunCache::new(dir.join("cache"));
    assert!(cache.get(&parsed).is_none());
    let finished = std::fs::read_dir(dir.join("cache").join("runs"))
        .map(|d| d.flatten().filter(|e| e.file_name().to_string_lossy().ends_with(".json")).count())
        .unwrap_or(0);
    assert_eq!(finished, 0, "a killed run left an entry");
    // The plan still lists it.
    assert_eq!(Plan::for_scenes(std::slice::from_ref(&parsed), &cache, false).len(), 1);
}

#[test]
fn cache_only_counts_the_missing_runs_and_names_the_plan_command() {
    let dir = tmpdir("cacheonly");
    let out = monolayer(&dir, &["figure", FIG, "--preset", "smoke", "--cache", "empty", "--cache-only"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("4 of the 4 runs of figS10 at preset smoke are not in the cache"), "{err}");
    assert!(err.contains("monolayer plan figS10 --preset smoke --cache empty"), "{err}");
    assert!(!dir.join("figures").exists(), "a cache-only failure wrote output");
}

#[test]
fn plans_are_stable_and_checked() {
    let dir = tmpdir("plans");
    let a = ok(&dir, &["plan", "fig3", "figS10", "--preset", "smoke", "--cache", "c"]);
    let b = ok(&dir, &["plan", "fig3", "figS10", "--preset", "smoke", "--cache", "c"]);
    assert_eq!(a, b, "same plan twice");
    let plan = Plan::parse(&a).unwrap();
    // Levels ascend and every dependency precedes its dependents.
    assert!(plan.lines.windows(2).all(|w| w[0].level <= w[1].level));
    let keys: Vec<String> = plan.lines.iter().map(|l| l.job.key()).collect();
    let distinct: std::collections::BTreeSet<_> = keys.iter().collect();
    assert_eq!(distinct.len(), keys.len(), "a job listed twice");
    for (i, l) in plan.lines.iter().enumerate() {
        if let Job::Run(s) = &l.job {
            if let monolayer::scene::TissueSource::Relaxed { scene } = &s.tissue {
                let dep = RunCache::key(scene);
                assert!(keys[..i].contains(&dep), "line {i} before its preparation");
            }
        }
    }
    // Nothing is cached yet, so --all lists the same jobs.
    assert_eq!(
        ok(&dir, &["plan", "fig3", "figS10", "--preset", "smoke", "--cache", "c", "--all"])
            .lines()
            .filter(|l| !l.starts_with('#'))
            .count(),
        plan.len()
    );
    // A line edited (or made by another version) is refused, naming the line.
    let tampered = a.replacen("\"qa0\":3.6", "\"qa0\":3.7", 1);
    let err = format!("{:#}", Plan::parse(&tampered).unwrap_err());
    assert!(err.contains("the line does not match its key"), "{err}");
    // An index out of range names the range.
    std::fs::write(dir.join("p.txt"), &a).unwrap();
    let out = monolayer(&dir, &["run", "--plan", "p.txt", "--index", "999", "--cache", "c"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains(&format!("the plan has lines 0..={}", plan.len() - 1)), "{err}");
}

#[test]
fn slurm_scripts_submit_levels_in_order() {
    let dir = tmpdir("slurm");
    let out = ok(&dir, &["slurm", FIG, "--preset", "smoke", "--cache", "c", "--dir", "job", "--max-parallel", "3"]);
    assert!(out.contains("level 2: plan lines 3-6 (4 tasks)"), "{out}");
    let sbatch = std::fs::read_to_string(dir.join("job/array.sbatch")).unwrap();
    assert!(sbatch.contains("#SBATCH --array=0-6%3"), "{sbatch}");
    assert!(sbatch.contains("run --plan") && sbatch.contains("SLURM_ARRAY_TASK_ID"), "{sbatch}");
    assert!(sbatch.contains("git "), "provenance");
    let submit = std::fs::read_to_string(dir.join("job/submit.sh")).unwrap();
    assert_eq!(submit.matches("--dependency=afterok:$after").count(), 4, "three levels and the assembly: {submit}");
    assert!(submit.contains("--array=0-3%3") && submit.contains("MONOLAYER_PLAN_OFFSET=3"), "{submit}");
    assert!(submit.contains("--cache-only"), "{submit}");
    // Overrides: time, a split into arrays of at most 2 tasks, extra options.
    ok(
        &dir,
        &[
            "slurm",
            FIG,
            "--preset",
            "smoke",
            "--cache",
            "c",
            "--dir",
            "job2",
            "--time",
            "01:30:00",
            "--max-array",
            "2",
            "--sbatch=--qos=short",
        ],
    );
    let submit = std::fs::read_to_string(dir.join("job2/submit.sh")).unwrap();
    assert_eq!(submit.matches("--array=0-1%").count(), 3, "levels 1 and 2 split: {submit}");
    assert!(submit.contains("MONOLAYER_PLAN_OFFSET=5") && submit.contains("--time=01:30:00"), "{submit}");
    assert!(std::fs::read_to_string(dir.join("job2/array.sbatch")).unwrap().contains("#SBATCH --qos=short"));
    // Bad input names the option.
    let out = monolayer(&dir, &["slurm", FIG, "--preset", "smoke", "--dir", "job3", "--max-parallel", "0"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-parallel = 0 is out of range"));
}

/// Hostile SLURM option values are refused before any script is written: a command substitution
/// in a partition, a newline in `--mem` or in an `--sbatch` option, shell characters in an account.
#[test]
fn slurm_values_cannot_inject_commands_or_lines() {
    let dir = tmpdir("slurm-hostile");
    for (flag, value, want) in [
        ("--partition", "p $(id)", "--partition \"p $(id)\": allowed SLURM names"),
        ("--account", "a;rm -rf x", "--account \"a;rm -rf x\": allowed SLURM names"),
        ("--mem", "1G\n#SBATCH --wrap=id", "--mem \"1G\\n#SBATCH --wrap=id\": allowed a whole number"),
        ("--mem", "lots", "--mem \"lots\": allowed a whole number"),
        ("--sbatch", "--qos=short\n#SBATCH --x", "--sbatch \"--qos=short\\n#SBATCH --x\": allowed one sbatch option"),
        ("--sbatch", "--comment=$(id)", "--sbatch \"--comment=$(id)\": allowed one sbatch option"),
    ] {
        let arg = format!("{flag}={value}");
        let out = monolayer(&dir, &["slurm", FIG, "--preset", "smoke", "--cache", "c", "--dir", "job", &arg]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(want), "{flag} {value:?}: {err}");
        assert!(!dir.join("job/submit.sh").exists(), "{flag}: a script was written");
    }
    // Values in SLURM's syntax pass.
    ok(
        &dir,
        &[
            "slurm",
            FIG,
            "--preset",
            "smoke",
            "--cache",
            "c",
            "--dir",
            "job",
            "--mem",
            "500M",
            "--partition",
            "short,long",
            "--sbatch=--qos=short",
        ],
    );
    assert!(dir.join("job/submit.sh").exists());
}

/// Plans calibrate their seconds per cell-evaluation from the wall times a cache recorded: the
/// committed claims evidence (runs computed on the 2-core development host) gives a rate near
/// the default's, and the rate is the median over its timed runs.
#[test]
fn plans_calibrate_from_the_recorded_wall_times() {
    let cache = monolayer::cache::RunCache::new(concat!(env!("CARGO_MANIFEST_DIR"), "/golden/claims-quick"));
    let timed = cache.timed_runs();
    assert!(timed.len() > 100, "{} timed runs", timed.len());
    let rate = monolayer::plan::calibrate(&cache).expect("a rate from the timed runs");
    assert!(
        rate > monolayer::plan::DEFAULT_SECONDS_PER_WORK / 10.0
            && rate < monolayer::plan::DEFAULT_SECONDS_PER_WORK * 10.0,
        "{rate}"
    );
    let mut rates: Vec<f64> = timed
        .into_iter()
        .filter_map(|(s, w)| {
            let work = Job::Run(Box::new(s)).work();
            (w >= 1.0 && work > 0.0).then(|| w / work)
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    assert_eq!(rate, rates[rates.len() / 2]);
    assert_eq!(monolayer::plan::calibrate(&monolayer::cache::RunCache::new("/nonexistent/cache")), None);
}

/// Bisection midpoints are costed next to the transition: FIRE at its whole budget, a linear
/// response at `NEAR_TRANSITION_POLISH_BUDGETS` budgets, and each midpoint's own preparation
/// counted with it; a plan's static lines stay typical.
#[test]
fn bisection_midpoints_are_costed_next_to_the_transition() {
    use monolayer::plan::{Regime, LINEAR_RESPONSE_EVALUATIONS, NEAR_TRANSITION_POLISH_BUDGETS};
    use monolayer::scene::{Integrator, Protocol, TissueSource};
    let study = monolayer::studies::rigidity::RigidityStudy::of(Preset::Quick);
    let lr = study.response_2d(12, 1, 3.91);
    let Some(Protocol::LinearResponse { relax: Integrator::Fire { max_steps, .. } }) = lr.protocol else {
        panic!("{:?}", lr.protocol)
    };
    let TissueSource::Relaxed { scene: prep } = &lr.tissue else { panic!("{:?}", lr.tissue) };
    let cells = 144.0;
    let typical = (max_steps.min(monolayer::plan::FIRE_EVALUATIONS) + LINEAR_RESPONSE_EVALUATIONS) as f64 * cells;
    let near = (NEAR_TRANSITION_POLISH_BUDGETS * max_steps + LINEAR_RESPONSE_EVALUATIONS) as f64 * cells;
    assert_eq!(Job::Run(Box::new(lr.clone())).work(), typical);
    assert_eq!(Job::Run(Box::new(lr.clone())).work_in(Regime::NearTransition), near);
    // The preparation's FIRE stage at its budget, its Euler stage as it is.
    let prep_near = Job::Run(prep.clone()).work_in(Regime::NearTransition);
    assert!(prep_near > Job::Run(prep.clone()).work());
    // From an empty cache: every expected midpoint with its preparation.
    let def = figure("ext_transition_2d").unwrap();
    let expected = study.expected_midpoints();
    assert_eq!(expected.len(), study.sides.len() * study.seeds.len() * study.midpoints());
    let by_hand: f64 = expected
        .iter()
        .map(|s| {
            let TissueSource::Relaxed { scene } = &s.tissue else { unreachable!() };
            Job::Run(Box::new(s.clone())).work_in(Regime::NearTransition)
                + Job::Run(scene.clone()).work_in(Regime::NearTransition)
        })
        .sum();
    assert_eq!(monolayer::plan::adaptive_work(&[def.target()], Preset::Quick), by_hand);
    // A plan's static lines are typical; a parsed line is typical.
    let dir = std::env::temp_dir().join(format!("monolayer-regime-{}", std::process::id()));
    let plan = Plan::for_targets(&[def.target()], Preset::Quick, &RunCache::new(&dir), true);
    assert!(plan.lines.iter().all(|l| l.regime == Regime::Typical));
    assert!(plan.lines.iter().all(|l| l.work() == l.job.work()));
}

/// A sweep file is a target like a figure: `plan` lists its points (with the state file its
/// tissue starts from), each line runs alone, and `run FILE --table` then collects from the
/// cache the same table a local run writes; `slurm`'s assembly collects it too.
#[test]
fn a_sweep_goes_through_plan_and_slurm_to_one_table() {
    let dir = tmpdir("sweep");
    ok(&dir, &["honeycomb", "--nx", "4", "--ny", "4", "--jitter", "0.05", "--seed", "5", "-o", "mine.json"]);
    let sweep = "[tissue]\nkind = \"state\"\npath = \"mine.json\"\n\n[model]\nqa0 = 3.7\n\n[[stages]]\n\
                 integrator = { kind = \"fire\", ftol = 1e-8 }\n\n[sweep]\nmodel.qa0 = [3.7, 3.9]\nseed = [1, 2, 3]\n";
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    ok(&dir, &["plan", "sweep.toml", "--cache", "c", "-o", "plan.txt"]);
    assert_eq!(plan_lines(&dir.join("plan.txt")), 6, "one run per point");
    for i in 0..6 {
        ok(&dir, &["run", "--plan", "plan.txt", "--index", &i.to_string(), "--cache", "c"]);
    }
    assert!(ok(&dir, &["plan", "sweep.toml", "--cache", "c"]).contains("nothing to do"));
    ok(&dir, &["run", "sweep.toml", "--cache", "c", "--table", "collected.csv"]);
    ok(&dir, &["run", "sweep.toml", "--cache", "local", "--table", "local.csv"]);
    let collected = data(&dir.join("collected.csv"));
    assert_eq!(collected, data(&dir.join("local.csv")));
    assert!(collected.starts_with("point,model.qa0,seed,key,qa_mean"), "{collected}");
    assert_eq!(collected.lines().count(), 7);
    ok(&dir, &["slurm", "sweep.toml", "--cache", "c2", "--dir", "job"]);
    let submit = std::fs::read_to_string(dir.join("job/submit.sh")).unwrap();
    assert!(
        submit.contains("sweep.toml --cache") && submit.contains("--table") && !submit.contains(" figure "),
        "{submit}"
    );
    assert_eq!(plan_lines(&dir.join("job/plan.txt")), 6);
}

#[test]
fn the_job_graph_is_read_off_the_scene() {
    use monolayer::scene::TissueSource;
    // A 2D linear response starts from a prepared state, which starts from a disorder tissue.
    let lr = monolayer::studies::rigidity::RigidityStudy::of(Preset::Quick).response_2d(12, 1, 3.91);
    let TissueSource::Relaxed { scene: prep } = &lr.tissue else { panic!("{:?}", lr.tissue) };
    let TissueSource::Disorder(_) = &prep.tissue else { panic!("{:?}", prep.tissue) };
    assert_eq!(lr.tissue.preparations(), vec![&prep.tissue, &lr.tissue]);
    assert_eq!((prep.tissue.level(), lr.tissue.level(), lr.level()), (Some(0), Some(1), 2));
    // A tissue built on the spot is no job: a scene on it is at level 0, one on its end state at 1.
    let honeycomb = TissueSource::Honeycomb { nx: 4, ny: 4, h0: 1.5, jitter: 0.0, seed: 1 };
    let on_honeycomb = monolayer::scene::Scene { tissue: honeycomb.clone(), ..(**prep).clone() };
    assert!(honeycomb.preparations().is_empty());
    assert_eq!((honeycomb.level(), on_honeycomb.level()), (None, 0));
    let relaxed = TissueSource::Relaxed { scene: Box::new(on_honeycomb) };
    assert_eq!((relaxed.preparations(), relaxed.level()), (vec![&relaxed], Some(0)));
    // The plan lists the same jobs, innermost first, at those levels.
    let dir = tmpdir("graph");
    let plan = Plan::for_scenes(std::slice::from_ref(&lr), &RunCache::new(&dir), true);
    let listed: Vec<(u32, String)> = plan.lines.iter().map(|l| (l.level, l.job.key())).collect();
    let expected = vec![(0, RunCache::tissue_key(&prep.tissue)), (1, RunCache::key(prep)), (2, RunCache::key(&lr))];
    assert_eq!(listed, expected);
}

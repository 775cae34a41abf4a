//! The paper's claims 1–11 (`monolayer::claims`, one implementation shared with `monolayer
//! claims`): evaluated at `quick` on the committed evidence (`golden/claims-quick/`, the runs as
//! the cache stores them), of which one run of every kind is recomputed here and must be equal
//! bit for bit (all of it: `just claims-evidence-check`); negative controls that require the
//! claims to fail on wrong models (the 2D model in place of the 3D one, unrelaxed states, T1s
//! off, wrong height scalings), emulated by replacing the runs' results, and on wrong energies run
//! through the same dynamics (`wrong_models`: a flipped perimeter sign, a trapezoid volume); and
//! the committed paper-scale report checked against the committed figures.

use monolayer::claims::{self, Claim};
use monolayer::scene::{RunResult, Scene};
use monolayer::studies::mech::{self, MechanicsSweep};
use monolayer::studies::sweep::{self, ShapeSweep};
use monolayer::studies::Preset;

mod wrong_models;

/// The committed evidence of the claims at `quick` (`golden/claims-quick/`): a run cache holding
/// every run these tests evaluate (the claims' 309 runs and the 2D runs of the 2D-model control)
/// and everything they start from (disorder tissues, relaxed end states), as `monolayer` stores
/// them (each entry with its SHA-256 digest, crate and physics version, and wall time).
const EVIDENCE: &str = "golden/claims-quick";

/// What the tests do with the committed evidence, from `MONOLAYER_CLAIMS_EVIDENCE`:
/// unset, the claims are evaluated on it and
/// `the_committed_evidence_is_what_the_model_computes` recomputes one run of each kind;
/// `recompute` computes every run from scratch and requires it to equal the committed entry bit
/// for bit (`just claims-evidence-check`); `write` computes every run from scratch and replaces
/// the committed evidence (`just claims-evidence`, after a physics change).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum EvidenceMode {
    Serve,
    Recompute,
    Write,
}

fn evidence_mode() -> EvidenceMode {
    match std::env::var("MONOLAYER_CLAIMS_EVIDENCE").as_deref() {
        Err(_) | Ok("") => EvidenceMode::Serve,
        Ok("recompute") => EvidenceMode::Recompute,
        Ok("write") => EvidenceMode::Write,
        Ok(other) => panic!("MONOLAYER_CLAIMS_EVIDENCE is {other:?}: allowed are unset, \"recompute\" or \"write\""),
    }
}

/// The runs of the claims at `quick` and of their negative controls.
struct Quick {
    cache: monolayer::cache::RunCache,
    /// The claims' runs, their bisections' rounds included.
    scenes: Vec<Scene>,
    /// Every run of the evidence: the claims', then the controls'.
    all: Vec<Scene>,
    results: Vec<RunResult>,
    claims: Vec<Claim>,
}

impl Quick {
    /// The evidence's result of one of its scenes.
    fn result(&self, s: &Scene) -> Option<&RunResult> {
        self.scenes.iter().position(|x| x == s).map(|k| &self.results[k])
    }
}

fn repo() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Copies the files of a cache folder (`runs/`, `tissues/`) into another.
fn copy_cache(from: &std::path::Path, to: &std::path::Path) {
    for sub in ["runs", "tissues"] {
        let (src, dst) = (from.join(sub), to.join(sub));
        std::fs::create_dir_all(&dst).unwrap();
        for entry in std::fs::read_dir(&src).unwrap_or_else(|e| panic!("{}: {e}", src.display())) {
            let entry = entry.unwrap();
            std::fs::copy(entry.path(), dst.join(entry.file_name())).unwrap();
        }
    }
}

/// The runs of the controls beyond the claims' own (`claims`): the 2D runs only the 2D-model
/// control needs, then the T1-free runs of the T1 control.
fn control_scenes(claims: &[Scene]) -> Vec<Scene> {
    let mut scenes = Vec::new();
    for (three_d, two_d) in two_d_pairs() {
        if claims.contains(&three_d) && !claims.contains(&two_d) && !scenes.contains(&two_d) {
            scenes.push(two_d);
        }
    }
    scenes.extend(claims.iter().filter_map(without_t1s));
    scenes
}

/// The claims' runs: their scenes, then the rounds of their bisections, each round's results
/// from `results` (a cache look-up or a computation).
fn claims_runs(results: &dyn Fn(&[Scene]) -> Vec<RunResult>) -> (Vec<Scene>, Vec<RunResult>) {
    let mut scenes = claims::scenes(Preset::Quick);
    let mut found = results(&scenes);
    loop {
        let lookup = |s: &Scene| scenes.iter().position(|x| x == s).map(|k| found[k].clone());
        let fresh: Vec<Scene> = claims::next_runs(Preset::Quick, &lookup).unwrap();
        if fresh.is_empty() {
            return (scenes, found);
        }
        found.extend(results(&fresh));
        scenes.extend(fresh);
    }
}

/// Every run of the evidence, with its results from `results`: the claims' runs (their rounds
/// included), then the controls' ([`control_scenes`]); and how many are the claims'.
fn evidence(results: &dyn Fn(&[Scene]) -> Vec<RunResult>) -> (Vec<Scene>, Vec<RunResult>, usize) {
    let (mut scenes, mut found) = claims_runs(results);
    let n = scenes.len();
    let controls = control_scenes(&scenes);
    found.extend(results(&controls));
    scenes.extend(controls);
    (scenes, found, n)
}

/// A 3D shape run on a disordered tissue at the generated height h0 = 1.5 with its T1s switched
/// off (the stage keeps its integrator and time; the topology stays that of the initial
/// tissue), or `None` for any other run.
fn without_t1s(s: &Scene) -> Option<Scene> {
    let disordered =
        matches!(&s.tissue, monolayer::scene::TissueSource::Disorder(d) if d.sigma == sweep::SIGMA_DISORDERED);
    (disordered && s.protocol.is_none() && !s.model.ape_2d && s.rescale_h0.is_none()).then(|| {
        let mut free = s.clone();
        for stage in &mut free.stages {
            stage.t1 = None;
        }
        free
    })
}

/// What a scene starts from, outermost first: the relaxed end states it is nested in, down to
/// its disorder tissue (or honeycomb).
fn sources(s: &Scene) -> Vec<&monolayer::scene::TissueSource> {
    let mut chain = vec![&s.tissue];
    while let monolayer::scene::TissueSource::Relaxed { scene } = chain[chain.len() - 1] {
        chain.push(&scene.tissue);
    }
    chain
}

/// The cache files of `scenes` and of everything they start from.
fn needed_files(
    cache: &monolayer::cache::RunCache,
    scenes: &[Scene],
) -> std::collections::BTreeSet<std::path::PathBuf> {
    let mut files = std::collections::BTreeSet::new();
    for s in scenes {
        files.insert(cache.run_path(s));
        for src in sources(s) {
            match src {
                monolayer::scene::TissueSource::Relaxed { scene } => files.insert(cache.run_path(scene)),
                monolayer::scene::TissueSource::Disorder(_) => files.insert(cache.tissue_path(src)),
                _ => false,
            };
        }
    }
    files
}

/// The runs, computed once per test binary: served from a copy of the committed evidence (a
/// test never writes into the repository), or computed from scratch (see [`EvidenceMode`]).
fn quick() -> &'static Quick {
    static QUICK: std::sync::OnceLock<Quick> = std::sync::OnceLock::new();
    QUICK.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("monolayer-claims-quick-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = monolayer::cache::RunCache::new(&dir);
        let committed = repo().join(EVIDENCE);
        let (all, results, n) = match evidence_mode() {
            EvidenceMode::Serve => {
                copy_cache(&committed, &dir);
                evidence(&|scenes| {
                    cache.get_all(scenes).unwrap_or_else(|missing| {
                        panic!(
                            "{missing} of {} runs are not in the committed evidence {EVIDENCE} (made at another crate \
                             or physics version?): recompute it with `just claims-evidence`",
                            scenes.len()
                        )
                    })
                })
            }
            EvidenceMode::Recompute => {
                let reference = monolayer::cache::RunCache::new(&committed);
                evidence(&|scenes| {
                    let results = cache.run_all(scenes, 2, false, &|_, _| {}).unwrap();
                    for (s, r) in scenes.iter().zip(&results) {
                        let c = reference.get(s).unwrap_or_else(|| panic!("{} is not in {EVIDENCE}", s.describe()));
                        assert_same(&json(r), &json(&c), &s.describe());
                    }
                    results
                })
            }
            EvidenceMode::Write => {
                // `MONOLAYER_CLAIMS_CACHE` may name a cache that already holds some of the runs
                // (e.g. filled by `monolayer claims --preset quick`); only the entries the
                // evidence needs are copied from it.
                let source = std::env::var_os("MONOLAYER_CLAIMS_CACHE")
                    .filter(|c| !c.is_empty())
                    .map(|c| monolayer::cache::RunCache::new(std::path::PathBuf::from(c)));
                let source = source.as_ref().unwrap_or(&cache);
                let (all, results, n) = evidence(&|scenes| source.run_all(scenes, 2, false, &|_, _| {}).unwrap());
                // Replaced as a whole: the new evidence is complete before the old one goes.
                let staged = committed.with_extension("new");
                let _ = std::fs::remove_dir_all(&staged);
                for file in needed_files(source, &all) {
                    let to = staged.join(file.strip_prefix(source.root()).unwrap());
                    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
                    std::fs::copy(&file, to).unwrap();
                }
                let _ = std::fs::remove_dir_all(&committed);
                std::fs::rename(&staged, &committed).unwrap();
                copy_cache(&committed, &dir);
                (all, results, n)
            }
        };
        let (scenes, results) = (all[..n].to_vec(), results[..n].to_vec());
        let claims = evaluate(&scenes, &results);
        Quick { cache, scenes, all, results, claims }
    })
}

/// A result as the cache writes it (bit-exact: floats are written in their shortest round-trip form).
fn json(r: &impl serde::Serialize) -> String {
    serde_json::to_string(r).unwrap()
}

/// Requires two serialised values to be equal, else fails naming `what` and showing where the
/// texts first differ (not the whole state).
fn assert_same(computed: &str, committed: &str, what: &str) {
    if computed == committed {
        return;
    }
    let at = computed.bytes().zip(committed.bytes()).take_while(|(a, b)| a == b).count();
    let around = |t: &str| {
        let lo = t.char_indices().map(|(i, _)| i).take_while(|&i| i + 60 <= at).last().unwrap_or(0);
        t[lo..].chars().take(120).collect::<String>()
    };
    panic!(
        "{what} differs from the committed evidence {EVIDENCE} at byte {at}:\n  computed:  …{}\n  committed: …{}\n\
         the physics changed: bump PHYSICS_VERSION and recompute the evidence with `just claims-evidence`",
        around(computed),
        around(committed)
    );
}

/// The kind of a run, for choosing which runs to recompute: its description without the target
/// shape index (protocol, tissue, height, moduli and model stay) and which stages have T1s.
fn kind(s: &Scene) -> String {
    let t1s: Vec<bool> = s.stages.iter().map(|stage| stage.t1.is_some()).collect();
    let described = s.describe();
    let parts: Vec<&str> = described.split(", ").filter(|p| !p.starts_with("qa0 ")).collect();
    format!("{}, T1s per stage {t1s:?}", parts.join(", "))
}

/// The committed evidence is what this build computes: for each kind of run (protocol, tissue,
/// height, moduli, 3D or 2D model, angle term, T1s) its cheapest run, and each kind of disorder
/// tissue, recomputed from the committed inputs, equal bit for bit. A change in the physics
/// fails here and says to recompute the evidence. `just claims-evidence-check` recomputes all
/// of it.
#[test]
fn the_committed_evidence_is_what_the_model_computes() {
    use rayon::prelude::*;
    let cache = &quick().cache;
    /// Keeps, per key, the item of the least recorded wall time (unrecorded counts as endless).
    fn keep_cheapest<T>(
        map: &mut std::collections::BTreeMap<String, (f64, T)>,
        key: String,
        wall: Option<f64>,
        item: T,
    ) {
        let wall = wall.unwrap_or(f64::INFINITY);
        match map.get(&key) {
            Some((w, _)) if *w <= wall => {}
            _ => {
                map.insert(key, (wall, item));
            }
        }
    }
    let (mut cheapest, mut tissues) = (std::collections::BTreeMap::new(), std::collections::BTreeMap::new());
    let all = &quick().all;
    for s in all {
        keep_cheapest(&mut cheapest, kind(s), cache.wall_seconds(s), s);
        let root = *sources(s).last().unwrap();
        if let monolayer::scene::TissueSource::Disorder(d) = root {
            keep_cheapest(
                &mut tissues,
                format!("sigma {} t {}", d.sigma, d.time),
                cache.tissue_wall_seconds(root),
                root,
            );
        }
    }
    let samples: Vec<&Scene> = cheapest.values().map(|&(_, s)| s).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        samples.par_iter().for_each(|s| {
            let committed = cache.get(s).unwrap();
            let start = cache.tissue(&s.tissue, false).unwrap();
            let r = s.run_from(start, &mut monolayer::dynamics::Silent).unwrap();
            assert_same(&json(&r), &json(&committed), &s.describe());
        });
        tissues.values().collect::<Vec<_>>().par_iter().for_each(|&&(_, src)| {
            let committed = cache.tissue(src, false).unwrap();
            let monolayer::scene::TissueSource::Disorder(spec) = src else { unreachable!() };
            let (t, _) = monolayer::protocols::generate_disorder(spec, &mut monolayer::dynamics::Silent).unwrap();
            let state = |t: &monolayer::Tissue| json(&monolayer::state::StateFile::from_tissue(t, None));
            assert_same(
                &state(&t),
                &state(&committed),
                &format!(
                    "the disorder tissue {} × {}, σ {}, t {}, seed {}",
                    spec.nx, spec.ny, spec.sigma, spec.time, spec.seed
                ),
            );
        });
    });
    println!(
        "evidence: {} kinds of run and {} kinds of tissue recomputed, equal to {EVIDENCE}",
        samples.len(),
        tissues.len()
    );
    assert!(samples.len() >= 10 && tissues.len() >= 3, "{} kinds of run, {} of tissue", samples.len(), tissues.len());
}

fn evaluate(scenes: &[Scene], results: &[RunResult]) -> Vec<Claim> {
    claims::evaluate(&claims::Evidence::new(Preset::Quick, scenes, results).unwrap()).unwrap()
}

/// The claims at `quick`.
fn quick_claims() -> &'static [Claim] {
    &quick().claims
}

fn assert_holds(claim: &Claim) {
    let failures: Vec<String> =
        claim.failures().map(|c| format!("{}: {} (bound {})", c.what, c.measured, c.criterion())).collect();
    assert!(failures.is_empty(), "claim {} fails at quick:\n{}", claim.number, failures.join("\n"));
}

/// The claims that hold, as the paper states them, at `quick`; 8 and 9 fail some checks there
/// (`figures/quick/claims.md`).
const HOLD_AT_QUICK: [u8; 9] = [1, 2, 3, 4, 5, 6, 7, 10, 11];

/// A check's name without its parenthesised remarks (which may quote measured numbers).
fn name(what: &str) -> &str {
    what.split(" (").next().unwrap_or(what)
}

/// Claims 1–7, 10 and 11 hold, as the paper states them, at `quick` (144 cells for the shape
/// figures, the mechanics tissue 12 × 12, 8 junctions per barrier sample, seed ensembles of 3
/// tissues), each check with the margin stated in `monolayer::claims`; and every check of every
/// claim, as the paper states it and beyond it, measures what the committed
/// `figures/quick/claims.json` records (to 10⁻⁹, relative) with the same verdict, so that a
/// change in the physics or in a criterion shows here, also in the claims that fail. Measured at
/// `quick`: claim 8 fails because 8 junctions leave 1–2 completed T1s at some heights (3 are
/// needed for a relation) and the two models' mean l + l' differ by 19–27 %; claim 9 at 3.0,
/// where h0 = 1 moves h0 ΔG_p by 26 w0 against a seed sd of 23 w0.
#[test]
fn paper_claims_at_quick() {
    let all = quick_claims();
    assert_eq!(all.len(), 11);
    for c in all {
        assert!(!c.checks.is_empty(), "claim {} has no checks", c.number);
        if HOLD_AT_QUICK.contains(&c.number) {
            assert_holds(c);
        }
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("figures/quick/claims.json")).unwrap()).unwrap();
    let committed = report["claims"].as_array().unwrap();
    for (c, r) in all.iter().zip(committed) {
        for (list, checks) in [("checks", &c.checks), ("beyond", &c.beyond)] {
            let stored = r[list].as_array().unwrap();
            assert_eq!(checks.len(), stored.len(), "claim {}: number of {list}", c.number);
            for (k, r) in checks.iter().zip(stored) {
                assert_eq!(k.what, r["what"].as_str().unwrap(), "claim {} ({list})", c.number);
                // A measurement that is not a finite number (an undefined or infinite residual)
                // is written as null.
                let m = r["measured"].as_f64().unwrap_or(f64::NAN);
                assert!(
                    (k.measured - m).abs() <= 1e-9 * m.abs()
                        || k.measured == m
                        || (!k.measured.is_finite() && m.is_nan()),
                    "claim {} ({list}): {} measures {} against the committed {m}",
                    c.number,
                    k.what,
                    k.measured
                );
                assert_eq!(k.holds, r["holds"].as_bool().unwrap(), "claim {} ({list}): {}", c.number, k.what);
            }
        }
    }
}

/// The bisection of the 2D transition brackets a step to the tolerance on its 0.01 grid, evaluates
/// only inside the bracket, and ends with an open side when the bracket holds no transition
/// (synthetic states: solid below q_a0 = 3.9137).
#[test]
fn the_rigidity_bisection_brackets_the_step() {
    use monolayer::studies::rigidity::{bisect, Criterion, Point, Progress};
    let step = 3.9137;
    let point = |q: f64| -> anyhow::Result<Option<Point>> {
        let solid = q < step;
        Ok(Some(Point {
            qa0: q,
            s0: monolayer::studies::rigidity::s0_of(q),
            cells: 144,
            g: if solid { 100.0 } else { 1e-8 },
            g_per_cell: if solid { 0.7 } else { 1e-10 },
            floppy_modes: if solid { 0 } else { 200 },
            negative: 0,
            dof: 576,
            constraints: 0,
            collapsed: 0,
            residual_force: 1e-12,
            energy_per_cell: 0.0,
            rounds: 1,
        }))
    };
    let done = |bracket: (f64, f64), c: Criterion| match bisect(bracket, 0.005, c, &point).unwrap() {
        Progress::Done(b) => b,
        Progress::Needs(q) => panic!("every state is known, yet it asks for {q:?}"),
    };
    for c in Criterion::ALL {
        let b = done((3.75, 4.07), c);
        let (solid, floppy) = (b.solid.unwrap(), b.floppy.unwrap());
        assert!(solid < step && step <= floppy && (floppy - solid - 0.01).abs() < 1e-9, "{solid} {floppy}");
        assert_eq!((solid, floppy), (3.91, 3.92));
        assert!(b.evaluated.iter().all(|p| (3.75..=4.07).contains(&p.qa0)), "{:?}", b.evaluated);
        assert_eq!(b.evaluated.len(), 2 + 5);
        // A bracket whose lower end is floppy, or whose upper end is still solid.
        let b = done((3.92, 4.07), c);
        assert_eq!((b.solid, b.floppy), (None, Some(3.92)));
        let b = done((3.75, 3.91), c);
        assert_eq!((b.solid, b.floppy), (Some(3.91), None));
    }
    // A missing state is asked for.
    let none = |_: f64| -> anyhow::Result<Option<Point>> { Ok(None) };
    assert_eq!(bisect((3.75, 4.07), 0.005, Criterion::Modulus, &none).unwrap(), Progress::Needs(vec![3.75, 4.07]));
}

/// The committed report `figures/claims.json` is the paper's scale on the seed ensembles, has all
/// eleven claims with verdicts that follow from their checks, and its claim-1 values on the
/// first seed are those of the committed `figures/fig1de.csv` (the report and the figures come
/// from the same runs).
#[test]
fn the_committed_claims_report_is_the_papers_scale_and_matches_the_figures() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("claims.json")).unwrap()).unwrap();
    assert_eq!(report["provenance"]["parameters"]["preset"], "converged");
    assert_eq!(report["provenance"]["parameters"]["physics_version"], monolayer::cache::PHYSICS_VERSION);
    let claims = report["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 11);
    for (k, c) in claims.iter().enumerate() {
        assert_eq!(c["number"], k + 1);
        assert!(!c["checks"].as_array().unwrap().is_empty());
        let both = c["checks"].as_array().unwrap().iter().chain(c["beyond"].as_array().unwrap());
        for check in both {
            // A measurement that is not a finite number is written as null, and fails its bound.
            let (m, bound) = (check["measured"].as_f64().unwrap_or(f64::NAN), check["bound"].as_f64().unwrap());
            let holds = match check["relation"].as_str().unwrap() {
                ">" => m > bound,
                "<" => m < bound,
                r => panic!("relation {r}"),
            };
            assert_eq!(check["holds"].as_bool().unwrap(), holds, "claim {}: {check}", k + 1);
        }
    }
    let csv = std::fs::read_to_string(root.join("fig1de.csv")).unwrap();
    let mut rows = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut matched = 0;
    for row in rows {
        let f: Vec<&str> = row.split(',').collect();
        if f[col("tissue")] != "disordered" {
            continue;
        }
        let (q, qa, qb): (f64, f64, f64) =
            (f[col("qa0")].parse().unwrap(), f[col("qa_mean")].parse().unwrap(), f[col("qb_mean")].parse().unwrap());
        if q > 3.5 {
            continue;
        }
        let what = format!("q_b − q_a at q_a0 = {q}");
        let check =
            claims[0]["checks"].as_array().unwrap().iter().find(|c| name(c["what"].as_str().unwrap()) == what).unwrap();
        // The first seed of the ensemble is the figures' tissue.
        let measured = check["measured"].as_f64().unwrap();
        let seeds: Vec<f64> = check["per_seed"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(seeds.len(), claims::SEEDS.len(), "{what}: {check}");
        let mean = seeds.iter().sum::<f64>() / seeds.len() as f64;
        assert!((measured - mean).abs() < 1e-12, "{what}: {check}");
        let first = seeds[0];
        assert!((first - (qb - qa)).abs() < 1e-12, "{what}: {check} vs {qa} {qb}");
        matched += 1;
    }
    assert_eq!(matched, 21, "the claim-1 checks below 3.5 at the paper's grid");
}

/// The claims evaluated on the runs with every result passed through `replace` (scene, its
/// result, and a look-up of any scene's result among the runs).
fn with_results(replace: impl Fn(&Scene, &RunResult, &dyn Fn(&Scene) -> Option<RunResult>) -> RunResult) -> Vec<Claim> {
    let q = quick();
    let result_of = |s: &Scene| q.result(s).cloned();
    let results: Vec<RunResult> = q.scenes.iter().zip(&q.results).map(|(s, r)| replace(s, r, &result_of)).collect();
    evaluate(&q.scenes, &results)
}

/// The claims evaluated on the runs with some results replaced: `substitute` maps a scene to the
/// scene whose result stands in for its own (kept if `None` or not among the runs).
fn with_substitutes(substitute: impl Fn(&Scene) -> Option<Scene>) -> Vec<Claim> {
    with_results(|s, r, result_of| substitute(s).and_then(|other| result_of(&other)).unwrap_or_else(|| r.clone()))
}

/// The checks of a claim evaluated under a wrong model that fail there and hold for the model
/// itself at `quick`. A claim's checks are listed in the same order whatever the runs, so each
/// is compared with the model's check at its place (and must carry the same name).
fn failed_checks(c: &Claim) -> Vec<String> {
    let truth = &quick_claims()[c.number as usize - 1];
    assert_eq!(c.checks.len(), truth.checks.len(), "claim {}: the number of checks", c.number);
    c.checks
        .iter()
        .zip(&truth.checks)
        .filter(|(k, t)| !k.holds && t.holds)
        .map(|(k, t)| {
            assert_eq!(name(&k.what), name(&t.what), "claim {}: the checks' order", c.number);
            format!("{} ({} against the bound {})", k.what, k.measured, k.criterion())
        })
        .collect()
}

/// Requires each listed claim to fail under a wrong model in a check that holds for the model
/// itself (so that a claim the model already fails in some checks still has to tell), and says
/// which of its checks did.
fn assert_fail(claims: &[Claim], numbers: &[u8], model: &str) {
    for &n in numbers {
        let c = &claims[n as usize - 1];
        let failed = failed_checks(c);
        assert!(
            !failed.is_empty(),
            "claim {n} fails no check the model passes, for the wrong model ({model}): it cannot tell"
        );
        println!(
            "{model}: claim {n} fails {} of {} checks the model passes, e.g. {}",
            failed.len(),
            c.checks.len(),
            failed[0]
        );
    }
}

/// The 2D-model control's substitutions: every 3D shape, shear and barrier run of the
/// disordered and the ordered tissue, on every seed, paired with the 2D run of the same seed and
/// q_a0.
fn two_d_pairs() -> Vec<(Scene, Scene)> {
    let p = Preset::Quick;
    let (d3, d2, o) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D, MechanicsSweep::ORDERED);
    let mut pairs: Vec<(Scene, Scene)> = Vec::new();
    for seed in claims::SEEDS {
        let (s3, s2) = (ShapeSweep { seed, ..ShapeSweep::DISORDERED }, ShapeSweep { seed, ..ShapeSweep::APE_2D });
        pairs.extend(sweep::grid(p).into_iter().map(|q| (s3.scene(p, q), s2.scene(p, q))));
        let (p3, p2, po) = (d3.seeded(p, seed), d2.seeded(p, seed), o.seeded(p, seed));
        for q in mech::grid(p) {
            pairs.push((d3.shear_with(&p3, q), d2.shear_with(&p2, q)));
            pairs.push((o.shear_with(&po, q), d2.shear_with(&p2, q)));
        }
        for q in [3.6, 3.95] {
            pairs.push((d3.barrier_with(&p3, q), d2.barrier_with(&p2, q)));
            pairs.push((o.barrier_with(&po, q), d2.barrier_with(&p2, q)));
        }
        for q in mech::grid(p) {
            pairs.push((d3.response_with(&p3, q), d2.response_with(&p2, q)));
            pairs.push((o.response_with(&po, q), d2.response_with(&p2, q)));
        }
    }
    pairs
}

/// Negative control: the matched 2D APE model in place of the 3D one (every 3D shape, shear and
/// barrier run of the disordered and the ordered tissue, on every seed, replaced by the 2D run
/// of the same seed and q_a0, a shape run's energy with the constant C that makes it the 3D
/// energy of right prisms; the 2D runs the claims do not need are part of the evidence). Claims 1, 4,
/// 6, 7, 10 and 11 must fail.
#[test]
fn the_claims_fail_for_the_2d_model_in_place_of_the_3d_one() {
    let pairs = two_d_pairs();
    let q = quick();
    let needed: Vec<Scene> = pairs.iter().filter(|(a, _)| q.scenes.contains(a)).map(|(_, b)| b.clone()).collect();
    let extra: Vec<Scene> = needed.iter().filter(|b| !q.scenes.contains(b)).cloned().collect();
    let extra_results = q.cache.get_all(&extra).expect("the 2D runs are part of the evidence");
    let claims = with_results(|s, r, result_of| {
        let Some((_, two_d)) = pairs.iter().find(|(a, _)| a == s) else { return r.clone() };
        let computed = extra.iter().position(|x| x == two_d).map(|k| extra_results[k].clone());
        let Some(mut r2) = result_of(two_d).or(computed) else { return r.clone() };
        if r2.measurement.is_none() {
            let n = r2.state.cells.len();
            r2.energy += monolayer::terms::ApeParams::constant(&two_d.model.params(), r2.state.h0, n);
        }
        r2
    });
    assert_fail(&claims, &[1, 4, 6, 7, 10, 11], "2D model for 3D");
}

/// Negative control: unrelaxed states (every shape run's result replaced by its initial tissue:
/// shape, state and energy before any relaxation). Claims 1, 2, 4 and 5 must fail.
#[test]
fn the_claims_fail_for_unrelaxed_states() {
    let cache = &quick().cache;
    let claims = with_results(|s, r, _| {
        let shape_run = r.measurement.is_none() && matches!(s.tissue, monolayer::scene::TissueSource::Disorder(_));
        if !shape_run {
            return r.clone();
        }
        let mut t = cache.tissue(&s.tissue, false).unwrap();
        if let Some(h0) = s.rescale_h0 {
            monolayer::protocols::rescale_height(&mut t, h0).unwrap();
        }
        let energy = s.model.build(t.h0()).unwrap().evaluation(&t).reported;
        let shape = monolayer::observables::ShapeSummary::of(&t);
        // The run's start (its `initial` summary may differ in the last bits of a standard
        // deviation: it is summed over the tissue as the run laid it out).
        assert!(shape.side_histogram == r.initial.side_histogram && (shape.qa.mean - r.initial.qa.mean).abs() < 1e-12);
        RunResult { shape, energy, state: monolayer::state::StateFile::from_tissue(&t, None), ..r.clone() }
    });
    assert_fail(&claims, &[1, 2, 4, 5], "unrelaxed");
}

/// Negative control: no T1s (every 3D shape run on the disordered tissues at h0 = 1.5, on every
/// seed, replaced by the same run with T1s switched off, so that the cells keep their initial
/// neighbours). Claim 4 must fail: without rearrangements the 3D tissue stays above the 2D APE
/// energy at q_a0 = 3.25–3.72 (measured at `quick`). Claims 1 and 5, on the same runs, do not
/// tell: the T1-free runs pass them. Claim 3 fails too, but only because the other heights keep
/// their T1s.
#[test]
fn the_claims_fail_without_t1s() {
    let q = quick();
    let claims = with_results(|s, r, _| {
        without_t1s(s)
            .map_or_else(|| r.clone(), |free| q.cache.get(&free).expect("the T1-free runs are part of the evidence"))
    });
    assert_fail(&claims, &[4], "T1s off");
}

/// Negative control for the height collapses: a target perimeter not rescaled with the height
/// (P0 = q_a0/√1.5 at every h0). At height h0 that model behaves as the right one at q_a0·√(h0/1.5),
/// so each height's shape runs are replaced by the h0 = 1.5 run nearest to that index; and a model
/// blind to the height (every height's mechanics runs replaced by the h0 = 1.5 ones). Claims 3
/// and 9 must fail.
#[test]
fn the_claims_fail_for_wrong_height_scaling() {
    let p = Preset::Quick;
    let grid = sweep::grid(p);
    let nearest = |x: f64| *grid.iter().min_by(|a, b| (*a - x).abs().total_cmp(&(*b - x).abs())).unwrap();
    let claims = with_substitutes(|s| {
        let h0 = s.rescale_h0?;
        let seed = s.seed;
        let shape_run = ShapeSweep { h0, seed, ..ShapeSweep::DISORDERED }.scene(p, s.model.qa0) == *s;
        shape_run
            .then(|| ShapeSweep { seed, ..ShapeSweep::DISORDERED }.scene(p, nearest(s.model.qa0 * (h0 / 1.5).sqrt())))
    });
    assert_fail(&claims, &[3], "perimeter target not rescaled with h0");
    let mut pairs = Vec::new();
    for seed in claims::SEEDS {
        let d = MechanicsSweep::DISORDERED;
        for h0 in [1.0, 2.0] {
            let h = MechanicsSweep { h0, ..d };
            let (ph, pd) = (h.seeded(p, seed), d.seeded(p, seed));
            for q in claims::COLLAPSE_GRID {
                pairs.push((h.shear_with(&ph, q), d.shear_with(&pd, q)));
                pairs.push((h.barrier_with(&ph, q), d.barrier_with(&pd, q)));
            }
        }
    }
    let claims = with_substitutes(|s| pairs.iter().find(|(a, _)| a == s).map(|(_, b)| b.clone()));
    assert_fail(&claims, &[9], "height ignored by the mechanics");
}

/// The README's claims table states what the committed reports say: for every claim, the verdict
/// and the number of checks that hold at `quick` (`figures/quick/claims.json`) and at
/// `converged` (`figures/claims.json`).
#[test]
fn the_readme_states_the_committed_verdicts() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let verdicts = |path: &str| -> Vec<String> {
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(root.join(path)).unwrap()).unwrap();
        report["claims"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let checks = c["checks"].as_array().unwrap();
                let held = checks.iter().filter(|k| k["holds"].as_bool().unwrap()).count();
                let verdict = if held == checks.len() { "holds" } else { "**fails**" };
                format!("{verdict} ({held}/{})", checks.len())
            })
            .collect()
    };
    let (quick, converged) = (verdicts("figures/quick/claims.json"), verdicts("figures/claims.json"));
    for n in 1..=11 {
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| {n} | ")))
            .unwrap_or_else(|| panic!("the README's claims table has no row for claim {n}"));
        let cells: Vec<&str> = row.split(" | ").collect();
        assert_eq!(cells[2], quick[n - 1], "README claim {n} at quick: {row}");
        assert_eq!(cells[3], converged[n - 1], "README claim {n} at converged: {row}");
    }
}

/// The claims' runs include every run of the shape figures they rest on (Fig. 1 d–i), so that the
/// report and the figures come from the same runs, and the seed ensembles add the same sweeps on
/// the other seeds.
#[test]
fn the_claims_share_the_figures_runs() {
    for preset in [Preset::Smoke, Preset::Quick, Preset::Converged] {
        let scenes = claims::scenes(preset);
        for id in ["fig1de", "fig1fg", "fig1hi"] {
            let def = monolayer::figures::figure(id).unwrap();
            for s in def.scenes(preset) {
                assert!(
                    scenes.contains(&s),
                    "{id} at {}: {} is not among the claims' runs",
                    preset.name(),
                    s.describe()
                );
            }
        }
        let seeds: std::collections::BTreeSet<u64> = scenes.iter().map(|s| s.seed).collect();
        assert_eq!(seeds.into_iter().collect::<Vec<_>>(), claims::SEEDS.to_vec());
        let distinct: std::collections::BTreeSet<String> = scenes.iter().map(monolayer::cache::RunCache::key).collect();
        assert_eq!(distinct.len(), scenes.len(), "a run listed twice at {}", preset.name());
    }
    assert_eq!(claims::scenes(Preset::Quick).len(), 399);
    assert_eq!(claims::scenes(Preset::Converged).len(), 762);
}

/// `monolayer claims` at `smoke` computes its runs and evaluates every claim the preset's grids
/// allow: claim 5 asks for the Lewis law's n0 at q_a0 = 1.5, which the smoke grid lacks, and is
/// reported as not evaluated, with the missing run named, in `claims.md` and `claims.json`; the
/// other ten are evaluated.
#[test]
fn claims_at_smoke_evaluate_what_the_preset_has() {
    let dir = std::env::temp_dir().join(format!("monolayer-claims-smoke-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cache = monolayer::cache::RunCache::new(dir.join("cache"));
    let runs = monolayer::cache::Runs::Compute { jobs: 2, force: false };
    let report = claims::write_report(Preset::Smoke, &cache, runs, &dir.join("out"), &|_, _| {}).unwrap();
    assert_eq!(report.claims.len(), 11);
    for c in &report.claims {
        if c.number == 5 {
            let why = c.not_evaluated.as_deref().expect("claim 5 is not evaluated at smoke");
            assert!(why.contains("`smoke` preset has no run") && why.contains("qa0 1.5"), "{why}");
            assert!(c.checks.is_empty() && !c.holds() && !c.fails() && c.verdict() == "not evaluated");
        } else {
            assert!(
                c.not_evaluated.is_none() && !c.checks.is_empty(),
                "claim {} at smoke: {:?}",
                c.number,
                c.not_evaluated
            );
        }
    }
    let md = std::fs::read_to_string(&report.markdown).unwrap();
    assert!(
        md.contains("## Claims the `smoke` preset cannot evaluate") && md.contains("- claim 5: the `smoke` preset")
    );
    assert!(md.contains("| 5 |") && md.contains("not evaluated (0/0)"), "{md}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report.json).unwrap()).unwrap();
    assert!(json["claims"][4]["not_evaluated"].as_str().unwrap().contains("qa0 1.5"));
    assert!(json["claims"][0].get("not_evaluated").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

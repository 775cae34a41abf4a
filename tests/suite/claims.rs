//! The paper's claims 1–11 (`monolayer::claims`, one implementation shared with `monolayer
//! claims`): evaluated at `quick` on runs computed here; negative controls that require the
//! claims to fail on wrong models (the 2D model in place of the 3D one, unrelaxed states, wrong
//! height scalings), emulated by replacing the runs' results; and the committed paper-scale
//! report checked against the committed figures.

use monolayer::claims::{self, Claim};
use monolayer::scene::{RunResult, Scene};
use monolayer::studies::mech::{self, MechanicsSweep};
use monolayer::studies::sweep::{self, ShapeSweep};
use monolayer::studies::Preset;

/// The runs of the claims at `quick`, computed once per test binary.
struct Quick {
    cache: monolayer::cache::RunCache,
    scenes: Vec<Scene>,
    results: Vec<RunResult>,
    claims: Vec<Claim>,
}

fn quick() -> &'static Quick {
    static QUICK: std::sync::OnceLock<Quick> = std::sync::OnceLock::new();
    QUICK.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("monolayer-claims-quick-{}", std::process::id()));
        let cache = monolayer::cache::RunCache::new(dir);
        let scenes = claims::scenes(Preset::Quick);
        let results = cache.run_all(&scenes, 2, false, &|_, _| {}).unwrap();
        let claims = evaluate(&scenes, &results);
        Quick { cache, scenes, results, claims }
    })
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

/// The claims that hold at `quick`; 3, 6, 8 and 9 fail some checks there (`figures/quick/claims.md`).
const HOLD_AT_QUICK: [u8; 7] = [1, 2, 4, 5, 7, 10, 11];

/// A check's name without its parenthesised remarks (which may quote measured numbers).
fn name(what: &str) -> &str {
    what.split(" (").next().unwrap_or(what)
}

/// Claims 1, 2, 4, 5, 7, 10 and 11 hold at `quick` (144 cells for the shape figures, the
/// mechanics tissue 12 × 12, 8 junctions per barrier sample, seed ensembles of 3 tissues), each
/// check with the margin stated in `monolayer::claims`; and every check of every claim measures
/// what the committed `figures/quick/claims.json` records (to 10⁻⁹, relative) with the same
/// verdict, so that a change in the physics or in a criterion shows here, also in the claims
/// that fail. Measured at `quick`: claim 3 fails at q_a0 = 3.95 and 4, where h0 = 1 and 2 move
/// the mean q_a by 0.003–0.008 against a seed-to-seed sd of 0.002; claim 6 because Δw(ξ) at 3.95
/// has no interior minimum on the seed-3 tissue; claim 8 on the lateral-tension relation; claim
/// 9 at 3.0, where h0 = 1 moves h0 ΔG_p by 26 w0 against a seed sd of 23 w0.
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
        let checks = r["checks"].as_array().unwrap();
        assert_eq!(c.checks.len(), checks.len(), "claim {}: number of checks", c.number);
        for (k, r) in c.checks.iter().zip(checks) {
            assert_eq!(k.what, r["what"].as_str().unwrap(), "claim {}", c.number);
            // A measurement that is not a number is written as null.
            let m = r["measured"].as_f64().unwrap_or(f64::NAN);
            assert!(
                (k.measured - m).abs() <= 1e-9 * m.abs() || k.measured == m || (k.measured.is_nan() && m.is_nan()),
                "claim {}: {} measures {} against the committed {m}",
                c.number,
                k.what,
                k.measured
            );
            assert_eq!(k.holds, r["holds"].as_bool().unwrap(), "claim {}: {}", c.number, k.what);
        }
    }
}

/// The bisection brackets a step in G to the tolerance, evaluates only inside the bracket, and
/// refuses a bracket that does not contain a transition.
#[test]
fn the_rigidity_bisection_brackets_the_step() {
    let w0 = monolayer::units::w0(1.5);
    let step = 3.9137;
    let mut g = |s: &monolayer::scene::Scene| Ok(if s.model.qa0 < step { 100.0 * w0 } else { 1e-8 * w0 });
    let t = claims::rigidity_transition_2d(Preset::Smoke, None, 3.8, 3.95, 0.01, 1e-3, &mut g).unwrap();
    assert!(t.solid < step && step <= t.floppy && t.floppy - t.solid <= 0.02, "{t:?}");
    assert!((t.estimate() - step).abs() <= 0.01);
    assert!(t.evaluated.iter().all(|&(q, _)| (3.8..=3.95).contains(&q)), "{t:?}");
    assert!(t.evaluated.len() <= 2 + 4, "{t:?}");
    assert!(claims::rigidity_transition_2d(Preset::Smoke, None, 3.8, 3.9, 0.01, 1e-3, &mut g).is_err());
    assert!(claims::rigidity_transition_2d(Preset::Smoke, None, 3.92, 3.95, 0.01, 1e-3, &mut g).is_err());
    assert!(claims::rigidity_transition_2d(Preset::Smoke, None, 3.95, 3.8, 0.01, 1e-3, &mut g).is_err());
}

/// The committed report `figures/claims.json` is the paper's scale, has all eleven claims with
/// verdicts that follow from their checks, and its claim-1 values on the first seed are those of
/// the committed `figures/fig1de.csv` (the report and the figures come from the same runs).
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
        let checks = c["checks"].as_array().unwrap();
        assert!(!checks.is_empty());
        for check in checks {
            let (m, bound) = (check["measured"].as_f64().unwrap(), check["bound"].as_f64().unwrap());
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
        // The first seed of an ensemble is the figures' tissue; a report evaluated on that tissue
        // alone has no per-seed values.
        let measured = check["measured"].as_f64().unwrap();
        let first = match check["per_seed"].as_array() {
            Some(seeds) => {
                let seeds: Vec<f64> = seeds.iter().map(|x| x.as_f64().unwrap()).collect();
                assert_eq!(seeds.len(), claims::SEEDS.len());
                let mean = seeds.iter().sum::<f64>() / seeds.len() as f64;
                assert!((measured - mean).abs() < 1e-12, "{what}: {check}");
                seeds[0]
            }
            None => measured,
        };
        assert!((first - (qb - qa)).abs() < 1e-12, "{what}: {check} vs {qa} {qb}");
        matched += 1;
    }
    assert_eq!(matched, 21, "the claim-1 checks below 3.5 at the paper's grid");
}

/// The claims evaluated on the runs with every result passed through `replace` (scene, its
/// result, and a look-up of any scene's result among the runs).
fn with_results(replace: impl Fn(&Scene, &RunResult, &dyn Fn(&Scene) -> Option<RunResult>) -> RunResult) -> Vec<Claim> {
    let q = quick();
    let result_of = |s: &Scene| q.scenes.iter().position(|x| x == s).map(|k| q.results[k].clone());
    let results: Vec<RunResult> = q.scenes.iter().zip(&q.results).map(|(s, r)| replace(s, r, &result_of)).collect();
    evaluate(&q.scenes, &results)
}

/// The claims evaluated on the runs with some results replaced: `substitute` maps a scene to the
/// scene whose result stands in for its own (kept if `None` or not among the runs).
fn with_substitutes(substitute: impl Fn(&Scene) -> Option<Scene>) -> Vec<Claim> {
    with_results(|s, r, result_of| substitute(s).and_then(|other| result_of(&other)).unwrap_or_else(|| r.clone()))
}

/// Requires each listed claim to fail under a wrong model in a check that holds for the model
/// itself (so that a claim the model already fails in some checks still has to tell), and says
/// which of its checks did.
fn assert_fail(claims: &[Claim], numbers: &[u8], model: &str) {
    let truth = quick_claims();
    for &n in numbers {
        let (c, t) = (&claims[n as usize - 1], &truth[n as usize - 1]);
        let holds_for_the_model = |what: &str| t.checks.iter().any(|k| k.holds && name(&k.what) == name(what));
        let failed: Vec<&str> = c.failures().map(|k| k.what.as_str()).filter(|w| holds_for_the_model(w)).collect();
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

/// Negative control: the matched 2D APE model in place of the 3D one (every 3D shape, shear and
/// barrier run of the disordered and the ordered tissue, on every seed, replaced by the 2D run
/// of the same seed and q_a0, a shape run's energy with the constant C that makes it the 3D
/// energy of right prisms; the 2D runs the claims do not need are computed here). Claims 1, 4,
/// 6, 7, 10 and 11 must fail.
#[test]
fn the_claims_fail_for_the_2d_model_in_place_of_the_3d_one() {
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
    }
    let q = quick();
    let needed: Vec<Scene> = pairs.iter().filter(|(a, _)| q.scenes.contains(a)).map(|(_, b)| b.clone()).collect();
    let extra: Vec<Scene> = needed.iter().filter(|b| !q.scenes.contains(b)).cloned().collect();
    let extra_results = q.cache.run_all(&extra, 2, false, &|_, _| {}).unwrap();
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
            for s in (def.scenes)(preset) {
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
    assert_eq!(claims::scenes(Preset::Quick).len(), 309);
    assert_eq!(claims::scenes(Preset::Converged).len(), 576);
}

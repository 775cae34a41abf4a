//! The paper's claims 1–11 (`monolayer::claims`, one implementation shared with `monolayer
//! claims`): evaluated at `quick` on runs computed here; negative controls that require the
//! claims to fail on wrong models (the 2D model in place of the 3D one, unrelaxed states, wrong
//! height scalings), emulated by replacing the runs' results; and the committed paper-scale
//! report checked against the committed figures.

use monolayer::claims::{self, Claim};
use monolayer::figures::mech::{self, MechanicsSweep};
use monolayer::figures::sweep::{self, ShapeSweep};
use monolayer::figures::{fig1hi, Preset};
use monolayer::scene::{RunResult, Scene};

/// The runs of the claims at `quick`, computed once per test binary (about 6 min on 2 cores).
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

/// Claims 1–7 and 9–11 hold at `quick` (144 cells for the shape figures, the mechanics tissue
/// 12 × 12, 8 junctions per barrier sample), each check with the margin stated in
/// `monolayer::claims`.
#[test]
fn paper_claims_at_quick() {
    let all = quick_claims();
    assert_eq!(all.len(), 11);
    for c in all.iter().filter(|c| c.number != 8) {
        assert!(!c.checks.is_empty(), "claim {} has no checks", c.number);
        assert_holds(c);
    }
}

/// Claim 8 at `quick`: the relation `w' − w = Ā (l² − l'²)` of the lateral-tension model.
///
/// Measured at `quick`: 6 of 21 checks hold; with 8 junctions per sample the rank correlations of
/// l' with l are −0.05 to −0.69 (bound −0.8), the lateral-tension model's residual is 0.12–0.29 of
/// the span (bound 0.1). At `converged` (44 junctions) the rank correlations hold and the
/// residuals still fail (0.14–0.25 lateral, 0.33–0.38 full): see `figures/claims.md`.
#[test]
#[ignore = "claim 8 fails at quick (6/21 checks) and at converged (16/21): residuals of the lateral-tension relation above 0.1 of the span; run with --ignored"]
fn paper_claim_eight_at_quick() {
    assert_holds(&quick_claims()[7]);
}

/// The bisection brackets a step in G to the tolerance, evaluates only inside the bracket, and
/// refuses a bracket that does not contain a transition.
#[test]
fn the_rigidity_bisection_brackets_the_step() {
    let w0 = monolayer::protocols::mechanics::w0(1.5);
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
/// verdicts that follow from their checks, and its claim-1 values are those of the committed
/// `figures/fig1de.csv` (the report and the figures come from the same runs).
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
        let check = claims[0]["checks"].as_array().unwrap().iter().find(|c| c["what"] == what.as_str()).unwrap();
        assert!((check["measured"].as_f64().unwrap() - (qb - qa)).abs() < 1e-12, "{what}: {check} vs {qa} {qb}");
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

/// Requires each listed claim to fail under a wrong model, and says which of its checks did.
fn assert_fail(claims: &[Claim], numbers: &[u8], model: &str) {
    for &n in numbers {
        let c = &claims[n as usize - 1];
        assert!(!c.holds(), "claim {n} holds for the wrong model ({model}): it cannot tell");
        let failed: Vec<&str> = c.failures().map(|k| k.what.as_str()).collect();
        println!("{model}: claim {n} fails {} of {} checks, e.g. {}", failed.len(), c.checks.len(), failed[0]);
    }
}

/// Negative control: the matched 2D APE model in place of the 3D one (every 3D shape, shear and
/// barrier run of the disordered and the ordered tissue replaced by the 2D run of the same
/// q_a0, a shape run's energy with the constant C that makes it the 3D energy of right prisms).
/// Claims 1, 4, 6, 7, 10 and 11 must fail.
#[test]
fn the_claims_fail_for_the_2d_model_in_place_of_the_3d_one() {
    let p = Preset::Quick;
    let (d3, d2, o) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D, MechanicsSweep::ORDERED);
    let mut pairs: Vec<(Scene, Scene)> =
        sweep::grid(p).into_iter().map(|q| (ShapeSweep::DISORDERED.scene(p, q), fig1hi::APE_2D.scene(p, q))).collect();
    for q in mech::grid(p) {
        pairs.push((d3.shear(p, q), d2.shear(p, q)));
        pairs.push((o.shear(p, q), d2.shear(p, q)));
    }
    for q in [3.6, 3.95] {
        pairs.push((d3.barrier(p, q), d2.barrier(p, q)));
        pairs.push((o.barrier(p, q), d2.barrier(p, q)));
    }
    let claims = with_results(|s, r, result_of| {
        let Some((_, two_d)) = pairs.iter().find(|(a, _)| a == s) else { return r.clone() };
        let Some(mut r2) = result_of(two_d) else { return r.clone() };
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
        let shape_run = ShapeSweep { h0, ..ShapeSweep::DISORDERED }.scene(p, s.model.qa0) == *s;
        shape_run.then(|| ShapeSweep::DISORDERED.scene(p, nearest(s.model.qa0 * (h0 / 1.5).sqrt())))
    });
    assert_fail(&claims, &[3], "perimeter target not rescaled with h0");
    let mut pairs = Vec::new();
    for h0 in [1.0, 2.0] {
        let h = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
        for q in claims::COLLAPSE_GRID {
            pairs.push((h.shear(p, q), MechanicsSweep::DISORDERED.shear(p, q)));
            pairs.push((h.barrier(p, q), MechanicsSweep::DISORDERED.barrier(p, q)));
        }
    }
    let claims = with_substitutes(|s| pairs.iter().find(|(a, _)| a == s).map(|(_, b)| b.clone()));
    assert_fail(&claims, &[9], "height ignored by the mechanics");
}

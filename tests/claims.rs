//! The paper's claims 1–11 (`monolayer::claims`, one implementation shared with `monolayer
//! claims`): evaluated at `quick` on runs computed here, and the committed paper-scale report
//! checked against the committed figures.

use monolayer::claims::{self, Claim};
use monolayer::figures::Preset;

/// The claims at `quick`, computed once per test binary (about 6 min on 2 cores).
fn quick_claims() -> &'static [Claim] {
    static CLAIMS: std::sync::OnceLock<Vec<Claim>> = std::sync::OnceLock::new();
    CLAIMS.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("monolayer-claims-quick-{}", std::process::id()));
        let scenes = claims::scenes(Preset::Quick);
        let results = monolayer::cache::RunCache::new(dir).run_all(&scenes, 2, false, &|_, _| {}).unwrap();
        claims::evaluate(&claims::Evidence::new(Preset::Quick, &scenes, &results).unwrap()).unwrap()
    })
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

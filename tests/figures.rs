//! Figures computed from the model: Fig. 1 d, e at the smoke preset, and the paper's claims 1–2
//! (SPEC §8) that already hold there.

use monolayer::cache::RunCache;
use monolayer::figures::{figure, make_figure, Preset};

#[test]
fn fig1de_smoke_reproduces_the_shape_index_claims() {
    let dir = std::env::temp_dir().join(format!("monolayer-fig-{}", std::process::id()));
    let cache = RunCache::new(dir.join("cache"));
    let def = figure("fig1de").unwrap();
    let (svg, csv) = make_figure(def, Preset::Smoke, &cache, 2, false, &dir.join("out"), &|| {}).unwrap();
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("disordered") && svg.contains("ordered"));
    let csv = std::fs::read_to_string(csv).unwrap();
    assert!(csv.starts_with("# {") && csv.contains("\"preset\": \"smoke\"") && csv.contains("git_revision"));
    let rows: Vec<Vec<String>> =
        csv.lines().filter(|l| !l.starts_with('#')).skip(1).map(|l| l.split(',').map(String::from).collect()).collect();
    let get = |tissue: &str, q: f64| -> (f64, f64) {
        let r = rows.iter().find(|r| r[0] == tissue && r[1].parse::<f64>().unwrap() == q).unwrap();
        (r[2].parse().unwrap(), r[4].parse().unwrap())
    };
    // Claim 1, disordered: q_a < q_b well below 3.81, q_a > q_b above, q_a follows q_a0 at 3.95.
    let (qa, qb) = get("disordered", 3.0);
    assert!(qa + 0.05 < qb, "q_a {qa} vs q_b {qb} at 3.0");
    let (qa, qb) = get("disordered", 3.95);
    assert!(qa > qb + 0.05 && (qa - 3.95).abs() < 0.02, "q_a {qa} vs q_b {qb} at 3.95");
    // Claim 2, ordered: the regular honeycomb below 3.72, q_a > q_b above.
    let hex = (8.0 * 3f64.sqrt()).sqrt();
    for q in [3.0, 3.5] {
        let (qa, qb) = get("ordered", q);
        assert!((qa - hex).abs() < 1e-4 && (qb - hex).abs() < 1e-4, "{q}: {qa} {qb}");
    }
    let (qa, qb) = get("ordered", 3.95);
    assert!(qa > qb + 0.1, "ordered at 3.95: {qa} vs {qb}");
    // Everything came from the cache the second time.
    let before = std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count();
    make_figure(def, Preset::Smoke, &cache, 2, false, &dir.join("out"), &|| {}).unwrap();
    assert_eq!(std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count(), before);
}

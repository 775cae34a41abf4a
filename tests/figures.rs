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

/// Golden values of Fig. 1 d, e at the smoke preset: every reduced observable the figure plots,
/// at stated precisions (q: 1e-6, ρ: 1e-4, energy: 1e-6). Same build, same seeds, same bits; a
/// change here is a change in the physics or its numerics, reviewed with `cargo insta review`.
#[test]
fn fig1de_smoke_golden_values() {
    let def = figure("fig1de").unwrap();
    let scenes = (def.scenes)(Preset::Smoke);
    let dir = std::env::temp_dir().join(format!("monolayer-golden-{}", std::process::id()));
    let results = RunCache::new(dir).run_all(&scenes, 2, false, &|| {}).unwrap();
    let mut text = String::from("preset smoke; tissue seed 1, scene seed 1 (DisorderSpec::paper(12, 12, 1), t = 10)\n");
    text.push_str("tissue       qa0   qa_mean   qa_sd     qb_mean   qb_sd     rho     energy        T1s\n");
    for (s, r) in scenes.iter().zip(&results) {
        let kind = match &s.tissue {
            monolayer::scene::TissueSource::Disorder(d) if d.sigma > 0.1 => "disordered",
            _ => "ordered",
        };
        text.push_str(&format!(
            "{kind:<12} {:<5} {:.6}  {:.6}  {:.6}  {:.6}  {:.4}  {:<12.6}  {}\n",
            s.model.qa0,
            r.shape.qa.mean,
            r.shape.qa.sd,
            r.shape.qb.mean,
            r.shape.qb.sd,
            r.shape.rho,
            r.energy,
            r.t1_count
        ));
    }
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../golden");
    settings.set_prepend_module_to_snapshot(false);
    settings.set_description("Fig. 1 d,e reduced observables at the smoke preset");
    settings.bind(|| insta::assert_snapshot!("fig1de_smoke", text));
}

/// SPEC §8 claims 1–2 at the `quick` preset (28 runs, ~1.6 min on 2 cores), with stated margins.
#[test]
fn paper_claims_one_and_two_at_quick() {
    let def = figure("fig1de").unwrap();
    let scenes = (def.scenes)(Preset::Quick);
    let dir = std::env::temp_dir().join(format!("monolayer-quick-{}", std::process::id()));
    let results = RunCache::new(dir).run_all(&scenes, 2, false, &|| {}).unwrap();
    let at = |ordered: bool, q: f64| {
        let (_, r) = scenes
            .iter()
            .zip(&results)
            .find(|(s, _)| {
                let is_ordered = matches!(&s.tissue, monolayer::scene::TissueSource::Disorder(d) if d.sigma < 0.1);
                is_ordered == ordered && s.model.qa0 == q
            })
            .unwrap();
        (r.shape.qa.mean, r.shape.qb.mean)
    };
    // Claim 1 (disordered): q_a < q_b below ≈ 3.81 (margin 0.02), equal near 3.81 (within 0.03),
    // q_a > q_b above with q_a following q_a0 (within 0.02).
    for q in [1.5, 2.0, 2.5, 3.0, 3.5] {
        let (qa, qb) = at(false, q);
        assert!(qa + 0.02 < qb, "disordered {q}: q_a {qa} q_b {qb}");
    }
    let (qa, qb) = at(false, 3.81);
    assert!((qa - qb).abs() < 0.03, "disordered 3.81: q_a {qa} q_b {qb}");
    for q in [3.95, 4.0] {
        let (qa, qb) = at(false, q);
        assert!(qa > qb + 0.05 && (qa - q).abs() < 0.02, "disordered {q}: q_a {qa} q_b {qb}");
    }
    // Claim 2 (ordered): the regular honeycomb (q = 3.7224) up to 3.72, then q_a > q_b.
    let hex = (8.0 * 3f64.sqrt()).sqrt();
    for q in [1.5, 2.5, 3.5, 3.72] {
        let (qa, qb) = at(true, q);
        assert!((qa - hex).abs() < 1e-4 && (qb - hex).abs() < 1e-4, "ordered {q}: {qa} {qb}");
    }
    for q in [3.81, 3.95, 4.0] {
        let (qa, qb) = at(true, q);
        assert!(qa > qb + 0.05, "ordered {q}: q_a {qa} q_b {qb}");
    }
}

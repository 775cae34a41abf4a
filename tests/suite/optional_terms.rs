//! Optional terms (`[model.terms]`, `terms::catalog`): the basal perimeter elasticity enabled by
//! name, its energy against the reference geometry, its canonical form in the cache key, its
//! per-cell energies, and scenes without it unchanged.

use crate::common::jittered;
use monolayer::cache::RunCache;
use monolayer::geometry::measure_cell;
use monolayer::scene::{ModelSpec, Scene};
use monolayer::terms::catalog::{resolve, OPTIONAL_TERMS};
use monolayer::terms::{Component, MonolayerParams};

const SCENE: &str = "seed = 1\n[tissue]\nkind = \"honeycomb\"\nnx = 6\nny = 6\nh0 = 1.5\njitter = 0.05\nseed = 2\n\
                     [model]\nqa0 = 3.9\n[[stages]]\nintegrator = { kind = \"fire\", ftol = 1e-9 }\n";

fn with_basal(table: &str) -> String {
    SCENE.replace("qa0 = 3.9\n", &format!("qa0 = 3.9\n[model.terms.basal_perimeter]\n{table}\n"))
}

fn spec(kpb: f64, qb0: f64) -> ModelSpec {
    let mut m = ModelSpec::from_params(MonolayerParams { qa0: 3.9, ..MonolayerParams::default() });
    m.terms.insert("basal_perimeter".into(), [("kpb".into(), kpb), ("qb0".into(), qb0)].into());
    m
}

/// Every term the catalog lists declares a unique name equal to its component's output key, and
/// every parameter a range its default lies in.
#[test]
fn every_optional_term_describes_itself() {
    let mut names: Vec<&str> = OPTIONAL_TERMS.iter().map(|t| t.name()).collect();
    for t in OPTIONAL_TERMS {
        assert_eq!(t.name(), t.component().name());
        assert!(!t.meaning().is_empty() && !t.parameters().is_empty());
        for p in t.parameters() {
            assert!(p.min <= p.max && !p.unit.is_empty() && !p.allowed.is_empty(), "{}.{}", t.name(), p.name);
            if let Some(d) = p.default {
                assert!((p.min..=p.max).contains(&d), "{}.{} default {d}", t.name(), p.name);
            }
        }
    }
    names.dedup();
    assert_eq!(names.len(), OPTIONAL_TERMS.len());
    // The scene reference lists every one of them with every parameter.
    let reference = monolayer::scene::reference::markdown();
    for t in OPTIONAL_TERMS {
        assert!(reference.contains(&format!("### `{}`", t.name())));
        for p in t.parameters() {
            assert!(reference.contains(&format!("| `{}` |", p.name)), "{}", p.name);
        }
    }
}

/// A model without optional terms writes no `terms` table, so every key from before the catalog
/// is the key now; a left-out parameter is written at its default, so leaving it out and giving
/// it are one run.
#[test]
fn optional_terms_leave_other_keys_alone_and_key_their_defaults() {
    let plain = Scene::from_toml(SCENE).unwrap();
    assert!(!plain.to_toml().contains("terms"), "{}", plain.to_toml());
    let left_out = Scene::from_toml(&with_basal("qb0 = 3.6")).unwrap();
    let given = Scene::from_toml(&with_basal("qb0 = 3.6\nkpb = 10.0")).unwrap();
    assert_eq!(RunCache::key(&left_out), RunCache::key(&given));
    assert!(
        left_out.to_toml().contains("[model.terms.basal_perimeter]\nkpb = 10.0\nqb0 = 3.6"),
        "{}",
        left_out.to_toml()
    );
    assert_eq!(Scene::from_toml(&left_out.to_toml()).unwrap(), left_out);
    assert_ne!(RunCache::key(&left_out), RunCache::key(&plain));
    assert!(left_out.describe().contains("basal_perimeter"));
}

/// The term's energy is `Σ k_pb (p_b − q_b0/√h0)²` of the reference geometry; it is reported
/// under its name, moves the basal points only, and its per-cell energies sum to it.
#[test]
fn the_basal_perimeter_term_adds_its_energy_on_the_basal_ring() {
    let t = jittered(5, 6, 1.5, 0.1, 7);
    let (kpb, qb0) = (3.0, 3.6);
    let p0 = qb0 / t.h0().sqrt();
    let expected: f64 = (0..t.n_cells()).map(|c| kpb * (measure_cell(&t, c).basal_perimeter - p0).powi(2)).sum();
    let plain = ModelSpec::from_params(MonolayerParams { qa0: 3.9, ..MonolayerParams::default() });
    let (e0, e1) = (plain.build(t.h0()).unwrap().evaluation(&t), {
        let mut m = spec(kpb, qb0).build(t.h0()).unwrap();
        let e = m.evaluation(&t);
        let reported = m.reported_energies(&e);
        let basal = reported.get(Component::BasalPerimeter).expect("reported");
        assert!((basal - expected).abs() <= 1e-12 * expected, "{basal} vs {expected}");
        assert_eq!(m.term_energy(&e, Component::BasalPerimeter), basal);
        e
    });
    assert!((e1.reported - e0.reported - expected).abs() <= 1e-11 * e1.reported);
    let mut moved_basal = 0.0f64;
    for (g0, g1) in e0.gradient.iter().zip(&e1.gradient) {
        assert!((g0[0] - g1[0]).abs() <= 1e-12 && (g0[1] - g1[1]).abs() <= 1e-12, "apical force changed");
        moved_basal = moved_basal.max((g0[2] - g1[2]).abs().max((g0[3] - g1[3]).abs()));
    }
    assert!(moved_basal > 1e-3, "the term moves the basal points ({moved_basal})");
    let cells = spec(kpb, qb0).cell_energies(&t).unwrap().unwrap();
    let (_, per_cell) = cells.iter().find(|(c, _)| *c == Component::BasalPerimeter).expect("per-cell energies");
    assert!((per_cell.iter().sum::<f64>() - expected).abs() <= 1e-12 * expected);
}

/// Relaxed with a contractile basal ring whose target lies below the regular hexagon's
/// `q = √(8√3) ≈ 3.722` (the least shape index a hexagon has), the basal hexagons go to that
/// bound and no further; with a target above what the tissue takes without the ring, q_b rises.
/// The apical shape moves less than the basal one.
#[test]
fn a_basal_ring_moves_the_relaxed_basal_shape_index_toward_its_target() {
    let relaxed = |table: Option<&str>| {
        let text = table.map_or(SCENE.to_string(), with_basal);
        let scene = Scene::from_toml(&text).unwrap();
        let r = scene.run_from(scene.tissue.build().unwrap(), &mut monolayer::dynamics::Silent).unwrap();
        let t = r.state.into_computed_tissue().unwrap();
        let n = t.n_cells() as f64;
        let qb: f64 = (0..t.n_cells()).map(|c| measure_cell(&t, c).basal_shape_index()).sum::<f64>() / n;
        let qa: f64 = (0..t.n_cells()).map(|c| measure_cell(&t, c).apical_shape_index()).sum::<f64>() / n;
        (qa, qb)
    };
    let hexagon = (8.0 * 3f64.sqrt()).sqrt();
    let (qa_free, qb_free) = relaxed(None);
    assert!(qb_free > hexagon + 0.005, "without the ring q_b = {qb_free}");
    let (qa_ring, qb_ring) = relaxed(Some("kpb = 100.0\nqb0 = 3.5"));
    assert!(qb_ring >= hexagon - 1e-9, "q_b = {qb_ring} below the hexagon's {hexagon}");
    assert!(qb_ring - hexagon < 0.1 * (qb_free - hexagon), "q_b {qb_free} -> {qb_ring}, bound {hexagon}");
    assert!((qa_ring - qa_free).abs() < qb_free - qb_ring, "q_a {qa_free} -> {qa_ring}");
    let (_, qb_wide) = relaxed(Some("kpb = 100.0\nqb0 = 4.0"));
    assert!(qb_wide > qb_free + 0.05, "q_b {qb_free} -> {qb_wide} toward 4.0");
}

/// The catalog refuses what it does not know and what is out of range, naming the path.
#[test]
fn the_catalog_names_the_field_at_fault() {
    let mut bad = spec(1.0, 3.8);
    bad.terms.insert("basal_tension".into(), Default::default());
    assert!(resolve(&bad.terms).unwrap_err().to_string().starts_with("model.terms.basal_tension: "));
    let e = spec(-1.0, 3.8).build(1.5).unwrap_err().to_string();
    assert!(e.contains("model.terms.basal_perimeter.kpb = -1 is out of range"), "{e}");
    let mut missing = spec(1.0, 3.8);
    missing.terms.get_mut("basal_perimeter").unwrap().remove("qb0");
    assert!(missing.build(1.5).unwrap_err().to_string().contains("qb0: required"));
}

//! Figures computed from the model: every figure at the smoke preset (renders, provenance, golden
//! values) and the paper's claims 1–5 of SPEC §8 at the quick preset.

use monolayer::cache::RunCache;
use monolayer::figures::{figure, make_figure, sweep, Preset, Runs, FIGURES};
use monolayer::observables::lewis_laws;
use monolayer::scene::{RunResult, Scene};

fn shared_dir(what: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("monolayer-{what}-{}", std::process::id()))
}

/// Rounds every decimal number of a CSV body to 6 decimals (q, ρ, areas, n0, energies: absolute
/// 1e-6), leaving integers and text as they are.
fn rounded_csv(csv: &str) -> String {
    let round = |f: &str| -> String {
        if !(f.contains('.') || f.contains('e')) {
            return f.to_string();
        }
        match f.parse::<f64>() {
            Ok(v) if v.is_finite() => format!("{:.6}", v + 0.0),
            _ => f.to_string(),
        }
    };
    csv.lines().map(|l| l.split(',').map(round).collect::<Vec<_>>().join(",") + "\n").collect()
}

/// Every figure at smoke: SVG and CSV written with provenance, golden values of its data (one
/// insta snapshot per figure in `golden/`), and a second build served wholly from the cache.
#[test]
fn every_figure_at_smoke_matches_its_golden_values() {
    let dir = shared_dir("smoke");
    let cache = RunCache::new(dir.join("cache"));
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../golden");
    settings.set_prepend_module_to_snapshot(false);
    for def in FIGURES {
        let (svg, csv) =
            make_figure(def, Preset::Smoke, &cache, Runs::Compute { jobs: 2, force: false }, &dir.join("out"), &|| {})
                .unwrap();
        let svg = std::fs::read_to_string(svg).unwrap();
        assert!(svg.starts_with("<svg") && svg.len() > 5000, "{}: svg", def.id);
        let csv = std::fs::read_to_string(csv).unwrap();
        assert!(csv.starts_with("# {") && csv.contains("\"preset\": \"smoke\"") && csv.contains("git_revision"));
        let body: String = csv.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")).collect();
        let scenes = (def.scenes)(Preset::Smoke);
        let seeds: Vec<(u64, u64)> = scenes
            .iter()
            .map(|s| match &s.tissue {
                monolayer::scene::TissueSource::Disorder(d) => (d.seed, s.seed),
                _ => (0, s.seed),
            })
            .collect();
        settings.set_info(
            &serde_json::json!({ "preset": "smoke", "tissue_and_scene_seeds": seeds, "precision": "6 decimals" }),
        );
        settings.set_description(def.about);
        settings.bind(|| insta::assert_snapshot!(format!("{}_smoke", def.id), rounded_csv(&body)));
    }
    let before = std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count();
    for def in FIGURES {
        make_figure(def, Preset::Smoke, &cache, Runs::Compute { jobs: 2, force: false }, &dir.join("out"), &|| {})
            .unwrap();
    }
    assert_eq!(std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count(), before, "every run was cached");
}

/// The runs of the quick preset that claims 1–5 need, computed once.
struct Quick {
    scenes: Vec<Scene>,
    results: Vec<RunResult>,
}

impl Quick {
    fn run() -> Self {
        let mut scenes: Vec<Scene> = Vec::new();
        for id in ["fig1de", "fig1fg", "fig1hi"] {
            for s in (figure(id).unwrap().scenes)(Preset::Quick) {
                if !scenes.contains(&s) {
                    scenes.push(s);
                }
            }
        }
        let results = RunCache::new(shared_dir("quick")).run_all(&scenes, 2, false, &|| {}).unwrap();
        Self { scenes, results }
    }

    fn get(&self, sweep: sweep::ShapeSweep, qa0: f64) -> &RunResult {
        let want = sweep.scene(Preset::Quick, qa0);
        let i = self.scenes.iter().position(|s| *s == want).expect("scene in the quick set");
        &self.results[i]
    }
}

/// SPEC §8 claims 1–5 at the `quick` preset (144 cells, t = 100; about 70 runs, a few minutes on
/// 2 cores), each with its margin stated.
#[test]
fn paper_claims_one_to_five_at_quick() {
    use sweep::ShapeSweep;
    let q = Quick::run();
    let grid = sweep::grid(Preset::Quick);
    let (dis, ord) = (ShapeSweep::DISORDERED, ShapeSweep::ORDERED);
    let idx = |s: ShapeSweep, qa0: f64| {
        let r = q.get(s, qa0);
        (r.shape.qa.mean, r.shape.qb.mean)
    };

    // Claim 1 (disordered): q_a < q_b below ≈ 3.81 (margin 0.02), equal near 3.81 (within 0.03),
    // q_a > q_b above with q_a following q_a0 (within 0.02).
    for qa0 in [1.5, 2.0, 2.5, 3.0, 3.5] {
        let (qa, qb) = idx(dis, qa0);
        assert!(qa + 0.02 < qb, "claim 1, disordered {qa0}: q_a {qa} q_b {qb}");
    }
    let (qa, qb) = idx(dis, 3.81);
    assert!((qa - qb).abs() < 0.03, "claim 1, disordered 3.81: q_a {qa} q_b {qb}");
    for qa0 in [3.95, 4.0] {
        let (qa, qb) = idx(dis, qa0);
        assert!(qa > qb + 0.05 && (qa - qa0).abs() < 0.02, "claim 1, disordered {qa0}: q_a {qa} q_b {qb}");
    }

    // Claim 2 (ordered): the regular honeycomb (q = 3.7224) up to 3.72, then q_a > q_b.
    let hex = (8.0 * 3f64.sqrt()).sqrt();
    for qa0 in [1.5, 2.5, 3.5, 3.72] {
        let (qa, qb) = idx(ord, qa0);
        assert!((qa - hex).abs() < 1e-4 && (qb - hex).abs() < 1e-4, "claim 2, ordered {qa0}: {qa} {qb}");
    }
    for qa0 in [3.81, 3.95, 4.0] {
        let (qa, qb) = idx(ord, qa0);
        assert!(qa > qb + 0.05, "claim 2, ordered {qa0}: q_a {qa} q_b {qb}");
    }

    // Claim 3: the mean indices at h0 = 1, 1.5 and 2 collapse at equal q_a0. Margin: the
    // spread over heights is below the cell-to-cell standard deviation at that q_a0 (the
    // scale on which Fig. 1 f, g can tell curves apart), and below 0.1 everywhere.
    for &qa0 in &grid {
        for side in [0, 1] {
            let runs: Vec<&RunResult> =
                [1.0, 1.5, 2.0].iter().map(|&h0| q.get(ShapeSweep { h0, ..dis }, qa0)).collect();
            let (m, sd): (Vec<f64>, Vec<f64>) = runs
                .iter()
                .map(|r| if side == 0 { (r.shape.qa.mean, r.shape.qa.sd) } else { (r.shape.qb.mean, r.shape.qb.sd) })
                .unzip();
            let spread =
                m.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - m.iter().cloned().fold(f64::INFINITY, f64::min);
            let scale = sd.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(spread < scale.min(0.1), "claim 3 at {qa0}, side {side}: means {m:?}, sd {sd:?}");
        }
    }

    // Claim 4: E_3D ≤ E_2D (+ C). Disordered: lower at small and large q_a0 by at least 0.5 % of
    // the energy (the 2D model is simulated with the same protocol); ordered: equal to the
    // exact hexagon up to 3.72 (1e-9 relative), lower above (by 1e-4 relative up to 3.75, where
    // the exact 2D value is still the hexagon, and by 0.5 % from 3.81 on, where it is C).
    let per_cell = |r: &RunResult| r.energy / r.state.cells.len() as f64;
    let ape = monolayer::figures::fig1hi::APE_2D;
    for qa0 in [1.5, 2.0, 2.5, 3.0, 3.95, 4.0] {
        let (r3, r2) = (q.get(dis, qa0), q.get(ape, qa0));
        let p = monolayer::terms::MonolayerParams { kp: 10.0, kv: 100.0, qa0 };
        let c = monolayer::terms::ApeParams::constant(&p, 1.5, r2.state.cells.len()) / r2.state.cells.len() as f64;
        let (w3, w2) = (per_cell(r3), per_cell(r2) + c);
        assert!(w3 < w2 * (1.0 - 5e-3), "claim 4, disordered {qa0}: 3D {w3} vs 2D {w2}");
    }
    for &qa0 in &grid {
        let r3 = q.get(ord, qa0);
        let s = ord.scene(Preset::Quick, qa0);
        let w2 = monolayer::figures::fig1hi::ordered_ape_energy_per_cell(&s.model, 12, 12, 1.5).unwrap();
        let w3 = per_cell(r3);
        if qa0 <= 3.72 {
            assert!(((w3 - w2) / w2).abs() < 1e-9, "claim 4, ordered {qa0}: 3D {w3} vs exact hexagon {w2}");
        } else {
            let margin = if qa0 < 3.81 { 1e-4 } else { 5e-3 };
            assert!(w3 < w2 * (1.0 - margin), "claim 4, ordered {qa0}: 3D {w3} vs 2D {w2}");
        }
    }

    // Claim 5 (Lewis law, disordered): below 3.81 the apical area grows with n and the basal
    // one falls; reversed at 3.95; almost flat at 3.81 (|slope| below a quarter of that at 3.0);
    // apical n0 ≈ 3 at q_a0 = 1.5 and ≈ 2 near 2.1 (within 0.5, between the grid's 2.0 and 2.25).
    let law = |qa0: f64| lewis_laws(&q.get(dis, qa0).state.clone().into_tissue().unwrap());
    let (a3, b3) = law(3.0);
    assert!(a3.slope > 0.0 && b3.slope < 0.0, "claim 5 at 3.0: slopes {} {}", a3.slope, b3.slope);
    let (a, b) = law(3.95);
    assert!(a.slope < 0.0 && b.slope > 0.0, "claim 5 at 3.95: slopes {} {}", a.slope, b.slope);
    let (a, b) = law(3.81);
    assert!(
        a.slope.abs() < 0.25 * a3.slope && b.slope.abs() < 0.25 * b3.slope.abs(),
        "claim 5 at 3.81: {} {}",
        a.slope,
        b.slope
    );
    let (a, _) = law(1.5);
    assert!((a.n0 - 3.0).abs() < 0.5, "claim 5: apical n0 at 1.5 is {}", a.n0);
    let (lo, hi) = (law(2.0).0.n0, law(2.25).0.n0);
    assert!(lo.min(hi) < 2.5 && lo.max(hi) > 1.5, "claim 5: apical n0 at 2.0, 2.25: {lo} {hi}");
}

/// The `converged` preset is the paper's scale — its tissues, grids, junction samples and
/// disorder time, as the verbatim `paper` preset — with every relaxation run to measured
/// convergence: T1 relaxations for `CONVERGED_RELAXATION_TIME`, fixed-topology relaxations by
/// FIRE to 10⁻⁶ with held cusps.
#[test]
fn the_converged_preset_is_the_papers_scale_relaxed_to_convergence() {
    use monolayer::figures::mech::{self, MechanicsSweep};
    use monolayer::scene::{Integrator, Protocol, TissueSource};
    let (c, p) = (Preset::Converged, Preset::Paper);
    assert_eq!(sweep::grid(c), sweep::grid(p));
    assert_eq!(sweep::coarse_grid(c), sweep::grid(p));
    assert_eq!(sweep::grid(c).len(), 29);
    let shape = sweep::ShapeSweep::DISORDERED.scene(c, 3.81);
    let TissueSource::Disorder(d) = &shape.tissue else { panic!("{shape:?}") };
    assert_eq!((d.nx, d.ny, d.time), (32, 32, 1000.0));
    assert_eq!(shape.stages[0].integrator, Integrator::Euler { dt: 1e-3, time: sweep::CONVERGED_RELAXATION_TIME });
    assert!(shape.stages[0].t1.is_some());
    assert_eq!(mech::grid(c), mech::grid(p));
    let prep = MechanicsSweep::DISORDERED.preparation(c, 3.6);
    let TissueSource::Disorder(d) = &prep.tissue else { panic!("{prep:?}") };
    assert_eq!((d.nx, d.ny, d.time), (12, 12, 1000.0));
    assert_eq!(prep.stages[1].integrator, mech::fire_relaxation());
    let barrier = MechanicsSweep::DISORDERED.barrier(c, 3.6);
    let Some(Protocol::T1Barrier { junctions, relax, .. }) = barrier.protocol else { panic!("{barrier:?}") };
    assert_eq!((junctions, relax), (44, mech::fire_relaxation()));
    // The verbatim preset keeps the paper's fixed-time Euler relaxations.
    let Some(Protocol::T1Barrier { relax, .. }) = MechanicsSweep::DISORDERED.barrier(p, 3.6).protocol else { panic!() };
    assert_eq!(relax, Integrator::Euler { dt: 1e-4, time: 1000.0 });
    assert_eq!(
        sweep::ShapeSweep::DISORDERED.scene(p, 3.81).stages[0].integrator,
        Integrator::Euler { dt: 1e-3, time: 1000.0 }
    );
}

/// The committed set in `figures/` is the paper's scale: every figure of the paper is there, and
/// the provenance of each says it was built at `converged`. Every other preset builds into its
/// own folder, so that no build overwrites the committed files.
#[test]
fn the_committed_figures_are_the_papers_scale() {
    use monolayer::figures::{default_output, last_build};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    assert_eq!(default_output(Preset::Converged), std::path::Path::new("figures"));
    let others = [Preset::Smoke, Preset::Quick, Preset::Paper].map(default_output);
    for (i, o) in others.iter().enumerate() {
        assert!(o.starts_with("figures") && o != std::path::Path::new("figures"), "{o:?}");
        assert!(others[..i].iter().all(|p| p != o), "two presets share {o:?}");
    }
    for def in FIGURES {
        let (preset, wall) = last_build(&root.join("figures"), def.id)
            .unwrap_or_else(|| panic!("figures/{}.csv is missing or has no provenance", def.id));
        assert_eq!(preset, "converged", "figures/{}.csv was built at {preset}", def.id);
        assert!(wall > 0.0, "figures/{}.csv records no wall time", def.id);
        assert!(root.join("figures").join(format!("{}.svg", def.id)).is_file(), "figures/{}.svg", def.id);
    }
}

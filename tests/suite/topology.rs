//! T1 transitions, disorder generation and the invariants that must survive thousands of T1s.

use monolayer::dynamics::*;
use monolayer::geometry::measure_all;
use monolayer::observables::ShapeSummary;
use monolayer::protocols::{generate_disorder, rescale_height, DisorderSpec};
use monolayer::terms::{Model, MonolayerParams};
use monolayer::{honeycomb, HoneycombSpec, Tissue};

/// Every topological and geometric invariant of docs/model.md §1–3 (junction pairing is enforced by the
/// topology compiler itself, which would have refused the rings).
/// `volume_tol` bounds |v − 1| per cell (pass `f64::INFINITY` for unrelaxed tissues); the total
/// volume is always exact, because apical, basal and mid-plane rings tile the box.
fn assert_invariants(t: &Tissue, volume_tol: f64) {
    let n_cells = t.n_cells();
    assert!(t.cells().iter().all(|r| r.len() >= 3), "a cell has fewer than 3 sides");
    // Euler characteristic of the torus for the column graph: V − E + F = 0.
    let (v, e, f) = (t.live_columns() as i64, t.n_junctions() as i64, n_cells as i64);
    assert_eq!(v - e + f, 0, "V − E + F = {} − {} + {}", v, e, f);
    // Every junction appears in exactly two rings, once each way (one topology for both layers).
    let mut uses = vec![0u8; t.n_junctions()];
    let topo = t.topology();
    for c in 0..n_cells {
        for e in topo.ring(c) {
            uses[topo.ring_junction[e] as usize] += 1;
        }
    }
    assert!(uses.iter().all(|&u| u == 2));
    let cells = measure_all(t);
    let total: f64 = cells.iter().map(|g| g.volume).sum();
    let bx = t.periodic_box();
    assert!((total - t.h0() * bx.lx * bx.ly).abs() < 1e-9 * total, "total volume {total}");
    for (c, g) in cells.iter().enumerate() {
        assert!(g.apical_area > 0.0 && g.basal_area > 0.0, "cell {c} is not counter-clockwise: {g:?}");
        assert!((g.volume - 1.0).abs() < volume_tol, "cell {c} volume {}", g.volume);
        assert!(g.lateral_area.is_finite());
    }
}

fn side_counts(t: &Tissue, cells: &[u32]) -> Vec<usize> {
    cells.iter().map(|&c| t.cells()[c as usize].len()).collect()
}

#[test]
fn a_single_t1_by_hand_on_a_honeycomb() {
    let mut t = honeycomb(&HoneycombSpec::regular(6, 6, 1.5)).unwrap();
    let j = 10;
    let (ff, _) = t.merge_junction(j, 0.0).unwrap();
    let four = [ff.separated[0], ff.separated[1], ff.joined[0], ff.joined[1]];
    assert_eq!(side_counts(&t, &four), vec![5, 5, 6, 6]);
    assert_eq!(t.column_cells()[ff.column as usize].len(), 4);
    assert_invariants(&t, f64::INFINITY);
    let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.7 }, 1.5);
    assert!(model.evaluation(&t).max_force().is_finite());
    t.resolve_four_fold(&ff, 0.001, &mut || 0.0).unwrap();
    assert_eq!(side_counts(&t, &four), vec![5, 5, 7, 7]);
    assert_invariants(&t, f64::INFINITY);
    // The new junction is 0.001 long, perpendicular to the old one, and the tissue relaxes back.
    let lens = junction_lengths(&t);
    assert_eq!(lens.iter().filter(|&&l| (l - 0.001).abs() < 1e-12).count(), 1);
    let e = model.evaluation(&t);
    assert!(e.max_force().is_finite());
    // Below q = 3.72 this T1 costs energy: relaxed with T1s on, the new junction shrinks, merges
    // and resolves back, and the tissue returns to the honeycomb.
    let mut d = TissueDynamics::new(Some(T1Settings::default()), None, 0);
    let s = EulerSettings { dt: 1e-3, time: 20.0, guard: StabilityGuard::default() };
    let r = euler(&mut t, &mut model, &s, &mut d, &mut Silent).unwrap();
    assert!(r.energy.is_finite() && r.max_force < 1e-6, "{r:?}");
    assert!(r.events >= 1);
    assert_eq!(ShapeSummary::of(&t).rho, 0.0, "sides {:?}", ShapeSummary::of(&t).side_histogram);
    assert!(d.four_fold().is_empty());
    assert_invariants(&t, 1e-3);
}

#[test]
fn refused_t1s_leave_the_tissue_untouched() {
    let mut t = honeycomb(&HoneycombSpec::regular(6, 6, 1.5)).unwrap();
    let (ff, _) = t.merge_junction(0, 0.0).unwrap();
    // Every junction touching the 4-fold column is refused.
    let touching: Vec<usize> =
        (0..t.n_junctions()).filter(|&k| t.topology().junctions[k].cols.contains(&ff.column)).collect();
    assert_eq!(touching.len(), 4);
    for k in touching {
        let before = t.cells().to_vec();
        assert!(t.merge_junction(k, 0.0).is_err());
        assert_eq!(t.cells(), &before[..]);
    }
}

#[test]
fn many_t1s_keep_every_invariant() {
    // σ = 0.35 on 144 cells: thousands of T1s (and hundreds in single steps' neighbourhoods).
    let spec = DisorderSpec { time: 40.0, ..DisorderSpec::paper(12, 12, 7) };
    let (t, report) = generate_disorder(&spec, &mut Silent).unwrap();
    assert!(report.t1_count > 2000, "only {} T1s", report.t1_count);
    assert_invariants(&t, 0.02);
    assert!(t.junction_tensions().is_some());
    let rho = ShapeSummary::of(&t).rho;
    assert!(rho > 0.3, "ρ = {rho}");
    // The state file round-trips after T1s, tensions included.
    let file = monolayer::state::StateFile::from_tissue(&t, None);
    let back = file.into_tissue().unwrap();
    assert_eq!(back.cells(), t.cells());
    assert_eq!(back.junction_tensions(), t.junction_tensions());
}

/// A step hook that checks the locally edited topology against a full compile after every step
/// with a topology event, and that the energy and forces agree with the compiled tissue's.
struct Verified {
    inner: TissueDynamics,
    events: u64,
    model: Model,
}

impl StepHook for Verified {
    fn start(&mut self, tissue: &mut Tissue) {
        self.inner.start(tissue)
    }

    fn after_step(&mut self, tissue: &mut Tissue, t: f64, dt: f64) -> Result<u64, monolayer::error::DynamicsError> {
        let n = self.inner.after_step(tissue, t, dt)?;
        if n > 0 {
            self.events += n;
            let topo = tissue.topology();
            if let Err(e) = topo.verify(&tissue.periodic_box(), tissue.columns(), tissue.cells()) {
                panic!("after event {} at t = {t}: {e}", self.events);
            }
            assert_invariants(tissue, f64::INFINITY);
            let mut compiled = tissue.clone();
            compiled.canonicalize();
            assert!(compiled.is_canonical() && !tissue.is_canonical());
            let (a, b) = (self.model.evaluation(tissue), self.model.evaluation(&compiled));
            let scale = a.total.abs().max(1.0);
            assert!((a.total - b.total).abs() < 1e-12 * scale, "energy {} vs compiled {}", a.total, b.total);
            let dg = a.gradient.iter().flatten().zip(b.gradient.iter().flatten()).map(|(x, y)| (x - y).abs());
            assert!(dg.fold(0.0, f64::max) < 1e-10, "forces differ from the compiled tissue's");
            // Line tensions follow their junctions into the compiled order.
            let (ga, gb) = (tissue.junction_tensions().unwrap(), compiled.junction_tensions().unwrap());
            for (j, g) in tissue.topology().junctions.iter().zip(ga) {
                let k = compiled.topology().junctions.iter().position(|x| x.cols == j.cols).unwrap();
                assert_eq!(gb[k], *g);
            }
        }
        Ok(n)
    }

    fn injects_energy(&self) -> bool {
        self.inner.injects_energy()
    }
}

#[test]
fn local_topology_edits_agree_with_a_full_compile_after_every_event() {
    // The disorder protocol's dynamics on 144 cells with thousands of T1s, every event checked
    // (merges and resolutions, cells changing blocks, rings moving to the end of the arrays).
    let mut t = honeycomb(&HoneycombSpec::regular(12, 12, 1.5)).unwrap();
    let noise = LineTensionNoise { sigma: 0.35, tau: 1.0 };
    let mut inner = TissueDynamics::new(Some(T1Settings::default()), Some(noise), 7);
    inner.init(&mut t);
    let model = Model::monolayer(&MonolayerParams { kp: 1.0, kv: 100.0, qa0: 3.8 }, 1.5);
    let mut hook = Verified { inner, events: 0, model };
    let mut dyn_model = Model::new()
        .with(monolayer::terms::LateralTension::default())
        .with(monolayer::terms::VolumeElasticity { kv: 100.0, v0: 1.0 })
        .with(monolayer::terms::LineTension);
    let s = EulerSettings { dt: 1e-3, time: 8.0, guard: StabilityGuard::default() };
    euler(&mut t, &mut dyn_model, &s, &mut hook, &mut Silent).unwrap();
    assert!(hook.events > 600, "only {} events", hook.events);
    eprintln!("{} topology events verified", hook.events);
    // Resolving what is pending, then compiling, gives a tissue equal to its own state file.
    hook.inner.resolve_all(&mut t).unwrap();
    t.topology().verify(&t.periodic_box(), t.columns(), t.cells()).unwrap();
    t.canonicalize();
    let back = monolayer::state::StateFile::from_tissue(&t, None).into_tissue().unwrap();
    assert_eq!(back.junction_tensions(), t.junction_tensions());
    assert_eq!(back.topology().junctions, t.topology().junctions);
}

#[test]
fn refused_merges_change_nothing_and_merges_verify() {
    // The barrier protocol's merge on every junction of a disordered tissue, each on a fresh
    // copy: a refusal leaves the tissue as it was, a merge verifies against a compile.
    let spec = DisorderSpec { time: 5.0, ..DisorderSpec::paper(8, 8, 2) };
    let (mut base, _) = generate_disorder(&spec, &mut Silent).unwrap();
    // One 4-fold column, so that the junctions touching it are refused.
    base.merge_junction(0, 0.0).unwrap();
    let (mut merged, mut refused) = (0, 0);
    for j in 0..base.n_junctions() {
        let mut t = base.clone();
        match t.merge_junction(j, 0.0) {
            Ok((ff, edit)) => {
                merged += 1;
                assert_eq!(edit.removed, vec![j as u32]);
                t.topology().verify(&t.periodic_box(), t.columns(), t.cells()).unwrap();
                let edit = t.resolve_four_fold(&ff, 0.001, &mut || 0.5).unwrap();
                assert_eq!(edit.created, 1);
                assert_eq!(*t.junction_tensions().unwrap().last().unwrap(), 0.5);
                t.topology().verify(&t.periodic_box(), t.columns(), t.cells()).unwrap();
            }
            Err(_) => {
                refused += 1;
                assert_eq!(t.cells(), base.cells());
                assert_eq!(t.columns(), base.columns());
                assert_eq!(t.topology().junctions, base.topology().junctions);
            }
        }
    }
    assert!(merged > 100 && refused >= 4, "{merged} merged, {refused} refused");
}

#[test]
fn disorder_is_deterministic_and_seeded() {
    let spec = DisorderSpec { time: 5.0, ..DisorderSpec::paper(12, 12, 3) };
    let (a, ra) = generate_disorder(&spec, &mut Silent).unwrap();
    let (b, rb) = generate_disorder(&spec, &mut Silent).unwrap();
    assert_eq!(ra, rb);
    assert!(a.columns().iter().flatten().zip(b.columns().iter().flatten()).all(|(x, y)| x.to_bits() == y.to_bits()));
    let (c, _) = generate_disorder(&DisorderSpec { seed: 4, ..spec }, &mut Silent).unwrap();
    assert_ne!(a.columns(), c.columns());
}

#[test]
fn ordered_tissue_has_no_rearrangements() {
    let spec = DisorderSpec { sigma: 0.05, time: 20.0, ..DisorderSpec::paper(12, 12, 5) };
    let (t, report) = generate_disorder(&spec, &mut Silent).unwrap();
    assert_eq!(report.t1_count, 0);
    assert_eq!(ShapeSummary::of(&t).rho, 0.0);
}

#[test]
fn stationary_variance_of_the_line_tensions_is_sigma_squared() {
    // OU alone on a frozen tissue: 432 junctions sampled every τ for 400 τ.
    let mut t = honeycomb(&HoneycombSpec::regular(12, 12, 1.5)).unwrap();
    let sigma = 0.35;
    let mut d = TissueDynamics::new(None, Some(LineTensionNoise { sigma, tau: 1.0 }), 11);
    d.init(&mut t);
    let dt = 1e-3;
    let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0.0);
    for step in 1..=400_000u64 {
        d.after_step(&mut t, step as f64 * dt, dt).unwrap();
        if step % 1000 == 0 {
            for &g in t.junction_tensions().unwrap() {
                sum += g;
                sum2 += g * g;
                n += 1.0;
            }
        }
    }
    let var = sum2 / n - (sum / n).powi(2);
    // ~1.7e5 nearly independent samples: the relative standard error of the variance is ~0.4 %
    // (plus the Euler–Maruyama bias σ²·Δt/2); allow 3 %.
    assert!((var / (sigma * sigma) - 1.0).abs() < 0.03, "variance {var} vs σ² = {}", sigma * sigma);
    assert!((sum / n).abs() < 0.02, "mean {}", sum / n);
}

#[test]
fn rescaling_height_keeps_volumes() {
    let mut t = monolayer::state::honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 2 }).unwrap();
    let before: Vec<f64> = measure_all(&t).iter().map(|g| g.volume).collect();
    rescale_height(&mut t, 2.0).unwrap();
    assert_eq!(t.h0(), 2.0);
    for (g, v) in measure_all(&t).iter().zip(before) {
        assert!((g.volume - v).abs() < 1e-12);
    }
}

/// docs/model.md §4: σ = 0.35 gives ρ ≈ 0.54 on the paper's 1024-cell tissue. Slow: 305 s on the
/// 2-core host, so `cargo test` ignores it; CI runs it on its own beside the later steps
/// (`.ci/run`), and `just rho-check` by hand.
#[test]
#[ignore]
fn rho_of_the_paper_disordered_tissue() {
    let (t, report) = generate_disorder(&DisorderSpec::paper(32, 32, 1), &mut Silent).unwrap();
    eprintln!(
        "1024 cells, σ = 0.35, t = 1000: ρ = {:.4}, {} T1s, sides {:?}",
        report.shape.rho, report.t1_count, report.shape.side_histogram
    );
    assert_invariants(&t, 0.02);
    assert!((report.shape.rho - 0.54).abs() < 0.05, "ρ = {}", report.shape.rho);
}

/// The geometry of a T1 (docs/model.md §3) on distorted junctions: the merged point at the
/// midpoints of the old apical and basal edges, the spare unused, the normal a unit vector into
/// `c0`, tensions following their junctions; at resolution a new junction between `e_u` and
/// `e_v`, `split` long on both layers, perpendicular to the old one, centred on the 4-fold point,
/// with a freshly drawn tension; the side counts 6,6,6,6 → 5,5,6,6 → 5,5,7,7.
#[test]
fn the_t1_event_geometry_on_distorted_junctions() {
    let base = honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0: 1.5, jitter: 0.1, seed: 5 }).unwrap();
    for j in [3, 17, 40, 101] {
        let mut t = base.clone();
        let n = t.n_junctions();
        t.set_junction_tensions(Some((0..n).map(|k| k as f64).collect())).unwrap();
        let jn = t.topology().junctions[j];
        let [u, v] = jn.cols.map(|c| c as usize);
        let (pu, pv, s) = (t.columns()[u], t.columns()[v], jn.shift);
        let mid = [
            0.5 * (pu[0] + pv[0] + s[0]),
            0.5 * (pu[1] + pv[1] + s[1]),
            0.5 * (pu[2] + pv[2] + s[0]),
            0.5 * (pu[3] + pv[3] + s[1]),
        ];
        let old_dir = [pv[2] + s[0] - pu[2], pv[3] + s[1] - pu[3]];
        let sides0: Vec<usize> = t.cells().iter().map(Vec::len).collect();
        let (ff, edit) = t.merge_junction(j, 2.5).unwrap();
        // The merge.
        assert_eq!((ff.column as usize, ff.spare as usize, ff.since, ff.separated), (u, v, 2.5, jn.cells));
        assert_eq!(t.columns()[u], mid, "junction {j}: the merged point is the midpoint on both layers");
        assert_eq!(t.topology().column_degree[u], 4);
        assert!(t.column_cells()[v].is_empty(), "the spare is unused");
        assert_eq!((edit.removed.clone(), edit.created, t.n_junctions()), (vec![j as u32], 0, n - 1));
        let [nx, ny] = ff.normal;
        assert!(((nx * nx + ny * ny) - 1.0).abs() < 1e-15 && (nx * old_dir[0] + ny * old_dir[1]).abs() < 1e-15);
        // c0 runs u → v counter-clockwise, so its inside is to the left: the normal is the old
        // direction turned by +90°.
        let c0 = &base.cells()[ff.separated[0] as usize];
        let k = c0.iter().position(|&c| c as usize == u).unwrap();
        assert_eq!(c0[(k + 1) % c0.len()] as usize, v, "c0 traverses u → v");
        let l = old_dir[0].hypot(old_dir[1]);
        assert!(
            (nx + old_dir[1] / l).abs() < 1e-15 && (ny - old_dir[0] / l).abs() < 1e-15,
            "the normal points into c0"
        );
        let mut g: Vec<f64> = t.junction_tensions().unwrap().to_vec();
        g.sort_by(f64::total_cmp);
        let expected: Vec<f64> = (0..n).filter(|&k| k != j).map(|k| k as f64).collect();
        assert_eq!(g, expected, "tensions follow their junctions; the merged one's is gone");
        let sides =
            |t: &Tissue, cs: [u32; 2]| cs.map(|c| t.cells()[c as usize].len() as i64 - sides0[c as usize] as i64);
        assert_eq!((sides(&t, ff.separated), sides(&t, ff.joined)), ([-1, -1], [0, 0]));
        // The resolution.
        let split = 0.004;
        let edit = t.resolve_four_fold(&ff, split, &mut || 0.77).unwrap();
        assert_eq!((edit.removed.len(), edit.created, t.n_junctions()), (0, 1, n));
        let new = t.topology().junctions[n - 1];
        let mut cells = new.cells;
        cells.sort_unstable();
        let mut joined = ff.joined;
        joined.sort_unstable();
        assert_eq!(cells, joined, "the new junction joins e_u and e_v");
        let mut cols = new.cols.map(|c| c as usize);
        cols.sort_unstable();
        assert_eq!(cols, {
            let mut c = [u, v];
            c.sort_unstable();
            c
        });
        let (a, b) = (t.columns()[new.cols[0] as usize], t.columns()[new.cols[1] as usize]);
        let b = [b[0] + new.shift[0], b[1] + new.shift[1], b[2] + new.shift[0], b[3] + new.shift[1]];
        for layer in [0, 2] {
            let d = [b[layer] - a[layer], b[layer + 1] - a[layer + 1]];
            assert!((d[0].hypot(d[1]) - split).abs() < 1e-12, "layer {layer}: length {}", d[0].hypot(d[1]));
            assert!(
                (d[0] * old_dir[0] + d[1] * old_dir[1]).abs() < 1e-12 * old_dir[0].hypot(old_dir[1]),
                "perpendicular"
            );
            for k in 0..2 {
                let m = 0.5 * (a[layer + k] + b[layer + k]);
                assert!((m - mid[layer + k]).abs() < 1e-12, "centred on the 4-fold point");
            }
        }
        assert_eq!(t.junction_tensions().unwrap()[n - 1], 0.77, "the new junction's tension is drawn fresh");
        assert_eq!((sides(&t, ff.separated), sides(&t, ff.joined)), ([-1, -1], [1, 1]));
        assert_invariants(&t, f64::INFINITY);
    }
}

/// A 4-fold column lives `t4` and no less: resolved by the first step at or after `since + t4`.
/// A cell merged down to three sides refuses further merges, naming it, and changes nothing.
#[test]
fn four_fold_lifetime_and_triangle_refusal() {
    let mut t = honeycomb(&HoneycombSpec::regular(6, 6, 1.5)).unwrap();
    let (ff, _) = t.merge_junction(7, 1.0).unwrap();
    let settings = T1Settings { t4: 0.02, ..T1Settings::default() };
    let mut d = TissueDynamics::new(Some(settings), None, 0);
    d.init(&mut t);
    d.push_four_fold(ff);
    let dt = 1e-3;
    for step in 1..=19 {
        d.after_step(&mut t, 1.0 + step as f64 * dt, dt).unwrap();
        assert_eq!(d.four_fold().len(), 1, "resolved after {step} steps, before t4");
    }
    assert_eq!(d.after_step(&mut t, 1.02, dt).unwrap(), 1);
    assert!(d.four_fold().is_empty(), "not resolved at since + t4");
    // Cell 0 merged and resolved three times loses three sides.
    let mut t = honeycomb(&HoneycombSpec::regular(6, 6, 1.5)).unwrap();
    for _ in 0..3 {
        let j = (0..t.n_junctions())
            .find(|&j| {
                let jn = t.topology().junctions[j];
                jn.cells[0] == 0 && jn.cols.iter().all(|&c| t.topology().column_degree[c as usize] == 3)
            })
            .unwrap();
        let (ff, _) = t.merge_junction(j, 0.0).unwrap();
        t.resolve_four_fold(&ff, 0.001, &mut || 0.0).unwrap();
    }
    assert_eq!(t.cells()[0].len(), 3);
    let before = (t.cells().to_vec(), t.columns().to_vec());
    let j = (0..t.n_junctions()).find(|&j| t.topology().junctions[j].cells.contains(&0)).unwrap();
    let err = t.merge_junction(j, 0.0).unwrap_err();
    assert_eq!(err, monolayer::state::T1Refusal::Triangle { junction: j, cell: 0 }, "{err}");
    assert_eq!((t.cells().to_vec(), t.columns().to_vec()), before);
}

/// The line tensions' correlation time is τ: on a frozen tissue the autocorrelation of γ at lags
/// τ/2, τ and 2τ is e^{-1/2}, e^{-1}, e^{-2} (Euler–Maruyama: (1 − Δt/τ)^{lag/Δt}). 432 junctions
/// over 200 τ: about 4·10⁴ nearly independent pairs per lag, a standard error of 0.005; allowed
/// 0.025. τ = 0.5 is not the default, so a τ ignored or taken as 1 fails.
#[test]
fn line_tensions_decorrelate_in_tau() {
    let mut t = honeycomb(&HoneycombSpec::regular(12, 12, 1.5)).unwrap();
    let (sigma, tau, dt) = (0.35, 0.5, 1e-3);
    let mut d = TissueDynamics::new(None, Some(LineTensionNoise { sigma, tau }), 13);
    d.init(&mut t);
    let every = 50; // a sample every τ/10
    let mut samples: Vec<Vec<f64>> = Vec::new();
    for step in 1..=(200.0 * tau / dt) as u64 {
        d.after_step(&mut t, step as f64 * dt, dt).unwrap();
        if step % every == 0 {
            samples.push(t.junction_tensions().unwrap().to_vec());
        }
    }
    let corr = |lag: usize| {
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..samples.len() - lag {
            for (a, b) in samples[k].iter().zip(&samples[k + lag]) {
                num += a * b;
                den += a * a;
            }
        }
        num / den
    };
    for (lag, over_tau) in [(5, 0.5), (10, 1.0), (20, 2.0)] {
        let expected = (1.0 - dt / tau).powf(over_tau * tau / dt);
        let r = corr(lag);
        assert!((r - expected).abs() < 0.025, "lag {over_tau} τ: correlation {r:.4}, expected {expected:.4}");
    }
}

/// The tension of the junction a T1 creates is a fresh draw from N(0, σ²): over 3000 seeds its
/// mean and variance match, and it is uncorrelated with the tension of the junction that merged.
#[test]
fn t1_created_tensions_are_fresh_draws() {
    let sigma = 0.35;
    let base = honeycomb(&HoneycombSpec::regular(6, 6, 1.5)).unwrap();
    let (mut created, mut merged) = (Vec::new(), Vec::new());
    for seed in 0..3000u64 {
        let mut t = base.clone();
        let n = t.n_junctions();
        let j = (seed as usize * 7) % n;
        let mut d = TissueDynamics::new(Some(T1Settings::default()), Some(LineTensionNoise { sigma, tau: 1.0 }), seed);
        d.init(&mut t); // γ(0) ~ N(0, σ²) on every junction
        merged.push(t.junction_tensions().unwrap()[j]);
        let (ff, _) = t.merge_junction(j, 0.0).unwrap();
        d.init(&mut t);
        d.push_four_fold(ff);
        d.resolve_all(&mut t).unwrap();
        created.push(*t.junction_tensions().unwrap().last().unwrap());
    }
    let m = created.len() as f64;
    let mean = created.iter().sum::<f64>() / m;
    let var = created.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / m;
    let cov = created.iter().zip(&merged).map(|(a, b)| a * b).sum::<f64>() / m;
    // Standard errors: mean σ/√m = 0.0064, variance σ²·√(2/m) = 0.0031, covariance σ²/√m = 0.0022.
    assert!(mean.abs() < 0.026, "mean {mean}");
    assert!((var - sigma * sigma).abs() < 0.0125, "variance {var} vs σ² = {}", sigma * sigma);
    assert!(cov.abs() < 0.009, "covariance with the merged tension {cov}");
}

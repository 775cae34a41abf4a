//! T1 transitions, disorder generation and the invariants that must survive thousands of T1s.

mod common;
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

/// docs/model.md §4: σ = 0.35 gives ρ ≈ 0.54 on the paper's 1024-cell tissue. Slow (`just rho-check`).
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

//! Mechanics protocols (docs/model.md §5): exact results for the regular hexagonal lattice.

use monolayer::analysis::fit::HarmonicFit;
use monolayer::dynamics::Constraint;
use monolayer::protocols::mechanics::{pure_shear, t1_barriers};
use monolayer::scene::Integrator;
use monolayer::state::{honeycomb, HoneycombSpec};
use monolayer::terms::{ApeParams, Model, MonolayerParams};
use monolayer::units::l0;

fn strains() -> Vec<f64> {
    (0..13).map(|k| 0.97 + 0.005 * k as f64).collect()
}

/// The regular hexagonal 2D APE lattice at fixed area, sheared by `x → ξx, y → y/ξ` with the
/// internal (sublattice) relaxation: every vertex keeps 120° angles (the Fermat point of its three
/// neighbours), and the three neighbours of a vertex form a triangle whose sides are lattice
/// vectors `F d_k`, `|d_k| = √3 l`, at 120°, of invariant area `3√3 l²/4`. The Fermat sum
/// `S² = ½ Σ|F d_k|² + 2√3 Δ = (9/4) l² (ξ² + ξ⁻²) + (9/2) l²` gives `S = (3/2) l (ξ + 1/ξ)`, so
/// each cell's perimeter is `p(ξ) = 3 l (ξ + 1/ξ)` and its area is unchanged:
/// `Δw(ξ) = N k_p [(p(ξ) − p0')² − (6l − p0')²]`, `G = w''(1) = 2 N k_p (6l − p0') · 6l`
/// (for `p0' < 6l`, the rigid regime).
#[test]
fn regular_hexagonal_ape_lattice_has_the_analytic_shear_modulus() {
    let h0 = 1.5;
    for qa0 in [3.0, 3.5] {
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0 };
        let ape = ApeParams::matched(&p, h0);
        let t = honeycomb(&HoneycombSpec { nx: 12, ny: 12, h0, jitter: 0.0, seed: 0 }).unwrap();
        let n = t.n_cells() as f64;
        let mut model = Model::ape_2d(&ape);
        let how = Integrator::Fire { ftol: 1e-11, max_steps: 1_000_000, allow_unconverged: false };
        let r = pure_shear(&t, &mut model, &strains(), &how, Constraint::Prismatic).unwrap();
        // The hexagon's edge and the matched target written out (l = √(2/(3√3 h0)) for unit
        // volume, p0' = q_a0/√h0 − h0/(4 k_p), paper Eq. 3), not taken from `units::l0` and
        // `ApeParams::matched`, so that a wrong one there shows.
        let l = (2.0 / (3.0 * 3f64.sqrt() * h0)).sqrt();
        assert!((l - l0(h0)).abs() < 1e-15);
        let p0 = qa0 / h0.sqrt() - h0 / (4.0 * p.kp);
        let exact = |xi: f64| {
            let pxi = 3.0 * l * (xi + 1.0 / xi);
            n * p.kp * ((pxi - p0).powi(2) - (6.0 * l - p0).powi(2))
        };
        for pt in &r.points {
            let e = exact(pt.xi);
            assert!((pt.dw - e).abs() <= 1e-6 * e.abs() + 1e-9, "q0 {qa0}, ξ {}: Δw {} vs exact {e}", pt.xi, pt.dw);
            assert!(pt.relaxation.max_force <= 1e-11 && pt.relaxation.collapsed == 0, "{:?}", pt.relaxation);
        }
        // The protocol's fit of its measurements equals the same fit of the exact curve to 1e-6.
        let exact_fit = HarmonicFit::fit(&strains().iter().map(|&x| (x, exact(x))).collect::<Vec<_>>()).unwrap();
        assert!((r.fit.g - exact_fit.g).abs() <= 1e-6 * exact_fit.g, "q0 {qa0}: G {} vs {}", r.fit.g, exact_fit.g);
        // Δw depends on ξ + 1/ξ, symmetric in ln ξ, not in ξ: the fit's ξ0 is off 1 by the cubic
        // term, identically for the exact curve.
        assert!((r.fit.xi0 - exact_fit.xi0).abs() < 1e-6, "ξ0 {} vs {}", r.fit.xi0, exact_fit.xi0);
        // ... and the curvature w''(1) itself, measured with strains of ±10⁻³: the quadratic
        // fit's bias from the quartic term of Δw is then ~(10⁻³)², far below the 1e-5 asked.
        // (Over ±3 % that bias is 2e-3: a property of the fit, shared by the exact curve.)
        let g = 2.0 * n * p.kp * (6.0 * l - p0) * 6.0 * l;
        let small: Vec<f64> = (-2..=2).map(|k| 1.0 + 5e-4 * k as f64).collect();
        let r_small = pure_shear(&t, &mut model, &small, &how, Constraint::Prismatic).unwrap();
        assert!((r_small.fit.g - g).abs() <= 1e-5 * g, "q0 {qa0}: G {} vs analytic {g}", r_small.fit.g);
        // The area term does not act: pure shear keeps every cell's area.
        let area = r.term_index(monolayer::terms::Component::Area).unwrap();
        assert!(r.term_fits[area].g.abs() < 1e-6 * g, "{:?}", r.term_fits[area]);
    }
}

/// The regular 6 × 6 honeycomb (h0 = 1.5, q_a0 = 3) and the T1 barriers of `count` of its
/// junctions (seed 1), relaxed by FIRE to `ftol` within 10⁶ steps.
fn honeycomb_barriers(count: usize, ftol: f64) -> (monolayer::Tissue, monolayer::protocols::mechanics::BarrierResult) {
    let h0 = 1.5;
    let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.0 };
    let t = honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0, jitter: 0.0, seed: 0 }).unwrap();
    let mut model = Model::monolayer(&p, h0);
    let how = Integrator::Fire { ftol, max_steps: 1_000_000, allow_unconverged: false };
    let r = t1_barriers(&t, &mut model, count, 1, &how, Constraint::Free).unwrap();
    (t, r)
}

/// In a regular honeycomb (3D model, prisms), junctions related by a lattice translation have the
/// same T1 barrier: the protocol is exact to round-off under the tissue's symmetries (36 of the
/// 108 junctions of a 6 × 6 tissue; the three orientations differ slightly, as the rectangular
/// periodic box is not symmetric under 120° rotations).
#[test]
fn t1_barriers_of_equivalent_junctions_in_a_regular_honeycomb_agree() {
    let (t, r) = honeycomb_barriers(36, 1e-10);
    // Group junctions by orientation (angle of the apical edge modulo π).
    let cols = t.columns();
    let mut groups: std::collections::BTreeMap<i64, Vec<f64>> = Default::default();
    for jb in &r.junctions {
        let j = &t.topology().junctions[jb.junction];
        assert!(jb.refused.is_none(), "{:?}", jb.refused);
        assert!(jb.dw4 > 0.0, "δw {}", jb.dw4);
        let (a, b) = (cols[j.cols[0] as usize], cols[j.cols[1] as usize]);
        let ang = (b[1] + j.shift[1] - a[1]).atan2(b[0] + j.shift[0] - a[0]).rem_euclid(std::f64::consts::PI);
        groups.entry((ang * 1000.0).round() as i64 % 3142).or_default().push(jb.dw4);
    }
    assert_eq!(groups.len(), 3, "{:?}", groups.keys());
    assert!(groups.values().all(|v| v.len() >= 2), "every orientation sampled twice: {groups:?}");
    let means: Vec<f64> = groups.values().map(|v| v.iter().sum::<f64>() / v.len() as f64).collect();
    for v in groups.values() {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
        assert!(hi - lo <= 1e-8 * hi, "translation-equivalent junctions: {lo} .. {hi}");
    }
    println!("mean δw per orientation: {means:?}");
}

/// FIRE holds an edge as it closes, not after a stalled run: after the T1 is completed the other
/// way in a regular honeycomb (q_a0 = 3), an edge closes during each relaxation, and each ends in
/// a few thousand steps with it held, well inside its budget of 10⁶ (measured: 2.4–3.8·10³
/// steps; the code before the watch ran 10⁶ steps on two of these four).
#[test]
fn fire_holds_closing_edges_while_it_runs() {
    let (_, r) = honeycomb_barriers(4, 1e-6);
    for j in &r.junctions {
        assert!(j.after.tied >= 1, "junction {}: a closing edge is held: {:?}", j.junction, j.after);
        assert!(
            j.after.steps < 20_000 && j.four_fold.steps < 20_000,
            "junction {}: {:?} {:?}",
            j.junction,
            j.four_fold,
            j.after
        );
        assert!(
            j.after.max_force <= 1e-6 && j.new_length > 0.05,
            "junction {}: {:?}, l' {}",
            j.junction,
            j.after,
            j.new_length
        );
    }
}

/// A fixed-topology relaxation that ends short of its tolerance says so as a termination, not
/// an error: `relax_fixed_to_end` reports `NotConverged` with the last round's steps and force;
/// `relax_fixed` turns that into the `NotConverged` error (the CLI's exit status 3) unless the
/// integrator allows an unconverged end, when it returns the same state and report.
#[test]
fn an_unconverged_fixed_relaxation_is_a_termination_and_an_error_only_when_not_allowed() {
    use monolayer::dynamics::{relax_fixed, relax_fixed_to_end, FixedTermination};
    use monolayer::error::DynamicsError;
    let start = honeycomb(&HoneycombSpec { nx: 6, ny: 6, h0: 1.5, jitter: 0.05, seed: 4 }).unwrap();
    let mut model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.6 }, 1.5);
    let strict = Integrator::Fire { ftol: 1e-9, max_steps: 20, allow_unconverged: false };
    let lenient = Integrator::Fire { ftol: 1e-9, max_steps: 20, allow_unconverged: true };
    let mut t = start.clone();
    let (r, end) = relax_fixed_to_end(&mut t, &mut model, &strict, Constraint::Free).unwrap();
    let FixedTermination::NotConverged { steps, max_force, ftol } = end else { panic!("{end:?}") };
    assert!(steps <= 20 && max_force > 1e-9 && ftol == 1e-9 && r.max_force == max_force, "{end:?} {r:?}");
    let e = relax_fixed(&mut start.clone(), &mut model, &strict, Constraint::Free).unwrap_err();
    assert!(matches!(e.downcast_ref::<DynamicsError>(), Some(DynamicsError::NotConverged { .. })), "{e:#}");
    let mut u = start.clone();
    assert_eq!(relax_fixed(&mut u, &mut model, &lenient, Constraint::Free).unwrap(), r);
    assert_eq!(u.columns(), t.columns(), "the same state either way");
    let mut c = start;
    let converged = Integrator::Fire { ftol: 1e-6, max_steps: 100_000, allow_unconverged: false };
    let (r, end) = relax_fixed_to_end(&mut c, &mut model, &converged, Constraint::Free).unwrap();
    assert!(end == FixedTermination::Converged && end.error().is_none() && r.max_force <= 1e-6, "{end:?}");
}

/// The harmonic fit solves the normal equations of `[1, x, x²]` (every stored shear result was
/// computed so); with the design matrices' condition numbers capped, that loses about κ² ε. On
/// every shear result of the claims' committed evidence (total and per term), an SVD
/// least-squares solve (nalgebra) gives the same G and ξ0: G to 1e-13 of the scale `max|Δw|/s²`
/// of its data, ξ0 to 1e-11 of the strain range (measured on the 270 fits: 1.4e-15 and 1.1e-13).
#[test]
fn the_fit_agrees_with_an_svd_least_squares_solve_on_every_committed_shear() {
    use monolayer::cache::RunCache;
    use monolayer::scene::Measurement;
    let cache = RunCache::new(concat!(env!("CARGO_MANIFEST_DIR"), "/golden/claims-quick"));
    let (mut fits, mut worst_g, mut worst_xi0) = (0, 0.0f64, 0.0f64);
    for entry in std::fs::read_dir(cache.root().join("runs")).unwrap() {
        let path = entry.unwrap().path();
        let key = path.file_stem().unwrap().to_str().unwrap();
        let (_, r) = cache.get_by_key(key).unwrap();
        let Some(Measurement::PureShear(sh)) = &r.measurement else { continue };
        let xi: Vec<f64> = sh.points.iter().map(|p| p.xi).collect();
        let s = xi.iter().map(|x| (x - 1.0).abs()).fold(0.0, f64::max);
        let design = nalgebra::DMatrix::from_fn(xi.len(), 3, |i, j| ((xi[i] - 1.0) / s).powi(j as i32));
        let svd = design.svd(true, true);
        let series = std::iter::once((sh.fit, sh.points.iter().map(|p| p.dw).collect::<Vec<_>>())).chain(
            sh.term_fits.iter().enumerate().map(|(k, f)| (*f, sh.points.iter().map(|p| p.dw_terms[k]).collect())),
        );
        for (fit, dw) in series {
            let c = svd.solve(&nalgebra::DVector::from_vec(dw.clone()), 0.0).unwrap();
            let scale = dw.iter().map(|y| y.abs()).fold(0.0, f64::max) / (s * s);
            if scale == 0.0 {
                continue;
            }
            let g = 2.0 * c[2] / (s * s);
            worst_g = worst_g.max((g - fit.g).abs() / scale);
            let xi0 = 1.0 - s * c[1] / (2.0 * c[2]);
            worst_xi0 = worst_xi0.max((xi0 - fit.xi0).abs() / s);
            fits += 1;
        }
    }
    assert!(fits > 100, "the evidence holds shear results: {fits}");
    assert!(worst_g < 1e-13 && worst_xi0 < 1e-11, "G {worst_g:e}, ξ0 {worst_xi0:e}");
}

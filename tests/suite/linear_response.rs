//! The linear-response shear modulus and the zero modes (`monolayer::analysis::linear_response`):
//! exact on the hexagonal lattice, equal to the pure-shear protocol's fit on disordered solids,
//! a Hessian that is symmetric and whose products are differences of the gradient, zero-mode
//! counts that the dense spectrum confirms, the Maxwell count of a floppy 2D state, held edges
//! found as the relaxation left them, and the Newton polish.

use monolayer::analysis::hessian::{held_edges, hessian, HessianSettings, Motions};
use monolayer::analysis::linear_response::{
    eigenvalues_below, linear_response, median_diagonal, LinearResponse, LinearResponseSettings, Solve,
};
use monolayer::dynamics::Integrator;
use monolayer::dynamics::{relax_fixed, Constraint, FixedRelaxation};
use monolayer::protocols::linear_response::{newton_polish, NEWTON_FTOL};
use monolayer::protocols::mechanics::pure_shear;
use monolayer::protocols::{generate_disorder, DisorderSpec};
use monolayer::state::{honeycomb, HoneycombSpec, Tissue};
use monolayer::terms::{ApeParams, Model, MonolayerParams};

/// The regular hexagonal 2D APE lattice (12 × 12, h0 = 1.5): G = w''(1) = 2 N k_p (6l − p0')·6l
/// with l the hexagon's edge and p0' = q_a0/√h0 − h0/(4 k_p) written out here (the derivation is
/// in `mechanics::regular_hexagonal_ape_lattice_has_the_analytic_shear_modulus`): the linear
/// response equals it to 10⁻⁸, relative (measured: 7·10⁻¹¹ and 3·10⁻¹¹), with the two
/// translations as its only zero modes.
#[test]
fn the_linear_response_of_the_hexagonal_ape_lattice_is_analytic() {
    let h0: f64 = 1.5;
    for qa0 in [3.0, 3.5] {
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0 };
        let t = honeycomb(&HoneycombSpec { nx: 12, ny: 12, h0, jitter: 0.0, seed: 0 }).unwrap();
        let n = t.n_cells() as f64;
        let mut model = Model::ape_2d(&ApeParams::matched(&p, h0));
        let r =
            linear_response(&t, &mut model, &[], Constraint::Prismatic, &LinearResponseSettings::default()).unwrap();
        let l = (2.0 / (3.0 * 3f64.sqrt() * h0)).sqrt();
        let p0 = qa0 / h0.sqrt() - h0 / (4.0 * p.kp);
        let g = 2.0 * n * p.kp * (6.0 * l - p0) * 6.0 * l;
        assert!((r.g - g).abs() <= 1e-8 * g, "q_a0 {qa0}: G {} vs analytic {g} ({:e})", r.g, (r.g - g) / g);
        let z = r.zero_modes.as_ref().unwrap();
        assert_eq!((z.zero, z.negative, z.floppy()), (2, 0, 0), "{z:?}");
        assert_eq!(r.solve, Solve::Cholesky);
        assert!(r.nonaffine > 0.3 * r.affine, "the sublattices relax: {r:?}");
        assert_eq!(r.dof, 2 * t.n_columns(), "the 2D model moves the apical points only");
    }
}

/// An 8 × 8 disordered tissue (σ = 0.3, t = 50), the test states' start.
fn tissue() -> &'static Tissue {
    static T: std::sync::OnceLock<Tissue> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        let spec = DisorderSpec { sigma: 0.3, time: 50.0, ..DisorderSpec::paper(8, 8, 1) };
        generate_disorder(&spec, &mut monolayer::dynamics::Silent).unwrap().0
    })
}

/// The 2D APE model's tissue is prismatic; the 3D model's free.
fn constraint(ape: bool) -> Constraint {
    Constraint::of_ape_2d(ape)
}

fn model(ape: bool, qa0: f64) -> Model {
    let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0 };
    if ape {
        Model::ape_2d(&ApeParams::matched(&p, 1.5))
    } else {
        Model::monolayer(&p, 1.5)
    }
}

/// FIRE to `ftol`, closing edges held, as the mechanics protocols relax.
fn fire(ftol: f64) -> Integrator {
    Integrator::Fire { ftol, max_steps: 2_000_000, allow_unconverged: false }
}

/// The test tissue relaxed at fixed topology (3D or 2D) at q_a0, with what the relaxation did.
fn relaxed(ape: bool, qa0: f64, ftol: f64) -> (Tissue, Model, FixedRelaxation) {
    let mut t = tissue().clone();
    if ape {
        t.make_prismatic();
    }
    let mut m = model(ape, qa0);
    let r = relax_fixed(&mut t, &mut m, &fire(ftol), constraint(ape)).unwrap();
    (t, m, r)
}

fn response(t: &Tissue, m: &mut Model, ape: bool) -> LinearResponse {
    linear_response(t, m, &held_edges(t, constraint(ape)), constraint(ape), &LinearResponseSettings::default()).unwrap()
}

/// The held edges found on the relaxed state hold what the relaxation holds: the same number of
/// independent constraints, and every edge the relaxation held keeps its offset under every
/// motion the found ones admit (a dependent tie, such as the mid-height crossing of a junction
/// held on both sides, is implied rather than listed).
#[test]
fn held_edges_are_found_as_the_relaxation_left_them() {
    use monolayer::dynamics::relax_fixed_holding;
    use rand::{Rng, SeedableRng};
    for (ape, qa0) in [(false, 3.6), (false, 3.95), (true, 3.6)] {
        let mut t = tissue().clone();
        if ape {
            t.make_prismatic();
        }
        let mut m = model(ape, qa0);
        let (r, _, ties) = relax_fixed_holding(&mut t, &mut m, &fire(1e-10), constraint(ape)).unwrap();
        assert!(r.tied > 0 && ties.len() == r.tied, "ape {ape}, q_a0 {qa0}: the test wants held edges: {r:?}");
        let found = held_edges(&t, constraint(ape));
        let (a, b) =
            (Motions::new(&t, &found, constraint(ape)).held(), Motions::new(&t, &ties, constraint(ape)).held());
        assert_eq!((a.constraints, a.collapsed), (b.constraints, b.collapsed), "ape {ape}, q_a0 {qa0}");
        let motions = Motions::new(&t, &found, constraint(ape));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let z: Vec<f64> = (0..motions.dof()).map(|_| rng.random_range(-1.0..1.0)).collect();
        let d = motions.expand(&z);
        for tie in &ties {
            let (p, q) = (d[tie.cols[0] as usize], d[tie.cols[1] as usize]);
            let (wa, wb) = tie.layer.weights();
            for axis in 0..2 {
                let moved = wa * (q[axis] - p[axis]) + wb * (q[axis + 2] - p[axis + 2]);
                assert!(moved.abs() < 1e-12, "ape {ape}, q_a0 {qa0}: {tie:?} opens by {moved}");
            }
        }
    }
}

/// The reduced Hessian is symmetric to its differences' error, annihilates the translations, and
/// its product with a random vector of the motions equals the central difference of the reduced
/// gradient along it (an independent step, 10⁻⁶), on a 3D state with held edges and a 2D one.
#[test]
fn the_hessian_is_symmetric_and_its_products_are_gradient_differences() {
    use rand::{Rng, SeedableRng};
    for (ape, qa0) in [(false, 3.95), (true, 3.6)] {
        let (t, mut m, _) = relaxed(ape, qa0, 1e-10);
        let motions = Motions::new(&t, &held_edges(&t, constraint(ape)), constraint(ape));
        let k = hessian(&t, &mut m, &motions, &HessianSettings::default());
        assert!(k.asymmetry < 1e-8, "ape {ape}: asymmetry {:e}", k.asymmetry);
        let r = response(&t, &mut m, ape);
        assert!(r.translation_residual < 1e-9, "ape {ape}: {:e}", r.translation_residual);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..3 {
            let v: Vec<f64> = (0..motions.dof()).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut kv = vec![0.0; v.len()];
            for (j, vj) in v.iter().enumerate() {
                for (&i, &x) in k.matrix.row_idx_of_col_raw(j).iter().zip(k.matrix.val_of_col(j)) {
                    kv[i] += x * vj;
                }
            }
            let eps = 1e-6;
            let mut at = |s: f64| {
                let mut u = t.clone();
                for (c, d) in u.columns_mut().iter_mut().zip(motions.expand(&v)) {
                    for a in 0..4 {
                        c[a] += s * d[a];
                    }
                }
                motions.reduce(&m.evaluation(&u).gradient)
            };
            let (plus, minus) = (at(eps), at(-eps));
            let scale = kv.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for i in 0..v.len() {
                let fd = (plus[i] - minus[i]) / (2.0 * eps);
                assert!((fd - kv[i]).abs() <= 1e-5 * scale, "ape {ape}, row {i}: K v {} vs difference {fd}", kv[i]);
            }
        }
    }
}

/// On disordered solids (3D at q_a0 = 3.6, 2D at 3.6) the linear response equals the pure-shear
/// protocol's fit over ±0.3 % within the fit's standard error; the fit's strain-amplitude bias
/// (the quartic part of Δw(ξ)) grows with the amplitude and stays below 1 % at the paper's ±3 %
/// (measured: 5·10⁻⁴, 1·10⁻⁴, 4·10⁻³ in 3D; 5·10⁻⁵, 6·10⁻⁴, 5·10⁻³ in 2D).
#[test]
fn the_linear_response_equals_the_shear_fit_on_disordered_solids() {
    for ape in [false, true] {
        let (t, mut m, _) = relaxed(ape, 3.6, 1e-10);
        let r = response(&t, &mut m, ape);
        assert_eq!(r.solve, Solve::Cholesky);
        let mut bias = Vec::new();
        for amp in [0.003, 0.01, 0.03] {
            let strains: Vec<f64> = (-2..=2).map(|k| 1.0 + amp * k as f64 / 2.0).collect();
            let sh = pure_shear(&t, &mut m, &strains, &fire(1e-10), constraint(ape)).unwrap();
            if amp == 0.003 {
                assert!(
                    (sh.fit.g - r.g).abs() <= sh.fit.se_g,
                    "ape {ape}: fit {} ± {} vs LR {}",
                    sh.fit.g,
                    sh.fit.se_g,
                    r.g
                );
            }
            bias.push((sh.fit.g - r.g) / r.g);
        }
        println!("ape {ape}: LR G {}, fit bias at ±0.3, 1, 3 %: {bias:?}", r.g);
        assert!(bias[2].abs() < 1e-2 && bias[2].abs() > bias[0].abs(), "ape {ape}: {bias:?}");
    }
}

/// The dense spectrum (faer's symmetric eigenvalues of the same K) confirms the inertia counts
/// of a solid and a floppy state, and its pseudo-inverse gives the same G.
#[test]
fn zero_modes_and_the_modulus_agree_with_the_dense_spectrum() {
    for (ape, qa0) in [(false, 3.95), (true, 3.6), (true, 4.2)] {
        let (t, mut m, _) = relaxed(ape, qa0, 1e-10);
        let ties = held_edges(&t, constraint(ape));
        let motions = Motions::new(&t, &ties, constraint(ape));
        let k = hessian(&t, &mut m, &motions, &HessianSettings::default());
        let n = k.matrix.nrows();
        let mut d = faer::Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for (&i, &x) in k.matrix.row_idx_of_col_raw(j).iter().zip(k.matrix.val_of_col(j)) {
                d[(i, j)] = x;
            }
        }
        let eig = d.self_adjoint_eigen(faer::Side::Lower).unwrap();
        let (values, vectors) = (eig.S().column_vector(), eig.U());
        let scale = median_diagonal(&k.matrix);
        for rel in [1e-5, 1e-7, 1e-9] {
            let thr = rel * scale;
            let dense = (0..n).filter(|&i| values[i].abs() < thr).count();
            let inertia = eigenvalues_below(&k.matrix, thr) - eigenvalues_below(&k.matrix, -thr);
            assert_eq!(dense, inertia, "ape {ape}, q_a0 {qa0}, threshold {rel:e}");
        }
        let r = response(&t, &mut m, ape);
        let shear = monolayer::analysis::hessian::shear_derivatives(&t, &mut m, &motions, 1e-3);
        let thr = 1e-7 * scale;
        let nonaffine: f64 = (0..n)
            .filter(|&i| values[i] > thr)
            .map(|i| {
                let c: f64 = (0..n).map(|row| vectors[(row, i)] * shear.mixed[row]).sum();
                c * c / values[i]
            })
            .sum();
        let g = shear.affine - nonaffine;
        assert!((r.g - g).abs() <= 1e-7 * shear.affine, "ape {ape}, q_a0 {qa0}: G {} vs dense {g}", r.g);
    }
}

/// A floppy 2D state (q_a0 = 4.2, s0 = 4.15) has the Maxwell count of zero modes: every cell at
/// its target perimeter and area makes 2N constraints, one of them redundant (the areas sum to
/// the box's), so K has `dof − 2N + 1` zero modes, and G vanishes; the solid 2D and 3D states
/// at 3.6 have none but the translations.
#[test]
fn a_floppy_2d_state_has_its_maxwell_count_of_zero_modes_and_a_solid_one_none() {
    let (t, mut m, _) = relaxed(true, 4.2, 1e-10);
    let r = response(&t, &mut m, true);
    let z = r.zero_modes.as_ref().unwrap();
    assert_eq!(z.zero, r.dof - 2 * t.n_cells() + 1, "{z:?}, dof {}", r.dof);
    assert!(matches!(r.solve, Solve::Regularised { .. }) && r.g.abs() < 1e-6 * r.affine, "{r:?}");
    for ape in [true, false] {
        let (t, mut m, _) = relaxed(ape, 3.6, 1e-10);
        let z = response(&t, &mut m, ape).zero_modes.unwrap();
        assert_eq!((z.zero, z.floppy(), z.negative), (2, 0, 0), "ape {ape}: {z:?}");
    }
}

/// From FIRE's 10⁻⁶ the Newton polish reaches its tolerance in a few steps, and G at the polished
/// state equals G at the state FIRE left to 10⁻⁶ relative (the response's error from a residual
/// force is second order).
#[test]
fn the_newton_polish_reaches_the_minimum_and_leaves_g_alone() {
    for (ape, qa0) in [(false, 3.95), (true, 3.85)] {
        let (mut t, mut m, _) = relaxed(ape, qa0, 1e-6);
        let ties = held_edges(&t, constraint(ape));
        let before = response(&t, &mut m, ape);
        let polish = newton_polish(&mut t, &mut m, &ties, constraint(ape));
        assert!(polish.max_force <= NEWTON_FTOL && polish.iterations <= 10, "ape {ape}: {polish:?}");
        let after = response(&t, &mut m, ape);
        assert!((after.g - before.g).abs() <= 1e-6 * after.g, "ape {ape}: {} vs {}", before.g, after.g);
        assert_eq!(held_edges(&t, constraint(ape)), ties, "the polish keeps the held edges");
    }
}

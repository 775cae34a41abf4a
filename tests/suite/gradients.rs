//! Every energy term's analytic gradient against central finite differences.

use crate::common;
use common::{gradient_error, jittered};
use monolayer::terms::*;
use monolayer::Tissue;

/// Perturbed honeycombs, mildly and strongly distorted, at two heights.
fn tissues() -> Vec<(&'static str, Tissue)> {
    vec![
        ("mild h0=1.5", jittered(4, 4, 1.5, 0.05, 1)),
        ("strong h0=1.5", jittered(4, 4, 1.5, 0.12, 2)),
        ("strong h0=1", jittered(3, 4, 1.0, 0.14, 3)),
        ("strong h0=2", jittered(4, 6, 2.0, 0.1, 4)),
    ]
}

const TOL: f64 = 1e-6;

fn check(term: impl EnergyTerm + Clone + 'static) {
    for (name, t) in tissues() {
        let err = gradient_error(term.clone(), &t, 1e-6);
        assert!(err <= TOL, "{}: {name}: relative gradient error {err:.3e} > {TOL:.0e}", term.components()[0].name());
    }
}

#[test]
fn lateral_tension_gradient() {
    check(LateralTension { tension: 1.3 });
}

#[test]
fn apical_perimeter_gradient() {
    check(ApicalPerimeterElasticity { kp: 10.0, p0: 2.0 });
    check(ApicalPerimeterElasticity { kp: 0.01, p0: 4.0 });
}

#[test]
fn basal_perimeter_gradient() {
    check(BasalPerimeterElasticity { kpb: 10.0, p0: 2.0 });
    check(BasalPerimeterElasticity { kpb: 0.01, p0: 4.0 });
}

#[test]
fn volume_gradient() {
    check(VolumeElasticity { kv: 100.0, v0: 1.0 });
}

#[test]
fn apical_area_gradient() {
    check(ApicalAreaElasticity { ka: 225.0, a0: 0.6 });
}

#[test]
fn line_tension_gradient() {
    for (name, mut t) in tissues() {
        let gamma: Vec<f64> = (0..t.n_junctions()).map(|k| 0.35 * ((k as f64) * 0.7).sin()).collect();
        t.set_junction_tensions(Some(gamma)).unwrap();
        let err = gradient_error(LineTension, &t, 1e-6);
        assert!(err <= TOL, "line tension: {name}: relative gradient error {err:.3e}");
    }
}

#[test]
fn small_angle_gradient_on_sharp_corners() {
    // A threshold far above every corner angle makes every corner active, so the smooth branch
    // of the term is checked everywhere (the Heaviside step itself has no gradient).
    for (name, t) in tissues() {
        let err = gradient_error(SmallAngleRepulsion::new(1.0, 3.0, 0.01), &t, 1e-6);
        assert!(err <= TOL, "small angle: {name}: relative gradient error {err:.3e}");
    }
}

/// An apical edge shrunk to 10⁻⁴ (its basal partner untouched): the angle force at its far end
/// grows as `1/ℓ` without the `min_edge` cutoff and stays below `k_α / min_edge` with it.
#[test]
fn small_angle_force_stays_bounded_at_a_vanishing_apical_edge() {
    let mut t = jittered(4, 4, 1.5, 0.0, 0);
    let ring = t.cells()[0].clone();
    let (a, b) = (ring[0] as usize, ring[1] as usize);
    let pa = t.columns()[a];
    let shift = {
        // Move column b's apical point to 10⁻⁴ from column a's, turned 50° off the edge so the
        // corners at the 3-fold vertex no longer balance (same periodic image).
        let pb = t.columns()[b];
        let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
        let l = (dx * dx + dy * dy).sqrt();
        let (c, s) = (50f64.to_radians().cos(), 50f64.to_radians().sin());
        let (ux, uy) = ((c * dx - s * dy) / l, (s * dx + c * dy) / l);
        [pa[0] + 1e-4 * ux - pb[0], pa[1] + 1e-4 * uy - pb[1]]
    };
    t.columns_mut()[b][0] += shift[0];
    t.columns_mut()[b][1] += shift[1];
    let max_force = |min_edge: f64| {
        let mut m = Model::new().with(SmallAngleRepulsion::new(1.0, 3.1, min_edge));
        let e = m.evaluation(&t);
        e.gradient.iter().map(|g| (g[0] * g[0] + g[1] * g[1]).sqrt()).fold(0.0, f64::max)
    };
    let (with, without) = (max_force(0.01), max_force(0.0));
    assert!(with < 1.0 / 0.01, "with the cutoff: {with}");
    assert!(without > 1e3, "without the cutoff the force diverges: {without}");
}

#[test]
fn fused_kernel_gradient() {
    use monolayer::terms::ApicobasalKernel;
    check(ApicobasalKernel {
        lateral: LateralTension { tension: 1.0 },
        perimeter: ApicalPerimeterElasticity { kp: 10.0, p0: 3.2 },
        volume: VolumeElasticity { kv: 100.0, v0: 1.0 },
    });
}

#[test]
fn full_model_gradient() {
    for (name, t) in tissues() {
        let model = Model::monolayer(&MonolayerParams { kp: 10.0, kv: 100.0, qa0: 3.9 }, t.h0());
        let worst = common::model_gradient_error(model, &t, 1e-6);
        assert!(worst <= TOL, "full model: {name}: {worst:.3e}");
    }
}

/// The 3D model with the optional basal perimeter term, as a scene builds it.
#[test]
fn full_model_with_an_optional_term_gradient() {
    for (name, t) in tissues() {
        let mut spec =
            monolayer::scene::ModelSpec::from_params(MonolayerParams { qa0: 3.9, ..MonolayerParams::default() });
        spec.terms.insert("basal_perimeter".into(), [("kpb".into(), 5.0), ("qb0".into(), 3.5)].into());
        let model = spec.build(t.h0()).unwrap();
        assert!(model.term_names().contains(&"basal_perimeter"));
        let worst = common::model_gradient_error(model, &t, 1e-6);
        assert!(worst <= TOL, "full model with basal perimeter: {name}: {worst:.3e}");
    }
}

//! Known exact results and symmetries: the regular honeycomb, the prism–APE equivalence, the
//! kernel against the reference geometry, translations, relabelling and periodic images.

use crate::common;
use common::jittered;
use monolayer::geometry::{measure_all, prismatoid_volume};
use monolayer::terms::*;
use monolayer::{hexagon_edge, honeycomb, HoneycombSpec, PeriodicBox, Tissue};

fn params(qa0: f64) -> MonolayerParams {
    MonolayerParams { kp: 10.0, kv: 100.0, qa0 }
}

#[test]
fn regular_honeycomb_shape_volume_energy_and_force() {
    for &h0 in &[1.0, 1.5, 2.0] {
        let t = honeycomb(&HoneycombSpec::regular(6, 8, h0)).unwrap();
        let l0 = hexagon_edge(h0);
        let q_hex = (8.0 * 3f64.sqrt()).sqrt(); // 6 l0 / sqrt(3√3/2 l0²)
        assert!((q_hex - 3.7224).abs() < 1e-4);
        for g in measure_all(&t) {
            assert!((g.apical_shape_index() - q_hex).abs() < 1e-12);
            assert!((g.basal_shape_index() - q_hex).abs() < 1e-12);
            assert!((g.volume - 1.0).abs() < 1e-12, "volume {}", g.volume);
            assert!((g.lateral_area - 6.0 * l0 * h0).abs() < 1e-12);
        }
        for qa0 in [3.0, 3.72, 3.95] {
            let mut model = Model::monolayer(&params(qa0), h0);
            let e = model.evaluation(&t);
            let lateral = model.term_energy(&e, Component::Lateral);
            assert!((lateral / t.n_cells() as f64 - 3.0 * l0 * h0).abs() < 1e-12);
            assert!(e.max_force() < 1e-11, "h0 {h0} qa0 {qa0}: max force {}", e.max_force());
            let p = 6.0 * l0 - qa0 / h0.sqrt();
            assert!((model.term_energy(&e, Component::Perimeter) - 48.0 * 10.0 * p * p).abs() < 1e-9);
            assert!(model.term_energy(&e, Component::Volume).abs() < 1e-20);
        }
    }
}

#[test]
fn kernel_matches_reference_geometry_on_distorted_cells() {
    let t = jittered(6, 6, 1.5, 0.12, 7);
    let cells = measure_all(&t);
    let mut lat = Model::new().with(LateralTension::default());
    let reference: f64 = cells.iter().map(|c| 0.5 * c.lateral_area).sum();
    let kernel = lat.evaluation(&t).total;
    assert!((kernel - reference).abs() <= 1e-12 * reference, "{kernel} vs {reference}");
    // Volume: divergence theorem over the triangulated surface = prismatoid formula = kernel.
    let mut vol = Model::new().with(VolumeElasticity { kv: 1.0, v0: 0.0 });
    let kernel_v2 = vol.evaluation(&t).total; // Σ v²
    let ref_v2: f64 = cells.iter().map(|c| c.volume * c.volume).sum();
    assert!((kernel_v2 - ref_v2).abs() <= 1e-12 * ref_v2);
    for (c, g) in cells.iter().enumerate() {
        assert!((prismatoid_volume(&t, c) - g.volume).abs() < 1e-14, "cell {c}");
    }
    let mut per = Model::new().with(ApicalPerimeterElasticity { kp: 1.0, p0: 0.0 });
    let ref_p2: f64 = cells.iter().map(|c| c.apical_perimeter * c.apical_perimeter).sum();
    assert!((per.evaluation(&t).total - ref_p2).abs() <= 1e-12 * ref_p2);
}

/// A perturbed tissue whose apical and basal points coincide: right prisms.
fn prismatic(seed: u64, h0: f64) -> Tissue {
    let mut t = jittered(6, 6, h0, 0.1, seed);
    for c in t.columns_mut() {
        c[2] = c[0];
        c[3] = c[1];
    }
    t
}

#[test]
fn right_prisms_have_ape_energy_plus_constant() {
    for (seed, h0, qa0) in [(11, 1.5, 3.0), (12, 1.0, 3.9), (13, 2.0, 3.6)] {
        let t = prismatic(seed, h0);
        let p = params(qa0);
        let e3d = Model::monolayer(&p, h0).evaluation(&t).total;
        let ape = ApeParams::matched(&p, h0);
        let e2d = Model::ape_2d(&ape).evaluation(&t).total;
        let c = ApeParams::constant(&p, h0, t.n_cells());
        assert!((e3d - (e2d + c)).abs() <= 1e-10 * e3d.abs().max(1.0), "{e3d} vs {e2d} + {c}");
        // And the forces on the apical layer agree once both layers of the 3D prism move together.
        let g3 = Model::monolayer(&p, h0).evaluation(&t).gradient;
        let g2 = Model::ape_2d(&ape).evaluation(&t).gradient;
        for (a, b) in g3.iter().zip(&g2) {
            for d in 0..2 {
                assert!((a[d] + a[d + 2] - b[d]).abs() < 1e-9, "{a:?} vs {b:?}");
            }
        }
    }
}

#[test]
fn forces_sum_to_zero_and_translations_leave_energy_unchanged() {
    let t = jittered(8, 8, 1.5, 0.08, 21);
    let mut model = Model::monolayer(&params(3.8), 1.5).with(SmallAngleRepulsion::new(1.0, 2.5, 0.01));
    let e = model.evaluation(&t);
    let mut sum = [0.0; 4];
    for g in &e.gradient {
        for d in 0..4 {
            sum[d] += g[d];
        }
    }
    let scale = e.max_force();
    // The energy is invariant under a joint in-plane translation of both layers (the layers are
    // not separately invariant: shifting one tilts every lateral face), so the net force vanishes.
    for d in 0..2 {
        let net = sum[d] + sum[d + 2];
        assert!(net.abs() < 1e-12 * scale * t.n_columns() as f64, "net force {sum:?}");
        assert!(sum[d].abs() > 1e-3, "the layers do exchange force: {sum:?}");
    }
    let mut moved = t.clone();
    for c in moved.columns_mut() {
        c[0] += 0.37;
        c[2] += 0.37;
        c[1] -= 0.21;
        c[3] -= 0.21;
    }
    let e2 = model.evaluation(&moved).total;
    assert!((e2 - e.total).abs() < 1e-11 * e.total.abs());
}

#[test]
fn periodic_images_are_equivalent() {
    let t = jittered(6, 6, 1.5, 0.08, 5);
    let bx = t.periodic_box();
    let mut model = Model::monolayer(&params(3.5), 1.5);
    let e0 = model.evaluation(&t).total;
    // Move every third column by a different box vector and rebuild the images from scratch.
    let mut columns = t.columns().to_vec();
    for (i, c) in columns.iter_mut().enumerate() {
        let (sx, sy) = match i % 3 {
            0 => (bx.lx, 0.0),
            1 => (-bx.lx, 2.0 * bx.ly),
            _ => (0.0, 0.0),
        };
        c[0] += sx;
        c[2] += sx;
        c[1] += sy;
        c[3] += sy;
    }
    let shifted = Tissue::new(bx, 1.5, columns, t.cells().to_vec()).unwrap();
    let e1 = model.evaluation(&shifted).total;
    assert!((e1 - e0).abs() < 1e-11 * e0.abs(), "{e1} vs {e0}");
    let mut wrapped = shifted.clone();
    wrapped.wrap();
    assert!((model.evaluation(&wrapped).total - e0).abs() < 1e-11 * e0.abs());
    for c in wrapped.columns() {
        assert!((0.0..bx.lx).contains(&c[2]) && (0.0..bx.ly).contains(&c[3]));
    }
}

#[test]
fn relabelling_cells_and_columns_leaves_energy_unchanged() {
    let t = jittered(6, 6, 1.5, 0.08, 9);
    let n = t.n_columns();
    // Reverse the column numbering and the cell order, and rotate every ring.
    let new_index = |i: u32| (n as u32 - 1) - i;
    let mut columns = vec![[0.0; 4]; n];
    for (i, c) in t.columns().iter().enumerate() {
        columns[new_index(i as u32) as usize] = *c;
    }
    let cells: Vec<Vec<u32>> = t
        .cells()
        .iter()
        .rev()
        .enumerate()
        .map(|(k, ring)| {
            let mut r: Vec<u32> = ring.iter().map(|&i| new_index(i)).collect();
            let len = r.len();
            r.rotate_left(k % len);
            r
        })
        .collect();
    let relabelled = Tissue::new(t.periodic_box(), t.h0(), columns, cells).unwrap();
    let mut model = Model::monolayer(&params(3.9), 1.5);
    let (a, b) = (model.evaluation(&t), model.evaluation(&relabelled));
    assert!((a.total - b.total).abs() < 1e-11 * a.total.abs());
    for (i, g) in a.gradient.iter().enumerate() {
        let h = b.gradient[new_index(i as u32) as usize];
        for d in 0..4 {
            assert!((g[d] - h[d]).abs() < 1e-10 * a.max_force());
        }
    }
}

#[test]
fn box_is_the_honeycomb_box() {
    let t = honeycomb(&HoneycombSpec::regular(32, 32, 1.5)).unwrap();
    let l0 = hexagon_edge(1.5);
    assert_eq!(t.periodic_box(), PeriodicBox::new(32.0 * 3f64.sqrt() * l0, 48.0 * l0));
    assert_eq!((t.n_cells(), t.n_columns(), t.n_junctions()), (1024, 2048, 3072));
    assert!((t.periodic_box().area() * 1.5 - 1024.0).abs() < 1e-9);
}

#[test]
fn fused_kernel_matches_the_separate_terms() {
    for (seed, h0, jitter, qa0) in [(31, 1.5, 0.05, 3.81), (32, 1.0, 0.14, 3.0), (33, 2.0, 0.1, 4.1)] {
        let mut t = jittered(8, 6, h0, jitter, seed);
        // Move part of the tissue by box vectors so that many cells straddle the boundary.
        let bx = t.periodic_box();
        for (i, c) in t.columns_mut().iter_mut().enumerate() {
            if i % 5 == 0 {
                c[0] += bx.lx;
                c[2] += bx.lx;
            }
        }
        t.recompile().unwrap();
        let p = params(qa0);
        let mut fused = Model::monolayer(&p, h0);
        let mut separate = Model::separate(&p, h0);
        assert_eq!(fused.term_names(), separate.term_names());
        let (a, b) = (fused.evaluation(&t), separate.evaluation(&t));
        for (x, y) in a.term_energies.iter().zip(&b.term_energies) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{:?} vs {:?}", a.term_energies, b.term_energies);
        }
        let scale = b.max_force();
        for (g, h) in a.gradient.iter().zip(&b.gradient) {
            for d in 0..4 {
                assert!((g[d] - h[d]).abs() <= 1e-11 * scale, "{g:?} vs {h:?}");
            }
        }
    }
}

/// The fused kernel keeps buffers between evaluations: evaluating a tissue after one with more
/// junctions (a T1 merge removes one) must give what a fresh model gives. Before the fix, a
/// stale padding lane added one face of the previous tissue to the lateral energy.
#[test]
fn fused_kernel_energy_does_not_depend_on_the_previous_evaluation() {
    let t = common::jittered(6, 6, 1.5, 0.05, 3); // 108 junctions: 13.5 blocks of 8
    let mut merged = t.clone();
    merged.merge_junction(5, 0.0).unwrap();
    let p = params(3.6);
    let mut used = Model::monolayer(&p, 1.5);
    used.evaluation(&t);
    let (a, b) = (used.evaluation(&merged), Model::monolayer(&p, 1.5).evaluation(&merged));
    assert_eq!(a.term_energies, b.term_energies);
    assert_eq!(a.gradient, b.gradient);
}

//! The three terms of the 3D model fused into one junction-centric kernel.

mod buffers;
mod lanes;
mod portable;
#[cfg(target_arch = "x86_64")]
mod x86;

use super::{ApicalPerimeterElasticity, Component, Element, EnergyTerm, LateralTension, VolumeElasticity, Workspace};
use crate::state::{Tissue, LANES};
use buffers::FusedBuffers;
use portable::{pass_one, pass_two};

/// Lateral tension, apical perimeter elasticity and volume elasticity (docs/model.md §2) in one kernel,
/// the model of every figure; energies are reported per component as by the separate terms
/// ([`LateralTension`], [`ApicalPerimeterElasticity`], [`VolumeElasticity`]), which it matches to
/// rounding (tested).
///
/// Everything is computed junction by junction, so no cell ring is ever gathered:
///
/// 1. per junction block (vectorised): the apical length `l_a` and the junction's two prismatoid
///    volume contributions `t = a_X × m_Y + b_X × n_Y` (`m = a + ½b`, `n = b + ½a`), one per cell,
///    each in that cell's frame (origin at the cell's reference point, see [`Junction::frames`](crate::state::Junction::frames));
/// 2. per cell (scalar, fixed order): `p_a = Σ l_a`, `v = (h0/6) Σ t`, the energies and the
///    tensions `2 k_p (p_a − p_0)` and `2 k_V (v − 1)·h0/6`;
/// 3. per junction block (vectorised): the lateral face, then `∂p_a/∂a = ∓ e` and
///    `∂t/∂a_X = m_Y^⊥`, `∂t/∂b_X = n_Y^⊥`, `∂t/∂a_Y = −m_X^⊥`, `∂t/∂b_Y = −n_X^⊥` weighted by the
///    two cells' tensions, scattered once.
///
/// On x86 CPUs with AVX2 or AVX-512 the same arithmetic runs in vector passes that load and
/// scatter whole blocks in registers (`apicobasal/x86.rs`, about 1.6 × faster on AVX-512), and
/// moves the faces' square roots into pass 1; the results are bit-identical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApicobasalKernel {
    /// The lateral term.
    pub lateral: LateralTension,
    /// The apical perimeter term.
    pub perimeter: ApicalPerimeterElasticity,
    /// The volume term.
    pub volume: VolumeElasticity,
}

impl EnergyTerm for ApicobasalKernel {
    fn components(&self) -> &'static [Component] {
        &[Component::Lateral, Component::Perimeter, Component::Volume]
    }

    fn element(&self) -> Element {
        Element::Tissue
    }

    /// Its three terms' per-cell energies (the same as the separate terms').
    fn cell_energies(&self, t: &Tissue, cells: &[crate::geometry::CellGeometry]) -> Option<Vec<Vec<f64>>> {
        let mut out = self.lateral.cell_energies(t, cells)?;
        out.extend(self.perimeter.cell_energies(t, cells)?);
        out.extend(self.volume.cell_energies(t, cells)?);
        Some(out)
    }

    fn tissue(&self, t: &Tissue, ws: &mut Workspace, grad: &mut [[f64; 4]], energies: &mut [f64]) {
        let topo = t.topology();
        let cols = t.columns();
        let nb = topo.junctions.len().div_ceil(LANES);
        // Volume contributions: side 0 of every junction block, then side 1, `side_stride` apart.
        let stride = topo.side_stride as usize / LANES;
        let buf = ws.buffers_of::<FusedBuffers>();
        buf.corners.resize(nb, [[0.0; LANES]; 8]);
        buf.len.resize(nb, [0.0; LANES]);
        buf.t.resize(2 * stride, [0.0; LANES]);
        let (kp, p0) = (self.perimeter.kp, self.perimeter.p0);
        let (kv, v0, h6) = (self.volume.kv, self.volume.v0, t.h0() / 6.0);
        let h0 = t.h0();
        let (alpha, tension) = (0.25 * h0 * h0, self.lateral.tension);
        buf.cell.resize(topo.n_cells(), [0.0; 2]);
        #[cfg(target_arch = "x86_64")]
        if crate::simd::level() >= crate::simd::SimdLevel::Avx2 {
            use crate::simd::SimdLevel;
            buf.dev.resize(topo.n_cells(), [0.0; 2]);
            buf.roots.resize(nb, [[0.0; LANES]; 4]);
            let passes = x86::Passes {
                cols,
                topo,
                buf: &mut *buf,
                faces: (alpha, tension),
                perimeter: (kp, p0),
                volume: (kv, v0, h6),
            };
            // SAFETY: the level is only reported when the CPU has its instruction set, and every
            // buffer was sized from `topo`, the topology of `cols` and of `grad`.
            let lateral = unsafe {
                match crate::simd::level() {
                    SimdLevel::Avx512 => passes.avx512(grad),
                    _ => passes.avx2(grad),
                }
            };
            // The energies in cell order, as the portable cell pass sums them.
            let (mut ep, mut ev) = (0.0, 0.0);
            for &[dp, dv] in &buf.dev {
                ep += kp * dp * dp;
                ev += kv * dv * dv;
            }
            energies[0] = super::workspace::lane_total(&lateral);
            energies[1] = ep;
            energies[2] = ev;
            return;
        }
        // Pass 1: lengths and volume contributions.
        buf.coef.resize(nb, [[0.0; LANES]; 3]);
        let (t0, t1) = buf.t.split_at_mut(stride);
        pass_one(cols, topo, &mut buf.corners, &mut buf.len, t0, t1);
        // Cell pass: perimeters, volumes, energies, tensions.
        let (len, tv) = (buf.len.as_flattened(), buf.t.as_flattened());
        let side_offset = topo.side_stride as usize;
        let (mut ep, mut ev) = (0.0, 0.0);
        for (c, tension) in buf.cell.iter_mut().enumerate() {
            let (mut p, mut s) = (0.0, 0.0);
            for e in topo.ring(c) {
                let j = topo.ring_junction[e] as usize;
                p += len[j];
                s += tv[j + side_offset * topo.ring_side[e] as usize];
            }
            let (dp, dv) = (p - p0, h6 * s - v0);
            ep += kp * dp * dp;
            ev += kv * dv * dv;
            *tension = [2.0 * kp * dp, 2.0 * kv * dv * h6];
        }
        // Pass 2: faces and all gradients.
        let lateral = pass_two(topo, &buf.corners, &buf.len, &buf.cell, &mut buf.coef, grad, alpha, tension);
        energies[0] = super::workspace::lane_total(&lateral);
        energies[1] = ep;
        energies[2] = ev;
    }
}

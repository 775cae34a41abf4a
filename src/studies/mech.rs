//! The mechanics sweeps shared by Fig. 3 and S6–S10 (docs/model.md §5): a preparation scene per
//! (tissue, height, model, q_a0), and the pure-shear and T1-barrier scenes that start from its end
//! state ([`TissueSource::Relaxed`]), so both protocols share one preparation through the cache.
//!
//! What each preset runs (times, relaxations, grids, strains, junctions) is data in
//! [`super::presets`].
//!
//! The mechanics tissue is the disorder protocol with σ = 0.3 (ρ ≈ 0.49 in the Supplement; the
//! measured ρ is in every output) or the ordered one (σ = 0.05); no small-angle term, as in the
//! paper. The preparation relaxes with T1s, resolves every 4-fold column, and relaxes at fixed
//! topology; the 2D APE model (matched parameters) is prepared the same way on the apical layer.

use super::presets::{FIRE_RELAXATION, FIRE_RELAXATION_2D};
use super::Preset;
use crate::dynamics::T1Settings;
use crate::protocols::mechanics::{BarrierResult, ShearResult};
use crate::protocols::DisorderSpec;
use crate::scene::{Integrator, ModelSpec, Protocol, RunResult, Scene, Stage, TissueSource};
use anyhow::{Context, Result};

/// σ of the disordered mechanics tissue.
pub const SIGMA_MECHANICS: f64 = 0.3;

/// One mechanics sweep over q_a0: everything but q_a0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MechanicsSweep {
    /// The ordered tissue (σ = 0.05) instead of the disordered one.
    pub ordered: bool,
    /// Cell height.
    pub h0: f64,
    /// The matched 2D APE model instead of the 3D one.
    pub ape_2d: bool,
    /// Cells along each side of the tissue: 12 (144 cells, the paper's mechanics tissue); the
    /// finite-size studies ([`super::rigidity`]) take larger ones.
    pub side: usize,
}

impl MechanicsSweep {
    /// The disordered 3D sweep at h0 = 1.5.
    pub const DISORDERED: Self = Self { ordered: false, h0: 1.5, ape_2d: false, side: 12 };
    /// The ordered 3D sweep (Fig. S10).
    pub const ORDERED: Self = Self { ordered: true, ..Self::DISORDERED };
    /// The matched 2D APE model on the disordered tissue (the contrast of docs/model.md §8 claim 11).
    pub const APE_2D: Self = Self { ape_2d: true, ..Self::DISORDERED };

    fn disorder(&self, p: &MechanicsProtocol) -> DisorderSpec {
        let sigma = if self.ordered { super::sweep::SIGMA_ORDERED } else { SIGMA_MECHANICS };
        DisorderSpec { time: p.disorder_time, sigma, ..DisorderSpec::paper(self.side, self.side, p.seed) }
    }

    /// The preparation scene at one q_a0.
    pub fn preparation(&self, preset: Preset, qa0: f64) -> Scene {
        self.preparation_with(&self.protocol(preset), qa0)
    }

    /// The pure-shear scene at one q_a0.
    pub fn shear(&self, preset: Preset, qa0: f64) -> Scene {
        self.shear_with(&self.protocol(preset), qa0)
    }

    /// The T1-barrier scene at one q_a0.
    pub fn barrier(&self, preset: Preset, qa0: f64) -> Scene {
        self.barrier_with(&self.protocol(preset), qa0)
    }

    /// The protocol of this sweep at a preset: [`MechanicsProtocol::of`], the 2D model relaxed by
    /// the preset's [`super::presets::MechanicsPreset::relaxation_2d`].
    pub fn protocol(&self, preset: Preset) -> MechanicsProtocol {
        let p = MechanicsProtocol::of(preset);
        if self.ape_2d {
            let relax = preset.spec().mechanics.relaxation_2d;
            return MechanicsProtocol { preparation_relax: relax, relax, ..p };
        }
        p
    }

    /// This sweep's protocol at a preset on the tissue of another seed (the disorder protocol's,
    /// the runs' and the junction sample's): the seed ensembles of the claims.
    pub fn seeded(&self, preset: Preset, seed: u64) -> MechanicsProtocol {
        MechanicsProtocol { seed, ..self.protocol(preset) }
    }

    /// The preparation scene at one q_a0 under any protocol.
    pub fn preparation_with(&self, p: &MechanicsProtocol, qa0: f64) -> Scene {
        Scene {
            seed: p.seed,
            tissue: TissueSource::Disorder(self.disorder(p)),
            rescale_h0: (self.h0 != 1.5).then_some(self.h0),
            model: ModelSpec {
                kp: crate::terms::PAPER_KP,
                kv: crate::terms::PAPER_KV,
                qa0,
                small_angle: None,
                ape_2d: self.ape_2d,
                qa0_cells: None,
                line_tension: false,
                terms: Default::default(),
            },
            stages: vec![
                Stage {
                    integrator: p.t1_stage,
                    t1: Some(T1Settings::default()),
                    noise: None,
                    resolve_four_fold: true,
                    halvings: p.halvings,
                    allow_unconverged: false,
                },
                Stage {
                    integrator: p.preparation_relax,
                    t1: None,
                    noise: None,
                    resolve_four_fold: false,
                    halvings: p.halvings,
                    allow_unconverged: false,
                },
            ],
            protocol: None,
        }
    }

    fn measuring(&self, p: &MechanicsProtocol, qa0: f64, protocol: Protocol) -> Scene {
        let prep = self.preparation_with(p, qa0);
        Scene {
            seed: p.seed,
            tissue: TissueSource::Relaxed { scene: Box::new(prep.clone()) },
            rescale_h0: None,
            model: prep.model,
            stages: Vec::new(),
            protocol: Some(protocol),
        }
    }

    /// The pure-shear scene at one q_a0 under any protocol.
    pub fn shear_with(&self, p: &MechanicsProtocol, qa0: f64) -> Scene {
        self.measuring(p, qa0, Protocol::PureShear { strains: p.strains.clone(), relax: p.relax })
    }

    /// The T1-barrier scene at one q_a0 under any protocol.
    pub fn barrier_with(&self, p: &MechanicsProtocol, qa0: f64) -> Scene {
        self.measuring(p, qa0, Protocol::T1Barrier { junctions: p.junctions, seed: p.seed, relax: p.relax })
    }

    /// The linear-response scene at one q_a0 ([`Protocol::LinearResponse`], relaxed as the shear
    /// and barrier runs relax their reference).
    pub fn response(&self, preset: Preset, qa0: f64) -> Scene {
        self.response_with(&self.protocol(preset), qa0)
    }

    /// The linear-response scene at one q_a0 under any protocol. The response needs a minimum:
    /// a protocol that relaxes by Euler for a time (`paper`, `smoke`) relaxes by FIRE here, as
    /// `converged` does ([`FIRE_RELAXATION`]; the 2D model [`FIRE_RELAXATION_2D`]).
    pub fn response_with(&self, p: &MechanicsProtocol, qa0: f64) -> Scene {
        let relax = match p.relax {
            Integrator::Fire { .. } => p.relax,
            Integrator::Euler { .. } if self.ape_2d => FIRE_RELAXATION_2D,
            Integrator::Euler { .. } => FIRE_RELAXATION,
        };
        self.measuring(p, qa0, Protocol::LinearResponse { relax })
    }

    /// The T1-barrier scene of the **lateral-tension model** on this sweep's tissue prepared at
    /// q_a0: the same protocol, start state and junction sample, with the apical perimeter term
    /// left out (k_p = 0: lateral tension and volume elasticity only, the 3D surface-tension model
    /// of Krajnc et al. 2018 that the paper compares Fig. S7 with). Its reference state is the
    /// full model's prepared tissue re-relaxed without the perimeter term (the topology and so the
    /// junction sample are unchanged).
    pub fn lateral_barrier(&self, preset: Preset, qa0: f64) -> Scene {
        let mut scene = self.barrier(preset, qa0);
        scene.model.kp = 0.0;
        scene
    }
}

/// Everything but the sweep and q_a0 that sets a mechanics run's cost and accuracy: the presets'
/// choices ([`MechanicsProtocol::of`]) and the cost study's knobs.
#[derive(Clone, Debug, PartialEq)]
pub struct MechanicsProtocol {
    /// Seed of the disorder tissue, the scenes and the junction sample.
    pub seed: u64,
    /// Disorder-generation time of the initial tissue.
    pub disorder_time: f64,
    /// The preparation's stage with T1s (then every 4-fold column is resolved).
    pub t1_stage: Integrator,
    /// The preparation's fixed-topology stage. Shear and barrier runs relax their reference again
    /// with [`Self::relax`], so this stage only sets where that relaxation starts.
    pub preparation_relax: Integrator,
    /// Every fixed-topology relaxation of the shear and barrier protocols.
    pub relax: Integrator,
    /// Strains ξ of the pure shear.
    pub strains: Vec<f64>,
    /// Junctions sampled for T1 barriers.
    pub junctions: usize,
    /// Δt halvings the preparation's Euler stages may take ([`crate::dynamics::HALVINGS`] for
    /// the presets).
    pub halvings: u32,
}

impl MechanicsProtocol {
    /// A preset's protocol (see the module table), seed 1.
    pub fn of(preset: Preset) -> Self {
        let m = &preset.spec().mechanics;
        Self {
            seed: 1,
            disorder_time: m.disorder_time,
            t1_stage: Integrator::Euler { dt: m.t1_dt, time: m.t1_time },
            preparation_relax: relaxation(preset),
            relax: relaxation(preset),
            strains: strains(preset),
            junctions: m.junctions,
            halvings: crate::dynamics::HALVINGS,
        }
    }
}

/// The fixed-topology relaxation of a preset's 3D model (stated in every output through the
/// scene; [`super::presets::MechanicsPreset::relaxation`]).
pub fn relaxation(preset: Preset) -> Integrator {
    preset.spec().mechanics.relaxation
}

/// The strains ξ of a preset.
pub fn strains(preset: Preset) -> Vec<f64> {
    let n = preset.spec().mechanics.strains;
    (0..n).map(|k| 0.97 + 0.06 * k as f64 / (n - 1) as f64).map(|x| (x * 1e4).round() / 1e4).collect()
}

/// The q_a0 grid of the mechanics sweeps (docs/model.md §6; [`super::presets::MechanicsPreset::grid`]).
pub fn grid(preset: Preset) -> Vec<f64> {
    preset.spec().mechanics.grid.values()
}

/// The linear-response result of a run.
pub fn response_of(r: &RunResult) -> anyhow::Result<&crate::protocols::linear_response::LinearResponseResult> {
    match &r.measurement {
        Some(crate::scene::Measurement::LinearResponse(s)) => Ok(s),
        _ => anyhow::bail!("not a linear-response run"),
    }
}

/// The shear result of a run.
pub fn shear_of(r: &RunResult) -> anyhow::Result<&crate::protocols::mechanics::ShearResult> {
    match &r.measurement {
        Some(crate::scene::Measurement::PureShear(s)) => Ok(s),
        _ => anyhow::bail!("not a pure-shear run"),
    }
}

/// The barrier result of a run.
pub fn barrier_of(r: &RunResult) -> anyhow::Result<&crate::protocols::mechanics::BarrierResult> {
    match &r.measurement {
        Some(crate::scene::Measurement::T1Barrier(b)) => Ok(b),
        _ => anyhow::bail!("not a T1-barrier run"),
    }
}

/// Mean and standard deviation of the barriers δw (total, or of term `k`) over the junctions
/// whose contraction was not refused.
pub fn barrier_stats(b: &crate::protocols::mechanics::BarrierResult, term: Option<usize>) -> (f64, f64) {
    let xs: Vec<f64> =
        b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| term.map_or(j.dw4, |k| j.dw4_terms[k])).collect();
    let m = crate::observables::MeanSd::of(xs.iter().copied());
    (m.mean, m.sd)
}

/// The rescaled barrier points `(l/l0, δw/w0)` at height `h0` of the junctions whose T1 was
/// carried out with a positive barrier, and the mean and standard error of their quadratic
/// prefactor `δw/w0 ÷ (l/l0)²` (claim 7; the `Ā (l/l0)²` guide of Fig. 3 c).
pub fn barrier_prefactor(b: &crate::protocols::mechanics::BarrierResult, h0: f64) -> (Vec<(f64, f64)>, f64, f64) {
    let (l0, w0) = (crate::units::l0(h0), crate::units::w0(h0));
    let pts: Vec<(f64, f64)> = b
        .junctions
        .iter()
        .filter(|j| j.refused.is_none() && j.dw4 > 0.0 && j.length > 0.0)
        .map(|j| (j.length / l0, j.dw4 / w0))
        .collect();
    let a: Vec<f64> = pts.iter().map(|&(l, d)| d / (l * l)).collect();
    let m = crate::observables::MeanSd::of(a.iter().copied());
    let se = m.sd / (a.len() as f64).sqrt();
    (pts, m.mean, se)
}

/// The relations of the lateral-tension model after a completed T1 (Fig. S7, docs/model.md §8 claim 8)
/// in one T1-barrier run, lengths over l0 and energies over w0.
///
/// With the quadratic barrier law `δw ≈ Ā l²` of Fig. 3c on both sides of the 4-fold column
/// (the old junction of length l, the new one of length l'), the energy change of the completed
/// T1 is `w' − w = δw − δw' ≈ Ā (l² − l'²)`; l' falls as l grows (`l + l'` roughly constant), and
/// junctions longer than about 1.4 l0 do not complete the T1 (l' = 0, `w' − w = δw`). The
/// lateral-tension model (k_p = 0, [`MechanicsSweep::lateral_barrier`]) obeys this to a few
/// percent of the span of `w' − w` at `quick`.
#[derive(Clone, Debug, PartialEq)]
pub struct T1Relation {
    /// `Ā`: the mean of `δw/l²` over the junctions.
    pub a: f64,
    /// Per junction: `[l, l', w' − w, Ā (l² − l'²)]`.
    pub points: Vec<[f64; 4]>,
    /// The largest `|w' − w − Ā (l² − l'²)|`.
    pub residual: f64,
    /// `max − min` of `w' − w`.
    pub span: f64,
    /// Spearman rank correlation of l' with l.
    pub rank_new_length: f64,
    /// Spearman rank correlation of `w' − w` with l.
    pub rank_energy: f64,
    /// Mean of `l + l'` over the completed T1s (`l' > 0.05 l0`; NaN if none completed).
    pub length_sum: f64,
    /// The largest `|w' − w − δw (1 − l'²/l²)|`: the relation with each junction's own barrier
    /// `δw` in place of `Ā l²`.
    pub own_residual: f64,
    /// The median of `|w' − w − δw (1 − l'²/l²)|` over the junctions: where the bulk of Fig. S7 a's
    /// points lie. One junction's prediction carries its own `δw/l²` over to the new junction,
    /// amplified by `(l'/l)²` (about 10 for a short junction that completes into a long one), so
    /// the largest residual measures the one most extrapolated junction, not the relation.
    pub own_median: f64,
    /// Junctions the relation is taken over.
    pub junctions: usize,
    /// Junctions carried through the T1 whose new junction closed again (`l' ≤ 0.05 l0`), left
    /// out by [`T1Relation::completed`].
    pub incomplete: usize,
}

/// A new junction at most this long (over l0) after the T1 counts as closed again: the T1 did
/// not complete.
pub const COMPLETED: f64 = 0.05;

impl T1Relation {
    /// The relation of the junctions of `b` (refused ones left out) at height `h0`.
    pub fn of(b: &crate::protocols::mechanics::BarrierResult, h0: f64) -> anyhow::Result<Self> {
        Self::over(b, h0, false)
    }

    /// The relation of the T1s that completed (`l' > `[`COMPLETED`]` l0`): the paper's "after
    /// completing the T1 transition".
    pub fn completed(b: &crate::protocols::mechanics::BarrierResult, h0: f64) -> anyhow::Result<Self> {
        Self::over(b, h0, true)
    }

    fn over(b: &crate::protocols::mechanics::BarrierResult, h0: f64, completed_only: bool) -> anyhow::Result<Self> {
        use crate::units::{l0, w0};
        let (u, l) = (w0(h0), l0(h0));
        let carried: Vec<[f64; 4]> = b
            .junctions
            .iter()
            .filter(|j| j.refused.is_none())
            .map(|j| [j.length / l, j.new_length / l, j.dw_after / u, j.dw4 / u])
            .collect();
        let incomplete = carried.iter().filter(|j| j[1] <= COMPLETED).count();
        let js: Vec<[f64; 4]> = carried.into_iter().filter(|j| !completed_only || j[1] > COMPLETED).collect();
        anyhow::ensure!(!js.is_empty(), "no junction: no T1 relation");
        let a = js.iter().map(|j| j[3] / (j[0] * j[0])).sum::<f64>() / js.len() as f64;
        let points: Vec<[f64; 4]> = js.iter().map(|j| [j[0], j[1], j[2], a * (j[0] * j[0] - j[1] * j[1])]).collect();
        let residual = points.iter().map(|p| (p[2] - p[3]).abs()).fold(0.0, f64::max);
        let mut own: Vec<f64> = js.iter().map(|j| (j[2] - j[3] * (1.0 - (j[1] / j[0]).powi(2))).abs()).collect();
        let own_median = crate::observables::median(&mut own);
        let own_residual = own[own.len() - 1];
        let (lo, hi) =
            points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[2]), hi.max(p[2])));
        let col = |k: usize| points.iter().map(|p| p[k]).collect::<Vec<f64>>();
        let done: Vec<f64> = points.iter().filter(|p| p[1] > COMPLETED).map(|p| p[0] + p[1]).collect();
        Ok(Self {
            a,
            residual,
            own_residual,
            own_median,
            junctions: points.len(),
            incomplete,
            span: hi - lo,
            rank_new_length: spearman(&col(0), &col(1)),
            rank_energy: spearman(&col(0), &col(2)),
            length_sum: if done.is_empty() { f64::NAN } else { done.iter().sum::<f64>() / done.len() as f64 },
            points,
        })
    }
}

/// Spearman's rank correlation (ties get their mean rank).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut k = 0;
        while k < idx.len() {
            let mut m = k;
            while m + 1 < idx.len() && v[idx[m + 1]] == v[idx[k]] {
                m += 1;
            }
            for &i in &idx[k..=m] {
                r[i] = 0.5 * (k + m) as f64;
            }
            k = m + 1;
        }
        r
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = rx.iter().map(|a| (a - mx) * (a - mx)).sum();
    let vy: f64 = ry.iter().map(|b| (b - my) * (b - my)).sum();
    cov / (vx * vy).sqrt()
}

/// The perimeter parts of one height's mechanics in the model's energy unit, multiplied by h0
/// (Fig. S9, docs/model.md §8 claim 9): the perimeter term `k_p (p_a − p0)²` is `(k_p/h0)(q̃_a − q_a0)²`
/// with `q̃_a = p_a √h0` (cells of volume 1 have `h0 a_a ≈ 1`), so `h0 ×` its energies is the same
/// function of the shape indices at every height. Energies are *not* divided by w0 here: w0 ∝ √h0
/// would leave a factor √h0 between the heights.
#[derive(Clone, Debug, PartialEq)]
pub struct PerimeterCollapse {
    /// `h0 (G_p(q_a0) − G_p(q_ref))` on the grid, q_ref its largest q_a0 (4; 3.95 at `smoke`).
    pub modulus: Vec<f64>,
    /// `h0 (⟨δw_p⟩(q_a0) − ⟨δw_p⟩(q_ref))`, the mean over the sampled junctions.
    pub barrier: Vec<f64>,
}

impl PerimeterCollapse {
    /// From one height's shear and barrier results on the grid `qa0`.
    pub fn of(h0: f64, qa0: &[f64], shear: &[&ShearResult], barrier: &[&BarrierResult]) -> Result<Self> {
        anyhow::ensure!(!qa0.is_empty() && shear.len() == qa0.len() && barrier.len() == qa0.len(), "one run per q_a0");
        let p = shear[0].term_index(crate::terms::Component::Perimeter).context("perimeter term")?;
        let g: Vec<f64> = shear.iter().map(|r| r.term_fits[p].g).collect();
        let b: Vec<f64> = barrier.iter().map(|r| barrier_stats(r, Some(p)).0).collect();
        let (g4, b4) = (g[g.len() - 1], b[b.len() - 1]);
        Ok(Self {
            modulus: g.iter().map(|x| h0 * (x - g4)).collect(),
            barrier: b.iter().map(|x| h0 * (x - b4)).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocols::mechanics::{BarrierResult, JunctionBarrier};

    fn junction(l: f64, new_l: f64, dw4: f64, dw_after: f64) -> JunctionBarrier {
        let (u, l0) = (crate::units::w0(1.5), crate::units::l0(1.5));
        JunctionBarrier {
            junction: 0,
            length: l * l0,
            refused: None,
            dw4: dw4 * u,
            dw4_terms: Vec::new(),
            dw_after: dw_after * u,
            dw_after_terms: Vec::new(),
            new_length: new_l * l0,
            four_fold: Default::default(),
            after: Default::default(),
        }
    }

    /// Junctions that follow `w' − w = δw (1 − l'²/l²)` have no residual; one short junction whose
    /// barrier departs from the quadratic law, completing into a long new junction, carries the
    /// largest residual (its δw/l² amplified by (l'/l)²) but not the median; an incomplete T1
    /// (l' = 0) is left out of the completed relation and counted.
    #[test]
    fn the_own_barrier_relation_and_its_median() {
        let a = 0.2;
        let mut js: Vec<JunctionBarrier> = [(0.6, 0.9), (0.8, 0.7), (1.0, 0.5), (1.2, 0.3), (1.3, 0.2)]
            .iter()
            .map(|&(l, nl)| junction(l, nl, a * l * l, a * (l * l - nl * nl)))
            .collect();
        // Barrier 4 × the quadratic law's; the energy after follows the one-prefactor relation.
        js.push(junction(0.25, 0.8, 4.0 * a * 0.0625, a * (0.0625 - 0.64)));
        js.push(junction(1.5, 0.0, a * 2.25, a * 2.25));
        let b = BarrierResult { terms: Vec::new(), reference: Vec::new(), n_junctions: 100, junctions: js };
        let r = T1Relation::completed(&b, 1.5).unwrap();
        assert_eq!((r.junctions, r.incomplete), (6, 1));
        assert!(r.own_median < 1e-12, "{}", r.own_median);
        // Predicted 0.05 (1 − 10.24) = −0.462 where the junction has −0.1155.
        assert!((r.own_residual - (-0.1155 - 0.05 * (1.0 - 0.64 / 0.0625))).abs() < 1e-9, "{}", r.own_residual);
        assert!(r.own_residual / r.span > 0.1);
        let all = T1Relation::of(&b, 1.5).unwrap();
        assert_eq!(all.junctions, 7);
    }
}

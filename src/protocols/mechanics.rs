//! Mechanics protocols (docs/model.md §5, Supplement Sec. II): the pure-shear modulus and T1 energy
//! barriers of a prepared tissue, at fixed topology, with every energy split by term.
//!
//! Both start from a reference state (the end of a preparation scene: relaxation with T1s,
//! every 4-fold column resolved, relaxation at fixed topology) and relax every deformed state at
//! fixed topology with the same [`Integrator`] (Euler for a time, as in the paper, or FIRE to a
//! stated force tolerance). The reference is re-relaxed with that integrator first, so that Δw
//! compares states relaxed alike.

use crate::analysis::fit::HarmonicFit;
use crate::dynamics::{relax_fixed, Constraint, FixedRelaxation, Integrator};
use crate::state::Tissue;
use crate::terms::{Component, Energies, Model};
use rand::seq::index::sample;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Reported energy of every term, in the model's order (auxiliary terms excluded).
pub fn term_energies(tissue: &Tissue, model: &mut Model) -> Energies {
    let e = model.evaluation(tissue);
    model.reported_energies(&e)
}

/// One strained state of the pure-shear protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearPoint {
    /// Strain ξ (`x → ξx`, `y → y/ξ`).
    pub xi: f64,
    /// `Δw(ξ) = w(ξ) − w`, the whole tissue.
    pub dw: f64,
    /// Δw per reported term, in the model's order.
    pub dw_terms: Vec<f64>,
    /// How its relaxation went.
    pub relaxation: FixedRelaxation,
}

/// Result of the pure-shear protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearResult {
    /// The reported terms, in order.
    pub terms: Vec<Component>,
    /// Energy of each term in the (re-relaxed) reference state.
    pub reference: Vec<f64>,
    /// How the reference state's re-relaxation went.
    pub reference_relaxation: FixedRelaxation,
    /// The strained states, in the order of the strains.
    pub points: Vec<ShearPoint>,
    /// Fit of the total Δw.
    pub fit: HarmonicFit,
    /// Fit of each term's Δw (per-term moduli G_a, G_p, G_v).
    pub term_fits: Vec<HarmonicFit>,
}

impl ShearResult {
    /// The position of a component among [`Self::terms`] (and of its values in every per-term list).
    pub fn term_index(&self, c: Component) -> Option<usize> {
        self.terms.iter().position(|&t| t == c)
    }

    /// The fit of one component's Δw (its part of G), if the model has it.
    pub fn term_fit(&self, c: Component) -> Option<&HarmonicFit> {
        self.term_index(c).map(|k| &self.term_fits[k])
    }
}

/// Pure shear (docs/model.md §5): for every ξ, map box and points `x → ξx, y → y/ξ` from the reference,
/// relax at fixed topology, record Δw per term; then fit.
pub fn pure_shear(
    reference: &Tissue,
    model: &mut Model,
    strains: &[f64],
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<ShearResult> {
    let mut base = reference.clone();
    let reference_relaxation = relax_fixed(&mut base, model, how, constraint)?;
    let reference_energies = term_energies(&base, model);
    let terms: Vec<Component> = reference_energies.components().collect();
    let w_ref: Vec<f64> = reference_energies.values().collect();
    let mut points = Vec::with_capacity(strains.len());
    for &xi in strains {
        let mut t = base.clone();
        t.scale_in_plane(xi, 1.0 / xi);
        let relaxation = relax_fixed(&mut t, model, how, constraint)?;
        let w: Vec<f64> = term_energies(&t, model).values().collect();
        let dw_terms: Vec<f64> = w.iter().zip(&w_ref).map(|(a, b)| a - b).collect();
        // Sum the differences, not the totals: keeps the small-strain digits.
        let dw = dw_terms.iter().sum();
        points.push(ShearPoint { xi, dw, dw_terms, relaxation });
    }
    let fit = HarmonicFit::fit(&points.iter().map(|p| (p.xi, p.dw)).collect::<Vec<_>>())?;
    let term_fits = (0..terms.len())
        .map(|k| HarmonicFit::fit(&points.iter().map(|p| (p.xi, p.dw_terms[k])).collect::<Vec<_>>()))
        .collect::<Result<_, _>>()?;
    Ok(ShearResult { terms, reference: w_ref, reference_relaxation, points, fit, term_fits })
}

/// The T1 barrier of one junction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JunctionBarrier {
    /// Junction index in the reference state.
    pub junction: usize,
    /// Its length `ℓ = (l_a + l_b)/2` in the reference state.
    pub length: f64,
    /// Why the contraction was refused (then every other field is zero).
    pub refused: Option<String>,
    /// `δw = w_4 − w` (4-fold column on both sides, relaxed), total.
    pub dw4: f64,
    /// δw per reported term.
    pub dw4_terms: Vec<f64>,
    /// `w' − w` after the T1 is completed and relaxed, total.
    pub dw_after: f64,
    /// `w' − w` per reported term.
    pub dw_after_terms: Vec<f64>,
    /// Length of the new junction after relaxation (0 if it collapsed).
    pub new_length: f64,
    /// How the relaxation of the 4-fold state went.
    pub four_fold: FixedRelaxation,
    /// How the relaxation after the T1 went.
    pub after: FixedRelaxation,
}

/// Result of the T1-barrier protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarrierResult {
    /// The reported terms, in order.
    pub terms: Vec<Component>,
    /// Energy of each term in the (re-relaxed) reference state.
    pub reference: Vec<f64>,
    /// Junctions in the reference state.
    pub n_junctions: usize,
    /// One entry per sampled junction, in sampling order.
    pub junctions: Vec<JunctionBarrier>,
}

impl BarrierResult {
    /// The position of a component among [`Self::terms`] (and in every junction's per-term lists).
    pub fn term_index(&self, c: Component) -> Option<usize> {
        self.terms.iter().position(|&t| t == c)
    }
}

/// The junctions the barrier protocol samples: `count` distinct indices of `0..n`, drawn with
/// ChaCha8 seeded by `seed` (sorted, so the order does not depend on the sampler's internals).
pub fn sample_junctions(n: usize, count: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut v = sample(&mut rng, n, count.min(n)).into_vec();
    v.sort_unstable();
    v
}

/// T1 barriers (docs/model.md §5): for each sampled junction, contract it to a 4-fold column on both
/// sides at once, relax at fixed topology (`δw`), then resolve the column the other way (the T1
/// completed), relax again (`w' − w`, new length `l'`). The `count` junctions are sampled among
/// those at least as long as the T1 threshold in the relaxed reference state; one whose merge
/// the topology forbids is recorded as refused, with the reason.
pub fn t1_barriers(
    reference: &Tissue,
    model: &mut Model,
    count: usize,
    seed: u64,
    how: &Integrator,
    constraint: Constraint,
) -> anyhow::Result<BarrierResult> {
    if count > reference.n_junctions() {
        anyhow::bail!(crate::error::StateError::OutOfRange {
            field: "protocol.junctions",
            value: count as f64,
            allowed: "at most the tissue's number of junctions (3 per cell; those the relaxed reference holds \
                      closed are not sampled)",
        });
    }
    let mut base = reference.clone();
    relax_fixed(&mut base, model, how, constraint)?;
    let reference_energies = term_energies(&base, model);
    let terms: Vec<Component> = reference_energies.components().collect();
    let w_ref: Vec<f64> = reference_energies.values().collect();
    let lengths = crate::dynamics::junction_lengths(&base);
    // The sample is drawn among the junctions that exist physically: one the reference
    // relaxation held closed (both layers at HELD, shorter than the T1 threshold) is a 4-fold
    // column in all but name, with no barrier to measure (the dynamics with T1s would have
    // merged it).
    let threshold = crate::dynamics::T1Settings::default().threshold;
    let open: Vec<usize> = (0..base.n_junctions()).filter(|&j| lengths[j] >= threshold).collect();
    let picks: Vec<usize> = sample_junctions(open.len(), count, seed).into_iter().map(|k| open[k]).collect();
    let mut junctions = Vec::with_capacity(picks.len());
    let diff = |t: &Tissue, model: &mut Model| -> Vec<f64> {
        term_energies(t, model).values().zip(&w_ref).map(|(a, b)| a - b).collect()
    };
    for j in picks {
        let mut t = base.clone();
        let ff = match t.merge_junction(j, 0.0).map_err(|e| e.to_string()) {
            Ok((ff, _)) => ff,
            Err(e) => {
                junctions.push(JunctionBarrier {
                    junction: j,
                    length: lengths[j],
                    refused: Some(e),
                    dw4: 0.0,
                    dw4_terms: vec![0.0; terms.len()],
                    dw_after: 0.0,
                    dw_after_terms: vec![0.0; terms.len()],
                    new_length: 0.0,
                    four_fold: FixedRelaxation::default(),
                    after: FixedRelaxation::default(),
                });
                continue;
            }
        };
        constraint.apply(&mut t);
        let four_fold = relax_fixed(&mut t, model, how, constraint)?;
        let dw4_terms = diff(&t, model);
        let split = crate::dynamics::T1Settings::default().split;
        t.resolve_four_fold(&ff, split, &mut || 0.0)?;
        let after = relax_fixed(&mut t, model, how, constraint)?;
        let dw_after_terms = diff(&t, model);
        // The new junction joins the 4-fold column and its spare; gone if it collapsed again.
        let new = t.topology().junctions.iter().position(|jn| {
            let c = jn.cols;
            (c[0] == ff.column && c[1] == ff.spare) || (c[0] == ff.spare && c[1] == ff.column)
        });
        junctions.push(JunctionBarrier {
            junction: j,
            length: lengths[j],
            refused: None,
            dw4: dw4_terms.iter().sum(),
            dw4_terms,
            dw_after: dw_after_terms.iter().sum(),
            dw_after_terms,
            new_length: new.map_or(0.0, |k| crate::dynamics::junction_lengths(&t)[k]),
            four_fold,
            after,
        });
    }
    Ok(BarrierResult { terms, reference: w_ref, n_junctions: base.n_junctions(), junctions })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn junction_samples_are_distinct_sorted_and_seeded() {
        let a = sample_junctions(432, 44, 7);
        assert_eq!(a.len(), 44);
        assert!(a.windows(2).all(|w| w[0] < w[1]) && a[43] < 432);
        assert_eq!(a, sample_junctions(432, 44, 7));
        assert_ne!(a, sample_junctions(432, 44, 8));
    }
}

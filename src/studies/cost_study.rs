//! What both cost studies share (docs/cost-study.md): knobs that trade accuracy for time, each
//! knob's protocols measured against a reference protocol, the presets placed against the
//! study's reference, every protocol measured once as an ensemble `[scene][observable][seed]`,
//! and errors as seed-paired differences with their noise.
//!
//! A study says what differs ([`CostStudy`]): what a protocol is, the seeds a knob is measured
//! on, the scenes of a protocol and what is observed on them. The shape half
//! ([`super::cost`]) varies whole protocols over three seeds; the mechanics half
//! ([`super::cost_mechanics`]) varies the fixed-topology relaxation on seed 1's prepared tissue.

use super::{study_seeds, Parts, Preset, RunSet};
use crate::analysis::statistics::paired_errors;
use crate::scene::Scene;
use anyhow::Result;

/// One knob of a study: its protocols, from cheap to expensive, and the protocol its errors are
/// measured against.
#[derive(Clone, Debug)]
pub struct Knob<P> {
    /// Name (legend, CSV).
    pub name: &'static str,
    /// The protocols, from cheap to expensive.
    pub points: Vec<P>,
    /// The reference.
    pub reference: P,
}

/// A protocol's ensemble as measured on the study's runs.
#[derive(Clone, Debug)]
pub struct Measured<P, D, const N: usize> {
    /// The protocol.
    pub protocol: P,
    /// `[scene][observable][seed]`: the observable of each run.
    pub values: Vec<[Vec<f64>; N]>,
    /// Mean wall seconds per scene (everything one scene's observables cost, from the cache).
    pub wall_seconds: f64,
    /// What the study records about how its runs went.
    pub diagnostics: D,
}

/// One point of a study: a protocol's error per observable against a reference.
#[derive(Clone, Debug)]
pub struct Point<P, D, const N: usize> {
    /// Knob name, or the preset's name.
    pub knob: String,
    /// Whether the error is against the study's reference (the first knob's): only such points
    /// form a Pareto front (a knob may have its own reference).
    pub against_study_reference: bool,
    /// The protocol.
    pub protocol: P,
    /// Wall seconds per scene.
    pub wall_seconds: f64,
    /// Per observable: RMS over scenes of the ensemble-mean difference from the reference.
    /// Scenes where the observable is undefined are left out; NaN if it is undefined everywhere.
    pub error: [f64; N],
    /// Per observable: RMS over scenes of the standard error of the seed-paired differences (zero
    /// with one seed). An error below twice its noise is not resolved.
    pub noise: [f64; N],
    /// See [`Measured::diagnostics`].
    pub diagnostics: D,
}

impl<P, D, const N: usize> Point<P, D, N> {
    /// Whether the error of observable `k` is within twice its noise.
    pub fn noise_limited(&self, k: usize) -> bool {
        self.error[k] <= 2.0 * self.noise[k]
    }
}

/// What a cost study with `N` observables is.
pub trait CostStudy<const N: usize> {
    /// A protocol: what one point of the study runs.
    type Protocol: Clone + PartialEq + std::fmt::Debug;
    /// What [`Measured::diagnostics`] records.
    type Diagnostics: Clone;
    /// The knobs at a study preset; the first knob's reference is the study's reference.
    fn knobs(preset: Preset) -> Vec<Knob<Self::Protocol>>;
    /// The seeds a knob's protocols and its reference are measured on.
    fn knob_seeds(preset: Preset) -> Vec<u64>;
    /// The presets placed on the plots, measured on [`study_seeds`] against the study's reference.
    fn presets(preset: Preset) -> Vec<(&'static str, Self::Protocol)>;
    /// The runs of one protocol over some seeds.
    fn protocol_scenes(preset: Preset, p: &Self::Protocol, seeds: &[u64]) -> Vec<Scene>;
    /// A protocol's ensemble over some seeds, from the study's runs.
    fn measure(
        inputs: &RunSet,
        p: &Self::Protocol,
        seeds: &[u64],
    ) -> Result<Measured<Self::Protocol, Self::Diagnostics, N>>;
}

/// The [`Measured`] of a study `S`.
pub type MeasuredOf<S, const N: usize> = Measured<<S as CostStudy<N>>::Protocol, <S as CostStudy<N>>::Diagnostics, N>;

/// The [`Point`] of a study `S`.
pub type PointOf<S, const N: usize> = Point<<S as CostStudy<N>>::Protocol, <S as CostStudy<N>>::Diagnostics, N>;

/// Every distinct (protocol, seeds) a study measures, in a stable order: the study's reference
/// on [`study_seeds`], each knob's reference and protocols on [`CostStudy::knob_seeds`], then
/// the presets on [`study_seeds`].
pub fn protocols<S: CostStudy<N>, const N: usize>(preset: Preset) -> Vec<(S::Protocol, Vec<u64>)> {
    let knobs = S::knobs(preset);
    let mut out: Vec<(S::Protocol, Vec<u64>)> = Vec::new();
    let mut add = |p: S::Protocol, seeds: Vec<u64>| {
        if !out.iter().any(|(q, s)| *q == p && *s == seeds) {
            out.push((p, seeds));
        }
    };
    let Some(study) = knobs.first().map(|k| k.reference.clone()) else { return out };
    add(study, study_seeds(preset));
    for k in knobs {
        add(k.reference, S::knob_seeds(preset));
        for p in k.points {
            add(p, S::knob_seeds(preset));
        }
    }
    for (_, p) in S::presets(preset) {
        add(p, study_seeds(preset));
    }
    out
}

/// The label of a protocol's runs on some seeds among a study's parts ([`parts`]).
pub fn part_label<P: std::fmt::Debug>(p: &P, seeds: &[u64]) -> String {
    format!("{p:?} on seeds {seeds:?}")
}

/// A study's runs at a study preset as parts: one per (protocol, seeds) of [`protocols`], in
/// that order, labelled [`part_label`]; a run that protocols share (a reference on seed 1 and
/// its knob's) is one run.
pub fn parts<S: CostStudy<N>, const N: usize>(preset: Preset) -> Parts {
    protocols::<S, N>(preset).into_iter().fold(Parts::new(), |parts, (p, seeds)| {
        parts.part(part_label(&p, &seeds), S::protocol_scenes(preset, &p, &seeds))
    })
}

/// Every point of a study: each knob's protocols against that knob's reference, then the
/// presets against the study's reference. Each protocol is measured once.
pub fn points<S: CostStudy<N>, const N: usize>(inputs: &RunSet) -> Result<Vec<PointOf<S, N>>> {
    let preset = inputs.preset;
    let mut measured: Vec<(Vec<u64>, MeasuredOf<S, N>)> = Vec::new();
    for (p, seeds) in protocols::<S, N>(preset) {
        let m = S::measure(inputs, &p, &seeds)?;
        measured.push((seeds, m));
    }
    let get = |p: &S::Protocol, seeds: &[u64]| {
        &measured.iter().find(|(s, m)| m.protocol == *p && s == seeds).expect("every protocol measured").1
    };
    let knobs = S::knobs(preset);
    let mut out = Vec::new();
    let Some(study) = knobs.first().map(|k| k.reference.clone()) else { return Ok(out) };
    let point = |knob: &str, m: &MeasuredOf<S, N>, r: &MeasuredOf<S, N>| {
        // Differences are paired by seed (the same seed gives the same initial tissue wherever
        // the protocols share its generation), so the noise is the standard error of the paired
        // differences: what is left of the chaos of T1 sequences once the start is common.
        let (error, noise) = paired_errors(&m.values, &r.values);
        Point {
            knob: knob.into(),
            against_study_reference: r.protocol == study,
            protocol: m.protocol.clone(),
            wall_seconds: m.wall_seconds,
            error,
            noise,
            diagnostics: m.diagnostics.clone(),
        }
    };
    let knob_seeds = S::knob_seeds(preset);
    for k in &knobs {
        let r = get(&k.reference, &knob_seeds);
        for p in &k.points {
            out.push(point(k.name, get(p, &knob_seeds), r));
        }
    }
    let seeds = study_seeds(preset);
    for (name, p) in S::presets(preset) {
        out.push(point(name, get(&p, &seeds), get(&study, &seeds)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cache::RunCache;

    /// A study whose protocols are numbers: protocol p observes `p + seed` on one scene, so
    /// every error is known in closed form.
    struct Toy;

    impl CostStudy<1> for Toy {
        type Protocol = u32;
        type Diagnostics = usize;
        fn knobs(_: Preset) -> Vec<Knob<u32>> {
            vec![
                Knob { name: "a", points: vec![1, 2], reference: 0 },
                // Shares the study's reference and a protocol of knob a: each is measured once.
                Knob { name: "b", points: vec![2, 3], reference: 10 },
            ]
        }
        fn knob_seeds(_: Preset) -> Vec<u64> {
            vec![1]
        }
        fn presets(_: Preset) -> Vec<(&'static str, u32)> {
            vec![("fast", 5)]
        }
        fn protocol_scenes(_: Preset, _: &u32, _: &[u64]) -> Vec<Scene> {
            Vec::new()
        }
        fn measure(_: &RunSet, p: &u32, seeds: &[u64]) -> Result<MeasuredOf<Toy, 1>> {
            let values = vec![[seeds.iter().map(|&s| f64::from(*p) + s as f64).collect()]];
            Ok(Measured { protocol: *p, values, wall_seconds: f64::from(*p), diagnostics: seeds.len() })
        }
    }

    #[test]
    fn the_skeleton_measures_each_protocol_once_against_the_right_reference() {
        let preset = Preset::Quick;
        let listed = protocols::<Toy, 1>(preset);
        let all = study_seeds(preset);
        let one = vec![1];
        assert_eq!(
            listed,
            vec![
                (0, all.clone()),
                (0, one.clone()),
                (1, one.clone()),
                (2, one.clone()),
                (10, one.clone()),
                (3, one),
                (5, all)
            ]
        );
        let cache = RunCache::new(std::env::temp_dir().join("monolayer-toy-study"));
        let inputs = RunSet { preset, parts: &crate::studies::Parts::new(), scenes: &[], results: &[], cache: &cache };
        let pts = points::<Toy, 1>(&inputs).unwrap();
        let got: Vec<(&str, u32, bool, f64, usize)> = pts
            .iter()
            .map(|p| (p.knob.as_str(), p.protocol, p.against_study_reference, p.error[0], p.diagnostics))
            .collect();
        // Knob points on seed 1 against their knob's reference; the preset on all seeds against 0.
        assert_eq!(
            got,
            vec![
                ("a", 1, true, 1.0, 1),
                ("a", 2, true, 2.0, 1),
                ("b", 2, false, 8.0, 1),
                ("b", 3, false, 7.0, 1),
                ("fast", 5, true, 5.0, 3)
            ]
        );
        assert!(pts.iter().all(|p| p.noise[0] == 0.0), "differences constant over seeds have no noise");
    }
}

//! The paper's eleven claims, each as a criterion evaluated on the runs of the figures at a preset.
//!
//! One implementation of every criterion, used by the claims tests (at `quick`, in CI) and by
//! `monolayer claims` (the report `claims.md` / `claims.json` beside a preset's figures). A claim
//! is a list of [`Check`]s: a measured number, the bound it must respect, and whether it does.
//!
//! **Margins.** A disordered tissue is one draw: its mean shape index, shear modulus or Lewis
//! slope moves from seed to seed by more than any longer run changes it. Every claim about a
//! disordered tissue's shapes (1, 3, 4, 5), its shear modulus (6) and the height collapse of the
//! mechanics (9), and the ordered tissue's (2, 4, 10), is therefore evaluated on the seed ensemble
//! [`SEEDS`] (the figures' tissue and two more, prepared identically), with margins from that
//! ensemble's noise ([`crate::analysis::statistics`]):
//!
//! - *A differs from B* (q_b > q_a, W_3D < W_2D, a Lewis slope's sign, G finite): the seed mean
//!   of the seed-paired difference exceeds [`Z`] = 3 of its standard errors;
//! - *A equals B across heights* (claims 3 and 9): the heights move the seed mean by less than
//!   one seed-to-seed standard deviation at h0 = 1.5, i.e. less than the choice of tissue does;
//! - *never* (claim 4's "never above") holds on every seed.
//!
//! Exactness checks (the honeycomb and the prism's energy) keep their numerical tolerances, and
//! the few effect sizes the paper states in words keep a stated scale (half the paper's q_a0 step
//! for "near 3.81", half a side for Lewis's n0). The barrier claims (7, 8, 11) use the standard
//! errors of their junction samples. No margin is tuned to a preset.
//!
//! Besides the claims, [`rigidity_transition_2d`] locates the matched 2D APE model's rigidity
//! transition on the disordered tissue by bisection on its shear modulus.

use crate::analysis::statistics::{first_upward_crossing, line_fit, relative_spread, sign_changes, SeedStats};
use crate::observables::lewis_laws;
use crate::protocols::mechanics::{BarrierResult, ShearResult};
use crate::scene::{RunResult, Scene, TissueSource};
use crate::studies::mech::{self, barrier_of, barrier_stats, shear_of, MechanicsSweep, PerimeterCollapse, T1Relation};
use crate::studies::sweep::{self, ShapeSweep};
use crate::studies::Preset;
use crate::terms::{ApeParams, Component, MonolayerParams};
use anyhow::{anyhow, Context, Result};
use serde::Serialize;

/// The heights of Fig. 1 f, g and Fig. 3 (claims 3, 8, 9).
pub const HEIGHTS: [f64; 3] = [1.0, 1.5, 2.0];

/// The q_a0 values of the claim-9 collapse; the last is the reference subtracted from the others.
pub const COLLAPSE_GRID: [f64; 3] = [3.0, 3.4, 4.0];

/// The tissues (seeds of the disorder protocol and of the runs) of every seed ensemble: the
/// figures' tissue (1) and the next two. The 2D rigidity transition is located on the same ones.
pub const SEEDS: [u64; 3] = [1, 2, 3];

/// How many standard errors of the seed ensemble a difference must exceed to count as resolved.
pub const Z: f64 = 3.0;

/// The apical index of the regular hexagon, `√(8√3)` = 3.7224.
pub fn hexagon_index() -> f64 {
    (8.0 * 3f64.sqrt()).sqrt()
}

/// One measured number against its bound.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// What is measured, in the paper's words (e.g. `q_b − q_a, disordered, q_a0 = 3`).
    pub what: String,
    /// The measured value.
    pub measured: f64,
    /// `>` (the value must exceed the bound) or `<` (it must stay below it).
    pub relation: &'static str,
    /// The bound.
    pub bound: f64,
    /// Whether the measured value respects the bound.
    pub holds: bool,
    /// The value on each seed of the ensemble the check is evaluated on (seed order), when it is
    /// evaluated on one ([`SEEDS`]); `measured` is their mean, or their extreme for checks that
    /// must hold on every seed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_seed: Vec<f64>,
}

impl Check {
    /// `measured > bound`.
    pub fn above(what: impl Into<String>, measured: f64, bound: f64) -> Self {
        Self { what: what.into(), measured, relation: ">", bound, holds: measured > bound, per_seed: Vec::new() }
    }

    /// `measured < bound`.
    pub fn below(what: impl Into<String>, measured: f64, bound: f64) -> Self {
        Self { what: what.into(), measured, relation: "<", bound, holds: measured < bound, per_seed: Vec::new() }
    }

    /// The seed mean of `x` above [`Z`] of its standard errors.
    pub fn resolved_above(what: impl Into<String>, x: &SeedStats) -> Self {
        Self::above(format!("{} (seed mean; bound {Z} se)", what.into()), x.mean, Z * x.se).seeds(x)
    }

    /// The seed mean of `x` below −[`Z`] of its standard errors.
    pub fn resolved_below(what: impl Into<String>, x: &SeedStats) -> Self {
        Self::below(format!("{} (seed mean; bound −{Z} se)", what.into()), x.mean, -Z * x.se).seeds(x)
    }

    /// Records the per-seed values the check was computed from.
    pub fn seeds(mut self, x: &SeedStats) -> Self {
        self.per_seed = x.values.clone();
        self
    }

    /// The bound as text, e.g. `> 0.02`, `< 1e-9`.
    pub fn criterion(&self) -> String {
        format!("{} {}", self.relation, short(self.bound))
    }

    /// How far inside its bound the check is, relative to the bound's scale (negative: violated);
    /// the report quotes each claim's tightest check.
    pub fn slack(&self) -> f64 {
        let scale = self.bound.abs().max(1e-300);
        if self.relation == ">" {
            (self.measured - self.bound) / scale
        } else {
            (self.bound - self.measured) / scale
        }
    }
}

/// A number in at most 4 significant digits: plain between 10⁻³ and 10⁴, else in e-notation.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if (1e-3..1e4).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    }
}

/// A Markdown table cell: `|` escaped.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// A claim of the paper and its checks.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// Its number (1–11).
    pub number: u8,
    /// The paper's statement, in short.
    pub statement: &'static str,
    /// The figures it rests on.
    pub figures: &'static str,
    /// Every check.
    pub checks: Vec<Check>,
}

impl Claim {
    /// Whether every check holds.
    pub fn holds(&self) -> bool {
        self.checks.iter().all(|c| c.holds)
    }

    /// The check closest to (or furthest past) its bound.
    pub fn tightest(&self) -> Option<&Check> {
        self.checks.iter().min_by(|a, b| a.slack().total_cmp(&b.slack()))
    }

    /// The checks that fail.
    pub fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.holds)
    }
}

/// The paper's statements (claims 1–11), with the figures each rests on.
pub const STATEMENTS: [(&str, &str); 11] = [
    (
        "Disordered tissue: mean q_a < mean q_b below q_a0 ≈ 3.81, equal near 3.81, q_a > q_b above, where q_a follows q_a0.",
        "Fig. 1 d, e",
    ),
    ("Ordered tissue: the regular honeycomb (q_a = q_b = 3.722) up to q_a0 ≈ 3.72, q_a > q_b above.", "Fig. 1 d, e"),
    ("The mean shape indices at h0 = 1, 1.5 and 2 collapse at equal q_a0.", "Fig. 1 f, g"),
    (
        "The 3D energy is never above the matched 2D APE energy: lower at small and large q_a0 (disordered); equal below 3.72 and lower above (ordered).",
        "Fig. 1 h, i",
    ),
    (
        "Lewis law: below 3.81 apical area grows with n and basal area falls; reversed at 3.95; almost flat at 3.81; apical n0 ≈ 3 at 1.5 and ≈ 2 at 2.1.",
        "Fig. 2, S5",
    ),
    (
        "Δw(ξ) at 3.95 has a single minimum; G is finite at every q_a0 and nearly constant above 3.81, where its perimeter and volume parts vanish and the lateral part stays finite.",
        "Fig. 3 a, b, S6",
    ),
    (
        "T1 barriers δw > 0 on every junction at q_a0 = 3.95, roughly quadratic in l; rescaled by l0 and w0 the three heights collapse; the mean barrier stays finite.",
        "Fig. 3 c, d",
    ),
    (
        "After the T1 completes, w' − w and l' follow the lateral-tension model: w' − w = Ā (l² − l'²), the same l + l'.",
        "Fig. S7",
    ),
    ("h0 times the non-constant perimeter parts of G and of δw collapses the three heights.", "Fig. S9"),
    ("The ordered tissue is solid too: finite G, positive barriers.", "Fig. S10"),
    (
        "The matched 2D APE model has the rigidity transition near 3.81–3.9: its G and T1 barriers vanish above it, while the 3D ones do not.",
        "Fig. 3 b, d",
    ),
];

/// The scenes the claims need at a preset: the shape sweeps of Fig. 1 d–i on every seed of
/// [`SEEDS`], the mechanics runs of Fig. 3, S7, S9 and S10, and their seed ensembles (seed 1's
/// runs are the figures' runs).
pub fn scenes(preset: Preset) -> Vec<Scene> {
    let mut all: Vec<Scene> = Vec::new();
    let mut add = |s: Scene| {
        if !all.contains(&s) {
            all.push(s);
        }
    };
    // The mechanics runs first: the barrier runs are the longest, and the shape runs fill the
    // threads around them.
    for s in mechanics_scenes(preset) {
        add(s);
    }
    for s in ensemble_scenes(preset) {
        add(s);
    }
    for seed in SEEDS {
        for sw in ensemble_shape_sweeps() {
            for s in (ShapeSweep { seed, ..sw }).scenes(preset, &sweep::grid(preset)) {
                add(s);
            }
        }
    }
    all
}

/// The shape sweeps evaluated on the seed ensemble: the disordered tissue at every height, the
/// ordered one, and the matched 2D model (claim 4's seed-paired comparison).
fn ensemble_shape_sweeps() -> Vec<ShapeSweep> {
    let mut v: Vec<ShapeSweep> = HEIGHTS.iter().map(|&h0| ShapeSweep { h0, ..ShapeSweep::DISORDERED }).collect();
    v.extend([ShapeSweep::ORDERED, ShapeSweep::APE_2D]);
    v
}

/// The mechanics runs of the seed ensembles beyond the figures' seed: the disordered and ordered
/// shear runs on the mechanics grid, the ordered barrier at 3.95, and claim 9's shear and barrier
/// runs at every height.
fn ensemble_scenes(p: Preset) -> Vec<Scene> {
    let mut v = Vec::new();
    for &seed in &SEEDS[1..] {
        for m in [MechanicsSweep::DISORDERED, MechanicsSweep::ORDERED] {
            v.extend(mech::grid(p).iter().map(|&q| m.shear_with(&m.seeded(p, seed), q)));
        }
        let o = MechanicsSweep::ORDERED;
        v.push(o.barrier_with(&o.seeded(p, seed), 3.95));
        for h0 in HEIGHTS {
            let h = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
            for q in COLLAPSE_GRID {
                v.extend([h.shear_with(&h.seeded(p, seed), q), h.barrier_with(&h.seeded(p, seed), q)]);
            }
        }
    }
    v
}

/// The mechanics scenes of claims 6–11.
fn mechanics_scenes(p: Preset) -> Vec<Scene> {
    let (d3, d2, o) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D, MechanicsSweep::ORDERED);
    let mut s: Vec<Scene> =
        mech::grid(p).iter().flat_map(|&q| [d3.shear(p, q), d2.shear(p, q), o.shear(p, q)]).collect();
    s.extend([d3.barrier(p, 3.6), d3.barrier(p, 3.95), d2.barrier(p, 3.6), d2.barrier(p, 3.95), o.barrier(p, 3.95)]);
    for h0 in HEIGHTS {
        let h = MechanicsSweep { h0, ..d3 };
        for q in COLLAPSE_GRID {
            s.extend([h.shear(p, q), h.barrier(p, q)]);
        }
        s.extend([h.barrier(p, 3.95), h.lateral_barrier(p, 3.95)]);
    }
    s
}

/// The runs of [`scenes`], looked up by scene.
pub struct Evidence<'a> {
    preset: Preset,
    scenes: &'a [Scene],
    results: &'a [RunResult],
}

impl<'a> Evidence<'a> {
    /// Pairs scenes and their results (same order, as [`crate::cache::RunCache::run_all`] returns).
    pub fn new(preset: Preset, scenes: &'a [Scene], results: &'a [RunResult]) -> Result<Self> {
        if scenes.len() != results.len() {
            return Err(anyhow!("{} scenes but {} results", scenes.len(), results.len()));
        }
        Ok(Self { preset, scenes, results })
    }

    fn of(&self, scene: &Scene) -> Result<&'a RunResult> {
        let i = self.scenes.iter().position(|s| s == scene).ok_or_else(|| {
            anyhow!("the claims need the run {} ({})", crate::cache::RunCache::key(scene), scene.describe())
        })?;
        Ok(&self.results[i])
    }

    fn shape(&self, s: ShapeSweep, qa0: f64) -> Result<&'a RunResult> {
        self.of(&s.scene(self.preset, qa0))
    }

    /// A shape sweep's runs at `qa0` on every tissue of [`SEEDS`].
    fn shapes(&self, s: ShapeSweep, qa0: f64) -> Result<Vec<&'a RunResult>> {
        SEEDS.iter().map(|&seed| self.shape(ShapeSweep { seed, ..s }, qa0)).collect()
    }

    /// A mechanics sweep's shear runs at `qa0` on every tissue of [`SEEDS`].
    fn shears(&self, m: MechanicsSweep, qa0: f64) -> Result<Vec<&'a ShearResult>> {
        SEEDS.iter().map(|&seed| shear_of(self.of(&m.shear_with(&m.seeded(self.preset, seed), qa0))?)).collect()
    }

    /// A mechanics sweep's barrier runs at `qa0` on every tissue of [`SEEDS`].
    fn barriers(&self, m: MechanicsSweep, qa0: f64) -> Result<Vec<&'a BarrierResult>> {
        SEEDS.iter().map(|&seed| barrier_of(self.of(&m.barrier_with(&m.seeded(self.preset, seed), qa0))?)).collect()
    }
}

/// `f` of every run, as a seed ensemble.
fn stats<T>(runs: &[T], f: impl Fn(&T) -> f64) -> SeedStats {
    SeedStats::of(runs.iter().map(f).collect())
}

/// Evaluates claims 1–11 on the runs of [`scenes`] at the evidence's preset.
pub fn evaluate(ev: &Evidence) -> Result<Vec<Claim>> {
    let checks = [
        claim_1(ev)?,
        claim_2(ev)?,
        claim_3(ev)?,
        claim_4(ev)?,
        claim_5(ev)?,
        claim_6(ev)?,
        claim_7(ev)?,
        claim_8(ev)?,
        claim_9(ev)?,
        claim_10(ev)?,
        claim_11(ev)?,
    ];
    Ok(checks
        .into_iter()
        .zip(STATEMENTS)
        .enumerate()
        .map(|(k, (checks, (statement, figures)))| Claim { number: k as u8 + 1, statement, figures, checks })
        .collect())
}

/// Claim 1, on the seed ensemble: q_b − q_a resolved above 0 at every q_a0 up to 3.5 and q_a − q_b
/// from 3.95 on ([`Z`] se of the per-seed differences); the seed-mean q_a − q_b changes sign once
/// over the grid, where it crosses zero (per seed, by linear interpolation) lies within
/// 0.05 (half the paper's q_a0 step) plus [`Z`] se of 3.81; from 3.95 on |q_a − q_a0| < 0.02
/// ("q_a follows q_a0": apical shapes at their target to a fifth of the grid step).
fn claim_1(ev: &Evidence) -> Result<Vec<Check>> {
    let dis = ShapeSweep::DISORDERED;
    let grid = sweep::grid(ev.preset);
    let mut c = Vec::new();
    let mut curves = vec![Vec::new(); SEEDS.len()];
    let mut mean_curve = Vec::new();
    for &q in &grid {
        let runs = ev.shapes(dis, q)?;
        let (qa, qb): (Vec<f64>, Vec<f64>) = runs.iter().map(|r| (r.shape.qa.mean, r.shape.qb.mean)).unzip();
        let d = SeedStats::paired(&qa, &qb);
        for (curve, x) in curves.iter_mut().zip(&d.values) {
            curve.push((q, *x));
        }
        mean_curve.push(d.mean);
        if q <= 3.5 {
            c.push(Check::resolved_above(format!("q_b − q_a at q_a0 = {q}"), &SeedStats::paired(&qb, &qa)));
        } else if q >= 3.95 {
            c.push(Check::resolved_above(format!("q_a − q_b at q_a0 = {q}"), &d));
            let off = stats(&qa, |x| (x - q).abs());
            c.push(Check::below(format!("|q_a − q_a0| at q_a0 = {q} (seed mean)"), off.mean, 0.02).seeds(&off));
        }
    }
    let changes = sign_changes(&mean_curve) as f64;
    c.push(Check::above("sign changes of the seed-mean q_a − q_b over the grid (at least one)", changes, 0.5));
    c.push(Check::below("sign changes of the seed-mean q_a − q_b over the grid (at most one)", changes, 1.5));
    let crossing = SeedStats::of(curves.iter().map(|k| first_upward_crossing(k).unwrap_or(f64::NAN)).collect());
    c.push(
        Check::below(
            format!(
                "|q× − 3.81|, q× where q_a − q_b turns positive (seed mean {:.4}; bound 0.05 + {Z} se)",
                crossing.mean
            ),
            (crossing.mean - 3.81).abs(),
            0.05 + Z * crossing.se,
        )
        .seeds(&crossing),
    );
    Ok(c)
}

/// Claim 2, on the seed ensemble of the ordered tissue: up to 3.72 both indices within 10⁻⁴ of
/// the hexagon's on every seed (the regular honeycomb, to the relaxation's accuracy); from 3.81
/// on q_a − q_b resolved above 0.
fn claim_2(ev: &Evidence) -> Result<Vec<Check>> {
    let (ord, hex) = (ShapeSweep::ORDERED, hexagon_index());
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let runs = ev.shapes(ord, q)?;
        if q <= 3.72 {
            let off = stats(&runs, |r| (r.shape.qa.mean - hex).abs().max((r.shape.qb.mean - hex).abs()));
            let worst = off.max();
            c.push(Check::below(format!("max |q − 3.7224| at q_a0 = {q} (every seed)"), worst, 1e-4).seeds(&off));
        } else if q >= 3.81 {
            let (qa, qb): (Vec<f64>, Vec<f64>) = runs.iter().map(|r| (r.shape.qa.mean, r.shape.qb.mean)).unzip();
            c.push(Check::resolved_above(format!("q_a − q_b at q_a0 = {q}"), &SeedStats::paired(&qa, &qb)));
        }
    }
    Ok(c)
}

/// Claim 3: at every q_a0, h0 = 1 and h0 = 2 move the seed mean of q_a and of q_b (seed-paired
/// against h0 = 1.5, each height relaxed from the same initial tissue) by less than the
/// seed-to-seed standard deviation at h0 = 1.5: the heights collapse to within what the choice of
/// tissue changes.
fn claim_3(ev: &Evidence) -> Result<Vec<Check>> {
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let at = |h0: f64| ev.shapes(ShapeSweep { h0, ..ShapeSweep::DISORDERED }, q);
        let reference = at(1.5)?;
        for h0 in [1.0, 2.0] {
            let runs = at(h0)?;
            for (name, index) in [("q_a", 0), ("q_b", 1)] {
                let of = |r: &&RunResult| if index == 0 { r.shape.qa.mean } else { r.shape.qb.mean };
                c.push(height_collapse(name, h0, q, &stats(&runs, of), &stats(&reference, of)));
            }
        }
    }
    Ok(c)
}

/// A height collapse at one q_a0 (claims 3 and 9): the seed-paired difference of `x` at height
/// `h0` from `x_ref` at h0 = 1.5 below the seed-to-seed sd of `x_ref`.
fn height_collapse(name: &str, h0: f64, q: f64, x: &SeedStats, x_ref: &SeedStats) -> Check {
    let d = SeedStats::paired(&x.values, &x_ref.values);
    Check::below(
        format!("|mean {name}(h0 = {h0}) − {name}(h0 = 1.5)| at q_a0 = {q} (bound: seed sd at h0 = 1.5)"),
        d.mean.abs(),
        x_ref.sd,
    )
    .seeds(&d)
}

/// Claim 4, seed-paired (the 2D and 3D runs of a seed relax the same initial tissue):
/// disordered, the 3D energy per cell below the 2D one (same protocol, constant C added),
/// resolved ([`Z`] se of the per-seed relative gaps) at q_a0 = 1.5–3 and 3.95–4, and below it on
/// every seed at every q_a0 between; ordered, equal to the exact hexagon to 10⁻⁹ (relative) on
/// every seed up to 3.72, resolved below the exact 2D value above.
fn claim_4(ev: &Evidence) -> Result<Vec<Check>> {
    let per_cell = |r: &RunResult| r.energy / r.state.cells.len() as f64;
    let (dis, ord) = (ShapeSweep::DISORDERED, ShapeSweep::ORDERED);
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let (r3, r2) = (ev.shapes(dis, q)?, ev.shapes(ShapeSweep::APE_2D, q)?);
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: q };
        let gap = SeedStats::of(
            r3.iter()
                .zip(&r2)
                .map(|(r3, r2)| {
                    let n = r2.state.cells.len();
                    let w2 = per_cell(r2) + ApeParams::constant(&p, r2.state.h0, n) / n as f64;
                    (w2 - per_cell(r3)) / w2
                })
                .collect(),
        );
        // "Lower at small and large q_a0" resolved from the noise; "never above" everywhere between.
        if [1.5, 2.0, 2.5, 3.0, 3.95, 4.0].contains(&q) {
            c.push(Check::resolved_above(format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q}"), &gap));
        } else {
            let least = gap.min();
            c.push(
                Check::above(
                    format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q} (never above: every seed)"),
                    least,
                    0.0,
                )
                .seeds(&gap),
            );
        }
    }
    for q in sweep::grid(ev.preset) {
        let mut gaps = Vec::new();
        for &seed in &SEEDS {
            let s = ShapeSweep { seed, ..ord }.scene(ev.preset, q);
            let r3 = ev.of(&s)?;
            let TissueSource::Disorder(d) = &s.tissue else {
                return Err(anyhow!("the ordered sweep starts from a disorder-protocol tissue"));
            };
            let w2 = sweep::ordered_ape_energy_per_cell(&s.model, d.nx, d.ny, r3.state.h0)?;
            gaps.push((w2 - per_cell(r3)) / w2);
        }
        let gap = SeedStats::of(gaps);
        if q <= 3.72 {
            let worst = gap.values.iter().map(|g| g.abs()).fold(f64::NEG_INFINITY, f64::max);
            c.push(
                Check::below(format!("|W_2D − W_3D|/W_2D, ordered, q_a0 = {q} (every seed)"), worst, 1e-9).seeds(&gap),
            );
        } else {
            c.push(Check::resolved_above(format!("(W_2D − W_3D)/W_2D, ordered, q_a0 = {q}"), &gap));
        }
    }
    Ok(c)
}

/// Claim 5, on the seed ensemble: the Lewis-law slopes resolved apical > 0 and basal < 0 at 3.0,
/// apical < 0 and basal > 0 at 3.95; at 3.81 the seed-mean slopes below a quarter of their size
/// at 3.0 ("almost flat"); the seed-mean apical n0 within half a side of 3 at 1.5 and,
/// interpolated linearly between the grid points around 2.1, of 2 there.
fn claim_5(ev: &Evidence) -> Result<Vec<Check>> {
    let dis = ShapeSweep::DISORDERED;
    let law = |q: f64| -> Result<(SeedStats, SeedStats, SeedStats)> {
        let laws = ev
            .shapes(dis, q)?
            .iter()
            .map(|r| Ok(lewis_laws(&r.state.clone().into_computed_tissue()?)))
            .collect::<Result<Vec<_>>>()?;
        Ok((stats(&laws, |l| l.0.slope), stats(&laws, |l| l.1.slope), stats(&laws, |l| l.0.n0)))
    };
    let (a3, b3, _) = law(3.0)?;
    let (a95, b95, _) = law(3.95)?;
    let (a81, b81, _) = law(3.81)?;
    let n15 = law(1.5)?.2;
    let mut c = vec![
        Check::resolved_above("apical slope at q_a0 = 3", &a3),
        Check::resolved_below("basal slope at q_a0 = 3", &b3),
        Check::resolved_below("apical slope at q_a0 = 3.95", &a95),
        Check::resolved_above("basal slope at q_a0 = 3.95", &b95),
        Check::below("|apical slope at 3.81| / |apical slope at 3| (seed means)", (a81.mean / a3.mean).abs(), 0.25)
            .seeds(&a81),
        Check::below("|basal slope at 3.81| / |basal slope at 3| (seed means)", (b81.mean / b3.mean).abs(), 0.25)
            .seeds(&b81),
        Check::below("|apical n0 − 3| at q_a0 = 1.5 (seed mean)", (n15.mean - 3.0).abs(), 0.5).seeds(&n15),
    ];
    let grid = sweep::grid(ev.preset);
    let lo = grid.iter().cloned().filter(|&q| q <= 2.1).fold(f64::NAN, f64::max);
    let hi = grid.iter().cloned().filter(|&q| q >= 2.1).fold(f64::NAN, f64::min);
    if lo.is_finite() && hi.is_finite() {
        let (n_lo, n_hi) = (law(lo)?.2, law(hi)?.2);
        let n = if hi > lo { n_lo.mean + (n_hi.mean - n_lo.mean) * (2.1 - lo) / (hi - lo) } else { n_lo.mean };
        c.push(Check::below(
            format!("|apical n0 − 2| at q_a0 = 2.1 (seed means at {lo} and {hi})"),
            (n - 2.0).abs(),
            0.5,
        ));
    }
    Ok(c)
}

/// Claim 6, at h0 = 1.5 on the disordered 3D tissue's seed ensemble: Δw(ξ) at 3.95 has a single
/// minimum on every seed; at every q_a0 the seed-mean G is finite (above the solid threshold
/// [`RIGIDITY_THRESHOLD`] w0 and resolved above [`Z`] se) and every seed's fit resolves it
/// (G above 5 fit standard errors); above 3.81 the seed-mean G is nearly constant (relative
/// spread over the grid points above 3.81 below 10 %), its perimeter and volume parts vanish
/// (each below 5 % of G, where at 3.0 the perimeter part is more than half of G) and the lateral
/// part stays finite (resolved above 0).
fn claim_6(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0, d3) = (ev.preset, crate::units::w0(1.5), MechanicsSweep::DISORDERED);
    let mut c = Vec::new();
    let minima = stats(&ev.shears(d3, 3.95)?, |sh| local_minima(sh) as f64);
    let (fewest, most) = (minima.min(), minima.max());
    c.push(Check::above("local minima of Δw(ξ) at q_a0 = 3.95 (at least one, every seed)", fewest, 0.5).seeds(&minima));
    c.push(Check::below("local minima of Δw(ξ) at q_a0 = 3.95 (at most one, every seed)", most, 1.5).seeds(&minima));
    let mut above = Vec::new();
    for q in mech::grid(p) {
        let sh = ev.shears(d3, q)?;
        let g = stats(&sh, |s| s.fit.g / w0);
        c.extend(finite_modulus(q, &g, &sh));
        // A model without the term has no such part: NaN, which fails every check.
        let part = |c: Component| stats(&sh, |s| s.term_fit(c).map_or(f64::NAN, |f| f.g) / w0);
        if q == 3.0 {
            c.push(Check::above(
                "G_p / G at q_a0 = 3 (seed means; the part that vanishes above 3.81)",
                part(Component::Perimeter).mean / g.mean,
                0.5,
            ));
        }
        if q > 3.81 {
            let (gp, gv) = (part(Component::Perimeter), part(Component::Volume));
            c.push(
                Check::below(format!("|G_p| / G at q_a0 = {q} (seed means)"), gp.mean.abs() / g.mean, 0.05).seeds(&gp),
            );
            c.push(
                Check::below(format!("|G_v| / G at q_a0 = {q} (seed means)"), gv.mean.abs() / g.mean, 0.05).seeds(&gv),
            );
            c.push(Check::resolved_above(format!("lateral part G_l/w0 at q_a0 = {q}"), &part(Component::Lateral)));
            above.push(g.mean);
        }
    }
    if above.len() > 1 {
        c.push(Check::below(
            "relative spread of the seed-mean G over the q_a0 above 3.81",
            relative_spread(&above),
            0.1,
        ));
    }
    Ok(c)
}

/// "G is finite" at one q_a0, from the seed ensemble's G/w0 and shear results: the seed mean
/// above the solid threshold [`RIGIDITY_THRESHOLD`] and resolved above [`Z`] se, and every
/// seed's fit resolving G (above 5 fit standard errors).
fn finite_modulus(q: f64, g: &SeedStats, sh: &[&ShearResult]) -> [Check; 3] {
    let resolved = stats(sh, |s| s.fit.g / s.fit.se_g);
    let least = resolved.min();
    [
        Check::above(format!("G/w0 at q_a0 = {q} (seed mean; solid threshold)"), g.mean, RIGIDITY_THRESHOLD).seeds(g),
        Check::resolved_above(format!("G/w0 at q_a0 = {q}"), g),
        Check::above(format!("G / its fit's standard error at q_a0 = {q} (every seed)"), least, 5.0).seeds(&resolved),
    ]
}

/// The number of interior local minima of Δw(ξ) over the strains, in order of ξ.
fn local_minima(sh: &ShearResult) -> usize {
    let mut pts: Vec<(f64, f64)> = sh.points.iter().map(|p| (p.xi, p.dw)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.windows(3).filter(|w| w[1].1 < w[0].1 && w[1].1 < w[2].1).count()
}

/// Claim 7 at 3.95: δw > 0 on every junction whose T1 could be carried out (at least half of the
/// sample), the mean barrier above 0.1 w0 (h0 = 1.5); at every height δw is roughly quadratic in
/// l (the log–log slope of δw/w0 against l/l0 within 3 standard errors plus 0.25 of 2); and the
/// prefactors `δw/w0 ÷ (l/l0)²` of the three heights agree within 3 combined standard errors,
/// while the unscaled prefactors `δw ÷ l²` differ by more than 50 %.
fn claim_7(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0) = (ev.preset, crate::units::w0(1.5));
    let b = barrier_of(ev.of(&MechanicsSweep::DISORDERED.barrier(p, 3.95))?)?;
    let done: Vec<_> = b.junctions.iter().filter(|j| j.refused.is_none()).collect();
    let min = done.iter().map(|j| j.dw4).fold(f64::INFINITY, f64::min);
    let (mean, _) = barrier_stats(b, None);
    let mut c = vec![
        Check::above(
            "fraction of sampled junctions carried through the T1",
            done.len() as f64 / b.junctions.len().max(1) as f64,
            0.5,
        ),
        Check::above("smallest δw/w0 at q_a0 = 3.95", min / w0, 0.0),
        Check::above("mean δw/w0 at q_a0 = 3.95", mean / w0, 0.1),
    ];
    let (mut scaled, mut raw) = (Vec::new(), Vec::new());
    for h0 in HEIGHTS {
        let (l0, w0) = (crate::units::l0(h0), crate::units::w0(h0));
        let b = barrier_of(ev.of(&MechanicsSweep { h0, ..MechanicsSweep::DISORDERED }.barrier(p, 3.95))?)?;
        let pts: Vec<(f64, f64)> = b
            .junctions
            .iter()
            .filter(|j| j.refused.is_none() && j.dw4 > 0.0 && j.length > 0.0)
            .map(|j| (j.length / l0, j.dw4 / w0))
            .collect();
        c.push(Check::above(
            format!("junctions with δw > 0 at h0 = {h0} (3 needed for a slope)"),
            pts.len() as f64,
            2.5,
        ));
        if pts.len() < 3 {
            continue;
        }
        let (slope, se) = line_fit(&pts.iter().map(|&(l, d)| (l.ln(), d.ln())).collect::<Vec<_>>());
        c.push(Check::below(
            format!("|log–log slope of δw on l − 2| at h0 = {h0} (slope {slope:.3}, bound 3 se + 0.25)"),
            (slope - 2.0).abs(),
            3.0 * se + 0.25,
        ));
        let a: Vec<f64> = pts.iter().map(|&(l, d)| d / (l * l)).collect();
        let m = crate::observables::MeanSd::of(a.iter().copied());
        scaled.push((h0, m.mean, m.sd / (a.len() as f64).sqrt()));
        raw.push(m.mean * w0 / (l0 * l0));
    }
    for i in 0..scaled.len() {
        for j in i + 1..scaled.len() {
            let ((hi, ai, si), (hj, aj, sj)) = (scaled[i], scaled[j]);
            c.push(Check::below(
                format!("|prefactor δw/w0 ÷ (l/l0)², h0 = {hi} − h0 = {hj}| (bound 3 combined se)"),
                (ai - aj).abs(),
                3.0 * si.hypot(sj),
            ));
        }
    }
    c.push(Check::above("relative spread of the unscaled prefactors δw ÷ l² over h0", relative_spread(&raw), 0.5));
    Ok(c)
}

/// Claim 8: at 3.95 and every height, the relation `w' − w = Ā (l² − l'²)` holds to 10 % of the
/// span of w' − w in the lateral-tension model and to 30 % in the full model, with l' falling
/// (rank correlation < −0.8) and w' − w rising (> 0.8) with l, and the mean l + l' of the two
/// models within 15 %.
fn claim_8(ev: &Evidence) -> Result<Vec<Check>> {
    let p = ev.preset;
    let mut c = Vec::new();
    for h0 in HEIGHTS {
        let s = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
        let full = T1Relation::of(barrier_of(ev.of(&s.barrier(p, 3.95))?)?, h0)?;
        let lateral = T1Relation::of(barrier_of(ev.of(&s.lateral_barrier(p, 3.95))?)?, h0)?;
        for (name, r, margin) in [("lateral-tension", &lateral, 0.1), ("full", &full, 0.3)] {
            c.push(Check::below(
                format!("relation residual / span, {name} model, h0 = {h0}"),
                r.residual / r.span,
                margin,
            ));
            c.push(Check::below(
                format!("rank correlation of l' with l, {name} model, h0 = {h0}"),
                r.rank_new_length,
                -0.8,
            ));
            c.push(Check::above(
                format!("rank correlation of w' − w with l, {name} model, h0 = {h0}"),
                r.rank_energy,
                0.8,
            ));
        }
        c.push(Check::below(
            format!("|mean (l + l') full / lateral-tension − 1|, h0 = {h0}"),
            (full.length_sum / lateral.length_sum - 1.0).abs(),
            0.15,
        ));
    }
    Ok(c)
}

/// Claim 9, on the seed ensemble (each height prepared from the same initial tissue): h0 times the
/// perimeter parts of G and of the mean barrier, less their values at 4.0, are positive (seed
/// means) at 3.0 and 3.4; h0 = 1 and h0 = 2 move their seed means by less than the seed-to-seed
/// standard deviation at h0 = 1.5 (the rule of claim 3), while the parts themselves (not
/// multiplied by h0) differ between h0 = 1 and 2, resolved by [`Z`] se of the paired differences.
fn claim_9(ev: &Evidence) -> Result<Vec<Check>> {
    // collapse[height][seed]
    let collapse = HEIGHTS
        .iter()
        .map(|&h0| {
            let m = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
            let sh = COLLAPSE_GRID.iter().map(|&q| ev.shears(m, q)).collect::<Result<Vec<_>>>()?;
            let b = COLLAPSE_GRID.iter().map(|&q| ev.barriers(m, q)).collect::<Result<Vec<_>>>()?;
            (0..SEEDS.len())
                .map(|k| {
                    let sh: Vec<_> = sh.iter().map(|v| v[k]).collect();
                    let b: Vec<_> = b.iter().map(|v| v[k]).collect();
                    PerimeterCollapse::of(h0, &COLLAPSE_GRID, &sh, &b)
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    let reference = HEIGHTS.iter().position(|&h| h == 1.5).context("h0 = 1.5 among the heights")?;
    let mut c = Vec::new();
    for (k, q) in COLLAPSE_GRID[..2].iter().enumerate() {
        for (name, part) in [("h0 ΔG_p", 0), ("h0 Δ⟨δw_p⟩", 1)] {
            let at = |h: usize| stats(&collapse[h], |x| if part == 0 { x.modulus[k] } else { x.barrier[k] });
            let least = (0..HEIGHTS.len()).map(|h| at(h).mean).fold(f64::INFINITY, f64::min);
            c.push(Check::above(format!("smallest seed-mean {name} over h0 at q_a0 = {q}"), least, 0.0));
            let x_ref = at(reference);
            for (h, h0) in HEIGHTS.iter().enumerate().filter(|&(h, _)| h != reference) {
                c.push(height_collapse(name, *h0, *q, &at(h), &x_ref));
            }
        }
        let raw = |h: usize| stats(&collapse[h], |x| x.modulus[k] / HEIGHTS[h]);
        c.push(Check::resolved_above(
            format!("ΔG_p(h0 = 1) − ΔG_p(h0 = 2), not rescaled, at q_a0 = {q}"),
            &SeedStats::paired(&raw(0).values, &raw(HEIGHTS.len() - 1).values),
        ));
    }
    Ok(c)
}

/// Claim 10, on the ordered tissue's seed ensemble: at every q_a0 of the grid the seed-mean G is
/// finite (above the solid threshold and resolved above [`Z`] se) and every seed's fit resolves
/// it (G above 5 fit standard errors); at 3.95 δw > 0 on every junction carried through the T1
/// on every seed, and at least half of each seed's sample is carried through.
fn claim_10(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0, o) = (ev.preset, crate::units::w0(1.5), MechanicsSweep::ORDERED);
    let mut c = Vec::new();
    for q in mech::grid(p) {
        let sh = ev.shears(o, q)?;
        let g = stats(&sh, |s| s.fit.g / w0);
        c.extend(finite_modulus(q, &g, &sh));
    }
    let barriers = ev.barriers(o, 3.95)?;
    let done = stats(&barriers, |b| {
        b.junctions.iter().filter(|j| j.refused.is_none()).count() as f64 / b.junctions.len().max(1) as f64
    });
    let smallest = stats(&barriers, |b| {
        b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| j.dw4).fold(f64::INFINITY, f64::min) / w0
    });
    c.push(
        Check::above("fraction of sampled junctions carried through the T1 (every seed)", done.min(), 0.5).seeds(&done),
    );
    c.push(Check::above("smallest δw/w0 at q_a0 = 3.95 (every seed)", smallest.min(), 0.0).seeds(&smallest));
    Ok(c)
}

/// Claim 11: the 2D APE model's G below 5 % of the 3D one from 3.95 on, above half of it at 3.0,
/// and the first q_a0 of the grid where it falls below 5 % lies above 3.8 (the transition is near
/// 3.81–3.9, not below); its mean barrier at 3.95 below 30 % of the 3D one and below a third of
/// its own at 3.6.
fn claim_11(ev: &Evidence) -> Result<Vec<Check>> {
    let p = ev.preset;
    let (d3, d2) = (MechanicsSweep::DISORDERED, MechanicsSweep::APE_2D);
    let mut c = Vec::new();
    let mut first_floppy = f64::INFINITY;
    for q in mech::grid(p) {
        let (g3, g2) = (shear_of(ev.of(&d3.shear(p, q))?)?.fit.g, shear_of(ev.of(&d2.shear(p, q))?)?.fit.g);
        if g2 / g3 < 0.05 {
            first_floppy = first_floppy.min(q);
        }
        if q >= 3.95 {
            c.push(Check::below(format!("G_2D / G_3D at q_a0 = {q}"), g2 / g3, 0.05));
        } else if q == 3.0 {
            c.push(Check::above("G_2D / G_3D at q_a0 = 3", g2 / g3, 0.5));
        }
    }
    c.push(Check::above("first q_a0 of the grid with G_2D / G_3D < 0.05", first_floppy, 3.8));
    let mean = |s: &MechanicsSweep, q: f64| -> Result<f64> {
        Ok(barrier_stats(barrier_of(ev.of(&s.barrier(p, q))?)?, None).0)
    };
    let (m3, m2, m2_low) = (mean(&d3, 3.95)?, mean(&d2, 3.95)?, mean(&d2, 3.6)?);
    c.push(Check::below("mean δw_2D / mean δw_3D at q_a0 = 3.95", m2 / m3, 0.3));
    c.push(Check::below("mean δw_2D at 3.95 / mean δw_2D at 3.6", m2 / m2_low, 1.0 / 3.0));
    Ok(c)
}

/// The 2D APE model's rigidity transition on the disordered tissue, located by bisection.
#[derive(Clone, Debug, Serialize)]
pub struct RigidityTransition {
    /// Seed of the disordered tissue (and of the scenes).
    pub seed: u64,
    /// Largest q_a0 found solid (G/w0 above [`Self::threshold`]).
    pub solid: f64,
    /// Smallest q_a0 found floppy.
    pub floppy: f64,
    /// The G/w0 that separates solid from floppy.
    pub threshold: f64,
    /// Every q_a0 evaluated, with its G/w0, in the order of evaluation.
    pub evaluated: Vec<(f64, f64)>,
}

impl RigidityTransition {
    /// The midpoint of the final bracket: the transition, to within half the bracket's width.
    pub fn estimate(&self) -> f64 {
        0.5 * (self.solid + self.floppy)
    }
}

/// The literature's rigidity transition of the disordered 2D vertex model, p0* ≈ 3.81 (Bi, Lopez,
/// Schwarz and Manning, Nature Physics 11, 1074 (2015)).
pub const P0_STAR_LITERATURE: f64 = 3.81;

/// Locates the 2D APE model's rigidity transition on the disordered tissue of the mechanics
/// figures (h0 = 1.5; `seed`, or the preset's own seed) by bisection on its shear modulus,
/// between a solid `lo` and a floppy `hi`, until the bracket is at most `2 tol` wide. A q_a0 is
/// solid when G/w0 exceeds `threshold`. `shear_modulus` runs (or looks up) the scene and returns
/// its G; q_a0 values are rounded to 1e-4 so that scenes are reproducible by hand.
pub fn rigidity_transition_2d(
    preset: Preset,
    seed: Option<u64>,
    lo: f64,
    hi: f64,
    tol: f64,
    threshold: f64,
    shear_modulus: &mut dyn FnMut(&Scene) -> Result<f64>,
) -> Result<RigidityTransition> {
    if !(lo < hi && tol > 0.0 && threshold > 0.0) {
        return Err(anyhow!(
            "the bisection needs lo < hi ({lo}, {hi}), tol > 0 ({tol}) and threshold > 0 ({threshold})"
        ));
    }
    let w0 = crate::units::w0(MechanicsSweep::APE_2D.h0);
    let mut protocol = MechanicsSweep::APE_2D.protocol(preset);
    protocol.seed = seed.unwrap_or(protocol.seed);
    let seed = protocol.seed;
    let mut evaluated = Vec::new();
    let mut g_of = |q: f64| -> Result<f64> {
        let g = shear_modulus(&MechanicsSweep::APE_2D.shear_with(&protocol, q))? / w0;
        evaluated.push((q, g));
        Ok(g)
    };
    if g_of(lo)? <= threshold {
        return Err(anyhow!("the 2D model is not solid at the lower end q_a0 = {lo}"));
    }
    if g_of(hi)? > threshold {
        return Err(anyhow!("the 2D model is still solid at the upper end q_a0 = {hi}"));
    }
    let (mut solid, mut floppy) = (lo, hi);
    while floppy - solid > 2.0 * tol {
        let mid = (0.5 * (solid + floppy) * 1e4).round() / 1e4;
        if mid <= solid || mid >= floppy {
            break;
        }
        if g_of(mid)? > threshold {
            solid = mid;
        } else {
            floppy = mid;
        }
    }
    Ok(RigidityTransition { seed, solid, floppy, threshold, evaluated })
}

/// The claims report as Markdown: one row per claim (statement, figures, checks passed, the
/// tightest check with its bound, verdict), every failing check listed below, and the 2D
/// rigidity transition per tissue.
pub fn report_markdown(
    preset: Preset,
    claims: &[Claim],
    transitions: &[RigidityTransition],
    provenance: &serde_json::Value,
) -> String {
    let mut s = String::new();
    s.push_str(&format!("# The paper's claims at the `{}` preset\n\n", preset.name()));
    s.push_str(
        "Each claim is a list of checks on the preset's runs (`src/claims.rs`); the table gives the number of checks\n",
    );
    s.push_str(
        "that hold and the tightest one (closest to its bound). `claims.json` beside this file has every check.\n\n",
    );
    s.push_str("| claim | the paper says | figures | checks | tightest check | measured | bound | verdict |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for c in claims {
        let passed = c.checks.iter().filter(|k| k.holds).count();
        let (what, measured, bound) = c
            .tightest()
            .map_or(("-".into(), "-".into(), "-".into()), |t| (cell(&t.what), short(t.measured), t.criterion()));
        s.push_str(&format!(
            "| {} | {} | {} | {passed}/{} | {what} | {measured} | {bound} | {} |\n",
            c.number,
            c.statement,
            c.figures,
            c.checks.len(),
            if c.holds() { "holds" } else { "**fails**" }
        ));
    }
    let failing: Vec<(u8, &Check)> = claims.iter().flat_map(|c| c.failures().map(move |k| (c.number, k))).collect();
    if !failing.is_empty() {
        s.push_str("\n## Failing checks\n\n| claim | check | measured | bound |\n| --- | --- | --- | --- |\n");
        for (n, k) in failing {
            s.push_str(&format!("| {n} | {} | {} | {} |\n", cell(&k.what), short(k.measured), k.criterion()));
        }
    }
    if !transitions.is_empty() {
        let est: Vec<f64> = transitions.iter().map(RigidityTransition::estimate).collect();
        let mean = est.iter().sum::<f64>() / est.len() as f64;
        let sd = (est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (est.len().max(2) - 1) as f64).sqrt();
        s.push_str("\n## The 2D APE model's rigidity transition\n\n");
        s.push_str(&format!(
            "Bisection on the shear modulus of the disordered mechanics tissue (h0 = 1.5), solid when G/w0 > {:e}, from \
             the bracket {:?}, on {} tissues (seeds): the transition is at q_a0 = {mean:.3} (mean; seed-to-seed sd {sd:.3}). \
             The literature's value for the disordered 2D vertex model is p0* ≈ {} (Bi et al. 2015).\n\n",
            transitions[0].threshold,
            RIGIDITY_BRACKET,
            transitions.len(),
            P0_STAR_LITERATURE
        ));
        s.push_str("| seed | solid at | floppy at | transition | G/w0 at the q_a0 evaluated |\n| --- | --- | --- | --- | --- |\n");
        for t in transitions {
            let evaluated: Vec<String> = t.evaluated.iter().map(|(q, g)| format!("{q}: {g:.3e}")).collect();
            s.push_str(&format!(
                "| {} | {} | {} | {:.4} ± {:.4} | {} |\n",
                t.seed,
                t.solid,
                t.floppy,
                t.estimate(),
                0.5 * (t.floppy - t.solid),
                evaluated.join(", ")
            ));
        }
    }
    s.push_str(&format!(
        "\n## Provenance\n\n```json\n{}\n```\n",
        serde_json::to_string_pretty(provenance).unwrap_or_default()
    ));
    s
}

/// G/w0 above which the 2D model counts as solid in [`rigidity_transition_2d`]. At the grid
/// points the floppy values are FIRE's residue (10⁻⁸–10⁻⁶ w0 at `converged`) and the solid ones
/// above 100 w0, so any threshold in between classifies them alike.
pub const RIGIDITY_THRESHOLD: f64 = 1e-3;

/// The bisection's target half-width in q_a0.
pub const RIGIDITY_TOLERANCE: f64 = 0.01;

/// The bracket the bisection starts from: solid and floppy for every tissue measured (the 2D
/// model's G/w0 is 775 at 3.8 and 10⁻⁸ at 4.0 on the `quick` and `converged` tissues).
pub const RIGIDITY_BRACKET: (f64, f64) = (3.8, 4.0);

/// What `monolayer claims` produced.
pub struct Report {
    /// Claims 1–11.
    pub claims: Vec<Claim>,
    /// The 2D model's rigidity transition, one per seed.
    pub transitions: Vec<RigidityTransition>,
    /// The Markdown report written.
    pub markdown: std::path::PathBuf,
    /// The JSON report written.
    pub json: std::path::PathBuf,
}

/// Evaluates the claims at `preset` on the runs of [`scenes`] (computed through `cache`, or only
/// read from it), locates the 2D rigidity transition on the tissues of [`SEEDS`], and writes `claims.md` and `claims.json` into `out`. `on_done` is called
/// as runs finish.
pub fn write_report(
    preset: Preset,
    cache: &crate::cache::RunCache,
    runs: crate::cache::Runs,
    out: &std::path::Path,
    on_done: &(dyn Fn(&Scene, crate::cache::Served) + Sync),
) -> Result<Report> {
    let scenes = scenes(preset);
    let results = runs.results(cache, &scenes, on_done, |missing| {
        anyhow!("{missing} of the {} runs the claims need are not in the cache", scenes.len())
    })?;
    let ev = Evidence::new(preset, &scenes, &results)?;
    let claims = evaluate(&ev)?;
    let mut transitions = Vec::new();
    for &seed in &SEEDS {
        let (lo, hi) = RIGIDITY_BRACKET;
        transitions.push(rigidity_transition_2d(
            preset,
            Some(seed),
            lo,
            hi,
            RIGIDITY_TOLERANCE,
            RIGIDITY_THRESHOLD,
            &mut |s| {
                let (r, served) = runs.result(cache, s)?;
                on_done(s, served);
                Ok(shear_of(&r)?.fit.g)
            },
        )?);
    }
    let prov = crate::provenance::Provenance::new(
        "claims",
        serde_json::json!({
            "preset": preset.name(),
            "runs": scenes.len(),
            "physics_version": crate::cache::PHYSICS_VERSION,
        }),
    )
    .to_json();
    std::fs::create_dir_all(out)?;
    let markdown = out.join("claims.md");
    let json = out.join("claims.json");
    let body = serde_json::json!({ "provenance": prov, "claims": claims, "rigidity_transition_2d": transitions });
    crate::io_util::write_atomic(&json, serde_json::to_string_pretty(&body)?.as_bytes())?;
    crate::io_util::write_atomic(&markdown, report_markdown(preset, &claims, &transitions, &prov).as_bytes())?;
    Ok(Report { claims, transitions, markdown, json })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_print_short_and_slack_measures_the_margin() {
        assert_eq!(short(0.02), "0.02");
        assert_eq!(short(0.068443856), "0.06844");
        assert_eq!(short(1e-9), "1e-9");
        assert_eq!(short(50.0), "50");
        assert_eq!(short(1.0 / 3.0), "0.3333");
        assert_eq!(short(-6.372e-10), "-6.372e-10");
        let c = Check::above("x", 0.03, 0.02);
        assert!(c.holds && (c.slack() - 0.5).abs() < 1e-12 && c.criterion() == "> 0.02");
        let c = Check::below("|x|", 0.03, 0.02);
        assert!(!c.holds && (c.slack() + 0.5).abs() < 1e-12 && c.criterion() == "< 0.02");
        assert_eq!(cell("|a| b"), "\\|a\\| b");
    }
}

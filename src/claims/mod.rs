//! The paper's eleven claims, each as checks evaluated on the runs of the figures at a preset.
//!
//! One implementation of every criterion, used by the claims tests (at `quick`, in CI) and by
//! `monolayer claims` (the report `claims.md` / `claims.json` beside a preset's figures). A claim
//! has two lists of [`Check`]s (a measured number, the bound it must respect, whether it does):
//!
//! - **as the paper states it** ([`Claim::checks`]): the statement in the paper's words, at the
//!   resolution its figure draws, each bound with its reason in docs/model.md §8. The claim's
//!   verdict is theirs.
//! - **beyond the paper** ([`Claim::beyond`]): sharper tests the data allow (the precision of
//!   1024-cell seed ensembles, one prefactor for every junction, the literature's p0*, the
//!   linear-response modulus beside the harmonic fit). A failure there is a finding about the
//!   model, not a verdict on the paper.
//!
//! **Margins.** A disordered tissue is one draw: its mean shape index, shear modulus or Lewis
//! slope moves from seed to seed by more than any longer run changes it. Claims about the
//! disordered tissue's shapes (1, 3, 4, 5), its shear modulus (6), the height collapse of the
//! mechanics (9), the ordered tissue's (2, 4, 10) and the 2D transition (11) are evaluated on the
//! seed ensemble [`SEEDS`] (the figures' tissue and two more, prepared identically), with
//! margins from that ensemble's noise ([`crate::analysis::statistics`]): *A differs from B* when
//! the seed mean of the seed-paired difference exceeds [`Z`] = 3 of its standard errors;
//! *never* and *on every junction* on every seed. The barrier claims (7, 8) use the standard
//! errors of their junction samples. No margin is tuned to a preset, and no bound is fitted to
//! the data it judges.
//!
//! The matched 2D model's rigidity transition (claim 11) is located on the claims' tissues by
//! the bisections of [`crate::studies::rigidity`] (adaptive: [`next_runs`] lists the runs each
//! round needs).
//!
//! A claim reads its runs by [`RunKey`] from the [`Evidence`] (`runs.rs`: the keyed list the
//! claims' scenes are built from); the checks are in `shapes.rs` (claims 1–5) and `mechanics.rs`
//! (6–11), the report (`claims.md`, `claims.json`) in `report.rs`.

mod mechanics;
mod report;
mod runs;
mod shapes;

pub use report::{report_markdown, write_report, Report};
pub use runs::{
    expected_runs, keys, next_runs, polish_relaxation, polished_ordered, scenes, transition_study, Evidence,
    NotInPreset, RunKey, TARGET,
};

use crate::analysis::statistics::SeedStats;
use anyhow::Result;
use serde::Serialize;

/// The heights of Fig. 1 f, g and Fig. 3 (claims 3, 8, 9).
pub const HEIGHTS: [f64; 3] = [1.0, 1.5, 2.0];

/// The q_a0 values of the claim-9 collapse; the last is the reference subtracted from the others.
pub const COLLAPSE_GRID: [f64; 3] = [3.0, 3.4, 4.0];

/// The tissues (seeds of the disorder protocol and of the runs) of every seed ensemble
/// ([`crate::studies::ENSEMBLE_SEEDS`]: the figures' tissue and the next two). The 2D rigidity
/// transition is located on the same ones.
pub const SEEDS: [u64; 3] = crate::studies::ENSEMBLE_SEEDS;

/// How many standard errors of the seed ensemble a difference must exceed to count as resolved.
pub const Z: f64 = 3.0;

/// G/w0 above which a tissue's harmonic-fit G counts as finite (claims 6, 10). At the grid
/// points the 2D model's floppy values are FIRE's residue (10⁻⁸–10⁻⁶ w0) and the solid ones
/// above 100 w0, so any threshold in between classifies them alike.
pub const RIGIDITY_THRESHOLD: f64 = 1e-3;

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
        format!("{} {}", self.relation, report::short(self.bound))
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

/// A claim of the paper, its checks as the paper states it, and the sharper ones beyond it.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// Its number (1–11).
    pub number: u8,
    /// The paper's statement, in short.
    pub statement: &'static str,
    /// The figures it rests on.
    pub figures: &'static str,
    /// The checks of the statement as the paper makes it: the claim's verdict.
    pub checks: Vec<Check>,
    /// Checks sharper than the paper's statement: their failures are findings.
    pub beyond: Vec<Check>,
    /// Why the claim could not be evaluated at the preset (its grid lacks a state the claim is
    /// about, e.g. q_a0 = 1.5 at `smoke`); `None` when it was. An unevaluated claim has no checks
    /// and neither holds nor fails.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_evaluated: Option<String>,
}

impl Claim {
    /// Whether the claim was evaluated and every check of the paper's statement holds.
    pub fn holds(&self) -> bool {
        self.not_evaluated.is_none() && self.checks.iter().all(|c| c.holds)
    }

    /// Whether the claim was evaluated and a check of the paper's statement fails.
    pub fn fails(&self) -> bool {
        self.not_evaluated.is_none() && !self.holds()
    }

    /// The verdict in one word: `holds`, `fails` or `not evaluated`.
    pub fn verdict(&self) -> &'static str {
        match (self.not_evaluated.is_some(), self.holds()) {
            (true, _) => "not evaluated",
            (false, true) => "holds",
            (false, false) => "fails",
        }
    }

    /// The check closest to (or furthest past) its bound, of `checks`.
    pub fn tightest_of(checks: &[Check]) -> Option<&Check> {
        checks.iter().min_by(|a, b| a.slack().total_cmp(&b.slack()))
    }

    /// The paper's check closest to (or furthest past) its bound.
    pub fn tightest(&self) -> Option<&Check> {
        Self::tightest_of(&self.checks)
    }

    /// The paper's checks that fail.
    pub fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.holds)
    }

    /// The checks beyond the paper that fail: the findings.
    pub fn findings(&self) -> impl Iterator<Item = &Check> {
        self.beyond.iter().filter(|c| !c.holds)
    }
}

/// The paper's statements (claims 1–11), with the figures each rests on.
pub const STATEMENTS: [(&str, &str); 11] = [
    (
        "Disordered tissue: mean q_a < mean q_b below q_a0 ≈ 3.81, equal near 3.81, q_a > q_b above, where q_a follows q_a0.",
        "Fig. 1 d, e",
    ),
    ("Ordered tissue: the regular honeycomb (q_a = q_b = 3.722) up to q_a0 ≈ 3.72, q_a > q_b above.", "Fig. 1 d, e"),
    ("The mean shape indices at h0 = 1, 1.5 and 2 collapse (\"well\") at equal q_a0.", "Fig. 1 f, g"),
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
        "After the T1 completes, w' − w and l' follow the relations of the lateral-tension (surface-tension) model.",
        "Fig. S7",
    ),
    ("h0 times the non-constant perimeter parts of G and of δw collapses the three heights.", "Fig. S9"),
    ("The ordered tissue is solid too: finite G, positive barriers.", "Fig. S10"),
    (
        "The matched 2D APE model has the rigidity transition near s0 ≈ 3.81–3.9 (its own target shape index): its G and T1 barriers vanish above it, while the 3D ones do not.",
        "Fig. 3 b, d",
    ),
];

/// `f` of every run, as a seed ensemble.
fn stats<T>(runs: &[T], f: impl Fn(&T) -> f64) -> SeedStats {
    SeedStats::of(runs.iter().map(f).collect())
}

/// A claim's checks: as the paper states it, and beyond.
type Checks = (Vec<Check>, Vec<Check>);

/// A claim's evaluation on the evidence.
type ClaimFn = fn(&Evidence) -> Result<Checks>;

/// Evaluates claims 1–11 on the runs of [`scenes`] at the evidence's preset. A claim whose run
/// the preset lacks ([`NotInPreset`]) is reported as not evaluated, with the reason; any other
/// error is returned.
pub fn evaluate(ev: &Evidence) -> Result<Vec<Claim>> {
    let claims: [ClaimFn; 11] = [
        shapes::claim_1,
        shapes::claim_2,
        shapes::claim_3,
        shapes::claim_4,
        shapes::claim_5,
        mechanics::claim_6,
        mechanics::claim_7,
        mechanics::claim_8,
        mechanics::claim_9,
        mechanics::claim_10,
        mechanics::claim_11,
    ];
    claims
        .into_iter()
        .zip(STATEMENTS)
        .enumerate()
        .map(|(k, (claim, (statement, figures)))| {
            let number = k as u8 + 1;
            let (checks, beyond, not_evaluated) = match claim(ev) {
                Ok((checks, beyond)) => (checks, beyond, None),
                Err(e) => match e.downcast_ref::<NotInPreset>() {
                    Some(missing) => (Vec::new(), Vec::new(), Some(missing.to_string())),
                    None => return Err(e.context(format!("claim {number}"))),
                },
            };
            Ok(Claim { number, statement, figures, checks, beyond, not_evaluated })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slack_measures_the_margin() {
        let c = Check::above("x", 0.03, 0.02);
        assert!(c.holds && (c.slack() - 0.5).abs() < 1e-12 && c.criterion() == "> 0.02");
        let c = Check::below("|x|", 0.03, 0.02);
        assert!(!c.holds && (c.slack() + 0.5).abs() < 1e-12 && c.criterion() == "< 0.02");
    }
}

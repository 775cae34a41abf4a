//! The paper's eleven claims, each as a criterion evaluated on the runs of the figures at a preset.
//!
//! One implementation of every criterion, used by the claims tests (at `quick`, in CI) and by
//! `monolayer claims` (the report `claims.md` / `claims.json` beside a preset's figures). A claim
//! is a list of [`Check`]s: a measured number, the bound it must respect, and whether it does.
//! The margins are stated with each check; they are fixed by what the paper says (e.g. "equal
//! near 3.81" as a difference below 0.03 in q), not tuned to a preset.
//!
//! Besides the claims, [`rigidity_transition_2d`] locates the matched 2D APE model's rigidity
//! transition on the disordered tissue by bisection on its shear modulus.

use crate::figures::figs_mech::PerimeterCollapse;
use crate::figures::mech::{self, barrier_of, barrier_stats, shear_of, MechanicsSweep, T1Relation};
use crate::figures::sweep::{self, ShapeSweep};
use crate::figures::{fig1hi, Preset};
use crate::observables::lewis_laws;
use crate::scene::{RunResult, Scene, TissueSource};
use crate::terms::{ApeParams, MonolayerParams};
use anyhow::{anyhow, Result};
use serde::Serialize;

/// The heights of Fig. 1 f, g and Fig. 3 (claims 3, 8, 9).
pub const HEIGHTS: [f64; 3] = [1.0, 1.5, 2.0];

/// The q_a0 values of the claim-9 collapse; the last is the reference subtracted from the others.
pub const COLLAPSE_GRID: [f64; 3] = [3.0, 3.4, 4.0];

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
}

impl Check {
    /// `measured > bound`.
    pub fn above(what: impl Into<String>, measured: f64, bound: f64) -> Self {
        Self { what: what.into(), measured, relation: ">", bound, holds: measured > bound }
    }

    /// `measured < bound`.
    pub fn below(what: impl Into<String>, measured: f64, bound: f64) -> Self {
        Self { what: what.into(), measured, relation: "<", bound, holds: measured < bound }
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

/// The scenes the claims need at a preset (all of them runs of the paper's figures).
pub fn scenes(preset: Preset) -> Vec<Scene> {
    let mut all: Vec<Scene> = Vec::new();
    let mut add = |s: Scene| {
        if !all.contains(&s) {
            all.push(s);
        }
    };
    for id in ["fig1de", "fig1fg", "fig1hi"] {
        let def = crate::figures::figure(id).expect("a registered figure");
        for s in (def.scenes)(preset) {
            add(s);
        }
    }
    for s in mechanics_scenes(preset) {
        add(s);
    }
    all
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

/// Claim 1: below 3.5 q_b − q_a > 0.02; at 3.81 |q_a − q_b| < 0.03; from 3.95 on q_a − q_b > 0.05
/// and |q_a − q_a0| < 0.02.
fn claim_1(ev: &Evidence) -> Result<Vec<Check>> {
    let dis = ShapeSweep::DISORDERED;
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let r = ev.shape(dis, q)?;
        let (qa, qb) = (r.shape.qa.mean, r.shape.qb.mean);
        if q <= 3.5 {
            c.push(Check::above(format!("q_b − q_a at q_a0 = {q}"), qb - qa, 0.02));
        } else if q == 3.81 {
            c.push(Check::below("|q_a − q_b| at q_a0 = 3.81", (qa - qb).abs(), 0.03));
        } else if q >= 3.95 {
            c.push(Check::above(format!("q_a − q_b at q_a0 = {q}"), qa - qb, 0.05));
            c.push(Check::below(format!("|q_a − q_a0| at q_a0 = {q}"), (qa - q).abs(), 0.02));
        }
    }
    Ok(c)
}

/// Claim 2: up to 3.72 both indices within 1e-4 of the hexagon's; from 3.81 on q_a − q_b > 0.05.
fn claim_2(ev: &Evidence) -> Result<Vec<Check>> {
    let (ord, hex) = (ShapeSweep::ORDERED, hexagon_index());
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let r = ev.shape(ord, q)?;
        let (qa, qb) = (r.shape.qa.mean, r.shape.qb.mean);
        if q <= 3.72 {
            let off = (qa - hex).abs().max((qb - hex).abs());
            c.push(Check::below(format!("max |q − 3.7224| at q_a0 = {q}"), off, 1e-4));
        } else if q >= 3.81 {
            c.push(Check::above(format!("q_a − q_b at q_a0 = {q}"), qa - qb, 0.05));
        }
    }
    Ok(c)
}

/// Claim 3: at every q_a0, the spread of the mean index over the three heights is below the
/// smallest cell-to-cell standard deviation (the scale on which Fig. 1 f, g tell curves apart),
/// and below 0.1.
fn claim_3(ev: &Evidence) -> Result<Vec<Check>> {
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let runs = HEIGHTS
            .iter()
            .map(|&h0| ev.shape(ShapeSweep { h0, ..ShapeSweep::DISORDERED }, q))
            .collect::<Result<Vec<_>>>()?;
        for (side, name) in [(0, "q_a"), (1, "q_b")] {
            let (m, sd): (Vec<f64>, Vec<f64>) = runs
                .iter()
                .map(|r| if side == 0 { (r.shape.qa.mean, r.shape.qa.sd) } else { (r.shape.qb.mean, r.shape.qb.sd) })
                .unzip();
            let spread =
                m.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - m.iter().cloned().fold(f64::INFINITY, f64::min);
            let scale = sd.iter().cloned().fold(f64::INFINITY, f64::min).min(0.1);
            c.push(Check::below(format!("spread of mean {name} over h0 at q_a0 = {q} (bound: min sd)"), spread, scale));
        }
    }
    Ok(c)
}

/// Claim 4: disordered, the 3D energy per cell below the 2D one (same protocol, constant C
/// added) by at least 0.5 % at q_a0 = 1.5–3 and 3.95–4, and below it at every q_a0 between;
/// ordered, equal to the exact hexagon to
/// 1e-9 (relative) up to 3.72, lower than the exact 2D value above (by 1e-4 below 3.81, where the
/// 2D value is still the hexagon's, and by 0.5 % from 3.81 on, where it is C).
fn claim_4(ev: &Evidence) -> Result<Vec<Check>> {
    let per_cell = |r: &RunResult| r.energy / r.state.cells.len() as f64;
    let (dis, ord) = (ShapeSweep::DISORDERED, ShapeSweep::ORDERED);
    let mut c = Vec::new();
    for q in sweep::grid(ev.preset) {
        let (r3, r2) = (ev.shape(dis, q)?, ev.shape(fig1hi::APE_2D, q)?);
        let n = r2.state.cells.len();
        let p = MonolayerParams { kp: 10.0, kv: 100.0, qa0: q };
        let w2 = per_cell(r2) + ApeParams::constant(&p, r2.state.h0, n) / n as f64;
        let gap = (w2 - per_cell(r3)) / w2;
        // "Lower at small and large q_a0" by a margin; "never above" everywhere between.
        if [1.5, 2.0, 2.5, 3.0, 3.95, 4.0].contains(&q) {
            c.push(Check::above(format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q}"), gap, 5e-3));
        } else {
            c.push(Check::above(format!("(W_2D − W_3D)/W_2D, disordered, q_a0 = {q} (never above)"), gap, 0.0));
        }
    }
    for q in sweep::grid(ev.preset) {
        let s = ord.scene(ev.preset, q);
        let r3 = ev.of(&s)?;
        let TissueSource::Disorder(d) = &s.tissue else {
            return Err(anyhow!("the ordered sweep starts from a disorder-protocol tissue"));
        };
        let w2 = fig1hi::ordered_ape_energy_per_cell(&s.model, d.nx, d.ny, r3.state.h0)?;
        let gap = (w2 - per_cell(r3)) / w2;
        if q <= 3.72 {
            c.push(Check::below(format!("|W_2D − W_3D|/W_2D, ordered, q_a0 = {q}"), gap.abs(), 1e-9));
        } else {
            let margin = if q < 3.81 { 1e-4 } else { 5e-3 };
            c.push(Check::above(format!("(W_2D − W_3D)/W_2D, ordered, q_a0 = {q}"), gap, margin));
        }
    }
    Ok(c)
}

/// Claim 5: the Lewis-law slopes of the disordered tissue: apical > 0 and basal < 0 at 3.0;
/// apical < 0 and basal > 0 at 3.95; at 3.81 both below a quarter of their size at 3.0; apical n0
/// within 0.5 of 3 at 1.5 and, interpolated linearly between the grid points around 2.1, within
/// 0.5 of 2 there.
fn claim_5(ev: &Evidence) -> Result<Vec<Check>> {
    let dis = ShapeSweep::DISORDERED;
    let law = |q: f64| -> Result<_> { Ok(lewis_laws(&ev.shape(dis, q)?.state.clone().into_tissue()?)) };
    let (a3, b3) = law(3.0)?;
    let (a95, b95) = law(3.95)?;
    let (a81, b81) = law(3.81)?;
    let mut c = vec![
        Check::above("apical slope at q_a0 = 3", a3.slope, 0.0),
        Check::below("basal slope at q_a0 = 3", b3.slope, 0.0),
        Check::below("apical slope at q_a0 = 3.95", a95.slope, 0.0),
        Check::above("basal slope at q_a0 = 3.95", b95.slope, 0.0),
        Check::below("|apical slope at 3.81| / |apical slope at 3|", (a81.slope / a3.slope).abs(), 0.25),
        Check::below("|basal slope at 3.81| / |basal slope at 3|", (b81.slope / b3.slope).abs(), 0.25),
        Check::below("|apical n0 − 3| at q_a0 = 1.5", (law(1.5)?.0.n0 - 3.0).abs(), 0.5),
    ];
    let grid = sweep::grid(ev.preset);
    let lo = grid.iter().cloned().filter(|&q| q <= 2.1).fold(f64::NAN, f64::max);
    let hi = grid.iter().cloned().filter(|&q| q >= 2.1).fold(f64::NAN, f64::min);
    if lo.is_finite() && hi.is_finite() {
        let (n_lo, n_hi) = (law(lo)?.0.n0, law(hi)?.0.n0);
        let n = if hi > lo { n_lo + (n_hi - n_lo) * (2.1 - lo) / (hi - lo) } else { n_lo };
        c.push(Check::below(format!("|apical n0 − 2| at q_a0 = 2.1 (from {lo} and {hi})"), (n - 2.0).abs(), 0.5));
    }
    Ok(c)
}

/// Claim 6, at h0 = 1.5 on the disordered 3D tissue: Δw(ξ) at 3.95 has a single minimum; G
/// above 50 w0 and 5 standard errors at every q_a0; above 3.81 G is nearly constant (relative
/// spread over the grid points above 3.81 below 10 %), its perimeter and volume parts vanish
/// (each below 5 % of G, where at 3.0 the perimeter part is more than half of G) and the lateral
/// part stays finite (above 50 w0).
fn claim_6(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0) = (ev.preset, crate::protocols::mechanics::w0(1.5));
    let mut c = Vec::new();
    let shear = |q: f64| shear_of(ev.of(&MechanicsSweep::DISORDERED.shear(p, q))?);
    let minima = local_minima(shear(3.95)?);
    c.push(Check::above("local minima of Δw(ξ) at q_a0 = 3.95 (at least one)", minima as f64, 0.5));
    c.push(Check::below("local minima of Δw(ξ) at q_a0 = 3.95 (at most one)", minima as f64, 1.5));
    let mut above = Vec::new();
    for q in mech::grid(p) {
        let sh = shear(q)?;
        let f = &sh.fit;
        c.push(Check::above(format!("G/w0 at q_a0 = {q}"), f.g / w0, 50.0));
        c.push(Check::above(format!("G / its standard error at q_a0 = {q}"), f.g / f.se_g, 5.0));
        // A model without the term has no such part: NaN, which fails every check.
        let part = |term: &str| -> Result<f64> {
            Ok(sh.terms.iter().position(|t| t == term).map_or(f64::NAN, |k| sh.term_fits[k].g))
        };
        if q == 3.0 {
            c.push(Check::above(
                "G_p / G at q_a0 = 3 (the part that vanishes above 3.81)",
                part("perimeter")? / f.g,
                0.5,
            ));
        }
        if q > 3.81 {
            c.push(Check::below(format!("|G_p| / G at q_a0 = {q}"), part("perimeter")?.abs() / f.g, 0.05));
            c.push(Check::below(format!("|G_v| / G at q_a0 = {q}"), part("volume")?.abs() / f.g, 0.05));
            c.push(Check::above(format!("lateral part G_l/w0 at q_a0 = {q}"), part("lateral")? / w0, 50.0));
            above.push(f.g);
        }
    }
    if above.len() > 1 {
        c.push(Check::below("relative spread of G over the q_a0 above 3.81", relative_spread(&above), 0.1));
    }
    Ok(c)
}

/// The number of interior local minima of Δw(ξ) over the strains, in order of ξ.
fn local_minima(sh: &crate::protocols::mechanics::ShearResult) -> usize {
    let mut pts: Vec<(f64, f64)> = sh.points.iter().map(|p| (p.xi, p.dw)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.windows(3).filter(|w| w[1].1 < w[0].1 && w[1].1 < w[2].1).count()
}

/// `(max − min) / mean`.
fn relative_spread(v: &[f64]) -> f64 {
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    (hi - lo) / (v.iter().sum::<f64>() / v.len() as f64)
}

/// A least-squares line `y = a + b x` with the standard error of its slope.
fn line_fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let b = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let rss: f64 = pts.iter().map(|p| (p.1 - my - b * (p.0 - mx)).powi(2)).sum();
    (b, (rss / (n - 2.0).max(1.0) / sxx).sqrt())
}

/// Claim 7 at 3.95: δw > 0 on every junction whose T1 could be carried out (at least half of the
/// sample), the mean barrier above 0.1 w0 (h0 = 1.5); at every height δw is roughly quadratic in
/// l (the log–log slope of δw/w0 against l/l0 within 3 standard errors plus 0.25 of 2); and the
/// prefactors `δw/w0 ÷ (l/l0)²` of the three heights agree within 3 combined standard errors,
/// while the unscaled prefactors `δw ÷ l²` differ by more than 50 %.
fn claim_7(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0) = (ev.preset, crate::protocols::mechanics::w0(1.5));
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
        let (l0, w0) = (crate::protocols::mechanics::l0(h0), crate::protocols::mechanics::w0(h0));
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

/// Claim 9: h0 times the perimeter parts of G and of the mean barrier, less their values at 4.0,
/// agree between the heights to 1 % (relative spread) at 3.0 and 3.4, while the parts themselves
/// differ (relative spread above 0.5).
fn claim_9(ev: &Evidence) -> Result<Vec<Check>> {
    let p = ev.preset;
    let collapse = HEIGHTS
        .iter()
        .map(|&h0| {
            let s = MechanicsSweep { h0, ..MechanicsSweep::DISORDERED };
            let sh = COLLAPSE_GRID.iter().map(|&q| shear_of(ev.of(&s.shear(p, q))?)).collect::<Result<Vec<_>>>()?;
            let b = COLLAPSE_GRID.iter().map(|&q| barrier_of(ev.of(&s.barrier(p, q))?)).collect::<Result<Vec<_>>>()?;
            PerimeterCollapse::of(h0, &COLLAPSE_GRID, &sh, &b)
        })
        .collect::<Result<Vec<_>>>()?;
    let spread = relative_spread;
    let mut c = Vec::new();
    for (k, q) in COLLAPSE_GRID[..2].iter().enumerate() {
        let g: Vec<f64> = collapse.iter().map(|x| x.modulus[k]).collect();
        let b: Vec<f64> = collapse.iter().map(|x| x.barrier[k]).collect();
        let raw: Vec<f64> = g.iter().zip(HEIGHTS).map(|(x, h0)| x / h0).collect();
        c.push(Check::above(
            format!("smallest h0 ΔG_p and h0 Δ⟨δw_p⟩ at q_a0 = {q}"),
            g.iter().chain(&b).cloned().fold(f64::INFINITY, f64::min),
            0.0,
        ));
        c.push(Check::above(
            format!("relative spread of ΔG_p over h0 (not rescaled) at q_a0 = {q}"),
            spread(&raw),
            0.5,
        ));
        c.push(Check::below(format!("relative spread of h0 ΔG_p over h0 at q_a0 = {q}"), spread(&g), 0.01));
        c.push(Check::below(format!("relative spread of h0 Δ⟨δw_p⟩ over h0 at q_a0 = {q}"), spread(&b), 0.01));
    }
    Ok(c)
}

/// Claim 10: the ordered tissue's G above 50 w0 and 5 standard errors at every q_a0 of the grid,
/// and δw > 0 on every junction carried through the T1 at 3.95 (at least half of the sample).
fn claim_10(ev: &Evidence) -> Result<Vec<Check>> {
    let (p, w0, o) = (ev.preset, crate::protocols::mechanics::w0(1.5), MechanicsSweep::ORDERED);
    let mut c = Vec::new();
    for q in mech::grid(p) {
        let f = &shear_of(ev.of(&o.shear(p, q))?)?.fit;
        c.push(Check::above(format!("G/w0 at q_a0 = {q}"), f.g / w0, 50.0));
        c.push(Check::above(format!("G / its standard error at q_a0 = {q}"), f.g / f.se_g, 5.0));
    }
    let b = barrier_of(ev.of(&o.barrier(p, 3.95))?)?;
    let done: Vec<_> = b.junctions.iter().filter(|j| j.refused.is_none()).collect();
    c.push(Check::above(
        "fraction of sampled junctions carried through the T1",
        done.len() as f64 / b.junctions.len().max(1) as f64,
        0.5,
    ));
    c.push(Check::above(
        "smallest δw/w0 at q_a0 = 3.95",
        done.iter().map(|j| j.dw4).fold(f64::INFINITY, f64::min) / w0,
        0.0,
    ));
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
    let w0 = crate::protocols::mechanics::w0(MechanicsSweep::APE_2D.h0);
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

/// Tissues the transition is located on: the mechanics figures' seed and the next ones.
pub const RIGIDITY_SEEDS: u64 = 3;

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
/// read from it), locates the 2D rigidity transition on [`RIGIDITY_SEEDS`] tissues, and writes `claims.md` and `claims.json` into `out`. `on_done` is called
/// as runs finish.
pub fn write_report(
    preset: Preset,
    cache: &crate::cache::RunCache,
    runs: crate::figures::Runs,
    out: &std::path::Path,
    on_done: &(dyn Fn(&Scene, crate::cache::Served) + Sync),
) -> Result<Report> {
    let scenes = scenes(preset);
    let results = runs.results(cache, &scenes, on_done, |missing| {
        anyhow!("{missing} of the {} runs the claims need are not in the cache", scenes.len())
    })?;
    let ev = Evidence::new(preset, &scenes, &results)?;
    let claims = evaluate(&ev)?;
    let base = MechanicsSweep::APE_2D.protocol(preset).seed;
    let mut transitions = Vec::new();
    for seed in base..base + RIGIDITY_SEEDS {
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

//! The claims report, `claims.md` and `claims.json`: in Markdown one row per claim with both
//! verdicts (as the paper states it, and beyond it), the failing checks of each kind, and the 2D
//! rigidity transition per tissue.

use super::{Check, Claim, SEEDS};
use crate::scene::Scene;
use crate::studies::rigidity::{s0_of, Criterion, Transition};
use crate::studies::Preset;
use anyhow::Result;

/// A number in at most 4 significant digits: plain between 10⁻³ and 10⁴, else in e-notation.
pub(super) fn short(x: f64) -> String {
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

/// `held/total` of a list of checks.
fn tally(checks: &[Check]) -> String {
    format!("{}/{}", checks.iter().filter(|k| k.holds).count(), checks.len())
}

/// The rows of a table of checks: claim, check, measured, bound.
fn rows<'a>(s: &mut String, checks: impl Iterator<Item = (u8, &'a Check)>) {
    s.push_str("| claim | check | measured | bound |\n| --- | --- | --- | --- |\n");
    for (n, k) in checks {
        s.push_str(&format!("| {n} | {} | {} | {} |\n", cell(&k.what), short(k.measured), k.criterion()));
    }
}

/// The claims report as Markdown: one row per claim (statement, figures, the verdict and its
/// tightest check as the paper states it, the checks beyond it), the failing checks of each
/// kind, and the 2D rigidity transition per tissue and criterion.
pub fn report_markdown(
    preset: Preset,
    claims: &[Claim],
    transitions: &[Transition],
    provenance: &serde_json::Value,
) -> String {
    let mut s = String::new();
    s.push_str(&format!("# The paper's claims at the `{}` preset\n\n", preset.name()));
    s.push_str(
        "Each claim is checked twice on the preset's runs (`src/claims/`, the bounds' reasons in `docs/model.md` §8): \
         **as the paper states it**, at the resolution its figure draws (the claim's verdict), and **beyond the \
         paper**, with tests sharper than its statement that the data allow (their failures are findings about the \
         model, not verdicts on the paper). The table gives the checks that hold and the paper's tightest one; \
         `claims.json` beside this file has every check with its per-seed values.\n\n",
    );
    if preset == Preset::Smoke {
        s.push_str(
            "At `smoke` (12 × 12 tissues disordered for t = 10, two-point grids, seconds per run) the report tests \
             the pipeline: its verdicts are not evidence about the paper.\n\n",
        );
    }
    s.push_str(
        "| claim | the paper says | figures | as the paper states it | tightest check | measured | bound | beyond the paper |\n",
    );
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for c in claims {
        s.push_str(&claim_row(c));
    }
    if claims.iter().any(|c| c.not_evaluated.is_some()) {
        s.push_str(&format!("\n## Claims the `{}` preset cannot evaluate\n\n", preset.name()));
        for c in claims {
            if let Some(why) = &c.not_evaluated {
                s.push_str(&format!("- claim {}: {}.\n", c.number, why));
            }
        }
    }
    if claims.iter().any(|c| c.fails()) {
        s.push_str("\n## Failing checks of the paper's statements\n\n");
        rows(&mut s, claims.iter().flat_map(|c| c.failures().map(move |k| (c.number, k))));
    }
    if claims.iter().any(|c| c.findings().next().is_some()) {
        s.push_str("\n## Findings beyond the paper: the sharper checks that fail\n\n");
        rows(&mut s, claims.iter().flat_map(|c| c.findings().map(move |k| (c.number, k))));
    }
    if !transitions.is_empty() {
        s.push_str(&transitions_section(transitions));
    }
    s.push_str(&format!(
        "\n## Provenance\n\n```json\n{}\n```\n",
        serde_json::to_string_pretty(provenance).unwrap_or_default()
    ));
    s
}

/// A claim's row of the report's table.
fn claim_row(c: &Claim) -> String {
    let (what, measured, bound) = c
        .tightest()
        .map_or(("-".into(), "-".into(), "-".into()), |t| (cell(&t.what), short(t.measured), t.criterion()));
    let verdict = match c.verdict() {
        "fails" => "**fails**".to_string(),
        v => v.to_string(),
    };
    let beyond = if c.beyond.is_empty() {
        "-".to_string()
    } else if c.findings().next().is_none() {
        format!("holds ({})", tally(&c.beyond))
    } else {
        format!("findings ({})", tally(&c.beyond))
    };
    format!(
        "| {} | {} | {} | {verdict} ({}) | {what} | {measured} | {bound} | {beyond} |\n",
        c.number,
        c.statement,
        c.figures,
        tally(&c.checks)
    )
}

/// The report's section on the 2D model's rigidity transition: the bisections per seed and
/// criterion, and their seed statistics.
fn transitions_section(transitions: &[Transition]) -> String {
    let mut s = String::new();
    s.push_str("\n## The 2D APE model's rigidity transition\n\n");
    s.push_str(&format!(
        "Bisection in q_a0 on the linear-response G (solid while G/(N w0) > {:e}) and on the zero modes of the \
         Hessian (solid while it has none but the translations), on the disordered mechanics tissues (144 cells, \
         h0 = 1.5) of seeds {SEEDS:?}, reported in the 2D model's own target shape index s0 = q_a0 − \
         h0^(3/2)/(4 k_p). The literature's value for the disordered 2D vertex model is p0* ≈ 3.81 (Bi et al. \
         2015); later studies place it between 3.8 and 3.9. The same bisection on tissues of 144 to 1024 cells \
         is the extension figure `ext_transition_2d`.\n\n",
        crate::studies::rigidity::G_CELL_THRESHOLD
    ));
    s.push_str("| seed | criterion | solid at s0 | floppy at s0 | s0* | states evaluated |\n| --- | --- | --- | --- | --- | --- |\n");
    let opt = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.4}", s0_of(v)));
    for t in transitions {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            t.seed,
            t.criterion.name(),
            opt(t.solid),
            opt(t.floppy),
            t.s0_star().map_or("outside the bracket".into(), |v| format!(
                "{v:.4} ± {:.4}",
                t.half_width().unwrap_or(f64::NAN)
            )),
            t.evaluated.len()
        ));
    }
    for c in Criterion::ALL {
        let v: Vec<f64> = transitions.iter().filter(|t| t.criterion == c).filter_map(Transition::s0_star).collect();
        if !v.is_empty() {
            let st = crate::analysis::statistics::SeedStats::of(v);
            s.push_str(&format!(
                "\nOn {}: s0* = {:.4} (mean of {}; seed-to-seed sd {:.4}, se {:.4}), q_a0* = {:.4}.",
                c.name(),
                st.mean,
                st.values.len(),
                st.sd,
                st.se,
                st.mean + crate::studies::rigidity::s0_offset(1.5, 10.0)
            ));
        }
    }
    s.push('\n');
    s
}

/// What `monolayer claims` produced.
pub struct Report {
    /// Claims 1–11.
    pub claims: Vec<Claim>,
    /// The 2D model's rigidity transition on the claims' tissues, both criteria.
    pub transitions: Vec<Transition>,
    /// The Markdown report written.
    pub markdown: std::path::PathBuf,
    /// The JSON report written.
    pub json: std::path::PathBuf,
}

/// Evaluates the claims at `preset` on their runs (computed through `cache`, or only read from
/// it, the bisections' rounds included), and writes `claims.md` and `claims.json` into `out`.
/// `on_done` is called as runs finish.
pub fn write_report(
    preset: Preset,
    cache: &crate::cache::RunCache,
    runs_from: crate::cache::Runs,
    out: &std::path::Path,
    on_done: &(dyn Fn(&Scene, crate::cache::Served) + Sync),
) -> Result<Report> {
    let (scenes, results) = super::TARGET.gather(preset, cache, runs_from, on_done)?;
    let ev = super::Evidence::new(preset, &scenes, &results)?;
    let claims = super::evaluate(&ev)?;
    let transitions = ev.transitions().to_vec();
    let prov = crate::provenance::Provenance::new(
        "claims",
        serde_json::json!({
            "preset": preset.name(),
            "runs": scenes.len(),
            "physics_version": crate::cache::PHYSICS_VERSION,
        }),
    )
    .to_json();
    let text = report_markdown(preset, &claims, &transitions, &prov);
    let body = serde_json::json!({ "provenance": prov, "claims": claims, "rigidity_transition_2d": transitions });
    std::fs::create_dir_all(out)?;
    let (markdown, json) = (out.join("claims.md"), out.join("claims.json"));
    crate::io_util::write_atomic(&json, serde_json::to_string_pretty(&body)?.as_bytes())?;
    crate::io_util::write_atomic(&markdown, text.as_bytes())?;
    Ok(Report { claims, transitions, markdown, json })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_print_short() {
        assert_eq!(short(0.02), "0.02");
        assert_eq!(short(0.068443856), "0.06844");
        assert_eq!(short(1e-9), "1e-9");
        assert_eq!(short(50.0), "50");
        assert_eq!(short(1.0 / 3.0), "0.3333");
        assert_eq!(short(-6.372e-10), "-6.372e-10");
        assert_eq!(cell("|a| b"), "\\|a\\| b");
    }
}

//! Figures: each a module that names the seeded scenes it needs at a preset and renders SVG from
//! their results. Runs go through the [`RunCache`], so a figure reuses every run another figure
//! (or an interrupted attempt) already finished: the shape sweeps are built in one place
//! ([`crate::studies::sweep`]), and Fig. 1 b, c, 2, S2 and S5 only read runs of Fig. 1 d, e.
//!
//! | id | content | module |
//! | --- | --- | --- |
//! | `fig1bc` | Fig. 1 b, c: apical and basal tilings at q_a0 = 3 and 3.95 | [`fig1bc`] |
//! | `fig1de` | Fig. 1 d, e: mean ± sd of q_a, q_b vs q_a0, disordered and ordered | [`fig1de`] |
//! | `fig1fg` | Fig. 1 f, g: collapse of mean q_a, q_b for h0 = 1, 1.5, 2 | [`fig1fg`] |
//! | `fig1hi` | Fig. 1 h, i: 3D energy vs the matched 2D APE model | [`fig1hi`] |
//! | `fig2` | Fig. 2: Lewis law at q_a0 = 3 and 3.95 | [`fig2`] |
//! | `fig3` | Fig. 3: shear modulus and T1 barriers, 3D and the matched 2D APE model | [`fig3`] |
//! | `figS1` | Fig. S1: tilings without and with the small-angle term, overlap counts | [`figs1`] |
//! | `figS2` | Fig. S2: tilings, disordered at 3.81, ordered at 3 and 3.95 | [`figs2`] |
//! | `figS3` | Fig. S3: shape indices for k_p = 1 … 0.001 | [`figs3`] |
//! | `figS4` | Fig. S4: shape indices for three initial disorders | [`figs4`] |
//! | `figS5` | Fig. S5: Lewis law at 3.81, n0 vs q_a0 | [`figs5`] |
//!
//! | `figS6` … `figS10` | the Supplement's mechanics figures | [`figs_mech`] |
//!
//! Groups ([`GROUPS`]): `fig1` is Fig. 1 a–i.

pub mod cost;
pub mod cost_mechanics;
pub mod ext_barriers;
pub mod ext_solidity;
pub mod ext_transition;
pub mod ext_verbatim;
pub mod fig1a;
pub mod fig1bc;
pub mod fig1de;
pub mod fig1fg;
pub mod fig1hi;
pub mod fig2;
pub mod fig3;
pub mod figs1;
pub mod figs2;
pub mod figs3;
pub mod figs4;
pub mod figs5;
pub mod figs_mech;
mod lewis;
mod mech_rows;
pub mod print;
mod tilings;

use crate::cache::{RunCache, Runs};
use crate::provenance::Provenance;
use crate::scene::{RunResult, Scene};
use crate::studies::{Adaptive, Parts, Preset, RunSet, Target};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Where a preset's figures go by default: `figures` for `converged` (the committed set at the
/// paper's scale), `figures/PRESET` for every other preset, so that building one preset never
/// overwrites another's files.
pub fn default_output(preset: Preset) -> PathBuf {
    match preset {
        Preset::Converged => PathBuf::from("figures"),
        p => Path::new("figures").join(p.name()),
    }
}

/// One table of a figure's data, written as `ID.csv` when `name` is empty and as `ID_NAME.csv`
/// otherwise: a header line of named columns and one row per observation (docs/data.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file name's suffix (`""` for a figure's only table).
    pub name: &'static str,
    /// The CSV body: header line and rows.
    pub csv: String,
}

/// What a renderer makes: the figure and its data, one table per kind of row.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The SVG document.
    pub svg: String,
    /// The data tables, in the order of the figure's panels.
    pub tables: Vec<Table>,
}

impl Rendered {
    /// A figure with one table (`ID.csv`).
    pub fn one(svg: String, csv: String) -> Self {
        Self { svg, tables: vec![Table { name: "", csv }] }
    }

    /// A figure with several tables, `(name, csv)` each (`ID_NAME.csv`; `""` is `ID.csv`).
    pub fn tables(svg: String, tables: impl IntoIterator<Item = (&'static str, String)>) -> Self {
        Self { svg, tables: tables.into_iter().map(|(name, csv)| Table { name, csv }).collect() }
    }
}

impl Table {
    /// The table's file name for figure `id`.
    pub fn file_name(&self, id: &str) -> String {
        if self.name.is_empty() {
            format!("{id}.csv")
        } else {
            format!("{id}_{}.csv", self.name)
        }
    }
}

/// A figure's renderer.
pub type Render = fn(&RunSet) -> Result<Rendered>;

/// One figure of the suite.
pub struct FigureDef {
    /// Identifier (`monolayer figure ID`).
    pub id: &'static str,
    /// What it shows.
    pub about: &'static str,
    /// The runs it needs at a preset, in the labelled parts its renderer reads
    /// ([`RunSet::part`]).
    pub parts: fn(Preset) -> Parts,
    /// Renders the figure.
    pub render: Render,
    /// The figure plots the wall time of its runs (the cost study): a run cached without a
    /// recorded wall time is computed again, so that every time it shows was measured.
    pub timed: bool,
    /// For a figure whose runs depend on earlier runs' results (a bisection): `parts` lists the
    /// runs needed before any result, this the rest, round by round.
    pub adaptive: Option<Adaptive>,
}

impl FigureDef {
    /// What it needs run: its parts and adaptive rounds under its id.
    pub fn target(&self) -> Target {
        Target { id: self.id, parts: self.parts, adaptive: self.adaptive }
    }

    /// The scenes of its parts at a preset, part after part (an adaptive figure's first round).
    pub fn scenes(&self, preset: Preset) -> Vec<Scene> {
        self.target().scenes(preset)
    }
}

/// Every figure, in the paper's order.
pub const FIGURES: &[FigureDef] = &[
    fig1a::FIGURE,
    fig1bc::FIGURE,
    fig1de::FIGURE,
    fig1fg::FIGURE,
    fig1hi::FIGURE,
    fig2::FIGURE,
    fig3::FIGURE,
    figs1::FIGURE,
    figs2::FIGURE,
    figs3::FIGURE,
    figs4::FIGURE,
    figs5::FIGURE,
    figs_mech::FIGURE_S6,
    figs_mech::FIGURE_S7,
    figs_mech::FIGURE_S8,
    figs_mech::FIGURE_S9,
    figs_mech::FIGURE_S10,
];

/// Figures of the suite beyond the paper (not in `all`): the cost study, and the extension
/// studies of the paper's central contrast ([`crate::studies::rigidity`]).
pub const EXTRA: &[FigureDef] = &[
    cost::FIGURE,
    cost_mechanics::FIGURE,
    ext_transition::FIGURE,
    ext_solidity::FIGURE,
    ext_barriers::FIGURE,
    ext_verbatim::FIGURE,
];

/// Names for several figures at once: `fig1` is the paper's Fig. 1 a–i, `extensions` the four
/// extension figures, `all` every figure of the paper.
pub const GROUPS: &[(&str, &[&str])] = &[
    ("fig1", &["fig1a", "fig1bc", "fig1de", "fig1fg", "fig1hi"]),
    ("extensions", &["ext_transition_2d", "ext_solidity_3d", "ext_barriers_2d", "ext_verbatim"]),
];

/// Looks a figure up by id.
pub fn figure(id: &str) -> Result<&'static FigureDef> {
    match FIGURES.iter().chain(EXTRA).find(|f| f.id == id) {
        Some(f) => Ok(f),
        None => bail!(
            "unknown figure {id:?}; the figures are: {}; the groups: {}, all",
            FIGURES.iter().chain(EXTRA).map(|f| f.id).collect::<Vec<_>>().join(", "),
            GROUPS.iter().map(|g| g.0).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// The figures an id names: one figure, a group of [`GROUPS`], or `all`.
pub fn figures(id: &str) -> Result<Vec<&'static FigureDef>> {
    if id == "all" {
        return Ok(FIGURES.iter().collect());
    }
    match GROUPS.iter().find(|g| g.0 == id) {
        Some((_, ids)) => ids.iter().map(|i| figure(i)).collect(),
        None => Ok(vec![figure(id)?]),
    }
}

/// A plotters error as an [`anyhow::Error`].
pub(crate) fn plot_error<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plotting: {e}")
}

/// Distinct runs the figures need at a preset (figures share runs through the cache).
pub fn distinct_runs(defs: &[&FigureDef], preset: Preset) -> usize {
    let keys: std::collections::BTreeSet<String> =
        defs.iter().flat_map(|d| d.scenes(preset)).map(|s| RunCache::key(&s)).collect();
    keys.len()
}

/// The data tables of figure `id` in `out`: `ID.csv`, or else every `ID_NAME.csv`, sorted.
pub fn table_files(out: &Path, id: &str) -> Vec<PathBuf> {
    let one = out.join(format!("{id}.csv"));
    if one.is_file() {
        return vec![one];
    }
    // `cost_mechanics_*.csv` are not tables of `cost`: files of a figure whose id extends this
    // one's are left out.
    let prefix = format!("{id}_");
    let longer: Vec<&str> = FIGURES.iter().chain(EXTRA).map(|d| d.id).filter(|o| o.starts_with(&prefix)).collect();
    let mut files: Vec<PathBuf> = std::fs::read_dir(out)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            name.starts_with(&prefix) && name.ends_with(".csv") && !longer.iter().any(|o| name.starts_with(o))
        })
        .collect();
    files.sort();
    files
}

/// Preset and wall time recorded in the provenance header of a figure's (first) table, if it
/// exists.
pub fn last_build(out: &Path, id: &str) -> Option<(String, f64)> {
    let text = std::fs::read_to_string(table_files(out, id).first()?).ok()?;
    let json: String = text.lines().take_while(|l| l.starts_with('#')).map(|l| &l[1..]).collect::<Vec<_>>().join("\n");
    let v: serde_json::Value = serde_json::from_str(&json).ok()?;
    let p = v.get("parameters")?;
    Some((p.get("preset")?.as_str()?.to_string(), p.get("wall_seconds")?.as_f64()?))
}

/// The distinct integrators a figure's scenes relax with (every stage and protocol relaxation,
/// the scenes they start from included), in first-seen order: the tolerance or time of every
/// relaxation is in every output.
fn integrators(scenes: &[Scene]) -> Vec<crate::scene::Integrator> {
    let mut out = Vec::new();
    for i in scenes.iter().flat_map(Scene::integrators) {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

/// The largest final max |F| over a figure's runs: each run's last stage and every relaxation
/// of its shear or barrier protocol (the force the relaxations ended at, against the tolerance
/// stated in `integrators`).
fn largest_final_force(results: &[RunResult]) -> f64 {
    use crate::scene::Measurement;
    let mut worst: f64 = 0.0;
    for r in results {
        worst = r.stages.last().map_or(worst, |st| worst.max(st.max_force));
        match &r.measurement {
            Some(Measurement::PureShear(sh)) => {
                worst = worst.max(sh.reference_relaxation.max_force);
                worst = sh.points.iter().fold(worst, |w, p| w.max(p.relaxation.max_force));
            }
            Some(Measurement::T1Barrier(b)) => {
                worst = b.junctions.iter().fold(worst, |w, j| w.max(j.four_fold.max_force).max(j.after.max_force));
            }
            Some(Measurement::LinearResponse(lr)) => worst = worst.max(lr.reference_relaxation.max_force),
            None => {}
        }
    }
    worst
}

/// Computes (or loads) a figure's runs and writes `OUT/<id>.svg` and its tables
/// (`OUT/<id>.csv`, or `OUT/<id>_<name>.csv` for a figure of several), each CSV headed by `#`
/// lines of provenance. Returns the SVG's path and the tables' paths.
pub fn make_figure(
    def: &FigureDef,
    preset: Preset,
    cache: &RunCache,
    runs: Runs,
    out: &Path,
    on_done: &(dyn Fn(&Scene, crate::cache::Served) + Sync),
) -> Result<(PathBuf, Vec<PathBuf>)> {
    let start = std::time::Instant::now();
    let parts = (def.parts)(preset);
    let (scenes, results) = def.target().gather(preset, cache, runs, on_done)?;
    let results = match runs {
        Runs::Compute { jobs, force: false } if def.timed => {
            let untimed: Vec<Scene> = scenes.iter().filter(|s| cache.cost_seconds(s).is_none()).cloned().collect();
            if untimed.is_empty() {
                results
            } else {
                cache.run_all(&untimed, jobs, true, &|_, _| {})?;
                cache.get_all(&scenes).map_err(|n| anyhow::anyhow!("{n} runs vanished from the cache"))?
            }
        }
        _ => results,
    };
    let rendered = (def.render)(&RunSet { preset, parts: &parts, scenes: &scenes, results: &results, cache })?;
    let prov = Provenance::new(
        def.id,
        serde_json::json!({
            "preset": preset,
            "runs": scenes.len(),
            "scene_keys": scenes.iter().map(RunCache::key).collect::<Vec<_>>(),
            "seeds": scenes.iter().map(|s| s.seed).collect::<Vec<_>>(),
            "integrators": integrators(&scenes),
            "largest_final_force": largest_final_force(&results),
            "wall_seconds": start.elapsed().as_secs_f64(),
        }),
    );
    let header = prov.csv_header();
    let svg_path = out.join(format!("{}.svg", def.id));
    crate::io_util::write_atomic(&svg_path, rendered.svg.as_bytes())?;
    let mut tables = Vec::new();
    for table in &rendered.tables {
        let path = out.join(table.file_name(def.id));
        crate::io_util::write_atomic(&path, format!("{header}{}", table.csv).as_bytes())?;
        tables.push(path);
    }
    // Tables of this figure left from another layout would be read as its data: remove them.
    let mut stale = table_files(out, def.id);
    if rendered.tables.len() > 1 {
        stale.push(out.join(format!("{}.csv", def.id)));
    }
    for path in stale.iter().filter(|p| p.is_file() && !tables.contains(p)) {
        std::fs::remove_file(path).with_context(|| format!("removing the stale table {}", path.display()))?;
    }
    Ok((svg_path, tables))
}

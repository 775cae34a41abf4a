//! Figures computed from the model: every figure at the smoke preset (renders, provenance, golden
//! values), the presets' scales and output folders, and the committed set's provenance.

use monolayer::cache::RunCache;
use monolayer::cache::Runs;
use monolayer::figures::{make_figure, FigureDef, EXTRA, FIGURES};
use monolayer::studies::{presets, sweep, Preset};

fn shared_dir(what: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("monolayer-{what}-{}", std::process::id()))
}

/// Rounds every decimal number of a CSV body to 9 significant digits (relative 5·10⁻⁹: the
/// per-term energies and standard deviations far below 1 keep their digits too), leaving integers
/// and text as they are.
fn rounded_csv(csv: &str) -> String {
    let round = |f: &str| -> String {
        if !(f.contains('.') || f.contains('e')) {
            return f.to_string();
        }
        match f.parse::<f64>() {
            Ok(0.0) => "0".to_string(),
            Ok(v) if v.is_finite() => {
                let e = v.abs().log10().floor() as i32;
                if (-4..9).contains(&e) {
                    format!("{:.*}", (8 - e) as usize, v)
                } else {
                    format!("{v:.8e}")
                }
            }
            _ => f.to_string(),
        }
    };
    csv.lines().map(|l| l.split(',').map(round).collect::<Vec<_>>().join(",") + "\n").collect()
}

/// Every figure at smoke: SVG and CSV written with provenance, golden values of its data (one
/// insta snapshot per figure in `golden/`), a second build served wholly from the cache; and each
/// prints ([`assert_prints`]).
#[test]
fn every_figure_at_smoke_matches_its_golden_values_and_prints() {
    let defs: Vec<&FigureDef> = FIGURES.iter().collect();
    let out = smoke_goldens(&defs, "smoke");
    for def in defs {
        assert_prints(def.id, &std::fs::read_to_string(out.join(format!("{}.svg", def.id))).unwrap());
    }
}

/// The extension figures at smoke (the adaptive bisection's rounds included), as
/// [`every_figure_at_smoke_matches_its_golden_values_and_prints`].
#[test]
fn every_extension_figure_at_smoke_matches_its_golden_values_and_prints() {
    let defs: Vec<&FigureDef> = EXTRA.iter().filter(|d| d.id.starts_with("ext_")).collect();
    assert_eq!(defs.len(), 4);
    let out = smoke_goldens(&defs, "smoke-extensions");
    for def in defs {
        assert_prints(def.id, &std::fs::read_to_string(out.join(format!("{}.svg", def.id))).unwrap());
    }
}

/// A figure prints: the SVG states its physical size, one or two journal columns wide, its text
/// is at least 7 pt at that size, and every sub- or superscript of its notation was set as one
/// (no `_` or `^` left in a text).
pub(crate) fn assert_prints(id: &str, svg: &str) {
    if let Err(fault) = print_fault(svg) {
        panic!("{id}: {fault}");
    }
}

/// Why an SVG does not print, if it does not.
fn print_fault(svg: &str) -> Result<(), String> {
    let head = &svg[..svg.find('>').unwrap_or(0)];
    let width: f64 = head
        .split("width=\"")
        .nth(1)
        .and_then(|w| w.split("in\"").next())
        .and_then(|w| w.parse().ok())
        .ok_or_else(|| format!("the SVG states no physical width in inches: {head}"))?;
    if !(3.3..=7.0 + 1e-9).contains(&width) {
        return Err(format!("{width} in wide, not a journal's one or two columns"));
    }
    let sizes = monolayer::figures::print::font_sizes_pt(svg).ok_or("no physical size")?;
    let smallest = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
    if sizes.is_empty() || smallest < 7.0 - 1e-9 {
        return Err(format!("text at {smallest:.2} pt ({} texts)", sizes.len()));
    }
    let raw = monolayer::figures::print::raw_scripts(svg);
    if !raw.is_empty() {
        return Err(format!("texts outside the notation: {raw:?}"));
    }
    Ok(())
}

/// The golden values of `defs` at smoke (see [`every_figure_at_smoke_matches_its_golden_values_and_prints`]),
/// built in a folder of their own under `what`; the folder of the figures.
fn smoke_goldens(defs: &[&FigureDef], what: &str) -> std::path::PathBuf {
    let dir = shared_dir(what);
    let cache = RunCache::new(dir.join("cache"));
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../golden");
    settings.set_prepend_module_to_snapshot(false);
    for def in defs {
        let (svg, tables) = make_figure(
            def,
            Preset::Smoke,
            &cache,
            Runs::Compute { jobs: 2, force: false },
            &dir.join("out"),
            &|_, _| {},
        )
        .unwrap();
        let svg = std::fs::read_to_string(svg).unwrap();
        assert!(svg.starts_with("<svg") && svg.len() > 5000, "{}: svg", def.id);
        // The golden body: the one table, or each table under a `[file name]` line.
        let mut body = String::new();
        for path in &tables {
            let csv = std::fs::read_to_string(path).unwrap();
            assert!(csv.starts_with("# {") && csv.contains("\"preset\": \"smoke\"") && csv.contains("git_revision"));
            if tables.len() > 1 {
                body.push_str(&format!("[{}]\n", path.file_name().unwrap().to_string_lossy()));
            }
            body.extend(csv.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")));
        }
        let scenes = def.scenes(Preset::Smoke);
        let seeds: Vec<(u64, u64)> = scenes
            .iter()
            .map(|s| match &s.tissue {
                monolayer::scene::TissueSource::Disorder(d) => (d.seed, s.seed),
                _ => (0, s.seed),
            })
            .collect();
        settings.set_info(
            &serde_json::json!({ "preset": "smoke", "tissue_and_scene_seeds": seeds, "precision": "9 significant digits" }),
        );
        settings.set_description(def.about);
        settings.bind(|| insta::assert_snapshot!(format!("{}_smoke", def.id), rounded_csv(&body)));
        // insta compares the contents only: the inputs recorded in the golden file's header (preset,
        // seeds, precision) must match what the figure was built from, too.
        let golden = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("golden").join(format!("{}_smoke.snap", def.id)),
        )
        .unwrap();
        // The header is the YAML between the file's two `---` lines.
        let header = format!("{}\n", golden.split("\n---\n").next().unwrap_or_default());
        let recorded: String = seeds.iter().map(|(a, b)| format!("    - - {a}\n      - {b}\n")).collect();
        assert!(
            header.contains("  preset: smoke\n")
                && header.contains("  precision: 9 significant digits\n")
                && header.contains(&format!("  tissue_and_scene_seeds:\n{recorded}")),
            "{}: the golden file's header does not record this build's inputs:\n{header}",
            def.id
        );
    }
    let before = std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count();
    for def in defs {
        make_figure(def, Preset::Smoke, &cache, Runs::Compute { jobs: 2, force: false }, &dir.join("out"), &|_, _| {})
            .unwrap();
    }
    assert_eq!(std::fs::read_dir(dir.join("cache").join("runs")).unwrap().count(), before, "every run was cached");
    dir.join("out")
}

/// The `converged` preset is the paper's scale — its tissues, grids, junction samples and
/// disorder time, as the verbatim `paper` preset — with every relaxation run to measured
/// convergence: T1 relaxations for `CONVERGED_RELAXATION_TIME`, fixed-topology relaxations by
/// FIRE to 10⁻⁶ with held cusps.
#[test]
fn the_converged_preset_is_the_papers_scale_relaxed_to_convergence() {
    use monolayer::scene::{Integrator, Protocol, TissueSource};
    use monolayer::studies::mech::{self, MechanicsSweep};
    let (c, p) = (Preset::Converged, Preset::Paper);
    assert_eq!(sweep::grid(c), sweep::grid(p));
    assert_eq!(sweep::coarse_grid(c), sweep::grid(p));
    assert_eq!(sweep::grid(c).len(), 29);
    let shape = sweep::ShapeSweep::DISORDERED.scene(c, 3.81);
    let TissueSource::Disorder(d) = &shape.tissue else { panic!("{shape:?}") };
    assert_eq!((d.nx, d.ny, d.time), (32, 32, 1000.0));
    assert_eq!(shape.stages[0].integrator, Integrator::Euler { dt: 1e-3, time: sweep::CONVERGED_RELAXATION_TIME });
    assert!(shape.stages[0].t1.is_some());
    assert_eq!(mech::grid(c), mech::grid(p));
    let prep = MechanicsSweep::DISORDERED.preparation(c, 3.6);
    let TissueSource::Disorder(d) = &prep.tissue else { panic!("{prep:?}") };
    assert_eq!((d.nx, d.ny, d.time), (12, 12, 1000.0));
    assert_eq!(prep.stages[1].integrator, presets::FIRE_RELAXATION);
    let barrier = MechanicsSweep::DISORDERED.barrier(c, 3.6);
    let Some(Protocol::T1Barrier { junctions, relax, .. }) = barrier.protocol else { panic!("{barrier:?}") };
    assert_eq!((junctions, relax), (44, presets::FIRE_RELAXATION));
    // The verbatim preset keeps the paper's fixed-time Euler relaxations.
    let Some(Protocol::T1Barrier { relax, .. }) = MechanicsSweep::DISORDERED.barrier(p, 3.6).protocol else { panic!() };
    assert_eq!(relax, Integrator::Euler { dt: 1e-4, time: 1000.0 });
    assert_eq!(
        sweep::ShapeSweep::DISORDERED.scene(p, 3.81).stages[0].integrator,
        Integrator::Euler { dt: 1e-3, time: 1000.0 }
    );
}

/// The committed set in `figures/` is the paper's scale: every figure of the paper is there, and
/// the provenance of each says it was built at `converged`. Every other preset builds into its
/// own folder, so that no build overwrites the committed files.
#[test]
fn the_committed_figures_are_the_papers_scale() {
    use monolayer::figures::{default_output, last_build};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    assert_eq!(default_output(Preset::Converged), std::path::Path::new("figures"));
    let others = [Preset::Smoke, Preset::Quick, Preset::Paper].map(default_output);
    for (i, o) in others.iter().enumerate() {
        assert!(o.starts_with("figures") && o != std::path::Path::new("figures"), "{o:?}");
        assert!(others[..i].iter().all(|p| p != o), "two presets share {o:?}");
    }
    for def in FIGURES {
        let (preset, wall) = last_build(&root.join("figures"), def.id)
            .unwrap_or_else(|| panic!("figures/{}.csv is missing or has no provenance", def.id));
        assert_eq!(preset, "converged", "figures/{}.csv was built at {preset}", def.id);
        assert!(wall > 0.0, "figures/{}.csv records no wall time", def.id);
        assert!(root.join("figures").join(format!("{}.svg", def.id)).is_file(), "figures/{}.svg", def.id);
    }
}

/// Every committed SVG prints: a physical width of one or two columns, text at 7 pt or more at
/// that size, the notation set as sub- and superscripts.
#[test]
fn every_committed_svg_prints() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut svgs = Vec::new();
    for dir in ["figures", "figures/quick", "figures/smoke", "figures/paper"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else { continue };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if name.ends_with(".svg") {
                svgs.push(format!("{dir}/{name}"));
            }
        }
    }
    svgs.sort();
    assert!(svgs.len() >= 2 * FIGURES.len(), "{} committed SVGs", svgs.len());
    let mut faults = Vec::new();
    for path in &svgs {
        let svg = std::fs::read_to_string(root.join(path)).unwrap();
        let prints = print_fault(&svg);
        if let Err(fault) = prints {
            faults.push(format!("{path} does not print: {fault}"));
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

/// Every committed figure's runs are still found in the cache by their keys: the scene keys its
/// CSV's provenance records are the keys the code gives its scenes now (for an adaptive figure,
/// whose bisection adds rounds, the code's first scenes are among them). A change to a scene
/// type that alters its canonical TOML (a new field without a default left out of it) changes
/// every key and would recompute every run; this test names the figure it hits first.
#[test]
fn every_committed_figure_is_found_in_the_cache_by_its_keys() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let (mut checked, mut stale) = (0, Vec::new());
    for (preset, dir) in [(Preset::Converged, "figures"), (Preset::Quick, "figures/quick")] {
        for def in FIGURES.iter().chain(EXTRA) {
            let folder = root.join(dir);
            let csv = std::fs::read_dir(&folder)
                .unwrap()
                .flatten()
                .map(|e| e.path())
                .filter(|p| {
                    let name = p.file_name().unwrap().to_string_lossy().to_string();
                    name == format!("{}.csv", def.id)
                        || name.starts_with(&format!("{}_", def.id)) && name.ends_with(".csv")
                })
                .min();
            let Some(csv) = csv else { continue };
            let text = std::fs::read_to_string(&csv).unwrap();
            let header: String =
                text.lines().take_while(|l| l.starts_with('#')).map(|l| l.trim_start_matches('#')).collect();
            let prov: serde_json::Value = serde_json::from_str(&header).unwrap();
            let recorded: std::collections::BTreeSet<String> = prov["parameters"]["scene_keys"]
                .as_array()
                .unwrap_or_else(|| panic!("{}: no scene keys", csv.display()))
                .iter()
                .map(|k| k.as_str().unwrap().to_string())
                .collect();
            let now: std::collections::BTreeSet<String> = def.scenes(preset).iter().map(RunCache::key).collect();
            let found = if def.adaptive.is_some() { now.is_subset(&recorded) } else { now == recorded };
            if !found {
                let missing = now.difference(&recorded).count();
                stale.push(format!(
                    "{dir}/{}: {missing} of its {} runs have keys the committed build lacks",
                    def.id,
                    now.len()
                ));
            }
            checked += 1;
        }
    }
    assert!(checked >= 2 * FIGURES.len(), "{checked} committed figures checked");
    assert!(stale.is_empty(), "committed figures whose runs the code would not find by key:\n{}", stale.join("\n"));
}

/// Every committed data table (`figures/`, `figures/*/`) is one rectangular table with named,
/// distinct columns, none of them a generic `x`/`y`, and every column is documented in
/// docs/data.md in the section that names the file.
#[test]
fn every_committed_table_is_tidy_and_documented() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/data.md")).unwrap();
    let mut files = Vec::new();
    for dir in std::iter::once(root.join("figures"))
        .chain(std::fs::read_dir(root.join("figures")).unwrap().flatten().map(|e| e.path()).filter(|p| p.is_dir()))
    {
        files.extend(
            std::fs::read_dir(&dir)
                .unwrap()
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "csv")),
        );
    }
    assert!(files.len() > 40, "{} tables", files.len());
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut rows = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = rows.next().unwrap_or_else(|| panic!("{name}: no header")).split(',').collect();
        let distinct: std::collections::BTreeSet<&str> = header.iter().copied().collect();
        assert_eq!(distinct.len(), header.len(), "{name}: repeated columns {header:?}");
        for generic in ["x", "y", "y_err", "value"] {
            assert!(!header.contains(&generic), "{name}: generic column {generic}");
        }
        for (i, row) in rows.enumerate() {
            assert_eq!(
                row.split(',').count(),
                header.len(),
                "{name}: row {} is not {} wide: {row}",
                i + 1,
                header.len()
            );
        }
        let at = doc.find(&format!("`{name}`")).unwrap_or_else(|| panic!("docs/data.md does not name {name}"));
        let start = doc[..at].rfind("\n### ").unwrap_or(0);
        let end = doc[at..].find("\n### ").map_or(doc.len(), |e| at + e);
        let section = &doc[start..end];
        for column in &header {
            assert!(
                section.contains(&format!("`{column}`")),
                "docs/data.md does not document {name}'s column {column}"
            );
        }
    }
}

/// `docs/figures.md`'s preset tables are the presets' data (`studies::presets`), so that what the
/// docs say a preset runs is what it runs.
#[test]
fn the_documented_preset_tables_are_the_presets_data() {
    use monolayer::studies::presets::{mechanics_table, shape_table};
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/figures.md")).unwrap();
    for (name, table) in [("shape", shape_table()), ("mechanics", mechanics_table())] {
        assert!(
            doc.contains(&table),
            "docs/figures.md's {name} preset table is not the presets' data; it reads:\n{table}"
        );
    }
}

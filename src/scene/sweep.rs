//! Sweeps: one scene file, many scenes.
//!
//! A scene file with a `[sweep]` table names, for any of its fields, a list of values; the sweep
//! is every combination of them (the Cartesian product), each an ordinary [`Scene`] that goes
//! through the run cache, `plan` and `slurm` like any other. Field names are the scene's own
//! dotted paths, array entries by index:
//!
//! ```toml
//! [tissue]
//! kind = "honeycomb"
//! nx = 6
//! ny = 6
//! h0 = 1.5
//! jitter = 0.05
//!
//! [model]
//! qa0 = 3.7
//!
//! [[stages]]
//! integrator = { kind = "fire", ftol = 1e-8 }
//!
//! [sweep]
//! model.qa0 = [3.7, 3.8, 3.9]
//! tissue.seed = [1, 2, 3]
//! ```
//!
//! The axes are ordered by field name (the order TOML tables keep), the last axis varying
//! fastest; a swept value replaces the file's value of that field, or adds the field (and the
//! tables on its path) where the file has none. [`table_csv`] collects the runs into one table.

use super::{RunResult, Scene};
use crate::terms::Component;
use anyhow::{bail, Context, Result};

/// The most scenes one sweep may expand to (a guard against a typing slip, not a resource limit).
pub const MAX_POINTS: usize = 100_000;

/// One swept field and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The field's dotted path in the scene (`model.qa0`, `stages.0.integrator.time`).
    pub field: String,
    /// Its values, in the file's order.
    pub values: Vec<toml::Value>,
}

/// One scene of a sweep and the values that make it.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// `(field, value)` for every axis, in the axes' order (empty for a file without `[sweep]`).
    pub values: Vec<(String, toml::Value)>,
    /// The scene.
    pub scene: Scene,
}

/// A scene file's scenes: the one scene of a plain file, or every point of its `[sweep]`, each
/// validated (an error names the point, its values and the field at fault) before any work.
pub fn scenes_from_toml(text: &str) -> Result<Vec<SweepPoint>> {
    scenes_from_table(toml::from_str(text).context("invalid scene")?)
}

/// [`scenes_from_toml`] of a scene already parsed into a table (from TOML or JSON).
pub fn scenes_from_table(mut table: toml::Table) -> Result<Vec<SweepPoint>> {
    let Some(sweep) = table.remove("sweep") else {
        let text = toml::to_string(&table).expect("a TOML table serialises");
        return Ok(vec![SweepPoint { values: Vec::new(), scene: Scene::from_toml(&text)? }]);
    };
    let toml::Value::Table(sweep) = sweep else {
        bail!("sweep: a table of fields and their values, e.g. [sweep] model.qa0 = [3.7, 3.8]");
    };
    let mut axes = Vec::new();
    flatten("", &sweep, &mut axes)?;
    if axes.is_empty() {
        bail!("[sweep] names no field: give each swept field a list of values, e.g. model.qa0 = [3.7, 3.8]");
    }
    let count = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len())).filter(|&n| n <= MAX_POINTS);
    let Some(count) = count else {
        bail!(
            "[sweep] expands to more than {MAX_POINTS} scenes ({}): split it",
            axes.iter().map(|a| format!("{} values of {}", a.values.len(), a.field)).collect::<Vec<_>>().join(" x ")
        );
    };
    let mut points = Vec::with_capacity(count);
    for index in 0..count {
        // Mixed radix, the last axis fastest.
        let mut rest = index;
        let mut values = vec![(String::new(), toml::Value::Boolean(false)); axes.len()];
        for (k, axis) in axes.iter().enumerate().rev() {
            let n = axis.values.len();
            values[k] = (axis.field.clone(), axis.values[rest % n].clone());
            rest /= n;
        }
        let mut point = table.clone();
        for (field, value) in &values {
            set_field(&mut point, field, value.clone())
                .with_context(|| format!("sweep.{field}: cannot be set in this scene"))?;
        }
        let text = toml::to_string(&point).expect("a TOML table serialises");
        let scene = Scene::from_toml(&text).with_context(|| format!("sweep point {index} ({})", describe(&values)))?;
        points.push(SweepPoint { values, scene });
    }
    Ok(points)
}

/// `model.qa0 = 3.7, seed = 2`.
pub fn describe(values: &[(String, toml::Value)]) -> String {
    values.iter().map(|(f, v)| format!("{f} = {}", value_text(v))).collect::<Vec<_>>().join(", ")
}

/// The axes of a `[sweep]` table: every array is one axis, nested tables extend the path.
fn flatten(prefix: &str, table: &toml::Table, axes: &mut Vec<Axis>) -> Result<()> {
    for (key, value) in table {
        let field = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        match value {
            toml::Value::Table(t) => flatten(&field, t, axes)?,
            toml::Value::Array(values) if values.is_empty() => bail!("sweep.{field} = []: give at least one value"),
            toml::Value::Array(values) => axes.push(Axis { field, values: values.clone() }),
            other => bail!(
                "sweep.{field} = {}: a swept field takes a list of values, e.g. [{0}, …] (a single value belongs in \
                 the scene itself)",
                value_text(other)
            ),
        }
    }
    Ok(())
}

/// Sets the field at a dotted path, creating the tables on its way; a number segment indexes an
/// array (which must have that entry).
fn set_field(table: &mut toml::Table, field: &str, value: toml::Value) -> Result<()> {
    let mut segments = field.split('.');
    let first = segments.next().expect("split yields one segment at least");
    let mut slot = table.entry(first.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
    for segment in segments {
        slot = match slot {
            toml::Value::Table(t) => {
                t.entry(segment.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(a) => {
                let len = a.len();
                let i: usize = segment.parse().map_err(|_| anyhow::anyhow!("{segment:?} is not an index of a list"))?;
                a.get_mut(i).ok_or_else(|| anyhow::anyhow!("index {i} is beyond the list's {len} entries"))?
            }
            other => bail!("{} is a {}, not a table", segment, other.type_str()),
        };
    }
    *slot = value;
    Ok(())
}

/// A value as a table cell and in messages: numbers and booleans as TOML writes them, strings
/// bare, anything else as inline TOML.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) => x.to_string(),
        other => other.to_string(),
    }
}

/// The columns of [`table_csv`] after the swept fields (docs/data.md, *Sweep tables*).
pub const RUN_COLUMNS: [&str; 17] = [
    "key",
    "qa_mean",
    "qa_sd",
    "qb_mean",
    "qb_sd",
    "volume_mean",
    "rho",
    "energy",
    "t1_count",
    "four_fold",
    "self_overlapping",
    "inverted",
    "max_force",
    "g",
    "g_se",
    "zero_modes",
    "barrier_mean",
];

/// One row per point: `point`, the swept fields (the union over the points, in first-seen order;
/// empty where a point has no such field), then [`RUN_COLUMNS`] and `energy_<term>` for each
/// reported energy term (in the model's order, the union over the rows). `g` is the protocol's
/// shear modulus (the fit of pure shear, with its `g_se`, or the linear response), `zero_modes`
/// the linear response's non-trivial zero modes, `barrier_mean` the mean `δw` of the measured T1
/// barriers; empty where the scene has no such protocol. `keys[i]` is point i's cache key.
pub fn table_csv(
    points: &[SweepPoint],
    keys: &[String],
    results: &[RunResult],
) -> Result<String, crate::table::TableError> {
    let mut fields: Vec<&str> = Vec::new();
    for p in points {
        for (f, _) in &p.values {
            if !fields.contains(&f.as_str()) {
                fields.push(f);
            }
        }
    }
    let mut terms: Vec<Component> = Vec::new();
    for r in results {
        for c in r.energies.components() {
            if !terms.contains(&c) {
                terms.push(c);
            }
        }
    }
    let mut header = vec!["point".to_string()];
    header.extend(fields.iter().map(|f| f.to_string()));
    header.extend(RUN_COLUMNS.map(String::from));
    header.extend(terms.iter().map(|t| format!("energy_{t}")));
    let f = |x: f64| x.to_string();
    let rows = points
        .iter()
        .zip(keys)
        .zip(results)
        .enumerate()
        .map(|(i, ((p, key), r))| {
            let mut cells = vec![i.to_string()];
            for field in &fields {
                cells.push(p.values.iter().find(|(f, _)| f == field).map_or(String::new(), |(_, v)| value_text(v)));
            }
            let (g, g_se, zero, barrier) = measured(r);
            let s = &r.shape;
            cells.push(key.clone());
            cells.extend([s.qa.mean, s.qa.sd, s.qb.mean, s.qb.sd, s.volume.mean, s.rho, r.energy].map(f));
            cells.push(r.t1_count.to_string());
            cells.extend([r.four_fold, r.self_overlapping, s.inverted].map(|n| n.to_string()));
            cells.push(r.stages.last().map_or(String::new(), |s| f(s.max_force)));
            cells.extend([g, g_se, zero, barrier]);
            cells.extend(terms.iter().map(|t| r.energies.get(*t).map_or(String::new(), f)));
            cells
        })
        .collect();
    crate::table::records_to_csv(header, rows)
}

/// `(g, g_se, zero_modes, barrier_mean)` as cells.
fn measured(r: &RunResult) -> (String, String, String, String) {
    use super::Measurement;
    let f = |x: f64| x.to_string();
    match &r.measurement {
        None => Default::default(),
        Some(Measurement::PureShear(s)) => (f(s.fit.g), f(s.fit.se_g), String::new(), String::new()),
        Some(Measurement::LinearResponse(l)) => (
            f(l.response.g),
            String::new(),
            l.response.zero_modes.as_ref().map_or(String::new(), |z| (z.zero - z.trivial.min(z.zero)).to_string()),
            String::new(),
        ),
        Some(Measurement::T1Barrier(b)) => {
            let measured: Vec<f64> = b.junctions.iter().filter(|j| j.refused.is_none()).map(|j| j.dw4).collect();
            let mean = if measured.is_empty() {
                String::new()
            } else {
                f(measured.iter().sum::<f64>() / measured.len() as f64)
            };
            (String::new(), String::new(), String::new(), mean)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
[tissue]
kind = "honeycomb"
nx = 4
ny = 4
h0 = 1.5

[model]
qa0 = 3.7

[[stages]]
integrator = { kind = "euler", dt = 0.001, time = 0.01 }
"#;

    #[test]
    fn a_plain_scene_is_one_point_without_values() {
        let points = scenes_from_toml(BASE).unwrap();
        assert_eq!(points.len(), 1);
        assert!(points[0].values.is_empty());
        assert_eq!(points[0].scene, Scene::from_toml(BASE).unwrap());
    }

    #[test]
    fn a_sweep_is_the_product_of_its_axes_last_axis_fastest() {
        let text = format!(
            "{BASE}\n[sweep]\nmodel.qa0 = [3.6, 3.9]\ntissue.seed = [1, 2, 3]\n\"stages.0.integrator.time\" = [0.02]\n"
        );
        let points = scenes_from_toml(&text).unwrap();
        assert_eq!(points.len(), 6);
        let fields: Vec<&str> = points[0].values.iter().map(|(f, _)| f.as_str()).collect();
        assert_eq!(fields, ["model.qa0", "stages.0.integrator.time", "tissue.seed"]);
        let qa0: Vec<f64> = points.iter().map(|p| p.scene.model.qa0).collect();
        assert_eq!(qa0, [3.6, 3.6, 3.6, 3.9, 3.9, 3.9]);
        let seeds: Vec<u64> = points
            .iter()
            .map(|p| match p.scene.tissue {
                crate::scene::TissueSource::Honeycomb { seed, .. } => seed,
                _ => unreachable!(),
            })
            .collect();
        assert_eq!(seeds, [1, 2, 3, 1, 2, 3]);
        for p in &points {
            assert!(
                matches!(p.scene.stages[0].integrator, crate::dynamics::Integrator::Euler { time, .. } if time == 0.02)
            );
        }
        // Each point is exactly the scene written out by hand.
        let by_hand = BASE
            .replace("qa0 = 3.7", "qa0 = 3.9")
            .replace("h0 = 1.5", "h0 = 1.5\nseed = 2")
            .replace("time = 0.01", "time = 0.02");
        assert_eq!(points[4].scene, Scene::from_toml(&by_hand).unwrap());
    }

    #[test]
    fn bad_sweeps_are_refused_naming_the_field_and_the_point() {
        let err = |s: &str| format!("{:#}", scenes_from_toml(&format!("{BASE}\n[sweep]\n{s}\n")).unwrap_err());
        assert!(err("model.qa0 = 3.8").contains("sweep.model.qa0 = 3.8: a swept field takes a list"));
        assert!(err("model.qa0 = []").contains("sweep.model.qa0 = []"));
        let e = err("model.qa0 = [3.8, -1.0]");
        assert!(e.contains("sweep point 1 (model.qa0 = -1") && e.contains("model.qa0"), "{e}");
        let e = err("model.qa00 = [3.8]");
        assert!(e.contains("sweep point 0") && e.contains("qa00"), "{e}");
        assert!(err("\"stages.3.integrator.time\" = [1.0]").contains("sweep.stages.3.integrator.time"));
        assert!(err("\"model.qa0.x\" = [1.0]").contains("not a table"));
        assert!(err("a = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nb = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nc = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nd = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\ne = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\nf = [1, 2]").contains("more than 100000"));
    }
}

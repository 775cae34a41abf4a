//! The scene reference: every field of a scene file with its type, default, unit and allowed
//! range, generated from the scene types themselves (their doc comments and serde attributes,
//! through their JSON Schema). `monolayer scene --schema` prints the schema,
//! `monolayer scene --reference` the Markdown of `docs/scene-reference.md` (a test keeps that
//! file current).

use serde_json::Value;
use std::fmt::Write as _;

/// The JSON Schema (draft 2020-12) of a scene file.
pub fn schema() -> Value {
    serde_json::to_value(schemars::schema_for!(super::Scene)).expect("a schema is JSON")
}

/// The sections of the reference, in order: a schema definition and the table it describes.
const SECTIONS: [(&str, &str); 9] = [
    ("Scene", "top level"),
    ("TissueSource", "[tissue]"),
    ("ModelSpec", "[model]"),
    ("AngleSpec", "[model.small_angle]"),
    ("Stage", "[[stages]]"),
    ("Integrator", "stages.integrator, protocol.relax"),
    ("T1Settings", "stages.t1, tissue.t1 (disorder)"),
    ("LineTensionNoise", "stages.noise"),
    ("Protocol", "[protocol]"),
];

/// The reference as Markdown (`docs/scene-reference.md`).
pub fn markdown() -> String {
    let schema = schema();
    let defs = &schema["$defs"];
    let mut out = String::from(
        "# Scene reference\n\n\
         Every field of a scene file (docs/scenes.md), generated from the scene types by \
         `monolayer scene --reference` (a test checks that this file is current; \
         `monolayer scene --schema` prints the same as a JSON Schema). Units are the model's \
         (docs/model.md §1: cell volume 1, lateral tension 1, so lengths in units of the cube root \
         of the cell volume and energies in lateral tension times length squared; time in units of \
         friction over tension). A field with a default may be left out: the default is what runs, \
         and it is written into the scene's canonical TOML, so its cache key records the value \
         (`monolayer scene FILE` prints that TOML and the key). Values outside the allowed range \
         are refused before any work, naming the field.\n",
    );
    for (name, table) in SECTIONS {
        let def = if name == "Scene" { &schema } else { &defs[name] };
        let _ = write!(out, "\n## {} (`{table}`)\n\n{}\n", title(name), text(&def["description"]));
        if let Some(variants) = def["oneOf"].as_array() {
            for v in variants {
                let kind = v["properties"]["kind"]["const"].as_str().unwrap_or("?");
                let _ = write!(out, "\n### `kind = \"{kind}\"`\n\n{}\n\n", text(&v["description"]));
                fields(&mut out, v);
            }
        } else {
            out.push('\n');
            fields(&mut out, def);
        }
    }
    out.push_str(&crate::terms::catalog::reference());
    out.push_str(
        "\n## Sweep (`[sweep]`)\n\n\
         Any field above, named by its dotted path (`model.qa0`, `tissue.seed`, \
         `stages.0.integrator.time`: list entries by index), with a list of values; the file \
         stands for every combination of them (docs/scenes.md, *Sweeps*). Each point is validated \
         as a scene of its own.\n",
    );
    out
}

/// A section title for a definition.
fn title(name: &str) -> &'static str {
    match name {
        "TissueSource" => "Tissue",
        "ModelSpec" => "Model",
        "AngleSpec" => "Small-angle repulsion",
        "Stage" => "Stages",
        "Integrator" => "Integrators",
        "T1Settings" => "T1 transitions",
        "LineTensionNoise" => "Line-tension noise",
        "Protocol" => "Protocols",
        _ => "Scene",
    }
}

/// The field table of an object schema.
fn fields(out: &mut String, def: &Value) {
    let empty = serde_json::Map::new();
    let props = def["properties"].as_object().unwrap_or(&empty);
    let required: Vec<&str> =
        def["required"].as_array().map_or(Vec::new(), |r| r.iter().filter_map(Value::as_str).collect());
    out.push_str("| field | type | default | meaning, unit, allowed values |\n| --- | --- | --- | --- |\n");
    for (name, p) in props {
        if name == "kind" {
            continue;
        }
        let default = match p.get("default") {
            Some(d) => format!("`{}`", toml_value(d)),
            None if required.contains(&name.as_str()) => "required".to_string(),
            // A switch left out of the canonical TOML when off.
            None if p["type"] == "boolean" => "`false`".to_string(),
            None => "absent".to_string(),
        };
        let _ = writeln!(
            out,
            "| `{name}` | {} | {default} | {} |",
            type_of(p),
            text(&p["description"]).replace('|', "\\|")
        );
    }
}

/// A property's type in words.
fn type_of(p: &Value) -> String {
    if let Some(r) = p["$ref"].as_str() {
        return reference(r);
    }
    if let Some(any) = p["anyOf"].as_array() {
        let parts: Vec<String> = any.iter().filter(|a| a["type"] != "null").map(type_of).collect();
        return parts.join(" or ");
    }
    let ty = match &p["type"] {
        Value::Array(t) => t.iter().find(|t| *t != "null").cloned().unwrap_or(Value::Null),
        t => t.clone(),
    };
    match ty.as_str() {
        Some("number") => "number".into(),
        Some("integer") => "integer".into(),
        Some("boolean") => "boolean".into(),
        Some("string") => "string".into(),
        Some("array") => format!("list of {}", type_of(&p["items"])),
        Some("object") => "table".into(),
        _ => "value".into(),
    }
}

/// A link to the section of a definition (`T1Field` is the boolean-or-settings of `stages.t1`).
fn reference(r: &str) -> String {
    let name = match r.rsplit('/').next().unwrap_or(r) {
        "#" => "Scene",
        "T1Field" => return format!("boolean or {}", reference("T1Settings")),
        other => other,
    };
    let table = SECTIONS.iter().find(|s| s.0 == name).map_or("", |s| s.1);
    format!("[table](#{})", anchor(title(name), table))
}

/// GitHub's anchor of a `## Title (`table`)` heading.
fn anchor(title: &str, table: &str) -> String {
    format!("{title} {table}")
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A default as TOML writes it.
fn toml_value(v: &Value) -> String {
    match v {
        Value::Array(a) if a.is_empty() => "[]".into(),
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x == x.trunc() && x.abs() < 1e15 {
                format!("{x:.1}")
            } else {
                x.to_string()
            }
        }
        Value::String(s) => format!("\"{s}\""),
        Value::Object(o) => {
            let fields: Vec<String> = o.iter().map(|(k, v)| format!("{k} = {}", toml_value(v))).collect();
            format!("{{ {} }}", fields.join(", "))
        }
        other => other.to_string(),
    }
}

/// A doc comment as one line, rustdoc links as plain code.
fn text(v: &Value) -> String {
    let s = v.as_str().unwrap_or("").replace('\n', " ");
    let mut out = String::with_capacity(s.len());
    let mut rest = s.as_str();
    while let Some(start) = rest.find("[`") {
        let Some(len) = rest[start..].find("`]") else { break };
        out.push_str(&rest[..start]);
        out.push_str(&rest[start + 1..start + len + 1]);
        rest = &rest[start + len + 2..];
        // A link target `(…)` after the brackets goes.
        if rest.starts_with('(') {
            if let Some(end) = rest.find(')') {
                rest = &rest[end + 1..];
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every numeric field says what it allows, every field what it is.
    #[test]
    fn every_field_is_described_with_its_allowed_values() {
        fn walk(v: &Value, path: &str, missing: &mut Vec<String>) {
            if let Some(props) = v["properties"].as_object() {
                for (name, p) in props {
                    let d = p["description"].as_str().unwrap_or("");
                    let numeric = matches!(type_of(p).as_str(), "number" | "integer" | "list of number");
                    if name != "kind" && (d.is_empty() || (numeric && !d.contains("Allowed:"))) {
                        missing.push(format!("{path}.{name}"));
                    }
                }
            }
            for key in ["oneOf", "anyOf"] {
                for (i, x) in v[key].as_array().into_iter().flatten().enumerate() {
                    walk(x, &format!("{path}[{i}]"), missing);
                }
            }
        }
        let s = schema();
        let mut missing = Vec::new();
        walk(&s, "scene", &mut missing);
        for (name, def) in s["$defs"].as_object().unwrap() {
            walk(def, name, &mut missing);
        }
        assert!(missing.is_empty(), "fields without a description or an `Allowed:` range: {missing:?}");
    }

    #[test]
    fn the_reference_covers_every_definition() {
        let s = schema();
        let md = markdown();
        for name in s["$defs"].as_object().unwrap().keys() {
            assert!(name == "T1Field" || SECTIONS.iter().any(|(d, _)| d == name), "{name} has no section");
        }
        for field in ["`qa0`", "`threshold`", "`sigma`", "`ftol`", "`strains`", "`rescale_h0`", "`sha256`"] {
            assert!(md.contains(field), "{field}");
        }
        assert!(!md.contains("[`"), "rustdoc links are rendered plain");
    }

    #[test]
    fn docs_text_is_one_line_with_plain_links() {
        assert_eq!(text(&Value::from("a [`X`](y) b\n[`Z`] c")), "a `X` b `Z` c");
    }
}

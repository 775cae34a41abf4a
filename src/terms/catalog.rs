//! Terms that describe themselves: the optional energy terms a scene enables by name, each
//! declaring its parameters (meaning, unit, default, allowed range), the energy component it
//! reports and how it builds its [`EnergyTerm`] (which splits its energy by cell; tyssue's effectors, which
//! declare their element, label and parameter specs, are the model).
//!
//! A scene enables such a term under `[model.terms.NAME]`; a model spec without terms writes no
//! `terms` table, so every scene key from before there were optional terms is unchanged. The
//! scene's validation, the model it builds, the VTK export's per-cell energies, `monolayer energy`
//! and the scene reference all iterate over [`OPTIONAL_TERMS`]: adding a term is its own file and
//! one line here (docs/design.md, *Adding a term*).

use super::{Component, EnergyTerm};
use crate::error::StateError;
use std::collections::BTreeMap;

/// One parameter of an optional term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameter {
    /// Name under `[model.terms.TERM]`.
    pub name: &'static str,
    /// What it is, in the paper's notation.
    pub meaning: &'static str,
    /// Unit in the model's units (docs/model.md §1).
    pub unit: &'static str,
    /// The value a scene that leaves it out runs with (written into the canonical TOML); `None`:
    /// required.
    pub default: Option<f64>,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// The allowed range in words, for messages and the reference.
    pub allowed: &'static str,
}

/// A term's parameter values, in the order of [`DescribedTerm::parameters`], checked against
/// their ranges.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    names: &'static [Parameter],
    values: Vec<f64>,
}

impl Values {
    /// The value of parameter `name` (a name the term declares).
    pub fn get(&self, name: &str) -> f64 {
        let i = self.names.iter().position(|p| p.name == name);
        self.values[i.unwrap_or_else(|| panic!("the term declares no parameter {name}"))]
    }
}

/// An energy term that a scene enables by name.
pub trait DescribedTerm: std::fmt::Debug + Sync {
    /// The energy component it reports.
    fn component(&self) -> Component;
    /// Its name under `[model.terms]`: its component's key in outputs.
    fn name(&self) -> &'static str {
        self.component().name()
    }
    /// Its energy in the paper's notation, with what it stands for.
    fn meaning(&self) -> &'static str;
    /// Its parameters.
    fn parameters(&self) -> &'static [Parameter];
    /// The term at tissue height `h0` (which also splits its energy by cell,
    /// [`EnergyTerm::cell_energies`]).
    fn build(&self, values: &Values, h0: f64) -> Box<dyn EnergyTerm>;
}

/// Every optional term, in the order a model adds them.
pub const OPTIONAL_TERMS: &[&dyn DescribedTerm] = &[&super::BasalPerimeter];

/// The `[model.terms]` table of a scene: term name → parameter name → value.
pub type TermTable = BTreeMap<String, BTreeMap<String, f64>>;

/// The names a scene may use, for messages.
fn known_terms() -> String {
    let names: Vec<&str> = OPTIONAL_TERMS.iter().map(|t| t.name()).collect();
    format!("the optional terms are {}", names.join(", "))
}

/// Checks a `[model.terms]` table and returns each enabled term with its values, in the order
/// of [`OPTIONAL_TERMS`]: every name must be a term, every parameter one the term declares, every
/// required parameter given and every value within its range.
pub fn resolve(table: &TermTable) -> Result<Vec<(&'static dyn DescribedTerm, Values)>, StateError> {
    for name in table.keys() {
        if !OPTIONAL_TERMS.iter().any(|t| t.name() == name) {
            return Err(StateError::TermField { field: format!("model.terms.{name}"), problem: known_terms() });
        }
    }
    let mut out = Vec::new();
    for &term in OPTIONAL_TERMS {
        let Some(given) = table.get(term.name()) else { continue };
        let params = term.parameters();
        if let Some(bad) = given.keys().find(|k| !params.iter().any(|p| p.name == k.as_str())) {
            let names: Vec<&str> = params.iter().map(|p| p.name).collect();
            return Err(StateError::TermField {
                field: format!("model.terms.{}.{bad}", term.name()),
                problem: format!("not a parameter of the term (its parameters are {})", names.join(", ")),
            });
        }
        let mut values = Vec::with_capacity(params.len());
        for p in params {
            let field = format!("model.terms.{}.{}", term.name(), p.name);
            let value = match (given.get(p.name), p.default) {
                (Some(&v), _) => v,
                (None, Some(d)) => d,
                (None, None) => {
                    return Err(StateError::TermField {
                        field,
                        problem: format!("required ({}: {})", p.meaning, p.allowed),
                    })
                }
            };
            if !(value.is_finite() && (p.min..=p.max).contains(&value)) {
                return Err(StateError::TermOutOfRange { field, value, allowed: p.allowed });
            }
            values.push(value);
        }
        out.push((term, Values { names: params, values }));
    }
    Ok(out)
}

/// The table with every known term's left-out parameters set to their defaults: the canonical
/// form a scene's key hashes, so that a parameter left out and one given at its default are one
/// run. Unknown names are kept for [`resolve`] to refuse.
pub fn with_defaults(mut table: TermTable) -> TermTable {
    for &term in OPTIONAL_TERMS {
        if let Some(given) = table.get_mut(term.name()) {
            for p in term.parameters() {
                if let Some(d) = p.default {
                    given.entry(p.name.to_string()).or_insert(d);
                }
            }
        }
    }
    table
}

/// The scene reference's section on the optional terms (Markdown), from their declarations.
pub fn reference() -> String {
    let mut out = String::from(
        "\n## Optional terms (`[model.terms.NAME]`)\n\n\
         Energy terms a scene adds to the 3D model by name, each a table of its parameters \
         (`[model.terms.basal_perimeter]` with `kpb = 10.0`, `qb0 = 3.8`); the term's energy is \
         reported under its name. None is enabled by default. Not with `ape_2d`.\n",
    );
    for term in OPTIONAL_TERMS {
        out.push_str(&format!("\n### `{}`\n\n{}\n\n", term.name(), term.meaning()));
        out.push_str("| parameter | unit | default | meaning, allowed values |\n| --- | --- | --- | --- |\n");
        for p in term.parameters() {
            let default = p.default.map_or("required".to_string(), |d| format!("`{d:?}`"));
            out.push_str(&format!(
                "| `{}` | {} | {default} | {}. Allowed: {}. |\n",
                p.name, p.unit, p.meaning, p.allowed
            ));
        }
    }
    out
}

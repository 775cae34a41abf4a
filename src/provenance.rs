//! Provenance carried by every output: what produced it, from what, with which code.

use serde::{Deserialize, Serialize};

/// Crate version and git revision of this build (`-dirty` when built from uncommitted changes).
pub fn code_version() -> (&'static str, &'static str) {
    (env!("CARGO_PKG_VERSION"), env!("MONOLAYER_GIT_REV"))
}

/// Where an output came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The command or protocol that produced the output.
    pub producer: String,
    /// Its parameters, as given (seed included).
    pub parameters: serde_json::Value,
    /// Crate version.
    pub crate_version: String,
    /// Git revision of the build.
    pub git_revision: String,
}

impl Provenance {
    /// Provenance of an output produced now by `producer` with `parameters`.
    pub fn new(producer: &str, parameters: serde_json::Value) -> Self {
        let (v, g) = code_version();
        Self { producer: producer.into(), parameters, crate_version: v.into(), git_revision: g.into() }
    }

    /// As a JSON value.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("provenance is plain data")
    }

    /// As the header of a CSV table: the pretty-printed JSON, each line behind `# `
    /// (docs/data.md, *Provenance header*).
    pub fn csv_header(&self) -> String {
        let json = serde_json::to_string_pretty(self).expect("provenance is plain data");
        json.lines().map(|l| format!("# {l}\n")).collect()
    }
}

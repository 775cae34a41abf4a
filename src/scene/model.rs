//! The `[model]` of a scene: which energy terms act, with their parameters
//! ([`ModelSpec`], the small-angle repulsion's [`AngleSpec`], the optional terms of
//! [`crate::terms::catalog`]); the model it builds and its energy per cell.

use crate::error::StateError;
use crate::state::Tissue;
use crate::terms::catalog::{self, TermTable};
use crate::terms::{ApeParams, Model, MonolayerParams, SmallAngleRepulsion};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The small-angle repulsion's parameters, when a scene enables it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AngleSpec {
    /// Modulus `k_α`. Unit: energy. Allowed: >= 0.
    #[serde(default = "one")]
    pub k_alpha: f64,
    /// Threshold angle `α0`. Unit: radian. Allowed: in (0, π).
    #[serde(default = "alpha0")]
    pub alpha0: f64,
    /// Corners with an apical edge shorter than this are inactive (the T1 threshold; see
    /// [`SmallAngleRepulsion`]). Unit: length. Allowed: >= 0.
    #[serde(default = "min_edge")]
    pub min_edge: f64,
}

// The small-angle defaults have one home, the term itself.
fn min_edge() -> f64 {
    SmallAngleRepulsion::default().min_edge()
}
fn one() -> f64 {
    SmallAngleRepulsion::default().k_alpha()
}
fn alpha0() -> f64 {
    SmallAngleRepulsion::default().alpha0()
}

impl AngleSpec {
    /// Checks the ranges, naming the field (`model.small_angle.…`).
    pub fn validate(&self) -> Result<(), StateError> {
        if !(self.k_alpha.is_finite() && self.k_alpha >= 0.0) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.k_alpha",
                value: self.k_alpha,
                allowed: "a finite number >= 0",
            });
        }
        if !(self.alpha0.is_finite() && self.alpha0 > 0.0 && self.alpha0 < std::f64::consts::PI) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.alpha0",
                value: self.alpha0,
                allowed: "an angle in (0, π) radians",
            });
        }
        if !(self.min_edge.is_finite() && self.min_edge >= 0.0) {
            return Err(StateError::OutOfRange {
                field: "model.small_angle.min_edge",
                value: self.min_edge,
                allowed: "a finite length >= 0",
            });
        }
        Ok(())
    }
}

impl Default for AngleSpec {
    /// The paper's k_α = 1, α0 = 0.05, with corners inactive below the T1 threshold.
    fn default() -> Self {
        let d = SmallAngleRepulsion::default();
        Self { k_alpha: d.k_alpha(), alpha0: d.alpha0(), min_edge: d.min_edge() }
    }
}
fn kp_default() -> f64 {
    crate::terms::PAPER_KP
}
fn kv_default() -> f64 {
    crate::terms::PAPER_KV
}

/// One component's energy of every cell, in cell order ([`ModelSpec::cell_energies`]).
pub type CellEnergy = (crate::terms::Component, Vec<f64>);

/// Energy terms and parameters of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Apical perimeter modulus k_p (0 leaves the term out). Unit: energy. Allowed: 0 to 10⁶.
    #[serde(default = "kp_default")]
    pub kp: f64,
    /// Volume modulus k_V. Unit: energy. Allowed: 0 to 10⁶.
    #[serde(default = "kv_default")]
    pub kv: f64,
    /// Apical target shape index q_a0 (the regular hexagon's is 3.72). Unit: dimensionless.
    /// Allowed: 0 to 100.
    pub qa0: f64,
    /// The small-angle repulsion, if enabled (`small_angle = {}` for the paper's parameters).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub small_angle: Option<AngleSpec>,
    /// Simulate the matched 2D APE model (paper Eq. 3, without its constant C) on the apical
    /// layer instead of the 3D model; the basal layer is kept a copy of the apical one. Allowed:
    /// with k_p > 0.
    #[serde(default)]
    pub ape_2d: bool,
    /// Each cell's own apical target shape index (a mixed tissue), in the tissue's cell order;
    /// replaces `qa0` cell by cell. Unit: dimensionless. Allowed: one value from 0 to 100 per cell
    /// of the tissue; 3D model only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qa0_cells: Option<Vec<f64>>,
    /// Add the line tensions `Σ_k γ_k (l_a + l_b)` of the tissue's junctions (its
    /// `junction_tensions`, as a state file, a noisy stage or disorder generation leaves them; none
    /// = no energy) to the energy in every stage.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub line_tension: bool,
    /// Optional terms by name, each a table of its parameters (`[model.terms.basal_perimeter]`;
    /// the section *Optional terms* lists them); left-out parameters take their defaults. 3D
    /// model only.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty", deserialize_with = "terms_with_defaults")]
    pub terms: TermTable,
}

/// Reads `[model.terms]` with every left-out parameter at its default (the canonical form).
fn terms_with_defaults<'de, D: serde::Deserializer<'de>>(d: D) -> Result<TermTable, D::Error> {
    Ok(catalog::with_defaults(TermTable::deserialize(d)?))
}

impl ModelSpec {
    /// The 3D model of these parameters, no other term.
    pub fn from_params(p: MonolayerParams) -> Self {
        Self {
            kp: p.kp,
            kv: p.kv,
            qa0: p.qa0,
            small_angle: None,
            ape_2d: false,
            qa0_cells: None,
            line_tension: false,
            terms: TermTable::new(),
        }
    }

    /// The 3D model's parameters (k_p, k_V, q_a0).
    pub fn params(&self) -> MonolayerParams {
        MonolayerParams { kp: self.kp, kv: self.kv, qa0: self.qa0 }
    }

    /// The model with exactly the enabled terms.
    pub fn build(&self, h0: f64) -> Result<Model, StateError> {
        let p = self.params();
        p.validate()?;
        self.validate_cells()?;
        let mut m = if self.ape_2d {
            if self.kp <= 0.0 {
                return Err(StateError::OutOfRange { field: "model.kp", value: self.kp, allowed: "> 0 with ape_2d" });
            }
            Model::ape_2d(&ApeParams::matched(&p, h0))
        } else if let Some(q) = &self.qa0_cells {
            // One target per cell: the separate terms (the fused kernel takes one target).
            let mut m = Model::new().with(crate::terms::LateralTension::default());
            if self.kp > 0.0 {
                let p0 = q.iter().map(|&qa0| MonolayerParams { qa0, ..p }.target_perimeter(h0)).collect();
                m = m.with(crate::terms::CellPerimeterElasticity { kp: self.kp, p0 });
            }
            if self.kv > 0.0 {
                m = m.with(crate::terms::VolumeElasticity { kv: self.kv, v0: 1.0 });
            }
            m
        } else {
            Model::monolayer(&p, h0)
        };
        if self.line_tension {
            m = m.with(crate::terms::LineTension);
        }
        if let Some(a) = self.small_angle {
            m = m.with(SmallAngleRepulsion::new(a.k_alpha, a.alpha0, a.min_edge));
        }
        for (term, values) in self.optional_terms()? {
            m.push(term.build(&values, h0));
        }
        Ok(m)
    }

    /// The enabled optional terms with their checked values (none with `ape_2d`).
    pub fn optional_terms(&self) -> Result<Vec<(&'static dyn catalog::DescribedTerm, catalog::Values)>, StateError> {
        let terms = catalog::resolve(&self.terms)?;
        if let (true, Some((term, _))) = (self.ape_2d, terms.first()) {
            return Err(StateError::TermField {
                field: format!("model.terms.{}", term.name()),
                problem: "absent with ape_2d (optional terms are for the 3D model)".into(),
            });
        }
        Ok(terms)
    }

    pub(super) fn validate_cells(&self) -> Result<(), StateError> {
        let Some(q) = &self.qa0_cells else { return Ok(()) };
        if self.ape_2d {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "absent with ape_2d (per-cell targets are for the 3D model)",
            });
        }
        if q.is_empty() || q.len() > crate::state::MAX_CELLS {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "one value per cell (1 to 2^20 values)",
            });
        }
        if let Some(&bad) = q.iter().find(|x| !(x.is_finite() && (0.0..=crate::terms::MAX_QA0).contains(*x))) {
            return Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: bad,
                allowed: "values from 0 to 100 (the regular hexagon's q is 3.72)",
            });
        }
        Ok(())
    }

    /// Checks the model against the tissue it acts on: one `qa0_cells` value per cell.
    pub fn check_tissue(&self, tissue: &Tissue) -> Result<(), StateError> {
        match &self.qa0_cells {
            Some(q) if q.len() != tissue.n_cells() => Err(StateError::OutOfRange {
                field: "model.qa0_cells",
                value: q.len() as f64,
                allowed: "exactly one value per cell of the tissue",
            }),
            _ => Ok(()),
        }
    }

    /// The energy of every cell, per reported component of the 3D model, in cell order, as each
    /// term of the built model splits its energy ([`crate::terms::Model::cell_energies`]:
    /// `lateral` half its lateral faces' area, each face shared by two cells; `line_tension`
    /// half of each of its junctions' `γ (l_a + l_b)`); they sum to the model's component
    /// energies. The small-angle repulsion is auxiliary and left out. `None` for the 2D APE
    /// model.
    pub fn cell_energies(&self, tissue: &Tissue) -> Result<Option<Vec<CellEnergy>>, StateError> {
        if self.ape_2d {
            return Ok(None);
        }
        self.check_tissue(tissue)?;
        Ok(self.build(tissue.h0())?.cell_energies(tissue))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::Evaluation;

    /// Each reported component's per-cell energies, as the built model's terms split them, sum
    /// to the component's evaluated energy: the fused kernel, the separate terms (k_p = 0 with
    /// the basal perimeter term), one target per cell, and line tensions.
    #[test]
    fn every_terms_cell_energies_sum_to_its_energy() {
        let mut t = crate::honeycomb(&crate::HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.08, seed: 3 }).unwrap();
        let gamma: Vec<f64> = (0..t.topology().junctions.len()).map(|k| 0.1 + 0.01 * k as f64).collect();
        t.set_junction_tensions(Some(gamma)).unwrap();
        let qa0_cells: Vec<String> = (0..16).map(|c| format!("{}", 3.0 + 0.05 * c as f64)).collect();
        for model in [
            "qa0 = 3.8".to_string(),
            "qa0 = 3.8\nkp = 0.0\n[terms.basal_perimeter]\nqb0 = 3.7".to_string(),
            format!("qa0 = 3.8\nqa0_cells = [{}]", qa0_cells.join(", ")),
            "qa0 = 3.9\nline_tension = true\nsmall_angle = { k_alpha = 1.0, alpha0 = 0.5, min_edge = 0.01 }"
                .to_string(),
        ] {
            let spec: ModelSpec = toml::from_str(&model).unwrap();
            let mut m = spec.build(t.h0()).unwrap();
            let mut eval = Evaluation::default();
            m.evaluate(&t, &mut eval);
            let cells = spec.cell_energies(&t).unwrap().unwrap();
            let reported: Vec<_> = m.reported_energies(&eval).iter().map(|(c, _)| c).collect();
            assert_eq!(cells.iter().map(|(c, _)| *c).collect::<Vec<_>>(), reported, "{model}");
            for (c, w) in &cells {
                let (sum, total) = (w.iter().sum::<f64>(), m.term_energy(&eval, *c));
                assert!((sum - total).abs() <= 1e-11 * total.abs().max(1.0), "{model}: {c} {sum} vs {total}");
            }
        }
    }
}

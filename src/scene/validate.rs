//! A scene's ranges that serde cannot check, each error naming its field.

use super::*;

impl Scene {
    /// Checks ranges that serde cannot, naming the field: the tissue source's and the
    /// [`Procedure`]'s.
    pub fn validate(&self) -> Result<(), StateError> {
        match &self.tissue {
            TissueSource::Honeycomb { nx, ny, h0, jitter, seed } => {
                HoneycombSpec { nx: *nx, ny: *ny, h0: *h0, jitter: *jitter, seed: *seed }.validate()?
            }
            TissueSource::Disorder(spec) => spec.validate()?,
            TissueSource::Relaxed { scene } => scene.validate()?,
            TissueSource::State { path, sha256 } => {
                if path.as_os_str().is_empty() {
                    return Err(StateError::OutOfRange {
                        field: "tissue.path",
                        value: 0.0,
                        allowed: "the path of a state file",
                    });
                }
                if !(sha256.is_empty() || (sha256.len() == 64 && sha256.bytes().all(|b| b.is_ascii_hexdigit()))) {
                    return Err(StateError::OutOfRange {
                        field: "tissue.sha256",
                        value: sha256.len() as f64,
                        allowed: "64 hexadecimal digits (the file's SHA-256), or absent",
                    });
                }
            }
        }
        self.procedure().validate()
    }
}

impl Procedure<'_> {
    /// Checks the ranges of everything but the tissue, naming the field.
    pub fn validate(&self) -> Result<(), StateError> {
        if self.stages.is_empty() && self.protocol.is_none() {
            return Err(StateError::OutOfRange {
                field: "stages",
                value: 0.0,
                allowed: "at least one stage (or a protocol)",
            });
        }
        if let Some(relax) = self.validate_protocol()? {
            relax.validate()?;
        }
        if let Some(a) = &self.model.small_angle {
            a.validate()?;
        }
        for st in self.stages {
            validate_stage(st)?;
        }
        if let Some(h0) = self.rescale_h0 {
            crate::state::check_h0("rescale_h0", h0)?;
        }
        self.model.validate_cells()?;
        self.model.optional_terms()?;
        // The parameters' own names, as the scene spells them.
        self.model.params().validate().map_err(|e| match e {
            StateError::OutOfRange { field, value, allowed } => StateError::OutOfRange {
                field: match field {
                    "kp" => "model.kp",
                    "kv" => "model.kv",
                    "qa0" => "model.qa0",
                    other => other,
                },
                value,
                allowed,
            },
            other => other,
        })
    }

    /// Checks the protocol's own fields; returns the integrator it relaxes with, if any.
    fn validate_protocol(&self) -> Result<Option<&Integrator>, StateError> {
        Ok(match self.protocol {
            Some(Protocol::PureShear { strains, relax }) => {
                if strains.len() < 3 || strains.iter().any(|x| !(x.is_finite() && *x > 0.5 && *x < 2.0)) {
                    return Err(StateError::OutOfRange {
                        field: "protocol.strains",
                        value: strains.len() as f64,
                        allowed: "at least 3 strains, each in (0.5, 2)",
                    });
                }
                let condition = crate::analysis::fit::condition_number(strains);
                if condition > crate::analysis::fit::MAX_CONDITION {
                    return Err(StateError::OutOfRange {
                        field: "protocol.strains (condition number of the harmonic fit)",
                        value: condition,
                        allowed: "at most 1e4: at least 3 distinct strains, spread over their range",
                    });
                }
                Some(relax)
            }
            Some(Protocol::T1Barrier { junctions, relax, .. }) => {
                if *junctions == 0 || *junctions > 3 * crate::state::MAX_CELLS {
                    return Err(StateError::OutOfRange {
                        field: "protocol.junctions",
                        value: *junctions as f64,
                        allowed: "1 to 3·2^20 (3 junctions per cell, at most 2^20 cells), and at most the tissue's",
                    });
                }
                Some(relax)
            }
            Some(Protocol::LinearResponse { relax }) => Some(relax),
            None => None,
        })
    }
}

/// Checks one stage: its integrator, T1s, noise and halvings, and that FIRE stages have neither
/// T1s nor noise.
fn validate_stage(st: &Stage) -> Result<(), StateError> {
    if let Some(t1) = &st.t1 {
        t1.validate()?;
    }
    if let Some(noise) = &st.noise {
        noise.validate()?;
        if matches!(st.integrator, Integrator::Fire { .. }) {
            return Err(StateError::OutOfRange {
                field: "stages.noise",
                value: noise.sigma,
                allowed: "absent for FIRE stages (noise needs a time: use an Euler stage)",
            });
        }
    }
    if st.halvings > MAX_HALVINGS {
        return Err(StateError::OutOfRange {
            field: "stages.halvings",
            value: st.halvings as f64,
            allowed: "0 to 20 (Δt / 2^20 is below any useful step)",
        });
    }
    st.integrator.validate()?;
    if matches!(st.integrator, Integrator::Fire { .. }) && st.t1.is_some() {
        return Err(StateError::OutOfRange {
            field: "stages.t1",
            value: 1.0,
            allowed: "absent for FIRE stages (a minimiser has no trajectory for T1s)",
        });
    }
    Ok(())
}

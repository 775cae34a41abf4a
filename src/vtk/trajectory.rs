//! A run written as a VTK time series: a `.vtu` frame every so many steps and the `.pvd` that
//! lists them.

use super::{pvd, vtu, Encoding};
use crate::dynamics::Observer;
use crate::state::Tissue;

/// A run written as a VTK time series in a folder: `frame_NNNNNN.vtu`, one every `every` Euler
/// steps (and the state each stage hands on), and `trajectory.pvd` listing them, rewritten after
/// every frame so that an interrupted run leaves a valid series. A frame's time (the `.pvd`'s
/// timestep and the file's `TimeValue`) is the simulated time since the run began, the Euler
/// stages' times added up (a FIRE stage takes none: its end frame has the time of the state it
/// started from); each frame's provenance gives its stage, step and the time within the stage.
///
/// As an [`Observer`] of a scene it follows the scene's stages: an attempt of a stage that the
/// stability guard stopped is discarded (its frames are deleted) when the stage restarts at a
/// smaller Δt.
#[derive(Debug)]
pub struct Trajectory {
    dir: std::path::PathBuf,
    every: u64,
    model: Option<crate::scene::ModelSpec>,
    provenance: serde_json::Value,
    pub(super) frames: Vec<(f64, String)>,
    stage: usize,
    /// Time at which the current stage began, and the current stage's time so far.
    offset: f64,
    stage_time: f64,
    stage_first_frame: usize,
    /// Whether the newest frame shows the current state (nothing moved since).
    current: bool,
    written: u64,
    error: Option<anyhow::Error>,
}

impl Trajectory {
    /// A writer into `dir` (created), a frame every `every` steps (at least 1); each frame with
    /// the per-cell energies of `model` when given.
    pub fn new(
        dir: &std::path::Path,
        every: u64,
        model: Option<crate::scene::ModelSpec>,
        provenance: serde_json::Value,
    ) -> anyhow::Result<Self> {
        if every == 0 {
            anyhow::bail!("every = 0 is out of range: a frame every N >= 1 steps");
        }
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            every,
            model,
            provenance,
            frames: Vec::new(),
            stage: 0,
            offset: 0.0,
            stage_time: 0.0,
            stage_first_frame: 0,
            current: false,
            written: 0,
            error: None,
        })
    }

    /// Writes a frame of `tissue` at step `step` and time `t` of the current stage.
    pub fn frame(&mut self, tissue: &Tissue, step: u64, t: f64) -> anyhow::Result<()> {
        self.stage_time = t;
        self.write(tissue, serde_json::json!({"stage": self.stage, "step": step, "t": t}))
    }

    fn write(&mut self, tissue: &Tissue, frame: serde_json::Value) -> anyhow::Result<()> {
        let name = format!("frame_{:06}.vtu", self.written);
        let mut prov = self.provenance.clone();
        prov["frame"] = frame;
        let time = self.offset + self.stage_time;
        let energies = match &self.model {
            Some(m) => m.cell_energies(tissue)?,
            None => None,
        };
        let doc = vtu(tissue, energies.as_deref(), &prov, Some(time), Encoding::Binary);
        crate::io_util::write_atomic(&self.dir.join(&name), &doc)?;
        self.written += 1;
        self.frames.push((time, name));
        self.current = true;
        self.write_pvd()
    }

    fn write_pvd(&self) -> anyhow::Result<()> {
        crate::io_util::write_atomic(&self.dir.join("trajectory.pvd"), pvd(&self.frames).as_bytes())
    }

    /// The frames written, or the first error met while writing them as an observer.
    pub fn finish(self) -> anyhow::Result<usize> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.frames.len()),
        }
    }

    fn record(&mut self, result: anyhow::Result<()>) {
        if let (Err(e), None) = (result, &self.error) {
            self.error = Some(e);
        }
    }
}

impl Observer for Trajectory {
    fn observe(&mut self, _: u64, _: f64, _: &crate::terms::Evaluation) {}

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        self.current = false;
        self.stage_time = t;
        if step.is_multiple_of(self.every) && self.error.is_none() {
            let r = self.frame(tissue, step, t);
            self.record(r);
        }
    }

    fn stage_started(&mut self, stage: usize, attempt: u32) {
        if attempt > 0 {
            for (_, name) in self.frames.drain(self.stage_first_frame..) {
                let _ = std::fs::remove_file(self.dir.join(name));
            }
            let r = self.write_pvd();
            self.record(r);
        } else {
            self.stage_first_frame = self.frames.len();
            self.offset += self.stage_time;
        }
        self.stage_time = 0.0;
        self.stage = stage;
        self.current = false;
    }

    fn stage_ended(&mut self, _: usize, tissue: &Tissue) {
        if !self.current && self.error.is_none() {
            let r = self.write(tissue, serde_json::json!({"stage": self.stage, "end_of_stage": true}));
            self.record(r);
        }
    }
}

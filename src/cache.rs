//! The run cache: every finished run on disk, keyed by what determines its result.
//!
//! An entry is `ROOT/runs/<key>.json` holding the scene, the code versions and the result;
//! initial tissues made by disorder generation are entries of their own under `ROOT/tissues/`,
//! shared by every scene that starts from them. The key is a 64-bit FNV-1a hash of the scene's
//! canonical TOML, the crate version and [`PHYSICS_VERSION`]; an entry is served only if the
//! scene and versions stored in it equal the request, so neither a hash collision nor an edited
//! scene can return a stale result. Entries are written to a temporary file and renamed: an
//! interrupted run leaves nothing that looks finished, and every finished run survives.

use crate::dynamics::Silent;
use crate::io_util::write_atomic;
use crate::provenance::Provenance;
use crate::scene::{RunResult, Scene, TissueSource};
use crate::state::{StateFile, Tissue};
use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version of the physics: bump it whenever a change alters the numbers a run produces, so that
/// every cached run is recomputed. (The crate version is part of the key as well.)
///
/// - 4: the fused kernel and the lateral faces use fused multiply-adds, and the fused kernel's
///   volume gradient combines the two cells' frames into one linear form (last bits only).
/// - 5: T1 transitions edit the topology locally instead of recompiling it: junction order,
///   cell blocks and cell frames after a T1 differ from a full compile's, so every run with T1s
///   takes a different (equally valid) trajectory; the T1-barrier protocol samples only junctions
///   longer than the T1 threshold in its reference state.
pub const PHYSICS_VERSION: u32 = 5;

/// Version of FIRE's fixed-topology handling ([`crate::protocols::mechanics::relax_fixed`]),
/// part of the key of every scene that minimises with FIRE (and only of those, so that a change
/// here does not invalidate the Euler runs): 2 since mid-height edges are held as well; 3 since
/// closing edges are held while FIRE runs instead of after a stalled run.
pub const FIRE_VERSION: u32 = 3;

/// FNV-1a, 64 bit: a stable hash (unlike `std`'s, it is specified and never changes).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[derive(Serialize, Deserialize)]
struct Entry<S, R> {
    request: S,
    crate_version: String,
    physics_version: u32,
    result: R,
    provenance: Provenance,
    /// Wall time of the computation in seconds (not part of the result: it calibrates the cost
    /// estimates of [`crate::plan`]). Absent in entries written before it was recorded.
    #[serde(default)]
    wall_seconds: Option<f64>,
}

/// A run cache rooted at a folder.
#[derive(Clone, Debug)]
pub struct RunCache {
    root: PathBuf,
}

impl RunCache {
    /// A cache in `root` (created on first write).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// The cache folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    fn key_of(text: &str) -> String {
        let material = format!("{text}\ncrate {}\nphysics {PHYSICS_VERSION}\n", env!("CARGO_PKG_VERSION"));
        format!("{:016x}", fnv1a64(material.as_bytes()))
    }

    /// The key of a scene.
    pub fn key(scene: &Scene) -> String {
        let mut text = scene.to_toml();
        if scene.uses_fire() {
            text.push_str(&format!("\nfire {FIRE_VERSION}\n"));
        }
        Self::key_of(&text)
    }

    /// Path of a scene's entry.
    pub fn run_path(&self, scene: &Scene) -> PathBuf {
        self.root.join("runs").join(format!("{}.json", Self::key(scene)))
    }

    fn load<S: PartialEq + for<'de> Deserialize<'de>, R: for<'de> Deserialize<'de>>(
        path: &Path,
        request: &S,
    ) -> Option<R> {
        let text = std::fs::read_to_string(path).ok()?;
        let e: Entry<S, R> = serde_json::from_str(&text).ok()?;
        (e.request == *request && e.crate_version == env!("CARGO_PKG_VERSION") && e.physics_version == PHYSICS_VERSION)
            .then_some(e.result)
    }

    fn store<S: Serialize, R: Serialize>(
        path: &Path,
        request: &S,
        result: &R,
        producer: &str,
        wall_seconds: f64,
    ) -> Result<()> {
        let e = Entry {
            request,
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            physics_version: PHYSICS_VERSION,
            result,
            provenance: Provenance::new(producer, serde_json::to_value(request)?),
            wall_seconds: Some(wall_seconds),
        };
        write_atomic(path, serde_json::to_string(&e)?.as_bytes())
    }

    /// The cached result of a scene, if present and valid.
    pub fn get(&self, scene: &Scene) -> Option<RunResult> {
        Self::load(&self.run_path(scene), scene)
    }

    /// The scene and result of the run entry with key `key` (the name of a file in
    /// `CACHE/runs/` without `.json`): an error names the file if it is missing, unreadable, made
    /// by another version, or holds a scene whose key is not its name.
    pub fn get_by_key(&self, key: &str) -> Result<(Scene, RunResult)> {
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_hexdigit()) {
            anyhow::bail!("run key {key:?}: a key is the hexadecimal name of a file in {}/runs", self.root.display());
        }
        let path = self.root.join("runs").join(format!("{key}.json"));
        let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
        let e: Entry<Scene, RunResult> =
            serde_json::from_str(&text).with_context(|| format!("{} is not a run entry", path.display()))?;
        if e.crate_version != env!("CARGO_PKG_VERSION") || e.physics_version != PHYSICS_VERSION {
            anyhow::bail!(
                "{} was made by monolayer {} at physics version {} (this is {} at {PHYSICS_VERSION}); run its scene again",
                path.display(),
                e.crate_version,
                e.physics_version,
                env!("CARGO_PKG_VERSION")
            );
        }
        if Self::key(&e.request) != key {
            anyhow::bail!("{} holds a scene whose key is {}, not its name", path.display(), Self::key(&e.request));
        }
        Ok((e.request, e.result))
    }

    /// The key of a tissue source (the cache entry of a disorder tissue).
    pub fn tissue_key(source: &TissueSource) -> String {
        Self::key_of(&toml::to_string(source).expect("plain data"))
    }

    /// Path of a tissue source's entry (only disorder tissues are stored).
    pub fn tissue_path(&self, source: &TissueSource) -> PathBuf {
        self.root.join("tissues").join(format!("{}.json", Self::tissue_key(source)))
    }

    /// Whether the cache holds a valid entry for a disorder tissue.
    pub fn has_tissue(&self, source: &TissueSource) -> bool {
        Self::load::<TissueSource, StateFile>(&self.tissue_path(source), source).is_some()
    }

    /// Wall time recorded with a scene's entry, if the entry exists and recorded one.
    pub fn wall_seconds(&self, scene: &Scene) -> Option<f64> {
        Self::recorded_wall(&self.run_path(scene))
    }

    fn recorded_wall(path: &Path) -> Option<f64> {
        let text = std::fs::read_to_string(path).ok()?;
        let e: Entry<serde::de::IgnoredAny, serde::de::IgnoredAny> = serde_json::from_str(&text).ok()?;
        e.wall_seconds
    }

    /// Wall time recorded with a disorder tissue's entry, if present.
    pub fn tissue_wall_seconds(&self, source: &TissueSource) -> Option<f64> {
        Self::recorded_wall(&self.tissue_path(source))
    }

    /// Wall time of a scene's run plus everything it started from (a disorder tissue, another
    /// scene's run), or `None` if any part is missing or was cached without a recorded time.
    pub fn cost_seconds(&self, scene: &Scene) -> Option<f64> {
        let source = match &scene.tissue {
            TissueSource::Disorder(_) => self.tissue_wall_seconds(&scene.tissue)?,
            TissueSource::Relaxed { scene } => self.cost_seconds(scene)?,
            TissueSource::Honeycomb { .. } => 0.0,
        };
        Some(self.wall_seconds(scene)? + source)
    }

    /// The initial tissue of a source: disorder tissues are computed once and cached.
    pub fn tissue(&self, source: &TissueSource, force: bool) -> Result<Tissue> {
        if let TissueSource::Relaxed { scene } = source {
            return Ok(self.run(scene, force)?.0.state.into_tissue()?);
        }
        let TissueSource::Disorder(spec) = source else { return source.build() };
        let path = self.tissue_path(source);
        if !force {
            if let Some(state) = Self::load::<TissueSource, StateFile>(&path, source) {
                return Ok(state.into_tissue()?);
            }
        }
        let start = std::time::Instant::now();
        let (tissue, _) = crate::protocols::generate_disorder(spec, &mut Silent)?;
        let wall = start.elapsed().as_secs_f64();
        Self::store(&path, source, &StateFile::from_tissue(&tissue, None), "disorder", wall)?;
        Ok(tissue)
    }

    /// Every scene's cached result, in order, or the number of scenes missing from the cache.
    pub fn get_all(&self, scenes: &[Scene]) -> std::result::Result<Vec<RunResult>, usize> {
        let found: Vec<Option<RunResult>> = scenes.iter().map(|s| self.get(s)).collect();
        let missing = found.iter().filter(|r| r.is_none()).count();
        if missing > 0 {
            return Err(missing);
        }
        Ok(found.into_iter().flatten().collect())
    }

    /// Runs a scene, or returns its cached result; `force` recomputes (and overwrites).
    pub fn run(&self, scene: &Scene, force: bool) -> Result<(RunResult, bool)> {
        if !force {
            if let Some(r) = self.get(scene) {
                return Ok((r, true));
            }
        }
        let tissue = self.tissue(&scene.tissue, false)?;
        let start = std::time::Instant::now();
        let result = scene
            .run_from(tissue, &mut Silent)
            .with_context(|| format!("run {} ({})", Self::key(scene), scene.describe()))?;
        let wall = start.elapsed().as_secs_f64();
        Self::store(&self.run_path(scene), scene, &result, "scene", wall)?;
        Ok((result, false))
    }

    /// Runs many scenes on `jobs` threads (results in input order, bit-identical to a serial
    /// run: every run is independent and deterministic). Shared initial tissues are made first,
    /// once each. `on_done` is called as runs finish (for progress bars).
    pub fn run_all(
        &self,
        scenes: &[Scene],
        jobs: usize,
        force: bool,
        on_done: &(dyn Fn() + Sync),
    ) -> Result<Vec<RunResult>> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().context("thread pool")?;
        // Shared initial tissues first, once each, innermost first: disorder tissues (depth 0),
        // then the scenes whose end states other scenes start from, by nesting depth, so that no
        // two threads make the same inner state.
        let mut levels: Vec<Vec<&TissueSource>> = Vec::new();
        fn collect<'a>(src: &'a TissueSource, levels: &mut Vec<Vec<&'a TissueSource>>) -> Option<usize> {
            let depth = match src {
                TissueSource::Disorder(_) => 0,
                TissueSource::Relaxed { scene } => collect(&scene.tissue, levels).map_or(1, |d| d + 1),
                TissueSource::Honeycomb { .. } => return None,
            };
            if levels.len() <= depth {
                levels.resize_with(depth + 1, Vec::new);
            }
            if !levels[depth].contains(&src) {
                levels[depth].push(src);
            }
            Some(depth)
        }
        for s in scenes {
            collect(&s.tissue, &mut levels);
        }
        for level in &levels {
            pool.install(|| {
                level.par_iter().map(|src| self.tissue(src, force).map(|_| ())).collect::<Result<Vec<()>>>()
            })?;
        }
        pool.install(|| {
            scenes
                .par_iter()
                .map(|s| {
                    let r = self.run(s, force).map(|(r, _)| r);
                    on_done();
                    r
                })
                .collect()
        })
    }
}

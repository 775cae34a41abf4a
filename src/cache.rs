//! The run cache: every finished run on disk, keyed by what determines its result.
//!
//! An entry is `ROOT/runs/<key>.json` holding the scene, the code versions and the result;
//! initial tissues made by disorder generation are entries of their own under `ROOT/tissues/`,
//! shared by every scene that starts from them. The key is the SHA-256 of the scene's canonical
//! TOML, the crate version and [`PHYSICS_VERSION`].
//!
//! The cache trusts nothing it cannot verify. A file is `{"digest": "sha256:…", "entry": {…}}`,
//! the digest taken over the entry's exact text; an entry is served only if its digest matches,
//! its scene and versions equal the request, and (for tissues) its state is a valid tissue. An
//! entry that fails any of these, edited by hand or damaged, is reported by file, moved aside to
//! `ROOT/invalid/` and recomputed. Entries are written to a temporary file, synced, renamed and
//! the folder synced: an interrupted run leaves nothing that looks finished, and every finished
//! run survives.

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

/// Version of FIRE's fixed-topology handling ([`crate::dynamics::relax_fixed`]),
/// part of the key of every scene that minimises with FIRE (and only of those, so that a change
/// here does not invalidate the Euler runs): 2 since mid-height edges are held as well; 3 since
/// closing edges are held while FIRE runs instead of after a stalled run.
pub const FIRE_VERSION: u32 = 3;

use crate::io_util::sha256_hex;

/// What a look-up of one cache file found.
enum Lookup<R> {
    /// No file.
    Missing,
    /// A verified entry for the request.
    Found(R),
    /// A file that cannot be served, and why.
    Invalid(String),
}

/// The file form of an entry: the entry's exact text and its digest.
#[derive(Deserialize)]
struct Sealed<'a> {
    digest: String,
    #[serde(borrow)]
    entry: &'a serde_json::value::RawValue,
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

/// How a finished run was served (reported to progress callbacks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Served {
    /// Read from the cache.
    Cached,
    /// Computed now (and stored).
    Computed,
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
        sha256_hex(material.as_bytes())
    }

    /// The key of a scene.
    pub fn key(scene: &Scene) -> String {
        let mut text = scene.to_toml();
        if scene.uses_fire() {
            text.push_str(&format!("\nfire {FIRE_VERSION}\n"));
        }
        Self::key_of(&text)
    }

    /// Checks, before any work, that the cache path can be one: not a file, and without a line
    /// break (a plan's lines and SLURM scripts carry it). A missing folder is an empty cache.
    pub fn check_folder(&self) -> Result<()> {
        let root = &self.root;
        if root.exists() && !root.is_dir() {
            anyhow::bail!("--cache {}: it is a file, not a cache folder", root.display());
        }
        if root.to_string_lossy().contains(['\n', '\r']) {
            anyhow::bail!(
                "--cache {:?}: a path with a line break cannot go into a plan's lines or a SLURM script",
                root.display()
            );
        }
        Ok(())
    }

    /// Checks that the cache folder can be written (creating it), so that a read-only or
    /// misspelt cache fails before any work, not after the first run.
    pub fn check_writable(&self) -> Result<()> {
        let runs = self.root.join("runs");
        let probe = runs.join(format!(".probe.{}", std::process::id()));
        write_atomic(&probe, b"probe")
            .and_then(|()| std::fs::remove_file(&probe).with_context(|| format!("removing {}", probe.display())))
            .with_context(|| format!("the cache folder {} is not writable", self.root.display()))
    }

    /// Path of a scene's entry.
    pub fn run_path(&self, scene: &Scene) -> PathBuf {
        self.root.join("runs").join(format!("{}.json", Self::key(scene)))
    }

    /// Reads the entry at `path` and verifies its digest and versions (not yet its request).
    fn read_entry<S: for<'de> Deserialize<'de>, R: for<'de> Deserialize<'de>>(path: &Path) -> Lookup<Entry<S, R>> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Lookup::Missing,
            Err(e) => return Lookup::Invalid(format!("unreadable: {e}")),
        };
        let sealed: Sealed = match serde_json::from_str(&text) {
            Ok(s) => s,
            Err(e) => return Lookup::Invalid(format!("not a cache entry ({e})")),
        };
        let digest = format!("sha256:{}", sha256_hex(sealed.entry.get().as_bytes()));
        if sealed.digest != digest {
            return Lookup::Invalid("its content does not match its digest (edited or damaged)".into());
        }
        let e: Entry<S, R> = match serde_json::from_str(sealed.entry.get()) {
            Ok(e) => e,
            Err(e) => return Lookup::Invalid(format!("not a run entry of this build ({e})")),
        };
        if e.crate_version != env!("CARGO_PKG_VERSION") || e.physics_version != PHYSICS_VERSION {
            return Lookup::Invalid(format!(
                "made by monolayer {} at physics version {} (this is {} at {PHYSICS_VERSION})",
                e.crate_version,
                e.physics_version,
                env!("CARGO_PKG_VERSION")
            ));
        }
        Lookup::Found(e)
    }

    /// Moves an entry that cannot be served to `ROOT/invalid/`, saying so on stderr.
    fn move_aside(&self, path: &Path, reason: &str) {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let dest = self.root.join("invalid").join(format!("{name}.{stamp}.{}", std::process::id()));
        let moved = std::fs::create_dir_all(self.root.join("invalid")).and_then(|()| std::fs::rename(path, &dest));
        match moved {
            Ok(()) => eprintln!(
                "monolayer: cache entry {} cannot be served: {reason}; moved to {}",
                path.display(),
                dest.display()
            ),
            // Another process may have moved or replaced it already; the entry is not served.
            Err(e) => {
                eprintln!("monolayer: cache entry {} cannot be served: {reason} (not moved: {e})", path.display())
            }
        }
    }

    /// The verified result at `path` for `request`, moving an invalid entry aside.
    fn load<S: PartialEq + for<'de> Deserialize<'de>, R: for<'de> Deserialize<'de>>(
        &self,
        path: &Path,
        request: &S,
    ) -> Option<R> {
        let reason = match Self::read_entry::<S, R>(path) {
            Lookup::Found(e) if e.request == *request => return Some(e.result),
            Lookup::Found(_) => "it holds another request than the one its name is the key of".to_string(),
            Lookup::Missing => return None,
            Lookup::Invalid(reason) => reason,
        };
        self.move_aside(path, &reason);
        None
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
        let entry = serde_json::to_string(&e)?;
        let sealed = format!("{{\"digest\":\"sha256:{}\",\"entry\":{entry}}}", sha256_hex(entry.as_bytes()));
        write_atomic(path, sealed.as_bytes())
    }

    /// The cached result of a scene, if present and valid (an invalid entry is moved aside).
    pub fn get(&self, scene: &Scene) -> Option<RunResult> {
        self.load(&self.run_path(scene), scene)
    }

    /// The scene and result of the run entry with key `key` (the name of a file in
    /// `CACHE/runs/` without `.json`): an error names the file if it is missing, unreadable, made
    /// by another version, does not match its digest, or holds a scene whose key is not its name.
    pub fn get_by_key(&self, key: &str) -> Result<(Scene, RunResult)> {
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_hexdigit()) {
            anyhow::bail!("run key {key:?}: a key is the hexadecimal name of a file in {}/runs", self.root.display());
        }
        let path = self.root.join("runs").join(format!("{key}.json"));
        // The request is read from the entry itself, and then checked against the name.
        let e: Entry<Scene, RunResult> = match Self::read_entry(&path) {
            Lookup::Found(e) => e,
            Lookup::Missing => anyhow::bail!("reading {}: no such file", path.display()),
            Lookup::Invalid(reason) => anyhow::bail!("{} cannot be served: {reason}", path.display()),
        };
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
        self.stored_tissue(source).is_some()
    }

    /// The cached disorder tissue of a source, verified down to its geometry: an entry whose
    /// state is not a valid tissue is moved aside like any other invalid entry.
    fn stored_tissue(&self, source: &TissueSource) -> Option<Tissue> {
        let path = self.tissue_path(source);
        let state: StateFile = self.load(&path, source)?;
        match state.into_tissue() {
            Ok(t) => Some(t),
            Err(e) => {
                self.move_aside(&path, &format!("it holds an invalid tissue ({e})"));
                None
            }
        }
    }

    /// Wall time recorded with a scene's entry, if the entry exists and recorded one.
    pub fn wall_seconds(&self, scene: &Scene) -> Option<f64> {
        Self::recorded_wall(&self.run_path(scene))
    }

    fn recorded_wall(path: &Path) -> Option<f64> {
        Self::timed_request::<serde::de::IgnoredAny>(path).map(|(_, w)| w)
    }

    /// An entry's request and recorded wall time. A cost estimate only: read without verifying
    /// (the run itself is verified when served).
    fn timed_request<S: serde::de::DeserializeOwned>(path: &Path) -> Option<(S, f64)> {
        let text = std::fs::read_to_string(path).ok()?;
        let sealed: Sealed = serde_json::from_str(&text).ok()?;
        let e: Entry<S, serde::de::IgnoredAny> = serde_json::from_str(sealed.entry.get()).ok()?;
        Some((e.request, e.wall_seconds?))
    }

    /// Every run entry that recorded its wall time: its scene and seconds (read without verifying
    /// the digest: for cost estimates only).
    pub fn timed_runs(&self) -> Vec<(Scene, f64)> {
        let Ok(dir) = std::fs::read_dir(self.root.join("runs")) else { return Vec::new() };
        dir.flatten()
            .map(|entry| entry.path())
            .filter(|path| path.extension().and_then(|e| e.to_str()) == Some("json"))
            .filter_map(|path| Self::timed_request(&path))
            .collect()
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
            TissueSource::Honeycomb { .. } | TissueSource::State { .. } => 0.0,
        };
        Some(self.wall_seconds(scene)? + source)
    }

    /// The initial tissue of a source: disorder tissues are computed once and cached.
    pub fn tissue(&self, source: &TissueSource, force: bool) -> Result<Tissue> {
        self.tissue_served(source, force).map(|(t, _)| t)
    }

    /// [`RunCache::tissue`], and whether it was read from the cache or made now.
    fn tissue_served(&self, source: &TissueSource, force: bool) -> Result<(Tissue, Served)> {
        let served = |cached: bool| if cached { Served::Cached } else { Served::Computed };
        if let TissueSource::Relaxed { scene } = source {
            let (result, cached) = self.run(scene, force)?;
            return match result.state.into_tissue() {
                Ok(t) => Ok((t, served(cached))),
                Err(e) if cached => {
                    self.move_aside(&self.run_path(scene), &format!("its end state is not a valid tissue ({e})"));
                    Ok((self.run(scene, true)?.0.state.into_tissue()?, Served::Computed))
                }
                Err(e) => Err(e).with_context(|| format!("the end state of run {}", Self::key(scene))),
            };
        }
        let TissueSource::Disorder(spec) = source else { return Ok((source.build()?, Served::Computed)) };
        let path = self.tissue_path(source);
        if !force {
            if let Some(tissue) = self.stored_tissue(source) {
                return Ok((tissue, Served::Cached));
            }
        }
        let start = std::time::Instant::now();
        let (tissue, _) = crate::protocols::generate_disorder(spec, &mut Silent)?;
        let wall = start.elapsed().as_secs_f64();
        Self::store(&path, source, &StateFile::from_tissue(&tissue, None), "disorder", wall)?;
        Ok((tissue, Served::Computed))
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
    /// once each. `on_done` is called as runs finish (the shared preparations among them), saying
    /// how each was served (for progress).
    pub fn run_all(
        &self,
        scenes: &[Scene],
        jobs: usize,
        force: bool,
        on_done: &(dyn Fn(&Scene, Served) + Sync),
    ) -> Result<Vec<RunResult>> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().context("thread pool")?;
        // Shared initial tissues first, once each, level by level of the job graph
        // (`TissueSource::preparations`, `TissueSource::level`, as `plan` lists them): disorder
        // tissues and end states of scenes that start from a honeycomb, then the end states that
        // start from those, so that no two threads make the same inner state.
        let mut levels: Vec<Vec<&TissueSource>> = Vec::new();
        for source in scenes.iter().flat_map(|s| s.tissue.preparations()) {
            let Some(level) = source.level().map(|l| l as usize) else { continue };
            if levels.len() <= level {
                levels.resize_with(level + 1, Vec::new);
            }
            if !levels[level].contains(&source) {
                levels[level].push(source);
            }
        }
        for level in &levels {
            pool.install(|| {
                level
                    .par_iter()
                    .map(|src| {
                        // A shared state is a run too: reported as one, so that progress shows while
                        // the long preparations of a figure or report are made.
                        let (_, served) = self.tissue_served(src, force)?;
                        if let TissueSource::Relaxed { scene } = src {
                            on_done(scene, served);
                        }
                        Ok(())
                    })
                    .collect::<Result<Vec<()>>>()
            })?;
        }
        pool.install(|| {
            scenes
                .par_iter()
                .map(|s| {
                    let (r, cached) = self.run(s, force)?;
                    on_done(s, if cached { Served::Cached } else { Served::Computed });
                    Ok(r)
                })
                .collect()
        })
    }
}

/// Where the runs of a figure or report come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Runs {
    /// Run what the cache lacks on `jobs` threads; `force` recomputes every run.
    Compute {
        /// Parallel runs.
        jobs: usize,
        /// Recompute cached runs.
        force: bool,
    },
    /// Only read the cache (after a cluster filled it); a missing run is an error that counts them
    /// and names the `monolayer plan` command that lists them.
    CacheOnly,
}

impl Runs {
    /// The results of `scenes`, in order: computed where the cache lacks them, or only read from
    /// it; `missing` makes the error for the number of runs the cache lacks.
    pub fn results(
        self,
        cache: &RunCache,
        scenes: &[Scene],
        on_done: &(dyn Fn(&Scene, Served) + Sync),
        missing: impl FnOnce(usize) -> anyhow::Error,
    ) -> Result<Vec<RunResult>> {
        match self {
            Runs::Compute { jobs, force } => cache.run_all(scenes, jobs, force, on_done),
            Runs::CacheOnly => cache.get_all(scenes).map_err(missing),
        }
    }

    /// The result of one scene, computed or read as [`Runs::results`] does, and how it was served.
    pub fn result(self, cache: &RunCache, scene: &Scene) -> Result<(RunResult, Served)> {
        match self {
            Runs::Compute { force, .. } => {
                let (r, cached) = cache.run(scene, force)?;
                Ok((r, if cached { Served::Cached } else { Served::Computed }))
            }
            Runs::CacheOnly => cache.get(scene).map(|r| (r, Served::Cached)).ok_or_else(|| {
                anyhow::anyhow!("the run {} ({}) is not in the cache", RunCache::key(scene), scene.describe())
            }),
        }
    }
}

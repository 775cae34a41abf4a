//! What each command does: one function per command, called by the dispatcher in `main.rs`,
//! grouped by what the command works on.

mod cluster;
mod figures;
mod runs;
mod states;

pub use cluster::{plan, slurm};
pub use figures::{claims, figure};
pub use runs::{run, scene};
pub use states::{disorder, energy, export, hard_case, honeycomb, relax};

use anyhow::Result;

/// Checks that the cache can be written (creating it) and says where it is if this run created
/// it, so that a command run from another folder does not leave a `cache/` there unannounced.
pub(super) fn writable_cache(cache: &monolayer::cache::RunCache) -> Result<()> {
    let fresh = !cache.root().exists();
    cache.check_writable()?;
    if fresh {
        let at = std::path::absolute(cache.root()).unwrap_or_else(|_| cache.root().to_path_buf());
        eprintln!("created the run cache {}", at.display());
    }
    Ok(())
}

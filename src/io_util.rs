//! Small file helpers shared by every writer of the suite.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes the temporary files of concurrent writers within one process.
static WRITES: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically: a temporary file beside it is written, flushed and synced,
/// then renamed over the target, and the folder is synced, so a reader never sees a half-written
/// file and a finished file survives a power cut. The temporary name carries the process id and a
/// per-process counter, so concurrent writers of the same target (threads or processes) never
/// share a temporary file; the last rename wins whole. On any failure the temporary file is
/// removed: nothing is left behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating folder {}", dir.display()))?;
    let name = path.file_name().with_context(|| format!("{} has no file name", path.display()))?;
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{}.{}.{n}.tmp", name.to_string_lossy(), std::process::id()));
    let written = (|| -> Result<()> {
        let mut f = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        f.write_all(bytes).with_context(|| format!("writing {}", tmp.display()))?;
        f.sync_all().with_context(|| format!("syncing {}", tmp.display()))?;
        std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
    })();
    if let Err(e) = written {
        std::fs::remove_file(&tmp).ok();
        if path.is_dir() {
            return Err(e.context(format!("cannot write {}: it is a folder", path.display())));
        }
        return Err(e);
    }
    sync_folder(dir);
    Ok(())
}

/// Syncs a folder's entries to disk (the rename of a finished file), where the platform can.
fn sync_folder(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = std::fs::File::open(dir) {
        // Some file systems refuse to sync a folder; the file itself is synced already.
        d.sync_all().ok();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concurrent_writers_of_one_path_leave_one_whole_file() {
        let dir = std::env::temp_dir().join(format!("monolayer-atomic-{}", std::process::id()));
        let path = dir.join("entry.json");
        std::thread::scope(|s| {
            for k in 0..8u8 {
                let path = &path;
                s.spawn(move || {
                    let body = vec![b'a' + k; 200_000];
                    for _ in 0..20 {
                        write_atomic(path, &body).unwrap();
                    }
                });
            }
        });
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes.len(), 200_000);
        assert!(bytes.iter().all(|&b| b == bytes[0]), "interleaved writes");
        let leftovers = std::fs::read_dir(&dir).unwrap().count();
        assert_eq!(leftovers, 1, "temporary files left behind");
    }

    #[test]
    fn a_failed_rename_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("monolayer-atomic-blocked-{}", std::process::id()));
        // The target is a folder: the temporary file is written, the rename fails, and the
        // temporary file is removed; the error names the target.
        let blocked = dir.join("entry.json");
        std::fs::create_dir_all(blocked.join("inside")).unwrap();
        let err = write_atomic(&blocked, b"data").unwrap_err();
        assert!(format!("{err:#}").contains("entry.json: it is a folder"), "{err:#}");
        let names: Vec<String> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(names, vec!["entry.json".to_string()], "temporary files left behind");
        std::fs::remove_dir_all(&dir).ok();
    }
}

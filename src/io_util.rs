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
    sweep_stale_temporaries(dir);
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = temporary(dir, &name.to_string_lossy(), n);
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

/// `text` without a leading UTF-8 byte-order mark: some editors write one, it carries no meaning
/// in UTF-8, and neither JSON nor TOML parsers accept it.
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Checks, before any work, that a file can be written at `path`: it is not a folder, its name
/// fits the file system's 255 bytes, and its nearest existing ancestor is a folder (the missing
/// ones are created when it is written). `field` names the option (e.g. `--output`).
pub fn check_output_file(field: &str, path: &Path) -> Result<()> {
    if path.is_dir() {
        anyhow::bail!("{field} {}: it is a folder; give a file name", path.display());
    }
    let name = path.file_name().with_context(|| format!("{field} {}: it has no file name", path.display()))?;
    if name.len() > MAX_NAME_BYTES {
        anyhow::bail!(
            "{field} {}: the file name has {} bytes; allowed are at most {MAX_NAME_BYTES}",
            path.display(),
            name.len()
        );
    }
    check_ancestors(field, path)
}

/// Checks, before any work, that `path` is a folder or can be created as one: it is not a file
/// and its nearest existing ancestor is a folder. `field` names the option (e.g. `--dir`).
pub fn check_output_folder(field: &str, path: &Path) -> Result<()> {
    if path.exists() && !path.is_dir() {
        anyhow::bail!("{field} {}: it is a file, not a folder", path.display());
    }
    check_ancestors(field, path)
}

/// The nearest existing ancestor of `path` is a folder.
fn check_ancestors(field: &str, path: &Path) -> Result<()> {
    for a in path.ancestors().skip(1).filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() {
            if !a.is_dir() {
                anyhow::bail!("{field} {}: {} is a file, not a folder", path.display(), a.display());
            }
            return Ok(());
        }
    }
    Ok(())
}

/// The longest file name the usual file systems (ext4, APFS, NTFS) accept, in bytes.
pub const MAX_NAME_BYTES: usize = 255;

/// The temporary file [`write_atomic`] writes for the target `name` in `dir`, the `n`th write of
/// this process: `.NAME.PID.N.tmp`, with NAME cut (at a character boundary) so that the whole
/// stays within [`MAX_NAME_BYTES`] for any legal target name.
fn temporary(dir: &Path, name: &str, n: u64) -> std::path::PathBuf {
    let tail = format!(".{}.{n}.tmp", std::process::id());
    let room = MAX_NAME_BYTES - 1 - tail.len();
    let mut cut = name.len().min(room);
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    dir.join(format!(".{}{tail}", &name[..cut]))
}

/// Removes the temporary files of writers that died before their rename (a kill, a full disk, a
/// file-size limit) from `dir`: names `.NAME.PID.N.tmp` whose process does not run here and that
/// were last written [`STALE_AFTER`] ago or more (a writer renames within seconds; on a cache
/// shared by cluster nodes the process may run on another node). Each folder is swept once per
/// process, on its first write.
fn sweep_stale_temporaries(dir: &Path) {
    static SWEPT: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());
    {
        let mut swept = SWEPT.lock().unwrap_or_else(|e| e.into_inner());
        if swept.iter().any(|d| d == dir) {
            return;
        }
        swept.push(dir.to_path_buf());
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if let Some(pid) = writer_of(&name) {
            let old = e.metadata().and_then(|m| m.modified()).ok().and_then(|t| t.elapsed().ok());
            if pid != std::process::id() && !process_runs(pid) && old.is_some_and(|age| age >= STALE_AFTER) {
                std::fs::remove_file(e.path()).ok();
            }
        }
    }
}

/// How long ago a dead writer's temporary file must have been written to be removed.
pub const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(600);

/// The process id in a temporary file's name `.NAME.PID.N.tmp`, if it is one.
fn writer_of(name: &str) -> Option<u32> {
    let body = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let mut parts = body.rsplitn(3, '.');
    let (n, pid, _target) = (parts.next()?, parts.next()?, parts.next()?);
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Whether process `pid` is running (on Linux, from /proc; elsewhere assumed, so nothing is
/// removed that might still be written).
fn process_runs(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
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

/// SHA-256 of `bytes` as 64 lowercase hexadecimal digits: the cache's keys and digests.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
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
    fn a_legal_long_name_is_written_and_a_dead_writers_temporary_file_is_swept() {
        let dir = std::env::temp_dir().join(format!("monolayer-atomic-long-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A process id no process has (above Linux's pid_max of 2^22).
        let dead = dir.join(".entry.json.4999999.0.tmp");
        std::fs::write(&dead, b"half").unwrap();
        let hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        std::fs::File::options().write(true).open(&dead).unwrap().set_modified(hour_ago).unwrap();
        // A dead writer's file of a minute ago may be a live writer's on another node: kept.
        let recent = dir.join(".other.json.4999998.0.tmp");
        std::fs::write(&recent, b"half").unwrap();
        let name = format!("{}.json", "é".repeat(122) + "x");
        assert_eq!(name.len(), 250);
        let path = dir.join(&name);
        check_output_file("--output", &path).unwrap();
        write_atomic(&path, b"whole").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
        assert!(!dead.exists(), "the dead writer's temporary file is left");
        assert!(recent.exists(), "a recent temporary file is removed");
        std::fs::remove_file(&recent).unwrap();
        let names: Vec<String> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(names, vec![name], "temporary files left behind");
        let too_long = dir.join("x".repeat(256));
        let err = check_output_file("--output", &too_long).unwrap_err().to_string();
        assert!(err.contains("256 bytes") && err.contains("at most 255"), "{err}");
        let under_a_file = path.join("out.svg");
        let err = check_output_file("-o", &under_a_file).unwrap_err().to_string();
        assert!(err.contains("is a file, not a folder"), "{err}");
        assert!(check_output_folder("--dir", &path).unwrap_err().to_string().contains("is a file, not a folder"));
        std::fs::remove_dir_all(&dir).ok();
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

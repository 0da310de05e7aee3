//! Temporary files that say whether their writer is alive.
//!
//! Every file `trigrasp` writes atomically is first a `.trigrasp-*.tmp` file beside its
//! target, renamed over it when whole. A run killed before the rename leaves that file
//! behind (a killed `analyze` of a large CSV leaves megabytes). Its writer holds an
//! exclusive advisory lock (`flock`) on it for as long as it writes, and the system drops
//! the lock when the writer dies, however it dies; so the next start can tell a dead
//! writer's leftovers (removed) from a live writer's file (kept, even when another
//! `trigrasp` writes beside it in the same directory):
//!
//! ```text
//! writer:  create .trigrasp-XXXX.tmp   lock it   check the name is still its file   write   rename
//! cleaner: for each .trigrasp-*.tmp    try to lock it:  got it → the writer is gone: remove it
//!                                                        busy   → a live writer: keep it
//! ```
//!
//! The writer's check closes the one window (a cleaner that locked and removed the file
//! between its creation and the writer's lock): the writer then starts a new one.

use std::fs::{self, File, TryLockError};
use std::path::Path;

use tempfile::NamedTempFile;

use crate::Error;

/// What every temporary file's name starts with.
pub const TEMP_PREFIX: &str = ".trigrasp-";

/// What every temporary file's name ends with.
pub const TEMP_SUFFIX: &str = ".tmp";

/// Whether a lock error says that the file system has no locks (ENOSYS, EOPNOTSUPP,
/// ENOLCK): the caller goes on unlocked.
pub(crate) fn no_locks_here(e: &std::io::Error) -> bool {
    // ENOSYS and EOPNOTSUPP are `Unsupported`; ENOLCK (37 on Linux) has no kind.
    e.kind() == std::io::ErrorKind::Unsupported
        || (cfg!(target_os = "linux") && e.raw_os_error() == Some(37))
}

/// A new temporary file in `dir`, locked by this process (see the module docs), with
/// ordinary permissions (0644 on Unix: it becomes the output).
pub(crate) fn locked_temp_file(dir: &Path) -> Result<NamedTempFile, Error> {
    loop {
        let tmp = tempfile::Builder::new()
            .prefix(TEMP_PREFIX)
            .suffix(TEMP_SUFFIX)
            .tempfile_in(dir)
            .map_err(|e| Error::io(dir, e))?;
        match tmp.as_file().try_lock() {
            Ok(()) => {}
            // A cleaner holds it: it is removing it. Take another.
            Err(TryLockError::WouldBlock) => continue,
            Err(TryLockError::Error(e)) if no_locks_here(&e) => {}
            Err(TryLockError::Error(e)) => return Err(Error::io(tmp.path(), e)),
        }
        if still_named(&tmp) {
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                fs::set_permissions(tmp.path(), fs::Permissions::from_mode(0o644))
                    .map_err(|e| Error::io(tmp.path(), e))?;
            }
            return Ok(tmp);
        }
    }
}

/// Whether the temporary file's name still leads to its open file (no cleaner removed
/// it between its creation and its lock).
fn still_named(tmp: &NamedTempFile) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (fs::symlink_metadata(tmp.path()), tmp.as_file().metadata()) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        tmp.path().exists()
    }
}

/// Removes the temporary files (`.trigrasp-*.tmp`, regular files only, not recursive)
/// that dead writers left in `dir`; those of live writers are kept. On a file system
/// without locks they are removed only when `owned` (the caller holds the directory's
/// run lock, so no other `trigrasp` writes there). Cleaning is best effort: a file that
/// cannot be locked or removed (another user's) is left. A missing `dir` has none.
///
/// ```
/// let d = tempfile::tempdir()?;
/// std::fs::write(d.path().join(".trigrasp-dead.tmp"), "left by a killed run")?;
/// std::fs::write(d.path().join("kept.csv"), "x")?;
/// trigrasp::output::remove_stray_temps(d.path(), false)?;
/// assert!(!d.path().join(".trigrasp-dead.tmp").exists());
/// assert!(d.path().join("kept.csv").exists());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn remove_stray_temps(dir: &Path, owned: bool) -> Result<(), Error> {
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(dir, e)),
    };
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(dir, e))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        // `file_type` does not follow symlinks: a link is never a temporary file.
        let is_file = entry.file_type().map_err(|e| Error::io(dir, e))?.is_file();
        if !(is_file && name.starts_with(TEMP_PREFIX) && name.ends_with(TEMP_SUFFIX)) {
            continue;
        }
        let p = entry.path();
        // Read-write where allowed (an exclusive lock on NFS needs it), else read-only
        // (another user's file in a shared directory).
        let Ok(f) = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&p)
            .or_else(|_| File::open(&p))
        else {
            continue; // gone already (its writer renamed it)
        };
        let dead = match f.try_lock() {
            Ok(()) => true,
            Err(TryLockError::WouldBlock) => false,
            // Cannot tell: kept, unless no other trigrasp can be writing there.
            Err(TryLockError::Error(e)) => owned && no_locks_here(&e),
        };
        if dead {
            // Best effort: a file that cannot be removed (another user's) is left.
            let _ = fs::remove_file(&p);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_live_writers_temporary_file_is_kept_and_a_dead_ones_removed() {
        let d = tempfile::tempdir().unwrap();
        let live = locked_temp_file(d.path()).unwrap();
        fs::write(d.path().join(".trigrasp-dead.tmp"), "x").unwrap();
        remove_stray_temps(d.path(), true).unwrap();
        assert!(live.path().exists(), "a live writer's file was removed");
        assert!(!d.path().join(".trigrasp-dead.tmp").exists());
        let path = live.path().to_path_buf();
        let (file, _) = live.keep().unwrap();
        drop(file); // the writer is gone: its lock with it
        remove_stray_temps(d.path(), true).unwrap();
        assert!(!path.exists());
    }
}

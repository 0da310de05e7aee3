//! One writer per run directory: the run lock, and the start every run directory
//! shares (refusals, the lock, recovery, the claim).

use std::fs::{self, File, OpenOptions};
use std::path::Path;

use crate::output::temp::no_locks_here;
use crate::{Error, Setting};

use super::claim::{claim, no_run_to_resume, Mode};
use super::manifest::Manifest;
use super::{JOURNAL_DIR, LOCK_FILE, MANIFEST_FILE};

/// An exclusive advisory lock (`flock`) on a run directory, through the empty file
/// `.trigrasp-run/lock`, held while the value lives: one writer per run directory. The
/// system drops it when the process ends, however it ends (SIGKILL included), so a
/// killed run's directory can be resumed at once.
///
/// ```
/// let d = tempfile::tempdir()?;
/// std::fs::create_dir(d.path().join(".trigrasp-run"))?;
/// let held = trigrasp::output::journal::RunLock::acquire(d.path())?;
/// let err = trigrasp::output::journal::RunLock::acquire(d.path()).err().unwrap();
/// assert!(err.to_string().contains("in use by another trigrasp run"));
/// drop(held);
/// assert!(trigrasp::output::journal::RunLock::acquire(d.path()).is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct RunLock {
    _file: Option<File>,
}

impl RunLock {
    /// Takes the lock of the run directory `dir` (whose [`JOURNAL_DIR`] must exist),
    /// without waiting.
    ///
    /// Edge cases: a lock held by another process (or another handle) is
    /// [`Error::RunInUse`] (exit code 2 in the binary); on a file system without locks
    /// (`ENOLCK`, `ENOSYS`, `EOPNOTSUPP`: some network file systems) the run goes on
    /// unlocked, as it did before locks existed.
    pub fn acquire(dir: &Path) -> Result<Self, Error> {
        let path = dir.join(JOURNAL_DIR).join(LOCK_FILE);
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: Some(file) }),
            Err(fs::TryLockError::WouldBlock) => Err(Error::RunInUse {
                dir: dir.to_path_buf(),
            }),
            Err(fs::TryLockError::Error(e)) if no_locks_here(&e) => Ok(Self { _file: None }),
            Err(fs::TryLockError::Error(e)) => Err(Error::io(&path, e)),
        }
    }
}

/// The start every command that writes a run directory shares (`validate`, `sweep`,
/// `calibrate` through [`Journal::open`]; `sample --shard` and `merge` through
/// [`crate::output::OutputDir::create`]), before it writes anything of its own:
///
/// ```text
/// 1. refuse an empty path, a path that is not a directory, a symlink inside the run
///    directory (--resume: a directory with no run)
/// 2. create DIR/.trigrasp-run and take the run lock (a second writer is refused)
/// 3. finish a replacement of the directory that a killed run had committed
///    (crate::output::OutputDir's switch), and drop the staging a killed run left
/// 4. claim: the directory may receive this run (one check for every command)
/// ```
///
/// Returns the lock (held by the caller until its last write) and the manifest the
/// directory holds, if any.
pub(crate) fn open_run_dir(
    dir: &Path,
    command: &str,
    mode: Mode,
    resumable: bool,
) -> Result<(RunLock, Option<Manifest>), Error> {
    if dir.as_os_str().is_empty() {
        return Err(Error::usage(
            Setting::Output,
            "an empty path is not a directory".into(),
        ));
    }
    crate::output::nofollow::refuse_symlinks(dir)?;
    if dir.exists() && !dir.is_dir() {
        return Err(Error::usage(
            Setting::Output,
            format!("{} exists and is not a directory", dir.display()),
        ));
    }
    if mode == Mode::Resume && !dir.join(JOURNAL_DIR).join(MANIFEST_FILE).is_file() {
        return Err(no_run_to_resume(dir));
    }
    fs::create_dir_all(dir.join(JOURNAL_DIR)).map_err(|e| Error::io(dir, e))?;
    // Everything from here on happens under the directory's lock, the check included.
    let lock = RunLock::acquire(dir)?;
    crate::output::outdir::recover(dir)?;
    let old = claim(dir, command, mode, resumable)?;
    Ok((lock, old))
}

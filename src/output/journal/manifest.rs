//! The manifest, `.trigrasp-run/manifest.json`: what a run has committed, read and
//! written atomically.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::identity::RunIdentity;

use crate::output::checksum::FileSum;
use crate::output::temp::locked_temp_file;
use crate::Error;

use super::{JOURNAL_DIR, MANIFEST_FILE, MAX_MANIFEST_BYTES};

/// The manifest: `.trigrasp-run/manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`](super::MANIFEST_FORMAT).
    pub format: u32,
    /// [`RunIdentity::hash`] of `identity`.
    pub identity_hash: String,
    /// The run's identity.
    pub identity: RunIdentity,
    /// Units (grasps, half-angles…) whose output is committed.
    pub units_done: u64,
    /// Whether the run finished.
    pub complete: bool,
    /// Committed length and checksum of each data file (paths relative to the output
    /// directory): the appended result files and the records file (their committed
    /// prefix), and the side files written whole ([`Journal::write_side`](super::Journal::write_side),
    /// [`Journal::seal`](super::Journal::seal)). `merge` and `--resume` refuse a file that does not match.
    pub files: BTreeMap<String, FileSum>,
    /// The command's own committed state (e.g. how many side files it has written).
    pub extra: serde_json::Value,
    /// Whether the finished run's records file was dropped
    /// ([`Journal::drop_records_at_finish`](super::Journal::drop_records_at_finish)): its results are final, and it can be
    /// neither resumed nor merged. Absent (false) otherwise.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub journal_dropped: bool,
}

impl Manifest {
    /// The manifest of the run directory `dir`, if it has one.
    ///
    /// Edge cases: a damaged manifest is an [`Error::Key`] error.
    ///
    /// ```
    /// let d = tempfile::tempdir()?;
    /// assert!(trigrasp::output::journal::Manifest::read(d.path())?.is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn read(dir: &Path) -> Result<Option<Manifest>, Error> {
        read_manifest(dir)
    }
}

pub(super) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, Error> {
    let path = dir.join(JOURNAL_DIR).join(MANIFEST_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let text = crate::output::io::read_bounded(&path, MAX_MANIFEST_BYTES)?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::Key {
            file: path.display().to_string(),
            key: "manifest".into(),
            problem: format!("damaged ({e}); remove the directory and start again"),
        })
}

pub(super) fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), Error> {
    let path = dir.join(JOURNAL_DIR).join(MANIFEST_FILE);
    let mut text =
        serde_json::to_string_pretty(m).map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
    text.push('\n');
    write_file_atomic(&path, text.as_bytes())?;
    // The rename is durable once the directory is.
    #[cfg(unix)]
    if let Ok(d) = File::open(dir.join(JOURNAL_DIR)) {
        d.sync_all().map_err(|e| Error::io(dir, e))?;
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, fsynced,
/// then renamed over `path`. For side files (one per disagreement, a plot…) that must
/// appear whole or not at all.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    crate::output::nofollow::refuse_symlink(path)?;
    let mut tmp = locked_temp_file(&dir)?;
    tmp.write_all(bytes).map_err(|e| Error::io(path, e))?;
    tmp.as_file().sync_data().map_err(|e| Error::io(path, e))?;
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

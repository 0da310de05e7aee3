//! Whether a directory may receive a run: the modes (fresh, `--force`, `--resume`)
//! and the one check every command that writes a run directory makes.

use std::path::Path;

use crate::Error;

use super::manifest::{read_manifest, Manifest};
use super::{JOURNAL_DIR, MANIFEST_FILE};

/// Whether to start a run or continue one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Start: the directory must not hold a run (finished or not).
    Fresh,
    /// Start, replacing a run of the same command that the directory holds (`--force`).
    Force,
    /// Continue the run in the directory, which must have the same identity (a
    /// finished one is then finished again, to the same bytes).
    Resume,
}

/// The one check of every command that writes a run directory (`validate`, `sweep`,
/// `sample --shard`, `merge`) before it writes anything: whether `dir` may receive a run
/// of `command` in `mode`. Returns the manifest the directory holds, if any.
///
/// Refused, as [`Error::Usage`] naming `--output` or `--resume` (exit code 2), changing
/// nothing:
/// - `dir` exists and is not a directory;
/// - `dir` holds a run of another command (its files would be mixed with this one's),
///   whatever the mode;
/// - [`Mode::Fresh`] and `dir` holds a run of `command`, finished or not (`--resume`
///   continues or reuses it, `--force` replaces it);
/// - [`Mode::Resume`] and `dir` holds no run.
///
/// ```
/// use trigrasp::output::journal::{claim, Mode};
/// let d = tempfile::tempdir()?;
/// assert!(claim(d.path(), "sweep", Mode::Fresh, true)?.is_none()); // an empty directory
/// assert!(claim(d.path(), "sweep", Mode::Resume, true).is_err()); // nothing to resume
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// `resumable` says whether the command has `--resume` (the message suggests it then).
pub fn claim(
    dir: &Path,
    command: &str,
    mode: Mode,
    resumable: bool,
) -> Result<Option<Manifest>, Error> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::usage(
            "--output",
            format!("{} exists and is not a directory", dir.display()),
        ));
    }
    let old = read_manifest(dir)?;
    let Some(m) = old else {
        if mode == Mode::Resume {
            return Err(no_run_to_resume(dir));
        }
        return Ok(None);
    };
    let state = if m.complete {
        "a finished"
    } else {
        "an unfinished"
    };
    if m.identity.command != command {
        return Err(Error::usage(
            "--output",
            format!(
                "{} holds {state} {} run; {command} does not write into another command's \
                 run directory: choose another directory, or remove that one",
                dir.display(),
                m.identity.command
            ),
        ));
    }
    if mode == Mode::Fresh {
        let problem = if !resumable {
            format!(
                "{} holds {state} {command} run; add --force to replace it, or choose \
                 another directory",
                dir.display()
            )
        } else if m.complete {
            format!(
                "{} holds a finished {command} run; add --resume to keep it (with the same \
                 parameters there is nothing to redo), --force to replace it, or choose \
                 another directory",
                dir.display()
            )
        } else {
            format!(
                "{} holds an unfinished {command} run ({} units done); add --resume to \
                 continue it, --force to replace it, or choose another directory",
                dir.display(),
                m.units_done
            )
        };
        return Err(Error::usage("--output", problem));
    }
    Ok(Some(m))
}

pub(super) fn no_run_to_resume(dir: &Path) -> Error {
    Error::usage(
        "--resume",
        format!(
            "{} holds no run to resume (no {JOURNAL_DIR}/{MANIFEST_FILE})",
            dir.display()
        ),
    )
}

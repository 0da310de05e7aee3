//! Whether a directory may receive a run: the modes (fresh, `--force`, `--resume`)
//! and the one check every command that writes a run directory makes.

use std::path::Path;

use crate::{Error, Setting};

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
/// Refused, changing nothing (exit code 2 in the binary):
/// - `dir` exists and is not a directory, or holds a run of another command (its files
///   would be mixed with this one's), whatever the mode: [`Error::Usage`] naming
///   [`Setting::Output`];
/// - [`Mode::Fresh`] and `dir` holds a run of `command`, finished or not
///   ([`Mode::Resume`] continues or reuses it, [`Mode::Force`] replaces it):
///   [`Error::RunHeld`], saying how far that run got;
/// - [`Mode::Resume`] and `dir` holds no run: [`Error::Usage`] naming [`Setting::Resume`].
///
/// ```
/// use trigrasp::output::journal::{claim, Mode};
/// let d = tempfile::tempdir()?;
/// assert!(claim(d.path(), "sweep", Mode::Fresh, true)?.is_none()); // an empty directory
/// let err = claim(d.path(), "sweep", Mode::Resume, true).unwrap_err(); // nothing to resume
/// assert!(err.to_string().starts_with("resume: "));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// `resumable` says whether the command can resume a run (the binary's message suggests
/// it then); it is carried in [`Error::RunHeld`].
pub fn claim(
    dir: &Path,
    command: &str,
    mode: Mode,
    resumable: bool,
) -> Result<Option<Manifest>, Error> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::usage(
            Setting::Output,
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
    let held = if m.complete {
        RunState::Finished
    } else {
        RunState::Unfinished {
            units_done: m.units_done,
        }
    };
    if m.identity.command != command {
        return Err(Error::usage(
            Setting::Output,
            format!(
                "{} holds {} {} run; {command} does not write into another command's \
                 run directory: choose another directory, or remove that one",
                dir.display(),
                held.article(),
                m.identity.command
            ),
        ));
    }
    if mode == Mode::Fresh {
        return Err(Error::RunHeld {
            dir: dir.to_path_buf(),
            command: command.to_string(),
            held,
            resumable,
        });
    }
    Ok(Some(m))
}

/// How far a run that a directory holds got.
///
/// ```
/// use trigrasp::output::journal::RunState;
/// assert_eq!(RunState::Finished.article(), "a finished");
/// assert_eq!(RunState::Unfinished { units_done: 3 }.article(), "an unfinished");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum RunState {
    /// The run finished.
    Finished,
    /// The run stopped (killed, interrupted) before it finished.
    Unfinished {
        /// Units committed.
        units_done: u64,
    },
}

impl RunState {
    /// `a finished` or `an unfinished`, for a sentence (whatever the units done).
    ///
    /// ```
    /// use trigrasp::output::journal::RunState;
    /// assert_eq!(RunState::Unfinished { units_done: 0 }.article(), "an unfinished");
    /// ```
    pub fn article(self) -> &'static str {
        match self {
            RunState::Finished => "a finished",
            RunState::Unfinished { .. } => "an unfinished",
        }
    }
}

pub(super) fn no_run_to_resume(dir: &Path) -> Error {
    Error::usage(
        Setting::Resume,
        format!(
            "{} holds no run to resume (no {JOURNAL_DIR}/{MANIFEST_FILE})",
            dir.display()
        ),
    )
}

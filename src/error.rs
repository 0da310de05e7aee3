//! Errors of the `trigrasp` library: every one names where the problem is.

use std::path::PathBuf;

use thiserror::Error;

use crate::output::journal::{RunState, JOURNAL_DIR, LOCK_FILE};
use crate::output::ShardEnvProblem;
use crate::Setting;

/// A problem with the user's input or with reading and writing files.
///
/// Each is one line that names the file, the line or key, and the problem. All of them
/// map to exit code 2 in the binary.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A field of a CSV row is missing or invalid.
    #[error("{file}:{line}: field {field}: {problem}")]
    Field {
        /// The file (`<stdin>` for standard input).
        file: String,
        /// The 1-based line number.
        line: u64,
        /// The column name.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A CSV row or the header is malformed as a whole.
    #[error("{file}:{line}: {problem}")]
    Line {
        /// The file.
        file: String,
        /// The 1-based line number.
        line: u64,
        /// What is wrong.
        problem: String,
    },
    /// A key of a scenario file is invalid.
    #[error("{file}: {key}: {problem}")]
    Key {
        /// The file.
        file: String,
        /// The key, as a TOML path (`[friction] half_angle_deg`).
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// An output named by a setting could not be created or written.
    #[error("{setting} {}: {source}", path.display())]
    Output {
        /// The setting that names the output ([`Setting::Output`], [`Setting::Examples`]).
        setting: Setting,
        /// The path.
        path: PathBuf,
        /// The cause (said once: its own message names no path).
        source: std::io::Error,
    },
    /// The run was stopped (Ctrl-C) after committing `done` of `total` units; it can be
    /// continued ([`Mode::Resume`](crate::output::journal::Mode::Resume)).
    #[error("interrupted after {done} of {total} units of the run")]
    Interrupted {
        /// Units committed.
        done: u64,
        /// Units in the whole run.
        total: u64,
    },
    /// A picture or plot could not be drawn.
    #[error("drawing the {what}: {problem}")]
    Draw {
        /// What was being drawn.
        what: String,
        /// What went wrong.
        problem: String,
    },
    /// A setting's value is invalid.
    #[error("{setting}: {problem}")]
    Usage {
        /// The setting.
        setting: Setting,
        /// What is wrong.
        problem: String,
    },
    /// Two settings that exclude each other were both given.
    #[error("{setting}: not with {with}")]
    Conflicting {
        /// The setting refused.
        setting: Setting,
        /// The setting it cannot go with.
        with: Setting,
    },
    /// An output is one of the run's inputs: writing it would replace the input.
    #[error("{setting}: {output} is the {input} file {path}: writing it would replace the input")]
    OutputOverInput {
        /// The output's setting.
        setting: Setting,
        /// The output, as given.
        output: String,
        /// The input's setting.
        input: Setting,
        /// The input, as given.
        path: String,
    },
    /// A fresh run's output directory holds a run of the same command, which the new
    /// run would destroy.
    #[error("output: {} holds {} {command} run", dir.display(), held.article())]
    RunHeld {
        /// The output directory.
        dir: PathBuf,
        /// The command (`sweep`).
        command: String,
        /// Whether that run finished, and how far it got.
        held: RunState,
        /// Whether the command can continue a run ([`Mode::Resume`](crate::output::journal::Mode::Resume)).
        resumable: bool,
    },
    /// The run directory is locked by another trigrasp run.
    #[error("output: {} is in use by another trigrasp run (it holds {JOURNAL_DIR}/{LOCK_FILE})", dir.display())]
    RunInUse {
        /// The run directory.
        dir: PathBuf,
    },
    /// A resumed run is not the run that the directory holds.
    #[error("resume: {} was made by a different run ({difference} differs)", dir.display())]
    ResumeMismatch {
        /// The run directory.
        dir: PathBuf,
        /// The first parameter that differs (`grasps`), or what else does.
        difference: String,
    },
    /// A resumed run's directory holds a finished run whose journal was dropped.
    #[error(
        "resume: {} holds a finished run whose journal was dropped: its results are final \
         and there is nothing to resume", dir.display()
    )]
    JournalDropped {
        /// The run directory.
        dir: PathBuf,
    },
    /// A shard given to a merge has not finished.
    #[error("merge: {} is an unfinished {command} shard ({units_done} units done)", dir.display())]
    UnfinishedShard {
        /// The shard's directory.
        dir: PathBuf,
        /// The shard's command.
        command: String,
        /// Its units committed so far.
        units_done: u64,
    },
    /// A merge's output directory is one of its shards.
    #[error("merge: the output {} is one of the shards", dir.display())]
    OutputIsShard {
        /// The output directory.
        dir: PathBuf,
    },
    /// A sample with measures of more grasps than one process keeps in memory (the
    /// quartiles keep every force-closure grasp's measures).
    #[error(
        "grasps: {grasps} grasps with measures is more than {max} in one process (the \
         quartiles keep every force-closure grasp's measures in memory)"
    )]
    TooManyMeasured {
        /// The grasps asked for.
        grasps: u64,
        /// The most measured in one process.
        max: u64,
    },
    /// A shard was to be read from a scheduler's environment, which does not give it.
    #[error("{0}")]
    ShardEnvironment(ShardEnvProblem),
}

impl Error {
    /// [`Error::Usage`]: the setting and what is wrong with it.
    pub(crate) fn usage(setting: Setting, problem: String) -> Self {
        Error::Usage { setting, problem }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

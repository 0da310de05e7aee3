//! Errors of the `trigrasp` library: every one names where the problem is.

use std::path::PathBuf;

use thiserror::Error;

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
    /// An output named by a command-line option could not be created or written.
    #[error("{option} {}: {source}", path.display())]
    Output {
        /// The option (`--output`, `--examples`).
        option: String,
        /// The path.
        path: PathBuf,
        /// The cause (said once: its own message names no path).
        source: std::io::Error,
    },
    /// The run was stopped (Ctrl-C) after committing `done` of `total` units; it can be
    /// continued with `--resume`.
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
    /// A command-line value is invalid.
    #[error("{option}: {problem}")]
    Usage {
        /// The option.
        option: String,
        /// What is wrong.
        problem: String,
    },
}

impl Error {
    /// [`Error::Usage`]: `option` (a flag, `SCENARIO`) and what is wrong with it.
    pub(crate) fn usage(option: &str, problem: String) -> Self {
        Error::Usage {
            option: option.into(),
            problem,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

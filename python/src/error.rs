//! Bad input from Python: a `ValueError` whose message names the argument (with the
//! first bad index) and says what is wrong in the CLI's words.

use std::fmt;

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::PyErr;

/// An argument that is not valid: `"{argument}: {problem}"`, e.g.
/// `normals[7, 2]: the contact normal is zero`.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    /// The argument, with the index of the bad element (`half_angle[3]`).
    pub argument: String,
    /// What is wrong, as the CLI says it.
    pub problem: String,
}

impl InputError {
    /// The error of `argument`.
    pub fn new(argument: impl Into<String>, problem: impl Into<String>) -> Self {
        Self {
            argument: argument.into(),
            problem: problem.into(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.argument, self.problem)
    }
}

impl From<InputError> for PyErr {
    fn from(e: InputError) -> Self {
        PyValueError::new_err(e.to_string())
    }
}

/// A library error as Python's: `OSError` for a file that cannot be read, `ValueError`
/// for everything else, with the CLI's message.
pub fn library_error(e: trigrasp::Error) -> PyErr {
    match e {
        trigrasp::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

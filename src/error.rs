//! Typed library errors. Each names where the problem is (file, line, field)
//! and why, so the CLI can print it as is.

use std::path::PathBuf;

/// Result alias used across the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Every way user input can be rejected.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be opened or read.
    /// (The I/O error is part of the message, not a `source`, so that
    /// error-chain printers do not repeat it.)
    #[error("{}: {cause}", path.display())]
    Io { path: PathBuf, cause: std::io::Error },
    /// A file was read but its content is malformed.
    #[error("{}{}: {field}: {reason}", path.display(), line_suffix(*line))]
    Format {
        path: PathBuf,
        /// 1-based line number, 0 when the problem is not tied to one line.
        line: usize,
        field: String,
        reason: String,
    },
    /// A model or checkpoint file is missing, unreadable or does not fit
    /// what reads it.
    #[error("{}: {reason}", path.display())]
    ModelFile { path: PathBuf, reason: String },
    /// An argument or value given through the API or the command line is invalid.
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
}

fn line_suffix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}")
    }
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            cause,
        }
    }

    /// Shorthand for [`Error::ModelFile`].
    pub fn model_file(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::ModelFile {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`Error::Format`].
    pub fn format(path: impl Into<PathBuf>, line: usize, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Format {
            path: path.into(),
            line,
            field: field.into(),
            reason: reason.into(),
        }
    }
}

//! Typed library errors. Each names where the problem is (file, line, field)
//! and why, so the CLI can print it as is.

use std::path::PathBuf;

/// Result alias used across the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Every way user input can be rejected.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be opened or read.
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file was read but its content is malformed.
    #[error("{}:{line}: {field}: {reason}", path.display())]
    Format {
        path: PathBuf,
        /// 1-based line number, 0 when the problem is not tied to one line.
        line: usize,
        field: String,
        reason: String,
    },
    /// An argument or value given through the API or the command line is invalid.
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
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

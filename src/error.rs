//! Error type of the library: every failure a user can cause names what to fix.

use std::path::PathBuf;

/// Anything that can go wrong loading a case or running it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value in a case file is missing, malformed or out of range.
    #[error("{path}: {field}: {message}")]
    Case {
        path: String,
        field: String,
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// No wgpu adapter could be opened where one was required.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The scene does not fit the adapter's limits.
    #[error("{field}: {message}")]
    Limits { field: String, message: String },
    /// The run went unstable (non-finite state, energy growth, or the time step collapsed).
    #[error("unstable: {0}")]
    Unstable(String),
    /// The run stopped where the case asked it to (a particle left the domain).
    #[error("stopped: {0}")]
    Stopped(String),
    /// The GPU reported an error (validation, device loss, mapping).
    #[error("GPU error: {0}")]
    Gpu(String),
    /// A checkpoint could not be resumed from (another case, another version, damaged).
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// The run was interrupted (SIGINT, SIGTERM) after writing a checkpoint.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

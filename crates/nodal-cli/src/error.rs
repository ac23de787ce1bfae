//! The two kinds of failure of a run: bad input (exit status 2) and everything else (1).

use std::fmt::Display;
use std::path::Path;

/// Bad input: a case key, an override or a file the user supplied. Exit status 2.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[error("{message}")]
pub struct InputError {
    /// A message that names the key or file and the offending value.
    pub message: String,
}

impl InputError {
    /// An error about the case key `key` (dotted path).
    pub fn key(key: &str, message: impl Display) -> Self {
        Self {
            message: format!("{key}: {message}"),
        }
    }

    /// An error about the file `path`.
    pub fn file(path: &Path, message: impl Display) -> Self {
        Self {
            message: format!("{}: {message}", path.display()),
        }
    }

    /// An error with a message of its own.
    pub fn new(message: impl Display) -> Self {
        Self {
            message: message.to_string(),
        }
    }
}

/// A run stopped by Ctrl-C after saving a checkpoint. Exit status 130.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[error("{message}")]
pub struct Interrupted {
    /// What was saved and how to continue.
    pub message: String,
}

/// Exit status for an error: 2 for [`InputError`] anywhere in the chain, 130 for
/// [`Interrupted`], 1 otherwise.
pub fn exit_status(error: &anyhow::Error) -> u8 {
    if error
        .chain()
        .any(|e| e.downcast_ref::<Interrupted>().is_some())
    {
        return 130;
    }
    if error
        .chain()
        .any(|e| e.downcast_ref::<InputError>().is_some())
    {
        2
    } else {
        1
    }
}

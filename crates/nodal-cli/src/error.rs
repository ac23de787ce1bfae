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

/// The message of `e` and its causes, joined by `: `, leaving out a cause whose text the
/// message already holds (errors that print their source as well as chaining it).
pub fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
    }
    out
}

#[cfg(test)]
mod message_tests {
    use super::message;

    #[test]
    fn a_cause_already_in_the_message_is_said_once() {
        let inner = std::io::Error::other("disk full");
        let e = anyhow::Error::new(inner).context("cannot write x.vtp");
        assert_eq!(message(&e), "cannot write x.vtp: disk full");
        #[derive(Debug, thiserror::Error)]
        #[error("nodal volumes: {0}")]
        struct Wrapped(#[source] std::io::Error);
        let e = anyhow::Error::new(Wrapped(std::io::Error::other("jump")));
        assert_eq!(message(&e), "nodal volumes: jump");
    }
}

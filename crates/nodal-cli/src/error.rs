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
/// message already holds (errors that print their source as well as chaining it), in
/// [`readable`] form.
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
    readable(&out)
}

/// Significant digits above which a number in a message is written in scientific form.
const MAX_DIGITS: usize = 17;

/// Characters of a message line above which its middle is left out.
const MAX_LINE: usize = 600;

/// `text` with every decimal number of more than 17 digits (`MAX_DIGITS`; how Rust prints
/// `1e300` or `1e-300` in full) in the shortest scientific form that reads back to the same
/// value (`1e300`), and every line longer than 600 characters (`MAX_LINE`; a huge value echoed
/// back) cut in the middle, saying how much was left out.
pub fn readable(text: &str) -> String {
    text.lines()
        .map(|line| shorten_line(&shorten_numbers(line)))
        .collect::<Vec<_>>()
        .join("\n")
}

fn shorten_numbers(line: &str) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::with_capacity(line.len());
    let mut i = 0;
    while i < chars.len() {
        let starts_number = chars[i].is_ascii_digit() && (i == 0 || !is_word(chars[i - 1]));
        if !starts_number {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
            i += 1;
        }
        let token: String = chars[start..i].iter().collect();
        let digits = token.chars().filter(char::is_ascii_digit).count();
        match token.parse::<f64>() {
            Ok(x) if digits > MAX_DIGITS && x.is_finite() => out.push_str(&format!("{x:e}")),
            _ => out.push_str(&token),
        }
    }
    out
}

fn is_word(c: char) -> bool {
    c.is_alphanumeric() || c == '_' || c == '.'
}

fn shorten_line(line: &str) -> String {
    let count = line.chars().count();
    if count <= MAX_LINE {
        return line.to_string();
    }
    let head: String = line.chars().take(MAX_LINE / 2).collect();
    let tail: String = line.chars().skip(count - MAX_LINE / 4).collect();
    format!(
        "{head} … [{} characters left out] … {tail}",
        count - MAX_LINE / 2 - MAX_LINE / 4
    )
}

/// `b` bytes in the unit that suits them (powers of 1024).
pub fn bytes(b: f64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut value = b;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < units.len() {
        value /= 1024.0;
        unit += 1;
    }
    format!("{value:.1} {}", units[unit])
}

#[cfg(test)]
mod message_tests {
    use super::{message, readable};

    #[test]
    fn long_numbers_read_in_scientific_form_and_long_lines_are_cut() {
        let big = format!("got {}", 1e300);
        assert_eq!(readable(&big), "got 1e300");
        assert_eq!(readable(&format!("got -{}", 1e-300)), "got -1e-300");
        assert_eq!(readable(&format!("[{}, 2.5]", 1.0e40)), "[1e40, 2.5]");
        assert_eq!(
            readable("step 123, t = 0.012345678901234567, node_12345678901234567890"),
            "step 123, t = 1.2345678901234567e-2, node_12345678901234567890"
        );
        let long = format!("value {}", "x".repeat(100_000));
        let cut = readable(&long);
        assert!(cut.len() < 1000, "{}", cut.len());
        assert!(cut.contains("characters left out"), "{cut}");
    }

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

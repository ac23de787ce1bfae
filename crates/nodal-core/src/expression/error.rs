//! Why an expression was rejected.

use super::function::FUNCTION_LIST;

/// Why an expression was rejected.
///
/// Columns are 1-based and count characters (not bytes) of the source string. The
/// [`Display`](std::fmt::Display) text names the column and the offending token, e.g.
/// `unknown variable 'q' at column 5 (variables: x, y, z, t; constants: pi, e)`.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ExpressionError {
    /// The source is empty or only whitespace.
    #[error("empty expression")]
    Empty,
    /// A character that starts no token (e.g. `#`, `;`, `ä`).
    #[error("unexpected character '{character}' at column {column}")]
    UnexpectedCharacter {
        /// The character.
        character: char,
        /// Its column.
        column: usize,
    },
    /// A malformed or non-finite number literal (e.g. `1e`, `1e999`).
    #[error("invalid number '{text}' at column {column}")]
    InvalidNumber {
        /// The literal as written.
        text: String,
        /// Column of its first character.
        column: usize,
    },
    /// A name that is neither a variable nor a constant (and is not followed by `(`).
    #[error(
        "unknown variable '{name}' at column {column} (variables: x, y, z, t; constants: pi, e)"
    )]
    UnknownVariable {
        /// The name.
        name: String,
        /// Column of its first character.
        column: usize,
    },
    /// A name followed by `(` that is not a supported function.
    #[error("unknown function '{name}' at column {column} (functions: {list})", list = FUNCTION_LIST)]
    UnknownFunction {
        /// The name.
        name: String,
        /// Column of its first character.
        column: usize,
    },
    /// The parser needed a particular token and found another one.
    #[error("expected {expected} at column {column}, found {found}")]
    Expected {
        /// What was required, e.g. `')'`.
        expected: String,
        /// What was found: a quoted token or `end of input`.
        found: String,
        /// Column of the token found (one past the end for `end of input`).
        column: usize,
    },
    /// A function called with the wrong number of arguments.
    #[error(
        "'{function}' takes {expected} argument{plural}, got {found} at column {column}",
        plural = if *.expected == 1 { "" } else { "s" }
    )]
    WrongArity {
        /// The function name.
        function: &'static str,
        /// Arguments it takes.
        expected: usize,
        /// Arguments given.
        found: usize,
        /// Column of the function name.
        column: usize,
    },
    /// Parentheses, unary signs and calls nested deeper than `limit` levels.
    #[error("nesting deeper than {limit} levels at column {column}")]
    TooDeeplyNested {
        /// The nesting limit, [`MAX_NESTING`](super::MAX_NESTING).
        limit: usize,
        /// Column of the token that exceeded it.
        column: usize,
    },
    /// The compiled program needs more evaluation-stack slots than the fixed stack has.
    #[error("expression needs {needed} stack slots, more than the limit of {limit}")]
    StackTooDeep {
        /// Slots the postfix program needs.
        needed: usize,
        /// The stack size, [`MAX_STACK`](super::MAX_STACK).
        limit: usize,
    },
}

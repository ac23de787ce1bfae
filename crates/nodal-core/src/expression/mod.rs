//! User expressions `f(x, y, z, t)` with exact first and second derivatives.
//!
//! Case files give sources, boundary data and exact solutions as strings such as
//! `"sin(pi*x)*exp(y) + x*y"`. [`Expression::parse`] tokenises and parses the string by
//! recursive descent, folds constant subtrees, and compiles it to a flat postfix program that
//! [`Expression::eval`] runs on a fixed-size stack (at most [`MAX_STACK`] slots) without
//! allocating. [`Expression::eval_jet`] runs the same program on [`Jet`]s, second-order
//! forward-mode numbers, giving `f`, `∇f` and `∇²f` w.r.t. `(x, y, z)` exactly (up to
//! rounding): each function `h` enters by `∇(h∘f) = h'(f)∇f` and
//! `∇²(h∘f) = h''(f)∇f∇fᵀ + h'(f)∇²f`. The jet's value is bitwise equal to `eval`.
//!
//! # Syntax
//! - numbers `1`, `2.5`, `.5`, `1e-3`, `3E+2`; variables `x y z t`; constants `pi`, `e`;
//! - binary `+ − * /`, power `^` (right-associative and binding tighter than unary minus:
//!   `-x^2 = −(x²)`, `2^3^2 = 2⁹`, `2^-1 = 0.5`), unary `+`/`−`, parentheses;
//! - functions of one argument: `sin cos tan asin acos atan sinh cosh tanh exp ln log log10
//!   sqrt cbrt abs sign` (`log` is the **natural** logarithm, the same as `ln`; `sign(0) = 0`);
//! - functions of two arguments: `atan2(y, x)`, `pow(a, b) = a^b`, `min(a, b)`, `max(a, b)`,
//!   `hypot(a, b) = √(a² + b²)`.
//!
//! Whitespace is ignored; names are case-sensitive. `a^n` with a constant integer `n` is
//! computed by `f64::powi` (so `(−2)^3 = −8` exactly); any other `a^b` by `f64::powf`
//! (NaN for `a < 0` and non-integer `b`). `abs`, `sign`, `min` and `max` differentiate the
//! active branch (`abs'(0) = sign(0) = 0`; `min(a, b)` follows `a` when `a ≤ b`).
//! `t` is a parameter: derivatives are taken w.r.t. `(x, y, z)` only.
//!
//! ```
//! use nodal_core::expression::Expression;
//! let f = Expression::parse("sin(pi*x)*exp(y) + x*y").unwrap();
//! let jet = f.eval_jet([0.5, 0.0, 0.0, 0.0]);
//! assert_eq!(jet.value, f.eval([0.5, 0.0, 0.0, 0.0]));
//! assert!((jet.laplacian() - (1.0 - std::f64::consts::PI.powi(2))).abs() < 1e-12);
//! ```

mod error;
mod function;
mod jet;
mod lexer;
mod parser;
mod program;

pub use error::ExpressionError;
pub use jet::Jet;

use program::Op;

/// Evaluation-stack slots available to a compiled expression; deeper expressions are
/// rejected by [`Expression::parse`] with [`ExpressionError::StackTooDeep`].
pub const MAX_STACK: usize = 64;

/// Deepest nesting of parentheses, unary signs, powers and calls the parser accepts
/// ([`ExpressionError::TooDeeplyNested`] beyond).
pub const MAX_NESTING: usize = 128;

/// Names of the variables, in the order of the evaluation point `[x, y, z, t]`.
const VARIABLES: [&str; 4] = ["x", "y", "z", "t"];

/// A parsed, compiled scalar expression of `x, y, z` (and `t`).
///
/// Holds the source string, the compiled postfix program (constant subtrees folded), its
/// stack depth (`≤` [`MAX_STACK`]) and which variables it uses.
#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    source: String,
    ops: Vec<Op>,
    depth: usize,
    uses: [bool; 4],
}

impl Expression {
    /// Parses and compiles `source`.
    ///
    /// # Errors
    /// An [`ExpressionError`] naming the column and the offending token.
    pub fn parse(source: &str) -> Result<Expression, ExpressionError> {
        let tokens = lexer::tokenize(source)?;
        let ops = parser::parse(tokens)?;
        let depth = program::stack_depth(&ops);
        if depth > MAX_STACK {
            return Err(ExpressionError::StackTooDeep {
                needed: depth,
                limit: MAX_STACK,
            });
        }
        let mut uses = [false; 4];
        for op in &ops {
            if let Op::Var(i) = op {
                uses[*i as usize] = true;
            }
        }
        Ok(Expression {
            source: source.to_string(),
            ops,
            depth,
            uses,
        })
    }

    /// The source text as given.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Value `f(x, y, z, t)` at `x = [x, y, z, t]`; allocation-free.
    pub fn eval(&self, x: [f64; 4]) -> f64 {
        program::eval::<f64>(&self.ops, self.depth, x)
    }

    /// Value `f`, gradient `∇f` and Hessian `∇²f` w.r.t. `(x, y, z)` at `x = [x, y, z, t]`,
    /// exact (forward mode, second order); allocation-free. `value` is bitwise
    /// [`eval`](Self::eval).
    pub fn eval_jet(&self, x: [f64; 4]) -> Jet {
        program::eval::<Jet>(&self.ops, self.depth, x)
    }

    /// Whether the expression uses variable `name` (`"x"`, `"y"`, `"z"`, `"t"`); `false` for
    /// any other name. Constant folding never removes a variable, so this is "appears in the
    /// source" (`0*x` uses `x`).
    pub fn uses(&self, name: &str) -> bool {
        VARIABLES
            .iter()
            .position(|v| *v == name)
            .is_some_and(|i| self.uses[i])
    }

    /// Whether the expression is a constant (uses none of `x, y, z, t`).
    pub fn is_constant(&self) -> bool {
        !self.uses.contains(&true)
    }

    /// Evaluation-stack slots the compiled program needs (`≤` [`MAX_STACK`]).
    pub fn stack_depth(&self) -> usize {
        self.depth
    }
}

impl std::str::FromStr for Expression {
    type Err = ExpressionError;
    /// [`Expression::parse`].
    fn from_str(source: &str) -> Result<Expression, ExpressionError> {
        Expression::parse(source)
    }
}

impl std::fmt::Display for Expression {
    /// The source text.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source)
    }
}

#[cfg(test)]
mod tests;

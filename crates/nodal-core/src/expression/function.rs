//! The built-in functions: names, values and first and second derivatives.
//!
//! Every function is defined by one value routine used for constant folding, [`eval`] and
//! the value part of [`eval_jet`], so that folded, plain and jet values agree bitwise.
//!
//! [`eval`]: super::Expression::eval
//! [`eval_jet`]: super::Expression::eval_jet

/// Comma-separated names of all functions, for error messages.
pub(super) const FUNCTION_LIST: &str = "sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, exp, \
     ln, log (natural), log10, sqrt, cbrt, abs, sign, atan2, pow, min, max, hypot";

/// A function of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Unary {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Cbrt,
    Abs,
    Sign,
}

/// A function of two arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Binary {
    /// `a^b` with a non-constant exponent, `f64::powf`.
    Pow,
    /// `atan2(y, x)`, angle of `(x, y)` in `(−π, π]`.
    Atan2,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
    /// `hypot(a, b) = √(a² + b²)`.
    Hypot,
}

/// A named function, as looked up by the parser.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Function {
    /// One argument.
    Unary(Unary),
    /// Two arguments.
    Binary(Binary),
}

impl Function {
    /// The function called `name` (`log` is the natural logarithm, like `ln`), with its
    /// canonical name for messages.
    pub fn lookup(name: &str) -> Option<(Function, &'static str)> {
        use Binary as B;
        use Unary as U;
        let (f, canonical) = match name {
            "sin" => (Function::Unary(U::Sin), "sin"),
            "cos" => (Function::Unary(U::Cos), "cos"),
            "tan" => (Function::Unary(U::Tan), "tan"),
            "asin" => (Function::Unary(U::Asin), "asin"),
            "acos" => (Function::Unary(U::Acos), "acos"),
            "atan" => (Function::Unary(U::Atan), "atan"),
            "sinh" => (Function::Unary(U::Sinh), "sinh"),
            "cosh" => (Function::Unary(U::Cosh), "cosh"),
            "tanh" => (Function::Unary(U::Tanh), "tanh"),
            "exp" => (Function::Unary(U::Exp), "exp"),
            "ln" => (Function::Unary(U::Ln), "ln"),
            "log" => (Function::Unary(U::Ln), "log"),
            "log10" => (Function::Unary(U::Log10), "log10"),
            "sqrt" => (Function::Unary(U::Sqrt), "sqrt"),
            "cbrt" => (Function::Unary(U::Cbrt), "cbrt"),
            "abs" => (Function::Unary(U::Abs), "abs"),
            "sign" => (Function::Unary(U::Sign), "sign"),
            "atan2" => (Function::Binary(B::Atan2), "atan2"),
            "pow" => (Function::Binary(B::Pow), "pow"),
            "min" => (Function::Binary(B::Min), "min"),
            "max" => (Function::Binary(B::Max), "max"),
            "hypot" => (Function::Binary(B::Hypot), "hypot"),
            _ => return None,
        };
        Some((f, canonical))
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Function::Unary(_) => 1,
            Function::Binary(_) => 2,
        }
    }
}

/// `sign(a)`: `1` for `a > 0`, `−1` for `a < 0`, `0` for `a = ±0`, NaN for NaN.
fn sign(a: f64) -> f64 {
    if a > 0.0 {
        1.0
    } else if a < 0.0 {
        -1.0
    } else {
        a * 0.0
    }
}

impl Unary {
    /// `h(a)`.
    #[inline]
    pub fn value(self, a: f64) -> f64 {
        match self {
            Unary::Sin => a.sin(),
            Unary::Cos => a.cos(),
            Unary::Tan => a.tan(),
            Unary::Asin => a.asin(),
            Unary::Acos => a.acos(),
            Unary::Atan => a.atan(),
            Unary::Sinh => a.sinh(),
            Unary::Cosh => a.cosh(),
            Unary::Tanh => a.tanh(),
            Unary::Exp => a.exp(),
            Unary::Ln => a.ln(),
            Unary::Log10 => a.log10(),
            Unary::Sqrt => a.sqrt(),
            Unary::Cbrt => a.cbrt(),
            Unary::Abs => a.abs(),
            Unary::Sign => sign(a),
        }
    }

    /// `(h(a), h'(a), h''(a))`; `h(a)` is bitwise [`value`](Self::value).
    ///
    /// `abs` and `sign` use the derivative of the active branch (`abs' = sign`, `abs'' = 0`,
    /// `sign' = sign'' = 0`).
    #[inline]
    pub fn derivatives(self, a: f64) -> (f64, f64, f64) {
        let v = self.value(a);
        match self {
            Unary::Sin => (v, a.cos(), -v),
            Unary::Cos => (v, -a.sin(), -v),
            // tan' = 1 + tan², tan'' = 2 tan (1 + tan²)
            Unary::Tan => {
                let d = 1.0 + v * v;
                (v, d, 2.0 * v * d)
            }
            // asin' = (1 − a²)^(−1/2), asin'' = a (1 − a²)^(−3/2); acos = π/2 − asin
            Unary::Asin | Unary::Acos => {
                let s = 1.0 - a * a;
                let d1 = 1.0 / s.sqrt();
                let d2 = a * d1 / s;
                if self == Unary::Asin {
                    (v, d1, d2)
                } else {
                    (v, -d1, -d2)
                }
            }
            // atan' = 1/(1 + a²), atan'' = −2a/(1 + a²)²
            Unary::Atan => {
                let d1 = 1.0 / (1.0 + a * a);
                (v, d1, -2.0 * a * d1 * d1)
            }
            Unary::Sinh => (v, a.cosh(), v),
            Unary::Cosh => (v, a.sinh(), v),
            // tanh' = 1 − tanh², tanh'' = −2 tanh (1 − tanh²)
            Unary::Tanh => {
                let d = 1.0 - v * v;
                (v, d, -2.0 * v * d)
            }
            Unary::Exp => (v, v, v),
            // ln' = 1/a, ln'' = −1/a²
            Unary::Ln => {
                let d1 = 1.0 / a;
                (v, d1, -d1 * d1)
            }
            // log10' = 1/(a ln 10), log10'' = −1/(a² ln 10)
            Unary::Log10 => {
                let d1 = 1.0 / a;
                (
                    v,
                    d1 / std::f64::consts::LN_10,
                    -d1 * d1 / std::f64::consts::LN_10,
                )
            }
            // sqrt' = 1/(2√a), sqrt'' = −1/(4 a √a)
            Unary::Sqrt => {
                let d1 = 0.5 / v;
                (v, d1, -0.5 * d1 / a)
            }
            // cbrt' = 1/(3 ∛a²), cbrt'' = −2/(9 a ∛a²)
            Unary::Cbrt => {
                let d1 = 1.0 / (3.0 * v * v);
                (v, d1, -2.0 * d1 / (3.0 * a))
            }
            Unary::Abs => (v, sign(a), 0.0),
            Unary::Sign => (v, 0.0, 0.0),
        }
    }
}

/// Partial derivatives of `h(a, b)` up to second order.
#[derive(Clone, Copy, Debug)]
pub(super) struct Partials2 {
    /// `h`
    pub value: f64,
    /// `∂h/∂a`
    pub a: f64,
    /// `∂h/∂b`
    pub b: f64,
    /// `∂²h/∂a²`
    pub aa: f64,
    /// `∂²h/∂a∂b`
    pub ab: f64,
    /// `∂²h/∂b²`
    pub bb: f64,
}

impl Binary {
    /// `h(a, b)`.
    #[inline]
    pub fn value(self, a: f64, b: f64) -> f64 {
        match self {
            Binary::Pow => a.powf(b),
            Binary::Atan2 => a.atan2(b),
            Binary::Min => a.min(b),
            Binary::Max => a.max(b),
            Binary::Hypot => a.hypot(b),
        }
    }

    /// `h` and its partial derivatives; `h` is bitwise [`value`](Self::value).
    #[inline]
    pub fn derivatives(self, a: f64, b: f64) -> Partials2 {
        let value = self.value(a, b);
        let (da, db, aa, ab, bb) = match self {
            // h = a^b: h_a = b a^(b−1), h_b = a^b ln a, h_aa = b (b−1) a^(b−2),
            // h_ab = a^(b−1) (1 + b ln a), h_bb = a^b (ln a)²
            Binary::Pow => {
                let l = a.ln();
                let p1 = a.powf(b - 1.0);
                (
                    b * p1,
                    value * l,
                    b * (b - 1.0) * a.powf(b - 2.0),
                    p1 * (1.0 + b * l),
                    value * l * l,
                )
            }
            // h = atan2(y = a, x = b), r² = a² + b²: h_a = b/r², h_b = −a/r²,
            // h_aa = −2ab/r⁴, h_ab = (a² − b²)/r⁴, h_bb = 2ab/r⁴
            Binary::Atan2 => {
                let r2 = a * a + b * b;
                let r4 = r2 * r2;
                (
                    b / r2,
                    -a / r2,
                    -2.0 * a * b / r4,
                    (a * a - b * b) / r4,
                    2.0 * a * b / r4,
                )
            }
            // the active branch: a if a ≤ b (or b is NaN) for min, a if a ≥ b for max
            Binary::Min | Binary::Max => {
                let first = if self == Binary::Min {
                    a <= b || b.is_nan()
                } else {
                    a >= b || b.is_nan()
                };
                if first {
                    (1.0, 0.0, 0.0, 0.0, 0.0)
                } else {
                    (0.0, 1.0, 0.0, 0.0, 0.0)
                }
            }
            // h = √(a² + b²): h_a = a/h, h_b = b/h, h_aa = b²/h³, h_ab = −ab/h³, h_bb = a²/h³
            Binary::Hypot => {
                let h3 = value * value * value;
                (a / value, b / value, b * b / h3, -a * b / h3, a * a / h3)
            }
        };
        Partials2 {
            value,
            a: da,
            b: db,
            aa,
            ab,
            bb,
        }
    }
}

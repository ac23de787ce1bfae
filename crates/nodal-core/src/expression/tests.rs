//! Hand values, compiled form, jets against finite differences, errors and `uses`.

use std::f64::consts::{E, PI};

use proptest::prelude::*;

use super::function::{Binary, Unary};
use super::program::Op;
use super::*;

fn value(source: &str, x: [f64; 4]) -> f64 {
    Expression::parse(source)
        .unwrap_or_else(|e| panic!("{source}: {e}"))
        .eval(x)
}

fn constant(source: &str) -> f64 {
    value(source, [0.0; 4])
}

fn error(source: &str) -> (ExpressionError, String) {
    let e = Expression::parse(source).expect_err(source);
    let message = e.to_string();
    (e, message)
}

#[test]
fn numbers_constants_and_whitespace() {
    assert_eq!(constant("1"), 1.0);
    assert_eq!(constant("2.5"), 2.5);
    assert_eq!(constant(".5"), 0.5);
    assert_eq!(constant("5."), 5.0);
    assert_eq!(constant("1e-3"), 1e-3);
    assert_eq!(constant("3E+2"), 300.0);
    assert_eq!(constant("2e3"), 2000.0);
    assert_eq!(constant("pi"), PI);
    assert_eq!(constant("e"), E);
    assert_eq!(constant(" \t 1 +\n 2 "), 3.0);
    assert_eq!(value("x", [1.5, 2.0, 3.0, 4.0]), 1.5);
    assert_eq!(value("y", [1.5, 2.0, 3.0, 4.0]), 2.0);
    assert_eq!(value("z", [1.5, 2.0, 3.0, 4.0]), 3.0);
    assert_eq!(value("t", [1.5, 2.0, 3.0, 4.0]), 4.0);
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(constant("1 + 2*3"), 7.0);
    assert_eq!(constant("(1 + 2)*3"), 9.0);
    assert_eq!(constant("10 - 3 - 2"), 5.0);
    assert_eq!(constant("8/2/2"), 2.0);
    assert_eq!(constant("2*3/4"), 1.5);
    assert_eq!(constant("1 + 6/3*2 - 1"), 4.0);
    assert_eq!(constant("2^3^2"), 512.0);
    assert_eq!(constant("(2^3)^2"), 64.0);
    assert_eq!(constant("2*3^2"), 18.0);
    assert_eq!(constant("2^3*2"), 16.0);
}

#[test]
fn unary_signs_and_power() {
    assert_eq!(constant("-2^2"), -4.0);
    assert_eq!(constant("(-2)^2"), 4.0);
    assert_eq!(value("-x^2", [3.0, 0.0, 0.0, 0.0]), -9.0);
    assert_eq!(constant("2^-1"), 0.5);
    assert_eq!(constant("2^-1^2"), 0.5); // 2^(-(1^2))
    assert_eq!(constant("2*-3"), -6.0);
    assert_eq!(constant("--2"), 2.0);
    assert_eq!(constant("+-+2"), -2.0);
    assert_eq!(constant("1 - -1"), 2.0);
    assert_eq!(constant("-(1 + 2)"), -3.0);
    // integer powers by powi: exact for negative bases
    assert_eq!(constant("(-2)^3"), -8.0);
    assert_eq!(value("x^3", [-2.0, 0.0, 0.0, 0.0]), -8.0);
    assert_eq!(value("x^-2", [-2.0, 0.0, 0.0, 0.0]), 0.25);
    assert_eq!(value("pow(x, 3)", [-2.0, 0.0, 0.0, 0.0]), -8.0);
    assert_eq!(value("x^0", [0.0, 0.0, 0.0, 0.0]), 1.0);
    // non-integer powers by powf
    assert_eq!(value("x^0.5", [4.0, 0.0, 0.0, 0.0]), 2.0);
    assert!(value("x^0.5", [-4.0, 0.0, 0.0, 0.0]).is_nan());
    assert_eq!(value("x^y", [-2.0, 3.0, 0.0, 0.0]), -8.0);
    assert_eq!(value("2^x", [10.0, 0.0, 0.0, 0.0]), 1024.0);
}

#[test]
fn functions() {
    let close = |source: &str, expected: f64| {
        let v = constant(source);
        assert!(
            (v - expected).abs() <= 1e-15 * (1.0 + expected.abs()),
            "{source} = {v}"
        );
    };
    close("sin(pi/2)", 1.0);
    close("cos(0)", 1.0);
    close("tan(pi/4)", 1.0);
    close("asin(1)", PI / 2.0);
    close("acos(0)", PI / 2.0);
    close("atan(1)", PI / 4.0);
    close("sinh(1)", 1f64.sinh());
    close("cosh(1)", 1f64.cosh());
    close("tanh(1)", 1f64.tanh());
    close("exp(1)", E);
    close("ln(e)", 1.0);
    close("log(e^2)", 2.0); // log is the natural logarithm
    close("log10(1000)", 3.0);
    close("sqrt(16)", 4.0);
    close("cbrt(-8)", -2.0);
    close("abs(-3)", 3.0);
    close("sign(-2)", -1.0);
    close("sign(2)", 1.0);
    close("sign(0)", 0.0);
    close("atan2(1, 0)", PI / 2.0);
    close("atan2(-1, -1)", -3.0 * PI / 4.0);
    close("pow(2, 10)", 1024.0);
    close("min(1, 2)", 1.0);
    close("max(1, 2)", 2.0);
    close("hypot(3, 4)", 5.0);
    close("max(min(1, 2), sqrt(2)) * 2", 2.0 * 2f64.sqrt());
    assert_eq!(value("atan2(y, x)", [1.0, 0.0, 0.0, 0.0]), 0.0);
}

#[test]
fn constant_subtrees_are_folded_and_powers_specialised() {
    let ops = |source: &str| Expression::parse(source).unwrap().ops;
    assert_eq!(ops("2*3 + x"), [Op::Const(6.0), Op::Var(0), Op::Add]);
    assert_eq!(ops("-(1 + 1)"), [Op::Const(-2.0)]);
    assert_eq!(ops("sin(pi/2) * y"), [Op::Const(1.0), Op::Var(1), Op::Mul]);
    assert_eq!(ops("x^(1 + 2)"), [Op::Var(0), Op::Powi(3)]);
    assert_eq!(ops("x^-2"), [Op::Var(0), Op::Powi(-2)]);
    assert_eq!(ops("pow(x, 0.5)"), [Op::Var(0), Op::Powf(0.5)]);
    assert_eq!(
        ops("x^y"),
        [Op::Var(0), Op::Var(1), Op::Binary(Binary::Pow)]
    );
    assert_eq!(ops("ln(x)"), ops("log(x)"));
    assert_eq!(ops("exp(x)"), [Op::Var(0), Op::Unary(Unary::Exp)]);
    // x + 1 + 2 is (x + 1) + 2: not a constant subtree, not folded
    assert_eq!(ops("x + 1 + 2").len(), 5);
    assert_eq!(ops("x + (1 + 2)").len(), 3);
    assert_eq!(Expression::parse("x*(y+z)").unwrap().stack_depth(), 3);
}

#[test]
fn laplacian_is_exact() {
    let f = Expression::parse("sin(pi*x)*exp(y)").unwrap();
    for &(x, y) in &[(0.3, -0.2), (0.5, 0.0), (0.77, 0.41), (-1.2, 0.9)] {
        let jet = f.eval_jet([x, y, 0.4, 0.0]);
        let exact = (1.0 - PI * PI) * (PI * x).sin() * y.exp();
        assert!((jet.laplacian() - exact).abs() <= 1e-12, "{x} {y}");
        assert_eq!(jet.hessian[2], [0.0; 3]);
    }
}

#[test]
fn jets_of_simple_expressions() {
    let jet = Expression::parse("x*y + 3*z^2 + t")
        .unwrap()
        .eval_jet([2.0, 5.0, 1.0, 7.0]);
    assert_eq!(jet.value, 10.0 + 3.0 + 7.0);
    assert_eq!(jet.gradient, [5.0, 2.0, 6.0]);
    assert_eq!(
        jet.hessian,
        [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 6.0]]
    );
    assert_eq!(jet.laplacian(), 6.0);
    let constant = Expression::parse("2^10").unwrap().eval_jet([1.0; 4]);
    assert_eq!(constant, Jet::constant(1024.0));
    // active branches
    let abs = Expression::parse("abs(x) + min(y, z) + max(y, z)").unwrap();
    let jet = abs.eval_jet([-3.0, 1.0, 2.0, 0.0]);
    assert_eq!(jet.gradient, [-1.0, 1.0, 1.0]);
    assert_eq!(
        Expression::parse("abs(x)")
            .unwrap()
            .eval_jet([0.0; 4])
            .gradient[0],
        0.0
    );
    // powi at 0 has finite derivatives for n = 0, 1, 2
    for (source, d1, d2) in [("x^0", 0.0, 0.0), ("x^1", 1.0, 0.0), ("x^2", 0.0, 2.0)] {
        let jet = Expression::parse(source).unwrap().eval_jet([0.0; 4]);
        assert_eq!((jet.gradient[0], jet.hessian[0][0]), (d1, d2), "{source}");
    }
}

/// The finite-difference list: every function, operator and power form, smooth on the
/// sampling box `[0.2, 0.9]³` (kinks of abs/sign/min/max and poles kept outside it).
const SMOOTH: &[&str] = &[
    "sin(pi*x)*exp(y) + x*y",
    "1 + 2*x - 3*y + 0.5*z",
    "x^3*y^-2",
    "atan2(y,x)",
    "sqrt(x^2+y^2+1)",
    "pow(x+2, y)",
    "tanh(x*y)",
    "ln(1+x^2)",
    "cos(x*y*z) / (1 + z^2)",
    "tan(0.5*x + 0.3*y)",
    "asin(x/2) + acos(y/2)*z",
    "atan(x - 2*y)",
    "sinh(x)*cosh(y + z)",
    "exp(-(x^2 + y^2)/2)",
    "log(x + y) + log10(z + 1)",
    "x^y",
    "x^0.5 * z^1.5",
    "cbrt(x + y*z)",
    "hypot(x, y - z)",
    "abs(x - 2)*y + sign(y + 1)*z^2",
    "min(x, 2)*y + max(x*y, -1)",
    "(x*y - z)^4 - 3*(x + z)^-1",
    "t*x^2 + sin(t)*y",
    "x/(y + z) - y/(x*z)",
    "exp(sin(x)*cos(y)) * z",
    "2^x * e^(y*z)",
    "-x^2 + +y - -z",
];

/// `|a − b| ≤ tol (1 + |b|)`.
fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

fn at(p: [f64; 4], i: usize, d: f64) -> [f64; 4] {
    let mut q = p;
    q[i] += d;
    q
}

/// Checks `eval_jet` at `p` against central differences of `eval`.
///
/// Gradient, step `h = 1e-5`: truncation `h² f'''/6 ≈ 2e-11`, rounding `ε|f|/h ≈ 2e-11|f|`,
/// so a relative tolerance of `1e-6` leaves a wide margin. Hessian, second differences with
/// step `h = 1e-4`: truncation `h² f''''/12 ≈ 1e-9`, rounding `4ε|f|/h² ≈ 1e-7|f|`, so `1e-4`
/// holds for `|f|` up to about 1e3 (the list stays far below).
fn check_against_differences(source: &str, p: [f64; 4]) -> Result<(), TestCaseError> {
    let f = Expression::parse(source).unwrap();
    let jet = f.eval_jet(p);
    let fp = |q: [f64; 4]| f.eval(q);
    prop_assert_eq!(jet.value.to_bits(), fp(p).to_bits(), "{}", source);
    let h = 1e-5;
    for i in 0..3 {
        let fd = (fp(at(p, i, h)) - fp(at(p, i, -h))) / (2.0 * h);
        prop_assert!(
            near(fd, jet.gradient[i], 1e-6),
            "{source} at {p:?}: d/dx{i} fd {fd} jet {}",
            jet.gradient[i]
        );
    }
    let h = 1e-4;
    for i in 0..3 {
        for j in 0..3 {
            let fd = if i == j {
                (fp(at(p, i, h)) - 2.0 * fp(p) + fp(at(p, i, -h))) / (h * h)
            } else {
                (fp(at(at(p, i, h), j, h))
                    - fp(at(at(p, i, h), j, -h))
                    - fp(at(at(p, i, -h), j, h))
                    + fp(at(at(p, i, -h), j, -h)))
                    / (4.0 * h * h)
            };
            prop_assert!(
                near(fd, jet.hessian[i][j], 1e-4),
                "{source} at {p:?}: d2/dx{i}dx{j} fd {fd} jet {}",
                jet.hessian[i][j]
            );
            prop_assert_eq!(jet.hessian[i][j], jet.hessian[j][i], "{}", source);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn jets_match_finite_differences(
        x in 0.2..0.9f64, y in 0.2..0.9f64, z in 0.2..0.9f64, t in 0.0..1.0f64,
    ) {
        for source in SMOOTH {
            check_against_differences(source, [x, y, z, t])?;
        }
    }

    /// Also outside the smooth box (negative coordinates, NaN from ln/sqrt/asin): the jet
    /// value is bitwise `eval`, NaN included.
    #[test]
    fn jet_value_is_eval_bitwise(
        x in -3.0..3.0f64, y in -3.0..3.0f64, z in -3.0..3.0f64, t in -3.0..3.0f64,
    ) {
        for source in SMOOTH.iter().chain(&["abs(x)*sign(y) + min(x, z) - max(y, t)", "x^y^z"]) {
            let f = Expression::parse(source).unwrap();
            let (v, jet) = (f.eval([x, y, z, t]), f.eval_jet([x, y, z, t]));
            prop_assert!(v.to_bits() == jet.value.to_bits() || (v.is_nan() && jet.value.is_nan()),
                "{} : {} vs {}", source, v, jet.value);
        }
    }

    /// Random expressions, printed fully parenthesised, evaluate bitwise like a reference
    /// tree walk (so parsing, folding and the stack machine agree with the intended tree).
    #[test]
    fn random_expressions_match_a_tree_walk(
        tree in tree_strategy(), x in -2.0..2.0f64, y in -2.0..2.0f64,
    ) {
        let source = tree.print();
        let f = Expression::parse(&source).unwrap();
        let (reference, v) = (tree.eval(x, y), f.eval([x, y, 0.0, 0.0]));
        prop_assert!(reference.to_bits() == v.to_bits() || (reference.is_nan() && v.is_nan()),
            "{}: {} vs {}", source, v, reference);
        let jet = f.eval_jet([x, y, 0.0, 0.0]);
        prop_assert!(jet.value.to_bits() == v.to_bits() || (v.is_nan() && jet.value.is_nan()));
    }
}

/// A reference syntax tree for the random-expression property.
#[derive(Clone, Debug)]
enum Tree {
    Num(f64),
    X,
    Y,
    Neg(Box<Tree>),
    Bin(char, Box<Tree>, Box<Tree>),
    Powi(Box<Tree>, i32),
    Call(&'static str, Box<Tree>),
}

impl Tree {
    fn print(&self) -> String {
        match self {
            Tree::Num(c) => format!("{c:?}"),
            Tree::X => "x".into(),
            Tree::Y => "y".into(),
            Tree::Neg(a) => format!("(-{})", a.print()),
            Tree::Bin(op, a, b) => format!("({} {op} {})", a.print(), b.print()),
            Tree::Powi(a, n) => format!("({}^({n}))", a.print()),
            Tree::Call(name, a) => format!("{name}({})", a.print()),
        }
    }

    fn eval(&self, x: f64, y: f64) -> f64 {
        match self {
            Tree::Num(c) => *c,
            Tree::X => x,
            Tree::Y => y,
            Tree::Neg(a) => -a.eval(x, y),
            Tree::Bin(op, a, b) => {
                let (a, b) = (a.eval(x, y), b.eval(x, y));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    _ => a / b,
                }
            }
            Tree::Powi(a, n) => a.eval(x, y).powi(*n),
            Tree::Call("sin", a) => a.eval(x, y).sin(),
            Tree::Call("exp", a) => a.eval(x, y).exp(),
            Tree::Call(_, a) => a.eval(x, y).sqrt(),
        }
    }
}

fn tree_strategy() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0.0..10.0f64).prop_map(Tree::Num),
        Just(Tree::X),
        Just(Tree::Y),
    ];
    leaf.prop_recursive(5, 40, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| Tree::Neg(Box::new(a))),
            (
                prop_oneof![Just('+'), Just('-'), Just('*'), Just('/')],
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, a, b)| Tree::Bin(op, Box::new(a), Box::new(b))),
            (inner.clone(), -3..4i32).prop_map(|(a, n)| Tree::Powi(Box::new(a), n)),
            (prop_oneof![Just("sin"), Just("exp"), Just("sqrt")], inner)
                .prop_map(|(name, a)| Tree::Call(name, Box::new(a))),
        ]
    })
}

#[test]
fn character_and_number_errors_name_column_and_token() {
    let (e, m) = error("");
    assert_eq!(e, ExpressionError::Empty);
    assert_eq!(m, "empty expression");
    assert_eq!(error("  \t ").0, ExpressionError::Empty);

    let (e, m) = error("x # y");
    assert!(matches!(
        e,
        ExpressionError::UnexpectedCharacter {
            character: '#',
            column: 3
        }
    ));
    assert_eq!(m, "unexpected character '#' at column 3");
    // columns count characters, not bytes
    assert_eq!(error("ä + q").1, "unexpected character 'ä' at column 1");
    assert_eq!(
        error("1 + ü").0,
        ExpressionError::UnexpectedCharacter {
            character: 'ü',
            column: 5
        }
    );

    let (e, m) = error("1 + 2e");
    assert!(matches!(
        e,
        ExpressionError::InvalidNumber { column: 5, .. }
    ));
    assert_eq!(m, "invalid number '2e' at column 5");
    assert_eq!(error("1e999").1, "invalid number '1e999' at column 1");
    assert_eq!(error("3e+").1, "invalid number '3e+' at column 1");
    assert_eq!(error("x + .").1, "invalid number '.' at column 5");
}

#[test]
fn name_errors_list_what_is_known() {
    let (e, m) = error("x + q");
    assert!(matches!(
        e,
        ExpressionError::UnknownVariable { column: 5, .. }
    ));
    assert_eq!(
        m,
        "unknown variable 'q' at column 5 (variables: x, y, z, t; constants: pi, e)"
    );
    assert!(error("X").1.starts_with("unknown variable 'X' at column 1"));

    let (e, m) = error("sinn(x)");
    assert!(matches!(
        e,
        ExpressionError::UnknownFunction { column: 1, .. }
    ));
    assert!(
        m.starts_with("unknown function 'sinn' at column 1 (functions: sin, cos, "),
        "{m}"
    );
    assert!(m.contains("log (natural)") && m.contains("hypot"), "{m}");
    assert!(error("x*foo(1)").1.contains("'foo' at column 3"));
}

#[test]
fn syntax_and_arity_errors_say_what_was_expected() {
    let (e, m) = error("(x + y * 2");
    assert!(matches!(e, ExpressionError::Expected { column: 11, .. }));
    assert_eq!(m, "expected ')' at column 11, found end of input");
    assert_eq!(
        error("(x + y))").1,
        "expected an operator or end of input at column 8, found ')'"
    );
    assert_eq!(
        error("x + * y").1,
        "expected a number, variable, function or '(' at column 5, found '*'"
    );
    assert_eq!(
        error("2x").1,
        "expected an operator or end of input at column 2, found 'x'"
    );
    assert_eq!(
        error("x +").1,
        "expected a number, variable, function or '(' at column 4, found end of input"
    );
    assert_eq!(
        error("sin + 1").1,
        "expected '(' after function 'sin' at column 5, found '+'"
    );
    assert_eq!(
        error("max(x, y").1,
        "expected ',' or ')' at column 9, found end of input"
    );
    assert_eq!(
        error("max(x y)").1,
        "expected ',' or ')' at column 7, found 'y'"
    );

    let (e, m) = error("1+atan2(y)");
    assert_eq!(
        e,
        ExpressionError::WrongArity {
            function: "atan2",
            expected: 2,
            found: 1,
            column: 3
        }
    );
    assert_eq!(m, "'atan2' takes 2 arguments, got 1 at column 3");
    assert_eq!(
        error("sin(x, y)").1,
        "'sin' takes 1 argument, got 2 at column 1"
    );
    assert_eq!(
        error("log()").1,
        "'log' takes 1 argument, got 0 at column 1"
    );
    assert_eq!(
        error("pow(1,2,3)").1,
        "'pow' takes 2 arguments, got 3 at column 1"
    );
}

#[test]
fn nesting_and_stack_limits_are_errors_at_their_bound() {
    let deep = format!("{}x{}", "(".repeat(200), ")".repeat(200));
    let (e, m) = error(&deep);
    assert_eq!(
        e,
        ExpressionError::TooDeeplyNested {
            limit: MAX_NESTING,
            column: 129
        }
    );
    assert_eq!(m, "nesting deeper than 128 levels at column 129");
    let nested = format!("{}x{}", "(".repeat(100), ")".repeat(100));
    assert_eq!(value(&nested, [2.0; 4]), 2.0);

    // x+(x+(x+…)) keeps every x on the stack until the end
    let tall = format!("{}x{}", "x+(".repeat(70), ")".repeat(70));
    let (e, m) = error(&tall);
    assert_eq!(
        e,
        ExpressionError::StackTooDeep {
            needed: 71,
            limit: MAX_STACK
        }
    );
    assert_eq!(
        m,
        "expression needs 71 stack slots, more than the limit of 64"
    );
    let fits = format!("{}x{}", "x+(".repeat(63), ")".repeat(63));
    let f = Expression::parse(&fits).unwrap();
    assert_eq!(f.stack_depth(), 64);
    assert_eq!(f.eval([1.0; 4]), 64.0);
    assert_eq!(f.eval_jet([1.0; 4]).gradient, [64.0, 0.0, 0.0]);
    // a long left-associated chain needs only two slots
    let long = vec!["x"; 500].join(" + ");
    assert_eq!(Expression::parse(&long).unwrap().stack_depth(), 2);
}

#[test]
fn uses_source_and_parsing_traits() {
    let f = Expression::parse("sin(pi*x) + 0*z + e").unwrap();
    assert!(f.uses("x") && f.uses("z"));
    assert!(!f.uses("y") && !f.uses("t"));
    assert!(!f.uses("pi") && !f.uses("e") && !f.uses("w") && !f.uses(""));
    assert!(!f.is_constant());
    let g = Expression::parse("t^2").unwrap();
    assert!(g.uses("t") && !g.uses("x"));
    assert!(Expression::parse("2*pi").unwrap().is_constant());
    assert_eq!(f.source(), "sin(pi*x) + 0*z + e");
    assert_eq!(f.to_string(), f.source());
    let parsed: Expression = "x + y".parse().unwrap();
    assert_eq!(parsed, Expression::parse("x + y").unwrap());
    assert_ne!(parsed, Expression::parse("y + x").unwrap());
}

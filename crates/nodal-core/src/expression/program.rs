//! The compiled postfix program: emission with constant folding, stack depth, and
//! allocation-free evaluation on fixed-size stacks (plain `f64` and [`Jet`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::function::{Binary, Unary};
use super::{Jet, MAX_STACK};

/// One postfix instruction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Op {
    /// Push a constant.
    Const(f64),
    /// Push coordinate `0..4` = `x, y, z, t`.
    Var(u8),
    /// `a → −a`
    Neg,
    /// `a b → a + b`
    Add,
    /// `a b → a − b`
    Sub,
    /// `a b → a · b`
    Mul,
    /// `a b → a / b`
    Div,
    /// `a → aⁿ` for a constant integer exponent, `f64::powi` (exact sign for `a < 0`).
    Powi(i32),
    /// `a → a^c` for a constant non-integer exponent, `f64::powf`.
    Powf(f64),
    /// `a → h(a)`
    Unary(Unary),
    /// `a b → h(a, b)`; [`Binary::Pow`] here has a non-constant exponent.
    Binary(Binary),
}

/// The integer `n` with `n = b`, if `b` is an integer representable as `i32`.
fn integer_exponent(b: f64) -> Option<i32> {
    (b.fract() == 0.0 && b.abs() <= i32::MAX as f64).then_some(b as i32)
}

/// `a^b` with the semantics of the compiled program: `powi` for integer `b`, else `powf`.
pub(super) fn power(a: f64, b: f64) -> f64 {
    match integer_exponent(b) {
        Some(n) => a.powi(n),
        None => a.powf(b),
    }
}

/// A postfix program under construction; [`push`](Self::push) folds constant subtrees.
#[derive(Debug, Default)]
pub(super) struct Code {
    /// The instructions so far.
    pub ops: Vec<Op>,
}

impl Code {
    /// The constant on top, if the last complete operand is one.
    ///
    /// A complete postfix operand that ends in [`Op::Const`] *is* that constant (constants
    /// have no inputs), so the last one or two instructions being constants means the
    /// operands of the next operator are.
    fn constant(&self, from_top: usize) -> Option<f64> {
        let i = self.ops.len().checked_sub(1 + from_top)?;
        match self.ops[i] {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }

    /// Replaces the last `n` instructions (constants) with `Const(value)`.
    fn fold(&mut self, n: usize, value: f64) {
        self.ops.truncate(self.ops.len() - n);
        self.ops.push(Op::Const(value));
    }

    /// Appends `op`, folding it with constant operands. A general power `Binary(Pow)` with
    /// a constant exponent becomes [`Op::Powi`] or [`Op::Powf`].
    pub fn push(&mut self, op: Op) {
        let (top, below) = (self.constant(0), self.constant(1));
        match op {
            Op::Neg => {
                if let Some(a) = top {
                    return self.fold(1, -a);
                }
            }
            Op::Unary(f) => {
                if let Some(a) = top {
                    return self.fold(1, f.value(a));
                }
            }
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Binary(_) => {
                if let (Some(b), Some(a)) = (top, below) {
                    let value = match op {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        Op::Div => a / b,
                        Op::Binary(Binary::Pow) => power(a, b),
                        Op::Binary(f) => f.value(a, b),
                        _ => unreachable!(),
                    };
                    return self.fold(2, value);
                }
                if let (Op::Binary(Binary::Pow), Some(b)) = (op, top) {
                    self.ops.pop();
                    return self.ops.push(match integer_exponent(b) {
                        Some(n) => Op::Powi(n),
                        None => Op::Powf(b),
                    });
                }
            }
            Op::Const(_) | Op::Var(_) | Op::Powi(_) | Op::Powf(_) => {}
        }
        self.ops.push(op);
    }
}

/// The largest number of values on the stack while running `ops`.
pub(super) fn stack_depth(ops: &[Op]) -> usize {
    let (mut depth, mut max) = (0usize, 0usize);
    for op in ops {
        match op {
            Op::Const(_) | Op::Var(_) => {
                depth += 1;
                max = max.max(depth);
            }
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Binary(_) => depth -= 1,
            Op::Neg | Op::Powi(_) | Op::Powf(_) | Op::Unary(_) => {}
        }
    }
    max
}

/// A number the program runs on: `f64` (values) or [`Jet`] (values with first and second
/// derivatives in `x, y, z`; `t` is a parameter).
pub(super) trait Number:
    Copy
    + Neg<Output = Self>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
{
    /// The constant `c`.
    fn constant(c: f64) -> Self;
    /// Coordinate `i` (`x, y, z, t`) of the point `x`.
    fn coordinate(x: [f64; 4], i: usize) -> Self;
    /// `aⁿ` (`f64::powi`).
    fn powi(self, n: i32) -> Self;
    /// `a^c` (`f64::powf`).
    fn powf(self, c: f64) -> Self;
    /// `h(a)`.
    fn unary(self, h: Unary) -> Self;
    /// `h(a, b)`.
    fn binary(self, h: Binary, b: Self) -> Self;
}

impl Number for f64 {
    fn constant(c: f64) -> Self {
        c
    }
    fn coordinate(x: [f64; 4], i: usize) -> Self {
        x[i]
    }
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    fn powf(self, c: f64) -> Self {
        f64::powf(self, c)
    }
    fn unary(self, h: Unary) -> Self {
        h.value(self)
    }
    fn binary(self, h: Binary, b: Self) -> Self {
        h.value(self, b)
    }
}

impl Number for Jet {
    fn constant(c: f64) -> Self {
        Jet::constant(c)
    }
    fn coordinate(x: [f64; 4], i: usize) -> Self {
        if i < 3 {
            Jet::variable(x[i], i)
        } else {
            Jet::constant(x[i])
        }
    }
    fn powi(self, n: i32) -> Self {
        Jet::powi(self, n)
    }
    fn powf(self, c: f64) -> Self {
        Jet::powf(self, c)
    }
    fn unary(self, h: Unary) -> Self {
        self.chain(h.derivatives(self.value))
    }
    fn binary(self, h: Binary, b: Self) -> Self {
        Jet::chain2(self, b, h.derivatives(self.value, b.value))
    }
}

/// Runs `ops` on a stack of `N ≥ stack_depth(ops)` numbers.
#[inline]
fn run<T: Number, const N: usize>(ops: &[Op], x: [f64; 4]) -> T {
    let mut stack = [T::constant(0.0); N];
    let mut sp = 0usize;
    for op in ops {
        match *op {
            Op::Const(c) => {
                stack[sp] = T::constant(c);
                sp += 1;
            }
            Op::Var(i) => {
                stack[sp] = T::coordinate(x, i as usize);
                sp += 1;
            }
            Op::Neg => stack[sp - 1] = -stack[sp - 1],
            Op::Powi(n) => stack[sp - 1] = stack[sp - 1].powi(n),
            Op::Powf(c) => stack[sp - 1] = stack[sp - 1].powf(c),
            Op::Unary(h) => stack[sp - 1] = stack[sp - 1].unary(h),
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Binary(_) => {
                sp -= 1;
                let (a, b) = (stack[sp - 1], stack[sp]);
                stack[sp - 1] = match *op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Binary(h) => a.binary(h, b),
                    _ => unreachable!(),
                };
            }
        }
    }
    stack[0]
}

/// `ops` at `x` on the numbers `T`, on the smallest of the stacks 8, 16, [`MAX_STACK`] that
/// fits `depth`.
pub(super) fn eval<T: Number>(ops: &[Op], depth: usize, x: [f64; 4]) -> T {
    match depth {
        0..=8 => run::<T, 8>(ops, x),
        9..=16 => run::<T, 16>(ops, x),
        _ => run::<T, MAX_STACK>(ops, x),
    }
}

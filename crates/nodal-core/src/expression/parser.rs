//! Recursive-descent parser emitting postfix code directly (no syntax tree).
//!
//! ```text
//! sum     := product (('+' | '-') product)*
//! product := unary (('*' | '/') unary)*
//! unary   := ('+' | '-') unary | power
//! power   := primary ('^' unary)?          right-associative, binds tighter than unary '-'
//! primary := number | variable | constant | name '(' sum (',' sum)* ')' | '(' sum ')'
//! ```
//! so `-x^2 = -(x^2)`, `2^3^2 = 2^9`, `2^-1 = 0.5` and `x*-y` is allowed.

use super::function::{Binary, Function};
use super::lexer::{Kind, Token};
use super::program::{Code, Op};
use super::{ExpressionError, MAX_NESTING};

/// Parser state over the token list (which ends with [`Kind::End`]).
struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    depth: usize,
    code: Code,
}

/// Parses `tokens` into postfix instructions (constant subtrees folded).
pub(super) fn parse(tokens: Vec<Token>) -> Result<Vec<Op>, ExpressionError> {
    if tokens.len() <= 1 {
        return Err(ExpressionError::Empty);
    }
    let mut parser = Parser {
        tokens,
        pos: 0,
        depth: 0,
        code: Code::default(),
    };
    parser.sum()?;
    if parser.peek().kind != Kind::End {
        return Err(parser.expected("an operator or end of input"));
    }
    Ok(parser.code.ops)
}

impl Parser {
    fn peek(&self) -> &Token {
        &self.tokens[self.pos]
    }

    fn advance(&mut self) -> Token {
        let token = self.tokens[self.pos].clone();
        if token.kind != Kind::End {
            self.pos += 1;
        }
        token
    }

    /// The error "expected `what`, found <current token>".
    fn expected(&self, what: &str) -> ExpressionError {
        let token = self.peek();
        ExpressionError::Expected {
            expected: what.to_string(),
            found: token.describe(),
            column: token.column,
        }
    }

    /// Consumes a token of `kind`, or fails with "expected `what`".
    fn expect(&mut self, kind: Kind, what: &str) -> Result<(), ExpressionError> {
        if self.peek().kind == kind {
            self.advance();
            Ok(())
        } else {
            Err(self.expected(what))
        }
    }

    fn sum(&mut self) -> Result<(), ExpressionError> {
        self.product()?;
        loop {
            let op = match self.peek().kind {
                Kind::Plus => Op::Add,
                Kind::Minus => Op::Sub,
                _ => return Ok(()),
            };
            self.advance();
            self.product()?;
            self.code.push(op);
        }
    }

    fn product(&mut self) -> Result<(), ExpressionError> {
        self.unary()?;
        loop {
            let op = match self.peek().kind {
                Kind::Star => Op::Mul,
                Kind::Slash => Op::Div,
                _ => return Ok(()),
            };
            self.advance();
            self.unary()?;
            self.code.push(op);
        }
    }

    /// Every recursion cycle of the grammar passes here, so the nesting limit is kept here.
    fn unary(&mut self) -> Result<(), ExpressionError> {
        if self.depth >= MAX_NESTING {
            return Err(ExpressionError::TooDeeplyNested {
                limit: MAX_NESTING,
                column: self.peek().column,
            });
        }
        self.depth += 1;
        let result = match self.peek().kind {
            Kind::Plus => {
                self.advance();
                self.unary()
            }
            Kind::Minus => {
                self.advance();
                self.unary().map(|()| self.code.push(Op::Neg))
            }
            _ => self.power(),
        };
        self.depth -= 1;
        result
    }

    fn power(&mut self) -> Result<(), ExpressionError> {
        self.primary()?;
        if self.peek().kind == Kind::Caret {
            self.advance();
            self.unary()?;
            self.code.push(Op::Binary(Binary::Pow));
        }
        Ok(())
    }

    fn primary(&mut self) -> Result<(), ExpressionError> {
        let token = self.peek().clone();
        match &token.kind {
            Kind::Number(value) => {
                self.advance();
                self.code.push(Op::Const(*value));
            }
            Kind::Open => {
                self.advance();
                self.sum()?;
                self.expect(Kind::Close, "')'")?;
            }
            Kind::Name(name) => {
                self.advance();
                if self.peek().kind == Kind::Open {
                    self.call(name, token.column)?;
                } else {
                    self.name(name, token.column)?;
                }
            }
            _ => return Err(self.expected("a number, variable, function or '('")),
        }
        Ok(())
    }

    /// A variable, a constant, or a function name missing its `(`.
    fn name(&mut self, name: &str, column: usize) -> Result<(), ExpressionError> {
        let op = match name {
            "x" => Op::Var(0),
            "y" => Op::Var(1),
            "z" => Op::Var(2),
            "t" => Op::Var(3),
            "pi" => Op::Const(std::f64::consts::PI),
            "e" => Op::Const(std::f64::consts::E),
            _ if Function::lookup(name).is_some() => {
                return Err(self.expected(&format!("'(' after function '{name}'")));
            }
            _ => {
                return Err(ExpressionError::UnknownVariable {
                    name: name.to_string(),
                    column,
                })
            }
        };
        self.code.push(op);
        Ok(())
    }

    /// `name(args…)`; the current token is `(`.
    fn call(&mut self, name: &str, column: usize) -> Result<(), ExpressionError> {
        let Some((function, canonical)) = Function::lookup(name) else {
            return Err(ExpressionError::UnknownFunction {
                name: name.to_string(),
                column,
            });
        };
        self.advance();
        let mut count = 0;
        if self.peek().kind != Kind::Close {
            loop {
                self.sum()?;
                count += 1;
                if self.peek().kind != Kind::Comma {
                    break;
                }
                self.advance();
            }
        }
        self.expect(Kind::Close, "',' or ')'")?;
        if count != function.arity() {
            return Err(ExpressionError::WrongArity {
                function: canonical,
                expected: function.arity(),
                found: count,
                column,
            });
        }
        self.code.push(match function {
            Function::Unary(f) => Op::Unary(f),
            Function::Binary(f) => Op::Binary(f),
        });
        Ok(())
    }
}

//! Arithmetic in experiment files: a number that depends on the level or on a robot's place in
//! a grid is written as an expression ("col * 2.1 * r + r + 0.5"). It is evaluated in `f32`
//! exactly as written (usual precedence, left to right, libm's `sqrtf`/`floorf`), so an
//! expression copied from the Rust it replaces gives the same bits on every target.

use std::fmt;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Number(f32),
    Variable(String),
    Negate(Box<Expr>),
    Binary(Op, Box<Expr>, Box<Expr>),
    Call(Function, Vec<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Add,
    Subtract,
    Multiply,
    Divide,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    Sqrt,
    Floor,
    Min,
    Max,
}

impl Function {
    const ALL: [(&'static str, Function, usize); 4] = [
        ("sqrt", Function::Sqrt, 1),
        ("floor", Function::Floor, 1),
        ("min", Function::Min, 2),
        ("max", Function::Max, 2),
    ];
}

/// What can be wrong with an expression, in words for the file's author.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError(pub String);

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The values an expression may name; a name not given here is an error at evaluation.
pub type Bindings<'a> = &'a [(&'a str, f32)];

impl Expr {
    pub fn parse(text: &str) -> Result<Expr, ExprError> {
        let tokens = tokenize(text)?;
        let mut parser = Parser { tokens, at: 0 };
        let expr = parser.sum()?;
        match parser.tokens.get(parser.at) {
            None => Ok(expr),
            Some(t) => Err(ExprError(format!("unexpected {t} in {text:?}"))),
        }
    }

    /// Every variable the expression names.
    pub fn variables(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.collect_variables(&mut out);
        out
    }

    fn collect_variables<'a>(&'a self, out: &mut Vec<&'a str>) {
        match self {
            Expr::Number(_) => {}
            Expr::Variable(v) => out.push(v),
            Expr::Negate(e) => e.collect_variables(out),
            Expr::Binary(_, a, b) => {
                a.collect_variables(out);
                b.collect_variables(out);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.collect_variables(out)),
        }
    }

    pub fn eval(&self, bindings: Bindings) -> Result<f32, ExprError> {
        Ok(match self {
            Expr::Number(v) => *v,
            Expr::Variable(name) => bindings
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| *v)
                .ok_or_else(|| {
                    let known: Vec<&str> = bindings.iter().map(|(n, _)| *n).collect();
                    ExprError(format!("unknown name {name:?} (here: {})", known.join(", ")))
                })?,
            Expr::Negate(e) => -e.eval(bindings)?,
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.eval(bindings)?, b.eval(bindings)?);
                match op {
                    Op::Add => a + b,
                    Op::Subtract => a - b,
                    Op::Multiply => a * b,
                    Op::Divide => a / b,
                }
            }
            Expr::Call(f, args) => {
                let v: Vec<f32> = args.iter().map(|a| a.eval(bindings)).collect::<Result<_, _>>()?;
                match f {
                    Function::Sqrt => libm::sqrtf(v[0]),
                    Function::Floor => libm::floorf(v[0]),
                    Function::Min => v[0].min(v[1]),
                    Function::Max => v[0].max(v[1]),
                }
            }
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f32),
    Name(String),
    Symbol(char),
}

impl fmt::Display for Token {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Token::Number(v) => write!(f, "number {v}"),
            Token::Name(n) => write!(f, "name {n:?}"),
            Token::Symbol(c) => write!(f, "{c:?}"),
        }
    }
}

fn tokenize(text: &str) -> Result<Vec<Token>, ExprError> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            let literal: String = chars[start..i].iter().collect();
            // Parsed straight to f32: the nearest f32, as a Rust literal is.
            let v = literal
                .parse::<f32>()
                .map_err(|_| ExprError(format!("{literal:?} is not a number")))?;
            tokens.push(Token::Number(v));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            tokens.push(Token::Name(chars[start..i].iter().collect()));
        } else if "+-*/(),".contains(c) {
            tokens.push(Token::Symbol(c));
            i += 1;
        } else {
            return Err(ExprError(format!("unexpected character {c:?} in {text:?}")));
        }
    }
    Ok(tokens)
}

struct Parser {
    tokens: Vec<Token>,
    at: usize,
}

impl Parser {
    fn peek_symbol(&self, s: char) -> bool {
        self.tokens.get(self.at) == Some(&Token::Symbol(s))
    }

    fn expect(&mut self, s: char) -> Result<(), ExprError> {
        if self.peek_symbol(s) {
            self.at += 1;
            Ok(())
        } else {
            Err(ExprError(format!("expected {s:?}")))
        }
    }

    fn sum(&mut self) -> Result<Expr, ExprError> {
        let mut left = self.product()?;
        loop {
            let op = if self.peek_symbol('+') {
                Op::Add
            } else if self.peek_symbol('-') {
                Op::Subtract
            } else {
                return Ok(left);
            };
            self.at += 1;
            left = Expr::Binary(op, Box::new(left), Box::new(self.product()?));
        }
    }

    fn product(&mut self) -> Result<Expr, ExprError> {
        let mut left = self.unary()?;
        loop {
            let op = if self.peek_symbol('*') {
                Op::Multiply
            } else if self.peek_symbol('/') {
                Op::Divide
            } else {
                return Ok(left);
            };
            self.at += 1;
            left = Expr::Binary(op, Box::new(left), Box::new(self.unary()?));
        }
    }

    fn unary(&mut self) -> Result<Expr, ExprError> {
        if self.peek_symbol('-') {
            self.at += 1;
            return Ok(Expr::Negate(Box::new(self.unary()?)));
        }
        self.atom()
    }

    fn atom(&mut self) -> Result<Expr, ExprError> {
        let token = self.tokens.get(self.at).cloned();
        self.at += 1;
        match token {
            Some(Token::Number(v)) => Ok(Expr::Number(v)),
            Some(Token::Symbol('(')) => {
                let e = self.sum()?;
                self.expect(')')?;
                Ok(e)
            }
            Some(Token::Name(name)) if self.peek_symbol('(') => {
                let (_, f, arity) = Function::ALL
                    .iter()
                    .find(|(n, _, _)| *n == name)
                    .copied()
                    .ok_or_else(|| ExprError(format!("unknown function {name:?} (known: sqrt, floor, min, max)")))?;
                self.at += 1;
                let mut args = vec![self.sum()?];
                while self.peek_symbol(',') {
                    self.at += 1;
                    args.push(self.sum()?);
                }
                self.expect(')')?;
                if args.len() != arity {
                    return Err(ExprError(format!(
                        "{name} takes {arity} argument(s), not {}",
                        args.len()
                    )));
                }
                Ok(Expr::Call(f, args))
            }
            Some(Token::Name(name)) => Ok(Expr::Variable(name)),
            Some(t) => Err(ExprError(format!("unexpected {t}"))),
            None => Err(ExprError("the expression ends too early".into())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(text: &str, bindings: Bindings) -> f32 {
        Expr::parse(text).unwrap().eval(bindings).unwrap()
    }

    #[test]
    fn evaluates_in_the_written_order_as_rust_does() {
        for n in [1u32, 2, 7, 100, 137, 500] {
            let r = 2.0 / libm::sqrtf(n as f32);
            assert_eq!(eval("2 / sqrt(n)", &[("n", n as f32)]).to_bits(), r.to_bits());
            for col in 0..20u32 {
                let rust = col as f32 * 2.1 * r + r + 0.5;
                let ours = eval("col * 2.1 * r + r + 0.5", &[("col", col as f32), ("r", r)]);
                assert_eq!(ours.to_bits(), rust.to_bits(), "n {n} col {col}");
            }
            let per_row = ((7.0 / (2.0 * r)) as u32).max(1) as f32;
            assert_eq!(eval("max(1, floor(7 / (2 * r)))", &[("r", r)]), per_row);
        }
        assert_eq!(eval("18.5 - row * 0.3", &[("row", 2.0)]), 18.5 - 2.0 * 0.3);
        assert_eq!(eval("-(1 - 3) * 2", &[]), 4.0);
    }

    #[test]
    fn bad_expressions_say_what_is_wrong() {
        let err = |t: &str| Expr::parse(t).unwrap_err().0;
        assert!(err("2 +").contains("ends too early"), "{}", err("2 +"));
        assert!(err("cos(1)").contains("unknown function \"cos\""));
        assert!(err("max(1)").contains("max takes 2"));
        assert!(err("1 $ 2").contains("unexpected character '$'"));
        assert!(err("(1 + 2").contains("expected ')'"));
        let unknown = Expr::parse("q + 1").unwrap().eval(&[("level", 1.0)]).unwrap_err().0;
        assert_eq!(unknown, "unknown name \"q\" (here: level)");
    }
}

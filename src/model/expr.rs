//! Expressions over a segment's free variables, folded to constants where they can be.
//!
//! [`Expr::eval`] is generic over [`Scalar`], so the same expression evaluates to a plain
//! `f64` or to a dual number carrying exact derivatives.

use std::ops::{Add, Div, Mul, Neg, Sub};

use serde::{Deserialize, Serialize};

/// Numbers an expression can be evaluated over (`f64`, dual numbers).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + PartialOrd
{
    fn constant(v: f64) -> Self;
    fn value(self) -> f64;
    fn sqrt(self) -> Self;
    fn powf(self, e: Self) -> Self;
    fn abs(self) -> Self {
        if self.value() < 0.0 {
            -self
        } else {
            self
        }
    }
    fn min(self, o: Self) -> Self {
        if o.value() < self.value() {
            o
        } else {
            self
        }
    }
    fn max(self, o: Self) -> Self {
        if o.value() > self.value() {
            o
        } else {
            self
        }
    }
}

impl Scalar for f64 {
    fn constant(v: f64) -> f64 {
        v
    }
    fn value(self) -> f64 {
        self
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn powf(self, e: f64) -> f64 {
        f64::powf(self, e)
    }
}

/// An expression over the free variables `x[0..n]` of one segment, in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expr {
    Const(f64),
    Var(usize),
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    Pow(Box<Expr>, Box<Expr>),
    Sqrt(Box<Expr>),
    Abs(Box<Expr>),
    Min(Box<Expr>, Box<Expr>),
    Max(Box<Expr>, Box<Expr>),
}

macro_rules! folding_binary {
    ($name:ident, $variant:ident, $op:expr) => {
        pub fn $name(a: Expr, b: Expr) -> Expr {
            match (&a, &b) {
                (Expr::Const(x), Expr::Const(y)) => Expr::Const($op(*x, *y)),
                _ => Expr::$variant(Box::new(a), Box::new(b)),
            }
        }
    };
}

// Folding constructors, not the operator traits: they build trees, and fold constants.
#[allow(clippy::should_implement_trait)]
impl Expr {
    folding_binary!(add, Add, |x: f64, y: f64| x + y);
    folding_binary!(sub, Sub, |x: f64, y: f64| x - y);
    folding_binary!(mul, Mul, |x: f64, y: f64| x * y);
    folding_binary!(div, Div, |x: f64, y: f64| x / y);
    folding_binary!(pow, Pow, f64::powf);
    folding_binary!(min, Min, f64::min);
    folding_binary!(max, Max, f64::max);

    #[allow(clippy::should_implement_trait)]
    pub fn neg(a: Expr) -> Expr {
        match a {
            Expr::Const(x) => Expr::Const(-x),
            a => Expr::Neg(Box::new(a)),
        }
    }
    pub fn sqrt(a: Expr) -> Expr {
        match a {
            Expr::Const(x) => Expr::Const(x.sqrt()),
            a => Expr::Sqrt(Box::new(a)),
        }
    }
    pub fn abs(a: Expr) -> Expr {
        match a {
            Expr::Const(x) => Expr::Const(x.abs()),
            a => Expr::Abs(Box::new(a)),
        }
    }

    /// The same expression over a longer vector of variables in which this one's start at
    /// index `by` (a segment's variables inside a jointly solved body).
    pub fn shifted(&self, by: usize) -> Expr {
        let b = |e: &Expr| Box::new(e.shifted(by));
        match self {
            Expr::Const(v) => Expr::Const(*v),
            Expr::Var(i) => Expr::Var(i + by),
            Expr::Neg(a) => Expr::Neg(b(a)),
            Expr::Add(x, y) => Expr::Add(b(x), b(y)),
            Expr::Sub(x, y) => Expr::Sub(b(x), b(y)),
            Expr::Mul(x, y) => Expr::Mul(b(x), b(y)),
            Expr::Div(x, y) => Expr::Div(b(x), b(y)),
            Expr::Pow(x, y) => Expr::Pow(b(x), b(y)),
            Expr::Sqrt(a) => Expr::Sqrt(b(a)),
            Expr::Abs(a) => Expr::Abs(b(a)),
            Expr::Min(x, y) => Expr::Min(b(x), b(y)),
            Expr::Max(x, y) => Expr::Max(b(x), b(y)),
        }
    }

    /// The value when the expression depends on no variable.
    pub fn as_const(&self) -> Option<f64> {
        match self {
            Expr::Const(v) => Some(*v),
            _ => None,
        }
    }

    /// Identically zero (a prism on a symmetry plane).
    pub fn is_zero(&self) -> bool {
        self.as_const() == Some(0.0)
    }

    /// Evaluate at design point `x`.
    pub fn eval<T: Scalar>(&self, x: &[T]) -> T {
        match self {
            Expr::Const(v) => T::constant(*v),
            Expr::Var(i) => x[*i],
            Expr::Neg(a) => -a.eval(x),
            Expr::Add(a, b) => a.eval(x) + b.eval(x),
            Expr::Sub(a, b) => a.eval(x) - b.eval(x),
            Expr::Mul(a, b) => a.eval(x) * b.eval(x),
            Expr::Div(a, b) => a.eval(x) / b.eval(x),
            Expr::Pow(a, b) => a.eval(x).powf(b.eval(x)),
            Expr::Sqrt(a) => a.eval(x).sqrt(),
            Expr::Abs(a) => a.eval(x).abs(),
            Expr::Min(a, b) => a.eval(x).min(b.eval(x)),
            Expr::Max(a, b) => a.eval(x).max(b.eval(x)),
        }
    }

    /// Rename variables: `Var(i)` becomes `Var(map[i])`.
    pub fn remap(&mut self, map: &[usize]) {
        match self {
            Expr::Const(_) => {}
            Expr::Var(i) => *i = map[*i],
            Expr::Neg(a) | Expr::Sqrt(a) | Expr::Abs(a) => a.remap(map),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b)
            | Expr::Min(a, b)
            | Expr::Max(a, b) => {
                a.remap(map);
                b.remap(map);
            }
        }
    }

    /// The variables the expression depends on.
    pub fn variables(&self, out: &mut Vec<usize>) {
        match self {
            Expr::Const(_) => {}
            Expr::Var(i) => {
                if !out.contains(i) {
                    out.push(*i)
                }
            }
            Expr::Neg(a) | Expr::Sqrt(a) | Expr::Abs(a) => a.variables(out),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b)
            | Expr::Min(a, b)
            | Expr::Max(a, b) => {
                a.variables(out);
                b.variables(out);
            }
        }
    }
}

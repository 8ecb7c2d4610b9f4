//! Forward-mode dual numbers: a value with its exact gradient over up to `N` variables.
//!
//! Every closed form of the physics stage is generic over [`Scalar`], so evaluating it on
//! [`Dual`]s gives the derivatives of mass, centre of mass, inertia and stiffness with respect
//! to the design variables exactly (to rounding), with no finite-difference step to choose.

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::model::Scalar;

/// `v + Σ d[i] ε_i` with `ε_i ε_j = 0`: a value and its partial derivatives.
#[derive(Debug, Clone, Copy)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// ∂v/∂x_i.
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// Variable `i` at value `v`: its derivative is the unit vector `e_i`.
    ///
    /// Panics when `i >= N`.
    pub fn variable(v: f64, i: usize) -> Self {
        assert!(i < N, "variable index {i} out of range for Dual<{N}>");
        let mut d = [0.0; N];
        d[i] = 1.0;
        Dual { v, d }
    }

    /// A value whose derivatives are all zero.
    fn from_value(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }

    /// `f(self)` given `f(v)` and `f'(v)` (the chain rule). A component with no derivative
    /// stays exactly zero even where `f'` is infinite (√ at 0), instead of becoming NaN.
    fn chain(self, fv: f64, dfdv: f64) -> Self {
        let mut d = self.d;
        for di in &mut d {
            if *di != 0.0 {
                *di *= dfdv;
            }
        }
        Dual { v: fv, d }
    }

    fn has_derivative(&self) -> bool {
        self.d.iter().any(|&di| di != 0.0)
    }
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Dual::from_value(0.0)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for (di, oi) in d.iter_mut().zip(o.d) {
            *di += oi;
        }
        Dual { v: self.v + o.v, d }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for (di, oi) in d.iter_mut().zip(o.d) {
            *di -= oi;
        }
        Dual { v: self.v - o.v, d }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for (i, di) in d.iter_mut().enumerate() {
            *di = self.d[i] * o.v + self.v * o.d[i];
        }
        Dual { v: self.v * o.v, d }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    /// (a/b)' = (a' b − a b') / b² = (a' − (a/b) b') / b
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        let mut d = [0.0; N];
        for (i, di) in d.iter_mut().enumerate() {
            *di = (self.d[i] - q * o.d[i]) / o.v;
        }
        Dual { v: q, d }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.chain(-self.v, -1.0)
    }
}

/// Equality compares values only, like the ordering.
impl<const N: usize> PartialEq for Dual<N> {
    fn eq(&self, o: &Self) -> bool {
        self.v == o.v
    }
}

/// Ordered by value only, so branches and sorts follow the primal computation.
impl<const N: usize> PartialOrd for Dual<N> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        self.v.partial_cmp(&o.v)
    }
}

impl<const N: usize> Scalar for Dual<N> {
    fn constant(v: f64) -> Self {
        Dual::from_value(v)
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    /// d(a^b) = a^b (b' ln a + b a'/a). When `b` is a constant (no derivative) this is
    /// b a^(b−1) a', which stays finite for a ≤ 0 where ln a is not.
    fn powf(self, e: Self) -> Self {
        let p = self.v.powf(e.v);
        if !e.has_derivative() {
            return self.chain(p, e.v * self.v.powf(e.v - 1.0));
        }
        let ln_a = self.v.ln();
        let mut d = [0.0; N];
        for (i, di) in d.iter_mut().enumerate() {
            // Skip the terms whose seed is zero so 0·ln 0 and 0/0 do not poison them.
            let by_exponent = if e.d[i] != 0.0 { e.d[i] * ln_a } else { 0.0 };
            let by_base = if self.d[i] != 0.0 { e.v * self.d[i] / self.v } else { 0.0 };
            *di = p * (by_exponent + by_base);
        }
        Dual { v: p, d }
    }
}

/// The value and gradient of `f` at `x`, by one forward pass with `x[i]` seeded as variable
/// `i`.
///
/// Panics when `x.len() > N`.
pub fn gradient<const N: usize>(f: impl Fn(&[Dual<N>]) -> Dual<N>, x: &[f64]) -> (f64, Vec<f64>) {
    assert!(x.len() <= N, "gradient: {} variables do not fit in Dual<{N}>", x.len());
    let seeded: Vec<Dual<N>> = x.iter().enumerate().map(|(i, &xi)| Dual::variable(xi, i)).collect();
    let y = f(&seeded);
    (y.v, y.d[..x.len()].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    type D = Dual<3>;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn variable_seeds_unit_vector() {
        let x = D::variable(2.5, 1);
        assert_eq!(x.v, 2.5);
        assert_eq!(x.d, [0.0, 1.0, 0.0]);
        let c = D::constant(4.0);
        assert_eq!(c.d, [0.0; 3]);
        assert_eq!(c.value(), 4.0);
    }

    #[test]
    fn arithmetic_rules() {
        let a = D::variable(3.0, 0);
        let b = D::variable(-2.0, 1);
        let s = a + b;
        assert_eq!((s.v, s.d), (1.0, [1.0, 1.0, 0.0]));
        let s = a - b;
        assert_eq!((s.v, s.d), (5.0, [1.0, -1.0, 0.0]));
        // d(ab) = (b, a)
        let p = a * b;
        assert_eq!((p.v, p.d), (-6.0, [-2.0, 3.0, 0.0]));
        // d(a/b) = (1/b, −a/b²) = (−0.5, −0.75)
        let q = a / b;
        assert_eq!(q.v, -1.5);
        assert!(close(q.d[0], -0.5, 1e-15) && close(q.d[1], -0.75, 1e-15));
        assert_eq!(q.d[2], 0.0);
        let n = -a;
        assert_eq!((n.v, n.d), (-3.0, [-1.0, 0.0, 0.0]));
    }

    #[test]
    fn comparisons_use_the_value() {
        let a = D::variable(1.0, 0);
        let b = D::constant(1.0);
        assert_eq!(a, b);
        assert!(D::constant(0.5) < a);
        assert!(a.partial_cmp(&b) == Some(Ordering::Equal));
        assert_eq!(Scalar::max(a, D::constant(2.0)).v, 2.0);
        assert_eq!(Scalar::min(a, D::constant(2.0)).d, [1.0, 0.0, 0.0]);
        assert_eq!(Scalar::abs(-a).d, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn sqrt_derivative() {
        let r = D::variable(16.0, 2).sqrt();
        assert_eq!(r.v, 4.0);
        assert!(close(r.d[2], 1.0 / 8.0, 1e-15));
        assert_eq!(&r.d[..2], &[0.0, 0.0]);
        // √0 of a constant: the zero derivatives stay zero, not NaN.
        let r = D::constant(0.0).sqrt();
        assert_eq!((r.v, r.d), (0.0, [0.0; 3]));
    }

    #[test]
    fn powf_derivatives() {
        // a^b at a = 2, b = 3: value 8, ∂/∂a = b a^(b−1) = 12, ∂/∂b = a^b ln a = 8 ln 2.
        let p = D::variable(2.0, 0).powf(D::variable(3.0, 1));
        assert!(close(p.v, 8.0, 1e-15));
        assert!(close(p.d[0], 12.0, 1e-14));
        assert!(close(p.d[1], 8.0 * 2f64.ln(), 1e-14));
        // A constant exponent on a negative base: (−2)^3 = −8, derivative 3·(−2)² = 12.
        let p = D::variable(-2.0, 0).powf(D::constant(3.0));
        assert_eq!(p.v, -8.0);
        assert!(close(p.d[0], 12.0, 1e-15));
        assert!(p.d.iter().all(|d| d.is_finite()));
        // and at zero: 0^2 has derivative 0, not NaN.
        let p = D::variable(0.0, 0).powf(D::constant(2.0));
        assert_eq!((p.v, p.d[0]), (0.0, 0.0));
    }

    #[test]
    fn gradient_of_a_polynomial() {
        // f = x0² x1 + x1 / x2 at (1, 2, 4): ∇f = (2 x0 x1, x0² + 1/x2, −x1/x2²) = (4, 1.25, −0.125)
        let (v, g) = gradient::<3>(|x| x[0] * x[0] * x[1] + x[1] / x[2], &[1.0, 2.0, 4.0]);
        assert_eq!(v, 2.5);
        assert_eq!(g, vec![4.0, 1.25, -0.125]);
        // fewer variables than N: the gradient has x.len() entries
        let (v, g) = gradient::<3>(|x| x[0] * x[0], &[3.0]);
        assert_eq!((v, g), (9.0, vec![6.0]));
    }

    #[test]
    #[should_panic]
    fn gradient_rejects_too_many_variables() {
        let _ = gradient::<2>(|x| x[0], &[1.0, 2.0, 3.0]);
    }
}

//! The robust phase: among the designs that meet the targets, the one least sensitive to the
//! printer's tolerance and furthest from the feature limits.
//!
//! A second, lexicographic objective from the first phase's design, with the targets held as
//! constraints: a Gauss–Newton SQP whose residuals are each targeted quantity's relative
//! linearized spread ([`crate::physics::sensitivity`]: `1.96 σ_q / |q|`) over each mold face,
//! weighted by its goal (3.5 % for a stiffness, 1 % otherwise), plus a small hinge that pushes
//! every length variable at least one `silicone_feature` above its lower bound. Each iteration
//! solves the Levenberg–Marquardt QP with the existing linear rows, the unit box and the targets
//! linearized as a band of ±1e-6, then restores the targets exactly with the first phase's
//! Gauss–Newton from the trial point; the step is kept only when the restored design meets
//! every target to 0.01 %, every constraint, and lowers the objective. The residuals' Jacobian
//! is the central difference of the exact (dual-number) face Jacobian. Deterministic: no
//! random numbers, a fixed iteration order.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::problem::{Linear, Problem};
use super::{gauss_newton, qp, FEASIBILITY_TOL};
use crate::model::{Dim, MoldSettings, Quantity};
use crate::physics::sensitivity::{self, Spread};

/// The targets hold to this relative error through the robust phase (0.01 %).
pub const TARGET_HOLD: f64 = 1e-4;

/// The goal of a quantity's 95th-percentile relative spread: 3.5 % for a stiffness, 1 % for
/// the mass properties (issue 13).
pub fn goal(q: Quantity) -> f64 {
    match q {
        Quantity::KAxial | Quantity::KBendY | Quantity::KBendZ => 0.035,
        _ => 0.01,
    }
}

/// Weight of the margin hinge relative to one quantity at its goal.
const MARGIN_WEIGHT: f64 = 0.1;

/// The outcome of the robust phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Robust {
    /// The robust design (model variables, SI).
    pub x: Vec<f64>,
    /// Spreads at the first phase's design and at the robust one.
    pub before: Vec<Spread>,
    pub after: Vec<Spread>,
    /// Accepted steps.
    pub iterations: usize,
    pub status: String,
}

/// The quantities the robust phase makes insensitive: every target with weight.
pub fn quantities(p: &Problem) -> Vec<Quantity> {
    p.targets.iter().filter(|t| t.weight > 0.0).map(|t| t.quantity).collect()
}

/// The spreads of `quantities` at model point `x` under the mold's `tolerance`.
pub fn spreads_at(p: &Problem, x: &[f64], quantities: &[Quantity], tolerance: f64) -> Option<Vec<Spread>> {
    let (prisms, map) = sensitivity::at_design(p.segment, x);
    sensitivity::spreads(p.segment, &prisms, &map, quantities, tolerance)
}

struct Phase<'p, 'a> {
    p: &'p Problem<'a>,
    quantities: Vec<Quantity>,
    settings: &'p MoldSettings,
    /// Reduced variables that are lengths: their lower bounds are feature limits.
    lengths: Vec<usize>,
}

impl Phase<'_, '_> {
    /// The robust residuals at unit point `u`: per quantity and mold face
    /// `1.96 tol/√3 · ∂q/∂δ / (|q| goal)`, then the margin hinges.
    fn residuals(&self, u: &[f64]) -> Option<Vec<f64>> {
        let p = self.p;
        let x = p.x_of_u(u);
        let (prisms, map) = sensitivity::at_design(p.segment, &x);
        let (value, jacobian) = sensitivity::face_jacobian(p.segment, &prisms, &map, &self.quantities)?;
        let k = sensitivity::Z95 * self.settings.tolerance / 3f64.sqrt();
        let mut r = Vec::new();
        for ((q, v), row) in self.quantities.iter().zip(value).zip(jacobian) {
            let scale = k / (v.abs().max(1e-300) * goal(*q));
            r.extend(row.iter().map(|d| d * scale));
        }
        let margin = self.settings.silicone_feature;
        for &j in &self.lengths {
            let above = (p.hi[j] - p.lo[j]) * u[j];
            r.push(MARGIN_WEIGHT * (1.0 - above / margin).max(0.0));
        }
        Some(r)
    }

    /// Residuals and their Jacobian in u (central differences of the exact face Jacobian).
    fn linearize(&self, u: &[f64]) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let r = self.residuals(u)?;
        let m = u.len();
        let mut jac = DMatrix::zeros(r.len(), m);
        for j in 0..m {
            let h = 1e-6;
            let (lo, hi) = ((u[j] - h).max(0.0), (u[j] + h).min(1.0));
            let mut a = u.to_vec();
            a[j] = lo;
            let mut b = u.to_vec();
            b[j] = hi;
            let (ra, rb) = (self.residuals(&a)?, self.residuals(&b)?);
            if ra.len() != r.len() || rb.len() != r.len() {
                return None; // the set of mold faces changes here
            }
            for i in 0..r.len() {
                jac[(i, j)] = (rb[i] - ra[i]) / (hi - lo);
            }
        }
        Some((r, jac))
    }

    /// The design from `u` with the targets restored by the first phase's Gauss–Newton, if it
    /// meets every target to [`TARGET_HOLD`] and every constraint.
    fn restore(&self, u: &[f64]) -> Option<Vec<f64>> {
        let p = self.p;
        macro_rules! sized {
            ($n:literal) => {
                gauss_newton::run_start::<$n>(p, u, 50)
            };
        }
        let (result, _, _) = match p.n {
            0..=8 => sized!(8),
            9..=16 => sized!(16),
            17..=32 => sized!(32),
            _ => sized!(64),
        }?;
        let x = p.x_of_u(&result.u);
        (p.violation(&x) <= FEASIBILITY_TOL && targets_held(p, &x)).then_some(result.u)
    }

    fn target_rows(&self, u: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
        let p = self.p;
        match p.n {
            0..=8 => p.residuals_u::<8>(u),
            9..=16 => p.residuals_u::<16>(u),
            17..=32 => p.residuals_u::<32>(u),
            _ => p.residuals_u::<64>(u),
        }
    }
}

/// Every weighted target of `p` within [`TARGET_HOLD`] of its value at `x`.
pub fn targets_held(p: &Problem, x: &[f64]) -> bool {
    let q = super::evaluate(p.segment, x);
    p.targets
        .iter()
        .filter(|t| t.weight > 0.0)
        .all(|t| q.get(t.quantity).is_some_and(|v| (v - t.value).abs() <= TARGET_HOLD * t.value.abs().max(1e-300)))
}

fn half_sq(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// The robust phase from the first phase's design `x0` (which must meet the targets), or
/// `None` when it does not apply: a nonlinear constraint (the QP needs linear rows), a body
/// solved jointly, or a design whose targets are not met.
pub fn robust(p: &Problem, x0: &[f64], settings: &MoldSettings, max_iterations: usize) -> Option<Robust> {
    if p.joint.is_some() || p.dim() == 0 || !targets_held(p, x0) || p.violation(x0) > FEASIBILITY_TOL {
        return None;
    }
    let rows: Vec<&Linear> = p.linear_rows()?;
    let quantities = quantities(p);
    let lengths = (0..p.dim()).filter(|&j| p.segment.variables[p.reduced[j]].dim == Dim::LENGTH).collect();
    let phase = Phase { p, quantities, settings, lengths };
    let before = spreads_at(p, x0, &phase.quantities, settings.tolerance)?;
    let mut u = p.u_of_x(x0);
    let mut f = half_sq(&phase.residuals(&u)?);
    let m = u.len();
    let mut mu = 1e-3;
    let mut iterations = 0;
    let mut status = "MaxIterations";
    for _ in 0..max_iterations {
        let Some((r, jac)) = phase.linearize(&u) else {
            status = "FacesChange";
            break;
        };
        let Some((tr, tj)) = phase.target_rows(&u) else {
            status = "Undefined";
            break;
        };
        let jtj = jac.transpose() * &jac;
        let g: Vec<f64> = (jac.transpose() * nalgebra::DVector::from_column_slice(&r)).iter().copied().collect();
        let diag_max = (0..m).map(|j| jtj[(j, j)]).fold(0.0, f64::max).max(1e-12);
        // Steps d with the linear rows, the unit box and the targets' band at u + d.
        let (mut a, mut b) = gauss_newton::step_constraints(&rows, &u);
        let band = 1e-6;
        for (ri, gi) in tr.iter().zip(&tj) {
            a.push(gi.clone());
            b.push(-ri - band);
            a.push(gi.iter().map(|v| -v).collect());
            b.push(ri - band);
        }
        let mut accepted = false;
        while mu <= 1e6 {
            let mut h = jtj.clone();
            for j in 0..m {
                h[(j, j)] += mu * diag_max;
            }
            let Ok(step) = qp::solve(&h, &g, &a, &b) else {
                mu *= 10.0;
                continue;
            };
            let trial: Vec<f64> = u.iter().zip(&step.x).map(|(ui, di)| (ui + di).clamp(0.0, 1.0)).collect();
            if let Some(restored) = phase.restore(&trial) {
                if let Some(rn) = phase.residuals(&restored) {
                    let fn_ = half_sq(&rn);
                    if fn_ < f * (1.0 - 1e-9) {
                        let decrease = f - fn_;
                        u = restored;
                        f = fn_;
                        mu = (mu / 3.0).max(1e-9);
                        accepted = true;
                        iterations += 1;
                        if decrease <= 1e-7 * f {
                            status = "Converged";
                        }
                        break;
                    }
                }
            }
            mu *= 4.0;
        }
        if !accepted {
            status = "Converged";
            break;
        }
        if status == "Converged" {
            break;
        }
    }
    let x = p.x_of_u(&u);
    let after = spreads_at(p, &x, &phase.quantities, settings.tolerance)?;
    Some(Robust { x, before, after, iterations, status: status.to_string() })
}

//! A Gauss–Newton SQP for target matching under linear constraints (the common case: walls,
//! ordering, mirror clearances and sums of lengths are all affine in the design variables).
//!
//! Each iteration linearizes the weighted residuals `r(u)` exactly (dual numbers) and solves
//! the Levenberg–Marquardt QP
//!   minimize ½ |J d + r|² + ½ μ |d|²  subject to  the rows and the unit box at u + d,
//! with the dense Goldfarb–Idnani solver; μ adapts to how well the model predicted the
//! decrease (Nielsen's rule). Linear constraints are met exactly by every step after the
//! first, which projects the start onto the feasible set. Near a zero-residual solution the
//! Gauss–Newton model is exact to second order, so it converges in a handful of iterations
//! where a quasi-Newton SQP needs dozens.

use nalgebra::DMatrix;

use super::problem::{Linear, Problem};
use super::qp;
use super::StartResult;

/// Inequalities `a · d >= b` for a step d from u: the rows and the unit box.
pub(super) fn step_constraints(rows: &[&Linear], u: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let m = u.len();
    let mut a = Vec::with_capacity(rows.len() + 2 * m);
    let mut b = Vec::with_capacity(rows.len() + 2 * m);
    for (coef, constant) in rows {
        a.push(coef.clone());
        b.push(-(constant + coef.iter().zip(u).map(|(c, uj)| c * uj).sum::<f64>()));
    }
    for j in 0..m {
        let mut e = vec![0.0; m];
        e[j] = 1.0;
        a.push(e.clone());
        b.push(-u[j]);
        e[j] = -1.0;
        a.push(e);
        b.push(u[j] - 1.0);
    }
    (a, b)
}

fn half_sq(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// One start. Returns the result, the iterations (Jacobian evaluations) and the evaluations.
pub fn run_start<const N: usize>(
    p: &Problem,
    u0: &[f64],
    max_iterations: usize,
) -> Option<(StartResult, usize, usize)> {
    let rows = p.linear_rows()?;
    let m = p.dim();
    let finish = |u: Vec<f64>, status: &str, iterations: usize, evaluations: usize| {
        let x = p.x_of_u(&u);
        let objective = p.objective(&x).unwrap_or(super::PENALTY);
        let violation = p.violation(&x);
        Some((
            StartResult { u, objective, violation, evaluations, status: status.to_string(), conflict: Vec::new() },
            iterations,
            evaluations,
        ))
    };
    // Project the start onto the feasible set.
    let (a, b) = step_constraints(&rows, u0);
    let mut u: Vec<f64> = match qp::solve(&DMatrix::identity(m, m), &vec![0.0; m], &a, &b) {
        Ok(s) => u0.iter().zip(&s.x).map(|(ui, di)| (ui + di).clamp(0.0, 1.0)).collect(),
        Err(qp::QpError::Infeasible { constraint, active }) => {
            // The rows come first, then a lower and an upper bound per variable.
            let name = |i: usize| {
                if i < rows.len() {
                    super::Conflict::Row(i)
                } else {
                    super::Conflict::Bound { var: p.reduced[(i - rows.len()) / 2], upper: (i - rows.len()) % 2 == 1 }
                }
            };
            let mut out = finish(u0.to_vec(), "Infeasible", 0, 0)?;
            out.0.conflict = std::iter::once(constraint).chain(active).map(name).collect();
            return Some(out);
        }
        Err(_) => return finish(u0.to_vec(), "QpFailed", 0, 0),
    };
    let mut evaluations = 1;
    let Some((mut r, mut jac)) = p.residuals_u::<N>(&u) else {
        return finish(u, "UndefinedAtStart", 0, evaluations);
    };
    let mut f = half_sq(&r);
    let mut mu = 1e-6;
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut status = "MaxIterations";
    let mut warm: Vec<usize> = Vec::new();
    while iterations < max_iterations {
        iterations += 1;
        // Relative errors of ~1e-13: as close as double precision gets.
        if f <= 1e-26 {
            status = "ExactMatch";
            break;
        }
        // H = JᵀJ + μI, g = Jᵀr.
        let jm = DMatrix::from_fn(r.len(), m, |i, j| jac[i][j]);
        let jtj = jm.transpose() * &jm;
        let mut h = jtj.clone();
        let diag_max = (0..m).map(|j| jtj[(j, j)]).fold(0.0, f64::max).max(1e-300);
        for j in 0..m {
            h[(j, j)] += mu * diag_max;
        }
        let g: Vec<f64> = (0..m).map(|j| (0..r.len()).map(|i| jac[i][j] * r[i]).sum()).collect();
        let (a, b) = step_constraints(&rows, &u);
        let Ok(step) = qp::solve_warm(&h, &g, &a, &b, &warm) else {
            status = "QpFailed";
            break;
        };
        warm = step.active.iter().map(|(i, _)| *i).collect();
        let d = step.x;
        let dn = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        let jd = &jm * nalgebra::DVector::from_column_slice(&d);
        let pred = -(g.iter().zip(&d).map(|(p, q)| p * q).sum::<f64>() + 0.5 * jd.norm_squared());
        if dn <= 1e-15 || pred <= 1e-28 || pred <= 1e-15 * f {
            status = "Converged";
            break;
        }
        let trial: Vec<f64> = u.iter().zip(&d).map(|(ui, di)| (ui + di).clamp(0.0, 1.0)).collect();
        evaluations += 1;
        let next = p.residuals_u::<N>(&trial);
        let (f_new, rho) = match &next {
            Some((rn, _)) => {
                let fnew = half_sq(rn);
                (fnew, (f - fnew) / pred)
            }
            None => (f64::INFINITY, -1.0),
        };
        if rho > 1e-4 {
            let (rn, jn) = next.expect("accepted steps are defined");
            let decrease = f - f_new;
            u = trial;
            r = rn;
            jac = jn;
            f = f_new;
            mu *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            mu = mu.max(1e-15);
            nu = 2.0;
            if decrease <= 1e-15 * f && dn <= 1e-10 {
                status = "Converged";
                break;
            }
        } else {
            // The model overshot: backtrack along the (feasible) step before damping harder.
            let slope: f64 = g.iter().zip(&d).map(|(p, q)| p * q).sum();
            let mut accepted = false;
            let mut alpha = 0.5;
            while slope < 0.0 && alpha >= 0.125 {
                let trial: Vec<f64> = u.iter().zip(&d).map(|(ui, di)| (ui + alpha * di).clamp(0.0, 1.0)).collect();
                evaluations += 1;
                if let Some((rn, jn)) = p.residuals_u::<N>(&trial) {
                    let fnew = half_sq(&rn);
                    if fnew < f + 1e-4 * alpha * slope {
                        u = trial;
                        r = rn;
                        jac = jn;
                        f = fnew;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            mu *= if accepted { 2.0 } else { nu };
            nu = if accepted { 2.0 } else { nu * 2.0 };
            if mu > 1e12 {
                status = "Stalled";
                break;
            }
        }
    }
    finish(u, status, iterations, evaluations)
}

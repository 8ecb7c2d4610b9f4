//! A small dense convex QP solver: the dual active-set method of Goldfarb and Idnani (1983).
//!
//! minimize ½ xᵀ H x + cᵀ x  subject to  aᵢᵀ x ≥ bᵢ,  with H symmetric positive definite.
//!
//! The method starts from the unconstrained minimum and adds violated constraints one at a
//! time, dropping those whose multipliers would turn negative, so it needs no feasible start.
//! The problems here are tiny (a dozen variables, a few dozen constraints), so each step
//! solves its KKT system afresh by LU instead of updating factorizations.

use nalgebra::{DMatrix, DVector};

/// Why a QP has no solution.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum QpError {
    /// The constraints admit no point: `constraint` could not be added to the `active` ones,
    /// which together form the conflicting set.
    Infeasible { constraint: usize, active: Vec<usize> },
    /// A KKT system was singular or the iteration limit was reached.
    Numerical,
}

/// A QP's solution with the multipliers of its active constraints.
#[derive(Debug, Clone)]
pub struct QpSolution {
    pub x: Vec<f64>,
    /// (constraint index, multiplier ≥ 0)
    pub active: Vec<(usize, f64)>,
}

/// Solve the KKT system of the equality-constrained problem on `active`:
/// [H  −A; Aᵀ 0] [z; r] = [rhs_x; rhs_c].
fn kkt(
    h: &DMatrix<f64>,
    a: &[Vec<f64>],
    active: &[usize],
    rhs_x: &[f64],
    rhs_c: &[f64],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = h.nrows();
    let k = active.len();
    let mut m = DMatrix::zeros(n + k, n + k);
    m.view_mut((0, 0), (n, n)).copy_from(h);
    for (j, &i) in active.iter().enumerate() {
        for r in 0..n {
            m[(r, n + j)] = -a[i][r];
            m[(n + j, r)] = a[i][r];
        }
    }
    let mut rhs = DVector::zeros(n + k);
    for r in 0..n {
        rhs[r] = rhs_x[r];
    }
    for j in 0..k {
        rhs[n + j] = rhs_c[j];
    }
    let sol = m.lu().solve(&rhs)?;
    if sol.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some((sol.rows(0, n).iter().copied().collect(), sol.rows(n, k).iter().copied().collect()))
}

/// Solve min ½ xᵀHx + cᵀx s.t. `a[i] · x >= b[i]`.
pub fn solve(h: &DMatrix<f64>, c: &[f64], a: &[Vec<f64>], b: &[f64]) -> Result<QpSolution, QpError> {
    solve_warm(h, c, a, b, &[])
}

/// As [`solve`], starting from a guess of the active set (e.g. the previous iteration's).
/// The guess is trimmed until its multipliers are all nonnegative, which is a valid state of
/// the dual method, so a wrong guess costs time, never correctness.
pub fn solve_warm(
    h: &DMatrix<f64>,
    c: &[f64],
    a: &[Vec<f64>],
    b: &[f64],
    warm: &[usize],
) -> Result<QpSolution, QpError> {
    let n = c.len();
    let scale: Vec<f64> = a.iter().map(|ai| ai.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300)).collect();
    let neg_c: Vec<f64> = c.iter().map(|v| -v).collect();
    let mut active: Vec<usize> = warm.iter().copied().filter(|&i| i < a.len()).take(n).collect();
    let (mut x, mut lambda) = loop {
        // H x + c = Σ λ a_i, a_iᵀ x = b_i on the active set.
        let rhs_c: Vec<f64> = active.iter().map(|&i| b[i]).collect();
        match kkt(h, a, &active, &neg_c, &rhs_c) {
            Some((x, l)) => match l.iter().enumerate().min_by(|p, q| p.1.total_cmp(q.1)) {
                Some((j, lj)) if *lj < 0.0 => {
                    active.remove(j);
                }
                _ => break (x, l),
            },
            None if !active.is_empty() => active.clear(), // dependent guess: start cold
            None => return Err(QpError::Numerical),
        }
    };
    let slack = |x: &[f64], i: usize| (a[i].iter().zip(x).map(|(p, q)| p * q).sum::<f64>() - b[i]) / scale[i];
    for _ in 0..(10 * (a.len() + n) + 50) {
        // The most violated constraint not yet active.
        let p = (0..a.len())
            .filter(|i| !active.contains(i))
            .map(|i| (i, slack(&x, i)))
            .filter(|(_, s)| *s < -1e-13)
            .min_by(|p, q| p.1.total_cmp(&q.1));
        let Some((p, _)) = p else {
            return Ok(QpSolution { x, active: active.into_iter().zip(lambda).collect() });
        };
        let mut lambda_p = 0.0;
        // Raise p's multiplier until p is active, dropping constraints on the way.
        loop {
            let zeros = vec![0.0; active.len()];
            let (z, r) = kkt(h, a, &active, &a[p], &zeros).ok_or(QpError::Numerical)?;
            let apz: f64 = a[p].iter().zip(&z).map(|(u, v)| u * v).sum();
            let znorm = z.iter().map(|v| v * v).sum::<f64>().sqrt();
            // Partial step: the first active multiplier to reach zero.
            let mut t2 = f64::INFINITY;
            let mut drop = None;
            for (j, rj) in r.iter().enumerate() {
                if *rj < -1e-14 {
                    let t = -lambda[j] / rj;
                    if t < t2 {
                        t2 = t;
                        drop = Some(j);
                    }
                }
            }
            let s_p = a[p].iter().zip(&x).map(|(u, v)| u * v).sum::<f64>() - b[p];
            let t1 = if znorm > 1e-14 * scale[p] && apz > 0.0 { -s_p / apz } else { f64::INFINITY };
            if t1.is_infinite() && t2.is_infinite() {
                return Err(QpError::Infeasible { constraint: p, active });
            }
            let t = t1.min(t2);
            for (xi, zi) in x.iter_mut().zip(&z) {
                *xi += t * zi;
            }
            for (lj, rj) in lambda.iter_mut().zip(&r) {
                *lj += t * rj;
            }
            lambda_p += t;
            if t1 <= t2 {
                active.push(p);
                lambda.push(lambda_p);
                break;
            }
            let j = drop.expect("a partial step drops a constraint");
            active.remove(j);
            lambda.remove(j);
        }
    }
    Err(QpError::Numerical)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconstrained_minimum_when_nothing_binds() {
        let h = DMatrix::identity(2, 2);
        let s = solve(&h, &[-1.0, -2.0], &[vec![1.0, 0.0]], &[-10.0]).unwrap();
        assert!((s.x[0] - 1.0).abs() < 1e-12 && (s.x[1] - 2.0).abs() < 1e-12);
        assert!(s.active.is_empty());
    }

    #[test]
    fn projection_onto_a_corner() {
        // min |x - (2, 2)|² s.t. x0 <= 1, x1 <= 1, x0 + x1 >= 0: the answer is (1, 1).
        let h = DMatrix::identity(2, 2);
        let a = vec![vec![-1.0, 0.0], vec![0.0, -1.0], vec![1.0, 1.0]];
        let s = solve(&h, &[-2.0, -2.0], &a, &[-1.0, -1.0, 0.0]).unwrap();
        assert!((s.x[0] - 1.0).abs() < 1e-12 && (s.x[1] - 1.0).abs() < 1e-12, "{:?}", s.x);
        let mut act: Vec<usize> = s.active.iter().map(|p| p.0).collect();
        act.sort();
        assert_eq!(act, vec![0, 1]);
        for (_, l) in &s.active {
            assert!((l - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn drops_a_constraint_that_stops_binding() {
        // min ½|x|² - x0 s.t. x0 + x1 >= 2, x1 <= 0.5: x = (1.5, 0.5).
        let h = DMatrix::identity(2, 2);
        let a = vec![vec![1.0, 1.0], vec![0.0, -1.0]];
        let s = solve(&h, &[-1.0, 0.0], &a, &[2.0, -0.5]).unwrap();
        assert!((s.x[0] - 1.5).abs() < 1e-12 && (s.x[1] - 0.5).abs() < 1e-12, "{:?}", s.x);
    }

    #[test]
    fn reports_infeasibility() {
        let h = DMatrix::identity(1, 1);
        let a = vec![vec![1.0], vec![-1.0]];
        assert!(matches!(solve(&h, &[0.0], &a, &[1.0, 0.0]), Err(QpError::Infeasible { .. })));
    }

    #[test]
    fn random_qps_satisfy_kkt() {
        // Deterministic pseudo-random strictly convex QPs; check feasibility and stationarity.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            let n = 5;
            let m = 8;
            let g = DMatrix::from_fn(n, n, |_, _| rnd());
            let h = &g * g.transpose() + DMatrix::identity(n, n) * 0.1;
            let c: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let a: Vec<Vec<f64>> = (0..m).map(|_| (0..n).map(|_| rnd()).collect()).collect();
            // b below a·x0 for a random x0: the feasible set is not empty.
            let x0: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let b: Vec<f64> =
                a.iter().map(|ai| ai.iter().zip(&x0).map(|(p, q)| p * q).sum::<f64>() - rnd().abs()).collect();
            let s = solve(&h, &c, &a, &b).unwrap();
            for (ai, bi) in a.iter().zip(&b) {
                assert!(ai.iter().zip(&s.x).map(|(p, q)| p * q).sum::<f64>() >= bi - 1e-9);
            }
            // H x + c = Σ λ a
            let hx = &h * DVector::from_vec(s.x.clone());
            for r in 0..n {
                let sum: f64 = s.active.iter().map(|(i, l)| l * a[*i][r]).sum();
                assert!((hx[r] + c[r] - sum).abs() < 1e-8, "stationarity");
            }
            assert!(s.active.iter().all(|(_, l)| *l >= -1e-12));
        }
    }
}

#[cfg(test)]
mod conflict_tests {
    use super::*;

    #[test]
    fn infeasibility_names_the_conflicting_constraints() {
        // x0 + x1 >= 2.5 with x0 <= 1 and x1 <= 1 (and an irrelevant x0 >= -5).
        let h = DMatrix::identity(2, 2);
        let a = vec![vec![1.0, 1.0], vec![-1.0, 0.0], vec![0.0, -1.0], vec![1.0, 0.0]];
        let b = vec![2.5, -1.0, -1.0, -5.0];
        match solve(&h, &[0.0, 0.0], &a, &b) {
            Err(QpError::Infeasible { constraint, active }) => {
                let mut all: Vec<usize> = std::iter::once(constraint).chain(active).collect();
                all.sort();
                assert_eq!(all, vec![0, 1, 2]);
            }
            other => panic!("{other:?}"),
        }
    }
}

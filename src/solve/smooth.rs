//! Solving for the smooth solid (issue 12): the smooth solid is what meets the targets.
//!
//! The smooth solid's quantities come from its mesh ([`crate::geometry::smooth::quantities`]), which has
//! no gradients, so the rough model is solved for shifted targets instead: with `S(x)` the
//! smooth quantities and `R(x)` the rough (closed-form) ones at design `x`,
//!
//! `x₀` = the rough solution for `T`; `x_{k+1}` = the rough solution for `T − (S(x_k) − R(x_k))`,
//! started at `x_k`,
//!
//! until every targeted smooth quantity is within [`SMOOTH_TOLERANCE`] of its target. The
//! shift `S − R` (what rounding changes) varies slowly with the design, so this converges
//! fast (each step's error is the shift's change between designs); the history is reported.

use std::time::Instant;

use super::{solve_lowered, Options, Problem};
use crate::geometry::smooth::quantities as physics_smooth;
use crate::geometry::smooth::{self, SmoothSolid};
use crate::model::{Quantity, Segment, Target};
use crate::physics::{self, Quantities};

/// The relative error every targeted smooth quantity must reach (a tenth of the 0.01 % the
/// issue asks for, so mesh noise has room).
pub const SMOOTH_TOLERANCE: f64 = 1e-5;

/// Re-solves at most.
pub const MAX_ITERATIONS: usize = 12;

/// The smooth solid of `seg` at design `x` for a requested `radius`, and its quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothEvaluation {
    pub solid: SmoothSolid,
    pub quantities: Quantities<f64>,
    /// The rough model's quantities at the same design.
    pub rough: Quantities<f64>,
}

/// Mesh and measure the smooth solid of `seg` at `x`.
pub fn evaluate(seg: &Segment, x: &[f64], radius: f64) -> SmoothEvaluation {
    let values = seg.prism_values(x);
    let recipe = smooth::Recipe::segment(seg, &values, seg.length_at(x), radius);
    let solid = recipe.solid(None);
    let series = recipe.carrying().series(solid.spacing);
    let m = &seg.material;
    let rough = super::evaluate(seg, x);
    let rough_series = physics::axial_stiffness(&values, m.youngs_modulus);
    let quantities =
        physics_smooth::quantities(&solid.measured, m.density, m.youngs_modulus, series, rough.k_axial, rough_series);
    SmoothEvaluation { solid, quantities, rough }
}

/// The largest relative error of the targeted quantities in `q` (infinite when one is not a
/// number).
pub fn worst_error(targets: &[Target], q: &Quantities<f64>) -> f64 {
    targets
        .iter()
        .map(|t| match q.get(t.quantity) {
            Some(v) => (v - t.value).abs() / t.value.abs().max(f64::MIN_POSITIVE),
            None => f64::INFINITY,
        })
        .fold(0.0, f64::max)
}

/// A smooth solve: the design, its smooth solid and the error after each iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothSolution {
    pub x: Vec<f64>,
    pub evaluation: SmoothEvaluation,
    /// The worst relative error of the smooth solid, before the first correction and after
    /// each one.
    pub history: Vec<f64>,
    pub converged: bool,
}

/// Solve `problem` (lowered for `targets`) so that the smooth solid of radius `radius`
/// meets the targets, starting from the rough solution `x0`.
pub fn solve(problem: &Problem, targets: &[Target], x0: &[f64], options: &Options, radius: f64) -> SmoothSolution {
    let seg = problem.segment;
    let mut x = x0.to_vec();
    let mut evaluation = evaluate(seg, &x, radius);
    let mut history = vec![worst_error(targets, &evaluation.quantities)];
    let warm = Options { starts: 1, ..*options };
    let mut best = (history[0], x.clone(), evaluation.clone());
    while best.0 > SMOOTH_TOLERANCE && history.len() <= MAX_ITERATIONS {
        let shifted: Vec<Target> = targets
            .iter()
            .map(|t| {
                let shift = match (evaluation.quantities.get(t.quantity), evaluation.rough.get(t.quantity)) {
                    (Some(s), Some(r)) => s - r,
                    _ => 0.0,
                };
                Target { value: t.value - shift, ..t.clone() }
            })
            .collect();
        let p = problem.retarget(shifted);
        let Ok(solution) = solve_lowered(&p, &x, Instant::now(), &warm, &mut |_, _| {}) else {
            break;
        };
        x = solution.x;
        evaluation = evaluate(seg, &x, radius);
        let error = worst_error(targets, &evaluation.quantities);
        history.push(error);
        if error < best.0 {
            best = (error, x.clone(), evaluation.clone());
        }
    }
    let (error, x, evaluation) = best;
    SmoothSolution {
        x,
        evaluation: decimated(evaluation, seg.material.density),
        history,
        converged: error <= SMOOTH_TOLERANCE,
    }
}

/// The evaluation with its mesh decimated (the mesh the files carry), its mass properties
/// measured on that mesh (equal to the full mesh's up to rounding).
fn decimated(e: SmoothEvaluation, density: f64) -> SmoothEvaluation {
    let solid = e.solid.decimated();
    let m = &solid.measured;
    let quantities = Quantities {
        mass: m.mass * density,
        com: m.com,
        inertia: m.inertia.map(|row| row.map(|v| v * density)),
        ..e.quantities
    };
    SmoothEvaluation { solid, quantities, ..e }
}

/// The quantities a smooth solve reports side by side.
pub const REPORTED: [Quantity; 6] =
    [Quantity::Mass, Quantity::ComY, Quantity::KAxial, Quantity::Ixx, Quantity::Iyy, Quantity::Izz];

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

/// Mesh and measure the smooth solid of `seg` at `x`, on a grid `coarsening` times the
/// default spacing (1 for the mesh the files carry).
pub fn evaluate(seg: &Segment, x: &[f64], radius: f64, coarsening: f64) -> SmoothEvaluation {
    let values = seg.prism_values(x);
    let recipe = smooth::Recipe::segment(seg, &values, seg.length_at(x), radius);
    let h = (coarsening != 1.0).then(|| coarsening * recipe.default_spacing());
    let solid = recipe.solid(h);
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

/// A smooth solve: the design, its smooth solid and the errors on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothSolution {
    pub x: Vec<f64>,
    pub evaluation: SmoothEvaluation,
    /// The worst relative error of the smooth solid on the default grid (the mesh the files
    /// carry), at each design measured there: the coarse grid's first solution and after
    /// each round of coarse re-solves.
    pub history: Vec<f64>,
    /// The worst relative error on the coarse grid ([`COARSENING`] times the spacing), the
    /// default grid's difference added, after each re-solve measured there.
    pub coarse: Vec<f64>,
    /// Re-solves of the rough model, in all.
    pub resolves: usize,
    pub converged: bool,
}

/// How much coarser than the default the grid of most re-solves is (a quarter of the
/// surface cells). The shift `S − R` measured there differs from the default grid's by the
/// chords' error (~1e-3 of `S − R`, second order in the spacing), which hardly changes with
/// the design: measured on the default grid once, it is added to the coarse grid's shift, so
/// that the coarse re-solves converge to the default grid's solution and one or two meshes
/// on the default grid confirm it (docs/smoothing.md).
pub const COARSENING: f64 = 2.0;

/// The first round's goal on the coarse grid: about the difference between the grids' shifts
/// (measured ~1e-3 of the targets, flexible_hitch and caterpillar at 1.5 mm), below which the
/// coarse grid's error says nothing about the mesh's.
pub const FIRST_ROUND_GOAL: f64 = 1e-3;

/// Rounds of coarse re-solves, each ended by a measurement on the default grid, at most.
pub const MAX_ROUNDS: usize = 4;

/// The worst relative error of the targeted quantities in `q`, each with its `bias` (in the
/// order of `targets`) added.
fn worst_biased(targets: &[Target], q: &Quantities<f64>, bias: &[f64]) -> f64 {
    targets
        .iter()
        .zip(bias)
        .map(|(t, b)| match q.get(t.quantity) {
            Some(v) => (v + b - t.value).abs() / t.value.abs().max(f64::MIN_POSITIVE),
            None => f64::INFINITY,
        })
        .fold(0.0, f64::max)
}

/// Solve `problem` (lowered for `targets`) so that the smooth solid of radius `radius`
/// meets the targets, starting from the rough solution `x0`. Rounds of re-solves measured
/// on the coarse grid (each for `T − (S_c(x) + b − R(x))`, `b` the default grid's difference
/// `S − S_c` at the round's start, 0 in the first) until they meet the targets there or stop
/// improving, each round ended by meshing its design on the default grid; done when that
/// mesh meets the targets.
pub fn solve(problem: &Problem, targets: &[Target], x0: &[f64], options: &Options, radius: f64) -> SmoothSolution {
    let seg = problem.segment;
    let warm = Options { starts: 1, ..*options };
    let mut resolves = 0;
    // One re-solve from `x` for the targets shifted by what smoothing changes at `x`.
    let mut step = |x: &[f64], e: &SmoothEvaluation, bias: &[f64]| {
        let shifted: Vec<Target> = targets
            .iter()
            .zip(bias)
            .map(|(t, b)| {
                let shift = match (e.quantities.get(t.quantity), e.rough.get(t.quantity)) {
                    (Some(s), Some(r)) => s + b - r,
                    _ => 0.0,
                };
                Target { value: t.value - shift, ..t.clone() }
            })
            .collect();
        resolves += 1;
        solve_lowered(&problem.retarget(shifted), x, Instant::now(), &warm, &mut |_, _| {}).ok().map(|s| s.x)
    };
    let (mut history, mut coarse) = (Vec::new(), Vec::new());
    let mut bias = vec![0.0; targets.len()];
    let mut x = x0.to_vec();
    let mut at = evaluate(seg, &x, radius, COARSENING);
    let mut best: Option<(f64, Vec<f64>, SmoothEvaluation)> = None;
    for _ in 0..MAX_ROUNDS {
        // Coarse re-solves from `x` (measured there as `at`) while they improve.
        let mut round = (worst_biased(targets, &at.quantities, &bias), x.clone(), at.clone());
        coarse.push(round.0);
        // The first round's goal is about the grids' difference, which it cannot see; the
        // later rounds' a tenth of the tolerance, so the mesh's grid meets it at once.
        let goal = if history.is_empty() { FIRST_ROUND_GOAL } else { 0.1 * SMOOTH_TOLERANCE };
        for _ in 0..MAX_ITERATIONS {
            if round.0 <= goal {
                break;
            }
            let Some(next) = step(&round.1, &round.2, &bias) else { break };
            let e = evaluate(seg, &next, radius, COARSENING);
            let error = worst_biased(targets, &e.quantities, &bias);
            coarse.push(error);
            if error >= round.0 {
                break;
            }
            round = (error, next, e);
        }
        // The round's design on the default grid.
        (x, at) = (round.1, round.2);
        let fine = evaluate(seg, &x, radius, 1.0);
        let error = worst_error(targets, &fine.quantities);
        history.push(error);
        bias = targets
            .iter()
            .map(|t| match (fine.quantities.get(t.quantity), at.quantities.get(t.quantity)) {
                (Some(f), Some(c)) => f - c,
                _ => 0.0,
            })
            .collect();
        if !matches!(&best, Some(b) if b.0 <= error) {
            best = Some((error, x.clone(), fine));
        }
        if error <= SMOOTH_TOLERANCE {
            break;
        }
    }
    let (error, x, evaluation) = best.expect("at least one round");
    SmoothSolution {
        x,
        evaluation: decimated(evaluation, seg.material.density),
        history,
        coarse,
        resolves,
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

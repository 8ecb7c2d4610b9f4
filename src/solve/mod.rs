//! Solve: match a segment's dynamical targets.
//!
//! The segment is lowered to a [`Problem`] (unit-box variables, linear equalities eliminated,
//! scaled inequalities, a weighted least-squares objective over the targets), then solved by
//! SLSQP (the `slsqp` crate, a Rust translation of NLopt's SLSQP) with exact gradients from
//! dual numbers, from deterministic multiple starts: the spec's start point first, then a
//! seeded Latin hypercube. The best feasible result wins.
//!
//! Why SLSQP and not argmin: argmin has no constrained solver (its issue #137). SLSQP is what
//! the paper's fmincon and the Python reference (scipy) use for this problem; with exact
//! gradients it converges in tens of iterations (figures in docs/performance.md).

pub mod advice;
pub mod design;
mod gauss_newton;
pub mod joint;
mod problem;
pub(crate) mod qp;
pub mod robust;
pub mod smooth;
pub mod tolerance;

use std::time::Instant;

use serde::{Deserialize, Serialize};

pub use problem::{affine, LowerError, Problem, Row, PENALTY};

use crate::model::{Segment, Target, Tolerance};
use crate::physics::{self, BendAxis, Quantities};

/// The most free variables a segment may have (the size of the dual numbers).
pub const MAX_VARIABLES: usize = 64;

/// A constraint counts as met when violated by at most this, in its scaled unit (mm for
/// lengths): 1e-6 mm = 1e-9 m.
pub const FEASIBILITY_TOL: f64 = 1e-6;

/// A constraint counts as active when its slack is below this, in its scaled unit.
pub const ACTIVE_TOL: f64 = 1e-5;

/// Settings of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Number of starts (the spec's start point, then Latin-hypercube points).
    pub starts: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Objective evaluations allowed per start (SLSQP).
    pub max_evals: usize,
    pub method: Method,
    /// After the targets are met, the robust phase ([`robust`]): the design least sensitive to
    /// the printer's tolerance among those that meet them (off by default; `--robust`). Off
    /// because on the bundled specs it trades spreads rather than lowering them all, and it
    /// moves constrained features onto their limits (docs/language.md).
    #[serde(default)]
    pub robust: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options { starts: 16, seed: 0, max_evals: 2000, method: Method::GaussNewton, robust: false }
    }
}

/// How one start ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartResult {
    pub u: Vec<f64>,
    pub objective: f64,
    pub violation: f64,
    pub evaluations: usize,
    pub status: String,
    /// When the constraints admit no design: a set of them that cannot hold together.
    pub conflict: Vec<Conflict>,
}

/// A member of a conflicting set of constraints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Conflict {
    /// Index into [`Problem::rows`].
    Row(usize),
    /// A free variable's bound.
    Bound { var: usize, upper: bool },
}

/// The outcome of solving one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// The model variables at the best design (SI).
    pub x: Vec<f64>,
    /// The optimizer that ran.
    pub method: Method,
    pub objective: f64,
    /// Largest constraint violation, scaled (mm for lengths).
    pub violation: f64,
    pub feasible: bool,
    pub starts: usize,
    /// SLSQP iterations (evaluations of the objective with its gradient) over all starts.
    pub iterations: usize,
    /// Evaluations of objective or constraint values over all starts.
    pub evaluations: usize,
    pub seconds: f64,
    pub status: String,
    /// Starts that ended feasible.
    pub feasible_starts: usize,
    /// When no design satisfies the constraints: a conflicting set (constraint names and
    /// variable bounds, in words).
    pub conflict: Vec<String>,
}

/// Why a segment could not be solved at all.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    Lower(LowerError),
    /// No variable is free: nothing to optimize (the design is evaluated as it is).
    NothingFree,
}

/// A deterministic SplitMix64 stream.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `count` Latin-hypercube points in `[0, 1]^dim`: each coordinate has one point in each of
/// `count` equal strata.
pub fn latin_hypercube(count: usize, dim: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng(seed ^ 0x05EE_D50F_7B07);
    let mut points = vec![vec![0.0; dim]; count];
    for d in 0..dim {
        let mut strata: Vec<usize> = (0..count).collect();
        for i in (1..count).rev() {
            let j = (rng.next() % (i as u64 + 1)) as usize;
            strata.swap(i, j);
        }
        for (p, s) in points.iter_mut().zip(strata) {
            p[d] = (s as f64 + rng.unit()) / count as f64;
        }
    }
    points
}

/// Run SLSQP once from `u0`.
fn run_start<const N: usize>(p: &Problem, u0: &[f64], max_evals: usize) -> (StartResult, usize, usize) {
    let m = p.dim();
    let bounds = vec![(0.0, 1.0); m];
    let iterations = std::cell::Cell::new(0usize);
    let evaluations = std::cell::Cell::new(0usize);
    let objective = |u: &[f64], g: Option<&mut [f64]>, _: &mut ()| {
        if g.is_some() {
            iterations.set(iterations.get() + 1);
        }
        evaluations.set(evaluations.get() + 1);
        p.objective_u::<N>(u, g)
    };
    type RowFn<'r> = dyn Fn(&[f64], Option<&mut [f64]>, &mut ()) -> f64 + 'r;
    let rows: Vec<Box<RowFn>> = p
        .rows
        .iter()
        .enumerate()
        .map(|(i, _)| Box::new(move |u: &[f64], g: Option<&mut [f64]>, _: &mut ()| p.row_u::<N>(i, u, g)) as Box<RowFn>)
        .collect();
    let cons: Vec<&RowFn> = rows.iter().map(|b| b.as_ref()).collect();
    let tols = slsqp::StopTols { ftol_rel: 1e-14, ftol_abs: 1e-22, xtol_rel: 1e-13, ..Default::default() };
    let (status, u, _) = match slsqp::minimize(objective, u0, &bounds, &cons, (), max_evals, Some(tols)) {
        Ok((s, u, f)) => (format!("{s:?}"), u, f),
        Err((s, u, f)) => (format!("{s:?}"), u, f),
    };
    let u: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let x = p.x_of_u(&u);
    let objective = p.objective(&x).unwrap_or(PENALTY);
    let violation = p.violation(&x);
    (
        StartResult { u, objective, violation, evaluations: evaluations.get(), status, conflict: Vec::new() },
        iterations.get(),
        evaluations.get(),
    )
}

fn run_start_sized(p: &Problem, u0: &[f64], options: &Options) -> (StartResult, usize, usize) {
    let gn = options.method == Method::GaussNewton;
    macro_rules! sized {
        ($n:literal) => {{
            let first = if gn { gauss_newton::run_start::<$n>(p, u0, 200) } else { None };
            first.unwrap_or_else(|| run_start::<$n>(p, u0, options.max_evals))
        }};
    }
    match p.n {
        0..=8 => sized!(8),
        9..=16 => sized!(16),
        17..=32 => sized!(32),
        _ => sized!(64),
    }
}

/// The optimizer for each start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Gauss–Newton SQP with a Goldfarb–Idnani QP (linear constraints; falls back to SLSQP
    /// when a constraint is nonlinear).
    GaussNewton,
    /// SLSQP (the `slsqp` crate, NLopt's algorithm) with exact gradients.
    Slsqp,
}

impl Method {
    pub fn describe(self) -> &'static str {
        match self {
            Method::GaussNewton => "Gauss-Newton SQP (Levenberg-Marquardt steps, Goldfarb-Idnani QP) with dual-number Jacobians, Latin-hypercube multistart",
            Method::Slsqp => "SLSQP (slsqp crate, NLopt translation) with dual-number gradients, Latin-hypercube multistart",
        }
    }
}

/// Solve `segment` for `targets`, reporting progress `(done, total)` after each start.
pub fn solve(
    segment: &Segment,
    targets: &[Target],
    options: &Options,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Solution, SolveError> {
    let clock = Instant::now();
    let p = Problem::new(segment, targets.to_vec()).map_err(SolveError::Lower)?;
    solve_lowered(&p, &segment.start(), clock, options, progress)
}

/// The outcome of solving a body jointly.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySolution {
    /// Over the joint vector: every distinct segment's variables side by side.
    pub solution: Solution,
    /// Each distinct segment's design, its slice of the joint vector.
    pub designs: Vec<Vec<f64>>,
    /// What limits the objective most at the solution: active constraints and bounds with
    /// their multipliers, largest first.
    pub limits: Vec<String>,
}

/// Solve a body's distinct `segments` jointly: each with its own `targets`, the body (its
/// `copies`: distinct segment and centre x) with `body_targets`. Returns the solution over the
/// joint vector, each segment's slice of it, and what limits it.
pub fn solve_body(
    name: &str,
    segments: &[&Segment],
    targets: &[Vec<Target>],
    copies: &[(usize, f64)],
    body_targets: &[Target],
    options: &Options,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<BodySolution, SolveError> {
    let clock = Instant::now();
    let (side_by_side, offsets) = joint::side_by_side(name, segments);
    let mut all = Vec::new();
    let mut scopes = Vec::new();
    for (i, t) in targets.iter().enumerate() {
        all.extend(t.iter().cloned());
        scopes.extend(t.iter().map(|_| joint::Scope::Segment(i)));
    }
    all.extend(body_targets.iter().cloned());
    scopes.extend(body_targets.iter().map(|_| joint::Scope::Body));
    let mut p = Problem::new(&side_by_side, all).map_err(SolveError::Lower)?;
    let joint = joint::Joint {
        segments: segments.iter().zip(&offsets).map(|(s, &at)| ((*s).clone(), at)).collect(),
        copies: copies.to_vec(),
        scopes,
    };
    let start = joint.start();
    p.joint = Some(joint);
    let solution = solve_lowered(&p, &start, clock, options, progress)?;
    let joint = p.joint.as_ref().expect("set above");
    let slices = (0..segments.len()).map(|i| joint.slice(i, &solution.x).to_vec()).collect();
    let mut limits: Vec<(String, f64)> = multipliers(&p, &solution.x)
        .into_iter()
        .filter(|(_, l)| *l > 1e-12)
        .map(|(row, l)| {
            let name = match row {
                ActiveRow::Row(i) => match &p.rows[i] {
                    Row::Model { index, .. } => format!("constraint `{}`", side_by_side.constraints[*index].name),
                    Row::Bound { var, sign, .. } => format!(
                        "{} at its {} bound",
                        side_by_side.variables[*var].name,
                        if *sign > 0.0 { "lower" } else { "upper" }
                    ),
                },
                ActiveRow::Bound { var, upper } => {
                    format!(
                        "{} at its {} bound",
                        side_by_side.variables[var].name,
                        if upper { "upper" } else { "lower" }
                    )
                }
            };
            (name, l)
        })
        .collect();
    limits.sort_by(|a, b| b.1.total_cmp(&a.1));
    let limits =
        limits.iter().take(4).map(|(n, l)| format!("{n} (multiplier {})", crate::numbers::exponent(*l, 3))).collect();
    Ok(BodySolution { solution, designs: slices, limits })
}

/// Multistart and polish of an already lowered problem (its segment and targets are `p`'s)
/// from the model point `start`; `clock` started before the lowering, so
/// [`Solution::seconds`] counts it.
pub fn solve_lowered(
    p: &Problem,
    start: &[f64],
    clock: Instant,
    options: &Options,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Solution, SolveError> {
    let segment = p.segment;
    if p.dim() == 0 {
        return Err(SolveError::NothingFree);
    }
    let starts = options.starts.max(1);
    let mut points = vec![p.u_of_x(start)];
    points.extend(latin_hypercube(starts - 1, p.dim(), options.seed));
    let mut best: Option<StartResult> = None;
    let (mut iterations, mut evaluations, mut feasible_starts) = (0, 0, 0);
    for (i, u0) in points.iter().enumerate() {
        let (r, it, ev) = run_start_sized(p, u0, options);
        iterations += it;
        evaluations += ev;
        let feasible = r.violation <= FEASIBILITY_TOL;
        feasible_starts += usize::from(feasible);
        let better = match &best {
            None => true,
            Some(b) => {
                let b_feasible = b.violation <= FEASIBILITY_TOL;
                match (feasible, b_feasible) {
                    (true, false) => true,
                    (false, true) => false,
                    (true, true) => r.objective < b.objective,
                    (false, false) => r.violation < b.violation,
                }
            }
        };
        if better {
            best = Some(r);
        }
        progress(i + 1, points.len());
    }
    let best = best.expect("at least one start");
    // Polish the winner from where it stopped.
    let (polished, it, ev) = run_start_sized(p, &best.u, options);
    iterations += it;
    evaluations += ev;
    let keep_polished = (polished.violation <= FEASIBILITY_TOL || best.violation > FEASIBILITY_TOL)
        && polished.objective <= best.objective
        && polished.violation <= best.violation.max(FEASIBILITY_TOL);
    let best = if keep_polished { polished } else { best };
    let x = p.x_of_u(&best.u);
    let conflict = best
        .conflict
        .iter()
        .map(|c| match *c {
            Conflict::Row(i) => match &p.rows[i] {
                Row::Model { index, .. } => format!("`{}`", segment.constraints[*index].name),
                Row::Bound { var, sign, .. } => {
                    let v = &segment.variables[*var];
                    format!("{} {} its bound", v.name, if *sign > 0.0 { ">=" } else { "<=" })
                }
            },
            Conflict::Bound { var, upper } => {
                let v = &segment.variables[var];
                let (rel, b) = if upper { ("<=", v.max) } else { (">=", v.min) };
                format!(
                    "{} {rel} {} (its {} bound)",
                    v.name,
                    crate::numbers::bound_value(b, v.dim),
                    if upper { "upper" } else { "lower" }
                )
            }
        })
        .collect();
    let method = if options.method == Method::GaussNewton && p.linear_rows().is_some() {
        Method::GaussNewton
    } else {
        Method::Slsqp
    };
    Ok(Solution {
        method,
        feasible: best.violation <= FEASIBILITY_TOL,
        objective: best.objective,
        violation: best.violation,
        x,
        starts: points.len(),
        iterations,
        evaluations,
        seconds: clock.elapsed().as_secs_f64(),
        status: best.status,
        feasible_starts,
        conflict,
    })
}

/// The relative error of each target at a design, and whether it is within its tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetCheck {
    pub achieved: Option<f64>,
    pub rel_error: Option<f64>,
    pub met: bool,
}

/// Compare the quantities of a design with its targets.
pub fn check_target(t: &Target, q: &Quantities<f64>) -> TargetCheck {
    let Some(v) = q.get(t.quantity) else {
        return TargetCheck { achieved: None, rel_error: None, met: false };
    };
    let rel = if t.value != 0.0 { Some(((v - t.value) / t.value).abs()) } else { None };
    let met = match t.tolerance {
        Tolerance::Relative(r) => rel.is_some_and(|e| e <= r * (1.0 + 1e-9)),
        Tolerance::Absolute(a) => (v - t.value).abs() <= a * (1.0 + 1e-9),
    };
    TargetCheck { achieved: Some(v), rel_error: rel, met }
}

/// Lagrange multipliers of the active rows at `x` (KKT: ∇f = Σ λ_i ∇g_i, λ_i ≥ 0), by least
/// squares over the active set in the unit box; active variable bounds are included as rows
/// named by their variable. Returns (row label, multiplier) for active rows.
pub fn multipliers(p: &Problem, x: &[f64]) -> Vec<(ActiveRow, f64)> {
    let u = p.u_of_x(x);
    let m = p.dim();
    let mut grad_f = vec![0.0; m];
    match p.n {
        0..=8 => p.objective_u::<8>(&u, Some(&mut grad_f)),
        9..=16 => p.objective_u::<16>(&u, Some(&mut grad_f)),
        17..=32 => p.objective_u::<32>(&u, Some(&mut grad_f)),
        _ => p.objective_u::<64>(&u, Some(&mut grad_f)),
    };
    let mut labels = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    for (i, r) in p.rows.iter().enumerate() {
        if p.row(r, x).abs() <= ACTIVE_TOL {
            let mut g = vec![0.0; m];
            match p.n {
                0..=8 => p.row_u::<8>(i, &u, Some(&mut g)),
                9..=16 => p.row_u::<16>(i, &u, Some(&mut g)),
                17..=32 => p.row_u::<32>(i, &u, Some(&mut g)),
                _ => p.row_u::<64>(i, &u, Some(&mut g)),
            };
            // row_u returns −∇g; the KKT column is ∇g.
            columns.push(g.iter().map(|v| -v).collect());
            labels.push(ActiveRow::Row(i));
        }
    }
    for (j, &uj) in u.iter().enumerate() {
        let at = if uj <= 1e-9 {
            Some(1.0)
        } else if uj >= 1.0 - 1e-9 {
            Some(-1.0)
        } else {
            None
        };
        if let Some(s) = at {
            let mut g = vec![0.0; m];
            g[j] = s;
            columns.push(g);
            labels.push(ActiveRow::Bound { var: p.reduced[j], upper: s < 0.0 });
        }
    }
    if columns.is_empty() {
        return Vec::new();
    }
    let a = nalgebra::DMatrix::from_fn(m, columns.len(), |i, j| columns[j][i]);
    let b = nalgebra::DVector::from_vec(grad_f);
    let lambda = match a.clone().svd(true, true).solve(&b, 1e-12) {
        Ok(l) => l,
        Err(_) => return Vec::new(),
    };
    labels.into_iter().zip(lambda.iter().map(|l| l.max(0.0))).collect()
}

/// An active constraint row or variable bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActiveRow {
    /// Index into [`Problem::rows`].
    Row(usize),
    Bound {
        var: usize,
        upper: bool,
    },
}

/// Evaluate every closed-form quantity at model point `x`, the stiffnesses (`k_axial`,
/// `k_bend_y`, `k_bend_z`) by the segment's stiffness model.
pub fn evaluate(segment: &Segment, x: &[f64]) -> Quantities<f64> {
    let prisms = segment.prism_values(x);
    let m = &segment.material;
    let mut q = physics::quantities(&prisms, m.density, m.youngs_modulus);
    let model = segment.stiffness_model;
    q.k_axial = physics::axial_stiffness_model(&prisms, m.youngs_modulus, m.poisson, model);
    q.k_bend_y = physics::bending_stiffness_model(&prisms, m.youngs_modulus, m.poisson, BendAxis::Y, model);
    q.k_bend_z = physics::bending_stiffness_model(&prisms, m.youngs_modulus, m.poisson, BendAxis::Z, model);
    q
}

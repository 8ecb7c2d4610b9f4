//! A solved design as plain data: what the solve stage hands to geometry, FEA and emit.
//!
//! [`SolvedSegment`] is one segment at its design point: the free variables, the prisms they
//! give, the closed-form quantities, every constraint's status with the KKT multipliers of the
//! active ones, every variable's bound status, how the solver ended ([`Outcome`], an error
//! kept as a value until emit renders it) and, when it misses its targets, the advice on what
//! limits it ([`super::advice`]). Nothing here is text: the report, the table and the
//! notes are rendered from these values by [`crate::emit`].

use super::advice::{Hold, Limit};
use super::{multipliers, ActiveRow, LowerError, Problem, Row, Solution, ACTIVE_TOL, FEASIBILITY_TOL};
use crate::model::{Dim, PrismValues, Relation, Segment, Target};
use crate::physics::Quantities;

/// How the solve of a segment ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The optimizer ran; its statistics and best design.
    Solved(Solution),
    /// Not solved: nothing is free, there are no targets, or `softbot eval` asked for the
    /// start point.
    Evaluated,
    /// The segment's constraints cannot be lowered to a problem: the design is the start point.
    Unsolvable(LowerError),
    /// The body's joint solve could not be lowered although the segment alone can: the
    /// design is the start point and counts as not met.
    JointUnsolvable,
}

impl Outcome {
    pub fn solution(&self) -> Option<&Solution> {
        match self {
            Outcome::Solved(s) => Some(s),
            _ => None,
        }
    }
}

/// A constraint at the design: its two sides (SI), whether it is active, how far it is
/// violated (0 when met to the feasibility tolerance) and the multiplier when active.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintStatus {
    pub value: f64,
    pub bound: f64,
    pub active: bool,
    pub violation: f64,
    pub multiplier: Option<f64>,
}

/// Which bound a variable sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Lower,
    Upper,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Lower => "lower",
            Side::Upper => "upper",
        }
    }
}

/// A free variable at the design: the bound it sits at, with its multiplier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundStatus {
    pub at: Option<Side>,
    pub multiplier: Option<f64>,
}

/// One segment at its design point.
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedSegment {
    /// The targets it was solved for (`--target` overrides applied).
    pub targets: Vec<Target>,
    /// The free variables (SI), in the model's order.
    pub x: Vec<f64>,
    /// Every prism at `x`, mirror copies included.
    pub prisms: Vec<PrismValues<f64>>,
    /// The closed forms at `x` (k_axial by the segment's stiffness model).
    pub quantities: Quantities<f64>,
    /// One per constraint of the segment, in its order.
    pub constraints: Vec<ConstraintStatus>,
    /// One per variable.
    pub bounds: Vec<BoundStatus>,
    /// Every constraint met (to 1e-9 m for lengths) and every variable within its bounds.
    pub feasible: bool,
    pub outcome: Outcome,
    /// Each target quantity's spread under the printer's tolerance, before and after the
    /// robust phase (`None` for a design that was not solved on its own).
    pub tolerance_sensitivity: Option<super::tolerance::SensitivityReport>,
    /// The smooth solid's design and quantities (`compile --smooth`, [`super::smooth`]).
    pub smooth: Option<super::smooth::SmoothSolution>,
    /// What limits a solved, feasible design that misses its targets, and how far to move
    /// each limit ([`super::advice`]); `None` otherwise.
    pub advice: Option<super::advice::Advice>,
    /// The SMA anchors at the design: where each is, its hole, what the holes change
    /// ([`crate::geometry::anchors::at_design`]); `None` when the segment has none.
    pub anchors: Option<crate::geometry::anchors::AtDesign>,
    /// The closed forms' assumptions the prisms at `x` break (overlaps, voids outside their
    /// parents), in [`crate::physics::check_assumptions`]'s order.
    pub assumptions: Vec<crate::physics::Violation>,
    /// Where the design leaves the stiffness closed forms' validity
    /// ([`crate::physics::validity::check`]).
    pub validity: Vec<crate::physics::validity::Outside>,
}

impl SolvedSegment {
    /// The design of `seg` at `x` for `targets`, its problem lowered afresh.
    pub fn lowering(seg: &Segment, targets: &[Target], x: &[f64], outcome: Outcome) -> SolvedSegment {
        let problem = Problem::new(seg, targets.to_vec()).ok();
        SolvedSegment::new(seg, targets, x, outcome, problem.as_ref())
    }

    /// The design of `seg` at `x`, with its problem already lowered for `targets` (`None`: its
    /// constraints cannot be lowered).
    pub fn new(
        seg: &Segment,
        targets: &[Target],
        x: &[f64],
        outcome: Outcome,
        problem: Option<&Problem>,
    ) -> SolvedSegment {
        let multipliers = match (problem, outcome.solution()) {
            (Some(p), Some(_)) if !targets.is_empty() => multipliers(p, x),
            _ => Vec::new(),
        };
        let row_multiplier = |ci: usize| -> Option<f64> {
            let p = problem?;
            multipliers
                .iter()
                .filter_map(|(a, l)| match a {
                    ActiveRow::Row(r) => match &p.rows[*r] {
                        Row::Model { index, .. } if *index == ci => Some(*l),
                        _ => None,
                    },
                    ActiveRow::Bound { .. } => None,
                })
                .reduce(f64::max)
        };
        let constraints: Vec<ConstraintStatus> = seg
            .constraints
            .iter()
            .enumerate()
            .map(|(ci, c)| {
                let (value, bound) = (c.lhs.eval(x), c.rhs.eval(x));
                let slack = value - bound;
                let scale = if c.dim == Dim::LENGTH { 1e-3 } else { 1.0 };
                let violation = match c.relation {
                    Relation::Ge => (-slack).max(0.0),
                    Relation::Eq => slack.abs(),
                };
                let active = c.relation == Relation::Eq || slack.abs() / scale <= ACTIVE_TOL;
                ConstraintStatus {
                    value,
                    bound,
                    active,
                    violation: if violation / scale <= FEASIBILITY_TOL * 1e-3 { 0.0 } else { violation },
                    multiplier: if active { row_multiplier(ci) } else { None },
                }
            })
            .collect();
        let feasible = constraints.iter().all(|c| c.violation * 1e3 <= FEASIBILITY_TOL)
            && seg.variables.iter().zip(x).all(|(v, xi)| *xi >= v.min - 1e-12 && *xi <= v.max + 1e-12);
        let bounds: Vec<BoundStatus> = seg
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let span = v.max - v.min;
                let at = if x[i] <= v.min + 1e-9 * span {
                    Some(Side::Lower)
                } else if x[i] >= v.max - 1e-9 * span {
                    Some(Side::Upper)
                } else {
                    None
                };
                let multiplier = multipliers
                    .iter()
                    .filter_map(|(a, l)| match a {
                        ActiveRow::Bound { var, .. } if *var == i => Some(*l),
                        _ => None,
                    })
                    .reduce(f64::max);
                BoundStatus { at, multiplier }
            })
            .collect();
        let quantities = super::evaluate(seg, x);
        let met = targets.iter().all(|t| super::check_target(t, &quantities).met);
        let advice = (outcome.solution().is_some() && feasible && !met)
            .then(|| super::advice::advise(seg, targets, x, limits(&constraints, &bounds)));
        let prisms = seg.prism_values(x);
        let parents: Vec<Option<usize>> = seg.prisms.iter().map(|p| p.parent).collect();
        SolvedSegment {
            targets: targets.to_vec(),
            x: x.to_vec(),
            anchors: crate::geometry::anchors::at_design(seg, &prisms),
            assumptions: crate::physics::check_assumptions(&prisms, &parents),
            validity: crate::physics::validity::check(&prisms)
                .into_iter()
                // The series model has no junction term to overstate.
                .filter(|v| {
                    seg.stiffness_model == crate::model::StiffnessModel::SeriesJunction
                        || !matches!(v.kind, crate::physics::validity::OutsideKind::HeldEnd { .. })
                })
                .collect(),
            prisms,
            quantities,
            constraints,
            bounds,
            feasible,
            outcome,
            tolerance_sensitivity: None,
            smooth: None,
            advice,
        }
    }

    /// The optimizer's result, when it ran.
    pub fn solution(&self) -> Option<&Solution> {
        self.outcome.solution()
    }

    /// The solve's wall-clock seconds, when it ran.
    pub fn seconds(&self) -> Option<f64> {
        self.solution().map(|s| s.seconds)
    }
}

/// The limits of a design for its advice: its active constraints, then its variables at a
/// bound, each with its multiplier (0 when it has none).
fn limits(constraints: &[ConstraintStatus], bounds: &[BoundStatus]) -> Vec<Limit> {
    let mut limits: Vec<Limit> = constraints
        .iter()
        .enumerate()
        .filter(|(_, c)| c.active)
        .map(|(index, c)| Limit { hold: Hold::Constraint { index }, multiplier: c.multiplier.unwrap_or(0.0) })
        .collect();
    limits.extend(bounds.iter().enumerate().filter_map(|(var, b)| {
        b.at.map(|side| Limit {
            hold: Hold::Bound { var, upper: side == Side::Upper },
            multiplier: b.multiplier.unwrap_or(0.0),
        })
    }));
    limits
}

/// How the joint solve of a body with body targets ended.
#[derive(Debug, Clone, PartialEq)]
pub enum JointSolve {
    /// Solved; `limits` names what limits the body's targets most (empty when nothing does).
    Solved { limits: Vec<String> },
    /// The body's segments have too many free variables together.
    TooManyVariables(usize),
    /// Nothing to solve, or the joint problem could not be lowered.
    Unsolved,
}

/// The solve stage's output for a whole spec: every segment's design, in the model's order,
/// and each body's joint solve (`None`: the body has no body targets).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SolvedDesign {
    pub segments: Vec<SolvedSegment>,
    pub joints: Vec<Option<JointSolve>>,
    /// Each body's smooth solid (its decimated mesh) at its segments' smooth designs, `None`
    /// for a body none of whose segments is smooth (empty before the smooth stage).
    pub smooth_bodies: Vec<Option<crate::geometry::smooth::SmoothSolid>>,
}

impl SolvedDesign {
    /// The free variables of each segment at the design, in the model's order.
    pub fn designs(&self) -> Vec<Vec<f64>> {
        self.segments.iter().map(|s| s.x.clone()).collect()
    }

    /// The solves' wall-clock seconds, per segment.
    pub fn seconds(&self) -> Vec<Option<f64>> {
        self.segments.iter().map(SolvedSegment::seconds).collect()
    }
}

//! The solve arrow of the pipeline ([`crate::pipeline`]): a checked model and its `--target`
//! overrides → every segment's [`SolvedDesign`] (plain data), then the
//! [`Report`](crate::emit::report::Report) rendered from it by emit. The CLI only parses
//! flags, prints and writes.

use crate::diagnostic::{Error, ErrorKind, Span};
use crate::emit::{self, report::Report};
use crate::fea::report::FeaReport;
use crate::model::{Body, Dim, Model, Quantity, Segment, Target, Tolerance, DEFAULT_TOLERANCE};
use crate::semantic;
use crate::solve::design::{JointSolve, Outcome, SolvedDesign, SolvedSegment};
use crate::solve::{self, LowerError, Options, Problem, Solution, SolveError};

/// A `--target [SEGMENT.]QUANTITY=VALUE` override.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetOverride {
    /// `None`: every segment.
    pub segment: Option<String>,
    pub quantity: Quantity,
    /// SI
    pub value: f64,
}

/// Parse a `--target` argument; errors point into `text`.
pub fn parse_target(text: &str) -> Result<TargetOverride, Error> {
    let Some(eq) = text.find('=') else {
        return Err(Error::new(ErrorKind::Input, Span::new(0, text.len()), "expected [SEGMENT.]QUANTITY=VALUE")
            .label("no `=` here")
            .hint("for example: --target mass=21g or --target hitch_segment.Ixx=2.9e-6kg*m^2"));
    };
    let lhs = text[..eq].trim();
    let (segment, qname) = match Quantity::from_name(lhs) {
        Some(_) => (None, lhs),
        None => match lhs.split_once('.') {
            Some((s, q)) => (Some(s.to_string()), q),
            None => (None, lhs),
        },
    };
    let Some(quantity) = Quantity::from_name(qname) else {
        let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
        let mut e = Error::new(ErrorKind::Input, Span::new(0, eq), format!("unknown quantity `{qname}`"))
            .label("not a quantity");
        e = match crate::diagnostic::did_you_mean(qname, names.iter().copied()) {
            Some(m) => e.hint(format!("did you mean `{m}`?")),
            None => e.hint(format!("quantities: {}", names.join(", "))),
        };
        return Err(e);
    };
    let (value, dim) = semantic::eval_fixed(&text[eq + 1..]).map_err(|mut e| {
        e.span = e.span.shift(eq + 1);
        e.kind = ErrorKind::Input;
        e
    })?;
    if dim != quantity.dim() {
        let mut e = Error::new(
            ErrorKind::Input,
            Span::new(eq + 1, text.len()),
            format!("`{}` is {}, but this value is {}", quantity.name(), quantity.dim().describe(), dim.describe()),
        )
        .label(format!("expected {}", quantity.dim().describe()));
        if dim == Dim::NONE {
            e = e.hint(format!(
                "add a unit, e.g. `{}={}{}`",
                lhs,
                text[eq + 1..].trim(),
                quantity.dim().example_unit()
            ));
        }
        return Err(e);
    }
    Ok(TargetOverride { segment, quantity, value })
}

/// Everything `compile` needs besides the model.
#[derive(Debug, Clone, Default)]
pub struct CompileOptions {
    pub solve: Options,
    pub targets: Vec<TargetOverride>,
    /// Record wall-clock times in the report (off by default so reports are reproducible).
    pub timings: bool,
}

impl From<Options> for CompileOptions {
    fn from(solve: Options) -> CompileOptions {
        CompileOptions { solve, ..Default::default() }
    }
}

/// Apply `--target` overrides to a segment's targets (adding targets it lacks).
pub fn targets_for(segment: &crate::model::Segment, overrides: &[TargetOverride]) -> Vec<Target> {
    let mut targets = segment.targets.clone();
    for o in overrides {
        if o.segment.as_deref().is_some_and(|s| s != segment.name) {
            continue;
        }
        match targets.iter_mut().find(|t| t.quantity == o.quantity) {
            Some(t) => t.value = o.value,
            None => targets.push(Target {
                quantity: o.quantity,
                value: o.value,
                weight: 1.0,
                tolerance: Tolerance::Relative(DEFAULT_TOLERANCE),
                span: Span::default(),
            }),
        }
    }
    targets
}

/// `--target` overrides naming a segment the spec does not have.
pub fn unknown_segments(model: &Model, overrides: &[TargetOverride]) -> Vec<String> {
    overrides
        .iter()
        .filter_map(|o| o.segment.clone())
        .filter(|s| !model.segments.iter().any(|g| &g.name == s))
        .collect()
}

/// A compiled spec: its solved design (plain data), each segment's FEA entry when the FEA ran,
/// the report rendered from them, and the wall-clock seconds of each segment's solve.
#[derive(Debug, Clone)]
pub struct Compiled {
    pub design: SolvedDesign,
    /// One per segment (`None`: not analysed); empty when no FEA ran.
    pub fea: Vec<Option<FeaReport>>,
    pub report: Report,
    pub seconds: Vec<Option<f64>>,
    /// Whether the report keeps the solver's wall-clock seconds.
    pub timings: bool,
}

impl Compiled {
    /// `design` rendered into its report by [`emit::build::report`].
    pub fn new(model: &Model, design: SolvedDesign, spec_name: &str, timings: bool) -> Compiled {
        Compiled::with_fea(model, design, Vec::new(), spec_name, timings)
    }

    /// `design` and its FEA entries `fea` rendered into their report by [`emit::build::report`].
    pub fn with_fea(
        model: &Model,
        design: SolvedDesign,
        fea: Vec<Option<FeaReport>>,
        spec_name: &str,
        timings: bool,
    ) -> Compiled {
        let report = emit::build::report(model, &design, &fea, spec_name, timings);
        Compiled { seconds: design.seconds(), design, fea, report, timings }
    }

    /// Every segment solved, feasible and within its targets' tolerances, and every body's
    /// segments meet face to face and its body targets are met.
    pub fn all_met(&self) -> bool {
        self.report.segments.iter().all(|s| s.met)
            && self.report.body.iter().all(|b| b.joints_ok && b.targets_met != Some(false))
    }

    /// The free variables of each segment at the compiled design, in the model's order.
    pub fn designs(&self) -> Vec<Vec<f64>> {
        self.design.designs()
    }
}

/// Solve every segment of `model` and build the report. `progress(segment, done, total)`.
/// The segments of a body with body targets are solved jointly, once, with the body.
pub fn compile(
    model: &Model,
    spec_name: &str,
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
) -> Compiled {
    compile_lowered(model, &lower(model), spec_name, options, progress)
}

/// Every segment of `model` lowered to its problem (for no targets yet: see
/// [`Problem::retarget`]).
pub fn lower(model: &Model) -> Vec<Result<Problem<'_>, LowerError>> {
    model.segments.iter().map(|seg| Problem::new(seg, Vec::new())).collect()
}

/// [`compile`] with the segments already lowered (`lowered[i]` for segment i).
pub fn compile_lowered(
    model: &Model,
    lowered: &[Result<Problem, LowerError>],
    spec_name: &str,
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
) -> Compiled {
    Compiled::new(model, solve_lowered(model, lowered, options, progress), spec_name, options.timings)
}

/// The solve stage: every segment's design (`lowered[i]` for segment i). The segments of a
/// body with body targets are solved jointly first; every other segment on its own.
pub fn solve_lowered(
    model: &Model,
    lowered: &[Result<Problem, LowerError>],
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
) -> SolvedDesign {
    let mut solved: Vec<Option<SolvedSegment>> = vec![None; model.segments.len()];
    let mut joints = vec![None; model.bodies.len()];
    for (b, body) in model.bodies.iter().enumerate().filter(|(_, b)| !b.targets.is_empty()) {
        joints[b] = Some(solve_jointly(model, body, options, progress, &mut solved));
    }
    let segments = model
        .segments
        .iter()
        .zip(lowered)
        .zip(solved)
        .map(|((seg, lowered), done)| {
            done.unwrap_or_else(|| {
                let targets = targets_for(seg, &options.targets);
                solve_segment(seg, targets, lowered.as_ref(), options, &mut |d, t| progress(&seg.name, d, t))
            })
        })
        .collect();
    SolvedDesign { segments, joints, smooth_bodies: Vec::new() }
}

/// Solve the distinct segments of `body` jointly with its body targets; fill their designs
/// into `solved`. Returns how the joint solve ended.
fn solve_jointly(
    model: &Model,
    body: &Body,
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
    solved: &mut [Option<SolvedSegment>],
) -> JointSolve {
    let distinct = body.distinct_segments();
    let segs: Vec<&Segment> = distinct.iter().map(|&i| &model.segments[i]).collect();
    let targets: Vec<Vec<Target>> = segs.iter().map(|s| targets_for(s, &options.targets)).collect();
    let copies: Vec<(usize, f64)> = body
        .copy_segments()
        .iter()
        .zip(body.offsets(&model.segments))
        .map(|(s, dx)| (distinct.iter().position(|d| d == s).expect("a distinct segment"), dx))
        .collect();
    let result = solve::solve_body(&body.name, &segs, &targets, &copies, &body.targets, &options.solve, &mut |d, t| {
        progress(&body.name, d, t)
    });
    for (k, (&i, seg)) in distinct.iter().zip(&segs).enumerate() {
        let t = &targets[k];
        let start = seg.start();
        solved[i] = Some(match &result {
            Ok(solve::BodySolution { solution, designs, .. }) => {
                let own = Solution { x: designs[k].clone(), ..solution.clone() };
                SolvedSegment::lowering(seg, t, &designs[k], Outcome::Solved(own))
            }
            Err(SolveError::NothingFree) => SolvedSegment::lowering(seg, t, &start, Outcome::Evaluated),
            Err(SolveError::Lower(_)) => match solve::Problem::new(seg, t.clone()) {
                Err(own) => SolvedSegment::new(seg, t, &start, Outcome::Unsolvable(own), None),
                Ok(p) => SolvedSegment::new(seg, t, &start, Outcome::JointUnsolvable, Some(&p)),
            },
        });
    }
    match result {
        Ok(solve::BodySolution { limits, .. }) => JointSolve::Solved { limits },
        Err(SolveError::Lower(solve::LowerError::TooManyVariables(n))) => JointSolve::TooManyVariables(n),
        Err(_) => JointSolve::Unsolved,
    }
}

/// Solve one segment for `targets`: its design (the start point when nothing could be
/// solved), with the solve's statistics or why it could not run.
/// `lowered` is the segment lowered for any targets (`Err`: its constraints cannot be
/// lowered): only the target vector changes, so a batch lowers each segment once.
pub fn solve_segment(
    seg: &crate::model::Segment,
    targets: Vec<Target>,
    lowered: Result<&Problem, &LowerError>,
    options: &CompileOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> SolvedSegment {
    let clock = std::time::Instant::now();
    let problem = lowered.map(|p| p.retarget(targets.clone()));
    let result = match &problem {
        _ if targets.is_empty() => Err(SolveError::NothingFree),
        Ok(p) => solve::solve_lowered(p, &seg.start(), clock, &options.solve, progress),
        Err(e) => Err(SolveError::Lower((*e).clone())),
    };
    let (x, outcome) = match result {
        Ok(s) => (s.x.clone(), Outcome::Solved(s)),
        Err(SolveError::NothingFree) => (seg.start(), Outcome::Evaluated),
        Err(SolveError::Lower(e)) => {
            return SolvedSegment::new(seg, &targets, &seg.start(), Outcome::Unsolvable(e), None);
        }
    };
    // The robust phase (issue 13): the least tolerance-sensitive design that meets the targets.
    let solved = problem.as_ref().ok().filter(|_| matches!(outcome, Outcome::Solved(_)));
    let (x, sensitivity) = solve::tolerance::robust_design(solved, x, options.solve.robust);
    let mut design = SolvedSegment::new(seg, &targets, &x, outcome, problem.as_ref().ok());
    design.tolerance_sensitivity = sensitivity;
    design
}

/// The design of the spec's start point, without solving (`softbot eval`).
pub fn evaluate_design(model: &Model) -> SolvedDesign {
    let segments = model
        .segments
        .iter()
        .map(|seg| SolvedSegment::lowering(seg, &seg.targets, &seg.start(), Outcome::Evaluated))
        .collect();
    SolvedDesign { segments, joints: vec![None; model.bodies.len()], smooth_bodies: Vec::new() }
}

/// The report of the spec's start point, without solving (`softbot eval`).
pub fn evaluate(model: &Model, spec_name: &str) -> Report {
    emit::build::report(model, &evaluate_design(model), &[], spec_name, false)
}

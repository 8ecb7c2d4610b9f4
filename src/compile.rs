//! The `compile` pipeline as a library call: a checked model → solved segments → a
//! [`Report`](crate::emit::report::Report). The CLI only parses flags, prints and writes.

use crate::diagnostic::{Error, ErrorKind, Span};
use crate::emit::report::{self, Report};
use crate::model::{Dim, Model, Quantity, Target, Tolerance, DEFAULT_TOLERANCE};
use crate::semantic;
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

/// A compiled spec: its report, and the wall-clock seconds of each segment's solve.
#[derive(Debug, Clone)]
pub struct Compiled {
    pub report: Report,
    pub seconds: Vec<Option<f64>>,
}

impl Compiled {
    /// Every segment solved, feasible and within its targets' tolerances, and every body's
    /// segments meet face to face.
    pub fn all_met(&self) -> bool {
        self.report.segments.iter().all(|s| s.met) && self.report.body.iter().all(|b| b.joints_ok)
    }
}

/// Solve every segment of `model` and build the report. `progress(segment, done, total)`.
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
    let mut segments = Vec::new();
    let mut seconds = Vec::new();
    for (seg, lowered) in model.segments.iter().zip(lowered) {
        let targets = targets_for(seg, &options.targets);
        let (report, s) = solve_segment(seg, targets, lowered.as_ref(), options, &mut |d, t| progress(&seg.name, d, t));
        segments.push(report);
        seconds.push(s);
    }
    let body = bodies(model, &segments);
    Compiled { report: Report { spec: spec_name.to_string(), segments, body, molds: Vec::new() }, seconds }
}

/// Solve one segment for `targets` and build its report, with the solve's wall-clock seconds.
/// `lowered` is the segment lowered for any targets (`Err`: its constraints cannot be
/// lowered): only the target vector changes, so a batch lowers each segment once.
pub fn solve_segment(
    seg: &crate::model::Segment,
    targets: Vec<Target>,
    lowered: Result<&Problem, &LowerError>,
    options: &CompileOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> (report::SegmentReport, Option<f64>) {
    let clock = std::time::Instant::now();
    let problem = lowered.map(|p| p.retarget(targets.clone()));
    let result = match &problem {
        _ if targets.is_empty() => Err(SolveError::NothingFree),
        Ok(p) => solve::solve_lowered(p, &options.solve, clock, progress),
        Err(e) => Err(SolveError::Lower((*e).clone())),
    };
    let (x, solution): (Vec<f64>, Option<Solution>) = match result {
        Ok(s) => (s.x.clone(), Some(s)),
        Err(SolveError::NothingFree) => (seg.start(), None),
        Err(SolveError::Lower(e)) => return (report::segment_unsolvable(seg, &targets, &e), None),
    };
    let seconds = solution.as_ref().map(|s| s.seconds);
    let report = report::segment_lowered(seg, &targets, &x, solution.as_ref(), options.timings, problem.as_ref().ok());
    (report, seconds)
}

/// The prisms of a body at the solved designs: `count` copies of its segment's prisms, copy
/// i shifted by (i − (count − 1)/2) · length along x.
pub fn body_prisms(
    model: &Model,
    body: &crate::model::Body,
    segment_reports: &[report::SegmentReport],
) -> (Vec<f64>, Vec<crate::model::PrismValues>) {
    let seg = &model.segments[body.segment];
    let solved = &segment_reports[body.segment];
    let n = body.count as usize;
    let offsets: Vec<f64> = (0..n).map(|i| (i as f64 - (n as f64 - 1.0) / 2.0) * seg.length).collect();
    let mut prisms = Vec::new();
    for &dx in &offsets {
        for p in &solved.prisms {
            prisms.push(crate::model::PrismValues {
                sign: f64::from(p.sign),
                foot: p.foot,
                h: p.h,
                w: p.w,
                l: p.l,
                xc: p.xc + dx,
                yc: p.yc,
                zc: p.zc,
            });
        }
    }
    (offsets, prisms)
}

/// The body reports of `model` from its solved segments.
pub fn bodies(model: &Model, segments: &[report::SegmentReport]) -> Vec<report::BodyReport> {
    use crate::physics;
    model
        .bodies
        .iter()
        .map(|b| {
            let seg = &model.segments[b.segment];
            let solved = &segments[b.segment];
            let (offsets, prisms) = body_prisms(model, b, segments);
            let mp = physics::mass_properties(&prisms, seg.material.density);
            let k = physics::axial_stiffness_model(
                &prisms,
                seg.material.youngs_modulus,
                seg.material.poisson,
                seg.stiffness_model,
            )
            .ok();
            let k_seg = solved.quantities.as_ref().and_then(|q| q.k_axial);
            let mut notes = Vec::new();
            // The segment must span exactly [-length/2, length/2] along x to meet its neighbours.
            let body_prisms: Vec<&report::PrismReport> =
                solved.prisms.iter().filter(|p| p.sign > 0 && !p.foot).collect();
            let lo = body_prisms.iter().map(|p| p.xc - p.l / 2.0).fold(f64::INFINITY, f64::min);
            let hi = body_prisms.iter().map(|p| p.xc + p.l / 2.0).fold(f64::NEG_INFINITY, f64::max);
            let half = seg.length / 2.0;
            let tol = 1e-9 * seg.length;
            let mut joints_ok = (lo + half).abs() <= tol && (hi - half).abs() <= tol;
            if !joints_ok {
                notes.push(format!(
                    "segment `{}` spans x = {:.6} .. {:.6} mm but its length is {:.6} mm: copies {} their neighbours",
                    seg.name,
                    lo * 1e3,
                    hi * 1e3,
                    seg.length * 1e3,
                    if hi - lo < seg.length { "leave a gap to" } else { "overlap" }
                ));
            }
            let overlaps = physics::check_assumptions(&prisms, &vec![None; prisms.len()])
                .into_iter()
                .filter(|v| v.kind == physics::ViolationKind::Overlap)
                .filter(|v| (v.a / solved.prisms.len()) != (v.b / solved.prisms.len()))
                .count();
            if overlaps > 0 {
                joints_ok = false;
                notes.push(format!("{overlaps} prism pairs of neighbouring segments overlap"));
            }
            let inertia = mp.inertia;
            let (anchors, springs) = body_anchors(seg, b.count, &offsets, &solved.anchors);
            report::BodyReport {
                name: b.name.clone(),
                segment: seg.name.clone(),
                count: b.count,
                length: seg.length * f64::from(b.count),
                segment_offsets: offsets,
                mass: mp.mass,
                com: mp.com,
                inertia_tensor: inertia,
                principal_inertia: physics::principal_moments(&inertia),
                k_axial: k,
                k_axial_series_of_segments: k_seg.map(|k| k / f64::from(b.count)),
                joints_ok,
                notes,
                anchors,
                springs,
            }
        })
        .collect()
}

/// Every copy's anchors in the body frame, and a spring from each anchor of copy i to the
/// same-named anchor of copy i + 1 (rest length: their distance).
fn body_anchors(
    seg: &crate::model::Segment,
    count: u32,
    offsets: &[f64],
    anchors: &[report::AnchorReport],
) -> (Vec<report::BodyAnchorReport>, Vec<report::SpringReport>) {
    let name = |i: usize, a: &report::AnchorReport| format!("{}_{}/{}", seg.name, i + 1, a.name);
    let at = |i: usize, a: &report::AnchorReport| [a.position[0] + offsets[i], a.position[1], a.position[2]];
    let mut out = Vec::new();
    let mut springs = Vec::new();
    for (i, _) in offsets.iter().enumerate() {
        for a in anchors {
            out.push(report::BodyAnchorReport { name: name(i, a), position: at(i, a) });
            if i + 1 < count as usize {
                let (p, q) = (at(i, a), at(i + 1, a));
                let rest_length = (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>().sqrt();
                springs.push(report::SpringReport { from: name(i, a), to: name(i + 1, a), rest_length });
            }
        }
    }
    (out, springs)
}

/// The report of the spec's start point, without solving (`softbot eval`).
pub fn evaluate(model: &Model, spec_name: &str) -> Report {
    let segments: Vec<report::SegmentReport> =
        model.segments.iter().map(|seg| report::segment(seg, &seg.targets, &seg.start(), None, false)).collect();
    let body = bodies(model, &segments);
    Report { spec: spec_name.to_string(), segments, body, molds: Vec::new() }
}

//! The `compile` pipeline as a library call: a checked model → solved segments → a
//! [`Report`](crate::emit::report::Report). The CLI only parses flags, prints and writes.

use crate::diagnostic::{Error, ErrorKind, Span};
use crate::emit::report::{self, Report};
use crate::model::{Body, Dim, Model, Quantity, Segment, Target, Tolerance, DEFAULT_TOLERANCE};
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
    /// segments meet face to face and its body targets are met.
    pub fn all_met(&self) -> bool {
        self.report.segments.iter().all(|s| s.met)
            && self.report.body.iter().all(|b| b.joints_ok && b.targets_met != Some(false))
    }
}

/// A solved segment: its report, the solve's seconds and its design.
type Solved = (report::SegmentReport, Option<f64>, Vec<f64>);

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

/// [`compile`] with the segments already lowered (`lowered[i]` for segment i). The segments of
/// a body with body targets are solved jointly first; every other segment on its own.
pub fn compile_lowered(
    model: &Model,
    lowered: &[Result<Problem, LowerError>],
    spec_name: &str,
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
) -> Compiled {
    let n = model.segments.len();
    let mut solved: Vec<Option<Solved>> = vec![None; n];
    let mut joint_notes = vec![Vec::new(); model.bodies.len()];
    for (b, body) in model.bodies.iter().enumerate().filter(|(_, b)| !b.targets.is_empty()) {
        joint_notes[b] = solve_jointly(model, body, options, progress, &mut solved);
    }
    let mut segments = Vec::new();
    let mut seconds = Vec::new();
    let mut xs: Vec<Vec<f64>> = Vec::new();
    for ((seg, lowered), done) in model.segments.iter().zip(lowered).zip(solved) {
        let (report, s, x) = match done {
            Some(done) => done,
            None => {
                let targets = targets_for(seg, &options.targets);
                solve_segment(seg, targets, lowered.as_ref(), options, &mut |d, t| progress(&seg.name, d, t))
            }
        };
        segments.push(report);
        seconds.push(s);
        xs.push(x);
    }
    // Bodies join their copies at the solved segment lengths (a free length is solved too).
    let mut body = bodies(&model.at_solution(&xs), &segments);
    for (b, notes) in body.iter_mut().zip(joint_notes) {
        // What limits the body's targets matters only when they are not met.
        b.notes.extend(
            notes.into_iter().filter(|n| b.targets_met == Some(false) || !n.starts_with("body targets limited")),
        );
    }
    Compiled { report: Report { spec: spec_name.to_string(), segments, body, molds: Vec::new(), run: None }, seconds }
}

/// Solve the distinct segments of `body` jointly with its body targets; fill their reports
/// into `solved`. Returns notes on the joint solve for the body's report.
fn solve_jointly(
    model: &Model,
    body: &Body,
    options: &CompileOptions,
    progress: &mut dyn FnMut(&str, usize, usize),
    solved: &mut [Option<Solved>],
) -> Vec<String> {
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
    let mut notes = Vec::new();
    for (k, (&i, seg)) in distinct.iter().zip(&segs).enumerate() {
        let t = &targets[k];
        solved[i] = Some(match &result {
            Ok(solve::BodySolution { solution, designs, .. }) => {
                let own = Solution { x: designs[k].clone(), ..solution.clone() };
                (
                    report::segment(seg, t, &designs[k], Some(&own), options.timings),
                    Some(solution.seconds),
                    designs[k].clone(),
                )
            }
            Err(SolveError::NothingFree) => {
                (report::segment(seg, t, &seg.start(), None, options.timings), None, seg.start())
            }
            Err(SolveError::Lower(_)) => match solve::Problem::new(seg, t.clone()) {
                Err(own) => (report::segment_unsolvable(seg, t, &own), None, seg.start()),
                Ok(_) => {
                    let mut r = report::segment(seg, t, &seg.start(), None, options.timings);
                    r.met = false;
                    (r, None, seg.start())
                }
            },
        });
    }
    match &result {
        Ok(solve::BodySolution { limits, .. }) if !limits.is_empty() => {
            notes.push(format!("body targets limited most by {}", limits.join(", ")))
        }
        Err(SolveError::Lower(solve::LowerError::TooManyVariables(n))) => notes.push(format!(
            "the body's segments have {n} free variables together; the joint solve handles at most {}",
            solve::MAX_VARIABLES
        )),
        _ => {}
    }
    notes
}

/// Solve one segment for `targets` and build its report, with the solve's wall-clock seconds
/// and the design (the start point when nothing could be solved).
/// `lowered` is the segment lowered for any targets (`Err`: its constraints cannot be
/// lowered): only the target vector changes, so a batch lowers each segment once.
pub fn solve_segment(
    seg: &crate::model::Segment,
    targets: Vec<Target>,
    lowered: Result<&Problem, &LowerError>,
    options: &CompileOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Solved {
    let clock = std::time::Instant::now();
    let problem = lowered.map(|p| p.retarget(targets.clone()));
    let result = match &problem {
        _ if targets.is_empty() => Err(SolveError::NothingFree),
        Ok(p) => solve::solve_lowered(p, &seg.start(), clock, &options.solve, progress),
        Err(e) => Err(SolveError::Lower((*e).clone())),
    };
    let (x, solution): (Vec<f64>, Option<Solution>) = match result {
        Ok(s) => (s.x.clone(), Some(s)),
        Err(SolveError::NothingFree) => (seg.start(), None),
        Err(SolveError::Lower(e)) => return (report::segment_unsolvable(seg, &targets, &e), None, seg.start()),
    };
    // The robust phase (issue 13): the least tolerance-sensitive design that meets the targets.
    let solved = problem.as_ref().ok().filter(|_| solution.is_some());
    let (x, sensitivity) = crate::emit::sensitivity::robust_design(solved, x, options.solve.robust);
    let seconds = solution.as_ref().map(|s| s.seconds);
    let mut report =
        report::segment_lowered(seg, &targets, &x, solution.as_ref(), options.timings, problem.as_ref().ok());
    report.tolerance_sensitivity = sensitivity;
    (report, seconds, x)
}

/// Every copy of `body` laid out: its segment's index, its centre's x and its prisms at the
/// solved design, in the body frame.
pub fn body_prisms(
    model: &Model,
    body: &Body,
    segment_reports: &[report::SegmentReport],
) -> (Vec<f64>, Vec<crate::model::PrismValues>) {
    let offsets = body.offsets(&model.segments);
    let mut prisms = Vec::new();
    for (&s, &dx) in body.copy_segments().iter().zip(&offsets) {
        for p in &segment_reports[s].prisms {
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
            let order = b.copy_segments();
            let seg = &model.segments[b.segment];
            let (offsets, prisms) = body_prisms(model, b, segments);
            let mp = physics::mass_properties(&prisms, seg.material.density);
            let k = physics::axial_stiffness_model(
                &prisms,
                seg.material.youngs_modulus,
                seg.material.poisson,
                seg.stiffness_model,
            )
            .ok();
            let k_of = |s: usize| segments[s].quantities.as_ref().and_then(|q| q.k_axial);
            let k_series = if b.copies.is_empty() {
                k_of(b.segment).map(|k| k / f64::from(b.count))
            } else {
                order.iter().map(|&s| k_of(s)).collect::<Option<Vec<f64>>>().map(|ks| physics::body::series_stiffness(&ks))
            };
            let mut notes = Vec::new();
            let mut joints_ok = true;
            // Each segment must span exactly [-length/2, length/2] along x to meet its neighbours.
            for s in b.distinct_segments() {
                let seg = &model.segments[s];
                let body_prisms: Vec<&report::PrismReport> =
                    segments[s].prisms.iter().filter(|p| p.sign > 0 && !p.foot).collect();
                let lo = body_prisms.iter().map(|p| p.xc - p.l / 2.0).fold(f64::INFINITY, f64::min);
                let hi = body_prisms.iter().map(|p| p.xc + p.l / 2.0).fold(f64::NEG_INFINITY, f64::max);
                let half = seg.length / 2.0;
                let tol = 1e-9 * seg.length;
                if !((lo + half).abs() <= tol && (hi - half).abs() <= tol) {
                    joints_ok = false;
                    notes.push(format!(
                        "segment `{}` spans x = {:.6} .. {:.6} mm but its length is {:.6} mm: copies {} their neighbours",
                        seg.name,
                        lo * 1e3,
                        hi * 1e3,
                        seg.length * 1e3,
                        if hi - lo < seg.length { "leave a gap to" } else { "overlap" }
                    ));
                }
            }
            // Neighbours' facing end sections share area.
            let values = |s: usize| -> Vec<crate::model::PrismValues> {
                segments[s]
                    .prisms
                    .iter()
                    .map(|p| crate::model::PrismValues {
                        sign: f64::from(p.sign),
                        foot: p.foot,
                        h: p.h,
                        w: p.w,
                        l: p.l,
                        xc: p.xc,
                        yc: p.yc,
                        zc: p.zc,
                    })
                    .collect()
            };
            for (i, pair) in order.windows(2).enumerate() {
                let (a, c) = (&model.segments[pair[0]], &model.segments[pair[1]]);
                if joints_ok && crate::geometry::joints::shared_end_area(a, &values(pair[0]), c, &values(pair[1])) <= 0.0 {
                    joints_ok = false;
                    notes.push(format!(
                        "copies {} (`{}`) and {} (`{}`) do not meet face to face: their facing end sections share no area",
                        i + 1,
                        a.name,
                        i + 2,
                        c.name
                    ));
                }
            }
            let copy_of_prism: Vec<usize> =
                order.iter().enumerate().flat_map(|(i, &s)| std::iter::repeat(i).take(segments[s].prisms.len())).collect();
            let overlaps = physics::check_assumptions(&prisms, &vec![None; prisms.len()])
                .into_iter()
                .filter(|v| v.kind == physics::ViolationKind::Overlap)
                .filter(|v| copy_of_prism[v.a] != copy_of_prism[v.b])
                .count();
            if overlaps > 0 {
                joints_ok = false;
                notes.push(format!("{overlaps} prism pairs of neighbouring segments overlap"));
            }
            let sizes: Vec<usize> = order.iter().map(|&s| segments[s].prisms.len()).collect();
            let carrying = crate::geometry::connect::pieces_of_copies(&prisms, &sizes, |p| !p.foot).len();
            if carrying > 1 {
                joints_ok = false;
                notes.push(format!("the material outside the feet is in {carrying} pieces: no load path along x"));
            }
            let inertia = mp.inertia;
            let (anchors, springs) = body_anchors(model, &order, &offsets, segments);
            let undefined = physics::SliceError { x0: 0.0, x1: 0.0, area: 0.0 };
            let quantities = physics::Quantities {
                mass: mp.mass,
                com: mp.com,
                inertia,
                k_axial: k_series.ok_or(undefined),
                k_bend_y: Err(undefined),
                k_bend_z: Err(undefined),
            };
            if let (true, Some(whole), Some(series)) =
                (b.targets.iter().any(|t| t.quantity == Quantity::KAxial), k, k_series)
            {
                if (whole - series).abs() > 0.02 * series {
                    notes.push(format!(
                        "the body's k_axial target is met by its copies in series ({series:.3} N/m); the joined body's \
                         slices give {whole:.3} N/m ({:+.1} %): the joints between unlike ends add junction compliance \
                         the segments' own k leave out (docs/physics.md)",
                        100.0 * (whole - series) / series
                    ));
                }
            }
            let (targets, targets_met) = if b.targets.is_empty() {
                (None, None)
            } else {
                let (t, met, note) = report::body_targets(&b.targets, &quantities);
                notes.extend(note);
                (Some(t), Some(met))
            };
            report::BodyReport {
                name: b.name.clone(),
                segment: seg.name.clone(),
                count: b.count,
                length: if b.copies.is_empty() { seg.length * f64::from(b.count) } else { b.length(&model.segments) },
                segment_offsets: offsets.clone(),
                copies: if b.copies.is_empty() {
                    Vec::new()
                } else {
                    order
                        .iter()
                        .zip(&offsets)
                        .map(|(&s, &x)| report::CopyReport { segment: model.segments[s].name.clone(), offset: x })
                        .collect()
                },
                mass: mp.mass,
                com: mp.com,
                inertia_tensor: inertia,
                principal_inertia: physics::principal_moments(&inertia),
                k_axial: k,
                k_axial_series_of_segments: k_series,
                joints_ok,
                targets,
                targets_met,
                notes,
                anchors,
                springs,
            }
        })
        .collect()
}

/// Every copy's anchors in the body frame, and a spring from each anchor of copy i to the
/// same-named anchor of copy i + 1 where both have it (rest length: their distance).
fn body_anchors(
    model: &Model,
    order: &[usize],
    offsets: &[f64],
    segments: &[report::SegmentReport],
) -> (Vec<report::BodyAnchorReport>, Vec<report::SpringReport>) {
    let name = |i: usize, a: &report::AnchorReport| format!("{}_{}/{}", model.segments[order[i]].name, i + 1, a.name);
    let at = |i: usize, a: &report::AnchorReport| [a.position[0] + offsets[i], a.position[1], a.position[2]];
    let mut out = Vec::new();
    let mut springs = Vec::new();
    for (i, &s) in order.iter().enumerate() {
        for a in &segments[s].anchors {
            out.push(report::BodyAnchorReport { name: name(i, a), position: at(i, a) });
            let Some(&next) = order.get(i + 1) else { continue };
            if let Some(b) = segments[next].anchors.iter().find(|b| b.name == a.name) {
                let (p, q) = (at(i, a), at(i + 1, b));
                let rest_length = (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>().sqrt();
                springs.push(report::SpringReport { from: name(i, a), to: name(i + 1, b), rest_length });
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
    Report { spec: spec_name.to_string(), segments, body, molds: Vec::new(), run: None }
}

//! FEA in the loop (`compile --fea-loop`): match `k_axial` — and `k_bend_y` / `k_bend_z` when
//! they are targets — as the finite-element model sees them, while mass, centre of mass and
//! inertias stay matched by their exact closed forms.
//!
//! 1. Solve the segment with its closed forms (the segment's stiffness model).
//! 2. Run the FEA of the solved design (the first time with the mesh-convergence study; after
//!    that at the level it settled on; with the bending steps when a bending stiffness is a
//!    target) and take `c = k_FEA / k_model` for each matched stiffness.
//! 3. If a k_FEA is not within the tolerance (2 %) of its target, re-solve — warm-started from
//!    the last design, so the design and with it each `c` change little — with each matched
//!    stiffness target divided by its `c`, and go to 2.
//!
//! `c` depends on the design only through how well the closed form captures it, so the loop
//! is a fixed-point iteration that usually settles in a few steps. When it does not within the
//! allowed iterations, the outcome says so and `softbot` exits with code 3.
//!
//! **The smooth solid** (`--fea-loop --smooth R`, or a segment's `smooth { radius }`): each
//! design of the loop is the smooth solve's ([`solve::smooth`]: the rough model solved for the
//! targets shifted by the smooth-minus-rough difference, so the smooth solid meets them), the
//! FEA meshes the smooth solid's B-rep, and `c = k_FEA / k_smooth` with `k_smooth` the smooth
//! stiffness model at that design; the next smooth solve's k_axial target is the target over
//! `c`. The five other quantities are the smooth solid's own (its mesh's mass properties), held
//! by the smooth solve.

use std::path::Path;

use crate::compile::{targets_for, CompileOptions, Compiled};
use crate::diagnostic::{Error, ErrorKind, Span};
use crate::fea::report::{self, FeaReport, LoopReport, LoopStep, MatchedStep};
use crate::fea::{analyse, tools, Job, Options, Staging, Tools};
use crate::model::{Model, Quantity, Segment, Target};
use crate::solve::design::{Outcome, SolvedDesign, SolvedSegment};
use crate::solve::smooth::SmoothSolution;
use crate::solve::{self, Problem, Solution, SolveError};

/// Settings of the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopOptions {
    /// |k_FEA − target| / target at which the loop stops.
    pub tolerance: f64,
    /// The most FEA runs.
    pub max_iterations: usize,
    pub fea: Options,
}

impl Default for LoopOptions {
    fn default() -> LoopOptions {
        LoopOptions { tolerance: 0.02, max_iterations: 8, fea: Options::default() }
    }
}

/// The stiffnesses `--fea-loop` matches by FEA when they are targets.
const MATCHED: [Quantity; 3] = [Quantity::KAxial, Quantity::KBendY, Quantity::KBendZ];

/// The largest relative error of the targets the FEA does not match at `x` (of the smooth
/// solid `smooth` when there is one).
fn others_error(seg: &Segment, targets: &[Target], x: &[f64], smooth: Option<&SmoothSolution>) -> f64 {
    let q = smooth.map_or_else(|| solve::evaluate(seg, x), |m| m.evaluation.quantities);
    targets
        .iter()
        .filter(|t| !MATCHED.contains(&t.quantity))
        .filter_map(|t| solve::check_target(t, &q).rel_error)
        .fold(0.0, f64::max)
}

/// `targets` with the value of each quantity in `values` replaced.
fn with_values(targets: &[Target], values: &[(Quantity, f64)]) -> Vec<Target> {
    targets
        .iter()
        .map(|t| match values.iter().find(|(q, _)| *q == t.quantity) {
            Some((_, v)) => Target { value: *v, ..t.clone() },
            None => t.clone(),
        })
        .collect()
}

/// `targets` with k_axial solved for `k_axial` and each matched bending stiffness for its value.
fn adjusted_targets(targets: &[Target], k_axial: f64, bending: &[(Quantity, f64)]) -> Vec<Target> {
    let mut values = vec![(Quantity::KAxial, k_axial)];
    values.extend_from_slice(bending);
    with_values(targets, &values)
}

/// Re-solve from `x` (one warm start and its polish); a full multistart when that does not
/// meet the targets as well.
fn resolve(seg: &Segment, targets: &[Target], x: &[f64], options: &solve::Options) -> Result<Solution, SolveError> {
    let mut warm = seg.clone();
    for (v, xi) in warm.variables.iter_mut().zip(x) {
        v.start = xi.clamp(v.min, v.max);
    }
    let one = solve::Options { starts: 1, ..*options };
    let w = solve::solve(&warm, targets, &one, &mut |_, _| {})?;
    if w.feasible && w.objective < 1e-12 {
        return Ok(w);
    }
    let full = solve::solve(seg, targets, options, &mut |_, _| {})?;
    Ok(if full.feasible && (!w.feasible || full.objective < w.objective) { full } else { w })
}

/// The smooth solve of `seg` for `targets` (rounding `radius`, m) from the design `x`.
fn smooth_solve(
    seg: &Segment,
    targets: &[Target],
    x: &[f64],
    options: &solve::Options,
    radius: f64,
) -> Result<SmoothSolution, Error> {
    let problem = Problem::new(seg, targets.to_vec()).map_err(|e| {
        Error::new(ErrorKind::Tool, Span::default(), format!("segment `{}` cannot be solved: {e:?}", seg.name))
    })?;
    Ok(solve::smooth::solve(&problem, targets, x, options, radius))
}

/// What every segment's loop shares.
struct Shared<'a> {
    options: &'a CompileOptions,
    settings: &'a LoopOptions,
    tools: &'a Tools,
    versions: &'a str,
    staging: &'a Staging,
    progress: &'a (dyn Fn(&str, &str) + Sync),
}

/// One segment through the loop: its design (solved for the corrected targets), its last FEA
/// entry with the loop's steps (`fea_loop`, from which emit judges the matched targets),
/// whether that converged, and the seconds it took.
type LoopedSegment = (SolvedSegment, FeaReport, bool, Option<f64>);

fn segment_loop(seg: &Segment, targets: &[Target], radius: Option<f64>, sh: &Shared) -> Result<LoopedSegment, Error> {
    let Shared { options, settings, tools, versions, staging, progress } = *sh;
    let fail = |m: String| Error::new(ErrorKind::Tool, Span::default(), m);
    let Some(kt) = targets.iter().find(|t| t.quantity == Quantity::KAxial).map(|t| t.value) else {
        return Err(Error::new(
            ErrorKind::Input,
            Span::default(),
            format!("segment `{}` has no k_axial target", seg.name),
        )
        .hint("--fea-loop matches k_axial by FEA: add `target k_axial = ...;` or --target k_axial=..."));
    };
    progress(&seg.name, "solving with the closed forms");
    let mut solved_for = kt;
    let mut sol = solve::solve(seg, targets, &options.solve, &mut |_, _| {}).map_err(|e| match e {
        SolveError::NothingFree => fail(format!("segment `{}` has no free variable to adjust", seg.name)),
        SolveError::Lower(e) => fail(format!("segment `{}` cannot be solved: {e:?}", seg.name)),
    })?;
    // The bending stiffnesses targeted: matched by FEA too, with the bending steps solved.
    let bend_targets: Vec<(Quantity, f64)> = targets
        .iter()
        .filter(|t| matches!(t.quantity, Quantity::KBendY | Quantity::KBendZ))
        .map(|t| (t.quantity, t.value))
        .collect();
    if radius.is_some() && !bend_targets.is_empty() {
        return Err(Error::new(
            ErrorKind::Input,
            Span::default(),
            format!("segment `{}`: --fea-loop cannot match k_bend of the smooth solid", seg.name),
        )
        .hint("the smooth solid has no bending model yet (docs/smoothing.md): drop the k_bend targets or --smooth"));
    }
    let mut smooth = match radius {
        Some(r) => {
            progress(&seg.name, "solving the smooth solid");
            Some(smooth_solve(seg, targets, &sol.x, &options.solve, r)?)
        }
        None => None,
    };
    let mut bend_solved_for = bend_targets.clone();
    let mut fea = settings.fea.clone();
    fea.bending |= !bend_targets.is_empty();
    let mut steps: Vec<LoopStep> = Vec::new();
    let mut seconds = sol.seconds;
    let cores = fea.cores.max(1);
    let dir = staging.dir().join(Job::from_segment(seg, &sol.x, fea.solid).name);
    let mut last;
    let mut study: Option<(bool, Option<f64>, String)> = None;
    loop {
        if tools::interrupted() {
            return Err(tools::interrupted_error());
        }
        let job = match &smooth {
            Some(m) => Job::smooth(seg, &m.x, fea.solid, m.evaluation.solid.radius),
            None => Job::from_segment(seg, &sol.x, fea.solid),
        };
        let iteration = steps.len() + 1;
        let r =
            analyse(&job, tools, &fea, cores, &dir, &|m| progress(&seg.name, &format!("iteration {iteration}, {m}")))?;
        seconds += r.seconds();
        let mut r = r;
        match &study {
            // Later iterations solve at the level the convergence study settled on.
            Some((converged, change, _)) => {
                r.converged = *converged;
                r.change = *change;
                r.stop = format!(
                    "level {} fixed by the mesh-convergence study of iteration 1 ({})",
                    r.last().level,
                    study.as_ref().map_or(String::new(), |s| s.2.clone())
                );
            }
            None => {
                study = Some((r.converged, r.change, r.stop.clone()));
                // The levels the answer came from: the last one, or the graded pair.
                fea.min_level = r.extrapolation.as_ref().filter(|e| e.answer).map_or(r.last().level, |e| e.levels[0]);
                fea.max_level = r.last().level;
            }
        }
        let k_fea = r.k_axial();
        let closed = match &smooth {
            Some(m) => m.evaluation.quantities,
            None => solve::evaluate(seg, &sol.x),
        };
        let k_model = closed.k_axial.map_err(|e| fail(format!("{}: {e}", seg.name)))?;
        let c = k_fea / k_model;
        let rel_error = (k_fea - kt) / kt;
        let (fea_y, fea_z) = r.k_bend();
        let mut bending = Vec::new();
        for (&(q, target), &(_, solved)) in bend_targets.iter().zip(&bend_solved_for) {
            let k_fea = if q == Quantity::KBendY { fea_y } else { fea_z };
            let (Some(k_fea), Some(k_model)) = (k_fea, closed.get(q)) else {
                return Err(fail(format!("segment `{}`: no {} by FEA or closed form to match", seg.name, q.name())));
            };
            bending.push(MatchedStep {
                quantity: q.name(),
                target,
                solved_for: solved,
                k_model,
                k_fea,
                c: k_fea / k_model,
                rel_error: (k_fea - target) / target,
            });
        }
        let bend_met = bending.iter().all(|b| b.rel_error.abs() <= settings.tolerance);
        steps.push(LoopStep {
            iteration,
            solved_for,
            k_model,
            k_fea,
            level: r.last().level,
            c,
            rel_error,
            others_max_rel_error: others_error(seg, targets, &sol.x, smooth.as_ref()),
            bending: bending.clone(),
        });
        last = r;
        if (rel_error.abs() <= settings.tolerance && bend_met) || steps.len() >= settings.max_iterations {
            break;
        }
        solved_for = kt / c;
        bend_solved_for = bending.iter().zip(&bend_targets).map(|(b, &(q, t))| (q, t / b.c)).collect();
        progress(
            &seg.name,
            &format!(
                "re-solving for k_axial = {} N/m (c = {})",
                crate::numbers::fixed(solved_for, 3),
                crate::numbers::fixed(c, 4)
            ),
        );
        let adjusted = adjusted_targets(targets, solved_for, &bend_solved_for);
        sol = resolve(seg, &adjusted, &sol.x, &options.solve)
            .map_err(|e| fail(format!("segment `{}`: re-solve failed: {e:?}", seg.name)))?;
        seconds += sol.seconds;
        if let (Some(m), Some(r)) = (&smooth, radius) {
            progress(&seg.name, "solving the smooth solid");
            let clock = std::time::Instant::now();
            smooth = Some(smooth_solve(seg, &adjusted, &m.x, &options.solve, r)?);
            seconds += clock.elapsed().as_secs_f64();
        }
    }
    let step = steps.last().expect("one step at least").clone();
    let converged = step.rel_error.abs() <= settings.tolerance
        && step.bending.iter().all(|b| b.rel_error.abs() <= settings.tolerance);
    let account = if converged {
        format!(
            "k_FEA {} N/m is within {} % of the target {kt} N/m after {} FEA run(s); the {} was solved for {} N/m",
            crate::numbers::fixed(step.k_fea, 3),
            crate::numbers::fixed(100.0 * step.rel_error.abs(), 2),
            steps.len(),
            if smooth.is_some() { "smooth solid" } else { "closed form" },
            crate::numbers::fixed(step.solved_for, 3)
        )
    } else {
        let cs: Vec<String> = steps.iter().map(|s| crate::numbers::fixed(s.c, 4)).collect();
        format!(
            "did not converge: after {} FEA run(s) k_FEA is {} N/m, {} % off the target {kt} N/m (tolerance {} %); \
             c = k_FEA / k_model went {}. The design space may not reach the stiffness the FEA needs \
             with the other targets held, or the mesh level is too coarse for the loop to settle",
            steps.len(),
            crate::numbers::fixed(step.k_fea, 3),
            crate::numbers::signed_fixed(100.0 * step.rel_error, 2),
            100.0 * settings.tolerance,
            cs.join(" → ")
        )
    };

    let account = if step.bending.is_empty() {
        account
    } else {
        let each: Vec<String> = step
            .bending
            .iter()
            .map(|b| {
                use crate::numbers::{exponent, fixed};
                format!(
                    "{} by FEA {} N m, {:+.2} % off its target {} (closed form solved for {}, c = {})",
                    b.quantity,
                    exponent(b.k_fea, 5),
                    100.0 * b.rel_error,
                    exponent(b.target, 5),
                    exponent(b.solved_for, 5),
                    fixed(b.c, 4)
                )
            })
            .collect();
        format!("{account}; matched by FEA too: {}", each.join("; "))
    };

    // The design of what was solved (the adjusted targets, so the constraints' multipliers mean
    // what they say); its report judges the matched targets by the FEA entry's loop.
    let adjusted = adjusted_targets(targets, step.solved_for, &bend_solved_for);
    let mut design = SolvedSegment::lowering(seg, &adjusted, &sol.x, Outcome::Solved(sol.clone()));
    design.smooth = smooth.clone();
    let tolerance = settings.tolerance;
    let prefix = format!("fea/{}", last.job);
    let cx = report::Context { solid: fea.solid, tools: versions, files_prefix: &prefix, timings: options.timings };
    let mut f = match &smooth {
        Some(m) => report::smooth_fea_report(seg, m, Some(kt), &last, cx),
        None => report::fea_report(seg, &sol.x, Some(kt), &last, cx),
    };
    f.fea_loop = Some(LoopReport { target: kt, tolerance, converged, iterations: steps, account });
    Ok((design, f, converged, Some(seconds)))
}

/// `compile --fea-loop`: every segment solved with its k_axial matched by FEA (of its smooth
/// solid when `radius` (m, `--smooth`) or the segment's own `smooth { radius }` asks for one).
/// Returns the compiled report and whether every segment's FEA stiffness converged to its
/// target; the FEA files of the last iteration are left in `OUTDIR/fea/<segment>/`.
pub fn compile_loop(
    model: &Model,
    spec_name: &str,
    options: &CompileOptions,
    settings: &LoopOptions,
    radius: Option<f64>,
    out: &Path,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Result<(Compiled, bool), Vec<Error>> {
    let tools = Tools::find()?;
    let versions = tools.versions();
    let staging = Staging::new(out).map_err(|e| vec![e])?;
    let mut designs = Vec::new();
    let mut entries = Vec::new();
    let mut seconds = Vec::new();
    let mut all = true;
    let mut errors = Vec::new();
    let shared = Shared { options, settings, tools: &tools, versions: &versions, staging: &staging, progress };
    for seg in &model.segments {
        let targets = targets_for(seg, &options.targets);
        match segment_loop(seg, &targets, radius.or(seg.smooth), &shared) {
            Ok((d, f, met, t)) => {
                all &= met;
                designs.push(d);
                entries.push(Some(f));
                seconds.push(t);
            }
            Err(e) if e.kind == ErrorKind::Interrupted => return Err(vec![e]),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    staging.commit().map_err(|e| vec![e])?;
    // The report is rendered from the designs and the loop's FEA entries.
    let design = SolvedDesign { segments: designs, joints: vec![None; model.bodies.len()], smooth_bodies: Vec::new() };
    Ok((Compiled { seconds, ..Compiled::with_fea(model, design, entries, spec_name, options.timings) }, all))
}

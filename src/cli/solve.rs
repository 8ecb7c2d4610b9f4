//! The run `compile`, `verify` and `mold` share: check the spec, parse the `--target`s and
//! check the names they and `--only` give, solve (with the FEA's check or its loop when asked),
//! record how the run was made, print the table and write the outputs; then say how it ended.

use std::path::Path;

use softbot::diagnostic::{Diagnostics, Error, ErrorKind};

use super::flags::{FeaArgs, SolveArgs};
use super::progress;
use super::{load, Exit, Failure, Outcome};

/// What report.json's `run` says besides the spec and the solve flags: the command and the
/// flags particular to it.
pub struct Run {
    pub command: &'static str,
    pub flags: Vec<String>,
}

/// Whether and how `compile` runs the FEA.
pub enum Fea {
    Off,
    Verify(FeaArgs),
    Loop(FeaArgs),
}

/// One run of `compile`, `verify` or `mold`.
pub struct Job<'a> {
    pub path: &'a Path,
    pub out: &'a Path,
    pub args: &'a SolveArgs,
    pub solve: softbot::solve::Options,
    pub outputs: &'a softbot::emit::outputs::OutputOptions,
    pub timings: bool,
    pub fea: Fea,
    pub run: Run,
    /// `compile --smooth`: the largest rounding radius, m.
    pub smooth: Option<f64>,
}

/// FEA errors (a missing tool, a failed run, Ctrl-C): exit 4, or 130 for Ctrl-C.
fn fea_failed(errors: Vec<Error>) -> Failure {
    let exit = match errors.iter().any(|e| e.kind == ErrorKind::Interrupted) {
        true => Exit::Interrupted,
        false => Exit::Tool,
    };
    Failure::unplaced(exit, errors)
}

/// The command a `-D` sweep was refused for.
fn command_line(run: &Run, fea: &Fea) -> String {
    match fea {
        Fea::Loop(_) => format!("{} --fea-loop", run.command),
        Fea::Verify(_) if run.command == "compile" => "compile --fea".to_string(),
        Fea::Off if run.command == "compile" => "compile --mold".to_string(),
        _ => run.command.to_string(),
    }
}

pub fn run(job: Job) -> Outcome {
    let Job { path, out, args, solve, outputs, timings, fea, run, smooth } = job;
    if let Some(grid) =
        softbot::frontend::sweep::grid(&args.define).map_err(|d| Failure::new(Exit::Invalid, vec![d]))?
    {
        if !matches!(fea, Fea::Off) || outputs.molds {
            return Err(Failure::unplaced(
                Exit::Usage,
                vec![softbot::input::sweep_not_here(&command_line(&run, &fea))],
            ));
        }
        return super::sweep::run(path, &grid, Some((args, &solve)));
    }
    let (model, sources) = load(path, &args.define)?;
    let overrides = softbot::input::targets(&args.targets).map_err(|d| Failure::new(Exit::Invalid, vec![d]))?;
    softbot::input::target_segments(&model, &overrides).map_err(super::bad_input(Exit::Invalid))?;
    softbot::input::mold_only(&model, &outputs.mold_only).map_err(super::bad_input(Exit::Invalid))?;
    let options = softbot::compile::CompileOptions { solve, targets: overrides, timings };
    if !matches!(fea, Fea::Off) {
        // Ctrl-C stops the FEA tools and removes their files instead of ending at once.
        softbot::fea::tools::install_interrupt_handler();
    }
    let mut bar = progress::Bar::new();
    let mut fea_met = true;
    let mut compiled = if let Fea::Loop(args) = &fea {
        let settings = softbot::pipeline::fea_loop::LoopOptions {
            tolerance: args.fea_loop_tolerance,
            max_iterations: args.fea_loop_iterations,
            fea: args.options(),
        };
        let spinner = progress::Spinner::new();
        let result = softbot::pipeline::fea_loop::compile_loop(
            &model,
            &path.display().to_string(),
            &options,
            &settings,
            smooth,
            out,
            &|seg: &str, msg: &str| spinner.set(seg, msg),
        );
        spinner.finish();
        let (c, met) = result.map_err(fea_failed)?;
        fea_met = met;
        c
    } else {
        let c = softbot::compile::compile(&model, &path.display().to_string(), &options, &mut |seg, done, total| {
            bar.update(seg, done, total)
        });
        bar.finish();
        c
    };
    // The FEA loop solves the smooth solid itself (its designs are the smooth solves').
    if softbot::smoothing::requested(&model, smooth) && !matches!(fea, Fea::Loop(_)) {
        compiled = softbot::pipeline::smooth(&model, compiled, smooth, &path.display().to_string(), &options);
    }
    if let Fea::Verify(args) = &fea {
        let spinner = progress::Spinner::new();
        let r = softbot::pipeline::verify_compiled(
            &model,
            &mut compiled,
            &args.options(),
            out,
            timings,
            &|seg: &str, msg: &str| spinner.set(seg, msg),
        );
        spinner.finish();
        r.map_err(fea_failed)?;
    }
    let spec_bytes = std::fs::read(path).unwrap_or_default();
    let spec_file = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    compiled.report.run = Some(softbot::emit::report::RunReport {
        command: run.command.to_string(),
        spec_file: spec_file.clone(),
        spec_sha256: softbot::emit::report::sha256_hex(&spec_bytes),
        softbot_version: env!("CARGO_PKG_VERSION").to_string(),
        flags: args.flags().into_iter().chain(run.flags).collect(),
        seed: args.seed,
        starts: args.starts as usize,
    });
    // Later stages read a free segment length at its solved value.
    let model = model.at_solution(&compiled.designs());
    print!("{}", softbot::emit::table::table(&compiled.report, &compiled.seconds));
    for s in &compiled.report.segments {
        if let Some(smooth) = &s.smooth {
            print!("\n{}", softbot::emit::smooth::table(&s.name, smooth));
        }
    }
    if !matches!(fea, Fea::Off) {
        print!("\n{}", softbot::emit::fea_table::table(&compiled.report.segments));
    }
    std::fs::create_dir_all(out).map_err(|e| super::unwritable("create", out, &e))?;
    match softbot::pipeline::emit(&model, &compiled, &spec_file, out, outputs) {
        Ok(written) => {
            if !written.molds.is_empty() {
                print!("\n{}", softbot::emit::mold::table(&written.molds));
            }
            super::warn(&sources.diagnostics(written.warnings));
            for file in written.files {
                println!("wrote {}", file.display());
            }
        }
        Err(softbot::emit::outputs::OutputError::Io(file, e)) => return Err(super::unwritable("write", &file, &e)),
        Err(softbot::emit::outputs::OutputError::Geometry { errors, written }) => {
            for file in written {
                println!("wrote {}", file.display());
            }
            return Err(Failure::new(Exit::Invalid, sources.diagnostics(errors)));
        }
    }
    if !fea_met {
        let e = Error::unplaced(ErrorKind::Target, "the FEA stiffness did not converge to its target")
            .hint("see the FEA loop above; more --fea-loop-iterations or a looser --fea-loop-tolerance may reach it");
        return Err(Failure::unplaced(Exit::NotMet, vec![e]));
    }
    let not_met = || {
        Error::unplaced(ErrorKind::Target, "not every target was met within its tolerance").hint(
            "the best design is written; the notes under the table say which targets are off and what limits them",
        )
    };
    if let Fea::Verify(args) = &fea {
        // verify's own exit code (src/fea/agreement.rs): does the FEA agree with the closed
        // form? Unmet targets and a k_FEA off its target are notes.
        let mut notes: Vec<Error> = if compiled.all_met() { Vec::new() } else { vec![not_met()] };
        notes.extend(fea_off_target(&model, &compiled.report));
        super::warn(&[Diagnostics::unplaced(notes.into_iter().map(Error::warning).collect())]);
        let entries = compiled.report.segments.iter().filter_map(|s| s.fea.as_ref().map(|f| (s.name.as_str(), f)));
        let off: Vec<Error> = softbot::fea::agreement::disagreements(entries, args.fea_agreement)
            .into_iter()
            .map(|line| {
                Error::unplaced(ErrorKind::Target, line).hint(
                    "the design is outside what the closed forms model (see the validity warnings), or the \
                     mesh is too coarse: try a finer --fea-max-level",
                )
            })
            .collect();
        return if off.is_empty() { Ok(()) } else { Err(Failure::unplaced(Exit::FeaOffTarget, off)) };
    }
    if !compiled.all_met() {
        return Err(Failure::unplaced(Exit::NotMet, vec![not_met()]));
    }
    Ok(())
}

/// Segments whose k_axial by FEA misses the k_axial target by more than its tolerance (the
/// closed form met it, the part as FEA sees it does not): exit code 5 of `verify` and
/// `compile --fea`.
fn fea_off_target(model: &softbot::model::Model, report: &softbot::emit::report::Report) -> Vec<Error> {
    use softbot::model::{Quantity, Tolerance};
    let mut out = Vec::new();
    for (seg, r) in model.segments.iter().zip(&report.segments) {
        let (Some(fea), Some(target)) = (&r.fea, seg.targets.iter().find(|t| t.quantity == Quantity::KAxial)) else {
            continue;
        };
        let (allowed, shown) = match target.tolerance {
            Tolerance::Relative(rel) => (rel * target.value.abs(), format!("{} %", rel * 100.0)),
            Tolerance::Absolute(abs) => (abs, format!("{abs} N/m")),
        };
        if (fea.k_axial - target.value).abs() > allowed {
            let message = format!(
                "segment {}: k_axial by FEA is {} N/m, {} % off the target {} N/m (tolerance {shown})",
                seg.name,
                softbot::numbers::fixed(fea.k_axial, 4),
                softbot::numbers::signed_fixed(100.0 * (fea.k_axial - target.value) / target.value, 2),
                target.value
            );
            out.push(Error::unplaced(ErrorKind::Target, message).hint("`compile --fea-loop` matches it"));
        }
    }
    out
}

//! The run `compile`, `verify` and `mold` share: check the spec, parse the `--target`s and
//! check the names they and `--only` give, solve (with the FEA's check or its loop when asked),
//! record how the run was made, print the table and write the outputs; then say how it ended.

use std::path::Path;
use std::process::ExitCode;

use super::flags::{FeaArgs, SolveArgs};
use super::progress;
use super::{color, load};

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
}

/// Print FEA errors (a missing tool, a failed run, Ctrl-C) and return the exit code.
fn fea_failed(errors: &[softbot::diagnostic::Error]) -> ExitCode {
    let d = softbot::diagnostic::Diagnostics::unplaced(errors.to_vec());
    eprint!("{}", d.render(color()));
    if errors.iter().any(|e| e.kind == softbot::diagnostic::ErrorKind::Interrupted) {
        ExitCode::from(130)
    } else {
        ExitCode::from(4)
    }
}

pub fn run(job: Job) -> ExitCode {
    let Job { path, out, args, solve, outputs, timings, fea, run } = job;
    match softbot::frontend::sweep::grid(&args.define) {
        Ok(Some(_)) if !matches!(fea, Fea::Off) || outputs.molds => {
            eprintln!("error: a sweep (-D NAME=LO..HI:N) runs with `compile` (no --fea, --mold) and `eval` only");
            return ExitCode::from(2);
        }
        Ok(Some(grid)) => return super::sweep::run(path, &grid, Some((args, &solve))),
        Ok(None) => {}
        Err(d) => {
            eprint!("{}", d.render(color()));
            return ExitCode::from(1);
        }
    }
    let (model, sources) = match load(path, &args.define) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let mut overrides = Vec::new();
    for t in &args.targets {
        match softbot::compile::parse_target(t) {
            Ok(o) => overrides.push(o),
            Err(e) => {
                let d = softbot::diagnostic::Diagnostics::new(format!("--target {t}"), t.clone(), vec![e]);
                eprint!("{}", d.render(color()));
                return ExitCode::from(1);
            }
        }
    }
    let unknown = softbot::compile::unknown_segments(&model, &overrides);
    if !unknown.is_empty() {
        let names: Vec<&str> = model.segments.iter().map(|s| s.name.as_str()).collect();
        eprintln!(
            "error: --target names no segment of this spec: {} (segments: {})",
            unknown.join(", "),
            names.join(", ")
        );
        return ExitCode::from(1);
    }
    let unknown: Vec<&str> = outputs
        .mold_only
        .iter()
        .map(String::as_str)
        .filter(|n| !model.segments.iter().any(|s| s.name == *n) && !model.bodies.iter().any(|b| b.name == *n))
        .collect();
    if !unknown.is_empty() {
        let names: Vec<&str> = model
            .segments
            .iter()
            .map(|s| s.name.as_str())
            .chain(model.bodies.iter().map(|b| b.name.as_str()))
            .collect();
        eprintln!(
            "error: --only names no segment or body of this spec: {} (segments and bodies: {})",
            unknown.join(", "),
            names.join(", ")
        );
        return ExitCode::from(1);
    }
    let options = softbot::compile::CompileOptions { solve, targets: overrides, timings };
    if !matches!(fea, Fea::Off) {
        // Ctrl-C stops the FEA tools and removes their files instead of ending at once.
        softbot::fea::tools::install_interrupt_handler();
    }
    let mut bar = progress::Bar::new();
    let mut fea_met = true;
    let mut compiled = if let Fea::Loop(args) = &fea {
        let settings = softbot::fea::matching::LoopOptions {
            tolerance: args.fea_loop_tolerance,
            max_iterations: args.fea_loop_iterations,
            fea: args.options(),
        };
        let spinner = progress::Spinner::new();
        let result = softbot::fea::matching::compile_loop(
            &model,
            &path.display().to_string(),
            &options,
            &settings,
            out,
            &|seg: &str, msg: &str| spinner.set(seg, msg),
        );
        spinner.finish();
        match result {
            Ok((c, met)) => {
                fea_met = met;
                c
            }
            Err(e) => return fea_failed(&e),
        }
    } else {
        let c = softbot::compile::compile(&model, &path.display().to_string(), &options, &mut |seg, done, total| {
            bar.update(seg, done, total)
        });
        bar.finish();
        c
    };
    if let Fea::Verify(args) = &fea {
        let spinner = progress::Spinner::new();
        let r = softbot::fea::verify(
            &model,
            &mut compiled.report,
            &args.options(),
            out,
            timings,
            &|seg: &str, msg: &str| spinner.set(seg, msg),
        );
        spinner.finish();
        if let Err(e) = r {
            return fea_failed(&e);
        }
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
    let model = model.at_solution(&softbot::emit::outputs::designs(&model, &compiled));
    print!("{}", softbot::emit::table::table(&compiled.report, &compiled.seconds));
    if !matches!(fea, Fea::Off) {
        print!("\n{}", softbot::fea::report::table(&compiled.report.segments));
    }
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("error: cannot create {}: {e}", out.display());
        return ExitCode::from(2);
    }
    match softbot::emit::outputs::write(&model, &compiled, &spec_file, out, outputs) {
        Ok(written) => {
            if !written.molds.is_empty() {
                print!("\n{}", softbot::emit::mold::table(&written.molds));
            }
            if !written.warnings.is_empty() {
                for d in sources.diagnostics(written.warnings) {
                    eprint!("{}", d.render(color()));
                }
            }
            for file in written.files {
                println!("wrote {}", file.display());
            }
        }
        Err(softbot::emit::outputs::OutputError::Io(file, e)) => {
            eprintln!("error: cannot write {}: {e}", file.display());
            return ExitCode::from(2);
        }
        Err(softbot::emit::outputs::OutputError::Geometry { errors, written }) => {
            for file in written {
                println!("wrote {}", file.display());
            }
            eprint!("{}", sources.render(errors, color()));
            return ExitCode::from(1);
        }
    }
    if !fea_met {
        eprintln!("softbot: the FEA stiffness did not converge to its target (see the FEA loop above)");
        return ExitCode::from(3);
    }
    if !compiled.all_met() {
        eprintln!("softbot: not every target was met within its tolerance (see the notes above)");
        return ExitCode::from(3);
    }
    if matches!(fea, Fea::Verify(_)) {
        let off = fea_off_target(&model, &compiled.report);
        if !off.is_empty() {
            for line in &off {
                eprintln!("softbot: {line}");
            }
            return ExitCode::from(5);
        }
    }
    ExitCode::SUCCESS
}

/// Segments whose k_axial by FEA misses the k_axial target by more than its tolerance (the
/// closed form met it, the part as FEA sees it does not): exit code 5 of `verify` and
/// `compile --fea`.
fn fea_off_target(model: &softbot::model::Model, report: &softbot::emit::report::Report) -> Vec<String> {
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
            out.push(format!(
                "segment {}: k_axial by FEA is {:.4} N/m, {:+.2} % off the target {} N/m (tolerance {shown}); `compile --fea-loop` matches it",
                seg.name,
                fea.k_axial,
                100.0 * (fea.k_axial - target.value) / target.value,
                target.value
            ));
        }
    }
    out
}

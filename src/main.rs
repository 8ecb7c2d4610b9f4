//! The `softbot` command line: a thin shell over the library's stages.
//!
//! Exit codes: 0 success, 1 invalid spec, or a solved design whose solid cannot be built
//! (diagnostics on stderr), 2 usage error or unreadable file, 3 targets not met or constraints
//! unsatisfiable (the best design is still written).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use softbot::frontend;

#[derive(Parser)]
#[command(name = "softbot", version, about = "Compile a soft-robot design spec (.softbot) into a manufacturable body")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a spec and print a summary of its segments, prisms, variables, constraints and targets.
    Check {
        spec: PathBuf,
        /// Override a top-level parameter, e.g. -D Lga=20mm (repeatable).
        #[arg(short = 'D', value_name = "NAME=VALUE")]
        define: Vec<String>,
        /// Print the resolved model as JSON instead of the summary.
        #[arg(long)]
        json: bool,
    },
    /// Solve every segment for its targets, print the table, and write OUTDIR/report.json and,
    /// per segment and body, NAME.stl, NAME.glb, NAME.scad and NAME.py (CadQuery → STEP).
    Compile {
        spec: PathBuf,
        /// Output folder (created if missing).
        #[arg(short = 'o', long = "out", value_name = "OUTDIR")]
        out: PathBuf,
        /// Override a top-level parameter, e.g. -D Lga=20mm (repeatable).
        #[arg(short = 'D', value_name = "NAME=VALUE")]
        define: Vec<String>,
        /// Override or add a target, e.g. --target mass=21g or --target hitch_segment.Ixx=2.9e-6kg*m^2.
        #[arg(long = "target", value_name = "[SEGMENT.]QUANTITY=VALUE")]
        targets: Vec<String>,
        /// Seed of the multistart's Latin hypercube.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Number of starts (the spec's start point, then Latin-hypercube points).
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u64).range(1..=100000))]
        starts: u64,
        /// Outputs to write, comma-separated: stl, glb, scad, py, json (default: all).
        #[arg(long, value_delimiter = ',', default_value = "stl,glb,scad,py,json")]
        format: Vec<String>,
        /// Write ASCII STL instead of binary.
        #[arg(long)]
        stl_ascii: bool,
        /// Add the voids to the GLB files as translucent geometry.
        #[arg(long)]
        debug_voids: bool,
        /// Record solve times in report.json (they make reports differ from run to run).
        #[arg(long)]
        timings: bool,
    },
    /// Print the quantities at the spec's fixed and start values, without solving.
    Eval {
        spec: PathBuf,
        /// Override a top-level parameter (repeatable).
        #[arg(short = 'D', value_name = "NAME=VALUE")]
        define: Vec<String>,
    },
    /// Print a spec in canonical form (comments kept).
    Fmt {
        spec: PathBuf,
        /// Do not print; exit with 1 if the file is not in canonical form.
        #[arg(long)]
        check: bool,
        /// Rewrite the file in place (atomically).
        #[arg(long, conflicts_with = "check")]
        write: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { spec, define, json } => check(&spec, &define, json),
        Command::Fmt { spec, check, write } => fmt(&spec, check, write),
        Command::Compile { spec, out, define, targets, seed, starts, format, timings, stl_ascii, debug_voids } => {
            let formats = match format.iter().map(|f| softbot::emit::outputs::Format::from_name(f).ok_or(f)).collect() {
                Ok(formats) => formats,
                Err(f) => {
                    eprintln!("error: unknown output format `{f}` (available: stl, glb, scad, py, json)");
                    return ExitCode::from(2);
                }
            };
            let outputs = softbot::emit::outputs::OutputOptions { formats, stl_ascii, debug_voids };
            compile(&spec, &out, &define, &targets, seed, starts as usize, &outputs, timings)
        }
        Command::Eval { spec, define } => eval(&spec, &define),
    }
}

/// Read, decode and check a spec; on failure print the diagnostics and return the exit code.
fn load(path: &Path, define: &[String]) -> Result<(softbot::model::Model, String), ExitCode> {
    let text = read(path)?;
    let checked = frontend::check(&path.display().to_string(), &text, define);
    eprint!("{}", checked.render(color()));
    match checked.model {
        Some(model) if !checked.has_errors() => Ok((model, text)),
        _ => Err(ExitCode::from(1)),
    }
}

#[allow(clippy::too_many_arguments)]
fn compile(
    path: &Path,
    out: &Path,
    define: &[String],
    targets: &[String],
    seed: u64,
    starts: usize,
    outputs: &softbot::emit::outputs::OutputOptions,
    timings: bool,
) -> ExitCode {
    let (model, text) = match load(path, define) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let mut overrides = Vec::new();
    for t in targets {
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
    let options = softbot::compile::CompileOptions {
        solve: softbot::solve::Options { starts, seed, ..Default::default() },
        targets: overrides,
        timings,
    };
    let mut bar = progress::Bar::new();
    let compiled = softbot::compile::compile(&model, &path.display().to_string(), &options, &mut |seg, done, total| {
        bar.update(seg, done, total)
    });
    bar.finish();
    print!("{}", softbot::emit::table::table(&compiled.report, &compiled.seconds));
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("error: cannot create {}: {e}", out.display());
        return ExitCode::from(2);
    }
    let spec_file = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    match softbot::emit::outputs::write(&model, &compiled, &spec_file, out, outputs) {
        Ok(files) => {
            for file in files {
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
            let d = softbot::diagnostic::Diagnostics::new(path.display().to_string(), text, errors);
            eprint!("{}", d.render(color()));
            return ExitCode::from(1);
        }
    }
    if compiled.all_met() {
        ExitCode::SUCCESS
    } else {
        eprintln!("softbot: not every target was met within its tolerance (see the notes above)");
        ExitCode::from(3)
    }
}

fn eval(path: &Path, define: &[String]) -> ExitCode {
    let (model, _) = match load(path, define) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let report = softbot::compile::evaluate(&model, &path.display().to_string());
    print!("{}", softbot::emit::table::table(&report, &[]));
    ExitCode::SUCCESS
}

/// A progress bar on stderr, shown only when a solve runs longer than a second and stderr is
/// a terminal.
mod progress {
    use std::io::IsTerminal;
    use std::time::{Duration, Instant};

    pub struct Bar {
        start: Instant,
        bar: Option<indicatif::ProgressBar>,
        terminal: bool,
    }

    impl Bar {
        pub fn new() -> Bar {
            Bar { start: Instant::now(), bar: None, terminal: std::io::stderr().is_terminal() }
        }
        pub fn update(&mut self, segment: &str, done: usize, total: usize) {
            if !self.terminal || self.start.elapsed() < Duration::from_secs(1) {
                return;
            }
            let bar = self.bar.get_or_insert_with(|| {
                let b = indicatif::ProgressBar::with_draw_target(
                    Some(total as u64),
                    indicatif::ProgressDrawTarget::stderr(),
                );
                if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} starts") {
                    b.set_style(style);
                }
                b
            });
            bar.set_length(total as u64);
            bar.set_message(format!("solving {segment}"));
            bar.set_position(done as u64);
        }
        pub fn finish(&mut self) {
            if let Some(b) = self.bar.take() {
                b.finish_and_clear();
            }
        }
    }
}

fn color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Read and decode a spec; on failure print why and return the exit code.
fn read(path: &Path) -> Result<String, ExitCode> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return Err(ExitCode::from(2));
        }
    };
    frontend::decode(&path.display().to_string(), &bytes).map_err(|d| {
        eprint!("{}", d.render(color()));
        ExitCode::from(1)
    })
}

fn check(path: &Path, define: &[String], json: bool) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let name = path.display().to_string();
    let checked = frontend::check(&name, &text, define);
    eprint!("{}", checked.render(color()));
    match &checked.model {
        Some(model) if !checked.has_errors() => {
            if json {
                println!("{}", serde_json::to_string_pretty(model).expect("the model serializes"));
            } else {
                print!("{}", softbot::emit::summary::summary(model, &name));
            }
            ExitCode::SUCCESS
        }
        _ => ExitCode::from(1),
    }
}

fn fmt(path: &Path, check: bool, write: bool) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let (file, errors) = softbot::syntax::parse(&text);
    if errors.iter().any(|e| e.is_error()) {
        let d = softbot::diagnostic::Diagnostics::new(path.display().to_string(), text, errors);
        eprint!("{}", d.render(color()));
        return ExitCode::from(1);
    }
    let formatted = softbot::syntax::format(&file, &text);
    if check {
        if formatted == text {
            return ExitCode::SUCCESS;
        }
        eprintln!("{} is not in canonical form (run `softbot fmt --write {}`)", path.display(), path.display());
        return ExitCode::from(1);
    }
    if write {
        if let Err(e) = softbot::emit::write_atomic(path, formatted.as_bytes()) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
        return ExitCode::SUCCESS;
    }
    print!("{formatted}");
    ExitCode::SUCCESS
}

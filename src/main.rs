//! The `softbot` command line: a thin shell over the library's stages.
//!
//! Exit codes: 0 success, 1 invalid spec, or a solved design whose solid cannot be built
//! (diagnostics on stderr), 2 usage error or unreadable file, 3 targets not met or constraints
//! unsatisfiable (the best design is still written; for `--fea-loop` also: the FEA stiffness
//! did not converge to its target), 4 the FEA could not run (gmsh or ccx missing or failing),
//! 5 `verify` (or `compile --fea`): every target met, but k_axial by FEA misses its target by
//! more than the target's tolerance, 130 interrupted by Ctrl-C.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use softbot::frontend;

#[derive(Parser)]
#[command(name = "softbot", version, about = "Compile a soft-robot design spec (.softbot) into a manufacturable body")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MethodArg {
    GaussNewton,
    Slsqp,
}

impl MethodArg {
    fn method(self) -> softbot::solve::Method {
        match self {
            MethodArg::GaussNewton => softbot::solve::Method::GaussNewton,
            MethodArg::Slsqp => softbot::solve::Method::Slsqp,
        }
    }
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
        #[command(flatten)]
        solve: SolveArgs,
        /// Outputs to write, comma-separated: stl, glb, scad, py, json, html, mjcf (MuJoCo; default:
        /// all but mjcf).
        #[arg(long, value_delimiter = ',', default_value = "stl,glb,scad,py,json,html")]
        format: Vec<String>,
        #[command(flatten)]
        simulation: SimulationArgs,
        /// Write ASCII STL instead of binary.
        #[arg(long)]
        stl_ascii: bool,
        /// Add the voids to the GLB files as translucent geometry.
        #[arg(long)]
        debug_voids: bool,
        /// Also write a two-part casting mold of every segment and body (see `softbot mold`).
        #[arg(long)]
        mold: bool,
        /// Cut the SMA anchors' holes into the meshes and the scripts.
        #[arg(long)]
        anchor_holes: bool,
        /// Record solve times in report.json (they make reports differ from run to run).
        #[arg(long)]
        timings: bool,
        /// Optimizer: gauss-newton (default; SLSQP when a constraint is nonlinear) or slsqp.
        #[arg(long, value_enum, default_value = "gauss-newton")]
        method: MethodArg,
        /// Verify each solved segment's stiffness by FEA (gmsh + CalculiX); files in OUTDIR/fea.
        #[arg(long)]
        fea: bool,
        /// Match k_axial by FEA: re-solve with the target corrected by k_FEA / k_model until the
        /// FEA stiffness is within --fea-loop-tolerance of the target.
        #[arg(long)]
        fea_loop: bool,
        #[command(flatten)]
        fea_args: FeaArgs,
        /// Smooth bodies (docs/smoothing.md): round every edge to at most RADIUS (e.g. 1.5mm),
        /// re-solve so the smooth solid meets the targets, and write it as the STL and GLB.
        #[arg(long, value_name = "RADIUS")]
        smooth: Option<String>,
    },
    /// Solve every segment, then verify its stiffness by FEA (gmsh + CalculiX): k_FEA beside the
    /// closed forms and the target; report.json and the FEA files in OUTDIR.
    Verify {
        spec: PathBuf,
        /// Output folder (created if missing).
        #[arg(short = 'o', long = "out", value_name = "OUTDIR", default_value = "softbot-out")]
        out: PathBuf,
        #[command(flatten)]
        solve: SolveArgs,
        /// Record solve and FEA times in report.json.
        #[arg(long)]
        timings: bool,
        #[command(flatten)]
        fea_args: FeaArgs,
    },
    /// Solve every segment, then write a two-part casting mold of every segment and body:
    /// per part NAME.mold.PART.{stl,glb,scad} laid flat for printing, NAME.mold.glb assembled,
    /// and report.json with the silicone to mix.
    Mold {
        spec: PathBuf,
        /// Output folder (created if missing).
        #[arg(short = 'o', long = "out", value_name = "OUTDIR")]
        out: PathBuf,
        #[command(flatten)]
        solve: SolveArgs,
        /// Write ASCII STL instead of binary.
        #[arg(long)]
        stl_ascii: bool,
        /// Mold only these segments or bodies, comma-separated (default: every one).
        #[arg(long, value_delimiter = ',', value_name = "NAME")]
        only: Vec<String>,
    },
    /// Solve many jobs for one spec in parallel: JSON lines on stdin (or --input), e.g.
    /// {"id": "a", "params": {"E": "0.4MPa"}, "targets": {"mass": "19.5g"}, "seed": 0, "starts": 16};
    /// one JSON line per job on stdout, in input order (docs/python.md).
    Batch {
        spec: PathBuf,
        /// Read the jobs from FILE instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
        /// Worker threads (default: every core).
        #[arg(short = 'j', long, default_value_t = 0)]
        threads: usize,
        /// Add each job's wall-clock seconds to its line.
        #[arg(long)]
        timings: bool,
        /// Optimizer: gauss-newton (default; SLSQP when a constraint is nonlinear) or slsqp.
        #[arg(long, value_enum, default_value = "gauss-newton")]
        method: MethodArg,
    },
    /// Print the quantities at the spec's fixed and start values, without solving.
    Eval {
        spec: PathBuf,
        /// Override a top-level parameter (repeatable).
        #[arg(short = 'D', value_name = "NAME=VALUE")]
        define: Vec<String>,
    },
    /// List the built-in materials (`material = NAME;` with no definition) and their sources.
    Materials,
    /// Draw report.html from a report.json (of `compile`, `verify` or `mold`): drawings,
    /// tables and plots in one self-contained file.
    Report {
        /// The report.json to draw.
        report: PathBuf,
        /// The page to write (default: report.html beside the report).
        #[arg(short = 'o', long = "out", value_name = "HTML")]
        out: Option<PathBuf>,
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

/// The spec's overrides and the multistart (`compile`, `verify`, `mold`).
#[derive(Args, Clone, Debug)]
struct SolveArgs {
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
}

impl SolveArgs {
    fn options(&self) -> softbot::solve::Options {
        softbot::solve::Options { starts: self.starts as usize, seed: self.seed, ..Default::default() }
    }

    /// The flags as report.json's `run` records them.
    fn flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        for d in &self.define {
            flags.extend(["-D".to_string(), d.clone()]);
        }
        for t in &self.targets {
            flags.extend(["--target".to_string(), t.clone()]);
        }
        flags.extend(["--seed".to_string(), self.seed.to_string(), "--starts".to_string(), self.starts.to_string()]);
        flags
    }
}

/// What report.json's `run` says besides the spec and the solve flags: the command and the
/// flags particular to it.
struct Run {
    command: &'static str,
    flags: Vec<String>,
}

/// Settings of the FEA (`verify`, `compile --fea`, `--fea-loop`).
#[derive(Args, Clone, Debug)]
struct FeaArgs {
    /// The coarsest mesh level to solve.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    fea_min_level: u32,
    /// The finest mesh level to try (refinement stops earlier once k changes by < 1 %).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=20))]
    fea_max_level: u32,
    /// Also solve bending about y and z.
    #[arg(long)]
    fea_bending: bool,
    /// Mesh the whole segment, feet included (default: the prisms that count for stiffness).
    #[arg(long)]
    fea_whole: bool,
    /// The largest mesh to solve, in nodes (default: what the free memory allows).
    #[arg(long)]
    fea_max_nodes: Option<usize>,
    /// Mesh the whole solid even when it is mirror-symmetric (default: only the part the mirror
    /// planes x = 0 and z = 0 leave, a quarter of a symmetric segment, for the same stiffness).
    #[arg(long)]
    fea_no_symmetry: bool,
    /// --fea-loop: the relative tolerance on the FEA stiffness.
    #[arg(long, default_value_t = 0.02)]
    fea_loop_tolerance: f64,
    /// --fea-loop: the most re-solves.
    #[arg(long, default_value_t = 8)]
    fea_loop_iterations: usize,
}

impl FeaArgs {
    /// The flags as report.json's `run` records them (all, defaults included; the loop's
    /// only with `fea_loop`).
    fn flags(&self, fea_loop: bool) -> Vec<String> {
        let mut flags =
            vec![format!("--fea-min-level={}", self.fea_min_level), format!("--fea-max-level={}", self.fea_max_level)];
        if self.fea_bending {
            flags.push("--fea-bending".to_string());
        }
        if self.fea_whole {
            flags.push("--fea-whole".to_string());
        }
        if let Some(n) = self.fea_max_nodes {
            flags.push(format!("--fea-max-nodes={n}"));
        }
        if self.fea_no_symmetry {
            flags.push("--fea-no-symmetry".to_string());
        }
        if fea_loop {
            flags.push(format!("--fea-loop-tolerance={}", self.fea_loop_tolerance));
            flags.push(format!("--fea-loop-iterations={}", self.fea_loop_iterations));
        }
        flags
    }

    fn options(&self) -> softbot::fea::Options {
        let mut o = softbot::fea::Options {
            min_level: self.fea_min_level,
            max_level: self.fea_max_level.max(self.fea_min_level),
            bending: self.fea_bending,
            solid: if self.fea_whole { softbot::fea::Solid::Whole } else { softbot::fea::Solid::Body },
            symmetry: !self.fea_no_symmetry,
            ..Default::default()
        };
        if let Some(n) = self.fea_max_nodes {
            o.max_nodes = n;
        }
        o
    }
}

/// The MuJoCo model's settings (`--format mjcf`; docs/simulation.md), values with units.
#[derive(Args)]
struct SimulationArgs {
    /// MJCF: friction coefficient of the feet on the floor (default 0.8).
    #[arg(long, value_name = "MU")]
    friction: Option<String>,
    /// MJCF: pull of one SMA spring when on, e.g. 0.1N (default).
    #[arg(long, value_name = "FORCE")]
    sma_force: Option<String>,
    /// MJCF: time constant of an SMA spring's heating and cooling, e.g. 0.05s (default).
    #[arg(long, value_name = "TIME")]
    sma_tau: Option<String>,
    /// MJCF: damping ratio of every joint (default 0.5).
    #[arg(long, value_name = "ZETA")]
    damping_ratio: Option<String>,
}

impl SimulationArgs {
    fn settings(&self) -> Result<softbot::emit::mjcf::Simulation, String> {
        let mut s = softbot::emit::mjcf::Simulation::default();
        for (flag, value) in [
            ("friction", &self.friction),
            ("sma-force", &self.sma_force),
            ("sma-tau", &self.sma_tau),
            ("damping-ratio", &self.damping_ratio),
        ] {
            if let Some(v) = value {
                s.set(flag, v)?;
            }
        }
        Ok(s)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { spec, define, json } => check(&spec, &define, json),
        Command::Fmt { spec, check, write } => fmt(&spec, check, write),
        Command::Compile {
            spec,
            out,
            solve: solve_args,
            format,
            timings,
            method,
            stl_ascii,
            debug_voids,
            mold,
            anchor_holes,
            fea,
            fea_loop,
            fea_args,
            simulation,
            smooth,
        } => {
            let smooth = match smooth.as_deref().map(parse_radius).transpose() {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("error: --smooth {}: {e}", smooth.unwrap_or_default());
                    return ExitCode::from(2);
                }
            };
            let simulation = match simulation.settings() {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let solve = softbot::solve::Options { method: method.method(), ..solve_args.options() };
            let formats = match format.iter().map(|f| softbot::emit::outputs::Format::from_name(f).ok_or(f)).collect() {
                Ok(formats) => formats,
                Err(f) => {
                    eprintln!("error: unknown output format `{f}` (available: stl, glb, scad, py, json, html, mjcf)");
                    return ExitCode::from(2);
                }
            };
            let outputs = softbot::emit::outputs::OutputOptions {
                formats,
                stl_ascii,
                debug_voids,
                anchor_holes,
                molds: mold,
                mold_only: Vec::new(),
                simulation,
                smooth,
            };
            let run = Run {
                command: "compile",
                flags: [
                    (method.method() == softbot::solve::Method::Slsqp)
                        .then(|| vec!["--method".to_string(), "slsqp".to_string()]),
                    mold.then(|| vec!["--mold".to_string()]),
                    anchor_holes.then(|| vec!["--anchor-holes".to_string()]),
                    fea.then(|| vec!["--fea".to_string()]),
                    fea_loop.then(|| vec!["--fea-loop".to_string()]),
                    smooth.map(|r| vec![format!("--smooth={}mm", r * 1e3)]),
                ]
                .into_iter()
                .flatten()
                .flatten()
                .chain(if fea || fea_loop { fea_args.flags(fea_loop) } else { Vec::new() })
                .collect(),
            };
            let mode = if fea_loop {
                Fea::Loop(fea_args)
            } else if fea {
                Fea::Verify(fea_args)
            } else {
                Fea::Off
            };
            compile(&spec, &out, &solve_args, solve, &outputs, timings, mode, run)
        }
        Command::Verify { spec, out, solve, timings, fea_args } => {
            let outputs = softbot::emit::outputs::OutputOptions {
                formats: vec![softbot::emit::outputs::Format::Json],
                ..Default::default()
            };
            let run = Run { command: "verify", flags: fea_args.flags(false) };
            compile(&spec, &out, &solve, solve.options(), &outputs, timings, Fea::Verify(fea_args), run)
        }
        Command::Mold { spec, out, solve, stl_ascii, only } => {
            let outputs = softbot::emit::outputs::OutputOptions {
                formats: vec![softbot::emit::outputs::Format::Json],
                stl_ascii,
                molds: true,
                mold_only: only,
                ..Default::default()
            };
            let flags = if outputs.mold_only.is_empty() {
                Vec::new()
            } else {
                vec!["--only".to_string(), outputs.mold_only.join(",")]
            };
            compile(&spec, &out, &solve, solve.options(), &outputs, false, Fea::Off, Run { command: "mold", flags })
        }
        Command::Eval { spec, define } => eval(&spec, &define),
        Command::Materials => {
            print!("{}", softbot::semantic::materials::table());
            ExitCode::SUCCESS
        }
        Command::Report { report, out } => report_html(&report, out.as_deref()),
        Command::Batch { spec, input, threads, timings, method } => {
            batch(&spec, input.as_deref(), threads, timings, method)
        }
    }
}

/// `softbot batch`: exit 0 when every job met its targets, 3 when one did not, 1 when a line
/// was bad (or the spec is invalid), 2 when a file cannot be read, 130 on Ctrl-C.
fn batch(path: &Path, input: Option<&Path>, threads: usize, timings: bool, method: MethodArg) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let mut batch = match softbot::batch::Batch::new(&path.display().to_string(), &text) {
        Ok(b) => b,
        Err(rendered) => {
            eprint!("{rendered}");
            return ExitCode::from(1);
        }
    };
    eprint!("{}", batch.warnings());
    batch.options = softbot::batch::options(method.method());
    batch.timings = timings;
    let (reader, source): (Box<dyn std::io::BufRead + Send>, String) = match input {
        None => (Box::new(std::io::BufReader::new(std::io::stdin())), "stdin".into()),
        Some(file) => match std::fs::File::open(file) {
            Ok(f) => (Box::new(std::io::BufReader::new(f)), file.display().to_string()),
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", file.display());
                return ExitCode::from(2);
            }
        },
    };
    softbot::fea::tools::install_interrupt_handler();
    let stop = softbot::fea::tools::interrupted;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let done = match softbot::batch::stream(&batch, reader, &source, &mut out, threads, &stop) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: batch input or output failed: {e}");
            return ExitCode::from(2);
        }
    };
    eprintln!(
        "softbot batch: {} lines written, {} met their targets, {} not, {} errors{}",
        done.written,
        done.met,
        done.written - done.met - done.failed,
        done.failed,
        if done.interrupted { "; interrupted: the lines after those were not run" } else { "" }
    );
    if done.interrupted {
        ExitCode::from(130)
    } else if done.failed > 0 {
        ExitCode::from(1)
    } else if done.met < done.written {
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    }
}

/// `softbot report REPORT.json [-o PAGE.html]`.
fn report_html(path: &Path, out: Option<&Path>) -> ExitCode {
    let text = match std::fs::read(path).map(String::from_utf8) {
        Ok(Ok(t)) => t,
        Ok(Err(_)) => {
            eprintln!("error: {} is not UTF-8 text, so not a report.json", path.display());
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let page = match softbot::emit::html::page_from_file(&path.display().to_string(), &text) {
        Ok(p) => p,
        Err(d) => {
            eprint!("{}", d.render(color()));
            return ExitCode::from(1);
        }
    };
    let out = out.map_or_else(|| path.with_file_name("report.html"), Path::to_path_buf);
    if let Err(e) = softbot::emit::write_atomic(&out, page.as_bytes()) {
        eprintln!("error: cannot write {}: {e}", out.display());
        return ExitCode::from(2);
    }
    println!("wrote {}", out.display());
    ExitCode::SUCCESS
}

/// Read, decode and check a spec; on failure print the diagnostics and return the exit code.
fn load(path: &Path, define: &[String]) -> Result<(softbot::model::Model, softbot::diagnostic::SourceMap), ExitCode> {
    let text = read(path)?;
    let checked = frontend::check(&path.display().to_string(), &text, define);
    eprint!("{}", checked.render(color()));
    match checked.model {
        Some(model) if !checked.has_errors() => Ok((model, checked.sources)),
        _ => Err(ExitCode::from(1)),
    }
}

/// Whether and how `compile` runs the FEA.
enum Fea {
    Off,
    Verify(FeaArgs),
    Loop(FeaArgs),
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

/// A `--smooth` radius: a positive length with its unit (`1.5mm`), in m.
fn parse_radius(text: &str) -> Result<f64, String> {
    match softbot::semantic::eval_fixed(text) {
        Ok((v, dim)) if dim == softbot::model::Dim::LENGTH && v > 0.0 && v.is_finite() => Ok(v),
        Ok((_, dim)) if dim == softbot::model::Dim::LENGTH => Err("the radius must be positive".to_string()),
        Ok(_) => Err("expected a length with its unit, e.g. --smooth 1.5mm".to_string()),
        Err(e) => Err(format!("{} (expected a length, e.g. --smooth 1.5mm)", e.message)),
    }
}

#[allow(clippy::too_many_arguments)]
fn compile(
    path: &Path,
    out: &Path,
    args: &SolveArgs,
    solve: softbot::solve::Options,
    outputs: &softbot::emit::outputs::OutputOptions,
    timings: bool,
    fea: Fea,
    run: Run,
) -> ExitCode {
    match frontend::sweep::grid(&args.define) {
        Ok(Some(_)) if !matches!(fea, Fea::Off) || outputs.molds => {
            eprintln!("error: a sweep (-D NAME=LO..HI:N) runs with `compile` (no --fea, --mold) and `eval` only");
            return ExitCode::from(2);
        }
        Ok(Some(grid)) => return sweep(path, &grid, Some((args, &solve))),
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
    if let Some(radius) = outputs.smooth {
        softbot::smoothing::apply(&model, &mut compiled, radius, &options);
    }
    // Later stages read a free segment length at its solved value.
    let model = model.at_solution(&softbot::emit::outputs::designs(&model, &compiled));
    print!("{}", softbot::emit::table::table(&compiled.report, &compiled.seconds));
    for s in &compiled.report.segments {
        if let Some(smooth) = &s.smooth {
            print!("\n{}", softbot::emit::smooth::table(&s.name, smooth));
        }
    }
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

/// `-D NAME=LO..HI:N`: check (and with `solve`, solve) every point of the grid in turn and print
/// one row per point; no files are written (compile one point with plain `-D`s for its files).
/// Exit 1 when a point's spec is invalid, 3 when a point misses a target, else 0.
fn sweep(path: &Path, grid: &frontend::sweep::Grid, solve: Option<(&SolveArgs, &softbot::solve::Options)>) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let mut targets = Vec::new();
    if let Some((args, _)) = solve {
        for t in &args.targets {
            match softbot::compile::parse_target(t) {
                Ok(o) => targets.push(o),
                Err(e) => {
                    let d = softbot::diagnostic::Diagnostics::new(format!("--target {t}"), t.clone(), vec![e]);
                    eprint!("{}", d.render(color()));
                    return ExitCode::from(1);
                }
            }
        }
    }
    let name = path.display().to_string();
    let mut rows = Vec::new();
    for (_, defines) in &grid.points {
        let checked = frontend::check(&name, &text, defines);
        eprint!("{}", checked.render(color()));
        let row = match checked.model {
            Some(model) if !checked.has_errors() => Some(match solve {
                Some((_, options)) => {
                    let options =
                        softbot::compile::CompileOptions { solve: *options, targets: targets.clone(), timings: false };
                    softbot::compile::compile(&model, &name, &options, &mut |_, _, _| {}).report
                }
                None => softbot::compile::evaluate(&model, &name),
            }),
            _ => None,
        };
        rows.push(row);
    }
    print!("{}", frontend::sweep::table(grid, &rows));
    if rows.iter().any(Option::is_none) {
        ExitCode::from(1)
    } else if solve.is_some()
        && !rows.iter().flatten().all(|r| r.segments.iter().all(|s| s.met) && r.body.iter().all(|b| b.joints_ok))
    {
        eprintln!("softbot: some points of the sweep miss a target (the rows marked `no`)");
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    }
}

fn eval(path: &Path, define: &[String]) -> ExitCode {
    match frontend::sweep::grid(define) {
        Ok(Some(grid)) => return sweep(path, &grid, None),
        Ok(None) => {}
        Err(d) => {
            eprint!("{}", d.render(color()));
            return ExitCode::from(1);
        }
    }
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

    /// A one-line status of the FEA on stderr (a terminal), updated from any thread; on a
    /// non-terminal, each new stage is printed once as a plain line.
    pub struct Spinner {
        bar: Option<indicatif::ProgressBar>,
        last: std::sync::Mutex<String>,
    }

    impl Spinner {
        pub fn new() -> Spinner {
            let bar = std::io::stderr().is_terminal().then(|| {
                let b = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
                b.enable_steady_tick(Duration::from_millis(200));
                b
            });
            Spinner { bar, last: std::sync::Mutex::new(String::new()) }
        }
        pub fn set(&self, segment: &str, status: &str) {
            let line = format!("FEA {segment}: {status}");
            match &self.bar {
                Some(b) => b.set_message(line),
                None => {
                    // Without a terminal, print stage changes only (not the running seconds).
                    let stage = line.split(" (").next().unwrap_or(&line).to_string();
                    let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
                    if *last != stage {
                        eprintln!("{stage}");
                        *last = stage;
                    }
                }
            }
        }
        pub fn finish(&self) {
            if let Some(b) = &self.bar {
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
    if define.iter().any(|d| frontend::sweep::is_sweep(d)) {
        eprintln!(
            "error: a sweep (-D NAME=LO..HI:N) runs with `compile` and `eval`; `check` takes plain -D NAME=VALUE"
        );
        return ExitCode::from(2);
    }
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

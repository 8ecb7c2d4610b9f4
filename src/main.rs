//! The `softbot` command line: a thin shell over the library's stages. Each command is a module
//! of [`cli`]; this file parses the arguments and hands them to it.
//!
//! Exit codes: 0 success, 1 invalid spec, or a solved design whose solid cannot be built
//! (diagnostics on stderr), 2 usage error or unreadable file, 3 targets not met or constraints
//! unsatisfiable (the best design is still written; for `--fea-loop` also: the FEA stiffness
//! did not converge to its target), 4 the FEA could not run (gmsh or ccx missing or failing),
//! 5 `verify` (or `compile --fea`): every target met, but k_axial by FEA misses its target by
//! more than the target's tolerance, 130 interrupted by Ctrl-C.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "softbot", version, about = "Compile a soft-robot design spec (.softbot) into a manufacturable body")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a spec and print a summary of its segments, prisms, variables, constraints and targets.
    Check(cli::check::Args),
    /// Solve every segment for its targets, print the table, and write OUTDIR/report.json and,
    /// per segment and body, NAME.stl, NAME.glb, NAME.scad and NAME.py (CadQuery → STEP).
    Compile(cli::compile::Args),
    /// Solve every segment, then verify its stiffness by FEA (gmsh + CalculiX): k_FEA beside the
    /// closed forms and the target; report.json and the FEA files in OUTDIR.
    Verify(cli::verify::Args),
    /// Solve every segment, then write a two-part casting mold of every segment and body:
    /// per part NAME.mold.PART.{stl,glb,scad} laid flat for printing, NAME.mold.glb assembled,
    /// and report.json with the silicone to mix.
    Mold(cli::mold::Args),
    /// Solve many jobs for one spec in parallel: JSON lines on stdin (or --input), e.g.
    /// {"id": "a", "params": {"E": "0.4MPa"}, "targets": {"mass": "19.5g"}, "seed": 0, "starts": 16};
    /// one JSON line per job on stdout, in input order (docs/python.md).
    Batch(cli::batch::Args),
    /// Print the quantities at the spec's fixed and start values, without solving.
    Eval(cli::eval::Args),
    /// List the built-in materials (`material = NAME;` with no definition) and their sources.
    Materials,
    /// Draw report.html from a report.json (of `compile`, `verify` or `mold`): drawings,
    /// tables and plots in one self-contained file.
    Report(cli::report::Args),
    /// Print a spec in canonical form (comments kept).
    Fmt(cli::fmt::Args),
}

fn main() -> ExitCode {
    let outcome = match Cli::parse().command {
        Command::Check(args) => cli::check::run(args),
        Command::Compile(args) => cli::compile::run(args),
        Command::Verify(args) => cli::verify::run(args),
        Command::Mold(args) => cli::mold::run(args),
        Command::Batch(args) => cli::batch::run(args),
        Command::Eval(args) => cli::eval::run(args),
        Command::Materials => cli::materials::run(),
        Command::Report(args) => cli::report::run(args),
        Command::Fmt(args) => cli::fmt::run(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}

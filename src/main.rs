//! The `softbot` command line: a thin shell over the library's stages.
//!
//! Exit codes: 0 success, 1 invalid spec (diagnostics on stderr), 2 usage error or
//! unreadable file.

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

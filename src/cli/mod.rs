//! The `softbot` command line, one module per command; [`flags`] holds the flags several
//! commands share and [`progress`] the progress shown on stderr. Each command reads its input,
//! calls the library's stages, prints what they return, and says how the run ended.

pub mod batch;
pub mod check;
pub mod compile;
pub mod eval;
pub mod flags;
pub mod fmt;
pub mod materials;
pub mod mold;
pub mod progress;
pub mod report;
mod solve;
mod sweep;
pub mod verify;

use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

use softbot::frontend;

/// Whether diagnostics on stderr are coloured: a terminal, and no `NO_COLOR`.
pub fn color() -> bool {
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

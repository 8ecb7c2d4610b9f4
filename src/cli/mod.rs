//! The `softbot` command line, one module per command; [`flags`] holds the flags several
//! commands share and [`progress`] the progress shown on stderr. Each command reads its input,
//! has the library check the user's names and values and run its stages, prints what they
//! return, and ends in an [`Outcome`]: success, or a [`Failure`] with its exit code and the
//! diagnostics saying why, which `main` renders (every error the CLI reports is a diagnostic).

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

use softbot::diagnostic::{Diagnostics, Error, ErrorKind, SourceMap, Warned};
use softbot::frontend;
use softbot::model::Model;

/// How a run ended, as its exit code (README.md, "Exit codes").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// An invalid spec or input, a solid that cannot be built or molded, a bad batch line.
    Invalid = 1,
    /// A usage error, or a file that cannot be read or written.
    Usage = 2,
    /// Targets not met within their tolerances, or constraints that cannot all hold.
    NotMet = 3,
    /// The FEA could not run (gmsh or ccx missing or failing).
    Tool = 4,
    /// Every target met by the closed forms, but k_axial by FEA misses its target.
    FeaOffTarget = 5,
    /// Stopped by Ctrl-C.
    Interrupted = 130,
}

/// A run that did not succeed: its exit code, and the diagnostics saying why (none when the
/// command has shown them already, e.g. a sweep's per-point diagnostics or a batch's lines).
#[derive(Debug)]
pub struct Failure {
    pub exit: Exit,
    pub diagnostics: Vec<Diagnostics>,
}

impl Failure {
    pub fn new(exit: Exit, diagnostics: Vec<Diagnostics>) -> Failure {
        Failure { exit, diagnostics }
    }
    /// Errors about no place in a source (a file, a flag, a missed target).
    pub fn unplaced(exit: Exit, errors: Vec<Error>) -> Failure {
        Failure::new(exit, vec![Diagnostics::unplaced(errors)])
    }
    /// The run ends with `exit`; what went wrong is on stderr or stdout already.
    pub fn shown(exit: Exit) -> Failure {
        Failure::new(exit, Vec::new())
    }
    /// The exit code, after rendering the diagnostics on stderr.
    pub fn report(self) -> ExitCode {
        warn(&self.diagnostics);
        ExitCode::from(self.exit as u8)
    }
}

/// What a command returns.
pub type Outcome = Result<(), Failure>;

/// Whether diagnostics on stderr are coloured: a terminal, and no `NO_COLOR`.
pub fn color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Render diagnostics on stderr: warnings as a run goes, a [`Failure`]'s at its end.
fn warn(diagnostics: &[Diagnostics]) {
    for d in diagnostics {
        eprint!("{}", d.render(color()));
    }
}

/// A file that cannot be read: exit 2.
fn unreadable(path: &Path, e: &std::io::Error) -> Failure {
    let error = Error::unplaced(ErrorKind::Io, format!("cannot read {}: {e}", path.display()))
        .hint("check the path, and that it is a file you may read");
    Failure::unplaced(Exit::Usage, vec![error])
}

/// A file or folder that cannot be written: exit 2.
fn unwritable(what: &str, path: &Path, e: &std::io::Error) -> Failure {
    let error = Error::unplaced(ErrorKind::Io, format!("cannot {what} {}: {e}", path.display()))
        .hint("check that the folder exists (or can be made) and that you may write to it");
    Failure::unplaced(Exit::Usage, vec![error])
}

/// Bad input besides the spec, found by [`softbot::input`]: exit `exit`.
fn bad_input(exit: Exit) -> impl FnOnce(Error) -> Failure {
    move |e| Failure::unplaced(exit, vec![e])
}

/// Read and decode a spec.
fn read(path: &Path) -> Result<String, Failure> {
    let bytes = std::fs::read(path).map_err(|e| unreadable(path, &e))?;
    frontend::decode(&path.display().to_string(), &bytes).map_err(|d| Failure::new(Exit::Invalid, vec![d]))
}

/// Read, decode and check a spec: the model and its sources with the warnings, or why not.
fn analyse(path: &Path, define: &[String]) -> Result<Warned<frontend::Valid, Diagnostics>, Failure> {
    let text = read(path)?;
    frontend::check(&path.display().to_string(), &text, define)
        .into_valid()
        .map_err(|diagnostics| Failure::new(Exit::Invalid, diagnostics))
}

/// [`analyse`], its warnings printed.
fn load(path: &Path, define: &[String]) -> Result<(Model, SourceMap), Failure> {
    let Warned { output, warnings } = analyse(path, define)?;
    warn(&warnings);
    Ok((output.model, output.sources))
}

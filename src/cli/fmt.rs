//! `softbot fmt SPEC [--check | --write]`: print a spec in canonical form (comments kept).

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Do not print; exit with 1 if the file is not in canonical form.
    #[arg(long)]
    check: bool,
    /// Rewrite the file in place (atomically).
    #[arg(long, conflicts_with = "check")]
    write: bool,
}

pub fn run(args: Args) -> ExitCode {
    let Args { spec: path, check, write } = args;
    let text = match super::read(&path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let (file, errors) = softbot::syntax::parse(&text);
    if errors.iter().any(|e| e.is_error()) {
        let d = softbot::diagnostic::Diagnostics::new(path.display().to_string(), text, errors);
        eprint!("{}", d.render(super::color()));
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
        if let Err(e) = softbot::emit::write_atomic(&path, formatted.as_bytes()) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
        return ExitCode::SUCCESS;
    }
    print!("{formatted}");
    ExitCode::SUCCESS
}

//! `softbot fmt SPEC [--check | --write]`: print a spec in canonical form (comments kept).

use std::path::PathBuf;

use softbot::diagnostic::Diagnostics;

use super::{Exit, Failure, Outcome};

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

pub fn run(args: Args) -> Outcome {
    let path = &args.spec;
    let text = super::read(path)?;
    let (file, errors) = softbot::syntax::parse(&text);
    if errors.iter().any(|e| e.is_error()) {
        return Err(Failure::new(Exit::Invalid, vec![Diagnostics::new(path.display().to_string(), text, errors)]));
    }
    let formatted = softbot::syntax::format(&file, &text);
    if args.check {
        if formatted == text {
            return Ok(());
        }
        // Not an error but the check's answer, in the form formatters print it.
        eprintln!("{} is not in canonical form (run `softbot fmt --write {}`)", path.display(), path.display());
        return Err(Failure::shown(Exit::Invalid));
    }
    if args.write {
        return softbot::emit::write_atomic(path, formatted.as_bytes())
            .map_err(|e| super::unwritable("write", path, &e));
    }
    print!("{formatted}");
    Ok(())
}

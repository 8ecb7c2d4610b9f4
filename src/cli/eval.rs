//! `softbot eval SPEC [-D ...]`: the quantities at the spec's fixed and start values, without
//! solving; `-D NAME=LO..HI:N` evaluates every point of a grid.

use std::path::PathBuf;
use std::process::ExitCode;

use softbot::frontend;

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Override a top-level parameter (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    define: Vec<String>,
}

pub fn run(args: Args) -> ExitCode {
    let Args { spec: path, define } = args;
    match frontend::sweep::grid(&define) {
        Ok(Some(grid)) => return super::sweep::run(&path, &grid, None),
        Ok(None) => {}
        Err(d) => {
            eprint!("{}", d.render(super::color()));
            return ExitCode::from(1);
        }
    }
    let (model, _) = match super::load(&path, &define) {
        Ok(m) => m,
        Err(code) => return code,
    };
    let report = softbot::compile::evaluate(&model, &path.display().to_string());
    print!("{}", softbot::emit::table::table(&report, &[]));
    ExitCode::SUCCESS
}

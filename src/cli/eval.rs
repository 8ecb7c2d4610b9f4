//! `softbot eval SPEC [-D ...]`: the quantities at the spec's fixed and start values, without
//! solving; `-D NAME=LO..HI:N` evaluates every point of a grid.

use std::path::PathBuf;

use softbot::frontend;

use super::{Exit, Failure, Outcome};

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Override a top-level parameter (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    define: Vec<String>,
}

pub fn run(args: Args) -> Outcome {
    let path = &args.spec;
    if let Some(grid) = frontend::sweep::grid(&args.define).map_err(|d| Failure::new(Exit::Invalid, vec![d]))? {
        return super::sweep::run(path, &grid, None);
    }
    let (model, _) = super::load(path, &args.define)?;
    let report = softbot::compile::evaluate(&model, &path.display().to_string());
    print!("{}", softbot::emit::table::table(&report, &[]));
    Ok(())
}

//! `softbot check SPEC [-D NAME=VALUE]... [--json]`: check a spec and print its summary, or
//! the resolved model as JSON.

use std::path::PathBuf;

use super::{Exit, Outcome};

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Override a top-level parameter, e.g. -D Lga=20mm (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    define: Vec<String>,
    /// Print the resolved model as JSON instead of the summary.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Outcome {
    softbot::input::plain_defines(&args.define, "check").map_err(super::bad_input(Exit::Usage))?;
    let (model, _) = super::load(&args.spec, &args.define)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&model).expect("the model serializes"));
    } else {
        print!("{}", softbot::emit::summary::summary(&model, &args.spec.display().to_string()));
    }
    Ok(())
}

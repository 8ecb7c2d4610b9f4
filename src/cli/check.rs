//! `softbot check SPEC [-D NAME=VALUE]... [--json]`: check a spec and print its summary, or
//! the resolved model as JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use softbot::frontend;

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

pub fn run(args: Args) -> ExitCode {
    let Args { spec: path, define, json } = args;
    if define.iter().any(|d| frontend::sweep::is_sweep(d)) {
        eprintln!(
            "error: a sweep (-D NAME=LO..HI:N) runs with `compile` and `eval`; `check` takes plain -D NAME=VALUE"
        );
        return ExitCode::from(2);
    }
    let text = match super::read(&path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let name = path.display().to_string();
    let checked = frontend::check(&name, &text, &define);
    eprint!("{}", checked.render(super::color()));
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

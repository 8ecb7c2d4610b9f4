//! Use softbot as a library: parse and check a spec, then print each segment's free design
//! variables with their bounds, in millimetres.
//!
//! ```sh
//! cargo run --example free_variables -- specs/flexible_hitch.softbot
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: free_variables SPEC.softbot");
        return ExitCode::from(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("cannot read {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let checked = softbot::frontend::check(&path, &text, &[]);
    let Some(model) = checked.model else {
        eprint!("{}", checked.render(false));
        return ExitCode::from(1);
    };
    for segment in &model.segments {
        println!("segment {}: {} free variables", segment.name, segment.variables.len());
        for (i, v) in segment.variables.iter().enumerate() {
            println!(
                "  x[{i}] {:<12} {:>7.3} .. {:<7.3} mm (start {:.3})",
                v.name,
                v.min * 1e3,
                v.max * 1e3,
                v.start * 1e3
            );
        }
    }
    ExitCode::SUCCESS
}

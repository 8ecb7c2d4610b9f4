//! `-D NAME=LO..HI:N` on `compile` and `eval`: check (and for `compile`, solve) every point of
//! the grid in turn and print one row per point; no files are written (compile one point with
//! plain `-D`s for its files). Exit 1 when a point's spec is invalid, 3 when a point misses a
//! target, else 0.

use std::path::Path;

use softbot::diagnostic::{Error, ErrorKind};
use softbot::frontend;

use super::flags::SolveArgs;
use super::{Exit, Failure, Outcome};

pub fn run(
    path: &Path,
    grid: &frontend::sweep::Grid,
    solve: Option<(&SolveArgs, &softbot::solve::Options)>,
) -> Outcome {
    let text = super::read(path)?;
    let targets = match solve {
        Some((args, _)) => softbot::input::targets(&args.targets).map_err(|d| Failure::new(Exit::Invalid, vec![d]))?,
        None => Vec::new(),
    };
    let name = path.display().to_string();
    let mut rows = Vec::new();
    for (_, defines) in &grid.points {
        let checked = frontend::check(&name, &text, defines);
        super::warn(&checked.diagnostics);
        let row = match checked.model {
            Some(model) if !checked.has_errors() => Some(match solve {
                Some((_, options)) => {
                    let options =
                        softbot::compile::CompileOptions { solve: *options, targets: targets.clone(), timings: false };
                    softbot::compile::compile(&model, &name, &options, &mut |_, _, _| {}).report
                }
                None => softbot::compile::evaluate(&model, &name),
            }),
            _ => None,
        };
        rows.push(row);
    }
    print!("{}", frontend::sweep::table(grid, &rows));
    if rows.iter().any(Option::is_none) {
        // Each invalid point's diagnostics are above its row.
        Err(Failure::shown(Exit::Invalid))
    } else if solve.is_some()
        && !rows.iter().flatten().all(|r| r.segments.iter().all(|s| s.met) && r.body.iter().all(|b| b.joints_ok))
    {
        let e = Error::unplaced(ErrorKind::Target, "some points of the sweep miss a target (the rows marked `no`)")
            .hint("compile one of those points with plain -D NAME=VALUE to see which targets miss and why");
        Err(Failure::unplaced(Exit::NotMet, vec![e]))
    } else {
        Ok(())
    }
}

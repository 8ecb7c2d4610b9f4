//! `-D NAME=LO..HI:N` on `compile` and `eval`: check (and for `compile`, solve) every point of
//! the grid in turn and print one row per point; no files are written (compile one point with
//! plain `-D`s for its files). Exit 1 when a point's spec is invalid, 3 when a point misses a
//! target, else 0.

use std::path::Path;
use std::process::ExitCode;

use softbot::frontend;

use super::flags::SolveArgs;

pub fn run(
    path: &Path,
    grid: &frontend::sweep::Grid,
    solve: Option<(&SolveArgs, &softbot::solve::Options)>,
) -> ExitCode {
    let text = match super::read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let mut targets = Vec::new();
    if let Some((args, _)) = solve {
        for t in &args.targets {
            match softbot::compile::parse_target(t) {
                Ok(o) => targets.push(o),
                Err(e) => {
                    let d = softbot::diagnostic::Diagnostics::new(format!("--target {t}"), t.clone(), vec![e]);
                    eprint!("{}", d.render(super::color()));
                    return ExitCode::from(1);
                }
            }
        }
    }
    let name = path.display().to_string();
    let mut rows = Vec::new();
    for (_, defines) in &grid.points {
        let checked = frontend::check(&name, &text, defines);
        eprint!("{}", checked.render(super::color()));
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
        ExitCode::from(1)
    } else if solve.is_some()
        && !rows.iter().flatten().all(|r| r.segments.iter().all(|s| s.met) && r.body.iter().all(|b| b.joints_ok))
    {
        eprintln!("softbot: some points of the sweep miss a target (the rows marked `no`)");
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    }
}

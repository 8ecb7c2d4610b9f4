//! `softbot materials`: the built-in material library.

use std::process::ExitCode;

pub fn run() -> ExitCode {
    print!("{}", softbot::semantic::materials::table());
    ExitCode::SUCCESS
}

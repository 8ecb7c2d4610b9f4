//! `softbot materials`: the built-in material library.

pub fn run() -> super::Outcome {
    print!("{}", softbot::semantic::materials::table());
    Ok(())
}

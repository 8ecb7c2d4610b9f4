//! `softbot verify SPEC [-o OUTDIR]`: solve every segment, then verify its stiffness by FEA
//! (gmsh + CalculiX): k_FEA beside the closed forms and the target.

use std::path::PathBuf;

use super::flags::{FeaArgs, SolveArgs};
use super::solve::{Fea, Job, Run};

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", value_name = "OUTDIR", default_value = "softbot-out")]
    out: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    /// Record solve and FEA times in report.json.
    #[arg(long)]
    timings: bool,
    #[command(flatten)]
    fea_args: FeaArgs,
}

pub fn run(args: Args) -> super::Outcome {
    let Args { spec, out, solve, timings, fea_args } = args;
    let outputs = softbot::emit::outputs::OutputOptions {
        formats: vec![softbot::emit::outputs::Format::Json],
        ..Default::default()
    };
    let run = Run { command: "verify", flags: fea_args.flags(false) };
    super::solve::run(Job {
        path: &spec,
        out: &out,
        args: &solve,
        solve: solve.options(),
        outputs: &outputs,
        timings,
        fea: Fea::Verify(fea_args),
        run,
        smooth: None,
    })
}

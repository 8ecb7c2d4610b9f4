//! `softbot mold SPEC -o OUTDIR [--only NAME,...]`: solve every segment, then write report.json
//! and a two-part casting mold of every segment and body (docs/molds.md).

use std::path::PathBuf;

use super::flags::SolveArgs;
use super::solve::{Fea, Job, Run};

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", value_name = "OUTDIR")]
    out: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    /// Write ASCII STL instead of binary.
    #[arg(long)]
    stl_ascii: bool,
    /// Mold only these segments or bodies, comma-separated (default: every one).
    #[arg(long, value_delimiter = ',', value_name = "NAME")]
    only: Vec<String>,
    /// Mold the smooth body (docs/smoothing.md, docs/molds.md): round every edge to at most
    /// RADIUS (e.g. 1.5mm), re-solve so the smooth solid meets the targets, and cast that.
    #[arg(long, value_name = "RADIUS")]
    smooth: Option<String>,
}

pub fn run(args: Args) -> super::Outcome {
    let Args { spec, out, solve, stl_ascii, only, smooth } = args;
    let smooth = smooth
        .as_deref()
        .map(softbot::input::smooth_radius)
        .transpose()
        .map_err(super::bad_input(super::Exit::Usage))?;
    let outputs = softbot::emit::outputs::OutputOptions {
        formats: vec![softbot::emit::outputs::Format::Json],
        stl_ascii,
        molds: true,
        mold_only: only,
        ..Default::default()
    };
    let mut flags =
        if outputs.mold_only.is_empty() { Vec::new() } else { vec!["--only".to_string(), outputs.mold_only.join(",")] };
    flags.extend(smooth.map(|r| format!("--smooth={}mm", r * 1e3)));
    super::solve::run(Job {
        path: &spec,
        out: &out,
        args: &solve,
        solve: solve.options(),
        outputs: &outputs,
        timings: false,
        fea: Fea::Off,
        run: Run { command: "mold", flags },
        smooth,
    })
}

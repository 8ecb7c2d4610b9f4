//! `softbot compile SPEC -o OUTDIR`: solve every segment for its targets, print the table, and
//! write report.json and the outputs asked for (`--format`), with `--mold` the molds, with
//! `--fea` / `--fea-loop` the FEA's check or its matching.

use std::path::PathBuf;

use super::flags::{FeaArgs, MethodArg, SimulationArgs, SolveArgs};
use super::solve::{Fea, Job, Run};
use super::{Exit, Outcome};

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", value_name = "OUTDIR")]
    out: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    /// Outputs to write, comma-separated: stl, glb, scad, py, json, html, mjcf (MuJoCo; default:
    /// all but mjcf).
    #[arg(long, value_delimiter = ',', default_value = "stl,glb,scad,py,json,html")]
    format: Vec<String>,
    #[command(flatten)]
    simulation: SimulationArgs,
    /// Write ASCII STL instead of binary.
    #[arg(long)]
    stl_ascii: bool,
    /// Add the voids to the GLB files as translucent geometry.
    #[arg(long)]
    debug_voids: bool,
    /// Also write a two-part casting mold of every segment and body (see `softbot mold`).
    #[arg(long)]
    mold: bool,
    /// Cut the SMA anchors' holes into the meshes and the scripts.
    #[arg(long)]
    anchor_holes: bool,
    /// Record solve times in report.json (they make reports differ from run to run).
    #[arg(long)]
    timings: bool,
    /// Optimizer: gauss-newton (default; SLSQP when a constraint is nonlinear) or slsqp.
    #[arg(long, value_enum, default_value = "gauss-newton")]
    method: MethodArg,
    /// Verify each solved segment's stiffness by FEA (gmsh + CalculiX); files in OUTDIR/fea.
    #[arg(long)]
    fea: bool,
    /// Match k_axial by FEA: re-solve with the target corrected by k_FEA / k_model until the
    /// FEA stiffness is within --fea-loop-tolerance of the target.
    #[arg(long)]
    fea_loop: bool,
    #[command(flatten)]
    fea_args: FeaArgs,
    /// Smooth bodies (docs/smoothing.md): round every edge to at most RADIUS (e.g. 1.5mm),
    /// re-solve so the smooth solid meets the targets, and write it as the STL and GLB.
    #[arg(long, value_name = "RADIUS")]
    smooth: Option<String>,
}

pub fn run(args: Args) -> Outcome {
    let Args {
        spec,
        out,
        solve: solve_args,
        format,
        timings,
        method,
        stl_ascii,
        debug_voids,
        mold,
        anchor_holes,
        fea,
        fea_loop,
        fea_args,
        simulation,
        smooth,
    } = args;
    let smooth =
        smooth.as_deref().map(softbot::input::smooth_radius).transpose().map_err(super::bad_input(Exit::Usage))?;
    let simulation = softbot::input::simulation(&simulation.settings()).map_err(super::bad_input(Exit::Usage))?;
    let solve = softbot::solve::Options { method: method.method(), ..solve_args.options() };
    let formats = softbot::input::formats(&format).map_err(super::bad_input(Exit::Usage))?;
    let outputs = softbot::emit::outputs::OutputOptions {
        formats,
        stl_ascii,
        debug_voids,
        anchor_holes,
        molds: mold,
        mold_only: Vec::new(),
        simulation,
    };
    let run = Run {
        command: "compile",
        flags: [
            (method.method() == softbot::solve::Method::Slsqp)
                .then(|| vec!["--method".to_string(), "slsqp".to_string()]),
            mold.then(|| vec!["--mold".to_string()]),
            anchor_holes.then(|| vec!["--anchor-holes".to_string()]),
            fea.then(|| vec!["--fea".to_string()]),
            fea_loop.then(|| vec!["--fea-loop".to_string()]),
            smooth.map(|r| vec![format!("--smooth={}mm", r * 1e3)]),
        ]
        .into_iter()
        .flatten()
        .flatten()
        .chain(if fea || fea_loop { fea_args.flags(fea_loop) } else { Vec::new() })
        .collect(),
    };
    let fea = if fea_loop {
        Fea::Loop(fea_args)
    } else if fea {
        Fea::Verify(fea_args)
    } else {
        Fea::Off
    };
    super::solve::run(Job {
        path: &spec,
        out: &out,
        args: &solve_args,
        solve,
        outputs: &outputs,
        timings,
        fea,
        run,
        smooth,
    })
}

//! `softbot batch SPEC [--input FILE] [-j N]`: solve many jobs of one spec on every core, one
//! JSON line per job on stdout, in input order (docs/python.md).
//!
//! Exit 0 when every job met its targets, 3 when one did not, 1 when a line was bad (or the
//! spec is invalid), 2 when a file cannot be read, 130 on Ctrl-C.

use std::path::PathBuf;
use std::process::ExitCode;

use super::flags::MethodArg;

#[derive(clap::Args)]
pub struct Args {
    spec: PathBuf,
    /// Read the jobs from FILE instead of stdin.
    #[arg(long, value_name = "FILE")]
    input: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(short = 'j', long, default_value_t = 0)]
    threads: usize,
    /// Add each job's wall-clock seconds to its line.
    #[arg(long)]
    timings: bool,
    /// Optimizer: gauss-newton (default; SLSQP when a constraint is nonlinear) or slsqp.
    #[arg(long, value_enum, default_value = "gauss-newton")]
    method: MethodArg,
}

pub fn run(args: Args) -> ExitCode {
    let path = &args.spec;
    let text = match super::read(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let mut batch = match softbot::batch::Batch::new(&path.display().to_string(), &text) {
        Ok(b) => b,
        Err(rendered) => {
            eprint!("{rendered}");
            return ExitCode::from(1);
        }
    };
    eprint!("{}", batch.warnings());
    batch.options = softbot::batch::options(args.method.method());
    batch.timings = args.timings;
    let (reader, source): (Box<dyn std::io::BufRead + Send>, String) = match &args.input {
        None => (Box::new(std::io::BufReader::new(std::io::stdin())), "stdin".into()),
        Some(file) => match std::fs::File::open(file) {
            Ok(f) => (Box::new(std::io::BufReader::new(f)), file.display().to_string()),
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", file.display());
                return ExitCode::from(2);
            }
        },
    };
    softbot::fea::tools::install_interrupt_handler();
    let stop = softbot::fea::tools::interrupted;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let done = match softbot::batch::stream(&batch, reader, &source, &mut out, args.threads, &stop) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: batch input or output failed: {e}");
            return ExitCode::from(2);
        }
    };
    eprintln!(
        "softbot batch: {} lines written, {} met their targets, {} not, {} errors{}",
        done.written,
        done.met,
        done.written - done.met - done.failed,
        done.failed,
        if done.interrupted { "; interrupted: the lines after those were not run" } else { "" }
    );
    if done.interrupted {
        ExitCode::from(130)
    } else if done.failed > 0 {
        ExitCode::from(1)
    } else if done.met < done.written {
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    }
}

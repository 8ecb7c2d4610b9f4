//! `softbot report REPORT.json [-o PAGE.html]`: draw report.html from a report.json.

use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The report.json to draw.
    report: PathBuf,
    /// The page to write (default: report.html beside the report).
    #[arg(short = 'o', long = "out", value_name = "HTML")]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> ExitCode {
    let path = &args.report;
    let text = match std::fs::read(path).map(String::from_utf8) {
        Ok(Ok(t)) => t,
        Ok(Err(_)) => {
            eprintln!("error: {} is not UTF-8 text, so not a report.json", path.display());
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let page = match softbot::emit::html::page_from_file(&path.display().to_string(), &text) {
        Ok(p) => p,
        Err(d) => {
            eprint!("{}", d.render(super::color()));
            return ExitCode::from(1);
        }
    };
    let out = args.out.unwrap_or_else(|| path.with_file_name("report.html"));
    if let Err(e) = softbot::emit::write_atomic(&out, page.as_bytes()) {
        eprintln!("error: cannot write {}: {e}", out.display());
        return ExitCode::from(2);
    }
    println!("wrote {}", out.display());
    ExitCode::SUCCESS
}

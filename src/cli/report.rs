//! `softbot report REPORT.json [-o PAGE.html]`: draw report.html from a report.json.

use std::path::PathBuf;

use softbot::diagnostic::{Error, ErrorKind};

use super::{Exit, Failure, Outcome};

#[derive(clap::Args)]
pub struct Args {
    /// The report.json to draw.
    report: PathBuf,
    /// The page to write (default: report.html beside the report).
    #[arg(short = 'o', long = "out", value_name = "HTML")]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> Outcome {
    let path = &args.report;
    let bytes = std::fs::read(path).map_err(|e| super::unreadable(path, &e))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        let e = Error::unplaced(ErrorKind::Io, format!("{} is not UTF-8 text, so not a report.json", path.display()))
            .hint("give the report.json that `softbot compile`, `verify` or `mold` wrote");
        Failure::unplaced(Exit::Invalid, vec![e])
    })?;
    let page = softbot::emit::html::page_from_file(&path.display().to_string(), &text)
        .map_err(|d| Failure::new(Exit::Invalid, vec![d]))?;
    let out = args.out.unwrap_or_else(|| path.with_file_name("report.html"));
    softbot::emit::write_atomic(&out, page.as_bytes()).map_err(|e| super::unwritable("write", &out, &e))?;
    println!("wrote {}", out.display());
    Ok(())
}

//! The FEA-vs-closed-form table of docs/physics.md: every bundled spec solved with each
//! stiffness model, its solved design checked by FEA, and both closed forms beside k_FEA.
//!
//! ```sh
//! cargo run --release --example fea_table -- [MAX_LEVEL] [OUTDIR] [SPEC[:E]]...
//! ```
//!
//! Needs gmsh and ccx. Default: levels up to 4 (refinement stops once k changes by < 1 %),
//! OUTDIR /tmp/softbot-fea-table, every spec in specs/ at its own E.

use softbot::compile::{compile, CompileOptions};
use softbot::fea::{self, Options};
use softbot::frontend;
use softbot::model::StiffnessModel;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let max_level: u32 = args.first().and_then(|a| a.parse().ok()).unwrap_or(4);
    let out = std::path::PathBuf::from(args.get(1).cloned().unwrap_or("/tmp/softbot-fea-table".into()));
    let mut runs: Vec<(String, Option<String>)> = args
        .iter()
        .skip(2)
        .map(|a| match a.split_once(':') {
            Some((s, e)) => (s.to_string(), Some(e.to_string())),
            None => (a.clone(), None),
        })
        .collect();
    if runs.is_empty() {
        let mut specs: Vec<String> = std::fs::read_dir("specs")
            .expect("run from the crate root")
            .filter_map(|e| e.ok().map(|e| e.path().display().to_string()))
            .filter(|p| p.ends_with(".softbot"))
            .collect();
        specs.sort();
        runs = specs.into_iter().map(|s| (s, None)).collect();
    }
    fea::tools::install_interrupt_handler();
    println!(
        "| spec | E (MPa) | solved with | segment | k series (N/m) | k series+junction (N/m) | k_FEA (N/m) | level | nodes | k_FEA/k series | k_FEA/k series+junction |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (spec, e) in runs {
        let text = std::fs::read_to_string(&spec).expect("readable spec");
        let defines: Vec<String> = e.iter().map(|e| format!("E={e}")).collect();
        let checked = frontend::check(&spec, &text, &defines);
        let Some(base) = checked.model else {
            eprintln!("{}", checked.render(false));
            continue;
        };
        for model in StiffnessModel::ALL {
            let mut m = base.clone();
            for s in &mut m.segments {
                s.stiffness_model = model;
            }
            let mut c = compile(&m, &spec, &CompileOptions::default(), &mut |_, _, _| {});
            let stem = std::path::Path::new(&spec).file_stem().unwrap().to_string_lossy().into_owned();
            let dir = out.join(format!("{stem}-{}-{}", e.clone().unwrap_or_default(), model.name().replace('+', "_")));
            let options = Options { max_level, ..Options::default() };
            if let Err(errors) = softbot::pipeline::verify_compiled(&m, &mut c, &options, &dir, false, &|_, _| {}) {
                for e in errors {
                    eprintln!("{spec}: {}: {}", e.message, e.hints.join("; "));
                }
                continue;
            }
            let json = serde_json::to_string_pretty(&c.report).expect("serializes");
            let _ = std::fs::write(dir.join("report.json"), json);
            for s in &c.report.segments {
                let Some(f) = &s.fea else { continue };
                let l = &f.levels.last().unwrap().level;
                println!(
                    "| {spec} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {}{} | {} | {:.3} | {:.3} |",
                    f.youngs_modulus * 1e-6,
                    model.name(),
                    s.name,
                    f.closed_form.series.unwrap_or(f64::NAN),
                    f.closed_form.series_junction.unwrap_or(f64::NAN),
                    f.k_axial,
                    l.level,
                    if f.converged { "" } else { " (not converged)" },
                    l.nodes,
                    f.ratio_series.unwrap_or(f64::NAN),
                    f.ratio_series_junction.unwrap_or(f64::NAN),
                );
            }
        }
    }
}

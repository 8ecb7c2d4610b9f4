//! The pipeline, one public function per arrow, each taking and returning plain data:
//!
//! ```text
//! text ─parse→ Parsed ─analyse→ Checked (Model) ─solve→ SolvedDesign ─build_geometry→ Geometry
//!                                                   └─verify→ FEA entries (Vec<Option<FeaReport>>)
//! SolvedDesign (+ FEA entries) ─emit→ Report (report.json) and every output file
//! ```
//!
//! [`compile`] chains parse → analyse → solve → emit for a spec in memory (what a library
//! user or the Python package calls); the CLI calls the arrows one by one to print progress
//! and diagnostics between them. The stages' modules and the order they may depend on each
//! other are in docs/architecture.md; `tests/architecture.rs` enforces that order.

pub mod fea_loop;

use std::path::Path;

use crate::compile::{self, CompileOptions, Compiled};
use crate::diagnostic::Error;
use crate::emit::outputs::{self, OutputError, OutputOptions, Written};
use crate::frontend::{self, Checked, Parsed};
use crate::geometry;
use crate::geometry::stage::{Built, StageOptions};
use crate::model::Model;
use crate::smoothing;
use crate::solve::design::SolvedDesign;

/// Parse: the spec's text (named `name`; imports are read relative to it) → its syntax tree
/// with every import expanded, and the syntax errors.
pub fn parse(name: &str, text: &str) -> Parsed {
    frontend::parse(name, text)
}

/// Analyse: names, units, expressions, symmetry and the check-time warnings → the model (SI,
/// plain data) with every diagnostic, `-D NAME=VALUE` overrides applied.
pub fn analyse(parsed: &Parsed, defines: &[String]) -> Checked {
    frontend::check_parsed(parsed, defines)
}

/// Solve: every segment's design for its targets (`--target` overrides applied), bodies with
/// body targets jointly. `progress(segment or body, done, total)`.
pub fn solve(model: &Model, options: &CompileOptions, progress: &mut dyn FnMut(&str, usize, usize)) -> SolvedDesign {
    compile::solve_lowered(model, &compile::lower(model), options, progress)
}

/// Smooth: re-solve every solved segment so that its smooth solid of radius `radius` (m,
/// `compile --smooth`; else each segment's own `smooth { radius }`) meets the targets
/// (docs/smoothing.md), and render the report again with rough and smooth side by side.
pub fn smooth(
    model: &Model,
    compiled: Compiled,
    radius: Option<f64>,
    spec_name: &str,
    options: &CompileOptions,
) -> Compiled {
    let (mut design, fea) = (compiled.design, compiled.fea);
    smoothing::apply(model, &mut design, radius, options);
    Compiled::with_fea(model, design, fea, spec_name, options.timings)
}

/// Build geometry: the watertight meshes of every solved segment and body, each checked
/// against its closed-form mass properties, and the molds asked for (see
/// [`geometry::stage::build`]).
pub fn build_geometry(model: &Model, design: &SolvedDesign, options: &StageOptions) -> Result<Built, Vec<Error>> {
    geometry::stage::build(&model.at_solution(&design.designs()), &design.designs(), options)
}

/// Verify: the FEA of every solved segment's stiffness (gmsh + CalculiX), files in
/// `out/fea`, each segment's entry returned as a value (`None`: not analysed).
pub fn verify(
    model: &Model,
    design: &SolvedDesign,
    options: &crate::fea::Options,
    out: &Path,
    timings: bool,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Result<Vec<Option<crate::fea::report::FeaReport>>, Vec<Error>> {
    crate::fea::verify(model, &design.segments, options, out, timings, progress)
}

/// [`verify`] a compiled spec: its FEA entries (a segment not analysed keeps the one it had),
/// and the report rendered again with them.
pub fn verify_compiled(
    model: &Model,
    compiled: &mut Compiled,
    options: &crate::fea::Options,
    out: &Path,
    timings: bool,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Result<(), Vec<Error>> {
    let entries = verify(model, &compiled.design, options, out, timings, progress)?;
    let mut fea = std::mem::take(&mut compiled.fea);
    fea.resize(entries.len(), None);
    for (had, entry) in fea.iter_mut().zip(entries) {
        if entry.is_some() {
            *had = entry;
        }
    }
    let (design, spec) = (std::mem::take(&mut compiled.design), compiled.report.spec.clone());
    let seconds = std::mem::take(&mut compiled.seconds);
    *compiled = Compiled { seconds, ..Compiled::with_fea(model, design, fea, &spec, compiled.timings) };
    Ok(())
}

/// Emit, in memory: the report of a solved design (`spec_name` names the spec in it).
pub fn report(model: &Model, design: SolvedDesign, spec_name: &str, timings: bool) -> Compiled {
    Compiled::new(model, design, spec_name, timings)
}

/// Build geometry when an output needs it, then emit to files: every requested output of
/// `compiled` into `out` (see [`outputs::write`]). `spec` names the spec in the scripts.
pub fn emit(
    model: &Model,
    compiled: &Compiled,
    spec: &str,
    out: &Path,
    options: &OutputOptions,
) -> Result<Written, OutputError> {
    let stage = StageOptions {
        build: geometry::BuildOptions { anchor_holes: options.anchor_holes },
        molds: options.molds,
        mold_only: options.mold_only.clone(),
    };
    let needed = options.formats.iter().any(|f| f.needs_geometry()) || options.molds;
    // A smooth segment's files are written at its smooth design, its STL and GLB carry the
    // smooth solid (docs/smoothing.md).
    let smooth = smoothing::any(&compiled.design);
    let designs = if smooth { smoothing::designs(&compiled.design) } else { compiled.designs() };
    let at = model.at_solution(&designs);
    let built = needed.then(|| {
        geometry::stage::build(&at, &designs, &stage).and_then(|mut built| {
            if smooth {
                // Every smooth mesh passes the facet-angle gate before any file is written.
                let recipes = smoothing::recipes(model, &compiled.design, &designs);
                let meshes = smoothing::meshes(&compiled.design, &recipes);
                let sharp = smoothing::check_facets(model, &recipes, &meshes);
                if !sharp.is_empty() {
                    return Err(sharp);
                }
                // The molds cast the smooth solid, not the boxes (docs/molds.md).
                geometry::mold::smooth_molds(model, &mut built.molds, &recipes)?;
                smoothing::substitute(&mut built.geometry, recipes, meshes);
            }
            Ok(built)
        })
    });
    outputs::write(&at, &compiled.report, &designs, built, spec, out, options)
}

/// parse → analyse → solve → emit (in memory): a spec's text to its checked model (with its
/// warnings) and compiled report; no report when the spec has errors.
pub fn compile(name: &str, text: &str, defines: &[String], options: &CompileOptions) -> (Checked, Option<Compiled>) {
    let checked = analyse(&parse(name, text), defines);
    let compiled = checked.model.as_ref().filter(|_| !checked.has_errors()).map(|model| {
        let design = solve(model, options, &mut |_, _, _| {});
        report(model, design, name, options.timings)
    });
    (checked, compiled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_equals_the_arrows_and_the_report_is_rendered_from_the_design() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/flexible_hitch.softbot");
        let text = std::fs::read_to_string(path).unwrap();
        let options = CompileOptions::default();
        let (checked, compiled) = compile(path, &text, &[], &options);
        let compiled = compiled.expect("the flexible hitch checks clean");
        let model = checked.model.expect("a model");
        let design = solve(&model, &options, &mut |_, _, _| {});
        assert_eq!(design.designs(), compiled.designs(), "solving twice gives the same design");
        assert_eq!(report(&model, design, path, false).report, compiled.report);
        for (row, d) in compiled.report.segments.iter().zip(&compiled.design.segments) {
            let values: Vec<f64> = row.variables.iter().map(|v| v.value).collect();
            assert_eq!(values, d.x, "{}: the report's variables are the design's", row.name);
            assert_eq!(row.prisms.len(), d.prisms.len());
            assert_eq!(row.quantities.as_ref().map(|q| q.mass), Some(d.quantities.mass));
            assert!(d.solution().is_some() && d.feasible);
        }
        assert!(compiled.all_met(), "the hitch meets its targets");
        let built = build_geometry(&model, &compiled.design, &StageOptions::default()).unwrap();
        assert_eq!(built.geometry.segments.len(), model.segments.len());
        assert!(built.molds.is_empty() && built.warnings.is_empty(), "the hitch molds");
    }
}

//! report.json assembled from a solved design and its FEA entries: emit's one entry point for
//! the report. Every segment is rendered from its values ([`super::report::segment`]), then every body
//! ([`super::body::bodies`]); nothing is solved or lowered again here.

use super::report::{segment, Report, SegmentReport};
use crate::fea::report::FeaReport;
use crate::model::Model;
use crate::solve::design::SolvedDesign;

/// The report of `design`, a solved design of `model`, with each segment's FEA entry `fea[i]`
/// (`None` or missing: not analysed): the bodies at the solved segment lengths (a free length
/// is solved too). `spec` names the spec; `timings` keeps the solver's wall-clock seconds.
pub fn report(model: &Model, design: &SolvedDesign, fea: &[Option<FeaReport>], spec: &str, timings: bool) -> Report {
    let segments: Vec<SegmentReport> = model
        .segments
        .iter()
        .zip(&design.segments)
        .enumerate()
        .map(|(i, (seg, d))| segment(seg, d, fea.get(i).and_then(Option::as_ref), timings))
        .collect();
    let body = super::body::bodies(
        &model.at_solution(&design.designs()),
        &design.segments,
        &design.joints,
        &design.smooth_bodies,
    );
    Report { spec: spec.to_string(), segments, body, molds: Vec::new(), run: None }
}

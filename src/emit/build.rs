//! report.json assembled from a solved design: emit's one entry point for the report. Every
//! segment is rendered from its values ([`super::report::segment`]), then every body
//! ([`super::body::bodies`]); nothing is solved or lowered again here.

use super::report::{segment, Report, SegmentReport};
use crate::model::Model;
use crate::solve::design::SolvedDesign;

/// The report of `design`, a solved design of `model`: the bodies at the solved segment
/// lengths (a free length is solved too). `spec` names the spec; `timings` keeps the solver's
/// wall-clock seconds.
pub fn report(model: &Model, design: &SolvedDesign, spec: &str, timings: bool) -> Report {
    let segments: Vec<SegmentReport> =
        model.segments.iter().zip(&design.segments).map(|(seg, d)| segment(seg, d, timings)).collect();
    let body = super::body::bodies(
        &model.at_solution(&design.designs()),
        &design.segments,
        &segments,
        &design.joints,
        &design.smooth_bodies,
    );
    Report { spec: spec.to_string(), segments, body, molds: Vec::new(), run: None }
}

//! The smooth stage of `compile` (issue 12, docs/smoothing.md): after the rough solve, each
//! segment asked to be smooth (`--smooth R`) is re-solved so its smooth solid meets the
//! targets ([`solve::smooth`]), the result recorded beside the rough one in its report; and
//! the meshes the STL and GLB files carry are swapped for the smooth solids.

use crate::compile::{targets_for, CompileOptions, Compiled};
use crate::emit::smooth as report;
use crate::geometry::{self, smooth, Geometry, Mesh};
use crate::model::Model;
use crate::solve::{self, Problem};

/// Re-solve every segment of `compiled` for its smooth solid of radius `radius` (m).
pub fn apply(model: &Model, compiled: &mut Compiled, radius: f64, options: &CompileOptions) {
    for (seg, rep) in model.segments.iter().zip(compiled.report.segments.iter_mut()) {
        let targets = targets_for(seg, &options.targets);
        let Ok(problem) = Problem::new(seg, targets.clone()) else {
            continue;
        };
        if targets.is_empty() || rep.variables.is_empty() {
            continue;
        }
        let x0: Vec<f64> = rep.variables.iter().map(|v| v.value).collect();
        let rough = solve::evaluate(seg, &x0);
        let solved = solve::smooth::solve(&problem, &targets, &x0, &options.solve, radius);
        let smooth_report = report::report(seg, &targets, &rough, &solved);
        let all_within = targets.iter().all(|t| solve::check_target(t, &solved.evaluation.quantities).met);
        if !all_within {
            rep.met = false;
            rep.notes.push(format!(
                "the smooth solid (radius {:.3} mm) misses a target beyond its tolerance (see `smooth`)",
                radius * 1e3
            ));
        }
        rep.smooth = Some(smooth_report);
    }
}

/// The smooth design of each segment (the rough one where it has none).
pub fn designs(model: &Model, compiled: &Compiled) -> Vec<Vec<f64>> {
    let rough = crate::emit::outputs::designs(model, compiled);
    model
        .segments
        .iter()
        .zip(rough)
        .map(|(seg, x)| {
            compiled
                .report
                .segments
                .iter()
                .find(|r| r.name == seg.name)
                .and_then(|r| r.smooth.as_ref())
                .map_or(x, |s| s.variables.iter().map(|v| v.value).collect())
        })
        .collect()
}

/// The smooth mesh of every segment and body at the smooth designs `designs`, `None` for
/// one that is not smooth. The same meshes the reports measured (meshing is deterministic).
pub fn meshes(model: &Model, compiled: &Compiled, designs: &[Vec<f64>]) -> (Vec<Option<Mesh>>, Vec<Option<Mesh>>) {
    let radius_of = |i: usize| compiled.report.segments.get(i).and_then(|r| r.smooth.as_ref()).map(|s| s.radius);
    let segments = model
        .segments
        .iter()
        .enumerate()
        .map(|(i, seg)| {
            radius_of(i).map(|r| {
                let pieces = smooth::pieces_of(seg, &seg.prism_values(&designs[i]), 0.0, 0);
                smooth::smooth(&pieces, r, None).mesh
            })
        })
        .collect();
    let bodies = model
        .bodies
        .iter()
        .map(|body| {
            let order = body.copy_segments();
            let r = order
                .iter()
                .filter_map(|&s| radius_of(s))
                .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.min(r))))?;
            let mut pieces = Vec::new();
            for (&s, dx) in order.iter().zip(body.offsets(&model.segments)) {
                let seg = &model.segments[s];
                let first = pieces.len();
                pieces.extend(smooth::pieces_of(seg, &seg.prism_values(&designs[s]), dx, first));
            }
            Some(smooth::smooth(&pieces, r, None).mesh)
        })
        .collect();
    (segments, bodies)
}

/// Put the smooth meshes into `geometry` in place of the boxes' (their voids' display mesh
/// goes: the voids are inside the smooth mesh).
pub fn substitute(geometry: &mut Geometry, meshes: (Vec<Option<Mesh>>, Vec<Option<Mesh>>)) {
    let (segments, bodies) = meshes;
    let solids = geometry.segments.iter_mut().zip(segments).chain(geometry.bodies.iter_mut().zip(bodies));
    for (solid, mesh) in solids {
        let Some(mesh) = mesh else { continue };
        let copies = solid.copies.len().max(1);
        let (lo, hi) = mesh.bounds().map_or((0.0, 1.0), |(lo, hi)| (lo[0], hi[0]));
        solid.copy_of_triangle = (0..mesh.triangles.len())
            .map(|t| {
                let cx = mesh.corners(t).iter().map(|p| p[0]).sum::<f64>() / 3.0;
                (((cx - lo) / (hi - lo) * copies as f64).floor() as usize).min(copies - 1) as u32
            })
            .collect();
        solid.measured = geometry::mass::mass_properties(&mesh);
        solid.mesh = mesh;
        solid.voids = Mesh::default();
        solid.copy_of_void_triangle = Vec::new();
    }
}

//! The smooth stage of `compile` (issue 12, docs/smoothing.md): after the rough solve, each
//! segment asked to be smooth (`--smooth R`) is re-solved so its smooth solid meets the
//! targets ([`solve::smooth`]), the result recorded beside the rough one in its report; and
//! the meshes the STL and GLB files carry are swapped for the smooth solids.

use crate::compile::{targets_for, CompileOptions};
use crate::diagnostic::{Error, ErrorKind};
use crate::geometry::{self, smooth, Geometry, Mesh};
use crate::model::Model;
use crate::solve::design::SolvedDesign;
use crate::solve::{self, Problem};

/// Re-solve every solved segment of `design` for its smooth solid: of radius `radius` (m,
/// `--smooth`) for every segment when given, else of the segment's own `smooth { radius }`
/// (a segment with neither stays rough). The smooth solution goes into the segment's design
/// beside the rough one, and the report built from `design` afterwards shows both.
pub fn apply(model: &Model, design: &mut SolvedDesign, radius: Option<f64>, options: &CompileOptions) {
    for (seg, solved) in model.segments.iter().zip(design.segments.iter_mut()) {
        let Some(radius) = radius.or(seg.smooth) else { continue };
        let targets = targets_for(seg, &options.targets);
        let Ok(problem) = Problem::new(seg, targets.clone()) else {
            continue;
        };
        if targets.is_empty() || solved.x.is_empty() || solved.solution().is_none() {
            continue;
        }
        solved.smooth = Some(solve::smooth::solve(&problem, &targets, &solved.x, &options.solve, radius));
    }
    // Each body's smooth solid, the hard union of its segments' (docs/smoothing.md): meshed
    // here, so the report measures the mesh the files carry.
    let designs = designs(design);
    let (_, bodies) = recipes(&model.at_solution(&designs), design, &designs);
    design.smooth_bodies = bodies.into_iter().map(|r| r.map(|r| r.mesh().decimated())).collect();
}

/// Whether a compile smooths anything: `--smooth` given, or a segment with a `smooth` block.
pub fn requested(model: &Model, radius: Option<f64>) -> bool {
    radius.is_some() || model.segments.iter().any(|s| s.smooth.is_some())
}

/// Whether any segment of `design` is smooth.
pub fn any(design: &SolvedDesign) -> bool {
    design.segments.iter().any(|s| s.smooth.is_some())
}

/// The smooth design of each segment (the rough one where it has none).
pub fn designs(design: &SolvedDesign) -> Vec<Vec<f64>> {
    design.segments.iter().map(|s| s.smooth.as_ref().map_or_else(|| s.x.clone(), |m| m.x.clone())).collect()
}

/// The smooth solid of every segment and body at the smooth designs `designs` (its pieces
/// and radius), `None` for one that is not smooth.
pub fn recipes(
    model: &Model,
    design: &SolvedDesign,
    designs: &[Vec<f64>],
) -> (Vec<Option<smooth::Recipe>>, Vec<Option<smooth::Recipe>>) {
    let radius_of =
        |i: usize| design.segments.get(i).and_then(|s| s.smooth.as_ref()).map(|s| s.evaluation.solid.radius);
    let segments = model
        .segments
        .iter()
        .enumerate()
        .map(|(i, seg)| {
            radius_of(i).map(|radius| {
                smooth::Recipe::segment(seg, &seg.prism_values(&designs[i]), seg.length_at(&designs[i]), radius)
            })
        })
        .collect();
    let bodies = model
        .bodies
        .iter()
        .map(|body| {
            let order = body.copy_segments();
            let radius = order
                .iter()
                .filter_map(|&s| radius_of(s))
                .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.min(r))))?;
            let mut pieces = Vec::new();
            let mut parts = Vec::new();
            for (&s, dx) in order.iter().zip(body.offsets(&model.segments)) {
                let seg = &model.segments[s];
                let first = pieces.len();
                let half = 0.5 * seg.length_at(&designs[s]);
                pieces.extend(smooth::pieces_of(seg, &seg.prism_values(&designs[s]), dx, first));
                // A segment that is not smooth joins the body at the smallest radius.
                parts.push(smooth::Part {
                    first,
                    ends: [dx - half, dx + half],
                    radius: radius_of(s).unwrap_or(radius),
                });
            }
            Some(smooth::Recipe { pieces, radius, parts })
        })
        .collect();
    (segments, bodies)
}

/// The smooth mesh of every solid of `recipes`: a segment's is the one its smooth solve
/// measured, at its smooth design (so the report's numbers are the STL's); a body's the one
/// [`apply`] meshed (and decimated like the segments') for the report.
pub fn meshes(
    design: &SolvedDesign,
    recipes: &(Vec<Option<smooth::Recipe>>, Vec<Option<smooth::Recipe>>),
) -> (Vec<Option<Mesh>>, Vec<Option<Mesh>>) {
    let segments = design.segments.iter().map(|s| s.smooth.as_ref().map(|s| s.evaluation.solid.mesh.clone())).collect();
    let bodies = recipes
        .1
        .iter()
        .enumerate()
        .map(|(i, r)| match design.smooth_bodies.get(i) {
            Some(Some(solid)) => Some(solid.mesh.clone()),
            _ => r.as_ref().map(|r| r.mesh().decimated().mesh),
        })
        .collect();
    (segments, bodies)
}

/// The facet-angle gate before anything is written: every smooth mesh of `meshes` (as
/// [`meshes`] gives them from `recipes`) must have no two neighbouring facets meeting at more
/// than [`smooth::MAX_FACET_ANGLE`]; each one that does is a diagnostic at the prism nearest
/// its sharpest edge, naming the prisms round it (the recipe's pieces are the prisms, in order).
/// Exempt are exactly the edges lying in a plane where a segment's end is cut flat and bonded
/// to no other segment ([`smooth::Recipe::planes`]: a segment's two end planes, a body's first
/// and last; a body's joints between segments are not exempt, and have no such edges).
pub fn check_facets(
    model: &Model,
    recipes: &(Vec<Option<smooth::Recipe>>, Vec<Option<smooth::Recipe>>),
    meshes: &(Vec<Option<Mesh>>, Vec<Option<Mesh>>),
) -> Vec<Error> {
    let mut errors = Vec::new();
    let mut gate = |what: String,
                    mesh: &Mesh,
                    planes: &[f64],
                    pieces: &[smooth::Piece],
                    prisms: &[&crate::model::Prism]| {
        let (angle, at) = smooth::worst_facets_off(mesh, planes);
        if angle <= smooth::MAX_FACET_ANGLE {
            return;
        }
        let near = smooth::pieces_near(pieces, at, 2.0e-3);
        let names: Vec<String> = near.iter().take(4).map(|&i| format!("`{}`", pieces[i].name)).collect();
        let span = near.first().map_or_else(Default::default, |&i| prisms[i].span);
        errors.push(
            Error::new(
                ErrorKind::Geometry,
                span,
                format!(
                    "the smooth solid of {what} has facets meeting at {angle:.1}° (at most {}°) near {} at ({:.2}, {:.2}, {:.2}) mm; no file of it is written",
                    smooth::MAX_FACET_ANGLE,
                    if names.is_empty() { "no prism".to_string() } else { names.join(", ") },
                    at[0] * 1e3,
                    at[1] * 1e3,
                    at[2] * 1e3
                ),
            )
            .label("the sharp blend is here")
            .hint("features closer or thinner than the radius blend sharply: try a smaller `--smooth` radius (the edges of a segment's end faces, cut flat where no other segment is bonded, are not counted)"),
        );
    };
    for (seg, (recipe, mesh)) in model.segments.iter().zip(recipes.0.iter().zip(&meshes.0)) {
        if let (Some(recipe), Some(mesh)) = (recipe, mesh) {
            let prisms: Vec<_> = seg.prisms.iter().collect();
            gate(format!("segment `{}`", seg.name), mesh, &recipe.planes(), &recipe.pieces, &prisms);
        }
    }
    for (body, (recipe, mesh)) in model.bodies.iter().zip(recipes.1.iter().zip(&meshes.1)) {
        if let (Some(recipe), Some(mesh)) = (recipe, mesh) {
            let prisms: Vec<_> = body.copy_segments().iter().flat_map(|&s| model.segments[s].prisms.iter()).collect();
            gate(format!("body `{}`", body.name), mesh, &recipe.planes(), &recipe.pieces, &prisms);
        }
    }
    errors
}

/// Put the smooth solids into `geometry` in place of the boxes: their `meshes` (as [`meshes`]
/// gives them, the same the reports measured and the gate passed) and `recipes`, from which
/// the CAD scripts and the FEA rebuild them (their voids' display mesh goes: the voids are
/// inside the smooth mesh).
pub fn substitute(
    geometry: &mut Geometry,
    recipes: (Vec<Option<smooth::Recipe>>, Vec<Option<smooth::Recipe>>),
    meshes: (Vec<Option<Mesh>>, Vec<Option<Mesh>>),
) {
    let segments = recipes.0.into_iter().zip(meshes.0);
    let bodies = recipes.1.into_iter().zip(meshes.1);
    let solids = geometry.segments.iter_mut().zip(segments).chain(geometry.bodies.iter_mut().zip(bodies));
    for (solid, (recipe, mesh)) in solids {
        let (Some(recipe), Some(mesh)) = (recipe, mesh) else { continue };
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
        solid.smooth = Some(recipe);
    }
}

//! The smooth solid in report.json and the table (issue 12): rough and smooth side by side.
//!
//! `smooth` in a segment's report: the requested radius, the radius each prism got, the
//! mesh (spacing, triangles, largest angle between neighbouring facets), the smooth solve's
//! error history, its design, and per target the rough model's value (at the rough
//! solution, the report's `quantities`) beside the smooth solid's (at the smooth design,
//! from the emitted mesh).

use std::fmt::Write;

use serde::Serialize;

use crate::model::{Quantity, Segment, Target};
use crate::physics::Quantities;
use crate::solve::smooth::{SmoothSolution, COARSENING, SMOOTH_TOLERANCE};

/// `v` of quantity `q` in its display unit.
fn show(q: Quantity, v: f64) -> String {
    crate::numbers::quantity(v, &q.info().display)
}

/// The radius one prism got.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrismRadius {
    pub name: String,
    /// m
    pub radius: f64,
    /// The radius of the fillets joining it to the prisms before it, m: the requested radius
    /// capped by half its gap to any prism it does not touch (0 for a void).
    pub fillet: f64,
}

/// One targeted quantity, rough beside smooth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmoothRow {
    pub quantity: Quantity,
    pub target: f64,
    /// The rough model at its own solution.
    pub rough: Option<f64>,
    pub rough_error: Option<f64>,
    /// The smooth solid at the smooth design (from its mesh).
    pub smooth: Option<f64>,
    pub smooth_error: Option<f64>,
}

/// A design variable of the smooth design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmoothVariable {
    pub name: String,
    pub value: f64,
}

/// The smooth solid of a segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmoothReport {
    /// The requested radius (an upper bound), m; also the concave fillets' radius.
    pub radius: f64,
    /// The radius of the rims where a void opens through a face, m.
    pub rim_radius: f64,
    pub radii: Vec<PrismRadius>,
    /// The meshing grid's spacing, m.
    pub grid_spacing: f64,
    pub triangles: usize,
    /// The largest angle between the normals of two facets sharing an edge, degrees (but for
    /// the hard edges of its flat end faces, x = ±L/2).
    pub max_facet_angle: f64,
    /// The smooth solid's worst relative target error on the mesh's grid, at each design
    /// measured there (see [`SmoothSolution::history`]).
    pub iterations: Vec<f64>,
    /// The worst error after each re-solve measured on the coarse grid (its difference from
    /// the default grid added).
    pub coarse_iterations: Vec<f64>,
    /// Re-solves of the rough model, in all.
    pub resolves: usize,
    /// Every targeted smooth quantity within [`SMOOTH_TOLERANCE`] of its target.
    pub converged: bool,
    /// The mesh's mass properties (kg, m, kg m², about the centre of mass).
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia_tensor: [[f64; 3]; 3],
    pub k_axial: Option<f64>,
    pub rows: Vec<SmoothRow>,
    pub variables: Vec<SmoothVariable>,
}

fn rel(v: Option<f64>, t: f64) -> Option<f64> {
    v.map(|v| (v - t).abs() / t.abs().max(f64::MIN_POSITIVE))
}

/// The report of a smooth solve of `seg` for `targets`; `rough` the rough model's
/// quantities at its own solution.
pub fn report(seg: &Segment, targets: &[Target], rough: &Quantities<f64>, solved: &SmoothSolution) -> SmoothReport {
    let e = &solved.evaluation;
    let q = &e.quantities;
    let rows = targets
        .iter()
        .map(|t| {
            let (r, s) = (rough.get(t.quantity), q.get(t.quantity));
            SmoothRow {
                quantity: t.quantity,
                target: t.value,
                rough: r,
                rough_error: rel(r, t.value),
                smooth: s,
                smooth_error: rel(s, t.value),
            }
        })
        .collect();
    SmoothReport {
        radius: e.solid.radius,
        rim_radius: e.solid.rim,
        radii: seg
            .prisms
            .iter()
            .zip(e.solid.radii.iter().zip(&e.solid.fillets))
            .map(|(p, (&r, &k))| PrismRadius { name: p.name.clone(), radius: r, fillet: k })
            .collect(),
        grid_spacing: e.solid.spacing,
        triangles: e.solid.mesh.triangles.len(),
        max_facet_angle: crate::geometry::smooth::worst_facets_off(&e.solid.mesh, &e.solid.planes).0,
        iterations: solved.history.clone(),
        coarse_iterations: solved.coarse.clone(),
        resolves: solved.resolves,
        converged: solved.converged,
        mass: q.mass,
        com: q.com,
        inertia_tensor: q.inertia,
        k_axial: q.k_axial.ok(),
        rows,
        variables: seg
            .variables
            .iter()
            .zip(&solved.x)
            .map(|(v, &x)| SmoothVariable { name: v.name.clone(), value: x })
            .collect(),
    }
}

/// The table's smooth block of one segment.
pub fn table(name: &str, s: &SmoothReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "segment {name} — smooth (radius {} mm, rims {} mm; mesh {} mm grid, {} triangles, facets meet at ≤ {}°)",
        crate::numbers::fixed(s.radius * 1e3, 3),
        crate::numbers::fixed(s.rim_radius * 1e3, 3),
        crate::numbers::fixed(s.grid_spacing * 1e3, 4),
        s.triangles,
        crate::numbers::fixed(s.max_facet_angle, 1)
    );
    let errors = |list: &[f64]| list.iter().map(|e| crate::numbers::exponent(*e, 2)).collect::<Vec<_>>();
    let (history, coarse) = (errors(&s.iterations), errors(&s.coarse_iterations));
    let _ = writeln!(
        out,
        "  {} after {} re-solves measured on a grid {}× coarser (worst error {}), {} meshes on the mesh's grid (worst error {}; tolerance {})",
        if s.converged { "converged" } else { "NOT converged" },
        s.resolves,
        COARSENING,
        coarse.join(" → "),
        s.iterations.len(),
        history.join(" → "),
        crate::numbers::exponent(SMOOTH_TOLERANCE, 0)
    );
    let _ = writeln!(
        out,
        "  {:<10} {:>18} {:>18} {:>10} {:>18} {:>10}",
        "quantity", "target", "rough", "error", "smooth", "error"
    );
    for r in &s.rows {
        let v = |x: Option<f64>| x.map_or_else(|| "—".to_string(), |x| show(r.quantity, x));
        let e = |x: Option<f64>| {
            x.map_or_else(|| "—".to_string(), |x| format!("{} %", crate::numbers::fixed(100.0 * x, 4)))
        };
        let _ = writeln!(
            out,
            "  {:<10} {:>18} {:>18} {:>10} {:>18} {:>10}",
            r.quantity.name(),
            show(r.quantity, r.target),
            v(r.rough),
            e(r.rough_error),
            v(r.smooth),
            e(r.smooth_error)
        );
    }
    let radii: Vec<String> =
        s.radii.iter().map(|p| format!("{} {}", p.name, crate::numbers::fixed(p.radius * 1e3, 3))).collect();
    let _ = writeln!(out, "  radii (mm): {}", radii.join(", "));
    let capped: Vec<String> = s
        .radii
        .iter()
        .filter(|p| p.fillet > 0.0 && p.fillet < s.radius)
        .map(|p| format!("{} {:.3}", p.name, p.fillet * 1e3))
        .collect();
    if !capped.is_empty() {
        let _ = writeln!(out, "  fillets capped by the gaps between prisms (mm): {}", capped.join(", "));
    }
    out
}

/// One quantity of a body, rough beside smooth (and the body's target, if it has one).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodySmoothRow {
    pub quantity: Quantity,
    /// The body's rough model (its boxes' closed forms; k_axial its copies in series).
    pub rough: Option<f64>,
    /// The body's smooth solid (mass properties from its mesh; k_axial its smooth segments'
    /// in series).
    pub smooth: Option<f64>,
    /// The body-level target, if any, and the smooth solid's relative error from it.
    pub target: Option<f64>,
    pub smooth_error: Option<f64>,
}

/// A body's smooth solid: the hard union of its segments' smooth solids (docs/smoothing.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodySmoothReport {
    /// The requested radius, m (the smallest of its segments').
    pub radius: f64,
    /// The meshing grid's spacing, m.
    pub grid_spacing: f64,
    pub triangles: usize,
    /// The largest angle between the normals of two facets sharing an edge, degrees (but for
    /// the hard edges of the body's two flat end faces).
    pub max_facet_angle: f64,
    /// The mesh's mass properties (kg, m, kg m², about the centre of mass).
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia_tensor: [[f64; 3]; 3],
    pub principal_inertia: [f64; 3],
    /// N/m, its segments' smooth k_axial in series (a segment that is not smooth: its rough k).
    pub k_axial: Option<f64>,
    pub rows: Vec<BodySmoothRow>,
}

/// The smooth report of a body whose smooth solid is `solid` (density `density`), its copies
/// `order` of the solved segments `designs`; `rough` the body's rough quantities, `targets` its
/// body targets.
pub fn body_report(
    solid: &crate::geometry::smooth::SmoothSolid,
    order: &[usize],
    designs: &[crate::solve::design::SolvedSegment],
    density: f64,
    rough: &Quantities<f64>,
    targets: &[Target],
) -> BodySmoothReport {
    let m = &solid.measured;
    let inertia = m.inertia.map(|row| row.map(|v| v * density));
    let k_of = |s: usize| {
        let d = &designs[s];
        d.smooth.as_ref().map_or(d.quantities.k_axial, |m| m.evaluation.quantities.k_axial).ok()
    };
    let k_axial = order
        .iter()
        .map(|&s| k_of(s))
        .collect::<Option<Vec<f64>>>()
        .map(|ks| crate::physics::body::series_stiffness(&ks));
    let undefined = crate::physics::SliceError { x0: 0.0, x1: 0.0, area: 0.0 };
    let smooth = Quantities {
        mass: m.mass * density,
        com: m.com,
        inertia,
        k_axial: k_axial.ok_or(undefined),
        k_bend_y: Err(undefined),
        k_bend_z: Err(undefined),
    };
    let rows = crate::solve::smooth::REPORTED
        .iter()
        .map(|&quantity| {
            let target = targets.iter().find(|t| t.quantity == quantity).map(|t| t.value);
            let s = smooth.get(quantity);
            BodySmoothRow {
                quantity,
                rough: rough.get(quantity),
                smooth: s,
                target,
                smooth_error: target.and_then(|t| rel(s, t)),
            }
        })
        .collect();
    BodySmoothReport {
        radius: solid.radius,
        grid_spacing: solid.spacing,
        triangles: solid.mesh.triangles.len(),
        max_facet_angle: crate::geometry::smooth::worst_facets_off(&solid.mesh, &solid.planes).0,
        mass: smooth.mass,
        com: smooth.com,
        inertia_tensor: inertia,
        principal_inertia: crate::physics::principal_moments(&inertia),
        k_axial,
        rows,
    }
}

/// The table's smooth block of a body.
pub fn body_table(s: &BodySmoothReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "  smooth (radius {} mm; mesh {} mm grid, {} triangles, facets meet at ≤ {}°): the hard union of its segments' smooth solids",
        crate::numbers::fixed(s.radius * 1e3, 3),
        crate::numbers::fixed(s.grid_spacing * 1e3, 4),
        s.triangles,
        crate::numbers::fixed(s.max_facet_angle, 1)
    );
    let _ = writeln!(out, "    {:<10} {:>18} {:>18} {:>18} {:>10}", "quantity", "rough", "smooth", "target", "error");
    for r in &s.rows {
        let v = |x: Option<f64>| x.map_or_else(|| "—".to_string(), |x| show(r.quantity, x));
        let e =
            r.smooth_error.map_or_else(|| "—".to_string(), |x| format!("{} %", crate::numbers::fixed(100.0 * x, 4)));
        let _ = writeln!(
            out,
            "    {:<10} {:>18} {:>18} {:>18} {:>10}",
            r.quantity.name(),
            v(r.rough),
            v(r.smooth),
            v(r.target),
            e
        );
    }
    out
}

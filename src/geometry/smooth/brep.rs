//! The smooth solid as a B-rep (issue 12): a CadQuery (OpenCASCADE) construction of the same
//! solid the field describes, for the STEP route and the FEA.
//!
//! Each positive box of the field ([`super::field`]: already extended where it rests on
//! another, [`super::buried`]) is a box filleted on its 12 edges at its own radius; they are
//! unioned; the concave edges where two meet are filleted at the later box's fillet radius
//! ([`super::fillets`]), all of one radius at once, else chain by chain, else edge by edge
//! (OpenCASCADE fails on one fillet call over a whole union of boxes); the rounded voids are cut,
//! and the rims where a void opens through the outer surface rounded. Where two perpendicular
//! faces meet the field's fillet union is a quarter circle, exactly the rolling-ball fillet the
//! kernel makes (docs/smoothing.md, "The STEP": what the two still differ by).

use std::fmt::Write as _;

use super::Recipe;

/// The Python functions of the construction.
pub const HELPERS: &str = include_str!("brep.py");

/// A full round (a radius of half the box's smallest side) is filleted at this fraction of
/// it: OpenCASCADE cannot fillet a box with no flat left between its fillets.
pub const FULL_ROUND: f64 = 0.999;

fn mm(v: f64) -> String {
    // Nine decimals (1e-9 mm): the same part in two places of a body is written the same.
    let s = format!("{:.9}", v * 1e3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s.into()
    }
}

/// The recipe in mm, the construction, and `def NAME():` returning the solid (a CadQuery
/// Workplane); `what` describes it.
pub fn script(name: &str, what: &str, recipe: &Recipe) -> String {
    let parts = recipe.parts_for_brep();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# The smooth solid (softbot --smooth {} mm), in mm: each segment's boxes with their own radius.",
        mm(recipe.radius)
    );
    let _ = writeln!(out, "FULL_ROUND = {FULL_ROUND}");
    out.push_str("TOLERANCE = 1e-5  # mm: a point this close to a face is on it\n");
    out.push_str("# One entry per segment, its boxes relative to x = dx:\n");
    out.push_str("# (dx, (x_lo, x_hi) the planes it is cut by or None, rim (the rims where a void opens through\n");
    out.push_str("# the outer surface), join (the fillet onto the segment before it; 0: a hard union),\n");
    out.push_str("# positive boxes (name, lo, hi, radius, fillet), voids (name, lo, hi, radius)).\n");
    out.push_str("# A box resting on a face of a larger one reaches into it by its radius; `fillet` is the\n");
    out.push_str("# radius where it meets the boxes before it; a box cut by an end plane runs on past it.\n");
    out.push_str("PARTS = [\n");
    for part in &parts {
        let finite = part.slab.iter().all(|x| x.is_finite());
        let dx = if finite { 0.5 * (part.slab[0] + part.slab[1]) } else { 0.0 };
        let triple = |p: [f64; 3]| format!("({}, {}, {})", mm(p[0] - dx), mm(p[1]), mm(p[2]));
        let f = &part.field;
        let slab =
            if finite { format!("({}, {})", mm(part.slab[0] - dx), mm(part.slab[1] - dx)) } else { "None".into() };
        let _ = writeln!(out, "    ({}, {slab}, {}, {}, [", mm(dx), mm(f.rim), mm(part.join));
        for ((b, k), n) in f.positive.iter().zip(&f.fillets).zip(&part.positive) {
            let _ = writeln!(out, "        ({n:?}, {}, {}, {}, {}),", triple(b.lo), triple(b.hi), mm(b.radius), mm(*k));
        }
        out.push_str("    ], [\n");
        for (b, n) in f.voids.iter().zip(&part.voids) {
            let _ = writeln!(out, "        ({n:?}, {}, {}, {}),", triple(b.lo), triple(b.hi), mm(b.radius));
        }
        out.push_str("    ]),\n");
    }
    out.push_str("]\n\n\n");
    out.push_str(HELPERS);
    out.push_str("\n\n");
    let _ = writeln!(out, "def {name}():");
    let _ = writeln!(out, "    \"\"\"{what}, smooth.\"\"\"");
    out.push_str("    return cq.Workplane(\"XY\").newObject([smooth_body(PARTS)])\n\n\n");
    out
}

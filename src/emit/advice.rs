//! The advice on unmet targets in words (issue 10, defect 6): the plain data of
//! [`crate::solve::advice`] (what limits the design, how far to move each limit, which
//! targets are out of reach), carried on each `SolvedSegment`, rendered for the report's note.

use crate::model::{Dim, Relation, Segment};
use crate::solve::advice::{Advice, Effect, Hold, Move};

use super::table::show;

/// A limit's name for a reader: `` `t2`'s lower bound `` or `` `wall cavity top` ``.
fn hold_name(seg: &Segment, h: Hold) -> String {
    match h {
        Hold::Bound { var, upper } => {
            format!("`{}`'s {} bound", seg.variables[var].name, if upper { "upper" } else { "lower" })
        }
        Hold::Constraint { index } => format!("`{}`", seg.constraints[index].name),
    }
}

/// `v` of dimension `dim` for a reader (mm for lengths).
fn amount(dim: Dim, v: f64) -> String {
    if dim == Dim::LENGTH {
        format!("{} mm", crate::numbers::fixed(v * 1e3, 3))
    } else {
        format!("{} {dim}", crate::numbers::exponent(v, 4))
    }
}

/// One move in words; `now` is the mean error at the design.
fn move_words(seg: &Segment, m: &Move, now: f64) -> String {
    let with = if m.together.is_empty() {
        String::new()
    } else {
        let names: Vec<String> = m.together.iter().map(|&h| hold_name(seg, h)).collect();
        format!(
            " together with {} (which hold{} the design there too)",
            names.join(", "),
            if names.len() == 1 { "s" } else { "" }
        )
    };
    let what = format!("{}{with}", hold_name(seg, m.hold));
    match (m.effect, m.hold) {
        (Effect::Vanishes { prism, field }, _) => {
            let p = &seg.prisms[prism];
            format!(
                "relaxing {what} alone cannot close the gap: `{}` would shrink to nothing ({field} ≤ 0) first; {}",
                p.name,
                if p.sign < 0 {
                    format!("without the void `{}` the layout has more material", p.name)
                } else {
                    format!("the layout needs another prism where `{}` is", p.name)
                }
            )
        }
        (Effect::BelowZero { var, bound }, _) => {
            let v = &seg.variables[var];
            format!(
                "lowering `{}`'s lower bound ({}) alone cannot close the gap: it would have to go below zero",
                v.name,
                amount(v.dim, bound)
            )
        }
        (Effect::Step { step: s, after, stopped_by }, hold) => {
            let then = stopped_by.map_or(String::new(), |b| format!(", where {} takes over", hold_name(seg, b)));
            let errors = format!(
                "(mean error {} % → about {} %{then})",
                crate::numbers::fixed(100.0 * now, 1),
                crate::numbers::fixed(100.0 * after, 1)
            );
            match hold {
                Hold::Bound { var, upper } => {
                    let v = &seg.variables[var];
                    let (bound, new) = if upper { (v.max, v.max + s) } else { (v.min, v.min - s) };
                    format!(
                        "{} `{}`'s {} bound from {} to about {}{with} {errors}",
                        if upper { "raise" } else { "lower" },
                        v.name,
                        if upper { "upper" } else { "lower" },
                        amount(v.dim, bound),
                        amount(v.dim, new),
                    )
                }
                Hold::Constraint { index } => {
                    let c = &seg.constraints[index];
                    match c.relation {
                        Relation::Ge => format!(
                            "relax `{}` by about {} (lower its right-hand side by that much){with} {errors}",
                            c.name,
                            amount(c.dim, s)
                        ),
                        Relation::Eq => format!("change `{}` by about {}{with} {errors}", c.name, amount(c.dim, s)),
                    }
                }
            }
        }
    }
}

/// The advice for a segment that misses its targets, in words: out-of-reach targets first,
/// then the strongest limits with how far to move each; or why nothing helps.
pub fn words(seg: &Segment, advice: &Advice) -> String {
    let mut parts: Vec<String> = advice
        .out_of_reach
        .iter()
        .map(|o| {
            format!(
                "{} = {} is out of reach of this layout: with every variable at the bound that {} it, {} is at {} \
                 about {} (the constraints aside)",
                o.quantity.name(),
                show(o.quantity, o.target),
                if o.up { "raises" } else { "lowers" },
                o.quantity.name(),
                if o.up { "most" } else { "least" },
                show(o.quantity, o.best)
            )
        })
        .collect();
    let moves: Vec<String> = advice.moves.iter().map(|m| move_words(seg, m, advice.now)).collect();
    if !moves.is_empty() {
        parts.push(format!("to first order (one limit at a time, the others kept): {}", moves.join("; ")));
    } else if parts.is_empty() {
        parts.push(if advice.binding == 0 {
            "no bound or constraint holds the design back: the targets conflict with each other in this layout (it \
             has too few free sizes to meet them all); free more sizes or add prisms"
                .to_string()
        } else {
            "moving no single limit closes the gap: the targets conflict with each other in this layout".to_string()
        });
    }
    parts.join("; ")
}

/// Densities of casting silicones and elastomers, kg/m³: foams aside, from about 0.9 g/cm³
/// (unfilled, e.g. Sylgard 184 at 1.03) to about 2 g/cm³ (heavily filled); outside, a unit was
/// probably mistyped.
pub const SILICONE_DENSITY: [f64; 2] = [800.0, 2500.0];
/// Young's moduli of casting silicones, Pa: from the softest gels (Ecoflex 00-10, tens of kPa)
/// to the hardest (Sylgard 184, a few MPa), with a margin of ten either side.
pub const SILICONE_MODULUS: [f64; 2] = [1e3, 50e6];
/// Segment lengths a cast soft-robot segment has, m (a 40 m segment is millimetres typed as
/// metres; 10 µm is metres typed as millimetres).
pub const SEGMENT_LENGTH: [f64; 2] = [1e-3, 1.0];

/// Warnings for values on absurd scales: a material's density or modulus outside any
/// silicone's, a segment length no cast robot has.
pub fn scale_warnings(model: &crate::model::Model) -> Vec<crate::diagnostic::Error> {
    use crate::diagnostic::{Error, ErrorKind};
    let outside = |v: f64, [lo, hi]: [f64; 2]| !(lo..=hi).contains(&v);
    let mut out = Vec::new();
    let mut seen = Vec::new();
    for seg in &model.segments {
        let m = &seg.material;
        if !seen.contains(&m.span) {
            seen.push(m.span);
            if outside(m.density, SILICONE_DENSITY) {
                out.push(
                    Error::new(
                        ErrorKind::Value,
                        m.span,
                        format!(
                            "material `{}` has a density of {} kg/m^3, outside any silicone's",
                            m.name,
                            sig(m.density)
                        ),
                    )
                    .label("this material")
                    .hint("casting silicones weigh 0.9 to 2 g/cm^3 (Dragon Skin 10: 1070 kg/m^3); check the unit")
                    .warning(),
                );
            }
            if outside(m.youngs_modulus, SILICONE_MODULUS) {
                out.push(
                    Error::new(
                        ErrorKind::Value,
                        m.span,
                        format!(
                            "material `{}` has a Young's modulus of {} MPa, outside any silicone's",
                            m.name,
                            sig(m.youngs_modulus * 1e-6)
                        ),
                    )
                    .label("this material")
                    .hint("casting silicones run from about 0.01 MPa (soft gels) to a few MPa (Sylgard 184); check the unit")
                    .warning(),
                );
            }
        }
        if outside(seg.length, SEGMENT_LENGTH) {
            out.push(
                Error::new(
                    ErrorKind::Value,
                    seg.span,
                    format!("segment `{}` is {} m long: is that the unit you meant?", seg.name, sig(seg.length)),
                )
                .label("this segment")
                .hint("a cast segment is a few millimetres to a few hundred millimetres long: write e.g. `40 mm`")
                .warning(),
            );
        }
    }
    out
}

/// `v` to seven significant digits, shortest form ([`crate::numbers::seven_digits`]).
use crate::numbers::seven_digits as sig;

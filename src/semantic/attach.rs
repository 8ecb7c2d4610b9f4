//! `mold { }` blocks (of a segment or a body) and `anchor NAME { }` statements (of a segment):
//! fixed lengths checked positive, unknown and duplicate settings reported, and the mirror
//! copies of every anchor that the segment's symmetry makes (`sma[-x]`, `sma[-z]`, `sma[-x-z]`).

use std::collections::HashMap;

use super::Checker;
use crate::diagnostic::{did_you_mean, Error, ErrorKind, Span};
use crate::model::{self, AnchorHole, Dim, Mirror, MoldSettings, Symmetry};
use crate::syntax::ast;

/// The settings of a `mold { }` block.
pub(super) const MOLD_SETTINGS: [&str; 12] = [
    "wall",
    "clearance",
    "key",
    "sprue",
    "vent",
    "core_print",
    "core_clearance",
    "parting",
    "bolt",
    "printed_wall",
    "tolerance",
    "silicone_feature",
];

/// The settings of an `anchor NAME { }`.
pub(super) const ANCHOR_SETTINGS: [&str; 6] = ["x", "y", "z", "hole", "depth", "wall"];

impl<'a> Checker<'a> {
    /// The mold settings of a segment or body (`owner` names it) from its `mold { }` blocks.
    /// Returns `None` after reporting an error.
    pub(super) fn mold_settings(&mut self, blocks: &[&'a ast::Mold], owner: &str) -> Option<MoldSettings> {
        let mut out = MoldSettings::default();
        let Some(block) = blocks.first() else {
            return Some(out);
        };
        let mut ok = true;
        for extra in &blocks[1..] {
            self.err(
                Error::new(ErrorKind::Name, keyword_span(extra.span, "mold"), format!("{owner} has two `mold` blocks"))
                    .label("second `mold` block")
                    .related(keyword_span(block.span, "mold"), "first `mold` block")
                    .hint("put every mold setting in one `mold { ... }` block"),
            );
            ok = false;
        }
        out.spans.block = Some(block.span);
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for s in &block.settings {
            let key = s.key.name.as_str();
            if !MOLD_SETTINGS.contains(&key) {
                let mut e = Error::new(ErrorKind::Name, s.key.span, format!("a mold has no setting `{key}`"))
                    .label("unknown setting");
                e = match did_you_mean(key, MOLD_SETTINGS) {
                    Some(m) => e.hint(format!("did you mean `{m}`?")),
                    None => e.hint(format!("a mold has {}", list(&MOLD_SETTINGS))),
                };
                self.err(e);
                ok = false;
                continue;
            }
            if let Some(first) = seen.insert(key, s.key.span) {
                self.err(
                    Error::new(ErrorKind::Name, s.key.span, format!("`{key}` is set twice in this mold"))
                        .label("set again here")
                        .related(first, "first set here"),
                );
                ok = false;
                continue;
            }
            let Some(v) = self.positive_length(&s.value, &format!("mold {key}")) else {
                ok = false;
                continue;
            };
            let span = Some(s.span);
            match key {
                "wall" => (out.wall, out.spans.wall) = (v, span),
                "clearance" => (out.clearance, out.spans.clearance) = (v, span),
                "key" => (out.key, out.spans.key) = (v, span),
                "sprue" => (out.sprue, out.spans.sprue) = (v, span),
                "vent" => (out.vent, out.spans.vent) = (v, span),
                "core_print" => (out.core_print, out.spans.core_print) = (v, span),
                "core_clearance" => (out.core_clearance, out.spans.core_clearance) = (v, span),
                "bolt" => (out.bolt, out.spans.bolt) = (v, span),
                "printed_wall" => (out.printed_wall, out.spans.printed_wall) = (v, span),
                "tolerance" => (out.tolerance, out.spans.tolerance) = (v, span),
                "silicone_feature" => (out.silicone_feature, out.spans.silicone_feature) = (v, span),
                _ => (out.parting, out.spans.parting) = (Some(v), span),
            }
        }
        ok.then_some(out)
    }

    /// A fixed, positive length; reports otherwise.
    /// The radius of a segment's `smooth { radius = ...; }` block and the span of its value
    /// (`Some(None)`: no block); `None` after reporting an error.
    pub(super) fn smooth_radius(&mut self, blocks: &[&'a ast::Smooth], owner: &str) -> Option<Option<(f64, Span)>> {
        let Some(block) = blocks.first() else {
            return Some(None);
        };
        let mut ok = true;
        for extra in &blocks[1..] {
            self.err(
                Error::new(
                    ErrorKind::Name,
                    keyword_span(extra.span, "smooth"),
                    format!("{owner} has two `smooth` blocks"),
                )
                .label("second `smooth` block")
                .related(keyword_span(block.span, "smooth"), "first `smooth` block")
                .hint("put the radius in one `smooth { radius = ...; }` block"),
            );
            ok = false;
        }
        let mut radius = None;
        for s in &block.settings {
            let key = s.key.name.as_str();
            if key != "radius" {
                let e = Error::new(ErrorKind::Name, s.key.span, format!("a smooth block has no setting `{key}`"))
                    .label("unknown setting")
                    .hint("a smooth block has `radius = ...;` (the largest rounding radius)");
                self.err(e);
                ok = false;
                continue;
            }
            if radius.is_some() {
                self.err(
                    Error::new(ErrorKind::Name, s.key.span, "`radius` is set twice in this smooth block")
                        .label("set again here"),
                );
                ok = false;
                continue;
            }
            match self.positive_length(&s.value, "smooth radius") {
                Some(v) => radius = Some((v, s.value.span)),
                None => ok = false,
            }
        }
        if radius.is_none() && ok {
            self.err(
                Error::new(
                    ErrorKind::Value,
                    keyword_span(block.span, "smooth"),
                    format!("{owner}'s `smooth` block has no radius"),
                )
                .label("no `radius` here")
                .hint("give the largest rounding radius, e.g. `smooth { radius = 1.5 mm; }`"),
            );
            ok = false;
        }
        ok.then_some(radius)
    }

    fn positive_length(&mut self, e: &ast::Expr, what: &str) -> Option<f64> {
        let v = self.lower_const(e, Dim::LENGTH, what)?;
        if v > 0.0 && v.is_finite() {
            return Some(v);
        }
        self.err(
            Error::new(ErrorKind::Value, e.span, format!("`{what}` must be positive"))
                .label(format!("{} mm", super::segment::fmt_mm(v)))
                .hint("give a length greater than zero, e.g. `2 mm`"),
        );
        None
    }

    /// The declared anchors of a segment, each followed by the mirror copies its symmetry
    /// makes. `names` holds the segment's other names (prisms, lets) for clashes.
    pub(super) fn anchors(
        &mut self,
        decls: &[&'a ast::Anchor],
        symmetry: Symmetry,
        names: &HashMap<&'a str, Span>,
        walls: &[&'a ast::Wall],
    ) -> Option<Vec<model::Anchor>> {
        let default_wall = if decls.is_empty() { None } else { self.smallest_wall(walls) };
        let mut out = Vec::new();
        let mut ok = true;
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for a in decls {
            let name = a.name.name.as_str();
            if let Some(first) = seen.get(name).or_else(|| names.get(name)) {
                self.err(
                    Error::new(ErrorKind::Name, a.name.span, format!("`{name}` is defined twice in this segment"))
                        .label("defined again here")
                        .related(*first, "first defined here")
                        .hint("anchors, prisms and `let`s of a segment need distinct names"),
                );
                ok = false;
                continue;
            }
            seen.insert(name, a.name.span);
            match self.anchor(a) {
                Some((offset, hole, wall)) => mirror_copies(&mut out, a, offset, hole, wall.or(default_wall), symmetry),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// The smallest minimum thickness the segment's `wall` statements give (any side), if any.
    /// Their errors are reported where the walls are analyzed, so none is reported here.
    fn smallest_wall(&mut self, walls: &[&'a ast::Wall]) -> Option<f64> {
        let before = self.errors.len();
        let mut smallest: Option<f64> = None;
        for w in walls {
            for e in std::iter::once(&w.min).chain(w.sides.iter().map(|s| &s.min)) {
                if let Some(v) = self.lower_const(e, Dim::LENGTH, "wall") {
                    smallest = Some(smallest.map_or(v, |s| s.min(v)));
                }
            }
        }
        self.errors.truncate(before);
        smallest
    }

    /// One declared anchor: its offset from the centre of mass, its hole and its wall.
    #[allow(clippy::type_complexity)]
    fn anchor(&mut self, a: &'a ast::Anchor) -> Option<([f64; 3], Option<AnchorHole>, Option<f64>)> {
        let mut values: [Option<(f64, Span)>; 6] = [None; 6];
        let mut ok = true;
        for s in &a.settings {
            let key = s.key.name.as_str();
            let Some(i) = ANCHOR_SETTINGS.iter().position(|k| *k == key) else {
                let mut e = Error::new(ErrorKind::Name, s.key.span, format!("an anchor has no setting `{key}`"))
                    .label("unknown setting");
                e = match did_you_mean(key, ANCHOR_SETTINGS) {
                    Some(m) => e.hint(format!("did you mean `{m}`?")),
                    None => e.hint(format!("an anchor has {}", list(&ANCHOR_SETTINGS))),
                };
                self.err(e);
                ok = false;
                continue;
            };
            if let Some((_, first)) = values[i] {
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        s.key.span,
                        format!("`{key}` is set twice for anchor `{}`", a.name.name),
                    )
                    .label("set again here")
                    .related(first, "first set here"),
                );
                ok = false;
                continue;
            }
            let what = format!("{}.{key}", a.name.name);
            let v = if i < 3 {
                self.lower_const(&s.value, Dim::LENGTH, &what)
            } else {
                self.positive_length(&s.value, &what)
            };
            match v {
                Some(v) => values[i] = Some((v, s.key.span)),
                None => ok = false,
            }
        }
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            if values[i].is_none() && ok {
                self.err(
                    Error::new(ErrorKind::Name, a.name.span, format!("anchor `{}` has no `{axis}`", a.name.name))
                        .label(format!("`{axis}` missing"))
                        .hint(format!(
                            "an anchor's position is its offset from the segment's centre of mass: add `{axis} = ...;`"
                        )),
                );
                ok = false;
            }
        }
        let hole = match (values[3], values[4]) {
            (Some((diameter, _)), Some((depth, _))) => Some(AnchorHole { diameter, depth }),
            (None, None) => None,
            // After another error here the missing half may be the misspelt one: say nothing.
            _ if !ok => None,
            (Some((_, span)), None) | (None, Some((_, span))) => {
                let (given, missing) = if values[3].is_some() { ("hole", "depth") } else { ("depth", "hole") };
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        span,
                        format!("anchor `{}` has a `{given}` but no `{missing}`", a.name.name),
                    )
                    .label(format!("`{missing}` missing"))
                    .hint("a hole needs both its side (`hole = 0.6 mm;`) and its depth (`depth = 4 mm;`)"),
                );
                ok = false;
                None
            }
        };
        if !ok {
            return None;
        }
        let offset = [values[0]?.0, values[1]?.0, values[2]?.0];
        Some((offset, hole, values[5].map(|v| v.0)))
    }
}

/// Push anchor `a` and the mirror copies `symmetry` makes of it (none across a plane it lies on).
fn mirror_copies(
    out: &mut Vec<model::Anchor>,
    a: &ast::Anchor,
    offset: [f64; 3],
    hole: Option<AnchorHole>,
    wall: Option<f64>,
    symmetry: Symmetry,
) {
    let first = out.len();
    for (mx, mz) in [(false, false), (true, false), (false, true), (true, true)] {
        if (mx && !(symmetry.fore_aft && offset[0] != 0.0)) || (mz && !(symmetry.bilateral && offset[2] != 0.0)) {
            continue;
        }
        let suffix = match (mx, mz) {
            (false, false) => "",
            (true, false) => "[-x]",
            (false, true) => "[-z]",
            (true, true) => "[-x-z]",
        };
        let sx = if mx { -1.0 } else { 1.0 };
        let sz = if mz { -1.0 } else { 1.0 };
        out.push(model::Anchor {
            name: format!("{}{suffix}", a.name.name),
            offset: [sx * offset[0], offset[1], sz * offset[2]],
            hole,
            wall,
            mirror_of: (mx || mz).then_some(first),
            mirror: Mirror { x: mx, z: mz },
            span: a.span,
        });
    }
}

/// The span of the keyword that opens a block (`mold`), for short labels.
fn keyword_span(span: Span, keyword: &str) -> Span {
    span.with(span.start, span.start + keyword.len())
}

fn list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    quoted.join(", ")
}

impl Checker<'_> {
    /// See [`smooth_fits_segment`].
    pub(super) fn smooth_fits(segment: &model::Segment, radius: f64, span: Span) -> Result<(), Error> {
        smooth_fits_segment(segment, radius, span)
    }
}

/// Whether a smooth `radius` (its value at `span`) fits some prism of `segment` at its start
/// point: a radius larger than half the smallest side of every positive prism rounds nothing
/// as asked (each would get a smaller one), so it is a mistake, named with the prism that
/// comes closest.
pub(super) fn smooth_fits_segment(segment: &model::Segment, radius: f64, span: Span) -> Result<(), Error> {
    let start: Vec<f64> = segment.variables.iter().map(|v| v.start).collect();
    let values = segment.prism_values(&start);
    let holds = |v: &model::PrismValues<f64>| 0.5 * v.h.min(v.w).min(v.l);
    let best = segment
        .prisms
        .iter()
        .zip(&values)
        .filter(|(_, v)| v.sign > 0.0)
        .max_by(|a, b| holds(a.1).total_cmp(&holds(b.1)));
    let Some((prism, v)) = best else { return Ok(()) };
    if radius <= holds(v) * (1.0 + 1e-12) {
        return Ok(());
    }
    let mm = |x: f64| super::segment::fmt_mm(x);
    Err(Error::new(
        ErrorKind::Value,
        span,
        format!(
            "smooth radius {} mm fits no prism of segment `{}`: the thickest, `{}`, holds at most {} mm (half its {} mm thinnest side at the start point)",
            mm(radius),
            segment.name,
            prism.name,
            mm(holds(v)),
            mm(2.0 * holds(v))
        ),
    )
    .label(format!("{} mm", mm(radius)))
    .related(prism.span, "the thickest prism")
    .hint(format!("a feature thinner than twice the radius gets the largest radius it holds; give at most {} mm", mm(holds(v)))))
}

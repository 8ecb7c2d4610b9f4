//! What the two script exporters (OpenSCAD, CadQuery) share: identifiers for a segment's free
//! variables, and prism dimensions written as expressions over them, in millimetres.
//!
//! The model's expressions are in SI and carry no units, so the dimension of each
//! sub-expression is inferred from the variables in it (a constant takes whatever dimension
//! its place needs) and every length is written in mm. Each rendered expression is evaluated
//! at the design alongside its text; if that value is not the model's (a case the inference
//! gets wrong), the dimension is written as its number instead, so a script always builds the
//! solved solid.

use crate::model::{Dim, Expr, Segment};

/// A segment's SMA anchors for the scripts, in the segment frame (m): the points, marked
/// without changing the solid, and the holes cut (empty unless `compile --anchor-holes`). The
/// holes are written as numbers: they sit at the solved design's anchors.
#[derive(Debug, Clone, Default)]
pub struct Anchors {
    pub points: Vec<(String, [f64; 3])>,
    pub holes: Vec<(String, crate::geometry::Aabb)>,
}

impl Anchors {
    /// The anchors of copy 0 of `solid` (a segment's solid).
    pub fn of(solid: &crate::geometry::Solid) -> Anchors {
        Anchors {
            points: solid.anchors.iter().filter(|a| a.0 == 0).map(|a| (a.1.clone(), a.2)).collect(),
            holes: solid.holes.clone(),
        }
    }
}

/// A box's size and centre in mm: `([l, h, w], [xc, yc, zc])` as numbers.
pub fn box_fields(b: &crate::geometry::Aabb) -> ([String; 3], [String; 3]) {
    let size = [0, 1, 2].map(|k| number((b.hi[k] - b.lo[k]) * 1e3));
    let centre = [0, 1, 2].map(|k| number(0.5 * (b.lo[k] + b.hi[k]) * 1e3));
    (size, centre)
}

/// The target language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    OpenScad,
    Python,
}

/// Words neither language lets a variable be called (keywords), or that the scripts use.
const RESERVED: &[&str] = &[
    // OpenSCAD
    "module",
    "function",
    "include",
    "use",
    "if",
    "else",
    "for",
    "let",
    "each",
    "assert",
    "echo",
    "true",
    "false",
    "undef",
    "intersection_for",
    "translate",
    "cube",
    "union",
    "difference",
    "intersection",
    "children",
    // Python
    "and",
    "as",
    "async",
    "await",
    "break",
    "class",
    "continue",
    "def",
    "del",
    "elif",
    "except",
    "finally",
    "from",
    "global",
    "import",
    "in",
    "is",
    "lambda",
    "nonlocal",
    "not",
    "or",
    "pass",
    "raise",
    "return",
    "try",
    "while",
    "with",
    "yield",
    "None",
    "True",
    "False",
    "print",
    "range",
    "float",
    "int",
    "str",
    "math",
    "cq",
    "pathlib",
    "box",
    "here",
    "shape",
    "solid",
    "voids",
    "main",
    "sys",
    // both
    "min",
    "max",
    "abs",
    "sqrt",
    "pow",
    "count",
    "length",
];

/// A valid, unique identifier for each of `names` (`body.h` → `body_h`).
pub fn identifiers<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for name in names {
        let mut id: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
        if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
            id.insert(0, 'v');
        }
        if id.starts_with('$') || RESERVED.contains(&id.as_str()) {
            id.push('_');
        }
        let base = id.clone();
        let mut n = 2;
        while out.contains(&id) {
            id = format!("{base}_{n}");
            n += 1;
        }
        out.push(id);
    }
    out
}

/// How far an SI value of dimension `dim` is scaled to be written in mm-based units.
pub fn scale(dim: Dim) -> f64 {
    1e3f64.powi(i32::from(dim.length))
}

/// The unit a value of dimension `dim` is written in once scaled by [`scale`].
pub fn unit(dim: Dim) -> String {
    match (dim.length, dim.mass, dim.time) {
        (0, 0, 0) => String::new(),
        (1, 0, 0) => "mm".to_string(),
        (k, 0, 0) => format!("mm^{k}"),
        _ => format!("{dim}, lengths in mm"),
    }
}

/// A prism's six dimensions as text: `[l, h, w]` (along x, y, z) and `[xc, yc, zc]`.
pub fn prism_fields(r: &Renderer<'_>, p: &crate::model::Prism) -> ([String; 3], [String; 3]) {
    let len = |e: &Expr| r.length(e, Dim::LENGTH);
    ([len(&p.l), len(&p.h), len(&p.w)], [len(&p.xc), len(&p.yc), len(&p.zc)])
}

/// A number as the scripts write it: the shortest text that reads back as the same f64.
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let plain = format!("{v}");
    let sci = format!("{v:e}");
    if plain.len() <= sci.len() + 2 {
        plain
    } else {
        sci
    }
}

/// Renders expressions of one segment.
pub struct Renderer<'a> {
    pub syntax: Syntax,
    pub segment: &'a Segment,
    /// The identifier of each free variable.
    pub names: &'a [String],
    /// The design point, SI.
    pub x: &'a [f64],
}

/// Binding strength, for parentheses.
const ADD: u8 = 1;
const MUL: u8 = 2;
const UNARY: u8 = 3;
const POW: u8 = 4;
const ATOM: u8 = 5;

impl Renderer<'_> {
    /// `e` (of dimension `dim`) as text in mm-based units: an expression over the variables
    /// when that reproduces the design's value, its number otherwise.
    pub fn length(&self, e: &Expr, dim: Dim) -> String {
        let want = e.eval(self.x) * scale(dim);
        if let Some((text, _, value)) = self.render(e, dim) {
            if (value - want).abs() <= 1e-9 * want.abs().max(1e-12) {
                return text;
            }
        }
        number(want)
    }

    fn dim_of(&self, e: &Expr) -> Option<Dim> {
        match e {
            Expr::Const(_) => None,
            Expr::Var(i) => self.segment.variables.get(*i).map(|v| v.dim),
            Expr::Neg(a) | Expr::Abs(a) => self.dim_of(a),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Min(a, b) | Expr::Max(a, b) => {
                self.dim_of(a).or_else(|| self.dim_of(b))
            }
            Expr::Mul(a, b) => self.dim_of(a)?.mul(self.dim_of(b)?),
            Expr::Div(a, b) => self.dim_of(a)?.div(self.dim_of(b)?),
            Expr::Sqrt(a) => self.dim_of(a)?.sqrt(),
            Expr::Pow(a, b) => {
                let e = b.as_const()?;
                (e.fract() == 0.0 && e.abs() <= 8.0).then(|| self.dim_of(a)?.powi(e as i64)).flatten()
            }
        }
    }

    /// The text, its binding strength and its value (in mm-based units).
    fn render(&self, e: &Expr, want: Dim) -> Option<(String, u8, f64)> {
        let paren = |(t, p, v): (String, u8, f64), min: u8| if p < min { (format!("({t})"), v) } else { (t, v) };
        Some(match e {
            Expr::Const(c) => {
                let v = c * scale(want);
                let text = number(v);
                let p = if v < 0.0 { UNARY } else { ATOM };
                (text, p, v)
            }
            Expr::Var(i) => {
                let var = self.segment.variables.get(*i)?;
                if var.dim != want {
                    return None;
                }
                (self.names.get(*i)?.clone(), ATOM, self.x.get(*i)? * scale(var.dim))
            }
            Expr::Neg(a) => {
                let (t, v) = paren(self.render(a, want)?, UNARY + 1);
                (format!("-{t}"), UNARY, -v)
            }
            Expr::Add(a, b) | Expr::Sub(a, b) => {
                let (ta, va) = paren(self.render(a, want)?, ADD);
                let sub = matches!(e, Expr::Sub(..));
                let (tb, vb) = paren(self.render(b, want)?, if sub { ADD + 1 } else { ADD });
                if sub {
                    (format!("{ta} - {tb}"), ADD, va - vb)
                } else {
                    (format!("{ta} + {tb}"), ADD, va + vb)
                }
            }
            Expr::Mul(a, b) | Expr::Div(a, b) => {
                let div = matches!(e, Expr::Div(..));
                let (da, db) = match (self.dim_of(a), self.dim_of(b)) {
                    (Some(da), _) => (da, if div { da.div(want)? } else { want.div(da)? }),
                    (None, Some(db)) => (if div { want.mul(db)? } else { want.div(db)? }, db),
                    (None, None) => (want, Dim::NONE),
                };
                let (ta, va) = paren(self.render(a, da)?, MUL);
                let (tb, vb) = paren(self.render(b, db)?, if div { MUL + 1 } else { MUL });
                if div {
                    (format!("{ta} / {tb}"), MUL, va / vb)
                } else {
                    (format!("{ta} * {tb}"), MUL, va * vb)
                }
            }
            Expr::Pow(a, b) => {
                let da = self.dim_of(a).unwrap_or(want);
                let (ta, va) = paren(self.render(a, da)?, ATOM);
                let (tb, vb) = paren(self.render(b, Dim::NONE)?, ATOM);
                let text = match self.syntax {
                    Syntax::OpenScad => format!("pow({ta}, {tb})"),
                    Syntax::Python => format!("{ta} ** {tb}"),
                };
                (text, if self.syntax == Syntax::Python { POW } else { ATOM }, va.powf(vb))
            }
            Expr::Sqrt(a) => {
                let (t, _, v) = self.render(a, want.mul(want)?)?;
                let f = if self.syntax == Syntax::Python { "math.sqrt" } else { "sqrt" };
                (format!("{f}({t})"), ATOM, v.sqrt())
            }
            Expr::Abs(a) => {
                let (t, _, v) = self.render(a, want)?;
                (format!("abs({t})"), ATOM, v.abs())
            }
            Expr::Min(a, b) | Expr::Max(a, b) => {
                let (ta, _, va) = self.render(a, want)?;
                let (tb, _, vb) = self.render(b, want)?;
                let (f, v) = if matches!(e, Expr::Min(..)) { ("min", va.min(vb)) } else { ("max", va.max(vb)) };
                (format!("{f}({ta}, {tb})"), ATOM, v)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_unique_identifiers() {
        assert_eq!(
            identifiers(["body.h", "t", "body_h", "min", "2x", "cavity.l"]),
            ["body_h", "t", "body_h_2", "min_", "v2x", "cavity_l"]
        );
    }

    #[test]
    fn numbers_read_back_exactly() {
        for v in [0.0, 1.0, -2.5, 23.363838325794532, 1e-20, 6.02e23, 0.1 + 0.2] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(number(38.6), "38.6");
    }
}

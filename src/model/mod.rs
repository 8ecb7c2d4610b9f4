//! The typed model: what a spec means, in SI units, as plain serializable data.
//!
//! The semantic stage produces it; the solver, the physics and the geometry consume it. It
//! holds no parser types: a prism's dimensions are [`Expr`]s over one vector of free design
//! variables per segment (fixed parts already evaluated and folded to constants), mirror
//! copies are explicit prisms sharing their original's variables, and every constraint is
//! `lhs >= rhs` or `lhs == rhs`.

mod dim;
mod expr;
mod quantity;
pub mod units;

pub use dim::Dim;
pub use expr::{Expr, Scalar};
pub use quantity::{BendAxis, ClosedForm, DisplayUnit, Quantity, QuantityInfo};

use serde::{Deserialize, Serialize};

use crate::diagnostic::Span;

/// A whole spec after analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    pub materials: Vec<Material>,
    pub parameters: Vec<Parameter>,
    pub segments: Vec<Segment>,
    pub bodies: Vec<Body>,
}

impl Model {
    /// This model with each free segment length set to its value at the solved design `xs[i]`
    /// of segment i, so every later stage (bodies, meshes, molds, scripts) reads the solved
    /// length from [`Segment::length`]. Fixed lengths are untouched.
    pub fn at_solution(&self, xs: &[Vec<f64>]) -> Model {
        let mut m = self.clone();
        for (seg, x) in m.segments.iter_mut().zip(xs) {
            if seg.length_expr.is_some() {
                seg.length = seg.length_at(x);
            }
        }
        m
    }
}

/// A cast material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub name: String,
    /// kg/m^3
    pub density: f64,
    /// Pa
    pub youngs_modulus: f64,
    /// dimensionless; 0.49 unless the spec says otherwise
    pub poisson: f64,
    pub span: Span,
}

/// A top-level parameter, after any `-D` override.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    pub name: String,
    /// SI value
    pub value: f64,
    pub dim: Dim,
    /// Set from the command line (`-D NAME=VALUE`).
    pub overridden: bool,
    pub span: Span,
}

/// Mirror planes a segment is symmetric about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Symmetry {
    /// Mirror across the y-z plane: x → −x.
    pub fore_aft: bool,
    /// Mirror across the x-y plane: z → −z.
    pub bilateral: bool,
}

/// The closed form of a segment's axial stiffness (the segment setting `stiffness_model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum StiffnessModel {
    /// The paper's springs in series: `1/k = Σ l_i / (E A_i)` over slices along x.
    #[serde(rename = "series")]
    Series,
    /// Springs in series plus the compliance of every junction where a small section feeds a
    /// larger one (a rigid punch on a half-space): the default, much closer to FEA.
    #[default]
    #[serde(rename = "series+junction")]
    SeriesJunction,
}

impl StiffnessModel {
    pub const ALL: [StiffnessModel; 2] = [StiffnessModel::Series, StiffnessModel::SeriesJunction];
    /// The name in the language and the report: `series`, `series+junction`.
    pub fn name(self) -> &'static str {
        match self {
            StiffnessModel::Series => "series",
            StiffnessModel::SeriesJunction => "series+junction",
        }
    }
    pub fn from_name(name: &str) -> Option<StiffnessModel> {
        let name: String = name.chars().filter(|c| !c.is_whitespace()).collect();
        StiffnessModel::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// One body segment: signed prisms over free variables, with constraints and targets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    pub name: String,
    pub material: Material,
    /// m, along x; for a free length (`length = free ...;`) its start value, until
    /// [`Model::at_solution`] sets the solved one.
    pub length: f64,
    /// A free length: the expression of `length` over the free variables (a variable, for
    /// `length = free ...;`). `None` for a fixed length (and then not serialized, so fixed
    /// specs' outputs are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_expr: Option<Expr>,
    pub symmetry: Symmetry,
    /// How the closed form computes `k_axial`.
    pub stiffness_model: StiffnessModel,
    pub variables: Vec<Variable>,
    /// Declared prisms, each followed by its mirror copies.
    pub prisms: Vec<Prism>,
    pub constraints: Vec<Constraint>,
    pub targets: Vec<Target>,
    /// SMA attachment points, each followed by its mirror copies.
    pub anchors: Vec<Anchor>,
    /// How `softbot mold` casts this segment.
    pub mold: MoldSettings,
    /// `smooth { radius = ...; }`: the largest rounding radius of its smooth solid, m
    /// (docs/smoothing.md); `compile --smooth R` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smooth: Option<f64>,
    pub span: Span,
}

/// A named attachment point of a shape-memory-alloy spring, fixed relative to the segment's
/// centre of mass (the paper's Table 1), with an optional hole for the spring's end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Anchor {
    /// `sma`, or a mirror copy's `sma[-x]`, `sma[-z]`, `sma[-x-z]`.
    pub name: String,
    /// Offset from the segment's centre of mass, m (mirror copies carry negated components).
    pub offset: [f64; 3],
    pub hole: Option<AnchorHole>,
    /// The least material around the hole, m: the anchor's `wall = ...;`, or else the
    /// smallest minimum of the segment's `wall` statements; `None` without either (the hole
    /// need only lie in material). See docs/language.md.
    pub wall: Option<f64>,
    /// Index of the declared anchor this one mirrors.
    pub mirror_of: Option<usize>,
    pub mirror: Mirror,
    pub span: Span,
}

/// A square hole of side `diameter` (the mesher is exact on boxes), `depth` deep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnchorHole {
    /// m
    pub diameter: f64,
    /// m
    pub depth: f64,
}

/// The mold of a segment or body: `mold { wall = 5 mm; ... }` in the spec, SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoldSettings {
    /// Block wall around the part's bounding box, m.
    pub wall: f64,
    /// Gap between a registration pin (and its boss) and its socket, m.
    pub clearance: f64,
    /// Side of a registration key's square boss, m (the cone on it is 0.8 key across at its base, 0.5 key at its tip).
    pub key: f64,
    /// Side of the square pour sprue, m.
    pub sprue: f64,
    /// Side of a square vent, m.
    pub vent: f64,
    /// Side of the square print that holds the core of a closed void, m.
    pub core_print: f64,
    /// Gap between a core's print (or a tube core's end) and its seat in the mold, on every
    /// side across the core's pull direction, m: the core's free play. At least twice the
    /// printer's `tolerance`, so a print `tolerance` oversize enters a seat `tolerance` undersize.
    pub core_clearance: f64,
    /// Height of the parting plane above the bottom of the feet, m; `None`: through the
    /// widest section.
    pub parting: Option<f64>,
    /// Diameter of the clamping bolts through both halves (M3: 3 mm); their square holes are
    /// `clearance` larger on every side, m.
    pub bolt: f64,
    /// The thinnest wall a mold part may have (the printer's smallest reliable wall), m.
    pub printed_wall: f64,
    /// The printer's dimensional tolerance (±), m: the registration clearance must take it up
    /// on both sides.
    pub tolerance: f64,
    /// The thinnest section of silicone the cast part may have (what the mix fills and
    /// survives demolding), m.
    pub silicone_feature: f64,
    /// Where each setting was written, for diagnostics (the block's span for defaults).
    pub spans: MoldSpans,
}

/// Spans of the `mold { }` settings; `None` where the default applies.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MoldSpans {
    pub block: Option<Span>,
    pub wall: Option<Span>,
    pub clearance: Option<Span>,
    pub key: Option<Span>,
    pub sprue: Option<Span>,
    pub vent: Option<Span>,
    pub core_print: Option<Span>,
    pub core_clearance: Option<Span>,
    pub parting: Option<Span>,
    pub bolt: Option<Span>,
    pub printed_wall: Option<Span>,
    pub tolerance: Option<Span>,
    pub silicone_feature: Option<Span>,
}

impl Default for MoldSettings {
    fn default() -> Self {
        MoldSettings {
            wall: 6e-3,
            clearance: 0.2e-3,
            key: 3e-3,
            sprue: 6e-3,
            vent: 1.5e-3,
            core_print: 3e-3,
            core_clearance: 0.2e-3,
            parting: None,
            bolt: 3e-3,
            printed_wall: 1.2e-3,
            tolerance: 0.1e-3,
            silicone_feature: 1.0e-3,
            spans: MoldSpans::default(),
        }
    }
}

/// A free design variable `x[i]` with its bounds, in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// `prism.field` or a `let` name.
    pub name: String,
    pub min: f64,
    pub max: f64,
    pub start: f64,
    pub dim: Dim,
    pub span: Span,
}

/// Which mirror images of a declared prism a prism is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Mirror {
    /// Mirrored x → −x.
    pub x: bool,
    /// Mirrored z → −z.
    pub z: bool,
}

/// Which primitive a prism is (see `crate::shape` for what each one is and computes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum ShapeKind {
    /// The paper's rectangular prism: h along y, w along z, l along x, centred on (xc, yc, zc).
    #[default]
    #[serde(rename = "box")]
    Box,
}

impl ShapeKind {
    pub fn is_box(&self) -> bool {
        *self == ShapeKind::Box
    }
}

/// A rectangular prism: `sign` +1 adds material, −1 cuts a void from `parent`.
/// h along y, w along z, l along x; (xc, yc, zc) its centre; y = 0 is the ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prism {
    pub name: String,
    /// The primitive; a box unless the spec says otherwise (and then not serialized, so the
    /// model of a spec of boxes is unchanged).
    #[serde(default, skip_serializing_if = "ShapeKind::is_box")]
    pub shape: ShapeKind,
    pub sign: i8,
    pub foot: bool,
    /// For a void: the index of the prism it is cut from.
    pub parent: Option<usize>,
    /// A void open along x runs the full length of its parent.
    pub open_x: bool,
    /// For a mirror copy: the index of the declared prism, and which mirror.
    pub mirror_of: Option<usize>,
    pub mirror: Mirror,
    pub h: Expr,
    pub w: Expr,
    pub l: Expr,
    pub xc: Expr,
    pub yc: Expr,
    pub zc: Expr,
    pub span: Span,
}

/// Numeric values of a prism at one design point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrismValues<T = f64> {
    pub sign: f64,
    pub foot: bool,
    pub h: T,
    pub w: T,
    pub l: T,
    pub xc: T,
    pub yc: T,
    pub zc: T,
}

impl Prism {
    /// Evaluate the six dimensions at design point `x`.
    pub fn values<T: Scalar>(&self, x: &[T]) -> PrismValues<T> {
        PrismValues {
            sign: f64::from(self.sign),
            foot: self.foot,
            h: self.h.eval(x),
            w: self.w.eval(x),
            l: self.l.eval(x),
            xc: self.xc.eval(x),
            yc: self.yc.eval(x),
            zc: self.zc.eval(x),
        }
    }
}

impl Segment {
    /// The segment's length at design `x` (its fixed length unless the length is free).
    pub fn length_at(&self, x: &[f64]) -> f64 {
        self.length_expr.as_ref().map_or(self.length, |e| e.eval(x))
    }
    /// The start point of the free variables.
    pub fn start(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.start).collect()
    }
    /// All prisms evaluated at `x`.
    pub fn prism_values<T: Scalar>(&self, x: &[T]) -> Vec<PrismValues<T>> {
        self.prisms.iter().map(|p| p.values(x)).collect()
    }
}

/// Where a constraint comes from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// A wall of `void` (an index into the prisms) on one side, at least a thickness.
    Wall { void: usize, side: WallSide },
    /// A mirror copy must not overlap its original.
    Mirror { prism: usize },
    /// A derived dimension must stay positive.
    Positive { prism: usize },
    /// `a.f >= b.f` between two prisms' fields.
    Ordering,
    /// Prism `b`, glued to prism `a`'s end face, must overlap it in y or z (one side each).
    Contact { a: usize, b: usize },
    /// Any other constraint the spec states.
    User,
}

/// The six walls of a void, in the segment frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallSide {
    /// +y
    Top,
    /// −y
    Bottom,
    /// +z
    Left,
    /// −z
    Right,
    /// +x
    Front,
    /// −x
    Back,
}

impl WallSide {
    pub const ALL: [WallSide; 6] =
        [WallSide::Top, WallSide::Bottom, WallSide::Left, WallSide::Right, WallSide::Front, WallSide::Back];
    pub fn name(self) -> &'static str {
        match self {
            WallSide::Top => "top",
            WallSide::Bottom => "bottom",
            WallSide::Left => "left",
            WallSide::Right => "right",
            WallSide::Front => "front",
            WallSide::Back => "back",
        }
    }
}

/// `lhs >= rhs` or `lhs == rhs`, both of dimension `dim`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// A readable name: `wall cavity top`, `hitch.h <= body.h`, ...
    pub name: String,
    pub kind: ConstraintKind,
    pub relation: Relation,
    pub lhs: Expr,
    pub rhs: Expr,
    pub dim: Dim,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    /// lhs >= rhs
    Ge,
    /// lhs == rhs
    Eq,
}

impl Constraint {
    /// `lhs − rhs` at `x`: ≥ 0 (or = 0) when the constraint holds.
    pub fn slack<T: Scalar>(&self, x: &[T]) -> T {
        self.lhs.eval(x) - self.rhs.eval(x)
    }
}

/// How close a quantity must come to its target to count as met.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// |achieved − target| ≤ r·|target|
    Relative(f64),
    /// |achieved − target| ≤ a (SI)
    Absolute(f64),
}

/// The relative tolerance a target gets when the spec gives none.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;

/// A dynamical target of a segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub quantity: Quantity,
    /// SI
    pub value: f64,
    pub weight: f64,
    pub tolerance: Tolerance,
    pub span: Span,
}

/// Copies of segments joined end to end along x, centred on x = 0: `count` copies of one
/// segment (`segment = NAME; count = N;`), or a mixed list (`segments = head, 4 * middle, tail;`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Body {
    pub name: String,
    /// Index into [`Model::segments`] of the first copy's segment (of every copy's when
    /// `copies` is empty).
    pub segment: usize,
    /// The number of copies.
    pub count: u32,
    /// A mixed body: the segment of each copy, in order along +x (indices into
    /// [`Model::segments`]); empty when every copy is `segment`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub copies: Vec<usize>,
    /// Body-level targets, solved jointly over the body's segments.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub targets: Vec<Target>,
    /// How `softbot mold` casts this body.
    pub mold: MoldSettings,
    pub span: Span,
}

impl Body {
    /// The segment of each copy, in order along +x.
    pub fn copy_segments(&self) -> Vec<usize> {
        if self.copies.is_empty() {
            vec![self.segment; self.count as usize]
        } else {
            self.copies.clone()
        }
    }

    /// The distinct segments of the body, in order of first appearance.
    pub fn distinct_segments(&self) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for s in self.copy_segments() {
            if !out.contains(&s) {
                out.push(s);
            }
        }
        out
    }

    /// The x of each copy's centre in the body frame (m): the copies laid end to end by their
    /// own lengths, the whole centred on x = 0.
    pub fn offsets(&self, segments: &[Segment]) -> Vec<f64> {
        let lengths: Vec<f64> = self.copy_segments().iter().map(|&s| segments[s].length).collect();
        copy_offsets(&lengths)
    }

    /// The body's length along x (m).
    pub fn length(&self, segments: &[Segment]) -> f64 {
        self.copy_segments().iter().map(|&s| segments[s].length).sum()
    }
}

/// The centres of copies of lengths `lengths` laid end to end along x, centred on 0. Copies of
/// one length are at `(i − (n − 1)/2) · length`, exactly.
pub fn copy_offsets(lengths: &[f64]) -> Vec<f64> {
    let n = lengths.len();
    if lengths.iter().all(|l| l.to_bits() == lengths[0].to_bits()) {
        return (0..n).map(|i| (i as f64 - (n as f64 - 1.0) / 2.0) * lengths[0]).collect();
    }
    let total: f64 = lengths.iter().sum();
    let mut start = -0.5 * total;
    lengths
        .iter()
        .map(|l| {
            let c = start + 0.5 * l;
            start += l;
            c
        })
        .collect()
}

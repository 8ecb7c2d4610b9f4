//! Segments: lets, prisms and their fields (fixed or free), mirror copies, walls,
//! constraints and targets.

use std::collections::HashMap;

use super::{Checker, State, Typed, MAX_DEFINITION_DEPTH};
use crate::diagnostic::{did_you_mean, Error, ErrorKind, Span};
use crate::model::{
    self, ConstraintKind, Dim, Expr, Mirror, Quantity, Relation, StiffnessModel, Symmetry, Tolerance, Variable,
    WallSide, DEFAULT_TOLERANCE,
};
use crate::syntax::ast;

/// The six fields of a prism (a box), in model order.
pub(super) const FIELDS: [&str; 6] = crate::shape::cuboid::FIELDS;
const H: usize = 0;
const W: usize = 1;
const L: usize = 2;
const XC: usize = 3;
const ZC: usize = 5;

/// The smallest a derived prism dimension may become (1 µm): "every dimension > 0".
pub const MIN_DIMENSION: f64 = 1e-6;

/// One side of a void's walls: the side, its minimum thickness and where that was written.
type WallSpec = (WallSide, f64, Span);

struct FieldSlot<'a> {
    value: Option<&'a ast::Value>,
    span: Span,
    state: State<Typed>,
}

struct PrismSlot<'a> {
    ast: &'a ast::Prism,
    fields: Vec<FieldSlot<'a>>,
    parent: Option<usize>,
    open_x: bool,
    /// Modifiers are consistent (the prism can be built).
    valid: bool,
}

struct LetSlot<'a> {
    ast: &'a ast::Let,
    state: State<Typed>,
}

/// Which definition to resolve.
#[derive(Debug, Clone, Copy)]
enum Key {
    Length,
    Let(usize),
    Field(usize, usize),
}

pub(super) struct SegCtx<'a> {
    pub(super) name: String,
    length: Option<&'a ast::Expr>,
    /// `length = free ...;`: the length is a design variable.
    length_free: Option<&'a ast::Free>,
    length_state: State<Typed>,
    lets: Vec<LetSlot<'a>>,
    let_index: HashMap<&'a str, usize>,
    prisms: Vec<PrismSlot<'a>>,
    prism_index: HashMap<&'a str, usize>,
    vars: Vec<Variable>,
    symmetry: Symmetry,
}

impl SegCtx<'_> {
    pub(super) fn has_value_name(&self, name: &str) -> bool {
        self.let_index.contains_key(name) || name == "length"
    }
    pub(super) fn value_names(&self) -> Vec<String> {
        let mut out: Vec<String> = self.lets.iter().map(|l| l.ast.name.name.clone()).collect();
        out.push("length".into());
        for p in &self.prisms {
            for f in FIELDS {
                out.push(format!("{}.{f}", p.ast.name.name));
            }
            out.push(p.ast.name.name.clone());
        }
        out
    }
}

impl<'a> Checker<'a> {
    pub(super) fn segment(&mut self, s: &'a ast::Segment) -> Option<model::Segment> {
        let errors_before = self.error_count();
        let mut material = None;
        let mut length = None;
        let mut length_free: Option<&'a ast::Free> = None;
        let mut length_span = None;
        let mut stiffness = None;
        let mut symmetry = Symmetry::default();
        let mut lets = Vec::new();
        let mut let_index: HashMap<&'a str, usize> = HashMap::new();
        let mut prisms = Vec::new();
        let mut prism_index: HashMap<&'a str, usize> = HashMap::new();
        let mut names: HashMap<&'a str, Span> = HashMap::new();
        let mut settings_seen: HashMap<&'a str, Span> = HashMap::new();
        let mut molds: Vec<&'a ast::Mold> = Vec::new();
        let mut anchor_decls: Vec<&'a ast::Anchor> = Vec::new();
        let mut walls: Vec<&'a ast::Wall> = Vec::new();

        // Pass 1: declarations.
        for st in &s.statements {
            match st {
                ast::Statement::Setting(set) => {
                    let key = set.key.name.as_str();
                    if let Some(first) = settings_seen.insert(key, set.key.span) {
                        self.err(
                            Error::new(ErrorKind::Name, set.key.span, format!("`{key}` is set twice in this segment"))
                                .label("set again here")
                                .related(first, "first set here"),
                        );
                        continue;
                    }
                    match key {
                        "material" => material = Some(set),
                        "length" => {
                            length = Some(&set.value);
                            length_span = Some(set.value.span);
                        }
                        "stiffness_model" => stiffness = Some(set),
                        _ => {
                            let mut e =
                                Error::new(ErrorKind::Name, set.key.span, format!("a segment has no setting `{key}`"))
                                    .label("unknown setting");
                            e = match did_you_mean(key, ["material", "length", "stiffness_model"]) {
                                Some(m) => e.hint(format!("did you mean `{m}`?")),
                                None => e.hint(
                                    "a segment has `material = NAME;` and `length = ...;`; values of its own are `let NAME = ...;`",
                                ),
                            };
                            self.err(e);
                        }
                    }
                }
                ast::Statement::Symmetry { planes, .. } => {
                    for p in planes {
                        match p.name.as_str() {
                            "fore_aft" => symmetry.fore_aft = true,
                            "bilateral" => symmetry.bilateral = true,
                            other => {
                                let mut e = Error::new(ErrorKind::Name, p.span, format!("unknown symmetry `{other}`"))
                                    .label("not a symmetry");
                                e = match did_you_mean(other, ["fore_aft", "bilateral"]) {
                                    Some(m) => e.hint(format!("did you mean `{m}`?")),
                                    None => e.hint("`fore_aft` mirrors x → −x; `bilateral` mirrors z → −z"),
                                };
                                self.err(e);
                            }
                        }
                    }
                }
                ast::Statement::FreeSetting(l) => {
                    let key = l.name.name.as_str();
                    if let Some(first) = settings_seen.insert(key, l.name.span) {
                        self.err(
                            Error::new(ErrorKind::Name, l.name.span, format!("`{key}` is set twice in this segment"))
                                .label("set again here")
                                .related(first, "first set here"),
                        );
                        continue;
                    }
                    match (key, &l.value) {
                        ("length", ast::Value::Free(f)) => {
                            length_free = Some(f);
                            length_span = Some(f.span);
                        }
                        _ => self.err(
                            Error::new(ErrorKind::Value, l.span, format!("a segment's `{key}` cannot be free"))
                                .label("free here")
                                .hint("of a segment's settings only `length` can be a design variable"),
                        ),
                    }
                }
                ast::Statement::Mold(m) => molds.push(m),
                ast::Statement::Anchor(a) => anchor_decls.push(a),
                ast::Statement::Wall(w) => walls.push(w),
                ast::Statement::Let(l) if self.declare(&mut names, &l.name, "length") => {
                    let_index.insert(l.name.name.as_str(), lets.len());
                    lets.push(LetSlot { ast: l, state: State::Todo });
                }
                ast::Statement::Prism(p) if self.declare(&mut names, &p.name, "length") => {
                    prism_index.insert(p.name.name.as_str(), prisms.len());
                    let fields = self.prism_fields(p);
                    prisms.push(PrismSlot { ast: p, fields, parent: None, open_x: false, valid: true });
                }
                _ => {}
            }
        }

        // Modifiers: parents, open, foot.
        for i in 0..prisms.len() {
            let p = prisms[i].ast;
            let (parent, open_x, valid) = self.prism_modifiers(p, &prisms, &prism_index);
            prisms[i].parent = parent;
            prisms[i].open_x = open_x;
            prisms[i].valid = valid;
        }

        let material = material.and_then(|set| self.segment_material(set));
        let stiffness_model = match stiffness {
            Some(set) => self.stiffness_model(set),
            None => Some(StiffnessModel::default()),
        };
        if !settings_seen.contains_key("material") {
            self.err(
                Error::new(ErrorKind::Name, s.name.span, format!("segment `{}` has no material", s.name.name))
                    .label("`material` missing")
                    .hint("add `material = NAME;` naming a `material` of the spec"),
            );
        }
        if length.is_none() && length_free.is_none() {
            self.err(
                Error::new(ErrorKind::Name, s.name.span, format!("segment `{}` has no length", s.name.name))
                    .label("`length` missing")
                    .hint("add `length = ...;`, e.g. `length = 2 * Lga;`"),
            );
        }
        if prisms.is_empty() {
            self.err(
                Error::new(ErrorKind::Name, s.name.span, format!("segment `{}` has no prism", s.name.name))
                    .label("empty segment")
                    .hint("add `prism NAME + { h = ...; w = ...; l = ...; yc = ...; }`"),
            );
        }

        self.seg = Some(SegCtx {
            name: s.name.name.clone(),
            length,
            length_free,
            length_state: State::Todo,
            lets,
            let_index,
            prisms,
            prism_index,
            vars: Vec::new(),
            symmetry,
        });

        // Pass 2: resolve every definition in declaration order.
        let seg_length = length_span.and_then(|span| self.resolve(Key::Length, span));
        let n_lets = self.seg().lets.len();
        for i in 0..n_lets {
            let span = self.seg().lets[i].ast.name.span;
            self.resolve(Key::Let(i), span);
        }
        let n_prisms = self.seg().prisms.len();
        for i in 0..n_prisms {
            for f in 0..FIELDS.len() {
                let span = self.seg().prisms[i].fields[f].span;
                self.resolve(Key::Field(i, f), span);
            }
        }
        // Mold settings and anchors: fixed values, evaluated with the segment's names in scope.
        let mold = self.mold_settings(&molds, &format!("segment `{}`", s.name.name));
        let anchors = self.anchors(&anchor_decls, symmetry, &names, &walls);
        let mut length_expr = None;
        let length_value = match seg_length {
            Some(t) if length_free.is_some() => {
                let start: Vec<f64> = self.seg().vars.iter().map(|v| v.start).collect();
                let v = t.expr.eval(&start);
                length_expr = Some(t.expr);
                Some(v)
            }
            Some(t) => match t.expr.as_const() {
                Some(v) if v > 0.0 => Some(v),
                Some(v) => {
                    let span = length.map_or(s.name.span, |e| e.span);
                    self.err(
                        Error::new(ErrorKind::Value, span, "a segment's length must be positive")
                            .label(format!("{} mm", v * 1e3)),
                    );
                    None
                }
                None => {
                    let span = length.map_or(s.name.span, |e| e.span);
                    self.err(
                        Error::new(ErrorKind::Value, span, "a segment's length must be a fixed value")
                            .label("depends on a free variable"),
                    );
                    None
                }
            },
            None => None,
        };

        // Variables in declaration order.
        let mut ctx = self.seg.take().expect("segment context");
        let mut order: Vec<usize> = (0..ctx.vars.len()).collect();
        order.sort_by_key(|&i| ctx.vars[i].span.start);
        let mut remap = vec![0; order.len()];
        for (new, &old) in order.iter().enumerate() {
            remap[old] = new;
        }
        let variables: Vec<Variable> = order.iter().map(|&i| ctx.vars[i].clone()).collect();
        if let Some(e) = &mut length_expr {
            e.remap(&remap);
        }
        let start: Vec<f64> = variables.iter().map(|v| v.start).collect();

        // Build the declared prisms, then their mirror copies.
        let mut declared: Vec<Option<[Expr; 6]>> = Vec::new();
        for p in &mut ctx.prisms {
            let mut exprs = Vec::new();
            for f in &mut p.fields {
                if let State::Done(t) = &f.state {
                    let mut e = t.expr.clone();
                    e.remap(&remap);
                    exprs.push(e);
                }
            }
            declared.push(if exprs.len() == 6 && p.valid { exprs.try_into().ok() } else { None });
        }

        let ok_so_far = self.error_count() == errors_before;
        let built = if ok_so_far && declared.iter().all(Option::is_some) {
            let declared: Vec<[Expr; 6]> = declared.into_iter().map(Option::unwrap).collect();
            Some(self.build_prisms(&ctx, &declared, symmetry))
        } else {
            None
        };

        let mut constraints = Vec::new();
        let mut targets = Vec::new();
        if let Some((prisms, copies_of)) = &built {
            self.seg = Some(ctx);
            constraints = self.constraints(s, prisms, copies_of, &remap, &start);
            let declared: Vec<&'a ast::Target> = s
                .statements
                .iter()
                .filter_map(|st| if let ast::Statement::Target(t) = st { Some(t) } else { None })
                .collect();
            targets = self.targets(&declared);
            ctx = self.seg.take().expect("segment context");
        }
        drop(ctx);
        if self.error_count() != errors_before {
            return None;
        }
        let (prisms, _) = built?;
        Some(model::Segment {
            name: s.name.name.clone(),
            material: material?,
            length: length_value?,
            length_expr,
            symmetry,
            stiffness_model: stiffness_model?,
            variables,
            prisms,
            constraints,
            targets,
            anchors: anchors?,
            mold: mold?,
            span: s.span,
        })
    }

    pub(super) fn error_count(&self) -> usize {
        self.errors.iter().filter(|e| e.is_error()).count() + self.override_errors.len()
    }

    fn seg(&self) -> &SegCtx<'a> {
        self.seg.as_ref().expect("inside a segment")
    }

    fn seg_mut(&mut self) -> &mut SegCtx<'a> {
        self.seg.as_mut().expect("inside a segment")
    }

    /// Record a segment-local name; report a clash. Returns whether it was new.
    fn declare(&mut self, names: &mut HashMap<&'a str, Span>, id: &'a ast::Ident, reserved: &str) -> bool {
        let name = id.name.as_str();
        if name == reserved {
            self.err(
                Error::new(ErrorKind::Name, id.span, format!("`{name}` is reserved for the segment's length"))
                    .label("reserved name")
                    .hint("choose another name"),
            );
            return false;
        }
        self.not_a_unit(id, "a prism or `let`");
        if let Some(first) = names.get(name) {
            let first = *first;
            self.err(
                Error::new(ErrorKind::Name, id.span, format!("`{name}` is defined twice in this segment"))
                    .label("defined again here")
                    .related(first, "first defined here")
                    .hint("prisms and `let`s of a segment need distinct names"),
            );
            return false;
        }
        if let Some(&i) = self.param_index.get(name) {
            let first = self.params[i].ast.name.span;
            self.err(
                Error::new(ErrorKind::Name, id.span, format!("`{name}` is already a parameter"))
                    .label("shadows a parameter")
                    .related(first, "the parameter")
                    .hint("choose another name, so every name means one thing"),
            );
            return false;
        }
        names.insert(name, id.span);
        true
    }

    /// A prism's field slots in model order; reports unknown and duplicate fields.
    fn prism_fields(&mut self, p: &'a ast::Prism) -> Vec<FieldSlot<'a>> {
        let mut slots: Vec<FieldSlot<'a>> =
            FIELDS.iter().map(|_| FieldSlot { value: None, span: p.name.span, state: State::Todo }).collect();
        for f in &p.fields {
            match FIELDS.iter().position(|n| *n == f.key.name) {
                Some(i) => {
                    if slots[i].value.is_some() {
                        self.err(
                            Error::new(
                                ErrorKind::Name,
                                f.key.span,
                                format!("`{}` is given twice for prism `{}`", f.key.name, p.name.name),
                            )
                            .label("given again here")
                            .related(slots[i].span, "first given here"),
                        );
                    } else {
                        slots[i].value = Some(&f.value);
                        slots[i].span = f.key.span;
                    }
                }
                None => {
                    let mut e =
                        Error::new(ErrorKind::Name, f.key.span, format!("a prism has no field `{}`", f.key.name))
                            .label("unknown field");
                    e = match did_you_mean(&f.key.name, FIELDS) {
                        Some(m) => e.hint(format!("did you mean `{m}`?")),
                        None => e.hint("a prism has h (along y), w (along z), l (along x) and its centre xc, yc, zc"),
                    };
                    self.err(e);
                }
            }
        }
        slots
    }

    /// Check `in`, `open` and `foot`; returns (parent, open along x, consistent).
    fn prism_modifiers(
        &mut self,
        p: &'a ast::Prism,
        prisms: &[PrismSlot<'a>],
        index: &HashMap<&'a str, usize>,
    ) -> (Option<usize>, bool, bool) {
        let mut valid = true;
        let mut parent = None;
        let void = p.sign == ast::Sign::Minus;
        match (&p.parent, void) {
            (None, true) => {
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        p.sign_span,
                        format!("void `{}` does not say which prism it is cut from", p.name.name),
                    )
                    .label("a void needs a parent")
                    .hint(format!("write `prism {} - in PARENT {{ ... }}`", p.name.name)),
                );
                valid = false;
            }
            (Some(id), false) => {
                self.err(
                    Error::new(ErrorKind::Name, id.span, "only a void (`-`) is cut from a parent prism")
                        .label("on a `+` prism")
                        .related(p.sign_span, "this prism adds material")
                        .hint("remove `in ...`, or make the prism a void with `-`"),
                );
                valid = false;
            }
            (Some(id), true) => match index.get(id.name.as_str()) {
                Some(&i) if prisms[i].ast.name.name == p.name.name => {
                    self.err(Error::new(ErrorKind::Name, id.span, "a void cannot be cut from itself").label("itself"));
                    valid = false;
                }
                Some(&i) if prisms[i].ast.sign == ast::Sign::Minus => {
                    self.err(
                        Error::new(ErrorKind::Name, id.span, format!("`{}` is itself a void", id.name))
                            .label("not material")
                            .related(prisms[i].ast.name.span, "declared as a void here")
                            .hint("cut a void from a `+` prism"),
                    );
                    valid = false;
                }
                Some(&i) => parent = Some(i),
                None => {
                    self.unknown_prism(id, prisms.iter().map(|p| p.ast.name.name.as_str()));
                    valid = false;
                }
            },
            (None, false) => {}
        }
        let mut open_x = false;
        if let Some(axis) = &p.open {
            if !void {
                self.err(
                    Error::new(ErrorKind::Name, axis.span, "only a void can be open")
                        .label("on a `+` prism")
                        .hint("`open x` makes a void run the full length of its parent"),
                );
                valid = false;
            } else if axis.name != "x" {
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        axis.span,
                        format!("a void can be open along x only, not `{}`", axis.name),
                    )
                    .label("not x")
                    .hint("the body is a tube along x: write `open x`"),
                );
                valid = false;
            } else {
                open_x = true;
                for label in ["l", "xc"] {
                    if let Some(field) = p.fields.iter().find(|fd| fd.key.name == label) {
                        self.err(
                            Error::new(
                                ErrorKind::Name,
                                field.key.span,
                                format!("an open void takes its `{label}` from its parent"),
                            )
                            .label("not allowed with `open x`")
                            .related(axis.span, "open along x")
                            .hint(format!("remove `{label} = ...;`")),
                        );
                        valid = false;
                    }
                }
            }
        }
        if let (Some(span), true) = (p.foot, void) {
            self.err(
                Error::new(ErrorKind::Name, span, "a void is a foot when its parent is")
                    .label("`foot` on a void")
                    .hint("mark the parent prism as `foot` instead"),
            );
            valid = false;
        }
        (parent, open_x, valid)
    }

    fn unknown_prism<'n>(&mut self, id: &ast::Ident, names: impl Iterator<Item = &'n str>) {
        if let Some(owner) = self.prism_owner.get(id.name.as_str()) {
            self.err(
                Error::new(ErrorKind::Name, id.span, format!("prism `{}` belongs to segment `{owner}`", id.name))
                    .label("another segment's prism")
                    .hint("a segment can only use its own prisms"),
            );
            return;
        }
        let mut e = Error::new(ErrorKind::Name, id.span, format!("no prism is named `{}` in this segment", id.name))
            .label("unknown prism");
        if let Some(m) = did_you_mean(&id.name, names) {
            e = e.hint(format!("did you mean `{m}`?"));
        }
        self.err(e);
    }

    /// `stiffness_model = series;` or `= series + junction;` (which parses as a sum of names).
    fn stiffness_model(&mut self, set: &ast::Setting) -> Option<StiffnessModel> {
        fn words(e: &ast::Expr, out: &mut String) -> bool {
            match &e.kind {
                ast::ExprKind::Path(parts) if parts.len() == 1 => {
                    out.push_str(&parts[0].name);
                    true
                }
                ast::ExprKind::Binary(ast::BinOp::Add, a, b) => {
                    let ok = words(a, out);
                    out.push('+');
                    ok && words(b, out)
                }
                _ => false,
            }
        }
        let mut name = String::new();
        let is_name = words(&set.value, &mut name);
        if let Some(m) = StiffnessModel::from_name(&name).filter(|_| is_name) {
            return Some(m);
        }
        let models: Vec<&str> = StiffnessModel::ALL.iter().map(|m| m.name()).collect();
        let mut e = Error::new(ErrorKind::Name, set.value.span, "unknown stiffness model").label(if is_name {
            "not a stiffness model"
        } else {
            "expected the name of a stiffness model"
        });
        if let Some(m) = did_you_mean(&name, models.iter().copied()).filter(|_| is_name) {
            e = e.hint(format!("did you mean `{}`?", m.replace('+', " + ")));
        }
        e = e.hint(
            "`series` is the paper's springs in series; `series + junction` (the default) adds the compliance \
             where a small section feeds a large one",
        );
        self.err(e);
        None
    }

    fn segment_material(&mut self, set: &ast::Setting) -> Option<model::Material> {
        match &set.value.kind {
            ast::ExprKind::Path(parts) if parts.len() == 1 => {
                let name = &parts[0];
                if let Some(m) = self.materials.iter().find(|m| m.name == name.name) {
                    return Some(m.clone());
                }
                let declared =
                    self.file.items.iter().any(|i| matches!(i, ast::Item::Material(b) if b.name.name == name.name));
                if !declared {
                    if let Some(lib) = super::materials::find(&name.name) {
                        let m = lib.material(name.span);
                        self.materials.push(m.clone());
                        return Some(m);
                    }
                    let names: Vec<&str> = self
                        .file
                        .items
                        .iter()
                        .filter_map(|i| match i {
                            ast::Item::Material(b) => Some(b.name.name.as_str()),
                            _ => None,
                        })
                        .collect();
                    let library = super::materials::library();
                    let mut e = Error::new(ErrorKind::Name, name.span, format!("no material is named `{}`", name.name))
                        .label("unknown material");
                    let all = names.iter().copied().chain(library.iter().map(|m| m.name));
                    e = match did_you_mean(&name.name, all) {
                        Some(m) => e.hint(format!("did you mean `{m}`?")),
                        None if names.is_empty() => e.hint(
                            "declare it (`material NAME { density = ...; youngs_modulus = ...; }`) or name a built-in one (`softbot materials` lists them)",
                        ),
                        None => e.hint(format!("the materials are: {}", names.join(", "))),
                    };
                    self.err(e);
                }
                None
            }
            _ => {
                self.err(
                    Error::new(ErrorKind::Name, set.value.span, "expected the name of a material")
                        .label("not a material name")
                        .hint("write `material = NAME;`"),
                );
                None
            }
        }
    }

    /// Resolve a segment definition lazily, detecting cycles.
    fn resolve(&mut self, key: Key, use_span: Span) -> Option<Typed> {
        let (state, name, def_span) = {
            let seg = self.seg();
            match key {
                Key::Length => (
                    &seg.length_state,
                    "length".to_string(),
                    seg.length.map(|e| e.span).or(seg.length_free.map(|f| f.span)).unwrap_or(use_span),
                ),
                Key::Let(i) => (&seg.lets[i].state, seg.lets[i].ast.name.name.clone(), seg.lets[i].ast.name.span),
                Key::Field(p, f) => (
                    &seg.prisms[p].fields[f].state,
                    format!("{}.{}", seg.prisms[p].ast.name.name, FIELDS[f]),
                    seg.prisms[p].fields[f].span,
                ),
            }
        };
        match state {
            State::Done(t) => return Some(t.clone()),
            State::Failed => return None,
            State::Busy => {
                self.cycle_error(&name, use_span);
                return None;
            }
            State::Todo => {}
        }
        if self.stack.len() >= MAX_DEFINITION_DEPTH {
            self.err(
                Error::new(ErrorKind::Limit, use_span, "definitions refer to each other too deeply")
                    .label(format!("more than {MAX_DEFINITION_DEPTH} levels")),
            );
            return None;
        }
        self.set_state(key, State::Busy);
        self.stack.push((name.clone(), def_span));
        let result = match key {
            Key::Length => match (self.seg().length, self.seg().length_free) {
                (_, Some(free)) => self.free_variable("length", free, Some(Dim::LENGTH), true),
                (Some(e), None) => self.lower(e).filter(|t| self.expect_dim(t, Dim::LENGTH, e.span, "length")),
                (None, None) => None,
            },
            Key::Let(i) => {
                let l = self.seg().lets[i].ast;
                match &l.value {
                    ast::Value::Fixed(e) => self.lower(e),
                    ast::Value::Free(free) => self.free_variable(&name, free, None, false),
                }
            }
            Key::Field(p, f) => self.field(p, f, &name),
        };
        self.stack.pop();
        self.set_state(
            key,
            match &result {
                Some(t) => State::Done(t.clone()),
                None => State::Failed,
            },
        );
        result
    }

    fn set_state(&mut self, key: Key, state: State<Typed>) {
        let seg = self.seg_mut();
        match key {
            Key::Length => seg.length_state = state,
            Key::Let(i) => seg.lets[i].state = state,
            Key::Field(p, f) => seg.prisms[p].fields[f].state = state,
        }
    }

    /// Lower prism `p`'s field `f`.
    fn field(&mut self, p: usize, f: usize, name: &str) -> Option<Typed> {
        let (value, open_x, parent, prism_name, prism_span) = {
            let slot = &self.seg().prisms[p];
            (slot.fields[f].value, slot.open_x, slot.parent, slot.ast.name.name.clone(), slot.ast.name.span)
        };
        if open_x && (f == L || f == XC) {
            let parent = parent?;
            let pspan = self.seg().prisms[parent].ast.name.span;
            return self.resolve(Key::Field(parent, f), pspan);
        }
        let Some(value) = value else {
            if f == XC || f == ZC {
                return Some(Typed { expr: Expr::Const(0.0), dim: Dim::LENGTH, bare: false, defined: None });
            }
            let what =
                ["the height (along y)", "the width (along z)", "the length (along x)", "", "the centre height", ""][f];
            self.err(
                Error::new(ErrorKind::Name, prism_span, format!("prism `{prism_name}` has no `{}`", FIELDS[f]))
                    .label(format!("`{}` missing", FIELDS[f]))
                    .hint(format!("add `{} = ...;`, {what} of the prism", FIELDS[f])),
            );
            return None;
        };
        let positive = f <= L;
        match value {
            ast::Value::Fixed(e) => {
                let t = self.lower(e)?;
                if !self.expect_dim(&t, Dim::LENGTH, e.span, name) {
                    return None;
                }
                if let (true, Some(v)) = (positive, t.expr.as_const()) {
                    if v <= 0.0 {
                        self.err(
                            Error::new(ErrorKind::Value, e.span, format!("`{name}` must be positive"))
                                .label(format!("{} mm", fmt_mm(v)))
                                .hint("a prism's h, w and l are lengths greater than zero"),
                        );
                        return None;
                    }
                }
                Some(t)
            }
            ast::Value::Free(free) => self.free_variable(name, free, Some(Dim::LENGTH), positive),
        }
    }

    /// Create a free variable from `free MIN..MAX [start S]`.
    fn free_variable(&mut self, name: &str, free: &ast::Free, want: Option<Dim>, positive: bool) -> Option<Typed> {
        let min = self.lower(&free.min);
        let max = self.lower(&free.max);
        let start = free.start.as_ref().map(|s| (self.lower(s), s.span));
        let (min, max) = (min?, max?);
        let dim = want.unwrap_or(min.dim);
        let mut ok = self.expect_dim(&min, dim, free.min.span, &format!("{name} (lower bound)"));
        ok &= self.expect_dim(&max, dim, free.max.span, &format!("{name} (upper bound)"));
        if !ok {
            return None;
        }
        let fixed = |t: &Typed| t.expr.as_const();
        let (Some(lo), Some(hi)) = (fixed(&min), fixed(&max)) else {
            let span = if fixed(&min).is_none() { free.min.span } else { free.max.span };
            self.err(
                Error::new(ErrorKind::Value, span, "bounds of a free variable must be fixed values")
                    .label("depends on another free variable")
                    .hint("tie variables together with a `constraint` instead"),
            );
            return None;
        };
        if lo >= hi {
            let what = if lo > hi { "is above" } else { "equals" };
            let mut e = Error::new(
                ErrorKind::Value,
                free.min.span.to(free.max.span),
                format!("the lower bound {what} the upper bound"),
            )
            .label(format!("{} .. {}", fmt_si(lo, dim), fmt_si(hi, dim)));
            e = if lo > hi {
                e.hint("write `free MIN..MAX` with MIN < MAX")
            } else {
                e.hint("for a fixed value, write it without `free`")
            };
            self.err(e);
            return None;
        }
        if positive && lo <= 0.0 {
            self.err(
                Error::new(
                    ErrorKind::Value,
                    free.min.span,
                    format!("`{name}` must stay positive, but its lower bound is {}", fmt_si(lo, dim)),
                )
                .label("not positive")
                .hint("give a lower bound above zero, e.g. `free 1mm..40mm`"),
            );
            return None;
        }
        let start =
            match start {
                None => 0.5 * (lo + hi),
                Some((t, span)) => {
                    let t = t?;
                    if !self.expect_dim(&t, dim, span, &format!("{name} (start)")) {
                        return None;
                    }
                    let Some(s) = t.expr.as_const() else {
                        self.err(
                            Error::new(ErrorKind::Value, span, "a start value must be fixed")
                                .label("depends on a free variable"),
                        );
                        return None;
                    };
                    if s < lo || s > hi {
                        self.err(
                            Error::new(ErrorKind::Value, span, "the start value lies outside the bounds").label(
                                format!("{} is not in {} .. {}", fmt_si(s, dim), fmt_si(lo, dim), fmt_si(hi, dim)),
                            ),
                        );
                        return None;
                    }
                    s
                }
            };
        let seg = self.seg_mut();
        let index = seg.vars.len();
        seg.vars.push(Variable { name: name.to_string(), min: lo, max: hi, start, dim, span: free.span });
        Some(Typed { expr: Expr::Var(index), dim, bare: false, defined: None })
    }

    /// `name`, `name.field` or `length` inside a segment.
    pub(super) fn segment_path(&mut self, parts: &[ast::Ident], span: Span) -> Option<Typed> {
        let first = &parts[0];
        let name = first.name.as_str();
        if parts.len() == 1 {
            if name == "length" && (self.seg().length.is_some() || self.seg().length_free.is_some()) {
                return self.resolve(Key::Length, first.span);
            }
            if let Some(&i) = self.seg().let_index.get(name) {
                let def = self.seg().lets[i].ast.span;
                return self
                    .resolve(Key::Let(i), first.span)
                    .map(|t| Typed { defined: Some((def, name.to_string())), ..t });
            }
            if let Some(&i) = self.param_index.get(name) {
                return self.param_use(i, first.span);
            }
            if self.seg().prism_index.contains_key(name) {
                self.err(
                    Error::new(ErrorKind::Name, span, format!("`{name}` is a prism, not a value"))
                        .label("a prism")
                        .hint(format!("name one of its dimensions: `{name}.h`, `{name}.w`, `{name}.l`, `{name}.xc`, `{name}.yc` or `{name}.zc`")),
                );
                return None;
            }
            self.unknown_name(parts, span);
            return None;
        }
        let field = &parts[1];
        let Some(&p) = self.seg().prism_index.get(name) else {
            if self.maybe_dropped(name) {
                return None;
            }
            if self.prism_owner.contains_key(name) {
                self.unknown_name(parts, span);
            } else {
                let names: Vec<String> = self.seg().prisms.iter().map(|p| p.ast.name.name.clone()).collect();
                let mut e =
                    Error::new(ErrorKind::Name, first.span, format!("no prism is named `{name}` in this segment"))
                        .label("unknown prism");
                if let Some(m) = did_you_mean(name, names.iter().map(String::as_str)) {
                    e = e.hint(format!("did you mean `{m}.{}`?", field.name));
                }
                self.err(e);
            }
            return None;
        };
        let Some(f) = FIELDS.iter().position(|n| *n == field.name) else {
            let mut e = Error::new(ErrorKind::Name, field.span, format!("a prism has no field `{}`", field.name))
                .label("unknown field");
            e = match did_you_mean(&field.name, FIELDS) {
                Some(m) => e.hint(format!("did you mean `{name}.{m}`?")),
                None => e.hint("a prism has h, w, l, xc, yc and zc"),
            };
            self.err(e);
            return None;
        };
        self.resolve(Key::Field(p, f), span)
    }

    /// `lengths(a, b, ...)`: the sum of the prisms' lengths, fore-aft copies included.
    pub(super) fn lengths(&mut self, args: &[ast::Expr], span: Span) -> Option<Typed> {
        if self.seg.is_none() {
            self.err(
                Error::new(ErrorKind::Name, span, "`lengths(...)` can only be used inside a segment")
                    .label("outside a segment"),
            );
            return None;
        }
        let mut total = Expr::Const(0.0);
        for a in args {
            let ast::ExprKind::Path(parts) = &a.kind else {
                self.err(Error::new(ErrorKind::Name, a.span, "`lengths` takes prism names").label("not a prism name"));
                return None;
            };
            if parts.len() != 1 {
                self.err(
                    Error::new(ErrorKind::Name, a.span, "`lengths` takes prism names")
                        .label("not a prism name")
                        .hint(format!("write `{}`", parts[0].name)),
                );
                return None;
            }
            let id = &parts[0];
            let Some(&p) = self.seg().prism_index.get(id.name.as_str()) else {
                let names: Vec<String> = self.seg().prisms.iter().map(|p| p.ast.name.name.clone()).collect();
                self.unknown_prism(id, names.iter().map(String::as_str));
                return None;
            };
            let l = self.resolve(Key::Field(p, L), id.span)?;
            let xc = self.resolve(Key::Field(p, XC), id.span)?;
            // Under fore-aft symmetry an off-centre prism has a mirror copy of the same length.
            let fore_aft = self.seg().symmetry.fore_aft;
            let copies = if fore_aft && !xc.expr.is_zero() { 2.0 } else { 1.0 };
            total = Expr::add(total, Expr::mul(Expr::Const(copies), l.expr));
        }
        Some(Typed { expr: total, dim: Dim::LENGTH, bare: false, defined: None })
    }

    /// Declared prisms followed by their mirror copies. Returns the prisms and, for each
    /// declared prism, the indices of it and its copies keyed by mirror.
    #[allow(clippy::type_complexity)]
    fn build_prisms(
        &mut self,
        ctx: &SegCtx<'a>,
        declared: &[[Expr; 6]],
        symmetry: Symmetry,
    ) -> (Vec<model::Prism>, Vec<Vec<(Mirror, usize)>>) {
        let mut prisms: Vec<model::Prism> = Vec::new();
        let mut copies_of: Vec<Vec<(Mirror, usize)>> = vec![Vec::new(); declared.len()];
        // Parents first need their indices: place every declared prism and its copies in order.
        for (i, fields) in declared.iter().enumerate() {
            let slot = &ctx.prisms[i];
            let mirror_x = symmetry.fore_aft && !fields[XC].is_zero();
            let mirror_z = symmetry.bilateral && !fields[ZC].is_zero();
            for (mx, mz) in [(false, false), (true, false), (false, true), (true, true)] {
                if (mx && !mirror_x) || (mz && !mirror_z) {
                    continue;
                }
                let mirror = Mirror { x: mx, z: mz };
                let mut f = fields.clone();
                if mx {
                    f[XC] = Expr::neg(f[XC].clone());
                }
                if mz {
                    f[ZC] = Expr::neg(f[ZC].clone());
                }
                let suffix = match (mx, mz) {
                    (false, false) => String::new(),
                    (true, false) => "[-x]".into(),
                    (false, true) => "[-z]".into(),
                    (true, true) => "[-x-z]".into(),
                };
                copies_of[i].push((mirror, prisms.len()));
                let [h, w, l, xc, yc, zc] = f;
                prisms.push(model::Prism {
                    name: format!("{}{suffix}", slot.ast.name.name),
                    shape: model::ShapeKind::Box,
                    sign: if slot.ast.sign == ast::Sign::Plus { 1 } else { -1 },
                    foot: false,
                    parent: None,
                    open_x: slot.open_x,
                    mirror_of: (mx || mz).then_some(copies_of[i][0].1),
                    mirror,
                    h,
                    w,
                    l,
                    xc,
                    yc,
                    zc,
                    span: slot.ast.span,
                });
            }
        }
        // Parents and feet: a void's copy lives in the parent's matching copy.
        for (i, slot) in ctx.prisms.iter().enumerate() {
            let foot = match slot.parent {
                Some(p) => ctx.prisms[p].ast.foot.is_some(),
                None => slot.ast.foot.is_some(),
            };
            for &(mirror, index) in &copies_of[i] {
                prisms[index].foot = foot;
                if let Some(p) = slot.parent {
                    let want = |m: Mirror| copies_of[p].iter().find(|(pm, _)| *pm == m).map(|(_, j)| *j);
                    let exact = want(mirror);
                    let fallback = want(Mirror { x: mirror.x, z: false })
                        .or_else(|| want(Mirror { x: false, z: mirror.z }))
                        .unwrap_or(copies_of[p][0].1);
                    prisms[index].parent = Some(exact.unwrap_or(fallback));
                }
            }
        }
        // Mirror copies must not overlap their originals (when fixed, report now).
        for (i, slot) in ctx.prisms.iter().enumerate() {
            let fields = &declared[i];
            for (axis, on, c, len) in [("x", symmetry.fore_aft, XC, L), ("z", symmetry.bilateral, ZC, W)] {
                if !on || fields[c].is_zero() {
                    continue;
                }
                if let (Some(cv), Some(lv)) = (fields[c].as_const(), fields[len].as_const()) {
                    if cv.abs() < 0.5 * lv * (1.0 - 1e-12) {
                        let plane = if axis == "x" { "y-z plane (fore-aft)" } else { "x-y plane (bilateral)" };
                        let fc = FIELDS[c];
                        let fl = FIELDS[len];
                        self.err(
                            Error::new(
                                ErrorKind::Symmetry,
                                slot.ast.name.span,
                                format!("prism `{}` overlaps its own mirror copy across the {plane}", slot.ast.name.name),
                            )
                            .label(format!("{fc} = {} mm but {fl}/2 = {} mm", fmt_mm(cv), fmt_mm(0.5 * lv)))
                            .hint(format!(
                                "put the prism on the plane ({fc} = 0 mm) or move it off by at least half its {fl}: |{fc}| >= {fl}/2"
                            )),
                        );
                    }
                }
            }
        }
        (prisms, copies_of)
    }

    /// Walls, mirror non-overlap, positive dimensions and the user's constraints.
    fn constraints(
        &mut self,
        s: &'a ast::Segment,
        prisms: &[model::Prism],
        copies_of: &[Vec<(Mirror, usize)>],
        remap: &[usize],
        start: &[f64],
    ) -> Vec<model::Constraint> {
        let mut out = Vec::new();
        let ctx_prisms: Vec<(&'a ast::Prism, Option<usize>, bool)> =
            self.seg().prisms.iter().map(|p| (p.ast, p.parent, p.open_x)).collect();

        // Walls: collect `wall` statements per void.
        let mut walls: HashMap<usize, (&'a ast::Wall, Vec<WallSpec>)> = HashMap::new();
        for st in &s.statements {
            let ast::Statement::Wall(w) = st else {
                continue;
            };
            let Some(&i) = self.seg().prism_index.get(w.void.name.as_str()) else {
                let names: Vec<String> = ctx_prisms.iter().map(|p| p.0.name.name.clone()).collect();
                self.unknown_prism(&w.void, names.iter().map(String::as_str));
                continue;
            };
            let (past, _, open_x) = ctx_prisms[i];
            if past.sign != ast::Sign::Minus {
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        w.void.span,
                        format!("`{}` is not a void, so it has no walls", w.void.name),
                    )
                    .label("a `+` prism")
                    .related(past.name.span, "declared here")
                    .hint("`wall V >= t;` constrains the material around void V"),
                );
                continue;
            }
            if let Some((first, _)) = walls.get(&i) {
                let first = first.span;
                self.err(
                    Error::new(ErrorKind::Name, w.span, format!("the walls of `{}` are given twice", w.void.name))
                        .label("again here")
                        .related(first, "first given here")
                        .hint("put every side in one statement: `wall V >= 2mm, top >= 3mm;`"),
                );
                continue;
            }
            let Some(t) = self.lower_const(&w.min, Dim::LENGTH, "wall thickness") else {
                continue;
            };
            if t < 0.0 {
                self.err(
                    Error::new(ErrorKind::Value, w.min.span, "a wall thickness cannot be negative")
                        .label(format!("{} mm", fmt_mm(t))),
                );
                continue;
            }
            let mut sides: Vec<WallSpec> = WallSide::ALL.iter().map(|s| (*s, t, w.min.span)).collect();
            for side in &w.sides {
                let names: &[WallSide] = match side.side.name.as_str() {
                    "top" => &[WallSide::Top],
                    "bottom" => &[WallSide::Bottom],
                    "left" => &[WallSide::Left],
                    "right" => &[WallSide::Right],
                    "front" => &[WallSide::Front],
                    "back" => &[WallSide::Back],
                    "sides" => &[WallSide::Left, WallSide::Right],
                    "ends" => &[WallSide::Front, WallSide::Back],
                    other => {
                        let all = ["top", "bottom", "left", "right", "front", "back", "sides", "ends"];
                        let mut e =
                            Error::new(ErrorKind::Name, side.side.span, format!("a wall has no side `{other}`"))
                                .label("unknown side");
                        e = match did_you_mean(other, all) {
                            Some(m) => e.hint(format!("did you mean `{m}`?")),
                            None => e.hint(format!("the sides are: {}", all.join(", "))),
                        };
                        self.err(e);
                        continue;
                    }
                };
                if open_x && names.iter().any(|n| matches!(n, WallSide::Front | WallSide::Back)) {
                    self.err(
                        Error::new(
                            ErrorKind::Name,
                            side.side.span,
                            format!("`{}` is open along x and has no end walls", w.void.name),
                        )
                        .label("no such wall"),
                    );
                    continue;
                }
                let Some(ts) = self.lower_const(&side.min, Dim::LENGTH, "wall thickness") else {
                    continue;
                };
                for n in names {
                    if let Some(entry) = sides.iter_mut().find(|e| e.0 == *n) {
                        *entry = (*n, ts, side.min.span);
                    }
                }
            }
            walls.insert(i, (w, sides));
        }

        for (i, (past, parent, open_x)) in ctx_prisms.iter().enumerate() {
            let Some(parent) = parent else { continue };
            let v = &prisms[copies_of[i][0].1];
            let p = &prisms[copies_of[*parent][0].1];
            let sides = walls
                .get(&i)
                .map(|(_, s)| s.clone())
                .unwrap_or_else(|| WallSide::ALL.iter().map(|s| (*s, 0.0, past.name.span)).collect());
            let half = |e: &Expr| Expr::mul(Expr::Const(0.5), e.clone());
            let mut thin: Vec<(WallSide, f64, f64, Span)> = Vec::new();
            for (side, t, tspan) in sides {
                let (outer, inner) = match side {
                    WallSide::Top => (Expr::add(p.yc.clone(), half(&p.h)), Expr::add(v.yc.clone(), half(&v.h))),
                    WallSide::Bottom => (Expr::sub(v.yc.clone(), half(&v.h)), Expr::sub(p.yc.clone(), half(&p.h))),
                    WallSide::Left => (Expr::add(p.zc.clone(), half(&p.w)), Expr::add(v.zc.clone(), half(&v.w))),
                    WallSide::Right => (Expr::sub(v.zc.clone(), half(&v.w)), Expr::sub(p.zc.clone(), half(&p.w))),
                    WallSide::Front => (Expr::add(p.xc.clone(), half(&p.l)), Expr::add(v.xc.clone(), half(&v.l))),
                    WallSide::Back => (Expr::sub(v.xc.clone(), half(&v.l)), Expr::sub(p.xc.clone(), half(&p.l))),
                };
                if *open_x && matches!(side, WallSide::Front | WallSide::Back) {
                    continue;
                }
                // Skip a wall whose mirror twin (left/right, front/back) is already listed.
                let twin = match side {
                    WallSide::Right => Some((WallSide::Left, v.zc == p.zc)),
                    WallSide::Back => Some((WallSide::Front, v.xc == p.xc)),
                    _ => None,
                };
                if let Some((other, centred)) = twin {
                    let same_t = out.iter().any(|c: &model::Constraint| {
                        c.kind == ConstraintKind::Wall { void: copies_of[i][0].1, side: other }
                            && c.rhs == Expr::Const(t)
                    });
                    if centred && same_t {
                        continue;
                    }
                }
                let thickness = Expr::sub(outer, inner);
                if let Some(value) = thickness.as_const() {
                    if value < t - 1e-12 {
                        thin.push((side, value, t, tspan));
                    }
                    continue; // fixed: nothing for the solver
                }
                out.push(model::Constraint {
                    name: format!("wall {} {}", past.name.name, side.name()),
                    kind: ConstraintKind::Wall { void: copies_of[i][0].1, side },
                    relation: Relation::Ge,
                    lhs: thickness,
                    rhs: Expr::Const(t),
                    dim: Dim::LENGTH,
                    span: tspan,
                });
            }
            if !thin.is_empty() {
                let (ppast, _, _) = ctx_prisms[*parent];
                let contained = thin.iter().all(|(_, _, t, _)| *t == 0.0);
                let msg = if contained {
                    format!("void `{}` does not fit inside `{}`", past.name.name, ppast.name.name)
                } else {
                    format!("walls around void `{}` are thinner than required", past.name.name)
                };
                let walls: Vec<String> = thin
                    .iter()
                    .map(|(side, v, t, _)| format!("{} {} mm (needs {} mm)", side.name(), fmt_mm(*v), fmt_mm(*t)))
                    .collect();
                let mut e = Error::new(ErrorKind::Constraint, past.name.span, msg)
                    .label(format!("walls: {}", walls.join(", ")))
                    .related(ppast.name.span, "the parent prism")
                    .hint("shrink the void or grow its parent");
                if !contained {
                    e = e.related(thin[0].3, "required thickness");
                }
                self.err(e);
            }
        }

        // Mirror copies must not overlap their originals; dimensions must stay positive.
        for (i, (past, _, _)) in ctx_prisms.iter().enumerate() {
            let original = &prisms[copies_of[i][0].1];
            for (has, c, len, axis) in [
                (copies_of[i].iter().any(|(m, _)| m.x), &original.xc, &original.l, "x"),
                (copies_of[i].iter().any(|(m, _)| m.z), &original.zc, &original.w, "z"),
            ] {
                if !has || (c.as_const().is_some() && len.as_const().is_some()) {
                    continue;
                }
                let sign = if c.eval(start) < 0.0 { -1.0 } else { 1.0 };
                out.push(model::Constraint {
                    name: format!(
                        "mirror {} clear of the {} plane",
                        past.name.name,
                        if axis == "x" { "y-z" } else { "x-y" }
                    ),
                    kind: ConstraintKind::Mirror { prism: copies_of[i][0].1 },
                    relation: Relation::Ge,
                    lhs: Expr::mul(Expr::Const(sign), c.clone()),
                    rhs: Expr::mul(Expr::Const(0.5), len.clone()),
                    dim: Dim::LENGTH,
                    span: past.name.span,
                });
            }
            for (f, e) in [(H, &original.h), (W, &original.w), (L, &original.l)] {
                if e.as_const().is_some() || matches!(e, Expr::Var(_)) {
                    continue;
                }
                out.push(model::Constraint {
                    name: format!("{}.{} > 0", past.name.name, FIELDS[f]),
                    kind: ConstraintKind::Positive { prism: copies_of[i][0].1 },
                    relation: Relation::Ge,
                    lhs: e.clone(),
                    rhs: Expr::Const(MIN_DIMENSION),
                    dim: Dim::LENGTH,
                    span: past.name.span,
                });
            }
        }

        // Prisms glued end to end by definition must overlap in y and z (semantic::contact).
        out.extend(super::contact::constraints(prisms, start));

        // The user's constraints.
        for st in &s.statements {
            let ast::Statement::Constraint(c) = st else {
                continue;
            };
            let (lhs, rhs) = (self.lower(&c.lhs), self.lower(&c.rhs));
            let (Some(mut lhs), Some(mut rhs)) = (lhs, rhs) else {
                continue;
            };
            if lhs.dim != rhs.dim {
                let mut e = Error::new(
                    ErrorKind::Dimension,
                    c.lhs.span.to(c.rhs.span),
                    format!("cannot compare {} with {}", lhs.dim.describe(), rhs.dim.describe()),
                )
                .label("mismatched dimensions")
                .related(c.lhs.span, lhs.dim.describe())
                .related(c.rhs.span, rhs.dim.describe());
                if lhs.bare || rhs.bare {
                    e = e.hint("did you forget a unit?");
                }
                self.err(e);
                continue;
            }
            lhs.expr.remap(remap);
            rhs.expr.remap(remap);
            let (relation, lhs_e, rhs_e) = match c.relation {
                ast::Relation::Ge => (Relation::Ge, lhs.expr, rhs.expr),
                ast::Relation::Le => (Relation::Ge, rhs.expr, lhs.expr),
                ast::Relation::Eq => (Relation::Eq, lhs.expr, rhs.expr),
            };
            let slack = Expr::sub(lhs_e.clone(), rhs_e.clone());
            if let Some(v) = slack.as_const() {
                let holds = match relation {
                    Relation::Ge => v >= -1e-12,
                    Relation::Eq => v.abs() <= 1e-12 * (lhs_e.as_const().unwrap_or(0.0).abs().max(1e-300)),
                };
                if !holds {
                    self.err(
                        Error::new(ErrorKind::Constraint, c.span, "this constraint can never hold")
                            .label(format!(
                                "both sides are fixed, and {}",
                                describe_fixed(&lhs_e, &rhs_e, relation, lhs.dim)
                            ))
                            .hint("change the values it compares"),
                    );
                } else {
                    self.err(
                        Error::new(ErrorKind::Constraint, c.span, "this constraint always holds")
                            .label("both sides are fixed")
                            .hint("it constrains nothing; remove it or compare something free")
                            .warning(),
                    );
                }
                continue;
            }
            let text = self.file_text_hint(c);
            let kind = if is_field_path(&c.lhs) && is_field_path(&c.rhs) && c.relation != ast::Relation::Eq {
                ConstraintKind::Ordering
            } else {
                ConstraintKind::User
            };
            out.push(model::Constraint {
                name: text,
                kind,
                relation,
                lhs: lhs_e,
                rhs: rhs_e,
                dim: lhs.dim,
                span: c.span,
            });
        }
        out
    }

    fn file_text_hint(&self, c: &ast::Constraint) -> String {
        format!("{} {} {}", crate::syntax::format_expr(&c.lhs), c.relation.symbol(), crate::syntax::format_expr(&c.rhs))
    }

    /// The targets of a segment or a body.
    pub(super) fn targets(&mut self, declared: &[&'a ast::Target]) -> Vec<model::Target> {
        let mut out: Vec<model::Target> = Vec::new();
        let mut seen: HashMap<Quantity, Span> = HashMap::new();
        for &t in declared {
            let Some(q) = Quantity::from_name(&t.quantity.name) else {
                let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
                let mut e =
                    Error::new(ErrorKind::Name, t.quantity.span, format!("unknown quantity `{}`", t.quantity.name))
                        .label("not a quantity");
                let dotted = t.quantity.name.replace('.', "_");
                e = match did_you_mean(&dotted, names.iter().copied()) {
                    Some(m) => {
                        e.hint(format!("did you mean `{}`?", Quantity::from_name(m).map_or(m, |q| q.info().spec_name)))
                    }
                    None => e.hint(format!("targets: {}", Quantity::spec_names())),
                };
                self.err(e);
                continue;
            };
            if let Some(first) = seen.insert(q, t.quantity.span) {
                self.err(
                    Error::new(ErrorKind::Name, t.quantity.span, format!("`{}` has two targets", t.quantity.name))
                        .label("second target")
                        .related(first, "first target"),
                );
                continue;
            }
            let Some(value) = self.lower_const(&t.value, q.dim(), &t.quantity.name) else {
                continue;
            };
            let weight = match &t.weight {
                None => 1.0,
                Some(w) => match self.lower_const(w, Dim::NONE, "weight") {
                    Some(v) if v >= 0.0 => v,
                    Some(v) => {
                        self.err(
                            Error::new(ErrorKind::Value, w.span, "a weight cannot be negative").label(format!("{v}")),
                        );
                        continue;
                    }
                    None => continue,
                },
            };
            let tolerance = match &t.tolerance {
                None => Tolerance::Relative(DEFAULT_TOLERANCE),
                Some(tol) => {
                    let Some(tt) = self.lower(tol) else { continue };
                    let v = tt.expr.as_const();
                    let tolerance = if tt.dim.is_none() {
                        v.map(Tolerance::Relative)
                    } else if tt.dim == q.dim() {
                        v.map(Tolerance::Absolute)
                    } else {
                        self.err(
                            Error::new(
                                ErrorKind::Dimension,
                                tol.span,
                                format!(
                                    "a tolerance is relative (`0.1%`) or {} like its target, not {}",
                                    q.dim().describe(),
                                    tt.dim.describe()
                                ),
                            )
                            .label(format!("this is {}", tt.dim.describe())),
                        );
                        continue;
                    };
                    match tolerance {
                        Some(Tolerance::Relative(r) | Tolerance::Absolute(r)) if r > 0.0 => tolerance.expect("matched"),
                        Some(_) => {
                            self.err(
                                Error::new(ErrorKind::Value, tol.span, "a tolerance must be positive")
                                    .label("not positive"),
                            );
                            continue;
                        }
                        None => {
                            self.err(
                                Error::new(ErrorKind::Value, tol.span, "a tolerance must be a fixed value")
                                    .label("depends on a free variable"),
                            );
                            continue;
                        }
                    }
                }
            };
            if value == 0.0 && matches!(tolerance, Tolerance::Relative(_)) {
                self.err(
                    Error::new(ErrorKind::Value, t.value.span, "a relative error is undefined for a zero target")
                        .label("target is zero")
                        .hint(format!("give an absolute tolerance, e.g. `tolerance 0.01 {}`", q.dim().example_unit())),
                );
                continue;
            }
            out.push(model::Target { quantity: q, value, weight, tolerance, span: t.span });
        }
        out
    }
}

fn is_field_path(e: &ast::Expr) -> bool {
    matches!(&e.kind, ast::ExprKind::Path(p) if p.len() == 2)
}

fn describe_fixed(lhs: &Expr, rhs: &Expr, relation: Relation, dim: Dim) -> String {
    let (a, b) = (lhs.as_const().unwrap_or(f64::NAN), rhs.as_const().unwrap_or(f64::NAN));
    let rel = if relation == Relation::Eq { "≠" } else { "<" };
    format!("{} {rel} {}", fmt_si(a, dim), fmt_si(b, dim))
}

/// A length in millimetres, briefly.
pub(crate) fn fmt_mm(v: f64) -> String {
    fmt_num(v * 1e3)
}

fn fmt_num(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A value in the unit a user writes for its dimension.
pub(crate) fn fmt_si(v: f64, dim: Dim) -> String {
    match dim {
        Dim::LENGTH => format!("{} mm", fmt_mm(v)),
        Dim::MASS => format!("{} g", fmt_num(v * 1e3)),
        Dim::PRESSURE => format!("{} MPa", fmt_num(v * 1e-6)),
        Dim::NONE => fmt_num(v),
        d => format!("{v:e} {d}"),
    }
}

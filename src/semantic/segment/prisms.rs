//! A segment's prisms: their field slots, their `in` / `open` / `foot` modifiers, and the
//! model's prisms (each a box, see `crate::shape`) with their mirror copies.

use super::*;

impl<'a> Checker<'a> {
    /// A prism's field slots in model order; reports unknown and duplicate fields.
    pub(super) fn prism_fields(&mut self, p: &'a ast::Prism) -> Vec<FieldSlot<'a>> {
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
    pub(super) fn prism_modifiers(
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

    pub(super) fn unknown_prism<'n>(&mut self, id: &ast::Ident, names: impl Iterator<Item = &'n str>) {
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

    /// Declared prisms followed by their mirror copies. Returns the prisms and, for each
    /// declared prism, the indices of it and its copies keyed by mirror.
    #[allow(clippy::type_complexity)]
    pub(super) fn build_prisms(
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
}

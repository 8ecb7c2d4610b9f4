//! Lazy resolution of a segment's definitions (lets and prism fields, fixed or free, with
//! cycle detection), segment paths (`other.prism.field`) and `lengths(...)`.

use super::*;

impl<'a> Checker<'a> {
    /// Resolve a segment definition lazily, detecting cycles.
    pub(super) fn resolve(&mut self, key: Key, use_span: Span) -> Option<Typed> {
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

    pub(super) fn set_state(&mut self, key: Key, state: State<Typed>) {
        let seg = self.seg_mut();
        match key {
            Key::Length => seg.length_state = state,
            Key::Let(i) => seg.lets[i].state = state,
            Key::Field(p, f) => seg.prisms[p].fields[f].state = state,
        }
    }

    /// Lower prism `p`'s field `f`.
    pub(super) fn field(&mut self, p: usize, f: usize, name: &str) -> Option<Typed> {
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
    pub(super) fn free_variable(
        &mut self,
        name: &str,
        free: &ast::Free,
        want: Option<Dim>,
        positive: bool,
    ) -> Option<Typed> {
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
    pub(in crate::semantic) fn segment_path(&mut self, parts: &[ast::Ident], span: Span) -> Option<Typed> {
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
    pub(in crate::semantic) fn lengths(&mut self, args: &[ast::Expr], span: Span) -> Option<Typed> {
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
}

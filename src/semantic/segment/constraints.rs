//! A segment's constraints: walls of voids, mirror copies that must not overlap, derived
//! dimensions that must stay positive, glued ends that must touch, and the user's own.

use super::*;

impl<'a> Checker<'a> {
    /// Walls, mirror non-overlap, positive dimensions and the user's constraints.
    pub(super) fn constraints(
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
        out.extend(crate::semantic::contact::constraints(prisms, start));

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

    pub(super) fn file_text_hint(&self, c: &ast::Constraint) -> String {
        format!("{} {} {}", crate::syntax::format_expr(&c.lhs), c.relation.symbol(), crate::syntax::format_expr(&c.rhs))
    }
}

pub(super) fn is_field_path(e: &ast::Expr) -> bool {
    matches!(&e.kind, ast::ExprKind::Path(p) if p.len() == 2)
}

fn describe_fixed(lhs: &Expr, rhs: &Expr, relation: Relation, dim: Dim) -> String {
    let (a, b) = (lhs.as_const().unwrap_or(f64::NAN), rhs.as_const().unwrap_or(f64::NAN));
    let rel = if relation == Relation::Eq { "≠" } else { "<" };
    format!("{} {rel} {}", fmt_si(a, dim), fmt_si(b, dim))
}

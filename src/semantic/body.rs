//! Bodies: `segment = NAME; count = N;` or a mixed list `segments = head, 4 * middle, tail;`
//! with per-copy parameter overrides (`middle with { Lga = 20 mm; }`, lowered as a segment of
//! its own), body-level targets, and the body's `mold { }` block.

use super::{Checker, State, Typed};
use crate::diagnostic::{did_you_mean, Error, ErrorKind};
use crate::model::{Body, Dim, Quantity, Segment};
use crate::syntax::ast;

/// The most copies a body may have.
const MAX_COPIES: usize = 1000;

impl<'a> Checker<'a> {
    /// The segment declared as `name`, with an "unknown segment" error (and a suggestion)
    /// when there is none. `None` also when the segment exists but did not lower.
    fn named_segment(&mut self, name: &ast::Ident, segments: &[Segment]) -> Option<usize> {
        if let Some(i) = segments.iter().position(|g| g.name == name.name) {
            return Some(i);
        }
        let declared: Vec<&str> = self
            .file
            .items
            .iter()
            .filter_map(|i| match i {
                ast::Item::Segment(g) => Some(g.name.name.as_str()),
                _ => None,
            })
            .collect();
        if !declared.contains(&name.name.as_str()) {
            let mut e = Error::new(ErrorKind::Name, name.span, format!("no segment is named `{}`", name.name))
                .label("unknown segment");
            if let Some(m) = did_you_mean(&name.name, declared) {
                e = e.hint(format!("did you mean `{m}`?"));
            }
            self.err(e);
        }
        None
    }

    pub(super) fn body(&mut self, block: &'a ast::Block, segments: &mut Vec<Segment>) -> Option<Body> {
        let mut segment = None;
        let mut count = None;
        let mut ok = true;
        for s in &block.settings {
            match s.key.name.as_str() {
                "segment" => match &s.value.kind {
                    ast::ExprKind::Path(parts) if parts.len() == 1 => match self.named_segment(&parts[0], segments) {
                        Some(i) => segment = Some(i),
                        None => ok = false,
                    },
                    _ => {
                        self.err(
                            Error::new(ErrorKind::Name, s.value.span, "expected the name of a segment")
                                .label("not a segment name")
                                .hint("write `segment = NAME;`"),
                        );
                        ok = false;
                    }
                },
                "count" => match self.lower_const(&s.value, Dim::NONE, "count") {
                    Some(n) if n.fract() == 0.0 && (1.0..=MAX_COPIES as f64).contains(&n) => count = Some(n as u32),
                    Some(n) => {
                        self.err(
                            Error::new(
                                ErrorKind::Value,
                                s.value.span,
                                "a body's `count` is a whole number from 1 to 1000",
                            )
                            .label(format!("{n}")),
                        );
                        ok = false;
                    }
                    None => ok = false,
                },
                key => {
                    let mut e = Error::new(ErrorKind::Name, s.key.span, format!("a body has no setting `{key}`"))
                        .label("unknown setting");
                    e = match did_you_mean(key, ["segment", "count"]) {
                        Some(m) => e.hint(format!("did you mean `{m}`?")),
                        None => e.hint("a body has `segment = NAME;` and `count = N;`"),
                    };
                    self.err(e);
                    ok = false;
                }
            }
        }
        let copies = match block.copies.as_slice() {
            [] => None,
            [list, rest @ ..] => {
                for again in rest {
                    self.err(
                        Error::new(ErrorKind::Name, again.span, "a body has one `segments = ...;` list")
                            .label("second list")
                            .related(list.span, "first list")
                            .hint("put every copy in one list, in order along x"),
                    );
                    ok = false;
                }
                if let Some(s) = block.settings.iter().find(|s| matches!(s.key.name.as_str(), "segment" | "count")) {
                    self.err(
                        Error::new(
                            ErrorKind::Name,
                            s.key.span,
                            format!("`{}` and a `segments = ...;` list cannot both describe a body", s.key.name),
                        )
                        .label("remove this")
                        .related(list.span, "the body's copies")
                        .hint("`segments = 4 * NAME;` is the same as `segment = NAME; count = 4;`"),
                    );
                    ok = false;
                }
                let copies = self.copy_list(block, list, segments);
                ok &= copies.is_some();
                copies
            }
        };
        if ok && segment.is_none() && copies.is_none() {
            self.err(
                Error::new(ErrorKind::Name, block.name.span, format!("body `{}` names no segment", block.name.name))
                    .label("`segment` missing")
                    .hint("add `segment = NAME;`"),
            );
        }
        let declared: Vec<&'a ast::Target> = block.targets.iter().collect();
        let targets = self.targets(&declared);
        for (t, d) in targets.iter().zip(&declared) {
            if !t.quantity.info().body {
                let names: Vec<&str> = Quantity::ALL.iter().filter(|q| q.info().body).map(|q| q.name()).collect();
                self.err(
                    Error::new(
                        ErrorKind::Name,
                        d.quantity.span,
                        format!("`{}` is not a body target", t.quantity.name()),
                    )
                    .label("a segment's quantity only")
                    .hint(format!("a body's targets: {}; set it in a segment instead", names.join(", "))),
                );
                ok = false;
            }
        }
        ok &= targets.len() == declared.len();
        let molds: Vec<&ast::Mold> = block.molds.iter().collect();
        let mold = self.mold_settings(&molds, &format!("body `{}`", block.name.name));
        if !ok {
            return None;
        }
        let (segment, count, copies) = match copies {
            Some(list) if list.iter().all(|&s| s == list[0]) => (list[0], list.len() as u32, Vec::new()),
            Some(list) => (list[0], list.len() as u32, list),
            None => (segment?, count.unwrap_or(1), Vec::new()),
        };
        let body =
            Body { name: block.name.name.clone(), segment, count, copies, targets, mold: mold?, span: block.span };
        self.same_material(&body, block, segments).then_some(body)
    }

    /// The segment of each copy of `segments = ...;`, lowering a segment of its own for each
    /// entry with a `with { }` (appended to `segments`).
    fn copy_list(
        &mut self,
        block: &'a ast::Block,
        list: &'a ast::CopyList,
        segments: &mut Vec<Segment>,
    ) -> Option<Vec<usize>> {
        let mut out = Vec::new();
        let mut ok = true;
        for copy in &list.copies {
            let n = match &copy.count {
                None => 1,
                Some((text, span)) => match text.parse::<usize>() {
                    Ok(n) if (1..=MAX_COPIES).contains(&n) => n,
                    _ => {
                        self.err(
                            Error::new(ErrorKind::Value, *span, "a copy count is a whole number from 1 to 1000")
                                .label("out of range"),
                        );
                        ok = false;
                        continue;
                    }
                },
            };
            let Some(base) = self.named_segment(&copy.segment, segments) else {
                ok = false;
                continue;
            };
            let index = if copy.overrides.is_empty() {
                base
            } else {
                let (name, at) = match &copy.name {
                    Some(n) => (n.name.clone(), n.span),
                    None => (format!("{}_{}_{}", copy.segment.name, block.name.name, out.len() + 1), copy.segment.span),
                };
                match self.variant(&copy.segment, &copy.overrides, &name, at, segments) {
                    Some(seg) => {
                        segments.push(seg);
                        segments.len() - 1
                    }
                    None => {
                        ok = false;
                        continue;
                    }
                }
            };
            out.extend(std::iter::repeat(index).take(n));
        }
        if out.len() > MAX_COPIES {
            self.err(
                Error::new(ErrorKind::Value, list.span, format!("{} copies; a body has at most 1000", out.len()))
                    .label("too many copies"),
            );
            ok = false;
        }
        ok.then_some(out)
    }

    /// Segment `base` lowered again with the top-level parameters of `overrides` set to their
    /// values, named `name`.
    fn variant(
        &mut self,
        base: &ast::Ident,
        overrides: &'a [ast::Setting],
        name: &str,
        at: crate::diagnostic::Span,
        segments: &[Segment],
    ) -> Option<Segment> {
        if self.error_count() > 0 {
            // Analysing the segment again would repeat what is already reported.
            return None;
        }
        let ast_segment = self.file.items.iter().find_map(|i| match i {
            ast::Item::Segment(s) if s.name.name == base.name => Some(s),
            _ => None,
        })?;
        if let Some(first) =
            self.top_names.get(name).copied().or_else(|| segments.iter().find(|s| s.name == name).map(|s| s.span))
        {
            self.err(
                Error::new(ErrorKind::Name, at, format!("this copy would be named `{name}`, which is taken"))
                    .label("a copy with overrides")
                    .related(first, "defined here")
                    .hint("name it with `as NAME`: a copy with `with { }` is a segment of its own"),
            );
            return None;
        }
        // The overridden values, checked against the parameters they replace.
        let mut values: Vec<(usize, Typed)> = Vec::new();
        for o in overrides {
            let key = o.key.name.as_str();
            let Some(&i) = self.param_index.get(key) else {
                let names: Vec<&str> = self.params.iter().map(|p| p.ast.name.name.as_str()).collect();
                let mut e = Error::new(ErrorKind::Name, o.key.span, format!("the spec has no parameter `{key}`"))
                    .label("unknown parameter")
                    .hint("`with { }` sets top-level `param`s for these copies");
                if let Some(m) = did_you_mean(key, names.iter().copied()) {
                    e = e.hint(format!("did you mean `{m}`?"));
                }
                self.err(e);
                return None;
            };
            if values.iter().any(|(j, _)| *j == i) {
                self.err(
                    Error::new(ErrorKind::Name, o.key.span, format!("`{key}` is set twice here")).label("set again"),
                );
                return None;
            }
            let declared = self.resolve_param(i, o.key.span)?;
            let t = self.lower(&o.value)?;
            if !self.expect_dim(&t, declared.dim, o.value.span, key) {
                return None;
            }
            values.push((i, t));
        }
        // Lower the segment with every parameter re-resolved around the overridden ones; the
        // base segment's warnings are not repeated.
        let saved: Vec<State<Typed>> = self.params.iter().map(|p| p.state.clone()).collect();
        for p in &mut self.params {
            p.state = State::Todo;
        }
        for (i, t) in values {
            self.params[i].state = State::Done(t);
        }
        let before = self.errors.len();
        let seg = self.segment(ast_segment);
        let mut k = before;
        while k < self.errors.len() {
            if self.errors[k].is_error() {
                k += 1;
            } else {
                self.errors.remove(k);
            }
        }
        for (p, s) in self.params.iter_mut().zip(saved) {
            p.state = s;
        }
        let mut seg = seg?;
        seg.name = name.to_string();
        Some(seg)
    }

    /// A body is cast in one pour: every copy's segment must use the same material.
    fn same_material(&mut self, body: &Body, block: &ast::Block, segments: &[Segment]) -> bool {
        let first = &segments[body.segment];
        let Some(other) =
            body.copy_segments().into_iter().map(|s| &segments[s]).find(|s| s.material.name != first.material.name)
        else {
            return true;
        };
        self.err(
            Error::new(
                ErrorKind::Value,
                block.name.span,
                format!(
                    "body `{}` mixes materials: `{}` is {} but `{}` is {}",
                    body.name, first.name, first.material.name, other.name, other.material.name
                ),
            )
            .label("one body, two materials")
            .related(other.span, "this segment")
            .hint("a body is cast in one pour: give its segments the same material"),
        );
        false
    }

    /// A segment takes its design from at most one jointly solved body.
    pub(super) fn check_joint_bodies(&mut self, bodies: &[Body], segments: &[Segment]) {
        let mut owner: Vec<Option<&Body>> = vec![None; segments.len()];
        for b in bodies.iter().filter(|b| !b.targets.is_empty()) {
            for s in b.distinct_segments() {
                if segments[s].length_expr.is_some() {
                    self.err(
                        Error::new(
                            ErrorKind::Name,
                            b.targets[0].span,
                            format!("segment `{}` has a free length, and body `{}` has body targets", segments[s].name, b.name),
                        )
                        .label("body targets")
                        .related(segments[s].span, "its length is free")
                        .hint("the joint solve lays the copies out by fixed lengths: fix the segment's length, or move the targets into the segment"),
                    );
                    return;
                }
                if let Some(first) = owner[s] {
                    self.err(
                        Error::new(
                            ErrorKind::Name,
                            b.targets[0].span,
                            format!(
                                "segment `{}` is in two bodies with body targets, `{}` and `{}`",
                                segments[s].name, first.name, b.name
                            ),
                        )
                        .label("second body's targets")
                        .related(first.span, "first body")
                        .hint("a body's targets are solved jointly with its segments' designs: give the bodies their own segments"),
                    );
                    return;
                }
                owner[s] = Some(b);
            }
        }
    }
}

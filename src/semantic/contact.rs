//! Contact constraints for the solver (issue 10, defect 2): where a prism is glued to another's
//! end face by definition (its `xc` puts its −x face on the other's +x face at every design),
//! the two must also overlap in y and in z, or the solid falls apart into pieces at the joint.
//! Each overlap is two linear inequalities on the prisms' fields,
//! `a.yc + a.h/2 − (b.yc − b.h/2) ≥ ε` and `b.yc + b.h/2 − (a.yc − a.h/2) ≥ ε` (and in z),
//! made only where the solver can move them: not when the centres are the same expression
//! (the overlap is then the smaller half-size, always positive) and not when every field is
//! fixed (`softbot check` decides that case on the solid itself, `geometry::connect`).
//!
//! Voids are not modelled here: a neck that meets a tube open along x only inside its section
//! overlaps the body's box but touches no material; the geometry stage's connectivity check
//! reports that after solving.

use crate::model::{self, ConstraintKind, Dim, Expr, Relation};

use super::segment::MIN_DIMENSION;

/// Whether `f` and `g` agree at every one of `points`, to rounding.
fn same_at(f: &Expr, g: &Expr, points: &[Vec<f64>]) -> bool {
    points.iter().all(|x| {
        let (a, b) = (f.eval(x), g.eval(x));
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-3)
    })
}

/// The contact constraints of `prisms` (declared prisms with their mirror copies; `start` the
/// start point of the free variables).
pub(super) fn constraints(prisms: &[model::Prism], start: &[f64]) -> Vec<model::Constraint> {
    // The start and two other points, so that a face that meets another only at the start is
    // not taken for a face glued by definition.
    let points: Vec<Vec<f64>> = [(1.0, 0.0), (1.37, 1e-4), (0.61, 3e-4)]
        .iter()
        .map(|(scale, shift)| start.iter().map(|v| v * scale + shift).collect())
        .collect();
    let half = |e: &Expr| Expr::mul(Expr::Const(0.5), e.clone());
    let face = |p: &model::Prism, sign: f64| Expr::add(p.xc.clone(), Expr::mul(Expr::Const(sign), half(&p.l)));
    let carrying: Vec<(usize, &model::Prism)> =
        prisms.iter().enumerate().filter(|(_, p)| p.sign > 0 && !p.foot && p.mirror_of.is_none()).collect();
    let mut out = Vec::new();
    for &(i, a) in &carrying {
        for (j, b) in prisms.iter().enumerate().filter(|(_, b)| b.sign > 0 && !b.foot) {
            if i == j || !same_at(&face(a, 1.0), &face(b, -1.0), &points) {
                continue;
            }
            for (axis, ca, sa, cb, sb) in [("y", &a.yc, &a.h, &b.yc, &b.h), ("z", &a.zc, &a.w, &b.zc, &b.w)] {
                let fixed = [ca, sa, cb, sb].iter().all(|e| e.as_const().is_some());
                if ca == cb || fixed {
                    continue;
                }
                let top = |c: &Expr, s: &Expr| Expr::add(c.clone(), half(s));
                let bottom = |c: &Expr, s: &Expr| Expr::sub(c.clone(), half(s));
                for (upper, lower) in [((ca, sa), (cb, sb)), ((cb, sb), (ca, sa))] {
                    out.push(model::Constraint {
                        name: format!("{} meets {} in {axis}", b.name, a.name),
                        kind: ConstraintKind::Contact { a: i, b: j },
                        relation: Relation::Ge,
                        lhs: Expr::sub(top(upper.0, upper.1), bottom(lower.0, lower.1)),
                        rhs: Expr::Const(MIN_DIMENSION),
                        dim: Dim::LENGTH,
                        span: b.span,
                    });
                }
            }
        }
    }
    out
}

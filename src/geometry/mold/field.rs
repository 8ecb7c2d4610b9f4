//! Signed-distance expressions of the smooth mold's parts: boxes (exact), the keys' cones
//! (a 1-Lipschitz bound, circular), the smooth body's field ([`SmoothField`]), their unions,
//! intersections and complements, and a part of the body turned over about a bond plane.
//! Negative inside, metres.

use super::Frustum;
use crate::geometry::boolean::Aabb;
use crate::geometry::smooth::sdf::SmoothField;

#[derive(Debug, Clone)]
pub(super) enum Expr {
    Box(Aabb),
    Cone(Frustum),
    Smooth(SmoothField),
    Union(Vec<Expr>),
    Inter(Vec<Expr>),
    Not(Box<Expr>),
    /// The expression turned over about the plane y = `s`: (x, y, z) → (x, 2s − y, −z).
    Turned(f64, Box<Expr>),
    /// Above y = `c`, the expression's section at `c` extruded straight up.
    Straight(f64, Box<Expr>),
}

fn turn(s: f64, p: [f64; 3]) -> [f64; 3] {
    [p[0], 2.0 * s - p[1], -p[2]]
}

/// The exact signed distance of box `b` at `p`.
pub(super) fn box_distance(b: &Aabb, p: [f64; 3]) -> f64 {
    let mut outside = 0.0;
    let mut inside = f64::NEG_INFINITY;
    for (k, &pk) in p.iter().enumerate() {
        let q = (b.lo[k] - pk).max(pk - b.hi[k]);
        outside += q.max(0.0).powi(2);
        inside = inside.max(q);
    }
    outside.sqrt() + inside.min(0.0)
}

/// A circular frustum round the vertical axis through `f.centre` (its radii those of the
/// polygon's corners): the larger of the distances to its caps' planes and to its slanted side.
fn cone_distance(f: &Frustum, p: [f64; 3]) -> f64 {
    let rho = ((p[0] - f.centre[0]).powi(2) + (p[2] - f.centre[1]).powi(2)).sqrt();
    let slope = (f.r1 - f.r0) / (f.y1 - f.y0);
    let r = f.r0 + slope * (p[1] - f.y0);
    let side = (rho - r) / (1.0 + slope * slope).sqrt();
    side.max(f.y0 - p[1]).max(p[1] - f.y1)
}

impl Expr {
    /// The signed distance (bound) at `p`.
    pub(super) fn eval(&self, p: [f64; 3]) -> f64 {
        match self {
            Expr::Box(b) => box_distance(b, p),
            Expr::Cone(f) => cone_distance(f, p),
            Expr::Smooth(s) => s.distance(p),
            Expr::Union(es) => es.iter().map(|e| e.eval(p)).fold(f64::INFINITY, f64::min),
            Expr::Inter(es) => es.iter().map(|e| e.eval(p)).fold(f64::NEG_INFINITY, f64::max),
            Expr::Not(e) => -e.eval(p),
            Expr::Turned(s, e) => e.eval(turn(*s, p)),
            Expr::Straight(c, e) => e.eval([p[0], p[1].min(*c), p[2]]),
        }
    }

    /// The expression as it is within the box `[lo, hi]` (the smooth fields keep only their
    /// boxes near it, [`SmoothField::near`]).
    pub(super) fn near(&self, lo: [f64; 3], hi: [f64; 3]) -> Expr {
        match self {
            Expr::Smooth(s) => {
                let reach = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
                Expr::Smooth(s.near(lo, hi, reach))
            }
            Expr::Union(es) => Expr::Union(es.iter().map(|e| e.near(lo, hi)).collect()),
            Expr::Inter(es) => Expr::Inter(es.iter().map(|e| e.near(lo, hi)).collect()),
            Expr::Not(e) => Expr::Not(Box::new(e.near(lo, hi))),
            Expr::Turned(s, e) => {
                let (a, b) = (turn(*s, lo), turn(*s, hi));
                let tl = [0, 1, 2].map(|k| a[k].min(b[k]));
                let th = [0, 1, 2].map(|k| a[k].max(b[k]));
                Expr::Turned(*s, Box::new(e.near(tl, th)))
            }
            Expr::Straight(c, e) => {
                Expr::Straight(*c, Box::new(e.near([lo[0], lo[1].min(*c), lo[2]], [hi[0], hi[1].min(*c), hi[2]])))
            }
            other => other.clone(),
        }
    }

    /// `a` less every one of `cut`.
    pub(super) fn less(a: Expr, cut: Vec<Expr>) -> Expr {
        if cut.is_empty() {
            return a;
        }
        let mut all = vec![a];
        all.extend(cut.into_iter().map(|c| Expr::Not(Box::new(c))));
        Expr::Inter(all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_distance_is_exact_and_the_cone_bound_vanishes_on_its_surface() {
        let b = Aabb { lo: [0.0, 0.0, 0.0], hi: [1.0, 2.0, 3.0] };
        assert_eq!(box_distance(&b, [0.5, 1.0, 1.5]), -0.5);
        assert!((box_distance(&b, [2.0, 3.0, 1.0]) - 2f64.sqrt()).abs() < 1e-15);
        let f = Frustum { centre: [0.0, 0.0], y0: 0.0, y1: 1.0, r0: 1.0, r1: 0.5 };
        assert!(cone_distance(&f, [0.75, 0.5, 0.0]).abs() < 1e-15);
        assert!(cone_distance(&f, [0.0, 0.5, 0.0]) < 0.0 && cone_distance(&f, [0.0, 1.5, 0.0]) > 0.0);
        let turned = Expr::Turned(1.0, Box::new(Expr::Box(b)));
        assert_eq!(turned.eval([0.5, 1.5, -1.5]), box_distance(&b, [0.5, 0.5, 1.5]));
    }
}

//! What to do about unmet targets, as plain data (issue 10, defect 6); `emit::advice` puts it
//! in words.
//!
//! When the solved design misses its targets, the multipliers rank what limits the design (a
//! variable held at a bound, an active constraint); for each of the strongest, a first-order
//! estimate says how far to move it. The design is moved along the direction that relaxes that
//! limit (the variable past its bound; for a constraint `lhs >= rhs`, down its gradient, so
//! `lhs − rhs` falls by `s`; see [`relaxing_direction`]), the targets' change is the Jacobian
//! of the quantities along that direction (a central difference of the closed forms), and `s`
//! is the one-dimensional weighted least-squares step that brings the quantities closest to
//! their targets. Each estimate holds the rest of the design fixed: the solver will do better
//! once the limit is moved, so the figures are a guide to the size of the change, not a promise.
//!
//! When no limit helps, or a target lies beyond what the bounds allow at all (the most
//! material the bounds allow is less than the target mass), the advice says the target is out
//! of reach of this layout and gives the figure.

use crate::model::{Dim, Quantity, Relation, Segment, Target};

/// Something that holds the design: a variable at one of its bounds, or a constraint (by its
/// index in the segment).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    Bound { var: usize, upper: bool },
    Constraint { index: usize },
}

/// A limit of the design: what holds it, with its multiplier (zero for one that holds with no
/// pull).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub hold: Hold,
    pub multiplier: f64,
}

/// A target beyond what the bounds allow: with every variable at the bound that moves the
/// quantity towards the target, it is at most (`up`) or at least `best`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfReach {
    pub quantity: Quantity,
    pub target: f64,
    /// The target lies above the design's value.
    pub up: bool,
    pub best: f64,
}

/// What moving one limit (with those that hold the design there too) does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Effect {
    /// Prism `prism`'s field `field` (`h`, `w` or `l`) would shrink to nothing first.
    Vanishes { prism: usize, field: &'static str },
    /// A length bound would have to go below zero; `bound` is its value now.
    BelowZero { var: usize, bound: f64 },
    /// Moving it by `step` (SI; for a bound, past it) takes the mean error from the advice's
    /// `now` to `after`, until `stopped_by` (another limit) would break.
    Step { step: f64, after: f64, stopped_by: Option<Hold> },
}

/// The advice on one limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    pub hold: Hold,
    /// The limits relaxed with it (they hold the design there too).
    pub together: Vec<Hold>,
    pub effect: Effect,
}

/// The advice for a segment that misses its targets.
#[derive(Debug, Clone, PartialEq)]
pub struct Advice {
    pub out_of_reach: Vec<OutOfReach>,
    /// The mean relative error of the targets at the design (NaN when undefined).
    pub now: f64,
    /// The limits that help, strongest first.
    pub moves: Vec<Move>,
    /// How many of the (at most four) strongest limits pull on the design.
    pub binding: usize,
}

/// The targets' weighted relative residuals at `x`, or None where a quantity is undefined.
fn residuals(seg: &Segment, targets: &[Target], x: &[f64]) -> Option<Vec<f64>> {
    let q = super::evaluate(seg, x);
    targets
        .iter()
        .map(|t| {
            let v = q.get(t.quantity)?;
            let scale = if t.value != 0.0 { t.value.abs() } else { 1.0 };
            Some(t.weight.sqrt() * (v - t.value) / scale)
        })
        .collect()
}

/// The mean relative error of the targets at `x` (the paper's metric), targets at zero left out.
fn mean_error(seg: &Segment, targets: &[Target], x: &[f64]) -> Option<f64> {
    let q = super::evaluate(seg, x);
    let errors: Vec<f64> = targets
        .iter()
        .filter(|t| t.value != 0.0)
        .map(|t| q.get(t.quantity).map(|v| ((v - t.value) / t.value).abs()))
        .collect::<Option<_>>()?;
    (!errors.is_empty()).then(|| errors.iter().sum::<f64>() / errors.len() as f64)
}

/// The first-order step `s > 0` along `d` that brings the targets closest; None when moving
/// along `d` does not help.
fn step_along(seg: &Segment, targets: &[Target], x: &[f64], d: &[f64]) -> Option<f64> {
    let scale = d.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return None;
    }
    let h = 1e-6 / scale * x.iter().map(|v| v.abs()).fold(1e-3, f64::max);
    let moved = |s: f64| -> Vec<f64> { x.iter().zip(d).map(|(xi, di)| xi + s * di).collect() };
    let r0 = residuals(seg, targets, x)?;
    let (rp, rm) = (residuals(seg, targets, &moved(h))?, residuals(seg, targets, &moved(-h))?);
    let g: Vec<f64> = rp.iter().zip(&rm).map(|(p, m)| (p - m) / (2.0 * h)).collect();
    let gg: f64 = g.iter().map(|v| v * v).sum();
    if gg == 0.0 {
        return None;
    }
    let s = -r0.iter().zip(&g).map(|(r, gi)| r * gi).sum::<f64>() / gg;
    (s > 0.0 && s.is_finite()).then_some(s)
}

/// The first constraint or bound not among `relaxed` that the design `x` breaks.
fn broken(seg: &Segment, x: &[f64], relaxed: &[Hold]) -> Option<Hold> {
    for (i, c) in seg.constraints.iter().enumerate() {
        if relaxed.contains(&Hold::Constraint { index: i }) {
            continue;
        }
        let (l, r) = (c.lhs.eval(x), c.rhs.eval(x));
        let tol = 1e-9 * if c.dim == Dim::LENGTH { 1e-3 } else { l.abs().max(r.abs()).max(1e-300) };
        let ok = match c.relation {
            Relation::Ge => l - r >= -tol,
            Relation::Eq => (l - r).abs() <= tol,
        };
        if !ok {
            return Some(Hold::Constraint { index: i });
        }
    }
    seg.variables.iter().enumerate().find_map(|(j, v)| {
        let tol = 1e-9 * (v.max - v.min).abs();
        let free = |upper: bool| relaxed.contains(&Hold::Bound { var: j, upper });
        let low = free(false) || x[j] >= v.min - tol;
        let high = free(true) || x[j] <= v.max + tol;
        (!(low && high)).then_some(Hold::Bound { var: j, upper: low })
    })
}

/// The gradient of constraint `lhs − rhs` at `x`, by central differences.
fn constraint_gradient(seg: &Segment, index: usize, x: &[f64]) -> Vec<f64> {
    let c = &seg.constraints[index];
    let g = |x: &[f64]| c.lhs.eval(x) - c.rhs.eval(x);
    (0..x.len())
        .map(|j| {
            let span = (seg.variables[j].max - seg.variables[j].min).abs().max(1e-9);
            let h = 1e-6 * span;
            let mut a = x.to_vec();
            let mut b = x.to_vec();
            a[j] += h;
            b[j] -= h;
            (g(&a) - g(&b)) / (2.0 * h)
        })
        .collect()
}

/// The gradient of limit `l`'s slack (≥ 0 while it holds) at `x`.
fn slack_gradient(seg: &Segment, l: &Limit, x: &[f64]) -> Vec<f64> {
    match l.hold {
        Hold::Bound { var, upper } => {
            let mut g = vec![0.0; x.len()];
            g[var] = if upper { -1.0 } else { 1.0 };
            g
        }
        Hold::Constraint { index } => constraint_gradient(seg, index, x),
    }
}

/// The shortest move `d` that lowers the slack of limit `k` by one unit and lowers no other
/// limit's but those in `also` (`g_k·d = −1`, `g_i·d ≥ 0` over the limits' slack gradients
/// `g`): the direction whose objective change the multiplier measures, found by the solver's
/// QP. When no such move exists, the limits that hold the design with `k` (the QP's
/// conflicting set).
fn relaxing_direction(grads: &[Vec<f64>], k: usize, also: &[usize]) -> Result<Vec<f64>, Vec<usize>> {
    let n = grads.first().map_or(0, Vec::len);
    let h = nalgebra::DMatrix::identity(n, n);
    let mut a = Vec::with_capacity(grads.len());
    let mut b = Vec::with_capacity(grads.len());
    let mut index = Vec::with_capacity(grads.len());
    for (i, g) in grads.iter().enumerate() {
        if i == k {
            a.push(g.iter().map(|v| -v).collect());
            b.push(1.0);
        } else if !also.contains(&i) {
            a.push(g.clone());
            b.push(0.0);
        } else {
            continue;
        }
        index.push(i);
    }
    match super::qp::solve(&h, &vec![0.0; n], &a, &b) {
        Ok(s) => Ok(s.x),
        Err(super::qp::QpError::Infeasible { constraint, active }) => {
            Err(std::iter::once(constraint).chain(active).map(|r| index[r]).filter(|&i| i != k).collect())
        }
        Err(_) => Err(Vec::new()),
    }
}

/// The advice on limit `k` of `limits`, or None when relaxing it does not help (to first order).
fn relax(seg: &Segment, targets: &[Target], x: &[f64], limits: &[Limit], k: usize, now: f64) -> Option<Move> {
    let grads: Vec<Vec<f64>> = limits.iter().map(|l| slack_gradient(seg, l, x)).collect();
    // Limits that hold the design together with this one are relaxed with it.
    let mut together: Vec<usize> = Vec::new();
    let d = loop {
        match relaxing_direction(&grads, k, &together) {
            Ok(d) => break d,
            Err(blocking) if !blocking.is_empty() && together.len() < limits.len() => {
                let before = together.len();
                together.extend(blocking.into_iter().filter(|b| !together.contains(b)).collect::<Vec<_>>());
                if together.len() == before {
                    return None;
                }
            }
            Err(_) => return None,
        }
    };
    let relaxed: Vec<Hold> = std::iter::once(k).chain(together.iter().copied()).map(|i| limits[i].hold).collect();
    let moved = |s: f64| -> Vec<f64> { x.iter().zip(&d).map(|(xi, di)| xi + s * di).collect() };
    let mut s = step_along(seg, targets, x, &d)?;
    // Stop where another constraint or bound would break (it is then the limit).
    let stopped_by = broken(seg, &moved(s), &relaxed);
    if stopped_by.is_some() {
        let (mut lo, mut hi) = (0.0, s);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if broken(seg, &moved(mid), &relaxed).is_some() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        s = lo;
    }
    // The mean error at the moved design, from the closed forms.
    let after = mean_error(seg, targets, &moved(s))?;
    if after >= now - 1e-3 {
        return None;
    }
    let advice = |effect| Some(Move { hold: limits[k].hold, together: relaxed[1..].to_vec(), effect });
    // A prism that would shrink away before the gap closes: the layout, not the limit, is
    // what holds the design back.
    let moved: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi + s * di).collect();
    if let Some((prism, field)) = seg.prism_values(&moved).iter().enumerate().find_map(|(i, v)| {
        [("h", v.h), ("w", v.w), ("l", v.l)].into_iter().find(|(_, d)| *d <= 0.0).map(|(f, _)| (i, f))
    }) {
        return advice(Effect::Vanishes { prism, field });
    }
    if let Hold::Bound { var, upper } = limits[k].hold {
        let v = &seg.variables[var];
        let (bound, new) = if upper { (v.max, v.max + s) } else { (v.min, v.min - s) };
        let position = [".xc", ".yc", ".zc"].iter().any(|f| v.name.ends_with(f));
        if v.dim == Dim::LENGTH && !position && new <= 0.0 {
            return advice(Effect::BelowZero { var, bound });
        }
    }
    advice(Effect::Step { step: s, after, stopped_by })
}

/// The targets beyond what the bounds allow: with every variable at the bound that moves the
/// quantity towards the target (by the sign of its derivative at `x`), the quantity still falls
/// short. The figure is a first-order extreme over the bounds, constraints ignored.
fn out_of_reach(seg: &Segment, targets: &[Target], x: &[f64]) -> Vec<OutOfReach> {
    let q = super::evaluate(seg, x);
    let mut out = Vec::new();
    for t in targets {
        let Some(v) = q.get(t.quantity) else { continue };
        let up = t.value > v;
        let mut extreme = x.to_vec();
        for (j, var) in seg.variables.iter().enumerate() {
            let h = 1e-6 * (var.max - var.min).abs().max(1e-12);
            let mut a = x.to_vec();
            a[j] = (x[j] + h).min(var.max);
            let mut b = x.to_vec();
            b[j] = (x[j] - h).max(var.min);
            let (qa, qb) = (super::evaluate(seg, &a).get(t.quantity), super::evaluate(seg, &b).get(t.quantity));
            let (Some(qa), Some(qb)) = (qa, qb) else { continue };
            if qa != qb {
                extreme[j] = if (qa > qb) == up { var.max } else { var.min };
            }
        }
        let Some(best) = super::evaluate(seg, &extreme).get(t.quantity) else { continue };
        let short = if up { best < t.value } else { best > t.value };
        if short && ((best - t.value) / t.value).abs() > 1e-3 {
            out.push(OutOfReach { quantity: t.quantity, target: t.value, up, best });
        }
    }
    out
}

/// The advice for a segment that misses its targets at the solved design `x`, given its
/// active limits (any order; those with a zero multiplier are held but not advised on):
/// out-of-reach targets, the strongest limits (at most four) with how far to move each.
pub fn advise(seg: &Segment, targets: &[Target], x: &[f64], mut limits: Vec<Limit>) -> Advice {
    let out_of_reach = out_of_reach(seg, targets, x);
    let now = mean_error(seg, targets, x).unwrap_or(f64::NAN);
    limits.sort_by(|a, b| b.multiplier.total_cmp(&a.multiplier));
    let binding = limits.iter().take(4).filter(|l| l.multiplier > 1e-12).count();
    let moves = (0..binding).filter_map(|k| relax(seg, targets, x, &limits, k, now)).collect();
    Advice { out_of_reach, now, moves, binding }
}

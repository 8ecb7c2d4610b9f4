//! Tolerance sensitivity: how much each target quantity of a design spreads when the printer
//! misplaces every surface of the mold by up to its tolerance.
//!
//! The statistical model (docs/language.md, "Tolerance-robust designs"):
//! - every prism face that a mold surface forms (the outside of the cast part and the faces of
//!   its voids, which cores form) moves along its normal by an independent `δ ~ U(−tol, +tol)`;
//! - a joint between two prisms is not a mold surface: where a smaller face sits on a larger
//!   one (a hitch on the end wall, a foot under the body) the smaller face moves with the
//!   larger; where two equal faces meet, neither moves; an open void's end faces move with
//!   its parent's;
//! - linearized with the exact Jacobian `J = ∂q/∂δ` (dual numbers), each quantity's change is
//!   a sum of many independent uniform terms, nearly normal with
//!   `σ_q = tol/√3 · ‖J_q‖`, so the 95th percentile of `|Δq|` is `1.96 σ_q`; the report gives
//!   it relative to the quantity, `1.96 σ_q / |q|`.
//!
//! Tests check the linearized figure against Monte Carlo sampling of the closed forms.

use serde::{Deserialize, Serialize};

use super::{Dual, CONTACT_TOL};
use crate::model::PrismValues;
use crate::model::{Quantity, Scalar, Segment};

/// The two-sided 95 % point of the standard normal: P(|Z| ≤ 1.96) = 0.95.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Faces per dual-number pass.
const CHUNK: usize = 32;

/// Which independent face displacement moves each face of each prism.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FaceMap {
    /// Number of independent mold faces.
    pub count: usize,
    /// Per prism, per face `2 · axis + side` (axis 0 = x, 1 = y, 2 = z; side 0 = −, 1 = +):
    /// the mold face whose displacement moves it, or `None` for a fixed internal joint.
    pub moves: Vec<[Option<usize>; 6]>,
    /// The prism each mold face belongs to.
    pub owner: Vec<usize>,
}

/// The extent of a prism along axis `a` (0 = x along `l`, 1 = y along `h`, 2 = z along `w`).
fn span_of<T: Scalar>(p: &PrismValues<T>, a: usize) -> (T, T) {
    match a {
        0 => (p.xc, p.l),
        1 => (p.yc, p.h),
        _ => (p.zc, p.w),
    }
}

fn set_span<T: Scalar>(p: &mut PrismValues<T>, a: usize, centre: T, size: T) {
    match a {
        0 => (p.xc, p.l) = (centre, size),
        1 => (p.yc, p.h) = (centre, size),
        _ => (p.zc, p.w) = (centre, size),
    }
}

/// The plane of face `(a, side)` and its rectangle over the other two axes.
fn face(p: &PrismValues<f64>, a: usize, side: usize) -> (f64, [(f64, f64); 2]) {
    let (c, s) = span_of(p, a);
    let plane = if side == 1 { c + s / 2.0 } else { c - s / 2.0 };
    let mut rect = [(0.0, 0.0); 2];
    for (k, b) in (0..3).filter(|&b| b != a).enumerate() {
        let (cb, sb) = span_of(p, b);
        rect[k] = (cb - sb / 2.0, cb + sb / 2.0);
    }
    (plane, rect)
}

fn area(r: &[(f64, f64); 2]) -> f64 {
    (r[0].1 - r[0].0) * (r[1].1 - r[1].0)
}

fn overlap(r: &[(f64, f64); 2], s: &[(f64, f64); 2]) -> f64 {
    let o = |k: usize| (r[k].1.min(s[k].1) - r[k].0.max(s[k].0)).max(0.0);
    o(0) * o(1)
}

/// The mold faces of `prisms` (at a solved design) and which of them moves each prism face;
/// `parents[i]` is the prism a void is cut from.
pub fn mold_faces(prisms: &[PrismValues<f64>], parents: &[Option<usize>]) -> FaceMap {
    let n = prisms.len();
    let extent = prisms
        .iter()
        .flat_map(|p| [p.xc.abs() + p.l, p.yc.abs() + p.h, p.zc.abs() + p.w])
        .fold(0.0, f64::max)
        .max(1e-300);
    let tol = CONTACT_TOL * extent;
    // leader[f]: the face that face f moves with (itself for a mold face), None when fixed.
    let index = |i: usize, a: usize, side: usize| 6 * i + 2 * a + side;
    let mut leader: Vec<Option<usize>> = (0..6 * n).map(Some).collect();
    for i in 0..n {
        for a in 0..3 {
            for side in 0..2 {
                let (plane, rect) = face(&prisms[i], a, side);
                let f = index(i, a, side);
                if prisms[i].sign < 0.0 {
                    // An open void's face on its parent's face is no surface of its own.
                    if let Some(parent) = parents[i] {
                        let (pp, _) = face(&prisms[parent], a, side);
                        if (pp - plane).abs() <= tol {
                            leader[f] = Some(index(parent, a, side));
                        }
                    }
                    continue;
                }
                // A joint: a solid's opposite face on the same plane, sharing area.
                for (j, q) in prisms.iter().enumerate() {
                    if j == i || q.sign < 0.0 {
                        continue;
                    }
                    let (qp, qrect) = face(q, a, 1 - side);
                    if (qp - plane).abs() > tol || overlap(&rect, &qrect) <= tol * tol {
                        continue;
                    }
                    let (mine, theirs) = (area(&rect), area(&qrect));
                    if (mine - theirs).abs() <= tol * extent {
                        leader[f] = None; // two equal faces: wholly internal
                    } else if mine < theirs {
                        leader[f] = Some(index(j, a, 1 - side));
                    }
                }
            }
        }
    }
    // Follow chains of leaders to a face that leads itself.
    let root = |mut f: usize| -> Option<usize> {
        for _ in 0..=6 * n {
            match leader[f] {
                Some(l) if l == f => return Some(f),
                Some(l) => f = l,
                None => return None,
            }
        }
        None
    };
    let roots: Vec<Option<usize>> = (0..6 * n).map(root).collect();
    let mut numbering = vec![usize::MAX; 6 * n];
    let mut owner = Vec::new();
    for r in roots.iter().flatten() {
        if numbering[*r] == usize::MAX {
            numbering[*r] = owner.len();
            owner.push(*r / 6);
        }
    }
    let moves = (0..n).map(|i| std::array::from_fn(|k| roots[6 * i + k].map(|r| numbering[r]))).collect();
    FaceMap { count: owner.len(), moves, owner }
}

/// `prisms` with every mold face moved by its displacement `delta[face]` along +axis (a face
/// on the + side grows its prism by δ, one on the − side shrinks it; the centre moves by δ/2).
pub fn perturb<T: Scalar>(prisms: &[PrismValues<T>], map: &FaceMap, delta: &[T]) -> Vec<PrismValues<T>> {
    let two = T::constant(2.0);
    prisms
        .iter()
        .zip(&map.moves)
        .map(|(p, moves)| {
            let mut q = *p;
            for a in 0..3 {
                let d = |side: usize| moves[2 * a + side].map_or(T::constant(0.0), |f| delta[f]);
                let (lo, hi) = (d(0), d(1));
                let (c, s) = span_of(p, a);
                set_span(&mut q, a, c + (lo + hi) / two, s + hi - lo);
            }
            q
        })
        .collect()
}

/// The values of `quantities` of `segment`'s prisms `prisms` (`None`: a stiffness that is not
/// a number).
pub fn values<T: Scalar>(segment: &Segment, prisms: &[PrismValues<T>], quantities: &[Quantity]) -> Option<Vec<T>> {
    let m = &segment.material;
    let mass = super::mass_properties(prisms, m.density);
    quantities
        .iter()
        .map(|&q| match q {
            Quantity::Mass => Some(mass.mass),
            Quantity::ComX => Some(mass.com[0]),
            Quantity::ComY => Some(mass.com[1]),
            Quantity::ComZ => Some(mass.com[2]),
            Quantity::Ixx => Some(mass.inertia[0][0]),
            Quantity::Iyy => Some(mass.inertia[1][1]),
            Quantity::Izz => Some(mass.inertia[2][2]),
            Quantity::KAxial => {
                super::axial_stiffness_model(prisms, m.youngs_modulus, m.poisson, segment.stiffness_model).ok()
            }
            Quantity::KBendY | Quantity::KBendZ => {
                let axis = if q == Quantity::KBendY { super::BendAxis::Y } else { super::BendAxis::Z };
                super::bending_stiffness_model(prisms, m.youngs_modulus, m.poisson, axis, segment.stiffness_model).ok()
            }
        })
        .collect()
}

/// The values of `quantities` at `prisms` and their exact Jacobian over the mold faces of
/// `map`: `jacobian[q][face]` = ∂q/∂δ_face.
pub fn face_jacobian(
    segment: &Segment,
    prisms: &[PrismValues<f64>],
    map: &FaceMap,
    quantities: &[Quantity],
) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let value = values(segment, prisms, quantities)?;
    let mut jacobian = vec![vec![0.0; map.count]; quantities.len()];
    let lift = |v: f64| Dual::<CHUNK> { v, d: [0.0; CHUNK] };
    let dual_prisms: Vec<PrismValues<Dual<CHUNK>>> = prisms
        .iter()
        .map(|p| PrismValues {
            sign: p.sign,
            foot: p.foot,
            h: lift(p.h),
            w: lift(p.w),
            l: lift(p.l),
            xc: lift(p.xc),
            yc: lift(p.yc),
            zc: lift(p.zc),
        })
        .collect();
    for first in (0..map.count).step_by(CHUNK) {
        let delta: Vec<Dual<CHUNK>> = (0..map.count)
            .map(|f| if (first..first + CHUNK).contains(&f) { Dual::variable(0.0, f - first) } else { lift(0.0) })
            .collect();
        let moved = perturb(&dual_prisms, map, &delta);
        let v = values(segment, &moved, quantities)?;
        for (row, vq) in jacobian.iter_mut().zip(v) {
            for (k, slot) in row.iter_mut().enumerate().skip(first).take(CHUNK) {
                *slot = vq.d[k - first];
            }
        }
    }
    Some((value, jacobian))
}

/// One quantity's spread under the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    pub quantity: Quantity,
    /// The quantity at the design (SI).
    pub value: f64,
    /// Standard deviation of its change, SI: `tol/√3 · ‖∂q/∂δ‖`.
    pub sigma: f64,
    /// The 95th percentile of |change| relative to the value: `1.96 σ / |q|`.
    pub p95_relative: f64,
}

/// Each quantity's linearized spread at `prisms` when every mold face of `map` moves by
/// `U(−tolerance, +tolerance)` independently.
pub fn spreads(
    segment: &Segment,
    prisms: &[PrismValues<f64>],
    map: &FaceMap,
    quantities: &[Quantity],
    tolerance: f64,
) -> Option<Vec<Spread>> {
    let (value, jacobian) = face_jacobian(segment, prisms, map, quantities)?;
    Some(
        quantities
            .iter()
            .zip(value)
            .zip(jacobian)
            .map(|((&quantity, value), row)| {
                let sigma = tolerance / 3f64.sqrt() * row.iter().map(|v| v * v).sum::<f64>().sqrt();
                Spread { quantity, value, sigma, p95_relative: Z95 * sigma / value.abs().max(1e-300) }
            })
            .collect(),
    )
}

/// Each prism's share of each quantity's variance (its mold faces' squared Jacobian over
/// the whole), per quantity: `(prism index, share)`, largest first, shares that sum to 1.
pub fn variance_shares(segment: &Segment, x: &[f64], quantities: &[Quantity]) -> Option<Vec<Vec<(usize, f64)>>> {
    let (prisms, map) = at_design(segment, x);
    let (_, jacobian) = face_jacobian(segment, &prisms, &map, quantities)?;
    Some(
        jacobian
            .iter()
            .map(|row| {
                let total: f64 = row.iter().map(|d| d * d).sum::<f64>().max(1e-300);
                let mut by_prism = vec![0.0; prisms.len()];
                for (f, d) in row.iter().enumerate() {
                    by_prism[map.owner[f]] += d * d / total;
                }
                let mut shares: Vec<(usize, f64)> =
                    by_prism.into_iter().enumerate().filter(|(_, s)| *s > 0.0).collect();
                shares.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
                shares
            })
            .collect(),
    )
}

/// The segment's prisms at design `x` with the face map of that design.
pub fn at_design(segment: &Segment, x: &[f64]) -> (Vec<PrismValues<f64>>, FaceMap) {
    let prisms = segment.prism_values(x);
    let parents: Vec<Option<usize>> = segment.prisms.iter().map(|p| p.parent).collect();
    let map = mold_faces(&prisms, &parents);
    (prisms, map)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(sign: f64, c: [f64; 3], s: [f64; 3]) -> PrismValues<f64> {
        PrismValues { sign, foot: false, xc: c[0], yc: c[1], zc: c[2], l: s[0], h: s[1], w: s[2] }
    }

    #[test]
    fn a_lone_box_has_six_mold_faces_and_a_hitch_follows_the_wall_it_sits_on() {
        let lone = mold_faces(&[cube(1.0, [0.0; 3], [1.0; 3])], &[None]);
        assert_eq!(lone.count, 6);
        // A 10 mm body with a 2 mm hitch on its +x end face: the hitch's −x face is a joint.
        let body = cube(1.0, [0.0, 0.0, 0.0], [10.0, 10.0, 10.0]);
        let hitch = cube(1.0, [6.0, 0.0, 0.0], [2.0, 2.0, 2.0]);
        let map = mold_faces(&[body, hitch], &[None, None]);
        assert_eq!(map.count, 11);
        assert_eq!(map.moves[1][0], map.moves[0][1], "the hitch's inner face moves with the end wall");
        // Moving the end wall by δ lengthens the body and shortens the hitch by δ.
        let mut delta = vec![0.0; map.count];
        delta[map.moves[0][1].unwrap()] = 0.1;
        let moved = perturb(&[body, hitch], &map, &delta);
        assert!((moved[0].l - 10.1).abs() < 1e-12 && (moved[1].l - 1.9).abs() < 1e-12);
        assert!((moved[1].xc + moved[1].l / 2.0 - 7.0).abs() < 1e-12, "the hitch's outer face stays");
        // Two equal faces meeting: neither is a mold surface.
        let twin = cube(1.0, [10.0, 0.0, 0.0], [10.0, 10.0, 10.0]);
        let map = mold_faces(&[body, twin], &[None, None]);
        assert_eq!(map.count, 10);
        assert_eq!((map.moves[0][1], map.moves[1][0]), (None, None));
    }

    #[test]
    fn an_open_void_ends_with_its_parent() {
        let parent = cube(1.0, [0.0; 3], [10.0, 10.0, 10.0]);
        let void = cube(-1.0, [0.0; 3], [10.0, 4.0, 4.0]);
        let map = mold_faces(&[parent, void], &[None, Some(0)]);
        assert_eq!(map.count, 10);
        assert_eq!(map.moves[1][0], map.moves[0][0]);
        assert_eq!(map.moves[1][1], map.moves[0][1]);
    }
}

//! Richardson extrapolation of k_axial over mesh levels: the FEA answer at a zero element size.
//!
//! A displacement FEM is too stiff, by an error that falls as a power of the element size
//! `h`: `k(h) = k∞ + C hᵖ`. At the re-entrant edges where a hitch meets a wall the strain is
//! singular, so `p` is below the smooth-solution rate (about 1 here, measured; docs/physics.md)
//! and plain refinement creeps: 1 % more accuracy costs several times the nodes. Three levels
//! determine `k∞`, `C` and `p`, with `h = N^(-1/3)` of a level's node count `N`.
//!
//! Over uniform levels ([`richardson`]) it is an estimate, reported beside the answer (the
//! finest level's k): the Delaunay meshes of successive levels are not one family, and their
//! scatter (about 0.5 % in k, measured on the flexible hitch, docs/physics.md) moves the
//! extrapolation by several per cent. Over graded levels ([`graded`]), which differ only in the
//! element size at the singular edges, the order is known, `p = 2λ` with λ the exponent of the
//! singularity, and two levels give the answer: on the flexible hitch the pairs of edge sizes
//! a/16–a/32, a/32–a/64 and a/64–a/128 extrapolate to 154.97, 154.95 and 154.96 N/m.

use serde::Serialize;

use super::LevelResult;

/// The least and the greatest order accepted: outside it the three levels are not in the
/// asymptotic range (or not monotone) and the extrapolation is not trusted.
pub const ORDERS: (f64, f64) = (0.4, 4.0);

/// The exponent λ of the singular strain at a re-entrant right-angled edge (a 270° wedge of
/// material with traction-free faces, Williams 1952: `sin(3πλ/2) = λ`), `ε ∝ r^(λ−1)`.
pub const RE_ENTRANT_LAMBDA: f64 = 0.544_483_736_782_464;

/// k_axial extrapolated to a zero element size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extrapolation {
    /// N/m
    pub k_axial: f64,
    /// The order `p` of `k(h) = k∞ + C hᵖ`: `h = N^(-1/3)` over three levels, or `h` the
    /// element size at the singular edges over two graded levels (`p = 2λ`, [`graded`]).
    pub order: f64,
    /// The levels it came from.
    pub levels: Vec<u32>,
    /// The bending stiffnesses extrapolated the same way (graded levels with bending solved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k_bend_y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k_bend_z: Option<f64>,
    /// Whether this is the FEA's answer (graded levels) or only an estimate beside it.
    pub answer: bool,
}

/// `k∞` from two graded levels whose only difference is the element size at the singular
/// edges, `s₁ > s₂` (everything else meshed alike), with the known order `p = 2λ`: the strain
/// energy lost to the singularity `ε ∝ r^(λ−1)` falls as `s^(2λ)` when the edges are meshed at
/// `s` and graded away from them. `k∞ = k₂ − (k₁ − k₂) / ((s₁/s₂)^p − 1)`.
pub fn graded_pair(s: [f64; 2], k: [f64; 2]) -> Option<f64> {
    let p = 2.0 * RE_ENTRANT_LAMBDA;
    (s[0] > s[1] && s[1] > 0.0).then(|| k[1] - (k[0] - k[1]) / ((s[0] / s[1]).powf(p) - 1.0))
}

/// The extrapolation of the last two of `levels` when both are graded at the singular edges
/// ([`LevelResult::edge_size`]): the answer of the graded FEA.
pub fn graded(levels: &[LevelResult]) -> Option<Extrapolation> {
    let last: &[LevelResult] = levels.get(levels.len().checked_sub(2)?..)?;
    let s = [last[0].edge_size?, last[1].edge_size?];
    let pair = |f: fn(&LevelResult) -> Option<f64>| graded_pair(s, [f(&last[0])?, f(&last[1])?]);
    Some(Extrapolation {
        k_axial: pair(|l| Some(l.k_axial))?,
        order: 2.0 * RE_ENTRANT_LAMBDA,
        levels: vec![last[0].level, last[1].level],
        k_bend_y: pair(|l| l.k_bend_y),
        k_bend_z: pair(|l| l.k_bend_z),
        answer: true,
    })
}

/// `k∞` and `p` through three points `(h_i, k_i)`, `h₁ > h₂ > h₃`, or None when the differences
/// change sign or the order falls outside [`ORDERS`].
pub fn three_point(h: [f64; 3], k: [f64; 3]) -> Option<(f64, f64)> {
    let (d1, d2) = (k[0] - k[1], k[1] - k[2]);
    if !(h[0] > h[1] && h[1] > h[2] && h[2] > 0.0) || d1 * d2 <= 0.0 {
        return None;
    }
    let target = d1 / d2;
    // (h₁ᵖ − h₂ᵖ)/(h₂ᵖ − h₃ᵖ) grows with p: bisect for it.
    let ratio = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p));
    let (mut lo, mut hi) = ORDERS;
    if !(ratio(lo) <= target && target <= ratio(hi)) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p = 0.5 * (lo + hi);
    let c = d2 / (h[1].powf(p) - h[2].powf(p));
    Some((k[2] - c * h[2].powf(p), p))
}

/// The extrapolation from the last three of `levels`.
pub fn richardson(levels: &[LevelResult]) -> Option<Extrapolation> {
    let last: &[LevelResult] = levels.get(levels.len().checked_sub(3)?..)?;
    let h = [0, 1, 2].map(|i| (last[i].nodes as f64).powf(-1.0 / 3.0));
    let (k_axial, order) = three_point(h, [0, 1, 2].map(|i| last[i].k_axial))?;
    Some(Extrapolation {
        k_axial,
        order,
        levels: [0, 1, 2].map(|i| last[i].level).to_vec(),
        k_bend_y: None,
        k_bend_z: None,
        answer: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_power_law_and_refuses_what_is_not_one() {
        for (k_inf, c, p) in [(150.0, 400.0, 0.9), (97.0, -50.0, 2.0), (1.0, 3.0, 1.3)] {
            let h = [0.05, 0.038, 0.031];
            let k = h.map(|h: f64| k_inf + c * h.powf(p));
            let (k, order) = three_point(h, k).unwrap();
            assert!((k - k_inf).abs() < 1e-9 * k_inf.abs(), "{k} vs {k_inf}");
            assert!((order - p).abs() < 1e-6, "{order} vs {p}");
        }
        // not monotone
        assert_eq!(three_point([0.05, 0.04, 0.03], [160.0, 158.0, 159.0]), None);
        // converging faster than any accepted order (h^6)
        let h = [0.5, 0.25, 0.125];
        assert_eq!(three_point(h, h.map(|h: f64| 1.0 + h.powi(6))), None);
        // sizes not decreasing
        assert_eq!(three_point([0.03, 0.04, 0.05], [1.0, 2.0, 3.0]), None);
    }

    #[test]
    fn the_re_entrant_exponent_and_the_graded_pair() {
        let l = RE_ENTRANT_LAMBDA;
        assert!(((1.5 * std::f64::consts::PI * l).sin() - l).abs() < 1e-12);
        // k = 150 + 3 s^(2λ) at s = 0.1 and 0.05 mm
        let k = [0.1, 0.05].map(|s: f64| 150.0 + 3.0 * s.powf(2.0 * l));
        assert!((graded_pair([0.1, 0.05], k).unwrap() - 150.0).abs() < 1e-12);
        assert_eq!(graded_pair([0.05, 0.1], k), None);
    }
}

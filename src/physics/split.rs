//! A segment cut in two at a plane x = const: the paper's two rigid "minor" elements (Fig. 3).
//!
//! Every prism is an axis-aligned box, so the part of it on one side of a plane normal to x is
//! again a box: the same section, the x-interval clipped at the plane. Clipping every prism of
//! a segment (voids with their parents, feet included) gives each half as a union of signed
//! prisms, and [`super::mass_properties`] gives its mass, centre of mass and full inertia
//! tensor exactly, in closed form. The two halves' masses, first moments and second moments
//! add up to the whole segment's (to rounding).
//!
//! The same clipping splits the springs-in-series compliance: the slices of the whole are the
//! slices of its parts (a slice that straddles a plane becomes two of the same section), so
//! the parts' compliances `1/k` add up to the whole's, axial and both bending ([`compliance`]).

use super::{axial_stiffness, bending_stiffness, mass_properties, BendAxis, MassProperties, SliceError};
use crate::model::PrismValues;
use crate::shape::Shape;

/// Which side of the cutting plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// x below the plane.
    Aft,
    /// x above the plane.
    Fore,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Aft, Side::Fore];

    pub fn name(self) -> &'static str {
        match self {
            Side::Aft => "aft",
            Side::Fore => "fore",
        }
    }
}

/// The parts of `prisms` on `side` of the plane x = `cut`, in order; prisms wholly on the
/// other side (or touching the plane only with a face) are left out.
pub fn clip(prisms: &[PrismValues<f64>], cut: f64, side: Side) -> Vec<PrismValues<f64>> {
    prisms
        .iter()
        .filter_map(|p| {
            let (lo, hi) = p.x_extent();
            let whole = match side {
                Side::Aft => hi <= cut,
                Side::Fore => lo >= cut,
            };
            if whole {
                return Some(*p);
            }
            let (lo, hi) = match side {
                Side::Aft => (lo, hi.min(cut)),
                Side::Fore => (lo.max(cut), hi),
            };
            (hi > lo).then_some(PrismValues { l: hi - lo, xc: 0.5 * (lo + hi), ..*p })
        })
        .collect()
}

/// The mass properties of the part of `prisms` on `side` of x = `cut`, at `density`.
pub fn half_mass_properties(prisms: &[PrismValues<f64>], cut: f64, side: Side, density: f64) -> MassProperties<f64> {
    mass_properties(&clip(prisms, cut, side), density)
}

/// The second moments `∫ρ (|r|² 1 − r rᵀ) dV` about the origin (the inertia tensor about the
/// origin) of a body with mass properties `mp`: what adds up when bodies are joined.
pub fn inertia_about_origin(mp: &MassProperties<f64>) -> [[f64; 3]; 3] {
    let c = mp.com;
    let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let mut out = mp.inertia;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v += mp.mass * (if i == j { cc } else { 0.0 } - c[i] * c[j]);
        }
    }
    out
}

/// The stiffness a compliance share is taken of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Load {
    Axial,
    Bend(BendAxis),
}

/// The springs-in-series compliance (1/k) under `load` of the material between the planes
/// x = `x0` and x = `x1` (`x0 < x1`): the non-foot prisms clipped to that interval. The
/// compliances of intervals that tile the segment add up to the segment's.
pub fn compliance(prisms: &[PrismValues<f64>], x0: f64, x1: f64, youngs: f64, load: Load) -> Result<f64, SliceError> {
    let body: Vec<PrismValues<f64>> = prisms.iter().filter(|p| !p.foot).copied().collect();
    let part = clip(&clip(&body, x1, Side::Aft), x0, Side::Fore);
    let k = match load {
        Load::Axial => axial_stiffness(&part, youngs)?,
        Load::Bend(axis) => bending_stiffness(&part, youngs, axis)?,
    };
    Ok(1.0 / k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prism(sign: f64, foot: bool, [l, h, w]: [f64; 3], [xc, yc, zc]: [f64; 3]) -> PrismValues<f64> {
        PrismValues { sign, foot, h, w, l, xc, yc, zc }
    }

    /// An asymmetric hollow body with an off-centre void, a hitch and a foot straddling the cut.
    fn segment() -> Vec<PrismValues<f64>> {
        vec![
            prism(1.0, false, [0.030, 0.020, 0.024], [0.001, 0.030, 0.000]),
            prism(-1.0, false, [0.014, 0.009, 0.011], [0.004, 0.031, 0.002]),
            prism(1.0, false, [0.004, 0.002, 0.003], [0.018, 0.030, 0.000]),
            prism(1.0, true, [0.008, 0.018, 0.005], [-0.002, 0.011, 0.004]),
            prism(-1.0, true, [0.004, 0.012, 0.002], [-0.002, 0.011, 0.004]),
        ]
    }

    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a - b).abs() <= 1e-13 * scale
    }

    #[test]
    fn halves_add_up_to_the_segment() {
        let prisms = segment();
        let rho = 1070.0;
        let whole = mass_properties(&prisms, rho);
        for cut in [0.0, 0.0013, -0.006, 0.016] {
            let [aft, fore] = Side::BOTH.map(|s| half_mass_properties(&prisms, cut, s, rho));
            assert!(aft.mass > 0.0 && fore.mass > 0.0);
            assert!(close(aft.mass + fore.mass, whole.mass, whole.mass), "cut {cut}: mass");
            for k in 0..3 {
                let first = aft.mass * aft.com[k] + fore.mass * fore.com[k];
                assert!(close(first, whole.mass * whole.com[k], whole.mass * 0.03), "cut {cut}: first moment {k}");
            }
            let (ia, ifo, iw) = (inertia_about_origin(&aft), inertia_about_origin(&fore), inertia_about_origin(&whole));
            for i in 0..3 {
                for j in 0..3 {
                    assert!(close(ia[i][j] + ifo[i][j], iw[i][j], iw[0][0]), "cut {cut}: I[{i}][{j}]");
                }
            }
        }
    }

    #[test]
    fn a_cut_outside_the_segment_leaves_it_whole() {
        let prisms = segment();
        let whole = mass_properties(&prisms, 1.0);
        assert_eq!(half_mass_properties(&prisms, 1.0, Side::Aft, 1.0), whole);
        assert!(clip(&prisms, 1.0, Side::Fore).is_empty());
    }

    #[test]
    fn halves_match_their_meshes() {
        use crate::geometry::boolean::{solid, Aabb, Part};
        let prisms = segment();
        for side in Side::BOTH {
            let half = clip(&prisms, 0.0013, side);
            let part = Part {
                positive: half.iter().filter(|p| p.sign > 0.0).map(Aabb::of_prism).collect(),
                voids: half.iter().filter(|p| p.sign < 0.0).map(Aabb::of_prism).collect(),
            };
            let mesh = solid(&[part]);
            let measured = crate::geometry::mass::mass_properties(&mesh);
            let closed = mass_properties(&half, 1.0);
            assert!((measured.mass - closed.mass).abs() <= 1e-9 * closed.mass, "{side:?}: volume");
            for k in 0..3 {
                assert!((measured.com[k] - closed.com[k]).abs() <= 1e-9 * 0.03, "{side:?}: com {k}");
                for j in 0..3 {
                    let scale = closed.inertia[0][0].abs().max(closed.inertia[1][1].abs());
                    assert!(
                        (measured.inertia[k][j] - closed.inertia[k][j]).abs() <= 1e-9 * scale,
                        "{side:?}: I[{k}][{j}] {} vs {}",
                        measured.inertia[k][j],
                        closed.inertia[k][j]
                    );
                }
            }
        }
    }

    #[test]
    fn compliances_of_the_parts_add_up() {
        let prisms = segment();
        let body: Vec<_> = prisms.iter().filter(|p| !p.foot).copied().collect();
        let e = 2.6e5;
        let planes = [-0.014, -0.0071, 0.0013, 0.009, 0.02];
        for load in [Load::Axial, Load::Bend(BendAxis::Y), Load::Bend(BendAxis::Z)] {
            let whole = match load {
                Load::Axial => axial_stiffness(&body, e),
                Load::Bend(a) => bending_stiffness(&body, e, a),
            }
            .unwrap();
            let parts: Vec<f64> =
                planes.windows(2).map(|w| compliance(&prisms, w[0], w[1], e, load).unwrap()).collect();
            assert!(parts.iter().all(|&c| c > 0.0));
            let sum: f64 = parts.iter().sum();
            assert!((sum * whole - 1.0).abs() <= 1e-12, "{load:?}: {sum} vs {}", 1.0 / whole);
        }
    }
}

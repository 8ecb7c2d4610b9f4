//! The axis-aligned box and the part (boxes of material minus void boxes) that the mesher
//! ([`super::boolean`]) and its cell decomposition ([`super::cells`]) share: a leaf of the
//! geometry stage, so neither of the two depends on the other for its types.

use crate::model::PrismValues;
use crate::shape::Shape;

/// An axis-aligned box, `lo < hi` on each axis for a box with volume, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Aabb {
    /// The box of a prism: l along x, h along y, w along z, centred on (xc, yc, zc).
    pub fn of_prism(p: &PrismValues<f64>) -> Aabb {
        Aabb::of_shape(p)
    }
    /// The bounding box of a shape ([`Shape::bounds`]): for a box, the box itself.
    pub fn of_shape<S: Shape<f64>>(s: &S) -> Aabb {
        let b = s.bounds();
        Aabb { lo: b.map(|(lo, _)| lo), hi: b.map(|(_, hi)| hi) }
    }
    /// The prism of this box, with `like`'s sign and foot flag (the inverse of [`Aabb::of_prism`]).
    pub fn to_prism(&self, like: &PrismValues<f64>) -> PrismValues<f64> {
        let mid = |k: usize| 0.5 * (self.lo[k] + self.hi[k]);
        PrismValues {
            l: self.hi[0] - self.lo[0],
            h: self.hi[1] - self.lo[1],
            w: self.hi[2] - self.lo[2],
            xc: mid(0),
            yc: mid(1),
            zc: mid(2),
            ..*like
        }
    }
    pub fn translated(self, d: [f64; 3]) -> Aabb {
        Aabb {
            lo: [self.lo[0] + d[0], self.lo[1] + d[1], self.lo[2] + d[2]],
            hi: [self.hi[0] + d[0], self.hi[1] + d[1], self.hi[2] + d[2]],
        }
    }
    pub fn is_solid(&self) -> bool {
        (0..3).all(|k| self.lo[k] < self.hi[k])
    }
    /// Whether `p` lies in the box or on its boundary.
    pub fn touches(&self, p: [f64; 3]) -> bool {
        (0..3).all(|k| self.lo[k] <= p[k] && p[k] <= self.hi[k])
    }
}

/// The boxes of one part: material, and voids cut from it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Part {
    pub positive: Vec<Aabb>,
    pub voids: Vec<Aabb>,
}

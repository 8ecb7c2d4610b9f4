//! Signed distance of a smooth body: rounded boxes, joined by a circular fillet (material
//! added in every concave edge) and cut by rounded voids with a hard subtraction (walls keep
//! their thickness), the rims where a void opens through a face rounded by a circular
//! intersection fillet no larger than half the thinnest wall.
//!
//! Negative inside, positive outside, metres. Every operation here is 1-Lipschitz, so the
//! value bounds the distance to the surface (the mesher relies on that to skip far cells).

/// An axis-aligned box with every edge rounded to `radius` (material removed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundedBox {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// m, at most half the box's smallest side.
    pub radius: f64,
}

impl RoundedBox {
    /// The exact signed distance from `p`.
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        let mut outside = 0.0;
        let mut inside = f64::NEG_INFINITY;
        for (k, &pk) in p.iter().enumerate() {
            let c = 0.5 * (self.lo[k] + self.hi[k]);
            let half = 0.5 * (self.hi[k] - self.lo[k]) - self.radius;
            let q = (pk - c).abs() - half;
            outside += q.max(0.0) * q.max(0.0);
            inside = inside.max(q);
        }
        outside.sqrt() + inside.min(0.0) - self.radius
    }

    /// The distance from any point of the box `[lo, hi]` is at least this (the plain boxes'
    /// gap).
    pub fn gap(&self, lo: [f64; 3], hi: [f64; 3]) -> f64 {
        let mut outside = 0.0;
        for k in 0..3 {
            let q = (self.lo[k] - hi[k]).max(lo[k] - self.hi[k]).max(0.0);
            outside += q * q;
        }
        outside.sqrt()
    }

    /// The distance from `p` is at least this (cheap cull: the plain box's distance bound).
    pub fn lower_bound(&self, p: [f64; 3]) -> f64 {
        let mut outside = 0.0;
        for (k, &pk) in p.iter().enumerate() {
            let q = (self.lo[k] - pk).max(pk - self.hi[k]).max(0.0);
            outside += q * q;
        }
        outside.sqrt()
    }
}

/// The union of `a` and `b` with a circular fillet of radius `k` in the concave edge where
/// they meet (hg_sdf's `fOpUnionRound`): material is only ever added.
pub fn fillet_union(a: f64, b: f64, k: f64) -> f64 {
    if k <= 0.0 {
        return a.min(b);
    }
    let u = [(k - a).max(0.0), (k - b).max(0.0)];
    k.max(a.min(b)) - (u[0] * u[0] + u[1] * u[1]).sqrt()
}

/// The intersection of `a` and `b` with its convex edges rounded to radius `k`
/// (`fOpIntersectionRound`): material is removed only within `k` of both surfaces.
pub fn round_intersection(a: f64, b: f64, k: f64) -> f64 {
    if k <= 0.0 {
        return a.max(b);
    }
    let u = [(a + k).max(0.0), (b + k).max(0.0)];
    (-k).min(a.max(b)) + (u[0] * u[0] + u[1] * u[1]).sqrt()
}

/// How one group of a [`SmoothField`] (one segment copy of a body) is cut and joined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Group {
    /// The group's solid is cut hard to `slab[0] ≤ x ≤ slab[1]` (±∞: not cut on that side).
    pub slab: [f64; 2],
    /// The radius of the rims where one of its voids opens through its surface, m.
    pub rim: f64,
    /// The radius of the fillet joining it to the groups before it, m (0: a hard union).
    pub join: f64,
}

/// The smooth solid: positive rounded boxes filleted together, minus the voids; with groups
/// (a body's segment copies), each group's boxes are filleted together and cut by its own
/// voids and slab, and the groups joined by a hard union (or a fillet, [`Group::join`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SmoothField {
    pub positive: Vec<RoundedBox>,
    /// Per positive box, the radius of the fillets joining it to the boxes before it, m.
    pub fillets: Vec<f64>,
    pub voids: Vec<RoundedBox>,
    /// The largest fillet radius of concave edges between positive boxes, m.
    pub fillet: f64,
    /// The radius of the rims where a void opens through the outer surface, m (the largest
    /// of the groups').
    pub rim: f64,
    /// The group of each positive box (boxes of a group are consecutive); empty: one group.
    pub groups: Vec<usize>,
    /// The group of each void; empty: one group.
    pub void_groups: Vec<usize>,
    /// Per group, its cut and join; empty: one group, uncut, with rims of `rim`.
    pub cuts: Vec<Group>,
    /// The planes x = c where the surface has a hard edge (a segment's end planes where no
    /// other segment is bonded): the mesher puts its vertices on those edges.
    pub planes: Vec<f64>,
}

impl SmoothField {
    /// The field as it is near the box `[lo, hi]`: only the boxes closer to it than `reach`
    /// (at least the fillet and rim radii). A box left out is at least `reach` from every
    /// point of `[lo, hi]`, so there it changes neither the sign of the field nor its value
    /// wherever `|f| < reach` (a union with a box at least the fillet radius away is the plain
    /// minimum, likewise a void at least the rim radius away): the surface and the field near
    /// it are the whole field's.
    pub fn near(&self, lo: [f64; 3], hi: [f64; 3], reach: f64) -> SmoothField {
        let reach = reach.max(self.fillet).max(self.rim);
        let near = |b: &RoundedBox| b.gap(lo, hi) < reach;
        let mut out = SmoothField { fillet: self.fillet, rim: self.rim, cuts: self.cuts.clone(), ..Default::default() };
        for (i, (b, &k)) in self.positive.iter().zip(&self.fillets).enumerate() {
            if near(b) {
                out.positive.push(*b);
                out.fillets.push(k);
                out.groups.push(self.group(i));
            }
        }
        for (i, b) in self.voids.iter().enumerate() {
            if near(b) {
                out.voids.push(*b);
                out.void_groups.push(self.void_groups.get(i).copied().unwrap_or(0));
            }
        }
        out.planes = self.planes.iter().copied().filter(|&c| lo[0] - reach <= c && c <= hi[0] + reach).collect();
        out
    }

    fn group(&self, i: usize) -> usize {
        self.groups.get(i).copied().unwrap_or(0)
    }

    /// The signed distance (bound) at `p`.
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        self.distance_uncut(p, None)
    }

    /// The signed distance (bound) at `p`, the slabs' sides at x = `uncut` left uncut (the
    /// solid as it runs on past that plane).
    fn distance_uncut(&self, p: [f64; 3], uncut: Option<f64>) -> f64 {
        let mut total = f64::INFINITY;
        let mut i = 0;
        while i < self.positive.len() {
            let g = self.group(i);
            let mut j = i + 1;
            while j < self.positive.len() && self.group(j) == g {
                j += 1;
            }
            let value = self.group_distance(g, i..j, p, uncut);
            let join = self.cuts.get(g).map_or(0.0, |c| c.join);
            total = if total.is_finite() { fillet_union(total, value, join) } else { value };
            i = j;
        }
        if total.is_finite() {
            total
        } else {
            f64::MAX
        }
    }

    /// The distance from the solid of group `g` (its positive boxes `boxes`).
    fn group_distance(&self, g: usize, boxes: std::ops::Range<usize>, p: [f64; 3], uncut: Option<f64>) -> f64 {
        // A box whose plain box is at least max(current, fillet) away leaves the filleted
        // union unchanged, exactly; likewise a void at least max(rim, −material) away.
        let mut material = f64::INFINITY;
        for (b, &k) in self.positive[boxes.clone()].iter().zip(&self.fillets[boxes]) {
            if material.is_finite() && b.lower_bound(p) >= material.max(k) {
                continue;
            }
            let d = b.distance(p);
            material = if material.is_finite() { fillet_union(material, d, k) } else { d };
        }
        let cut = self.cuts.get(g);
        let rim = cut.map_or(self.rim, |c| c.rim);
        let mut void = f64::INFINITY;
        for (v, b) in self.voids.iter().enumerate() {
            let far = b.lower_bound(p);
            if self.void_groups.get(v).copied().unwrap_or(0) != g || (far >= void.min(rim.max(-material)) && far >= rim)
            {
                continue;
            }
            // Voids meeting (a ring's bore opening into a wider tube's) are joined with the
            // rims' rounding, so the material edge between their surfaces is rounded too; it
            // removes material only within `rim` of both.
            let d = b.distance(p);
            void = if void.is_finite() { fillet_union(void, d, rim) } else { d };
        }
        let mut d = if void.is_finite() { round_intersection(material, -void, rim) } else { material };
        if let Some(c) = cut {
            let near = |s: f64| uncut.is_some_and(|u| (u - s).abs() <= 1e-12 * (1.0 + s.abs()));
            if c.slab[0].is_finite() && !near(c.slab[0]) {
                d = d.max(c.slab[0] - p[0]);
            }
            if c.slab[1].is_finite() && !near(c.slab[1]) {
                d = d.max(p[0] - c.slab[1]);
            }
        }
        d
    }

    /// Where the mesher's vertex `p` of the grid cell `[lo, lo + h]` goes when the cell holds
    /// a hard edge of [`Self::planes`]: a cell through which such a plane passes gets its vertex
    /// on the plane, on the edge itself (the plane's section of the solid uncut there, by
    /// Newton steps in the plane) when that section's contour crosses the cell, else at `p`
    /// moved onto the plane when the cell's square in the plane is inside the section. `None`:
    /// not such a cell (the vertex goes onto the surface the usual way).
    pub fn on_edge(&self, p: [f64; 3], lo: [f64; 3], h: f64) -> Option<[f64; 3]> {
        let c = self.planes.iter().copied().find(|&c| lo[0] <= c && c <= lo[0] + h)?;
        let g = |q: [f64; 2]| self.distance_uncut([c, q[0], q[1]], Some(c));
        let corners = [[lo[1], lo[2]], [lo[1] + h, lo[2]], [lo[1], lo[2] + h], [lo[1] + h, lo[2] + h]].map(g);
        if corners.iter().all(|&v| v < 0.0) {
            return Some([c, p[1], p[2]]);
        }
        if corners.iter().all(|&v| v >= 0.0) {
            return None;
        }
        let mut q = [p[1], p[2]];
        let e = 1e-3 * h;
        for _ in 0..8 {
            let d = g(q);
            if d.abs() <= 1e-12 * h {
                break;
            }
            let grad = [
                (g([q[0] + e, q[1]]) - g([q[0] - e, q[1]])) / (2.0 * e),
                (g([q[0], q[1] + e]) - g([q[0], q[1] - e])) / (2.0 * e),
            ];
            let g2 = grad[0] * grad[0] + grad[1] * grad[1];
            if g2 < 1e-12 {
                break;
            }
            for a in 0..2 {
                q[a] = (q[a] - d * grad[a] / g2).clamp(lo[a + 1] - 0.5 * h, lo[a + 1] + 1.5 * h);
            }
        }
        Some([c, q[0], q[1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_box_distance_is_exact_on_axes_faces_and_corners() {
        let b = RoundedBox { lo: [-1.0, -2.0, -3.0], hi: [1.0, 2.0, 3.0], radius: 0.5 };
        assert!((b.distance([0.0, 0.0, 0.0]) + 1.0).abs() < 1e-15);
        assert!((b.distance([3.0, 0.0, 0.0]) - 2.0).abs() < 1e-15);
        // Beyond the corner: distance to the corner sphere of radius 0.5 centred at (0.5, 1.5, 2.5).
        let p = [2.0, 3.0, 4.0];
        let expect = (3.0f64 * 1.5 * 1.5).sqrt() - 0.5;
        assert!((b.distance(p) - expect).abs() < 1e-14);
    }

    #[test]
    fn fillet_union_adds_material_only_and_fills_a_right_angle_with_a_quarter_circle() {
        // Two half-spaces x < 0 and y < 0: their union's concave edge along z.
        let k = 1.0;
        for &(x, y) in &[(0.3, 0.3), (2.0, -1.0), (-0.5, 0.7), (1.5, 1.5)] {
            let (a, b) = (x, y);
            assert!(fillet_union(a, b, k) <= a.min(b) + 1e-15);
        }
        // The fillet surface is the circle of radius k centred at (k, k): at 45° it passes
        // through (k − k/√2, k − k/√2).
        let s = k - k / 2f64.sqrt();
        assert!(fillet_union(s, s, k).abs() < 1e-15);
    }

    #[test]
    fn round_intersection_leaves_a_wall_thicker_than_twice_the_radius_untouched() {
        // Material x < 0 minus void x < -3 (a wall 3 thick): with k = 1.5 nothing changes inside.
        for i in 0..=30 {
            let x = -3.0 + 0.1 * f64::from(i);
            let (a, b) = (x, -(x + 3.0));
            assert!((round_intersection(a, b, 1.5) - a.max(b)).abs() < 1e-15, "{x}");
        }
    }
}

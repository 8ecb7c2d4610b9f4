//! SMA anchors at a solved design: where each anchor is (its offset from the segment's centre
//! of mass), the hole for its spring's end, and the checks that it lies in material with
//! enough wall around the hole (see docs/language.md, "Anchors").
//!
//! The segment's solid is the union of its positive boxes minus the union of its voids (the
//! snapped boxes the mesher uses), so every test here is exact on boxes: a point is in
//! material when some positive box holds it and no void's interior does; a ray from a point
//! along an axis leaves the material at one of the boxes' faces; a box lies in material when
//! no void's interior meets it and the positives clipped to it fill it (by the cell
//! decomposition's volume).

use super::boolean::{Aabb, Part};
use super::cells;
use crate::diagnostic::{Error, ErrorKind};
use crate::model::{PrismValues, Segment};
use crate::physics::{self, MassProperties};

/// Relative tolerance of the volume comparisons (of the box's volume).
const FILL_TOL: f64 = 1e-9;

/// An anchor placed at the design.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// `sma`, `sma[-x]`, ...
    pub name: String,
    /// Segment frame (origin at the segment's centre on the ground), m.
    pub position: [f64; 3],
    /// The hole's box and how it is oriented, when the anchor has one and it could be placed.
    pub hole: Option<Hole>,
}

/// A hole for a spring's end: a square prism from the outer surface inward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hole {
    /// 0, 1, 2: x, y, z.
    pub axis: usize,
    /// +1 or −1: the direction from the anchor to the surface the hole opens on.
    pub outward: f64,
    /// Distance from the anchor to that surface, m.
    pub to_surface: f64,
    pub aabb: Aabb,
}

impl Hole {
    /// `+x`, `-z`, ...: the way the hole opens.
    pub fn direction(&self) -> String {
        format!("{}{}", if self.outward > 0.0 { "+" } else { "-" }, ["x", "y", "z"][self.axis])
    }
}

/// The anchors of a segment at the design and what is wrong with them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    pub anchors: Vec<Placed>,
    /// Diagnostics pointing at the anchors (one per declared anchor at most).
    pub errors: Vec<Error>,
}

impl Layout {
    /// The hole boxes, in anchor order.
    pub fn hole_boxes(&self) -> Vec<Aabb> {
        self.anchors.iter().filter_map(|a| a.hole.map(|h| h.aabb)).collect()
    }
}

/// Where a ray from inside the material leaves it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exit {
    Air,
    /// Into the void with this index among the prisms.
    Void(usize),
}

/// The solid of one segment as named boxes.
struct Solid<'a> {
    seg: &'a Segment,
    boxes: Vec<(Aabb, bool)>,
}

impl Solid<'_> {
    fn positives(&self) -> impl Iterator<Item = &Aabb> {
        self.boxes.iter().filter(|(_, p)| *p).map(|(b, _)| b)
    }

    /// The void whose interior holds `p`, if any.
    fn void_at(&self, p: [f64; 3]) -> Option<usize> {
        self.boxes.iter().position(|(b, pos)| !pos && (0..3).all(|k| b.lo[k] < p[k] && p[k] < b.hi[k]))
    }

    fn in_material(&self, p: [f64; 3]) -> bool {
        self.positives().any(|b| b.touches(p)) && self.void_at(p).is_none()
    }

    /// How far the ray from `p` along `axis` in direction `dir` runs in material, and where it
    /// goes then.
    fn exit(&self, p: [f64; 3], axis: usize, dir: f64) -> (f64, Exit) {
        let across = |b: &Aabb| (0..3).filter(|&k| k != axis).all(|k| b.lo[k] <= p[k] && p[k] <= b.hi[k]);
        let mut stops: Vec<f64> = self
            .boxes
            .iter()
            .filter(|(b, _)| across(b))
            .flat_map(|(b, _)| [b.lo[axis], b.hi[axis]])
            .map(|c| dir * (c - p[axis]))
            .filter(|t| *t > 0.0)
            .collect();
        stops.sort_by(f64::total_cmp);
        stops.dedup();
        let mut prev = 0.0;
        for t in stops {
            let mut q = p;
            q[axis] += dir * 0.5 * (prev + t);
            if !self.in_material(q) {
                return (prev, self.void_at(q).map_or(Exit::Air, Exit::Void));
            }
            prev = t;
        }
        (prev, Exit::Air)
    }

    /// Whether box `b` lies wholly in material.
    fn holds(&self, b: &Aabb) -> bool {
        let volume = |a: &Aabb| (0..3).map(|k| (a.hi[k] - a.lo[k]).max(0.0)).product::<f64>();
        let clip = |a: &Aabb| Aabb {
            lo: [0, 1, 2].map(|k| a.lo[k].max(b.lo[k])),
            hi: [0, 1, 2].map(|k| a.hi[k].min(b.hi[k])),
        };
        let whole = volume(b);
        if self.boxes.iter().any(|(a, pos)| !pos && volume(&clip(a)) > FILL_TOL * whole) {
            return false;
        }
        let positive: Vec<Aabb> = self.positives().map(clip).filter(Aabb::is_solid).collect();
        let filled = cells::measures(&[Part { positive, voids: Vec::new() }]).volume;
        (whole - filled).abs() <= FILL_TOL * whole
    }

    fn void_name(&self, i: usize) -> &str {
        self.seg.prisms.get(i).map_or("?", |p| p.name.as_str())
    }
}

/// The anchors of `seg` at the design whose (snapped) prisms are `prisms`.
pub fn layout(seg: &Segment, prisms: &[PrismValues<f64>]) -> Layout {
    let com = physics::mass_properties(prisms, 1.0).com;
    let solid = Solid { seg, boxes: prisms.iter().map(|p| (Aabb::of_prism(p), p.sign > 0.0)).collect() };
    let mut out = Layout::default();
    let mut failed: Vec<crate::diagnostic::Span> = Vec::new();
    for a in &seg.anchors {
        let position = [0, 1, 2].map(|k| com[k] + a.offset[k]);
        let result = place(&solid, a, position);
        let hole = match result {
            Ok(h) => h,
            Err(e) => {
                if !failed.contains(&a.span) {
                    failed.push(a.span);
                    out.errors.push(e);
                }
                None
            }
        };
        out.anchors.push(Placed { name: a.name.clone(), position, hole });
    }
    // Holes of different anchors must not meet (the mass change would count the overlap twice).
    let holes: Vec<(usize, Aabb)> =
        out.anchors.iter().enumerate().filter_map(|(i, a)| a.hole.map(|h| (i, h.aabb))).collect();
    for (n, &(i, a)) in holes.iter().enumerate() {
        for &(j, b) in &holes[n + 1..] {
            if (0..3).all(|k| a.lo[k] < b.hi[k] && b.lo[k] < a.hi[k]) && !failed.contains(&seg.anchors[j].span) {
                failed.push(seg.anchors[j].span);
                out.errors.push(
                    Error::new(
                        ErrorKind::Geometry,
                        seg.anchors[j].span,
                        format!(
                            "the holes of anchors `{}` and `{}` of segment `{}` overlap",
                            seg.anchors[i].name, seg.anchors[j].name, seg.name
                        ),
                    )
                    .label("this anchor")
                    .hint("move the anchor further from the mirror plane, or make its hole smaller"),
                );
            }
        }
    }
    out
}

/// Check one anchor and place its hole.
fn place(solid: &Solid<'_>, a: &crate::model::Anchor, p: [f64; 3]) -> Result<Option<Hole>, Error> {
    let seg = solid.seg;
    let at = format!(
        "({}, {}, {}) mm",
        crate::numbers::fixed(p[0] * 1e3, 3),
        crate::numbers::fixed(p[1] * 1e3, 3),
        crate::numbers::fixed(p[2] * 1e3, 3)
    );
    let base = |msg: String| Error::new(ErrorKind::Geometry, a.span, msg).label("this anchor");
    if let Some(v) = solid.void_at(p) {
        let b = solid.boxes[v].0;
        let depth = (0..3).map(|k| (p[k] - b.lo[k]).min(b.hi[k] - p[k])).fold(f64::INFINITY, f64::min);
        return Err(base(format!(
            "anchor `{}` of segment `{}` lies in the void `{}` at {at}, not in material",
            a.name,
            seg.name,
            solid.void_name(v)
        ))
        .hint(format!(
            "it is {} mm inside the void; move it at least that far (offsets are from the centre of mass)",
            crate::numbers::fixed(depth * 1e3, 3)
        )));
    }
    if !solid.in_material(p) {
        let distance = solid
            .positives()
            .map(|b| (0..3).map(|k| (b.lo[k] - p[k]).max(p[k] - b.hi[k]).max(0.0).powi(2)).sum::<f64>().sqrt())
            .fold(f64::INFINITY, f64::min);
        return Err(base(format!("anchor `{}` of segment `{}` lies outside the solid, at {at}", a.name, seg.name))
            .hint(format!(
                "it is {} mm from the nearest material; offsets are from the segment's centre of mass",
                crate::numbers::fixed(distance * 1e3, 3)
            )));
    }
    let Some(hole) = a.hole else {
        return Ok(None);
    };
    // The nearest way out into the air along an axis.
    let mut best: Option<(f64, usize, f64)> = None;
    for axis in 0..3 {
        for dir in [1.0, -1.0] {
            let (d, exit) = solid.exit(p, axis, dir);
            if exit == Exit::Air && best.map_or(true, |(bd, _, _)| d < bd) {
                best = Some((d, axis, dir));
            }
        }
    }
    let Some((to_surface, axis, outward)) = best else {
        return Err(base(format!(
            "anchor `{}` of segment `{}` has no straight way out to the surface along x, y or z",
            a.name, seg.name
        ))
        .hint("every axis-aligned ray from it meets a void first; a hole must open onto the outside"));
    };
    let dir = ["x", "y", "z"][axis];
    let way = format!("{}{dir}", if outward > 0.0 { "+" } else { "-" });
    if hole.depth < to_surface {
        return Err(base(format!("the hole of anchor `{}` of segment `{}` does not reach it: the anchor is {} mm below the surface toward {way}, the hole {} mm deep",
            a.name,
            seg.name, crate::numbers::fixed(to_surface * 1e3, 3), crate::numbers::fixed(hole.depth * 1e3, 3)))
        .hint(format!("make `depth` at least {} mm, or move the anchor nearer the surface", crate::numbers::fixed(to_surface * 1e3, 3))));
    }
    let surface = p[axis] + outward * to_surface;
    let bottom = surface - outward * hole.depth;
    let make = |half: f64, extra: f64| {
        let mut b = Aabb { lo: [0, 1, 2].map(|k| p[k] - half), hi: [0, 1, 2].map(|k| p[k] + half) };
        let inner = bottom - outward * extra;
        b.lo[axis] = surface.min(inner);
        b.hi[axis] = surface.max(inner);
        b
    };
    let aabb = make(0.5 * hole.diameter, 0.0);
    let wall = a.wall.unwrap_or(0.0);
    if !solid.holds(&make(0.5 * hole.diameter + wall, wall)) {
        let (thinnest, side, into) = thinnest_wall(solid, &aabb, axis, outward);
        let source = match a.wall {
            Some(_) => "the anchor's `wall`, or else the segment's smallest `wall` minimum",
            None => "none (no `wall` anywhere): the hole must lie in material",
        };
        let into = match into {
            Exit::Air => "the outside".to_string(),
            Exit::Void(v) => format!("the void `{}`", solid.void_name(v)),
        };
        return Err(base(format!("the hole of anchor `{}` of segment `{}` leaves {} mm of material toward {side}, to {into}; it needs {} mm",
            a.name,
            seg.name, crate::numbers::fixed(thinnest.max(0.0) * 1e3, 3), crate::numbers::fixed(wall * 1e3, 3)))
        .hint(format!("{} mm short; the wall is {source} ({} mm). Move the anchor, make the hole shallower or narrower, or set `wall = ...;` on the anchor", crate::numbers::fixed((wall - thinnest.max(0.0)) * 1e3, 3), crate::numbers::fixed(wall * 1e3, 3))));
    }
    Ok(Some(Hole { axis, outward, to_surface, aabb }))
}

/// The thinnest material around `hole` on its four sides and its bottom, by rays from the
/// hole's axis (at its bottom, the anchor's depth and its mouth): the thickness, the direction
/// and where the ray goes then.
fn thinnest_wall(solid: &Solid<'_>, hole: &Aabb, axis: usize, outward: f64) -> (f64, String, Exit) {
    let centre = [0, 1, 2].map(|k| 0.5 * (hole.lo[k] + hole.hi[k]));
    let (lo, hi) = (hole.lo[axis], hole.hi[axis]);
    let bottom = if outward > 0.0 { lo } else { hi };
    let mut best = (f64::INFINITY, String::new(), Exit::Air);
    let mut consider = |start: [f64; 3], k: usize, dir: f64, skip: f64| {
        let (d, exit) = solid.exit(start, k, dir);
        let name = format!("{}{}", if dir > 0.0 { "+" } else { "-" }, ["x", "y", "z"][k]);
        if d - skip < best.0 {
            best = (d - skip, name, exit);
        }
    };
    // The bottom: from just below the hole's floor inward.
    let mut floor = centre;
    floor[axis] = bottom;
    consider(floor, axis, -outward, 0.0);
    for f in [0.02, 0.5, 0.98] {
        let mut q = centre;
        q[axis] = lo + f * (hi - lo);
        for k in (0..3).filter(|&k| k != axis) {
            let half = 0.5 * (hole.hi[k] - hole.lo[k]);
            for dir in [1.0, -1.0] {
                consider(q, k, dir, half);
            }
        }
    }
    best
}

/// What cutting `holes` from the segment whose (snapped) prisms are `prisms` changes, at
/// `density`: the mass properties without and with them (closed forms; the holes lie in
/// material and are disjoint, so they are exact).
pub fn hole_effect(
    prisms: &[PrismValues<f64>],
    holes: &[Aabb],
    density: f64,
) -> (MassProperties<f64>, MassProperties<f64>) {
    let without = physics::mass_properties(prisms, density);
    let mut cut = prisms.to_vec();
    cut.extend(holes.iter().map(void_prism));
    (without, physics::mass_properties(&cut, density))
}

/// What cutting every anchor hole changes: closed forms of the prisms and the hole boxes (the
/// meshes cut with `--anchor-holes` are checked against the same numbers).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HoleEffect {
    /// m³, all holes together
    pub volume: f64,
    /// kg (negative)
    pub mass_change: f64,
    /// m
    pub com_change: [f64; 3],
    /// kg m², with holes minus without, principal moments in ascending order
    pub principal_inertia_change: [f64; 3],
}

/// A segment's anchors at a solved design: their layout on the snapped boxes the mesher uses
/// (positions, holes, what is wrong with them) and, when every hole could be placed, what the
/// holes change.
#[derive(Debug, Clone, PartialEq)]
pub struct AtDesign {
    pub layout: Layout,
    pub effect: Option<HoleEffect>,
}

/// The anchors of `seg` at the design `prism_values`; `None` when it has none or a prism is
/// not finite.
pub fn at_design(seg: &Segment, prism_values: &[PrismValues<f64>]) -> Option<AtDesign> {
    if seg.anchors.is_empty()
        || prism_values.iter().any(|p| ![p.h, p.w, p.l, p.xc, p.yc, p.zc].iter().all(|v| v.is_finite()))
    {
        return None;
    }
    let (prisms, _) = super::snapped(prism_values, &[0.0]);
    let layout = layout(seg, &prisms);
    let holes = layout.hole_boxes();
    let effect = (!holes.is_empty() && layout.errors.is_empty()).then(|| {
        let (without, with) = hole_effect(&prisms, &holes, seg.material.density);
        let volume = holes.iter().map(|b| (0..3).map(|k| b.hi[k] - b.lo[k]).product::<f64>()).sum();
        let (p0, p1) = (physics::principal_moments(&without.inertia), physics::principal_moments(&with.inertia));
        HoleEffect {
            volume,
            mass_change: with.mass - without.mass,
            com_change: [0, 1, 2].map(|k| with.com[k] - without.com[k]),
            principal_inertia_change: [0, 1, 2].map(|k| p1[k] - p0[k]),
        }
    });
    Some(AtDesign { layout, effect })
}

/// A box as a void prism.
pub fn void_prism(b: &Aabb) -> PrismValues<f64> {
    let void = PrismValues { sign: -1.0, foot: false, l: 0.0, h: 0.0, w: 0.0, xc: 0.0, yc: 0.0, zc: 0.0 };
    b.to_prism(&void)
}

//! Smooth bodies (issue 12): the solved prisms with every edge rounded, as a mesh.
//!
//! The input is plain data, [`Piece`]s (signed boxes with their parents), so any shape that
//! can be given as boxes feeds it. Every edge is rounded:
//!
//! * convex edges of a box by removing material: each box is a [`sdf::RoundedBox`] of its own
//!   radius, the requested radius capped by half its smallest side (a feature thinner than
//!   2·r gets the largest radius it holds) and, for a box with voids, by each void's radius
//!   plus the void's thinnest wall, so a wall stays at least as thick round a corner as along
//!   its faces (`r_parent ≤ r_void + t`: concentric corners give exactly `t`, a larger void
//!   radius more);
//! * concave edges between positive boxes (foot under body, hitch into end wall, segment into
//!   segment) by adding a circular fillet of the requested radius ([`sdf::fillet_union`]);
//! * voids are subtracted hard (a smooth subtraction would thin the walls); where a void
//!   opens through a face its rim is rounded by a circular fillet of at most half the
//!   thinnest wall, which removes material only within that distance of both surfaces, so no
//!   wall gets thinner. A void open along x is extended past its parent's ends so it cuts
//!   through them cleanly.
//!
//! The field is meshed by [`nets`] (surface nets, vertices projected onto the surface) at a
//! grid spacing of a fraction of the smallest radius; the mesh's own divergence-theorem mass
//! properties are the smooth solid's (see [`quantities`]).

pub mod brep;
pub mod joints;
pub mod nets;
pub mod planar;
pub mod quantities;
pub mod sdf;
pub mod slices;

pub use joints::Part;

use crate::geometry::{mass, Mesh};
use crate::model::{PrismValues, Segment};
use crate::physics::MassProperties;

/// Grid cells per smallest radius: the default tessellation.
pub const CELLS_PER_RADIUS: f64 = 4.0;

/// Grid cells per fillet radius: where a fillet meets a rounded edge (a foot's top edges
/// under the body) the surface bends faster than on either, so the fillets need a finer grid
/// (4 cells per radius gave 28.5° between facets there, tests/smooth/small.softbot; 6 gave
/// 20.07° on a random design, tests/smooth.proptest-regressions).
pub const CELLS_PER_FILLET: f64 = 7.0;

/// The largest grid spacing, as a fraction of the requested radius (so a solid whose radii
/// are all capped small is not meshed absurdly finely).
pub const FINEST_FRACTION: f64 = 0.25;

/// One signed box of the rough model, in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub name: String,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// Material (`+`) or a void (`-`).
    pub positive: bool,
    /// For a void: the index of the piece it is cut from.
    pub parent: Option<usize>,
    /// A void that runs the full length of its parent along x.
    pub open_x: bool,
    /// A foot (and a void in one): it carries no axial load.
    pub foot: bool,
}

impl Piece {
    fn size(&self, k: usize) -> f64 {
        self.hi[k] - self.lo[k]
    }
}

/// The pieces of segment `seg` at prism values `values`, shifted by `dx` along x, their
/// parents offset by `first` (the index of this segment's first piece in a body's list).
pub fn pieces_of(seg: &Segment, values: &[PrismValues<f64>], dx: f64, first: usize) -> Vec<Piece> {
    seg.prisms
        .iter()
        .zip(values)
        .map(|(p, v)| Piece {
            name: p.name.clone(),
            lo: [v.xc - 0.5 * v.l + dx, v.yc - 0.5 * v.h, v.zc - 0.5 * v.w],
            hi: [v.xc + 0.5 * v.l + dx, v.yc + 0.5 * v.h, v.zc + 0.5 * v.w],
            positive: v.sign > 0.0,
            parent: p.parent.map(|i| i + first),
            open_x: p.open_x,
            foot: v.foot,
        })
        .collect()
}

/// The load-carrying pieces: every piece but the feet and the voids cut from them.
pub fn carrying(pieces: &[Piece]) -> Vec<Piece> {
    let keep: Vec<bool> = pieces.iter().map(|p| !p.foot && !matches!(p.parent, Some(q) if pieces[q].foot)).collect();
    let mut index = vec![usize::MAX; pieces.len()];
    let mut out = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        if keep[i] {
            index[i] = out.len();
            out.push(p.clone());
        }
    }
    for p in &mut out {
        p.parent = p.parent.map(|q| index[q]);
    }
    out
}

/// Where the sections of the smooth solid of `pieces` change shape along x: every box's
/// faces, and the same moved in by its radius and out by the fillet radius.
pub fn section_breaks(pieces: &[Piece], radii: &[f64], fillet: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = pieces
        .iter()
        .zip(radii)
        .flat_map(|(p, &r)| [p.lo[0], p.hi[0], p.lo[0] + r, p.hi[0] - r, p.lo[0] - fillet, p.hi[0] + fillet])
        .collect();
    let (lo, hi) = pieces
        .iter()
        .filter(|p| p.positive)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.lo[0]), b.max(p.hi[0])));
    xs.retain(|&x| x >= lo && x <= hi);
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * (hi - lo));
    xs
}

/// Section cuts per grid cell of the solid's mesh: the sections are cut on a grid this much
/// finer than the mesh's (a 2-D grid costs little), so their chords are 4× closer.
pub const SECTION_REFINEMENT: f64 = 2.0;

/// `∫ dx / A(x)` over the smooth solid of the load-carrying `pieces` for a requested
/// `radius` (see [`quantities::series_integral`]), the sections cut from its field at a grid
/// spacing of `h` / [`SECTION_REFINEMENT`].
pub fn carrying_series(pieces: &[Piece], radius: f64, h: f64) -> Result<f64, crate::physics::SliceError> {
    let (field, radii) = field(pieces, radius);
    let breaks = section_breaks(pieces, &radii, radius);
    let (lo, hi) = bounds(pieces);
    let hs = h / SECTION_REFINEMENT;
    quantities::series_integral(&breaks, &|xs| {
        xs.iter().map(|&x| slices::section_area(&field, x, [lo[1], lo[2]], [hi[1], hi[2]], hs)).collect()
    })
}

/// The bounding box of the positive pieces.
fn bounds(pieces: &[Piece]) -> ([f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in pieces.iter().filter(|p| p.positive) {
        for k in 0..3 {
            lo[k] = lo[k].min(p.lo[k]);
            hi[k] = hi[k].max(p.hi[k]);
        }
    }
    (lo, hi)
}

/// The thinnest wall between void `v` and its parent: the distance between their faces on
/// every side but the open ends.
pub fn thinnest_wall(pieces: &[Piece], v: usize) -> Option<f64> {
    let void = &pieces[v];
    let parent = &pieces[void.parent?];
    (0..3)
        .filter(|&k| !(k == 0 && void.open_x))
        .flat_map(|k| [void.lo[k] - parent.lo[k], parent.hi[k] - void.hi[k]])
        .min_by(f64::total_cmp)
}

/// The radius each piece gets for a requested `radius` (see the module doc).
pub fn radii(pieces: &[Piece], radius: f64) -> Vec<f64> {
    radii_cut(pieces, radius, &vec![[false; 2]; pieces.len()])
}

/// [`radii`] with the pieces' x ends `cut[i]` lying on a plane the solid is cut by (a
/// segment's end plane): a piece runs on past such an end, which is not rounded, so its
/// length along x caps its radius only through its other, rounded end (and not at all when
/// both are cut).
pub fn radii_cut(pieces: &[Piece], radius: f64, cut: &[[bool; 2]]) -> Vec<f64> {
    let half_smallest = |p: &Piece, cut: [bool; 2]| {
        let rounded_ends = usize::from(!cut[0]) + usize::from(!cut[1]);
        let x = match (p.open_x, rounded_ends) {
            (true, _) | (_, 0) => f64::INFINITY,
            (false, 1) => 2.0 * p.size(0),
            _ => p.size(0),
        };
        0.5 * [x, p.size(1), p.size(2)].into_iter().fold(f64::INFINITY, f64::min)
    };
    let mut r: Vec<f64> = pieces.iter().zip(cut).map(|(p, &c)| radius.min(half_smallest(p, c)).max(0.0)).collect();
    for v in 0..pieces.len() {
        if let (false, Some(parent), Some(wall)) = (pieces[v].positive, pieces[v].parent, thinnest_wall(pieces, v)) {
            r[parent] = r[parent].min(r[v] + wall.max(0.0));
        }
    }
    r
}

/// The smooth solid's field for a requested `radius`, with the radius each piece got.
pub fn field(pieces: &[Piece], radius: f64) -> (sdf::SmoothField, Vec<f64>) {
    field_cut(pieces, radius, &vec![[false; 2]; pieces.len()])
}

/// How far a piece whose x end is cut runs on past it: beyond its own rounding and any
/// fillet of the requested `radius`.
fn run_on(radius: f64, own: f64) -> f64 {
    2.0 * radius + own
}

/// [`field`] with the pieces' x ends `cut[i]` on planes the solid is cut by ([`radii_cut`]):
/// such a piece runs on past that end ([`run_on`]; a void beyond its parent's), and the caller
/// cuts the solid there. The field is not cut here.
pub fn field_cut(pieces: &[Piece], radius: f64, cut: &[[bool; 2]]) -> (sdf::SmoothField, Vec<f64>) {
    let r = radii_cut(pieces, radius, cut);
    let walls: Vec<f64> =
        (0..pieces.len()).filter(|&v| !pieces[v].positive).filter_map(|v| thinnest_wall(pieces, v)).collect();
    // At most half the thinnest wall, and at most any void's own radius (a rim rounder than
    // its hole folds the surface).
    let void_radii = pieces.iter().zip(&r).filter(|(p, _)| !p.positive).map(|(_, &ri)| ri);
    let rim = walls.iter().map(|&w| 0.5 * w).chain(void_radii).fold(radius, f64::min).max(0.0);
    // Every box as the field has it: run on past its cut ends.
    let boxes: Vec<sdf::RoundedBox> = pieces
        .iter()
        .zip(&r)
        .zip(cut)
        .map(|((p, &ri), c)| {
            let mut b = sdf::RoundedBox { lo: p.lo, hi: p.hi, radius: ri };
            if c[0] {
                b.lo[0] -= run_on(radius, ri);
            }
            if c[1] {
                b.hi[0] += run_on(radius, ri);
            }
            b
        })
        .collect();
    let mut positive = Vec::new();
    let mut kept = Vec::new();
    let mut voids = Vec::new();
    for (i, (p, mut b)) in pieces.iter().zip(boxes.iter().copied()).enumerate() {
        if p.positive {
            positive.push(b);
            kept.push(i);
        } else {
            let parent = p.parent.map_or(b, |i| boxes[i]);
            // Past the parent's ends by more than any rounding, so the ends are cut through;
            // but not where the void's opening is covered by another box resting on that end
            // (a ring on a tube's end, specs/simple_pyramidal.softbot): the void ends there,
            // rounded, against that box's face, instead of boring into it with a sharp step.
            let beyond = 2.0 * radius + b.radius;
            // (The box's own voids at that face must be narrower than this one: then they run
            // on into it; a wider one takes this one in.)
            let covered = |hi: bool| {
                let face = if hi { pieces[p.parent.unwrap_or(i)].hi[0] } else { pieces[p.parent.unwrap_or(i)].lo[0] };
                let tol = 1e-9 * (p.size(1) + p.size(2));
                let at_face = |q: &Piece| ((if hi { q.lo[0] } else { q.hi[0] }) - face).abs() <= tol;
                let holds = |q: &Piece, v: &Piece| (1..3).all(|k| q.lo[k] <= v.lo[k] + tol && v.hi[k] <= q.hi[k] + tol);
                pieces.iter().enumerate().any(|(j, q)| {
                    q.positive
                        && Some(j) != p.parent
                        && at_face(q)
                        && holds(q, p)
                        && pieces
                            .iter()
                            .filter(|v| v.parent == Some(j) && (v.open_x || at_face(v)))
                            .all(|v| holds(p, v))
                })
            };
            if (p.open_x && !covered(false)) || cut[i][0] {
                b.lo[0] = b.lo[0].min(parent.lo[0]) - beyond;
            }
            if (p.open_x && !covered(true)) || cut[i][1] {
                b.hi[0] = b.hi[0].max(parent.hi[0]) + beyond;
            }
            voids.push(b);
        }
    }
    let mut fillets = fillets(&positive, radius);
    let extended = buried(&positive, &voids);
    for (((k, (b, e)), p), &i) in fillets.iter_mut().zip(&extended).zip(&positive).zip(&kept) {
        if *e > 0.0 {
            // A box resting on another: the fillet's rolling ball must touch its flat sides,
            // between the face it rests on and its own rounded end (a hitch 1.05 mm long with
            // 0.53 mm rounding has 0.53 mm of them; a larger fillet blends it into a mound),
            // short of that end by the same margin as between two boxes (0.9 of it: a ball
            // touching right where the rounding starts is a case OpenCASCADE fails on). Where
            // that end is cut (a segment's end plane), all its length is flat, and the fillet
            // takes at most [`FILLET_GAP`] of it, leaving room for the fillet onto a
            // neighbouring segment of a larger section (a body's step, [`joints`]).
            let cap = (0..3)
                .filter(|&j| (b.hi[j] - b.lo[j]) > (p.hi[j] - p.lo[j]))
                .map(|j| {
                    let size = pieces[i].size(j);
                    let far_cut = j == 0 && ((b.lo[0] < p.lo[0] && cut[i][1]) || (b.hi[0] > p.hi[0] && cut[i][0]));
                    if far_cut {
                        FILLET_GAP * size
                    } else {
                        FILLET_GAP * 2.0 * (size - p.radius).max(0.0)
                    }
                })
                .fold(f64::INFINITY, f64::min);
            *k = k.min(cap);
        }
    }
    let positive = extended.into_iter().map(|(b, _)| b).collect();
    (sdf::SmoothField { positive, voids, fillet: radius, fillets, rim, ..Default::default() }, r)
}

/// What a smooth solid is built from: its pieces and the requested radius (the field and the
/// radii follow, [`field`]). The CAD scripts and the FEA rebuild the same solid from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    pub pieces: Vec<Piece>,
    /// The requested radius, m (the smallest of the parts').
    pub radius: f64,
    /// The segments it is made of, each with its end planes ([`joints`]); empty: the pieces
    /// are one solid, rounded everywhere.
    pub parts: Vec<Part>,
}

impl Recipe {
    /// The solid meshed at the default spacing.
    pub fn mesh(&self) -> SmoothSolid {
        self.solid(None)
    }
}

/// The positive boxes extended where they rest on another: each box through every face that
/// lies on a face of another positive box whose footprint holds its own (a foot on the body's
/// underside, a hitch on an end wall, two hitches end to end), by its radius, or less where a
/// void lies closer beyond that face. Its rounded edges there are then buried in the other
/// box, and the two meet at a perpendicular concave edge, which the circular fillet union
/// rounds with a quarter circle, the same surface as a B-rep kernel's rolling-ball fillet (a
/// rounded edge resting on a plane is tangent to it: no B-rep kernel can fillet that edge, and
/// the field's blend of it is no circle). Returns the boxes and how far each was extended (m).
pub fn buried(boxes: &[sdf::RoundedBox], voids: &[sdf::RoundedBox]) -> Vec<(sdf::RoundedBox, f64)> {
    let scale = boxes.iter().flat_map(|b| (0..3).map(move |k| b.hi[k] - b.lo[k])).fold(0.0, f64::max);
    let tol = 1e-9 * scale.max(f64::MIN_POSITIVE);
    let holds = |q: &sdf::RoundedBox, p: &sdf::RoundedBox, k: usize| {
        (0..3).filter(|&j| j != k).all(|j| q.lo[j] <= p.lo[j] + tol && p.hi[j] <= q.hi[j] + tol)
    };
    let overlaps = |a: &sdf::RoundedBox, b: &sdf::RoundedBox, k: usize| {
        (0..3).filter(|&j| j != k).all(|j| a.lo[j] < b.hi[j] - tol && b.lo[j] < a.hi[j] - tol)
    };
    boxes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut out = *p;
            let mut most: f64 = 0.0;
            for k in 0..3 {
                for up in [false, true] {
                    let face = if up { p.hi[k] } else { p.lo[k] };
                    let touching = boxes.iter().enumerate().any(|(j, q)| {
                        let other = if up { q.lo[k] } else { q.hi[k] };
                        j != i && (other - face).abs() <= tol && holds(q, p, k)
                    });
                    if !touching || p.radius <= 0.0 {
                        continue;
                    }
                    let mut e = p.radius;
                    for v in voids.iter().filter(|v| overlaps(v, p, k)) {
                        let gap = if up { v.lo[k] - face } else { face - v.hi[k] };
                        if gap >= -tol {
                            e = e.min(gap.max(0.0));
                        }
                    }
                    if up {
                        out.hi[k] += e;
                    } else {
                        out.lo[k] -= e;
                    }
                    most = most.max(e);
                }
            }
            (out, most)
        })
        .collect()
}

/// The fraction of the gap to the nearest positive box it does not touch that caps a box's
/// fillet radius: below half the gap, the fillets of two boxes side by side (two feet under a
/// body) stay apart, each a circle, where a larger radius would blend them into one surface
/// that no rolling-ball fillet makes.
pub const FILLET_GAP: f64 = 0.45;

/// The fillet radius of each positive box (the fillet where it joins the boxes before it): the
/// requested `radius`, capped at [`FILLET_GAP`] of the gap to the nearest box it does not touch.
pub fn fillets(boxes: &[sdf::RoundedBox], radius: f64) -> Vec<f64> {
    let scale = boxes.iter().flat_map(|b| (0..3).map(move |k| b.hi[k] - b.lo[k])).fold(0.0, f64::max);
    let tol = 1e-9 * scale.max(f64::MIN_POSITIVE);
    boxes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            boxes
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| {
                    (0..3).map(|k| (q.lo[k] - p.hi[k]).max(p.lo[k] - q.hi[k]).max(0.0).powi(2)).sum::<f64>().sqrt()
                })
                .filter(|&gap| gap > tol)
                .fold(radius, |r, gap| r.min(FILLET_GAP * gap))
        })
        .collect()
}

/// A meshed smooth solid.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothSolid {
    pub mesh: Mesh,
    /// The radius each piece got, m (in the order of the pieces).
    pub radii: Vec<f64>,
    /// The fillet radius each piece got, m (0 for a void; see [`fillets`]).
    pub fillets: Vec<f64>,
    /// The requested radius (and the concave fillets' radius), m.
    pub radius: f64,
    /// The rims' radius, m.
    pub rim: f64,
    /// The grid spacing, m.
    pub spacing: f64,
    /// The mesh's mass properties at density 1.
    pub measured: MassProperties<f64>,
    /// Whether the flat parts of the mesh are decimated (the mesh a user gets).
    pub decimated: bool,
    /// The planes x = c of its hard edges (its end faces, [`Recipe::planes`]), m.
    pub planes: Vec<f64>,
}

/// The grid spacing for pieces with radii `radii` of a requested `radius`, the smallest
/// fillet `fillet`.
pub fn spacing(radii: &[f64], rim: f64, radius: f64, fillet: f64) -> f64 {
    let smallest = radii.iter().copied().chain([rim]).filter(|&r| r > 0.0).fold(radius, f64::min);
    (smallest / CELLS_PER_RADIUS).min(fillet / CELLS_PER_FILLET).max(FINEST_FRACTION * radius / CELLS_PER_RADIUS)
}

/// Round `pieces` with `radius` and mesh the result (grid spacing `h`, or [`spacing`]'s): one
/// solid rounded everywhere (a [`Recipe`] without parts).
pub fn smooth(pieces: &[Piece], radius: f64, h: Option<f64>) -> SmoothSolid {
    Recipe { pieces: pieces.to_vec(), radius, parts: Vec::new() }.solid(h)
}

impl SmoothSolid {
    /// The solid with its flat parts decimated ([`planar::decimate`]): the same surface, so the
    /// same mass properties up to rounding (measured again on the decimated mesh).
    pub fn decimated(self) -> SmoothSolid {
        if self.decimated {
            return self;
        }
        let mesh = planar::decimate(&self.mesh);
        let measured = mass::mass_properties(&mesh);
        SmoothSolid { mesh, measured, decimated: true, ..self }
    }
}

/// The largest angle a smooth mesh may have between neighbouring facets, degrees.
pub const MAX_FACET_ANGLE: f64 = 20.0;

/// The largest angle between the normals of two triangles sharing an edge, in degrees.
pub fn max_facet_angle(mesh: &Mesh) -> f64 {
    worst_facets(mesh).0
}

/// The largest angle between the normals of two triangles sharing an edge, in degrees, and
/// the midpoint of that edge.
pub fn worst_facets(mesh: &Mesh) -> (f64, [f64; 3]) {
    worst_facets_off(mesh, &[])
}

/// [`worst_facets`] but for the edges lying in one of the planes x = `planes[i]` (a smooth
/// solid's hard edges where a segment's end face is cut flat, [`Recipe::planes`]).
pub fn worst_facets_off(mesh: &Mesh, planes: &[f64]) -> (f64, [f64; 3]) {
    let scale = mesh.bounds().map_or(1.0, |(lo, hi)| (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max));
    let in_plane = |x: f64| planes.iter().any(|&c| (x - c).abs() <= 1e-9 * scale);
    let mut edges: Vec<(u32, u32, usize)> = Vec::with_capacity(3 * mesh.triangles.len());
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            edges.push((a.min(b), a.max(b), t));
        }
    }
    edges.sort_unstable();
    let mut worst: (f64, [f64; 3]) = (0.0, [0.0; 3]);
    for pair in edges.windows(2) {
        let (a, b) = (mesh.vertices[pair[0].0 as usize], mesh.vertices[pair[0].1 as usize]);
        if (pair[0].0, pair[0].1) == (pair[1].0, pair[1].1) && !(in_plane(a[0]) && in_plane(b[0])) {
            let (n, m) = (mesh.normal(pair[0].2), mesh.normal(pair[1].2));
            let cos = (n[0] * m[0] + n[1] * m[1] + n[2] * m[2]).clamp(-1.0, 1.0);
            let angle = cos.acos().to_degrees();
            if angle > worst.0 {
                worst = (angle, [0, 1, 2].map(|k| 0.5 * (a[k] + b[k])));
            }
        }
    }
    worst
}

/// The pieces whose boxes come within `reach` of point `p`, nearest first.
pub fn pieces_near(pieces: &[Piece], p: [f64; 3], reach: f64) -> Vec<usize> {
    let mut near: Vec<(f64, usize)> = pieces
        .iter()
        .enumerate()
        .map(|(i, q)| (sdf::RoundedBox { lo: q.lo, hi: q.hi, radius: 0.0 }.gap(p, p), i))
        .filter(|&(d, _)| d <= reach)
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    near.into_iter().map(|(_, i)| i).collect()
}

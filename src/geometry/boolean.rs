//! Boolean construction: axis-aligned boxes → a watertight mesh, exactly, by the cell
//! decomposition of [`super::cells`].
//!
//! A part is the union of its positive boxes minus the union of its voids; a solid is the
//! union of its parts (one part for a segment, one per copy for a body). The distinct face
//! coordinates cut space into cells, each wholly material or empty, and the solid's surface
//! is made of the cell faces between a material cell and an empty one, facing the empty one.
//! On each face plane those faces are merged greedily into rectangles; every rectangle is
//! triangulated with all the mesh's vertices that lie on its outline (a fan about its centre
//! when a neighbour's corner sits on one of its sides), so the triangles meet edge to edge with
//! no T-junction. Every vertex but the fan centres lies on the face coordinates, so volume and
//! area are exact up to rounding, whatever overlaps, touches or is cut flush.
//!
//! (A general mesh-boolean kernel was the first choice; see docs/geometry.md for why it is
//! not used.)
//!
//! Before building, the caller snaps the box faces with [`snap`]: along each axis,
//! coordinates closer than [`SNAP`] times the largest coordinate become one, so faces that
//! should touch (a foot's top at `yc + h/2` and the body's bottom at `yc − h/2`, computed with
//! different roundings, or two walls the solver left 1e-13 m apart) touch exactly instead of
//! leaving a sliver gap or overlap that no f32 output could represent.

use std::collections::HashMap;

use super::cells::{self, Grid};
use super::mesh::Mesh;
use crate::model::PrismValues;
use crate::shape::Shape;

/// Relative distance (of the largest |coordinate|) under which two face coordinates on one
/// axis are the same coordinate: 2^-20, eight f32 ulps, so faces that stay apart also stay
/// apart in the f32 STL and glTF files (no degenerate facet), and far below any wall (4e-8 m
/// on a 40 mm segment). The closed forms the mesh is held to are those of the snapped boxes.
pub const SNAP: f64 = 1.0 / (1u64 << 20) as f64;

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

/// Snap every face coordinate of `boxes` in place (see the module doc). A box thinner than
/// the tolerance collapses to zero thickness and adds nothing.
pub fn snap(boxes: &mut [Aabb]) {
    let largest = boxes.iter().flat_map(|b| b.lo.iter().chain(&b.hi)).fold(0.0f64, |m, c| m.max(c.abs()));
    let tol = SNAP * largest;
    for k in 0..3 {
        let reps = runs(boxes.iter().flat_map(|b| [b.lo[k], b.hi[k]]).collect(), tol);
        for b in boxes.iter_mut() {
            b.lo[k] = represented(&reps, b.lo[k]);
            b.hi[k] = represented(&reps, b.hi[k]);
        }
    }
}

/// Each of `coords` (sorted, deduplicated) with its representative: the first of its run of
/// neighbours closer than `tol`.
fn runs(mut coords: Vec<f64>, tol: f64) -> Vec<(f64, f64)> {
    coords.sort_by(f64::total_cmp);
    coords.dedup();
    let mut reps: Vec<(f64, f64)> = Vec::with_capacity(coords.len());
    for c in coords {
        let rep = match reps.last() {
            Some(&(previous, rep)) if c - previous <= tol => rep,
            _ => c,
        };
        reps.push((c, rep));
    }
    reps
}

/// `v`'s representative in `reps` (from [`runs`]), or `v` itself.
fn represented(reps: &[(f64, f64)], v: f64) -> f64 {
    match reps.binary_search_by(|(c, _)| c.total_cmp(&v)) {
        Ok(i) => reps[i].1,
        Err(_) => v,
    }
}

/// Snap the faces of `moving` onto those of `fixed` (already snapped, left as they are): on
/// each axis, a coordinate of a moving box within [`SNAP`] of the largest |coordinate| of a
/// fixed face coordinate becomes that coordinate; the others are snapped among themselves as
/// [`snap`] does. A coordinate's image depends only on its value, so moving boxes computed
/// from the same numbers stay equal. The mold stage uses it for the boxes it derives from the
/// part's (cores, prints, sprues, vents, the block halves), which would otherwise leave sliver
/// cells a rounding wide where they should meet a face or each other.
pub fn snap_onto(fixed: &[Aabb], moving: &mut [&mut Aabb]) {
    let largest = fixed
        .iter()
        .chain(moving.iter().map(|b| &**b))
        .flat_map(|b| b.lo.iter().chain(&b.hi))
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let tol = SNAP * largest;
    for k in 0..3 {
        let anchors = runs(fixed.iter().flat_map(|b| [b.lo[k], b.hi[k]]).collect(), 0.0);
        // The fixed coordinate nearest `v`, if within the tolerance.
        let nearest = |v: f64| {
            let i = anchors.partition_point(|&(a, _)| a < v);
            [i.wrapping_sub(1), i]
                .into_iter()
                .filter_map(|j| anchors.get(j).map(|&(a, _)| a))
                .filter(|a| (a - v).abs() <= tol)
                .min_by(|a, b| (a - v).abs().total_cmp(&(b - v).abs()))
        };
        let free: Vec<f64> = moving.iter().flat_map(|b| [b.lo[k], b.hi[k]]).filter(|&v| nearest(v).is_none()).collect();
        let reps = runs(free, tol);
        for b in moving.iter_mut() {
            for v in [&mut b.lo[k], &mut b.hi[k]] {
                *v = nearest(*v).unwrap_or_else(|| represented(&reps, *v));
            }
        }
    }
}

/// The solid of `parts` (snapped by the caller): the union over the parts of (union of
/// positives − union of voids). Boxes without volume are ignored; no material at all gives
/// an empty mesh. Where the solid touches itself only along an edge or at a corner the mesh
/// is not 2-manifold there; the mesh check reports it.
pub fn solid(parts: &[Part]) -> Mesh {
    solid_split(parts, &[])
}

/// [`solid`], with no triangle crossing the planes x = each of `joints` (within [`SNAP`]), so
/// a body's triangles can be told apart by copy.
pub fn solid_split(parts: &[Part], joints: &[f64]) -> Mesh {
    let g = cells::grid(parts);
    let largest = g.axes.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let breaks: Vec<bool> = g.axes[0].iter().map(|x| joints.iter().any(|j| (x - j).abs() <= SNAP * largest)).collect();
    mesh_of(&g, &breaks)
}

/// The union of `boxes` alone (snapped by the caller), e.g. every void of a segment.
pub fn union(boxes: &[Aabb]) -> Mesh {
    solid(&[Part { positive: boxes.to_vec(), voids: Vec::new() }])
}

/// A face rectangle on a grid plane: cells `[u0, u1) × [v0, v1)` of plane `plane` normal to
/// `axis`, facing +axis when `up`.
struct Rect {
    axis: usize,
    plane: usize,
    up: bool,
    u: [usize; 2],
    v: [usize; 2],
}

/// The two in-plane axes of a plane normal to `axis`, in right-handed order.
fn in_plane(axis: usize) -> (usize, usize) {
    ((axis + 1) % 3, (axis + 2) % 3)
}

/// The surface of `g`; no rectangle crosses an x grid line `i` with `x_breaks[i]`.
fn mesh_of(g: &Grid, x_breaks: &[bool]) -> Mesh {
    let n = g.n;
    if n.contains(&0) {
        return Mesh::default();
    }
    // 1. The boundary faces of each plane, merged greedily into rectangles.
    let mut rects = Vec::new();
    for axis in 0..3 {
        let (ua, va) = in_plane(axis);
        for plane in 0..=n[axis] {
            for up in [true, false] {
                // Face (i, j) of this plane: material on the inner side, empty on the outer.
                let face = |i: usize, j: usize| {
                    let mut below = [0isize; 3];
                    below[axis] = plane as isize - 1;
                    below[ua] = i as isize;
                    below[va] = j as isize;
                    let mut above = below;
                    above[axis] = plane as isize;
                    if up {
                        g.at(below) && !g.at(above)
                    } else {
                        g.at(above) && !g.at(below)
                    }
                };
                let (nu, nv) = (n[ua], n[va]);
                // Whether a rectangle may grow from cell c to cell c + 1 along in-plane axis a.
                let grows = |a: usize, c: usize| a != 0 || !x_breaks.get(c + 1).copied().unwrap_or(false);
                let mut done = vec![false; nu * nv];
                for i in 0..nu {
                    for j in 0..nv {
                        if done[i * nv + j] || !face(i, j) {
                            continue;
                        }
                        let mut j1 = j + 1;
                        while j1 < nv && grows(va, j1 - 1) && !done[i * nv + j1] && face(i, j1) {
                            j1 += 1;
                        }
                        let mut i1 = i + 1;
                        while i1 < nu && grows(ua, i1 - 1) && (j..j1).all(|jj| !done[i1 * nv + jj] && face(i1, jj)) {
                            i1 += 1;
                        }
                        for ii in i..i1 {
                            for jj in j..j1 {
                                done[ii * nv + jj] = true;
                            }
                        }
                        rects.push(Rect { axis, plane, up, u: [i, i1], v: [j, j1] });
                    }
                }
            }
        }
    }

    // 2. The vertices: every rectangle corner, as grid indices; and for each grid line, the
    //    vertices on it, so a rectangle's sides pick up its neighbours' corners.
    let corner = |r: &Rect, a: usize, b: usize| {
        let (ua, va) = in_plane(r.axis);
        let mut p = [0usize; 3];
        p[r.axis] = r.plane;
        p[ua] = r.u[a];
        p[va] = r.v[b];
        p
    };
    let mut index: HashMap<[usize; 3], u32> = HashMap::new();
    let mut mesh = Mesh::default();
    let mut vertex = |mesh: &mut Mesh, p: [usize; 3]| -> u32 {
        *index.entry(p).or_insert_with(|| {
            mesh.vertices.push([g.axes[0][p[0]], g.axes[1][p[1]], g.axes[2][p[2]]]);
            (mesh.vertices.len() - 1) as u32
        })
    };
    // lines[(along, p with p[along] = 0)] = the positions along `along` of its vertices
    let mut lines: HashMap<(usize, [usize; 3]), Vec<usize>> = HashMap::new();
    for r in &rects {
        for (a, b) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
            let p = corner(r, a, b);
            vertex(&mut mesh, p);
            for along in 0..3 {
                if along == r.axis {
                    continue;
                }
                let mut key = p;
                key[along] = 0;
                lines.entry((along, key)).or_default().push(p[along]);
            }
        }
    }
    for positions in lines.values_mut() {
        positions.sort_unstable();
        positions.dedup();
    }

    // 3. Each rectangle's outline, counter-clockwise seen from outside, with every vertex on
    //    it; two triangles for a plain rectangle, a fan about its centre otherwise.
    for r in &rects {
        let (ua, va) = in_plane(r.axis);
        let ring = [corner(r, 0, 0), corner(r, 1, 0), corner(r, 1, 1), corner(r, 0, 1)];
        let mut outline: Vec<[usize; 3]> = Vec::new();
        for s in 0..4 {
            let (from, to) = (ring[s], ring[(s + 1) % 4]);
            let along = if from[ua] != to[ua] { ua } else { va };
            let mut key = from;
            key[along] = 0;
            outline.push(from);
            let (lo, hi) = (from[along].min(to[along]), from[along].max(to[along]));
            let mut between: Vec<usize> = lines[&(along, key)].iter().copied().filter(|&x| x > lo && x < hi).collect();
            if from[along] > to[along] {
                between.reverse();
            }
            outline.extend(between.into_iter().map(|x| {
                let mut p = from;
                p[along] = x;
                p
            }));
        }
        // (u, v) then the normal is right-handed: counter-clockwise seen from +axis.
        if !r.up {
            outline.reverse();
        }
        let ids: Vec<u32> = outline.iter().map(|&p| vertex(&mut mesh, p)).collect();
        if ids.len() == 4 {
            mesh.triangles.push([ids[0], ids[1], ids[2]]);
            mesh.triangles.push([ids[0], ids[2], ids[3]]);
        } else {
            let mid = |k: usize, span: [usize; 2]| 0.5 * (g.axes[k][span[0]] + g.axes[k][span[1]]);
            let mut c = [0.0; 3];
            c[r.axis] = g.axes[r.axis][r.plane];
            c[ua] = mid(ua, r.u);
            c[va] = mid(va, r.v);
            mesh.vertices.push(c);
            let centre = (mesh.vertices.len() - 1) as u32;
            for k in 0..ids.len() {
                mesh.triangles.push([centre, ids[k], ids[(k + 1) % ids.len()]]);
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::check;

    fn mm(lo: [f64; 3], hi: [f64; 3]) -> Aabb {
        Aabb { lo: lo.map(|c| c * 1e-3), hi: hi.map(|c| c * 1e-3) }
    }

    #[test]
    fn one_box_is_twelve_triangles() {
        let m = union(&[mm([0.0; 3], [1.0, 2.0, 3.0])]);
        assert_eq!((m.vertices.len(), m.triangles.len()), (8, 12));
        assert_eq!(check::check(&m).map(|t| t.shells), Ok(1));
        assert!((m.area() - 22e-6).abs() < 1e-18);
    }

    #[test]
    fn touching_boxes_merge_into_one_shell_without_t_junctions() {
        // A small box on top of a large one: the large top face is split around it.
        let m = union(&[mm([0.0; 3], [4.0, 1.0, 4.0]), mm([1.0, 1.0, 1.0], [2.0, 2.0, 3.0])]);
        let t = check::check(&m).unwrap();
        assert_eq!((t.shells, t.euler_characteristic), (1, 2));
        assert!((m.area() - (2.0 * 16.0 + 16.0 + 2.0 * 2.0 + 2.0 * 1.0) * 1e-6).abs() < 1e-15);
    }

    #[test]
    fn a_flush_cut_leaves_no_skin() {
        // A tube: a void running the box's full length, cut through both ends.
        let parts =
            [Part { positive: vec![mm([0.0; 3], [5.0, 3.0, 3.0])], voids: vec![mm([0.0, 1.0, 1.0], [5.0, 2.0, 2.0])] }];
        let m = solid(&parts);
        let t = check::check(&m).unwrap();
        assert_eq!((t.shells, t.euler_characteristic), (1, 0), "a torus");
    }

    #[test]
    fn snapping_joins_faces_a_rounding_apart() {
        let mut boxes = [mm([0.0; 3], [1.0, 1.0, 1.0]), mm([0.0, 1.0 + 1e-15, 0.0], [1.0, 2.0, 1.0])];
        snap(&mut boxes);
        assert_eq!(boxes[0].hi[1], boxes[1].lo[1]);
        assert_eq!(check::check(&union(&boxes)).map(|t| t.shells), Ok(1));
    }

    #[test]
    fn snapping_onto_fixed_faces_moves_only_the_moving_boxes() {
        let fixed = [mm([0.0; 3], [1.0, 1.0, 1.0])];
        // A box a rounding off the fixed box's top, and two a rounding off each other.
        let mut a = mm([0.2, 1.0 + 1e-9, 0.2], [0.4, 2.0, 0.4]);
        let mut b = mm([0.5, 1.5, 0.2], [0.7, 2.0, 0.4 + 1e-9]);
        let mut c = mm([0.5, 1.5 + 1e-9, 0.4], [0.7, 2.0, 0.6]);
        snap_onto(&fixed, &mut [&mut a, &mut b, &mut c]);
        assert_eq!(a.lo[1], fixed[0].hi[1]);
        assert_eq!((b.hi[2], b.lo[1]), (c.lo[2], c.lo[1]));
        assert_eq!(fixed[0], mm([0.0; 3], [1.0, 1.0, 1.0]));
    }

    #[test]
    fn boxes_meeting_only_along_an_edge_are_not_manifold() {
        let m = union(&[mm([0.0; 3], [1.0, 1.0, 1.0]), mm([0.0, 1.0, 1.0], [1.0, 2.0, 2.0])]);
        assert!(matches!(check::check(&m), Err(check::Defect::NonManifoldEdge { .. })));
    }
}

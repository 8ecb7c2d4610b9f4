//! Boolean construction: axis-aligned boxes → a watertight mesh, with manifold-rust (a pure
//! Rust port of the Manifold library) doing every union and difference.
//!
//! A part is the union of its positive boxes minus the union of its voids; a solid is the
//! union of its parts (one part for a segment, one per copy for a body). Before any boolean
//! the caller snaps the box faces with [`snap`]: along each axis, coordinates closer than
//! [`SNAP`] times the largest coordinate become one, so faces that should touch (a foot's top
//! at `yc + h/2` and the body's bottom at `yc − h/2`, computed with different roundings, or
//! two walls the solver left 1e-13 m apart) touch exactly, and the kernel merges them instead
//! of leaving a sliver gap or overlap that no f32 output could represent. Boxes are handed to
//! the kernel as exact eight-vertex meshes, so every output vertex lies on snapped
//! coordinates.

use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error as KernelError, MeshGL64, OpType};

use super::mesh::Mesh;
use crate::model::PrismValues;

/// Relative distance (of the largest |coordinate|) under which two face coordinates on one
/// axis are the same coordinate: 2^-20, eight f32 ulps, so faces that stay apart also stay
/// apart in the f32 STL and glTF files (no degenerate facet), and far below any wall (4e-8 m
/// on a 40 mm segment). The closed forms the mesh is held to are those of the snapped boxes.
pub const SNAP: f64 = 1.0 / (1u64 << 20) as f64;

/// An axis-aligned box, `lo < hi` on each axis, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Aabb {
    /// The box of a prism: l along x, h along y, w along z, centred on (xc, yc, zc).
    pub fn of_prism(p: &PrismValues<f64>) -> Aabb {
        Aabb {
            lo: [p.xc - 0.5 * p.l, p.yc - 0.5 * p.h, p.zc - 0.5 * p.w],
            hi: [p.xc + 0.5 * p.l, p.yc + 0.5 * p.h, p.zc + 0.5 * p.w],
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
}

/// The boxes of one part: material, and voids cut from it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Part {
    pub positive: Vec<Aabb>,
    pub voids: Vec<Aabb>,
}

/// Why the kernel produced no mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelFailure(pub String);

impl std::fmt::Display for KernelFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the geometry kernel failed: {}", self.0)
    }
}

/// Snap every face coordinate of `boxes` in place (see the module doc). A box thinner than
/// the tolerance collapses to zero thickness; [`solid`] ignores it.
pub fn snap(boxes: &mut [Aabb]) {
    let largest = boxes.iter().flat_map(|b| b.lo.iter().chain(&b.hi)).fold(0.0f64, |m, c| m.max(c.abs()));
    let tol = SNAP * largest;
    for k in 0..3 {
        let mut coords: Vec<f64> = boxes.iter().flat_map(|b| [b.lo[k], b.hi[k]]).collect();
        coords.sort_by(f64::total_cmp);
        coords.dedup();
        // Each coordinate's representative: the first of its run of close neighbours.
        let mut reps: Vec<(f64, f64)> = Vec::with_capacity(coords.len());
        for c in coords {
            let rep = match reps.last() {
                Some(&(previous, rep)) if c - previous <= tol => rep,
                _ => c,
            };
            reps.push((c, rep));
        }
        let snapped = |v: f64| match reps.binary_search_by(|(c, _)| c.total_cmp(&v)) {
            Ok(i) => reps[i].1,
            Err(_) => v,
        };
        for b in boxes.iter_mut() {
            b.lo[k] = snapped(b.lo[k]);
            b.hi[k] = snapped(b.hi[k]);
        }
    }
}

/// The solid of `parts` (snapped by the caller): the union over the parts of (union of
/// positives − union of voids). Boxes without volume are ignored; no positive box at all
/// gives an empty mesh.
pub fn solid(parts: &[Part]) -> Result<Mesh, KernelFailure> {
    let mut pieces = Vec::new();
    for part in parts {
        let positive: Vec<Aabb> = part.positive.iter().copied().filter(Aabb::is_solid).collect();
        let voids: Vec<Aabb> = part.voids.iter().copied().filter(Aabb::is_solid).collect();
        if positive.is_empty() {
            continue;
        }
        let material = union_of(&positive)?;
        pieces.push(if voids.is_empty() { material } else { checked(material.difference(&union_of(&voids)?))? });
    }
    if pieces.is_empty() {
        return Ok(Mesh::default());
    }
    let all = checked(Manifold::batch_boolean(&pieces, OpType::Add))?;
    Ok(to_mesh(&all))
}

/// The union of `boxes` alone (snapped by the caller), e.g. every void of a segment.
pub fn union(boxes: &[Aabb]) -> Result<Mesh, KernelFailure> {
    solid(&[Part { positive: boxes.to_vec(), voids: Vec::new() }])
}

fn union_of(boxes: &[Aabb]) -> Result<Manifold, KernelFailure> {
    let cubes = boxes.iter().map(cube).collect::<Result<Vec<_>, _>>()?;
    checked(Manifold::batch_boolean(&cubes, OpType::Add))
}

fn checked(m: Manifold) -> Result<Manifold, KernelFailure> {
    match m.status() {
        KernelError::NoError => Ok(m),
        e => Err(KernelFailure(format!("{e:?}"))),
    }
}

/// An exact box: eight vertices at its corners, two outward triangles per face.
fn cube(b: &Aabb) -> Result<Manifold, KernelFailure> {
    let mut vert_properties = Vec::with_capacity(24);
    for i in 0..8 {
        for k in 0..3 {
            vert_properties.push(if (i >> k) & 1 == 0 { b.lo[k] } else { b.hi[k] });
        }
    }
    // Corner i has bit k set when it is at hi on axis k.
    const QUADS: [[u64; 4]; 6] = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let tri_verts = QUADS.iter().flat_map(|q| [q[0], q[1], q[2], q[0], q[2], q[3]]).collect();
    let mesh = MeshGL64 { num_prop: 3, vert_properties, tri_verts, ..Default::default() };
    checked(Manifold::from_mesh_gl64(&mesh))
}

fn to_mesh(m: &Manifold) -> Mesh {
    let gl = m.get_mesh_gl64(-1);
    let stride = gl.num_prop as usize;
    let vertices = gl.vert_properties.chunks_exact(stride).map(|v| [v[0], v[1], v[2]]).collect();
    let triangles = gl.tri_verts.chunks_exact(3).map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect();
    Mesh { vertices, triangles }
}

//! Boolean construction: axis-aligned boxes → a watertight mesh, with manifold-rust (a pure
//! Rust port of the Manifold library) doing every union and difference.
//!
//! A part is the union of its positive boxes minus the union of its voids; a solid is the
//! union of its parts (one part for a segment, one per copy for a body). Before any boolean
//! the box faces are snapped: along each axis, coordinates closer than [`SNAP`] times the
//! solid's extent become one, so faces that should touch (a foot's top at `yc + h/2` and the
//! body's bottom at `yc − h/2`, computed with different roundings) touch exactly, and the
//! kernel merges them instead of leaving a sliver gap or overlap of a few ulps. Boxes are
//! handed to the kernel as exact eight-vertex meshes, so every output vertex lies on snapped
//! coordinates.

use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error as KernelError, MeshGL64, OpType};

use super::mesh::Mesh;
use crate::model::PrismValues;

/// Relative distance (of the solid's largest extent) under which two face coordinates on
/// one axis are the same coordinate: far above rounding (about 1e-16), far below any wall
/// (4e-14 m on a 40 mm segment). Snapping moves a face by at most this, so the volume moves
/// by well under the 1e-9 the mesh check allows.
pub const SNAP: f64 = 1e-12;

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

/// Snap every face coordinate of `parts` in place (see the module doc). Boxes thinner than
/// the tolerance collapse and are dropped.
pub fn snap(parts: &mut [Part]) {
    let boxes = || parts.iter().flat_map(|p| p.positive.iter().chain(&p.voids));
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for b in boxes() {
        for k in 0..3 {
            lo[k] = lo[k].min(b.lo[k]);
            hi[k] = hi[k].max(b.hi[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let tol = SNAP * extent;
    let mut reps: [Vec<(f64, f64)>; 3] = Default::default();
    for (k, rep) in reps.iter_mut().enumerate() {
        let mut coords: Vec<f64> = boxes().flat_map(|b| [b.lo[k], b.hi[k]]).collect();
        coords.sort_by(f64::total_cmp);
        coords.dedup();
        let mut current = f64::NAN;
        let mut previous = f64::NAN;
        for c in coords {
            if previous.is_nan() || c - previous > tol {
                current = c;
            }
            previous = c;
            rep.push((c, current));
        }
    }
    let snap_one = |k: usize, v: f64| -> f64 {
        let r = &reps[k];
        match r.binary_search_by(|(c, _)| c.total_cmp(&v)) {
            Ok(i) => r[i].1,
            Err(_) => v,
        }
    };
    for part in parts.iter_mut() {
        for b in part.positive.iter_mut().chain(part.voids.iter_mut()) {
            for k in 0..3 {
                b.lo[k] = snap_one(k, b.lo[k]);
                b.hi[k] = snap_one(k, b.hi[k]);
            }
        }
        part.positive.retain(Aabb::is_solid);
        part.voids.retain(Aabb::is_solid);
    }
}

/// The solid of `parts`: the union over the parts of (union of positives − union of voids).
/// Snaps first. An empty result (no positive box) is an empty mesh.
pub fn solid(parts: &[Part]) -> Result<Mesh, KernelFailure> {
    let mut parts = parts.to_vec();
    snap(&mut parts);
    let mut pieces = Vec::new();
    for part in &parts {
        if part.positive.is_empty() {
            continue;
        }
        let material = union_of(&part.positive)?;
        pieces.push(if part.voids.is_empty() {
            material
        } else {
            let voids = union_of(&part.voids)?;
            checked(material.difference(&voids))?
        });
    }
    if pieces.is_empty() {
        return Ok(Mesh::default());
    }
    let all = checked(Manifold::batch_boolean(&pieces, OpType::Add))?;
    Ok(to_mesh(&all))
}

/// The union of `boxes` alone (snapped), e.g. every void of a segment for display.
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

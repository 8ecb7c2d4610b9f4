//! Mesh checks run on every mesh before it is written: closed 2-manifold (every edge in
//! exactly two triangles, once in each direction), manifold vertices (one fan of triangles
//! around each), no degenerate triangle, and outward normals (every shell bounds material on
//! the side its triangles face away from).

use std::collections::HashMap;
use std::fmt;

use super::mesh::{cross_of, norm, Mesh};

/// A triangle is degenerate when twice its area is at most this fraction of its longest
/// edge squared (a sliver ten orders of magnitude thinner than the geometry's own scale).
pub const DEGENERATE_RATIO: f64 = 1e-14;

/// Whether a triangle has no area: twice its area at most [`DEGENERATE_RATIO`] of its longest
/// edge squared.
pub fn is_degenerate(corners: [[f64; 3]; 3]) -> bool {
    let [a, b, c] = corners;
    let longest =
        [(a, b), (b, c), (c, a)].iter().map(|(p, q)| norm([q[0] - p[0], q[1] - p[1], q[2] - p[2]])).fold(0.0, f64::max);
    norm(cross_of(corners)) <= DEGENERATE_RATIO * longest * longest
}

/// What is wrong with a mesh.
#[derive(Debug, Clone, PartialEq)]
pub enum Defect {
    /// No triangles at all.
    Empty,
    /// A vertex coordinate is NaN or infinite.
    NotFinite { vertex: usize },
    /// A triangle names a vertex that does not exist.
    IndexOutOfRange { triangle: usize },
    /// A triangle with a repeated vertex or no area.
    Degenerate { triangle: usize },
    /// A directed edge with no partner running the other way: a hole or a flipped triangle.
    OpenEdge { from: u32, to: u32 },
    /// A directed edge used by more than one triangle: more than two triangles on an edge,
    /// or two neighbours with opposite orientation.
    NonManifoldEdge { from: u32, to: u32 },
    /// The triangles around a vertex form more than one fan.
    NonManifoldVertex { vertex: u32 },
    /// A shell whose triangles face into the material.
    InsideOut { shell: usize },
}

impl fmt::Display for Defect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Defect::Empty => write!(f, "the mesh has no triangles"),
            Defect::NotFinite { vertex } => write!(f, "vertex {vertex} is not a finite point"),
            Defect::IndexOutOfRange { triangle } => write!(f, "triangle {triangle} names a missing vertex"),
            Defect::Degenerate { triangle } => write!(f, "triangle {triangle} is degenerate"),
            Defect::OpenEdge { from, to } => write!(f, "edge {from}-{to} is open (no triangle on its other side)"),
            Defect::NonManifoldEdge { from, to } => write!(f, "edge {from}-{to} is not 2-manifold"),
            Defect::NonManifoldVertex { vertex } => write!(f, "vertex {vertex} is not 2-manifold"),
            Defect::InsideOut { shell } => write!(f, "shell {shell} faces inward"),
        }
    }
}

/// What a valid mesh is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology {
    /// Connected components of the surface: the outside of each solid piece and each
    /// closed cavity.
    pub shells: usize,
    /// V − E + F over the whole surface (2 per sphere-like shell).
    pub euler_characteristic: i64,
}

/// Check `mesh`; the first defect found, in triangle order, is the error.
pub fn check(mesh: &Mesh) -> Result<Topology, Defect> {
    if mesh.triangles.is_empty() {
        return Err(Defect::Empty);
    }
    if let Some(vertex) = mesh.vertices.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(Defect::NotFinite { vertex });
    }
    let n = mesh.vertices.len();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if tri.iter().any(|&v| v as usize >= n) {
            return Err(Defect::IndexOutOfRange { triangle: t });
        }
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] {
            return Err(Defect::Degenerate { triangle: t });
        }
        if is_degenerate(mesh.corners(t)) {
            return Err(Defect::Degenerate { triangle: t });
        }
    }

    // Each directed edge once, and its reverse once: closed, 2-manifold and consistently
    // oriented. `next[(v, b)] = c` for a triangle (v, b, c) walks the fan around v.
    let mut next: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * mesh.triangles.len());
    for &[a, b, c] in &mesh.triangles {
        for (from, to, other) in [(a, b, c), (b, c, a), (c, a, b)] {
            if next.insert((from, to), other).is_some() {
                return Err(Defect::NonManifoldEdge { from, to });
            }
        }
    }
    for &[a, b, c] in &mesh.triangles {
        for (from, to) in [(a, b), (b, c), (c, a)] {
            if !next.contains_key(&(to, from)) {
                return Err(Defect::OpenEdge { from, to });
            }
        }
    }

    // One fan around every vertex.
    let mut fan_size = vec![0usize; n];
    let mut fan_start = vec![u32::MAX; n];
    for &[a, b, c] in &mesh.triangles {
        for (v, after) in [(a, b), (b, c), (c, a)] {
            fan_size[v as usize] += 1;
            if fan_start[v as usize] == u32::MAX {
                fan_start[v as usize] = after;
            }
        }
    }
    for v in 0..n {
        if fan_size[v] == 0 {
            continue;
        }
        let (start, mut b, mut steps) = (fan_start[v], fan_start[v], 0usize);
        loop {
            // Triangle (v, b, c): its neighbour across edge v-c holds the edge (v, c).
            b = next[&(v as u32, b)];
            steps += 1;
            if b == start || steps > fan_size[v] {
                break;
            }
        }
        if steps != fan_size[v] {
            return Err(Defect::NonManifoldVertex { vertex: v as u32 });
        }
    }

    // Shells, by union-find over the triangles' vertices.
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for &[a, b, c] in &mesh.triangles {
        for other in [b, c] {
            let (ra, ro) = (find(&mut parent, a), find(&mut parent, other));
            if ra != ro {
                parent[ra.max(ro) as usize] = ra.min(ro);
            }
        }
    }
    let mut shell_of_root: HashMap<u32, usize> = HashMap::new();
    let mut shell_of_triangle = Vec::with_capacity(mesh.triangles.len());
    for &[a, _, _] in &mesh.triangles {
        let root = find(&mut parent, a);
        let next_id = shell_of_root.len();
        shell_of_triangle.push(*shell_of_root.entry(root).or_insert(next_id));
    }
    let shells = shell_of_root.len();

    // Outward normals: seen from any point of a shell, the other shells wind around it
    // once if the shell bounds a cavity (negative signed volume) and not at all if it bounds
    // a piece of material (positive signed volume).
    let (lo, hi) = mesh.bounds().unwrap_or(([0.0; 3], [0.0; 3]));
    let r = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
    let mut signed = vec![0.0; shells];
    for (t, &s) in shell_of_triangle.iter().enumerate() {
        let [a, b, c] = mesh.corners(t).map(|p| [p[0] - r[0], p[1] - r[1], p[2] - r[2]]);
        signed[s] += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    for (s, &v) in signed.iter().enumerate() {
        if v == 0.0 {
            return Err(Defect::InsideOut { shell: s });
        }
        if shells == 1 {
            if v < 0.0 {
                return Err(Defect::InsideOut { shell: s });
            }
            continue;
        }
        let expected = if v > 0.0 { 0.0 } else { 1.0 };
        // A vertex of this shell that no other shell touches decides.
        let vertices = mesh
            .triangles
            .iter()
            .zip(&shell_of_triangle)
            .filter(|(_, &sh)| sh == s)
            .flat_map(|(tri, _)| tri.iter().copied());
        for p in vertices.take(64) {
            let w = winding_number(mesh, mesh.vertices[p as usize], |t| shell_of_triangle[t] != s);
            if (w - w.round()).abs() > 1e-6 {
                continue; // on another shell: try the next vertex
            }
            if w.round() != expected {
                return Err(Defect::InsideOut { shell: s });
            }
            break;
        }
    }

    let mut edges = next.len() as i64 / 2;
    if next.len() % 2 != 0 {
        edges += 1;
    }
    let used = fan_size.iter().filter(|&&k| k > 0).count() as i64;
    Ok(Topology { shells, euler_characteristic: used - edges + mesh.triangles.len() as i64 })
}

/// The generalized winding number at `p` of the triangles `include` selects: the sum of
/// their signed solid angles over 4π (van Oosterom & Strackee), an integer off the surface
/// of a closed oriented mesh.
pub fn winding_number(mesh: &Mesh, p: [f64; 3], include: impl Fn(usize) -> bool) -> f64 {
    let mut total = 0.0;
    for t in 0..mesh.triangles.len() {
        if !include(t) {
            continue;
        }
        let [a, b, c] = mesh.corners(t).map(|q| [q[0] - p[0], q[1] - p[1], q[2] - p[2]]);
        let (la, lb, lc) = (norm(a), norm(b), norm(c));
        let det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
        let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        let denom = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        total += 2.0 * det.atan2(denom);
    }
    total / (4.0 * std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Mesh {
        let mut vertices = Vec::new();
        for i in 0..8u32 {
            vertices.push([f64::from(i & 1), f64::from((i >> 1) & 1), f64::from((i >> 2) & 1)]);
        }
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        Mesh { vertices, triangles }
    }

    #[test]
    fn a_cube_is_one_outward_shell() {
        assert_eq!(check(&cube()), Ok(Topology { shells: 1, euler_characteristic: 2 }));
    }

    #[test]
    fn a_flipped_cube_is_inside_out() {
        let mut m = cube();
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
        assert_eq!(check(&m), Err(Defect::InsideOut { shell: 0 }));
    }

    #[test]
    fn a_missing_triangle_leaves_an_open_edge() {
        let mut m = cube();
        m.triangles.pop();
        assert!(matches!(check(&m), Err(Defect::OpenEdge { .. })));
    }

    #[test]
    fn one_flipped_triangle_breaks_the_edge_pairing() {
        let mut m = cube();
        m.triangles[3].swap(1, 2);
        assert!(matches!(check(&m), Err(Defect::NonManifoldEdge { .. } | Defect::OpenEdge { .. })));
    }

    #[test]
    fn a_sliver_is_degenerate() {
        let mut m = cube();
        m.vertices.push([0.5, 0.5, 0.0]);
        m.vertices.push([0.5 + 1e-17, 0.5, 0.0]);
        m.vertices.push([0.6, 0.5, 0.0]);
        m.triangles.push([8, 9, 10]);
        assert_eq!(check(&m), Err(Defect::Degenerate { triangle: 12 }));
    }

    #[test]
    fn a_cavity_must_face_into_the_void() {
        let outer = cube();
        let mut inner = cube();
        for v in &mut inner.vertices {
            *v = v.map(|c| 0.25 + 0.5 * c);
        }
        let mut m = outer.clone();
        let offset = m.vertices.len() as u32;
        m.vertices.extend(&inner.vertices);
        // Correct: the cavity's triangles face inward (into the void).
        m.triangles.extend(inner.triangles.iter().map(|t| [t[0] + offset, t[2] + offset, t[1] + offset]));
        assert_eq!(check(&m).map(|t| t.shells), Ok(2));
        // Wrong: a second outward shell inside the first.
        let mut bad = outer;
        bad.vertices.extend(&inner.vertices);
        bad.triangles.extend(inner.triangles.iter().map(|t| t.map(|i| i + offset)));
        assert_eq!(check(&bad), Err(Defect::InsideOut { shell: 1 }));
    }

    #[test]
    fn two_cubes_sharing_only_a_corner_vertex_are_not_manifold() {
        let a = cube();
        let mut m = a.clone();
        // The second cube's corner 0 is the first cube's corner 7: the same vertex index.
        let offset = m.vertices.len() as u32 - 1;
        m.vertices.extend(a.vertices.iter().skip(1).map(|v| v.map(|c| c + 1.0)));
        m.triangles.extend(a.triangles.iter().map(|t| t.map(|i| if i == 0 { 7 } else { i + offset })));
        assert!(matches!(check(&m), Err(Defect::NonManifoldVertex { vertex: 7 })));
    }
}

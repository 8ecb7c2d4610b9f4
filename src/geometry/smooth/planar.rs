//! Exact decimation of a mesh's flat parts: vertices inside a planar region, and vertices on a
//! straight crease between two planar regions, are removed by edge collapses that keep every
//! region's polygon (the same plane, the same outline), so the surface — and with it the
//! volume, centre of mass and inertia — is unchanged up to rounding, and so is every angle
//! between neighbouring facets.
//!
//! Surface nets put most of a smooth box body's triangles on flat faces and on the rounded
//! edges' cylinders, whose vertex rows run straight along the edge (the field does not vary
//! along it), so each strip between two rows is planar: a face becomes a handful of large
//! triangles and a cylinder one long strip per row. Only the doubly curved parts (corners,
//! where fillets meet rounds, rims) keep the grid's resolution.
//!
//! Deterministic: vertices in index order, passes until nothing changes, no hashing.

use crate::geometry::Mesh;

/// Relative tolerance (of the mesh's size) for "on the plane" and "on the line": far above
/// rounding (1e-16), far below any curvature the grid resolves (a chord's sagitta).
const TOLERANCE: f64 = 1e-10;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The planar region of every triangle (an index), by flood fill over shared edges: a
/// neighbour joins when its normal is the region's and its corners lie on the region's plane.
/// `around` lists each vertex's triangles. (A region is the connected set of the triangles on
/// its seed's plane, so it does not depend on the order neighbours are visited in.)
fn regions(mesh: &Mesh, around: &[Vec<u32>], tol: f64) -> Vec<u32> {
    let n = mesh.triangles.len();
    let mut neighbours = vec![[u32::MAX; 3]; n];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let mut filled = 0;
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            for &s in &around[a as usize] {
                if s as usize != t && mesh.triangles[s as usize].contains(&b) && filled < 3 {
                    neighbours[t][filled] = s;
                    filled += 1;
                }
            }
        }
    }
    let unit = |t: usize| {
        let [a, b, c] = mesh.corners(t);
        let n = cross(sub(b, a), sub(c, a));
        let l = norm(n);
        if l > 0.0 {
            n.map(|x| x / l)
        } else {
            [0.0; 3]
        }
    };
    let mut region = vec![u32::MAX; n];
    let mut stack = Vec::new();
    let mut next = 0u32;
    for seed in 0..n {
        if region[seed] != u32::MAX {
            continue;
        }
        region[seed] = next;
        let normal = unit(seed);
        let origin = mesh.vertices[mesh.triangles[seed][0] as usize];
        let flat = normal != [0.0; 3];
        stack.push(seed as u32);
        while let Some(t) = stack.pop() {
            if !flat {
                break;
            }
            for &u in &neighbours[t as usize] {
                if u == u32::MAX || region[u as usize] != u32::MAX {
                    continue;
                }
                let m = unit(u as usize);
                let on_plane = mesh.corners(u as usize).iter().all(|&p| dot(sub(p, origin), normal).abs() <= tol);
                if on_plane && dot(m, normal) > 1.0 - 1e-9 {
                    region[u as usize] = next;
                    stack.push(u);
                }
            }
        }
        next += 1;
    }
    region
}

/// The mesh with its flat parts decimated (see the module doc); vertices renumbered in their
/// old order.
pub fn decimate(mesh: &Mesh) -> Mesh {
    let Some((lo, hi)) = mesh.bounds() else { return mesh.clone() };
    let size = norm(sub(hi, lo));
    let tol = TOLERANCE * size;
    let mut triangles = mesh.triangles.clone();
    let mut alive = vec![true; triangles.len()];
    let mut around: Vec<Vec<u32>> = vec![Vec::new(); mesh.vertices.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for &v in tri {
            around[v as usize].push(t as u32);
        }
    }
    let region = regions(mesh, &around, tol);
    let vertices = &mesh.vertices;
    let normal_of = |tri: [u32; 3]| {
        let [a, b, c] = tri.map(|v| vertices[v as usize]);
        cross(sub(b, a), sub(c, a))
    };
    let plane_normal: Vec<[f64; 3]> = {
        let mut n = vec![[0.0; 3]; *region.iter().max().unwrap_or(&0) as usize + 1];
        for (t, &r) in region.iter().enumerate() {
            let m = normal_of(triangles[t]);
            let r = r as usize;
            n[r] = [n[r][0] + m[0], n[r][1] + m[1], n[r][2] + m[2]];
        }
        n.into_iter().map(|m| m.map(|x| x / norm(m).max(f64::MIN_POSITIVE))).collect()
    };
    // A vertex in three or more regions stays; the others are tried, in index order, pass
    // after pass until a pass removes none.
    let mut candidates: Vec<u32> = (0..vertices.len() as u32)
        .filter(|&u| {
            let ts = &around[u as usize];
            let first = ts.first().map(|&t| region[t as usize]);
            let other = ts.iter().map(|&t| region[t as usize]).find(|&r| Some(r) != first);
            ts.iter().all(|&t| Some(region[t as usize]) == first || Some(region[t as usize]) == other)
        })
        .collect();
    let mut changed = true;
    let mut marks = Marks { seen: vec![0; vertices.len()], epoch: 0 };
    let mut scratch = Scratch::default();
    while changed {
        changed = false;
        candidates.retain(|&u| {
            let try_into = |v: u32, marks: &mut Marks| {
                collapsible(u, v, &around, &triangles, &region, &plane_normal, vertices, marks)
            };
            let found = match removable(u, &around, &triangles, &region, vertices, tol, &mut scratch) {
                Choice::Crease(ends) => ends.iter().copied().find(|&v| try_into(v, &mut marks)),
                Choice::Any(neighbours) => {
                    // Fewest triangles first (ties by index): the first one mostly collapses,
                    // so the rest are only sorted when it does not.
                    let key = |w: &u32| (around[*w as usize].len(), *w);
                    let best = neighbours.iter().copied().min_by_key(key);
                    best.filter(|&v| try_into(v, &mut marks)).or_else(|| {
                        neighbours.sort_unstable_by_key(key);
                        neighbours.dedup();
                        neighbours.iter().copied().skip(1).find(|&v| try_into(v, &mut marks))
                    })
                }
            };
            match found {
                Some(v) => {
                    collapse(u, v, &mut around, &mut triangles, &mut alive);
                    changed = true;
                    false
                }
                None => true,
            }
        });
    }
    let mut index = vec![u32::MAX; vertices.len()];
    let mut out = Mesh::default();
    for (t, tri) in triangles.iter().enumerate() {
        if !alive[t] {
            continue;
        }
        out.triangles.push(tri.map(|v| {
            if index[v as usize] == u32::MAX {
                index[v as usize] = 0;
            }
            v
        }));
    }
    for (v, i) in index.iter_mut().enumerate() {
        if *i == 0 {
            *i = out.vertices.len() as u32;
            out.vertices.push(vertices[v]);
        }
    }
    for tri in &mut out.triangles {
        *tri = tri.map(|v| index[v as usize]);
    }
    out
}

/// Reused buffers of [`removable`].
#[derive(Default)]
struct Scratch {
    edges: Vec<(u32, u32)>,
    out: Vec<u32>,
}

/// Which vertices a vertex may collapse into.
enum Choice<'a> {
    /// Any of these neighbours (each listed twice, in no order), best first by fewest
    /// triangles, then index: all its triangles are in one region.
    Any(&'a mut Vec<u32>),
    /// These (the two ends of a straight crease between two regions, or none).
    Crease(&'a [u32]),
}

/// The vertices `u` may collapse into: any neighbour when all of `u`'s triangles are in one
/// region; the two ends of the crease when they are in two regions meeting along a straight
/// line through `u`; none otherwise.
fn removable<'a>(
    u: u32,
    around: &[Vec<u32>],
    triangles: &[[u32; 3]],
    region: &[u32],
    vertices: &[[f64; 3]],
    tol: f64,
    scratch: &'a mut Scratch,
) -> Choice<'a> {
    let Scratch { edges, out } = scratch;
    out.clear();
    let ts = &around[u as usize];
    let first = region[ts[0] as usize];
    let second = ts.iter().map(|&t| region[t as usize]).find(|&r| r != first);
    if ts.iter().any(|&t| region[t as usize] != first && Some(region[t as usize]) != second) {
        return Choice::Crease(out);
    }
    if second.is_none() {
        out.extend(ts.iter().flat_map(|&t| triangles[t as usize]).filter(|&w| w != u));
        return Choice::Any(out);
    }
    // The edges (u, w) and the regions on their two sides.
    edges.clear();
    for &t in ts {
        for &w in &triangles[t as usize] {
            if w != u {
                edges.push((w, region[t as usize]));
            }
        }
    }
    edges.sort_unstable();
    out.extend(edges.chunks(2).filter(|pair| pair.len() == 2 && pair[0].1 != pair[1].1).map(|p| p[0].0));
    if out.len() != 2 {
        out.clear();
        return Choice::Crease(out);
    }
    let (a, b, p) = (vertices[out[0] as usize], vertices[out[1] as usize], vertices[u as usize]);
    let (da, db) = (sub(a, p), sub(b, p));
    let off_line = norm(cross(sub(b, a), sub(p, a))) / norm(sub(b, a)).max(f64::MIN_POSITIVE);
    if off_line > tol || dot(da, db) >= 0.0 {
        out.clear();
    }
    Choice::Crease(out)
}

/// Vertex marks for the link condition: a vertex is marked when its mark is the epoch.
struct Marks {
    seen: Vec<u32>,
    epoch: u32,
}

/// Whether collapsing `u` into its neighbour `v` keeps the mesh a 2-manifold (the link
/// condition) and keeps every surviving triangle non-degenerate and facing its region's way
/// (so each region's polygon is re-triangulated, not folded).
#[allow(clippy::too_many_arguments)] // the decimation's state, read-only but for the marks
fn collapsible(
    u: u32,
    v: u32,
    around: &[Vec<u32>],
    triangles: &[[u32; 3]],
    region: &[u32],
    plane_normal: &[[f64; 3]],
    vertices: &[[f64; 3]],
    marks: &mut Marks,
) -> bool {
    let shared = around[u as usize].iter().filter(|&&t| triangles[t as usize].contains(&v)).count();
    if shared != 2 {
        return false;
    }
    // The vertices adjacent to both: u's neighbours marked with the epoch, each counted once
    // (moved to the next epoch) when met among v's.
    if marks.epoch >= u32::MAX - 2 {
        marks.seen.fill(0);
        marks.epoch = 0;
    }
    let (mine, counted) = (marks.epoch + 1, marks.epoch + 2);
    marks.epoch = counted;
    for &t in &around[u as usize] {
        for w in triangles[t as usize] {
            if w != u {
                marks.seen[w as usize] = mine;
            }
        }
    }
    let mut common = 0;
    for &t in &around[v as usize] {
        for w in triangles[t as usize] {
            if w != v && marks.seen[w as usize] == mine {
                marks.seen[w as usize] = counted;
                common += 1;
            }
        }
    }
    if common != 2 {
        return false;
    }
    for &t in &around[u as usize] {
        let tri = triangles[t as usize];
        if tri.contains(&v) {
            continue;
        }
        let moved = tri.map(|w| if w == u { v } else { w });
        let [a, b, c] = moved.map(|w| vertices[w as usize]);
        let n = cross(sub(b, a), sub(c, a));
        let scale = norm(sub(b, a)) * norm(sub(c, a));
        if dot(n, plane_normal[region[t as usize] as usize]) <= 1e-9 * scale {
            return false;
        }
    }
    true
}

/// Collapse `u` into `v`: the two triangles on edge (u, v) go, the others of `u` take `v`.
fn collapse(u: u32, v: u32, around: &mut [Vec<u32>], triangles: &mut [[u32; 3]], alive: &mut [bool]) {
    let star = std::mem::take(&mut around[u as usize]);
    for t in star {
        let tri = triangles[t as usize];
        if tri.contains(&v) {
            alive[t as usize] = false;
            for w in tri {
                around[w as usize].retain(|&s| s != t);
            }
        } else {
            triangles[t as usize] = tri.map(|w| if w == u { v } else { w });
            around[v as usize].push(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{check, mass};

    /// A w × w grid of squares on each face of the unit cube, as a closed mesh.
    fn gridded_cube(w: usize) -> Mesh {
        let mut mesh = Mesh::default();
        for axis in 0..3 {
            for side in [0.0, 1.0] {
                let base = mesh.vertices.len() as u32;
                for i in 0..=w {
                    for j in 0..=w {
                        let (s, t) = (i as f64 / w as f64, j as f64 / w as f64);
                        let mut p = [0.0; 3];
                        p[axis] = side;
                        p[(axis + 1) % 3] = s;
                        p[(axis + 2) % 3] = t;
                        mesh.vertices.push(p);
                    }
                }
                let at = |i: usize, j: usize| base + (i * (w + 1) + j) as u32;
                for i in 0..w {
                    for j in 0..w {
                        let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                        let (a, b) = if side == 1.0 {
                            ([q[0], q[1], q[2]], [q[0], q[2], q[3]])
                        } else {
                            ([q[0], q[2], q[1]], [q[0], q[3], q[2]])
                        };
                        mesh.triangles.push(a);
                        mesh.triangles.push(b);
                    }
                }
            }
        }
        // Weld the faces' shared vertices.
        let mut order: Vec<usize> = (0..mesh.vertices.len()).collect();
        order.sort_by(|&a, &b| mesh.vertices[a].partial_cmp(&mesh.vertices[b]).unwrap());
        let mut map = vec![0u32; mesh.vertices.len()];
        let mut vertices: Vec<[f64; 3]> = Vec::new();
        for &i in &order {
            if vertices.last() != Some(&mesh.vertices[i]) {
                vertices.push(mesh.vertices[i]);
            }
            map[i] = (vertices.len() - 1) as u32;
        }
        Mesh { vertices, triangles: mesh.triangles.iter().map(|t| t.map(|v| map[v as usize])).collect() }
    }

    #[test]
    fn a_gridded_cube_decimates_to_few_triangles_with_the_same_mass_properties() {
        let mesh = gridded_cube(8);
        check::check(&mesh).expect("the fixture is closed");
        let d = decimate(&mesh);
        check::check(&d).expect("still closed");
        assert!(d.triangles.len() <= 24, "{} triangles", d.triangles.len());
        let (a, b) = (mass::mass_properties(&mesh), mass::mass_properties(&d));
        assert!(
            (a.mass - b.mass).abs() < 1e-12 && (b.mass - 1.0).abs() < 1e-12,
            "{} {} ({} triangles)",
            a.mass,
            b.mass,
            d.triangles.len()
        );
        for k in 0..3 {
            assert!((a.com[k] - b.com[k]).abs() < 1e-12);
            assert!((a.inertia[k][k] - b.inertia[k][k]).abs() < 1e-12);
        }
    }
}

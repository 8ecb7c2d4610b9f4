//! STL, in millimetres (slicers assume mm): binary through stl_io by default, ASCII on
//! request. Triangles keep the mesh's order and outward winding; each facet's normal is its
//! triangle's. Both forms are deterministic (stl_io's 80-byte header is all zeros; the ASCII
//! form prints each f32 in its shortest round-trip notation).

use std::fmt::Write as _;

use crate::geometry::Mesh;

/// Metres → millimetres.
const MM: f64 = 1e3;

fn facets(mesh: &Mesh) -> Vec<stl_io::Triangle> {
    (0..mesh.triangles.len())
        .map(|t| {
            let n = mesh.normal(t);
            stl_io::Triangle {
                normal: stl_io::Normal::new(n.map(|c| c as f32)),
                vertices: mesh.corners(t).map(|p| stl_io::Vertex::new(p.map(|c| (c * MM) as f32))),
            }
        })
        .collect()
}

/// A binary STL of `mesh`, in mm.
pub fn binary(mesh: &Mesh) -> Vec<u8> {
    let facets = facets(mesh);
    let mut out = Vec::with_capacity(84 + 50 * facets.len());
    stl_io::write_stl(&mut out, facets.iter()).expect("writing to memory cannot fail");
    out
}

/// An ASCII STL of `mesh` named `name`, in mm.
pub fn ascii(mesh: &Mesh, name: &str) -> String {
    let mut out = String::with_capacity(256 * mesh.triangles.len() + 64);
    let _ = writeln!(out, "solid {name}");
    for f in facets(mesh) {
        let [nx, ny, nz] = f.normal.0;
        let _ = writeln!(out, "  facet normal {nx:e} {ny:e} {nz:e}");
        out.push_str("    outer loop\n");
        for v in f.vertices {
            let [x, y, z] = v.0;
            let _ = writeln!(out, "      vertex {x:e} {y:e} {z:e}");
        }
        out.push_str("    endloop\n  endfacet\n");
    }
    let _ = writeln!(out, "endsolid {name}");
    out
}

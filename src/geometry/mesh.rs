//! The mesh type every exporter reads: plain data, vertices in metres (f64) and triangles as
//! counter-clockwise (seen from outside) triples of vertex indices.

use serde::{Deserialize, Serialize};

/// A triangle mesh. A valid solid's mesh is closed, 2-manifold and oriented outward (see
/// [`super::check`]); nothing here enforces that.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// m
    pub vertices: Vec<[f64; 3]>,
    /// Counter-clockwise seen from outside the solid.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [[f64; 3]; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// The axis-aligned bounding box `(min, max)`; `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        let first = *self.vertices.first()?;
        Some(self.vertices.iter().fold((first, first), |(mut lo, mut hi), v| {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
            (lo, hi)
        }))
    }

    /// The unit normal of triangle `t` (zero for a degenerate triangle).
    pub fn normal(&self, t: usize) -> [f64; 3] {
        let n = cross_of(self.corners(t));
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len > 0.0 {
            [n[0] / len, n[1] / len, n[2] / len]
        } else {
            [0.0; 3]
        }
    }

    /// The surface area, m².
    pub fn area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| 0.5 * norm(cross_of(self.corners(t)))).sum()
    }

    /// The triangles `keep` selects, with only the vertices they use (in first-use order).
    pub fn subset(&self, keep: impl Fn(usize) -> bool) -> Mesh {
        let mut map = vec![u32::MAX; self.vertices.len()];
        let mut out = Mesh::default();
        for (t, tri) in self.triangles.iter().enumerate() {
            if !keep(t) {
                continue;
            }
            let mut new = [0u32; 3];
            for (k, &v) in tri.iter().enumerate() {
                if map[v as usize] == u32::MAX {
                    map[v as usize] = out.vertices.len() as u32;
                    out.vertices.push(self.vertices[v as usize]);
                }
                new[k] = map[v as usize];
            }
            out.triangles.push(new);
        }
        out
    }
}

/// `(b − a) × (c − a)`: twice the triangle's area along its normal.
pub fn cross_of([a, b, c]: [[f64; 3]; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

pub fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

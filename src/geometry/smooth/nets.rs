//! Surface nets on a regular grid, with every vertex projected onto the surface: a closed,
//! outward triangle mesh of `{p : f(p) < 0}` for a signed distance `f`, deterministic (cells
//! and edges in grid order, no hashing, no threads).
//!
//! One vertex per grid cell the surface crosses (the mean of its edges' crossings, then a few
//! Newton steps `p ← p − f ∇f / |∇f|²` onto the surface), one quad per grid edge with a sign
//! change, joining the four cells round it, split along its shorter diagonal. Blocks of
//! [`BLOCK`]³ cells whose corner value exceeds the block's diagonal cannot hold surface
//! (`f` is 1-Lipschitz), so only the grid near the surface is sampled; in a block that is
//! sampled, the field is evaluated with only the boxes near the block ([`SmoothField::near`]).

use super::sdf::SmoothField;
use crate::geometry::Mesh;

/// Cells per side of a culling block.
const BLOCK: usize = 4;

/// Newton steps projecting a vertex onto the surface.
const PROJECTION_STEPS: usize = 6;

/// The grid: `n` nodes per axis, node (i, j, k) at `origin + h·(i, j, k)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub origin: [f64; 3],
    pub h: f64,
    pub n: [usize; 3],
}

impl Grid {
    /// A grid of spacing `h` covering `[lo, hi]` with `margin` more on every side, its nodes
    /// placed symmetrically about the box's centre (so a mirror-symmetric field meshes
    /// mirror-symmetrically).
    pub fn covering(lo: [f64; 3], hi: [f64; 3], margin: f64, h: f64) -> Grid {
        let mut origin = [0.0; 3];
        let mut n = [0; 3];
        for k in 0..3 {
            let c = 0.5 * (lo[k] + hi[k]);
            let half = 0.5 * (hi[k] - lo[k]) + margin;
            let steps = (half / h).ceil() as usize;
            n[k] = 2 * steps + 1;
            origin[k] = c - steps as f64 * h;
        }
        Grid { origin, h, n }
    }

    fn node(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [self.origin[0] + self.h * i as f64, self.origin[1] + self.h * j as f64, self.origin[2] + self.h * k as f64]
    }

    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }
}

/// The field near each block of the grid (`None` for a block far from the surface).
struct Blocks {
    n: [usize; 3],
    fields: Vec<Option<SmoothField>>,
}

impl Blocks {
    fn of_cell(&self, i: usize, j: usize, k: usize) -> Option<&SmoothField> {
        let [bx, by, _] = self.n;
        self.fields[i / BLOCK + bx * (j / BLOCK + by * (k / BLOCK))].as_ref()
    }

    /// The `i` of `range` whose cell (i, j, k) lies in a near block, ascending. A far block
    /// has one sign on all of its closed box, so no cell in it is crossed and no grid edge in
    /// it (an edge from node (i, j, k) to the next along any axis lies in the block of cell
    /// (i, j, k)) changes sign: skipping them changes nothing.
    fn near_cells(&self, j: usize, k: usize, range: std::ops::Range<usize>) -> impl Iterator<Item = usize> + '_ {
        let [bx, by, _] = self.n;
        let row = bx * (j / BLOCK + by * (k / BLOCK));
        range.filter(move |&i| self.fields[row + i / BLOCK].is_some())
    }
}

/// The surface of `{f < 0}` for the field `field` on `grid` (which must leave `f > 0` on its
/// boundary nodes).
pub fn mesh(field: &SmoothField, grid: &Grid) -> Mesh {
    let (values, blocks) = sample(field, grid);
    let [nx, ny, nz] = grid.n;
    let inside = |i: usize, j: usize, k: usize| values[grid.index(i, j, k)] < 0.0;
    // One vertex per crossed cell, in grid order.
    let mut vertex_of_cell = vec![u32::MAX; (nx - 1) * (ny - 1) * (nz - 1)];
    let cell = |i: usize, j: usize, k: usize| i + (nx - 1) * (j + (ny - 1) * k);
    let mut vertices = Vec::new();
    const CORNERS: [[usize; 3]; 8] =
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]];
    const EDGES: [[usize; 2]; 12] =
        [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in blocks.near_cells(j, k, 0..nx - 1) {
                let v: [f64; 8] = CORNERS.map(|c| values[grid.index(i + c[0], j + c[1], k + c[2])]);
                let negative = v.iter().filter(|&&x| x < 0.0).count();
                if negative == 0 || negative == 8 {
                    continue;
                }
                let mut sum = [0.0; 3];
                let mut crossings = 0.0;
                for [a, b] in EDGES {
                    if (v[a] < 0.0) == (v[b] < 0.0) {
                        continue;
                    }
                    let t = v[a] / (v[a] - v[b]);
                    let (pa, pb) = (CORNERS[a], CORNERS[b]);
                    for (axis, s) in sum.iter_mut().enumerate() {
                        let ca = pa[axis] as f64;
                        *s += ca + t * (pb[axis] as f64 - ca);
                    }
                    crossings += 1.0;
                }
                let base = grid.node(i, j, k);
                let p = [0, 1, 2].map(|a| base[a] + grid.h * sum[a] / crossings);
                vertex_of_cell[cell(i, j, k)] = vertices.len() as u32;
                let local = blocks.of_cell(i, j, k).unwrap_or(field);
                // On a hard edge's plane, the vertex goes onto the plane (and the edge).
                let on_edge = local.on_edge(p, base, grid.h);
                vertices.push(on_edge.unwrap_or_else(|| project(&|p| local.distance(p), p, grid.h)));
            }
        }
    }
    // One quad per edge with a sign change, between the four cells round it.
    let mut triangles = Vec::new();
    let quad = |cells: [[usize; 3]; 4], outward: bool, triangles: &mut Vec<[u32; 3]>| {
        let mut q = cells.map(|[i, j, k]| vertex_of_cell[cell(i, j, k)]);
        if !outward {
            q.reverse();
        }
        let d = |a: u32, b: u32| {
            let (p, r) = (vertices[a as usize], vertices[b as usize]);
            (0..3).map(|x| (p[x] - r[x]) * (p[x] - r[x])).sum::<f64>()
        };
        if d(q[0], q[2]) <= d(q[1], q[3]) {
            triangles.push([q[0], q[1], q[2]]);
            triangles.push([q[0], q[2], q[3]]);
        } else {
            triangles.push([q[0], q[1], q[3]]);
            triangles.push([q[1], q[2], q[3]]);
        }
    };
    for k in 1..nz - 1 {
        for j in 1..ny - 1 {
            for i in blocks.near_cells(j, k, 0..nx - 1) {
                let (a, b) = (inside(i, j, k), inside(i + 1, j, k));
                if a != b {
                    quad([[i, j - 1, k - 1], [i, j, k - 1], [i, j, k], [i, j - 1, k]], a, &mut triangles);
                }
            }
        }
    }
    for k in 1..nz - 1 {
        for j in 0..ny - 1 {
            for i in blocks.near_cells(j, k, 1..nx - 1) {
                let (a, b) = (inside(i, j, k), inside(i, j + 1, k));
                if a != b {
                    quad([[i - 1, j, k - 1], [i - 1, j, k], [i, j, k], [i, j, k - 1]], a, &mut triangles);
                }
            }
        }
    }
    for k in 0..nz - 1 {
        for j in 1..ny - 1 {
            for i in blocks.near_cells(j, k, 1..nx - 1) {
                let (a, b) = (inside(i, j, k), inside(i, j, k + 1));
                if a != b {
                    quad([[i - 1, j - 1, k], [i, j - 1, k], [i, j, k], [i - 1, j, k]], a, &mut triangles);
                }
            }
        }
    }
    Mesh { vertices, triangles }
}

/// The field at every node; far from the surface only its sign is right (see the module doc).
/// A block near the surface is sampled with the field near it (reaching two cells past it, so
/// the projections stay inside), which is also returned.
fn sample(field: &SmoothField, grid: &Grid) -> (Vec<f64>, Blocks) {
    let [nx, ny, nz] = grid.n;
    let mut values = vec![f64::NAN; nx * ny * nz];
    // The filleted union's slope reaches √2 where two surfaces meet at an acute angle, so a
    // block is far only past √2 diagonals.
    let diagonal = grid.h * BLOCK as f64 * 6f64.sqrt();
    let blocks = |n: usize| (n - 1).div_ceil(BLOCK);
    let nb = [blocks(nx), blocks(ny), blocks(nz)];
    let mut fields = Vec::with_capacity(nb[0] * nb[1] * nb[2]);
    let margin = 2.0 * grid.h;
    for bk in 0..nb[2] {
        for bj in 0..nb[1] {
            for bi in 0..nb[0] {
                let (i0, j0, k0) = (bi * BLOCK, bj * BLOCK, bk * BLOCK);
                let (i1, j1, k1) = ((i0 + BLOCK).min(nx - 1), (j0 + BLOCK).min(ny - 1), (k0 + BLOCK).min(nz - 1));
                let corner = field.distance(grid.node(i0, j0, k0));
                let near = corner.abs() <= diagonal;
                let local = near.then(|| {
                    let (lo, hi) = (grid.node(i0, j0, k0), grid.node(i1, j1, k1));
                    field.near(lo.map(|c| c - margin), hi.map(|c| c + margin), 2.0 * margin)
                });
                for k in k0..=k1 {
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            let at = grid.index(i, j, k);
                            if let Some(local) = &local {
                                if values[at].is_nan() || values[at].abs() == f64::MAX {
                                    values[at] = local.distance(grid.node(i, j, k));
                                }
                            } else if values[at].is_nan() {
                                values[at] = f64::MAX.copysign(corner);
                            }
                        }
                    }
                }
                fields.push(local);
            }
        }
    }
    (values, Blocks { n: nb, fields })
}

/// The gradient of `f` at `p` by central differences of step `e`.
pub(crate) fn gradient(f: &dyn Fn([f64; 3]) -> f64, p: [f64; 3], e: f64) -> [f64; 3] {
    let mut g = [0.0; 3];
    for (a, ga) in g.iter_mut().enumerate() {
        let (mut plus, mut minus) = (p, p);
        plus[a] += e;
        minus[a] -= e;
        *ga = (f(plus) - f(minus)) / (2.0 * e);
    }
    g
}

/// `p` moved onto the surface `f = 0` by Newton steps along the gradient (central
/// differences of step `h`/1000).
fn project(f: &dyn Fn([f64; 3]) -> f64, mut p: [f64; 3], h: f64) -> [f64; 3] {
    let e = 1e-3 * h;
    for _ in 0..PROJECTION_STEPS {
        let d = f(p);
        if d.abs() <= 1e-12 * h {
            break;
        }
        let g = gradient(f, p, e);
        let g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if g2 < 1e-12 {
            break;
        }
        let step = [0, 1, 2].map(|a| d * g[a] / g2);
        // Never further than a cell in one step.
        let len = (step[0] * step[0] + step[1] * step[1] + step[2] * step[2]).sqrt();
        let scale = if len > h { h / len } else { 1.0 };
        for a in 0..3 {
            p[a] -= scale * step[a];
        }
        if len < 1e-6 * h {
            break;
        }
    }
    p
}

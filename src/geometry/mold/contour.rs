//! Surface nets on a *rectilinear* grid whose planes hug every planar face of a mold part, so
//! that the part's flat faces, sharp edges and corners come out exact while its curved
//! surfaces (the smooth body's cavity, the keys' cones) are meshed like the smooth body.
//!
//! Each axis carries a thin pair of grid planes `c ± δ` round every face coordinate `c` of
//! the part's boxes (δ = h / [`THIN`]), fine planes (spacing `h`) where the surface is curved
//! and coarse planes elsewhere (a region between two face planes holds no face, so its
//! cells are all inside or all outside). A vertex of a cell that is thin along an axis is
//! snapped to that cell's face coordinate: on a face it lies exactly on its plane, on an edge
//! of two faces exactly on their line, at a corner exactly on it. Everything else is plain
//! surface nets: one vertex per crossed cell (the mean of its edges' crossings, moved onto the
//! surface by Newton steps and kept within its cell), one quad per sign-changing grid edge,
//! split along its shorter diagonal. Blocks of [`BLOCK`]³ cells whose centre value exceeds
//! 1.5 × their half-diagonal are skipped (the fields here are √2-Lipschitz at worst).
//! Deterministic: grid order, no hashing, no threads.

use super::field::Expr;
use crate::geometry::Mesh;

/// Cells per side of a culling block.
const BLOCK: usize = 4;

/// A thin pair's half-width is the fine spacing over this.
pub(super) const THIN: f64 = 64.0;

/// Newton steps moving a vertex onto the surface.
const STEPS: usize = 6;

/// One axis of the grid: its plane coordinates and, per cell, the face coordinate the cell
/// is a thin pair round.
#[derive(Debug, Clone)]
pub(super) struct Axis {
    pub(super) at: Vec<f64>,
    pub(super) snap: Vec<Option<f64>>,
}

impl Axis {
    /// Planes over `[lo, hi]`: thin pairs round `faces`, spacing `h` within the `fine`
    /// ranges, at most `coarse` elsewhere.
    pub(super) fn new(lo: f64, hi: f64, faces: &[f64], fine: &[[f64; 2]], h: f64, coarse: f64) -> Axis {
        let delta = h / THIN;
        let mut faces: Vec<f64> = faces.iter().copied().filter(|&c| c > lo + h && c < hi - h).collect();
        faces.sort_by(f64::total_cmp);
        faces.dedup_by(|a, b| (*a - *b).abs() <= 4.0 * delta);
        // The fine ranges, merged.
        let mut ranges: Vec<[f64; 2]> =
            fine.iter().map(|&[a, b]| [a.max(lo), b.min(hi)]).filter(|r| r[1] > r[0]).collect();
        ranges.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut merged: Vec<[f64; 2]> = Vec::new();
        for r in ranges {
            match merged.last_mut() {
                Some(m) if r[0] <= m[1] => m[1] = m[1].max(r[1]),
                _ => merged.push(r),
            }
        }
        // Anchors: the ends, the fine ranges' ends (clear of the faces), the thin pairs.
        let mut anchors: Vec<(f64, Option<usize>)> = vec![(lo, None), (hi, None)];
        for &[a, b] in &merged {
            for x in [a, b] {
                if faces.iter().all(|&c| (x - c).abs() > 0.25 * h) && x > lo && x < hi {
                    anchors.push((x, None));
                }
            }
        }
        anchors.extend(faces.iter().enumerate().flat_map(|(i, &c)| [(c - delta, Some(i)), (c + delta, Some(i))]));
        anchors.sort_by(|a, b| a.0.total_cmp(&b.0));
        anchors.dedup_by(|a, b| a.1.is_none() && (a.0 - b.0).abs() <= 0.25 * h);
        let mut planes: Vec<(f64, Option<usize>)> = Vec::new();
        for w in anchors.windows(2) {
            planes.push(w[0]);
            let (a, b) = (w[0].0, w[1].0);
            if matches!((w[0].1, w[1].1), (Some(x), Some(y)) if x == y) {
                continue;
            }
            let mid = 0.5 * (a + b);
            let spacing = if merged.iter().any(|r| r[0] <= mid && mid <= r[1]) { h } else { coarse };
            let n = ((b - a) / spacing).ceil().max(1.0) as usize;
            planes.extend((1..n).map(|i| (a + (b - a) * i as f64 / n as f64, None)));
        }
        planes.extend(anchors.last().copied());
        let snap = planes
            .windows(2)
            .map(|w| match (w[0].1, w[1].1) {
                (Some(a), Some(b)) if a == b => Some(faces[a]),
                _ => None,
            })
            .collect();
        Axis { at: planes.into_iter().map(|p| p.0).collect(), snap }
    }
}

/// The grid: three axes.
#[derive(Debug, Clone)]
pub(super) struct Grid {
    pub(super) axes: [Axis; 3],
}

impl Grid {
    fn n(&self) -> [usize; 3] {
        [0, 1, 2].map(|a| self.axes[a].at.len())
    }

    fn node(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        [self.axes[0].at[i], self.axes[1].at[j], self.axes[2].at[k]]
    }

    /// Nodes in all.
    pub(super) fn nodes(&self) -> usize {
        self.n().iter().product()
    }

    /// The part of the grid round the box `[lo, hi]` (its own nodes, one more plane on each
    /// side): a shape meshed on it gets the same vertices as on the whole grid.
    pub(super) fn window(&self, lo: [f64; 3], hi: [f64; 3]) -> Grid {
        let axes = [0, 1, 2].map(|a| {
            let at = &self.axes[a].at;
            let first = at.partition_point(|&x| x < lo[a]).saturating_sub(2);
            let last = (at.partition_point(|&x| x <= hi[a]) + 2).min(at.len());
            Axis { at: at[first..last].to_vec(), snap: self.axes[a].snap[first..last - 1].to_vec() }
        });
        Grid { axes }
    }
}

/// The surface of `{f < 0}` on `grid` (which must leave `f > 0` on its boundary).
pub(super) fn mesh(f: &Expr, grid: &Grid) -> Mesh {
    let [nx, ny, nz] = grid.n();
    let index = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let (values, blocks) = sample(f, grid);
    let inside = |i: usize, j: usize, k: usize| values[index(i, j, k)] < 0.0;
    const CORNERS: [[usize; 3]; 8] =
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]];
    const EDGES: [[usize; 2]; 12] =
        [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
    let cell = |i: usize, j: usize, k: usize| i + (nx - 1) * (j + (ny - 1) * k);
    // (cell, vertex) in grid order, for a binary search.
    let mut cells: Vec<usize> = Vec::new();
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let v: [f32; 8] = CORNERS.map(|c| values[index(i + c[0], j + c[1], k + c[2])]);
                let negative = v.iter().filter(|&&x| x < 0.0).count();
                if negative == 0 || negative == 8 {
                    continue;
                }
                let lo = grid.node(i, j, k);
                let hi = grid.node(i + 1, j + 1, k + 1);
                let mut sum = [0.0; 3];
                let mut crossings = 0.0;
                for [a, b] in EDGES {
                    if (v[a] < 0.0) == (v[b] < 0.0) {
                        continue;
                    }
                    let t = f64::from(v[a]) / (f64::from(v[a]) - f64::from(v[b]));
                    for (axis, s) in sum.iter_mut().enumerate() {
                        let (ca, cb) = (CORNERS[a][axis] as f64, CORNERS[b][axis] as f64);
                        *s += lo[axis] + (hi[axis] - lo[axis]) * (ca + t * (cb - ca));
                    }
                    crossings += 1.0;
                }
                let start = sum.map(|s| s / crossings);
                let local = blocks.of_cell(i, j, k).unwrap_or(f);
                let mut p = project(local, start, lo, hi);
                for (a, ix) in [i, j, k].into_iter().enumerate() {
                    if let Some(c) = grid.axes[a].snap[ix] {
                        p[a] = c;
                    }
                }
                cells.push(cell(i, j, k));
                vertices.push(p);
            }
        }
    }
    let vertex = |i: usize, j: usize, k: usize| -> u32 {
        let c = cell(i, j, k);
        cells.binary_search(&c).map(|v| v as u32).unwrap_or(u32::MAX)
    };
    let mut triangles = Vec::new();
    let mut quad = |q: [[usize; 3]; 4], outward: bool| {
        let q = q.map(|[i, j, k]| vertex(i, j, k));
        let d = |a: u32, b: u32| {
            let (p, r) = (vertices[a as usize], vertices[b as usize]);
            (0..3).map(|x| (p[x] - r[x]) * (p[x] - r[x])).sum::<f64>()
        };
        // The diagonal is chosen before the orientation, so that a part and its neighbour
        // across a shared surface (the cavity and the cast part) get the same triangles.
        let pair = if d(q[0], q[2]) <= d(q[1], q[3]) {
            [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
        } else {
            [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
        };
        for [a, b, c] in pair {
            triangles.push(if outward { [a, b, c] } else { [a, c, b] });
        }
    };
    for k in 1..nz - 1 {
        for j in 1..ny - 1 {
            for i in 0..nx - 1 {
                let a = inside(i, j, k);
                if a != inside(i + 1, j, k) {
                    quad([[i, j - 1, k - 1], [i, j, k - 1], [i, j, k], [i, j - 1, k]], a);
                }
            }
        }
    }
    for k in 1..nz - 1 {
        for j in 0..ny - 1 {
            for i in 1..nx - 1 {
                let a = inside(i, j, k);
                if a != inside(i, j + 1, k) {
                    quad([[i - 1, j, k - 1], [i - 1, j, k], [i, j, k], [i, j, k - 1]], a);
                }
            }
        }
    }
    for k in 0..nz - 1 {
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let a = inside(i, j, k);
                if a != inside(i, j, k + 1) {
                    quad([[i - 1, j - 1, k], [i, j - 1, k], [i, j, k], [i - 1, j, k]], a);
                }
            }
        }
    }
    Mesh { vertices, triangles }
}

/// The field near each block (`None` for a block far from the surface).
struct Blocks {
    n: [usize; 3],
    fields: Vec<Option<Expr>>,
}

impl Blocks {
    fn of_cell(&self, i: usize, j: usize, k: usize) -> Option<&Expr> {
        self.fields[i / BLOCK + self.n[0] * (j / BLOCK + self.n[1] * (k / BLOCK))].as_ref()
    }
}

/// The field at every node (single precision: only signs and crossings are read from it);
/// far from the surface only its sign is right.
fn sample(f: &Expr, grid: &Grid) -> (Vec<f32>, Blocks) {
    let [nx, ny, nz] = grid.n();
    let index = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let mut values = vec![f32::NAN; nx * ny * nz];
    let count = |n: usize| (n - 1).div_ceil(BLOCK);
    let nb = [count(nx), count(ny), count(nz)];
    let mut fields = Vec::with_capacity(nb[0] * nb[1] * nb[2]);
    for bk in 0..nb[2] {
        for bj in 0..nb[1] {
            for bi in 0..nb[0] {
                let (i0, j0, k0) = (bi * BLOCK, bj * BLOCK, bk * BLOCK);
                let (i1, j1, k1) = ((i0 + BLOCK).min(nx - 1), (j0 + BLOCK).min(ny - 1), (k0 + BLOCK).min(nz - 1));
                let (lo, hi) = (grid.node(i0, j0, k0), grid.node(i1, j1, k1));
                let centre = [0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a]));
                let half = 0.5 * (0..3).map(|a| (hi[a] - lo[a]).powi(2)).sum::<f64>().sqrt();
                let d = f.eval(centre);
                let far = d.abs() > 1.5 * half;
                let local = (!far).then(|| {
                    let m = 0.25 * half.max(1e-6);
                    f.near(lo.map(|c| c - m), hi.map(|c| c + m))
                });
                for k in k0..=k1 {
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            let at = index(i, j, k);
                            match &local {
                                Some(local) => values[at] = local.eval(grid.node(i, j, k)) as f32,
                                None if values[at].is_nan() => values[at] = if d < 0.0 { -1.0 } else { 1.0 },
                                None => {}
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

/// `p` moved onto the surface `f = 0` by Newton steps along the gradient (central
/// differences), kept within the cell `[lo, hi]`.
fn project(f: &Expr, mut p: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> [f64; 3] {
    let size = (0..3).map(|a| hi[a] - lo[a]).fold(f64::INFINITY, f64::min);
    let e = 1e-3 * size;
    for _ in 0..STEPS {
        let d = f.eval(p);
        if d.abs() <= 1e-12 * size {
            break;
        }
        let g = crate::geometry::smooth::nets::gradient(&|q| f.eval(q), p, e);
        let g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if g2 < 1e-12 {
            break;
        }
        for a in 0..3 {
            p[a] = (p[a] - d * g[a] / g2).clamp(lo[a], hi[a]);
        }
    }
    p
}

//! The cell decomposition of a union of boxes, exact for any overlap, touching face or flush
//! cut.
//!
//! The distinct face coordinates on each axis cut space into a grid of cells; each cell is
//! wholly inside or outside every box, so a cell is material when its centre is in some
//! positive box of a part and in none of that part's voids. The mesher ([`super::boolean`])
//! triangulates the faces between material and empty cells. Volume is the sum of the
//! material cells and surface area the sum of those faces, both exact up to rounding; the
//! mesh check holds the triangles to them, and the material cells are disjoint boxes, so the
//! closed forms hold for them exactly (the tests' reference for overlapping prisms).

use super::aabb::{Aabb, Part};

/// Volume (m³) and surface area (m²) of a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    pub volume: f64,
    pub area: f64,
}

/// The grid of face coordinates and which of its cells are material.
pub(crate) struct Grid {
    /// The sorted distinct face coordinates on each axis, m.
    pub axes: [Vec<f64>; 3],
    /// Cells per axis.
    pub n: [usize; 3],
    /// Indexed `(i * n[1] + j) * n[2] + k`.
    pub solid: Vec<bool>,
}

impl Grid {
    /// Whether cell `c` is material; cells outside the grid are not.
    pub fn at(&self, c: [isize; 3]) -> bool {
        (0..3).all(|k| c[k] >= 0 && (c[k] as usize) < self.n[k])
            && self.solid[(c[0] as usize * self.n[1] + c[1] as usize) * self.n[2] + c[2] as usize]
    }
}

pub(crate) fn grid(parts: &[Part]) -> Grid {
    let parts: Vec<Part> = parts
        .iter()
        .map(|p| Part {
            positive: p.positive.iter().copied().filter(Aabb::is_solid).collect(),
            voids: p.voids.iter().copied().filter(Aabb::is_solid).collect(),
        })
        .collect();
    let boxes = || parts.iter().flat_map(|p| p.positive.iter().chain(&p.voids));
    let mut axes: [Vec<f64>; 3] = Default::default();
    for (k, axis) in axes.iter_mut().enumerate() {
        *axis = boxes().flat_map(|b| [b.lo[k], b.hi[k]]).collect();
        axis.sort_by(f64::total_cmp);
        axis.dedup();
    }
    let n = [axes[0].len().saturating_sub(1), axes[1].len().saturating_sub(1), axes[2].len().saturating_sub(1)];
    let cells = n[0] * n[1] * n[2];
    let index = |i: usize, j: usize, k: usize| (i * n[1] + j) * n[2] + k;
    let range = |b: &Aabb, k: usize| -> (usize, usize) {
        let find = |v: f64| axes[k].binary_search_by(|c| c.total_cmp(&v)).unwrap_or_else(|i| i);
        (find(b.lo[k]), find(b.hi[k]))
    };
    let mut solid = vec![false; cells];
    let mut in_part = vec![0u8; cells];
    for part in &parts {
        // Only the cells of this part's own bounding box are marked.
        let mut lo = [usize::MAX; 3];
        let mut hi = [0usize; 3];
        for b in part.positive.iter().chain(&part.voids) {
            for (k, (l, h)) in lo.iter_mut().zip(hi.iter_mut()).enumerate() {
                let (a, z) = range(b, k);
                *l = (*l).min(a);
                *h = (*h).max(z);
            }
        }
        if part.positive.is_empty() {
            continue;
        }
        let cells_of = |f: &mut dyn FnMut(usize)| {
            for i in lo[0]..hi[0] {
                for j in lo[1]..hi[1] {
                    for k in lo[2]..hi[2] {
                        f(index(i, j, k));
                    }
                }
            }
        };
        cells_of(&mut |c| in_part[c] = 0);
        // 1: in a positive box of this part; 2: in one of its voids.
        for (boxes, mark) in [(&part.positive, 1u8), (&part.voids, 2u8)] {
            for b in boxes {
                let (r0, r1, r2) = (range(b, 0), range(b, 1), range(b, 2));
                for i in r0.0..r0.1 {
                    for j in r1.0..r1.1 {
                        for k in r2.0..r2.1 {
                            in_part[index(i, j, k)] |= mark;
                        }
                    }
                }
            }
        }
        cells_of(&mut |c| solid[c] |= in_part[c] == 1);
    }
    Grid { axes, n, solid }
}

/// The material cells of `parts` (union over the parts of positives minus voids): disjoint
/// boxes whose union is the solid, so the closed forms hold for them exactly.
pub fn material_cells(parts: &[Part]) -> Vec<Aabb> {
    let Grid { axes, n, solid } = grid(parts);
    let mut out = Vec::new();
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                if solid[(i * n[1] + j) * n[2] + k] {
                    out.push(Aabb {
                        lo: [axes[0][i], axes[1][j], axes[2][k]],
                        hi: [axes[0][i + 1], axes[1][j + 1], axes[2][k + 1]],
                    });
                }
            }
        }
    }
    out
}

/// Volume and area of `parts` (union over the parts of positives minus voids). Boxes
/// without volume are ignored.
pub fn measures(parts: &[Part]) -> Measures {
    let Grid { axes, n, solid } = grid(parts);
    let index = |i: usize, j: usize, k: usize| (i * n[1] + j) * n[2] + k;
    let size = |k: usize, i: usize| axes[k][i + 1] - axes[k][i];
    let mut volume = 0.0;
    let mut area = 0.0;
    let at = |i: isize, j: isize, k: isize| -> bool {
        i >= 0
            && j >= 0
            && k >= 0
            && (i as usize) < n[0]
            && (j as usize) < n[1]
            && (k as usize) < n[2]
            && solid[index(i as usize, j as usize, k as usize)]
    };
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                if !solid[index(i, j, k)] {
                    continue;
                }
                let (dx, dy, dz) = (size(0, i), size(1, j), size(2, k));
                volume += dx * dy * dz;
                let (ii, jj, kk) = (i as isize, j as isize, k as isize);
                for (open, face) in [
                    (!at(ii - 1, jj, kk), dy * dz),
                    (!at(ii + 1, jj, kk), dy * dz),
                    (!at(ii, jj - 1, kk), dx * dz),
                    (!at(ii, jj + 1, kk), dx * dz),
                    (!at(ii, jj, kk - 1), dx * dy),
                    (!at(ii, jj, kk + 1), dx * dy),
                ] {
                    if open {
                        area += face;
                    }
                }
            }
        }
    }
    Measures { volume, area }
}

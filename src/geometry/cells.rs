//! An exact reference for the boolean kernel: the cell decomposition of a union of boxes.
//!
//! The distinct face coordinates on each axis cut space into a grid of cells; each cell is
//! wholly inside or outside every box, so a cell is material when its centre is in some
//! positive box of a part and in none of that part's voids. Volume is the sum of the material
//! cells, surface area the sum of the cell faces between material and not. Both are exact up
//! to rounding, for any overlap, touching or flush cut; the mesh check compares the kernel's
//! mesh with them, which catches what a volume cannot: a zero-thickness skin left by a flush
//! cut, or two touching pieces left unmerged.

use super::boolean::{Aabb, Part};

/// Volume (m³) and surface area (m²) of a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    pub volume: f64,
    pub area: f64,
}

/// Volume and area of `parts` (union over the parts of positives minus voids). Boxes
/// without volume are ignored.
pub fn measures(parts: &[Part]) -> Measures {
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
    if cells == 0 {
        return Measures { volume: 0.0, area: 0.0 };
    }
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

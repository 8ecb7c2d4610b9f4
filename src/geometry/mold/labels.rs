//! Labelled cell decompositions of a mold's boxes: which cells are silicone, core or empty.

use super::*;

/// A labelled cell decomposition of some boxes: the distinct face coordinates per axis, and
/// for each cell a label computed from its centre.
pub(super) struct Labels {
    pub(super) axes: [Vec<f64>; 3],
    pub(super) n: [usize; 3],
    pub(super) label: Vec<u8>,
}

/// Cell labels.
pub(super) const EMPTY: u8 = 0;

pub(super) const SILICONE: u8 = 1;

pub(super) const CORE: u8 = 2;

impl Labels {
    /// Cells of `material` (positives), `voids` cut from them (cores), `cores` (outside or
    /// inside), with `extra` boxes contributing coordinates only.
    pub(super) fn new(material: &[Aabb], voids: &[Aabb], cores: &[Aabb], extra: &[Aabb]) -> Labels {
        let all = || material.iter().chain(voids).chain(cores).chain(extra);
        let mut axes: [Vec<f64>; 3] = Default::default();
        for (k, axis) in axes.iter_mut().enumerate() {
            *axis = all().filter(|b| b.is_solid()).flat_map(|b| [b.lo[k], b.hi[k]]).collect();
            axis.sort_by(f64::total_cmp);
            axis.dedup();
        }
        let n = axes.clone().map(|a| a.len().saturating_sub(1));
        let mut label = vec![EMPTY; n[0] * n[1] * n[2]];
        let mark = |b: &Aabb, f: &dyn Fn(u8) -> u8, label: &mut Vec<u8>| {
            let r = [0, 1, 2].map(|k| {
                let find = |v: f64| axes[k].binary_search_by(|c| c.total_cmp(&v)).unwrap_or_else(|i| i);
                (find(b.lo[k]), find(b.hi[k]))
            });
            for i in r[0].0..r[0].1 {
                for j in r[1].0..r[1].1 {
                    for k in r[2].0..r[2].1 {
                        let c = (i * n[1] + j) * n[2] + k;
                        label[c] = f(label[c]);
                    }
                }
            }
        };
        for b in material.iter().filter(|b| b.is_solid()) {
            mark(b, &|_| SILICONE, &mut label);
        }
        for b in voids.iter().chain(cores).filter(|b| b.is_solid()) {
            mark(b, &|_| CORE, &mut label);
        }
        Labels { axes, n, label }
    }

    pub(super) fn at(&self, i: usize, j: usize, k: usize) -> u8 {
        self.label[(i * self.n[1] + j) * self.n[2] + k]
    }

    /// The cell index range `[a, b)` along axis `k` covered by `[lo, hi]`.
    pub(super) fn range(&self, k: usize, lo: f64, hi: f64) -> (usize, usize) {
        let find = |v: f64| self.axes[k].binary_search_by(|c| c.total_cmp(&v)).unwrap_or_else(|i| i);
        (find(lo), find(hi))
    }

    pub(super) fn size(&self, k: usize, i: usize) -> f64 {
        self.axes[k][i + 1] - self.axes[k][i]
    }
}

/// Whether any cell of `region` has label `what`.
pub(super) fn region_has(labels: &Labels, region: &Aabb, what: u8) -> bool {
    // Cells whose centres lie in the region.
    let mut r = [(0, 0); 3];
    for (k, rk) in r.iter_mut().enumerate() {
        let a = labels.axes[k].partition_point(|&c| c < region.lo[k]);
        let b = labels.axes[k].partition_point(|&c| c < region.hi[k]);
        // Cells [a - 1, b) may straddle the ends; keep those whose centre is inside.
        let lo = a.saturating_sub(1);
        *rk = (lo, b.min(labels.n[k]));
    }
    for i in r[0].0..r[0].1 {
        for j in r[1].0..r[1].1 {
            for k in r[2].0..r[2].1 {
                let centre = [
                    0.5 * (labels.axes[0][i] + labels.axes[0][i + 1]),
                    0.5 * (labels.axes[1][j] + labels.axes[1][j + 1]),
                    0.5 * (labels.axes[2][k] + labels.axes[2][k + 1]),
                ];
                if (0..3).all(|d| region.lo[d] < centre[d] && centre[d] < region.hi[d]) && labels.at(i, j, k) == what {
                    return true;
                }
            }
        }
    }
    false
}

//! The assembly check on the cell decomposition of every box of a mold.

use super::*;

/// The assembly's checks on the cell decomposition of every box: no two parts share a cell
/// (the cones stay within their pockets); the block's cells that no part holds (beside the key
/// pockets and the bolt holes) are exactly
/// the cast part's cells plus the sprue's and vents' and the cores' seats' gaps; and they form one region reached from
/// a sprue. A failure is softbot's (an [`Error::bug`] at `span`, the part molded).
pub(super) fn assembly_check(mold: &Mold, envelope: &[Aabb], voids: &[Aabb], span: Span) -> Result<(), Error> {
    let bug = |why: String| Error::bug(span, format_args!("building the mold of `{}`: {why}", mold.name));
    let mut extra: Vec<Aabb> = vec![mold.block];
    extra.extend(mold.sprues.iter().copied());
    extra.extend(mold.vents.iter().copied());
    extra.extend(mold.print_holes.iter().map(|h| h.hole));
    extra.extend(mold.bolt_holes.iter().copied());
    extra.extend(mold.core_seats.iter().flat_map(|s| s.seats.iter().copied()));
    for p in &mold.parts {
        extra.extend(p.boxes.positive.iter().chain(&p.boxes.voids).copied());
    }
    let labels = Labels::new(envelope, voids, &[], &extra);
    let pockets = &mold.key_pockets;
    let parts: Vec<&Part> = mold.parts.iter().map(|p| &p.boxes).collect();
    let inside = |b: &Aabb, c: &[f64; 3]| (0..3).all(|k| b.lo[k] < c[k] && c[k] < b.hi[k]);
    let in_part =
        |p: &Part, c: &[f64; 3]| p.positive.iter().any(|b| inside(b, c)) && !p.voids.iter().any(|b| inside(b, c));
    let (n0, n1, n2) = (labels.n[0], labels.n[1], labels.n[2]);
    let mut cavity = vec![false; n0 * n1 * n2];
    let (mut cavity_volume, mut expected) = (0.0, 0.0);
    for i in 0..n0 {
        for j in 0..n1 {
            for k in 0..n2 {
                let c = [0, 1, 2].map(|d| {
                    let idx = [i, j, k][d];
                    0.5 * (labels.axes[d][idx] + labels.axes[d][idx + 1])
                });
                let v = labels.size(0, i) * labels.size(1, j) * labels.size(2, k);
                let holders = parts.iter().filter(|p| in_part(p, &c)).count();
                if holders > 1 {
                    return Err(bug(format!(
                        "two parts share the cell at ({}, {}, {}) mm",
                        crate::numbers::fixed(c[0] * 1e3, 4),
                        crate::numbers::fixed(c[1] * 1e3, 4),
                        crate::numbers::fixed(c[2] * 1e3, 4)
                    )));
                }
                let cast = (labels.at(i, j, k) == SILICONE && !mold.print_holes.iter().any(|h| inside(&h.hole, &c)))
                    || (mold.sprues.iter().chain(&mold.vents).any(|b| inside(b, &c)) && labels.at(i, j, k) != CORE);
                if cast {
                    expected += v;
                }
                // The cores' seats' clearance gaps fill with flash.
                let flash =
                    !cast && holders == 0 && mold.core_seats.iter().flat_map(|s| &s.seats).any(|b| inside(b, &c));
                let cast = cast || flash;
                if flash {
                    expected += v;
                }
                let clamp = mold.bolt_holes.iter().any(|b| inside(b, &c));
                if holders == 0 && inside(&mold.block, &c) && !clamp && !pockets.iter().any(|b| inside(b, &c)) {
                    if !cast {
                        return Err(bug(format!(
                            "an empty cell at ({}, {}, {}) mm is not the part's",
                            crate::numbers::fixed(c[0] * 1e3, 4),
                            crate::numbers::fixed(c[1] * 1e3, 4),
                            crate::numbers::fixed(c[2] * 1e3, 4)
                        )));
                    }
                    cavity[(i * n1 + j) * n2 + k] = true;
                    cavity_volume += v;
                }
                if cast && holders > 0 {
                    return Err(bug(format!(
                        "the part's cell at ({}, {}, {}) mm is filled by a mold part",
                        crate::numbers::fixed(c[0] * 1e3, 4),
                        crate::numbers::fixed(c[1] * 1e3, 4),
                        crate::numbers::fixed(c[2] * 1e3, 4)
                    )));
                }
            }
        }
    }
    if (cavity_volume - expected).abs() > 1e-9 * expected {
        return Err(bug(format!(
            "the cavity is {} mm^3, the cast part and channels {} mm^3",
            cavity_volume * 1e9,
            expected * 1e9
        )));
    }
    // Every region of it reached from a sprue's top.
    let mut seen = vec![false; cavity.len()];
    let mut stack: Vec<usize> = Vec::new();
    for sprue in &mold.sprues {
        // The block's top layer of cells (a core's head may stand above it).
        let sj = labels.range(1, mold.block.hi[1], mold.block.hi[1]).0.saturating_sub(1);
        let (si, sk) = (labels.range(0, sprue.lo[0], sprue.hi[0]), labels.range(2, sprue.lo[2], sprue.hi[2]));
        for i in si.0..si.1 {
            for k in sk.0..sk.1 {
                let c = (i * n1 + sj) * n2 + k;
                if cavity[c] && !seen[c] {
                    seen[c] = true;
                    stack.push(c);
                }
            }
        }
    }
    if stack.is_empty() {
        return Err(bug("the sprue does not open at the top of the block".into()));
    }
    while let Some(c) = stack.pop() {
        let (i, j, k) = (c / (n1 * n2), (c / n2) % n1, c % n2);
        let around = [
            (i.wrapping_sub(1), j, k),
            (i + 1, j, k),
            (i, j.wrapping_sub(1), k),
            (i, j + 1, k),
            (i, j, k.wrapping_sub(1)),
            (i, j, k + 1),
        ];
        for (a, b, d) in around {
            if a < n0 && b < n1 && d < n2 {
                let e = (a * n1 + b) * n2 + d;
                if cavity[e] && !seen[e] {
                    seen[e] = true;
                    stack.push(e);
                }
            }
        }
    }
    if cavity.iter().zip(&seen).any(|(&c, &s)| c && !s) {
        return Err(bug("a region of the cavity is reached from no sprue".into()));
    }
    Ok(())
}

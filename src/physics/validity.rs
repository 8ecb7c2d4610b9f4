//! Where the stiffness closed forms stop being valid, checked on a solved design before any
//! FEA: a load path that crosses a plate, and a section jump larger than the FEA validated.
//!
//! The closed forms (springs in series, plus the junction term) assume that each slice along x
//! hands its force straight on to the next: the next slice's material lies over the previous
//! one's. When consecutive slices barely overlap in the y–z plane — a thin tube feeding a
//! wider tube through the annular end of the wider one, as in the detailed-pyramidal design
//! solved with the junction model (docs/physics.md) — the force turns through a plate in
//! bending and the part is far softer than either closed form (half as stiff there, by FEA).

use crate::model::PrismValues;

use super::SLICE_TOL;

/// Slices whose shared material is less than this fraction of the smaller one's area do not
/// hand the force straight on.
pub const MIN_OVERLAP: f64 = 0.5;

/// A slice between two that do not share material carries the force sideways, from one's
/// footprint to the other's, over the gap `d` between them; it bends like a plate when `d`
/// exceeds this multiple of its length `t` along x. (The flexible hitch's end wall, validated
/// by FEA: d/t = 0.95; the detailed-pyramidal ring plate, half as stiff as the closed forms:
/// d/t = 2.4.)
pub const MAX_SPAN_RATIO: f64 = 1.5;

/// The largest area ratio of a junction (large over small section) on the designs the junction
/// model was validated against by FEA (the flexible-hitch designs of docs/physics.md: 4 % at
/// most), with a margin.
pub const MAX_SECTION_RATIO: f64 = 400.0;

/// One place where a design leaves the closed forms' validity.
#[derive(Debug, Clone, PartialEq)]
pub struct Outside {
    /// The x-interval of the two slices (m).
    pub x: [f64; 3],
    /// The prisms (indices) of the first and of the second slice.
    pub first: Vec<usize>,
    pub second: Vec<usize>,
    pub kind: OutsideKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutsideKind {
    /// Two consecutive slices: shared material / the smaller net area.
    NoOverlap { overlap: f64 },
    /// Three slices: the middle one (`second`, `x[1]..x[2]`) carries the force sideways over
    /// `span` (m) between the footprints of its neighbours, `span / t` times its length `t`.
    Plate { span: f64, ratio: f64 },
    /// Large net area / small net area.
    Jump { ratio: f64 },
    /// The larger side of a junction is an end slice (`first`, `x[0]..x[1]`, its face a loaded
    /// end face, held flat) only `length` (m) long against the half-width `footprint` (m) of
    /// the smaller section it feeds (`second`): the load enters it over its whole face, not
    /// from the smaller section as into a half-space, so the junction term (a punch on a
    /// half-space) overstates its compliance.
    HeldEnd { length: f64, footprint: f64 },
}

/// The slice's material at (y, z): inside a positive prism spanning it and no void.
fn material(prisms: &[PrismValues<f64>], members: &[usize], y: f64, z: f64) -> bool {
    let inside = |p: &PrismValues<f64>| (y - p.yc).abs() < 0.5 * p.h.abs() && (z - p.zc).abs() < 0.5 * p.w.abs();
    let hit = |sign: f64| members.iter().any(|&i| prisms[i].sign * sign > 0.0 && inside(&prisms[i]));
    hit(1.0) && !hit(-1.0)
}

/// The cells (y₀, y₁, z₀, z₁) of the grid of every prism face of two slices, and whether each
/// is material of the first and of the second.
type Cells = Vec<([f64; 4], bool, bool)>;

fn cells(prisms: &[PrismValues<f64>], a: &[usize], b: &[usize]) -> Cells {
    let mut ys: Vec<f64> = Vec::new();
    let mut zs: Vec<f64> = Vec::new();
    for &i in a.iter().chain(b) {
        let p = &prisms[i];
        ys.extend([p.yc - 0.5 * p.h.abs(), p.yc + 0.5 * p.h.abs()]);
        zs.extend([p.zc - 0.5 * p.w.abs(), p.zc + 0.5 * p.w.abs()]);
    }
    for v in [&mut ys, &mut zs] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    let mut out = Vec::new();
    for y in ys.windows(2) {
        for z in zs.windows(2) {
            let (ym, zm) = (0.5 * (y[0] + y[1]), 0.5 * (z[0] + z[1]));
            out.push(([y[0], y[1], z[0], z[1]], material(prisms, a, ym, zm), material(prisms, b, ym, zm)));
        }
    }
    out
}

/// The net areas of two slices and of their shared material, exactly.
fn areas(cells: &Cells) -> (f64, f64, f64) {
    let (mut area_a, mut area_b, mut shared) = (0.0, 0.0, 0.0);
    for (c, in_a, in_b) in cells {
        let cell = (c[1] - c[0]) * (c[3] - c[2]);
        area_a += if *in_a { cell } else { 0.0 };
        area_b += if *in_b { cell } else { 0.0 };
        shared += if *in_a && *in_b { cell } else { 0.0 };
    }
    (area_a, area_b, shared)
}

/// The least distance in the y–z plane between the material of the first and of the second.
fn gap(cells: &Cells) -> f64 {
    let mut d = f64::INFINITY;
    for (a, _, _) in cells.iter().filter(|c| c.1) {
        for (b, _, _) in cells.iter().filter(|c| c.2) {
            let dy = (a[0] - b[1]).max(b[0] - a[1]).max(0.0);
            let dz = (a[2] - b[3]).max(b[2] - a[3]).max(0.0);
            d = d.min(dy.hypot(dz));
        }
    }
    d
}

/// Every pair of consecutive slices of the non-foot prisms that leaves the closed forms'
/// validity, in order along x.
pub fn check(prisms: &[PrismValues<f64>]) -> Vec<Outside> {
    let body: Vec<usize> = (0..prisms.len()).filter(|&i| !prisms[i].foot).collect();
    let interval = |i: usize| (prisms[i].xc - 0.5 * prisms[i].l.abs(), prisms[i].xc + 0.5 * prisms[i].l.abs());
    let mut faces: Vec<f64> = body.iter().flat_map(|&i| [interval(i).0, interval(i).1]).collect();
    faces.sort_by(f64::total_cmp);
    faces.dedup_by(|a, b| (*a - *b).abs() <= SLICE_TOL);
    let slices: Vec<(f64, f64, Vec<usize>)> = faces
        .windows(2)
        .filter(|w| w[1] - w[0] > SLICE_TOL)
        .map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let members = body.iter().copied().filter(|&i| interval(i).0 <= mid && mid <= interval(i).1).collect();
            (w[0], w[1], members)
        })
        .collect();
    let mut out = Vec::new();
    for three in slices.windows(3) {
        let (before, middle, after) = (&three[0], &three[1], &three[2]);
        let c = cells(prisms, &before.2, &after.2);
        let (area_a, area_b, shared) = areas(&c);
        let small = area_a.min(area_b);
        if small.is_nan() || small <= 0.0 || shared >= MIN_OVERLAP * small {
            continue;
        }
        let (span, t) = (gap(&c), middle.1 - middle.0);
        if span > MAX_SPAN_RATIO * t {
            out.push(Outside {
                x: [middle.0, middle.0, middle.1],
                first: before.2.clone(),
                second: middle.2.clone(),
                kind: OutsideKind::Plate { span, ratio: span / t },
            });
        }
    }
    for pair in slices.windows(2) {
        let ((x0, _, a), (x1, x2, b)) = ((pair[0].0, pair[0].1, &pair[0].2), (pair[1].0, pair[1].1, &pair[1].2));
        let (area_a, area_b, shared) = areas(&cells(prisms, a, b));
        let small = area_a.min(area_b);
        if small.is_nan() || small <= 0.0 {
            continue;
        }
        let x = [x0, x1, x2];
        let kind = if shared < MIN_OVERLAP * small {
            OutsideKind::NoOverlap { overlap: shared / small }
        } else if area_a.max(area_b) / small > MAX_SECTION_RATIO {
            OutsideKind::Jump { ratio: area_a.max(area_b) / small }
        } else {
            continue;
        };
        out.push(Outside { x, first: a.clone(), second: b.clone(), kind });
    }
    // The two end slices, each with its neighbour: is the end the larger side, and thin?
    let n = slices.len();
    if n >= 2 {
        for (end, next) in [(&slices[0], &slices[1]), (&slices[n - 1], &slices[n - 2])] {
            let (area_end, area_next, _) = areas(&cells(prisms, &end.2, &next.2));
            let (length, footprint) = (end.1 - end.0, 0.5 * extent(prisms, &next.2));
            if area_next > 0.0 && area_end > area_next && length < footprint {
                let x = if end.0 < next.0 { [end.0, end.1, next.1] } else { [end.0, end.0, end.1] };
                let (first, second) = (end.2.clone(), next.2.clone());
                out.push(Outside { x, first, second, kind: OutsideKind::HeldEnd { length, footprint } });
            }
        }
    }
    out.sort_by(|a, b| a.x[0].total_cmp(&b.x[0]));
    out
}

/// The longer side of the footprint of the positive prisms `members` in the y–z plane.
fn extent(prisms: &[PrismValues<f64>], members: &[usize]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in members.iter().map(|&i| &prisms[i]).filter(|p| p.sign > 0.0) {
        for (k, (c, d)) in [(p.yc, p.h.abs()), (p.zc, p.w.abs())].into_iter().enumerate() {
            lo[k] = lo[k].min(c - 0.5 * d);
            hi[k] = hi[k].max(c + 0.5 * d);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(sign: f64, [l, h, w]: [f64; 3], [xc, yc, zc]: [f64; 3]) -> PrismValues<f64> {
        PrismValues { sign, foot: false, h, w, l, xc, yc, zc }
    }

    #[test]
    fn a_tube_feeding_a_wider_tube_crosses_a_plate_and_nested_sections_do_not() {
        // a 10 × 10 tube (wall 1) into a 30 × 30 tube (wall 1): the walls share nothing
        let tubes = [
            p(1.0, [10.0, 10.0, 10.0], [5.0, 0.0, 0.0]),
            p(-1.0, [10.0, 8.0, 8.0], [5.0, 0.0, 0.0]),
            p(1.0, [10.0, 30.0, 30.0], [-5.0, 0.0, 0.0]),
            p(-1.0, [10.0, 28.0, 28.0], [-5.0, 0.0, 0.0]),
        ];
        let v = check(&tubes);
        assert_eq!(v.len(), 1, "{v:?}");
        assert_eq!((v[0].first.clone(), v[0].second.clone()), (vec![2, 3], vec![0, 1]));
        assert!(matches!(v[0].kind, OutsideKind::NoOverlap { overlap } if overlap == 0.0), "{v:?}");
        // the same tubes joined by a 2 mm plate closing the wide one: the load crosses it over 9 mm
        let mut plated = tubes.to_vec();
        plated[0].xc = 6.0;
        plated[1].xc = 6.0;
        plated[2].xc = -6.0;
        plated[3].xc = -6.0;
        plated.push(p(1.0, [2.0, 30.0, 30.0], [0.0; 3]));
        let v = check(&plated);
        assert!(
            matches!(v[..], [Outside { kind: OutsideKind::Plate { span, ratio }, ref second, .. }]
                if (span - 9.0).abs() < 1e-9 && (ratio - 4.5).abs() < 1e-9 && second == &vec![4]),
            "{v:?}"
        );
        // a thick end wall (8 mm for the 9 mm span) is no plate
        plated[0].xc = 12.0;
        plated[1].xc = 12.0;
        plated[4] = p(1.0, [14.0, 30.0, 30.0], [0.0; 3]);
        plated[2].xc = -12.0;
        plated[3].xc = -12.0;
        assert!(check(&plated).is_empty(), "{:?}", check(&plated));
        // a closed 30 × 30 box with 2 mm end walls: each end wall, the loaded face, is the larger
        // side of its junction with the tube and 2 mm long against the tube's 15 mm half-width
        let boxed = [p(1.0, [20.0, 30.0, 30.0], [0.0; 3]), p(-1.0, [16.0, 26.0, 26.0], [0.0; 3])];
        let v = check(&boxed);
        assert_eq!(v.len(), 2, "{v:?}");
        for (o, x) in v.iter().zip([[-10.0, -8.0, 8.0], [8.0, 8.0, 10.0]]) {
            assert!(
                matches!(o.kind, OutsideKind::HeldEnd { length, footprint }
                    if (length - 2.0).abs() < 1e-9 && (footprint - 15.0).abs() < 1e-9),
                "{o:?}"
            );
            assert_eq!(o.x, x);
        }
        // with 16 mm end walls (over the 15 mm half-width) it is not
        let thick = [p(1.0, [52.0, 30.0, 30.0], [0.0; 3]), p(-1.0, [20.0, 26.0, 26.0], [0.0; 3])];
        assert!(check(&thick).is_empty(), "{:?}", check(&thick));
        // a 2 × 2 hitch on a solid 20 × 20 block: nested, ratio 100
        let hitch = [p(1.0, [10.0, 20.0, 20.0], [0.0; 3]), p(1.0, [2.0, 2.0, 2.0], [6.0, 0.0, 0.0])];
        assert!(check(&hitch).is_empty());
        // a 0.5 × 0.5 one: ratio 1600, beyond what was validated
        let thin = [hitch[0], p(1.0, [2.0, 0.5, 0.5], [6.0, 0.0, 0.0])];
        let v = check(&thin);
        assert!(
            matches!(v[..], [Outside { kind: OutsideKind::Jump { ratio }, .. }] if (ratio - 1600.0).abs() < 1e-6),
            "{v:?}"
        );
    }
}

//! The pour sprue and the vents: regions of the part's top surface that would trap air, and
//! the square channels up through the upper half.

use super::*;

/// A region of the part's top surface at one height.
#[derive(Debug, Clone)]
pub(super) struct TopRegion {
    pub(super) y: f64,
    /// Its columns' xz rectangles.
    pub(super) cells: Vec<[f64; 4]>,
    pub(super) area: f64,
    /// No higher silicone neighbour drains it.
    pub(super) trapped: bool,
}

/// The part's top surface, by region of equal height.
pub(super) fn top_regions(envelope: &[Aabb], voids: &[Aabb], cores: &[Aabb]) -> Vec<TopRegion> {
    let labels = Labels::new(envelope, voids, cores, &[]);
    let (nx, nz) = (labels.n[0], labels.n[2]);
    // The top of each column: its height and whether silicone is on top.
    let top: Vec<Option<(usize, bool)>> = (0..nx * nz)
        .map(|c| {
            let (i, k) = (c / nz, c % nz);
            (0..labels.n[1]).rev().find(|&j| labels.at(i, j, k) != EMPTY).map(|j| (j, labels.at(i, j, k) == SILICONE))
        })
        .collect();
    let mut region_of = vec![usize::MAX; nx * nz];
    let mut regions = Vec::new();
    for start in 0..nx * nz {
        let Some((j, true)) = top[start] else { continue };
        if region_of[start] != usize::MAX {
            continue;
        }
        let id = regions.len();
        let mut stack = vec![start];
        region_of[start] = id;
        let mut members = Vec::new();
        let mut trapped = true;
        while let Some(c) = stack.pop() {
            members.push(c);
            let (i, k) = ((c / nz) as isize, (c % nz) as isize);
            for (di, dk) in [(-1, 0), (1, 0), (0, -1), (0, 1)] {
                let (a, b) = (i + di, k + dk);
                if a < 0 || b < 0 || a >= nx as isize || b >= nz as isize {
                    continue;
                }
                let n = a as usize * nz + b as usize;
                match top[n] {
                    Some((jn, true)) if jn == j && region_of[n] == usize::MAX => {
                        region_of[n] = id;
                        stack.push(n);
                    }
                    Some((jn, true)) if jn > j => trapped = false,
                    _ => {}
                }
            }
        }
        members.sort_unstable();
        let cells: Vec<[f64; 4]> = members
            .iter()
            .map(|&c| {
                let (i, k) = (c / nz, c % nz);
                [labels.axes[0][i], labels.axes[0][i + 1], labels.axes[2][k], labels.axes[2][k + 1]]
            })
            .collect();
        let area = cells.iter().map(|c| (c[1] - c[0]) * (c[3] - c[2])).sum();
        regions.push(TopRegion { y: labels.axes[1][j + 1], cells, area, trapped });
    }
    regions
}

/// The area-weighted centre of `region`.
pub(super) fn centroid(region: &TopRegion) -> (f64, f64) {
    let (mut sx, mut sz) = (0.0, 0.0);
    for c in &region.cells {
        let a = (c[1] - c[0]) * (c[3] - c[2]);
        sx += a * 0.5 * (c[0] + c[1]);
        sz += a * 0.5 * (c[2] + c[3]);
    }
    (sx / region.area, sz / region.area)
}

/// The side of the largest square centred on `centre` that lies wholly on `region`.
pub(super) fn fit(region: &TopRegion, centre: (f64, f64)) -> f64 {
    let covered = |h: f64| {
        let on: f64 = region
            .cells
            .iter()
            .map(|c| {
                let w = (c[1].min(centre.0 + h) - c[0].max(centre.0 - h)).max(0.0);
                let d = (c[3].min(centre.1 + h) - c[2].max(centre.1 - h)).max(0.0);
                w * d
            })
            .sum();
        on >= 4.0 * h * h * (1.0 - 1e-12)
    };
    let (mut lo, mut hi) = (0.0, region.cells.iter().map(|c| (c[1] - c[0]).max(c[3] - c[2])).sum::<f64>());
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if covered(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * lo
}

/// A square channel from the part's top up through the upper half: the sprue or a vent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// Its axis (x, z), m.
    pub centre: [f64; 2],
    /// Where it meets the part, m.
    pub bottom: f64,
    /// The widest square that fits on the part's top there, m.
    pub fit: f64,
    /// Its side: the setting, or `fit` where that is smaller, m.
    pub side: f64,
    /// Its faces, snapped onto the faces of the part's top they meet, m.
    pub x: [f64; 2],
    pub z: [f64; 2],
}

impl Channel {
    pub(super) fn new(region: &TopRegion, centre: (f64, f64), setting: f64) -> Channel {
        let fit = fit(region, centre);
        let side = setting.min(fit);
        let tol = 1e-9 * (centre.0.abs() + centre.1.abs() + side);
        let edge = |c: f64, sign: f64, k: usize| {
            let v = c + sign * 0.5 * side;
            region.cells.iter().flat_map(|r| [r[2 * k], r[2 * k + 1]]).find(|f| (f - v).abs() <= tol).unwrap_or(v)
        };
        Channel {
            centre: [centre.0, centre.1],
            bottom: region.y,
            fit,
            side,
            x: [edge(centre.0, -1.0, 0), edge(centre.0, 1.0, 0)],
            z: [edge(centre.1, -1.0, 1), edge(centre.1, 1.0, 1)],
        }
    }

    /// Take the faces of `column` (its [`Channel::column`], snapped).
    pub(super) fn snap_to(&mut self, column: &Aabb) {
        self.bottom = column.lo[1];
        self.x = [column.lo[0], column.hi[0]];
        self.z = [column.lo[2], column.hi[2]];
    }

    /// Its box, up to `top`.
    pub fn column(&self, top: f64) -> Aabb {
        Aabb { lo: [self.x[0], self.bottom, self.z[0]], hi: [self.x[1], top, self.z[1]] }
    }

    /// The channel of side `setting` on `region` that is widest (up to the setting), nearest
    /// `target` among equals.
    /// Channels that keep `clear` of every feature are preferred to those that do not.
    pub(super) fn best(region: &TopRegion, setting: f64, target: (f64, f64), clear: &Clearance) -> Option<Channel> {
        let mut best: Option<(Channel, bool, f64)> = None;
        for c in &region.cells {
            let centre = (0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3]));
            let ch = Channel::new(region, centre, setting);
            let ok = clear.admits(&ch);
            let d = (centre.0 - target.0).powi(2) + (centre.1 - target.1).powi(2);
            let better = match &best {
                None => true,
                Some((_, bok, _)) if ok != *bok => ok,
                Some((b, _, bd)) => ch.side > b.side * (1.0 + 1e-9) || (ch.side >= b.side * (1.0 - 1e-9) && d < *bd),
            };
            if better {
                best = Some((ch, ok, d));
            }
        }
        best.map(|(c, ..)| c).filter(|c| c.side > 0.0)
    }
}

/// The features of the upper half a sprue or vent must keep the printed-wall minimum from:
/// the cavity above the channel's bottom, the cores' sockets, the key pockets, and the
/// channels placed before it.
pub(super) struct Clearance {
    pub(super) features: Vec<Aabb>,
    pub(super) gap: f64,
}

impl Clearance {
    /// Whether `ch`'s column keeps `gap` from every feature that reaches above its bottom.
    pub(super) fn admits(&self, ch: &Channel) -> bool {
        let tol = 1e-12;
        self.features.iter().filter(|f| f.hi[1] > ch.bottom + tol).all(|f| {
            let dx = (f.lo[0] - ch.x[1]).max(ch.x[0] - f.hi[0]);
            let dz = (f.lo[2] - ch.z[1]).max(ch.z[0] - f.hi[2]);
            dx.max(dz) >= self.gap - tol
        })
    }

    /// `ch`'s column joins the features kept clear of.
    fn add(&mut self, ch: &Channel) {
        self.features.push(ch.column(f64::INFINITY));
    }
}

/// A trapped region at least this fraction of the largest one's area gets a sprue of its own
/// (each segment's top in a body, so that no segment fills only through its hitches).
pub const SPRUE_AREA: f64 = 0.25;

/// The sprues and vents: a sprue on the largest trapped region (nearest the middle among
/// equals; the first returned) and on every trapped region of at least [`SPRUE_AREA`] of its
/// area, each with a vent at the far end of its region when there is room; a vent on every
/// other trapped region. With `every`, every trapped region gets a sprue (the islands of a
/// bonded piece's bond face, which nothing inside the mold joins).
pub(super) fn channels(
    regions: &[TopRegion],
    s: &MoldSettings,
    clear: &mut Clearance,
    every: bool,
) -> Option<(Vec<Channel>, Vec<Channel>)> {
    let trapped: Vec<&TopRegion> = regions.iter().filter(|r| r.trapped).collect();
    let middle = |r: &TopRegion| r.cells.iter().map(|c| (0.5 * (c[0] + c[1])).abs()).fold(f64::INFINITY, f64::min);
    let main = trapped
        .iter()
        .copied()
        .max_by(|a, b| a.area.total_cmp(&b.area).then_with(|| middle(b).total_cmp(&middle(a))))?;
    let poured = |r: &TopRegion| every || std::ptr::eq(r, main) || r.area >= SPRUE_AREA * main.area;
    let first = Channel::best(main, s.sprue, centroid(main), clear)?;
    clear.add(&first);
    let mut sprues = vec![first];
    let mut vents = Vec::new();
    let mut poured_regions = vec![(main, first)];
    for r in trapped.iter().copied().filter(|r| !std::ptr::eq(*r, main) && poured(r)) {
        if let Some(sprue) = Channel::best(r, s.sprue, centroid(r), clear) {
            clear.add(&sprue);
            sprues.push(sprue);
            poured_regions.push((r, sprue));
        }
    }
    for (r, sprue) in poured_regions {
        if let Some(v) = far_vent(r, &sprue, s, clear) {
            clear.add(&v);
            vents.push(v);
        }
    }
    for r in trapped.iter().copied().filter(|r| !poured(r)) {
        if let Some(v) = Channel::best(r, s.vent, centroid(r), clear) {
            clear.add(&v);
            vents.push(v);
        }
    }
    Some((sprues, vents))
}

/// A vent at the far end of `region` from its `sprue` (the farthest place that keeps `clear`
/// of every feature), if there is one: air the silicone pushes across a flat top collects
/// there.
fn far_vent(region: &TopRegion, sprue: &Channel, s: &MoldSettings, clear: &Clearance) -> Option<Channel> {
    let d = |p: &(f64, f64)| (p.0 - sprue.centre[0]).powi(2) + (p.1 - sprue.centre[1]).powi(2);
    let mut centres: Vec<(f64, f64)> =
        region.cells.iter().map(|c| (0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3]))).collect();
    centres.sort_by(|a, b| d(b).total_cmp(&d(a)));
    centres.into_iter().map(|far| Channel::new(region, far, s.vent)).find(|v| v.side > 0.0 && clear.admits(v))
}

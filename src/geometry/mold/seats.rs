//! Self-locating cores (issue 13): every core sits in a *seat*, the part of the core that lies
//! in the mold (outside the cast part), `core_clearance` larger on every side across the
//! core's pull direction, and against a *stop*:
//!
//! * a tube core (an open void's) has a seat in each end wall it runs into; the socket floors
//!   are its stops along x (the +x end's floor `core_clearance` deeper, so the chain of cores
//!   has that much play along x), and a split pair bears face to face at its cut;
//! * the core of a closed void whose print goes down stands on the floor of its socket in the
//!   lower half (its stop); one whose print goes up runs through the upper half and hangs by a
//!   *head* on the block's top face (its stop). Either way its weight in the silicone (a PLA
//!   core is denser than the silicone) keeps it on its stop; a core that would float is
//!   refused. A closed void's core that is a straight bar of its print's section is a
//!   *pull-out* core: it leaves the cast part through its print hole and is used again.
//!
//! [`locate`] checks, on the mold's own boxes and before anything is written, that every core
//! is located: across its pull direction it can move exactly `core_clearance` each way, and
//! along it at most `core_clearance` towards its stop (the other way only where its weight
//! holds it down). The seats' gaps open onto the cavity, so the silicone fills them as flash;
//! it is counted in the silicone to mix.

use super::*;

/// Free travel beyond which a core counts as free in a direction (m): the check looks no
/// farther.
pub const FREE: f64 = 1e-3;

/// Density assumed for a printed core (PLA, or PVA for a lost core), kg/m³.
pub use super::cores::RHO_PLA as RHO_CORE;

/// How one core is held in the closed mold.
#[derive(Debug, Clone, PartialEq)]
pub struct CoreSeat {
    /// The core's part name.
    pub core: String,
    /// The axis it is pulled out along and its sense (out of the part).
    pub pull: (usize, f64),
    /// Pulled out and used again (a tube core, a pull-out core), or lost (dissolved or melted).
    pub reusable: bool,
    /// The seat in the mold: the core's boxes outside the part, grown by the clearance across
    /// the pull axis (and the +x end's floor deepened by it).
    pub seats: Vec<Aabb>,
    /// The head a core hanging from the upper half rests on the block's top face by.
    pub head: Option<Aabb>,
    /// The core's free travel in the closed mold, along −k and +k for each axis k, m (at most
    /// [`FREE`]), against the halves and every other part; filled in by [`locate`].
    pub travel: [[f64; 2]; 3],
    /// Whether its stop is below it and only its weight keeps it there (free upward).
    pub by_weight: bool,
}

impl CoreSeat {
    /// The seat's depth along the pull axis: from the nearest to the farthest end of its
    /// boxes (both end walls for a tube core held at both ends), m.
    pub fn depth(&self) -> f64 {
        let a = self.pull.0;
        let lo = self.seats.iter().map(|b| b.lo[a]).fold(f64::INFINITY, f64::min);
        let hi = self.seats.iter().map(|b| b.hi[a]).fold(f64::NEG_INFINITY, f64::max);
        (hi - lo).max(0.0)
    }

    /// The angle (rad) the clearance `c` lets the core tilt in its seat, and how far that moves
    /// its far end beyond the seat (with the play across, m), the core `length` long along its
    /// pull axis.
    pub fn tilt(&self, c: f64, length: f64) -> (f64, f64) {
        let d = self.depth().max(1e-12);
        let angle = (2.0 * c / d).atan();
        (angle, c + (length - d).max(0.0) * (2.0 * c / d))
    }
}

/// The seat of a core of `boxes`, pulled along axis `pull.0`, in the mold around the part
/// `envelope`: its boxes outside the part, grown by `c` across the pull axis; with `deepen`,
/// the box at the core's +pull end is also `c` longer there.
pub(super) fn seat(
    core: &str,
    boxes: &[Aabb],
    pull: (usize, f64),
    reusable: bool,
    envelope: &[Aabb],
    c: f64,
    deepen: bool,
) -> CoreSeat {
    let a = pull.0;
    let outside = merged(cells::material_cells(&[Part { positive: boxes.to_vec(), voids: envelope.to_vec() }]));
    let end = boxes.iter().map(|b| b.hi[a]).fold(f64::NEG_INFINITY, f64::max);
    let seats = outside
        .into_iter()
        .map(|mut b| {
            for k in (0..3).filter(|&k| k != a) {
                b.lo[k] -= c;
                b.hi[k] += c;
            }
            if deepen && b.hi[a] == end {
                b.hi[a] += c;
            }
            b
        })
        .collect();
    CoreSeat { core: core.to_string(), pull, reusable, seats, head: None, travel: [[0.0; 2]; 3], by_weight: false }
}

/// `boxes` with neighbours that share their extent on two axes and touch on the third merged,
/// until none do.
fn merged(mut boxes: Vec<Aabb>) -> Vec<Aabb> {
    loop {
        let mut joined = false;
        'outer: for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let (p, q) = (boxes[i], boxes[j]);
                for k in 0..3 {
                    let same = (0..3).filter(|&o| o != k).all(|o| p.lo[o] == q.lo[o] && p.hi[o] == q.hi[o]);
                    if same && (p.hi[k] == q.lo[k] || q.hi[k] == p.lo[k]) {
                        let mut m = p;
                        m.lo[k] = p.lo[k].min(q.lo[k]);
                        m.hi[k] = p.hi[k].max(q.hi[k]);
                        boxes[i] = m;
                        boxes.swap_remove(j);
                        joined = true;
                        break 'outer;
                    }
                }
            }
        }
        if !joined {
            return boxes;
        }
    }
}

/// The free travel of a core of `boxes` among `obstacles` (every other part), along −k and +k
/// for each axis k, at most [`FREE`]: how far it moves before a box of it meets material.
pub fn travel(boxes: &[Aabb], obstacles: &[Part]) -> [[f64; 2]; 3] {
    let Some(b) = bounding(boxes) else { return [[FREE; 2]; 3] };
    let window = Aabb { lo: b.lo.map(|v| v - FREE), hi: b.hi.map(|v| v + FREE) };
    let clip = |x: &Aabb| {
        let c =
            Aabb { lo: [0, 1, 2].map(|k| x.lo[k].max(window.lo[k])), hi: [0, 1, 2].map(|k| x.hi[k].min(window.hi[k])) };
        c.is_solid().then_some(c)
    };
    let near: Vec<Part> = obstacles
        .iter()
        .map(|p| Part {
            positive: p.positive.iter().filter_map(clip).collect(),
            voids: p.voids.iter().filter_map(clip).collect(),
        })
        .filter(|p| !p.positive.is_empty())
        .collect();
    let material = cells::material_cells(&near);
    const EPS: f64 = 1e-12;
    let mut out = [[FREE; 2]; 3];
    for (k, along) in out.iter_mut().enumerate() {
        for core in boxes {
            for m in &material {
                let across =
                    (0..3).filter(|&o| o != k).all(|o| m.lo[o] < core.hi[o] - EPS && core.lo[o] + EPS < m.hi[o]);
                if !across {
                    continue;
                }
                if m.lo[k] >= core.hi[k] - EPS {
                    along[1] = along[1].min((m.lo[k] - core.hi[k]).max(0.0));
                } else if m.hi[k] <= core.lo[k] + EPS {
                    along[0] = along[0].min((core.lo[k] - m.hi[k]).max(0.0));
                } else {
                    // Material inside the core: it cannot move at all.
                    *along = [0.0, 0.0];
                }
            }
        }
    }
    out
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Check that every core of `parts` (by `seats`) is located with the clearance `s.core_clearance`
/// (see the module doc), filling in each seat's travel; `rho`: the silicone's density. A
/// diagnostic at `span` naming the core for each one that is not.
pub(super) fn locate(
    name: &str,
    span: Span,
    parts: &[MoldPart],
    seats: &mut [CoreSeat],
    s: &MoldSettings,
    rho: f64,
) -> Vec<Error> {
    let c = s.core_clearance;
    let within = |t: f64| t <= c * (1.0 + 1e-6) + 1e-12;
    let mut errors = Vec::new();
    for seat in seats.iter_mut() {
        let Some(core) = parts.iter().find(|p| p.name == seat.core) else { continue };
        let others: Vec<Part> = parts.iter().filter(|p| p.name != seat.core).map(|p| p.boxes.clone()).collect();
        seat.travel = travel(&core.boxes.positive, &others);
        let fail = |why: String, hint: &str| {
            mold_error(
                at(s.spans.core_clearance, s, span),
                format!("core `{}` of `{name}` is not located: {why}", seat.core),
                "the core clearance",
                hint.to_string(),
            )
        };
        let a = seat.pull.0;
        for k in (0..3).filter(|&k| k != a) {
            for (side, sign) in [(0, "-"), (1, "+")] {
                let t = seat.travel[k][side];
                if !within(t) {
                    errors.push(fail(
                        format!(
                            "it can move {} mm along {sign}{} in the closed mold, more than its {} mm clearance",
                            crate::numbers::fixed(t * 1e3, 3),
                            AXES[k],
                            crate::numbers::fixed(c * 1e3, 3)
                        ),
                        "a core needs a seat in the mold across its pull direction: give its void a way out through solid silicone",
                    ));
                }
            }
        }
        let [down, up] = seat.travel[a];
        match (within(down), within(up)) {
            (true, true) => seat.by_weight = false,
            (true, false) if a == 1 && RHO_CORE > rho => seat.by_weight = true,
            (true, false) if a == 1 => errors.push(fail(
                format!(
                    "its stop is below it and only its weight holds it there, but a printed core ({RHO_CORE} kg/m^3) floats in \
                     this silicone ({rho} kg/m^3)"
                ),
                "print the core in a denser material, or weigh it down",
            )),
            _ => errors.push(fail(
                format!(
                    "nothing stops it along {} ({} mm free towards -{}, {} mm towards +{})",
                    AXES[a],
                    crate::numbers::fixed(down * 1e3, 3),
                    AXES[a],
                    crate::numbers::fixed(up * 1e3, 3),
                    AXES[a]
                ),
                "a core needs a stop along its pull direction: a socket floor, a head or the core it meets",
            )),
        }
    }
    errors
}

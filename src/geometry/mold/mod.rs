//! Two-part casting molds for a solved segment or body.
//!
//! The mold of a part (a segment, or a body of N segments) is built from the part's snapped
//! prism boxes, in the part's frame (y up, the bottom of the feet at y = 0):
//!
//! * **Block.** The bounding box of the part's material grown by `wall` on every side, cut in
//!   two by the horizontal *parting plane*. By default the plane runs through the middle of the
//!   widest horizontal slab of the part's outline (the positive prisms, whose voids the cores
//!   fill), preferring, whatever their size, slabs that every open void crosses; the spec may
//!   set it (`mold { parting = ...; }`). Either way it is checked: above the plane every vertical
//!   line meets the part (cores included) in one interval that starts at the plane, and below
//!   it likewise, so neither half has an undercut and both lift straight off.
//! * **Cores.** An open void (`open x`: the payload tube) is formed by a core that runs past
//!   the part's ends by `wall / 2` into sockets in both halves (the plane must cross it). A
//!   tube that narrows away from its widest section is split there into two cores, each pulled
//!   out of its own end. A closed void is formed by a *lost core* (printed in wax or a
//!   dissolvable filament) held by a square *print* of side `core_print` through the thinner of
//!   its top and bottom walls into a socket `wall / 2` deep; the print leaves a hole in that
//!   wall, listed to be sealed with silicone after demolding. Cores fit their sockets exactly
//!   (no clearance, so no silicone flashes into the sockets): a press fit. Every core is printed
//!   lying on its broadest side (its smallest extent up).
//! * **Sprues and vents.** The part's top surface is split into regions of equal height; every
//!   region no higher neighbour drains is a place air would be trapped. The largest such region
//!   gets the square pour sprue (`sprue`), and so does every region at least
//!   [`channels::SPRUE_AREA`] of its size (each segment's top in a body); every other region
//!   gets a square vent (`vent`), and each sprue's region one more at its far end. Each
//!   runs straight up through the upper half (narrowed where the region is narrower).
//! * **Registration keys.** Four conical pins (regular [`CONE_SIDES`]-gon frustums on square
//!   bosses of side `key`) stand on the lower half's parting face at the corners, outside the
//!   cavity; the upper half has matching square pockets and conical sockets, `clearance` larger
//!   on every side.
//!
//! Every part is a box solid from [`super::boolean`] (exact), with the cones stitched into the
//! faces of the bosses and pockets. Each part's mesh is checked (closed, 2-manifold, outward)
//! and its volume held to the boxes' and the frustums' exact volumes; the assembly is checked
//! on the cell decomposition of all its boxes: no two parts share volume, and the cavity left
//! in the block is exactly the cast part plus sprues and vents, one region reached from the
//! main sprue (beside the keys' small closed clearance gaps).

mod assembly;
mod bonded;
mod channels;
mod clamps;
mod contour;
mod cores;
mod field;
mod keys;
mod labels;
mod parts;
mod pins;
mod plane;
mod seats;
mod settings;
pub mod smooth;
mod walls;

pub use bonded::Bond;
pub use channels::Channel;
pub use clamps::BOLT_PITCH;
pub use cores::{slender_cores, Slender, CASTING_LOAD, E_PLA, E_STEEL};
pub use keys::{Frustum, PIN_BASE, PIN_TOP};
pub use parts::{Mold, MoldPart, Placement, PrintHole, Role};
pub use pins::{AnchorPin, GRIP};
pub use seats::{travel, CoreSeat, FREE, RHO_CORE};
pub use smooth::{smooth_molds, SmoothMold};
pub use walls::{Wall, OUTSIDE};

use assembly::assembly_check;
use channels::{channels, top_regions, Clearance};
use cores::{lost_cores, open_cores};
use keys::{keys, keys_fit};
use labels::{region_has, Labels, CORE, EMPTY, SILICONE};
use parts::{finish, Cones};
use plane::parting_plane;
use settings::check_settings;
use walls::{thin_wall_error, thinnest_wall, Feature};

use super::boolean::{self, Aabb, Part};
use super::mesh::Mesh;
use super::{cells, copy_shift};
use crate::diagnostic::{Error, ErrorKind, Span};
use crate::model::{MoldSettings, PrismValues, Segment};

/// Sides of the regular polygon that stands for a registration cone's circle.
pub const CONE_SIDES: usize = 32;

/// A prism box of the part with what the mold needs to know of it.
#[derive(Debug, Clone)]
pub(super) struct Piece {
    b: Aabb,
    positive: bool,
    open_x: bool,
    /// For file names: `cavity`, `foot_cavity_mz`, or `cavity_2` for copy 2 of a body.
    name: String,
    /// For messages: `cavity`, `foot_cavity[-z]`, or `cavity of copy 2`.
    label: String,
    /// The prism's declaration (an anchor's, for an anchor's hole).
    span: Span,
    /// For an SMA anchor's hole (a void of the part, formed by a pin): the axis and the
    /// direction it opens along.
    anchor: Option<(usize, f64)>,
}

/// Where a mold diagnostic points: the setting if the spec wrote it, else the mold block,
/// else the segment or body.
fn at(setting: Option<Span>, settings: &MoldSettings, fallback: Span) -> Span {
    setting.or(settings.spans.block).unwrap_or(fallback)
}

/// `e`, with a note on the body or segment molded when `e` points outside it (at a prism of a
/// body's segment).
fn in_part(e: Error, part: Span) -> Error {
    if part.start <= e.span.start && e.span.end <= part.end {
        e
    } else {
        e.related(part, "molding this")
    }
}

fn mold_error(span: Span, message: String, label: &str, hint: String) -> Error {
    Error::new(ErrorKind::Geometry, span, message).label(label.to_string()).hint(hint)
}

/// The mold of `count` copies of `seg` at design `x` (count 1: the segment itself), named
/// `name`, declared at `span`.
pub fn mold(
    name: &str,
    span: Span,
    seg: &Segment,
    x: &[f64],
    count: u32,
    settings: &MoldSettings,
) -> Result<Mold, Vec<Error>> {
    let copies = copies_of(seg, x, count);
    mold_copies(name, span, &copies, settings)
}

/// `count` (at least one) copies of `seg` at design `x`, centred on their body's middle.
fn copies_of<'a>(seg: &'a Segment, x: &'a [f64], count: u32) -> Vec<(&'a Segment, &'a [f64], f64)> {
    let count = count.max(1);
    (0..count).map(|i| (seg, x, copy_shift(i, count, seg.length))).collect()
}

/// The molds that cast `count` copies of `seg` at design `x` (see [`molds_copies`]).
pub fn molds(
    name: &str,
    span: Span,
    seg: &Segment,
    x: &[f64],
    count: u32,
    settings: &MoldSettings,
) -> Result<Vec<Mold>, Vec<Error>> {
    let copies = copies_of(seg, x, count);
    molds_copies(name, span, &copies, settings)
}

/// The molds that cast a body of copies `(segment, design, centre x)` (one copy: the segment
/// itself): where a bond plane opens its voids and the spec sets no `parting`, the molds of
/// its bottom and top pieces (see [`bonded`]), named `NAME.bottom` and `NAME.top`; else the
/// one two-part mold of [`mold_copies`].
pub fn molds_copies(
    name: &str,
    span: Span,
    copies: &[(&Segment, &[f64], f64)],
    settings: &MoldSettings,
) -> Result<Vec<Mold>, Vec<Error>> {
    let pieces = pieces_of(copies);
    let anchors: Vec<[f64; 2]> = copies
        .iter()
        .flat_map(|(seg, x, _)| super::anchors::layout(seg, &seg.prism_values(x)).anchors)
        .map(|a| a.hole.map_or([a.position[1]; 2], |h| [h.aabb.lo[1], h.aabb.hi[1]]))
        .collect();
    // Holes the anchors' layout could not place are not formed either.
    let declared: usize =
        copies.iter().map(|(seg, _, _)| seg.anchors.iter().filter(|a| a.hole.is_some()).count()).sum();
    let unplaced = declared.saturating_sub(pieces.iter().filter(|p| p.anchor.is_some()).count());
    let noted = |mut molds: Vec<Mold>| {
        if let Some(first) = molds.first_mut().filter(|_| unplaced > 0) {
            first.notes.push(format!(
                "{unplaced} SMA anchor hole(s) could not be placed on the design and are not formed by the mold"
            ));
        }
        molds
    };
    let rho = density(copies);
    let plane = if settings.parting.is_some() { None } else { bonded::bond_plane(&pieces, &anchors, settings) };
    let Some(y) = plane else {
        return build(name, span, &pieces, settings, rho, None).map(|m| noted(vec![m]));
    };
    let mut out = Vec::new();
    for (piece, turned) in [("bottom", false), ("top", true)] {
        let (side, bosses) = bonded::side(&pieces, y, turned);
        let bond = Bond { of: name.to_string(), piece, plane: y, turned };
        match build(&format!("{name}.{piece}"), span, &side, settings, rho, Some((bond, bosses))) {
            Ok(m) => out.push(m),
            Err(e) => {
                // The one closed mold, with a note why the part is not bonded.
                let mut m = build(name, span, &pieces, settings, rho, None)?;
                m.notes.push(format!(
                    "not cast as bonded halves at y = {} mm: the {piece} piece cannot be molded ({})",
                    crate::numbers::fixed(y * 1e3, 3),
                    e.first().map_or(String::new(), |e| e.message.clone())
                ));
                return Ok(noted(vec![m]));
            }
        }
    }
    Ok(noted(out))
}

/// The one two-part mold of a body of copies `(segment, design, centre x)` laid end to end
/// (one copy: the segment itself), named `name`, declared at `span`: the whole part in one
/// block, its closed voids formed by lost cores.
pub fn mold_copies(
    name: &str,
    span: Span,
    copies: &[(&Segment, &[f64], f64)],
    settings: &MoldSettings,
) -> Result<Mold, Vec<Error>> {
    build(name, span, &pieces_of(copies), settings, density(copies), None)
}

/// The silicone's density (the first copy's material), kg/m³.
fn density(copies: &[(&Segment, &[f64], f64)]) -> f64 {
    copies.first().map_or(0.0, |(seg, _, _)| seg.material.density)
}

/// The prism boxes of a body of copies, named for the mold's files and messages.
fn pieces_of(copies: &[(&Segment, &[f64], f64)]) -> Vec<Piece> {
    let values: Vec<Vec<PrismValues<f64>>> = copies.iter().map(|(seg, x, _)| seg.prism_values(x)).collect();
    let placed: Vec<(&[PrismValues<f64>], f64)> =
        values.iter().zip(copies).map(|(v, (_, _, dx))| (v.as_slice(), *dx)).collect();
    let boxes = super::snapped_boxes_placed(&placed);
    let several = copies.len() > 1;
    let owner: Vec<(usize, usize)> =
        values.iter().enumerate().flat_map(|(c, v)| (0..v.len()).map(move |p| (c, p))).collect();
    let mut pieces: Vec<Piece> = boxes
        .iter()
        .zip(&owner)
        .filter(|(b, _)| b.is_solid())
        .map(|(b, &(copy, p))| {
            let prism = &copies[copy].0.prisms[p];
            Piece {
                b: *b,
                positive: values[copy][p].sign > 0.0,
                open_x: prism.open_x,
                name: if several { format!("{}_{}", file_safe(&prism.name), copy + 1) } else { file_safe(&prism.name) },
                label: if several { format!("{} of copy {}", prism.name, copy + 1) } else { prism.name.clone() },
                span: prism.span,
                anchor: None,
            }
        })
        .collect();
    // The SMA anchors' holes, which pins through the mold wall form.
    let mut holes = Vec::new();
    for (copy, (seg, _, dx)) in copies.iter().enumerate() {
        let layout = super::anchors::layout(seg, &values[copy]);
        for (a, decl) in layout.anchors.iter().zip(&seg.anchors) {
            let Some(h) = a.hole else { continue };
            let b = Aabb {
                lo: [h.aabb.lo[0] + dx, h.aabb.lo[1], h.aabb.lo[2]],
                hi: [h.aabb.hi[0] + dx, h.aabb.hi[1], h.aabb.hi[2]],
            };
            holes.push(Piece {
                b,
                positive: false,
                open_x: false,
                name: if several { format!("{}_{}", file_safe(&a.name), copy + 1) } else { file_safe(&a.name) },
                label: if several { format!("{} of copy {}", a.name, copy + 1) } else { a.name.clone() },
                span: decl.span,
                anchor: Some((h.axis, h.outward)),
            });
        }
    }
    // Snapped onto the part's faces (the anchors' layout works on the unsnapped prisms).
    let fixed: Vec<Aabb> = pieces.iter().map(|p| p.b).collect();
    boolean::snap_onto(&fixed, &mut holes.iter_mut().map(|h| &mut h.b).collect::<Vec<_>>());
    pieces.extend(holes);
    pieces
}

/// A prism's name as part of a file name: `foot_cavity[-z]` → `foot_cavity_mz`.
fn file_safe(name: &str) -> String {
    name.replace("[-x-z]", "_mxmz").replace("[-x]", "_mx").replace("[-z]", "_mz").replace(['[', ']'], "_")
}

/// The two-part mold of `pieces`; with `bond`, of one piece of a bonded part, its parting
/// plane on the piece's bond face and the lid carrying `bosses` (the voids the bond opens).
fn build(
    name: &str,
    span: Span,
    pieces: &[Piece],
    s: &MoldSettings,
    rho: f64,
    bond: Option<(Bond, Vec<Aabb>)>,
) -> Result<Mold, Vec<Error>> {
    let bosses: Vec<Aabb> = bond.as_ref().map_or(Vec::new(), |(_, b)| b.clone());
    check_settings(name, span, s).map_err(|e| vec![e])?;
    let (anchor_holes, pieces): (Vec<Piece>, Vec<Piece>) = pieces.iter().cloned().partition(|p| p.anchor.is_some());
    let pieces = pieces.as_slice();
    let envelope: Vec<Aabb> = pieces.iter().filter(|p| p.positive).map(|p| p.b).collect();
    let Some(bounds) = bounding(&envelope) else {
        return Err(vec![mold_error(
            span,
            format!("`{name}` has no material to mold"),
            "this part",
            "add a positive prism".into(),
        )]);
    };
    let socket = 0.5 * s.wall;
    let voids: Vec<&Piece> = pieces.iter().filter(|p| !p.positive).collect();
    let part_volume =
        cells::measures(&[Part { positive: envelope.clone(), voids: voids.iter().map(|v| v.b).collect() }]).volume;

    // Cores of the open voids.
    let (mut open_cores, errors) = open_cores(name, span, pieces, &voids, &envelope, &bounds, socket);
    if !errors.is_empty() {
        return Err(errors);
    }
    // Lost cores of the closed voids, with their prints.
    let all_voids: Vec<Aabb> = voids.iter().map(|v| v.b).collect();
    let top = bounds.hi[1] + s.wall;
    let (mut lost, mut holes) = lost_cores(name, span, &voids, &all_voids, &envelope, s, (socket, top))?;
    // Every box the mold derives is snapped onto the part's faces (and onto each other), so
    // that no two faces end up a rounding apart (a sliver cell, degenerate triangles).
    let design: Vec<Aabb> = envelope.iter().chain(&all_voids).copied().collect();
    boolean::snap_onto(
        &design,
        &mut open_cores
            .iter_mut()
            .flat_map(|c| c.boxes.iter_mut())
            .chain(lost.iter_mut().flat_map(|(_, c)| c.iter_mut()))
            .chain(holes.iter_mut().map(|h| &mut h.hole))
            .collect::<Vec<_>>(),
    );

    // Each core's seat in the mold and its stop (a head for a core hanging from the upper half).
    let c = s.core_clearance;
    let mut core_seats = Vec::new();
    for core in &open_cores {
        let pull = if core.name.ends_with("_core_b") { (0, 1.0) } else { (0, -1.0) };
        let deepen = core.boxes.iter().any(|b| b.hi[0] > bounds.hi[0]);
        core_seats.push(seats::seat(&core.name, &core.boxes, pull, true, &envelope, c, deepen));
    }
    for ((core_name, core), hole) in lost.iter().zip(&holes) {
        let (void, print) = (core[0], core[1]);
        let up = hole.hole.lo[1] >= void.hi[1];
        // A straight bar of its print's section leaves through its print hole: a pull-out core.
        let straight = [0, 2].iter().all(|&k| print.lo[k] == void.lo[k] && print.hi[k] == void.hi[k]);
        let pull = if up { (1, 1.0) } else { (1, -1.0) };
        let mut seat = seats::seat(core_name, core, pull, straight, &envelope, c, false);
        if up {
            let grow = c + s.printed_wall;
            seat.head = Some(Aabb {
                lo: [print.lo[0] - grow, top, print.lo[2] - grow],
                hi: [print.hi[0] + grow, top + socket, print.hi[2] + grow],
            });
        }
        core_seats.push(seat);
    }
    {
        let placed: Vec<Aabb> = design
            .iter()
            .chain(open_cores.iter().flat_map(|c| &c.boxes))
            .chain(lost.iter().flat_map(|(_, c)| c))
            .copied()
            .collect();
        boolean::snap_onto(
            &placed,
            &mut core_seats.iter_mut().flat_map(|c| c.seats.iter_mut().chain(c.head.iter_mut())).collect::<Vec<_>>(),
        );
    }
    let seat_boxes: Vec<Aabb> = core_seats.iter().flat_map(|c| c.seats.iter().copied()).collect();
    let heads: Vec<Aabb> = core_seats.iter().filter_map(|c| c.head).collect();

    // The parting plane.
    let core_boxes: Vec<Aabb> = open_cores
        .iter()
        .flat_map(|c| c.boxes.iter().copied())
        .chain(lost.iter().flat_map(|(_, c)| c.clone()))
        .collect();
    let occupied: Vec<Aabb> = envelope.iter().copied().chain(core_boxes.iter().copied()).collect();
    let open_ranges: Vec<(String, [f64; 2])> =
        open_cores.iter().map(|c| (c.name.clone(), [c.boxes[0].lo[1], c.boxes[0].hi[1]])).collect();
    let parting = match &bond {
        None => parting_plane(name, span, s, &envelope, &occupied, &open_ranges).map_err(|e| vec![e])?,
        Some((b, _)) => {
            // A print up through the lid is the lid's: the piece's tray ends at the plane.
            let filled: Vec<Aabb> = occupied
                .iter()
                .chain(&bosses)
                .map(|x| Aabb { lo: x.lo, hi: [x.hi[0], x.hi[1].min(b.plane), x.hi[2]] })
                .filter(Aabb::is_solid)
                .collect();
            bonded::check_tray(b, span, &filled).map_err(|e| vec![e])?;
            b.plane
        }
    };

    // The block and its halves.
    let block = Aabb { lo: [0, 1, 2].map(|k| bounds.lo[k] - s.wall), hi: [0, 1, 2].map(|k| bounds.hi[k] + s.wall) };
    let mut lower_box = block;
    lower_box.hi[1] = parting;
    let mut upper_box = block;
    upper_box.lo[1] = parting;

    // Sprue and vents.
    let covered: Vec<Aabb> = core_boxes.iter().chain(&bosses).copied().collect();
    let tops = top_regions(&envelope, &all_voids, &covered);
    // The pins of the SMA anchors' holes, through the wall band (the bolts keep clear of them).
    let (pins, pin_notes) = pins::anchor_pins(&anchor_holes, &occupied, &block, parting, bond.is_some(), s);
    let pin_boxes: Vec<Aabb> = pins.iter().flat_map(|p| p.boxes.iter().copied()).collect();
    let mut clear = Clearance {
        features: envelope
            .iter()
            .chain(&core_boxes)
            .chain(&seat_boxes)
            .chain(&heads)
            .copied()
            .chain(keys(&bounds, parting, s).iter().map(|k| k.pocket))
            .chain(clamps::bolt_holes(&bounds, &block, s, &pin_boxes))
            .chain(pin_boxes.iter().copied())
            .collect(),
        gap: s.printed_wall,
    };
    let Some((mut sprue_channels, mut vent_channels)) = channels(&tops, s, &mut clear, bond.is_some()) else {
        return Err(vec![mold_error(
            at(s.spans.sprue, s, span),
            format!("`{name}` has no top surface to pour into"),
            "this part",
            "the sprue needs an upward face of the part".into(),
        )]);
    };

    let mut sprues: Vec<Aabb> = sprue_channels.iter().map(|c| c.column(block.hi[1])).collect();
    let mut vents: Vec<Aabb> = vent_channels.iter().map(|v| v.column(block.hi[1])).collect();
    let fixed: Vec<Aabb> =
        design.iter().chain(&core_boxes).chain(&seat_boxes).chain(&heads).chain(&bosses).copied().collect();
    // The bolt holes with them: a vent and a bolt hole computed from different roundings can
    // share a face coordinate but for 1e-16 m (a sliver on the top face, degenerate triangles).
    let mut bolts = clamps::bolt_holes(&bounds, &block, s, &pin_boxes);
    boolean::snap_onto(
        &fixed,
        &mut sprues
            .iter_mut()
            .chain(vents.iter_mut())
            .chain(bolts.iter_mut())
            .chain([&mut lower_box, &mut upper_box])
            .collect::<Vec<_>>(),
    );
    for (c, b) in sprue_channels.iter_mut().chain(vent_channels.iter_mut()).zip(sprues.iter().chain(&vents)) {
        c.snap_to(b);
    }
    let (parting, block) = (lower_box.hi[1], Aabb { lo: lower_box.lo, hi: upper_box.hi });

    // Registration keys at the four corners of the wall band.
    let mut keys = keys(&bounds, parting, s);
    // A key beside a bonded piece's bond face can come within a rounding of the part's faces,
    // or of a sprue's, a vent's or a bolt hole's.
    let placed: Vec<Aabb> = fixed.iter().chain(&sprues).chain(&vents).chain(&bolts).copied().collect();
    boolean::snap_onto(&placed, &mut keys.iter_mut().flat_map(|k| [&mut k.boss, &mut k.pocket]).collect::<Vec<_>>());
    keys_fit(name, span, &keys, parting, block.hi[1], s).map_err(|e| vec![e])?;

    let cut: Vec<Aabb> = envelope
        .iter()
        .copied()
        .chain(core_boxes.iter().copied())
        .chain(seat_boxes.iter().copied())
        .chain(bolts.iter().copied())
        .chain(pin_boxes.iter().copied())
        .collect();
    let lower = Part {
        positive: std::iter::once(lower_box).chain(keys.iter().map(|k| k.boss)).collect(),
        voids: cut.iter().chain(&bosses).copied().collect(),
    };
    let upper = Part {
        positive: std::iter::once(upper_box).chain(bosses.iter().copied()).collect(),
        voids: cut
            .iter()
            .copied()
            .chain(sprues.iter().copied())
            .chain(vents.iter().copied())
            .chain(keys.iter().map(|k| k.pocket))
            .collect(),
    };
    let mut parts = Vec::new();
    let flat_up = |b: &Aabb, up: usize, sign: f64| Placement::laid_flat(up, sign, b);
    let pin_cones = Cones { pins: keys.iter().map(|k| k.pin).collect(), pin_half: 0.5 * s.key, ..Cones::none() };
    parts.push(finish("lower", span, Role::Lower, lower, pin_cones, flat_up(&lower_box, 1, 1.0))?);
    let socket_cones = Cones {
        sockets: keys.iter().map(|k| k.socket).collect(),
        socket_half: 0.5 * s.key + s.clearance,
        ..Cones::none()
    };
    parts.push(finish("upper", span, Role::Upper, upper, socket_cones, flat_up(&upper_box, 1, -1.0))?);
    for core in &open_cores {
        let b = bounding(&core.boxes).expect("a core has boxes");
        let (up, sign) = broadest_down(&b);
        let part = Part { positive: core.boxes.clone(), voids: Vec::new() };
        parts.push(finish(&core.name, span, Role::Core, part, Cones::none(), flat_up(&b, up, sign))?);
    }
    for ((core_name, core), seat) in lost.iter().zip(&core_seats[open_cores.len()..]) {
        let boxes: Vec<Aabb> = core.iter().copied().chain(seat.head).collect();
        let b = bounding(&boxes).expect("a core has boxes");
        let (up, sign) = broadest_down(&b);
        let part = Part { positive: boxes, voids: Vec::new() };
        parts.push(finish(core_name, span, Role::LostCore, part, Cones::none(), flat_up(&b, up, sign))?);
    }

    for pin in &pins {
        let b = bounding(&pin.boxes).expect("a pin has boxes");
        let (up, sign) = broadest_down(&b);
        let part = Part { positive: pin.boxes.clone(), voids: Vec::new() };
        parts.push(finish(&pin.name, span, Role::Pin, part, Cones::none(), flat_up(&b, up, sign))?);
    }

    let cast_volume = part_volume
        - holes.iter().map(|h| volume(&h.hole)).sum::<f64>()
        - pins.iter().map(|p| volume(&p.hole)).sum::<f64>();
    // The voids of the part as cast: the prisms' and the anchors' holes the pins form.
    let cast_voids: Vec<Aabb> = all_voids.iter().copied().chain(pins.iter().map(|p| p.hole)).collect();
    let channel_volume =
        cells::measures(&[Part { positive: sprues.iter().chain(&vents).copied().collect(), voids: envelope.clone() }])
            .volume;
    // The halves' thinnest printed walls and the cast part's thinnest silicone, before
    // anything is written.
    let mut features = features(pieces, &open_cores, &lost, &sprues, &vents, &keys, &bolts);
    features.extend(
        core_seats
            .iter()
            .flat_map(|c| c.seats.iter().map(|b| Feature { name: format!("the seat of core `{}`", c.core), b: *b })),
    );
    features
        .extend(pins.iter().flat_map(|p| {
            p.boxes.iter().map(|b| Feature { name: format!("the pin of anchor `{}`", p.anchor), b: *b })
        }));
    let printed_walls: Vec<(String, Wall)> = parts
        .iter()
        .filter(|p| matches!(p.role, Role::Lower | Role::Upper))
        .filter_map(|p| {
            let cones = p.sockets.iter().map(Frustum::bounds);
            let cut: Vec<Aabb> = p.boxes.voids.iter().copied().chain(cones).collect();
            Some((p.name.clone(), thinnest_wall(&p.boxes.positive, &cut, &features)?))
        })
        .collect();
    // The cores' thinnest sections (bars the size of their voids: reported, not held to the
    // printed-wall minimum).
    let core_sections: Vec<(String, Wall)> = parts
        .iter()
        .filter(|p| matches!(p.role, Role::Core | Role::LostCore | Role::Pin))
        .filter_map(|p| Some((p.name.clone(), thinnest_wall(&p.boxes.positive, &[], &[])?)))
        .collect();
    let mut thin: Vec<Error> = printed_walls
        .iter()
        .filter(|(_, wall)| wall.thickness < s.printed_wall * (1.0 - 1e-9))
        .map(|(part, wall)| thin_wall_error(name, span, part, wall, s))
        .collect();
    let void_features: Vec<Feature> = voids
        .iter()
        .map(|v| Feature { name: format!("void `{}`", v.label), b: v.b })
        .chain(pins.iter().map(|p| Feature { name: format!("the hole of anchor `{}`", p.anchor), b: p.hole }))
        .collect();
    let silicone_wall = thinnest_wall(&envelope, &cast_voids, &void_features);
    if let Some(wall) = silicone_wall.as_ref().filter(|w| w.thickness < s.silicone_feature * (1.0 - 1e-9)) {
        thin.push(walls::thin_silicone_error(name, span, pieces, wall, s));
    }
    if !thin.is_empty() {
        return Err(thin);
    }
    // Every core located in its seat, before anything is written.
    let unlocated = seats::locate(name, span, &parts, &mut core_seats, s, rho);
    if !unlocated.is_empty() {
        return Err(unlocated);
    }
    let cores_and_design: Vec<Aabb> = envelope.iter().chain(&core_boxes).copied().collect();
    let seat_volume = cells::measures(&[Part { positive: seat_boxes.clone(), voids: cores_and_design }]).volume;
    let mold = Mold {
        name: name.to_string(),
        settings: s.clone(),
        parting,
        parting_from_spec: s.parting.is_some(),
        block,
        envelope: envelope.clone(),
        bounds,
        parts,
        sprues,
        vents,
        sprue_channels,
        vent_channels,
        key_pockets: keys.iter().map(|k| k.pocket).collect(),
        bolt_holes: bolts.clone(),
        print_holes: holes,
        anchor_pins: pins,
        printed_walls,
        core_sections,
        silicone_wall,
        part_volume,
        cast_volume,
        channel_volume,
        core_seats,
        seat_volume,
        bond: bond.map(|(b, _)| b),
        notes: pin_notes,
        smooth: None,
    };
    assembly_check(&mold, &envelope, &cast_voids, span).map_err(|e| vec![e])?;
    Ok(mold)
}

/// The features cut from the mold parts, named for the printed-wall diagnostics, the most
/// specific first: the sprues, vents and key pockets, the cores (their sockets), then the
/// cavity of each prism.
fn features(
    pieces: &[Piece],
    open_cores: &[cores::OpenCore],
    lost: &[cores::LostCore],
    sprues: &[Aabb],
    vents: &[Aabb],
    keys: &[keys::Key],
    bolts: &[Aabb],
) -> Vec<Feature> {
    let numbered = |what: &str, i: usize, n: usize| if n > 1 { format!("{what} {}", i + 1) } else { what.to_string() };
    let mut out = Vec::new();
    for (i, b) in sprues.iter().enumerate() {
        out.push(Feature { name: numbered("the sprue", i, sprues.len()), b: *b });
    }
    for (i, b) in vents.iter().enumerate() {
        out.push(Feature { name: numbered("the vent", i, vents.len()), b: *b });
    }
    for (i, k) in keys.iter().enumerate() {
        out.push(Feature { name: format!("registration key {}", i + 1), b: k.pocket });
        out.push(Feature { name: format!("registration key {}", i + 1), b: k.socket.bounds() });
    }
    for (i, b) in bolts.iter().enumerate() {
        out.push(Feature { name: format!("bolt hole {}", i + 1), b: *b });
    }
    for c in open_cores {
        out.extend(c.boxes.iter().map(|b| Feature { name: format!("core `{}`", c.name), b: *b }));
    }
    for (core, boxes) in lost {
        for (i, b) in boxes.iter().enumerate() {
            let name = if i == 0 { format!("core `{core}`") } else { format!("the print of core `{core}`") };
            out.push(Feature { name, b: *b });
        }
    }
    for p in pieces.iter().filter(|p| p.positive) {
        out.push(Feature { name: format!("the cavity of prism `{}`", p.label), b: p.b });
    }
    out
}

/// The axis of `b`'s smallest extent, pointing up: a core lies on its broadest side.
fn broadest_down(b: &Aabb) -> (usize, f64) {
    let extent = |k: usize| b.hi[k] - b.lo[k];
    let up = (0..3).min_by(|&i, &j| extent(i).total_cmp(&extent(j)).then(j.cmp(&i))).unwrap_or(1);
    (up, 1.0)
}

fn volume(b: &Aabb) -> f64 {
    (0..3).map(|k| (b.hi[k] - b.lo[k]).max(0.0)).product()
}

/// Cross-section area normal to x.
fn section(b: &Aabb) -> f64 {
    (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2])
}

fn bounding(boxes: &[Aabb]) -> Option<Aabb> {
    let first = *boxes.first()?;
    Some(boxes.iter().fold(first, |mut acc, b| {
        for k in 0..3 {
            acc.lo[k] = acc.lo[k].min(b.lo[k]);
            acc.hi[k] = acc.hi[k].max(b.hi[k]);
        }
        acc
    }))
}

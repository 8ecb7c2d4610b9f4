//! Two-part casting molds for a solved segment or body.
//!
//! The mold of a part (a segment, or a body of N segments) is built from the part's snapped
//! prism boxes, in the part's frame (y up, the bottom of the feet at y = 0):
//!
//! * **Block.** The bounding box of the part's material grown by `wall` on every side, cut in
//!   two by the horizontal *parting plane*. By default the plane runs through the middle of the
//!   widest horizontal slab of the part (the slab of largest cross-section; among equals, one
//!   that every open void crosses). Either way it is checked: above the plane every vertical
//!   line meets the part (cores included) in one interval that starts at the plane, and below
//!   it likewise, so neither half has an undercut and both lift straight off.
//! * **Cores.** An open void (`open x`: the payload tube) is formed by a core that runs past
//!   the part's ends by `wall / 2` into sockets in both halves (the plane must cross it). A
//!   tube that narrows away from its widest section is split there into two cores, each pulled
//!   out of its own end. A closed void is formed by a *lost core* (printed in wax or a
//!   dissolvable filament) held by a square *print* of side `core_print` through the thinner of
//!   its top and bottom walls into a socket `wall / 2` deep; the print leaves a hole in that
//!   wall, listed to be sealed with silicone after demolding.
//! * **Sprue and vents.** The part's top surface is split into regions of equal height; every
//!   region no higher neighbour drains is a place air would be trapped. The largest such region
//!   gets the square pour sprue (`sprue`), every other one a square vent (`vent`), each running
//!   straight up through the upper half (narrowed where the region is narrower).
//! * **Registration keys.** Four conical pins (regular [`CONE_SIDES`]-gon frustums on square
//!   bosses of side `key`) stand on the lower half's parting face at the corners, outside the
//!   cavity; the upper half has matching square pockets and conical sockets, `clearance` larger
//!   on every side.
//!
//! Every part is a box solid from [`super::boolean`] (exact), with the cones stitched into the
//! faces of the bosses and pockets. Each part's mesh is checked (closed, 2-manifold, outward)
//! and its volume held to the boxes' and the frustums' exact volumes; the assembly is checked
//! on the cell decomposition of all its boxes: no two parts share volume, and the cavity left
//! in the block is exactly the cast part plus sprue and vents, one region reached from the
//! sprue.

use super::boolean::{self, Aabb, Part};
use super::mesh::Mesh;
use super::{cells, check, copy_shift, mass};
use crate::diagnostic::{Error, ErrorKind, Span};
use crate::model::{MoldSettings, Segment};

/// Sides of the regular polygon that stands for a registration cone's circle.
pub const CONE_SIDES: usize = 32;
/// The smallest margin kept between a key's socket and the cavity or the block's edge, m.
pub const KEY_MARGIN: f64 = 0.5e-3;
/// Relative agreement required between a part's mesh volume and its exact volume.
const AGREEMENT: f64 = 1e-9;

/// What a mold part is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Below the parting plane; carries the pins.
    Lower,
    /// Above the parting plane; carries the sockets, sprue and vents.
    Upper,
    /// A removable core of an open void.
    Core,
    /// A lost core of a closed void, with its print.
    LostCore,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Lower => "lower",
            Role::Upper => "upper",
            Role::Core => "core",
            Role::LostCore => "lost core",
        }
    }
}

/// A regular [`CONE_SIDES`]-gon frustum about a vertical axis: radius `r0` (to its corners) at
/// `y0`, `r1` at `y1 > y0`; corner `i` at angle `2π i / CONE_SIDES` from +x towards +z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    pub centre: [f64; 2],
    pub y0: f64,
    pub y1: f64,
    pub r0: f64,
    pub r1: f64,
}

impl Frustum {
    /// Exact volume of the polygonal frustum.
    pub fn volume(&self) -> f64 {
        let area = |r: f64| 0.5 * CONE_SIDES as f64 * r * r * (std::f64::consts::TAU / CONE_SIDES as f64).sin();
        let (a0, a1) = (area(self.r0), area(self.r1));
        (self.y1 - self.y0) / 3.0 * (a0 + a1 + (a0 * a1).sqrt())
    }

    fn corner(&self, i: usize, top: bool) -> [f64; 3] {
        let a = std::f64::consts::TAU * i as f64 / CONE_SIDES as f64;
        let (r, y) = if top { (self.r1, self.y1) } else { (self.r0, self.y0) };
        [self.centre[0] + r * a.cos(), y, self.centre[1] + r * a.sin()]
    }
}

/// A proper rotation by a signed permutation of the axes plus a shift: print coordinate `i`
/// is `sign[i] · model[axis[i]] + offset[i]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub axis: [usize; 3],
    pub sign: [f64; 3],
    pub offset: [f64; 3],
}

impl Placement {
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|i| self.sign[i] * p[self.axis[i]] + self.offset[i])
    }

    /// The 4×4 matrix (row-major) taking model coordinates to print coordinates.
    pub fn matrix(&self) -> [[f64; 4]; 4] {
        let mut m = [[0.0; 4]; 4];
        for i in 0..3 {
            m[i][self.axis[i]] = self.sign[i];
            m[i][3] = self.offset[i];
        }
        m[3][3] = 1.0;
        m
    }

    /// The rotation that puts model axis `up` (with `sign`) along print z, then the shift
    /// that centres `bounds` on the print bed's origin in x and y and stands it on z = 0.
    fn laid_flat(up: usize, sign: f64, bounds: &Aabb) -> Placement {
        // Right-handed: (x, y, z) -> (x, -z, y) puts +y up; (x, z, -y) puts -y up;
        // (x, y, z) itself puts +z up; (x, -y, -z) puts -z up; (y, z, x) / (-y, z, -x)... for x.
        let (axis, s) = match (up, sign > 0.0) {
            (1, true) => ([0, 2, 1], [1.0, -1.0, 1.0]),
            (1, false) => ([0, 2, 1], [1.0, 1.0, -1.0]),
            (2, true) => ([0, 1, 2], [1.0, 1.0, 1.0]),
            (2, false) => ([0, 1, 2], [1.0, -1.0, -1.0]),
            (_, true) => ([1, 2, 0], [1.0, 1.0, 1.0]),
            (_, false) => ([1, 2, 0], [-1.0, 1.0, -1.0]),
        };
        let mut p = Placement { axis, sign: s, offset: [0.0; 3] };
        let (a, b) = (p.apply(bounds.lo), p.apply(bounds.hi));
        let lo = [0, 1, 2].map(|i| a[i].min(b[i]));
        let hi = [0, 1, 2].map(|i| a[i].max(b[i]));
        p.offset = [-0.5 * (lo[0] + hi[0]), -0.5 * (lo[1] + hi[1]), -lo[2]];
        p
    }
}

/// One printable part of a mold.
#[derive(Debug, Clone)]
pub struct MoldPart {
    /// `lower`, `upper`, or the core's name (`core_void_core`, `cavity_2_core`, ...).
    pub name: String,
    pub role: Role,
    /// Its boxes, in the part's frame.
    pub boxes: Part,
    /// Cones added (the pins of the lower half).
    pub pins: Vec<Frustum>,
    /// Cones cut (the sockets of the upper half).
    pub sockets: Vec<Frustum>,
    /// The checked mesh, in the part's frame (assembled), m.
    pub mesh: Mesh,
    /// From the part's frame to the print bed.
    pub placement: Placement,
    /// m³
    pub volume: f64,
}

impl MoldPart {
    /// The mesh laid flat on the print bed.
    pub fn flat_mesh(&self) -> Mesh {
        Mesh {
            vertices: self.mesh.vertices.iter().map(|&v| self.placement.apply(v)).collect(),
            triangles: self.mesh.triangles.clone(),
        }
    }
}

/// A hole a core's print leaves in the part's wall, to seal after demolding.
#[derive(Debug, Clone, PartialEq)]
pub struct PrintHole {
    /// The closed void it reaches.
    pub void: String,
    pub hole: Aabb,
}

/// The mold of one segment or body.
#[derive(Debug, Clone)]
pub struct Mold {
    /// The segment's or body's name.
    pub name: String,
    pub settings: MoldSettings,
    /// Height of the parting plane, m.
    pub parting: f64,
    /// Whether the spec set the plane.
    pub parting_from_spec: bool,
    pub block: Aabb,
    /// The part's positive prism boxes (what the halves are cut by, with the cores).
    pub envelope: Vec<Aabb>,
    /// The bounding box of [`Mold::envelope`].
    pub bounds: Aabb,
    /// Lower half, upper half, then the cores.
    pub parts: Vec<MoldPart>,
    pub sprue: Aabb,
    pub vents: Vec<Aabb>,
    pub sprue_channel: Channel,
    pub vent_channels: Vec<Channel>,
    /// The registration keys' pockets in the upper half (each holds a boss and its gap).
    pub key_pockets: Vec<Aabb>,
    pub print_holes: Vec<PrintHole>,
    /// The designed part's volume (voids cut), m³.
    pub part_volume: f64,
    /// The part as cast: the design minus the print holes, m³.
    pub cast_volume: f64,
    /// Sprue and vents above the part, m³.
    pub channel_volume: f64,
}

impl Mold {
    /// Silicone to mix, m³: the cast part plus what fills the sprue and vents.
    pub fn silicone_volume(&self) -> f64 {
        self.cast_volume + self.channel_volume
    }
}

/// A prism box of the part with what the mold needs to know of it.
#[derive(Debug, Clone)]
struct Piece {
    b: Aabb,
    positive: bool,
    open_x: bool,
    /// For file names: `cavity`, `foot_cavity_mz`, or `cavity_2` for copy 2 of a body.
    name: String,
    /// For messages: `cavity`, `foot_cavity[-z]`, or `cavity of copy 2`.
    label: String,
    /// The prism's declaration.
    span: Span,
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
    let values = seg.prism_values(x);
    let count = count.max(1);
    let mut boxes: Vec<Aabb> = (0..count)
        .flat_map(|i| {
            let shift = copy_shift(i, count, seg.length);
            values.iter().map(move |v| Aabb::of_prism(v).translated([shift, 0.0, 0.0]))
        })
        .collect();
    boolean::snap(&mut boxes);
    let pieces: Vec<Piece> = boxes
        .iter()
        .enumerate()
        .filter(|(_, b)| b.is_solid())
        .map(|(n, b)| {
            let (copy, p) = (n / values.len().max(1), n % values.len().max(1));
            let prism = &seg.prisms[p];
            Piece {
                b: *b,
                positive: values[p].sign > 0.0,
                open_x: prism.open_x,
                name: if count > 1 {
                    format!("{}_{}", file_safe(&prism.name), copy + 1)
                } else {
                    file_safe(&prism.name)
                },
                label: if count > 1 { format!("{} of copy {}", prism.name, copy + 1) } else { prism.name.clone() },
                span: prism.span,
            }
        })
        .collect();
    build(name, span, &pieces, settings)
}

/// A prism's name as part of a file name: `foot_cavity[-z]` → `foot_cavity_mz`.
fn file_safe(name: &str) -> String {
    name.replace("[-x-z]", "_mxmz").replace("[-x]", "_mx").replace("[-z]", "_mz").replace(['[', ']'], "_")
}

fn build(name: &str, span: Span, pieces: &[Piece], s: &MoldSettings) -> Result<Mold, Vec<Error>> {
    check_settings(name, span, s).map_err(|e| vec![e])?;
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
    let (open_cores, errors) = open_cores(name, span, pieces, &voids, &envelope, &bounds, socket);
    if !errors.is_empty() {
        return Err(errors);
    }
    // Lost cores of the closed voids, with their prints.
    let all_voids: Vec<Aabb> = voids.iter().map(|v| v.b).collect();
    let mut lost = Vec::new();
    let mut holes = Vec::new();
    let mut errors = Vec::new();
    for v in voids.iter().filter(|v| !v.open_x) {
        match lost_core(v, &envelope, &all_voids, s, socket) {
            Ok((core, hole)) => {
                lost.push((format!("{}_core", v.name), core));
                holes.push(PrintHole { void: v.name.clone(), hole });
            }
            Err(why) => errors.push(in_part(
                mold_error(
                    v.span,
                    format!("the closed void `{}` of `{name}` cannot be held by a core print: {why}", v.label),
                    "this void",
                    "a lost core needs a straight vertical path of material from the void to the outside; open \
                     the void (`open x`) or move it"
                        .into(),
                ),
                span,
            )),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }

    // The parting plane.
    let core_boxes: Vec<Aabb> = open_cores
        .iter()
        .flat_map(|c| c.boxes.iter().copied())
        .chain(lost.iter().flat_map(|(_, c)| c.clone()))
        .collect();
    let occupied: Vec<Aabb> = envelope.iter().copied().chain(core_boxes.iter().copied()).collect();
    let open_ranges: Vec<(String, [f64; 2])> =
        open_cores.iter().map(|c| (c.name.clone(), [c.boxes[0].lo[1], c.boxes[0].hi[1]])).collect();
    let parting = match s.parting {
        Some(y) => y,
        None => widest_plane(&envelope, &open_ranges),
    };
    let parting_span = at(s.spans.parting, s, span);
    if let Err(why) = check_plane(parting, &occupied, &open_ranges) {
        return Err(vec![mold_error(
            parting_span,
            format!("the parting plane of `{name}` at y = {:.4} mm {why}", parting * 1e3),
            "the parting plane",
            if s.parting.is_some() {
                "choose a height where every vertical line meets the part in one piece above and one below the plane \
                 (e.g. through its widest section), or leave `parting` out to let softbot choose"
                    .into()
            } else {
                "these prisms cannot be cast in a two-part mold split horizontally: set `mold { parting = ...; }`, \
                 or change the layout"
                    .into()
            },
        )]);
    }

    // The block and its halves.
    let block = Aabb { lo: [0, 1, 2].map(|k| bounds.lo[k] - s.wall), hi: [0, 1, 2].map(|k| bounds.hi[k] + s.wall) };
    let mut lower_box = block;
    lower_box.hi[1] = parting;
    let mut upper_box = block;
    upper_box.lo[1] = parting;

    // Sprue and vents.
    let tops = top_regions(&envelope, &all_voids, &core_boxes);
    let Some((sprue_channel, vent_channels)) = channels(&tops, s) else {
        return Err(vec![mold_error(
            at(s.spans.sprue, s, span),
            format!("`{name}` has no top surface to pour into"),
            "this part",
            "the sprue needs an upward face of the part".into(),
        )]);
    };

    let sprue = sprue_channel.column(block.hi[1]);
    let vents: Vec<Aabb> = vent_channels.iter().map(|v| v.column(block.hi[1])).collect();

    // Registration keys at the four corners of the wall band.
    let keys = keys(&bounds, parting, s);
    let key_top = keys.iter().map(|k| k.socket.y1).fold(f64::NEG_INFINITY, f64::max);
    if key_top + KEY_MARGIN > block.hi[1] {
        return Err(vec![mold_error(
            at(s.spans.key, s, span),
            format!(
                "the registration sockets of `{name}` reach y = {:.3} mm, through the top of the upper half at {:.3} mm",
                key_top * 1e3,
                block.hi[1] * 1e3
            ),
            "the key",
            format!("use a smaller `key` or a thicker `wall` (the sockets need {:.3} mm)", (key_top - parting + KEY_MARGIN) * 1e3),
        )]);
    }

    let cut: Vec<Aabb> = envelope.iter().copied().chain(core_boxes.iter().copied()).collect();
    let lower =
        Part { positive: std::iter::once(lower_box).chain(keys.iter().map(|k| k.boss)).collect(), voids: cut.clone() };
    let upper = Part {
        positive: vec![upper_box],
        voids: cut
            .iter()
            .copied()
            .chain(std::iter::once(sprue))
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
        let (up, sign) = core.up;
        let part = Part { positive: core.boxes.clone(), voids: Vec::new() };
        parts.push(finish(&core.name, span, Role::Core, part, Cones::none(), flat_up(&b, up, sign))?);
    }
    for ((core_name, core), hole) in lost.iter().zip(&holes) {
        let b = bounding(core).expect("a core has boxes");
        // The print up.
        let sign = if hole.hole.lo[1] >= core[0].hi[1] { 1.0 } else { -1.0 };
        let part = Part { positive: core.clone(), voids: Vec::new() };
        parts.push(finish(core_name, span, Role::LostCore, part, Cones::none(), flat_up(&b, 1, sign))?);
    }

    let cast_volume = part_volume - holes.iter().map(|h| volume(&h.hole)).sum::<f64>();
    let channel_volume = cells::measures(&[Part {
        positive: std::iter::once(sprue).chain(vents.iter().copied()).collect(),
        voids: envelope.clone(),
    }])
    .volume;
    let mold = Mold {
        name: name.to_string(),
        settings: s.clone(),
        parting,
        parting_from_spec: s.parting.is_some(),
        block,
        envelope: envelope.clone(),
        bounds,
        parts,
        sprue,
        vents,
        sprue_channel,
        vent_channels,
        key_pockets: keys.iter().map(|k| k.pocket).collect(),
        print_holes: holes,
        part_volume,
        cast_volume,
        channel_volume,
    };
    assembly_check(&mold, &envelope, &all_voids).map_err(|why| {
        vec![Error::new(ErrorKind::Geometry, span, format!("internal error building the mold of `{name}`: {why}"))
            .label("here")
            .hint("this is a bug in softbot's mold stage; please report it with the spec")]
    })?;
    Ok(mold)
}

fn check_settings(name: &str, span: Span, s: &MoldSettings) -> Result<(), Error> {
    let positive = [
        ("wall", s.wall, s.spans.wall),
        ("key", s.key, s.spans.key),
        ("sprue", s.sprue, s.spans.sprue),
        ("vent", s.vent, s.spans.vent),
        ("core_print", s.core_print, s.spans.core_print),
    ];
    for (setting, v, sp) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(mold_error(
                at(sp, s, span),
                format!("the mold of `{name}` needs a positive `{setting}`, not {} mm", v * 1e3),
                "here",
                format!("set `{setting}` to a positive length"),
            ));
        }
    }
    if !(s.clearance.is_finite() && s.clearance >= 0.0) {
        return Err(mold_error(
            at(s.spans.clearance, s, span),
            format!("the mold of `{name}` needs a clearance of at least 0 mm, not {} mm", s.clearance * 1e3),
            "here",
            "a key's socket is its pin grown by the clearance".into(),
        ));
    }
    let needed = s.key + 2.0 * s.clearance + 2.0 * KEY_MARGIN;
    if needed > s.wall {
        return Err(mold_error(
            at(s.spans.wall.or(s.spans.key), s, span),
            format!("a {} mm mold wall cannot hold the {} mm registration keys of `{name}`", s.wall * 1e3, s.key * 1e3),
            "the mold wall",
            format!(
                "the key, its clearance on both sides and a {} mm margin each side need {:.3} mm: make `wall` at least \
                 that, or `key` at most {:.3} mm",
                KEY_MARGIN * 1e3,
                needed * 1e3,
                (s.wall - 2.0 * s.clearance - 2.0 * KEY_MARGIN) * 1e3
            ),
        ));
    }
    Ok(())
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

/// A labelled cell decomposition of some boxes: the distinct face coordinates per axis, and
/// for each cell a label computed from its centre.
struct Labels {
    axes: [Vec<f64>; 3],
    n: [usize; 3],
    label: Vec<u8>,
}

/// Cell labels.
const EMPTY: u8 = 0;
const SILICONE: u8 = 1;
const CORE: u8 = 2;

impl Labels {
    /// Cells of `material` (positives), `voids` cut from them (cores), `cores` (outside or
    /// inside), with `extra` boxes contributing coordinates only.
    fn new(material: &[Aabb], voids: &[Aabb], cores: &[Aabb], extra: &[Aabb]) -> Labels {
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

    fn at(&self, i: usize, j: usize, k: usize) -> u8 {
        self.label[(i * self.n[1] + j) * self.n[2] + k]
    }

    /// The cell index range `[a, b)` along axis `k` covered by `[lo, hi]`.
    fn range(&self, k: usize, lo: f64, hi: f64) -> (usize, usize) {
        let find = |v: f64| self.axes[k].binary_search_by(|c| c.total_cmp(&v)).unwrap_or_else(|i| i);
        (find(lo), find(hi))
    }

    fn size(&self, k: usize, i: usize) -> f64 {
        self.axes[k][i + 1] - self.axes[k][i]
    }
}

/// A removable core of open voids.
struct OpenCore {
    name: String,
    /// Along x, from its cut face (or its −x end) outward.
    boxes: Vec<Aabb>,
    /// The model axis and direction that is up when it is printed.
    up: (usize, f64),
}

/// The cores of the open voids: chains of open voids touching end to end, run out past the
/// part's ends by `socket`, split at their widest section when they narrow outward.
fn open_cores(
    name: &str,
    span: Span,
    pieces: &[Piece],
    voids: &[&Piece],
    envelope: &[Aabb],
    bounds: &Aabb,
    socket: f64,
) -> (Vec<OpenCore>, Vec<Error>) {
    let open: Vec<&Piece> = voids.iter().copied().filter(|v| v.open_x).collect();
    let mut group_of: Vec<usize> = (0..open.len()).collect();
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    let overlap_yz = |a: &Aabb, b: &Aabb| (1..3).all(|k| a.lo[k] < b.hi[k] && b.lo[k] < a.hi[k]);
    for a in 0..open.len() {
        for b in a + 1..open.len() {
            let (p, q) = (&open[a].b, &open[b].b);
            let touch = p.hi[0] == q.lo[0] || q.hi[0] == p.lo[0] || (p.lo[0] < q.hi[0] && q.lo[0] < p.hi[0]);
            if touch && overlap_yz(p, q) {
                let (ra, rb) = (root(&mut group_of, a), root(&mut group_of, b));
                group_of[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut groups: Vec<Vec<&Piece>> = Vec::new();
    let mut index_of = std::collections::BTreeMap::new();
    for (i, v) in open.iter().enumerate() {
        let r = root(&mut group_of, i);
        let g = *index_of.entry(r).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(*v);
    }
    let mut cores = Vec::new();
    let mut errors = Vec::new();
    let labels = Labels::new(envelope, &voids.iter().map(|v| v.b).collect::<Vec<_>>(), &[], &[]);
    for mut group in groups {
        group.sort_by(|a, b| a.b.lo[0].total_cmp(&b.b.lo[0]));
        let first = group[0].name.clone();
        let error = |why: String, hint: &str| {
            let label = &group[0].label;
            let e = mold_error(
                group[0].span,
                format!("the open void `{label}` of `{name}` {why}"),
                "this void",
                hint.to_string(),
            );
            in_part(e, span)
        };
        // A chain: each box starts where the previous ends.
        if group.windows(2).any(|w| w[0].b.hi[0] != w[1].b.lo[0]) {
            errors.push(error(
                "overlaps another open void along x: its core would not be one bar".into(),
                "make the open voids meet end to end",
            ));
            continue;
        }
        let mut boxes: Vec<Aabb> = group.iter().map(|v| v.b).collect();
        // Nothing may close the tube between its ends and the part's.
        let ends = [
            Aabb {
                lo: [bounds.lo[0], boxes[0].lo[1], boxes[0].lo[2]],
                hi: [boxes[0].lo[0], boxes[0].hi[1], boxes[0].hi[2]],
            },
            {
                let l = boxes[boxes.len() - 1];
                Aabb { lo: [l.hi[0], l.lo[1], l.lo[2]], hi: [bounds.hi[0], l.hi[1], l.hi[2]] }
            },
        ];
        if let Some(end) = ends.iter().find(|e| e.is_solid() && region_has(&labels, e, SILICONE)) {
            let closer =
                pieces.iter().find(|p| p.positive && (0..3).all(|k| p.b.lo[k] < end.hi[k] && end.lo[k] < p.b.hi[k]));
            errors.push(error(
                format!(
                    "does not open at the part's ends: {} closes it",
                    closer.map_or("material".to_string(), |p| format!("prism `{}`", p.label))
                ),
                "an open void's core must slide out of the part's end; remove what closes it, or make the void closed",
            ));
            continue;
        }
        boxes[0].lo[0] = bounds.lo[0] - socket;
        let last = boxes.len() - 1;
        boxes[last].hi[0] = bounds.hi[0] + socket;
        // Widest section, and nesting outward from it.
        let widest = boxes.iter().map(section).fold(0.0, f64::max);
        let run: Vec<usize> = (0..boxes.len()).filter(|&i| section(&boxes[i]) >= widest * (1.0 - 1e-12)).collect();
        let (a, b) = (run[0], run[run.len() - 1]);
        let contains =
            |outer: &Aabb, inner: &Aabb| (1..3).all(|k| outer.lo[k] <= inner.lo[k] && inner.hi[k] <= outer.hi[k]);
        let nested = (a..b).all(|i| contains(&boxes[a], &boxes[i + 1]) && contains(&boxes[i + 1], &boxes[a]))
            && (0..a).all(|i| contains(&boxes[i + 1], &boxes[i]))
            && (b..last).all(|i| contains(&boxes[i], &boxes[i + 1]));
        if !nested {
            errors.push(error(
                "narrows and widens again along x: no core can be pulled out of it".into(),
                "a payload tube must shrink away from its widest section (the paper's ordering constraint); cast \
                 the segments of a body separately if their tubes step at the joints",
            ));
            continue;
        }
        if boxes.iter().all(|c| section(c) >= widest * (1.0 - 1e-12)) {
            // A straight bar lies on its broadest face.
            let b = bounding(&boxes).expect("a core has boxes");
            let up = if b.hi[1] - b.lo[1] <= b.hi[2] - b.lo[2] { (1, 1.0) } else { (2, 1.0) };
            cores.push(OpenCore { name: format!("{first}_core"), boxes, up });
        } else {
            let cut = 0.5 * (boxes[a].lo[0] + boxes[b].hi[0]);
            let mut left = Vec::new();
            let mut right = Vec::new();
            for c in &boxes {
                if c.lo[0] < cut {
                    let mut l = *c;
                    l.hi[0] = l.hi[0].min(cut);
                    left.push(l);
                }
                if c.hi[0] > cut {
                    let mut r = *c;
                    r.lo[0] = r.lo[0].max(cut);
                    right.push(r);
                }
            }
            // Each piece listed from its cut face outward, and printed standing on it.
            left.reverse();
            cores.push(OpenCore { name: format!("{first}_core_a"), boxes: left, up: (0, -1.0) });
            cores.push(OpenCore { name: format!("{first}_core_b"), boxes: right, up: (0, 1.0) });
        }
    }
    (cores, errors)
}

/// Whether any cell of `region` has label `what`.
fn region_has(labels: &Labels, region: &Aabb, what: u8) -> bool {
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

/// The lost core of closed void `v`: the void plus a square print through the thinner of its
/// top and bottom walls, `socket` into the mold; and the hole the print leaves in the wall.
fn lost_core(
    v: &Piece,
    envelope: &[Aabb],
    voids: &[Aabb],
    s: &MoldSettings,
    socket: f64,
) -> Result<(Vec<Aabb>, Aabb), String> {
    let b = v.b;
    // The print's span on axis k: centred on the void, the void's own faces where it is as
    // wide (so faces meet exactly).
    let span_on = |k: usize| -> [f64; 2] {
        if s.core_print >= b.hi[k] - b.lo[k] {
            [b.lo[k], b.hi[k]]
        } else {
            let c = 0.5 * (b.lo[k] + b.hi[k]);
            [c - 0.5 * s.core_print, c + 0.5 * s.core_print]
        }
    };
    let (px, pz) = (span_on(0), span_on(2));
    let all = bounding(envelope).expect("material");
    let column = Aabb { lo: [px[0], all.lo[1] - 1.0, pz[0]], hi: [px[1], all.hi[1] + 1.0, pz[1]] };
    let labels = Labels::new(envelope, voids, &[], &[column]);
    let (i0, i1) = labels.range(0, column.lo[0], column.hi[0]);
    let (k0, k1) = labels.range(2, column.lo[2], column.hi[2]);
    let slab = |j: usize| -> Option<u8> {
        let mut kinds = (i0..i1).flat_map(|i| (k0..k1).map(move |k| (i, k))).map(|(i, k)| labels.at(i, j, k));
        let first = kinds.next()?;
        kinds.all(|c| c == first).then_some(first)
    };
    let (jt, _) = labels.range(1, b.hi[1], b.hi[1]);
    let (jb, _) = labels.range(1, b.lo[1], b.lo[1]);
    // Up from the void's top: slabs of silicone until the outside.
    let walk = |mut j: isize, step: isize| -> Option<f64> {
        while j >= 0 && (j as usize) < labels.n[1] {
            match slab(j as usize) {
                Some(SILICONE) => j += step,
                Some(EMPTY) => return Some(labels.axes[1][if step > 0 { j as usize } else { j as usize + 1 }]),
                _ => return None,
            }
        }
        Some(labels.axes[1][if step > 0 { labels.n[1] } else { 0 }])
    };
    let up = walk(jt as isize, 1).map(|y| (y - b.hi[1], y));
    let down = walk(jb as isize - 1, -1).map(|y| (b.lo[1] - y, y));
    let footprint = |lo: f64, hi: f64| Aabb { lo: [px[0], lo, pz[0]], hi: [px[1], hi, pz[1]] };
    match (up, down) {
        (Some((du, yu)), d) if d.map_or(true, |(dd, _)| du <= dd) => {
            Ok((vec![b, footprint(b.hi[1], yu + socket)], footprint(b.hi[1], yu)))
        }
        (_, Some((_, yd))) => Ok((vec![b, footprint(yd - socket, b.lo[1])], footprint(yd, b.lo[1]))),
        _ => Err("material above and below it is not solid silicone all the way out".into()),
    }
}

/// The default parting plane: the middle of the widest horizontal slab of `envelope`
/// (preferring slabs every open core crosses).
fn widest_plane(envelope: &[Aabb], open: &[(String, [f64; 2])]) -> f64 {
    let labels = Labels::new(envelope, &[], &[], &[]);
    let mut best: Option<(f64, bool, f64)> = None;
    for j in 0..labels.n[1] {
        let mut area = 0.0;
        for i in 0..labels.n[0] {
            for k in 0..labels.n[2] {
                if labels.at(i, j, k) == SILICONE {
                    area += labels.size(0, i) * labels.size(2, k);
                }
            }
        }
        let mid = 0.5 * (labels.axes[1][j] + labels.axes[1][j + 1]);
        let crosses = open.iter().all(|(_, [lo, hi])| *lo < mid && mid < *hi);
        let better = match best {
            None => true,
            Some((a, c, _)) => (crosses && !c) || (crosses == c && area > a * (1.0 + 1e-12)),
        };
        if better {
            best = Some((area, crosses, mid));
        }
    }
    best.map_or(0.0, |(_, _, y)| y)
}

/// Why plane `y` does not split `occupied` (part and cores) into two halves without
/// undercuts, if it does not.
fn check_plane(y: f64, occupied: &[Aabb], open: &[(String, [f64; 2])]) -> Result<(), String> {
    let b = bounding(occupied).expect("material");
    if !(b.lo[1] < y && y < b.hi[1]) {
        return Err(format!("misses the part, which spans y = {:.4} .. {:.4} mm", b.lo[1] * 1e3, b.hi[1] * 1e3));
    }
    let labels = Labels::new(occupied, &[], &[], &[]);
    if labels.axes[1].iter().any(|&c| (c - y).abs() <= boolean::SNAP * b.hi[1].abs().max(1e-3)) {
        return Err("lies on a face of the part: the halves would meet on it".into());
    }
    if let Some((n, [lo, hi])) = open.iter().find(|(_, [lo, hi])| !(*lo < y && y < *hi)) {
        return Err(format!(
            "does not cross core `{n}` (y = {:.4} .. {:.4} mm): the core's ends would be locked in one half",
            lo * 1e3,
            hi * 1e3
        ));
    }
    let jp = labels.axes[1].partition_point(|&c| c < y) - 1;
    for i in 0..labels.n[0] {
        for k in 0..labels.n[2] {
            let filled: Vec<usize> = (0..labels.n[1]).filter(|&j| labels.at(i, j, k) != EMPTY).collect();
            let (Some(&a), Some(&z)) = (filled.first(), filled.last()) else { continue };
            let one_piece = z - a + 1 == filled.len();
            if !one_piece || jp < a || jp > z {
                let x = 0.5 * (labels.axes[0][i] + labels.axes[0][i + 1]);
                let zc = 0.5 * (labels.axes[2][k] + labels.axes[2][k + 1]);
                return Err(format!(
                    "leaves an undercut at (x, z) = ({:.4}, {:.4}) mm: there the part {} ",
                    x * 1e3,
                    zc * 1e3,
                    if one_piece {
                        format!(
                            "spans y = {:.4} .. {:.4} mm, clear of the plane",
                            labels.axes[1][a] * 1e3,
                            labels.axes[1][z + 1] * 1e3
                        )
                    } else {
                        "is in several pieces along the vertical".to_string()
                    }
                )
                .trim_end()
                .to_string());
            }
        }
    }
    Ok(())
}

/// A region of the part's top surface at one height.
#[derive(Debug, Clone)]
struct TopRegion {
    y: f64,
    /// Its columns' xz rectangles.
    cells: Vec<[f64; 4]>,
    area: f64,
    /// No higher silicone neighbour drains it.
    trapped: bool,
}

/// The part's top surface, by region of equal height.
fn top_regions(envelope: &[Aabb], voids: &[Aabb], cores: &[Aabb]) -> Vec<TopRegion> {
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
fn centroid(region: &TopRegion) -> (f64, f64) {
    let (mut sx, mut sz) = (0.0, 0.0);
    for c in &region.cells {
        let a = (c[1] - c[0]) * (c[3] - c[2]);
        sx += a * 0.5 * (c[0] + c[1]);
        sz += a * 0.5 * (c[2] + c[3]);
    }
    (sx / region.area, sz / region.area)
}

/// The side of the largest square centred on `centre` that lies wholly on `region`.
fn fit(region: &TopRegion, centre: (f64, f64)) -> f64 {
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
    fn new(region: &TopRegion, centre: (f64, f64), setting: f64) -> Channel {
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

    /// Its box, up to `top`.
    pub fn column(&self, top: f64) -> Aabb {
        Aabb { lo: [self.x[0], self.bottom, self.z[0]], hi: [self.x[1], top, self.z[1]] }
    }

    /// The channel of side `setting` on `region` that is widest (up to the setting), nearest
    /// `target` among equals.
    fn best(region: &TopRegion, setting: f64, target: (f64, f64)) -> Option<Channel> {
        let mut best: Option<(Channel, f64)> = None;
        for c in &region.cells {
            let centre = (0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3]));
            let ch = Channel::new(region, centre, setting);
            let d = (centre.0 - target.0).powi(2) + (centre.1 - target.1).powi(2);
            let better = match &best {
                None => true,
                Some((b, bd)) => ch.side > b.side * (1.0 + 1e-9) || (ch.side >= b.side * (1.0 - 1e-9) && d < *bd),
            };
            if better {
                best = Some((ch, d));
            }
        }
        best.map(|(c, _)| c).filter(|c| c.side > 0.0)
    }
}

/// The sprue on the largest trapped region (nearest the middle among equals), a vent on
/// every other, and one at the far end of the sprue's own region when there is room.
fn channels(regions: &[TopRegion], s: &MoldSettings) -> Option<(Channel, Vec<Channel>)> {
    let trapped: Vec<&TopRegion> = regions.iter().filter(|r| r.trapped).collect();
    let middle = |r: &TopRegion| r.cells.iter().map(|c| (0.5 * (c[0] + c[1])).abs()).fold(f64::INFINITY, f64::min);
    let sprue_region = trapped
        .iter()
        .copied()
        .max_by(|a, b| a.area.total_cmp(&b.area).then_with(|| middle(b).total_cmp(&middle(a))))?;
    let sprue = Channel::best(sprue_region, s.sprue, centroid(sprue_region))?;
    let mut vents = Vec::new();
    // The far end of the sprue's region, if a vent there stays clear of the sprue.
    let far = sprue_region.cells.iter().map(|c| (0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3]))).max_by(|a, b| {
        let d = |p: &(f64, f64)| (p.0 - sprue.centre[0]).powi(2) + (p.1 - sprue.centre[1]).powi(2);
        d(a).total_cmp(&d(b))
    })?;
    let v = Channel::new(sprue_region, far, s.vent);
    let apart = (v.centre[0] - sprue.centre[0]).abs().max((v.centre[1] - sprue.centre[1]).abs());
    if v.side > 0.0 && apart >= 0.5 * (v.side + sprue.side) + s.vent {
        vents.push(v);
    }
    for r in trapped.iter().filter(|r| !std::ptr::eq(**r, sprue_region)) {
        vents.extend(Channel::best(r, s.vent, centroid(r)));
    }
    Some((sprue, vents))
}

/// One registration key: the boss and pin on the lower half, the pocket and socket in the
/// upper.
#[derive(Debug, Clone, Copy)]
struct Key {
    boss: Aabb,
    pin: Frustum,
    pocket: Aabb,
    socket: Frustum,
}

fn keys(bounds: &Aabb, parting: f64, s: &MoldSettings) -> Vec<Key> {
    let (k, c) = (s.key, s.clearance);
    let xs = [bounds.lo[0] - 0.5 * s.wall, bounds.hi[0] + 0.5 * s.wall];
    let zs = [bounds.lo[2] - 0.5 * s.wall, bounds.hi[2] + 0.5 * s.wall];
    let mut out = Vec::new();
    for &x in &xs {
        for &z in &zs {
            let square = |half: f64, y1: f64| Aabb { lo: [x - half, parting, z - half], hi: [x + half, y1, z + half] };
            let boss = square(0.5 * k, parting + 0.5 * k);
            let pocket = square(0.5 * k + c, parting + 0.5 * k + c);
            let pin =
                Frustum { centre: [x, z], y0: boss.hi[1], y1: boss.hi[1] + 0.75 * k, r0: 0.35 * k, r1: 0.175 * k };
            let socket = Frustum {
                centre: [x, z],
                y0: pocket.hi[1],
                y1: pocket.hi[1] + 0.75 * k,
                r0: pin.r0 + c,
                r1: pin.r1 + c,
            };
            out.push(Key { boss, pin, pocket, socket });
        }
    }
    out
}

/// Mesh a part's boxes, stitch in its cones, and check it.
struct Cones {
    pins: Vec<Frustum>,
    /// Half the side of a pin's boss.
    pin_half: f64,
    sockets: Vec<Frustum>,
    /// Half the side of a socket's pocket.
    socket_half: f64,
}

impl Cones {
    fn none() -> Cones {
        Cones { pins: Vec::new(), pin_half: 0.0, sockets: Vec::new(), socket_half: 0.0 }
    }
}

fn finish(
    name: &str,
    span: Span,
    role: Role,
    boxes: Part,
    cones: Cones,
    placement: Placement,
) -> Result<MoldPart, Vec<Error>> {
    let internal = |why: String| {
        vec![Error::new(ErrorKind::Geometry, span, format!("internal error meshing mold part `{name}`: {why}"))
            .label("here")
            .hint("this is a bug in softbot's mold stage; please report it with the spec")]
    };
    let Cones { pins, pin_half, sockets, socket_half } = cones;
    let mut mesh = boolean::solid(std::slice::from_ref(&boxes));
    for f in &pins {
        stitch(&mut mesh, f, pin_half, true).map_err(internal)?;
    }
    for f in &sockets {
        stitch(&mut mesh, f, socket_half, false).map_err(internal)?;
    }
    compact(&mut mesh);
    check::check(&mesh).map_err(|d| internal(format!("the mesh is not a valid solid: {d}")))?;
    let exact = cells::measures(std::slice::from_ref(&boxes)).volume + pins.iter().map(Frustum::volume).sum::<f64>()
        - sockets.iter().map(Frustum::volume).sum::<f64>();
    let measured = mass::mass_properties(&mesh).mass;
    if (measured - exact).abs() > AGREEMENT * exact {
        return Err(internal(format!("its mesh encloses {} mm^3, its shapes {} mm^3", measured * 1e9, exact * 1e9)));
    }
    Ok(MoldPart { name: name.to_string(), role, boxes, pins, sockets, mesh, placement, volume: exact })
}

/// Replace the square face the frustum `f` stands on (a boss's top when `pin`, facing up; a
/// pocket's ceiling otherwise, facing down) by the frustum: the ring between the square's
/// outline and the frustum's base, its sides, and its top.
fn stitch(mesh: &mut Mesh, f: &Frustum, half: f64, pin: bool) -> Result<(), String> {
    let y = f.y0;
    let eps = 1e-9 * half.max(y.abs());
    let on_plane = |v: &[f64; 3]| (v[1] - y).abs() <= eps;
    // The face: triangles on the plane within the square around the axis.
    let reach = |v: &[f64; 3]| (v[0] - f.centre[0]).abs().max((v[2] - f.centre[1]).abs());
    let triangles: Vec<usize> = (0..mesh.triangles.len())
        .filter(|&t| {
            let c = mesh.corners(t);
            c.iter().all(on_plane)
                && {
                    let n = mesh.normal(t);
                    (n[1] > 0.5) == pin && n[1].abs() > 0.5
                }
                && c.iter().all(|v| reach(v) <= half + eps)
        })
        .collect();
    if triangles.is_empty() {
        return Err("no face for a key's cone".into());
    }
    if f.r0 >= half {
        return Err("a cone wider than its face".into());
    }
    // The outline: every vertex on the square's boundary, by angle.
    let keep: std::collections::BTreeSet<usize> = triangles.iter().copied().collect();
    let mut outline: Vec<u32> = Vec::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if keep.contains(&t) {
            continue;
        }
        for &v in tri {
            let p = mesh.vertices[v as usize];
            if on_plane(&p) && (reach(&p) - half).abs() <= eps && !outline.contains(&v) {
                outline.push(v);
            }
        }
    }
    let angle = |p: [f64; 3]| (p[2] - f.centre[1]).atan2(p[0] - f.centre[0]);
    let start = outline
        .iter()
        .copied()
        .min_by(|&a, &b| angle(mesh.vertices[a as usize]).total_cmp(&angle(mesh.vertices[b as usize])))
        .ok_or("a key's face has no outline")?;
    let a0 = angle(mesh.vertices[start as usize]);
    let phi = |p: [f64; 3]| (angle(p) - a0).rem_euclid(std::f64::consts::TAU);
    outline.sort_by(|&a, &b| phi(mesh.vertices[a as usize]).total_cmp(&phi(mesh.vertices[b as usize])));
    let mut triangles_out: Vec<[u32; 3]> = Vec::new();
    let base0 = mesh.vertices.len() as u32;
    for i in 0..CONE_SIDES {
        mesh.vertices.push(f.corner(i, false));
    }
    let top0 = mesh.vertices.len() as u32;
    for i in 0..CONE_SIDES {
        mesh.vertices.push(f.corner(i, true));
    }
    // The inner ring by angle from the outline's start.
    let mut ring: Vec<u32> = (0..CONE_SIDES as u32).map(|i| base0 + i).collect();
    ring.sort_by(|&a, &b| phi(mesh.vertices[a as usize]).total_cmp(&phi(mesh.vertices[b as usize])));
    let (m, n) = (outline.len(), ring.len());
    let phi_of = |list: &[u32], i: usize, verts: &[[f64; 3]]| {
        phi(verts[list[i % list.len()] as usize]) + if i >= list.len() { std::f64::consts::TAU } else { 0.0 }
    };
    let (mut i, mut j) = (0usize, 0usize);
    while i < m || j < n {
        let advance_outer = if i == m {
            false
        } else if j == n {
            true
        } else {
            let verts = &mesh.vertices;
            (phi_of(&outline, i + 1, verts) - phi_of(&ring, j, verts)).abs()
                < (phi_of(&ring, j + 1, verts) - phi_of(&outline, i, verts)).abs()
        };
        let (a, b) = (outline[i % m], ring[j % n]);
        if advance_outer {
            triangles_out.push([a, b, outline[(i + 1) % m]]);
            i += 1;
        } else {
            triangles_out.push([a, b, ring[(j + 1) % n]]);
            j += 1;
        }
    }
    // Orient the ring: facing up on a pin's boss, down under a pocket.
    let want_up = pin;
    for t in triangles_out.iter_mut() {
        let n = crate::geometry::mesh::cross_of(t.map(|v| mesh.vertices[v as usize]));
        if (n[1] > 0.0) != want_up {
            t.swap(1, 2);
        }
    }
    // Sides and top: outward from the axis on a pin, towards it in a socket.
    for i in 0..CONE_SIDES as u32 {
        let i1 = (i + 1) % CONE_SIDES as u32;
        let (b0, b1, t0, t1) = (base0 + i, base0 + i1, top0 + i, top0 + i1);
        for mut t in [[b0, t0, b1], [b1, t0, t1]] {
            let c = t.map(|v| mesh.vertices[v as usize]);
            let n = crate::geometry::mesh::cross_of(c);
            let m = [0, 2].map(|k| (c[0][k] + c[1][k] + c[2][k]) / 3.0);
            let radial = (m[0] - f.centre[0]) * n[0] + (m[1] - f.centre[1]) * n[2];
            if (radial > 0.0) != pin {
                t.swap(1, 2);
            }
            triangles_out.push(t);
        }
    }
    for i in 1..CONE_SIDES as u32 - 1 {
        let mut t = [top0, top0 + i, top0 + i + 1];
        let n = crate::geometry::mesh::cross_of(t.map(|v| mesh.vertices[v as usize]));
        if (n[1] > 0.0) != pin {
            t.swap(1, 2);
        }
        triangles_out.push(t);
    }
    let mut t = 0;
    mesh.triangles.retain(|_| {
        let drop = keep.contains(&t);
        t += 1;
        !drop
    });
    mesh.triangles.extend(triangles_out);
    Ok(())
}

/// Drop unused vertices, keeping the order of the rest.
fn compact(mesh: &mut Mesh) {
    let mut used = vec![false; mesh.vertices.len()];
    for t in &mesh.triangles {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut new_index = vec![u32::MAX; mesh.vertices.len()];
    let mut vertices = Vec::new();
    for (i, v) in mesh.vertices.iter().enumerate() {
        if used[i] {
            new_index[i] = vertices.len() as u32;
            vertices.push(*v);
        }
    }
    for t in mesh.triangles.iter_mut() {
        *t = t.map(|v| new_index[v as usize]);
    }
    mesh.vertices = vertices;
}

/// The assembly's checks on the cell decomposition of every box: no two parts share a cell
/// (the cones stay within their pockets); the block's cells that no part holds are exactly
/// the cast part's cells plus the sprue's and vents'; and they form one region reached from
/// the sprue.
fn assembly_check(mold: &Mold, envelope: &[Aabb], voids: &[Aabb]) -> Result<(), String> {
    let mut extra: Vec<Aabb> = vec![mold.block, mold.sprue];
    extra.extend(mold.vents.iter().copied());
    extra.extend(mold.print_holes.iter().map(|h| h.hole));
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
                    return Err(format!(
                        "two parts share the cell at ({:.4}, {:.4}, {:.4}) mm",
                        c[0] * 1e3,
                        c[1] * 1e3,
                        c[2] * 1e3
                    ));
                }
                let cast = (labels.at(i, j, k) == SILICONE && !mold.print_holes.iter().any(|h| inside(&h.hole, &c)))
                    || ((inside(&mold.sprue, &c) || mold.vents.iter().any(|b| inside(b, &c)))
                        && labels.at(i, j, k) != CORE);
                if cast {
                    expected += v;
                }
                if holders == 0 && inside(&mold.block, &c) && !pockets.iter().any(|b| inside(b, &c)) {
                    if !cast {
                        return Err(format!(
                            "an empty cell at ({:.4}, {:.4}, {:.4}) mm is not the part's",
                            c[0] * 1e3,
                            c[1] * 1e3,
                            c[2] * 1e3
                        ));
                    }
                    cavity[(i * n1 + j) * n2 + k] = true;
                    cavity_volume += v;
                }
                if cast && holders > 0 {
                    return Err(format!(
                        "the part's cell at ({:.4}, {:.4}, {:.4}) mm is filled by a mold part",
                        c[0] * 1e3,
                        c[1] * 1e3,
                        c[2] * 1e3
                    ));
                }
            }
        }
    }
    if (cavity_volume - expected).abs() > 1e-9 * expected {
        return Err(format!(
            "the cavity is {} mm^3, the cast part and channels {} mm^3",
            cavity_volume * 1e9,
            expected * 1e9
        ));
    }
    // Connected from the sprue's top.
    let mut seen = vec![false; cavity.len()];
    let mut stack: Vec<usize> = Vec::new();
    let (si, sj, sk) = (
        labels.range(0, mold.sprue.lo[0], mold.sprue.hi[0]),
        n1 - 1,
        labels.range(2, mold.sprue.lo[2], mold.sprue.hi[2]),
    );
    for i in si.0..si.1 {
        for k in sk.0..sk.1 {
            let c = (i * n1 + sj) * n2 + k;
            if cavity[c] {
                seen[c] = true;
                stack.push(c);
            }
        }
    }
    if stack.is_empty() {
        return Err("the sprue does not open at the top of the block".into());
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
        return Err("the cavity is not one region reached from the sprue".into());
    }
    Ok(())
}

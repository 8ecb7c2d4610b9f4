//! The mold's parts as values (the halves and cores, how each is laid on the print bed, the
//! holes to seal, the whole [`Mold`]) and the meshing and checking of one part.

use super::keys::{compact, stitch};
use super::{AnchorPin, Bond, Channel, Frustum, Wall};
use crate::diagnostic::{Error, Span};
use crate::geometry::boolean::{self, Aabb, Part};
use crate::geometry::mesh::Mesh;
use crate::geometry::{cells, check, mass};
use crate::model::MoldSettings;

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
    /// A pin through the mold wall that forms an SMA anchor's hole.
    Pin,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Lower => "lower",
            Role::Upper => "upper",
            Role::Core => "core",
            Role::LostCore => "lost core",
            Role::Pin => "anchor pin",
        }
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
    pub(super) fn laid_flat(up: usize, sign: f64, bounds: &Aabb) -> Placement {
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
    /// The pour sprues, the main one (on the largest top) first.
    pub sprues: Vec<Aabb>,
    pub vents: Vec<Aabb>,
    pub sprue_channels: Vec<Channel>,
    pub vent_channels: Vec<Channel>,
    /// The registration keys' pockets in the upper half (each holds a boss and its gap).
    pub key_pockets: Vec<Aabb>,
    /// The clamping bolts' square holes, straight through both halves.
    pub bolt_holes: Vec<Aabb>,
    pub print_holes: Vec<PrintHole>,
    /// The pins that form the SMA anchors' holes (each is also a part, [`Role::Pin`]).
    pub anchor_pins: Vec<AnchorPin>,
    /// The thinnest wall of each half (by part name), checked against `printed_wall`.
    pub printed_walls: Vec<(String, Wall)>,
    /// The thinnest section of each core (by part name): reported, and noted where it is under
    /// `printed_wall`, not rejected (a core is as thick as its void).
    pub core_sections: Vec<(String, Wall)>,
    /// The cast part's thinnest section of silicone, checked against `silicone_feature`.
    pub silicone_wall: Option<Wall>,
    /// The designed part's volume (voids cut), m³.
    pub part_volume: f64,
    /// The part as cast: the design minus the print holes and the anchor holes, m³.
    pub cast_volume: f64,
    /// Sprue and vents above the part, m³.
    pub channel_volume: f64,
    /// How each core is seated and stopped (open cores first, then the closed voids' cores).
    pub core_seats: Vec<super::CoreSeat>,
    /// The seats' clearance gaps, which the silicone fills as flash, m³.
    pub seat_volume: f64,
    /// The piece of a bonded part this mold casts; `None`: the whole part in one mold.
    pub bond: Option<Bond>,
    /// What the user should know of how the part was split (or why it was not).
    pub notes: Vec<String>,
    /// A mold of the smooth body ([`super::smooth`]): what its meshing measured.
    pub smooth: Option<super::SmoothMold>,
}

impl Mold {
    /// Silicone to mix, m³: the cast part plus what fills the sprue and vents and the cores'
    /// seats.
    pub fn silicone_volume(&self) -> f64 {
        self.cast_volume + self.channel_volume + self.seat_volume
    }
}

/// Mesh a part's boxes, stitch in its cones, and check it.
pub(super) struct Cones {
    pub(super) pins: Vec<Frustum>,
    /// Half the side of a pin's boss.
    pub(super) pin_half: f64,
    pub(super) sockets: Vec<Frustum>,
    /// Half the side of a socket's pocket.
    pub(super) socket_half: f64,
}

impl Cones {
    pub(super) fn none() -> Cones {
        Cones { pins: Vec::new(), pin_half: 0.0, sockets: Vec::new(), socket_half: 0.0 }
    }
}

/// Meshing mold part `name` (declared at `span`) broke an invariant: `why`.
pub(super) fn meshing_bug(name: &str, span: Span, why: impl std::fmt::Display) -> Error {
    Error::bug(span, format_args!("meshing mold part `{name}`: {why}"))
}

pub(super) fn finish(
    name: &str,
    span: Span,
    role: Role,
    boxes: Part,
    cones: Cones,
    placement: Placement,
) -> Result<MoldPart, Vec<Error>> {
    let internal = |why: String| vec![meshing_bug(name, span, why)];
    let Cones { pins, pin_half, sockets, socket_half } = cones;
    let mut mesh = boolean::solid(std::slice::from_ref(&boxes));
    for f in &pins {
        stitch(&mut mesh, f, pin_half, true, (name, span)).map_err(|e| vec![e])?;
    }
    for f in &sockets {
        stitch(&mut mesh, f, socket_half, false, (name, span)).map_err(|e| vec![e])?;
    }
    compact(&mut mesh);
    check::check(&mesh).map_err(|d| {
        let at = match d {
            check::Defect::Degenerate { triangle } if triangle < mesh.triangles.len() => {
                let c = mesh.corners(triangle).map(|p| p.map(|v| crate::numbers::fixed(v * 1e3, 6)).join(", "));
                format!(" (corners ({}) mm)", c.join("), ("))
            }
            _ => String::new(),
        };
        internal(format!("the mesh is not a valid solid: {d}{at}"))
    })?;
    let exact = cells::measures(std::slice::from_ref(&boxes)).volume + pins.iter().map(Frustum::volume).sum::<f64>()
        - sockets.iter().map(Frustum::volume).sum::<f64>();
    let measured = mass::mass_properties(&mesh).mass;
    if (measured - exact).abs() > AGREEMENT * exact {
        return Err(internal(format!("its mesh encloses {} mm^3, its shapes {} mm^3", measured * 1e9, exact * 1e9)));
    }
    Ok(MoldPart { name: name.to_string(), role, boxes, pins, sockets, mesh, placement, volume: exact })
}

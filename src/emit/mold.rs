//! The files of a mold (see [`crate::geometry::mold`]): per part an STL and a GLB laid flat
//! for printing and a parametric OpenSCAD script, an assembled GLB of the whole mold, and the
//! mold's entry in the report (what to print, where the plane is, how much silicone to mix).
//!
//! Files are named `NAME.mold.PART.EXT` (`hitch_segment.mold.lower.stl`), plus
//! `NAME.mold.glb` for the assembly. The .scad rebuilds its part from the same boxes and
//! formulas as softbot, with the mold settings as Customizer variables at the spec's values:
//! `openscad -o part.stl NAME.mold.PART.scad` gives the STL softbot wrote, laid flat the same
//! way. Other values are not checked there (re-run `softbot mold` after changing the spec).

use std::fmt::Write as _;

use serde::Serialize;

use super::script::number;
use super::{glb, stl};
use crate::geometry::mold::{AnchorPin, Mold, MoldPart, Role, Wall, CONE_SIDES, PIN_BASE, PIN_TOP};
use crate::geometry::Aabb;

/// Colours of the assembled mold's parts: halves grey (the upper translucent), cores blue.
const LOWER: [f32; 4] = [0.62, 0.64, 0.68, 1.0];
const UPPER: [f32; 4] = [0.62, 0.64, 0.68, 0.35];
const CORE: [f32; 4] = [0.25, 0.45, 0.9, 1.0];

/// One mold in the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldReport {
    /// The segment or body molded.
    pub name: String,
    /// Height of the parting plane above the bottom of the feet, m.
    pub parting: f64,
    /// `spec` or `widest section`.
    pub parting_from: &'static str,
    /// The block's size (x, y, z), m.
    pub block_size: [f64; 3],
    pub wall: f64,
    pub clearance: f64,
    pub key: f64,
    pub sprue: f64,
    pub vent: f64,
    pub core_print: f64,
    /// The manufacturing limits the mold was checked against, m.
    pub printed_wall: f64,
    pub tolerance: f64,
    pub silicone_feature: f64,
    /// The cast part's thinnest section of silicone.
    pub thinnest_silicone: Option<WallReport>,
    pub parts: Vec<MoldPartReport>,
    /// Where each pour sprue meets the part (x, y, z) and its side, m; the main one first.
    pub sprues: Vec<ChannelReport>,
    pub vents: Vec<ChannelReport>,
    /// The registration keys' pockets in the upper half (x, y, z centre and size, m): each
    /// holds a pin and its boss with `clearance` around them, a small closed gap in the mold.
    pub key_pockets: Vec<KeyReport>,
    /// The clamping bolts' square holes straight through both halves (centre and size, m),
    /// for bolts of diameter `bolt`.
    pub bolt: f64,
    pub bolt_holes: Vec<KeyReport>,
    /// Holes the lost cores' prints leave in the part's walls: seal them with silicone after
    /// removing the cores.
    pub print_holes: Vec<PrintHoleReport>,
    /// The SMA anchors' holes the mold forms, each with its pin (a part, role `anchor pin`).
    pub anchor_pins: Vec<AnchorPinReport>,
    /// The gap between a core and its seat in the mold, on every side across its pull, m.
    pub core_clearance: f64,
    /// How each core is seated, stopped and pulled out, and its play in the closed mold.
    pub cores: Vec<CoreReport>,
    pub silicone: SiliconeReport,
    /// What the mold does not do that the user should know.
    pub notes: Vec<String>,
    /// For one piece of a part cast as bonded halves: which piece, and the bond plane.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bond: Option<BondReport>,
    /// For a mold of the smooth body (`--smooth`): how it was meshed and checked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<SmoothMoldReport>,
}

/// A mold of the smooth body (docs/molds.md, "Molds of the smooth body"), m and m³.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmoothMoldReport {
    /// The requested rounding radius of the body.
    pub radius: f64,
    /// The parts' grid spacing round the body.
    pub spacing: f64,
    pub grid_nodes: usize,
    /// The block less every part and the keys' gaps.
    pub cavity_volume: f64,
    /// `cavity_volume` over (cast part + channels) − 1.
    pub cavity_agreement: f64,
    /// The halves' thinnest wall at the cavity (rays from the cavity's vertices into the half).
    pub cavity_wall: Option<CavityWallReport>,
    /// Vertical lines sampled for undercuts.
    pub undercut_lines: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CavityWallReport {
    pub part: String,
    pub thickness: f64,
    pub at: [f64; 3],
}

/// The piece of a bonded part a mold casts (docs/molds.md, "Bonded halves").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BondReport {
    /// The segment or body the piece belongs to.
    pub of: String,
    /// `bottom` (the part below the bond plane) or `top` (above it, cast turned over).
    pub piece: &'static str,
    /// Height of the bond plane in the part's frame, m.
    pub plane: f64,
    /// Whether this mold's frame is the part's turned over about the x axis through the plane
    /// (y → 2 plane − y, z → −z).
    pub turned: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldPartReport {
    pub name: String,
    /// `lower`, `upper`, `core` or `lost core`.
    pub role: &'static str,
    /// The files of this part, in the output folder.
    pub stl: String,
    pub glb: String,
    pub scad: String,
    /// m³ (of printing material)
    pub volume: f64,
    /// The thinnest printed wall of a half (checked against `printed_wall`), or a core's
    /// thinnest section (reported, and noted when under `printed_wall`).
    pub thinnest_wall: Option<WallReport>,
    /// m, the part's bounding box in the part frame: lowest then highest (x, y, z).
    pub bounds: [[f64; 3]; 2],
    /// From the part's frame (m) to the print bed (m): a proper rotation and a shift,
    /// row-major 4×4.
    pub to_print_bed: [[f64; 4]; 4],
}

/// A part's thinnest wall: how thick, along which axis, between which features, and the
/// material run it is (lowest then highest corner, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallReport {
    pub thickness: f64,
    pub axis: &'static str,
    pub between: [String; 2],
    pub at: [[f64; 3]; 2],
}

impl From<&Wall> for WallReport {
    fn from(w: &Wall) -> WallReport {
        WallReport {
            thickness: w.thickness,
            axis: ["x", "y", "z"][w.axis],
            between: w.between.clone(),
            at: [w.at.lo, w.at.hi],
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelReport {
    pub at: [f64; 3],
    pub side: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyReport {
    pub at: [f64; 3],
    pub size: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrintHoleReport {
    pub void: String,
    /// Centre of the hole (x, y, z), m.
    pub at: [f64; 3],
    /// Its size (x, y, z), m.
    pub size: [f64; 3],
    pub volume: f64,
}

/// An SMA anchor's hole formed by a pin through the mold wall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnchorPinReport {
    /// The anchor (`sma`, `sma[-x] of copy 2`).
    pub anchor: String,
    /// The pin's part.
    pub part: String,
    /// The hole's centre and size (x, y, z), m, in this mold's frame.
    pub at: [f64; 3],
    pub size: [f64; 3],
    /// The way the pin is pulled out of the mold (`+z`, `-z`, `+x`, `-x`).
    pub pull: String,
}

/// One core's seat (docs/molds.md, "Self-locating cores").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoreReport {
    /// The core's part.
    pub part: String,
    /// `tube` (an open void's), `pull-out` (a closed void's, a straight bar of its print's
    /// section, pulled out through the print hole) or `lost` (melted or dissolved out).
    pub kind: &'static str,
    /// The way it leaves the cast part (`-y`, `+x`, ...).
    pub pull: String,
    /// The seat's boxes in the mold (centre and size, m).
    pub seats: Vec<KeyReport>,
    /// The head it hangs by on the block's top, if it hangs from the upper half.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub head: Option<KeyReport>,
    /// Its free travel in the closed mold along `-x`, `+x`, `-y`, `+y`, `-z`, `+z`, m (at most
    /// `free`: unbounded, as upward for a core its weight keeps on its stop).
    pub travel: std::collections::BTreeMap<String, f64>,
    pub free: f64,
    /// Whether only its weight in the silicone keeps it on its stop (free upward).
    pub held_by_weight: bool,
    /// The seat's depth along the pull, m; the tilt its clearance allows, degrees; how far
    /// that (with the play across) moves the core's far end, m.
    pub seat_depth: f64,
    pub tilt_deg: f64,
    pub far_end_play: f64,
}

/// How much silicone: volumes in m³ and in ml, the mass to mix in kg and in g.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiliconeReport {
    /// The design (voids cut).
    pub part_volume: f64,
    /// The design less the print holes and the anchors' holes the pins form.
    pub cast_volume: f64,
    /// Sprue and vents.
    pub channel_volume: f64,
    /// Flash in the cores' seats' clearance gaps.
    pub seat_volume: f64,
    /// What to mix: cast part + sprue + vents.
    pub total_volume: f64,
    pub total_ml: f64,
    pub density: f64,
    pub total_mass: f64,
    pub total_g: f64,
}

fn file(mold: &Mold, part: &MoldPart, ext: &str) -> String {
    format!("{}.mold.{}.{ext}", mold.name, part.name)
}

fn centre(b: &Aabb) -> [f64; 3] {
    [0, 1, 2].map(|k| 0.5 * (b.lo[k] + b.hi[k]))
}

fn size(b: &Aabb) -> [f64; 3] {
    [0, 1, 2].map(|k| b.hi[k] - b.lo[k])
}

/// The report entry of `mold`, cast in a material of `density` (kg/m³).
pub fn report(mold: &Mold, density: f64) -> MoldReport {
    let mut notes = mold.notes.clone();
    let limit = mold.settings.printed_wall;
    let is_pin = |n: &str| mold.anchor_pins.iter().any(|p| p.name == n);
    if let Some(first) = mold.anchor_pins.first() {
        let tip = size(&first.hole);
        let across = tip[2 - first.pull.0];
        notes.push(format!(
            "{} pin(s) through the mold wall form the SMA anchors' holes ({:.3} mm, {:.3} mm deep): push each in \
             before closing the mold and pull it out ({}) before opening it{}",
            mold.anchor_pins.len(),
            across * 1e3,
            tip[first.pull.0] * 1e3,
            mold.anchor_pins
                .iter()
                .map(AnchorPin::direction)
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect::<Vec<_>>()
                .join(", "),
            if across < limit * (1.0 - 1e-9) {
                format!(
                    "; a tip under the {:.3} mm printed-wall minimum wants a resin print, or a steel pin of that size \
                     glued into the printed shank",
                    limit * 1e3
                )
            } else {
                String::new()
            }
        ));
    }
    for c in crate::geometry::mold::slender_cores(mold, density) {
        notes.push(format!(
            "core `{}` is too slender to stay straight: {:.1} mm free, its end moves {:.3} mm under a {} N side load \
             when printed in PLA (more than the ±{:.3} mm tolerance; its own weight in the silicone, {:.4} mm): use a \
             steel rod of its section ({:.3} mm), or widen the void",
            c.core,
            c.length * 1e3,
            c.deflection * 1e3,
            crate::geometry::mold::CASTING_LOAD,
            mold.settings.tolerance * 1e3,
            c.own_weight * 1e3,
            c.steel * 1e3
        ));
    }
    let thin_cores: Vec<&(String, Wall)> =
        mold.core_sections.iter().filter(|(n, w)| !is_pin(n) && w.thickness < limit * (1.0 - 1e-9)).collect();
    if let Some((_, thinnest)) = thin_cores.iter().min_by(|a, b| a.1.thickness.total_cmp(&b.1.thickness)) {
        notes.push(format!(
            "{} core(s) thinner than the {} mm printed-wall minimum (down to {} mm: {}): print them solid and \
             slowly (a rigid rod of that section can stand in for a tube core)",
            thin_cores.len(),
            crate::numbers::fixed(limit * 1e3, 3),
            crate::numbers::fixed(thinnest.thickness * 1e3, 3),
            thin_cores.iter().map(|(n, _)| format!("`{n}`")).collect::<Vec<_>>().join(", ")
        ));
    }
    let channel =
        |c: &crate::geometry::mold::Channel| ChannelReport { at: [c.centre[0], c.bottom, c.centre[1]], side: c.side };
    let total = mold.silicone_volume();
    MoldReport {
        name: mold.name.clone(),
        parting: mold.parting,
        parting_from: if mold.parting_from_spec {
            "spec"
        } else if mold.bond.is_some() {
            "bond plane"
        } else {
            "widest section"
        },
        block_size: size(&mold.block),
        wall: mold.settings.wall,
        clearance: mold.settings.clearance,
        key: mold.settings.key,
        sprue: mold.settings.sprue,
        vent: mold.settings.vent,
        core_print: mold.settings.core_print,
        printed_wall: mold.settings.printed_wall,
        tolerance: mold.settings.tolerance,
        silicone_feature: mold.settings.silicone_feature,
        thinnest_silicone: mold.silicone_wall.as_ref().map(WallReport::from),
        parts: mold
            .parts
            .iter()
            .map(|p| MoldPartReport {
                name: p.name.clone(),
                role: p.role.name(),
                stl: file(mold, p, "stl"),
                glb: file(mold, p, "glb"),
                scad: file(mold, p, "scad"),
                volume: p.volume,
                thinnest_wall: mold
                    .printed_walls
                    .iter()
                    .chain(&mold.core_sections)
                    .find(|(n, _)| *n == p.name)
                    .map(|(_, w)| w.into()),
                bounds: p.mesh.bounds().map_or([[0.0; 3]; 2], |(lo, hi)| [lo, hi]),
                // + 0.0 turns the rotation's -0.0 entries into 0.
                to_print_bed: p.placement.matrix().map(|row| row.map(|v| v + 0.0)),
            })
            .collect(),
        sprues: mold.sprue_channels.iter().map(channel).collect(),
        vents: mold.vent_channels.iter().map(channel).collect(),
        key_pockets: mold.key_pockets.iter().map(|b| KeyReport { at: centre(b), size: size(b) }).collect(),
        bolt: mold.settings.bolt,
        bolt_holes: mold.bolt_holes.iter().map(|b| KeyReport { at: centre(b), size: size(b) }).collect(),
        print_holes: mold
            .print_holes
            .iter()
            .map(|h| PrintHoleReport {
                void: h.void.clone(),
                at: centre(&h.hole),
                size: size(&h.hole),
                volume: size(&h.hole).iter().product(),
            })
            .collect(),
        anchor_pins: mold
            .anchor_pins
            .iter()
            .map(|p| AnchorPinReport {
                anchor: p.anchor.clone(),
                part: p.name.clone(),
                at: centre(&p.hole),
                size: size(&p.hole),
                pull: p.direction(),
            })
            .collect(),
        core_clearance: mold.settings.core_clearance,
        cores: mold.core_seats.iter().map(|c| core_report(mold, c)).collect(),
        silicone: SiliconeReport {
            part_volume: mold.part_volume,
            cast_volume: mold.cast_volume,
            channel_volume: mold.channel_volume,
            seat_volume: mold.seat_volume,
            total_volume: total,
            total_ml: total * 1e6,
            density,
            total_mass: total * density,
            total_g: total * density * 1e3,
        },
        notes,
        bond: mold.bond.as_ref().map(|b| BondReport {
            of: b.of.clone(),
            piece: b.piece,
            plane: b.plane,
            turned: b.turned,
        }),
        smooth: mold.smooth.as_ref().map(|m| SmoothMoldReport {
            radius: m.radius,
            spacing: m.spacing,
            grid_nodes: m.nodes,
            cavity_volume: m.cavity,
            cavity_agreement: m.agreement,
            cavity_wall: m.cavity_wall.as_ref().map(|(part, thickness, at)| CavityWallReport {
                part: part.clone(),
                thickness: *thickness,
                at: *at,
            }),
            undercut_lines: m.columns,
        }),
    }
}

fn core_report(mold: &Mold, c: &crate::geometry::mold::CoreSeat) -> CoreReport {
    let clearance = mold.settings.core_clearance;
    let a = c.pull.0;
    let length = mold
        .parts
        .iter()
        .find(|p| p.name == c.core)
        .and_then(|p| p.mesh.bounds())
        .map_or(0.0, |(lo, hi)| hi[a] - lo[a]);
    let (angle, far) = c.tilt(clearance, length);
    let axes = ["x", "y", "z"];
    let boxed = |b: &Aabb| KeyReport { at: centre(b), size: size(b) };
    CoreReport {
        part: c.core.clone(),
        kind: if a == 0 {
            "tube"
        } else if c.reusable {
            "pull-out"
        } else {
            "lost"
        },
        pull: format!("{}{}", if c.pull.1 > 0.0 { "+" } else { "-" }, axes[a]),
        seats: c.seats.iter().map(boxed).collect(),
        head: c.head.as_ref().map(boxed),
        travel: (0..3)
            .flat_map(|k| [(format!("-{}", axes[k]), c.travel[k][0]), (format!("+{}", axes[k]), c.travel[k][1])])
            .collect(),
        free: crate::geometry::mold::FREE,
        held_by_weight: c.by_weight,
        seat_depth: c.depth(),
        tilt_deg: angle.to_degrees(),
        far_end_play: far,
    }
}

/// Every file of `mold`: per part STL, GLB and .scad, then the assembly GLB. `spec` names the
/// spec in the scripts' headers.
pub fn files(mold: &Mold, spec: &str, stl_ascii: bool) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for part in &mold.parts {
        let flat = part.flat_mesh();
        let stem = format!("{}.mold.{}", mold.name, part.name);
        let stl = if stl_ascii { stl::ascii(&flat, &stem).into_bytes() } else { stl::binary(&flat) };
        out.push((file(mold, part, "stl"), stl));
        let color = if matches!(part.role, Role::Core | Role::LostCore | Role::Pin) { CORE } else { LOWER };
        out.push((file(mold, part, "glb"), glb::meshes(&stem, &[(part.name.clone(), &flat, color)])));
        let text = match (&mold.smooth, part.role) {
            // A part round the smooth body: the polyhedron of its mesh, laid flat.
            (Some(_), Role::Lower | Role::Upper | Role::LostCore) => super::scad::smooth_mesh(
                &format!("{}_{}", mold.name.replace('.', "_"), part.name),
                &format!("mold part `{}` ({}) of `{}`, round the smooth body", part.name, part.role.name(), mold.name),
                &flat,
                spec,
            ),
            _ => scad(mold, part, spec),
        };
        out.push((file(mold, part, "scad"), text.into_bytes()));
    }
    let assembled: Vec<(String, &crate::geometry::Mesh, [f32; 4])> = mold
        .parts
        .iter()
        .map(|p| {
            let color = match p.role {
                Role::Lower => LOWER,
                Role::Upper => UPPER,
                Role::Core | Role::LostCore | Role::Pin => CORE,
            };
            (p.name.clone(), &p.mesh, color)
        })
        .collect();
    out.push((format!("{}.mold.glb", mold.name), glb::meshes(&format!("{} mold", mold.name), &assembled)));
    out
}

/// mm, as the script writes it.
fn mm(v: f64) -> String {
    number(v * 1e3)
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", mm(v[0]), mm(v[1]), mm(v[2]))
}

fn boxed(b: &Aabb) -> String {
    format!("[{}, {}]", vec3(b.lo), vec3(b.hi))
}

/// The parametric OpenSCAD script of one mold part.
pub fn scad(mold: &Mold, part: &MoldPart, spec: &str) -> String {
    let s = &mold.settings;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "// Mold part `{}` ({}) of `{}`: generated by softbot {} from {spec}.",
        part.name,
        part.role.name(),
        mold.name,
        env!("CARGO_PKG_VERSION")
    );
    o.push_str("// Units: millimetres. Built in the part's frame (x along the body, y up, y = 0 the bottom of\n");
    o.push_str("// the feet), then laid flat for printing (z up, on z = 0). The mold settings are Customizer\n");
    o.push_str("// variables at the spec's values, where softbot checked them; other values are not checked\n");
    o.push_str("// here (set them in the spec's `mold { }` block and re-run `softbot mold`).\n\n");
    o.push_str("/* [Mold] */\n");
    let _ = writeln!(o, "// Block wall around the part\nwall = {}; // [1:0.1:30]", mm(s.wall));
    let _ = writeln!(
        o,
        "// Gap between a registration pin and its socket\nclearance = {}; // [0.05:0.05:1]",
        mm(s.clearance)
    );
    let _ = writeln!(o, "// Registration key (boss side)\nkey = {}; // [0.5:0.1:10]", mm(s.key));
    let _ = writeln!(
        o,
        "// Pour sprue side (narrowed where the part's top is narrower)\nsprue = {}; // [0.5:0.1:20]",
        mm(s.sprue)
    );
    let _ = writeln!(o, "// Vent side\nvent = {}; // [0.2:0.1:5]", mm(s.vent));
    let _ = writeln!(
        o,
        "// Clamping bolt diameter (its square hole is clearance larger on every side)\nbolt = {}; // [1:0.5:10]",
        mm(s.bolt)
    );
    o.push_str("\n/* [Hidden] */\n");
    let _ = writeln!(
        o,
        "// A closed void's core print and every core's seat clearance, fixed in lost_cores and seats.\ncore_print = {}; \
         core_clearance = {};",
        mm(s.core_print),
        mm(s.core_clearance)
    );
    let _ = writeln!(
        o,
        "// The parting plane (checked by softbot for undercuts: set it in the spec).\nparting = {};",
        mm(mold.parting)
    );
    let _ = writeln!(o, "sides = {CONE_SIDES}; // of a registration cone");
    let _ = writeln!(
        o,
        "pin_base = {}; pin_tip = {}; // a pin's radii at its base and tip, per key",
        number(PIN_BASE),
        number(PIN_TOP)
    );
    let centres = |boxes: &[Aabb]| {
        boxes.iter().map(|b| format!("[{}, {}]", mm(centre(b)[0]), mm(centre(b)[2]))).collect::<Vec<_>>().join(", ")
    };
    let _ = writeln!(
        o,
        "// The registration keys' and the clamping bolts' axes: [x, z].\nkeys_at = [{}];",
        centres(&mold.key_pockets)
    );
    let _ = writeln!(o, "bolts_at = [{}];", centres(&mold.bolt_holes));
    o.push_str("// The part's positive prisms: [[x0, y0, z0], [x1, y1, z1]].\nenvelope = [\n");
    for b in &mold.envelope {
        let _ = writeln!(o, "    {},", boxed(b));
    }
    o.push_str("];\n");
    // A bonded piece's lid: the voids the bond plane opens, boxes of the upper half below it.
    o.push_str("// The lid's bosses (the voids the bond plane opens): [[x0, y0, z0], [x1, y1, z1]].\nbosses = [\n");
    for b in mold.parts.iter().filter(|p| p.role == Role::Upper).flat_map(|p| p.boxes.positive.iter().skip(1)) {
        let _ = writeln!(o, "    {},", boxed(b));
    }
    o.push_str("];\n");
    let _ = writeln!(o, "bounds = {};", boxed(&mold.bounds));
    o.push_str("block = [bounds[0] - [wall, wall, wall], bounds[1] + [wall, wall, wall]];\n");
    o.push_str("socket = wall / 2; // how far cores and prints reach into the mold\n\n");

    // Cores: open cores as boxes whose x ends may run into the block's walls; lost cores as
    // void plus print.
    o.push_str("// Open voids' cores: [box, runs out at -x, runs out at +x].\nopen_cores = [\n");
    for p in mold.parts.iter().filter(|p| p.role == Role::Core) {
        let _ = writeln!(o, "    [ // {}", p.name);
        for b in &p.boxes.positive {
            let lo_out = b.lo[0] < mold.bounds.lo[0];
            let hi_out = b.hi[0] > mold.bounds.hi[0];
            let _ = writeln!(o, "        [{}, {lo_out}, {hi_out}],", boxed(b));
        }
        o.push_str("    ],\n");
    }
    o.push_str("];\n");
    o.push_str(
        "// Closed voids' cores: [void, print (and the head it hangs by)]: core_print and core_clearance\n\
         // are fixed in these and in the seats.\nlost_cores = [\n",
    );
    for p in mold.parts.iter().filter(|p| p.role == Role::LostCore) {
        let boxes: Vec<String> = p.boxes.positive.iter().map(boxed).collect();
        let _ = writeln!(o, "    [{}], // {}", boxes.join(", "), p.name);
    }
    o.push_str("];\n");
    o.push_str("// The cores' seats in the mold (core_clearance larger across each core's pull).\nseats = [\n");
    for b in mold.core_seats.iter().flat_map(|c| &c.seats) {
        let _ = writeln!(o, "    {},", boxed(b));
    }
    o.push_str("];\n");
    o.push_str("// The SMA anchors' pins: [tip (the hole), shank (out through the wall)].\npins = [\n");
    for p in &mold.anchor_pins {
        let boxes: Vec<String> = p.boxes.iter().map(boxed).collect();
        let _ = writeln!(o, "    [{}], // {}", boxes.join(", "), p.name);
    }
    o.push_str("];\n");
    let channel = |c: &crate::geometry::mold::Channel| {
        format!("[{}, {}, {}, {}]", mm(c.centre[0]), mm(c.bottom), mm(c.centre[1]), mm(c.fit))
    };
    o.push_str("// Sprues and vents: [x, bottom, z, widest that fits].\nsprues_at = [\n");
    for c in &mold.sprue_channels {
        let _ = writeln!(o, "    {},", channel(c));
    }
    o.push_str("];\nvents_at = [\n");
    for v in &mold.vent_channels {
        let _ = writeln!(o, "    {},", channel(v));
    }
    o.push_str("];\n\n");
    o.push_str(SCAD_MODULES);
    let (axis, sign) = (part.placement.axis, part.placement.sign);
    let rotation: Vec<String> = (0..3)
        .map(|i| {
            let row: Vec<String> = (0..3).map(|j| if axis[i] == j { number(sign[i]) } else { "0".into() }).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    let _ = writeln!(o, "\n// Laid flat for printing.\nrotation = [{}];", rotation.join(", "));
    let (shape, bounds) = match part.role {
        Role::Lower => ("lower_half();".to_string(), "lower_block()".to_string()),
        Role::Upper => ("upper_half();".to_string(), "upper_block()".to_string()),
        Role::Core => {
            let i = mold.parts.iter().filter(|p| p.role == Role::Core).position(|p| p.name == part.name).unwrap_or(0);
            (format!("open_core(open_cores[{i}]);"), format!("open_core_bounds(open_cores[{i}])"))
        }
        Role::LostCore => {
            let i =
                mold.parts.iter().filter(|p| p.role == Role::LostCore).position(|p| p.name == part.name).unwrap_or(0);
            (format!("lost_core(lost_cores[{i}]);"), format!("lost_core_bounds(lost_cores[{i}])"))
        }
        Role::Pin => {
            let i = mold.anchor_pins.iter().position(|p| p.name == part.name).unwrap_or(0);
            (format!("anchor_pin(pins[{i}]);"), format!("[lo3(pins[{i}]), hi3(pins[{i}])]"))
        }
    };
    let _ = writeln!(o, "lay_flat(rotation, {bounds}) {shape}");
    o
}

/// The modules every mold script shares.
const SCAD_MODULES: &str = r#"module box(b) { translate(b[0]) cube(b[1] - b[0]); }
function run_out(c) = [[c[1] ? block[0][0] + socket : c[0][0][0], c[0][0][1], c[0][0][2]],
                       [c[2] ? block[1][0] - socket : c[0][1][0], c[0][1][1], c[0][1][2]]];
module open_core(core) { for (c = core) box(run_out(c)); }
module lost_core(l) { for (b = l) box(b); }
module anchor_pin(p) { for (b = p) box(b); }
module cut() {
    for (b = envelope) box(b);
    for (core = open_cores) open_core(core);
    for (l = lost_cores) lost_core(l);
    for (p = pins) anchor_pin(p);
    for (b = seats) box(b);
}
function lower_block() = [block[0], [block[1][0], parting, block[1][2]]];
function upper_block() = [[block[0][0], parting, block[0][2]], block[1]];
module bolt_hole(c) {
    h = bolt / 2 + clearance;
    box([[c[0] - h, block[0][1], c[1] - h], [c[0] + h, block[1][1], c[1] + h]]);
}
function square_box(c, half, top) = [[c[0] - half, parting, c[1] - half], [c[0] + half, top, c[1] + half]];
module cone(c, y, r0, r1) { translate([c[0], y, c[1]]) rotate([-90, 0, 0]) cylinder(h = 0.75 * key, r1 = r0, r2 = r1, $fn = sides); }
module channel(ch, side) {
    d = min(side, ch[3]);
    box([[ch[0] - d / 2, ch[1], ch[2] - d / 2], [ch[0] + d / 2, block[1][1], ch[2] + d / 2]]);
}
module lower_half() {
    union() {
        difference() {
            union() {
                box(lower_block());
                for (c = keys_at) box(square_box(c, key / 2, parting + key / 2));
            }
            cut();
            for (b = bosses) box(b);
            for (c = bolts_at) bolt_hole(c);
        }
        for (c = keys_at) cone(c, parting + key / 2, pin_base * key, pin_tip * key);
    }
}
module upper_half() {
    for (b = bosses) box(b);
    difference() {
        box(upper_block());
        cut();
        for (s = sprues_at) channel(s, sprue);
        for (v = vents_at) channel(v, vent);
        for (c = bolts_at) bolt_hole(c);
        for (c = keys_at) {
            box(square_box(c, key / 2 + clearance, parting + key / 2 + clearance));
            cone(c, parting + key / 2 + clearance, pin_base * key + clearance, pin_tip * key + clearance);
        }
    }
}
function lo3(bs) = [for (k = [0:2]) min([for (b = bs) b[0][k]])];
function hi3(bs) = [for (k = [0:2]) max([for (b = bs) b[1][k]])];
function open_core_bounds(core) = let(bs = [for (c = core) run_out(c)]) [lo3(bs), hi3(bs)];
function lost_core_bounds(l) = [lo3(l), hi3(l)];
// Rotate, then centre on the bed's origin in x and y and stand on z = 0.
module lay_flat(r, b) {
    p = [r * b[0], r * b[1]];
    lo = [for (k = [0:2]) min(p[0][k], p[1][k])];
    hi = [for (k = [0:2]) max(p[0][k], p[1][k])];
    translate([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
        multmatrix([[r[0][0], r[0][1], r[0][2], 0], [r[1][0], r[1][1], r[1][2], 0], [r[2][0], r[2][1], r[2][2], 0], [0, 0, 0, 1]])
            children();
}
"#;

/// The molds as the CLI prints them: per mold its plane, block, parts and the silicone to mix.
pub fn table(molds: &[MoldReport]) -> String {
    let mut o = String::new();
    for m in molds {
        let b = m.block_size.map(|v| crate::numbers::fixed(v * 1e3, 1));
        let _ = writeln!(
            o,
            "Mold of {}: parting plane at y = {} mm ({}), block {} x {} x {} mm, {} parts",
            m.name,
            crate::numbers::fixed(m.parting * 1e3, 3),
            m.parting_from,
            b[0],
            b[1],
            b[2],
            m.parts.len()
        );
        let cores = m.parts.iter().filter(|p| p.role == "core" || p.role == "lost core").count();
        let _ = writeln!(
            o,
            "  lower and upper halves, {cores} core(s); {} sprue(s) ({} mm), {} vent(s)",
            m.sprues.len(),
            crate::numbers::fixed(m.sprues.first().map_or(0.0, |s| s.side) * 1e3, 2),
            m.vents.len()
        );
        let _ = writeln!(
            o,
            "  {} registration keys; clamp with {} M{} bolts through both halves",
            m.key_pockets.len(),
            m.bolt_holes.len(),
            m.bolt * 1e3
        );
        let _ = writeln!(
            o,
            "  silicone to mix: {} ml = {} g (part as cast {} ml + sprue and vents {} ml{})",
            crate::numbers::fixed(m.silicone.total_ml, 2),
            crate::numbers::fixed(m.silicone.total_g, 2),
            crate::numbers::fixed(m.silicone.cast_volume * 1e6, 2),
            crate::numbers::fixed(m.silicone.channel_volume * 1e6, 2),
            if m.cores.is_empty() {
                String::new()
            } else {
                format!(" + core seats {} ml", crate::numbers::fixed(m.silicone.seat_volume * 1e6, 3))
            }
        );
        let thinnest = m
            .parts
            .iter()
            .filter(|p| p.role == "lower" || p.role == "upper")
            .filter_map(|p| p.thinnest_wall.as_ref().map(|w| (p, w)))
            .min_by(|a, b| a.1.thickness.total_cmp(&b.1.thickness));
        if let Some((p, w)) = thinnest {
            let _ = writeln!(
                o,
                "  thinnest printed wall {} mm ({}: between {} and {}; minimum {} mm), printer tolerance ±{} mm",
                crate::numbers::fixed(w.thickness * 1e3, 3),
                p.name,
                w.between[0],
                w.between[1],
                crate::numbers::fixed(m.printed_wall * 1e3, 3),
                crate::numbers::fixed(m.tolerance * 1e3, 3)
            );
        }
        if let Some(w) = &m.thinnest_silicone {
            let _ = writeln!(
                o,
                "  thinnest silicone {} mm (between {} and {}; minimum {} mm)",
                crate::numbers::fixed(w.thickness * 1e3, 3),
                w.between[0],
                w.between[1],
                crate::numbers::fixed(m.silicone_feature * 1e3, 3)
            );
        }
        if let Some(sm) = &m.smooth {
            let _ = writeln!(
                o,
                "  cast round the smooth body (radius {} mm; grid {} mm, {} nodes): cavity {} ml, {} from part and channels; \
                 thinnest wall at the cavity {}; {} vertical lines free of undercuts",
                crate::numbers::fixed(sm.radius * 1e3, 3),
                crate::numbers::fixed(sm.spacing * 1e3, 4),
                sm.grid_nodes,
                crate::numbers::fixed(sm.cavity_volume * 1e6, 4),
                crate::numbers::exponent(sm.cavity_agreement, 1),
                sm.cavity_wall.as_ref().map_or("-".to_string(), |w| format!(
                    "{} mm ({} at ({}, {}, {}) mm)",
                    crate::numbers::fixed(w.thickness * 1e3, 3),
                    w.part,
                    crate::numbers::fixed(w.at[0] * 1e3, 2),
                    crate::numbers::fixed(w.at[1] * 1e3, 2),
                    crate::numbers::fixed(w.at[2] * 1e3, 2)
                )),
                sm.undercut_lines
            );
        }
        for note in &m.notes {
            let _ = writeln!(o, "  note: {note}");
        }
        if !m.cores.is_empty() {
            let count = |kind: &str| m.cores.iter().filter(|c| c.kind == kind).count();
            let worst = m.cores.iter().max_by(|a, b| a.tilt_deg.total_cmp(&b.tilt_deg));
            let _ = writeln!(
                o,
                "  cores seated with {} mm clearance, each on a stop ({} tube, {} pull-out, {} lost); flash in the seats \
                 {} ml{}",
                crate::numbers::fixed(m.core_clearance * 1e3, 3),
                count("tube"),
                count("pull-out"),
                count("lost"),
                crate::numbers::fixed(m.silicone.seat_volume * 1e6, 3),
                worst.map_or(String::new(), |c| format!(
                    "; most tilt {} deg (`{}`, far end {} mm)",
                    crate::numbers::fixed(c.tilt_deg, 2),
                    c.part,
                    crate::numbers::fixed(c.far_end_play * 1e3, 3)
                ))
            );
        }
        if !m.print_holes.is_empty() {
            let ml: f64 = m.print_holes.iter().map(|h| h.volume).sum::<f64>() * 1e6;
            let _ = writeln!(
                o,
                "  {} lost core(s): seal {} print hole(s) ({} ml) with silicone after removing them",
                m.print_holes.len(),
                m.print_holes.len(),
                crate::numbers::fixed(ml, 3)
            );
        }
    }
    o
}

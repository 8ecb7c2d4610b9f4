//! MJCF (MuJoCo's XML): the solved segment, and every body, as the paper's lumped-parameter
//! model (Fig. 3) with the masses, inertias, stiffnesses and anchor points of the design.
//!
//! Each segment is cut at its middle (x = 0 in the segment frame) into two rigid minor
//! elements, `COPY/aft` (x < 0) and `COPY/fore` (x > 0); their mass, centre of mass and full
//! inertia tensor are the closed forms of the clipped prisms ([`crate::physics::split`]). The
//! halves form one chain along x: the first is free (a `freejoint`), each next one hangs from
//! the previous by a slide joint along x and two hinges (vertical bending about MuJoCo's y,
//! lateral bending about its z) on the chain's axis, the line through the segment's centre of
//! mass. Stiffness and damping: see [`joint_compliances`] and docs/simulation.md. Every foot
//! prism (its outer box, clipped like the halves) is a box geom that touches the floor; the
//! visual geometry of each half is a mesh (`SEGMENT.aft.stl`, `SEGMENT.fore.stl`, mm, in the
//! half's MuJoCo frame). Every SMA anchor is a site, every spring of report.json a spatial
//! tendon and an actuator of the same name, `FROM->TO`.
//!
//! Frames: softbot is x along the body, y up, z sideways; MuJoCo's world is z up. A point
//! (x, y, z) of softbot is (x, −z, y) in MuJoCo (a proper rotation, +90° about x), and an
//! inertia tensor is `R I Rᵀ` with the same R. The feet's soles (softbot y = 0) stand on the
//! floor (MuJoCo z = 0). SI throughout.

use std::fmt::Write as _;

use crate::diagnostic::{Error, ErrorKind};
use crate::emit::report::{Report, SegmentReport, SpringReport};
use crate::geometry::boolean::{self, Aabb, Part};
use crate::geometry::Mesh;
use crate::model::{Dim, Model, PrismValues, Segment};
use crate::physics::split::{self, Load, Side};
use crate::physics::{mass_properties, BendAxis, MassProperties};
use crate::shape::ShapeKind;

/// The simulation settings written into the MJCF (`compile --friction`, `--sma-force`,
/// `--sma-tau`, `--damping-ratio`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    /// Coulomb friction coefficient of the feet on the floor.
    pub friction: f64,
    /// N: the pull of one SMA spring when fully on.
    pub sma_force: f64,
    /// s: the time constant of an SMA spring's heating and cooling (first-order lag of the
    /// force behind its on/off control).
    pub sma_tau: f64,
    /// The damping ratio of every joint (of its two neighbouring halves).
    pub damping_ratio: f64,
}

impl Default for Simulation {
    fn default() -> Simulation {
        Simulation { friction: 0.8, sma_force: 0.1, sma_tau: 0.05, damping_ratio: 0.5 }
    }
}

impl Simulation {
    /// Parse a setting from the command line: `--NAME VALUE`, VALUE with the unit it needs
    /// (`0.1N`, `50ms` is not a unit: `0.05s`). Errors (of the user's input) name the flag and
    /// the unit.
    pub fn set(&mut self, flag: &str, text: &str) -> Result<(), Error> {
        let bad = |why: String| Error::unplaced(ErrorKind::Input, why);
        let (slot, dim, unit): (&mut f64, Dim, &str) = match flag {
            "friction" => (&mut self.friction, Dim::NONE, ""),
            "sma-force" => (&mut self.sma_force, Dim::new(1, 1, -2), "N"),
            "sma-tau" => (&mut self.sma_tau, Dim::new(0, 0, 1), "s"),
            "damping-ratio" => (&mut self.damping_ratio, Dim::NONE, ""),
            _ => return Err(bad(format!("unknown simulation setting --{flag}"))),
        };
        let (value, got) =
            crate::semantic::eval_fixed(text).map_err(|e| bad(format!("--{flag} {text}: {}", e.message)))?;
        if got != dim {
            return Err(bad(format!(
                "--{flag} {text}: expected {}, got {}{}",
                dim.describe(),
                got.describe(),
                if unit.is_empty() { String::new() } else { format!(" (write e.g. `--{flag} 0.1{unit}`)") }
            )));
        }
        if !value.is_finite() || value < 0.0 || (flag == "sma-tau" && value == 0.0) {
            return Err(bad(format!(
                "--{flag} {text}: must be {}",
                if flag == "sma-tau" { "positive" } else { "≥ 0" }
            )));
        }
        *slot = value;
        Ok(())
    }
}

/// softbot (x, y up, z sideways) → MuJoCo (x, y, z up): (x, −z, y).
pub fn to_mujoco(p: [f64; 3]) -> [f64; 3] {
    [p[0], -p[2], p[1]]
}

/// An inertia tensor in softbot's axes → MuJoCo's: `R I Rᵀ`, R the rotation of [`to_mujoco`].
pub fn inertia_to_mujoco(i: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    // Row a of R picks softbot axis `pick[a]` with sign `sign[a]`.
    let (pick, sign) = ([0, 2, 1], [1.0, -1.0, 1.0]);
    let mut out = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            out[a][b] = sign[a] * sign[b] * i[pick[a]][pick[b]];
        }
    }
    out
}

/// One rigid minor element of the chain, in the body frame (softbot axes).
#[derive(Debug, Clone)]
pub struct Minor {
    /// `COPY/aft` or `COPY/fore`.
    pub name: String,
    pub side: Side,
    /// The copy's centre along x (the cutting plane).
    pub offset: f64,
    /// The clipped prisms, and the name and shape of the prism each is part of.
    pub prisms: Vec<PrismValues<f64>>,
    pub names: Vec<String>,
    pub shapes: Vec<ShapeKind>,
    pub mass: MassProperties<f64>,
    /// The half's x-extent: its aft face (where its joint to the previous half is) and fore face.
    pub x: (f64, f64),
}

/// A joint of the chain: between minor `i − 1` and minor `i`, at x, with the stiffness of its
/// three degrees of freedom and the damping that gives them [`Simulation::damping_ratio`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    pub x: f64,
    /// N/m, along x.
    pub k_axial: f64,
    /// N·m/rad about softbot z (vertical bending, MuJoCo's y).
    pub k_bend_z: f64,
    /// N·m/rad about softbot y (lateral bending, MuJoCo's z).
    pub k_bend_y: f64,
}

/// Where the segment's stiffnesses come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    pub k_axial: f64,
    pub k_bend_y: f64,
    pub k_bend_z: f64,
    /// Said in the file: which value each stiffness is.
    pub axial_source: &'static str,
    pub bend_source: &'static str,
}

impl Stiffness {
    /// The FEA values when the report has them (`--fea`), else the closed forms.
    pub fn of(seg: &Segment, report: &SegmentReport) -> Result<Stiffness, Error> {
        let q = report.quantities.as_ref();
        let fea = report.fea.as_ref();
        let missing = |what: &str| {
            Error::new(
                ErrorKind::Geometry,
                seg.span,
                format!("segment `{}` has no {what}: the MuJoCo model needs it for its joints", seg.name),
            )
            .label("this segment")
            .hint("the closed form fails where a slice of the body carries no load; see the notes in report.json")
        };
        let (k_axial, axial_source) = match (fea.map(|f| f.k_axial), q.and_then(|q| q.k_axial)) {
            (Some(k), _) => (k, "FEA (gmsh + CalculiX, report.json's fea.k_axial)"),
            (None, Some(k)) => (k, "closed form (report.json's quantities.k_axial)"),
            _ => return Err(missing("axial stiffness")),
        };
        let fea_bend = fea.and_then(|f| Some((f.k_bend_y?, f.k_bend_z?)));
        let closed_bend = q.and_then(|q| Some((q.k_bend_y?, q.k_bend_z?)));
        let ((k_bend_y, k_bend_z), bend_source) = match (fea_bend, closed_bend) {
            (Some(k), _) => (k, "FEA (report.json's fea.k_bend_y, fea.k_bend_z)"),
            (None, Some(k)) => (k, "closed form (report.json's quantities.k_bend_y, k_bend_z)"),
            _ => return Err(missing("bending stiffness")),
        };
        Ok(Stiffness { k_axial, k_bend_y, k_bend_z, axial_source, bend_source })
    }
}

/// The chain of minor elements of `count` copies of `seg` at design `x`, at `offsets` along x
/// (body frame): aft then fore half of each copy, in order. `copy_name(i)` names copy i.
pub fn minors(seg: &Segment, x: &[f64], offsets: &[f64], copy_name: impl Fn(usize) -> String) -> Vec<Minor> {
    let values = seg.prism_values(x);
    let half = 0.5 * seg.length;
    let mut out = Vec::new();
    for (i, &dx) in offsets.iter().enumerate() {
        let shifted: Vec<PrismValues<f64>> = values.iter().map(|p| PrismValues { xc: p.xc + dx, ..*p }).collect();
        for side in Side::BOTH {
            let (mut prisms, mut names, mut shapes) = (Vec::new(), Vec::new(), Vec::new());
            for (p, v) in seg.prisms.iter().zip(&shifted) {
                for c in split::clip(std::slice::from_ref(v), dx, side) {
                    prisms.push(c);
                    names.push(p.name.clone());
                    shapes.push(p.shape);
                }
            }
            let mass = mass_properties(&prisms, seg.material.density);
            let x = match side {
                Side::Aft => (dx - half, dx),
                Side::Fore => (dx, dx + half),
            };
            out.push(Minor {
                name: format!("{}/{}", copy_name(i), side.name()),
                side,
                offset: dx,
                prisms,
                names,
                shapes,
                mass,
                x,
            });
        }
    }
    out
}

/// The compliances of the chain's joints (one fewer than its minors: both halves of each of
/// `copies` copies), each of the three loads, from `quarters[load]`, the slices' compliance of
/// the segment's four quarters aft to fore, and `ks[load]`, the segment's stiffness.
///
/// A rigid half cannot hold compliance, so the material's is lumped into joints: the quarters
/// are scaled so that a segment's add up to 1/k (k the closed form with its junctions, or
/// FEA); the joint in the middle of a segment takes its two middle quarters, the joint between
/// two segments the outer quarter of each. The body's two free ends (the first segment's aft
/// quarter, the last one's fore quarter) add up to one more such joint, which is shared evenly
/// by the n − 1 joints between segments (a single segment's one joint takes all four). The
/// chain's end-to-end compliance is then the body's, n/k, exactly, and every joint of a kind
/// is the same.
pub fn joint_compliances(copies: usize, quarters: [[f64; 4]; 3], ks: [f64; 3]) -> Vec<[f64; 3]> {
    let n = copies as f64;
    let joints = (2 * copies).saturating_sub(1);
    (1..=joints)
        .map(|j| {
            [0, 1, 2].map(|load| {
                let q = quarters[load];
                let scale = 1.0 / (q.iter().sum::<f64>() * ks[load]);
                if copies == 1 {
                    1.0 / ks[load]
                } else if j % 2 == 1 {
                    (q[1] + q[2]) * scale
                } else {
                    (q[3] + q[0]) * scale * n / (n - 1.0)
                }
            })
        })
        .collect()
}

/// The chain's joints.
pub fn joints(seg: &Segment, x: &[f64], minors: &[Minor], stiffness: &Stiffness) -> Result<Vec<Joint>, Error> {
    let values = seg.prism_values(x);
    let e = seg.material.youngs_modulus;
    let l = seg.length;
    let planes = [-0.5 * l, -0.25 * l, 0.0, 0.25 * l, 0.5 * l];
    let quarters = |load| -> Result<[f64; 4], Error> {
        let mut out = [0.0; 4];
        for (i, w) in planes.windows(2).enumerate() {
            out[i] = split::compliance(&values, w[0], w[1], e, load).map_err(|s| {
                Error::new(ErrorKind::Geometry, seg.span, format!("segment `{}`: {s}", seg.name))
                    .label("this segment")
                    .hint("the MuJoCo model lumps each quarter of the segment's compliance into a joint")
            })?;
        }
        Ok(out)
    };
    let q = [quarters(Load::Axial)?, quarters(Load::Bend(BendAxis::Z))?, quarters(Load::Bend(BendAxis::Y))?];
    let ks = [stiffness.k_axial, stiffness.k_bend_z, stiffness.k_bend_y];
    Ok(joint_compliances(minors.len() / 2, q, ks)
        .into_iter()
        .zip(&minors[1..])
        .map(|(c, m)| Joint { x: m.x.0, k_axial: 1.0 / c[0], k_bend_z: 1.0 / c[1], k_bend_y: 1.0 / c[2] })
        .collect())
}

/// A number as MJCF reads it back exactly (shortest round-trip form).
fn num(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn nums(vs: &[f64]) -> String {
    vs.iter().map(|&v| num(v)).collect::<Vec<_>>().join(" ")
}

/// Escape a name or comment for XML.
fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace("--", "- -")
}

/// The name of the tendon and actuator of a spring.
pub fn spring_name(s: &SpringReport) -> String {
    format!("{}->{}", s.from, s.to)
}

/// The half meshes of `seg` at `x`, each in its half's MuJoCo frame (origin on the chain's
/// axis at the half's aft face), m: (aft, fore).
pub fn half_meshes(seg: &Segment, x: &[f64]) -> [Mesh; 2] {
    let values = seg.prism_values(x);
    let axis = axis_of(seg, x);
    let half = 0.5 * seg.length;
    let boxes = crate::geometry::snapped_boxes(&values, &[0.0]);
    Side::BOTH.map(|side| {
        let clipped = |b: &Aabb| {
            let mut c = *b;
            match side {
                Side::Aft => c.hi[0] = c.hi[0].min(0.0),
                Side::Fore => c.lo[0] = c.lo[0].max(0.0),
            }
            c.is_solid().then_some(c)
        };
        let pick = |positive: bool| -> Vec<Aabb> {
            values
                .iter()
                .zip(&boxes)
                .filter(|(v, _)| (v.sign > 0.0) == positive)
                .filter_map(|(_, b)| clipped(b))
                .collect()
        };
        let mut mesh = boolean::solid(&[Part { positive: pick(true), voids: pick(false) }]);
        let origin = [if side == Side::Aft { -half } else { 0.0 }, axis[0], axis[1]];
        for v in &mut mesh.vertices {
            *v = to_mujoco([v[0] - origin[0], v[1] - origin[1], v[2] - origin[2]]);
        }
        mesh
    })
}

/// The chain's axis: (y, z) of the segment's centre of mass.
fn axis_of(seg: &Segment, x: &[f64]) -> [f64; 2] {
    let mp = mass_properties(&seg.prism_values(x), seg.material.density);
    [mp.com[1], mp.com[2]]
}

/// The mesh files of a segment's halves: `SEGMENT.aft.stl`, `SEGMENT.fore.stl`.
pub fn mesh_file(seg: &Segment, side: Side) -> String {
    format!("{}.{}.stl", seg.name, side.name())
}

/// What one MJCF file describes.
pub struct Chain<'a> {
    /// The model's name (segment or body).
    pub name: &'a str,
    pub seg: &'a Segment,
    pub x: &'a [f64],
    /// Copy centres along x (body frame): `[0.0]` for a segment.
    pub offsets: &'a [f64],
    /// Copy names: the segment's name for a segment, `SEGMENT_i` for a body's copies.
    pub copies: Vec<String>,
    /// (name, position in the body frame, softbot axes) of every SMA anchor.
    pub anchors: Vec<(String, [f64; 3])>,
    pub springs: &'a [SpringReport],
}

/// The MJCF text of `chain`. `spec` names the spec in the header.
pub fn mjcf(chain: &Chain, report: &SegmentReport, spec: &str, sim: &Simulation) -> Result<String, Error> {
    let seg = chain.seg;
    let stiffness = Stiffness::of(seg, report)?;
    let copies = &chain.copies;
    let minors = minors(seg, chain.x, chain.offsets, |i| copies[i].clone());
    let joints = joints(seg, chain.x, &minors, &stiffness)?;
    let axis = axis_of(seg, chain.x);
    let origin = |m: &Minor| [m.x.0, axis[0], axis[1]];
    let rel = |p: [f64; 3], o: [f64; 3]| to_mujoco([p[0] - o[0], p[1] - o[1], p[2] - o[2]]);

    // Damping: ζ of the two neighbouring halves as a two-body oscillator (reduced mass, and
    // reduced moment of inertia about the joint's axes).
    let about = |m: &Minor, at: [f64; 3], axis: usize| {
        let d = [m.mass.com[0] - at[0], m.mass.com[1] - at[1], m.mass.com[2] - at[2]];
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        m.mass.inertia[axis][axis] + m.mass.mass * (dd - d[axis] * d[axis])
    };
    let reduced = |a: f64, b: f64| a * b / (a + b);
    let mut omega_max: f64 = 0.0;
    let mut joint_xml = Vec::new();
    for (j, joint) in joints.iter().enumerate() {
        let (a, b) = (&minors[j], &minors[j + 1]);
        let at = origin(b);
        let mu = reduced(a.mass.mass, b.mass.mass);
        let iz = reduced(about(a, at, 2), about(b, at, 2));
        let iy = reduced(about(a, at, 1), about(b, at, 1));
        let dofs = [
            ("slide", "1 0 0", joint.k_axial, mu),
            ("bend_z", "0 1 0", joint.k_bend_z, iz),
            ("bend_y", "0 0 1", joint.k_bend_y, iy),
        ];
        let mut s = String::new();
        for (what, ax, k, inertia) in dofs {
            omega_max = omega_max.max((k / inertia).sqrt());
            let damping = 2.0 * sim.damping_ratio * (k * inertia).sqrt();
            let kind = if what == "slide" { "slide" } else { "hinge" };
            let _ = writeln!(
                s,
                r#"<joint name="{}/{what}" type="{kind}" axis="{ax}" stiffness="{}" damping="{}"/>"#,
                xml(&b.name),
                num(k),
                num(damping)
            );
        }
        joint_xml.push(s);
    }
    // A time step that resolves the stiffest joint: a 1-2-5 step at most 1/50 of its period.
    let timestep = {
        let limit = if omega_max > 0.0 { 2.0 * std::f64::consts::PI / omega_max / 50.0 } else { 1e-3 };
        let limit = limit.min(1e-3);
        let decade = 10f64.powf(limit.log10().floor());
        [5.0, 2.0, 1.0].into_iter().map(|m| m * decade).find(|&t| t <= limit).unwrap_or(decade)
    };

    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, r#"<mujoco model="{}">"#, xml(chain.name));
    let _ = writeln!(
        w,
        "<!-- Written by softbot from {} ({} x segment {}): the solved design as the lumped-parameter \
         model of McHugh, Saunders & Rife (IMECE 2009, Fig. 3). See docs/simulation.md.",
        xml(spec),
        chain.offsets.len(),
        xml(&seg.name)
    );
    let _ = writeln!(
        w,
        "     Frame: softbot (x, y, z) -> MuJoCo (x, -z, y); z up, SI. Each segment is two rigid \
         halves (aft: x < 0, fore: x > 0 of the segment), mass, centre of mass and full inertia \
         of the clipped prisms (closed form)."
    );
    let _ = writeln!(
        w,
        "     Stiffness: axial k = {} N/m from the {}; bending k_y = {} N m/rad, k_z = {} N m/rad \
         from the {}. A segment's compliance is lumped into joints by quarters (its slices, scaled to \
         1/k): the middle two into the joint in its middle, the outer ones into the joints between \
         segments, which also share the body's two free ends evenly; the chain's end-to-end \
         compliance is the body's. Damping ratio {} per joint. SMA: {} N pull when on, \
         first-order lag {} s; feet friction {}. -->",
        num(stiffness.k_axial),
        xml(stiffness.axial_source),
        num(stiffness.k_bend_y),
        num(stiffness.k_bend_z),
        xml(stiffness.bend_source),
        num(sim.damping_ratio),
        num(sim.sma_force),
        num(sim.sma_tau),
        num(sim.friction)
    );
    let _ = writeln!(w, r#"<compiler inertiafromgeom="false" angle="radian"/>"#);
    let _ = writeln!(w, r#"<option timestep="{}" integrator="implicitfast" gravity="0 0 -9.81"/>"#, num(timestep));
    let _ = writeln!(w, r#"<visual><global offwidth="1280" offheight="720"/></visual>"#);
    let _ = writeln!(w, "<asset>");
    for side in Side::BOTH {
        let _ = writeln!(
            w,
            r#"  <mesh name="{}" file="{}" scale="0.001 0.001 0.001"/>"#,
            xml(&format!("{}.{}", seg.name, side.name())),
            xml(&mesh_file(seg, side))
        );
    }
    let _ = writeln!(
        w,
        r#"  <texture name="grid" type="2d" builtin="checker" rgb1="0.85 0.85 0.85" rgb2="0.7 0.7 0.7" width="512" height="512"/>"#
    );
    let _ = writeln!(w, r#"  <material name="grid" texture="grid" texrepeat="50 50"/>"#);
    let _ = writeln!(w, r#"  <material name="silicone" rgba="0.35 0.6 0.85 1"/>"#);
    let _ = writeln!(w, "</asset>");
    let _ = writeln!(w, "<worldbody>");
    let _ = writeln!(w, r#"  <light name="sun" pos="0 -0.3 0.6" dir="0 0.4 -1" directional="true"/>"#);
    let friction = format!("{} 0.005 0.0001", num(sim.friction));
    let _ = writeln!(
        w,
        r#"  <geom name="floor" type="plane" size="0 0 0.01" material="grid" contype="2" conaffinity="1" friction="{friction}"/>"#
    );
    for (i, m) in minors.iter().enumerate() {
        let o = origin(m);
        let pos = if i == 0 { to_mujoco(o) } else { rel(o, origin(&minors[i - 1])) };
        let indent = "  ".repeat(i + 1);
        let _ = writeln!(w, r#"{indent}<body name="{}" pos="{}">"#, xml(&m.name), nums(&pos));
        if i == 0 {
            let _ = writeln!(w, r#"{indent}  <freejoint name="root"/>"#);
        } else {
            for line in joint_xml[i - 1].lines() {
                let _ = writeln!(w, "{indent}  {line}");
            }
        }
        let inertia = inertia_to_mujoco(&m.mass.inertia);
        let _ = writeln!(
            w,
            r#"{indent}  <inertial pos="{}" mass="{}" fullinertia="{}"/>"#,
            nums(&rel(m.mass.com, o)),
            num(m.mass.mass),
            nums(&[inertia[0][0], inertia[1][1], inertia[2][2], inertia[0][1], inertia[0][2], inertia[1][2]])
        );
        let _ = writeln!(
            w,
            r#"{indent}  <geom name="{}/mesh" type="mesh" mesh="{}" material="silicone" contype="0" conaffinity="0" group="1"/>"#,
            xml(&m.name),
            xml(&format!("{}.{}", seg.name, m.side.name()))
        );
        // Every positive prism's solid touches the floor (the feet, and the body when it sags
        // onto it), its geom its shape's (of its bounding box's half-lengths); the mesh is for show.
        for ((prism, name), shape) in m.prisms.iter().zip(&m.names).zip(&m.shapes).filter(|((p, _), _)| p.sign > 0.0) {
            let half = to_mujoco([prism.l / 2.0, prism.h / 2.0, prism.w / 2.0]).map(f64::abs);
            let _ = writeln!(
                w,
                r#"{indent}  <geom name="{}/{}" {} pos="{}" contype="1" conaffinity="2" friction="{friction}" rgba="0.2 0.3 0.4 1" group="{}"/>"#,
                xml(&m.name),
                xml(name),
                (shape.info().mujoco)(&nums(&half)),
                nums(&rel([prism.xc, prism.yc, prism.zc], o)),
                if prism.foot { 2 } else { 3 }
            );
        }
        for (name, at) in chain.anchors.iter().filter(|(_, at)| owner(&minors, *at) == i) {
            let _ = writeln!(
                w,
                r#"{indent}  <site name="{}" pos="{}" size="0.0008" rgba="0.9 0.2 0.1 1"/>"#,
                xml(name),
                nums(&rel(*at, o))
            );
        }
    }
    for i in (0..minors.len()).rev() {
        let _ = writeln!(w, "{}</body>", "  ".repeat(i + 1));
    }
    let _ = writeln!(w, "</worldbody>");
    if !chain.springs.is_empty() {
        let _ = writeln!(w, "<tendon>");
        for s in chain.springs {
            let _ = writeln!(
                w,
                r#"  <spatial name="{}" width="0.0004" rgba="0.9 0.5 0.1 1"><site site="{}"/><site site="{}"/></spatial>"#,
                xml(&spring_name(s)),
                xml(&s.from),
                xml(&s.to)
            );
        }
        let _ = writeln!(w, "</tendon>");
        let _ = writeln!(w, "<actuator>");
        let f = num(sim.sma_force);
        for s in chain.springs {
            let _ = writeln!(
                w,
                r#"  <general name="{}" tendon="{}" dyntype="filter" dynprm="{}" gaintype="fixed" gainprm="-{f}" biastype="none" ctrllimited="true" ctrlrange="0 1" forcelimited="true" forcerange="-{f} 0"/>"#,
                xml(&spring_name(s)),
                xml(&spring_name(s)),
                num(sim.sma_tau)
            );
        }
        let _ = writeln!(w, "</actuator>");
    }
    let _ = writeln!(w, "</mujoco>");
    Ok(out)
}

/// The index of the minor element an anchor at `at` (body frame) belongs to: the half of its
/// copy on its side of the copy's middle (x < middle: aft).
fn owner(minors: &[Minor], at: [f64; 3]) -> usize {
    minors
        .iter()
        .position(|m| match m.side {
            Side::Aft => at[0] < m.offset && at[0] >= m.x.0 - 1e-12,
            Side::Fore => at[0] >= m.offset && at[0] <= m.x.1 + 1e-12,
        })
        .unwrap_or(0)
}

/// The MJCF files of every segment and body of `model`, and each segment's half meshes:
/// (file name, bytes), segments first.
pub fn files(
    model: &Model,
    designs: &[Vec<f64>],
    report: &Report,
    spec: &str,
    sim: &Simulation,
) -> Result<Vec<(String, Vec<u8>)>, Vec<Error>> {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    for ((seg, x), r) in model.segments.iter().zip(designs).zip(&report.segments) {
        if r.smooth.is_some() {
            // The chain's minor elements are the boxes of the design; a smooth segment's mass
            // properties are its smooth solid's, which the chain does not carry yet.
            errors.push(
                Error::new(
                    ErrorKind::Geometry,
                    seg.span,
                    format!(
                        "segment `{}` is smooth: its MuJoCo model is not built yet (the MJCF's minor elements are boxes, whose mass properties are not the smooth solid's)",
                        seg.name
                    ),
                )
                .label("this segment")
                .hint("compile without `--format mjcf`, or without `--smooth` and the `smooth` block for its MuJoCo model".to_string()),
            );
            continue;
        }
        let chain = Chain {
            name: &seg.name,
            seg,
            x,
            offsets: &[0.0],
            copies: vec![seg.name.clone()],
            anchors: r.anchors.iter().map(|a| (a.name.clone(), a.position)).collect(),
            springs: &[],
        };
        match mjcf(&chain, r, spec, sim) {
            Ok(text) => {
                out.push((format!("{}.xml", seg.name), text.into_bytes()));
                for (side, mesh) in Side::BOTH.into_iter().zip(half_meshes(seg, x)) {
                    out.push((mesh_file(seg, side), super::stl::binary(&mesh)));
                }
            }
            Err(e) => errors.push(e),
        }
    }
    for (body, b) in model.bodies.iter().zip(&report.body) {
        let (Some(seg), Some(x), Some(r)) =
            (model.segments.get(body.segment), designs.get(body.segment), report.segments.get(body.segment))
        else {
            continue;
        };
        let chain = Chain {
            name: &body.name,
            seg,
            x,
            offsets: &b.segment_offsets,
            copies: (1..=b.segment_offsets.len()).map(|i| format!("{}_{i}", seg.name)).collect(),
            anchors: b.anchors.iter().map(|a| (a.name.clone(), a.position)).collect(),
            springs: &b.springs,
        };
        match mjcf(&chain, r, spec, sim) {
            Ok(text) => out.push((format!("{}.xml", body.name), text.into_bytes())),
            Err(e) => errors.push(e),
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_has_the_bodys_end_to_end_compliance() {
        let quarters = [[3.0, 1.0, 1.5, 2.5], [0.2, 0.1, 0.1, 0.2], [1.0, 2.0, 2.0, 1.0]];
        let ks = [152.0, 6.5e-5, 6.4e-5];
        for n in 1..=5 {
            let joints = joint_compliances(n, quarters, ks);
            assert_eq!(joints.len(), 2 * n - 1);
            for load in 0..3 {
                let sum: f64 = joints.iter().map(|c| c[load]).sum();
                let want = n as f64 / ks[load];
                assert!((sum - want).abs() <= 1e-12 * want, "n = {n}, load {load}: {sum} vs {want}");
                // Joints of a kind are equal.
                for (j, c) in joints.iter().enumerate() {
                    assert!((c[load] - joints[j % 2][load]).abs() <= 1e-12 * want);
                }
            }
        }
        // Middle joints take the middle quarters only.
        let joints = joint_compliances(3, quarters, ks);
        assert!((joints[0][0] - 2.5 / 8.0 / 152.0).abs() < 1e-15);
    }

    #[test]
    fn the_frame_mapping_is_a_proper_rotation() {
        // y up in softbot is z up in MuJoCo; z sideways is −y.
        assert_eq!(to_mujoco([1.0, 2.0, 3.0]), [1.0, -3.0, 2.0]);
        let i = [[1.0, 0.1, 0.2], [0.1, 2.0, 0.3], [0.2, 0.3, 3.0]];
        let m = inertia_to_mujoco(&i);
        // R I Rᵀ with R = [[1,0,0],[0,0,−1],[0,1,0]].
        assert_eq!(m, [[1.0, -0.2, 0.1], [-0.2, 3.0, -0.3], [0.1, -0.3, 2.0]]);
    }

    #[test]
    fn numbers_read_back_exactly() {
        for v in [0.0, -0.0, 1.0 / 3.0, 1e-22, -2.4e-7, 152.0, 12345.678, 6.523734342216325e-5] {
            assert_eq!(num(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(num(-0.0), "0");
    }
}

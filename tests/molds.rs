//! Molds (issue 5) for every segment and body of the bundled specs, at their start designs
//! (the reference golden designs): every part is a closed, outward, 2-manifold solid; the
//! assembled parts share no volume (point sampling with winding numbers, beside the exact cell
//! check the mold stage runs itself); the cavity the parts leave in the block is the cast part
//! plus its sprues and vents, and the part as cast plus its sealed print holes is the design.

use softbot::frontend;
use softbot::geometry::mold::{self, Mold, Role};
use softbot::geometry::{check, mass, Aabb};
use softbot::model::Model;
use softbot::physics;

fn spec(name: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(name);
    let checked = frontend::check(&path.display().to_string(), &std::fs::read_to_string(&path).unwrap(), &[]);
    checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)))
}

fn spec_text(name: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(name)).unwrap()
}

fn model_of(text: &str) -> Model {
    let checked = frontend::check("spec", text, &[]);
    checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)))
}

fn molds(model: &Model) -> Vec<Mold> {
    let mut out = Vec::new();
    for seg in &model.segments {
        out.push(mold::mold(&seg.name, seg.span, seg, &seg.start(), 1, &seg.mold).unwrap_or_else(|e| {
            panic!("{}: {}", seg.name, e.iter().map(|e| e.message.clone()).collect::<Vec<_>>().join("; "))
        }));
    }
    let starts: Vec<Vec<f64>> = model.segments.iter().map(|s| s.start()).collect();
    for body in &model.bodies {
        let copies: Vec<(&softbot::model::Segment, &[f64], f64)> = body
            .copy_segments()
            .into_iter()
            .zip(body.offsets(&model.segments))
            .map(|(s, dx)| (&model.segments[s], starts[s].as_slice(), dx))
            .collect();
        out.push(mold::mold_copies(&body.name, body.span, &copies, &body.mold).unwrap_or_else(|e| {
            panic!("{}: {}", body.name, e.iter().map(|e| e.message.clone()).collect::<Vec<_>>().join("; "))
        }));
        out.extend(bonded(mold::molds_copies(&body.name, body.span, &copies, &body.mold), &body.name));
    }
    for seg in &model.segments {
        out.extend(bonded(mold::molds(&seg.name, seg.span, seg, &seg.start(), 1, &seg.mold), &seg.name));
    }
    out
}

/// The bonded pieces' molds among `molds` (the default where a bond plane opens the voids),
/// so that every check below runs on them as on the one-block molds.
fn bonded(molds: Result<Vec<Mold>, Vec<softbot::diagnostic::Error>>, name: &str) -> Vec<Mold> {
    let molds = molds.unwrap_or_else(|e| panic!("{name}: {}", e[0].message));
    molds.into_iter().filter(|m| m.bond.is_some()).collect()
}

#[test]
fn bonded_pieces_are_the_part_and_share_one_bond_plane() {
    for spec_name in SPECS {
        let model = spec(spec_name);
        for seg in &model.segments {
            let pieces = mold::molds(&seg.name, seg.span, seg, &seg.start(), 1, &seg.mold).unwrap();
            let whole = mold::mold(&seg.name, seg.span, seg, &seg.start(), 1, &seg.mold).unwrap();
            if pieces.len() == 1 {
                assert!(pieces[0].bond.is_none());
                continue;
            }
            let (bottom, top) = (&pieces[0], &pieces[1]);
            let (b, t) = (bottom.bond.as_ref().unwrap(), top.bond.as_ref().unwrap());
            assert_eq!((b.piece, t.piece, b.plane), ("bottom", "top", t.plane));
            // The two pieces are the design, and each lid's bosses leave no lost core behind for
            // a void the plane crosses: fewer cores than the one-block mold.
            let sum = bottom.part_volume + top.part_volume;
            assert!((sum - whole.part_volume).abs() < 1e-9 * whole.part_volume, "{}: {sum}", seg.name);
            let cores = |m: &Mold| m.parts.iter().filter(|p| matches!(p.role, Role::Core | Role::LostCore)).count();
            assert!(cores(bottom) + cores(top) < cores(&whole), "{}", seg.name);
            // The plane cuts no prism thinner than the part's thickest cut: it lies on the
            // hitch's face, never through it, and keeps silicone_feature from the anchors.
            for p in seg.prism_values(&seg.start()).iter().filter(|p| p.sign > 0.0) {
                let (lo, hi) = (p.yc - 0.5 * p.h, p.yc + 0.5 * p.h);
                if lo < b.plane - 1e-12 && b.plane + 1e-12 < hi {
                    assert!(p.h.min(p.w) > 5e-3, "{}: the bond plane cuts a {} mm prism", seg.name, p.h.min(p.w) * 1e3);
                }
            }
        }
    }
}

const SPECS: [&str; 5] = [
    "flexible_hitch.softbot",
    "simple_pyramidal.softbot",
    "detailed_pyramidal.softbot",
    "caterpillar.softbot",
    "caterpillar_mixed.softbot",
];

#[test]
fn every_mold_part_is_a_closed_outward_manifold() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            println!(
                "{name} {}: parting {:.3} mm, {} parts, {} vents, {} print holes",
                m.name,
                m.parting * 1e3,
                m.parts.len(),
                m.vents.len(),
                m.print_holes.len()
            );
            for p in &m.parts {
                check::check(&p.mesh).unwrap_or_else(|d| panic!("{name} {} {}: {d}", m.name, p.name));
                let v = mass::mass_properties(&p.mesh).mass;
                assert!((v - p.volume).abs() <= 1e-9 * p.volume, "{} {}: {v} vs {}", m.name, p.name, p.volume);
                let flat = p.flat_mesh();
                let (lo, _) = flat.bounds().unwrap();
                assert!(lo[2].abs() < 1e-12, "{} {} is not on the bed: {lo:?}", m.name, p.name);
                assert!(mass::mass_properties(&flat).mass > 0.0);
            }
        }
    }
}

fn volume(b: &Aabb) -> f64 {
    (0..3).map(|k| b.hi[k] - b.lo[k]).product()
}

/// Just inside each triangle of each part (10 µm in from its centroid), no other part's
/// winding number is nonzero: parts that share volume would share such points, wherever they
/// touch (the cores in their sockets, the pins in their sockets, the halves on the plane).
#[test]
fn assembled_parts_share_no_volume() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            // The body's halves have thousands of triangles: sample every few.
            let stride = if m.parts.len() > 6 { 5 } else { 1 };
            for (a, pa) in m.parts.iter().enumerate() {
                for t in (0..pa.mesh.triangles.len()).step_by(stride) {
                    let c = pa.mesh.corners(t);
                    let n = pa.mesh.normal(t);
                    let p = [0, 1, 2].map(|k| (c[0][k] + c[1][k] + c[2][k]) / 3.0 - 1e-5 * n[k]);
                    for (b, pb) in m.parts.iter().enumerate() {
                        if a == b {
                            continue;
                        }
                        let (lo, hi) = pb.mesh.bounds().unwrap();
                        if (0..3).any(|k| p[k] < lo[k] || p[k] > hi[k]) {
                            continue;
                        }
                        let w = check::winding_number(&pb.mesh, p, |_| true);
                        assert!(
                            w.abs() < 0.5,
                            "{name} {}: a point of `{}` lies in `{}` ({p:?}, w = {w})",
                            m.name,
                            pa.name,
                            pb.name
                        );
                    }
                }
            }
        }
    }
}

/// The block less every part is the cast part, its sprues and vents, and the keys' clearance
/// gaps; the part as cast plus its print holes is the design's own volume (the closed forms).
#[test]
fn the_cavity_holds_the_cast_part_sprues_and_vents() {
    for name in SPECS {
        let model = spec(name);
        let all = molds(&model);
        let designs: Vec<(f64, u32)> = model
            .segments
            .iter()
            .map(|s| (physics::mass_properties(&s.prism_values(&s.start()), 1.0).mass, 1))
            .chain(model.bodies.iter().map(|b| {
                let copies = b.copy_segments();
                let volume = copies
                    .iter()
                    .map(|&s| {
                        physics::mass_properties(&model.segments[s].prism_values(&model.segments[s].start()), 1.0).mass
                    })
                    .sum();
                (volume, b.count)
            }))
            .collect();
        for (m, (design, _)) in all.iter().zip(&designs) {
            let parts: f64 = m.parts.iter().map(|p| mass::mass_properties(&p.mesh).mass).sum();
            let k = m.settings.key;
            let c = m.settings.clearance;
            let boss = k * k * 0.5 * k;
            let gaps: f64 = m.key_pockets.iter().map(|b| volume(b) - boss).sum::<f64>()
                + m.parts.iter().flat_map(|p| p.sockets.iter()).map(|f| f.volume()).sum::<f64>()
                - m.parts.iter().flat_map(|p| p.pins.iter()).map(|f| f.volume()).sum::<f64>();
            // The anchors' pins stand out of the block by their grips.
            let inside = |b: &Aabb| Aabb {
                lo: [0, 1, 2].map(|k| b.lo[k].max(m.block.lo[k])),
                hi: [0, 1, 2].map(|k| b.hi[k].min(m.block.hi[k])),
            };
            let grips: f64 = m.anchor_pins.iter().flat_map(|p| &p.boxes).map(|b| volume(b) - volume(&inside(b))).sum::<f64>()
                // and the heads of cores hanging from the upper half stand on its top.
                + m.core_seats.iter().filter_map(|c| c.head).map(|b| volume(&b) - volume(&inside(&b))).sum::<f64>();
            let empty = volume(&m.block) - (parts - grips) - m.bolt_holes.iter().map(volume).sum::<f64>();
            let cavity = m.silicone_volume();
            assert!(
                (empty - gaps - cavity).abs() <= 1e-9 * volume(&m.block),
                "{name} {}: the block less its parts is {} mm^3, the silicone and key gaps {} mm^3",
                m.name,
                empty * 1e9,
                (cavity + gaps) * 1e9
            );
            let holes: f64 = m.print_holes.iter().map(|h| volume(&h.hole)).sum::<f64>()
                + m.anchor_pins.iter().map(|p| volume(&p.hole)).sum::<f64>();
            assert!(
                (m.cast_volume + holes - design).abs() <= 1e-9 * design,
                "{name} {}: cast + holes vs design",
                m.name
            );
            assert!((m.part_volume - design).abs() <= 1e-9 * design, "{name} {}", m.name);
            // Sprue and vents stand on the part's top and run out through the block's top.
            for ch in m.sprues.iter().chain(&m.vents) {
                assert_eq!(ch.hi[1], m.block.hi[1], "{name} {}", m.name);
                assert!(ch.lo[1] > m.parting, "{name} {}", m.name);
            }
            assert_eq!(c, 0.2e-3);
        }
    }
}

/// The parts are laid flat for printing: each on z = 0; the halves stand on their outer face
/// with the parting face up, so their height on the bed is their thickness above or below the
/// plane.
#[test]
fn parts_are_laid_flat_with_the_parting_face_up() {
    for m in molds(&spec("caterpillar.softbot")) {
        for p in &m.parts {
            let (lo, hi) = p.flat_mesh().bounds().unwrap();
            assert!(lo[2].abs() < 1e-12, "{} {}", m.name, p.name);
            let expected = match p.role {
                Role::Lower => Some(m.parting - m.block.lo[1] + 1.25 * m.settings.key),
                // A bonded piece's lid carries its bosses below the plane, up on the bed.
                Role::Upper => Some(m.block.hi[1] - p.mesh.bounds().unwrap().0[1].min(m.parting)),
                _ => None,
            };
            if let Some(h) = expected {
                assert!((hi[2] - h).abs() < 1e-9, "{} {}: {} vs {h}", m.name, p.name, hi[2]);
            }
        }
        // The caterpillar has closed cavities only: a lost core (with its print) for each.
        let cores = m.parts.iter().filter(|p| p.role == Role::LostCore).count();
        assert_eq!(cores, m.print_holes.len());
    }
}

/// Split payload-tube cores: simple_pyramidal's tube is widest in the middle and narrows at
/// the rings, so it is cast around two cores that meet at the middle and pull out of each end.
#[test]
fn a_stepped_tube_gets_two_cores_meeting_at_its_widest_section() {
    let model = spec("simple_pyramidal.softbot");
    let m = &molds(&model)[0];
    let cores: Vec<_> = m.parts.iter().filter(|p| p.role == Role::Core).collect();
    assert_eq!(cores.len(), 2, "{:?}", m.parts.iter().map(|p| &p.name).collect::<Vec<_>>());
    let (a, b) = (cores[0].mesh.bounds().unwrap(), cores[1].mesh.bounds().unwrap());
    assert_eq!(a.1[0], b.0[0], "the two cores meet face to face");
    assert!(a.0[0] < m.bounds.lo[0] && b.1[0] > m.bounds.hi[0], "each runs out of its end into the block");
    assert!(a.0[0] > m.block.lo[0] && b.1[0] < m.block.hi[0], "and stops inside the block's wall");
    assert!(a.0[1] < m.parting && m.parting < a.1[1], "the plane crosses the cores");
}

/// The spec's `mold { }` settings reach the mold: a thicker wall grows the block, and the
/// parting plane is where the spec puts it.
#[test]
fn the_spec_sets_the_wall_and_the_parting_plane() {
    let text = spec_text("flexible_hitch.softbot");
    let default = &molds(&model_of(&text))[0];
    assert!(!default.parting_from_spec);
    let at = text.find("    symmetry fore_aft, bilateral;").unwrap();
    let custom = format!("{}    mold {{ wall = 8 mm; parting = 28.5 mm; }}\n{}", &text[..at], &text[at..]);
    let m = &molds(&model_of(&custom))[0];
    assert!(m.parting_from_spec);
    assert!((m.parting - 0.0285).abs() < 1e-15, "{}", m.parting);
    for k in 0..3 {
        let grown = (m.block.hi[k] - m.block.lo[k]) - (default.block.hi[k] - default.block.lo[k]);
        let thicker = 8e-3 - softbot::model::MoldSettings::default().wall;
        assert!((grown - 2.0 * thicker).abs() < 1e-12, "axis {k}: {grown}");
    }
}

/// A body of segments with a straight payload tube: the tubes line up across the joints and
/// are cast around one core that runs the whole body and out of both ends; the body's own
/// `mold { }` block sets its mold, the segment's block the segment's.
#[test]
fn a_body_with_a_straight_tube_gets_one_core_through_all_its_segments() {
    let text = r#"
material Silicone {
    density = 1070 kg/m^3;
    youngs_modulus = 0.26 MPa;
}

segment tube {
    material = Silicone;
    length = 30 mm;
    symmetry fore_aft, bilateral;

    prism body + {
        h = 16 mm;
        w = 16 mm;
        l = 30 mm;
        yc = 8 mm;
    }
    prism bore - in body open x {
        h = 6 mm;
        w = 6 mm;
        yc = 8 mm;
    }

    mold {
        wall = 6 mm;
    }
}

body train {
    segment = tube;
    count = 3;

    mold {
        wall = 7 mm;
        clearance = 0.3 mm;
    }
}
"#;
    let all = molds(&model_of(text));
    let (seg, body) = (&all[0], &all[1]);
    assert_eq!(seg.settings.wall, 6e-3);
    assert_eq!((body.settings.wall, body.settings.clearance), (7e-3, 0.3e-3));
    let cores: Vec<_> = body.parts.iter().filter(|p| p.role == Role::Core).collect();
    assert_eq!(cores.len(), 1, "{:?}", body.parts.iter().map(|p| &p.name).collect::<Vec<_>>());
    let (lo, hi) = cores[0].mesh.bounds().unwrap();
    // 90 mm of body, 3.5 mm into each end wall.
    assert!((lo[0] + 0.045 + 0.0035).abs() < 1e-12 && (hi[0] - 0.045 - 0.0035).abs() < 1e-12, "{lo:?} {hi:?}");
    assert!(lo[1] < body.parting && body.parting < hi[1], "the plane crosses the core");
    assert!(body.print_holes.is_empty(), "no closed void, no lost core");
    // The plane runs through the middle of the bore (the widest slab every open void crosses).
    assert!((body.parting - 0.008).abs() < 1e-12, "{}", body.parting);
}

/// The lengths of the material runs an axis-parallel ray along `axis` through (`u`, `v`) (the
/// other two coordinates, in cyclic order) finds in `mesh`, from its crossings with the
/// triangles; `None` when the ray meets a slanted triangle (a cone's, where a grazing chord is
/// no wall) or passes too near an edge to tell.
fn runs_along(mesh: &softbot::geometry::mesh::Mesh, axis: usize, u: f64, v: f64) -> Option<Vec<f64>> {
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut hits = Vec::new();
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.vertices[i as usize]);
        let (pu, pv) = (p.map(|q| q[a]), p.map(|q| q[b]));
        let area = (pu[1] - pu[0]) * (pv[2] - pv[0]) - (pu[2] - pu[0]) * (pv[1] - pv[0]);
        if area.abs() < 1e-18 {
            continue; // parallel to the ray
        }
        let w: Vec<f64> = (0..3)
            .map(|i| {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                ((pu[k] - pu[j]) * (v - pv[j]) - (pv[k] - pv[j]) * (u - pu[j])) / area
            })
            .collect();
        if w.iter().any(|&x| x < -1e-12) {
            continue;
        }
        if w.iter().any(|&x| x < 1e-9) {
            return None; // on an edge: ambiguous
        }
        let n = {
            let (e1, e2) = ([0, 1, 2].map(|k| p[1][k] - p[0][k]), [0, 1, 2].map(|k| p[2][k] - p[0][k]));
            [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        };
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if n[axis].abs() < len * (1.0 - 1e-9) {
            return None; // slanted: a cone
        }
        hits.push(w[0] * p[0][axis] + w[1] * p[1][axis] + w[2] * p[2][axis]);
    }
    hits.sort_by(f64::total_cmp);
    if hits.len() % 2 == 1 {
        return None;
    }
    Some(hits.chunks(2).map(|c| c[1] - c[0]).collect())
}

/// Every bundled mold's halves have no wall thinner than the printed-wall minimum, by the
/// mold stage's exact check on the box cells and by rays cast through the meshes (an
/// independent measure): no ray finds a run of material thinner than the reported thinnest
/// wall, and a ray through the reported wall measures it.
#[test]
fn every_half_keeps_the_printed_wall_minimum_by_rays_through_its_mesh() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            assert_eq!(m.printed_walls.len(), 2, "{}: both halves are checked", m.name);
            for (part, wall) in &m.printed_walls {
                assert!(
                    wall.thickness >= m.settings.printed_wall * (1.0 - 1e-9),
                    "{name} {} {part}: {} mm",
                    m.name,
                    wall.thickness * 1e3
                );
                let mesh = &m.parts.iter().find(|p| &p.name == part).unwrap().mesh;
                let (lo, hi) = mesh.bounds().unwrap();
                let (a, b) = ((wall.axis + 1) % 3, (wall.axis + 2) % 3);
                // Through the reported wall, a little off its centre line (off any edge).
                let at = |k: usize, f: f64| wall.at.lo[k] + f * (wall.at.hi[k] - wall.at.lo[k]);
                let runs = runs_along(mesh, wall.axis, at(a, 0.4137), at(b, 0.5871)).expect("a clean ray");
                assert!(
                    runs.iter().any(|r| (r - wall.thickness).abs() < 1e-9),
                    "{name} {} {part}: a ray through the thinnest wall finds {runs:?}, not {}",
                    m.name,
                    wall.thickness
                );
                // A deterministic scatter of rays along each axis.
                let mut seed = 0x2545_f491_4f6c_dd1du64;
                let mut next = || {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    (seed >> 11) as f64 / (1u64 << 53) as f64
                };
                let mut measured = 0;
                for axis in 0..3 {
                    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                    for _ in 0..150 {
                        let (u, v) = (lo[a] + next() * (hi[a] - lo[a]), lo[b] + next() * (hi[b] - lo[b]));
                        let Some(runs) = runs_along(mesh, axis, u, v) else { continue };
                        measured += 1;
                        for r in runs {
                            assert!(
                                r >= wall.thickness * (1.0 - 1e-9),
                                "{name} {} {part}: a ray along {axis} at ({u}, {v}) finds a {} mm wall, thinner than \
                                 the reported {} mm",
                                m.name,
                                r * 1e3,
                                wall.thickness * 1e3
                            );
                        }
                    }
                }
                assert!(measured > 300, "{name} {} {part}: only {measured} clean rays", m.name);
            }
        }
    }
}

/// Every core's thinnest section is reported, and a ray through it in the core's mesh
/// measures it; a core under the printed-wall minimum gets a note in the report.
#[test]
fn every_core_s_thinnest_section_is_reported_and_measured() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            let cores: Vec<_> =
                m.parts.iter().filter(|p| matches!(p.role, Role::Core | Role::LostCore | Role::Pin)).collect();
            assert_eq!(m.core_sections.len(), cores.len(), "{name} {}", m.name);
            for (core, wall) in &m.core_sections {
                let mesh = &cores.iter().find(|p| &p.name == core).unwrap().mesh;
                let (a, b) = ((wall.axis + 1) % 3, (wall.axis + 2) % 3);
                let at = |k: usize, f: f64| wall.at.lo[k] + f * (wall.at.hi[k] - wall.at.lo[k]);
                let runs = runs_along(mesh, wall.axis, at(a, 0.4137), at(b, 0.5871)).expect("a clean ray");
                assert!(runs.iter().any(|r| (r - wall.thickness).abs() < 1e-9), "{name} {core}: {runs:?}");
            }
            let pin = |n: &str| m.anchor_pins.iter().any(|p| p.name == n);
            let thin =
                m.core_sections.iter().any(|(n, w)| !pin(n) && w.thickness < m.settings.printed_wall * (1.0 - 1e-9));
            let noted = softbot::emit::mold::report(&m, 1070.0).notes.iter().any(|n| n.contains("core(s) thinner"));
            assert_eq!(thin, noted, "{name} {}: a note exactly when a core is too thin", m.name);
        }
    }
}

/// Issue 13's flexible-hitch case: the sprue and the cavity core's print socket in the upper
/// half were 0.118 mm apart; now at least the printed-wall minimum, measured between the
/// boxes themselves.
#[test]
fn sprues_and_vents_keep_the_printed_wall_from_every_feature() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            let gap = m.settings.printed_wall;
            let channels: Vec<Aabb> = m.sprues.iter().chain(&m.vents).copied().collect();
            let cores = m.parts.iter().filter(|p| matches!(p.role, Role::Core | Role::LostCore));
            let features: Vec<Aabb> = cores
                .flat_map(|p| p.boxes.positive.iter().copied())
                .chain(m.key_pockets.iter().copied())
                .chain(m.envelope.iter().copied())
                .collect();
            for (i, c) in channels.iter().enumerate() {
                let others = channels.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, b)| b);
                for f in features.iter().chain(others).filter(|f| f.hi[1] > c.lo[1] + 1e-12) {
                    let d =
                        [0, 2].map(|k| (f.lo[k] - c.hi[k]).max(c.lo[k] - f.hi[k])).into_iter().fold(f64::MIN, f64::max);
                    assert!(d >= gap - 1e-12, "{name} {}: a channel {:.3} mm from a feature", m.name, d * 1e3);
                }
            }
        }
    }
}

/// The halves clamp: every mold has bolt holes on both long sides, at most `BOLT_PITCH` apart
/// and from the ends, each a clear column through both halves' meshes (a ray down its axis
/// meets no face), with the printed-wall minimum of material around it in both halves (a ray
/// half a printed wall beyond the hole's side meets material in both); and it has keys beyond
/// the four corners when it is longer than one pitch.
#[test]
fn the_halves_clamp_with_bolts_through_both() {
    for name in SPECS {
        for m in molds(&spec(name)) {
            let holes = &m.bolt_holes;
            let length = m.bounds.hi[0] - m.bounds.lo[0];
            assert!(holes.len() >= 2, "{name} {}: {} bolt holes", m.name, holes.len());
            for side in [m.bounds.lo[2], m.bounds.hi[2]] {
                let mut xs: Vec<f64> = holes
                    .iter()
                    .filter(|h| (0.5 * (h.lo[2] + h.hi[2]) - side).abs() <= 0.5 * m.settings.wall + 1e-12)
                    .map(|h| 0.5 * (h.lo[0] + h.hi[0]))
                    .collect();
                xs.sort_by(f64::total_cmp);
                assert!(!xs.is_empty(), "{name} {}: no bolt on the side z = {side}", m.name);
                let mut stations = vec![m.bounds.lo[0]];
                stations.extend(&xs);
                stations.push(m.bounds.hi[0]);
                assert!(
                    stations.windows(2).all(|w| w[1] - w[0] <= mold::BOLT_PITCH + 1e-12),
                    "{name} {}: bolts at {xs:?} on a {length} m part",
                    m.name
                );
            }
            let halves: Vec<_> = m.parts.iter().filter(|p| matches!(p.role, Role::Lower | Role::Upper)).collect();
            for h in holes {
                assert!(h.lo[1] <= m.block.lo[1] && h.hi[1] >= m.block.hi[1], "{name}: a bolt hole through the block");
                let (cx, cz) = (0.5 * (h.lo[0] + h.hi[0]) + 1.1e-5, 0.5 * (h.lo[2] + h.hi[2]) + 1.3e-5);
                let beside = h.hi[0] + 0.5 * m.settings.printed_wall;
                for p in &halves {
                    let down = runs_along(&p.mesh, 1, cz, cx).expect("a clean ray down the bolt hole");
                    assert!(down.is_empty(), "{name} {} {}: material {down:?} in a bolt hole", m.name, p.name);
                    let wall = runs_along(&p.mesh, 1, cz, beside).expect("a clean ray beside the bolt hole");
                    assert!(!wall.is_empty(), "{name} {} {}: no material beside a bolt hole", m.name, p.name);
                }
            }
            if length > mold::BOLT_PITCH {
                assert!(m.key_pockets.len() > 4, "{name} {}: keys at the corners only", m.name);
            }
        }
    }
}

/// Issue 13: the SMA anchors' spring-end holes are formed by pins through the mold wall. For
/// the caterpillar (segment and body, bonded pieces): every hole the anchors' own layout places
/// (shifted to each copy) is the tip of exactly one pin of the bottom piece's mold; a point in
/// the hole lies in that pin's mesh and in no other part's (so the cavity excludes it); the pin
/// runs out along its pull direction past the block's face with nothing else in its way; and
/// its shank reaches the parting plane, so its groove is open on the parting face.
#[test]
fn the_anchor_holes_are_formed_by_pins_through_the_mold_wall() {
    let model = spec("caterpillar.softbot");
    let seg = &model.segments[0];
    let x = seg.start();
    let layout = softbot::geometry::anchors::layout(seg, &seg.prism_values(&x));
    let holes: Vec<Aabb> = layout.anchors.iter().filter_map(|a| a.hole.map(|h| h.aabb)).collect();
    assert_eq!(holes.len(), 4);
    let body = &model.bodies[0];
    let copies: Vec<(&softbot::model::Segment, &[f64], f64)> =
        body.offsets(&model.segments).into_iter().map(|dx| (seg, x.as_slice(), dx)).collect();
    // At the start design the anchors' holes are 0.973 mm under the bond plane (1.028 mm at the
    // solved one, which `softbot mold` molds): hold the skin to 0.9 mm here.
    let thin =
        |s: &softbot::model::MoldSettings| softbot::model::MoldSettings { silicone_feature: 0.9e-3, ..s.clone() };
    let cases = [
        (mold::molds(&seg.name, seg.span, seg, &x, 1, &thin(&seg.mold)).unwrap(), vec![0.0]),
        (mold::molds_copies(&body.name, body.span, &copies, &thin(&body.mold)).unwrap(), body.offsets(&model.segments)),
    ];
    for (molds, offsets) in &cases {
        let (bottom, top) = (&molds[0], &molds[1]);
        assert_eq!(bottom.bond.as_ref().map(|b| b.piece), Some("bottom"));
        assert!(top.anchor_pins.is_empty(), "{}: the holes lie below the bond plane", top.name);
        assert_eq!(bottom.anchor_pins.len(), 4 * offsets.len(), "{}: {:?}", bottom.name, bottom.notes);
        for dx in offsets {
            for h in &holes {
                let want = Aabb { lo: [h.lo[0] + dx, h.lo[1], h.lo[2]], hi: [h.hi[0] + dx, h.hi[1], h.hi[2]] };
                let near = |a: &Aabb| {
                    (0..3).all(|k| (a.lo[k] - want.lo[k]).abs() < 1e-9 && (a.hi[k] - want.hi[k]).abs() < 1e-9)
                };
                let pins: Vec<_> = bottom.anchor_pins.iter().filter(|p| near(&p.hole)).collect();
                assert_eq!(pins.len(), 1, "{}: one pin at the hole {want:?}", bottom.name);
                let pin = pins[0];
                assert_eq!(pin.boxes[0], pin.hole);
                let centre = [0, 1, 2].map(|k| 0.5 * (want.lo[k] + want.hi[k]));
                for p in &bottom.parts {
                    let w = check::winding_number(&p.mesh, centre, |_| true);
                    let inside = w.abs() > 0.5;
                    assert_eq!(
                        inside,
                        p.name == pin.name,
                        "{}: the hole's centre in `{}` (w = {w})",
                        bottom.name,
                        p.name
                    );
                }
                let (axis, sign) = pin.pull;
                assert!(axis != 1 && sign.abs() == 1.0);
                let shank = pin.boxes[1];
                let out = if sign > 0.0 {
                    shank.hi[axis] > bottom.block.hi[axis]
                } else {
                    shank.lo[axis] < bottom.block.lo[axis]
                };
                assert!(out, "{}: the shank of `{}` runs out of the block", bottom.name, pin.name);
                assert!(shank.hi[1] >= bottom.parting - 1e-12 && shank.lo[1] <= pin.hole.lo[1]);
                // Its sweep out of the mold (its shank's box, run 1 m out) holds no point of
                // another part: a 4 × 4 × 12 grid of points in it, by winding numbers.
                let mut sweep = shank;
                if sign > 0.0 {
                    sweep.hi[axis] = bottom.block.hi[axis] + 0.01;
                } else {
                    sweep.lo[axis] = bottom.block.lo[axis] - 0.01;
                }
                let n = [0, 1, 2].map(|k| if k == axis { 12 } else { 4 });
                for i in 0..n[0] {
                    for j in 0..n[1] {
                        for l in 0..n[2] {
                            let f = [i, j, l];
                            let q = [0, 1, 2]
                                .map(|k| sweep.lo[k] + (f[k] as f64 + 0.5) / n[k] as f64 * (sweep.hi[k] - sweep.lo[k]));
                            for p in bottom.parts.iter().filter(|p| p.name != pin.name) {
                                let w = check::winding_number(&p.mesh, q, |_| true);
                                assert!(
                                    w.abs() < 0.5,
                                    "{}: `{}` is in the way of pin `{}` at {q:?}",
                                    bottom.name,
                                    p.name,
                                    pin.name
                                );
                            }
                        }
                    }
                }
            }
        }
        // The cast piece lacks the holes: its volume is the design's piece less them.
        let holes_volume: f64 = bottom.anchor_pins.iter().map(|p| volume(&p.hole)).sum();
        let prints: f64 = bottom.print_holes.iter().map(|h| volume(&h.hole)).sum();
        assert!((bottom.part_volume - prints - holes_volume - bottom.cast_volume).abs() < 1e-12 * bottom.part_volume);
    }
}

/// Issue 13: the simple pyramidal's split tube cores (1 × 1 mm bars 19.3 mm free from their
/// sockets) are flagged as too slender, with the tip deflection of a PLA cantilever under the
/// casting load: checked against a numerical integration of the bending moment over the
/// core's own mesh-free boxes (Simpson's rule on δ = F ∫ (L − ξ)² / (E I(ξ)) dξ), and the
/// report has a note for exactly the flagged cores. The caterpillar's molds have no open core
/// and no such note.
#[test]
fn slender_tube_cores_are_flagged_with_their_deflection() {
    // At the start design the tube is 12 x 16 mm wide, stiff (the solved design's is 1 mm,
    // which `softbot mold` flags at the ±0.1 mm tolerance: 0.399 mm): hold the cores to a
    // tolerance of 1e-15 m here, so that the figure is checked.
    let model = spec("simple_pyramidal.softbot");
    let seg = &model.segments[0];
    let settings = softbot::model::MoldSettings { tolerance: 1e-15, clearance: 0.2e-3, ..seg.mold.clone() };
    let m = mold::mold(&seg.name, seg.span, seg, &seg.start(), 1, &settings).unwrap();
    let slender = mold::slender_cores(&m, 1070.0);
    let cores: Vec<_> = m.parts.iter().filter(|p| p.role == Role::Core).collect();
    assert_eq!(slender.len(), 2, "{slender:?}");
    for s in &slender {
        let core = cores.iter().find(|p| p.name == s.core).unwrap();
        let boxes = &core.boxes.positive;
        let (lo, hi) = (
            boxes.iter().map(|b| b.lo[0]).fold(f64::INFINITY, f64::min),
            boxes.iter().map(|b| b.hi[0]).fold(f64::NEG_INFINITY, f64::max),
        );
        let socket = 0.5 * m.settings.wall;
        // The socket is at the end that runs past the part's bounds.
        let fixed_at_lo = lo < m.bounds.lo[0];
        let length = hi - lo - socket;
        assert!((length - s.length).abs() < 1e-12);
        let inertia_at = |xi: f64| {
            let x = if fixed_at_lo { lo + socket + xi } else { hi - socket - xi };
            let b = boxes.iter().find(|b| b.lo[0] <= x && x <= b.hi[0]).unwrap();
            let (h, w) = (b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]);
            (w * h.powi(3) / 12.0).min(h * w.powi(3) / 12.0)
        };
        let n = 20000;
        let dx = length / n as f64;
        let integrand = |i: usize| {
            let xi = (i as f64 * dx).min(length * (1.0 - 1e-12)).max(1e-15);
            (length - xi).powi(2) / inertia_at(xi)
        };
        let simpson: f64 = (0..=n)
            .map(|i| {
                integrand(i)
                    * if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
            })
            .sum::<f64>()
            * dx
            / 3.0;
        let delta = mold::CASTING_LOAD * simpson / mold::E_PLA;
        assert!((delta - s.deflection).abs() < 1e-3 * s.deflection, "{}: {delta} vs {}", s.core, s.deflection);
        assert!(
            s.deflection > m.settings.tolerance && (s.steel - s.deflection * mold::E_PLA / mold::E_STEEL).abs() < 1e-15
        );
        // A uniform bar of its narrowest section and that length, F L^3 / (3 E I), bends more:
        // the wide box at the cut face makes the core a little stiffer.
        let i_min = (0..n).map(|i| inertia_at(i as f64 * dx)).fold(f64::INFINITY, f64::min);
        let uniform = mold::CASTING_LOAD * length.powi(3) / (3.0 * mold::E_PLA * i_min);
        assert!(s.deflection <= uniform && s.deflection > 0.8 * uniform, "{} vs {uniform}", s.deflection);
    }
    let notes = softbot::emit::mold::report(&m, 1070.0).notes;
    assert_eq!(notes.iter().filter(|n| n.contains("too slender to stay straight")).count(), 2, "{notes:?}");
    for m in molds(&spec("caterpillar.softbot")) {
        assert!(mold::slender_cores(&m, 1070.0).is_empty(), "{}", m.name);
    }
}

/// Issue 13: every core is located in its seat with the stated clearance, measured on the
/// meshes with code of its own (winding numbers), not on the boxes the mold stage checks:
/// points spread over the core's surface, moved by `core_clearance` less 1 % across its pull
/// direction (both ways of both axes), lie in no other part; moved by 1 % more, some lie in a
/// mold half (the seat's wall). Along the pull, moved towards its stop by 1 % more than the
/// clearance, some lie in another part; the other way too, unless the report says its weight
/// holds it (a vertical core on its stop). The core's reported free travel is the clearance.
#[test]
fn every_core_is_located_in_its_seat_with_the_stated_clearance() {
    let mut located = 0;
    for name in SPECS {
        for m in molds(&spec(name)) {
            let c = m.settings.core_clearance;
            for seat in &m.core_seats {
                let core = m.parts.iter().find(|p| p.name == seat.core).unwrap();
                // Points on the core's surface, just inside it.
                let mut points = Vec::new();
                for t in 0..core.mesh.triangles.len() {
                    let [a, b, d] = core.mesh.corners(t);
                    let n = core.mesh.normal(t);
                    for i in 0..=8 {
                        for j in 0..=8 - i {
                            let (u, v) = ((i as f64 + 0.25) / 9.0, (j as f64 + 0.25) / 9.0);
                            let w = 1.0 - u - v;
                            points.push([0, 1, 2].map(|k| u * a[k] + v * b[k] + w * d[k] - 1e-7 * n[k]));
                        }
                    }
                }
                let others: Vec<&mold::MoldPart> = m.parts.iter().filter(|p| p.name != seat.core).collect();
                let hits = |shift: [f64; 3]| {
                    points.iter().any(|p| {
                        let q = [0, 1, 2].map(|k| p[k] + shift[k]);
                        others.iter().any(|o| {
                            let (lo, hi) = o.mesh.bounds().unwrap();
                            (0..3).all(|k| lo[k] <= q[k] && q[k] <= hi[k])
                                && check::winding_number(&o.mesh, q, |_| true).abs() > 0.5
                        })
                    })
                };
                let along = |k: usize, d: f64| {
                    let mut s = [0.0; 3];
                    s[k] = d;
                    s
                };
                let a = seat.pull.0;
                for k in 0..3 {
                    for sign in [-1.0, 1.0] {
                        let side = usize::from(sign > 0.0);
                        let free = k == a && side == 1 && seat.by_weight;
                        if free {
                            assert!(a == 1 && seat.travel[1][1] > c, "{}: only an upward way is free", seat.core);
                            continue;
                        }
                        let t = seat.travel[k][side];
                        assert!(t <= c * (1.0 + 1e-9), "{} {}: travel {t} along {sign}{k}", m.name, seat.core);
                        if k != a {
                            assert!((t - c).abs() < 1e-9, "{} {}: play {t} across, not {c}", m.name, seat.core);
                            assert!(!hits(along(k, sign * 0.99 * c)), "{} {}: {sign}{k} at 0.99 c", m.name, seat.core);
                        }
                        assert!(
                            hits(along(k, sign * (t + 0.01 * c))),
                            "{} {}: {sign}{k} beyond {t}",
                            m.name,
                            seat.core
                        );
                    }
                }
                located += 1;
            }
        }
    }
    assert!(located >= 20, "{located} cores checked");
}

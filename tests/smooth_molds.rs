//! Molds of the smooth body (issues 12 and 13): `softbot mold specs/flexible_hitch.softbot
//! --smooth 1.5mm`, solved and molded once, then checked by code of its own: every part a
//! closed, outward 2-manifold lying on the bed; no two parts share volume (winding numbers);
//! the block less its parts is the cast part, its channels and the keys' gaps; the parting
//! faces are exactly planar; vertical rays through the halves find no undercut; and the
//! halves' thinnest wall at the cavity is at least the printed-wall minimum.

use std::sync::OnceLock;

use softbot::compile::CompileOptions;
use softbot::geometry::mold::{self, Mold, Role};
use softbot::geometry::{check, mass, Aabb, Mesh};
use softbot::{geometry, pipeline, smoothing};

/// The flexible hitch's molds at `--smooth 1.5mm`, and its smooth solid's volume (m³).
fn hitch() -> &'static (Vec<Mold>, f64) {
    static MOLDS: OnceLock<(Vec<Mold>, f64)> = OnceLock::new();
    MOLDS.get_or_init(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/flexible_hitch.softbot");
        let text = std::fs::read_to_string(path).unwrap();
        let options = CompileOptions::default();
        let (checked, compiled) = pipeline::compile(path, &text, &[], &options);
        let model = checked.model.unwrap();
        let compiled = pipeline::smooth(&model, compiled.unwrap(), Some(1.5e-3), path, &options);
        let designs = smoothing::designs(&compiled.design);
        let at = model.at_solution(&designs);
        let mut molds = geometry::stage::molds(&at, &designs, &[]).unwrap_or_else(|e| panic!("{}", e[0].message));
        let recipes = smoothing::recipes(&model, &compiled.design, &designs);
        mold::smooth_molds(&model, &mut molds, &recipes).unwrap_or_else(|e| panic!("{}", e[0].message));
        let solid = compiled.design.segments[0].smooth.as_ref().unwrap().evaluation.solid.measured.mass;
        (molds.into_iter().map(|(m, _)| m).collect(), solid)
    })
}

fn volume(b: &Aabb) -> f64 {
    (0..3).map(|k| (b.hi[k] - b.lo[k]).max(0.0)).product()
}

#[test]
fn the_smooth_hitch_is_cast_as_bonded_halves_round_the_smooth_solid() {
    let (molds, _) = hitch();
    let names: Vec<&str> = molds.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["hitch_segment.bottom", "hitch_segment.top"]);
    for m in molds {
        let s = m.smooth.as_ref().unwrap_or_else(|| panic!("{} is not smooth", m.name));
        assert_eq!(s.radius, 1.5e-3);
        assert!(m.bond.is_some(), "{}", m.name);
        println!(
            "{}: grid {} nodes, {} m, cavity {:e}, wall {:?}",
            m.name, s.nodes, s.spacing, s.agreement, s.cavity_wall
        );
    }
}

#[test]
fn every_smooth_mold_part_is_a_closed_outward_manifold_on_the_bed() {
    for m in &hitch().0 {
        for p in &m.parts {
            check::check(&p.mesh).unwrap_or_else(|d| panic!("{} {}: {d}", m.name, p.name));
            let v = mass::mass_properties(&p.mesh).mass;
            assert!(v > 0.0 && (v - p.volume).abs() <= 1e-12 * v, "{} {}: {v} vs {}", m.name, p.name, p.volume);
            let (lo, _) = p.flat_mesh().bounds().unwrap();
            assert!(lo[2].abs() < 1e-12, "{} {} is not on the bed: {lo:?}", m.name, p.name);
        }
    }
}

/// Just inside every few triangles of each part, no other part's winding number is nonzero.
#[test]
fn smooth_mold_parts_share_no_volume() {
    for m in &hitch().0 {
        for (a, pa) in m.parts.iter().enumerate() {
            for t in (0..pa.mesh.triangles.len()).step_by(7) {
                let c = pa.mesh.corners(t);
                let n = pa.mesh.normal(t);
                let p = [0, 1, 2].map(|k| (c[0][k] + c[1][k] + c[2][k]) / 3.0 - 1e-5 * n[k]);
                for (_, pb) in m.parts.iter().enumerate().filter(|&(b, _)| b != a) {
                    let (lo, hi) = pb.mesh.bounds().unwrap();
                    if (0..3).any(|k| p[k] < lo[k] || p[k] > hi[k]) {
                        continue;
                    }
                    let w = check::winding_number(&pb.mesh, p, |_| true);
                    assert!(w.abs() < 0.5, "{}: a point of `{}` lies in `{}` ({p:?})", m.name, pa.name, pb.name);
                }
            }
        }
    }
}

/// The block less every part and the bolts' holes is the cast part, its sprue and vents and
/// the keys' clearance gaps (exact circular frustums here: the meshed cones' chords are the
/// tolerance); the two cast pieces are the smooth solid less the prints' holes, plus the
/// hitches' square top edges on the bond plane.
#[test]
fn the_smooth_cavity_holds_the_cast_part_and_its_channels() {
    let (molds, solid) = hitch();
    let mut cast = 0.0;
    for m in molds {
        let parts: f64 = m.parts.iter().map(|p| mass::mass_properties(&p.mesh).mass).sum();
        let frustum =
            |f: &mold::Frustum| std::f64::consts::PI / 3.0 * (f.y1 - f.y0) * (f.r0 * f.r0 + f.r0 * f.r1 + f.r1 * f.r1);
        let k = m.settings.key;
        let gaps: f64 = m.key_pockets.iter().map(|b| volume(b) - 0.5 * k * k * k).sum::<f64>()
            + m.parts.iter().flat_map(|p| &p.sockets).map(frustum).sum::<f64>()
            - m.parts.iter().flat_map(|p| &p.pins).map(frustum).sum::<f64>();
        let empty = volume(&m.block) - parts - m.bolt_holes.iter().map(volume).sum::<f64>();
        let relative = (empty - gaps) / m.silicone_volume() - 1.0;
        println!(
            "{}: cavity {} mm^3, cast + channels {} mm^3 ({relative:e})",
            m.name,
            (empty - gaps) * 1e9,
            m.silicone_volume() * 1e9
        );
        assert!(relative.abs() < 1e-4, "{}: {relative:e}", m.name);
        cast += m.cast_volume + m.print_holes.iter().map(|h| volume(&h.hole)).sum::<f64>();
    }
    let relative = cast / solid - 1.0;
    println!("the cast pieces {} mm^3, the smooth solid {} mm^3 ({relative:e})", cast * 1e9, solid * 1e9);
    assert!(relative.abs() < 1e-3, "{relative:e}");
}

/// Every vertex of a half within a micrometre of the parting plane lies on it exactly.
#[test]
fn the_smooth_molds_parting_faces_are_planar() {
    for m in &hitch().0 {
        for p in m.parts.iter().filter(|p| matches!(p.role, Role::Lower | Role::Upper)) {
            let near: Vec<f64> =
                p.mesh.vertices.iter().map(|v| v[1]).filter(|y| (y - m.parting).abs() < 1e-6).collect();
            assert!(near.len() > 10, "{} {}", m.name, p.name);
            assert!(near.iter().all(|&y| y == m.parting), "{} {}: off the plane", m.name, p.name);
        }
    }
}

/// The heights where a vertical ray at (x, z) crosses `mesh`, sorted.
fn crossings(mesh: &Mesh, x: f64, z: f64) -> Option<Vec<f64>> {
    let mut ys = Vec::new();
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.vertices[i as usize]);
        let area = (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]) - (p[2][0] - p[0][0]) * (p[1][2] - p[0][2]);
        if area.abs() < 1e-20 {
            continue;
        }
        let w: Vec<f64> = (0..3)
            .map(|i| {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                ((p[k][0] - p[j][0]) * (z - p[j][2]) - (p[k][2] - p[j][2]) * (x - p[j][0])) / area
            })
            .collect();
        if w.iter().any(|&c| c < 0.0) {
            continue;
        }
        if w.iter().any(|&c| c < 1e-9) {
            return None;
        }
        ys.push(w[0] * p[0][1] + w[1] * p[1][1] + w[2] * p[2][1]);
    }
    ys.sort_by(f64::total_cmp);
    (ys.len() % 2 == 0).then_some(ys)
}

/// Over the part's footprint, a vertical ray meets the lower half in one run from the block's
/// bottom, and the lid in one run up to the block's top: neither locks the cast part.
#[test]
fn vertical_rays_find_no_undercut_in_the_smooth_halves() {
    for m in &hitch().0 {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (lo, hi) = (m.bounds.lo, m.bounds.hi);
        let mut clean = 0;
        for _ in 0..400 {
            let (x, z) = (lo[0] + next() * (hi[0] - lo[0]), lo[2] + next() * (hi[2] - lo[2]));
            for p in m.parts.iter().filter(|p| matches!(p.role, Role::Lower | Role::Upper)) {
                let Some(ys) = crossings(&p.mesh, x, z) else { continue };
                clean += 1;
                assert!(ys.len() <= 2, "{} {} at ({x}, {z}): runs {ys:?}", m.name, p.name);
                if let [a, b] = ys[..] {
                    let end = if p.role == Role::Lower { a - m.block.lo[1] } else { m.block.hi[1] - b };
                    assert!(end.abs() < 1e-9, "{} {} at ({x}, {z}): a run {a}..{b} off the block", m.name, p.name);
                }
            }
        }
        assert!(clean > 700, "{}: {clean} clean rays", m.name);
    }
}

#[test]
fn the_smooth_halves_keep_the_printed_wall_at_the_cavity() {
    for m in &hitch().0 {
        let (part, t, _) = m.smooth.as_ref().unwrap().cavity_wall.clone().expect("a wall at the cavity");
        assert!(t >= m.settings.printed_wall, "{} {part}: {t}", m.name);
    }
}

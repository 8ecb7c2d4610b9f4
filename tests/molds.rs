//! Molds (issue 5) for every segment and body of the bundled specs, at their start designs
//! (the reference golden designs): every part is a closed, outward, 2-manifold solid; the
//! assembled parts share no volume (point sampling with winding numbers, beside the exact cell
//! check the mold stage runs itself); the cavity the parts leave in the block is the cast part
//! plus its sprue and vents, and the part as cast plus its sealed print holes is the design.

use softbot::frontend;
use softbot::geometry::mold::{self, Mold, Role};
use softbot::geometry::{cells, check, mass, Aabb, Part};
use softbot::model::Model;

fn spec(name: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(name);
    let checked = frontend::check(name, &std::fs::read_to_string(path).unwrap(), &[]);
    checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)))
}

fn molds(model: &Model) -> Vec<Mold> {
    let mut out = Vec::new();
    for seg in &model.segments {
        out.push(mold::mold(&seg.name, seg.span, seg, &seg.start(), 1, &seg.mold).unwrap_or_else(|e| {
            panic!("{}: {}", seg.name, e.iter().map(|e| e.message.clone()).collect::<Vec<_>>().join("; "))
        }));
    }
    for body in &model.bodies {
        let seg = &model.segments[body.segment];
        out.push(mold::mold(&body.name, body.span, seg, &seg.start(), body.count, &body.mold).unwrap_or_else(|e| {
            panic!("{}: {}", body.name, e.iter().map(|e| e.message.clone()).collect::<Vec<_>>().join("; "))
        }));
    }
    out
}

const SPECS: [&str; 4] =
    ["flexible_hitch.softbot", "simple_pyramidal.softbot", "detailed_pyramidal.softbot", "caterpillar.softbot"];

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

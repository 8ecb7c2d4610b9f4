//! SMA anchors on the caterpillar (specs/caterpillar.softbot, Table 1 offsets): positions are
//! the solved centre of mass plus the offsets, four per segment, sixteen in the body joined by
//! twelve springs of rest length 2·Lga; the holes change the mesh's mass by exactly their
//! volume times the density, and the mesh with holes stays watertight. Also: `mold { }` and
//! `anchor { }` survive `softbot fmt`.

use softbot::compile::{self, CompileOptions};
use softbot::geometry::{self, BuildOptions};
use softbot::model::Model;
use softbot::{frontend, syntax};

fn caterpillar() -> (Model, compile::Compiled) {
    let text = std::fs::read_to_string("specs/caterpillar.softbot").unwrap();
    let checked = frontend::check("specs/caterpillar.softbot", &text, &[]);
    assert!(!checked.has_errors(), "{}", checked.render(false));
    let model = checked.model.unwrap();
    let compiled = compile::compile(&model, "caterpillar", &CompileOptions::default(), &mut |_, _, _| {});
    (model, compiled)
}

fn param(model: &Model, name: &str) -> f64 {
    model.parameters.iter().find(|p| p.name == name).unwrap().value
}

#[test]
fn anchors_sit_at_the_centre_of_mass_plus_table_1_offsets() {
    let (model, compiled) = caterpillar();
    let (lga, rga) = (param(&model, "Lga"), param(&model, "Rga"));
    let seg = &compiled.report.segments[0];
    let com = seg.quantities.as_ref().unwrap().com;
    assert_eq!(seg.anchors.len(), 4);
    let names: Vec<&str> = seg.anchors.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["sma", "sma[-x]", "sma[-z]", "sma[-x-z]"]);
    for a in &seg.anchors {
        let sx = if a.name.contains("-x") { -1.0 } else { 1.0 };
        let sz = if a.name.contains("-z") { -1.0 } else { 1.0 };
        let want = [com[0] + sx * -0.08 * lga, com[1] + 0.04 * rga, com[2] + sz * 0.9 * rga];
        for k in 0..3 {
            assert!((a.position[k] - want[k]).abs() <= 1e-12, "{}: {:?} vs {want:?}", a.name, a.position);
        }
    }
    let body = &compiled.report.body[0];
    assert_eq!(body.anchors.len(), 16);
    assert_eq!(body.springs.len(), 12);
    for s in &body.springs {
        assert!((s.rest_length - 2.0 * lga).abs() <= 1e-12, "{s:?}");
        let (from, to) = (s.from.split_once('/').unwrap(), s.to.split_once('/').unwrap());
        assert_eq!(from.1, to.1, "a spring joins same-named anchors");
        let copy = |c: &str| c.rsplit('_').next().unwrap().parse::<u32>().unwrap();
        assert_eq!(copy(to.0), copy(from.0) + 1, "a spring joins neighbouring copies");
    }
    // Body frame: each copy's anchors shifted by the copy's offset.
    for (i, dx) in body.segment_offsets.iter().enumerate() {
        for a in &seg.anchors {
            let name = format!("hitch_segment_{}/{}", i + 1, a.name);
            let b = body.anchors.iter().find(|b| b.name == name).unwrap();
            assert!((b.position[0] - (a.position[0] + dx)).abs() <= 1e-12);
            assert_eq!(b.position[1..], a.position[1..]);
        }
    }
}

#[test]
fn holes_change_the_mass_by_their_volume_and_keep_the_mesh_watertight() {
    let (model, compiled) = caterpillar();
    let designs = compiled.designs();
    let plain = geometry::build(&model, &designs).unwrap();
    let cut = geometry::build_with(&model, &designs, BuildOptions { anchor_holes: true }).unwrap();
    let seg = &model.segments[0];
    let density = seg.material.density;
    let hole = seg.anchors[0].hole.unwrap();
    let volume = 4.0 * hole.diameter * hole.diameter * hole.depth;
    for (p, c, copies) in [(&plain.segments[0], &cut.segments[0], 1.0), (&plain.bodies[0], &cut.bodies[0], 4.0)] {
        assert!(p.without_holes.is_none() && p.holes.is_empty());
        assert_eq!(c.holes.len(), 4);
        // The mesh with holes is a valid closed solid (build checks it) with more triangles.
        assert!(geometry::check::check(&c.mesh).is_ok());
        assert!(c.mesh.triangles.len() > p.mesh.triangles.len());
        let change = (c.measured.mass - p.measured.mass) * density;
        let want = -copies * volume * density;
        assert!((change - want).abs() <= 1e-9 * want.abs(), "{}: {change} vs {want}", c.name);
        assert_eq!(c.without_holes.unwrap(), p.measured);
    }
    // The report's closed-form hole effect says the same.
    let effect = compiled.report.segments[0].hole_effect.as_ref().unwrap();
    assert!((effect.volume - volume).abs() <= 1e-9 * volume);
    assert!((effect.mass_change + volume * density).abs() <= 1e-9 * volume * density);
    assert!(effect.com_change[1] < 0.0, "the holes are above the centre of mass: it drops");
    assert!(effect.principal_inertia_change.iter().all(|d| *d < 0.0));
}

#[test]
fn fmt_round_trips_mold_blocks_and_anchors() {
    let text = "material M {\n    density = 1070 kg/m^3;\n    youngs_modulus = 0.26 MPa;\n}\n\nsegment s {\n    material = M;\n    length = 40 mm;\n    prism b + {\n        h = 10 mm;\n        w = 10 mm;\n        l = 40 mm;\n        yc = 5 mm;\n    }\n    anchor a {\n        x = 1 mm; // a comment\n        y = 0 mm;\n        z = 2 mm;\n        hole = 0.6 mm;\n        depth = 4 mm;\n    }\n    mold {\n        wall = 5 mm;\n        parting = 20 mm;\n    }\n}\n\nbody b2 {\n    segment = s;\n    mold {\n        clearance = 0.3 mm;\n    }\n    count = 2;\n}\n";
    let (file, errors) = syntax::parse(text);
    assert!(errors.is_empty(), "{errors:?}");
    let formatted = syntax::format(&file, text);
    assert_eq!(formatted, text);
    let checked = frontend::check("t.softbot", text, &[]);
    assert!(!checked.has_errors(), "{}", checked.render(false));
    let model = checked.model.unwrap();
    assert_eq!(model.segments[0].mold.wall, 5e-3);
    assert_eq!(model.segments[0].mold.parting, Some(20e-3));
    assert!(model.segments[0].mold.spans.block.is_some() && model.segments[0].mold.spans.key.is_none());
    assert_eq!(model.bodies[0].mold.clearance, 0.3e-3);
    assert_eq!(model.bodies[0].mold.wall, softbot::model::MoldSettings::default().wall, "default");
    assert_eq!(model.segments[0].anchors.len(), 1, "no symmetry, no mirror copies");
}

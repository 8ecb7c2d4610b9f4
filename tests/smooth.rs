//! Smooth bodies (issue 12, docs/smoothing.md): the emitted STL is what the report says (mass
//! properties to 1e-6), the smooth solid meets the targets to 1e-4, no two neighbouring facets
//! meet at more than 20°, walls keep their thickness on the smooth solid, re-runs are
//! byte-identical, and on random designs (proptest) the mesh is a closed manifold whose volume
//! matches the closed form of a rounded box.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use softbot::geometry::smooth::{self, sdf, Piece};
use softbot::geometry::{check, mass, Mesh};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("softbot-smooth-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn compile_small(out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(["compile", "tests/smooth/small.softbot", "-o", out.to_str().unwrap(), "--format", "stl,json"])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// The STL read back (mm → m), vertices merged by stl_io.
fn read_stl(path: &Path) -> Mesh {
    let bytes = std::fs::read(path).unwrap();
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
    Mesh {
        vertices: stl.vertices.iter().map(|v| v.0.map(|c| f64::from(c) * 1e-3)).collect(),
        triangles: stl.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect(),
    }
}

#[test]
fn the_smooth_stl_meets_the_targets_and_its_mass_properties_are_the_reports() {
    let out = scratch("small");
    let run = compile_small(&out, &["--smooth", "1mm"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let seg = &report["segments"][0];
    let s = &seg["smooth"];
    assert_eq!(s["converged"], true);
    for row in s["rows"].as_array().unwrap() {
        let e = row["smooth_error"].as_f64().unwrap();
        assert!(e <= 1e-4, "{}: smooth error {e}", row["quantity"]);
    }
    // The emitted mesh's own divergence-theorem mass properties are the report's.
    let mesh = read_stl(&out.join("small.stl"));
    check::check(&mesh).expect("a closed 2-manifold");
    let density = seg["material"]["density"].as_f64().unwrap();
    let m = mass::mass_properties(&mesh);
    let mass = s["mass"].as_f64().unwrap();
    assert!((m.mass * density - mass).abs() <= 1e-6 * mass, "{} vs {mass}", m.mass * density);
    let size = 16e-3;
    for k in 0..3 {
        let c = s["com"][k].as_f64().unwrap();
        assert!((m.com[k] - c).abs() <= 1e-6 * size, "com {k}: {} vs {c}", m.com[k]);
        let i = s["inertia_tensor"][k][k].as_f64().unwrap();
        assert!((m.inertia[k][k] * density - i).abs() <= 1e-6 * i, "I{k}{k}: {} vs {i}", m.inertia[k][k] * density);
    }
    // The default tessellation: no two neighbouring facets at more than 20°, but for the hard
    // edges of the end faces x = ±L/2 = ±8 mm, cut flat (they bond to the next segment).
    let (angle, _) = smooth::worst_facets_off(&mesh, &[-8e-3, 8e-3]);
    assert!(smooth::max_facet_angle(&mesh) > 80.0, "the end faces' edges are hard");
    assert!(angle <= 20.0, "facets meet at {angle}°");
    assert!((angle - s["max_facet_angle"].as_f64().unwrap()).abs() < 0.5);
    // The smooth solid is not the boxes: it has curved faces everywhere (the boxes' 12
    // triangles per face would be ~100).
    assert!(mesh.triangles.len() > 10_000);
}

#[test]
fn smooth_compiles_are_byte_identical() {
    let (a, b) = (scratch("rerun-a"), scratch("rerun-b"));
    for out in [&a, &b] {
        let run = compile_small(out, &["--smooth", "1mm"]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    for f in ["small.stl", "report.json"] {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn a_smooth_radius_without_a_length_is_a_usage_error() {
    for bad in ["1.5", "0mm", "2g"] {
        let out = scratch("bad-radius");
        let run = compile_small(&out, &["--smooth", bad]);
        assert_eq!(run.status.code(), Some(2), "--smooth {bad}");
        assert!(String::from_utf8_lossy(&run.stderr).contains("--smooth"), "--smooth {bad}");
        assert!(!out.join("small.stl").exists());
    }
}

fn piece(lo: [f64; 3], hi: [f64; 3], positive: bool, parent: Option<usize>) -> Piece {
    Piece { name: String::new(), lo, hi, positive, parent, open_x: false, foot: false }
}

#[test]
fn a_thin_feature_gets_the_largest_radius_it_holds_and_a_parent_follows_its_void() {
    let mm = 1e-3;
    let pieces = vec![
        piece([-10.0 * mm, 0.0, -5.0 * mm], [10.0 * mm, 10.0 * mm, 5.0 * mm], true, None),
        // a void 1 mm thin, 2 mm walls above and below
        piece([-8.0 * mm, 2.0 * mm, -3.0 * mm], [8.0 * mm, 3.0 * mm, 3.0 * mm], false, Some(0)),
    ];
    let r = smooth::radii(&pieces, 3.0 * mm);
    assert!((r[1] - 0.5 * mm).abs() < 1e-12, "the void: half its 1 mm");
    assert!((r[0] - 2.5 * mm).abs() < 1e-12, "the parent: the void's radius plus its 2 mm wall");
}

/// The closed-form volume of a box of sides `s` with every edge rounded to `r`.
fn rounded_box_volume(s: [f64; 3], r: f64) -> f64 {
    let [a, b, c] = s.map(|x| x - 2.0 * r);
    a * b * c
        + 2.0 * r * (a * b + b * c + c * a)
        + std::f64::consts::PI * r * r * (a + b + c)
        + 4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

/// The thinnest wall round void `v` of `pieces`, measured on the smooth mesh: at every mesh
/// vertex on the void's surface, the depth inside the solid without its voids (the field is
/// 1-Lipschitz, so `−f` is at most the distance to the outer surface).
fn measured_wall(pieces: &[Piece], radius: f64, mesh: &Mesh, spacing: f64) -> f64 {
    let (field, _) = smooth::field(pieces, radius);
    let outer = sdf::SmoothField { voids: Vec::new(), ..field.clone() };
    let mut thinnest = f64::INFINITY;
    for &p in &mesh.vertices {
        let on_void = field.voids.iter().any(|b| b.distance(p).abs() < 1e-3 * spacing);
        if on_void {
            thinnest = thinnest.min(-outer.distance(p));
        }
    }
    thinnest
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Random hollow boxes on a foot: closed manifold meshes, facets within 20°, walls at
    /// least the design's thinnest wall, and a lone rounded box's mesh volume equal to its
    /// closed form to 1e-3 (the facets' chords, second order in the grid spacing: see
    /// `a_rounded_box_mesh_converges_to_its_closed_form_at_second_order`).
    #[test]
    fn random_smooth_solids(
        l in 8.0..14.0f64, h in 6.0..10.0f64, w in 6.0..10.0f64,
        t in 1.5..2.5f64, r in 0.8..1.5f64, foot in 2.0..4.0f64,
    ) {
        let mm = 1e-3;
        let body = piece([-l / 2.0 * mm, foot * mm, -w / 2.0 * mm], [l / 2.0 * mm, (foot + h) * mm, w / 2.0 * mm], true, None);
        let lone = smooth::smooth(std::slice::from_ref(&body), r * mm, None);
        prop_assert!(check::check(&lone.mesh).is_ok());
        let exact = rounded_box_volume([l * mm, h * mm, w * mm], lone.radii[0]);
        let v = mass::mass_properties(&lone.mesh).mass;
        prop_assert!((v - exact).abs() <= 1e-3 * exact, "volume {v} vs closed form {exact}");
        let void = piece(
            [(-l / 2.0 + t) * mm, (foot + t) * mm, (-w / 2.0 + t) * mm],
            [(l / 2.0 - t) * mm, (foot + h - t) * mm, (w / 2.0 - t) * mm],
            false,
            Some(0),
        );
        let leg = piece([-2.0 * mm, 0.0, -2.0 * mm], [2.0 * mm, foot * mm, 2.0 * mm], true, None);
        let pieces = vec![body, void, leg];
        let s = smooth::smooth(&pieces, r * mm, None);
        prop_assert!(check::check(&s.mesh).is_ok());
        // The decimated mesh (the one the files carry): closed, far fewer triangles, the same
        // mass properties up to rounding and the same facet angles.
        let d = s.clone().decimated();
        prop_assert!(check::check(&d.mesh).is_ok());
        prop_assert!(2 * d.mesh.triangles.len() < s.mesh.triangles.len(), "{} of {}", d.mesh.triangles.len(), s.mesh.triangles.len());
        let (full, dec) = (&s.measured, &d.measured);
        prop_assert!((full.mass - dec.mass).abs() <= 1e-9 * full.mass, "mass {} vs {} (rel {})", full.mass, dec.mass, (full.mass - dec.mass) / full.mass);
        for k in 0..3 {
            prop_assert!((full.com[k] - dec.com[k]).abs() <= 1e-9 * l * mm);
            prop_assert!((full.inertia[k][k] - dec.inertia[k][k]).abs() <= 1e-9 * full.inertia[k][k]);
        }
        prop_assert!((smooth::max_facet_angle(&d.mesh) - smooth::max_facet_angle(&s.mesh)).abs() < 1e-6);
        let angle = smooth::max_facet_angle(&s.mesh);
        prop_assert!(angle <= 20.0, "facets meet at {angle}°");
        let wall = measured_wall(&pieces, r * mm, &s.mesh, s.spacing);
        prop_assert!(wall >= t * mm * (1.0 - 1e-6), "wall {} mm < {t} mm", wall * 1e3);
    }
}

#[test]
fn a_rounded_box_mesh_converges_to_its_closed_form_at_second_order() {
    let mm = 1e-3;
    let b = piece([-5.0 * mm, 0.0, -4.0 * mm], [5.0 * mm, 7.0 * mm, 4.0 * mm], true, None);
    let r = 1.0 * mm;
    let exact = rounded_box_volume([10.0 * mm, 7.0 * mm, 8.0 * mm], r);
    let default = smooth::smooth(std::slice::from_ref(&b), r, None);
    let finer = smooth::smooth(std::slice::from_ref(&b), r, Some(0.5 * default.spacing));
    let err = |m: &Mesh| (mass::mass_properties(m).mass - exact).abs() / exact;
    let (e1, e2) = (err(&default.mesh), err(&finer.mesh));
    assert!(e1 <= 1e-3, "default spacing: {e1}");
    assert!(e2 <= 0.35 * e1, "half the spacing: {e2} (default {e1}): not second order");
}

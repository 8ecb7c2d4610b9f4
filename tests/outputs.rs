//! `softbot compile`'s outputs end to end: every format, names from the spec, byte-identical
//! re-runs, `--format`, `--stl-ascii`, `--debug-voids`, and what each file holds (read back
//! with stl_io and gltf-json). The real tools' checks are in tests/interop.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn softbot(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("softbot-outputs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn compile(spec: &str, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["compile", spec, "-o", out.to_str().unwrap(), "--starts", "2"];
    args.extend_from_slice(extra);
    softbot(&args)
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Volume (mm³) of an STL read back with stl_io.
fn stl_volume(bytes: &[u8]) -> (f64, usize) {
    let mesh = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
    mesh.validate().unwrap();
    let v = |i: usize| mesh.vertices[i].0.map(f64::from);
    let volume = mesh
        .faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.vertices.map(v);
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum();
    (volume, mesh.faces.len())
}

/// The JSON document of a .glb, after checking the container.
fn glb_json(bytes: &[u8]) -> gltf_json::Root {
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32::from_le_bytes(bytes[4..8].try_into().unwrap()), 2);
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, bytes.len());
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let bin_at = 20 + json_len;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    gltf_json::deserialize::from_slice(&bytes[20..bin_at]).unwrap()
}

fn report_volume_mm3(dir: &Path, segment: &str) -> f64 {
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    let s = r["segments"].as_array().unwrap().iter().find(|s| s["name"] == segment).unwrap();
    s["quantities"]["mass"].as_f64().unwrap() / s["material"]["density"].as_f64().unwrap() * 1e9
}

#[test]
fn compile_writes_every_format_named_after_the_segments_and_bodies_and_reruns_byte_identically() {
    let (a, b) = (scratch("all-a"), scratch("all-b"));
    for dir in [&a, &b] {
        let out = compile("specs/caterpillar.softbot", dir, &[]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        assert!(text(&out.stdout).contains("caterpillar.glb"));
    }
    let expected = [
        "caterpillar.glb",
        "caterpillar.py",
        "caterpillar.scad",
        "caterpillar.stl",
        "hitch_segment.glb",
        "hitch_segment.py",
        "hitch_segment.scad",
        "hitch_segment.stl",
        "report.html",
        "report.json",
    ];
    assert_eq!(files(&a), expected);
    for f in expected {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs between runs");
    }

    // Binary STL, mm: the segment's volume, and the body's four times it.
    let seg = report_volume_mm3(&a, "hitch_segment");
    let (v, _) = stl_volume(&std::fs::read(a.join("hitch_segment.stl")).unwrap());
    assert!((v - seg).abs() <= 1e-6 * seg, "{v} vs {seg}");
    let (v, _) = stl_volume(&std::fs::read(a.join("caterpillar.stl")).unwrap());
    assert!((v - 4.0 * seg).abs() <= 1e-6 * 4.0 * seg, "{v} vs 4 x {seg}");

    // GLB: a root node named after the body, a node per segment copy, the body's material.
    let root = glb_json(&std::fs::read(a.join("caterpillar.glb")).unwrap());
    let names: Vec<&str> = root.nodes.iter().filter_map(|n| n.name.as_deref()).filter(|n| !n.contains('/')).collect();
    assert_eq!(names, ["hitch_segment_1", "hitch_segment_2", "hitch_segment_3", "hitch_segment_4", "caterpillar"]);
    // The SMA anchors: empty nodes, four children of each copy's node, named COPY/ANCHOR.
    for copy in root.nodes.iter().filter(|n| n.mesh.is_some()) {
        let copy_name = copy.name.clone().unwrap();
        let children: Vec<&gltf_json::Node> =
            copy.children.as_ref().unwrap().iter().map(|i| &root.nodes[i.value()]).collect();
        let names: Vec<String> = children.iter().map(|n| n.name.clone().unwrap()).collect();
        let want: Vec<String> =
            ["sma", "sma[-x]", "sma[-z]", "sma[-x-z]"].iter().map(|a| format!("{copy_name}/{a}")).collect();
        assert_eq!(names, want);
        assert!(children.iter().all(|n| n.mesh.is_none() && n.translation.is_some()));
    }
    assert_eq!(root.materials.len(), 1);
    assert_eq!(root.materials[0].name.as_deref(), Some("caterpillar"));
    for mesh in &root.meshes {
        let attributes = &mesh.primitives[0].attributes;
        assert_eq!(attributes.len(), 2, "positions and normals");
        for (semantic, accessor) in attributes {
            let acc = &root.accessors[accessor.value()];
            let is_position =
                matches!(semantic, gltf_json::validation::Checked::Valid(gltf_json::mesh::Semantic::Positions));
            assert_eq!(acc.min.is_some() && acc.max.is_some(), is_position);
        }
    }

    // The scripts: the solved variables with Customizer bounds, a module per segment.
    let scad = std::fs::read_to_string(a.join("caterpillar.scad")).unwrap();
    assert!(scad.contains("/* [hitch_segment] */"));
    assert!(scad.lines().any(|l| l.starts_with("body_h = ") && l.ends_with("; // [1:60]")), "{scad}");
    assert!(scad.contains("module hitch_segment() {") && scad.contains("module caterpillar() {"));
    assert!(scad.contains("translate([") && scad.contains("cube(["));
    let py = std::fs::read_to_string(a.join("caterpillar.py")).unwrap();
    assert!(py.contains("def hitch_segment():") && py.contains("def caterpillar():"));
    assert!(py.contains("caterpillar.step") && py.contains("caterpillar.cadquery.stl"));
    for dir in [a, b] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn format_json_writes_only_the_report_as_before() {
    let (json, all) = (scratch("json"), scratch("json-all"));
    let out = compile("specs/flexible_hitch.softbot", &json, &["--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(files(&json), ["report.json"]);
    let out = compile("specs/flexible_hitch.softbot", &all, &[]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(std::fs::read(json.join("report.json")).unwrap(), std::fs::read(all.join("report.json")).unwrap());
    for dir in [json, all] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn stl_ascii_reads_back_as_the_same_mesh() {
    let (ascii, binary) = (scratch("ascii"), scratch("binary"));
    assert_eq!(
        compile("specs/flexible_hitch.softbot", &ascii, &["--format", "stl", "--stl-ascii"]).status.code(),
        Some(0)
    );
    assert_eq!(compile("specs/flexible_hitch.softbot", &binary, &["--format", "stl,json"]).status.code(), Some(0));
    assert_eq!(files(&ascii), ["hitch_segment.stl"]);
    let a = std::fs::read(ascii.join("hitch_segment.stl")).unwrap();
    assert!(a.starts_with(b"solid hitch_segment\n") && a.ends_with(b"endsolid hitch_segment\n"));
    let b = std::fs::read(binary.join("hitch_segment.stl")).unwrap();
    let ((va, na), (vb, nb)) = (stl_volume(&a), stl_volume(&b));
    assert_eq!(na, nb);
    assert!((va - vb).abs() <= 1e-9 * vb);
    let seg = report_volume_mm3(&binary, "hitch_segment");
    assert!((vb - seg).abs() <= 1e-6 * seg);
    for dir in [ascii, binary] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn debug_voids_adds_translucent_void_nodes() {
    let dir = scratch("voids");
    assert_eq!(
        compile("specs/flexible_hitch.softbot", &dir, &["--format", "glb", "--debug-voids"]).status.code(),
        Some(0)
    );
    let root = glb_json(&std::fs::read(dir.join("hitch_segment.glb")).unwrap());
    let names: Vec<&str> = root.nodes.iter().filter_map(|n| n.name.as_deref()).filter(|n| !n.contains('/')).collect();
    assert_eq!(names, ["hitch_segment", "hitch_segment voids", "hitch_segment"]);
    let voids = &root.materials[1];
    assert_eq!(voids.name.as_deref(), Some("hitch_segment voids"));
    assert!(matches!(voids.alpha_mode, gltf_json::validation::Checked::Valid(gltf_json::material::AlphaMode::Blend)));
    assert!(voids.pbr_metallic_roughness.base_color_factor.0[3] < 1.0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn unknown_formats_are_usage_errors() {
    let dir = scratch("unknown");
    let out = compile("specs/flexible_hitch.softbot", &dir, &["--format", "stl,obj"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown output format `obj`"), "{}", text(&out.stderr));
    assert!(!dir.exists());
}

#[test]
fn a_design_with_overlapping_prisms_fails_with_exit_1_and_no_mesh() {
    let dir = scratch("overlap");
    let out = compile("tests/cases/compile/overlapping_prisms.softbot", &dir, &[]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let e = text(&out.stderr);
    assert!(e.contains("softbot::geometry") && e.contains("prisms `base` and `hump`"), "{e}");
    // The report, and report.html drawing the design that cannot be built; no mesh.
    assert_eq!(files(&dir), ["report.html", "report.json"]);
    let _ = std::fs::remove_dir_all(dir);
}

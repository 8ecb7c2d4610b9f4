//! The language front end of issue 10: imports (`import`, `use ... with { }`), the material
//! library, `defaults { }`, a free segment length, sweeps (`-D NAME=LO..HI:N`), the rule for
//! units and names, and how diagnostics are shown (the right file, short snippets).

use std::path::{Path, PathBuf};
use std::process::Command;

use softbot::compile::{self, CompileOptions};
use softbot::diagnostic::{Diagnostics, Error, ErrorKind, Span};
use softbot::frontend;
use softbot::model::{Model, Quantity, Tolerance};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh folder under the target dir for spec files that import each other.
fn scratch(name: &str) -> PathBuf {
    let dir = root().join("target").join("frontend-tests").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn check_file(path: &Path, defines: &[String]) -> frontend::Checked {
    let text = std::fs::read_to_string(path).unwrap();
    frontend::check(&path.display().to_string(), &text, defines)
}

fn model(path: &Path) -> Model {
    let c = check_file(path, &[]);
    assert!(!c.has_errors(), "{}", c.render(false));
    c.model.unwrap()
}

fn hitch_path() -> String {
    root().join("specs/flexible_hitch.softbot").display().to_string()
}

/// A small valid segment using `material` and `length` as given, with extra statements.
fn segment(material: &str, length: &str, extra: &str) -> String {
    format!(
        "segment s {{\n    material = {material};\n    length = {length};\n    symmetry fore_aft, bilateral;\n    \
         prism body + {{\n        h = free 5 mm .. 30 mm start 10 mm;\n        w = free 5 mm .. 30 mm start 10 mm;\n        \
         l = length;\n        yc = body.h / 2;\n    }}\n    target mass = 2 g;\n{extra}}}\n"
    )
}

#[test]
fn the_caterpillar_imports_its_segment_and_adds_only_the_anchor_holes() {
    let hitch = model(&root().join("specs/flexible_hitch.softbot"));
    let cat = model(&root().join("specs/caterpillar.softbot"));
    let (h, c) = (&hitch.segments[0], &cat.segments[0]);
    assert_eq!(h.name, c.name);
    assert_eq!(h.prisms.len(), c.prisms.len());
    assert_eq!(c.constraints.len(), h.constraints.len() + 2, "the two anchor constraints are added");
    let values = |s: &softbot::model::Segment| -> Vec<(Quantity, f64, f64)> {
        s.targets.iter().map(|t| (t.quantity, t.value, t.weight)).collect()
    };
    assert_eq!(values(h), values(c));
    assert!(h.anchors.iter().all(|a| a.hole.is_none()));
    assert!(c.anchors.iter().all(|a| a.hole.is_some()), "the caterpillar's anchors have holes");
    let t = c.variables.iter().find(|v| v.name == "t").unwrap();
    assert_eq!(t.start, 4e-3, "`with` replaced the let's start value");
    assert_eq!(cat.bodies[0].count, 4);
    // Solved, the caterpillar still meets all six targets.
    let options =
        CompileOptions { solve: softbot::solve::Options { starts: 4, ..Default::default() }, ..Default::default() };
    let compiled = compile::compile(&cat, "caterpillar", &options, &mut |_, _, _| {});
    assert!(compiled.all_met());
}

#[test]
fn use_with_overrides_a_parameter_of_the_imported_file() {
    let dir = scratch("use_override");
    let spec = dir.join("soft.softbot");
    std::fs::write(
        &spec,
        format!("use hitch_segment from \"{}\" with {{\n    E = 0.1 MPa;\n    tmin = 3 mm;\n}};\n", hitch_path()),
    )
    .unwrap();
    let m = model(&spec);
    assert_eq!(m.segments[0].material.youngs_modulus, 0.1e6);
    assert_eq!(m.parameters.iter().find(|p| p.name == "tmin").unwrap().value, 3e-3);
    // -D still sets an imported parameter.
    let c = check_file(&spec, &["E=0.2MPa".to_string()]);
    assert_eq!(c.model.unwrap().segments[0].material.youngs_modulus, 0.2e6);
}

#[test]
fn a_name_defined_in_two_files_is_reported_with_both_places() {
    let dir = scratch("clash");
    let spec = dir.join("clash.softbot");
    std::fs::write(&spec, format!("param E = 1 MPa;\nimport \"{}\";\n", hitch_path())).unwrap();
    let c = check_file(&spec, &[]);
    assert!(c.has_errors());
    let text = c.render(false);
    assert!(text.contains("`E` is defined twice"), "{text}");
    assert!(text.contains("clash.softbot:1:7"), "the spec's E is shown: {text}");
    assert!(text.contains("flexible_hitch.softbot:"), "the other file is named: {text}");
}

#[test]
fn an_import_reached_twice_brings_its_items_once() {
    let dir = scratch("diamond");
    std::fs::write(
        dir.join("common.softbot"),
        "param rho = 1070 kg/m^3;\nmaterial M { density = rho; youngs_modulus = 0.2 MPa; }\n",
    )
    .unwrap();
    std::fs::write(dir.join("a.softbot"), format!("import \"common.softbot\";\n{}", segment("M", "20 mm", "")))
        .unwrap();
    let b = segment("M", "30 mm", "").replace("segment s", "segment t");
    std::fs::write(dir.join("b.softbot"), format!("import \"common.softbot\";\n{b}")).unwrap();
    std::fs::write(dir.join("main.softbot"), "import \"a.softbot\";\nimport \"b.softbot\";\n").unwrap();
    let m = model(&dir.join("main.softbot"));
    assert_eq!(m.segments.len(), 2);
    assert_eq!(m.parameters.len(), 1);
    assert_eq!(m.materials.len(), 1);
}

#[test]
fn a_second_use_of_a_file_cannot_set_its_parameters_again() {
    let dir = scratch("second_use");
    let text = std::fs::read_to_string(root().join("specs/flexible_hitch.softbot")).unwrap();
    let two = format!(
        "{text}\n{}",
        text[text.find("segment hitch_segment").unwrap()..].replace("segment hitch_segment", "segment other")
    );
    std::fs::write(dir.join("two.softbot"), two).unwrap();
    let spec = dir.join("main.softbot");
    std::fs::write(
        &spec,
        "use hitch_segment from \"two.softbot\";\nuse other from \"two.softbot\" with {\n    E = 0.3 MPa;\n};\n",
    )
    .unwrap();
    let text = check_file(&spec, &[]).render(false);
    assert!(text.contains("parameter `E` of `two.softbot` is already imported"), "{text}");
    // Without the second value, both segments share the file's parameters once.
    std::fs::write(&spec, "use hitch_segment from \"two.softbot\";\nuse other from \"two.softbot\";\n").unwrap();
    let m = model(&spec);
    assert_eq!(m.segments.len(), 2);
    assert_eq!(m.parameters.iter().filter(|p| p.name == "E").count(), 1);
}

#[test]
fn importing_a_device_a_folder_or_a_binary_file_is_a_diagnostic() {
    let dir = scratch("not_a_spec");
    std::fs::write(dir.join("blob.softbot"), [0u8, 159, 146, 150, 1, 2]).unwrap();
    for (path, want) in [("/dev/zero", "is not a file"), (".", "is not a file"), ("blob.softbot", "is not a text spec")]
    {
        let spec = dir.join("main.softbot");
        std::fs::write(&spec, format!("import \"{path}\";\n")).unwrap();
        let text = check_file(&spec, &[]).render(false);
        assert!(text.contains("softbot::import") && text.contains(want), "{path}: {text}");
    }
}

#[test]
fn an_import_cycle_between_two_files_is_a_diagnostic() {
    let dir = scratch("cycle");
    std::fs::write(dir.join("a.softbot"), "import \"b.softbot\";\n").unwrap();
    std::fs::write(dir.join("b.softbot"), "import \"a.softbot\";\n").unwrap();
    let c = check_file(&dir.join("a.softbot"), &[]);
    let text = c.render(false);
    assert!(
        text.contains("softbot::import") && text.contains("import cycle: `a.softbot` → `b.softbot` → `a.softbot`"),
        "{text}"
    );
    assert!(text.contains("b.softbot:1:8"), "the cycle is reported in b.softbot, at its import: {text}");
}

#[test]
fn library_materials_need_no_definition_and_a_different_own_definition_warns() {
    let dir = scratch("library");
    let spec = dir.join("eco.softbot");
    std::fs::write(&spec, segment("Ecoflex0030", "20 mm", "")).unwrap();
    let m = model(&spec);
    let mat = &m.segments[0].material;
    assert_eq!((mat.name.as_str(), mat.density), ("Ecoflex0030", 1070.0));
    assert!((mat.youngs_modulus - 10.0 * 6894.757 * 12.0 / 7.0).abs() < 1e-6);
    // A typo suggests the library name.
    std::fs::write(&spec, segment("Ecoflex030", "20 mm", "")).unwrap();
    let text = check_file(&spec, &[]).render(false);
    assert!(text.contains("did you mean `Ecoflex0030`?"), "{text}");
    // The spec's own definition shadows the built-in, with a warning when it differs.
    let own = "material DragonSkin10 { density = 1100 kg/m^3; youngs_modulus = 0.3 MPa; }\n";
    std::fs::write(&spec, format!("{own}{}", segment("DragonSkin10", "20 mm", ""))).unwrap();
    let c = check_file(&spec, &[]);
    assert!(!c.has_errors());
    assert_eq!(c.model.as_ref().unwrap().segments[0].material.density, 1100.0);
    assert!(c.render(false).contains("shadows the built-in `DragonSkin10`"));
    // The bundled specs' own Dragon Skin 10 equals the library's: no warning.
    let c = check_file(&root().join("specs/flexible_hitch.softbot"), &[]);
    assert!(c.diagnostics.iter().all(|d| d.errors.is_empty()), "{}", c.render(false));
}

#[test]
fn defaults_give_targets_their_tolerance_and_weight_unless_they_have_their_own() {
    let dir = scratch("defaults");
    let spec = dir.join("d.softbot");
    let extra = "    target com.y = 5 mm tolerance 2 %;\n";
    std::fs::write(
        &spec,
        format!(
            "defaults {{\n    tolerance = 0.5 %;\n    weight = 3;\n}}\n{}",
            segment("DragonSkin10", "20 mm", extra)
        ),
    )
    .unwrap();
    let m = model(&spec);
    let t = &m.segments[0].targets;
    let mass = t.iter().find(|t| t.quantity == Quantity::Mass).unwrap();
    let com = t.iter().find(|t| t.quantity == Quantity::ComY).unwrap();
    assert_eq!(mass.tolerance, Tolerance::Relative(0.005));
    assert_eq!(mass.weight, 3.0);
    assert_eq!(com.tolerance, Tolerance::Relative(0.02));
    assert_eq!(com.weight, 3.0);
}

#[test]
fn a_free_length_is_solved_and_bodies_join_at_the_solved_length() {
    let dir = scratch("free_length");
    let spec = dir.join("free.softbot");
    let text = std::fs::read_to_string(root().join("specs/flexible_hitch.softbot"))
        .unwrap()
        .replace("    length = 2 * Lga;", "    length = free 30 mm .. 50 mm start 38.6 mm;");
    std::fs::write(&spec, format!("{text}\nbody two {{\n    segment = hitch_segment;\n    count = 2;\n}}\n")).unwrap();
    let m = model(&spec);
    let seg = &m.segments[0];
    assert!(seg.length_expr.is_some());
    assert_eq!(seg.length, 38.6e-3, "before solving: the start value");
    let summary = softbot::emit::summary::summary(&m, "free");
    assert!(summary.contains("length free (start 38.6 mm)"), "{summary}");
    let v = seg.variables.iter().find(|v| v.name == "length").unwrap();
    assert_eq!((v.min, v.max), (30e-3, 50e-3));
    let compiled = compile::compile(&m, "free", &CompileOptions::default(), &mut |_, _, _| {});
    assert!(compiled.all_met());
    let x: Vec<f64> = compiled.report.segments[0].variables.iter().map(|v| v.value).collect();
    let solved = seg.length_at(&x);
    assert!((30e-3..=50e-3).contains(&solved));
    let at = m.at_solution(&[x]);
    assert_eq!(at.segments[0].length, solved);
    let body = &compiled.report.body[0];
    assert!((body.length - 2.0 * solved).abs() < 1e-12);
    assert!(body.joints_ok, "copies meet face to face at the solved length");
    // A fixed length serializes as before: no `length_expr` in the model JSON.
    let fixed = model(&root().join("specs/flexible_hitch.softbot"));
    assert!(!serde_json::to_string(&fixed).unwrap().contains("length_expr"));
    // Only the length can be free.
    std::fs::write(
        &spec,
        segment("DragonSkin10", "20 mm", "").replace("material = DragonSkin10;", "material = free 1 mm .. 2 mm;"),
    )
    .unwrap();
    let text = check_file(&spec, &[]).render(false);
    assert!(text.contains("a segment's `material` cannot be free"), "{text}");
}

#[test]
fn no_value_may_be_named_like_a_unit_and_units_after_numbers_are_units() {
    let dir = scratch("units");
    let spec = dir.join("u.softbot");
    std::fs::write(&spec, format!("param g = 2;\n{}", segment("DragonSkin10", "20 mm", "    let mm = 3 mm;\n")))
        .unwrap();
    let text = check_file(&spec, &[]).render(false);
    assert!(text.contains("`g` is a unit; a parameter cannot be named like one"), "{text}");
    assert!(text.contains("`mm` is a unit; a prism or `let` cannot be named like one"), "{text}");
    // `2 mm * m` is a unit product (an area), so it cannot be a length.
    std::fs::write(&spec, format!("param y = 2 mm * m;\n{}", segment("DragonSkin10", "y", ""))).unwrap();
    let text = check_file(&spec, &[]).render(false);
    assert!(text.contains("must be a length, but this is an area"), "{text}");
    assert!(text.contains("`y` is defined here as an area"), "the definition is shown too: {text}");
}

#[test]
fn the_formatter_keeps_the_new_syntax_and_is_idempotent() {
    let text = "// top\nimport   \"a.softbot\" ;\ndefaults { tolerance = 0.5%; weight=2; }\nuse s from \"b//c.softbot\" with {\n  E = 0.3MPa; // why\n  length = free 30mm..50mm start 40mm;\n  constraint t>=2mm;\n};\nuse t from \"c.softbot\";\n";
    let (file, errors) = softbot::syntax::parse(text);
    assert!(errors.is_empty(), "{errors:?}");
    let once = softbot::syntax::format(&file, text);
    assert_eq!(
        once,
        "// top\nimport \"a.softbot\";\ndefaults {\n    tolerance = 0.5%;\n    weight = 2;\n}\nuse s from \"b//c.softbot\" with {\n    E = 0.3 MPa; // why\n    length = free 30 mm .. 50 mm start 40 mm;\n    constraint t >= 2 mm;\n};\nuse t from \"c.softbot\";\n"
    );
    let (again, errors) = softbot::syntax::parse(&once);
    assert!(errors.is_empty());
    assert_eq!(softbot::syntax::format(&again, &once), once);
    // `//` inside a quoted path is not a comment.
    assert_eq!(again.comments.len(), 2);
}

#[test]
fn a_long_label_shows_only_its_first_line() {
    let text: String = (1..=40).map(|i| format!("line {i}\n")).collect();
    let e = Error::new(ErrorKind::Geometry, Span::new(0, text.len() - 1), "a block-wide problem").label("this block");
    let rendered = Diagnostics::new("x.softbot", text, vec![e]).render(false);
    assert!(rendered.contains("line 1") && !rendered.contains("line 20"), "{rendered}");
    assert!(rendered.lines().count() < 10, "{rendered}");
}

#[test]
fn errors_about_no_text_render_without_a_location() {
    let e = Error::new(ErrorKind::Interrupted, Span::new(0, 0), "interrupted").hint("run it again");
    let rendered = Diagnostics::unplaced(vec![e]).render(false);
    assert!(rendered.contains("interrupted") && rendered.contains("run it again"), "{rendered}");
    assert!(!rendered.contains(":1:1") && !rendered.contains("╭─["), "{rendered}");
}

fn softbot(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_softbot")).args(args).current_dir(root()).output().unwrap()
}

#[test]
fn a_sweep_prints_one_row_per_point_and_writes_nothing() {
    let out_dir = scratch("sweep").join("out");
    let out = softbot(&[
        "compile",
        "specs/flexible_hitch.softbot",
        "-o",
        out_dir.to_str().unwrap(),
        "-D",
        "E=0.1MPa..0.6MPa:6",
        "--starts",
        "4",
    ]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{table}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(table.starts_with("sweep over E (6 values): 6 points"), "{table}");
    let rows: Vec<&str> = table.lines().skip(2).collect();
    assert_eq!(rows.len(), 6, "{table}");
    for (row, e) in rows.iter().zip(["0.1 MPa", "0.2 MPa", "0.3 MPa", "0.4 MPa", "0.5 MPa", "0.6 MPa"]) {
        assert!(row.trim_start().starts_with(e), "{row}");
        assert!(row.ends_with("yes"), "{row}");
        assert!(row.contains("152.000 N/m"), "{row}");
    }
    assert!(!out_dir.exists(), "a sweep writes no files");
    // Two swept parameters give the product grid; eval needs no solve.
    let out = softbot(&["eval", "specs/flexible_hitch.softbot", "-D", "E=0.1MPa..0.6MPa:2", "-D", "Lga=18mm..20mm:3"]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.starts_with("sweep over E (2 values) × Lga (3 values): 6 points"), "{table}");
    assert_eq!(table.lines().count(), 8, "{table}");
    // A malformed sweep is a diagnostic in the -D text.
    let out = softbot(&["eval", "specs/flexible_hitch.softbot", "-D", "E=0.1MPa..0.6MPa"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a sweep needs its number of points"));
}

#[test]
fn eval_prints_the_modulus_as_check_does() {
    let out = softbot(&["eval", "specs/flexible_hitch.softbot", "-D", "E=0.069MPa"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("E 0.069 MPa"), "{text}");
    assert!(!text.contains("0.06899999"), "{text}");
}

#[test]
fn the_materials_command_lists_the_library_with_sources() {
    let out = softbot(&["materials"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["DragonSkin10", "Ecoflex0050", "Sylgard184", "ElastosilM4601", "technical data sheet", "estimate"] {
        assert!(text.contains(name), "{name} missing:\n{text}");
    }
}

//! The `softbot` binary end to end: exit codes, `-D` overrides, `fmt`, hostile files.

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

#[test]
fn check_accepts_a_bundled_spec_and_prints_its_summary() {
    let out = softbot(&["check", "specs/flexible_hitch.softbot"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("specs/flexible_hitch.softbot: valid"));
    assert!(s.contains("hitch[-x]") && s.contains("mirror of hitch"), "{s}");
    assert!(s.contains("free variables (12)"), "{s}");
    assert!(s.contains("targets (6)"), "{s}");
}

#[test]
fn check_rejects_a_bad_spec_with_exit_code_1() {
    let out = softbot(&["check", "tests/cases/check/typo_in_name.softbot"]);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("did you mean `body.h`?"), "{e}");
    assert!(e.contains("typo_in_name.softbot:20:14"), "{e}");
    assert!(out.stdout.is_empty());
}

#[test]
fn usage_errors_and_unreadable_files_exit_with_2() {
    assert_eq!(softbot(&["check"]).status.code(), Some(2));
    assert_eq!(softbot(&["frobnicate"]).status.code(), Some(2));
    let out = softbot(&["check", "specs/no_such_file.softbot"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read"));
}

#[test]
fn define_overrides_a_parameter_with_units() {
    let out = softbot(&["check", "specs/flexible_hitch.softbot", "-D", "Lga=20mm"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("param Lga = 20 mm  (set by -D)"), "{s}");
    assert!(s.contains("length 40 mm"), "{s}");
}

#[test]
fn define_rejects_unknown_names_and_wrong_dimensions() {
    let out = softbot(&["check", "specs/flexible_hitch.softbot", "-D", "Lgb=20mm"]);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("the spec has no parameter `Lgb`") && e.contains("did you mean `Lga`?"), "{e}");

    let out = softbot(&["check", "specs/flexible_hitch.softbot", "-D", "Lga=20g"]);
    assert_eq!(out.status.code(), Some(1));
    let e = text(&out.stderr);
    assert!(e.contains("`Lga` is a length, but this value is a mass"), "{e}");

    let out = softbot(&["check", "specs/flexible_hitch.softbot", "-D", "Lga=20"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("add a unit"), "{}", text(&out.stderr));

    let out = softbot(&["check", "specs/flexible_hitch.softbot", "-D", "Lga"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("expected NAME=VALUE"));
}

#[test]
fn check_json_prints_the_model() {
    let out = softbot(&["check", "--json", "specs/simple_pyramidal.softbot"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let seg = &v["segments"][0];
    assert_eq!(seg["name"], "simple_pyramidal");
    assert_eq!(seg["prisms"].as_array().unwrap().len(), 10);
    assert!((seg["length"].as_f64().unwrap() - 0.0386).abs() < 1e-15);
}

#[test]
fn fmt_check_passes_on_canonical_specs_and_fails_on_messy_ones() {
    assert_eq!(softbot(&["fmt", "--check", "specs/caterpillar.softbot"]).status.code(), Some(0));
    let dir = std::env::temp_dir().join(format!("softbot-fmt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let messy = dir.join("messy.softbot");
    std::fs::write(&messy, "param   a=1mm ;// keep me\nmaterial M{density=1 kg/m^3;youngs_modulus=(1 MPa);}\n")
        .unwrap();
    let p = messy.to_str().unwrap();
    assert_eq!(softbot(&["fmt", "--check", p]).status.code(), Some(1));
    let out = softbot(&["fmt", p]);
    assert_eq!(out.status.code(), Some(0));
    let formatted = text(&out.stdout);
    assert_eq!(
        formatted,
        "param a = 1 mm; // keep me\nmaterial M {\n    density = 1 kg/m^3;\n    youngs_modulus = 1 MPa;\n}\n"
    );
    assert_eq!(softbot(&["fmt", "--write", p]).status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&messy).unwrap(), formatted);
    assert_eq!(softbot(&["fmt", "--check", p]).status.code(), Some(0));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hostile_files_are_diagnosed_not_crashed_on() {
    let dir = std::env::temp_dir().join(format!("softbot-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // 50 MB of parameters.
    let big = dir.join("big.softbot");
    let line = "param p = 1 mm;\n";
    std::fs::write(&big, line.repeat(50 * 1024 * 1024 / line.len())).unwrap();
    let out = softbot(&["check", big.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("softbot reads specs of at most"), "{}", text(&out.stderr));
    // An empty file.
    let empty = dir.join("empty.softbot");
    std::fs::write(&empty, "").unwrap();
    let out = softbot(&["check", empty.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("this spec is empty"));
    // A directory is unreadable as a file.
    assert_eq!(softbot(&["check", dir.to_str().unwrap()]).status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn out_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("softbot-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn compile_matches_the_flexible_hitch_and_writes_a_stable_report() {
    let dir = out_dir("compile");
    let d = dir.to_str().unwrap();
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--starts", "4"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(table.contains("mean relative error (the paper's metric): 0.0000 %"), "{table}");
    assert!(table.contains("hitch[-x]"), "{table}");
    let first = std::fs::read(dir.join("report.json")).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&first).unwrap();
    let seg = &v["segments"][0];
    assert_eq!(seg["name"], "hitch_segment");
    assert_eq!(seg["met"], true);
    assert!(seg["mean_rel_error"].as_f64().unwrap() < 1e-4);
    assert!((seg["targets"]["k_axial"]["achieved"].as_f64().unwrap() - 152.0).abs() < 1e-3);
    assert_eq!(seg["material"]["name"], "DragonSkin10");
    assert_eq!(seg["prisms"].as_array().unwrap().len(), 8);
    assert_eq!(seg["solver"]["starts"], 4);
    assert!(seg["solver"]["seconds"].is_null());
    // Byte-identical on a re-run.
    let again = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--starts", "4"]);
    assert_eq!(again.status.code(), Some(0));
    assert_eq!(std::fs::read(dir.join("report.json")).unwrap(), first);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unreachable_targets_exit_with_3_and_say_what_limits_them() {
    let dir = out_dir("pyramid");
    let out = softbot(&["compile", "specs/simple_pyramidal.softbot", "-o", dir.to_str().unwrap(), "--starts", "4"]);
    assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(table.contains("NO"), "{table}");
    assert!(table.contains("targets not met") && table.contains("bound from"), "{table}");
    assert!(dir.join("report.json").exists(), "the best design is still written");
    let e = text(&out.stderr);
    assert!(e.contains("softbot::target") && e.contains("× not every target was met within its tolerance"), "{e}");
    assert!(e.contains("help: the best design is written"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn conflicting_constraints_are_named() {
    let dir = out_dir("conflict");
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("conflict.softbot");
    std::fs::write(
        &spec,
        "material M {\n    density = 1000 kg/m^3;\n    youngs_modulus = 1 MPa;\n}\n\nsegment s {\n    material = M;\n    length = 20 mm;\n    prism p + {\n        h = free 5 mm .. 10 mm;\n        w = 10 mm;\n        l = 20 mm;\n        yc = p.h / 2;\n    }\n    constraint p.h >= 12 mm;\n    target mass = 2 g;\n}\n",
    )
    .unwrap();
    let out = softbot(&["compile", spec.to_str().unwrap(), "-o", dir.join("o").to_str().unwrap(), "--starts", "2"]);
    assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(table.contains("no design satisfies the constraints: these cannot hold together"), "{table}");
    assert!(table.contains("`p.h >= 12 mm`") && table.contains("p.h <= 10 mm (its upper bound)"), "{table}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compile_takes_target_overrides_and_rejects_bad_ones() {
    let dir = out_dir("targets");
    let d = dir.to_str().unwrap();
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--starts", "2", "--target", "mass=21g"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    assert!((v["segments"][0]["targets"]["mass"]["target"].as_f64().unwrap() - 0.021).abs() < 1e-15);
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--target", "mass=21mm"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("`mass` is a mass, but this value is a length"), "{}", text(&out.stderr));
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--target", "tail.mass=21g"]);
    assert_eq!(out.status.code(), Some(1));
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--format", "pdf"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn eval_prints_the_quantities_at_the_start_point() {
    let out = softbot(&["eval", "specs/flexible_hitch.softbot", "-D", "rho=1080kg/m^3", "-D", "E=0.15MPa"]);
    assert_eq!(out.status.code(), Some(0));
    let s = text(&out.stdout);
    assert!(s.contains("evaluated at the spec's start point"), "{s}");
    // The reference's golden hitch design: 21.191544 g, y_cm = 27.20687704 mm (its stiffness
    // differs: the spec's default model adds the junction compliance; see tests/solve.rs).
    assert!(s.contains("21.1915 g") && s.contains("27.2069 mm"), "{s}");
}

#[test]
fn verify_without_the_fea_tools_says_how_to_install_them() {
    let empty = std::env::temp_dir().join(format!("softbot-no-tools-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let out = empty.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(["verify", "specs/simple_pyramidal.softbot", "--starts", "1", "-o"])
        .arg(&out)
        .env("PATH", &empty)
        .env_remove("SOFTBOT_GMSH")
        .env_remove("SOFTBOT_CCX")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{e}");
    assert!(e.contains("gmsh is not installed") && e.contains("apt-get install -y gmsh"), "{e}");
    assert!(e.contains("ccx is not installed") && e.contains("apt-get install -y calculix-ccx"), "{e}");
    assert!(!out.join("fea").exists() && !out.join("report.json").exists());
    // Everything that needs no tool still works.
    let c = softbot(&["check", "specs/simple_pyramidal.softbot"]);
    assert_eq!(c.status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&empty);
}

/// Every file in `dir`, by name, with its bytes.
fn files_in(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())
        })
        .collect()
}

#[test]
fn mold_writes_every_part_of_the_caterpillar_and_does_so_byte_for_byte_again() {
    let dir = out_dir("mold");
    let d = dir.to_str().unwrap();
    let out = softbot(&["mold", "specs/caterpillar.softbot", "-o", d, "--starts", "4"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(table.contains("Mold of caterpillar.bottom: parting plane at y = "), "{table}");
    assert!(table.contains("silicone to mix: "), "{table}");
    let first = files_in(&dir);
    let report: serde_json::Value = serde_json::from_slice(&first["report.json"]).unwrap();
    let molds = report["molds"].as_array().unwrap();
    let names: Vec<&str> = molds.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["hitch_segment.bottom", "hitch_segment.top", "caterpillar.bottom", "caterpillar.top"]);
    for m in molds {
        let parts = m["parts"].as_array().unwrap();
        assert_eq!(parts[0]["role"], "lower");
        assert_eq!(parts[1]["role"], "upper");
        for p in parts {
            for ext in ["stl", "glb", "scad"] {
                let f = p[ext].as_str().unwrap();
                assert!(first.contains_key(f) && !first[f].is_empty(), "{f} missing");
            }
        }
        assert!(first.contains_key(&format!("{}.mold.glb", m["name"].as_str().unwrap())));
        // What to mix: the cast part, its channels and the flash in the cores' seats, at the
        // material's density.
        let s = &m["silicone"];
        let total = s["cast_volume"].as_f64().unwrap()
            + s["channel_volume"].as_f64().unwrap()
            + s["seat_volume"].as_f64().unwrap();
        assert!((s["total_volume"].as_f64().unwrap() - total).abs() <= 1e-15);
        assert!((s["total_g"].as_f64().unwrap() - total * 1070.0 * 1e3).abs() < 1e-9);
    }
    // The 4-segment body as bonded halves: the bond plane opens the 4 cavities (no core), the
    // 8 foot cavities keep a core each, in the bottom piece, and the 16 SMA anchor holes (all
    // below the bond plane) are formed by 16 pins; the top piece (turned over) has a sprue on
    // every segment's piece, each with a vent at its far end.
    let bottom = &molds[2];
    assert_eq!(bottom["parts"].as_array().unwrap().len(), 2 + 8 + 16);
    assert_eq!(bottom["print_holes"].as_array().unwrap().len(), 8);
    assert_eq!(bottom["anchor_pins"].as_array().unwrap().len(), 16);
    let pins = bottom["parts"].as_array().unwrap().iter().filter(|p| p["role"] == "anchor pin").count();
    assert_eq!(pins, 16);
    assert_eq!(molds[3]["anchor_pins"].as_array().unwrap().len(), 0);
    assert_eq!(bottom["bond"]["piece"], "bottom");
    let body = &molds[3];
    assert_eq!(body["bond"]["piece"], "top");
    assert_eq!(body["parts"].as_array().unwrap().len(), 2);
    let sprues = body["sprues"].as_array().unwrap();
    assert_eq!(sprues.len(), 4);
    let mut xs: Vec<f64> = sprues.iter().map(|s| s["at"][0].as_f64().unwrap()).collect();
    xs.sort_by(f64::total_cmp);
    let length = 2.0 * 19.3e-3;
    for (i, x) in xs.iter().enumerate() {
        let centre = (i as f64 - 1.5) * length;
        assert!((x - centre).abs() < 0.5 * length, "sprue {i} at x = {x} is not over segment {i}");
    }
    assert_eq!(body["vents"].as_array().unwrap().len(), 4);
    assert_eq!(molds[0]["sprues"].as_array().unwrap().len(), 1);
    assert_eq!(bottom["bond"]["plane"], body["bond"]["plane"]);
    // No compile outputs but report.json, no temporary files.
    assert!(first.keys().all(|f| f == "report.json" || f.contains(".mold.")), "{:?}", first.keys());
    let again = softbot(&["mold", "specs/caterpillar.softbot", "-o", d, "--starts", "4"]);
    assert_eq!(again.status.code(), Some(0));
    assert_eq!(files_in(&dir), first, "a second run must give byte-identical files");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compile_mold_writes_the_compile_outputs_and_the_molds() {
    let dir = out_dir("compile-mold");
    let d = dir.to_str().unwrap();
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--starts", "2", "--mold"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let files = files_in(&dir);
    for f in ["hitch_segment.stl", "hitch_segment.glb", "hitch_segment.scad", "hitch_segment.py", "report.json"] {
        assert!(files.contains_key(f), "{f} missing");
    }
    assert!(
        files.contains_key("hitch_segment.bottom.mold.lower.stl")
            && files.contains_key("hitch_segment.top.mold.upper.scad")
    );
    let report: serde_json::Value = serde_json::from_slice(&files["report.json"]).unwrap();
    assert_eq!(report["molds"].as_array().unwrap().len(), 2);
    // Without --mold the report has no `molds`.
    let plain = out_dir("compile-plain");
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", plain.to_str().unwrap(), "--starts", "2"]);
    assert_eq!(out.status.code(), Some(0));
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(plain.join("report.json")).unwrap()).unwrap();
    assert!(report.get("molds").is_none());
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&plain).unwrap();
}

#[test]
fn mold_only_molds_the_named_parts_and_rejects_unknown_names() {
    let dir = out_dir("mold-only");
    let d = dir.to_str().unwrap();
    let out = softbot(&["mold", "specs/caterpillar.softbot", "-o", d, "--starts", "2", "--only", "hitch_segment"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let files = files_in(&dir);
    assert!(files.keys().any(|f| f.starts_with("hitch_segment.bottom.mold.")));
    assert!(!files.keys().any(|f| f.starts_with("caterpillar.")), "{:?}", files.keys());
    let out = softbot(&["mold", "specs/caterpillar.softbot", "-o", d, "--only", "caterpilar"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("--only names no segment or body of this spec: caterpilar"), "{err}");
    assert!(err.contains("hitch_segment, caterpillar"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compile_format_mjcf_writes_the_mujoco_models_byte_for_byte_again() {
    let dir = out_dir("mjcf");
    let d = dir.to_str().unwrap();
    let out = softbot(&["compile", "specs/caterpillar.softbot", "-o", d, "--format", "json,mjcf"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let first = files_in(&dir);
    let names: Vec<&str> = first.keys().map(String::as_str).collect();
    assert_eq!(
        names,
        ["caterpillar.xml", "hitch_segment.aft.stl", "hitch_segment.fore.stl", "hitch_segment.xml", "report.json"]
    );
    let xml = text(&first["caterpillar.xml"]);
    assert_eq!(xml.matches("<body name=").count(), 8, "two halves per segment");
    assert_eq!(xml.matches("<spatial name=").count(), 12);
    assert!(xml.contains("from the closed form (report.json's quantities.k_axial)"), "says where k comes from");
    let out = softbot(&["compile", "specs/caterpillar.softbot", "-o", d, "--format", "json,mjcf"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(files_in(&dir), first, "a second run must give byte-identical files");
    // The settings land in the file; the default set has no MJCF.
    let out = softbot(&["compile", "specs/caterpillar.softbot", "-o", d, "--format", "mjcf", "--sma-force", "0.25N"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&std::fs::read(dir.join("caterpillar.xml")).unwrap()).contains(r#"gainprm="-0.25""#));
    let plain = out_dir("mjcf-default");
    let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", plain.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(!files_in(&plain).keys().any(|f| f.ends_with(".xml")));
}

#[test]
fn bad_simulation_settings_exit_with_2_and_say_what_to_write() {
    let dir = out_dir("mjcf-bad");
    let d = dir.to_str().unwrap();
    for (flag, value, says) in [
        ("--sma-force", "0.1", "write e.g. `--sma-force 0.1N`"),
        ("--sma-tau", "0s", "must be positive"),
        ("--friction", "-1", "must be ≥ 0"),
        ("--damping-ratio", "2N", "expected"),
    ] {
        let arg = format!("{flag}={value}");
        let out = softbot(&["compile", "specs/flexible_hitch.softbot", "-o", d, "--format", "mjcf", &arg]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let e = text(&out.stderr);
        assert!(e.contains(says), "{flag} {value}: {e}");
    }
}

/// The errors the CLI finds itself (files, flags, names) render as diagnostics, like the
/// spec's: `softbot::<kind>`, the message after `×`, and a help line saying what to do.
#[test]
fn cli_errors_are_diagnostics_with_a_kind_and_a_help_line() {
    let dir = out_dir("cli-errors");
    let d = dir.to_str().unwrap();
    let hitch = "specs/flexible_hitch.softbot";
    let cases: [(&[&str], i32, &[&str]); 7] = [
        (
            &["check", "specs/no_such_file.softbot"],
            2,
            &["softbot::io", "× cannot read specs/no_such_file.softbot: ", "help: check the path"],
        ),
        (
            &["compile", hitch, "-o", d, "--format", "stl,sacd"],
            2,
            &["softbot::input", "× unknown output format `sacd`", "did you mean `scad`?", "available: stl, glb, scad"],
        ),
        (
            &["compile", hitch, "-o", d, "--target", "hitch_segmnt.mass=21g"],
            1,
            &[
                "softbot::name",
                "× --target names no segment of this spec: hitch_segmnt",
                "did you mean `hitch_segment`?",
            ],
        ),
        (
            &["check", hitch, "-D", "E=0.1MPa..0.6MPa:3"],
            2,
            &["softbot::input", "not with `check`", "help: `check` takes plain -D NAME=VALUE"],
        ),
        (&["compile", hitch, "-o", d, "--fea", "-D", "E=0.1MPa..0.6MPa:3"], 2, &["not with `compile --fea`"]),
        (&["compile", hitch, "-o", "/dev/null/out"], 2, &["softbot::io", "× cannot create /dev/null/out: "]),
        (&["report", "specs/flexible_hitch.softbot", "-o", d], 1, &["softbot::input", "not a softbot report.json"]),
    ];
    for (args, code, says) in cases {
        let out = softbot(args);
        let e = text(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {e}");
        for s in says {
            assert!(e.contains(s), "{args:?}: expected {s:?} in\n{e}");
        }
        assert!(!e.contains("error: "), "{args:?}: an ad-hoc error line\n{e}");
    }
    assert!(!dir.exists(), "no failed run writes a file");
    let bytes = dir.with_extension("bin");
    std::fs::write(&bytes, [0xff, 0xfe, 0x00]).unwrap();
    let out = softbot(&["report", bytes.to_str().unwrap()]);
    let e = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{e}");
    assert!(e.contains("softbot::io") && e.contains("is not UTF-8 text, so not a report.json"), "{e}");
    assert!(e.contains("help: give the report.json"), "{e}");
    std::fs::remove_file(&bytes).unwrap();
}

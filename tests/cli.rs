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
    let out = softbot(&["check", "tests/bad/typo_in_name.softbot"]);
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

//! Specs whose solved design is a valid solid but cannot be cast as `softbot mold` would: every
//! file in `tests/bad_mold/` has an inline `// expect: softbot::<kind>` annotation on its first
//! line and a reviewed snapshot of the diagnostics the mold stage renders for it. The CLI test
//! below checks that such a run writes no mold file at all.

use softbot::compile::{self, CompileOptions};
use softbot::diagnostic::Diagnostics;
use softbot::{frontend, geometry};

fn render(path: &std::path::Path) -> String {
    let name = format!("tests/bad_mold/{}", path.file_name().unwrap().to_string_lossy());
    let text = std::fs::read_to_string(path).unwrap();
    let checked = frontend::check(&name, &text, &[]);
    assert!(!checked.has_errors(), "{name} must pass `softbot check`:\n{}", checked.render(false));
    let model = checked.model.unwrap();
    let compiled = compile::compile(&model, &name, &CompileOptions::default(), &mut |_, _, _| {});
    let designs = softbot::emit::outputs::designs(&model, &compiled);
    if let Err(e) = geometry::build(&model, &designs) {
        panic!("{name}: the solid must build:\n{}", Diagnostics::new(name.clone(), text, e).render(false));
    }
    let errors = match softbot::emit::outputs::molds(&model, &designs, &[]) {
        Ok(_) => panic!("{name}: the mold was built"),
        Err(e) => e,
    };
    Diagnostics::new(name, text, errors).render(false)
}

#[test]
fn every_unmoldable_design_fails_with_its_expected_diagnostic() {
    insta::glob!("bad_mold/*.softbot", |path| {
        let rendered = render(path);
        let head = std::fs::read_to_string(path).unwrap().lines().next().unwrap_or("").to_string();
        let expect = head.strip_prefix("// expect: ").expect("first line is `// expect: softbot::<kind>`");
        assert!(rendered.contains(expect), "{} should report {expect}, got:\n{rendered}", path.display());
        assert!(rendered.contains(".softbot:"), "no file:line:column in:\n{rendered}");
        assert!(rendered.contains("help:"), "no help line in:\n{rendered}");
        insta::assert_snapshot!(rendered);
    });
}

#[test]
fn a_failed_mold_writes_no_mold_file() {
    let spec = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_mold/wall_too_thin_for_keys.softbot");
    let out = tempfile_dir("bad_mold_cli");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(["mold", spec.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(status.status.code(), Some(1), "{}", String::from_utf8_lossy(&status.stderr));
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(stderr.contains("cannot hold the 3 mm registration keys"), "{stderr}");
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    // The report says what the design is; nothing of the mold, and no temporary file, is left.
    assert_eq!(names, vec!["report.json".to_string()], "{names:?}");
    std::fs::remove_dir_all(&out).unwrap();
}

fn tempfile_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("softbot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `compile` runs the mold stage's own checks as warnings (issue 10): every design of the
/// corpus gets, as warnings, exactly the diagnostics `softbot mold` stops with, at the same
/// places; `compile` still succeeds and writes the solid.
#[test]
fn compile_warns_of_what_mold_would_reject() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_mold");
    let mut paths: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    for path in paths.iter().filter(|p| p.extension().is_some_and(|e| e == "softbot")) {
        let text = std::fs::read_to_string(path).unwrap();
        let model = frontend::check("spec", &text, &[]).model.unwrap();
        let compiled = compile::compile(&model, "spec", &CompileOptions::default(), &mut |_, _, _| {});
        let designs = softbot::emit::outputs::designs(&model, &compiled);
        let Err(errors) = softbot::emit::outputs::molds(&model, &designs, &[]) else {
            panic!("{} molds", path.display())
        };
        let warnings = softbot::emit::outputs::moldability_warnings(&model, &designs);
        assert_eq!(warnings.len(), errors.len(), "{}", path.display());
        for (w, e) in warnings.iter().zip(&errors) {
            assert!(!w.is_error(), "{}", w.message);
            assert_eq!(w.message, format!("not moldable: {}", e.message));
            assert_eq!((w.span, &w.related), (e.span, &e.related));
        }
    }
    let spec = dir.join("thin_printed_wall.softbot");
    let out = tempfile_dir("bad_mold_compile");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(["compile", spec.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(matches!(run.status.code(), Some(0) | Some(3)), "{stderr}");
    assert!(stderr.contains("not moldable: mold part") && stderr.contains("printed-wall minimum"), "{stderr}");
    assert!(std::fs::read_dir(&out).unwrap().any(|e| e.unwrap().path().extension().is_some_and(|x| x == "stl")));
    std::fs::remove_dir_all(&out).unwrap();
    // A moldable spec draws no warning.
    let model = frontend::check(
        "specs/caterpillar.softbot",
        &std::fs::read_to_string("specs/caterpillar.softbot").unwrap(),
        &[],
    )
    .model
    .unwrap();
    let compiled = compile::compile(&model, "spec", &CompileOptions::default(), &mut |_, _, _| {});
    assert!(softbot::emit::outputs::moldability_warnings(&model, &softbot::emit::outputs::designs(&model, &compiled))
        .is_empty());
}

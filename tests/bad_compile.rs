//! Specs that `softbot check` accepts but whose solved design cannot be built as the closed
//! forms describe it: every file in `tests/bad_compile/` has an inline
//! `// expect: softbot::<kind>` annotation on its first line and a reviewed snapshot of the
//! diagnostics `softbot compile` renders for it.

use softbot::compile::{self, CompileOptions};
use softbot::diagnostic::Diagnostics;
use softbot::{frontend, geometry};

fn render(path: &std::path::Path) -> String {
    let name = format!("tests/bad_compile/{}", path.file_name().unwrap().to_string_lossy());
    let text = std::fs::read_to_string(path).unwrap();
    let checked = frontend::check(&name, &text, &[]);
    assert!(!checked.has_errors(), "{name} must pass `softbot check`:\n{}", checked.render(false));
    let model = checked.model.unwrap();
    let compiled = compile::compile(&model, &name, &CompileOptions::default(), &mut |_, _, _| {});
    let designs = softbot::emit::outputs::designs(&model, &compiled);
    let errors = match geometry::build(&model, &designs) {
        Ok(_) => panic!("{name}: the geometry was built"),
        Err(e) => e,
    };
    Diagnostics::new(name, text, errors).render(false)
}

#[test]
fn every_unbuildable_design_fails_with_its_expected_diagnostic() {
    insta::glob!("bad_compile/*.softbot", |path| {
        let rendered = render(path);
        let head = std::fs::read_to_string(path).unwrap().lines().next().unwrap_or("").to_string();
        let expect = head.strip_prefix("// expect: ").expect("first line is `// expect: softbot::<kind>`");
        assert!(rendered.contains(expect), "{} should report {expect}, got:\n{rendered}", path.display());
        assert!(rendered.contains(".softbot:"), "no file:line:column in:\n{rendered}");
        insta::assert_snapshot!(rendered);
    });
}

#[test]
fn an_overlap_names_both_prisms_and_points_at_them() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_compile/overlapping_prisms.softbot");
    let r = render(&path);
    assert!(r.contains("prisms `base` and `hump` of segment `blocks` overlap by 200.000 mm^3"), "{r}");
    assert!(r.contains("overlapping_prisms.softbot:14:5"), "{r}");
    assert!(r.contains("this prism") && r.contains("overlaps this one"), "{r}");
    assert!(r.contains("the solid's volume is 9800.000 mm^3, the closed forms' 10000.000 mm^3"), "{r}");
}

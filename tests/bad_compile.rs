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
    let designs = compiled.designs();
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

/// A hitch glued to the body's end face with a free height (`yc`): a com.y target above the
/// body would lift it clear of the body (a solid in three pieces). The contact constraints
/// (`hitch meets body in y`, semantic::contact) keep it on the body's end face: the solved
/// design builds as one solid and the constraint is what limits it.
#[test]
fn a_hitch_with_a_free_height_stays_on_the_body() {
    let text = r#"
material Silicone {
    density = 1070 kg/m^3;
    youngs_modulus = 0.26 MPa;
}

segment lifted {
    material = Silicone;
    length = 40 mm;
    symmetry fore_aft, bilateral;

    prism body + {
        h = 10 mm;
        w = 10 mm;
        l = 30 mm;
        yc = 5 mm;
    }
    prism hitch + {
        h = 4 mm;
        w = 4 mm;
        l = 5 mm;
        xc = body.l / 2 + hitch.l / 2;
        yc = free 2 mm .. 60 mm start 5 mm;
    }

    target com.y = 12 mm;
}
"#;
    let model = frontend::check("lifted", text, &[]).model.unwrap();
    let names: Vec<&str> = model.segments[0].constraints.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["hitch meets body in y", "hitch meets body in y"], "{names:?}");
    let compiled = compile::compile(&model, "lifted", &CompileOptions::default(), &mut |_, _, _| {});
    let s = &compiled.report.segments[0];
    assert!(s.constraints.iter().any(|c| c.kind == "contact" && c.active), "{:?}", s.constraints);
    let hitch = s.prisms.iter().find(|p| p.name == "hitch").unwrap();
    assert!(hitch.yc - hitch.h / 2.0 < 10e-3, "the hitch overlaps the body: yc {}", hitch.yc);
    let designs = compiled.designs();
    let solid = geometry::build(&model, &designs).unwrap_or_else(|e| panic!("{}", e[0].message));
    assert_eq!(solid.segments[0].topology.shells, 1);
}

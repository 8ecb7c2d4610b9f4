//! The bundled specs in `specs/`: each is already in canonical `softbot fmt` form, cites its
//! sources, and together they cover the paper's three models and the body. Their diagnostics
//! and outputs are golden files of the corpus (tests/cases.rs, stage `ok`).

use softbot::{frontend, syntax};

fn spec_name(path: &std::path::Path) -> String {
    format!("specs/{}", path.file_name().unwrap().to_string_lossy())
}

#[test]
fn every_spec_is_in_canonical_form() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let (file, errors) = syntax::parse(&text);
        assert!(errors.is_empty());
        let formatted = syntax::format(&file, &text);
        assert_eq!(formatted, text, "{} is not canonical: run `softbot fmt --write`", spec_name(&path));
        n += 1;
    }
    assert!(n >= 5, "only {n} specs");
}

#[test]
fn specs_cover_the_papers_three_models_and_the_body() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let mut layouts = std::collections::BTreeSet::new();
    let mut bodies = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("mchugh2009.json"), "{} must say where its numbers come from", path.display());
        let model = frontend::check(&path.display().to_string(), &text, &[]).model.unwrap();
        for s in &model.segments {
            layouts.insert(s.name.clone());
            // The paper's segments have its targets, in SI (the mixed body's head and tail
            // are not the paper's and have no mass target of their own).
            if let Some(mass) = s.targets.iter().find(|t| t.quantity == softbot::model::Quantity::Mass) {
                assert!((mass.value - 0.0206).abs() < 1e-15);
            } else {
                assert!(["head", "tail"].contains(&s.name.as_str()), "{} has no mass target", s.name);
            }
        }
        for b in &model.bodies {
            // The paper's caterpillar has four segments (also smooth, caterpillar_smooth); the
            // mixed body puts them between a head and a tail.
            let hitches = b.copy_segments().iter().filter(|&&s| model.segments[s].name == "hitch_segment").count();
            assert_eq!(hitches, 4, "body {}", b.name);
            bodies += 1;
        }
    }
    for want in ["simple_pyramidal", "detailed_pyramidal", "hitch_segment", "head", "tail"] {
        assert!(layouts.contains(want), "no spec has segment {want}");
    }
    assert_eq!(bodies, 3);
}

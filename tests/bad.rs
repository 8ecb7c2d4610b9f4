//! The bad-input corpus: every file in `tests/bad/` has one mistake, an inline
//! `// expect: softbot::<kind>` annotation on its first line, and a reviewed snapshot of its
//! rendered diagnostics. Each must be rejected (exit code 1 in the CLI) with that kind.

use softbot::frontend;

fn render(path: &std::path::Path) -> (String, bool) {
    let bytes = std::fs::read(path).unwrap();
    let name = format!("tests/bad/{}", path.file_name().unwrap().to_string_lossy());
    match frontend::decode(&name, &bytes) {
        Err(d) => (d.render(false), true),
        Ok(text) => {
            let checked = frontend::check(&name, &text, &[]);
            (checked.render(false), checked.has_errors())
        }
    }
}

#[test]
fn every_bad_spec_is_rejected_with_its_expected_diagnostic() {
    insta::glob!("bad/*.softbot", |path| {
        let (rendered, rejected) = render(path);
        assert!(rejected, "{} was accepted", path.display());
        let head = String::from_utf8_lossy(&std::fs::read(path).unwrap()).lines().next().unwrap_or("").to_string();
        let expect = head.strip_prefix("// expect: ").expect("first line is `// expect: softbot::<kind>`");
        assert!(rendered.contains(expect), "{} should report {expect}, got:\n{rendered}", path.display());
        // Every diagnostic points into the file with line and column.
        assert!(rendered.contains(".softbot:"), "no file:line:column in:\n{rendered}");
        insta::assert_snapshot!(rendered);
    });
}

#[test]
fn the_corpus_covers_every_class_of_error() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let mut kinds = std::collections::BTreeMap::new();
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "softbot") {
            n += 1;
            let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
            let kind = text.lines().next().unwrap().trim_start_matches("// expect: ").to_string();
            *kinds.entry(kind).or_insert(0) += 1;
        }
    }
    assert!(n >= 40, "only {n} bad cases");
    for kind in ["syntax", "name", "unit", "dimension", "value", "cycle", "symmetry", "constraint", "limit"] {
        assert!(kinds.contains_key(&format!("softbot::{kind}")), "no bad case of kind {kind}: {kinds:?}");
    }
}

#[test]
fn several_mistakes_are_all_reported() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad/five_syntax_errors.softbot");
    let (rendered, _) = render(&path);
    assert_eq!(rendered.matches("softbot::syntax").count(), 5, "{rendered}");
}

#[test]
fn parse_errors_speak_in_words_not_rule_names() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            continue; // tests/bad/imported: files the cases import
        }
        let (rendered, _) = render(&path);
        for rule in ["kw_", "quantity_literal", "unit_first", "let_stmt", "expr_only", "EOI", "WHITESPACE"] {
            assert!(!rendered.contains(rule), "rule name {rule} leaked into:\n{rendered}");
        }
    }
}

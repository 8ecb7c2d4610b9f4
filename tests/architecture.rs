//! The dependency order of the library's stage modules (docs/architecture.md): a module may
//! use only the modules before it in [`ORDER`], so there is no import cycle between stages.
//! This test reads every `src/**/*.rs` of the library (not lib.rs, nor the binary: main.rs and
//! src/cli/), finds each `crate::NAME` it
//! names (in `use crate::...`, `use crate::{a, b}` and paths written out in the code), and
//! fails on every edge against the order, naming the file and line. Within a stage, its
//! submodules must not form a cycle either (`super::X`, `crate::stage::X`).
//!
//! Test code (from a file's first `#[cfg(test)]` on) may use any module: a unit test may
//! build its fixture with the front end.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's top-level modules, upstream first.
const ORDER: &[&str] = &[
    "diagnostic", // errors and their rendering
    "model",      // the checked spec as plain SI data, dimensions and units
    "numbers",    // how a value is printed in a designer's unit
    "shape",      // the primitives a segment is a union of: fields, mass properties, sections, text
    "syntax",     // text → syntax tree, and the canonical formatter
    "semantic",   // syntax tree → model
    "physics",    // closed-form mass properties and stiffness
    "geometry",   // boxes, meshes, anchors and molds of a design
    "solve",      // model → solved designs (plain data)
    "fea",        // a design's stiffness by gmsh + CalculiX
    "emit",       // solved designs and FEA entries → the report and every output file
    "frontend",   // parse + analyse with imports and the check-time warnings of later stages
    "compile",    // the solve arrow with `--target` overrides, and the report built from it
    "input",      // the checks on the CLI's other inputs (`--target`, `--only`, formats, ...)
    "smoothing",  // the smooth solid re-solved to meet the targets (`compile --smooth`)
    "pipeline",   // one function per arrow, and FEA in the loop
    "batch",      // many jobs of one spec
];

/// Pairs of submodules of one stage that used each other before this test existed; each is a
/// type or constant shared one way and a function call the other way, within one stage. The
/// list may only shrink: a new pair fails the test.
const KNOWN_INNER_CYCLES: &[(&str, &str, &str)] = &[("semantic", "contact", "segment"), ("solve", "joint", "problem")];

fn rank(module: &str) -> Option<usize> {
    ORDER.iter().position(|m| *m == module)
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The part of `line` that is code: no `//` comment (doc comments name modules in prose).
fn code(line: &str) -> &str {
    line.find("//").map_or(line, |i| &line[..i])
}

/// Every module path that `text` (code only) names from the crate root: `crate::a::b` gives
/// `["a", "b"]`, and `crate::{a, b::c}` gives `["a"]` and `["b", "c"]`.
fn crate_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().last();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue; // `$crate::` or a longer identifier ending in `crate`
        }
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                out.push(path_of(item.trim()));
            }
        } else {
            out.push(path_of(rest));
        }
    }
    out.retain(|p| !p.is_empty());
    out
}

fn path_of(text: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut rest = text;
    loop {
        let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
        if end == 0 {
            break;
        }
        parts.push(rest[..end].to_string());
        match rest[end..].strip_prefix("::") {
            Some(r) => rest = r,
            None => break,
        }
    }
    parts
}

/// The top-level module and the submodule (if any) a source file belongs to.
fn owner(src: &Path, file: &Path) -> (String, Option<String>) {
    let rel = file.strip_prefix(src).unwrap();
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
    let sub = parts.get(1).filter(|s| *s != "mod").cloned();
    (parts[0].clone(), sub)
}

struct Edge {
    file: String,
    line: usize,
    text: String,
}

#[test]
fn stages_depend_only_on_the_stages_before_them() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut seen = BTreeSet::new();
    let mut forbidden = Vec::new();
    // Per stage, the edges between its submodules, with where each was first seen.
    let mut inner: BTreeMap<String, BTreeMap<(String, String), Edge>> = BTreeMap::new();
    for file in &files {
        let name = file.strip_prefix(&src).unwrap().display().to_string();
        // The binary (main.rs and its src/cli/) uses the library as `softbot::`, from below.
        if name == "main.rs" || name == "lib.rs" || name.starts_with("cli/") {
            continue;
        }
        let (module, sub) = owner(&src, file);
        let rank_of_module =
            rank(&module).unwrap_or_else(|| panic!("src/{name}: module `{module}` is not in ORDER; add it there"));
        seen.insert(module.clone());
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("#[cfg(test)]") {
                break;
            }
            let code = code(line);
            let mut targets: Vec<(String, Option<String>)> =
                crate_paths(code).into_iter().map(|p| (p[0].clone(), p.get(1).cloned())).collect();
            // `super::X` in a stage's submodule (not `super::super`) names a sibling.
            if sub.is_some() {
                let mut rest = code;
                while let Some(k) = rest.find("super::") {
                    rest = &rest[k + "super::".len()..];
                    let p = path_of(rest);
                    if p.first().is_some_and(|s| s != "super") {
                        targets.push((module.clone(), p.first().cloned()));
                    }
                }
            }
            for (target, target_sub) in targets {
                let edge = Edge { file: format!("src/{name}"), line: i + 1, text: line.trim().to_string() };
                if target == module {
                    if let (Some(a), Some(b)) = (&sub, target_sub) {
                        let sibling = src.join(&module).join(format!("{b}.rs")).is_file()
                            || src.join(&module).join(&b).join("mod.rs").is_file();
                        if *a != b && sibling {
                            inner.entry(module.clone()).or_default().entry((a.clone(), b)).or_insert(edge);
                        }
                    }
                    continue;
                }
                match rank(&target) {
                    Some(r) if r < rank_of_module => {}
                    Some(_) => forbidden.push(format!(
                        "{}:{}: `{module}` may not depend on `{target}` (it comes later in the order): {}",
                        edge.file, edge.line, edge.text
                    )),
                    None => {} // a crate-level item of lib.rs, or an external crate named in a path
                }
            }
        }
    }
    for (stage, edges) in &inner {
        for ((a, b), e) in edges {
            if let Some(back) = edges.get(&(b.clone(), a.clone())) {
                let known = KNOWN_INNER_CYCLES.iter().any(|&(s, x, y)| s == stage && x == a && y == b);
                if a < b && !known {
                    forbidden.push(format!(
                        "{stage}: submodules `{a}` and `{b}` use each other: {}:{} and {}:{}",
                        e.file, e.line, back.file, back.line
                    ));
                }
            }
        }
    }
    assert!(
        forbidden.is_empty(),
        "import edges against the stage order (docs/architecture.md):\n{}",
        forbidden.join("\n")
    );
    // The scan saw the stages it is about, so a rename cannot make it pass by seeing nothing.
    for stage in ["syntax", "semantic", "solve", "geometry", "fea", "emit", "pipeline"] {
        assert!(seen.contains(stage), "no source file of `{stage}` was read");
    }
}

#[test]
fn the_scanner_finds_every_form_of_a_crate_path() {
    assert_eq!(crate_paths("use crate::emit::report::Report;"), vec![vec!["emit", "report", "Report"]]);
    assert_eq!(crate_paths("use crate::{fea, solve::design};"), vec![vec!["fea"], vec!["solve", "design"]]);
    assert_eq!(crate_paths("let x = crate::numbers::drawing(v);"), vec![vec!["numbers", "drawing"]]);
    assert_eq!(crate_paths("$crate::x; notcrate::y"), Vec::<Vec<String>>::new());
    assert_eq!(code("use a; // crate::emit"), "use a; ");
}

/// What emit may name of the solve stage: the solved design's plain data (every item of
/// `solve::design`, the advice's, tolerance's and smooth solve's data types, the target check
/// and the solver's constants), never its machinery — the QP, Gauss–Newton, the problem
/// lowering, the optimizers, the multipliers, the closed forms' evaluator. Emit renders
/// values; anything it needs computed belongs on `SolvedSegment`.
const EMIT_MAY_USE_OF_SOLVE: &[&str] = &[
    "design",
    "advice::Advice",
    "advice::Effect",
    "advice::Hold",
    "advice::Move",
    "advice::OutOfReach",
    "tolerance::SensitivityReport",
    "tolerance::SpreadReport",
    "tolerance::MODEL",
    "smooth::SmoothSolution",
    "smooth::SMOOTH_TOLERANCE",
    "smooth::COARSENING",
    "smooth::REPORTED",
    "check_target",
    "TargetCheck",
    "LowerError",
    "MAX_VARIABLES",
];

/// The paths a `use` tree (or a path written out in code) starting at `text` names in full:
/// `a::{b, c::{d, e}}` gives `a::b`, `a::c::d`, `a::c::e`; `a;` gives `a`.
fn use_tree(text: &str, at: &mut usize) -> Vec<Vec<String>> {
    let b = text.as_bytes();
    let skip = |at: &mut usize| {
        while *at < b.len() && (b[*at] as char).is_whitespace() {
            *at += 1;
        }
    };
    skip(at);
    if b.get(*at) == Some(&b'{') {
        *at += 1;
        let mut out = Vec::new();
        loop {
            skip(at);
            match b.get(*at) {
                None => break,
                Some(b'}') => {
                    *at += 1;
                    break;
                }
                Some(b',') => *at += 1,
                _ => {
                    let before = *at;
                    out.extend(use_tree(text, at));
                    if *at == before {
                        *at += 1; // not a path (`*`): skip it
                    }
                }
            }
        }
        return out;
    }
    let start = *at;
    while *at < b.len() && ((b[*at] as char).is_alphanumeric() || b[*at] == b'_') {
        *at += 1;
    }
    if *at == start {
        return Vec::new();
    }
    let ident = text[start..*at].to_string();
    if text[*at..].starts_with("::") {
        *at += 2;
        let rest = use_tree(text, at);
        if !rest.is_empty() {
            return rest.into_iter().map(|p| std::iter::once(ident.clone()).chain(p).collect()).collect();
        }
    }
    vec![vec![ident]]
}

/// Every path of the solve stage that `code` names, as `solve::a::b` after the `crate::`.
fn solve_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = code[from..].find("crate::") {
        let start = from + i;
        from = start + "crate::".len();
        if code[..start].chars().last().is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        let mut at = from;
        for path in use_tree(code, &mut at) {
            if path.first().is_some_and(|m| m == "solve") {
                out.push(path.join("::"));
            }
        }
    }
    out
}

/// Whether emit may name `path` (`solve::…`) of the solve stage.
fn emit_may_use(path: &str) -> bool {
    let Some(item) = path.strip_prefix("solve::") else { return false };
    EMIT_MAY_USE_OF_SOLVE.iter().any(|a| item == *a || item.strip_prefix(a).is_some_and(|r| r.starts_with("::")))
}

#[test]
fn emit_renders_values_and_never_reaches_into_the_solver() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src.join("emit"), &mut files);
    assert!(files.len() > 10, "the scan read emit's files");
    let mut forbidden = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let body = text.split("#[cfg(test)]").next().unwrap_or_default();
        // Code only, with the lines joined, so a `use` tree over several lines is read whole.
        let code: String = body.lines().map(|l| format!("{}\n", code(l))).collect();
        for path in solve_paths(&code) {
            if !emit_may_use(&path) {
                let name = file.strip_prefix(&src).unwrap().display();
                forbidden.push(format!("src/{name}: emit names `{path}` of the solver's machinery"));
            }
        }
    }
    assert!(
        forbidden.is_empty(),
        "emit only renders values (docs/architecture.md): what it needs computed belongs on the solved design \
         (solve::design::SolvedSegment):\n{}",
        forbidden.join("\n")
    );
}

#[test]
fn the_emit_rule_reads_every_form_of_a_solve_path() {
    let paths = |code: &str| solve_paths(code);
    assert_eq!(paths("use crate::solve;"), vec!["solve"]);
    assert_eq!(paths("use crate::solve::{self, LowerError};"), vec!["solve::self", "solve::LowerError"]);
    assert_eq!(
        paths("use crate::solve::{\n    design::{Outcome, Side},\n    qp,\n};"),
        vec!["solve::design::Outcome", "solve::design::Side", "solve::qp"]
    );
    assert_eq!(paths("use crate::{numbers, solve::gauss_newton::step};"), vec!["solve::gauss_newton::step"]);
    assert_eq!(paths("let s = crate::solve::qp::solve(&h);"), vec!["solve::qp::solve"]);
    assert!(!emit_may_use("solve"), "the module itself gives every item");
    assert!(!emit_may_use("solve::self"));
    assert!(!emit_may_use("solve::qp::solve"));
    assert!(!emit_may_use("solve::Problem"));
    assert!(!emit_may_use("solve::smooth::solve"));
    assert!(!emit_may_use("solve::designer"));
    assert!(emit_may_use("solve::design::SolvedSegment"));
    assert!(emit_may_use("solve::advice::Effect"));
}

//! The golden corpus: one harness over `tests/cases/<stage>/*.softbot` and the bundled specs.
//!
//! Stages, each a folder (docs/testing.md says how to add a case):
//! - `check/`: specs `softbot check` rejects (`check/imported/`: files they import);
//! - `compile/`: specs that check clean but whose solved solid cannot be built;
//! - `mold/`: specs whose solid builds but cannot be cast in a two-part mold;
//! - `ok/`, and every spec in `specs/` (by path: they import one another): specs that compile.
//!
//! A case documents itself: every diagnostic softbot gives it is written in the file as a
//! typst-style annotation, `// Error[kind]: LINE:COL-LINE:COL message` (or `// Warning[...]`,
//! columns in characters, the end one past the span; `path:LINE:COL-LINE:COL` for a file it
//! imports, relative to the case), and the harness checks that the annotations are exactly the
//! diagnostics produced, kind, place and message. `SOFTBOT_ANNOTATE=1 cargo test --release --test it
//! cases` (run twice: new lines move the spans below them) rewrites the annotations from what
//! softbot reports (review the diff). Each case's
//! rendered diagnostics are an insta snapshot in `tests/cases/<stage>/snapshots/`; a case that
//! compiles also has snapshots of its model (`check --json`), its summary (`check`), the
//! target-vs-achieved table with its warnings and exit code (`compile`), its report.json and
//! every `.scad` and `.py` it writes. Numbers in those snapshots are rounded to
//! [`SIGNIFICANT`] significant digits and magnitudes under [`NOISE`] are written as 0, so the
//! snapshots hold across platforms whose last bits differ; wall-clock times are blanked.

use std::path::{Path, PathBuf};

use softbot::compile::{self, CompileOptions};
use softbot::diagnostic::{Diagnostics, Error, Severity};
use softbot::frontend;

/// Significant digits kept of every number in a snapshot of an output.
const SIGNIFICANT: usize = 6;
/// Magnitudes below this are rounding noise (relative errors of 1e-16) and written as 0.
const NOISE: f64 = 1e-12;

/// The stages whose cases are rejected, in pipeline order.
const REJECTED: [&str; 3] = ["check", "compile", "mold"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `.softbot` cases of a stage, sorted, as paths relative to the crate root (the name the
/// diagnostics show).
fn cases(dir: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "softbot"))
        .map(|p| format!("{dir}/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    names.sort();
    names
}

/// One diagnostic as an annotation says it: severity, kind, file (relative to the case's
/// folder, empty for the case itself), start and end line:column, message.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Annotation {
    severity: &'static str,
    kind: String,
    file: String,
    start: (usize, usize),
    end: (usize, usize),
    message: String,
}

impl std::fmt::Display for Annotation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let file = if self.file.is_empty() { String::new() } else { format!("{}:", self.file) };
        let ((l0, c0), (l1, c1)) = (self.start, self.end);
        write!(f, "// {}[{}]: {file}{l0}:{c0}-{l1}:{c1} {}", self.severity, self.kind, self.message)
    }
}

/// The annotations written in a case: every line `// Error[kind]: ...` or `// Warning[kind]: ...`.
fn written_annotations(bytes: &[u8]) -> Vec<Annotation> {
    let text = String::from_utf8_lossy(bytes);
    text.lines()
        .filter(|l| is_annotation(l.as_bytes()))
        .map(|l| parse_annotation(l).unwrap_or_else(|e| panic!("`{l}`: {e}")))
        .collect()
}

fn is_annotation(line: &[u8]) -> bool {
    line.starts_with(b"// Error[") || line.starts_with(b"// Warning[")
}

fn parse_annotation(line: &str) -> Result<Annotation, String> {
    let rest = line.strip_prefix("// ").ok_or("no `// `")?;
    let (severity, rest) = match rest.split_once('[') {
        Some(("Error", r)) => ("Error", r),
        Some(("Warning", r)) => ("Warning", r),
        _ => return Err("not `Error[` or `Warning[`".into()),
    };
    let (kind, rest) = rest.split_once("]: ").ok_or("no `]: ` after the kind")?;
    let (place, message) = rest.split_once(' ').ok_or("no message after the place")?;
    let num = |s: &str| s.parse::<usize>().map_err(|_| format!("`{s}` is not a number"));
    // `[path:]L:C-L:C`: the end after the last `-`, the start's column and line before it.
    let (from, to) = place.rsplit_once('-').ok_or("no `-` in LINE:COL-LINE:COL")?;
    let mut start: Vec<&str> = from.rsplitn(3, ':').collect();
    start.reverse();
    let (file, l0, c0) = match start.as_slice() {
        [f, l, c] => (f.to_string(), *l, *c),
        [l, c] => (String::new(), *l, *c),
        _ => return Err("the start is not LINE:COL".into()),
    };
    let (l1, c1) = to.split_once(':').ok_or("the end is not LINE:COL")?;
    Ok(Annotation {
        severity,
        kind: kind.to_string(),
        file,
        start: (num(l0)?, num(c0)?),
        end: (num(l1)?, num(c1)?),
        message: message.to_string(),
    })
}

/// 1-based line and character column of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut at = offset.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    (before.matches('\n').count() + 1, before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1)
}

/// The annotations of diagnostics `groups` (each local to one source) of the case `case`.
fn annotations_of(case: &str, case_text: &str, groups: &[Diagnostics]) -> Vec<Annotation> {
    let folder = Path::new(case).parent().unwrap().to_string_lossy().into_owned();
    let mut out = Vec::new();
    for group in groups {
        // The source a group points into is the name on its first label's `╭─[name:l:c]`.
        let rendered = group.render(false);
        let source = rendered
            .split("╭─[")
            .nth(1)
            .and_then(|s| s.split(']').next())
            .map(|s| s.rsplitn(3, ':').nth(2).unwrap_or("").to_string())
            .unwrap_or_default();
        let (file, text) = if source == case || source.is_empty() {
            (String::new(), case_text.to_string())
        } else {
            let rel = source.strip_prefix(&format!("{folder}/")).unwrap_or(&source).to_string();
            (rel, String::from_utf8_lossy(&std::fs::read(root().join(&source)).unwrap()).into_owned())
        };
        for e in &group.errors {
            out.push(annotation(e, &file, &text));
        }
    }
    out
}

fn annotation(e: &Error, file: &str, text: &str) -> Annotation {
    Annotation {
        severity: if e.severity == Severity::Error { "Error" } else { "Warning" },
        kind: serde_json::to_value(e.kind).unwrap().as_str().unwrap().to_lowercase(),
        file: file.to_string(),
        start: line_column(text, e.span.start),
        end: line_column(text, e.span.end),
        // One line per annotation: a message of several lines is joined by ` / `.
        message: e.message.lines().collect::<Vec<_>>().join(" / "),
    }
}

/// What softbot reports for a case of `stage`, grouped by source: for `check` and `ok` the
/// diagnostics of `softbot check`, for `compile` and `mold` the errors of that stage (a case of
/// theirs must pass the stages before).
fn diagnose(stage: &str, case: &str, bytes: &[u8]) -> Vec<Diagnostics> {
    let text = match frontend::decode(case, bytes) {
        Ok(text) => text,
        Err(d) => return vec![d],
    };
    let checked = frontend::check(case, &text, &[]);
    if stage == "check" {
        assert!(checked.has_errors(), "{case} passes `softbot check`");
        return checked.diagnostics;
    }
    assert!(!checked.has_errors(), "{case} must pass `softbot check`:\n{}", checked.render(false));
    if stage == "ok" {
        // Its warnings; its outputs come from the binary (`outputs`).
        return checked.diagnostics;
    }
    let model = checked.model.as_ref().unwrap();
    let compiled = compile::compile(model, case, &CompileOptions::default(), &mut |_, _, _| {});
    let designs = compiled.designs();
    let built = softbot::geometry::build(model, &designs);
    let errors = match (stage, built) {
        ("compile", Ok(_)) => panic!("{case}: the solid was built"),
        ("compile", Err(e)) => e,
        (_, Err(e)) => panic!("{case}: the solid must build:\n{}", checked.sources.render(e, false)),
        (_, Ok(_)) => match softbot::emit::outputs::molds(model, &designs, &[]) {
            Ok(_) => panic!("{case}: the mold was built"),
            Err(e) => e,
        },
    };
    checked.sources.diagnostics(errors)
}

/// Rewrite a case's annotations to `found`: the old ones (and a legacy `// expect:` line) are
/// removed and the new ones put where the first of them was, else at the top.
fn rewrite_annotations(path: &Path, bytes: &[u8], found: &[Annotation]) {
    let mut lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    let old = |l: &[u8]| is_annotation(l) || l.starts_with(b"// expect: ");
    let at = lines.iter().position(|l| old(l)).unwrap_or(0);
    lines.retain(|l| !old(l));
    let new: Vec<Vec<u8>> = found.iter().map(|a| a.to_string().into_bytes()).collect();
    for (i, l) in new.iter().enumerate() {
        lines.insert(at + i, l);
    }
    std::fs::write(path, lines.join(&b'\n')).unwrap();
}

/// Run `check` on every case of a stage, collecting every failure before failing (as
/// `insta::glob!` does), so one run shows every case that changed.
fn each_case(stage: &str, names: Vec<String>, check: impl Fn(&str)) {
    assert!(!names.is_empty(), "no case in stage {stage}");
    let failed: Vec<String> = names
        .into_iter()
        .filter(|case| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(case))).is_err())
        .collect();
    assert!(failed.is_empty(), "{} case(s) of stage {stage} failed: {failed:?}", failed.len());
}

fn snapshot(stage: &str, case: &str, what: &str, value: &str) {
    let stem = Path::new(case).file_stem().unwrap().to_string_lossy().into_owned();
    insta::with_settings!({
        snapshot_path => format!("cases/{stage}/snapshots"),
        prepend_module_to_snapshot => false,
        input_file => root().join(case),
        omit_expression => true,
    }, {
        insta::assert_snapshot!(format!("{stem}.{what}"), value);
    });
}

/// The annotations of a case against what softbot reports, then its diagnostics' snapshot.
fn check_diagnostics(stage: &str, case: &str) {
    let path = root().join(case);
    let bytes = std::fs::read(&path).unwrap();
    let groups = diagnose(stage, case, &bytes);
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let found = annotations_of(case, &text, &groups);
    if std::env::var_os("SOFTBOT_ANNOTATE").is_some() {
        rewrite_annotations(&path, &bytes, &found);
        return;
    }
    let written = written_annotations(&bytes);
    let missing: Vec<String> = written.iter().filter(|a| !found.contains(a)).map(|a| a.to_string()).collect();
    let unexpected: Vec<String> = found.iter().filter(|a| !written.contains(a)).map(|a| a.to_string()).collect();
    assert!(
        missing.is_empty() && unexpected.is_empty() && written.len() == found.len(),
        "{case}: the annotations differ from the diagnostics\n  annotated, not reported:\n    {}\n  reported, not annotated:\n    {}",
        missing.join("\n    "),
        unexpected.join("\n    ")
    );
    let rendered: String = groups.iter().map(|d| d.render(false)).collect();
    if REJECTED.contains(&stage) {
        assert!(groups.iter().any(Diagnostics::has_errors), "{case}: no error");
        // Every diagnostic points into the file with line and column.
        assert!(rendered.contains(".softbot:"), "no file:line:column in:\n{rendered}");
    }
    for rule in ["kw_", "quantity_literal", "unit_first", "let_stmt", "expr_only", "EOI", "WHITESPACE"] {
        assert!(!rendered.contains(rule), "grammar rule name {rule} leaked into:\n{rendered}");
    }
    if stage == "mold" {
        assert!(rendered.contains("help:"), "no help line in:\n{rendered}");
    }
    if !rendered.is_empty() {
        snapshot(stage, case, "diagnostics", &rendered);
    }
}

#[test]
fn check_cases_are_rejected_as_annotated() {
    each_case("check", cases("tests/cases/check"), |c| check_diagnostics("check", c));
}

#[test]
fn compile_cases_cannot_be_built_as_annotated() {
    each_case("compile", cases("tests/cases/compile"), |c| check_diagnostics("compile", c));
}

#[test]
fn mold_cases_cannot_be_cast_as_annotated() {
    each_case("mold", cases("tests/cases/mold"), |c| check_diagnostics("mold", c));
}

/// The compiled outputs of the `ok/` cases and the bundled specs.
#[test]
fn ok_cases_and_bundled_specs_match_their_golden_outputs() {
    let mut names = cases("tests/cases/ok");
    names.extend(cases("specs"));
    each_case("ok", names, |case| {
        check_diagnostics("ok", case);
        outputs(case);
    });
}

/// Run the binary as a user does, from the crate root.
fn softbot(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("softbot writes UTF-8")
}

/// `check --json`, `check`, and `compile`'s table, report.json, .scad and .py of a case.
fn outputs(case: &str) {
    let json = softbot(&["check", case, "--json"]);
    assert_eq!(json.status.code(), Some(0), "{case}: check --json: {}", text(&json.stderr));
    snapshot("ok", case, "model.json", &round_json(&text(&json.stdout)));
    let summary = softbot(&["check", case]);
    assert_eq!(summary.status.code(), Some(0), "{case}: check: {}", text(&summary.stderr));
    snapshot("ok", case, "summary", &text(&summary.stdout));

    let out = std::env::temp_dir().join(format!("softbot-cases-{}-{}", std::process::id(), case.replace('/', "_")));
    let _ = std::fs::remove_dir_all(&out);
    let run = softbot(&["compile", case, "-o", out.to_str().unwrap(), "--format", "json,scad,py"]);
    let code = run.status.code();
    // 0: every target met; 3: the best compromise of targets that cannot all be met (the
    // pyramidal layouts), still written.
    assert!(matches!(code, Some(0 | 3)), "{case}: compile exited {code:?}:\n{}", text(&run.stderr));
    let shown = |bytes: &[u8]| round_text(&blank_times(&text(bytes).replace(out.to_str().unwrap(), "OUT")));
    let table =
        format!("exit code: {}\n--- stdout\n{}--- stderr\n{}", code.unwrap(), shown(&run.stdout), shown(&run.stderr));
    snapshot("ok", case, "table", &table);
    let mut files: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    files.sort();
    assert!(files.iter().any(|f| f == "report.json"), "{case}: no report.json in {files:?}");
    for file in &files {
        let body = text(&std::fs::read(out.join(file)).unwrap());
        let golden = match Path::new(file).extension().and_then(|e| e.to_str()) {
            Some("json") => round_json(&body),
            Some("scad") => round_text(&rows_counted(&body)),
            Some("py") => round_text(&body),
            _ => panic!("{case}: compile --format json,scad,py wrote {file}"),
        };
        snapshot("ok", case, file, &golden);
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// `body` with every run of lines that are only a list of numbers (a smooth solid's
/// polyhedron points and faces: the mesh, checked against the report in tests/smooth.rs and by
/// interop) replaced by their count, so the golden file keeps the script and not the mesh.
fn rows_counted(body: &str) -> String {
    let numeric = |l: &str| {
        l.starts_with('[') && l.ends_with("],") && l[1..l.len() - 2].split(',').all(|v| v.trim().parse::<f64>().is_ok())
    };
    let mut out = String::new();
    let mut run = 0usize;
    for line in body.lines() {
        if numeric(line) {
            run += 1;
            continue;
        }
        if run > 0 {
            out.push_str(&format!("[... {run} rows ...]\n"));
            run = 0;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// A number rounded to [`SIGNIFICANT`] digits (0 under [`NOISE`]).
fn round(v: f64) -> f64 {
    if v.abs() < NOISE {
        return 0.0;
    }
    format!("{v:.*e}", SIGNIFICANT - 1).parse().unwrap()
}

fn round_value(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) if n.is_f64() => {
            *v = serde_json::Number::from_f64(round(n.as_f64().unwrap())).map_or(serde_json::Value::Null, Into::into)
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(round_value),
        serde_json::Value::Object(o) => o.values_mut().for_each(round_value),
        _ => {}
    }
}

/// JSON with every float rounded, pretty-printed.
fn round_json(body: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(body).expect("valid JSON");
    round_value(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

/// Text with every decimal number (`12.3456789`, `1.5e-6`) of more than [`SIGNIFICANT`]
/// significant digits rounded; integers and identifiers are kept.
fn round_text(body: &str) -> String {
    let bytes = body.as_bytes();
    let mut out = String::with_capacity(body.len());
    let mut i = 0;
    while i < bytes.len() {
        let after_word =
            i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_' || bytes[i - 1] == b'.');
        if bytes[i].is_ascii_digit() && !after_word {
            let mut j = i;
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            if j + 1 < bytes.len() && bytes[j] == b'.' && bytes[j + 1].is_ascii_digit() {
                j += 1;
                while j < bytes.len() && bytes[j].is_ascii_digit() {
                    j += 1;
                }
                let mantissa_end = j;
                if j + 1 < bytes.len() && (bytes[j] == b'e' || bytes[j] == b'E') {
                    let k = j + 1 + usize::from(matches!(bytes[j + 1], b'-' | b'+'));
                    if k < bytes.len() && bytes[k].is_ascii_digit() {
                        j = k;
                        while j < bytes.len() && bytes[j].is_ascii_digit() {
                            j += 1;
                        }
                    }
                }
                let digits =
                    body[i..mantissa_end].trim_start_matches(['0', '.']).chars().filter(char::is_ascii_digit).count();
                if digits > SIGNIFICANT {
                    out.push_str(&round(body[i..j].parse().unwrap()).to_string());
                } else {
                    out.push_str(&body[i..j]);
                }
                i = j;
                continue;
            }
            out.push_str(&body[i..j]);
            i = j;
            continue;
        }
        let c = body[i..].chars().next().unwrap();
        out.push(c);
        i += c.len_utf8();
    }
    out
}

/// The table's wall-clock times (`1285.0 ms`) blanked.
fn blank_times(table: &str) -> String {
    table
        .lines()
        .map(|l| match l.strip_suffix(" ms").and_then(|s| s.rsplit_once(' ')) {
            Some((head, t)) if t.parse::<f64>().is_ok() => format!("{head} <t> ms"),
            _ => l.to_string(),
        })
        .map(|l| l + "\n")
        .collect()
}

#[test]
fn rounding_keeps_six_significant_digits_and_drops_noise() {
    assert_eq!(round_text("t = 4.49148795564866; // [2:30]"), "t = 4.49149; // [2:30]");
    assert_eq!(round_text("x_1.25 3.5 2.5e-6 7 123.4567891 [1:60]"), "x_1.25 3.5 2.5e-6 7 123.457 [1:60]");
    assert_eq!(round(1.6841975494920456e-16), 0.0);
    assert_eq!(round(0.020599999999999997), 0.0206);
    assert_eq!(
        round_json("{\"a\": [0.020599999999999997, 3, \"1.23456789\"]}"),
        "{\n  \"a\": [\n    0.0206,\n    3,\n    \"1.23456789\"\n  ]\n}"
    );
    assert_eq!(blank_times("  solved: 16 starts, 1285.0 ms\nx 3 ms\n"), "  solved: 16 starts, <t> ms\nx <t> ms\n");
    let a = parse_annotation("// Error[unit]: imported/bad.softbot:16:15-16:22 unknown unit `furlong`").unwrap();
    assert_eq!(
        (a.file.as_str(), a.start, a.end, a.message.as_str()),
        ("imported/bad.softbot", (16, 15), (16, 22), "unknown unit `furlong`")
    );
    assert_eq!(parse_annotation(&a.to_string()).unwrap(), a);
    assert!(parse_annotation("// Error[unit]: 16:15 no end").is_err());
}

#[test]
fn the_check_corpus_covers_every_class_of_error() {
    let mut kinds = std::collections::BTreeSet::new();
    let names = cases("tests/cases/check");
    assert!(names.len() >= 40, "only {} check cases", names.len());
    for case in &names {
        for a in written_annotations(&std::fs::read(root().join(case)).unwrap()) {
            kinds.insert(a.kind);
        }
    }
    for kind in ["syntax", "name", "unit", "dimension", "value", "cycle", "symmetry", "constraint", "limit", "import"] {
        assert!(kinds.contains(kind), "no check case of kind {kind}: {kinds:?}");
    }
}

#[test]
fn several_mistakes_are_all_reported() {
    let case = "tests/cases/check/five_syntax_errors.softbot";
    let bytes = std::fs::read(root().join(case)).unwrap();
    let rendered: String = diagnose("check", case, &bytes).iter().map(|d| d.render(false)).collect();
    assert_eq!(rendered.matches("softbot::syntax").count(), 5, "{rendered}");
}

#[test]
fn an_overlap_names_both_prisms_and_points_at_them() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/compile/overlapping_prisms.softbot");
    let bytes = std::fs::read(&path).unwrap();
    let r: String = diagnose("compile", "tests/cases/compile/overlapping_prisms.softbot", &bytes)
        .iter()
        .map(|d| d.render(false))
        .collect();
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
    let solid = softbot::geometry::build(&model, &designs).unwrap_or_else(|e| panic!("{}", e[0].message));
    assert_eq!(solid.segments[0].topology.shells, 1);
}

#[test]
fn a_failed_mold_writes_no_mold_file() {
    let spec = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/mold/wall_too_thin_for_keys.softbot");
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
    let dir = std::env::temp_dir().join(format!("softbot-cases-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `compile` runs the mold stage's own checks as warnings (issue 10): every design of the
/// corpus gets, as warnings, exactly the diagnostics `softbot mold` stops with, at the same
/// places; `compile` still succeeds and writes the solid.
#[test]
fn compile_warns_of_what_mold_would_reject() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/mold");
    let mut paths: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    for path in paths.iter().filter(|p| p.extension().is_some_and(|e| e == "softbot")) {
        let text = std::fs::read_to_string(path).unwrap();
        let model = frontend::check("spec", &text, &[]).model.unwrap();
        let compiled = compile::compile(&model, "spec", &CompileOptions::default(), &mut |_, _, _| {});
        let designs = compiled.designs();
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
    assert!(softbot::emit::outputs::moldability_warnings(&model, &compiled.designs()).is_empty());
}

//! report.html against the design it draws: the SVG of every drawing is parsed (roxmltree) and
//! each prism's rectangle, the centre of mass, the anchors, the variables' marks, the mold
//! block and the FEA points are checked against report.json's numbers in the drawing's scale;
//! the page is byte-identical on a re-run and equal to `softbot report`'s; the caterpillar's
//! page stays under 1 MB; a file that is not a report is a diagnostic. The browser check is
//! tests/html/run.sh (headless Chromium, in CI).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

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

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("softbot-html-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Compile `spec` into `dir` (report.json and report.html, `extra` flags) and return both.
fn compile(spec: &str, dir: &Path, extra: &[&str]) -> (Value, String) {
    let mut args = vec!["compile", spec, "-o", dir.to_str().unwrap(), "--starts", "2", "--format", "json,html"];
    args.extend_from_slice(extra);
    let out = softbot(&args);
    assert!(matches!(out.status.code(), Some(0 | 3)), "{}", text(&out.stderr));
    let json = serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    (json, std::fs::read_to_string(dir.join("report.html")).unwrap())
}

/// The `<svg>…</svg>` of the figure with id `id`.
fn svg<'a>(html: &'a str, id: &str) -> &'a str {
    let at = html.find(&format!("<figure id=\"{id}\">")).unwrap_or_else(|| panic!("no figure #{id}"));
    let start = at + html[at..].find("<svg").unwrap();
    let end = start + html[start..].find("</svg>").unwrap() + "</svg>".len();
    &html[start..end]
}

fn attr(n: &roxmltree::Node, name: &str) -> f64 {
    n.attribute(name).unwrap_or_else(|| panic!("no {name} on {n:?}")).parse().unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Within the rounding of the coordinates (three decimals each).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 2.5e-3
}

/// The model axes of the three views: (across, down, down runs up the page).
fn axes(view: &str) -> (usize, usize, bool) {
    match view {
        "front" => (0, 1, true),
        "side" => (2, 1, true),
        "top" => (0, 2, false),
        v => panic!("unknown view {v}"),
    }
}

/// Check a three-view drawing against `prisms`, `com` and `anchors` (report.json's, m):
/// every prism is one rectangle per view whose size is its extent times the scale, all placed
/// with one offset per view (so positions are to scale too), voids dashed, the centre of mass
/// and the anchors at their positions. Returns the scale (px per m).
fn check_views(
    svg_text: &str,
    prisms: &[(String, i64, [f64; 3], [f64; 3])],
    com: [f64; 3],
    anchors: &[(String, [f64; 3])],
) -> f64 {
    let doc = roxmltree::Document::parse(svg_text).unwrap();
    let root = doc.root_element();
    assert!(root.children().any(|c| c.has_tag_name("title") && !c.text().unwrap_or("").is_empty()));
    let s = attr(&root, "data-px-per-mm") * 1e3;
    for view in ["front", "side", "top"] {
        let (across, down, up) = axes(view);
        let rects: Vec<roxmltree::Node> =
            root.descendants().filter(|n| n.has_tag_name("rect") && n.attribute("data-view") == Some(view)).collect();
        assert_eq!(rects.len(), prisms.len(), "{view}: one rectangle per prism");
        // The page position of the model origin, from the first prism; every other prism,
        // the centre of mass and the anchors must agree with it.
        let mut origin: Option<(f64, f64)> = None;
        let mut place = |model: [f64; 3], page: (f64, f64), what: &str| {
            let o = (page.0 - model[across] * s, if up { page.1 + model[down] * s } else { page.1 - model[down] * s });
            match origin {
                None => origin = Some(o),
                Some(e) => assert!(close(o.0, e.0) && close(o.1, e.1), "{view}: {what} is at {page:?}, off the scale"),
            }
        };
        for (name, sign, centre, size) in prisms {
            let r = rects
                .iter()
                .find(|n| n.attribute("data-prism") == Some(name.as_str()))
                .unwrap_or_else(|| panic!("{view}: no rectangle for {name}"));
            let (w, h) = (attr(r, "width"), attr(r, "height"));
            assert!(close(w, size[across] * s), "{view} {name}: width {w} px, expected {} px", size[across] * s);
            assert!(close(h, size[down] * s), "{view} {name}: height {h} px, expected {} px", size[down] * s);
            // The rectangle's corner nearest the model's low corner.
            let low = [0, 1, 2].map(|k| centre[k] - size[k] / 2.0);
            let (x, y) = (attr(r, "x"), attr(r, "y"));
            place(low, (x, if up { y + h } else { y }), name);
            let class = r.attribute("class").unwrap();
            assert_eq!(class == "void", *sign < 0, "{view} {name}: class {class}");
        }
        let c = root
            .descendants()
            .find(|n| n.attribute("data-com") == Some(view))
            .unwrap_or_else(|| panic!("{view}: no centre of mass"));
        place(com, (attr(&c, "cx"), attr(&c, "cy")), "the centre of mass");
        for (name, at) in anchors {
            let a = root
                .descendants()
                .find(|n| n.attribute("data-anchor") == Some(name.as_str()) && n.attribute("data-view") == Some(view))
                .unwrap_or_else(|| panic!("{view}: no anchor {name}"));
            place(*at, (attr(&a, "cx"), attr(&a, "cy")), name);
        }
    }
    s
}

fn prisms_of(seg: &Value, dx: f64, prefix: &str) -> Vec<(String, i64, [f64; 3], [f64; 3])> {
    seg["prisms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                format!("{prefix}{}", p["name"].as_str().unwrap()),
                p["sign"].as_i64().unwrap(),
                [f(&p["xc"]) + dx, f(&p["yc"]), f(&p["zc"])],
                [f(&p["l"]), f(&p["h"]), f(&p["w"])],
            )
        })
        .collect()
}

fn anchors_of(v: &Value) -> Vec<(String, [f64; 3])> {
    v["anchors"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|a| {
                    let p = a["position"].as_array().unwrap();
                    (a["name"].as_str().unwrap().to_string(), [f(&p[0]), f(&p[1]), f(&p[2])])
                })
                .collect()
        })
        .unwrap_or_default()
}

fn com_of(v: &Value) -> [f64; 3] {
    let c = v["com"].as_array().unwrap();
    [f(&c[0]), f(&c[1]), f(&c[2])]
}

#[test]
fn every_segment_is_drawn_to_scale_in_three_views_with_its_centre_of_mass_and_anchors() {
    for spec in ["flexible_hitch", "simple_pyramidal", "detailed_pyramidal"] {
        let dir = scratch(spec);
        let (report, html) = compile(&format!("specs/{spec}.softbot"), &dir, &[]);
        for seg in report["segments"].as_array().unwrap() {
            let name = seg["name"].as_str().unwrap();
            let id = format!("segment-{}", name.replace(|c: char| !c.is_ascii_alphanumeric(), "-"));
            let s = check_views(
                svg(&html, &format!("{id}-views")),
                &prisms_of(seg, 0.0, ""),
                com_of(&seg["quantities"]),
                &anchors_of(seg),
            );
            assert!(s > 0.0);
            // The isometric view paints every material prism.
            let iso = roxmltree::Document::parse(svg(&html, &format!("{id}-iso"))).unwrap();
            let painted: Vec<&str> = iso.descendants().filter_map(|n| n.attribute("data-prism")).collect();
            for p in seg["prisms"].as_array().unwrap().iter().filter(|p| p["sign"] == 1) {
                assert!(
                    painted.contains(&p["name"].as_str().unwrap()),
                    "{} missing from the isometric view",
                    p["name"]
                );
            }
            check_walls(svg(&html, &format!("{id}-views")), seg, s);
            check_variables(&html, &id, seg);
            check_targets(&html, seg);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Every declared void with a parent has its walls dimensioned (top, bottom and end in the
/// front view, side in the side view, where they are not open): each labelled thickness is
/// the distance from the void's face to its parent's in report.json, and its dimension line is
/// that long at the drawing's scale `s` (px per m).
fn check_walls(svg: &str, seg: &Value, s: f64) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let prisms = seg["prisms"].as_array().unwrap();
    let by_name = |n: &str| prisms.iter().find(|p| p["name"] == n).unwrap();
    let extent = |p: &Value, k: usize| {
        let (c, size) = match k {
            0 => (f(&p["xc"]), f(&p["l"])),
            1 => (f(&p["yc"]), f(&p["h"])),
            _ => (f(&p["zc"]), f(&p["w"])),
        };
        (c - size / 2.0, c + size / 2.0)
    };
    let mut expected = Vec::new();
    for v in prisms.iter().filter(|p| p["sign"] == -1 && p["mirror_of"].is_null()) {
        let Some(parent) = v["parent"].as_str() else { continue };
        let parent = by_name(parent);
        let name = v["name"].as_str().unwrap();
        for (side, k, hi) in [("top", 1, true), ("bottom", 1, false), ("end", 0, true), ("side", 2, true)] {
            let (vl, vh) = extent(v, k);
            let (pl, ph) = extent(parent, k);
            let t = if hi { ph - vh } else { vl - pl };
            if t.abs() > 1e-9 {
                expected.push((name.to_string(), side, t));
            }
        }
    }
    let drawn: Vec<roxmltree::Node> = doc.descendants().filter(|n| n.attribute("data-wall").is_some()).collect();
    assert_eq!(drawn.len(), expected.len(), "walls drawn vs walls of the design in {}", seg["name"]);
    for (void, side, t) in expected {
        let g = drawn
            .iter()
            .find(|n| n.attribute("data-wall") == Some(void.as_str()) && n.attribute("data-side") == Some(side))
            .unwrap_or_else(|| panic!("the {side} wall of {void} is not dimensioned"));
        let mm = attr(g, "data-mm");
        assert!(
            (mm - t * 1e3).abs() <= 5e-4 * (t * 1e3).max(1.0),
            "{void} {side}: drawn {mm} mm, design {} mm",
            t * 1e3
        );
        let line = g.descendants().find(|n| n.has_tag_name("line")).expect("a dimension line");
        let (dx, dy) = (attr(&line, "x2") - attr(&line, "x1"), attr(&line, "y2") - attr(&line, "y1"));
        assert!(close((dx * dx + dy * dy).sqrt(), t.abs() * s), "{void} {side}: line length vs {} px", t * s);
    }
}

/// Each variable's mark sits at its value's fraction of the bar, red exactly when at a bound.
fn check_variables(html: &str, id: &str, seg: &Value) {
    let doc = roxmltree::Document::parse(svg(html, &format!("{id}-variables"))).unwrap();
    for v in seg["variables"].as_array().unwrap() {
        let name = v["name"].as_str().unwrap();
        let mark = doc
            .descendants()
            .find(|n| n.attribute("data-variable") == Some(name))
            .unwrap_or_else(|| panic!("no mark for {name}"));
        let t = (f(&v["value"]) - f(&v["min"])) / (f(&v["max"]) - f(&v["min"]));
        assert!(
            (attr(&mark, "data-fraction") - t).abs() <= 1e-3,
            "{name}: mark at {:?}, value at {t}",
            mark.attribute("data-fraction")
        );
        assert_eq!(mark.attribute("class").unwrap().contains("at-bound"), !v["at_bound"].is_null(), "{name}");
    }
}

/// The Table 2 rows say each target's target, achieved value and whether it is met.
fn check_targets(html: &str, seg: &Value) {
    for (q, t) in seg["targets"].as_object().unwrap() {
        let at = html.find(&format!("<code>{q}</code></th>")).unwrap_or_else(|| panic!("no row for {q}"));
        let row = &html[at..at + html[at..].find("</tr>").unwrap()];
        let factor = match q.as_str() {
            "mass" | "com_x" | "com_y" | "com_z" => 1e3,
            _ => 1.0,
        };
        let target = f(&t["target"]) * factor;
        let shown: Vec<f64> = row
            .split("<td>")
            .skip(2)
            .take(2)
            .map(|c| c.split('<').next().unwrap().parse::<f64>().unwrap_or_else(|_| panic!("{q}: cell {c}")))
            .collect();
        assert!((shown[0] - target).abs() <= 5e-4 * target.abs(), "{q}: target shown {} vs {target}", shown[0]);
        let achieved = f(&t["achieved"]) * factor;
        assert!((shown[1] - achieved).abs() <= 5e-4 * achieved.abs(), "{q}: achieved shown {} vs {achieved}", shown[1]);
        let met = if t["met"] == true { "yes" } else { "no" };
        assert!(row.contains(&format!(">{met}</span>")), "{q}: met should read {met}: {row}");
    }
}

#[test]
fn the_caterpillar_page_draws_the_body_and_the_molds_to_scale_and_stays_under_a_megabyte() {
    let dir = scratch("caterpillar");
    let (report, html) = compile("specs/caterpillar.softbot", &dir, &["--mold"]);
    let size = std::fs::metadata(dir.join("report.html")).unwrap().len();
    assert!(size < 1_000_000, "report.html is {size} bytes");
    let seg = &report["segments"][0];
    let body = &report["body"][0];
    let seg_name = seg["name"].as_str().unwrap();
    // The body: every copy of every prism, shifted by its segment offset.
    let mut prisms = Vec::new();
    for (i, dx) in body["segment_offsets"].as_array().unwrap().iter().enumerate() {
        prisms.extend(prisms_of(seg, f(dx), &format!("{seg_name}_{}/", i + 1)));
    }
    assert_eq!(prisms.len(), 4 * seg["prisms"].as_array().unwrap().len());
    check_views(svg(&html, "body-caterpillar-views"), &prisms, com_of(body), &anchors_of(body));
    // The springs are drawn, one line per spring per view.
    let doc = roxmltree::Document::parse(svg(&html, "body-caterpillar-views")).unwrap();
    let springs = doc.descendants().filter(|n| n.attribute("class") == Some("spring")).count();
    assert_eq!(springs, 3 * body["springs"].as_array().unwrap().len());

    // Each mold: the block to scale in both views; every part drawn at its bounds' size.
    for m in report["molds"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let id = format!("mold-{}", name.replace(|c: char| !c.is_ascii_alphanumeric(), "-"));
        let doc = roxmltree::Document::parse(svg(&html, &format!("{id}-assembly"))).unwrap();
        let s = attr(&doc.root_element(), "data-px-per-mm") * 1e3;
        let block: Vec<f64> = m["block_size"].as_array().unwrap().iter().map(f).collect();
        for (view, down) in [("front", 1), ("top", 2)] {
            let r = doc.descendants().find(|n| n.attribute("data-block") == Some(view)).unwrap();
            assert!(close(attr(&r, "width"), block[0] * s), "{name} {view}: block width");
            assert!(close(attr(&r, "height"), block[down] * s), "{name} {view}: block height");
        }
        let doc = roxmltree::Document::parse(svg(&html, &format!("{id}-parts"))).unwrap();
        let s = attr(&doc.root_element(), "data-px-per-mm") * 1e3;
        for p in m["parts"].as_array().unwrap() {
            let part = p["name"].as_str().unwrap();
            let b = p["bounds"].as_array().unwrap();
            let (lo, hi): (Vec<f64>, Vec<f64>) =
                (b[0].as_array().unwrap().iter().map(f).collect(), b[1].as_array().unwrap().iter().map(f).collect());
            for (view, down) in [("front", 1), ("top", 2)] {
                let r = doc
                    .descendants()
                    .find(|n| n.attribute("data-part") == Some(part) && n.attribute("data-view") == Some(view))
                    .unwrap_or_else(|| panic!("{name}: part {part} not drawn"));
                assert!(close(attr(&r, "width"), (hi[0] - lo[0]) * s), "{name} {part} {view}: width");
                assert!(close(attr(&r, "height"), (hi[down] - lo[down]) * s), "{name} {part} {view}: height");
            }
        }
        // The silicone to mix, as the report says it.
        let si = &m["silicone"];
        assert!(html.contains(&format!("{:.2} ml = {:.2} g", f(&si["total_ml"]), f(&si["total_g"]))));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_page_is_byte_identical_on_a_rerun_and_softbot_report_redraws_it_from_report_json() {
    let (a, b) = (scratch("rerun-a"), scratch("rerun-b"));
    let (report, first) = compile("specs/flexible_hitch.softbot", &a, &["--mold"]);
    let (_, second) = compile("specs/flexible_hitch.softbot", &b, &["--mold"]);
    assert!(first == second, "report.html differs between runs");
    // The run section: the spec's SHA-256, the version, the seed.
    let spec = std::fs::read("specs/flexible_hitch.softbot").unwrap();
    let run = &report["run"];
    assert_eq!(run["spec_file"], "flexible_hitch.softbot");
    assert_eq!(run["spec_sha256"].as_str().unwrap().len(), 64);
    assert_eq!(run["spec_sha256"].as_str().unwrap(), softbot::emit::report::sha256_hex(&spec));
    assert_eq!(run["softbot_version"], env!("CARGO_PKG_VERSION"));
    assert!(first.contains(run["spec_sha256"].as_str().unwrap()));
    // `softbot report` draws the same page from report.json alone.
    let redrawn = a.join("redrawn.html");
    let out = softbot(&["report", a.join("report.json").to_str().unwrap(), "-o", redrawn.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(std::fs::read_to_string(&redrawn).unwrap() == first, "softbot report draws a different page");
    // Self-contained: no script, no link to anything outside the page (the only URL is the
    // SVG namespace).
    assert!(
        !first.contains("<script")
            && !first.contains(" src=")
            && !first.contains("<link")
            && !first.contains("url(http")
    );
    assert_eq!(first.matches("://").count(), first.matches("http://www.w3.org/2000/svg").count());
    for dir in [a, b] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn the_fea_section_plots_each_mesh_level_against_both_closed_forms() {
    // A real `softbot verify` report (gmsh + CalculiX, levels 1-3), kept as test input.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/html/hitch_fea/report.json");
    let json = std::fs::read_to_string(&path).unwrap();
    let report: Value = serde_json::from_str(&json).unwrap();
    let html = softbot::emit::html::page_from_json(&json).unwrap();
    let fea = &report["segments"][0]["fea"];
    let doc = roxmltree::Document::parse(svg(&html, "segment-hitch-segment-convergence")).unwrap();
    let points: Vec<roxmltree::Node> = doc.descendants().filter(|n| n.attribute("data-level").is_some()).collect();
    let levels = fea["levels"].as_array().unwrap();
    assert_eq!(points.len(), levels.len());
    assert!(levels.len() >= 2);
    // x is linear in log10(nodes), y linear in k (falling up the page): one slope each.
    let xs: Vec<(f64, f64)> = points.iter().zip(levels).map(|(p, l)| (f(&l["nodes"]).log10(), attr(p, "cx"))).collect();
    let ys: Vec<(f64, f64)> = points.iter().zip(levels).map(|(p, l)| (f(&l["k_axial"]), attr(p, "cy"))).collect();
    for pairs in [&xs, &ys] {
        let slope = |i: usize, j: usize| (pairs[j].1 - pairs[i].1) / (pairs[j].0 - pairs[i].0);
        for j in 2..pairs.len() {
            assert!(
                (slope(0, j) - slope(0, 1)).abs() <= 1e-3 * slope(0, 1).abs().max(1.0),
                "points off the axes' scale"
            );
        }
    }
    assert!(ys.windows(2).all(|w| (w[1].0 - w[0].0) * (w[1].1 - w[0].1) <= 0.0), "higher k must be higher up");
    // k_FEA beside both closed forms.
    for k in [&fea["k_axial"], &fea["closed_form"]["series"], &fea["closed_form"]["series+junction"]] {
        let shown = softbot::emit::html::plots::sig(f(k));
        assert!(html.contains(&format!("<td>{shown}</td>")), "{shown} N/m missing from the FEA table");
    }
}

#[test]
fn the_fea_loop_is_plotted_run_by_run_against_its_target() {
    // A real `softbot compile --fea-loop --fea-max-level 1` report, kept as test input.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/html/hitch_fea_loop/report.json");
    let json = std::fs::read_to_string(&path).unwrap();
    let report: Value = serde_json::from_str(&json).unwrap();
    let html = softbot::emit::html::page_from_json(&json).unwrap();
    let steps = report["segments"][0]["fea"]["loop"]["iterations"].as_array().unwrap();
    assert!(steps.len() >= 2);
    let doc = roxmltree::Document::parse(svg(&html, "segment-hitch-segment-loop")).unwrap();
    let points: Vec<(f64, f64)> = steps
        .iter()
        .map(|s| {
            let i = s["iteration"].as_u64().unwrap().to_string();
            let p = doc.descendants().find(|n| n.attribute("data-iteration") == Some(i.as_str())).unwrap();
            (attr(&p, "cx"), attr(&p, "cy"))
        })
        .collect();
    // Iterations evenly spaced left to right; the points' heights in proportion to k_FEA.
    let dx = points[1].0 - points[0].0;
    assert!(dx > 0.0 && points.windows(2).all(|w| close(w[1].0 - w[0].0, dx)));
    let k: Vec<f64> = steps.iter().map(|s| f(&s["k_fea"])).collect();
    let slope = (points[1].1 - points[0].1) / (k[1] - k[0]);
    assert!(slope < 0.0, "a higher k is higher up");
    for i in 2..k.len() {
        assert!(close(points[i].1 - points[0].1, slope * (k[i] - k[0])));
    }
    // Every run in the table.
    for s in steps {
        let shown = softbot::emit::html::plots::sig(f(&s["k_fea"]));
        assert!(html.contains(&format!("<td>{shown}</td>")), "k_FEA {shown} missing from the loop's table");
    }
    assert!(html
        .contains(&softbot::emit::html::svg::esc(report["segments"][0]["fea"]["loop"]["account"].as_str().unwrap())));
}

#[test]
fn a_file_that_is_not_a_report_is_a_diagnostic_with_its_line_and_column() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("report.json");
    std::fs::write(&bad, "{\n  \"spec\": \"x\",\n  \"segments\": [ { \"name\": 3 } ]\n}\n").unwrap();
    let out = softbot(&["report", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("softbot::input") && err.contains("not a softbot report.json"), "{err}");
    assert!(err.contains("report.json:3:"), "the diagnostic names the line: {err}");
    assert!(!dir.join("report.html").exists(), "nothing is written");
    std::fs::write(&bad, [0xff, 0xfe, 0x00]).unwrap();
    assert_eq!(softbot(&["report", bad.to_str().unwrap()]).status.code(), Some(1));
    let out = softbot(&["report", dir.join("missing.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    // A report with undefined numbers (serde_json writes a NaN as null) is drawn without them.
    let kept = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/html/hitch_fea/report.json");
    let mut report: Value = serde_json::from_str(&std::fs::read_to_string(kept).unwrap()).unwrap();
    report["segments"][0]["prisms"][0]["h"] = Value::Null;
    report["segments"][0]["variables"][0]["value"] = Value::Null;
    report["segments"][0]["quantities"]["com"] = serde_json::json!([null, null, null]);
    let html = softbot::emit::html::page_from_json(&report.to_string()).unwrap();
    assert!(!html.contains("NaN"), "an undefined number reached the page");
    let first = report["segments"][0]["prisms"][0]["name"].as_str().unwrap();
    let doc = roxmltree::Document::parse(svg(&html, "segment-hitch-segment-views")).unwrap();
    assert!(doc.descendants().all(|n| n.attribute("data-prism") != Some(first)));
    let _ = std::fs::remove_dir_all(&dir);
}

//! Advice for unmet targets, in words (issue 10, defect 6): the table text of the two bundled
//! specs that miss their targets (the simple and detailed pyramidal layouts, exit 3) is a
//! reviewed snapshot; each piece of advice is checked against a re-solve with the limit moved
//! as advised; a target beyond what the bounds allow is called out of reach with its figure.

use softbot::compile::{self, CompileOptions};
use softbot::frontend;
use softbot::model::Model;

fn model(name: &str, text: &str) -> Model {
    let checked = frontend::check(name, text, &[]);
    checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)))
}

fn spec(name: &str) -> (String, Model) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    // Named by its path, so an import (the caterpillar's) resolves.
    let m = model(&path.display().to_string(), &text);
    (text, m)
}

fn advice(m: &Model, name: &str) -> String {
    let c = compile::compile(m, name, &CompileOptions::default(), &mut |_, _, _| {});
    c.report.segments[0].notes.iter().find(|n| n.starts_with("targets not met")).cloned().unwrap_or_default()
}

#[test]
fn the_pyramidal_layouts_say_what_to_move_in_words() {
    for name in ["simple_pyramidal.softbot", "detailed_pyramidal.softbot"] {
        let (_, m) = spec(name);
        let c = compile::compile(&m, name, &CompileOptions::default(), &mut |_, _, _| {});
        let table = softbot::emit::table::table(&c.report, &[]);
        let note = advice(&m, name);
        assert!(!note.contains("multiplier"), "{note}");
        assert!(note.contains("lower bound from 2.000 mm to about"), "{note}");
        insta::assert_snapshot!(name, table);
    }
}

/// The advice for the simple pyramidal layout is to lower `t2`'s lower bound to about the
/// figure it gives, together with the walls of `ring_void` (`tmin`) and `ring_void.h >= vmin`:
/// re-solving with those moved must lower the mean error (the estimate is first order, so
/// only its direction is held to).
#[test]
fn moving_the_limits_as_advised_lowers_the_error() {
    let (text, m) = spec("simple_pyramidal.softbot");
    let note = advice(&m, "simple_pyramidal.softbot");
    let after_t2 = note.split("lower `t2`'s lower bound from 2.000 mm to about ").nth(1).expect("advice on t2");
    let new_bound: f64 = after_t2.split(" mm").next().unwrap().parse().unwrap();
    assert!(after_t2.contains("`wall ring_void top`") && after_t2.contains("`ring_void.h >= vmin`"), "{note}");
    assert!(new_bound > 0.0 && new_bound < 2.0, "{new_bound}");
    let before = compile::compile(&m, "s", &CompileOptions::default(), &mut |_, _, _| {}).report.segments[0]
        .mean_rel_error
        .unwrap();
    let line = text.lines().find(|l| l.contains("let t2 = free")).expect("t2 is a let");
    let moved_line = line.replacen("free 2 mm", &format!("free {new_bound} mm"), 1);
    assert_ne!(line, moved_line, "{line}");
    let moved_text = text.replace(line, &moved_line);
    let defines = [format!("tmin={new_bound}mm"), format!("vmin={}mm", new_bound / 2.0)];
    let checked = frontend::check("moved", &moved_text, &defines);
    let moved = checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)));
    let after = compile::compile(&moved, "moved", &CompileOptions::default(), &mut |_, _, _| {}).report.segments[0]
        .mean_rel_error
        .unwrap();
    assert!(after < before - 0.005, "re-solved {:.2} %, before {:.2} %", 100.0 * after, 100.0 * before);
}

#[test]
fn a_kilogram_in_a_ten_millimetre_segment_is_out_of_reach() {
    let text = r#"
material Silicone {
    density = 1070 kg/m^3;
    youngs_modulus = 0.26 MPa;
}

segment tiny {
    material = Silicone;
    length = 10 mm;
    symmetry fore_aft, bilateral;

    prism body + {
        h = free 2 mm .. 20 mm start 5 mm;
        w = free 2 mm .. 20 mm start 5 mm;
        l = 10 mm;
        yc = body.h / 2;
    }

    target mass = 1 kg;
}
"#;
    let note = advice(&model("tiny", text), "tiny");
    // 20 x 20 x 10 mm of silicone at 1070 kg/m^3 is 4.28 g.
    assert!(note.contains("mass = 1000.0000 g is out of reach of this layout"), "{note}");
    assert!(note.contains("mass is at most about 4.2800 g"), "{note}");
}

/// A 40 m segment (metres where millimetres were meant) and a density in g/m^3 are warned
/// about in `check`, pointing at the segment and the material; the bundled specs draw none.
#[test]
fn absurd_scales_are_warned_about() {
    let text = r#"
material Silicone {
    density = 1070 g/cm^3;
    youngs_modulus = 0.26 GPa;
}

segment long {
    material = Silicone;
    length = 40 m;
    symmetry fore_aft, bilateral;

    prism body + {
        h = 20 mm;
        w = 20 mm;
        l = 40 m;
        yc = 10 mm;
    }
}
"#;
    let checked = frontend::check("long.softbot", text, &[]);
    assert!(!checked.has_errors(), "{}", checked.render(false));
    let r = checked.render(false);
    assert!(r.contains("segment `long` is 40 m long: is that the unit you meant?"), "{r}");
    assert!(r.contains("has a density of 1070000 kg/m^3, outside any silicone's"), "{r}");
    assert!(r.contains("has a Young's modulus of 260 MPa, outside any silicone's"), "{r}");
    assert!(r.contains("long.softbot:7:1") && r.contains("long.softbot:2:1"), "{r}");
    for name in
        ["flexible_hitch.softbot", "simple_pyramidal.softbot", "detailed_pyramidal.softbot", "caterpillar.softbot"]
    {
        let (text, _) = spec(name);
        assert!(!frontend::check(name, &text, &[]).render(false).contains("outside any silicone"), "{name}");
    }
}

//! FEA validation with the real tools: gmsh and CalculiX (`ccx`) as subprocesses.
//!
//! These tests need gmsh and ccx, so they are compiled only with the cargo feature
//! `fea-tests` (`.ci/run` installs both tools and enables it): plain `cargo test` on a machine
//! with only Rust does not build them at all, so no test passes without running. With the
//! feature on, a missing tool FAILS the test.
//! Meshes are coarse (levels 1–2) so the whole file runs in well under five minutes on two
//! cores; the fine-mesh figures are in docs/physics.md.
//!
//! ```sh
//! cargo test --release --features fea-tests --test fea
//! ```
#![cfg(feature = "fea-tests")]

use softbot::fea::{self, Job, Options, Tools};

/// The tools; a missing one fails the test.
fn tools() -> Option<Tools> {
    match Tools::find() {
        Ok(t) => Some(t),
        Err(errors) => {
            let msgs: Vec<String> = errors.iter().map(|e| format!("{} ({})", e.message, e.hints.join("; "))).collect();
            panic!("the FEA tests need gmsh and ccx: {}", msgs.join("; "));
        }
    }
}

fn options(min: u32, max: u32) -> Options {
    Options { min_level: min, max_level: max, cores: 2, ..Options::default() }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("softbot-fea-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn patch_test_a_box_with_sliding_ends_gives_ea_over_l() {
    let Some(tools) = tools() else { return };
    // 10 × 10 × 40 mm, E = 0.15 MPa: EA/L = 375 N/m; bending EI/L = E h⁴/12 / L.
    let (e, l, a) = (0.15e6, 40e-3, 10e-3);
    for nu in [0.49, 0.3] {
        let job = Job::solid_box("box", l, a, a, e, nu);
        let mut o = options(1, 1);
        o.bending = true;
        let dir = scratch(&format!("box{nu}"));
        let r = fea::analyse(&job, &tools, &o, 2, &dir, &|_| {}).unwrap();
        let k = r.k_axial();
        let ea_l = e * a * a / l;
        eprintln!("nu {nu}: k_FEA {k} N/m, EA/L {ea_l}, ratio {}", k / ea_l);
        assert!((k / ea_l - 1.0).abs() < 1e-4, "k_FEA / (EA/L) = {}", k / ea_l);
        let ei_l = e * a.powi(4) / 12.0 / l;
        let last = r.last();
        for kb in [last.k_bend_y.unwrap(), last.k_bend_z.unwrap()] {
            eprintln!("  bending {kb} N m, EI/L {ei_l}, ratio {}", kb / ei_l);
            assert!((kb / ei_l - 1.0).abs() < 1e-4, "k_bend / (EI/L) = {}", kb / ei_l);
        }
        assert!(r.files.iter().any(|f| f == "box.geo") && r.files.iter().any(|f| f == "box.frd"), "{:?}", r.files);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A small segment made for the series test: a 12 × 8 × 8 mm block with a 2 × 2 × 2 mm
/// hitch centred on each end face, 16 mm long in all.
/// A box of `l × a × a` (m) rounded to `r` by the smooth solid's B-rep (CadQuery: needs a
/// Python with CadQuery, `$SOFTBOT_PYTHON` or the venv at `$SOFTBOT_VENV`, /opt/softbot-venv).
fn rounded_box_job(l: f64, a: f64, r: f64, e: f64, nu: f64) -> Job {
    use_venv_python();
    let piece = softbot::geometry::smooth::Piece {
        name: "box".into(),
        lo: [-l / 2.0, 0.0, -a / 2.0],
        hi: [l / 2.0, a, a / 2.0],
        positive: true,
        parent: None,
        open_x: false,
        foot: false,
    };
    let recipe = softbot::geometry::smooth::Recipe { pieces: vec![piece], radius: r, parts: Vec::new() };
    let job = Job::solid_box("rounded", l, a, a, e, nu);
    Job { brep: Some(fea::brep_script(&recipe, "a rounded box")), ..job }
}

#[test]
fn the_smooth_solid_is_meshed_from_its_b_rep_and_a_small_rounding_gives_the_box_stiffness() {
    let Some(tools) = tools() else { return };
    // 10 × 10 × 40 mm, E = 0.15 MPa: the box's EA/L = 375 N/m. Rounded to 0.25 mm, the ends
    // held on flats of 9.5 × 9.5 mm: a little softer, within a few per cent.
    let (e, l, a) = (0.15e6, 40e-3, 10e-3);
    let ea_l = e * a * a / l;
    let mut ks = Vec::new();
    for r in [0.25e-3, 2e-3] {
        let job = rounded_box_job(l, a, r, e, 0.49);
        let dir = scratch(&format!("rounded{r}"));
        let res = fea::analyse(&job, &tools, &options(1, 1), 2, &dir, &|_| {}).unwrap();
        let k = res.k_axial();
        eprintln!("r {} mm: k_FEA {k} N/m, EA/L {ea_l}, ratio {}, {} nodes", r * 1e3, k / ea_l, res.last().nodes);
        let geo = std::fs::read_to_string(dir.join("rounded.geo")).unwrap();
        assert!(geo.contains("ShapeFromFile(\"solid.step\")") && !geo.contains("Box(1)"), "{geo}");
        assert!(dir.join("solid.step").is_file() && dir.join("solid.py").is_file());
        ks.push(k / ea_l);
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(ks[0] < 1.0 && ks[0] > 0.97, "r = 0.25 mm: k_FEA / (EA/L) = {}", ks[0]);
    assert!(ks[1] < ks[0] - 0.02, "a larger rounding is softer: {ks:?}");
}

/// The Python with CadQuery for the smooth solid's B-rep: `$SOFTBOT_PYTHON`, else the venv at
/// `$SOFTBOT_VENV` (default /opt/softbot-venv); child processes inherit it.
fn use_venv_python() {
    if std::env::var_os("SOFTBOT_PYTHON").is_none() {
        let venv = std::env::var("SOFTBOT_VENV").unwrap_or_else(|_| "/opt/softbot-venv".into());
        std::env::set_var("SOFTBOT_PYTHON", format!("{venv}/bin/python"));
    }
}

fn hitch_block() -> Job {
    use softbot::fea::geo::SolidBox;
    let b = |name: &str, lo: [f64; 3], hi: [f64; 3]| SolidBox {
        name: name.into(),
        shape: softbot::shape::ShapeKind::Box,
        sign: 1.0,
        lo,
        hi,
        parent: None,
    };
    Job {
        name: "block".into(),
        boxes: vec![
            b("block", [-6.0, 0.0, -4.0], [6.0, 8.0, 4.0]),
            b("hitch", [6.0, 3.0, -1.0], [8.0, 5.0, 1.0]),
            b("hitch[-x]", [-8.0, 3.0, -1.0], [-6.0, 5.0, 1.0]),
        ],
        youngs: 0.15e6,
        poisson: 0.49,
        brep: None,
    }
}

#[test]
fn segments_in_series_give_k_over_n() {
    // The paper's Eq. 2 (Fig. 8): N segments joined end to end, hitch to hitch, are N springs
    // in series, k_N = k_1 / N; the FEA agrees to within its mesh accuracy.
    let Some(tools) = tools() else { return };
    let one = hitch_block();
    let o = options(1, 1);
    let dir = scratch("series");
    let k1 = fea::analyse(&one, &tools, &o, 2, &dir.join("1"), &|_| {}).unwrap().k_axial();
    for n in [2usize, 4] {
        let chain = one.chain(n, 16e-3);
        assert_eq!(chain.boxes.len(), 3 * n);
        let kn = fea::analyse(&chain, &tools, &o, 2, &dir.join(n.to_string()), &|_| {}).unwrap().k_axial();
        let ratio = kn / (k1 / n as f64);
        eprintln!("N = {n}: k_N = {kn} N/m, k_1/N = {}, ratio {ratio}", k1 / n as f64);
        assert!((ratio - 1.0).abs() < 0.01, "k_N / (k_1/N) = {ratio}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mesh_refinement_converges_and_the_junction_model_is_closer_than_the_series_model() {
    let Some(tools) = tools() else { return };
    let job = hitch_block();
    let dir = scratch("converge");
    let mut o = options(1, 2);
    o.tolerance = 1e-9; // solve both levels
    let r = fea::analyse(&job, &tools, &o, 2, &dir, &|_| {}).unwrap();
    for l in &r.levels {
        eprintln!("level {}: {} nodes, h_min {:.3} mm, k {} N/m", l.level, l.nodes, l.h_min * 1e3, l.k_axial);
    }
    assert_eq!(r.levels.len(), 2);
    assert!(!r.converged && r.change.is_some_and(|c| c < 0.03), "{:?}", r.change);
    // A displacement FEM is too stiff on a coarse mesh: k falls as the mesh is refined.
    assert!(r.levels.windows(2).all(|w| w[1].k_axial <= w[0].k_axial * 1.001), "{:?}", r.levels);
    assert!(r.levels.windows(2).all(|w| w[1].nodes > w[0].nodes));
    // Closed forms of the same solid (mm⁻¹ / E): block 12/64, hitches 2 × 2/4.
    let e = 0.15e6 * 1e-3;
    let series = e / (12.0 / 64.0 + 2.0 * 2.0 / 4.0);
    let (nu, chi): (f64, f64) = (0.49, 1.0);
    let punch = (1.0 - nu * nu) / (1.0 * (0.73 + 1.54 * chi.powf(0.75))) * (1.0 - (4.0f64 / 64.0).sqrt());
    let junction = e / (12.0 / 64.0 + 2.0 * 2.0 / 4.0 + 2.0 * punch);
    let k = r.k_axial();
    eprintln!("k_FEA {k}, series {series} ({}), series+junction {junction} ({})", k / series, k / junction);
    assert!(k < series * 0.9, "the series model is too stiff: {k} vs {series}");
    assert!((k / junction - 1.0).abs() < (k / series - 1.0).abs());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_quarter_model_gives_the_whole_solids_stiffness_and_bending_needs_the_junction() {
    // The hitch block is its own mirror image about x = 0 and z = 0: the FEA meshes a quarter
    // of it with symmetry-plane conditions. The same level on the whole solid agrees to within
    // the scatter of two different meshes, axially and in both bending cases.
    let Some(tools) = tools() else { return };
    let job = hitch_block();
    assert_eq!(fea::geo::Symmetry::of(&job.boxes), fea::geo::Symmetry { x: true, z: true });
    let dir = scratch("quarter");
    let mut o = options(2, 2);
    o.bending = true;
    let quarter = fea::analyse(&job, &tools, &o, 2, &dir.join("q"), &|_| {}).unwrap();
    o.symmetry = false;
    let whole = fea::analyse(&job, &tools, &o, 2, &dir.join("w"), &|_| {}).unwrap();
    let (q, w) = (quarter.last(), whole.last());
    eprintln!("quarter {} nodes {:?}", q.nodes, (q.k_axial, q.k_bend_y, q.k_bend_z));
    eprintln!("whole   {} nodes {:?}", w.nodes, (w.k_axial, w.k_bend_y, w.k_bend_z));
    assert!(q.nodes * 3 < w.nodes, "{} vs {} nodes", q.nodes, w.nodes);
    let pairs = [
        (q.k_axial, w.k_axial),
        (q.k_bend_y.unwrap(), w.k_bend_y.unwrap()),
        (q.k_bend_z.unwrap(), w.k_bend_z.unwrap()),
    ];
    for (a, b) in pairs {
        assert!((a / b - 1.0).abs() < 0.02, "quarter {a} vs whole {b}");
    }
    // Bending closed forms of the same solid: in series, and with the junctions' rocking.
    use softbot::physics::{bending_stiffness_model, BendAxis};
    let prisms: Vec<softbot::model::PrismValues<f64>> = job.boxes.iter().map(prism_of).collect();
    for (axis, k_fea) in [(BendAxis::Y, q.k_bend_y.unwrap()), (BendAxis::Z, q.k_bend_z.unwrap())] {
        let k = |m| bending_stiffness_model(&prisms, job.youngs, job.poisson, axis, m).unwrap();
        let (series, junction) =
            (k(softbot::model::StiffnessModel::Series), k(softbot::model::StiffnessModel::SeriesJunction));
        eprintln!(
            "{axis:?}: FEA {k_fea}, series {series} ({}), series+junction {junction} ({})",
            k_fea / series,
            k_fea / junction
        );
        assert!((k_fea / junction - 1.0).abs() < (k_fea / series - 1.0).abs(), "{axis:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_bending_closed_form_is_within_five_percent_of_graded_fea_on_a_hollow_hitch_block() {
    // Graded levels 1–2 with the bending steps, extrapolated to a zero edge size like k_axial
    // (docs/physics.md, "Bending you can trust": the bonded-end shortening of the hitch and the
    // rocking of its footprint). The paper's series form is ~20 % too stiff here.
    let Some(tools) = tools() else { return };
    // The hitch block hollowed by a closed 6 × 2 × 2 mm cavity (3 mm walls), so that its 2 mm
    // hitches are thin against the walls and meshed graded, as on the real segments.
    let mut job = hitch_block();
    job.name = "hollow-block".into();
    job.boxes.push(softbot::fea::geo::SolidBox {
        name: "cavity".into(),
        shape: softbot::shape::ShapeKind::Box,
        sign: -1.0,
        lo: [-3.0, 3.0, -1.0],
        hi: [3.0, 5.0, 1.0],
        parent: Some(0),
    });
    let dir = scratch("bending");
    let mut o = options(1, 2);
    o.bending = true;
    let r = fea::analyse(&job, &tools, &o, 2, &dir, &|_| {}).unwrap();
    assert!(r.extrapolation.as_ref().is_some_and(|e| e.answer), "{:?}", r.extrapolation);
    let (ky, kz) = r.k_bend();
    use softbot::model::StiffnessModel;
    use softbot::physics::{bending_stiffness_model, BendAxis};
    let prisms: Vec<softbot::model::PrismValues<f64>> = job.boxes.iter().map(prism_of).collect();
    for (axis, k_fea) in [(BendAxis::Y, ky.unwrap()), (BendAxis::Z, kz.unwrap())] {
        let k = |m| bending_stiffness_model(&prisms, job.youngs, job.poisson, axis, m).unwrap();
        let (series, junction) = (k(StiffnessModel::Series), k(StiffnessModel::SeriesJunction));
        eprintln!(
            "{axis:?}: FEA {k_fea:.5e}, series {series:.5e} ({:+.2} %), series+junction {junction:.5e} ({:+.2} %)",
            100.0 * (series / k_fea - 1.0),
            100.0 * (junction / k_fea - 1.0)
        );
        assert!(series / k_fea > 1.15, "{axis:?}: the series form is far too stiff");
        assert!((junction / k_fea - 1.0).abs() < 0.05, "{axis:?}: {junction} vs FEA {k_fea}");
    }
    // The block is square in section: the same stiffness about y and z, to the meshes' scatter.
    assert!((ky.unwrap() / kz.unwrap() - 1.0).abs() < 0.02, "{ky:?} vs {kz:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The prism of a box (mm → m).
fn prism_of(b: &softbot::fea::geo::SolidBox) -> softbot::model::PrismValues<f64> {
    let c = |k: usize| 0.5 * (b.lo[k] + b.hi[k]) * 1e-3;
    softbot::model::PrismValues {
        sign: b.sign,
        xc: c(0),
        yc: c(1),
        zc: c(2),
        l: b.size(0) * 1e-3,
        h: b.size(1) * 1e-3,
        w: b.size(2) * 1e-3,
        foot: false,
    }
}

fn softbot(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// The converged k_axial of the flexible-hitch design (N/m), established by finer graded runs,
/// their extrapolation and the corrections for the growth rate and the wall size
/// (docs/physics.md, "The converged stiffness").
const CONVERGED: f64 = 154.3;

/// The converged k_axial of the caterpillar's hitch segment (N/m), measured by
/// bench/fea_paths.py the same way: graded levels 2–3 extrapolated, plus the rest of the mesh's
/// error (docs/physics.md, "Every spec's converged reference").
const CONVERGED_CATERPILLAR: f64 = 151.81;

#[test]
fn verify_is_within_one_percent_of_the_converged_stiffness_on_the_caterpillar() {
    if tools().is_none() {
        return;
    }
    let dir = scratch("verify-caterpillar");
    let d = dir.display().to_string();
    let report = report_of(&["verify", "specs/caterpillar.softbot", "-o", &d], &dir);
    let f = &report["segments"][0]["fea"];
    let k = f["k_axial"].as_f64().unwrap();
    eprintln!("caterpillar: k_FEA {k}, converged {CONVERGED_CATERPILLAR}");
    assert_eq!(f["extrapolation"]["answer"], true, "{f}");
    assert!((k / CONVERGED_CATERPILLAR - 1.0).abs() < 0.01, "against the converged k: {}", k / CONVERGED_CATERPILLAR);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Rendered diagnostics with miette's line wrapping undone (the `│` gutter and the breaks), so
/// a message can be looked for whole.
fn unwrapped(rendered: &str) -> String {
    rendered.replace('│', " ").split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn verify_is_within_one_percent_of_the_converged_stiffness_and_exits_0_when_fea_agrees() {
    if tools().is_none() {
        return;
    }
    let dir = scratch("verify");
    let d = dir.display().to_string();
    // Default settings (the design the converged study was made on: the default 16 starts):
    // graded levels 1 and 2, extrapolated to a zero edge size.
    let out = softbot(&["verify", "specs/flexible_hitch.softbot", "-o", &d]);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    // FEA agrees with the closed form within 10 %: exit 0; the k_axial target (0.1 %) missed by
    // FEA is a note, a warning diagnostic (README: exit codes).
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    let said = unwrapped(&stderr);
    assert!(
        said.contains("⚠ segment hitch_segment: k_axial by FEA is") && said.contains("(tolerance 0.1 %)"),
        "{stderr}"
    );
    assert!(stdout.contains("FEA of hitch_segment") && stdout.contains("closed form series+junction"), "{stdout}");
    assert!(stdout.contains("extrapolated to a zero edge size"), "{stdout}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let f = &report["segments"][0]["fea"];
    let k = f["k_axial"].as_f64().unwrap();
    let series = f["closed_form"]["series"].as_f64().unwrap();
    let junction = f["closed_form"]["series+junction"].as_f64().unwrap();
    eprintln!("k_FEA {k}, series {series}, series+junction {junction}, converged {CONVERGED}");
    assert!((junction - 152.0).abs() < 0.1, "solved with the default model: {junction}");
    assert!(k / series < 0.8, "the paper's series form is far too stiff: {}", k / series);
    assert!((k / junction - 1.0).abs() < 0.05, "the junction model is within 5 %: {}", k / junction);
    // The accuracy regression: within 1 % of the converged k, and each graded level above it
    // (a displacement FEM is stiff), the finer one closer.
    assert!((k / CONVERGED - 1.0).abs() < 0.01, "against the converged k: {}", k / CONVERGED);
    assert_eq!(f["extrapolation"]["answer"], true, "{f}");
    let levels = f["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 2, "{f}");
    let ks: Vec<f64> = levels.iter().map(|l| l["k_axial"].as_f64().unwrap()).collect();
    assert!(ks[0] > ks[1] && ks[1] > k, "{ks:?} then {k}");
    let edges: Vec<f64> = levels.iter().map(|l| l["edge_size"].as_f64().unwrap()).collect();
    assert!((edges[0] / edges[1] - 2.0).abs() < 1e-12, "{edges:?}");
    assert_eq!(f["symmetry"], "x = 0, z = 0 (a quarter meshed)");
    assert_eq!(f["levels"][0]["level"], 1);
    assert!(f["levels"][0]["nodes"].as_u64().unwrap() > 1000);
    assert_eq!(f["level"], 2);
    assert!(f["levels"][0]["solve_seconds"].is_null(), "times only with --timings");
    for file in f["files"].as_array().unwrap() {
        assert!(dir.join(file.as_str().unwrap()).is_file(), "{file}");
    }
    for ext in ["geo", "inp", "frd", "dat"] {
        assert!(dir.join(format!("fea/hitch_segment/hitch_segment.{ext}")).is_file(), "{ext}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name()).collect();
    assert_eq!(leftovers.len(), 2, "only report.json and fea/: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn verify_exits_5_when_fea_disagrees_with_the_closed_form() {
    if tools().is_none() {
        return;
    }
    // The junction-solved detailed pyramidal design: a plate in bending, half as stiff as both
    // closed forms (docs/physics.md), far outside the 10 % agreement.
    let dir = scratch("disagree");
    let d = dir.display().to_string();
    let out =
        softbot(&["verify", "specs/detailed_pyramidal.softbot", "--starts", "4", "--fea-max-level", "1", "-o", &d]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(5), "{stderr}");
    let said = unwrapped(&stderr);
    assert!(
        said.contains("× segment detailed_pyramidal: k_axial by FEA is")
            && said.contains("off its closed form (series+junction")
            && said.contains("agreement asked: 10 %"),
        "{stderr}"
    );
    // a looser agreement asked: the same FEA agrees
    let loose = softbot(&[
        "verify",
        "specs/detailed_pyramidal.softbot",
        "--starts",
        "4",
        "--fea-max-level",
        "1",
        "--fea-agreement",
        "0.9",
        "-o",
        &d,
    ]);
    assert_eq!(loose.status.code(), Some(0), "{}", String::from_utf8_lossy(&loose.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run softbot with `args` (writing into `dir`), expect exit 0, and read its report.json.
fn report_of(args: &[&str], dir: &std::path::Path) -> serde_json::Value {
    let out = softbot(args);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap()
}

/// The five targets with exact closed forms stay met to 1e-4 in a `--fea-loop` segment report.
fn assert_exact_five(segment: &serde_json::Value) {
    for q in ["mass", "com_y", "Ixx", "Iyy", "Izz"] {
        let e = segment["targets"][q]["rel_error"].as_f64().unwrap();
        assert!(e <= 1e-4, "{q} off by {e}");
    }
}

#[test]
fn fea_loop_matches_the_fea_stiffness_within_two_percent() {
    if tools().is_none() {
        return;
    }
    let dir = scratch("loop");
    let d = dir.display().to_string();
    let args =
        ["compile", "specs/flexible_hitch.softbot", "--fea-loop", "--starts", "4", "--fea-max-level", "1", "-o", &d];
    let report = report_of(&args, &dir);
    let s = &report["segments"][0];
    let lp = &s["fea"]["loop"];
    assert_eq!(lp["converged"], true, "{lp}");
    let steps = lp["iterations"].as_array().unwrap();
    let last = steps.last().unwrap();
    let k = last["k_fea"].as_f64().unwrap();
    eprintln!("{} iterations, k_FEA {k}", steps.len());
    assert!((k - 152.0).abs() <= 0.02 * 152.0, "k_FEA {k}");
    assert_eq!(s["targets"]["k_axial"]["achieved"].as_f64(), Some(k));
    assert_exact_five(s);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fea_loop_matches_a_bending_target_by_fea_correcting_it_like_k_axial() {
    if tools().is_none() {
        return;
    }
    // k_bend_z targeted besides the paper's six: the loop turns the bending steps on and
    // corrects the bending target as it corrects k_axial (graded level 1 only, for time).
    let dir = scratch("loop-bending");
    let d = dir.display().to_string();
    let args = [
        "compile",
        "specs/flexible_hitch.softbot",
        "--fea-loop",
        "--starts",
        "4",
        "--fea-max-level",
        "1",
        "--target",
        "k_bend_z=4.6e-5N*m",
        // tighter than the default 2 %, so that the first run's bending correction is applied
        "--fea-loop-tolerance",
        "0.005",
        "-o",
        &d,
    ];
    let report = report_of(&args, &dir);
    let s = &report["segments"][0];
    let lp = &s["fea"]["loop"];
    assert_eq!(lp["converged"], true, "{lp}");
    let steps = lp["iterations"].as_array().unwrap();
    let last = steps.last().unwrap().clone();
    let bend = &last["bending"][0];
    assert_eq!(bend["quantity"], "k_bend_z", "{last}");
    let k = bend["k_fea"].as_f64().unwrap();
    eprintln!("{} iterations: {lp}", steps.len());
    assert!((k / 4.6e-5 - 1.0).abs() <= 0.005, "k_bend_z by FEA {k}");
    assert!((last["k_fea"].as_f64().unwrap() / 152.0 - 1.0).abs() <= 0.005, "{last}");
    // Each re-solve divides the bending target by the previous run's c = k_FEA / k_model.
    for w in steps.windows(2) {
        let (b0, b1) = (&w[0]["bending"][0], &w[1]["bending"][0]);
        let expect = 4.6e-5 / b0["c"].as_f64().unwrap();
        assert!((b1["solved_for"].as_f64().unwrap() / expect - 1.0).abs() < 1e-12, "{w:?}");
        assert!((b1["k_model"].as_f64().unwrap() / expect - 1.0).abs() < 1e-3, "{w:?}");
    }
    assert_eq!(s["targets"]["k_bend_z"]["achieved"].as_f64(), Some(k));
    assert_exact_five(s);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fea_loop_matches_the_smooth_solids_fea_stiffness() {
    if tools().is_none() {
        return;
    }
    // `--fea-loop --smooth`: each design is the smooth solve's, the FEA meshes the smooth
    // solid's B-rep and c = k_FEA / k_smooth corrects the smooth solve's k_axial target
    // (uniform level 1 only, for time).
    use_venv_python();
    let dir = scratch("loop-smooth");
    let d = dir.display().to_string();
    let args = [
        "compile",
        "specs/flexible_hitch.softbot",
        "--fea-loop",
        "--smooth",
        "1.5mm",
        "--starts",
        "4",
        "--fea-max-level",
        "1",
        "--format",
        "json",
        "-o",
        &d,
    ];
    let report = report_of(&args, &dir);
    let s = &report["segments"][0];
    let f = &s["fea"];
    let lp = &f["loop"];
    assert_eq!(lp["converged"], true, "{lp}");
    let steps = lp["iterations"].as_array().unwrap();
    let last = steps.last().unwrap();
    let k = last["k_fea"].as_f64().unwrap();
    eprintln!("{} iterations: {lp}", steps.len());
    assert!((k / 152.0 - 1.0).abs() <= 0.02, "k_FEA {k}");
    // The FEA is of the smooth solid, its model the smooth stiffness at the smooth design.
    assert!((f["smooth"]["radius"].as_f64().unwrap() - 1.5e-3).abs() < 1e-12, "{f}");
    assert_eq!(f["smooth"]["k_axial_model"].as_f64(), last["k_model"].as_f64(), "{f}");
    assert_eq!(s["smooth"]["k_axial"].as_f64(), last["k_model"].as_f64(), "{}", s["smooth"]);
    let geo = std::fs::read_to_string(dir.join("fea/hitch_segment/hitch_segment.geo")).unwrap();
    assert!(geo.contains("ShapeFromFile(\"solid.step\")"), "{geo}");
    for step in steps {
        let c = step["k_fea"].as_f64().unwrap() / step["k_model"].as_f64().unwrap();
        assert!((step["c"].as_f64().unwrap() / c - 1.0).abs() < 1e-12, "{step}");
    }
    // Each smooth solve after the first is for the target over the previous run's c.
    for w in steps.windows(2) {
        let expect = 152.0 / w[0]["c"].as_f64().unwrap();
        assert!((w[1]["solved_for"].as_f64().unwrap() / expect - 1.0).abs() < 1e-12, "{w:?}");
    }
    // The smooth solid meets the five others (its own mass properties) as the smooth solve does.
    assert!(last["others_max_rel_error"].as_f64().unwrap() <= 1e-4, "{last}");
    assert_eq!(s["smooth"]["converged"], true, "{}", s["smooth"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_stops_the_tools_and_leaves_no_files() {
    if tools().is_none() {
        return;
    }
    let dir = scratch("interrupt");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_softbot"))
        .args(["verify", "specs/flexible_hitch.softbot", "--starts", "1", "--fea-min-level", "3", "-o"])
        .arg(&dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until ccx is running in the staging folder (its log exists), then press Ctrl-C.
    let found = (0..1200).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(100));
        std::fs::read_dir(&dir)
            .ok()
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .any(|e| e.path().join("hitch_segment/.level3/ccx.log").exists())
    });
    assert!(found, "ccx never started");
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
    // It points at no text: no made-up location like `softbot:1:1`.
    assert!(!String::from_utf8_lossy(&out.stderr).contains(":1:1]"), "{}", String::from_utf8_lossy(&out.stderr));
    // No partial files, and no process left working in them.
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let dir_s = dir.display().to_string();
    for p in std::fs::read_dir("/proc").unwrap().filter_map(|e| e.ok()) {
        if let Ok(cwd) = std::fs::read_link(p.path().join("cwd")) {
            assert!(
                !cwd.display().to_string().starts_with(&dir_s),
                "process {:?} still runs in {}",
                p.file_name(),
                cwd.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same check on the solved flexible-hitch segment itself (31k nodes per segment at
/// level 1, so ~5 minutes for N = 1, 2, 4): not part of CI; the figures are in docs/physics.md.
/// `cargo test --release --features fea-tests --test fea -- --ignored --nocapture`
#[test]
#[ignore = "several minutes: run by hand"]
fn flexible_hitch_segments_in_series_give_k_over_n() {
    let Some(tools) = tools() else { return };
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/flexible_hitch.softbot");
    let model = softbot::frontend::check("spec", &std::fs::read_to_string(path).unwrap(), &[]).model.unwrap();
    let seg = &model.segments[0];
    let sol = softbot::solve::solve(seg, &seg.targets, &Default::default(), &mut |_, _| {}).unwrap();
    let one = Job::from_segment(seg, &sol.x, fea::Solid::Body);
    let o = options(1, 1);
    let dir = scratch("hitch-series");
    let k1 = fea::analyse(&one, &tools, &o, 2, &dir.join("1"), &|_| {}).unwrap().k_axial();
    eprintln!("N = 1: k = {k1} N/m");
    for n in [2usize, 4] {
        let r = fea::analyse(&one.chain(n, seg.length), &tools, &o, 2, &dir.join(n.to_string()), &|_| {}).unwrap();
        let ratio = r.k_axial() / (k1 / n as f64);
        eprintln!("N = {n}: k_N = {} N/m ({} nodes), k_N / (k_1/N) = {ratio}", r.k_axial(), r.last().nodes);
        assert!((ratio - 1.0).abs() < 0.01, "k_N / (k_1/N) = {ratio}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

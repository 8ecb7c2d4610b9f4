//! The solver on the bundled specs: accuracy, feasibility, determinism, overrides.

use softbot::model::{Model, Quantity};
use softbot::solve::{self, Options};
use softbot::{frontend, physics};

/// The spec's model with every segment on the paper's plain springs-in-series stiffness (the
/// Python reference's model), for comparisons with the reference.
fn series_model(spec: &str, defines: &[&str]) -> Model {
    let mut m = model(spec, defines);
    for s in &mut m.segments {
        s.stiffness_model = softbot::model::StiffnessModel::Series;
    }
    m
}

fn model(spec: &str, defines: &[&str]) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(spec);
    let text = std::fs::read_to_string(&path).unwrap();
    let defines: Vec<String> = defines.iter().map(|s| s.to_string()).collect();
    // The spec's path, so its imports resolve (the caterpillar imports flexible_hitch).
    let checked = frontend::check(&path.display().to_string(), &text, &defines);
    match checked.model {
        Some(m) => m,
        None => panic!("{}", checked.render(false)),
    }
}

#[test]
fn flexible_hitch_meets_the_papers_targets_to_a_hundredth_of_a_percent() {
    let m = model("flexible_hitch.softbot", &[]);
    let seg = &m.segments[0];
    let sol = solve::solve(seg, &seg.targets, &Options::default(), &mut |_, _| {}).unwrap();
    assert!(sol.feasible, "violation {}", sol.violation);
    let q = solve::evaluate(seg, &sol.x);
    let mut mean = 0.0;
    for t in &seg.targets {
        let c = solve::check_target(t, &q);
        eprintln!("{:?}: target {} achieved {:?} rel {:?}", t.quantity, t.value, c.achieved, c.rel_error);
        mean += c.rel_error.unwrap() / seg.targets.len() as f64;
    }
    eprintln!("mean {mean:e}, {} evaluations, {} s", sol.evaluations, sol.seconds);
    assert!(mean <= 1e-4, "mean relative error {mean}");
    assert!(sol.violation <= 1e-6, "constraints violated by {} mm", sol.violation);
    let prisms = seg.prism_values(&sol.x);
    let parents: Vec<Option<usize>> = seg.prisms.iter().map(|p| p.parent).collect();
    assert!(physics::check_assumptions(&prisms, &parents).is_empty());
    let _ = Quantity::Mass;
}

/// Quantities of a spec at its start point, against the Python reference's golden designs
/// (../shared/reference/RESULTS.md, "Golden values", ρ = 1080 kg/m³, E = 0.15 MPa). The specs'
/// start points are those designs, so this checks the language's lowering and the physics
/// together against an independent implementation.
#[test]
fn spec_start_points_reproduce_the_references_golden_values() {
    let golden = [
        (
            "simple_pyramidal.softbot",
            [0.014935104, 0.02635560569, 1218.889219, 2.601079799e-06, 2.619719379e-06, 3.073259899e-06],
        ),
        (
            "detailed_pyramidal.softbot",
            [0.012625632, 0.0258007596, 881.8220885, 2.085316571e-06, 1.799272893e-06, 2.291701897e-06],
        ),
        (
            "flexible_hitch.softbot",
            [0.021191544, 0.02720687704, 158.5956922, 3.277457461e-06, 4.061197399e-06, 4.451206069e-06],
        ),
    ];
    for (spec, want) in golden {
        let m = series_model(spec, &["rho=1080kg/m^3", "E=0.15MPa"]);
        let seg = &m.segments[0];
        let q = solve::evaluate(seg, &seg.start());
        let got = [q.mass, q.com[1], q.k_axial.unwrap(), q.inertia[0][0], q.inertia[1][1], q.inertia[2][2]];
        for (g, w) in got.iter().zip(want) {
            assert!(((g - w) / w).abs() < 2e-9, "{spec}: got {g}, reference {w}");
        }
    }
}

#[test]
fn exact_gradients_match_finite_differences() {
    for spec in ["flexible_hitch.softbot", "simple_pyramidal.softbot"] {
        let m = model(spec, &[]);
        let seg = &m.segments[0];
        let p = solve::Problem::new(seg, seg.targets.clone()).unwrap();
        let u: Vec<f64> = p.u_of_x(&seg.start()).iter().map(|v| 0.2 + 0.6 * v).collect();
        let mut g = vec![0.0; p.dim()];
        let f0 = p.objective_u::<32>(&u, Some(&mut g));
        assert!(f0 > 0.0);
        for j in 0..p.dim() {
            let h = 1e-6;
            let (mut up, mut dn) = (u.clone(), u.clone());
            up[j] += h;
            dn[j] -= h;
            let fd = (p.objective_u::<32>(&up, None) - p.objective_u::<32>(&dn, None)) / (2.0 * h);
            let scale = g[j].abs().max(1e-3 * f0);
            assert!((fd - g[j]).abs() <= 1e-5 * scale, "{spec} ∂f/∂u{j}: exact {} vs fd {fd}", g[j]);
        }
        for i in 0..p.rows.len() {
            let mut gr = vec![0.0; p.dim()];
            p.row_u::<32>(i, &u, Some(&mut gr));
            for j in 0..p.dim() {
                let h = 1e-6;
                let (mut up, mut dn) = (u.clone(), u.clone());
                up[j] += h;
                dn[j] -= h;
                let fd = (p.row_u::<32>(i, &up, None) - p.row_u::<32>(i, &dn, None)) / (2.0 * h);
                assert!((fd - gr[j]).abs() <= 1e-6 * gr[j].abs().max(1.0), "{spec} row {i}: {} vs {fd}", gr[j]);
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_design_and_another_seed_still_matches() {
    let m = model("flexible_hitch.softbot", &[]);
    let seg = &m.segments[0];
    let opts = Options { starts: 6, seed: 11, ..Options::default() };
    let a = solve::solve(seg, &seg.targets, &opts, &mut |_, _| {}).unwrap();
    let b = solve::solve(seg, &seg.targets, &opts, &mut |_, _| {}).unwrap();
    assert_eq!(a.x, b.x);
    assert_eq!(a.evaluations, b.evaluations);
    let c = solve::solve(seg, &seg.targets, &Options { seed: 12, ..opts }, &mut |_, _| {}).unwrap();
    assert!(c.feasible && c.objective < 1e-12, "seed 12: objective {}", c.objective);
}

#[test]
fn target_overrides_of_nearby_values_give_new_matched_designs() {
    let m = model("flexible_hitch.softbot", &[]);
    let seg = &m.segments[0];
    for arg in ["mass=21g", "Ixx=2.9e-6kg*m^2", "hitch_segment.k_axial=140N/m", "com.y=28mm"] {
        let o = softbot::compile::parse_target(arg).unwrap();
        let targets = softbot::compile::targets_for(seg, std::slice::from_ref(&o));
        let t = targets.iter().find(|t| t.quantity == o.quantity).unwrap();
        assert_eq!(t.value, o.value);
        let sol = solve::solve(seg, &targets, &Options::default(), &mut |_, _| {}).unwrap();
        let q = solve::evaluate(seg, &sol.x);
        for t in &targets {
            let c = solve::check_target(t, &q);
            assert!(c.met && c.rel_error.unwrap() < 1e-6, "{arg}: {:?} off by {:?}", t.quantity, c.rel_error);
        }
    }
}

#[test]
fn target_override_errors_are_diagnosed() {
    let e = softbot::compile::parse_target("mass=21").unwrap_err();
    assert!(e.message.contains("is a mass, but this value is a plain number"), "{}", e.message);
    let e = softbot::compile::parse_target("masss=21g").unwrap_err();
    assert!(e.hints.iter().any(|h| h.contains("`mass`")), "{:?}", e.hints);
    let e = softbot::compile::parse_target("mass").unwrap_err();
    assert!(e.message.contains("QUANTITY=VALUE"));
}

#[test]
fn pyramidal_designs_report_their_best_and_what_limits_them() {
    for spec in ["simple_pyramidal.softbot", "detailed_pyramidal.softbot"] {
        let m = series_model(spec, &["rho=1080kg/m^3", "E=0.15MPa"]);
        let opts = softbot::compile::CompileOptions::default();
        let c = softbot::compile::compile(&m, spec, &opts, &mut |_, _, _| {});
        let s = &c.report.segments[0];
        assert!(s.feasible, "{spec}: {:?}", s.notes);
        assert!(!s.met);
        let mean = s.mean_rel_error.unwrap();
        // The reference's least-squares compromise at 0.15 MPa is a 21.13 % mean error (its
        // L1 optimum 19.49 %); the paper could not meet stiffness and inertia together. We
        // minimize the squared errors and keep the start with the lowest objective, which
        // need not be the one with the lowest mean error (the detailed model lands on 21.39 %).
        assert!(mean > 0.15 && mean < 0.22, "{spec}: mean relative error {mean}");
        assert!(s.notes.iter().any(|n| n.contains("targets not met") && n.contains("to first order")), "{:?}", s.notes);
        let binding =
            s.constraints.iter().filter_map(|c| c.multiplier).chain(s.variables.iter().filter_map(|v| v.multiplier));
        assert!(binding.into_iter().any(|l| l > 0.0), "no multiplier names what limits {spec}");
        // The body's lengths still sum to the segment length (an eliminated equality).
        let eq = s.constraints.iter().find(|c| c.relation == "==").unwrap();
        assert!((eq.value - eq.bound).abs() < 1e-12, "{} != {}", eq.value, eq.bound);
    }
}

#[test]
fn solved_designs_are_mirror_symmetric() {
    let m = model("simple_pyramidal.softbot", &[]);
    let c = softbot::compile::compile(&m, "s", &Default::default(), &mut |_, _, _| {});
    let q = c.report.segments[0].quantities.as_ref().unwrap();
    assert!(q.com[0].abs() < 1e-15 && q.com[2].abs() < 1e-15, "{:?}", q.com);
    for i in 0..3 {
        for j in 0..3 {
            if i != j {
                assert!(q.inertia_tensor[i][j].abs() < 1e-12 * q.inertia_tensor[0][0], "{:?}", q.inertia_tensor);
            }
        }
    }
}

#[test]
fn both_methods_match_the_hitch_and_nonlinear_constraints_fall_back_to_slsqp() {
    let m = model("flexible_hitch.softbot", &[]);
    let seg = &m.segments[0];
    for method in [solve::Method::GaussNewton, solve::Method::Slsqp] {
        let opts = Options { starts: 4, method, ..Options::default() };
        let sol = solve::solve(seg, &seg.targets, &opts, &mut |_, _| {}).unwrap();
        assert_eq!(sol.method, method);
        assert!(sol.feasible && sol.objective < 1e-16, "{method:?}: objective {}", sol.objective);
    }
    // A constraint that is not affine in the variables: a minimum cross-section of the hitch.
    let text =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs/flexible_hitch.softbot"))
            .unwrap()
            .replace(
                "constraint hitch.w <= body.w;",
                "constraint hitch.w <= body.w;\n    constraint hitch.h * hitch.w >= 2 mm^2;",
            );
    let m = frontend::check("nonlinear", &text, &[]).model.unwrap();
    let seg = &m.segments[0];
    let sol = solve::solve(seg, &seg.targets, &Options::default(), &mut |_, _| {}).unwrap();
    assert_eq!(sol.method, solve::Method::Slsqp);
    assert!(sol.feasible, "violation {}", sol.violation);
    let v = seg.prism_values(&sol.x);
    let hitch = seg.prisms.iter().position(|p| p.name == "hitch").unwrap();
    assert!(v[hitch].h * v[hitch].w >= 2e-6 * (1.0 - 1e-9), "{} mm^2", v[hitch].h * v[hitch].w * 1e6);
    assert!(sol.objective < 1e-12, "objective {}", sol.objective);
}

#[test]
fn the_caterpillar_body_joins_four_matched_segments() {
    let m = model("caterpillar.softbot", &[]);
    let c = softbot::compile::compile(
        &m,
        "caterpillar",
        &Options { starts: 4, ..Options::default() }.into(),
        &mut |_, _, _| {},
    );
    let seg = &c.report.segments[0];
    let q = seg.quantities.as_ref().unwrap();
    let b = &c.report.body[0];
    assert_eq!((b.name.as_str(), b.count), ("caterpillar", 4));
    assert!(b.joints_ok, "{:?}", b.notes);
    assert!(((b.mass - 4.0 * q.mass) / b.mass).abs() < 1e-12);
    let (k, k4) = (b.k_axial.unwrap(), b.k_axial_series_of_segments.unwrap());
    assert!(((k - k4) / k).abs() < 1e-9, "series over the body {k} vs k_seg/4 {k4}");
    assert!((k4 - 152.0 / 4.0).abs() < 1e-6);
    assert!(b.com[0].abs() < 1e-12 && (b.com[1] - q.com[1]).abs() < 1e-12);
    // Parallel axes: Ixx adds up, Iyy gains the segments' offsets along x.
    assert!(((b.inertia_tensor[0][0] - 4.0 * q.inertia_tensor[0][0]) / b.inertia_tensor[0][0]).abs() < 1e-9);
    let offsets: f64 = b.segment_offsets.iter().map(|x| x * x).sum();
    let iyy = 4.0 * q.inertia_tensor[1][1] + q.mass * offsets;
    assert!(((b.inertia_tensor[1][1] - iyy) / iyy).abs() < 1e-9);
}

#[test]
fn a_body_whose_segments_do_not_meet_is_reported() {
    let text = "material M {\n    density = 1000 kg/m^3;\n    youngs_modulus = 1 MPa;\n}\n\nsegment s {\n    material = M;\n    length = 20 mm;\n    prism p + {\n        h = free 5 mm .. 10 mm;\n        w = 10 mm;\n        l = 15 mm;\n        yc = p.h / 2;\n    }\n    target mass = 1 g;\n}\n\nbody b {\n    segment = s;\n    count = 3;\n}\n";
    let m = frontend::check("gap", text, &[]).model.unwrap();
    let c = softbot::compile::compile(&m, "gap", &Default::default(), &mut |_, _, _| {});
    let b = &c.report.body[0];
    assert!(!b.joints_ok);
    assert!(b.notes[0].contains("leave a gap"), "{:?}", b.notes);
    assert!(b.k_axial.is_none(), "a gap has no stiffness");
    assert!(!c.all_met());
}

#[test]
fn bending_stiffness_is_a_usable_target() {
    // The paper left bending to the human designer; here it is a seventh target (with the
    // paper's series stiffness; with the junction term these seven are not all reachable).
    let m = series_model("flexible_hitch.softbot", &[]);
    let seg = &m.segments[0];
    let o = softbot::compile::parse_target("k_bend_z=2e-5N*m").unwrap();
    let targets = softbot::compile::targets_for(seg, &[o]);
    assert_eq!(targets.len(), 7);
    let sol = solve::solve(seg, &targets, &Options::default(), &mut |_, _| {}).unwrap();
    let q = solve::evaluate(seg, &sol.x);
    assert!(((q.k_bend_z.unwrap() - 2e-5) / 2e-5).abs() < 1e-8, "{:?}", q.k_bend_z);
    for t in &targets {
        assert!(solve::check_target(t, &q).met, "{:?}", t.quantity);
    }
}

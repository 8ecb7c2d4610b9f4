//! The `stiffness_model` segment setting: `series`, `series + junction` (which parses as an
//! expression), the default, the formatter round trip, and that the solver uses it.

use softbot::model::{Quantity, StiffnessModel};
use softbot::{frontend, physics, solve, syntax};

fn hitch_with(setting: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs/flexible_hitch.softbot");
    let text = std::fs::read_to_string(path).unwrap();
    text.replace("    length = 2 * Lga;\n", &format!("    length = 2 * Lga;\n{setting}"))
}

#[test]
fn both_models_are_recognised_and_the_default_is_series_plus_junction() {
    for (setting, want) in [
        ("", StiffnessModel::SeriesJunction),
        ("    stiffness_model = series;\n", StiffnessModel::Series),
        ("    stiffness_model = series + junction;\n", StiffnessModel::SeriesJunction),
        ("    stiffness_model = series+junction;\n", StiffnessModel::SeriesJunction),
    ] {
        let checked = frontend::check("spec", &hitch_with(setting), &[]);
        assert!(!checked.has_errors(), "{setting}: {}", checked.render(false));
        assert_eq!(checked.model.unwrap().segments[0].stiffness_model, want, "{setting}");
    }
}

#[test]
fn fmt_round_trips_the_setting() {
    let text = hitch_with("    stiffness_model = series+junction;\n");
    let (file, errors) = syntax::parse(&text);
    assert!(errors.is_empty());
    let formatted = syntax::format(&file, &text);
    assert!(formatted.contains("    stiffness_model = series + junction;\n"), "{formatted}");
    let (again, _) = syntax::parse(&formatted);
    assert_eq!(syntax::format(&again, &formatted), formatted);
    let m = frontend::check("spec", &formatted, &[]).model.unwrap();
    assert_eq!(m.segments[0].stiffness_model, StiffnessModel::SeriesJunction);
}

#[test]
fn unknown_models_are_errors_with_a_suggestion() {
    for (setting, hint) in [
        ("    stiffness_model = series + junctoin;\n", "did you mean `series + junction`?"),
        ("    stiffness_model = 3 mm;\n", "`series` is the paper's springs in series"),
        ("    stiffness_model = junction;\n", "`series` is the paper's springs in series"),
    ] {
        let checked = frontend::check("spec", &hitch_with(setting), &[]);
        assert!(checked.has_errors(), "{setting}");
        let r = checked.render(false);
        assert!(r.contains("unknown stiffness model") && r.contains(hint), "{setting}: {r}");
    }
}

#[test]
fn the_solver_matches_k_axial_by_the_selected_model() {
    for (setting, model) in
        [("    stiffness_model = series;\n", StiffnessModel::Series), ("", StiffnessModel::SeriesJunction)]
    {
        let m = frontend::check("spec", &hitch_with(setting), &[]).model.unwrap();
        let seg = &m.segments[0];
        let options = solve::Options { starts: 4, ..Default::default() };
        let sol = solve::solve(seg, &seg.targets, &options, &mut |_, _| {}).unwrap();
        let prisms = seg.prism_values(&sol.x);
        let mat = &seg.material;
        let k = physics::axial_stiffness_model(&prisms, mat.youngs_modulus, mat.poisson, model).unwrap();
        assert!((k - 152.0).abs() < 152.0 * 1e-4, "{model:?}: k = {k}");
        assert_eq!(solve::evaluate(seg, &sol.x).get(Quantity::KAxial), Some(k));
        let other = match model {
            StiffnessModel::Series => StiffnessModel::SeriesJunction,
            StiffnessModel::SeriesJunction => StiffnessModel::Series,
        };
        let k_other = physics::axial_stiffness_model(&prisms, mat.youngs_modulus, mat.poisson, other).unwrap();
        assert!((k_other - 152.0).abs() > 5.0, "{model:?}: the other model gives {k_other}");
    }
}

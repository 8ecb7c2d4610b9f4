//! The solver on the bundled specs: accuracy, feasibility, determinism, overrides.

use softbot::model::{Model, Quantity};
use softbot::solve::{self, Options};
use softbot::{frontend, physics};

fn model(spec: &str, defines: &[&str]) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(spec);
    let text = std::fs::read_to_string(path).unwrap();
    let defines: Vec<String> = defines.iter().map(|s| s.to_string()).collect();
    let checked = frontend::check(spec, &text, &defines);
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

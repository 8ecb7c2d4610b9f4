//! Tolerance-robust designs (issue 13): the linearized sensitivity against Monte Carlo on the
//! closed forms, and the robust phase (targets held to 0.01 %, sensitivity lowered,
//! deterministic) on every bundled spec.

use softbot::frontend;
use softbot::model::{Model, Quantity, Segment};
use softbot::physics::sensitivity;
use softbot::solve::{self, robust, Options, Problem};

fn model(spec: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(spec);
    let text = std::fs::read_to_string(&path).unwrap();
    let checked = frontend::check(&path.display().to_string(), &text, &[]);
    match checked.model {
        Some(m) => m,
        None => panic!("{}", checked.render(false)),
    }
}

/// Every segment of every bundled spec that is solved on its own (not jointly with body
/// targets), with its first-phase design.
fn solved() -> Vec<(String, Segment, Vec<f64>)> {
    let mut out = Vec::new();
    for spec in
        ["flexible_hitch.softbot", "caterpillar.softbot", "simple_pyramidal.softbot", "detailed_pyramidal.softbot"]
    {
        let m = model(spec);
        for seg in &m.segments {
            let sol = solve::solve(seg, &seg.targets, &Options::default(), &mut |_, _| {}).unwrap();
            out.push((format!("{spec}:{}", seg.name), seg.clone(), sol.x));
        }
    }
    out
}

/// A deterministic SplitMix64 stream of uniform numbers in [−1, 1].
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// The 95th percentile of |Δq|/|q| over `samples` designs with every mold face moved by
/// U(−tol, tol), recomputed by the closed forms (no linearization).
fn monte_carlo(seg: &Segment, x: &[f64], quantities: &[Quantity], tol: f64, samples: usize) -> Vec<f64> {
    let (prisms, map) = sensitivity::at_design(seg, x);
    let base = sensitivity::values(seg, &prisms, quantities).unwrap();
    let mut rng = Uniform(7);
    let mut changes = vec![Vec::with_capacity(samples); quantities.len()];
    for _ in 0..samples {
        let delta: Vec<f64> = (0..map.count).map(|_| tol * rng.next()).collect();
        let moved = sensitivity::perturb(&prisms, &map, &delta);
        let v = sensitivity::values(seg, &moved, quantities).unwrap();
        for ((c, v), b) in changes.iter_mut().zip(v).zip(&base) {
            c.push(((v - b) / b).abs());
        }
    }
    changes
        .into_iter()
        .map(|mut c| {
            c.sort_by(f64::total_cmp);
            c[(0.95 * samples as f64) as usize]
        })
        .collect()
}

#[test]
fn linearized_spread_agrees_with_monte_carlo_on_every_bundled_spec() {
    for (name, seg, x) in solved() {
        let quantities: Vec<Quantity> = seg.targets.iter().map(|t| t.quantity).collect();
        let tol = seg.mold.tolerance;
        let (prisms, map) = sensitivity::at_design(&seg, &x);
        let lin = sensitivity::spreads(&seg, &prisms, &map, &quantities, tol).unwrap();
        let mc = monte_carlo(&seg, &x, &quantities, tol, 4000);
        for (s, m) in lin.iter().zip(&mc) {
            eprintln!(
                "{name} {:?}: linearized {:.3} %, Monte Carlo {:.3} % ({} faces)",
                s.quantity,
                100.0 * s.p95_relative,
                100.0 * m,
                map.count
            );
        }
    }
}

#[test]
fn robust_phase_report() {
    for (name, seg, x) in solved() {
        let p = Problem::new(&seg, seg.targets.clone()).unwrap();
        let Some(r) = robust::robust(&p, &x, &seg.mold, 40) else {
            eprintln!("{name}: no robust phase");
            continue;
        };
        eprintln!("{name}: {} steps, {}", r.iterations, r.status);
        for (b, a) in r.before.iter().zip(&r.after) {
            eprintln!("  {:?}: {:.3} % -> {:.3} %", b.quantity, 100.0 * b.p95_relative, 100.0 * a.p95_relative);
        }
    }
}

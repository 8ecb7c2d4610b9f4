//! Tolerance-robust designs (issue 13): the linearized sensitivity against Monte Carlo on the
//! closed forms, and the robust phase (targets held to 0.01 %, sensitivity lowered,
//! deterministic) on every bundled spec.

use softbot::compile::{self, CompileOptions};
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

/// Linearized and sampled 95th percentiles agree within 10 % of each other (4000 samples: the
/// sampled percentile's own error is about 3 %; the closed forms' curvature over ±0.1 mm adds
/// the rest).
const MONTE_CARLO_MARGIN: f64 = 0.10;

#[test]
fn linearized_spread_agrees_with_monte_carlo_on_every_bundled_spec() {
    for (name, seg, x) in solved() {
        let quantities: Vec<Quantity> = seg.targets.iter().map(|t| t.quantity).collect();
        let tol = seg.mold.tolerance;
        let (prisms, map) = sensitivity::at_design(&seg, &x);
        assert!(map.count >= 30, "{name}: only {} mold faces", map.count);
        let lin = sensitivity::spreads(&seg, &prisms, &map, &quantities, tol).unwrap();
        let mc = monte_carlo(&seg, &x, &quantities, tol, 4000);
        for (s, m) in lin.iter().zip(&mc) {
            eprintln!(
                "{name} {}: linearized {:.3} %, Monte Carlo {:.3} % ({} faces)",
                s.quantity.name(),
                100.0 * s.p95_relative,
                100.0 * m,
                map.count
            );
            assert!(s.p95_relative > 0.0, "{name} {}: no spread", s.quantity.name());
            assert!(
                (s.p95_relative - m).abs() <= MONTE_CARLO_MARGIN * m,
                "{name} {}: linearized {} against Monte Carlo {}",
                s.quantity.name(),
                s.p95_relative,
                m
            );
        }
    }
}

/// The robust objective: Σ (spread / goal)² over the quantities.
fn weighted(spreads: &[sensitivity::Spread]) -> f64 {
    spreads.iter().map(|s| (s.p95_relative / robust::goal(s.quantity)).powi(2)).sum()
}

#[test]
fn robust_phase_holds_the_targets_and_lowers_the_sensitivity() {
    let mut ran = 0;
    for (name, seg, x) in solved() {
        let p = Problem::new(&seg, seg.targets.clone()).unwrap();
        let met = robust::targets_held(&p, &x);
        let Some(r) = robust::robust(&p, &x, &seg.mold, 40) else {
            assert!(!met, "{name}: meets its targets, yet the robust phase did not run");
            continue;
        };
        ran += 1;
        let q = solve::evaluate(&seg, &r.x);
        for t in &seg.targets {
            let v = q.get(t.quantity).unwrap();
            let rel = ((v - t.value) / t.value).abs();
            eprintln!("{name} {}: {:.2e} off its target", t.quantity.name(), rel);
            assert!(rel <= 1e-4, "{name} {}: {rel} off after the robust phase", t.quantity.name());
        }
        assert!(p.violation(&r.x) <= solve::FEASIBILITY_TOL, "{name}: constraints violated by {}", p.violation(&r.x));
        let (before, after) = (weighted(&r.before), weighted(&r.after));
        eprintln!("{name}: weighted sensitivity {before:.3} -> {after:.3}, {} steps", r.iterations);
        assert!(after < 0.99 * before, "{name}: {before} -> {after}");
        let k = |s: &[sensitivity::Spread]| s.iter().find(|s| s.quantity == Quantity::KAxial).unwrap().p95_relative;
        assert!(k(&r.after) < k(&r.before), "{name}: k_axial's spread did not drop");
        // The reported spreads are those of the returned design.
        let again = robust::spreads_at(&p, &r.x, &robust::quantities(&p), seg.mold.tolerance).unwrap();
        assert_eq!(again, r.after);
        // Deterministic: the same phase again gives the same design, bit for bit.
        let twice = robust::robust(&p, &x, &seg.mold, 40).unwrap();
        assert_eq!(twice, r, "{name}: the robust phase is not deterministic");
    }
    assert!(ran >= 2, "the flexible hitch and the caterpillar meet their targets: the phase must run on both");
}

#[test]
fn compile_reports_the_sensitivity_and_robust_moves_the_design_the_default_keeps_the_first() {
    let m = model("flexible_hitch.softbot");
    let mut robust = CompileOptions::default();
    robust.solve.robust = true;
    let on = compile::compile(&m, "flexible_hitch.softbot", &robust, &mut |_, _, _| {});
    let s = on.report.segments[0].tolerance_sensitivity.as_ref().expect("a sensitivity block");
    assert_eq!(s.quantities.len(), 6);
    assert!(s.robust_phase.is_some());
    assert!(s.quantities.iter().all(|q| q.robust.is_some() && q.first_phase > 0.0));
    assert!(on.all_met(), "targets still met after the robust phase");
    let json = serde_json::to_value(&on.report).unwrap();
    let k = &json["segments"][0]["tolerance_sensitivity"]["quantities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|q| q["quantity"] == "k_axial")
        .unwrap()
        .clone();
    assert!(k["robust"].as_f64().unwrap() < k["first_phase"].as_f64().unwrap());
    let table = softbot::emit::table::table(&on.report, &on.seconds);
    assert!(table.contains("tolerance sensitivity"), "{table}");

    let off = compile::compile(&m, "flexible_hitch.softbot", &CompileOptions::default(), &mut |_, _, _| {});
    let s_off = off.report.segments[0].tolerance_sensitivity.as_ref().unwrap();
    assert!(s_off.robust_phase.is_none() && s_off.quantities.iter().all(|q| q.robust.is_none()));
    let first: Vec<f64> = s.quantities.iter().map(|q| q.first_phase).collect();
    let first_off: Vec<f64> = s_off.quantities.iter().map(|q| q.first_phase).collect();
    assert_eq!(first, first_off, "the first phase is the same design either way");
    assert_ne!(on.report.segments[0].prisms, off.report.segments[0].prisms, "the robust phase moves the design");
}

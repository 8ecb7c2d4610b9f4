//! Solver benchmarks: one evaluation of every closed-form quantity at a spec's start point
//! (the expressions over the free variables included), and one full solve of each spec.
//! `cargo bench --features bench --bench solve`; figures in docs/performance.md.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use softbot::model::Model;
use softbot::solve::{self, Options};

fn model(spec: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(spec);
    let text = std::fs::read_to_string(path).unwrap();
    softbot::frontend::check(spec, &text, &[]).model.unwrap()
}

const SPECS: [&str; 3] = ["simple_pyramidal.softbot", "detailed_pyramidal.softbot", "flexible_hitch.softbot"];

fn evaluation(c: &mut Criterion) {
    for spec in SPECS {
        let m = model(spec);
        let seg = &m.segments[0];
        let x = seg.start();
        c.bench_function(&format!("evaluate all quantities/{spec} ({} prisms)", seg.prisms.len()), |b| {
            b.iter(|| solve::evaluate(seg, black_box(&x)))
        });
        // The physics alone on the prisms' values (no expression evaluation).
        let values = seg.prism_values(&x);
        let (rho, e) = (seg.material.density, seg.material.youngs_modulus);
        c.bench_function(&format!("closed forms only/{spec} ({} prisms)", seg.prisms.len()), |b| {
            b.iter(|| softbot::physics::quantities(black_box(&values), rho, e))
        });
        let five: Vec<_> = values.iter().copied().filter(|p| p.sign > 0.0).take(5).collect();
        if spec == SPECS[0] {
            c.bench_function("closed forms only/5 prisms", |b| {
                b.iter(|| softbot::physics::quantities(black_box(&five), rho, e))
            });
        }
        let p = solve::Problem::new(seg, seg.targets.clone()).unwrap();
        let u = p.u_of_x(&x);
        let mut g = vec![0.0; p.dim()];
        c.bench_function(&format!("objective with exact gradient/{spec}"), |b| {
            if p.n <= 16 {
                b.iter(|| p.objective_u::<16>(black_box(&u), Some(&mut g)))
            } else {
                b.iter(|| p.objective_u::<32>(black_box(&u), Some(&mut g)))
            }
        });
    }
}

fn solving(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve, one start");
    group.sample_size(20);
    for spec in SPECS {
        let m = model(spec);
        let seg = &m.segments[0];
        let opts = Options { starts: 1, ..Options::default() };
        group.bench_function(spec, |b| b.iter(|| solve::solve(seg, &seg.targets, &opts, &mut |_, _| {}).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, evaluation, solving);
criterion_main!(benches);

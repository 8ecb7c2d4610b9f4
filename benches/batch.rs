//! Batch-mode benchmarks on the flexible hitch: what one job costs stage by stage (parsing the
//! spec, analyzing it for a set of params, lowering, solving and reporting one target set),
//! and the throughput of `Batch::run` on 1 and 2 threads. `cargo bench --features bench --bench batch`;
//! figures in docs/performance.md (the end-to-end ratios come from bench/batch.py).

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use softbot::batch::Batch;

const SPEC: &str = "specs/flexible_hitch.softbot";

fn text() -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SPEC)).expect("the spec reads")
}

/// `n` target sets within ±3 % of the paper's Table 2 (all reachable for this layout).
fn jobs(n: usize) -> Vec<(usize, String)> {
    (0..n)
        .map(|i| {
            let s = 0.97 + 0.06 * (i as f64 / n.max(1) as f64);
            (i + 1, format!(r#"{{"id": {i}, "targets": {{"mass": "{}g", "Ixx": "{}e-6kg*m^2"}}}}"#, 20.6 * s, 2.81 * s))
        })
        .collect()
}

fn stages(c: &mut Criterion) {
    let text = text();
    c.bench_function("batch stages/parse the spec", |b| b.iter(|| softbot::frontend::parse(SPEC, black_box(&text))));
    let parsed = softbot::frontend::parse(SPEC, &text);
    let defines = vec!["E=0.4MPa".to_string()];
    c.bench_function("batch stages/analyze for one params set", |b| {
        b.iter(|| softbot::frontend::check_parsed(&parsed, black_box(&defines)))
    });
    let model = softbot::frontend::check(SPEC, &text, &[]).model.expect("valid");
    c.bench_function("batch stages/lower the segment", |b| b.iter(|| softbot::compile::lower(black_box(&model))));
    let batch = Batch::new(SPEC, &text).expect("valid");
    let one = jobs(1);
    c.bench_function("batch stages/one job (16 starts, solve + report)", |b| {
        b.iter(|| batch.run(black_box(&one), "bench", 1, &|| false))
    });
}

fn throughput(c: &mut Criterion) {
    let batch = Batch::new(SPEC, &text()).expect("valid");
    let lines = jobs(64);
    let mut g = c.benchmark_group("batch throughput (64 target sets, 16 starts)");
    g.sample_size(10);
    g.throughput(Throughput::Elements(lines.len() as u64));
    for threads in [1, 2] {
        g.bench_function(format!("{threads} threads"), |b| {
            b.iter(|| batch.run(black_box(&lines), "bench", threads, &|| false))
        });
    }
    g.finish();
}

criterion_group!(benches, stages, throughput);
criterion_main!(benches);

//! Times the geometry stage and every export for the flexible-hitch segment and the
//! 4-segment caterpillar body, at their solved designs, split per stage: meshing (the cell
//! mesher), the mesh checks (topology, cell-decomposition measures, mass properties), the
//! whole checked build, each format's bytes in memory, writing every file of a compile, and
//! the casting molds (build and files).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use softbot::compile::{self, CompileOptions, Compiled};
use softbot::emit::outputs::{self, OutputOptions};
use softbot::emit::{cadquery, glb, scad, stl};
use softbot::frontend;
use softbot::geometry::{self, boolean, cells, check, mass};
use softbot::model::Model;

fn load(spec: &str) -> (Model, Compiled, Vec<Vec<f64>>) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(spec);
    let model =
        frontend::check(&path.display().to_string(), &std::fs::read_to_string(&path).unwrap(), &[]).model.unwrap();
    let compiled = compile::compile(&model, spec, &CompileOptions::default(), &mut |_, _, _| {});
    let designs = compiled.designs();
    (model, compiled, designs)
}

fn bench_geometry(c: &mut Criterion) {
    let (hitch, hitch_compiled, hitch_x) = load("flexible_hitch.softbot");
    let (cat, cat_compiled, cat_x) = load("caterpillar.softbot");
    let seg = &hitch.segments[0];
    let body = &cat.bodies[0];
    let body_seg = &cat.segments[body.segment];
    let shifts: Vec<f64> = (0..body.count).map(|i| geometry::copy_shift(i, body.count, body_seg.length)).collect();
    let cases = [
        ("segment", geometry::snapped(&seg.prism_values(&hitch_x[0]), &[0.0]).1),
        ("body", geometry::snapped(&body_seg.prism_values(&cat_x[body.segment]), &shifts).1),
    ];

    let mut group = c.benchmark_group("geometry");
    for (name, parts) in &cases {
        let mesh = boolean::solid(parts);
        group.bench_function(format!("mesh/{name}"), |b| b.iter(|| boolean::solid(black_box(parts))));
        group.bench_function(format!("check/{name}"), |b| b.iter(|| check::check(black_box(&mesh))));
        group.bench_function(format!("cells/{name}"), |b| b.iter(|| cells::measures(black_box(parts))));
        group.bench_function(format!("mass/{name}"), |b| b.iter(|| mass::mass_properties(black_box(&mesh))));
    }
    group.bench_function("build/hitch_segment (segment)", |b| b.iter(|| geometry::build(black_box(&hitch), &hitch_x)));
    group.bench_function("build/caterpillar (segment + body)", |b| b.iter(|| geometry::build(black_box(&cat), &cat_x)));
    group.finish();

    let g = geometry::build(&cat, &cat_x).unwrap();
    let solids = [("segment", &g.segments[0]), ("body", &g.bodies[0])];
    let mut group = c.benchmark_group("export");
    for (name, solid) in solids {
        group.bench_function(format!("stl/{name}"), |b| b.iter(|| stl::binary(black_box(&solid.mesh))));
        group.bench_function(format!("stl_ascii/{name}"), |b| b.iter(|| stl::ascii(black_box(&solid.mesh), "x")));
        group.bench_function(format!("glb/{name}"), |b| b.iter(|| glb::glb(black_box(solid), false)));
    }
    let x = &cat_x[body.segment];
    let marks = softbot::emit::script::Anchors::of(&g.segments[0]);
    let marks = &marks;
    group.bench_function("scad/segment", |b| b.iter(|| scad::segment(black_box(body_seg), x, marks, "spec")));
    group.bench_function("scad/body", |b| b.iter(|| scad::body(black_box(body), body_seg, x, marks, "spec")));
    group.bench_function("py/segment", |b| b.iter(|| cadquery::segment(black_box(body_seg), x, marks, "spec")));
    group.bench_function("py/body", |b| b.iter(|| cadquery::body(black_box(body), body_seg, x, marks, "spec")));
    let options = OutputOptions::default();
    group.bench_function("render every format/caterpillar", |b| {
        b.iter(|| outputs::render(black_box(&cat), &cat_x, &g, "spec", &options))
    });
    let dir = std::env::temp_dir().join(format!("softbot-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    group.bench_function("build + write every file/hitch_segment", |b| {
        b.iter(|| softbot::pipeline::emit(black_box(&hitch), &hitch_compiled, "spec", &dir, &options).unwrap())
    });
    group.bench_function("build + write every file/caterpillar", |b| {
        b.iter(|| softbot::pipeline::emit(black_box(&cat), &cat_compiled, "spec", &dir, &options).unwrap())
    });
    group.finish();

    // The molds: the whole checked build (mesh, cones, assembly check) and their files.
    let mut group = c.benchmark_group("mold");
    let hitch_seg = &cat.segments[body.segment];
    group.bench_function("build/hitch_segment", |b| {
        b.iter(|| geometry::mold::mold("m", hitch_seg.span, black_box(hitch_seg), x, 1, &hitch_seg.mold).unwrap())
    });
    group.bench_function("build/caterpillar (4 segments)", |b| {
        b.iter(|| geometry::mold::mold("m", body.span, black_box(hitch_seg), x, body.count, &body.mold).unwrap())
    });
    let m = geometry::mold::mold("m", body.span, hitch_seg, x, body.count, &body.mold).unwrap();
    group.bench_function("files/caterpillar", |b| b.iter(|| softbot::emit::mold::files(black_box(&m), "spec", false)));
    group.finish();
    let _ = std::fs::remove_dir_all(dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = bench_geometry
}
criterion_main!(benches);

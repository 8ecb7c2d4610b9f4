//! Times the physics stage's `quantities` (mass properties, inertia tensor, axial and two
//! bending stiffnesses) on the reference's golden 8-prism flexible-hitch design, as plain
//! `f64` and as `Dual<16>` carrying the gradient over its 13 design variables.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use softbot::model::{PrismValues, Scalar};
use softbot::physics::{quantities, Dual};

/// h1 w1 l1 t1 tt1 te hh wh lh hf wf lf tf, mm (RESULTS.md, golden values, "hitch").
const HITCH_X: [f64; 13] = [24.0, 28.0, 36.0, 2.5, 8.0, 8.0, 1.5, 2.0, 1.3, 16.0, 6.0, 10.0, 2.0];
const RHO: f64 = 1080.0;
const E: f64 = 0.15e6;
const WGA: f64 = 0.54 * 0.0143;

/// The reference's flexible-hitch layout: closed hollow box, a hitch on each end wall, two
/// hollow feet.
fn hitch<T: Scalar>(x_mm: &[T]) -> Vec<PrismValues<T>> {
    let c = T::constant;
    let v: Vec<T> = x_mm.iter().map(|&xi| xi * c(1e-3)).collect();
    let [h1, w1, l1, t1, tt1, te, hh, wh, lh, hf, wf, lf, tf] = v[..] else {
        panic!("the hitch design has 13 variables")
    };
    let (half, two) = (c(0.5), c(2.0));
    let prism = |sign: f64, foot: bool, [h, w, l, xc, yc, zc]: [T; 6]| PrismValues { sign, foot, h, w, l, xc, yc, zc };
    let yc1 = hf + half * h1;
    let vh = h1 - t1 - tt1;
    let vyc = yc1 - half * h1 + t1 + half * vh;
    let mut out = vec![
        prism(1.0, false, [h1, w1, l1, c(0.0), yc1, c(0.0)]),
        prism(-1.0, false, [vh, w1 - two * t1, l1 - two * te, c(0.0), vyc, c(0.0)]),
    ];
    for side in [1.0, -1.0] {
        let xc = c(side) * (half * l1 + half * lh);
        out.push(prism(1.0, false, [hh, wh, lh, xc, yc1, c(0.0)]));
    }
    for side in [1.0, -1.0] {
        let zc = c(side * 0.5 * WGA);
        out.push(prism(1.0, true, [hf, wf, lf, c(0.0), half * hf, zc]));
        let void = [hf - two * tf, wf - two * tf, lf - two * tf];
        out.push(prism(-1.0, true, [void[0], void[1], void[2], c(0.0), half * hf, zc]));
    }
    out
}

fn bench_quantities(c: &mut Criterion) {
    let plain = hitch(&HITCH_X);
    assert_eq!(plain.len(), 8);
    let seeded: Vec<Dual<16>> = HITCH_X.iter().enumerate().map(|(i, &x)| Dual::variable(x, i)).collect();
    let dual = hitch(&seeded);

    let mut group = c.benchmark_group("quantities/hitch-8-prisms");
    group.bench_function("f64", |b| b.iter(|| quantities(black_box(&plain), black_box(RHO), black_box(E))));
    group.bench_function("Dual<16>", |b| b.iter(|| quantities(black_box(&dual), black_box(RHO), black_box(E))));
    group.finish();
}

criterion_group!(benches, bench_quantities);
criterion_main!(benches);

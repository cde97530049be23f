//! Benchmark: one multi-body ZMP evaluation (link states included) and from precomputed states.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_model::{Biped, NQ, link_states};
use walkspec_zmp::{zmp_x, zmp_x_from_states};

fn bench(c: &mut Criterion) {
    let b = Biped::huang1999();
    let q: [f64; NQ] = [0.1, 0.82, 0.0, -0.3, 0.4, -0.1, 0.2, 0.3, -0.5];
    let v: [f64; NQ] = [0.5, 0.1, 0.0, 1.0, -2.0, 0.5, -1.0, 2.0, 0.3];
    let a: [f64; NQ] = [1.0, -0.5, 0.0, 5.0, 3.0, -2.0, -4.0, 6.0, 1.0];
    let states = link_states(&b, &q, &v, &a);
    let mut g = c.benchmark_group("zmp");
    g.bench_function("zmp_x", |bench| {
        bench.iter(|| {
            zmp_x(
                black_box(&b),
                black_box(&q),
                black_box(&v),
                black_box(&a),
                0.0,
            )
        })
    });
    g.bench_function("zmp_x_from_states", |bench| {
        bench.iter(|| zmp_x_from_states(black_box(&b), black_box(&states), 0.0))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Benchmarks: one default walk including the (x_sd, x_ed) search, one `Pattern::eval`,
//! one sampling of the whole walk (with the ZMP at every sample), and one ZMP evaluation.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_gait::{WalkParams, plan};
use walkspec_model::{Biped, link_states};
use walkspec_zmp::zmp_x_from_states;

fn bench(c: &mut Criterion) {
    let b = Biped::huang1999();
    let p = WalkParams::huang1999();
    let pattern = plan(&b, &p).unwrap();
    let mut g = c.benchmark_group("gait");
    g.sample_size(20);
    g.bench_function("plan_default_walk_with_search", |bench| {
        bench.iter(|| plan(black_box(&b), black_box(&p)).unwrap())
    });
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.bench_function("plan_default_walk_with_search_1_thread", |bench| {
        bench.iter(|| one.install(|| plan(black_box(&b), black_box(&p)).unwrap()))
    });
    g.bench_function("sample_default_walk", |bench| {
        bench.iter(|| pattern.sample(black_box(&b)))
    });
    g.finish();
    let mut g = c.benchmark_group("pattern");
    let mut t = 0.0;
    g.bench_function("eval", |bench| {
        bench.iter(|| {
            t += 0.000731;
            if t > pattern.duration() {
                t = 0.0;
            }
            pattern.eval(black_box(t))
        })
    });
    let s = pattern.eval(3.0);
    let states = link_states(&b, &s.q, &s.v, &s.a);
    g.bench_function("zmp_x_from_states", |bench| {
        bench.iter(|| zmp_x_from_states(black_box(&b), black_box(&states), 0.0))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

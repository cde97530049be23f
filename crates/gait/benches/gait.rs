//! Benchmarks: one default walk including the (x_sd, x_ed) search and the start's and
//! stop's searches, the same with the paper's timing, the highest hip of the default walk
//! (Fig. 9's `Highest` points), one `Pattern::eval`, one sampling of the whole walk (with
//! the ZMP at every sample), and one ZMP evaluation.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_gait::{WalkParams, highest_hip_pattern, plan};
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
    let paper = p.paper_timing();
    g.bench_function("plan_paper_timing_1_thread", |bench| {
        bench.iter(|| one.install(|| plan(black_box(&b), black_box(&paper)).unwrap()))
    });
    g.bench_function("highest_hip_default_walk_1_thread", |bench| {
        bench.iter(|| {
            one.install(|| highest_hip_pattern(black_box(&b), black_box(&p), 0.1).unwrap())
        })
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

//! Criterion benches of exploration: one screened walk (plan + inverse-dynamics estimate, the
//! cost that dominates screening), one simulated walk, and the search machinery alone at
//! 10^3, 10^4 and 10^5 candidates (the non-dominated filter over every evaluation, NSGA-II's
//! selection of a first population from a design that large, a generation's variation), so
//! the growth of the optimiser's own cost with the number of candidates is measured apart
//! from the walks'.
//!
//! Run: `cargo bench -p walkspec-explore -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use walkspec_explore::design::latin_hypercube;
use walkspec_explore::front::pareto_front;
use walkspec_explore::nsga2::{Evaluation, Nsga2, Settings};
use walkspec_explore::rng::SplitMix64;
use walkspec_explore::{Fidelity, evaluate};
use walkspec_pipeline::{Inputs, Workspace};

/// Five objectives of the shape explorations have: a trade-off (two conflicting) plus
/// three correlated ones, from a point of the unit cube.
fn objectives(x: &[f64]) -> Vec<f64> {
    let s: f64 = x.iter().sum();
    vec![
        x[0],
        1.0 - x[0].sqrt() + x[1],
        s,
        x[2] + 0.5 * x[0],
        x[3] - 0.2 * x[1],
    ]
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("explore");
    group.sample_size(10);
    let inputs = Inputs::huang1999();
    let mut ws = Workspace::new(&inputs);
    group.bench_function("screen_one_walk", |b| {
        b.iter(|| {
            evaluate(
                &mut ws,
                &inputs,
                black_box(&inputs.walk),
                Fidelity::Screen,
                &[],
            )
        })
    });
    group.bench_function("simulate_one_walk", |b| {
        b.iter(|| {
            evaluate(
                &mut ws,
                &inputs,
                black_box(&inputs.walk),
                Fidelity::Simulate,
                &[],
            )
        })
    });
    for n in [1_000usize, 10_000, 100_000] {
        let mut rng = SplitMix64::new(1);
        let design = latin_hypercube(n, 4, &mut rng);
        let objs: Vec<Vec<f64>> = design.iter().map(|x| objectives(x)).collect();
        let refs: Vec<&[f64]> = objs.iter().map(|v| v.as_slice()).collect();
        group.bench_with_input(BenchmarkId::new("pareto_front", n), &refs, |b, refs| {
            b.iter(|| pareto_front(black_box(refs)))
        });
        let evals: Vec<Evaluation> = objs
            .iter()
            .map(|o| Evaluation {
                objectives: o.clone(),
                violation: 0.0,
            })
            .collect();
        group.bench_with_input(BenchmarkId::new("seed_population_64", n), &n, |b, _| {
            b.iter(|| {
                let mut opt = Nsga2::new(Settings::with_population(64), 4, SplitMix64::new(2));
                opt.seed(design.clone(), evals.clone());
                opt
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

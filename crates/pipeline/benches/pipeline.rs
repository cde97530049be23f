//! Criterion benches of the pipeline: the full default walk (plan + simulate + specs), the
//! fast inverse-dynamics estimate of the same walk, the motor fit on it, a 6-step walk, and
//! the sweeps of `cargo xtask reproduce-figures` (Figs. 7-9, both gait sets: 80 points) on
//! the default thread pool.
//!
//! Run: `cargo bench -p walkspec-pipeline -- --warm-up-time 1 --measurement-time 2`.
//!
//! Timing notes (2-core machine shared with other builds, 2026-12-13, default walk of
//! walkspec-gait at that date): full default (4 steps) 163 ms, estimate 2.3 ms, plan 34 ms,
//! full 6 steps 199 ms (target < 250 ms on one core). 2026-12-15: `fits_of_estimate` of the
//! bundled catalogue (5 motors, 3 joint kinds) on the default estimate 1.2 ms (estimate 2.3 ms).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_pipeline::{Inputs, SweepSpec, Workspace, estimate, expand, run_sweep, run_with};

fn inputs_with_steps(steps: usize) -> Inputs {
    let mut inputs = Inputs::huang1999();
    inputs.walk.steps = steps;
    inputs
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("pipeline");
    group.sample_size(10);

    let default = Inputs::huang1999();
    let mut ws = Workspace::new(&default);
    group.bench_function(format!("full_default_{}_steps", default.walk.steps), |b| {
        b.iter(|| run_with(&mut ws, black_box(&default)).expect("default walk runs"))
    });

    let pattern = walkspec_gait::plan(&default.robot, &default.walk).expect("default walk plans");
    group.bench_function("estimate_default", |b| {
        b.iter(|| estimate(&mut ws, black_box(&default), black_box(&pattern)).expect("estimate"))
    });

    // The motor fit of the bundled catalogue on the estimate (the explorer's screening).
    let catalogue =
        walkspec_actuator::load_motors_ron(include_str!("../../../fixtures/motors/catalogue.ron"))
            .expect("bundled catalogue");
    let e = estimate(&mut ws, &default, &pattern).expect("estimate");
    group.bench_function("fits_of_estimate_default", |b| {
        b.iter(|| {
            walkspec_pipeline::fits_of_estimate(
                black_box(&catalogue),
                black_box(&pattern),
                black_box(&e),
                walkspec_actuator::Regeneration::Off,
            )
            .expect("fits")
        })
    });

    group.bench_function("plan_default", |b| {
        b.iter(|| walkspec_gait::plan(black_box(&default.robot), black_box(&default.walk)))
    });

    let six = inputs_with_steps(6);
    group.bench_function("full_6_steps", |b| {
        b.iter(|| run_with(&mut ws, black_box(&six)).expect("6-step walk runs"))
    });
    group.finish();

    // The reproduction's sweeps: every point of Figs. 7-9, default gait and paper timing.
    let mut points = Vec::new();
    for fig in ["fig7", "fig8", "fig9"] {
        let path = format!(
            "{}/../../fixtures/sweeps/{fig}.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("sweep fixture");
        let spec = SweepSpec::from_ron_str(&text).expect("sweep parses");
        points.extend(expand(&spec, false).expect("sweep expands"));
    }
    let paper: Vec<_> = points
        .iter()
        .map(|p| {
            let mut p = p.clone();
            p.walk = p.walk.paper_timing();
            p
        })
        .collect();
    points.extend(paper);
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function(
        format!("figures_7_to_9_both_gait_sets_{}_points", points.len()),
        |b| b.iter(|| run_sweep(black_box(&points), &default, None, &|_| {})),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

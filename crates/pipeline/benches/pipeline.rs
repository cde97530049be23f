//! Criterion benches of the pipeline: the full default walk (plan + simulate + specs), the
//! fast inverse-dynamics estimate of the same walk, the motor fit on it, a 6-step walk, and
//! the sweeps of `cargo xtask reproduce-figures` (Figs. 7-9, both gait sets: 80 points) on
//! the default thread pool.
//!
//! The throughput targets of issue 14 live in the `throughput` group, each on one thread (a
//! rate on 2 cores is twice the 1-thread rate at most):
//! - `plan_default_1_thread`: plan with its search, default walk (target <= 2 ms);
//! - `screen_default_1_thread`: plan + inverse-dynamics estimate, what design-space
//!   exploration screens with (target >= 500 walks/s on 2 cores: <= 4 ms);
//! - `full_6_steps_1_thread`: plan, simulation, specs of a 6-step walk (target <= 25 ms);
//! - `sweep_point_fixed_1_thread` and `sweep_point_highest_1_thread`: one point of Fig. 9's
//!   sweep each way (the 40 points of the three default sweeps at >= 60 walks/s on 2 cores);
//! - `screen_{4,8,16}_steps_1_thread`: growth with the walk's length.
//!
//! Run: `cargo bench -p walkspec-pipeline -- --warm-up-time 1 --measurement-time 3 throughput`.
//! Measured values: docs/performance.md. 2026-12-15: `fits_of_estimate` of the bundled
//! catalogue (5 motors, 3 joint kinds) on the default estimate 1.2 ms (estimate 2.3 ms).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_pipeline::{
    HipMode, Inputs, SweepSpec, Workspace, estimate, expand, run_point, run_sweep, run_with,
};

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

    throughput(c, &default);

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

/// The issue-14 targets, each on one thread (see the module docs).
fn throughput(c: &mut Criterion, default: &Inputs) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let mut group = c.benchmark_group("throughput");
    group.sample_size(10);
    let mut ws = Workspace::new(default);
    group.bench_function("plan_default_1_thread", |b| {
        b.iter(|| {
            one.install(|| walkspec_gait::plan(black_box(&default.robot), black_box(&default.walk)))
                .expect("default walk plans")
        })
    });
    let screen = |ws: &mut Workspace, inputs: &Inputs| {
        one.install(|| {
            let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
            estimate(ws, inputs, &pattern).expect("estimates")
        })
    };
    group.bench_function("screen_default_1_thread", |b| {
        b.iter(|| screen(&mut ws, black_box(default)))
    });
    for steps in [4, 8, 16] {
        let inputs = inputs_with_steps(steps);
        group.bench_function(format!("screen_{steps}_steps_1_thread"), |b| {
            b.iter(|| screen(&mut ws, black_box(&inputs)))
        });
    }
    let six = inputs_with_steps(6);
    group.bench_function("full_6_steps_1_thread", |b| {
        b.iter(|| one.install(|| run_with(&mut ws, black_box(&six)).expect("6-step walk runs")))
    });
    let path = format!(
        "{}/../../fixtures/sweeps/fig9.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("sweep fixture");
    let spec = SweepSpec::from_ron_str(&text).expect("sweep parses");
    let points = expand(&spec, false).expect("sweep expands");
    for (name, want) in [("fixed", false), ("highest", true)] {
        let point = points
            .iter()
            .find(|p| matches!(p.hip, HipMode::Highest { .. }) == want)
            .expect("fig9 has both kinds of points");
        group.bench_function(format!("sweep_point_{name}_1_thread"), |b| {
            b.iter(|| {
                one.install(|| run_point(&mut ws, default, black_box(point)).expect("point runs"))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Criterion benches of walkspec-reaction: the ground-compensated reference of the default
//! walk (the planned reaction at every reference sample and the B-spline fit of the ankle
//! corrections), one reference evaluation (what the simulation's drives follow at every
//! integrator stage), and one load sharing.
//!
//! Run: `cargo bench -p walkspec-reaction -- --warm-up-time 1 --measurement-time 2`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_dynamics::{Data, Ground, Model};
use walkspec_gait::{WalkParams, plan};
use walkspec_model::Biped;
use walkspec_reaction::{GroundReference, ReferenceSettings, distribute};

fn bench(c: &mut Criterion) {
    let robot = Biped::huang1999();
    let ground = Ground::huang1999();
    let pattern = plan(&robot, &WalkParams::huang1999()).expect("default walk plans");
    let model = Model::new(&robot);
    let mut data = Data::new(&model);
    let settings = ReferenceSettings::default();
    let mut g = c.benchmark_group("reaction");
    g.sample_size(20);
    g.bench_function("reference_default_walk", |b| {
        b.iter(|| {
            GroundReference::new(&model, &mut data, &ground, black_box(&pattern), &settings)
                .expect("reference")
        })
    });
    let reference =
        GroundReference::new(&model, &mut data, &ground, &pattern, &settings).expect("reference");
    let mut t = 0.0;
    g.bench_function("joint_target", |b| {
        b.iter(|| {
            t += 0.000731;
            if t > pattern.duration() {
                t = 0.0;
            }
            reference.joint_target(black_box(t))
        })
    });
    // Double support: all four points weighted.
    let s = pattern.eval(pattern.steady_window().0 + 0.05);
    g.bench_function("distribute_four_points", |b| {
        b.iter(|| {
            distribute(
                &model,
                &mut data,
                black_box(&s.q),
                &s.v,
                &s.a,
                [1.0; 4],
                1.5,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

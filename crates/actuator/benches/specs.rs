//! Benchmarks of `joint_spec` and `gear_range` on a 2,000-sample joint series (a knee-like
//! torque and speed over ~3.6 s at 1.8 ms), feasible and empty cases.
//!
//! Timing notes (2-core shared machine, `--warm-up-time 1 --measurement-time 2`), see the
//! report in docs/method/actuator.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_actuator::{JointSeries, Motor, RatioLimits, check_ratio, gear_range, joint_spec};

const N: usize = 2000;

struct Data {
    t: Vec<f64>,
    angle: Vec<f64>,
    speed: Vec<f64>,
    accel: Vec<f64>,
    torque: Vec<f64>,
}

fn data() -> Data {
    let dt = 0.0018;
    let t: Vec<f64> = (0..N).map(|i| i as f64 * dt).collect();
    let w = 2.0 * std::f64::consts::PI / 0.9;
    Data {
        angle: t.iter().map(|&x| 0.4 + 0.3 * (w * x).sin()).collect(),
        speed: t
            .iter()
            .map(|&x| 0.3 * w * (w * x).cos() + 0.5 * (3.0 * w * x).sin())
            .collect(),
        accel: t.iter().map(|&x| -0.3 * w * w * (w * x).sin()).collect(),
        torque: t
            .iter()
            .map(|&x| 60.0 * (w * x + 0.4).sin() + 20.0 * (2.0 * w * x).cos())
            .collect(),
        t,
    }
}

fn motor(rated: f64, peak: f64) -> Motor {
    Motor {
        name: "bench".into(),
        rated_torque: rated,
        peak_torque: peak,
        no_load_speed: 796.0,
        rated_speed: 733.0,
        rotor_inertia: 1.4e-5,
        gear_efficiency: 0.7,
        gear_ratios: Some(RatioLimits {
            min: 30.0,
            max: 160.0,
        }),
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
    }
}

fn bench(c: &mut Criterion) {
    let d = data();
    let s = JointSeries::new(&d.t, &d.angle, &d.speed, &d.accel, &d.torque).unwrap();
    let window = (d.t[0], d.t[N - 1]);
    let fit = motor(0.6, 2.5);
    let weak = motor(0.17, 0.5);
    let r = gear_range(&fit, &s, window).unwrap();
    assert!(r.range().is_some(), "{r:?}");
    assert!(gear_range(&weak, &s, window).unwrap().range().is_none());

    let mut g = c.benchmark_group("actuator");
    g.bench_function("joint_spec/2000", |b| {
        b.iter(|| joint_spec(black_box(&s), black_box(window), black_box(0.9)))
    });
    g.bench_function("gear_range_feasible/2000", |b| {
        b.iter(|| gear_range(black_box(&fit), black_box(&s), black_box(window)))
    });
    g.bench_function("gear_range_empty_envelope/2000", |b| {
        b.iter(|| gear_range(black_box(&weak), black_box(&s), black_box(window)))
    });
    g.bench_function("check_ratio/2000", |b| {
        b.iter(|| {
            check_ratio(
                black_box(&fit),
                black_box(&s),
                black_box(window),
                black_box(100.0),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

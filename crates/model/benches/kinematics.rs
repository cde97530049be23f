//! Criterion benches of the hot kinematics: `link_states` (all seven links with velocities
//! and accelerations), `leg_ik` (one leg with rates), `whole_body_ik` (both legs), plus the
//! whole-robot COM state and one foot point.
//!
//! Inputs: 64 walking-like states built outside the timed closure, cycled through.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_model::{
    Biped, FootPoint, Motion2, NQ, Side, ankle_motion, center_of_mass_state, foot_point,
    hip_motion, leg_ik, link_states, whole_body_ik,
};

type State = ([f64; NQ], [f64; NQ], [f64; NQ]);

/// Deterministic walking-like states (knees bent 0.2..1.0 rad).
fn states() -> Vec<State> {
    (0..64)
        .map(|k| {
            let t = k as f64 * 0.1;
            let q = [
                0.3 * t,
                0.85 + 0.01 * t.sin(),
                0.05 * t.cos(),
                0.3 * t.sin(),
                0.6 + 0.4 * t.cos(),
                -0.2 * t.sin(),
                -0.3 * t.sin(),
                0.6 - 0.4 * t.cos(),
                0.2 * t.sin(),
            ];
            let mut v = [0.0; NQ];
            let mut a = [0.0; NQ];
            for i in 0..NQ {
                v[i] = (i as f64 * 0.7 + t).sin();
                a[i] = 3.0 * (i as f64 * 1.3 - t).cos();
            }
            (q, v, a)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let b = Biped::huang1999();
    let xs = states();
    let targets: Vec<(Motion2, Motion2, Motion2)> = xs
        .iter()
        .map(|(q, v, a)| {
            (
                hip_motion(q, v, a),
                ankle_motion(&b, q, v, a, Side::Right),
                ankle_motion(&b, q, v, a, Side::Left),
            )
        })
        .collect();
    let mut g = c.benchmark_group("kinematics");
    let mut i = 0usize;
    g.bench_function("link_states", |bn| {
        bn.iter(|| {
            i = (i + 1) % xs.len();
            let (q, v, a) = &xs[i];
            link_states(black_box(&b), black_box(q), black_box(v), black_box(a))
        })
    });
    g.bench_function("center_of_mass_state", |bn| {
        bn.iter(|| {
            i = (i + 1) % xs.len();
            let (q, v, a) = &xs[i];
            center_of_mass_state(black_box(&b), black_box(q), black_box(v), black_box(a))
        })
    });
    g.bench_function("foot_point", |bn| {
        bn.iter(|| {
            i = (i + 1) % xs.len();
            let (q, v, a) = &xs[i];
            foot_point(
                black_box(&b),
                black_box(q),
                black_box(v),
                black_box(a),
                Side::Right,
                FootPoint::Toe,
            )
        })
    });
    g.bench_function("leg_ik", |bn| {
        bn.iter(|| {
            i = (i + 1) % targets.len();
            let (h, r, _) = &targets[i];
            leg_ik(black_box(&b), black_box(h), black_box(r))
        })
    });
    g.bench_function("whole_body_ik", |bn| {
        bn.iter(|| {
            i = (i + 1) % targets.len();
            let (h, r, l) = &targets[i];
            whole_body_ik(black_box(&b), black_box(h), black_box(r), black_box(l))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

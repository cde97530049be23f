//! Simulation benchmarks: one step per integrator (standing, four contacts active) in both
//! modes, one simulated second of standing and 0.9 s of walking-like joint motion.
//!
//! Run: `cargo bench -p walkspec-dynamics --bench simulation -- --warm-up-time 1 --measurement-time 2`.
//! MuJoCo anchors (4 contacts, dt 1e-3): ~150,000 steps/s Euler (6.7 us), ~40,000 steps/s
//! RK4 (25 us). Figures on the 2-core development machine are in docs/method/dynamics-sim.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_dynamics::{Ground, IntegratorKind, JointTarget, SimOutput, SimParams, Simulator};
use walkspec_model::Biped;

#[path = "../tests/common/mod.rs"]
mod common;

use common::{walk_like, walk_like_start};

fn hold(_t: f64, j: &mut JointTarget) {
    *j = JointTarget::default();
}

fn simulator(kind: IntegratorKind, dt: f64) -> Simulator {
    let params = SimParams {
        integrator: kind,
        dt,
        ..SimParams::default()
    };
    Simulator::new(&Biped::huang1999(), Ground::huang1999(), params).unwrap()
}

fn bench_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    for (kind, name) in [
        (IntegratorKind::SemiImplicitEuler, "semi_implicit_euler"),
        (IntegratorKind::Rk4, "rk4"),
        (IntegratorKind::DormandPrince, "dormand_prince"),
    ] {
        let mut sim = simulator(kind, 1e-3);
        let z = sim.static_base_height(&[0.0; 9]).unwrap();
        let x0 = [0.0, z, 0.0, 0.0, 0.0, 0.0];
        group.bench_function(format!("motion_driven/{name}/dt_1e-3"), |b| {
            b.iter(|| {
                let (mut t, mut x) = (0.0, x0);
                sim.step_motion_driven(&mut t, &mut x, black_box(1e-3), hold)
                    .unwrap();
                black_box(x)
            })
        });
        let mut q0 = [0.0; 18];
        q0[1] = z;
        let pd = |_t: f64, q: &[f64; 9], v: &[f64; 9], tau: &mut [f64; 6]| {
            for j in 0..6 {
                tau[j] = -2000.0 * q[3 + j] - 400.0 * v[3 + j];
            }
        };
        group.bench_function(format!("torque_driven/{name}/dt_1e-3"), |b| {
            b.iter(|| {
                let (mut t, mut x) = (0.0, q0);
                // One output-free advance of 1e-3 s (Dormand-Prince may take several steps).
                let _ = sim.step_torque_driven(&mut t, &mut x, black_box(1e-3), pd);
                black_box(x)
            })
        });
    }
    group.finish();
}

fn bench_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("run");
    group.sample_size(10);
    let mut sim = simulator(IntegratorKind::DormandPrince, 1e-3);
    let z = sim.static_base_height(&[0.0; 9]).unwrap();
    let mut out = SimOutput::with_capacity(sim.sample_count(0.0, 1.0));
    group.bench_function("standing_1s/motion_driven/default", |b| {
        b.iter(|| {
            out.clear();
            sim.run_motion_driven(0.0, [0.0, z, 0.0], [0.0; 3], black_box(1.0), hold, &mut out)
                .unwrap();
            black_box(out.len())
        })
    });
    for (kind, dt, name) in [
        (IntegratorKind::DormandPrince, 1e-3, "default"),
        (IntegratorKind::Rk4, 2.5e-4, "rk4_dt_2.5e-4"),
    ] {
        let mut sim = simulator(kind, dt);
        let base = walk_like_start(&mut sim);
        group.bench_function(format!("walk_like_0.9s/motion_driven/{name}"), |b| {
            b.iter(|| {
                out.clear();
                sim.run_motion_driven(0.0, base, [0.0; 3], black_box(0.9), walk_like, &mut out)
                    .unwrap();
                black_box(out.len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_steps, bench_runs);
criterion_main!(benches);

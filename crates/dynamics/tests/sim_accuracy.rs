//! Accuracy versus cost of the integrators on the real contact problem: one second of
//! walking-like joint motion, motion-driven on the default Hertz ground. The joint torques
//! of each integrator and step are compared with a very fine reference (Dormand-Prince at
//! rtol 1e-10). Run with `--nocapture` for the table recorded in docs/method/dynamics-sim.md.

use std::time::Instant;

use walkspec_dynamics::{DynamicsError, Ground, IntegratorKind, SimOutput, SimParams, Simulator};
use walkspec_model::Biped;

mod common;
use common::{walk_like, walk_like_start};

fn run(params: SimParams) -> (Result<(), DynamicsError>, SimOutput, f64) {
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params).unwrap();
    let base = walk_like_start(&mut sim);
    let mut out = SimOutput::default();
    let start = Instant::now();
    let r = sim.run_motion_driven(0.0, base, [0.0; 3], 1.0, walk_like, &mut out);
    (r, out, start.elapsed().as_secs_f64() * 1e3)
}

fn fixed(kind: IntegratorKind, dt: f64) -> SimParams {
    SimParams {
        integrator: kind,
        dt,
        ..SimParams::default()
    }
}

fn adaptive(rtol: f64) -> SimParams {
    SimParams {
        rtol,
        atol: rtol * 1e-2,
        dt_min: 1e-13,
        ..SimParams::default()
    }
}

/// (max, rms) joint-torque error [N m] against the reference.
fn torque_error(out: &SimOutput, reference: &SimOutput) -> (f64, f64) {
    assert_eq!(out.len(), reference.len());
    let (mut max, mut sum) = (0.0_f64, 0.0);
    for (a, b) in out.tau.iter().zip(&reference.tau) {
        for j in 0..6 {
            let e = a[j] - b[j];
            max = max.max(e.abs());
            sum += e * e;
        }
    }
    (max, (sum / (6 * out.len()) as f64).sqrt())
}

#[test]
fn integrator_accuracy_versus_cost() {
    let (r, reference, ms) = run(adaptive(1e-10));
    r.unwrap();
    let peak = reference
        .tau
        .iter()
        .flatten()
        .fold(0.0_f64, |m, t| m.max(t.abs()));
    println!(
        "reference: Dormand-Prince rtol 1e-10, {} RHS, {ms:.1} ms, peak |tau| {peak:.1} N m",
        reference.stats.rhs_evals
    );
    println!(
        "| integrator | dt or rtol | max tau err [N m] | rms tau err [N m] | RHS evals | ms |"
    );
    let cases = [
        ("RK4", fixed(IntegratorKind::Rk4, 1e-3)),
        ("RK4", fixed(IntegratorKind::Rk4, 5e-4)),
        ("RK4", fixed(IntegratorKind::Rk4, 2.5e-4)),
        ("RK4", fixed(IntegratorKind::Rk4, 1e-4)),
        (
            "semi-implicit Euler",
            fixed(IntegratorKind::SemiImplicitEuler, 2.5e-4),
        ),
        (
            "semi-implicit Euler",
            fixed(IntegratorKind::SemiImplicitEuler, 1e-4),
        ),
        (
            "semi-implicit Euler",
            fixed(IntegratorKind::SemiImplicitEuler, 5e-5),
        ),
        ("Dormand-Prince", adaptive(1e-3)),
        ("Dormand-Prince", adaptive(1e-4)),
        ("Dormand-Prince (default)", SimParams::default()),
        ("Dormand-Prince", adaptive(1e-6)),
        ("Dormand-Prince", adaptive(1e-8)),
    ];
    let mut results = Vec::new();
    for (name, params) in cases {
        let (r, out, ms) = run(params);
        r.unwrap();
        let (max, rms) = torque_error(&out, &reference);
        let knob = if params.integrator == IntegratorKind::DormandPrince {
            format!("rtol {:.0e}", params.rtol)
        } else {
            format!("dt {:.1e}", params.dt)
        };
        println!(
            "| {name} | {knob} | {max:.3e} | {rms:.3e} | {} | {ms:.1} |",
            out.stats.rhs_evals
        );
        results.push((max, rms, out.stats.rhs_evals));
    }
    // The default (Dormand-Prince rtol 1e-5) is accurate to ~1 N m at worst (0.1 % of the
    // ~1000 N m peak) and ~0.03 N m rms: bounds with a factor ~3 over the measured values.
    let (max, rms, evals) = results[9];
    assert!(max < 3.0 && rms < 0.1, "default: max {max}, rms {rms}");
    // RK4 needs dt = 1e-4 for that rms accuracy, at several times the cost.
    let (_, rms_rk4, evals_rk4) = results[3];
    assert!(
        rms_rk4 < 0.1 && evals_rk4 > 3 * evals,
        "{rms_rk4} {evals_rk4} {evals}"
    );
    // And RK4 at the MuJoCo-like dt = 1e-3 is far off (tens of N m rms): impacts are
    // under-resolved.
    assert!(results[0].1 > 10.0, "rk4 1e-3 rms {}", results[0].1);
}

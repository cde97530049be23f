//! Divergence stops a simulation with `DynamicsError::Diverged` (time and state in the
//! message), never with NaN output: an absurd step on stiff contact, a huge joint torque,
//! a penetration beyond its guard. Bad inputs are errors, not panics.

use walkspec_dynamics::{
    DynamicsError, Ground, IntegratorKind, JointTarget, SimOutput, SimParams, Simulator,
};
use walkspec_model::Biped;

fn all_finite(out: &SimOutput) -> bool {
    out.q
        .iter()
        .chain(&out.v)
        .chain(&out.a)
        .flatten()
        .chain(out.tau.iter().flatten())
        .chain(out.contact_force.iter().flatten().flatten())
        .chain(out.penetration.iter().flatten())
        .chain(&out.normal_force)
        .all(|x| x.is_finite())
}

fn hold(_t: f64, j: &mut JointTarget) {
    *j = JointTarget::default();
}

/// Checks the error is a divergence after the last sample, with time in its message.
fn check_diverged(r: Result<(), DynamicsError>, out: &SimOutput, what: &str) -> String {
    let e = r.expect_err(what);
    let DynamicsError::Diverged {
        time, ref reason, ..
    } = e
    else {
        panic!("{what}: not a divergence: {e}");
    };
    let last = out.t.last().copied().unwrap_or(f64::NEG_INFINITY);
    assert!(
        time > last,
        "{what}: diverged at {time}, last sample {last}"
    );
    assert!(all_finite(out), "{what}: non-finite output");
    let msg = e.to_string();
    assert!(msg.contains(&format!("t = {time:.6} s")), "{msg}");
    assert!(msg.contains("q = ["), "{msg}");
    println!("{what}: {reason} at t = {time:.4} s");
    msg
}

#[test]
fn absurd_step_on_stiff_contact_diverges() {
    // RK4 at 20 ms on contact whose damping pole is ~1e3 1/s: unstable at the first steps.
    let params = SimParams {
        integrator: IntegratorKind::Rk4,
        dt: 0.02,
        output_interval: 0.02,
        ..SimParams::default()
    };
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params).unwrap();
    let z = sim.static_base_height(&[0.0; 9]).unwrap();
    let mut out = SimOutput::default();
    // Start 1 cm high: the landing excites the unstable contact modes.
    let r = sim.run_motion_driven(0.0, [0.0, z + 0.01, 0.0], [0.0; 3], 2.0, hold, &mut out);
    check_diverged(r, &out, "absurd dt");
}

#[test]
fn huge_torque_diverges() {
    let mut sim = Simulator::new(
        &Biped::huang1999(),
        Ground::huang1999(),
        SimParams::default(),
    )
    .unwrap();
    let mut q0 = [0.0; 9];
    q0[1] = 3.0;
    let mut out = SimOutput::default();
    let kick = |_t: f64, _q: &[f64; 9], _v: &[f64; 9], tau: &mut [f64; 6]| {
        *tau = [0.0, 1e6, 0.0, 0.0, 0.0, 0.0];
    };
    let r = sim.run_torque_driven(0.0, q0, [0.0; 9], 1.0, kick, &mut out);
    let msg = check_diverged(r, &out, "huge torque");
    assert!(msg.contains("speed"), "{msg}");
}

#[test]
fn penetration_guard_diverges() {
    // A hard landing on the soft spring-damper with a 2 mm guard.
    let params = SimParams {
        max_penetration: 2e-3,
        ..SimParams::default()
    };
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::spring_damper(), params).unwrap();
    let mut out = SimOutput::default();
    let r = sim.run_motion_driven(0.0, [0.0, 0.9, 0.0], [0.0, -2.0, 0.0], 0.5, hold, &mut out);
    let msg = check_diverged(r, &out, "penetration guard");
    assert!(msg.contains("penetration"), "{msg}");
}

#[test]
fn bad_inputs_are_errors() {
    let mut sim = Simulator::new(
        &Biped::huang1999(),
        Ground::huang1999(),
        SimParams::default(),
    )
    .unwrap();
    let mut out = SimOutput::default();
    let r = sim.run_motion_driven(1.0, [0.0, 1.0, 0.0], [0.0; 3], 0.5, hold, &mut out);
    assert!(
        matches!(r, Err(DynamicsError::InvalidField { .. })),
        "{r:?}"
    );
    let mut q = [0.0; 9];
    q[0] = f64::NAN;
    let r = sim.run_motion_driven(0.0, [f64::NAN, 1.0, 0.0], [0.0; 3], 0.5, hold, &mut out);
    assert!(matches!(r, Err(DynamicsError::Diverged { .. })), "{r:?}");
    assert!(out.is_empty());
    assert!(sim.static_base_height(&q).is_err());
    // A NaN joint target is caught too.
    let nan = |_t: f64, j: &mut JointTarget| j.q[1] = f64::NAN;
    let r = sim.run_motion_driven(0.0, [0.0, 1.0, 0.0], [0.0; 3], 0.5, nan, &mut out);
    assert!(matches!(r, Err(DynamicsError::Diverged { .. })), "{r:?}");
    let bad = SimParams {
        output_interval: 0.0,
        ..SimParams::default()
    };
    assert!(Simulator::new(&Biped::huang1999(), Ground::huang1999(), bad).is_err());
    // An output of more than 1e7 samples is refused, not reserved.
    let r = sim.run_motion_driven(0.0, [0.0, 1.0, 0.0], [0.0; 3], 1e6, hold, &mut out);
    assert!(
        matches!(r, Err(DynamicsError::InvalidField { .. })),
        "{r:?}"
    );
    // Standing too deep for the guard: no static height.
    let params = SimParams {
        max_penetration: 1e-5,
        ..SimParams::default()
    };
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params).unwrap();
    let e = sim.static_base_height(&[0.0; 9]).unwrap_err();
    assert!(matches!(e, DynamicsError::NoStaticHeight { .. }), "{e}");
}

//! Flight (no contact, no torque): the torque-driven simulation conserves energy, changes the
//! linear momentum only by gravity and keeps the angular momentum about the centre of mass;
//! RK4's error falls by ~16 when the step halves.

use walkspec_dynamics::{
    Ground, IntegratorKind, Model, SimOutput, SimParams, Simulator, kinetic_energy, momentum,
    potential_energy,
};
use walkspec_model::Biped;

/// A tumbling, flailing robot 5 m above the ground (it falls 1.2 m in the 0.5 s run).
fn initial() -> ([f64; 9], [f64; 9]) {
    let q = [0.0, 5.0, 0.1, 0.3, 0.4, -0.2, -0.3, 0.8, 0.1];
    let v = [0.5, 1.0, 1.5, -2.0, 3.0, 1.0, 2.5, -1.5, -2.0];
    (q, v)
}

const T_END: f64 = 0.5;

fn run(kind: IntegratorKind, dt: f64) -> SimOutput {
    let params = SimParams {
        integrator: kind,
        dt,
        output_interval: 0.05,
        rtol: 1e-12,
        atol: 1e-12,
        dt_min: 1e-12,
        ..SimParams::default()
    };
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params).unwrap();
    let (q, v) = initial();
    let mut out = SimOutput::default();
    sim.run_torque_driven(
        0.0,
        q,
        v,
        T_END,
        |_t, _q: &[f64; 9], _v: &[f64; 9], tau: &mut [f64; 6]| *tau = [0.0; 6],
        &mut out,
    )
    .unwrap();
    // In flight all the way: no contact force ever.
    assert!(out.normal_force.iter().all(|f| *f == 0.0));
    assert!(out.cop_x.iter().all(Option::is_none));
    out
}

fn max_energy_drift(out: &SimOutput) -> f64 {
    let model = Model::new(&Biped::huang1999());
    let energy = |k: usize| {
        kinetic_energy(&model, &out.q[k], &out.v[k]) + potential_energy(&model, &out.q[k])
    };
    let e0 = energy(0);
    (0..out.len())
        .map(|k| (energy(k) - e0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rk4_energy_drift_is_fourth_order() {
    let e1 = max_energy_drift(&run(IntegratorKind::Rk4, 2e-3));
    let e2 = max_energy_drift(&run(IntegratorKind::Rk4, 1e-3));
    let ratio = e1 / e2;
    println!("RK4 energy drift: dt 2e-3 {e1:.3e} J, dt 1e-3 {e2:.3e} J, ratio {ratio:.2}");
    // Energy of the flailing robot ~ 3.2 kJ; at dt = 1e-3 the drift is ~3e-10 J
    // (1e-13 relative); the bound leaves a factor 4.
    // Order 4: the drift falls by 2^4 = 16 when the step halves (10 % for higher terms).
    assert!(
        (14.4..17.6).contains(&ratio),
        "ratio {ratio}, drifts {e1:e} {e2:e}"
    );
    assert!(e2 < 1e-9, "drift {e2:e} J");
}

#[test]
fn rk4_state_error_is_fourth_order() {
    let reference = run(IntegratorKind::DormandPrince, 1e-3);
    let err = |out: &SimOutput| {
        let k = out.len() - 1;
        (0..9)
            .map(|i| {
                (out.q[k][i] - reference.q[k][i])
                    .abs()
                    .max((out.v[k][i] - reference.v[k][i]).abs() * 0.1)
            })
            .fold(0.0, f64::max)
    };
    let e1 = err(&run(IntegratorKind::Rk4, 1e-2));
    let e2 = err(&run(IntegratorKind::Rk4, 5e-3));
    let ratio = e1 / e2;
    println!("RK4 state error at 0.5 s: dt 1e-2 {e1:.3e}, dt 5e-3 {e2:.3e}, ratio {ratio:.2}");
    // Halving the step divides RK4's global error by 16 (10 % for higher-order terms); the
    // reference (Dormand-Prince at rtol 1e-12) is far more accurate than e2 (~1e-7).
    assert!(
        (14.4..17.6).contains(&ratio),
        "ratio {ratio}, errors {e1:e} {e2:e}"
    );
}

#[test]
fn momentum_in_flight() {
    let out = run(IntegratorKind::Rk4, 1e-3);
    let biped = Biped::huang1999();
    let model = Model::new(&biped);
    let m = biped.total_mass();
    let (p0, l0) = momentum(&model, &out.q[0], &out.v[0]);
    // Linear momentum ~ 60 kg m/s, angular ~ 10 kg m^2/s: RK4 at 1e-3 keeps both to ~1e-9;
    // 1e-8 leaves room for rounding over 500 steps.
    const TOL: f64 = 1e-8;
    for k in 0..out.len() {
        let (p, l) = momentum(&model, &out.q[k], &out.v[k]);
        let t = out.t[k];
        assert!(
            (p[0] - p0[0]).abs() < TOL,
            "t {t}: px {} vs {}",
            p[0],
            p0[0]
        );
        assert!(
            (p[1] - (p0[1] - m * biped.gravity * t)).abs() < TOL,
            "t {t}: pz"
        );
        assert!((l - l0).abs() < TOL, "t {t}: L {l} vs {l0}");
    }
    assert!(l0.abs() > 1.0, "the test needs a spinning robot, L = {l0}");
}

//! Standing in the zero pose on the default (Hertz) ground settles: motion-driven with the
//! joints held at zero and torque-driven under PD control. After settling the total normal
//! force equals the weight, the centre of pressure is under the centre of mass and every
//! sole point sinks about a millimetre.

use walkspec_dynamics::{
    Data, Ground, JointTarget, Model, PdFeedForward, SimOutput, SimParams, Simulator,
    center_of_mass,
};
use walkspec_model::Biped;

/// Relative tolerance on "normal force = weight" after settling (the brief's 1e-6).
const TOL_WEIGHT: f64 = 1e-6;
/// [m] Centre of pressure under the centre of mass: at rest friction vanishes (tanh(0) = 0)
/// and the moment balance is exact; the residual motion at the end leaves ~1e-7 m.
const TOL_COP: f64 = 1e-6;
/// [m] Documented static penetration: about 1 mm, each point carrying its share of
/// 147 N +/- the load shift from heel to toe (measured: heel 1.10 mm, toe 0.92 mm).
const DEPTH_RANGE: (f64, f64) = (0.85e-3, 1.15e-3);

fn params() -> SimParams {
    SimParams {
        output_interval: 0.01,
        ..SimParams::default()
    }
}

fn check_settled(out: &SimOutput, what: &str) {
    let biped = Biped::huang1999();
    let model = Model::new(&biped);
    let mut data = Data::new(&model);
    let weight = biped.total_mass() * biped.gravity;
    let k = out.len() - 1;
    let rel = out.normal_force[k] / weight - 1.0;
    let com = center_of_mass(&model, &mut data, &out.q[k]);
    let cop = out.cop_x[k].expect("standing: in contact");
    println!(
        "{what}: normal force / weight - 1 = {rel:.2e}, cop - com = {:.2e} m, depths {:?} mm, q_base {:?}",
        cop - com[0],
        out.penetration[k].map(|d| d * 1e3),
        &out.q[k][..3]
    );
    assert!(rel.abs() < TOL_WEIGHT, "{what}: {rel:e}");
    assert!(
        (cop - com[0]).abs() < TOL_COP,
        "{what}: cop {cop} com {}",
        com[0]
    );
    for d in out.penetration[k] {
        assert!(
            (DEPTH_RANGE.0..DEPTH_RANGE.1).contains(&d),
            "{what}: depth {d}"
        );
    }
    // Vertical contact forces sum to the weight too (level ground).
    let fz: f64 = out.contact_force[k].iter().map(|f| f[1]).sum();
    assert!((fz / weight - 1.0).abs() < TOL_WEIGHT);
}

#[test]
fn static_height_carries_the_weight() {
    let biped = Biped::huang1999();
    let mut sim = Simulator::new(&biped, Ground::huang1999(), params()).unwrap();
    let z = sim.static_base_height(&[0.0; 9]).unwrap();
    // 0.90 m hip height minus about a millimetre of penetration.
    assert!((0.8987..0.8993).contains(&z), "z {z}");
    let mut out = SimOutput::default();
    let hold = |_t: f64, j: &mut JointTarget| *j = JointTarget::default();
    sim.run_motion_driven(0.0, [0.0, z, 0.0], [0.0; 3], 0.0, hold, &mut out)
        .unwrap();
    let weight = biped.total_mass() * biped.gravity;
    // Bisection to 1e-15 m of height: the force matches to rounding.
    assert!((out.normal_force[0] / weight - 1.0).abs() < 1e-12);
}

#[test]
fn motion_driven_standing_settles() {
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params()).unwrap();
    let z = sim.static_base_height(&[0.0; 9]).unwrap();
    let mut out = SimOutput::default();
    let hold = |_t: f64, j: &mut JointTarget| *j = JointTarget::default();
    sim.run_motion_driven(0.0, [0.0, z, 0.0], [0.0; 3], 2.0, hold, &mut out)
        .unwrap();
    assert_eq!(out.len(), 201);
    check_settled(&out, "motion-driven");
    // The drives hold the joints against gravity: finite, bounded torques.
    let k = out.len() - 1;
    assert!(out.tau[k].iter().all(|t| t.abs() < 50.0));
}

#[test]
fn torque_driven_pd_standing_settles() {
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params()).unwrap();
    let mut q0 = [0.0; 9];
    q0[1] = sim.static_base_height(&q0).unwrap();
    // kd = 400 N m s/rad damps the slowest mode, the whole robot swaying on the ankle
    // springs (~6 rad/s), at about critical: it has settled to ~1e-8 m of CoP by 3 s.
    let pd = PdFeedForward::new(
        [2000.0; 6],
        [400.0; 6],
        [300.0; 6],
        |_t: f64, r: &mut JointTarget, _ff: &mut [f64; 6]| *r = JointTarget::default(),
    );
    let mut out = SimOutput::default();
    sim.run_torque_driven(0.0, q0, [0.0; 9], 3.0, pd, &mut out)
        .unwrap();
    check_settled(&out, "torque-driven PD");
    let k = out.len() - 1;
    // Joint deflection under gravity is tau / kp: small.
    assert!(out.q[k][3..].iter().all(|q| q.abs() < 0.01));
}

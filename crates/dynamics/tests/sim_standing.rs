//! Standing in the zero pose on the default (Hertz) ground settles: motion-driven with the
//! joints held at zero and torque-driven under PD control. After settling the total normal
//! force equals the weight, the centre of pressure is under the centre of mass, every sole
//! point sinks about a millimetre, the joint torques are the static gravity torques of the
//! settled pose (computed here from the masses and centres of mass alone), and under PD
//! control each joint deflects by exactly `tau / kp`.

// The joint loops compare several index-parallel arrays (torques, statics, angles, speeds).
#![allow(clippy::needless_range_loop)]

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

/// Independent statics of a settled pose `q` (nothing from walkspec-dynamics): the joint
/// torques [N m] `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]` that hold the robot at
/// rest on level ground, both legs in the same pose.
///
/// The world positions of the joints and of the body centres of mass follow from the
/// `Biped`'s lengths and centre-of-mass offsets (absolute pitch `theta`, a body-frame point
/// `(l_x, l_z)` at `o + (c l_x + s l_z, -s l_x + c l_z)`). With both legs alike each foot
/// carries half the weight `W / 2` straight up at the whole robot's centre of mass `x_com`
/// (the moment balance of the whole robot; friction vanishes at rest), so the moment
/// balance about joint `J` of the part below it gives, in rnea's sign convention,
/// `tau_J = (W / 2) (x_com - x_J) - g sum_{b below J} m_b (x_b - x_J)`.
fn static_torques(b: &Biped, q: &[f64; 9]) -> [f64; 6] {
    let g = b.gravity;
    let at = |o: [f64; 2], theta: f64, l: [f64; 2]| {
        let (s, c) = theta.sin_cos();
        [o[0] + c * l[0] + s * l[1], o[1] - s * l[0] + c * l[1]]
    };
    let hip = [q[0], q[1]];
    // Per leg: joint positions x (hip, knee, ankle) and body (mass, COM x) of thigh, shin, foot.
    let leg = |hip_q: f64, knee_q: f64, ankle_q: f64| {
        let (t1, t2) = (q[2] + hip_q, q[2] + hip_q + knee_q);
        let t3 = t2 + ankle_q;
        let knee = at(hip, t1, [0.0, -b.thigh.length]);
        let ankle = at(knee, t2, [0.0, -b.shin.length]);
        let joints = [hip[0], knee[0], ankle[0]];
        let bodies = [
            (b.thigh.mass, at(hip, t1, b.thigh.com)[0]),
            (b.shin.mass, at(knee, t2, b.shin.com)[0]),
            (b.foot.mass, at(ankle, t3, b.foot.com)[0]),
        ];
        (joints, bodies)
    };
    let legs = [leg(q[3], q[4], q[5]), leg(q[6], q[7], q[8])];
    let trunk = (b.trunk.mass, at(hip, q[2], b.trunk.com)[0]);
    let all = std::iter::once(trunk).chain(legs.iter().flat_map(|(_, bodies)| *bodies));
    let (m, mx) = all.fold((0.0, 0.0), |(m, mx), (mb, xb)| (m + mb, mx + mb * xb));
    let x_com = mx / m;
    let half_weight = 0.5 * m * g;
    let mut tau = [0.0; 6];
    for (side, (joints, bodies)) in legs.iter().enumerate() {
        for (j, &xj) in joints.iter().enumerate() {
            let gravity: f64 = bodies[j..].iter().map(|(mb, xb)| mb * (xb - xj)).sum();
            tau[3 * side + j] = half_weight * (x_com - xj) - g * gravity;
        }
    }
    tau
}

/// [N m] Joint torques against the independent statics (0.04 to 0.23 N m): what is left is
/// the residual sway at 3 s (the ground's moment about the centre of mass,
/// `W/2 |cop - com|` ~ 300 N x 1.5e-8 m, and the inertial torques of the decaying sway);
/// measured 1e-8 to 3e-8 N m motion-driven, 1.0e-6 to 4.0e-6 N m under PD (whose ground
/// creeps without stiction), so 1e-5 N m (2.5e-4 relative at the hips, 4e-5 at the
/// ankles).
const TOL_TORQUE: f64 = 1e-5;

fn params() -> SimParams {
    SimParams {
        output_interval: 0.01,
        // Tight enough that the settled state is physics, not integration noise: at the
        // default 1e-5 the residual accelerations stall near 1e-4 rad/s^2 (~1e-4 N m of
        // torque); here the sway decays by ~100 per second to ~1e-6 N m at 3 s.
        rtol: 1e-9,
        atol: 1e-11,
        ..SimParams::default()
    }
}

/// Every joint torque equals the statics to [`TOL_TORQUE`].
fn assert_static_torques(tau: &[f64; 6], statics: &[f64; 6]) {
    for j in 0..6 {
        assert!(
            (tau[j] - statics[j]).abs() < TOL_TORQUE,
            "joint {j}: tau {} vs statics {}",
            tau[j],
            statics[j]
        );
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
    sim.run_motion_driven(0.0, [0.0, z, 0.0], [0.0; 3], 3.0, hold, &mut out)
        .unwrap();
    assert_eq!(out.len(), 301);
    check_settled(&out, "motion-driven");
    // The drives hold the joints against gravity: the static torques of the settled pose
    // (the trunk's centre of mass leans by the settled base pitch, the feet's are 15 mm
    // ahead of the ankles).
    let k = out.len() - 1;
    let tau_ref = static_torques(&Biped::huang1999(), &out.q[k]);
    println!("motion-driven: tau {:?}, statics {tau_ref:?}", out.tau[k]);
    assert_static_torques(&out.tau[k], &tau_ref);
    // The statics are not trivially zero: the tilt of the settled pose loads the hips.
    assert!(tau_ref[0].abs() > 1e-3, "{tau_ref:?}");
    // Both legs alike to rounding.
    for j in 0..3 {
        assert!((out.tau[k][j] - out.tau[k][j + 3]).abs() < 1e-12);
    }
}

#[test]
fn zero_pose_statics_vanish() {
    // Upright and untilted, trunk, thighs and shins have their centres of mass on the
    // vertical through the hip, and each foot's 15 mm offset is exactly balanced by its
    // half of the ground reaction at the whole centre of mass: every static torque is zero.
    let b = Biped::huang1999();
    let tau = static_torques(&b, &[0.0, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(tau.iter().all(|t| t.abs() < 1e-15), "{tau:?}");
}

/// [N m/rad] Proportional gain of the standing PD controller.
const KP: f64 = 2000.0;
/// [N m s/rad] Derivative gain of the standing PD controller.
const KD: f64 = 400.0;

#[test]
fn torque_driven_pd_standing_settles() {
    let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params()).unwrap();
    let mut q0 = [0.0; 9];
    q0[1] = sim.static_base_height(&q0).unwrap();
    // kd = 400 N m s/rad damps the slowest mode, the whole robot swaying on the ankle
    // springs (~6 rad/s), at about critical: it has settled to ~1e-8 m of CoP by 3 s.
    let pd = PdFeedForward::new(
        [KP; 6],
        [KD; 6],
        [300.0; 6],
        |_t: f64, r: &mut JointTarget, _ff: &mut [f64; 6]| *r = JointTarget::default(),
    );
    let mut out = SimOutput::default();
    sim.run_torque_driven(0.0, q0, [0.0; 9], 3.0, pd, &mut out)
        .unwrap();
    check_settled(&out, "torque-driven PD");
    let k = out.len() - 1;
    // The controller supplies the static torques of the settled (deflected) pose, and with
    // a zero reference and no feed-forward each joint deflects by exactly -tau / kp.
    let tau_ref = static_torques(&Biped::huang1999(), &out.q[k]);
    println!(
        "torque-driven PD: tau {:?}, statics {tau_ref:?}, q_j {:?}",
        out.tau[k],
        &out.q[k][3..]
    );
    assert_static_torques(&out.tau[k], &tau_ref);
    for j in 0..6 {
        // [rad] Deflections of 2.6e-5 to 1.1e-4 rad, pinned to 5e-9 rad.
        let deflection = -tau_ref[j] / KP;
        assert!(
            (out.q[k][3 + j] - deflection).abs() < TOL_TORQUE / KP,
            "joint {j}: q {} vs -tau/kp {deflection}",
            out.q[k][3 + j]
        );
        // The PD law itself, to rounding: tau = kp (0 - q) + kd (0 - v).
        let law = -KP * out.q[k][3 + j] - KD * out.v[k][3 + j];
        assert!((out.tau[k][j] - law).abs() < 1e-14, "joint {j}");
    }
    assert!(tau_ref[0].abs() > 1e-3, "{tau_ref:?}");
}

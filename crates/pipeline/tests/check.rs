//! The torque-driven actuator check: generous limits walk the planned steps with a small
//! tracking error; absurdly low limits (5 N m) make the robot fall.

use walkspec_actuator::Drive;
use walkspec_pipeline::{
    CheckParams, FeedForward, Inputs, PipelineError, Workspace, check_actuators,
    check_actuators_with,
};

fn two_step_inputs() -> Inputs {
    let mut inputs = Inputs::huang1999();
    inputs.walk.steps = 4;
    inputs
}

#[test]
fn generous_limits_walk_the_planned_distance() {
    let inputs = two_step_inputs();
    let mut ws = Workspace::new(&inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let limits = [Drive::ideal(1000.0); 6];
    let c = check_actuators(&mut ws, &inputs, &pattern, &limits).unwrap();
    println!(
        "generous: fell {}, distance {:.4} m of {:.4} m planned, tracking error max {:.2e} rad, RMS {:.2e} rad, saturated {:?}",
        c.fell,
        c.distance,
        c.planned_distance,
        c.max_tracking_error,
        c.rms_tracking_error,
        c.saturated_fraction
    );
    assert!(!c.fell, "{:?}", c.fall_reason);
    // The feed-forward is the motion-driven simulation's drive torques along the
    // ground-compensated reference, so the torque-driven robot walks the plan: the distance
    // to a couple of millimetres (the motion-driven base deviation is 1.5 mm), the joints to
    // about a milliradian (measured 0.8 mrad max, 0.07 mrad RMS; the PD only corrects the
    // integrator's differences between the two runs).
    assert!(
        (c.distance - c.planned_distance).abs() < 0.003,
        "{}",
        c.distance - c.planned_distance
    );
    assert!(c.rms_tracking_error < 5e-4, "{}", c.rms_tracking_error);
    assert!(c.max_tracking_error < 5e-3, "{}", c.max_tracking_error);
    assert!(c.saturated_fraction.iter().all(|&s| s == 0.0));
}

#[test]
fn five_newton_metres_make_it_fall() {
    let inputs = two_step_inputs();
    let mut ws = Workspace::new(&inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let limits = [Drive::ideal(5.0); 6];
    let c = check_actuators(&mut ws, &inputs, &pattern, &limits).unwrap();
    println!(
        "5 N m: fell {} at {:?} ({:?}), distance {:.4} m of {:.4} m, max tracking error {:.3} rad, saturated {:?}",
        c.fell,
        c.fall_time,
        c.fall_reason,
        c.distance,
        c.planned_distance,
        c.max_tracking_error,
        c.saturated_fraction
    );
    assert!(c.fell);
    assert!(c.fall_time.unwrap() < pattern.duration());
    assert!(c.saturated_fraction.iter().any(|&s| s > 0.5));
}

#[test]
fn motor_limits_and_bad_limits() {
    let motors =
        walkspec_actuator::load_motors_ron(include_str!("../../../fixtures/motors/catalogue.ron"))
            .unwrap();
    let m = &motors[0];
    // The check's limits are walkspec-actuator's motor model through the gear.
    let d = Drive::new(m, 100.0).unwrap();
    let at_rest = m.peak_torque * 100.0 * m.gear_efficiency;
    assert_eq!(d.joint_torque_range(0.0, 0.0), (-at_rest, at_rest));
    assert!(Drive::new(m, -1.0).is_err());
    let inputs = two_step_inputs();
    let mut ws = Workspace::new(&inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut limits = [Drive::ideal(100.0); 6];
    limits[4].peak_torque = f64::NAN;
    let params = CheckParams {
        feed_forward: FeedForward::None,
        ..CheckParams::default()
    };
    let e = check_actuators_with(&mut ws, &inputs, &pattern, &limits, &params).unwrap_err();
    assert!(
        matches!(e, PipelineError::InvalidField { ref field, .. } if field == "limits[4].peak_torque"),
        "{e}"
    );
}

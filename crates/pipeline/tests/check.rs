//! The torque-driven actuator check: generous limits walk the planned steps with a small
//! tracking error; absurdly low limits (5 N m) make the robot fall.

use walkspec_pipeline::{
    ActuatorLimit, CheckParams, FeedForward, Inputs, PipelineError, Workspace, check_actuators,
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
    let limits = [ActuatorLimit::constant(1000.0); 6];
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
    // A few cm: the free base drifts by what the pattern's ZMP inconsistency and the
    // compliant contact give (the motion-driven base deviation is of the same size).
    assert!((c.distance - c.planned_distance).abs() < 0.05);
    // Stiff PD (1000 N m/rad) around an inverse-dynamics feed-forward: a centiradian RMS;
    // heel strikes (a few hundred N m for a few ms) kick the joints by up to ~0.1 rad.
    assert!(c.rms_tracking_error < 0.02, "{}", c.rms_tracking_error);
    assert!(c.max_tracking_error < 0.1, "{}", c.max_tracking_error);
    assert!(c.saturated_fraction.iter().all(|&s| s == 0.0));
}

#[test]
fn five_newton_metres_make_it_fall() {
    let inputs = two_step_inputs();
    let mut ws = Workspace::new(&inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let limits = [ActuatorLimit::constant(5.0); 6];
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
    let l = ActuatorLimit::from_motor(m, 100.0).unwrap();
    assert_eq!(l.peak_torque, m.peak_torque * 100.0 * m.gear_efficiency);
    assert_eq!(l.no_load_speed, m.no_load_speed / 100.0);
    assert_eq!(l.at_speed(0.0), l.peak_torque);
    assert_eq!(l.at_speed(l.no_load_speed), 0.0);
    assert!(
        (l.at_speed(-0.5 * l.no_load_speed) - 0.5 * l.peak_torque).abs() < 1e-12 * l.peak_torque
    );
    assert!(ActuatorLimit::from_motor(m, -1.0).is_err());
    let inputs = two_step_inputs();
    let mut ws = Workspace::new(&inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut limits = [ActuatorLimit::constant(100.0); 6];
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

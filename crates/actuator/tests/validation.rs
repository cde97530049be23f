//! Validation errors for bad series, windows and motor files (each message names the field
//! and its value), the motor catalogue fixture, the RON round trip of `Motor`, and the
//! error type's thread-safety.

use walkspec_actuator::{
    ActuatorError, JointColumns, JointSeries, Motor, check_ratio, gear_range, joint_spec,
    load_motors_ron,
};

const CATALOGUE: &str = include_str!("../../../fixtures/motors/catalogue.ron");

fn message(e: &ActuatorError) -> String {
    let m = e.to_string();
    assert!(!m.ends_with('.'), "no final period: {m}");
    m
}

fn check_series(t: &[f64], speed: &[f64], torque: &[f64], expected: &[&str]) {
    let zero = vec![0.0; t.len()];
    let err = JointSeries::new(t, &zero, speed, &zero, torque).unwrap_err();
    let m = message(&err);
    for part in expected {
        assert!(m.contains(part), "`{m}` should contain `{part}`");
    }
}

#[test]
fn bad_series() {
    check_series(&[0.0], &[0.0], &[0.0], &["`t`", "1 samples", ">= 2"]);
    check_series(
        &[0.0, 1.0],
        &[0.0],
        &[0.0, 0.0],
        &["`speed`", "1 samples", "must have 2"],
    );
    check_series(
        &[0.0, 1.0, 2.0],
        &[0.0; 3],
        &[0.0, 0.0, f64::NAN],
        &["`torque`[2]", "NaN", "finite"],
    );
    check_series(
        &[0.0, f64::INFINITY],
        &[0.0; 2],
        &[0.0; 2],
        &["`t`[1]", "inf"],
    );
    check_series(
        &[0.0, 1.0, 1.0],
        &[0.0; 3],
        &[0.0; 3],
        &["`t`[2] = 1 s", "t[1] = 1 s", "strictly increasing"],
    );
    let err = JointSeries::new(
        &[0.0, 1.0],
        &[0.0; 2],
        &[0.0; 2],
        &[0.0, f64::NEG_INFINITY],
        &[0.0; 2],
    );
    assert!(
        matches!(err, Err(ActuatorError::NonFinite { ref field, index: 1, .. }) if field == "accel")
    );
}

#[test]
fn bad_rows() {
    let t = [0.0, 1.0];
    let ok = [[0.0; 6]; 2];
    let mut bad = ok;
    bad[1][4] = f64::NAN;
    let labels = ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"];
    let err = JointColumns::from_rows(labels, &t, &ok, &ok, &ok, &bad).unwrap_err();
    assert!(message(&err).contains("`torque[knee_l]`[1] = NaN"), "{err}");
    let err = JointColumns::from_rows(labels, &t, &ok, &ok[..1], &ok, &ok).unwrap_err();
    assert!(
        message(&err).contains("`speed rows` has 1 samples"),
        "{err}"
    );
}

#[test]
fn bad_windows_and_step_period() {
    let t = [0.0, 0.5, 1.0];
    let z = [0.0; 3];
    let s = JointSeries::new(&t, &z, &z, &z, &z).unwrap();
    let m = message(&joint_spec(&s, (1.0, 0.5), 1.0).unwrap_err());
    assert!(
        m.contains("window [1, 0.5] s") && m.contains("start < end"),
        "{m}"
    );
    let m = message(&joint_spec(&s, (0.0, f64::NAN), 1.0).unwrap_err());
    assert!(m.contains("NaN"), "{m}");
    let m = message(&joint_spec(&s, (0.6, 0.9), 1.0).unwrap_err());
    assert!(m.contains("holds 0 samples") && m.contains(">= 2"), "{m}");
    let m = message(&joint_spec(&s, (0.4, 0.9), 1.0).unwrap_err());
    assert!(m.contains("holds 1 samples"), "{m}");
    let m = message(&joint_spec(&s, (0.0, 1.0), 0.0).unwrap_err());
    assert!(
        m.contains("`step_period` = 0") && m.contains("> 0 s"),
        "{m}"
    );
    let motor = &load_motors_ron(CATALOGUE).unwrap()[0];
    let m = message(&gear_range(motor, &s, (2.0, 3.0)).unwrap_err());
    assert!(m.contains("holds 0 samples"), "{m}");
    let m = message(&check_ratio(motor, &s, (0.0, 1.0), 0.0).unwrap_err());
    assert!(m.contains("`ratio` = 0") && m.contains("> 0"), "{m}");
    // A motor built in code is validated too.
    let bad = Motor {
        gear_efficiency: f64::NAN,
        ..motor.clone()
    };
    let m = message(&gear_range(&bad, &s, (0.0, 1.0)).unwrap_err());
    assert!(m.contains("`gear_efficiency` = NaN"), "{m}");
}

#[test]
fn catalogue_fixture_loads() {
    let motors = load_motors_ron(CATALOGUE).unwrap();
    assert_eq!(motors.len(), 5);
    for m in &motors {
        m.validate().unwrap();
        // Every entry states a rated point inside its own torque-speed line.
        assert!(m.rated_torque <= m.peak_torque * (1.0 - m.rated_speed / m.no_load_speed));
        assert!(m.gear_ratios.is_some());
        // Every entry has the electrical data and a mass (the energy and `walkspec fit`).
        let (k_t, r) = walkspec_actuator::electrical_constants(m).unwrap();
        assert!(m.mass.is_some(), "{}", m.name);
        // k_t = U_N / no_load_speed for a 24-48 V winding (the fixture's derivation).
        let u = k_t * m.no_load_speed;
        assert!((23.0..=49.0).contains(&u), "{}: U_N = {u} V", m.name);
        // The stall current U_N / R gives at least the catalogue's peak torque.
        assert!(k_t * u / r >= 0.95 * m.peak_torque, "{}", m.name);
    }
}

#[test]
fn motor_round_trips_through_ron() {
    for m in load_motors_ron(CATALOGUE).unwrap() {
        assert_eq!(Motor::from_ron_str(&m.to_ron_string()).unwrap(), m);
        assert_eq!(
            ron::from_str::<Motor>(&ron::to_string(&m).unwrap()).unwrap(),
            m
        );
    }
    let none = Motor {
        gear_ratios: None,
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..load_motors_ron(CATALOGUE).unwrap()[0].clone()
    };
    assert_eq!(Motor::from_ron_str(&none.to_ron_string()).unwrap(), none);
}

const GOOD: &str = r#"(name: "m", rated_torque: 0.2, peak_torque: 2.0, no_load_speed: 800.0,
    rated_speed: 700.0, rotor_inertia: 1e-5, gear_efficiency: 0.8,
    gear_ratios: Some((min: 50.0, max: 160.0)))"#;

fn check_motor(from: &str, to: &str, expected: &[&str]) {
    let text = GOOD.replace(from, to);
    assert_ne!(text, GOOD, "replacement `{from}` not found");
    let m = message(&Motor::from_ron_str(&text).unwrap_err());
    for part in expected {
        assert!(m.contains(part), "`{m}` should contain `{part}`");
    }
}

#[test]
fn bad_motor_fields() {
    Motor::from_ron_str(GOOD).unwrap();
    check_motor(
        "rated_torque: 0.2",
        "rated_torque: -0.2",
        &["`m`", "`rated_torque` = -0.2", "> 0 N m"],
    );
    check_motor(
        "peak_torque: 2.0",
        "peak_torque: 0.1",
        &["`peak_torque` = 0.1", ">= rated_torque = 0.2"],
    );
    check_motor(
        "no_load_speed: 800.0",
        "no_load_speed: 0.0",
        &["`no_load_speed` = 0", "> 0 rad/s"],
    );
    check_motor(
        "rated_speed: 700.0",
        "rated_speed: 900.0",
        &["`rated_speed` = 900", "(0, no_load_speed = 800]"],
    );
    check_motor(
        "rotor_inertia: 1e-5",
        "rotor_inertia: -1e-5",
        &["`rotor_inertia` = -0.00001", ">= 0 kg m^2"],
    );
    check_motor(
        "gear_efficiency: 0.8",
        "gear_efficiency: 1.2",
        &["`gear_efficiency` = 1.2", "(0, 1]"],
    );
    check_motor(
        "gear_efficiency: 0.8",
        "gear_efficiency: 0.0",
        &["`gear_efficiency` = 0"],
    );
    check_motor("min: 50.0", "min: -5.0", &["`gear_ratios.min` = -5"]);
    check_motor(
        "gear_efficiency: 0.8,",
        "gear_efficiency: 0.8, gear_peak_torque: Some(0.0),",
        &["`gear_peak_torque` = 0", "> 0 N m"],
    );
    check_motor(
        "max: 160.0",
        "max: 40.0",
        &["`gear_ratios.max` = 40", ">= gear_ratios.min = 50"],
    );
    check_motor("name: \"m\"", "name: \" \"", &["`name`", "non-empty"]);
    // Parse errors: unknown field, missing field, wrong type, with their position.
    check_motor("rated_speed", "rated_sped", &["line 2", "rated_sped"]);
    check_motor("rated_speed: 700.0,", "", &["rated_speed"]);
    check_motor("peak_torque: 2.0", "peak_torque: \"2\"", &["line 1"]);
}

#[test]
fn bad_catalogues() {
    let dup = format!("[{GOOD}, {GOOD}]");
    let m = message(&load_motors_ron(&dup).unwrap_err());
    assert!(
        m.contains("`m`") && m.contains("motors[0]") && m.contains("motors[1]"),
        "{m}"
    );
    let bad = format!("[{GOOD}, {}]", GOOD.replace("0.8,", "1.5,"));
    let m = message(&load_motors_ron(&bad).unwrap_err());
    assert!(m.contains("`gear_efficiency` = 1.5"), "{m}");
    assert_eq!(load_motors_ron("[]").unwrap(), vec![]);
    assert!(matches!(
        load_motors_ron("[("),
        Err(ActuatorError::Parse { .. })
    ));
}

#[test]
fn error_is_send_sync_static() {
    fn assert_bounds<T: Send + Sync + 'static + std::error::Error>() {}
    assert_bounds::<ActuatorError>();
}

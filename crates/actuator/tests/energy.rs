//! Electrical energy on hand-worked cases (constant torque and speed driving and
//! back-driven, regeneration off, partial and full, the rotor's inertia), the fit of one
//! motor to a group of joints, and the errors.

use walkspec_actuator::{
    ActuatorError, GearRange, JointSeries, Motor, NoFit, Regeneration, electrical_energy,
    fit_motor, gear_range, load_motors_ron,
};

/// Sums of a few hundred f64 terms of similar size: ~1e-14 relative; 1e-12 leaves margin.
const TOL: f64 = 1e-12;

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= TOL * b.abs().max(1.0),
        "{what}: {a} vs {b} (diff {:e})",
        a - b
    );
}

fn motor(inertia: f64, eta: f64) -> Motor {
    Motor {
        name: "m".into(),
        rated_torque: 0.5,
        peak_torque: 3.0,
        no_load_speed: 800.0,
        rated_speed: 700.0,
        rotor_inertia: inertia,
        gear_efficiency: eta,
        gear_ratios: None,
        gear_peak_torque: None,
        torque_constant: Some(0.06),
        winding_resistance: Some(1.2),
        mass: Some(0.5),
    }
}

struct Case {
    t: Vec<f64>,
    angle: Vec<f64>,
    speed: Vec<f64>,
    accel: Vec<f64>,
    torque: Vec<f64>,
}

impl Case {
    fn constant(torque: f64, speed: f64, duration: f64, n: usize) -> Case {
        let t: Vec<f64> = (0..=n).map(|k| duration * k as f64 / n as f64).collect();
        Case {
            angle: t.iter().map(|&t| speed * t).collect(),
            speed: vec![speed; t.len()],
            accel: vec![0.0; t.len()],
            torque: vec![torque; t.len()],
            t,
        }
    }
    fn series(&self) -> JointSeries<'_> {
        JointSeries::new(&self.t, &self.angle, &self.speed, &self.accel, &self.torque).unwrap()
    }
}

/// Constant torque and speed, motor driving: energy = (tau w / eta + (tau / (eta n k_t))^2 R) t.
#[test]
fn constant_driving_by_hand() {
    let (tau, w, t_end, n) = (12.0, 1.5, 2.0, 90.0);
    let c = Case::constant(tau, w, t_end, 200);
    for eta in [1.0, 0.7] {
        let m = motor(1e-5, eta);
        let e = electrical_energy(&m, n, &c.series(), (0.0, t_end), Regeneration::Off).unwrap();
        let tau_m = tau / (eta * n);
        let i = tau_m / 0.06;
        close(e.mechanical, tau / eta * w * t_end, "mechanical");
        close(e.copper, i * i * 1.2 * t_end, "copper");
        close(e.energy, (tau / eta * w + i * i * 1.2) * t_end, "energy");
        close(e.drawn, e.energy, "drawn");
        assert_eq!(e.returned, 0.0);
        close(e.rms_current, i, "rms current");
        close(e.duration, t_end, "duration");
        // Regeneration changes nothing when nothing is returned.
        let on = electrical_energy(
            &m,
            n,
            &c.series(),
            (0.0, t_end),
            Regeneration::On { efficiency: 1.0 },
        )
        .unwrap();
        assert_eq!(on, e);
    }
}

/// Back-driven (negative power): tau_m = tau eta / n; the returned power is lost without
/// regeneration, partly or fully recovered with it.
#[test]
fn back_driven_with_and_without_regeneration() {
    let (tau, w, t_end, n, eta) = (-12.0, 1.5, 2.0, 90.0, 0.7);
    let c = Case::constant(tau, w, t_end, 200);
    let m = motor(1e-5, eta);
    let tau_m = tau * eta / n;
    let i = tau_m / 0.06;
    let p = tau * eta * w + i * i * 1.2; // -12.6 W + 0.0588 W < 0
    assert!(p < 0.0);
    let series = c.series();
    let off = electrical_energy(&m, n, &series, (0.0, t_end), Regeneration::Off).unwrap();
    assert_eq!(off.energy, 0.0);
    assert_eq!(off.drawn, 0.0);
    close(off.returned, p * t_end, "returned");
    close(off.copper, i * i * 1.2 * t_end, "copper");
    for f in [0.0, 0.6, 1.0] {
        let on = electrical_energy(
            &m,
            n,
            &series,
            (0.0, t_end),
            Regeneration::On { efficiency: f },
        )
        .unwrap();
        close(on.energy, f * p * t_end, "recovered");
    }
    // At a small ratio the copper loss exceeds the returned mechanical power: P_e > 0.
    let n_small = 3.0;
    let i = tau * eta / n_small / 0.06;
    let p = tau * eta * w + i * i * 1.2;
    assert!(p > 0.0);
    let e = electrical_energy(&m, n_small, &series, (0.0, t_end), Regeneration::Off).unwrap();
    close(e.energy, p * t_end, "copper-dominated");
}

/// Clipping is per sample: half the window driving, half back-driven.
#[test]
fn regeneration_books_each_sample() {
    // Samples 0..=100 at 10 ms; torque +10 on the first 50 intervals, -10 after; speed 1.
    let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
    let torque: Vec<f64> = (0..=100)
        .map(|k| if k <= 50 { 10.0 } else { -10.0 })
        .collect();
    let ones = vec![1.0; t.len()];
    let zero = vec![0.0; t.len()];
    let s = JointSeries::new(&t, &zero, &ones, &zero, &torque).unwrap();
    let (m, n) = (motor(0.0, 1.0), 100.0);
    let i: f64 = 0.1 / 0.06;
    let p_plus = 10.0 + i * i * 1.2;
    let p_minus = -10.0 + i * i * 1.2;
    // Trapezoid: inner samples weigh 0.01, samples 0 and 100 weigh 0.005: the positive
    // samples 0..=50 weigh 0.505, the negative 51..=100 weigh 0.495.
    let off = electrical_energy(&m, n, &s, (0.0, 1.0), Regeneration::Off).unwrap();
    close(off.energy, 0.505 * p_plus, "off");
    let on =
        electrical_energy(&m, n, &s, (0.0, 1.0), Regeneration::On { efficiency: 0.5 }).unwrap();
    close(on.energy, 0.505 * p_plus + 0.5 * 0.495 * p_minus, "on");
}

/// The rotor's inertia: zero joint torque, constant acceleration a from rest: tau_m = J n a,
/// omega_m = n a t; mechanical work = J n^2 a^2 t^2 / 2 (the rotor's kinetic energy), up to
/// the trapezoid's error, which is zero for a linear integrand.
#[test]
fn rotor_inertia_costs_its_kinetic_energy() {
    let (a, t_end, n, j) = (4.0, 0.5, 50.0, 2e-5);
    let t: Vec<f64> = (0..=100).map(|k| t_end * k as f64 / 100.0).collect();
    let speed: Vec<f64> = t.iter().map(|&t| a * t).collect();
    let accel = vec![a; t.len()];
    let zero = vec![0.0; t.len()];
    let s = JointSeries::new(&t, &zero, &speed, &accel, &zero).unwrap();
    let e = electrical_energy(&motor(j, 0.8), n, &s, (0.0, t_end), Regeneration::Off).unwrap();
    close(e.mechanical, 0.5 * j * (n * a * t_end).powi(2), "kinetic");
    let i = j * n * a / 0.06;
    close(e.copper, i * i * 1.2 * t_end, "copper");
}

#[test]
fn errors_name_the_field() {
    let c = Case::constant(1.0, 1.0, 1.0, 10);
    let s = c.series();
    let mut m = motor(0.0, 1.0);
    m.torque_constant = None;
    let e = electrical_energy(&m, 10.0, &s, (0.0, 1.0), Regeneration::Off).unwrap_err();
    assert!(matches!(
        e,
        ActuatorError::MissingMotorField {
            field: "torque_constant",
            ..
        }
    ));
    let text = e.to_string();
    assert!(
        text.contains("`m`") && text.contains("`torque_constant`"),
        "{text}"
    );
    m = motor(0.0, 1.0);
    m.winding_resistance = None;
    let text = electrical_energy(&m, 10.0, &s, (0.0, 1.0), Regeneration::Off)
        .unwrap_err()
        .to_string();
    assert!(text.contains("`winding_resistance`"), "{text}");
    let text = electrical_energy(
        &motor(0.0, 1.0),
        10.0,
        &s,
        (0.0, 1.0),
        Regeneration::On { efficiency: 1.5 },
    )
    .unwrap_err()
    .to_string();
    assert!(
        text.contains("regeneration.efficiency") && text.contains("1.5"),
        "{text}"
    );
    let text = electrical_energy(&motor(0.0, 1.0), -1.0, &s, (0.0, 1.0), Regeneration::Off)
        .unwrap_err()
        .to_string();
    assert!(text.contains("`ratio` = -1"), "{text}");
    // The new fields are validated when present, optional when absent.
    for (field, text) in [
        ("torque_constant", "torque_constant: Some(-0.1),"),
        ("winding_resistance", "winding_resistance: Some(0.0),"),
        ("mass", "mass: Some(NaN),"),
    ] {
        let ron = format!(
            r#"[(name: "x", rated_torque: 0.2, peak_torque: 2.0, no_load_speed: 800.0,
            rated_speed: 700.0, rotor_inertia: 1e-5, gear_efficiency: 0.8, {text})]"#
        );
        let msg = load_motors_ron(&ron).unwrap_err().to_string();
        assert!(msg.contains(&format!("`{field}`")), "{msg}");
    }
    let old = r#"[(name: "x", rated_torque: 0.2, peak_torque: 2.0, no_load_speed: 800.0,
        rated_speed: 700.0, rotor_inertia: 1e-5, gear_efficiency: 0.8)]"#;
    let m = &load_motors_ron(old).unwrap()[0];
    assert_eq!(
        (m.torque_constant, m.winding_resistance, m.mass),
        (None, None, None)
    );
}

/// Two equal joints: the group's range is the joint's, the ratio its coolest (gear_range's
/// best), the energy twice one joint's.
#[test]
fn fit_of_a_pair_of_equal_joints() {
    // A hold plus a swing: torque 20 + 10 sin, speed 2 cos, accel -2 sin (rad/s^2).
    let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.005).collect();
    let torque: Vec<f64> = t.iter().map(|&t| 20.0 + 10.0 * (3.0 * t).sin()).collect();
    let speed: Vec<f64> = t.iter().map(|&t| 2.0 * (3.0 * t).cos()).collect();
    let accel: Vec<f64> = t.iter().map(|&t| -6.0 * (3.0 * t).sin()).collect();
    let angle = vec![0.0; t.len()];
    let s = JointSeries::new(&t, &angle, &speed, &accel, &torque).unwrap();
    let m = motor(1e-4, 0.8);
    let window = (0.0, 2.0);
    let GearRange::Feasible { min, max, best, .. } = gear_range(&m, &s, window).unwrap() else {
        panic!("the motor should fit");
    };
    let fit = fit_motor(&m, &[s, s], window, Regeneration::Off)
        .unwrap()
        .unwrap();
    assert_eq!((fit.min, fit.max), (min, max));
    close(fit.ratio, best, "coolest ratio");
    let one = electrical_energy(&m, fit.ratio, &s, window, Regeneration::Off).unwrap();
    close(fit.energy.clone().unwrap(), 2.0 * one.energy, "pair energy");
    assert_eq!(fit.per_joint, vec![one, one]);
    // Without electrical data the fit stands, the energy says what is missing.
    let bare = Motor {
        torque_constant: None,
        ..m.clone()
    };
    let fit = fit_motor(&bare, &[s, s], window, Regeneration::Off)
        .unwrap()
        .unwrap();
    assert_eq!((fit.min, fit.max), (min, max));
    assert!(
        fit.energy
            .unwrap_err()
            .to_string()
            .contains("torque_constant")
    );
}

/// One joint needs torque (n >= 75 by the envelope), the other speed (n <= 50): each fits
/// alone, no single ratio fits both; a joint beyond any ratio gives its empty range.
#[test]
fn fit_fails_with_the_binding_limit() {
    let mut m = motor(0.0, 1.0);
    m.rated_torque = 2.0;
    m.peak_torque = 2.0;
    let strong = Case::constant(150.0, 0.0, 1.0, 10);
    let fast = Case::constant(0.0, 16.0, 1.0, 10);
    let why = fit_motor(
        &m,
        &[strong.series(), fast.series()],
        (0.0, 1.0),
        Regeneration::Off,
    )
    .unwrap()
    .unwrap_err();
    let NoFit::Disjoint { ranges } = &why else {
        panic!("{why:?}");
    };
    assert!((ranges[0].0 - 75.0).abs() < 1e-9 && (ranges[1].1 - 50.0).abs() < 1e-9);
    let text = why.describe(&["knee_r", "knee_l"]);
    assert!(
        text.contains("do not overlap") && text.contains("knee_r 75.00 .. "),
        "{text}"
    );
    // Thermal: 150 N m for RMS 1 N m rated needs n >= 150; the envelope caps n at 50 for
    // the fast joint alone. Alone, a too-fast joint (n <= 800 / 1000 < 1 at 1000 rad/s)
    // with torque: empty, with the reason of the range.
    let hopeless = Case::constant(150.0, 1000.0, 1.0, 10);
    let why = fit_motor(
        &m,
        &[strong.series(), hopeless.series()],
        (0.0, 1.0),
        Regeneration::Off,
    )
    .unwrap()
    .unwrap_err();
    let NoFit::Empty { joint, range } = &why else {
        panic!("{why:?}");
    };
    assert_eq!(*joint, 1);
    let text = why.describe(&["knee_r", "knee_l"]);
    assert!(text.starts_with("knee_l: "), "{text}");
    assert_eq!(
        text.trim_start_matches("knee_l: "),
        range.empty_reason().unwrap()
    );
    assert!(
        fit_motor(&m, &[], (0.0, 1.0), Regeneration::Off)
            .unwrap_err()
            .to_string()
            .contains("group")
    );
}

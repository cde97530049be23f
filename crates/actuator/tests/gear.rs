//! Gear-range arithmetic on hand-worked cases: a constant-torque hold (peak and thermal
//! limits only), speed only, the inertia quadratic, gear efficiency when driving and when
//! back-driven, and one empty range per limit with its reported time, ratio and shortfall.

use walkspec_actuator::{
    Bound, GearRange, JointSeries, Limit, Motor, RatioLimits, check_ratio, gear_range,
};

/// Closed-form roots evaluated in f64: agreement to ~1e-15 relative; 1e-12 leaves room for
/// the inward nudge of the range ends (a few 1e-15 relative) and the square roots.
const TOL_EXACT: f64 = 1e-12;
/// The envelope optimum is found by bisection on the utilisation level to 1e-13 relative;
/// the worst utilisation is flat at its minimum, so the level is met to ~1e-12, and the
/// minimising ratio (a square-root sensitivity) to ~1e-6.
const TOL_LEVEL: f64 = 1e-10;
const TOL_ARGMIN: f64 = 1e-5;

fn motor(rated: f64, peak: f64, no_load: f64, inertia: f64, eta: f64) -> Motor {
    Motor {
        name: "test".into(),
        rated_torque: rated,
        peak_torque: peak,
        no_load_speed: no_load,
        rated_speed: no_load,
        rotor_inertia: inertia,
        gear_efficiency: eta,
        gear_ratios: None,
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
    }
}

struct Case {
    t: Vec<f64>,
    zero: Vec<f64>,
    speed: Vec<f64>,
    accel: Vec<f64>,
    torque: Vec<f64>,
}

impl Case {
    /// `n` samples over [0, 1] s, constant speed, acceleration and torque.
    fn constant(n: usize, speed: f64, accel: f64, torque: f64) -> Case {
        Case {
            t: (0..n).map(|i| i as f64 / (n - 1) as f64).collect(),
            zero: vec![0.0; n],
            speed: vec![speed; n],
            accel: vec![accel; n],
            torque: vec![torque; n],
        }
    }
    fn series(&self) -> JointSeries<'_> {
        JointSeries::new(&self.t, &self.zero, &self.speed, &self.accel, &self.torque).unwrap()
    }
    fn range(&self, m: &Motor) -> GearRange {
        gear_range(m, &self.series(), (0.0, 1.0)).unwrap()
    }
}

fn close(actual: f64, expected: f64, rel: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs().max(1e-300),
        "{what}: {actual} vs expected {expected} (tolerance {rel} relative)"
    );
}

/// Smaller and larger root of a x^2 + b x + c.
fn roots(a: f64, b: f64, c: f64) -> (f64, f64) {
    let d = (b * b - 4.0 * a * c).sqrt();
    ((-b - d) / (2.0 * a), (-b + d) / (2.0 * a))
}

#[test]
fn constant_torque_hold() {
    // 20 N m held still: tau_m = 20 / (0.8 n). Peak 2 N m needs n >= 12.5, rated 0.2 N m
    // needs n >= 125; nothing bounds n from above.
    let case = Case::constant(11, 0.0, 0.0, 20.0);
    let m = motor(0.2, 2.0, 800.0, 1e-5, 0.8);
    let GearRange::Feasible {
        min,
        max,
        min_set_by,
        max_set_by,
        best,
        best_thermal_use,
        ..
    } = case.range(&m)
    else {
        panic!("hold must be feasible")
    };
    close(min, 125.0, TOL_EXACT, "min");
    assert_eq!(max, f64::INFINITY);
    assert_eq!((min_set_by, max_set_by), (Bound::Thermal, Bound::Unbounded));
    assert_eq!((best, best_thermal_use), (f64::INFINITY, 0.0));
    // With the gearboxes at 50-160 the top is the gearbox's; the coolest ratio is 160.
    let m = Motor {
        gear_ratios: Some(RatioLimits {
            min: 50.0,
            max: 160.0,
        }),
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..m
    };
    let GearRange::Feasible {
        min,
        max,
        max_set_by,
        best,
        best_thermal_use,
        ..
    } = case.range(&m)
    else {
        panic!("hold must be feasible")
    };
    close(min, 125.0, TOL_EXACT, "min");
    assert_eq!((max, max_set_by, best), (160.0, Bound::Gearbox, 160.0));
    close(
        best_thermal_use,
        125.0 / 160.0,
        TOL_EXACT,
        "thermal use at 160",
    );
    // The peak torque binds when it is the tighter limit: rated = peak.
    let m = motor(2.0, 2.0, 800.0, 0.0, 0.8);
    let r = case.range(&m);
    assert!(matches!(
        r,
        GearRange::Feasible {
            min_set_by: Bound::Envelope { time: 0.0 },
            ..
        }
    ));
    close(r.range().unwrap().0, 12.5, TOL_EXACT, "min");
}

#[test]
fn speed_only() {
    // No torque: only the envelope's speed end, n <= omega_0 / max|w| = 800 / 5.
    let mut case = Case::constant(11, 2.0, 0.0, 0.0);
    case.speed[7] = -5.0;
    let m = motor(0.2, 2.0, 800.0, 1e-5, 0.8);
    let GearRange::Feasible {
        min,
        max,
        min_set_by,
        max_set_by,
        ..
    } = case.range(&m)
    else {
        panic!("speed only must be feasible")
    };
    assert_eq!((min, min_set_by), (0.0, Bound::Unbounded));
    close(max, 160.0, TOL_EXACT, "max");
    assert_eq!(max_set_by, Bound::Envelope { time: 0.7 });
}

#[test]
fn inertia_makes_the_envelope_quadratic() {
    // tau = 8 N m, eta 0.8 -> c = 10 N m; J_m a = 1e-5 * (+-100) = +-1e-3 N m s^2.
    let m = motor(1.0, 1.0, 800.0, 1e-5, 0.8);
    // a > 0: 10/n + 1e-3 n <= 1  <=>  1e-3 n^2 - n + 10 <= 0.
    let up = Case::constant(5, 0.0, 100.0, 8.0)
        .range(&m)
        .range()
        .unwrap();
    let (lo, hi) = roots(1e-3, -1.0, 10.0);
    close(up.0, lo, TOL_EXACT, "a > 0 min");
    close(up.1, hi, TOL_EXACT, "a > 0 max");
    // a < 0: |10/n - 1e-3 n| <= 1: n >= root of 1e-3 n^2 + n - 10, n <= root of
    // 1e-3 n^2 - n - 10.
    let down = Case::constant(5, 0.0, -100.0, 8.0)
        .range(&m)
        .range()
        .unwrap();
    close(down.0, roots(1e-3, 1.0, -10.0).1, TOL_EXACT, "a < 0 min");
    close(down.1, roots(1e-3, -1.0, -10.0).1, TOL_EXACT, "a < 0 max");
    // Both points in one series: the intersection.
    let mut both = Case::constant(5, 0.0, 100.0, 8.0);
    both.accel[3] = -100.0;
    let r = both.range(&m).range().unwrap();
    close(r.0, up.0.max(down.0), TOL_EXACT, "both min");
    close(r.1, up.1.min(down.1), TOL_EXACT, "both max");
    // With a cooler rating, RMS = |tau_m| (constant) binds: 1e-3 n^2 - 0.5 n + 10 <= 0.
    let m = motor(0.5, 1.0, 800.0, 1e-5, 0.8);
    let GearRange::Feasible {
        min,
        max,
        min_set_by,
        max_set_by,
        best,
        ..
    } = Case::constant(5, 0.0, 100.0, 8.0).range(&m)
    else {
        panic!("feasible")
    };
    let (lo, hi) = roots(1e-3, -0.5, 10.0);
    close(min, lo, TOL_EXACT, "thermal min");
    close(max, hi, TOL_EXACT, "thermal max");
    assert_eq!((min_set_by, max_set_by), (Bound::Thermal, Bound::Thermal));
    // RMS of 10/n + 1e-3 n is least at n = sqrt(10 / 1e-3) = 100.
    close(best, 100.0, TOL_EXACT, "best");
}

#[test]
fn rms_is_the_trapezoidal_rms_of_the_motor_torque() {
    // Varying torque, speed and acceleration: the closed-form RMS equals a direct sum.
    let n = 41;
    let t: Vec<f64> = (0..n).map(|i| (i as f64 * 0.025).powf(1.1)).collect();
    let torque: Vec<f64> = t.iter().map(|&x| 40.0 * (7.0 * x).sin() + 5.0).collect();
    let speed: Vec<f64> = t.iter().map(|&x| 3.0 * (5.0 * x).cos()).collect();
    let accel: Vec<f64> = t.iter().map(|&x| -15.0 * (5.0 * x).sin()).collect();
    let zero = vec![0.0; n];
    let s = JointSeries::new(&t, &zero, &speed, &accel, &torque).unwrap();
    let m = motor(0.3, 3.0, 900.0, 2e-5, 0.75);
    let ratio = 90.0;
    let check = check_ratio(&m, &s, (t[0], t[n - 1]), ratio).unwrap();
    let tm: Vec<f64> = (0..n)
        .map(|i| {
            let c = if torque[i] * speed[i] >= 0.0 {
                torque[i] / 0.75
            } else {
                torque[i] * 0.75
            };
            c / ratio + 2e-5 * ratio * accel[i]
        })
        .collect();
    let integral: f64 = (1..n)
        .map(|i| 0.5 * (tm[i] * tm[i] + tm[i - 1] * tm[i - 1]) * (t[i] - t[i - 1]))
        .sum();
    close(
        check.rms_torque,
        (integral / (t[n - 1] - t[0])).sqrt(),
        TOL_EXACT,
        "rms",
    );
    let peak = tm.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    close(
        check.peak_motor_torque,
        peak,
        TOL_EXACT,
        "peak motor torque",
    );
    close(
        check.peak_motor_speed,
        ratio * 3.0,
        TOL_EXACT,
        "peak motor speed",
    );
}

#[test]
fn efficiency_when_driving_and_when_back_driven() {
    // tau = 20 N m at |w| = 0.01 rad/s. Driving: c = 20 / 0.8 = 25; back-driven:
    // c = 20 * 0.8 = 16. Envelope: 0.0025 * 0.01 n^2 - 2 n + c <= 0 (rated = peak, so the
    // speed term makes the envelope the tighter limit).
    let m = motor(2.0, 2.0, 800.0, 0.0, 0.8);
    let k = 2.0 / 800.0 * 0.01;
    for (speed, c) in [(0.01, 25.0), (-0.01, 16.0)] {
        let case = Case::constant(3, speed, 0.0, 20.0);
        let GearRange::Feasible {
            min,
            max,
            min_set_by,
            ..
        } = case.range(&m)
        else {
            panic!("feasible")
        };
        let (lo, hi) = roots(k, -2.0, c);
        close(min, lo, TOL_EXACT, "min");
        close(max, hi, TOL_EXACT, "max");
        assert!(matches!(min_set_by, Bound::Envelope { .. }));
    }
    // A perfect gear makes both the same: c = 20.
    let m1 = Motor {
        gear_efficiency: 1.0,
        ..m.clone()
    };
    let a = Case::constant(3, 0.01, 0.0, 20.0)
        .range(&m1)
        .range()
        .unwrap();
    let b = Case::constant(3, -0.01, 0.0, 20.0)
        .range(&m1)
        .range()
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn empty_envelope_reports_the_power_shortfall() {
    // One point at 100 N m, 8 rad/s, driving (c = 125 N m with eta 0.8); the rest 10 N m.
    // Utilisation u(n) = c / (n Tp) + n w / omega_0 is least at n* = sqrt(c omega_0 / (Tp w))
    // with u* = 2 sqrt(c w / (Tp omega_0)): the joint needs more than the motor's
    // maximal power Tp omega_0 / 4 (times eta).
    let mut case = Case::constant(11, 8.0, 0.0, 10.0);
    case.torque[3] = 100.0;
    let m = motor(0.2, 2.0, 800.0, 0.0, 0.8);
    let GearRange::Empty {
        limit,
        time,
        ratio,
        factor,
        excess,
        needed,
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    let (c, w, tp, w0) = (125.0f64, 8.0f64, 2.0f64, 800.0f64);
    let u = 2.0 * (c * w / (tp * w0)).sqrt();
    assert_eq!(limit, Limit::Envelope);
    close(time, 0.3, TOL_EXACT, "time");
    close(factor, u, TOL_LEVEL, "factor");
    close(ratio, (c * w0 / (tp * w)).sqrt(), TOL_ARGMIN, "ratio");
    close(excess, tp * (u - 1.0), TOL_LEVEL, "excess");
    assert_eq!(needed, None);
}

#[test]
fn empty_thermal_alone_and_within_the_envelope() {
    // Thermal alone: tau_m = 10/n + 1e-3 n (c = 10, J a = 1e-3) is at least 0.2 N m, at
    // n = 100; rated 0.15 N m. The envelope (peak 1 N m) alone is feasible.
    let case = Case::constant(5, 0.0, 100.0, 8.0);
    let m = motor(0.15, 1.0, 800.0, 1e-5, 0.8);
    let GearRange::Empty {
        limit,
        time,
        ratio,
        factor,
        excess,
        ..
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    assert_eq!((limit, time), (Limit::Thermal, 0.0));
    close(ratio, 100.0, TOL_EXACT, "ratio");
    close(factor, 0.2 / 0.15, TOL_EXACT, "factor");
    close(excess, 0.05, 1e-10, "excess");

    // Within the envelope: 100 N m at 2 rad/s (c = 125): envelope 0.005 n^2 - 2 n + 125 <= 0,
    // n in [77.5, 322.5]; rated 0.3 N m needs n >= 416.7: best inside the envelope is its
    // top end.
    let case = Case::constant(5, 2.0, 0.0, 100.0);
    let m = motor(0.3, 2.0, 800.0, 0.0, 0.8);
    let GearRange::Empty {
        limit,
        ratio,
        factor,
        excess,
        ..
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    let top = roots(0.005, -2.0, 125.0).1;
    assert_eq!(limit, Limit::Thermal);
    close(ratio, top, TOL_EXACT, "ratio");
    close(factor, 125.0 / (top * 0.3), TOL_EXACT, "factor");
    close(excess, 125.0 / top - 0.3, TOL_EXACT, "excess");
}

#[test]
fn empty_gearbox_on_either_side() {
    // The hold needs n >= 125; the gearboxes stop at 100.
    let case = Case::constant(11, 0.0, 0.0, 20.0);
    let m = Motor {
        gear_ratios: Some(RatioLimits {
            min: 30.0,
            max: 100.0,
        }),
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..motor(0.2, 2.0, 800.0, 1e-5, 0.8)
    };
    let GearRange::Empty {
        limit,
        time,
        ratio,
        factor,
        excess,
        needed,
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    assert_eq!((limit, time, ratio), (Limit::Gearbox, 0.0, 100.0));
    close(factor, 1.25, TOL_EXACT, "factor");
    close(
        excess,
        20.0 / 80.0 - 0.2,
        TOL_EXACT,
        "excess (thermal at n = 100)",
    );
    let (lo, hi) = needed.unwrap();
    close(lo, 125.0, TOL_EXACT, "needed min");
    assert_eq!(hi, f64::INFINITY);

    // 10 rad/s allows n <= 80; the gearboxes start at 100. At n = 100 the motor would turn
    // at 1000 rad/s > omega_0: the envelope is 2 (1 - 1.25) = -0.5 N m, exceeded by 0.5.
    let case = Case::constant(11, 10.0, 0.0, 0.0);
    let m = Motor {
        gear_ratios: Some(RatioLimits {
            min: 100.0,
            max: 160.0,
        }),
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..motor(0.2, 2.0, 800.0, 1e-5, 0.8)
    };
    let GearRange::Empty {
        limit,
        ratio,
        factor,
        excess,
        needed,
        ..
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    assert_eq!((limit, ratio), (Limit::Gearbox, 100.0));
    close(factor, 1.25, TOL_EXACT, "factor");
    close(excess, 0.5, TOL_EXACT, "excess");
    close(needed.unwrap().1, 80.0, TOL_EXACT, "needed max");
}

#[test]
fn empty_gear_torque_whatever_the_ratio() {
    // A torque ramp 0..40 N m over [0, 1] s at rest: the motor alone meets it over a range
    // of ratios, but a gearbox rated 30 N m repeated peak fails at the peak, t = 1 s, by
    // 10 N m (x4/3), whatever the ratio.
    let n = 11;
    let case = Case {
        t: (0..n).map(|i| i as f64 / (n - 1) as f64).collect(),
        zero: vec![0.0; n],
        speed: vec![0.0; n],
        accel: vec![0.0; n],
        torque: (0..n).map(|i| 40.0 * i as f64 / (n - 1) as f64).collect(),
    };
    let free = motor(1.0, 10.0, 800.0, 1e-5, 0.8);
    assert!(
        case.range(&free).range().is_some(),
        "without the gearbox limit the ratio range is not empty"
    );
    let within = Motor {
        gear_peak_torque: Some(40.0),
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..free.clone()
    };
    assert_eq!(
        case.range(&within),
        case.range(&free),
        "a limit met changes nothing"
    );
    let m = Motor {
        gear_peak_torque: Some(30.0),
        torque_constant: None,
        winding_resistance: None,
        mass: None,
        ..free
    };
    let GearRange::Empty {
        limit,
        time,
        ratio,
        factor,
        excess,
        needed,
    } = case.range(&m)
    else {
        panic!("must be empty")
    };
    assert_eq!((limit, time, needed), (Limit::GearTorque, 1.0, None));
    assert!(ratio.is_finite() && ratio > 0.0, "ratio {ratio}");
    close(factor, 40.0 / 30.0, TOL_EXACT, "factor");
    close(excess, 10.0, TOL_EXACT, "excess (joint side)");
}

#[test]
fn gear_range_round_trips_through_ron() {
    let case = Case::constant(11, 0.0, 0.0, 20.0);
    let r = case.range(&motor(0.2, 2.0, 800.0, 1e-5, 0.8));
    let text = ron::to_string(&r).unwrap();
    let back: GearRange = ron::from_str(&text).unwrap();
    assert_eq!(back, r);
}

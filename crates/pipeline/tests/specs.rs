//! The six joints' specifications from six-joint rows: each joint's figures are
//! walkspec-actuator's of its own column, the per-kind maxima take the larger leg, and the
//! whole structure round-trips through RON.

use std::f64::consts::PI;

use walkspec_actuator::{JointSeries, JointSpec, joint_spec};
use walkspec_model::{JointKind, JointName};
use walkspec_pipeline::{SpecWindow, Specs, specs_from_series};

#[test]
fn six_joint_rows_and_derived_tables() {
    // Two periods of 0.8 s, 80 samples each: torque A sin(w t), speed B cos(w t).
    let (a, b, period) = (30.0, 4.0, 0.8);
    let w = 2.0 * PI / period;
    let t: Vec<f64> = (0..=160).map(|i| i as f64 * period / 80.0).collect();
    // Joint j: torque scaled by (j + 1), speed by (6 - j); the left knee is the larger knee
    // in torque, the right knee in speed.
    let rows = |f: &dyn Fn(f64, usize) -> f64| -> Vec<[f64; 6]> {
        t.iter()
            .map(|&x| std::array::from_fn(|j| f(x, j)))
            .collect()
    };
    let angle = rows(&|x, _| (b / w) * (w * x).sin());
    let speed = rows(&|x, j| (6 - j) as f64 * b * (w * x).cos());
    let accel = rows(&|x, j| -((6 - j) as f64) * b * w * (w * x).sin());
    let torque = rows(&|x, j| (j + 1) as f64 * a * (w * x).sin());
    let specs = specs_from_series(
        &t,
        &angle,
        &speed,
        &accel,
        &torque,
        (0.0, 0.8),
        (0.0, 1.6),
        0.4,
    )
    .unwrap();
    for joint in JointName::ALL {
        let j = joint.index();
        let col = |r: &[[f64; 6]]| r.iter().map(|row| row[j]).collect::<Vec<f64>>();
        let (q, v, c, tq) = (col(&angle), col(&speed), col(&accel), col(&torque));
        let series = JointSeries::new(&t, &q, &v, &c, &tq).unwrap();
        let steady: JointSpec = joint_spec(&series, (0.0, 0.8), 0.4).unwrap();
        assert_eq!(specs.joint(SpecWindow::Steady, joint), &steady);
        assert_eq!(
            &specs.whole[j],
            &joint_spec(&series, (0.0, 1.6), 0.4).unwrap()
        );
    }
    let max = specs.max_over_legs();
    let knee = max.steady[1];
    assert_eq!(knee.kind, JointKind::Knee);
    assert_eq!(knee.peak_torque, specs.steady[4].peak_torque.value); // knee_l: 5 x
    assert_eq!(knee.peak_speed, specs.steady[1].peak_speed.value); // knee_r: 5 x
    assert_eq!(
        max.whole[2].peak_power,
        specs.whole[2]
            .peak_power
            .value
            .max(specs.whole[5].peak_power.value)
    );
    // Specs round-trip through RON.
    let text = ron::to_string(&specs).unwrap();
    let back: Specs = ron::from_str(&text).unwrap();
    assert_eq!(back, specs);
    // A bad sample names its joint.
    let mut bad = torque.clone();
    bad[7][4] = f64::NAN;
    let e = specs_from_series(
        &t,
        &angle,
        &speed,
        &accel,
        &bad,
        (0.0, 0.8),
        (0.0, 1.6),
        0.4,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`torque[knee_l]`[7] = NaN"), "{e}");
}

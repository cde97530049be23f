//! Spec extraction on synthetic signals whose peaks, RMS and work are known exactly:
//! sine torque against cosine speed over whole periods, a triangle wave, windows that cut
//! part of a series, energy per step, peak durations.

use std::f64::consts::PI;

use walkspec_actuator::{JointSeries, joint_spec};

/// Rounding-level agreement: every quantity below is a sum of at most ~2,000 terms of
/// size O(1-100), so accumulated rounding stays below 1e-12 relative.
const TOL_ROUND: f64 = 1e-12;

struct Signals {
    t: Vec<f64>,
    angle: Vec<f64>,
    speed: Vec<f64>,
    accel: Vec<f64>,
    torque: Vec<f64>,
}

impl Signals {
    fn series(&self) -> JointSeries<'_> {
        JointSeries::new(&self.t, &self.angle, &self.speed, &self.accel, &self.torque).unwrap()
    }
}

/// torque = A sin(w t), speed = B cos(w t), `per` samples per period T, `periods` periods.
fn sine(a: f64, b: f64, period: f64, per: usize, periods: usize) -> Signals {
    let w = 2.0 * PI / period;
    let h = period / per as f64;
    let t: Vec<f64> = (0..=per * periods).map(|i| i as f64 * h).collect();
    Signals {
        angle: t.iter().map(|&x| (b / w) * (w * x).sin()).collect(),
        speed: t.iter().map(|&x| b * (w * x).cos()).collect(),
        accel: t.iter().map(|&x| -b * w * (w * x).sin()).collect(),
        torque: t.iter().map(|&x| a * (w * x).sin()).collect(),
        t,
    }
}

fn close(actual: f64, expected: f64, rel: f64, what: &str) {
    let scale = expected.abs().max(1.0);
    assert!(
        (actual - expected).abs() <= rel * scale,
        "{what}: {actual} vs expected {expected} (tolerance {rel} relative)"
    );
}

#[test]
fn sine_against_cosine_over_whole_periods() {
    let (a, b, period, per, periods) = (30.0, 4.0, 0.8, 400, 3);
    let w = 2.0 * PI / period;
    let s = sine(a, b, period, per, periods);
    let duration = period * periods as f64;
    let spec = joint_spec(&s.series(), (0.0, duration), period / 2.0).unwrap();

    assert_eq!(spec.samples, per * periods + 1);
    close(spec.peak_torque.value, a, TOL_ROUND, "peak torque");
    // |sin| peaks tie (up to rounding) at T/4 + k T/2: the time must be one of them.
    let phase = |time: f64, every: f64| (time / every).fract() * every;
    close(
        phase(spec.peak_torque.time, period / 2.0),
        period / 4.0,
        1e-9,
        "peak torque time",
    );
    close(spec.peak_speed.value, b, TOL_ROUND, "peak speed");
    close(
        phase(spec.peak_speed.time + period / 4.0, period / 2.0),
        period / 4.0,
        1e-9,
        "speed time",
    );
    // P = (A B / 2) sin(2 w t): |P| peaks at T/8 + k T/4.
    close(spec.peak_power.value, a * b / 2.0, TOL_ROUND, "peak power");
    close(
        phase(spec.peak_power.time, period / 4.0),
        period / 8.0,
        1e-9,
        "peak power time",
    );
    assert_eq!(spec.peak_power.value, spec.peak_power.signed.abs());
    // The trapezoidal rule integrates sin^2 exactly over whole periods (>= 3 samples each).
    close(spec.rms_torque, a / 2f64.sqrt(), TOL_ROUND, "rms torque");

    // Each positive lobe of P lasts T/4 and holds n = per/4 intervals. The trapezoidal sum
    // of sin on [0, pi] with n intervals is (pi/n) cot(pi/(2n)); the lobe's exact integral
    // is A B / (2 w), i.e. (A B / (4 w)) * 2.
    let n = (per / 4) as f64;
    let lobes = 2.0 * periods as f64;
    let trapz_lobe = a * b / (4.0 * w) * (PI / n) / (PI / (2.0 * n)).tan();
    close(
        spec.positive_work,
        lobes * trapz_lobe,
        TOL_ROUND,
        "positive work",
    );
    close(
        spec.negative_work,
        -lobes * trapz_lobe,
        TOL_ROUND,
        "negative work",
    );
    // Against calculus: the trapezoid's relative error on a half sine is (pi/n)^2/12 + ...
    let analytic = lobes * a * b / (2.0 * w);
    let tol_trapz = (PI / n).powi(2) / 12.0 * 1.01;
    assert!((spec.positive_work / analytic - 1.0).abs() <= tol_trapz);
    assert!(spec.positive_work > 0.0 && spec.negative_work < 0.0);

    // Steps of T/2: 6 steps; each draws |W+| + |W-| over 6.
    let steps = duration / (period / 2.0);
    close(
        spec.energy_per_step,
        2.0 * lobes * trapz_lobe / steps,
        TOL_ROUND,
        "energy per step",
    );

    assert_eq!(spec.operating_points.len(), spec.samples);
    assert_eq!(spec.operating_points[0], (b, 0.0));
    close(spec.angle_range.0, -b / w, TOL_ROUND, "angle min");
    close(spec.angle_range.1, b / w, TOL_ROUND, "angle max");
}

/// Triangle torque between -A and A (period T, m intervals per quarter), constant speed W.
fn triangle(a: f64, speed: f64, period: f64, m: usize, periods: usize) -> Signals {
    let h = period / (4 * m) as f64;
    let n = 4 * m * periods;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * h).collect();
    let torque = (0..=n)
        .map(|i| {
            let k = i % (4 * m); // position within the period, in intervals
            let x = k as f64 / m as f64; // in quarters, 0..4
            a * if x <= 1.0 {
                x
            } else if x <= 3.0 {
                2.0 - x
            } else {
                x - 4.0
            }
        })
        .collect();
    Signals {
        angle: t.iter().map(|&x| speed * x).collect(),
        speed: vec![speed; n + 1],
        accel: vec![0.0; n + 1],
        torque,
        t,
    }
}

#[test]
fn triangle_wave() {
    let (a, speed, period, m, periods) = (50.0, 3.0, 1.2, 25, 2);
    let s = triangle(a, speed, period, m, periods);
    let duration = period * periods as f64;
    let spec = joint_spec(&s.series(), (0.0, duration), 0.6).unwrap();
    close(spec.peak_torque.value, a, TOL_ROUND, "peak torque");
    close(
        spec.peak_torque.time,
        period / 4.0,
        TOL_ROUND,
        "peak torque time",
    );
    assert_eq!(spec.peak_torque.signed, a);
    close(spec.peak_power.value, a * speed, TOL_ROUND, "peak power");
    // Mean square of a sampled triangle under the trapezoidal rule: each linear piece of
    // rise d over h contributes h d^2/6 beyond the exact h (y0^2 + y0 y1 + y1^2)/3, so
    // trapz mean square = (A^2/3)(1 + 1/(2 m^2)); the calculus value is A/sqrt(3).
    let expected_rms = a / 3f64.sqrt() * (1.0 + 0.5 / (m * m) as f64).sqrt();
    close(spec.rms_torque, expected_rms, TOL_ROUND, "rms torque");
    // Piecewise-linear power with its zero crossings on samples: the trapezoid is exact.
    // Each period: a positive triangle of base T/2 and height A W, area A W T/4.
    let lobe = a * speed * period / 4.0;
    close(
        spec.positive_work,
        periods as f64 * lobe,
        TOL_ROUND,
        "positive work",
    );
    close(
        spec.negative_work,
        -(periods as f64) * lobe,
        TOL_ROUND,
        "negative work",
    );
    // 4 steps of 0.6 s.
    close(
        spec.energy_per_step,
        2.0 * periods as f64 * lobe / 4.0,
        TOL_ROUND,
        "energy",
    );
}

#[test]
fn window_cutting_part_of_the_series() {
    let (a, b, period, per) = (30.0, 4.0, 0.8, 400);
    let s = sine(a, b, period, per, 3);
    let h = period / per as f64;
    let full = joint_spec(&s.series(), (0.0, period), period / 2.0).unwrap();
    // The second period alone: same values as the first, peaks one period later. Edges
    // off the sample grid by a fraction of a step select the same samples.
    for window in [
        (period, 2.0 * period),
        (period - 0.3 * h, 2.0 * period + 0.4 * h),
    ] {
        let cut = joint_spec(&s.series(), window, period / 2.0).unwrap();
        assert_eq!(cut.samples, per + 1);
        close(cut.start, period, TOL_ROUND, "start");
        close(cut.end, 2.0 * period, TOL_ROUND, "end");
        close(cut.rms_torque, full.rms_torque, TOL_ROUND, "rms");
        close(
            cut.positive_work,
            full.positive_work,
            TOL_ROUND,
            "positive work",
        );
        close(
            cut.peak_torque.time,
            period + period / 4.0,
            TOL_ROUND,
            "peak time",
        );
        close(
            cut.energy_per_step,
            full.energy_per_step,
            TOL_ROUND,
            "energy per step",
        );
    }
    // A window excluding the torque maxima: [0.3 T, 0.45 T] holds sin from 0.951 down to
    // 0.309, peak at its first sample.
    let cut = joint_spec(&s.series(), (0.3 * period, 0.45 * period), 1.0).unwrap();
    assert_eq!(cut.samples, 61);
    close(
        cut.peak_torque.value,
        a * (2.0 * PI * 0.3).sin(),
        TOL_ROUND,
        "cut peak",
    );
    close(
        cut.peak_torque.time,
        0.3 * period,
        TOL_ROUND,
        "cut peak time",
    );
    // A window reaching beyond the series uses the samples it holds.
    let wide = joint_spec(&s.series(), (-1.0, 100.0), 1.0).unwrap();
    assert_eq!(wide.samples, s.t.len());
}

#[test]
fn energy_per_step_counts_both_signs_of_work() {
    // Power samples P = [10, 10, -4, -4] W at t = [0, 1, 1 + 1e-6, 2] s: +10 W for a
    // second, a near-jump, then -4 W for a second; 2 s at 0.5 s per step is 4 steps.
    let t = [0.0, 1.0, 1.0 + 1e-6, 2.0];
    let speed = [1.0; 4];
    let torque = [10.0, 10.0, -4.0, -4.0];
    let zero = [0.0; 4];
    let s = JointSeries::new(&t, &zero, &speed, &zero, &torque).unwrap();
    let spec = joint_spec(&s, (0.0, 2.0), 0.5).unwrap();
    // max(P,0) = [10,10,0,0]: 10 + 5e-6; min(P,0) = [0,0,-4,-4]: -2e-6 - 4 (1 - 1e-6).
    close(spec.positive_work, 10.0 + 5e-6, TOL_ROUND, "positive work");
    close(
        spec.negative_work,
        -2e-6 - 4.0 * (1.0 - 1e-6),
        TOL_ROUND,
        "negative work",
    );
    close(
        spec.energy_per_step,
        (spec.positive_work - spec.negative_work) / 4.0,
        TOL_ROUND,
        "energy per step over 4 steps",
    );
}

#[test]
fn a_peak_lasts_while_the_signal_stays_above_ninety_percent_of_it() {
    // torque = A sin(w t) over one period: |torque| >= 0.9 A from asin(0.9) / w to
    // (pi - asin(0.9)) / w, i.e. (pi - 2 asin 0.9) / w; linear interpolation between 2,000
    // samples per period resolves the crossings to (h^2 / 8) |x''| / |x'| ~ 1e-7 s.
    let period = 1.0;
    let s = sine(40.0, 3.0, period, 2000, 1);
    let spec = joint_spec(&s.series(), (0.0, period), period).unwrap();
    let w = 2.0 * PI / period;
    let expect = (PI - 2.0 * 0.9_f64.asin()) / w;
    assert!(
        (spec.peak_torque.duration - expect).abs() < 1e-6,
        "{} vs {expect}",
        spec.peak_torque.duration
    );
    // Speed = B cos(w t) peaks at t = 0 (window start): the stretch is cut at the window,
    // acos(0.9) / w long.
    let cut = 0.9_f64.acos() / w;
    assert!(
        (spec.peak_speed.duration - cut).abs() < 1e-6,
        "{}",
        spec.peak_speed.duration
    );
    // A one-sample spike lasts about one sample.
    let mut spike = sine(1.0, 1.0, period, 2000, 1);
    spike.torque[700] = 100.0;
    let spec = joint_spec(&spike.series(), (0.0, period), period).unwrap();
    let h = period / 2000.0;
    assert!(spec.peak_torque.duration > 0.1 * h && spec.peak_torque.duration < 2.0 * h);
}

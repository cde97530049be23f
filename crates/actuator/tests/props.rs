//! Property tests of `gear_range` against an independent direct check of the three limits:
//! on random cases built to be feasible, every ratio inside the returned range meets all
//! limits and ratios just outside break one; on unconstrained random cases an empty answer
//! is confirmed by a scan over ratios and a feasible one by its own `best` ratio.

use proptest::prelude::*;
use walkspec_actuator::{GearRange, JointSeries, Motor, RatioLimits, gear_range};

/// Slack of the direct check inside the range, relative to the peak or rated torque: the
/// range ends are exact to rounding (~1e-15) and nudged inward; the test's own sums round
/// differently from the library's closed form by ~1e-14 relative.
const SLACK: f64 = 1e-10;
/// Distance outside the range at which a limit must fail: the ends are exact to ~1e-15, so
/// 1e-7 outside is a genuine violation of ~1e-7 relative, well above any rounding.
const OUTSIDE: f64 = 1e-7;

#[derive(Debug, Clone)]
struct Series {
    t: Vec<f64>,
    zero: Vec<f64>,
    speed: Vec<f64>,
    accel: Vec<f64>,
    torque: Vec<f64>,
}

impl Series {
    fn view(&self) -> JointSeries<'_> {
        JointSeries::new(&self.t, &self.zero, &self.speed, &self.accel, &self.torque).unwrap()
    }
    fn window(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }
}

fn series() -> impl Strategy<Value = Series> {
    (4usize..40).prop_flat_map(|n| {
        (
            prop::collection::vec(0.005f64..0.05, n - 1),
            prop::collection::vec(-6.0f64..6.0, n),
            prop::collection::vec(-80.0f64..80.0, n),
            prop::collection::vec(-120.0f64..120.0, n),
        )
            .prop_map(|(dt, speed, accel, torque)| {
                let mut t = vec![0.0];
                for d in dt {
                    t.push(t[t.len() - 1] + d);
                }
                let zero = vec![0.0; t.len()];
                Series {
                    t,
                    zero,
                    speed,
                    accel,
                    torque,
                }
            })
    })
}

/// Motor torques at ratio n, computed here independently of the library.
fn motor_torques(m: &Motor, s: &Series, n: f64) -> Vec<f64> {
    (0..s.t.len())
        .map(|i| {
            let (tau, w) = (s.torque[i], s.speed[i]);
            let c = if tau * w >= 0.0 {
                tau / m.gear_efficiency
            } else {
                tau * m.gear_efficiency
            };
            c / n + m.rotor_inertia * n * s.accel[i]
        })
        .collect()
}

fn rms(s: &Series, x: &[f64]) -> f64 {
    let integral: f64 = (1..x.len())
        .map(|i| 0.5 * (x[i] * x[i] + x[i - 1] * x[i - 1]) * (s.t[i] - s.t[i - 1]))
        .sum();
    (integral / (s.t[s.t.len() - 1] - s.t[0])).sqrt()
}

/// The three limits checked directly, with `slack` relative to the torque limits.
fn meets(m: &Motor, s: &Series, n: f64, slack: f64) -> bool {
    let tm = motor_torques(m, s, n);
    let envelope = (0..tm.len()).all(|i| {
        tm[i].abs()
            <= m.peak_torque * (1.0 - n * s.speed[i].abs() / m.no_load_speed)
                + slack * m.peak_torque
    });
    let thermal = rms(s, &tm) <= m.rated_torque * (1.0 + slack);
    let gearbox = m.gear_ratios.is_none_or(|g| g.min <= n && n <= g.max);
    envelope && thermal && gearbox
}

/// A motor built to fit the series at ratio `n0` with margins `f_speed`, `f_torque`,
/// `f_rated` (> 1), and gearboxes around `n0` when `gear` is given.
fn fitting_motor(s: &Series, n0: f64, f: (f64, f64, f64), gear: Option<(f64, f64)>) -> Motor {
    let inertia = 2e-5;
    let mut m = Motor {
        name: "fit".into(),
        rated_torque: 1.0,
        peak_torque: 1.0,
        no_load_speed: 1.0,
        rated_speed: 1.0,
        rotor_inertia: inertia,
        gear_efficiency: 0.75,
        gear_ratios: None,
        gear_peak_torque: None,
        torque_constant: None,
        winding_resistance: None,
        mass: None,
    };
    let w_max = s.speed.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-3);
    m.no_load_speed = n0 * w_max * f.0;
    m.rated_speed = m.no_load_speed;
    let tm = motor_torques(&m, s, n0);
    let peak = (0..tm.len())
        .map(|i| tm[i].abs() / (1.0 - n0 * s.speed[i].abs() / m.no_load_speed))
        .fold(1e-6f64, f64::max);
    m.rated_torque = (rms(s, &tm) * f.2).max(1e-6);
    m.peak_torque = (peak * f.1).max(m.rated_torque);
    m.gear_ratios = gear.map(|(lo, hi)| RatioLimits {
        min: n0 * lo,
        max: n0 * hi,
    });
    m
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn feasible_ranges_are_exact(
        s in series(),
        n0 in 10.0f64..200.0,
        f in (1.05f64..4.0, 1.05f64..3.0, 1.05f64..3.0),
        gear in prop::option::of((0.3f64..1.0, 1.0f64..3.0)),
        fractions in prop::collection::vec(0.0f64..=1.0, 8),
    ) {
        let m = fitting_motor(&s, n0, f, gear);
        let r = gear_range(&m, &s.view(), s.window()).unwrap();
        let GearRange::Feasible { min, max, best, best_thermal_use, best_envelope_use, .. } = r
        else {
            return Err(TestCaseError::fail(format!("built feasible at n0 = {n0}: {r:?}")));
        };
        prop_assert!(min <= n0 && n0 <= max, "n0 = {} outside [{}, {}]", n0, min, max);
        prop_assert!(max.is_finite() && min > 0.0);
        for u in fractions.iter().copied().chain([0.0, 1.0]) {
            let n = (min + u * (max - min)).clamp(min, max);
            prop_assert!(meets(&m, &s, n, SLACK), "n = {} inside [{}, {}] fails", n, min, max);
        }
        prop_assert!(!meets(&m, &s, min * (1.0 - OUTSIDE), 0.0), "below min = {} passes", min);
        prop_assert!(!meets(&m, &s, max * (1.0 + OUTSIDE), 0.0), "above max = {} passes", max);
        prop_assert!(min <= best && best <= max);
        prop_assert!(best_thermal_use <= 1.0 && best_envelope_use <= 1.0 + SLACK);
    }

    #[test]
    fn empty_ranges_have_no_feasible_ratio(
        s in series(),
        rated in 0.02f64..0.5,
        peak_over_rated in 1.0f64..15.0,
        no_load in 100.0f64..2000.0,
        inertia in 0.0f64..1e-4,
        gear in prop::option::of((1.0f64..100.0, 1.0f64..5.0)),
    ) {
        let m = Motor {
            name: "random".into(),
            rated_torque: rated,
            peak_torque: rated * peak_over_rated,
            no_load_speed: no_load,
            rated_speed: no_load,
            rotor_inertia: inertia,
            gear_efficiency: 0.7,
            gear_ratios: gear.map(|(lo, f)| RatioLimits { min: lo, max: lo * f }),
            gear_peak_torque: None,
            torque_constant: None,
            winding_resistance: None,
            mass: None,
        };
        match gear_range(&m, &s.view(), s.window()).unwrap() {
            GearRange::Empty { factor, ratio, .. } => {
                prop_assert!(factor > 1.0 && ratio > 0.0);
                // Log-spaced scan 0.1 .. 1e5: no ratio may meet the limits.
                for k in 0..=3000 {
                    let n = 10f64.powf(-1.0 + 6.0 * k as f64 / 3000.0);
                    prop_assert!(!meets(&m, &s, n, 0.0), "n = {} meets the limits", n);
                }
            }
            GearRange::Feasible { min, max, best, .. } => {
                prop_assert!(meets(&m, &s, best, SLACK));
                prop_assert!(meets(&m, &s, 0.5 * (min + max), SLACK));
            }
        }
    }
}

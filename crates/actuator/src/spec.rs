//! What one joint's actuator must deliver over a time window (the paper's section 4).

use serde::{Deserialize, Serialize};

use crate::ActuatorError;
use crate::series::{JointSeries, trapezoid_weight, window_indices};

/// The largest magnitude of a signal over a window and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Peak {
    /// Largest `|x|` over the window's samples (unit of the signal: [N m], [rad/s] or [W]).
    pub value: f64,
    /// The signed sample at the peak (same unit), so `value == signed.abs()`.
    pub signed: f64,
    /// [s] Time of the peak (the earliest sample if several tie).
    pub time: f64,
    /// [s] How long `|x|` stays at or above 90 % of the peak around it: the contiguous
    /// stretch of samples containing the peak, its ends interpolated linearly between
    /// samples and cut at the window. A short duration (a few ms) is a transient a drive's
    /// momentary rating covers; a long one sizes its continuous torque.
    pub duration: f64,
}

/// One joint's actuator specification over a window: what its drive must deliver.
///
/// Every quantity is computed from the samples inside the window (see [`joint_spec`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// [s] Time of the first sample inside the window.
    pub start: f64,
    /// [s] Time of the last sample inside the window (`end - start` is the duration used).
    pub end: f64,
    /// Number of samples inside the window (>= 2).
    pub samples: usize,
    /// [N m] Peak |torque| and its time.
    pub peak_torque: Peak,
    /// [rad/s] Peak |speed| and its time.
    pub peak_speed: Peak,
    /// [W] Peak |power| = |torque * speed| and its time.
    pub peak_power: Peak,
    /// [N m] Time-weighted RMS torque: sqrt(trapz(torque^2) / (end - start)).
    pub rms_torque: f64,
    /// [J] trapz(max(P, 0)): the work the actuator delivers to the joint (>= 0).
    pub positive_work: f64,
    /// [J] trapz(min(P, 0)): the work the joint returns to the actuator, as a number <= 0.
    pub negative_work: f64,
    /// [J] (positive_work - negative_work) / steps, steps = (end - start) / step_period:
    /// the mechanical energy per step a drive that cannot regenerate must supply.
    pub energy_per_step: f64,
    /// [rad] Smallest and largest joint angle in the window.
    pub angle_range: (f64, f64),
    /// Operating points `(speed [rad/s], torque [N m])`, one per sample, for plotting.
    pub operating_points: Vec<(f64, f64)>,
}

/// Extracts a joint's specification from its series over `window` [s] (a time span).
///
/// The samples used are those with `window.0 <= t <= window.1` (edges widened by a
/// relative 1e-9 against rounding); integrals are trapezoidal over those samples and the
/// duration is the span from the first to the last of them. `step_period` [s] (> 0, finite)
/// converts the window into a number of steps for [`JointSpec::energy_per_step`].
///
/// ```
/// use walkspec_actuator::{JointSeries, joint_spec};
/// let t = [0.0, 1.0, 2.0];
/// let speed = [1.0, 1.0, 1.0];
/// let torque = [2.0, 2.0, -2.0];
/// let zero = [0.0; 3];
/// let s = JointSeries::new(&t, &zero, &speed, &zero, &torque)?;
/// let spec = joint_spec(&s, (0.0, 2.0), 1.0)?;
/// // Power samples [2, 2, -2] W: max(P, 0) = [2, 2, 0], min(P, 0) = [0, 0, -2].
/// assert_eq!(spec.peak_power.value, 2.0);
/// assert_eq!(spec.positive_work, 3.0); // 2 J + (2 + 0) / 2 J
/// assert_eq!(spec.negative_work, -1.0); // (0 - 2) / 2 J
/// assert_eq!(spec.energy_per_step, 2.0); // (3 + 1) J over 2 steps
/// # Ok::<(), walkspec_actuator::ActuatorError>(())
/// ```
pub fn joint_spec(
    series: &JointSeries<'_>,
    window: (f64, f64),
    step_period: f64,
) -> Result<JointSpec, ActuatorError> {
    if !(step_period.is_finite() && step_period > 0.0) {
        return Err(ActuatorError::InvalidArgument {
            field: "step_period",
            value: step_period,
            allowed: "finite and > 0 s",
        });
    }
    let t = series.t();
    let (first, last) = window_indices(t, window)?;
    let (angle, speed, torque) = (series.angle(), series.speed(), series.torque());

    let mut peak_torque = peak_at(torque[first], t[first]);
    let mut peak_speed = peak_at(speed[first], t[first]);
    let mut peak_power = peak_at(torque[first] * speed[first], t[first]);
    let mut angle_range = (angle[first], angle[first]);
    let mut torque_sq = 0.0;
    let mut positive = 0.0;
    let mut negative = 0.0;
    let mut operating_points = Vec::with_capacity(last - first + 1);
    for i in first..=last {
        let (tau, w) = (torque[i], speed[i]);
        let p = tau * w;
        raise(&mut peak_torque, tau, t[i]);
        raise(&mut peak_speed, w, t[i]);
        raise(&mut peak_power, p, t[i]);
        angle_range.0 = angle_range.0.min(angle[i]);
        angle_range.1 = angle_range.1.max(angle[i]);
        let weight = trapezoid_weight(t, first, last, i);
        torque_sq += weight * tau * tau;
        positive += weight * p.max(0.0);
        negative += weight * p.min(0.0);
        operating_points.push((w, tau));
    }
    for (peak, x) in [
        (&mut peak_torque, torque),
        (&mut peak_speed, speed),
        (&mut peak_power, &power_of(torque, speed, first, last)),
    ] {
        peak.duration = above_fraction(t, x, first, last, peak, PEAK_FRACTION);
    }
    let duration = t[last] - t[first];
    let steps = duration / step_period;
    Ok(JointSpec {
        start: t[first],
        end: t[last],
        samples: last - first + 1,
        peak_torque,
        peak_speed,
        peak_power,
        rms_torque: (torque_sq / duration).sqrt(),
        positive_work: positive,
        negative_work: negative,
        energy_per_step: (positive - negative) / steps,
        angle_range,
        operating_points,
    })
}

fn peak_at(x: f64, time: f64) -> Peak {
    Peak {
        value: x.abs(),
        signed: x,
        time,
        duration: 0.0,
    }
}

/// [-] A peak lasts while the signal stays at or above this fraction of it.
const PEAK_FRACTION: f64 = 0.9;

/// Power `torque * speed` over the whole series (zero outside `first..=last`).
fn power_of(torque: &[f64], speed: &[f64], first: usize, last: usize) -> Vec<f64> {
    (0..torque.len())
        .map(|i| {
            if (first..=last).contains(&i) {
                torque[i] * speed[i]
            } else {
                0.0
            }
        })
        .collect()
}

/// [s] The span around `peak` (within samples `first..=last`) where `|x| >= fraction *
/// peak.value`, its ends interpolated linearly to the crossings.
fn above_fraction(
    t: &[f64],
    x: &[f64],
    first: usize,
    last: usize,
    peak: &Peak,
    fraction: f64,
) -> f64 {
    let level = fraction * peak.value;
    let Some(ip) = (first..=last).find(|&i| t[i] == peak.time && x[i].abs() == peak.value) else {
        return 0.0;
    };
    let cross = |a: usize, b: usize| {
        // |x| crosses `level` between samples a (above) and b (below).
        let (xa, xb) = (x[a].abs(), x[b].abs());
        let f = if xa > xb {
            (xa - level) / (xa - xb)
        } else {
            0.0
        };
        t[a] + f * (t[b] - t[a])
    };
    let mut lo = ip;
    while lo > first && x[lo - 1].abs() >= level {
        lo -= 1;
    }
    let left = if lo > first {
        cross(lo, lo - 1)
    } else {
        t[first]
    };
    let mut hi = ip;
    while hi < last && x[hi + 1].abs() >= level {
        hi += 1;
    }
    let right = if hi < last {
        cross(hi, hi + 1)
    } else {
        t[last]
    };
    right - left
}

/// Replaces `peak` when `|x|` is strictly larger (so ties keep the earliest sample).
#[inline]
fn raise(peak: &mut Peak, x: f64, time: f64) {
    if x.abs() > peak.value {
        *peak = peak_at(x, time);
    }
}

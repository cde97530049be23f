//! Validated views of one joint's time series, six-joint columns, and window selection.

use crate::ActuatorError;

/// One joint's sampled motion and torque: five slices of equal length.
///
/// Built only through [`JointSeries::new`], which checks that all slices have the same
/// length (>= 2), every sample is finite and `t` strictly increases, so every function
/// taking a `JointSeries` can rely on that.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSeries<'a> {
    t: &'a [f64],
    angle: &'a [f64],
    speed: &'a [f64],
    accel: &'a [f64],
    torque: &'a [f64],
}

impl<'a> JointSeries<'a> {
    /// Validates and wraps the slices.
    ///
    /// - `t`: [s] sample times, strictly increasing;
    /// - `angle`: [rad] joint angle;
    /// - `speed`: [rad/s] joint speed;
    /// - `accel`: [rad/s^2] joint acceleration;
    /// - `torque`: [N m] torque the actuator applies at the joint.
    ///
    /// Errors: fewer than 2 samples, a length different from `t`'s, a non-finite sample,
    /// or a time not later than its predecessor; each names the series, index and value.
    pub fn new(
        t: &'a [f64],
        angle: &'a [f64],
        speed: &'a [f64],
        accel: &'a [f64],
        torque: &'a [f64],
    ) -> Result<Self, ActuatorError> {
        validate_time(t)?;
        for (field, s) in [
            ("angle", angle),
            ("speed", speed),
            ("accel", accel),
            ("torque", torque),
        ] {
            if s.len() != t.len() {
                return Err(ActuatorError::LengthMismatch {
                    field,
                    len: s.len(),
                    expected: t.len(),
                });
            }
            if let Some((index, &value)) = s.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(ActuatorError::NonFinite {
                    field: field.to_string(),
                    index,
                    value,
                });
            }
        }
        Ok(JointSeries {
            t,
            angle,
            speed,
            accel,
            torque,
        })
    }

    /// [s] Sample times (strictly increasing).
    pub fn t(&self) -> &'a [f64] {
        self.t
    }
    /// [rad] Joint angle.
    pub fn angle(&self) -> &'a [f64] {
        self.angle
    }
    /// [rad/s] Joint speed.
    pub fn speed(&self) -> &'a [f64] {
        self.speed
    }
    /// [rad/s^2] Joint acceleration.
    pub fn accel(&self) -> &'a [f64] {
        self.accel
    }
    /// [N m] Joint torque.
    pub fn torque(&self) -> &'a [f64] {
        self.torque
    }
    /// Number of samples (>= 2).
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Always false: a validated series has at least two samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Checks `t`: >= 2 samples, finite, strictly increasing.
pub(crate) fn validate_time(t: &[f64]) -> Result<(), ActuatorError> {
    if t.len() < 2 {
        return Err(ActuatorError::TooFewSamples { len: t.len() });
    }
    for (index, &value) in t.iter().enumerate() {
        if !value.is_finite() {
            return Err(ActuatorError::NonFinite {
                field: "t".to_string(),
                index,
                value,
            });
        }
        if index > 0 && value <= t[index - 1] {
            return Err(ActuatorError::TimeNotIncreasing {
                index,
                previous: t[index - 1],
                value,
            });
        }
    }
    Ok(())
}

/// Relative tolerance on window edges: a sample within `WINDOW_TOL * max(1 s, |edge|)` of
/// an edge counts as inside, so windows computed as `k * T_c` catch the sample at `k * T_c`
/// whatever the rounding of either side (1e-9 s is far below any sampling step used).
pub(crate) const WINDOW_TOL: f64 = 1e-9;

/// The index range `[first, last]` (inclusive) of the samples inside `window`.
pub(crate) fn window_indices(
    t: &[f64],
    window: (f64, f64),
) -> Result<(usize, usize), ActuatorError> {
    let (start, end) = window;
    if !(start.is_finite() && end.is_finite() && start < end) {
        return Err(ActuatorError::InvalidWindow { start, end });
    }
    let lo = start - WINDOW_TOL * start.abs().max(1.0);
    let hi = end + WINDOW_TOL * end.abs().max(1.0);
    let first = t.partition_point(|&x| x < lo);
    let stop = t.partition_point(|&x| x <= hi);
    let samples = stop.saturating_sub(first);
    if samples < 2 {
        return Err(ActuatorError::WindowTooShort {
            start,
            end,
            samples,
            t_first: t[0],
            t_last: t[t.len() - 1],
        });
    }
    Ok((first, stop - 1))
}

/// Trapezoidal weight of sample `i` in the integral over samples `first..=last`:
/// half of each adjacent interval that lies inside the range [s].
#[inline]
pub(crate) fn trapezoid_weight(t: &[f64], first: usize, last: usize, i: usize) -> f64 {
    let left = if i > first { t[i] - t[i - 1] } else { 0.0 };
    let right = if i < last { t[i + 1] - t[i] } else { 0.0 };
    0.5 * (left + right)
}

/// `N` joints' series transposed from rows (`&[[f64; N]]`, a simulation output's shape)
/// into owned columns, so that each joint can be viewed as a [`JointSeries`]. The caller
/// names the joints (for messages only); their order is the rows' order.
#[derive(Debug, Clone, PartialEq)]
pub struct JointColumns<const N: usize> {
    t: Vec<f64>,
    /// Indexed `[quantity][joint][sample]`, quantities angle, speed, accel, torque.
    columns: [[Vec<f64>; N]; 4],
}

impl<const N: usize> JointColumns<N> {
    /// Transposes and validates `N`-joint rows: `t` [s] strictly increasing, `angle` [rad],
    /// `speed` [rad/s], `accel` [rad/s^2], `torque` [N m], each with one row per sample;
    /// `labels` names the joints in row order.
    ///
    /// Errors as [`JointSeries::new`]; the field names the joint, e.g. `torque[knee_r]`.
    pub fn from_rows(
        labels: [&str; N],
        t: &[f64],
        angle: &[[f64; N]],
        speed: &[[f64; N]],
        accel: &[[f64; N]],
        torque: &[[f64; N]],
    ) -> Result<Self, ActuatorError> {
        validate_time(t)?;
        let names = [
            ("angle rows", "angle"),
            ("speed rows", "speed"),
            ("accel rows", "accel"),
            ("torque rows", "torque"),
        ];
        let mut columns: [[Vec<f64>; N]; 4] =
            std::array::from_fn(|_| std::array::from_fn(|_| Vec::new()));
        for (q, rows) in [angle, speed, accel, torque].into_iter().enumerate() {
            if rows.len() != t.len() {
                return Err(ActuatorError::LengthMismatch {
                    field: names[q].0,
                    len: rows.len(),
                    expected: t.len(),
                });
            }
            for (j, column) in columns[q].iter_mut().enumerate() {
                column.reserve_exact(rows.len());
                for (index, row) in rows.iter().enumerate() {
                    let value = row[j];
                    if !value.is_finite() {
                        return Err(ActuatorError::NonFinite {
                            field: format!("{}[{}]", names[q].1, labels[j]),
                            index,
                            value,
                        });
                    }
                    column.push(value);
                }
            }
        }
        Ok(JointColumns {
            t: t.to_vec(),
            columns,
        })
    }

    /// The series of joint `j` (0-based, row order; already validated).
    ///
    /// # Panics
    /// If `j >= N`.
    pub fn series(&self, j: usize) -> JointSeries<'_> {
        JointSeries {
            t: &self.t,
            angle: &self.columns[0][j],
            speed: &self.columns[1][j],
            accel: &self.columns[2][j],
            torque: &self.columns[3][j],
        }
    }

    /// [s] Sample times.
    pub fn t(&self) -> &[f64] {
        &self.t
    }
}

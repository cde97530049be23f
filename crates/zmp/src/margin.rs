//! Signed stability margins and their minimum over a motion.

use crate::FootContact;

/// [m] Signed distance from `x` [m] to the nearer end of `interval = (lo, hi)` [m]:
/// `min(x - lo, hi - x)`, positive inside, negative outside, zero on an end.
/// `None` (no support) gives negative infinity.
pub fn signed_margin(x: f64, interval: impl Into<Option<(f64, f64)>>) -> f64 {
    match interval.into() {
        Some((lo, hi)) => (x - lo).min(hi - x),
        None => f64::NEG_INFINITY,
    }
}

/// Minimum signed margin [m] of a motion, overall and per phase.
///
/// A phase that never occurred keeps `+inf`. Double support means both feet touch the
/// ground (standing included), single support exactly one.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MarginReport {
    /// [m] Minimum over every sample.
    pub overall: f64,
    /// [m] Minimum over the single-support samples.
    pub single: f64,
    /// [m] Minimum over the double-support samples (both feet touching).
    pub double: f64,
    /// [s] Time of the overall minimum (the first one), `NaN` when empty.
    pub time_of_min: f64,
    /// Number of samples seen.
    pub samples: usize,
}

impl Default for MarginReport {
    fn default() -> Self {
        MarginReport::new()
    }
}

impl MarginReport {
    /// An empty report: every minimum `+inf`, no samples.
    pub fn new() -> Self {
        MarginReport {
            overall: f64::INFINITY,
            single: f64::INFINITY,
            double: f64::INFINITY,
            time_of_min: f64::NAN,
            samples: 0,
        }
    }

    /// Adds one sample: margin [m] at time `t` [s] with contacts `[right, left]`.
    /// A sample with neither foot touching counts only in `overall`. A NaN margin counts as
    /// negative infinity (a ZMP that does not exist is not stable).
    pub fn add(&mut self, t: f64, margin: f64, contacts: [FootContact; 2]) {
        let m = if margin.is_nan() {
            f64::NEG_INFINITY
        } else {
            margin
        };
        self.samples += 1;
        if m < self.overall {
            self.overall = m;
            self.time_of_min = t;
        }
        match (contacts[0].touches(), contacts[1].touches()) {
            (true, true) => self.double = self.double.min(m),
            (true, false) | (false, true) => self.single = self.single.min(m),
            (false, false) => {}
        }
    }

    /// The report of `(t [s], margin [m], contacts)` samples.
    pub fn from_samples(samples: impl IntoIterator<Item = (f64, f64, [FootContact; 2])>) -> Self {
        let mut r = MarginReport::new();
        for (t, m, c) in samples {
            r.add(t, m, c);
        }
        r
    }
}

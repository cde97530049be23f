//! Errors of walkspec-spline.

/// Everything that can go wrong when building or batch-evaluating a [`crate::CubicSpline`].
///
/// Evaluation at a single time never fails: a non-finite time gives NaN.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SplineError {
    /// Fewer than two knots were given.
    #[error("knots has {found} entries: a cubic spline needs at least 2 knots")]
    TooFewKnots {
        /// Number of knots given.
        found: usize,
    },
    /// Two arrays that must have the same length do not.
    #[error("{array} has {found} entries, expected {expected} (one per {per})")]
    LengthMismatch {
        /// Name of the array whose length is wrong (`values`, `values_out`, `d1`, `d2`).
        array: &'static str,
        /// Length it must have.
        expected: usize,
        /// Length it has.
        found: usize,
        /// What each entry corresponds to (`knot`, `time`).
        per: &'static str,
    },
    /// The knots are not strictly increasing.
    #[error(
        "knots must be strictly increasing: knots[{index}] = {value} is not greater than knots[{}] = {previous}",
        index - 1
    )]
    NotIncreasing {
        /// Index of the first knot that is not greater than its predecessor (at least 1).
        index: usize,
        /// \[t\] the knot before it, `knots[index - 1]`.
        previous: f64,
        /// \[t\] the offending knot, `knots[index]`.
        value: f64,
    },
    /// An input array holds NaN or an infinity.
    #[error("{array}[{index}] = {value} is not finite: every entry must be a finite number")]
    NonFinite {
        /// Which array (`knots` or `values`).
        array: &'static str,
        /// Index of the offending entry.
        index: usize,
        /// The offending entry.
        value: f64,
    },
    /// A boundary value (end slope or end second derivative) is NaN or infinite.
    #[error("{end} boundary {kind} = {value} is not finite: it must be a finite number")]
    NonFiniteBoundary {
        /// Which end (`start` or `end`).
        end: &'static str,
        /// Which condition (`slope` or `curvature`).
        kind: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The inputs are finite but the spline's coefficients are not (knot spacing, value
    /// differences or end conditions beyond the range of f64).
    #[error(
        "second derivative at knot {index} = {value} is not finite: knot spacing, value differences or end conditions overflow f64"
    )]
    Overflow {
        /// Knot index at which a non-finite coefficient appeared.
        index: usize,
        /// The non-finite coefficient.
        value: f64,
    },
    /// A linear combination of splines was asked for splines on different knots (or of no
    /// spline at all).
    #[error(
        "spline {index} of a linear combination has other knots than spline 0: a combination needs splines on the same knots"
    )]
    KnotsDiffer {
        /// Index of the first spline whose knots differ (0: no spline given).
        index: usize,
    },
}

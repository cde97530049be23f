//! Errors of walkspec-reaction.

use walkspec_spline::SplineError;

/// Everything that can go wrong in walkspec-reaction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReactionError {
    /// A setting holds a value outside its allowed range.
    #[error("field `{field}` = {value} is invalid: must be {allowed}")]
    InvalidField {
        /// Name of the setting, e.g. `ramp`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A correction spline could not be built (only with extreme inputs).
    #[error("ground correction spline: {0}")]
    Spline(#[from] SplineError),
}

impl ReactionError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: f64,
        allowed: impl Into<String>,
    ) -> Self {
        ReactionError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

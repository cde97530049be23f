//! Errors of walkspec-actuator.

/// Everything that can go wrong in walkspec-actuator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ActuatorError {
    /// A series has fewer than two samples.
    #[error("series `t` has {len} samples: must have >= 2")]
    TooFewSamples {
        /// Number of samples found.
        len: usize,
    },
    /// A series' length differs from the length of `t`.
    #[error("series `{field}` has {len} samples: must have {expected} (the length of `t`)")]
    LengthMismatch {
        /// Which series, e.g. `torque` or `torque rows`.
        field: &'static str,
        /// Its length.
        len: usize,
        /// The length of `t`.
        expected: usize,
    },
    /// A sample is NaN or infinite.
    #[error("series `{field}`[{index}] = {value} is invalid: must be finite")]
    NonFinite {
        /// Which series, e.g. `speed`, or `speed[knee_r]` for six-joint rows.
        field: String,
        /// Index of the sample.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Time does not strictly increase.
    #[error(
        "series `t`[{index}] = {value} s is invalid: must be > t[{}] = {previous} s (strictly increasing)",
        index - 1
    )]
    TimeNotIncreasing {
        /// Index of the first sample not later than its predecessor (>= 1).
        index: usize,
        /// [s] The predecessor's time.
        previous: f64,
        /// [s] The offending time.
        value: f64,
    },
    /// A time window is not finite or not increasing.
    #[error("window [{start}, {end}] s is invalid: must be finite with start < end")]
    InvalidWindow {
        /// [s] Start of the window.
        start: f64,
        /// [s] End of the window.
        end: f64,
    },
    /// A time window holds fewer than two samples of the series.
    #[error(
        "window [{start}, {end}] s holds {samples} samples of the series (t in [{t_first}, {t_last}] s): must hold >= 2"
    )]
    WindowTooShort {
        /// [s] Start of the window.
        start: f64,
        /// [s] End of the window.
        end: f64,
        /// Number of samples inside.
        samples: usize,
        /// [s] First time of the series.
        t_first: f64,
        /// [s] Last time of the series.
        t_last: f64,
    },
    /// A scalar argument is outside its allowed range.
    #[error("argument `{field}` = {value} is invalid: must be {allowed}")]
    InvalidArgument {
        /// Name of the argument, e.g. `step_period`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A motor field holds a value outside its allowed range.
    #[error("motor `{motor}`: field `{field}` = {value} is invalid: must be {allowed}")]
    InvalidMotor {
        /// The motor's name (or `motors[i]` when the name itself is bad).
        motor: String,
        /// The field, e.g. `gear_efficiency` or `gear_ratios.min`.
        field: &'static str,
        /// The offending value (NaN for a bad name).
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A motor lacks an optional field a computation needs.
    #[error("motor `{motor}` has no `{field}`: {needed_for} needs it (add it to the motor file)")]
    MissingMotorField {
        /// The motor's name.
        motor: String,
        /// The missing field, e.g. `torque_constant`.
        field: &'static str,
        /// What needs it, e.g. `the electrical energy`.
        needed_for: &'static str,
    },
    /// Two motors of one catalogue share a name.
    #[error(
        "motor name `{name}` appears at motors[{first}] and motors[{second}]: names must be unique"
    )]
    DuplicateMotor {
        /// The repeated name.
        name: String,
        /// Index of its first occurrence.
        first: usize,
        /// Index of its second occurrence.
        second: usize,
    },
    /// A RON document could not be parsed (syntax, wrong type, unknown or missing field).
    #[error("line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line of the error in the document.
        line: usize,
        /// 1-based column of the error in the document.
        column: usize,
        /// What the parser expected or found.
        message: String,
    },
}

impl ActuatorError {
    /// Converts a RON parse error into [`ActuatorError::Parse`] with its line and column.
    pub(crate) fn from_ron(err: &ron::error::SpannedError) -> Self {
        ActuatorError::Parse {
            line: err.span.start.line,
            column: err.span.start.col,
            message: err.code.to_string(),
        }
    }
}

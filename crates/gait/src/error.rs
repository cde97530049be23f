//! Errors of walkspec-gait.

use walkspec_spline::SplineError;

/// Everything that can go wrong in walkspec-gait.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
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
    /// A field holds a value outside its allowed range.
    #[error("field `{field}` = {value} is invalid: must be {allowed}")]
    InvalidField {
        /// Name of the field as written in the file, e.g. `T_d` or `search.x_sd.0`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words, e.g. `in (0, T_c = 0.9) s`.
        allowed: String,
    },
    /// A name given to [`crate::WalkParams::set`] that is not a numeric walk field.
    #[error("unknown walk parameter `{name}`; allowed: {allowed}")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The numeric walk-file fields, comma-separated.
        allowed: String,
    },
    /// Two or more fields break a relation that must hold between them.
    #[error("fields {fields} break the relation {relation}: {detail}")]
    Relation {
        /// The fields involved, e.g. `T_d, T_o`.
        fields: String,
        /// The relation, e.g. `T_d < T_o < T_c`.
        relation: String,
        /// The values found.
        detail: String,
    },
    /// The hip height cannot be reached by the legs whatever the hip x.
    #[error(
        "hip height unreachable (fields H_hmin = {h_hmin} m, H_hmax = {h_hmax} m): at t = {time:.4} s the hip at z = {hip_z:.4} m is at least {distance:.4} m from the {side} ankle, more than the leg length {leg_length:.4} m (thigh + shin)"
    )]
    Unreachable {
        /// [s] Time of the worst violation.
        time: f64,
        /// Which ankle (`right` or `left`) is too far.
        side: &'static str,
        /// [m] Hip height at that time.
        hip_z: f64,
        /// [m] The smallest hip-ankle distance any hip x gives (for both legs at once).
        distance: f64,
        /// [m] Thigh plus shin length.
        leg_length: f64,
        /// [m] H_hmin of the walk.
        h_hmin: f64,
        /// [m] H_hmax of the walk.
        h_hmax: f64,
    },
    /// A hip trajectory `(x_sd, x_ed)` cannot be followed: a leg cannot reach, or the ZMP
    /// does not exist.
    #[error("x_sd = {x_sd} m, x_ed = {x_ed} m is infeasible: at t = {time:.4} s {reason}")]
    Infeasible {
        /// [m] Distance from the hip back to the stance ankle at the start of single support.
        x_sd: f64,
        /// [m] Distance from the stance ankle back to the hip at the end of single support.
        x_ed: f64,
        /// [s] First time where it fails.
        time: f64,
        /// Why (the kinematics or ZMP error message).
        reason: String,
    },
    /// No candidate of the `(x_sd, x_ed)` search was feasible.
    #[error(
        "no feasible (x_sd, x_ed) in search.x_sd = ({:.4}, {:.4}) m, search.x_ed = ({:.4}, {:.4}) m after {tried} candidates: {reason}", x_sd.0, x_sd.1, x_ed.0, x_ed.1
    )]
    NoFeasibleCandidate {
        /// [m] The x_sd search range.
        x_sd: (f64, f64),
        /// [m] The x_ed search range.
        x_ed: (f64, f64),
        /// How many candidates were tried.
        tried: usize,
        /// Why the central candidate failed.
        reason: String,
    },
    /// No candidate of the start's or the stop's knot search was feasible.
    #[error(
        "no feasible {which} of the walk: every hip knot in search.transition = ({:.4}, {:.4}) m fails after {tried} candidates: {reason}", range.0, range.1
    )]
    NoFeasibleTransition {
        /// `start` or `stop`.
        which: &'static str,
        /// [m] The range searched for each of the two knots.
        range: (f64, f64),
        /// How many candidates were tried (all searches).
        tried: usize,
        /// Why the central candidate failed.
        reason: String,
    },
    /// [`crate::highest_hip`] found no hip height meeting its conditions.
    #[error("highest_hip: {reason}")]
    NoHipHeight {
        /// What failed, with the numbers.
        reason: String,
    },
    /// The linear system fixing a spline's free knot values is singular: its conditions are
    /// not independent (only with degenerate knots or conditions).
    #[error("singular {size}x{size} system for a spline's free knot values: {reason}")]
    SingularSystem {
        /// Number of unknowns (free knot values).
        size: usize,
        /// What the factorization found, with the numbers.
        reason: String,
    },
    /// A trajectory spline could not be built (only with inputs that passed validation but
    /// are numerically extreme).
    #[error("trajectory spline: {0}")]
    Spline(#[from] SplineError),
}

impl GaitError {
    /// Builds a [`GaitError::InvalidField`].
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: f64,
        allowed: impl Into<String>,
    ) -> Self {
        GaitError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

//! Errors of walkspec-model.

/// Everything that can go wrong in walkspec-model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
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
        /// Dotted path of the field, e.g. `thigh.mass`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words, e.g. `finite and > 0 kg`.
        allowed: String,
    },
    /// A leg cannot reach the requested ankle position from the requested hip position.
    #[error(
        "{side} leg cannot reach: hip-ankle distance {distance:.6} m, reachable range [{min_reach:.6}, {max_reach:.6}] m (thigh + shin = {leg_length:.6} m)"
    )]
    Unreachable {
        /// Which leg (`right` or `left`, or `leg` when not known).
        side: &'static str,
        /// [m] distance from the hip point to the ankle joint that was asked for.
        distance: f64,
        /// [m] shortest reachable hip-ankle distance, |l_th - l_sh|.
        min_reach: f64,
        /// [m] longest reachable hip-ankle distance, l_th + l_sh.
        max_reach: f64,
        /// [m] thigh plus shin length.
        leg_length: f64,
    },
    /// The leg is at (or within round-off of) a kinematic singularity: stretched
    /// (hip-ankle distance within 1e-12 m of thigh + shin), folded, or with a position
    /// Jacobian whose reciprocal condition number is below 1e-5. The joint angles exist but
    /// the joint speeds and accelerations are ill-defined, so none are returned.
    #[error(
        "leg singular (knee stretched or folded): hip-ankle distance {distance:.12} m, joint speeds undefined; keep the knee bent by more than about 2e-5 rad"
    )]
    Singular {
        /// [m] distance from the hip point to the ankle joint that was asked for.
        distance: f64,
    },
    /// A URDF document does not describe a planar seven-link biped (or is not URDF); the
    /// message names the link or joint.
    #[error("URDF: {message}")]
    Urdf {
        /// What is wrong, and where.
        message: String,
    },
    /// An input to a kinematics function was not finite.
    #[error("non-finite input: {what}")]
    NonFinite {
        /// Which input, e.g. `hip.x`.
        what: &'static str,
    },
}

impl ModelError {
    /// Builds an [`ModelError::InvalidField`].
    pub fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        ModelError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// Converts a RON parse error into [`ModelError::Parse`] with its line and column.
    pub fn from_ron(err: &ron::error::SpannedError) -> Self {
        ModelError::Parse {
            line: err.span.start.line,
            column: err.span.start.col,
            message: err.code.to_string(),
        }
    }
}

//! Errors of walkspec-dynamics: configuration (ground, simulation parameters), integration
//! failures and divergence of a simulation.

use std::fmt;
use walkspec_model::{NQ, NV};

/// A snapshot of the simulated state, carried by [`DynamicsError::Diverged`] so the caller
/// sees where the simulation went wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateSnapshot {
    /// [m, m, rad, rad x 6] Generalized coordinates
    /// `[x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    pub q: [f64; NQ],
    /// [m/s, m/s, rad/s, rad/s x 6] Generalized velocities, same order as `q`.
    pub v: [f64; NV],
}

impl fmt::Display for StateSnapshot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "q = [")?;
        for (i, x) in self.q.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{x:.6}")?;
        }
        write!(f, "], v = [")?;
        for (i, x) in self.v.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{x:.6}")?;
        }
        write!(f, "]")
    }
}

/// Everything that can go wrong in walkspec-dynamics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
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
    /// A field or argument holds a value outside its allowed range.
    #[error("field `{field}` = {value} is invalid: must be {allowed}")]
    InvalidField {
        /// Dotted path of the field or the argument name, e.g. `normal.youngs_modulus`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words, e.g. `finite and > 0 Pa`.
        allowed: String,
    },
    /// The simulation diverged: a non-finite state, a penetration or a base speed beyond its
    /// guard. No output sample after `time` was written.
    #[error("simulation diverged at t = {time:.6} s: {reason}; {state}")]
    Diverged {
        /// [s] Simulated time of the last state checked.
        time: f64,
        /// What was detected, with the value and the guard.
        reason: String,
        /// The state at `time` (may hold non-finite entries); boxed to keep the error small.
        state: Box<StateSnapshot>,
    },
    /// The adaptive integrator needed a step below its lower bound to meet its tolerance.
    #[error(
        "adaptive step {step:e} s at t = {time:.6} s is below the minimum step {min_step:e} s (tolerance not met)"
    )]
    StepTooSmall {
        /// [s] Simulated time where the step failed.
        time: f64,
        /// [s] The step the error control asked for.
        step: f64,
        /// [s] The configured lower bound `SimParams::dt_min`.
        min_step: f64,
    },
    /// No base height makes the robot stand: the bisection's bracket does not hold the weight.
    #[error("no static base height: {reason}")]
    NoStaticHeight {
        /// Why, with the numbers.
        reason: String,
    },
}

impl DynamicsError {
    /// Builds a [`DynamicsError::InvalidField`].
    pub fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        DynamicsError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// Converts a RON parse error into [`DynamicsError::Parse`] with its line and column.
    pub fn from_ron(err: &ron::error::SpannedError) -> Self {
        DynamicsError::Parse {
            line: err.span.start.line,
            column: err.span.start.col,
            message: err.code.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_send_sync_static() {
        fn check<T: Send + Sync + 'static>() {}
        check::<DynamicsError>();
    }

    #[test]
    fn diverged_display_shows_time_and_state() {
        let e = DynamicsError::Diverged {
            time: 0.125,
            reason: "penetration 0.06 m beyond guard 0.05 m".into(),
            state: Box::new(StateSnapshot {
                q: [1.0; 9],
                v: [f64::NAN; 9],
            }),
        };
        let s = e.to_string();
        assert!(s.contains("t = 0.125000 s"), "{s}");
        assert!(s.contains("q = [1.000000"), "{s}");
        assert!(s.contains("NaN"), "{s}");
        assert!(!s.ends_with('.'));
    }
}

//! Errors of walkspec-pipeline: the stage that failed, with the inner crate's error.
//!
//! The inner error is kept as a field named `error` (not `source`) and printed inside the
//! message, so `to_string()` alone tells the whole story (sweep outcomes store it as text)
//! and error-chain printers do not repeat it.

use walkspec_actuator::ActuatorError;
use walkspec_dynamics::DynamicsError;
use walkspec_gait::GaitError;
use walkspec_reaction::ReactionError;

/// A pipeline stage that can fail, for [`PipelineError`]'s context.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Planning the walk (`walkspec_gait::plan`).
    Plan,
    /// Raising the hip to the highest reachable height (`walkspec_gait::highest_hip`).
    HighestHip,
    /// Settling the initial standing pose (the dynamics static-height helper).
    Settle,
    /// Building the ground-compensated joint reference (`walkspec_reaction`).
    Reference,
    /// The motion-driven simulation.
    Simulate,
    /// The inverse-dynamics estimate.
    Estimate,
    /// Extracting the actuator specifications.
    Specs,
    /// The torque-driven actuator check.
    Check,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stage::Plan => "planning the walk",
            Stage::HighestHip => "finding the highest hip",
            Stage::Settle => "settling the standing pose",
            Stage::Reference => "ground-compensated joint reference",
            Stage::Simulate => "motion-driven simulation",
            Stage::Estimate => "inverse-dynamics estimate",
            Stage::Specs => "actuator specifications",
            Stage::Check => "torque-driven actuator check",
        })
    }
}

/// Everything that can go wrong in walkspec-pipeline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// The gait planner failed (unreachable pose, no feasible search candidate, bad params).
    #[error("{stage}: {error}")]
    Gait {
        /// Which stage called the planner.
        stage: Stage,
        /// The planner's error (boxed: keeps `Result<_, PipelineError>` small).
        error: Box<GaitError>,
    },
    /// The dynamics failed (divergence, step too small, no static height, bad ground).
    #[error("{stage}: {error}")]
    Dynamics {
        /// Which stage called the dynamics.
        stage: Stage,
        /// The dynamics' error (boxed: it carries a state snapshot).
        error: Box<DynamicsError>,
    },
    /// The planned reaction or the ground-compensated reference failed (bad settings).
    #[error("{stage}: {error}")]
    Reaction {
        /// Which stage called the reaction crate.
        stage: Stage,
        /// The reaction crate's error.
        error: Box<ReactionError>,
    },
    /// The specification arithmetic failed (window too short, non-finite sample).
    #[error("{stage}: {error}")]
    Actuator {
        /// Which stage called the actuator crate.
        stage: Stage,
        /// The actuator crate's error (boxed, as the others).
        error: Box<ActuatorError>,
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
    /// A field or argument holds a value outside its allowed range.
    #[error("field `{field}` = {value} is invalid: must be {allowed}")]
    InvalidField {
        /// Dotted path of the field or the argument name, e.g. `limits[2].peak_torque`.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A sweep series has no points.
    #[error("sweep `{sweep}`: series `{series}` has no points: give at least one")]
    EmptySeries {
        /// The sweep's name.
        sweep: String,
        /// The series' label.
        series: String,
    },
    /// A sweep lists no series or no hip modes.
    #[error("sweep `{sweep}`: `{field}` is empty: give at least one")]
    EmptySweep {
        /// The sweep's name.
        sweep: String,
        /// `series` or `hip`.
        field: &'static str,
    },
    /// A sweep point names a parameter that is not a numeric walk parameter.
    #[error(
        "sweep `{sweep}`, series `{series}`, point {point}: unknown parameter `{parameter}`; allowed: {allowed}"
    )]
    UnknownParameter {
        /// The sweep's name.
        sweep: String,
        /// The series' label (`set` for the sweep-wide overrides).
        series: String,
        /// 0-based index of the point in its series.
        point: usize,
        /// The name given.
        parameter: String,
        /// The numeric walk parameters, comma-separated.
        allowed: String,
    },
    /// A sweep point's value is not usable for its parameter.
    #[error(
        "sweep `{sweep}`, series `{series}`, point {point}: parameter `{parameter}` = {value} is invalid: {reason}"
    )]
    InvalidParameter {
        /// The sweep's name.
        sweep: String,
        /// The series' label (`set` for the sweep-wide overrides).
        series: String,
        /// 0-based index of the point in its series.
        point: usize,
        /// The parameter.
        parameter: String,
        /// The value given.
        value: f64,
        /// Why it is rejected (non-finite, not an integer, or the walk's validation message).
        reason: String,
    },
    /// The motion-driven simulation fell: the free trunk pitched away from the plan.
    #[error(
        "the simulated robot fell: trunk pitch {pitch:.3} rad off the plan at t = {time:.3} s (limit {limit} rad)"
    )]
    Fell {
        /// [rad] Largest |phi_b - phi_h|.
        pitch: f64,
        /// [s] When it occurred.
        time: f64,
        /// [rad] The limit.
        limit: f64,
    },
    /// A densified series needs the same parameters in its first and last point.
    #[error(
        "sweep `{sweep}`, series `{series}`: dense interpolation needs the same parameters in the first and last point, found [{first}] and [{last}]"
    )]
    DenseMismatch {
        /// The sweep's name.
        sweep: String,
        /// The series' label.
        series: String,
        /// The first point's parameter names.
        first: String,
        /// The last point's parameter names.
        last: String,
    },
}

impl PipelineError {
    /// Converts a RON parse error into [`PipelineError::Parse`] with its line and column.
    pub fn from_ron(err: &ron::error::SpannedError) -> Self {
        PipelineError::Parse {
            line: err.span.start.line,
            column: err.span.start.col,
            message: err.code.to_string(),
        }
    }

    /// Builds a [`PipelineError::InvalidField`].
    pub fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        PipelineError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    pub(crate) fn gait(stage: Stage) -> impl FnOnce(GaitError) -> PipelineError {
        move |error| PipelineError::Gait {
            stage,
            error: Box::new(error),
        }
    }

    pub(crate) fn dynamics(stage: Stage) -> impl FnOnce(DynamicsError) -> PipelineError {
        move |error| PipelineError::Dynamics {
            stage,
            error: Box::new(error),
        }
    }

    pub(crate) fn reaction(stage: Stage) -> impl FnOnce(ReactionError) -> PipelineError {
        move |error| PipelineError::Reaction {
            stage,
            error: Box::new(error),
        }
    }

    pub(crate) fn actuator(stage: Stage) -> impl FnOnce(ActuatorError) -> PipelineError {
        move |error| PipelineError::Actuator {
            stage,
            error: Box::new(error),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_send_sync_static() {
        fn check<T: Send + Sync + 'static>() {}
        check::<PipelineError>();
    }

    #[test]
    fn messages_name_the_context_without_final_period() {
        let e = PipelineError::UnknownParameter {
            sweep: "fig7".into(),
            series: "clearance".into(),
            point: 2,
            parameter: "H_a0".into(),
            allowed: "H_ao, T_c".into(),
        };
        let s = e.to_string();
        assert_eq!(
            s,
            "sweep `fig7`, series `clearance`, point 2: unknown parameter `H_a0`; allowed: H_ao, T_c"
        );
        let e = PipelineError::invalid("limits[1].peak_torque", -1.0, "finite and > 0 N m");
        assert!(!e.to_string().ends_with('.'));
    }
}

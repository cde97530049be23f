//! The one error shape of every route: `{"error": "<message>", "field": "<field or null>"}`
//! with its HTTP status.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use walkspec_gait::GaitError;

/// An error answer: its status, the message and the walk field it is about, if any.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct ApiError {
    pub(crate) status: StatusCode,
    pub(crate) message: String,
    pub(crate) field: Option<String>,
}

#[derive(Serialize)]
struct Body<'a> {
    error: &'a str,
    field: Option<&'a str>,
}

impl ApiError {
    /// 400 with `message`, about `field` (a walk-file name such as `T_d` or `search.grid`, or
    /// a top-level key of the body such as `simulate`).
    pub(crate) fn bad(message: impl Into<String>, field: Option<String>) -> ApiError {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
            field,
        }
    }

    /// 404: no such route or asset.
    pub(crate) fn not_found(message: impl Into<String>) -> ApiError {
        ApiError {
            status: StatusCode::NOT_FOUND,
            message: message.into(),
            field: None,
        }
    }

    /// 503: the computation took longer than the time limit.
    pub(crate) fn timeout(seconds: f64) -> ApiError {
        ApiError {
            status: StatusCode::SERVICE_UNAVAILABLE,
            message: format!(
                "the computation took longer than the server's time limit of {seconds} s; try a shorter walk (fewer steps, lower sample_rate) or simulate: false"
            ),
            field: None,
        }
    }

    /// 500: a computation failed after its input was accepted (e.g. the planner found no
    /// feasible hip motion is a 400, but a crashed worker is this).
    pub(crate) fn internal(message: impl Into<String>) -> ApiError {
        ApiError {
            status: StatusCode::INTERNAL_SERVER_ERROR,
            message: message.into(),
            field: None,
        }
    }

    /// 400 for a walk the planner or validation rejects, naming the field the error names.
    pub(crate) fn gait(prefix: &str, e: &GaitError) -> ApiError {
        let field = match e {
            GaitError::InvalidField { field, .. } => Some(field.clone()),
            GaitError::Relation { fields, .. } => Some(fields.clone()),
            GaitError::Unreachable { .. } => Some("H_hmin, H_hmax".to_string()),
            GaitError::NoFeasibleCandidate { .. } => Some("search".to_string()),
            GaitError::NoFeasibleTransition { .. } => Some("search.transition".to_string()),
            _ => None,
        };
        ApiError::bad(format!("{prefix}{e}"), field)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = Body {
            error: &self.message,
            field: self.field.as_deref(),
        };
        (self.status, axum::Json(body)).into_response()
    }
}

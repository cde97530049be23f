//! The routes: the page, its assets and the three API calls, with the body and time limits,
//! JSON 404 and 405 answers, and every computation on a blocking thread.

use std::time::Duration;

use axum::Router;
use axum::body::{Body, to_bytes};
use axum::extract::{Path, State};
use axum::http::{Method, Uri, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use serde::Serialize;

use crate::assets;
use crate::config::{ServeState, Shared};
use crate::defaults::defaults;
use crate::error::ApiError;
use crate::request::{Route, WalkRequest, parse};

/// The server's routes on `state` (what [`crate::serve`] serves; tests call it too).
///
/// `GET /`, `GET /assets/{name}`, `GET /api/defaults`, `POST /api/plan`, `POST /api/specs`;
/// anything else is a JSON 404, a known path with another method a JSON 405.
pub fn router(state: ServeState) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/assets/{name}", get(asset))
        .route("/api/defaults", get(api_defaults))
        .route("/api/plan", axum::routing::post(api_plan))
        .route("/api/specs", axum::routing::post(api_specs))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .with_state(state)
}

async fn index() -> Response {
    (
        [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
        assets::INDEX_HTML,
    )
        .into_response()
}

async fn asset(Path(name): Path<String>) -> Response {
    match assets::asset(&name) {
        Some((ty, text)) => ([(header::CONTENT_TYPE, ty)], text).into_response(),
        None => ApiError::not_found(format!(
            "no asset `{name}`; the assets are {}",
            assets::names().join(", ")
        ))
        .into_response(),
    }
}

async fn not_found(uri: Uri) -> Response {
    ApiError::not_found(format!(
        "no such path `{}`; the API is GET /api/defaults, POST /api/plan, POST /api/specs",
        uri.path()
    ))
    .into_response()
}

async fn method_not_allowed(method: Method, uri: Uri) -> Response {
    let allowed = match uri.path() {
        "/api/plan" | "/api/specs" => "POST",
        _ => "GET",
    };
    let mut e = ApiError::bad(
        format!(
            "method {method} is not allowed on `{}`; use {allowed}",
            uri.path()
        ),
        None,
    );
    e.status = axum::http::StatusCode::METHOD_NOT_ALLOWED;
    let mut response = e.into_response();
    response
        .headers_mut()
        .insert(header::ALLOW, header::HeaderValue::from_static(allowed));
    response
}

async fn api_defaults(State(state): State<ServeState>) -> Response {
    axum::Json(defaults(&state.inner)).into_response()
}

async fn api_plan(State(state): State<ServeState>, body: Body) -> Response {
    respond(state, body, Route::Plan, |shared, req| {
        let pattern = crate::plan::plan(&shared.robot, &req.walk)?;
        Ok(crate::plan::answer(&shared.robot, &pattern))
    })
    .await
}

async fn api_specs(State(state): State<ServeState>, body: Body) -> Response {
    respond(state, body, Route::Specs, |shared, req| {
        crate::specs::answer(shared, req.walk, req.simulate)
    })
    .await
}

/// Reads the body within the size limit, parses it for `route`, runs `work` on a blocking
/// thread within the time limit and answers its result as JSON.
async fn respond<T, F>(state: ServeState, body: Body, route: Route, work: F) -> Response
where
    T: Serialize + Send + 'static,
    F: FnOnce(&Shared, WalkRequest) -> Result<T, ApiError> + Send + 'static,
{
    let limits = state.inner.limits;
    let bytes = match to_bytes(body, limits.body_bytes).await {
        Ok(b) => b,
        Err(_) => {
            return ApiError::bad(
                format!(
                    "the request body is larger than the limit of {} bytes ({} KiB)",
                    limits.body_bytes,
                    limits.body_bytes as f64 / 1024.0
                ),
                None,
            )
            .into_response();
        }
    };
    let shared = state.inner.clone();
    // Wait for a computation slot, then compute on a blocking thread that holds the slot to
    // its end (even past the time limit): at most `limits.computations` run at once.
    let job = async move {
        let slot = shared.slots.clone().acquire_owned().await;
        tokio::task::spawn_blocking(move || {
            let _slot = slot;
            let req = parse(&bytes, route, &shared.robot, &shared.limits)?;
            let answer = work(&shared, req)?;
            // Serialized here too: a long answer's JSON is work the event loop should not do.
            serde_json::to_vec(&answer)
                .map_err(|e| ApiError::internal(format!("cannot write the answer: {e}")))
        })
        .await
    };
    match tokio::time::timeout(limits.request_time, job).await {
        Ok(Ok(Ok(json))) => ([(header::CONTENT_TYPE, "application/json")], json).into_response(),
        Ok(Ok(Err(e))) => e.into_response(),
        Ok(Err(join)) => {
            ApiError::internal(format!("the computation failed: {join}")).into_response()
        }
        Err(_) => ApiError::timeout(seconds(limits.request_time)).into_response(),
    }
}

fn seconds(d: Duration) -> f64 {
    d.as_secs_f64()
}

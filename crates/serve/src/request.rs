//! Request bodies: JSON text to a validated walk (and the `simulate` flag), with the field
//! every rejection is about.
//!
//! A walk is given by the walk file's field names (`D_s`, `T_c`, `search`, `heel_toe`, ...);
//! the fields given replace the bundled walk's at the top level (a nested object such as
//! `search` is replaced whole, its missing fields taking their own defaults, as in a walk
//! file), then the result is deserialized (unknown field, wrong type: 400) and validated for
//! the robot (`WalkParams::validate`: 400 with its message).

use serde_json::{Map, Value};
use walkspec_gait::{HeelToe, WalkParams};
use walkspec_model::Biped;

use crate::config::Limits;
use crate::error::ApiError;

/// A parsed request: the walk and, for `/api/specs`, whether to simulate.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WalkRequest {
    pub(crate) walk: WalkParams,
    pub(crate) simulate: bool,
}

/// Which route's body: the keys it takes besides `walk`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Route {
    /// `/api/plan`: `{"walk": {...}}`.
    Plan,
    /// `/api/specs`: `{"walk": {...}, "simulate": bool}`.
    Specs,
}

/// The walk-file field names a request's `walk` may hold (every field of [`WalkParams`],
/// optional ones included).
pub(crate) fn walk_fields() -> Vec<String> {
    let mut full = WalkParams::huang1999();
    full.heel_toe = Some(HeelToe::default_for(full.double_support));
    match serde_json::to_value(&full) {
        Ok(Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// The bundled walk as walk-file JSON (what missing fields take).
pub(crate) fn default_walk_json() -> Map<String, Value> {
    match serde_json::to_value(WalkParams::huang1999()) {
        Ok(Value::Object(m)) => m,
        _ => Map::new(),
    }
}

/// Parses and validates a body of `route` for `robot`.
pub(crate) fn parse(
    bytes: &[u8],
    route: Route,
    robot: &Biped,
    limits: &Limits,
) -> Result<WalkRequest, ApiError> {
    let value: Value = serde_json::from_slice(bytes)
        .map_err(|e| ApiError::bad(format!("the request body is not JSON: {e}"), None))?;
    let Value::Object(mut body) = value else {
        return Err(ApiError::bad(
            format!(
                "the request body must be a JSON object such as {{\"walk\": {{\"D_s\": 0.5}}}}, not {}",
                kind(&value)
            ),
            None,
        ));
    };
    let allowed: &[&str] = match route {
        Route::Plan => &["walk"],
        Route::Specs => &["walk", "simulate"],
    };
    if let Some(key) = body.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(ApiError::bad(
            format!(
                "unknown field `{key}` in the request body; allowed: {}",
                allowed.join(", ")
            ),
            Some(key.clone()),
        ));
    }
    let simulate = match body.remove("simulate") {
        None | Some(Value::Null) => false,
        Some(Value::Bool(b)) => b,
        Some(other) => {
            return Err(ApiError::bad(
                format!("`simulate` must be true or false, not {}", kind(&other)),
                Some("simulate".into()),
            ));
        }
    };
    let given = match body.remove("walk") {
        None | Some(Value::Null) => Map::new(),
        Some(Value::Object(m)) => m,
        Some(other) => {
            return Err(ApiError::bad(
                format!(
                    "`walk` must be an object of walk-file fields, not {}",
                    kind(&other)
                ),
                Some("walk".into()),
            ));
        }
    };
    let walk = merge(given)?;
    walk.validate(robot)
        .map_err(|e| ApiError::gait("invalid walk: ", &e))?;
    if walk.steps > limits.max_steps {
        return Err(ApiError::bad(
            format!(
                "field `steps` = {} is more than this server takes: at most {} (`walkspec specs` \
                 plans longer walks)",
                walk.steps, limits.max_steps
            ),
            Some("steps".into()),
        ));
    }
    if walk.sample_rate > limits.max_sample_rate {
        return Err(ApiError::bad(
            format!(
                "field `sample_rate` = {} Hz is more than this server takes: at most {} Hz",
                walk.sample_rate, limits.max_sample_rate
            ),
            Some("sample_rate".into()),
        ));
    }
    Ok(WalkRequest { walk, simulate })
}

/// The given fields over the bundled walk, deserialized.
fn merge(given: Map<String, Value>) -> Result<WalkParams, ApiError> {
    let fields = walk_fields();
    if let Some(key) = given.keys().find(|k| !fields.contains(k)) {
        return Err(ApiError::bad(
            format!(
                "unknown walk field `{key}`; the walk's fields are {}",
                fields.join(", ")
            ),
            Some(key.clone()),
        ));
    }
    let mut merged = default_walk_json();
    for (k, v) in given {
        merged.insert(k, v);
    }
    serde_path_to_error::deserialize(Value::Object(merged)).map_err(|e| {
        let path = e.path().to_string();
        let field = (path != ".").then(|| path.clone());
        let inner = e.into_inner();
        let message = match &field {
            Some(f) => format!("walk field `{f}`: {inner}"),
            None => format!("walk: {inner}"),
        };
        ApiError::bad(message, field)
    })
}

/// A JSON value's kind, in words.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Biped {
        Biped::huang1999()
    }

    #[test]
    fn missing_fields_take_the_bundled_walk() {
        let r = parse(
            br#"{"walk": {"H_ao": 0.2}}"#,
            Route::Plan,
            &robot(),
            &Limits::default(),
        )
        .unwrap();
        let mut want = WalkParams::huang1999();
        want.apex_height = 0.2;
        assert_eq!(r.walk, want);
        assert!(!r.simulate);
        let r = parse(b"{}", Route::Specs, &robot(), &Limits::default()).unwrap();
        assert_eq!(r.walk, WalkParams::huang1999());
    }

    #[test]
    fn nested_fields_and_heel_toe_are_walk_fields() {
        let body =
            br#"{"walk": {"search": {"grid": 9}, "heel_toe": "Simultaneous"}, "simulate": true}"#;
        let r = parse(body, Route::Specs, &robot(), &Limits::default()).unwrap();
        assert_eq!(r.walk.search.grid, 9);
        assert_eq!(r.walk.heel_toe, Some(HeelToe::Simultaneous));
        assert!(r.simulate);
    }

    #[test]
    fn rejections_name_their_field() {
        let field = |body: &str, route| {
            parse(body.as_bytes(), route, &robot(), &Limits::default())
                .unwrap_err()
                .field
        };
        assert_eq!(field("[1]", Route::Plan), None);
        assert_eq!(
            field(r#"{"walk": {"X": 1}}"#, Route::Plan),
            Some("X".into())
        );
        assert_eq!(
            field(r#"{"simulate": true}"#, Route::Plan),
            Some("simulate".into())
        );
        assert_eq!(
            field(r#"{"walk": {"T_c": "a"}}"#, Route::Plan),
            Some("T_c".into())
        );
        assert_eq!(
            field(r#"{"walk": {"search": {"grid": -1}}}"#, Route::Plan),
            Some("search.grid".into())
        );
        assert_eq!(
            field(r#"{"walk": {"search": {"gird": 3}}}"#, Route::Plan),
            Some("search.gird".into())
        );
        assert_eq!(
            field(r#"{"walk": {"H_ao": 5}}"#, Route::Plan),
            Some("H_ao".into())
        );
        assert_eq!(
            field(r#"{"simulate": 1}"#, Route::Specs),
            Some("simulate".into())
        );
    }
}

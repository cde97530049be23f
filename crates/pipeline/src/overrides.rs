//! Generic overrides of numeric top-level fields of a serde struct, by their serialized names.
//!
//! The struct is serialized to compact RON; its top-level numeric fields (found by parsing that
//! text as a [`ron::Value`]) are the allowed names. A field is set by replacing its value token
//! in the RON text and deserializing the text back, so enums and nested structs of the struct
//! survive unchanged (a round trip through `ron::Value` would lose enum variant names). This
//! stays correct whatever fields the struct gains or loses.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// Why an override could not be applied (mapped to `PipelineError` by the caller).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum OverrideError {
    /// The name is not a numeric top-level field; `allowed` lists the numeric fields.
    Unknown { allowed: Vec<String> },
    /// The value is not finite.
    NonFinite,
    /// The field holds an integer and the value has a fractional part (or is negative).
    NotInteger,
    /// The text did not deserialize back (a value of the wrong kind for the field).
    Rejected { message: String },
    /// The struct could not be serialized at all.
    Serialize { message: String },
}

/// The numeric top-level fields of `value`'s serialized form, sorted by name.
pub(crate) fn numeric_fields<T: Serialize>(value: &T) -> Result<Vec<String>, OverrideError> {
    let text = to_text(value)?;
    numeric_fields_of(&text)
}

fn to_text<T: Serialize>(value: &T) -> Result<String, OverrideError> {
    ron::to_string(value).map_err(|e| OverrideError::Serialize {
        message: e.to_string(),
    })
}

fn numeric_fields_of(text: &str) -> Result<Vec<String>, OverrideError> {
    let parsed: ron::Value = ron::from_str(text).map_err(|e| OverrideError::Serialize {
        message: e.to_string(),
    })?;
    let mut names = Vec::new();
    if let ron::Value::Map(map) = parsed {
        for (k, v) in map.iter() {
            if let (ron::Value::String(name), ron::Value::Number(_)) = (k, v) {
                names.push(name.clone());
            }
        }
    }
    names.sort();
    Ok(names)
}

/// Returns a copy of `base` with the numeric top-level fields named in `overrides` set to the
/// given values, applied in order. `deserialize` turns the edited RON text back into `T`
/// (use it to run the type's own validation too).
pub(crate) fn apply<T, F>(
    base: &T,
    overrides: &[(String, f64)],
    deserialize: F,
) -> Result<T, (String, OverrideError)>
where
    T: Serialize + DeserializeOwned,
    F: Fn(&str) -> Result<T, String>,
{
    let mut text = to_text(base).map_err(|e| (String::new(), e))?;
    let allowed = numeric_fields_of(&text).map_err(|e| (String::new(), e))?;
    for (name, value) in overrides {
        if !allowed.iter().any(|a| a == name) {
            return Err((
                name.clone(),
                OverrideError::Unknown {
                    allowed: allowed.clone(),
                },
            ));
        }
        if !value.is_finite() {
            return Err((name.clone(), OverrideError::NonFinite));
        }
        text = replace_field(&text, name, *value).map_err(|e| (name.clone(), e))?;
    }
    deserialize(&text).map_err(|message| {
        let name = overrides.last().map(|(n, _)| n.clone()).unwrap_or_default();
        (name, OverrideError::Rejected { message })
    })
}

/// Replaces the value token of top-level field `name` in compact RON `text`.
fn replace_field(text: &str, name: &str, value: f64) -> Result<String, OverrideError> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut in_string = false;
    let mut escaped = false;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if in_string {
            if escaped {
                escaped = false;
            } else if c == b'\\' {
                escaped = true;
            } else if c == b'"' {
                in_string = false;
            }
            i += 1;
            continue;
        }
        match c {
            b'"' => in_string = true,
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        // A field name starts at depth 1 right after '(' or ','.
        if depth == 1 && (c == b'(' || c == b',') {
            let start = i + 1;
            let rest = &text[start..];
            if let Some(after) = rest.strip_prefix(name)
                && let Some(value_text) = after.strip_prefix(':')
            {
                let vstart = start + name.len() + 1;
                let vlen = value_text.find([',', ')']).unwrap_or(value_text.len());
                let old = &text[vstart..vstart + vlen];
                let new = format_like(old, value)?;
                let mut out = String::with_capacity(text.len() + new.len());
                out.push_str(&text[..vstart]);
                out.push_str(&new);
                out.push_str(&text[vstart + vlen..]);
                return Ok(out);
            }
        }
        i += 1;
    }
    Err(OverrideError::Unknown {
        allowed: numeric_fields_of(text)?,
    })
}

/// Formats `value` as the same kind of number as `old` (integer or float).
fn format_like(old: &str, value: f64) -> Result<String, OverrideError> {
    let is_float = old.contains(['.', 'e', 'E']) || old.contains("inf") || old.contains("NaN");
    if is_float {
        // Debug formatting is the shortest text that round-trips the f64 exactly.
        Ok(format!("{value:?}"))
    } else {
        if value.fract() != 0.0 || !(0.0..=9.0e15).contains(&value) {
            return Err(OverrideError::NotInteger);
        }
        // Exact: an integral f64 below 2^53 converts to u64 without loss.
        Ok(format!("{}", value as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    enum Kind {
        Grid { n: usize },
        Pair(f64, f64),
        Plain,
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Params {
        steps: usize,
        #[serde(rename = "D_s")]
        d_s: f64,
        #[serde(rename = "D")]
        d: f64,
        kind: Kind,
        pair: Kind,
        plain: Kind,
        list: Vec<f64>,
        opt: Option<f64>,
        name: String,
    }

    fn base() -> Params {
        Params {
            steps: 6,
            d_s: 0.5,
            d: 0.25,
            kind: Kind::Grid { n: 3 },
            pair: Kind::Pair(0.1, 0.2),
            plain: Kind::Plain,
            list: vec![0.0, 0.1],
            opt: Some(1.0),
            name: "a,b:(D_s:9)".into(),
        }
    }

    fn de(text: &str) -> Result<Params, String> {
        ron::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn lists_numeric_top_level_fields() {
        assert_eq!(numeric_fields(&base()).unwrap(), vec!["D", "D_s", "steps"]);
    }

    #[test]
    fn sets_fields_and_keeps_enums() {
        let p = apply(
            &base(),
            &[
                ("D_s".into(), 0.1 + 0.2),
                ("steps".into(), 2.0),
                ("D".into(), 1e-7),
            ],
            de,
        )
        .unwrap();
        let mut expect = base();
        expect.d_s = 0.1 + 0.2;
        expect.steps = 2;
        expect.d = 1e-7;
        assert_eq!(p, expect);
        assert_eq!(p.d_s.to_bits(), (0.1_f64 + 0.2).to_bits());
    }

    #[test]
    fn rejects_unknown_non_finite_and_fractional_integers() {
        let e = apply(&base(), &[("D_S".into(), 1.0)], de).unwrap_err();
        assert_eq!(e.0, "D_S");
        assert_eq!(
            e.1,
            OverrideError::Unknown {
                allowed: vec!["D".into(), "D_s".into(), "steps".into()]
            }
        );
        let e = apply(&base(), &[("list".into(), 1.0)], de).unwrap_err();
        assert!(matches!(e.1, OverrideError::Unknown { .. }));
        let e = apply(&base(), &[("D_s".into(), f64::NAN)], de).unwrap_err();
        assert_eq!(e.1, OverrideError::NonFinite);
        let e = apply(&base(), &[("steps".into(), 2.5)], de).unwrap_err();
        assert_eq!(e.1, OverrideError::NotInteger);
        let e = apply(&base(), &[("steps".into(), -1.0)], de).unwrap_err();
        assert_eq!(e.1, OverrideError::NotInteger);
    }

    #[test]
    fn validation_failures_are_reported() {
        let strict = |t: &str| {
            let p = de(t)?;
            if p.d_s > 0.0 {
                Ok(p)
            } else {
                Err(format!("D_s = {} must be > 0", p.d_s))
            }
        };
        let e = apply(&base(), &[("D_s".into(), -0.5)], strict).unwrap_err();
        assert_eq!(e.0, "D_s");
        assert!(matches!(e.1, OverrideError::Rejected { ref message } if message.contains("-0.5")));
    }
}

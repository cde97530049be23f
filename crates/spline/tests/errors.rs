//! Every construction and batch-evaluation error of walkspec-spline, one test each: the
//! variant, its fields, and that the message names the offending index and value.

use walkspec_spline::{Boundary, CubicSpline, EndCondition, SplineError};

const NAT: Boundary = Boundary::Natural;

fn err(knots: &[f64], values: &[f64]) -> SplineError {
    CubicSpline::new(knots, values, NAT, NAT).unwrap_err()
}

#[test]
fn too_few_knots() {
    for n in [0, 1] {
        let e = err(&vec![0.0; n], &vec![0.0; n]);
        assert_eq!(e, SplineError::TooFewKnots { found: n });
        let msg = e.to_string();
        assert!(
            msg.contains(&format!("{n} entries")) && msg.contains("at least 2"),
            "{msg}"
        );
    }
}

#[test]
fn values_length_differs() {
    let e = err(&[0.0, 1.0, 2.0], &[0.0, 1.0]);
    assert_eq!(
        e,
        SplineError::LengthMismatch {
            array: "values",
            expected: 3,
            found: 2,
            per: "knot"
        }
    );
    assert_eq!(
        e.to_string(),
        "values has 2 entries, expected 3 (one per knot)"
    );
}

#[test]
fn knots_not_strictly_increasing() {
    let e = err(&[0.0, 1.0, 1.0, 2.0], &[0.0; 4]);
    assert_eq!(
        e,
        SplineError::NotIncreasing {
            index: 2,
            previous: 1.0,
            value: 1.0
        }
    );
    let e = err(&[0.0, 1.5, 0.25], &[0.0; 3]);
    assert_eq!(
        e.to_string(),
        "knots must be strictly increasing: knots[2] = 0.25 is not greater than knots[1] = 1.5"
    );
}

#[test]
fn non_finite_knot() {
    let e = err(&[0.0, f64::NAN, 2.0], &[0.0; 3]);
    assert!(matches!(
        e,
        SplineError::NonFinite { array: "knots", index: 1, value } if value.is_nan()
    ));
    assert_eq!(
        e.to_string(),
        "knots[1] = NaN is not finite: every entry must be a finite number"
    );
}

#[test]
fn non_finite_value() {
    let e = err(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 2.0, f64::NEG_INFINITY]);
    assert_eq!(
        e,
        SplineError::NonFinite {
            array: "values",
            index: 3,
            value: f64::NEG_INFINITY
        }
    );
    assert!(e.to_string().starts_with("values[3] = -inf is not finite"));
}

#[test]
fn non_finite_boundary() {
    let e = CubicSpline::new(
        &[0.0, 1.0],
        &[0.0, 1.0],
        NAT,
        Boundary::Clamped(f64::INFINITY),
    )
    .unwrap_err();
    assert_eq!(
        e,
        SplineError::NonFiniteBoundary {
            end: "end",
            kind: "slope",
            value: f64::INFINITY
        }
    );
    assert_eq!(
        e.to_string(),
        "end boundary slope = inf is not finite: it must be a finite number"
    );
    let e = CubicSpline::with_end_conditions(
        &[0.0, 1.0],
        &[0.0, 1.0],
        EndCondition::Curvature(f64::NAN),
        EndCondition::Slope(0.0),
    )
    .unwrap_err();
    assert!(
        e.to_string().starts_with("start boundary curvature = NaN"),
        "{e}"
    );
}

#[test]
fn overflowing_coefficients() {
    // Finite inputs whose divided differences overflow f64.
    let e = err(&[0.0, 1e-300, 1.0], &[-1e300, 1e300, 0.0]);
    assert!(matches!(e, SplineError::Overflow { .. }), "{e:?}");
    assert!(e.to_string().contains("is not finite"), "{e}");
}

#[test]
fn batch_buffer_length_differs() {
    let s = CubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], NAT, NAT).unwrap();
    let ts = [0.0, 0.5, 1.0];
    let (mut v, mut d1, mut d2) = ([0.0; 3], [0.0; 3], [0.0; 2]);
    let e = s
        .eval_sorted_into(&ts, &mut v, &mut d1, &mut d2)
        .unwrap_err();
    assert_eq!(
        e,
        SplineError::LengthMismatch {
            array: "d2",
            expected: 3,
            found: 2,
            per: "time"
        }
    );
    assert_eq!(e.to_string(), "d2 has 2 entries, expected 3 (one per time)");
    let mut v4 = [0.0; 4];
    let e = s
        .eval_sorted_into(&ts, &mut v4, &mut d1, &mut [0.0; 3])
        .unwrap_err();
    assert!(e.to_string().starts_with("values has 4 entries"), "{e}");
}

#[test]
fn error_is_send_sync_static() {
    fn check<E: std::error::Error + Send + Sync + 'static>() {}
    check::<SplineError>();
}

//! walkspec-spline against scipy's `CubicSpline` (reference values from `data/gen_scipy.py`).
//!
//! Every case of `data/scipy_reference.txt` is rebuilt with
//! [`CubicSpline::with_end_conditions`] (and with [`CubicSpline::new`] when its end conditions
//! are clamped or natural), and S, S', S'' are compared at knots, inside every piece and
//! outside the domain.

use walkspec_spline::{Boundary, CubicSpline, EndCondition};

/// Relative tolerance: both sides solve the same well-conditioned (diagonally dominant)
/// system in f64, scipy for the knot slopes and we for the second derivatives, so they agree
/// to a few hundred ulps (worst seen 2.5e-14); 1e-12 is the contract.
const REL: f64 = 1e-12;
/// Absolute floor, as a fraction of the largest |reference| of the same quantity inside the
/// domain: near a zero crossing the rounding of either side is relative to the size of the
/// terms, not to the (tiny) result.
const FLOOR: f64 = 1e-12;

struct Case {
    name: String,
    knots: Vec<f64>,
    values: Vec<f64>,
    start: EndCondition,
    end: EndCondition,
    points: Vec<[f64; 4]>,
}

fn floats(rest: &str) -> Vec<f64> {
    rest.split_whitespace()
        .map(|x| x.parse().expect("float in reference file"))
        .collect()
}

fn condition(rest: &str) -> EndCondition {
    let (kind, v) = rest.split_once(' ').expect("kind and value");
    let v: f64 = v.parse().expect("boundary value");
    match kind {
        "slope" => EndCondition::Slope(v),
        "curvature" => EndCondition::Curvature(v),
        other => panic!("unknown end condition {other}"),
    }
}

fn parse(text: &str) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut cur: Option<Case> = None;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
        match key {
            "case" => {
                cur = Some(Case {
                    name: rest.to_string(),
                    knots: vec![],
                    values: vec![],
                    start: EndCondition::Curvature(0.0),
                    end: EndCondition::Curvature(0.0),
                    points: vec![],
                })
            }
            "done" => cases.push(cur.take().expect("case before done")),
            _ => {
                let c = cur.as_mut().expect("inside a case");
                match key {
                    "knots" => c.knots = floats(rest),
                    "values" => c.values = floats(rest),
                    "start" => c.start = condition(rest),
                    "end" => c.end = condition(rest),
                    "point" => {
                        let p = floats(rest);
                        c.points.push([p[0], p[1], p[2], p[3]]);
                    }
                    other => panic!("unknown record {other}"),
                }
            }
        }
    }
    cases
}

fn as_boundary(c: EndCondition) -> Option<Boundary> {
    match c {
        EndCondition::Slope(d) => Some(Boundary::Clamped(d)),
        EndCondition::Curvature(0.0) => Some(Boundary::Natural),
        EndCondition::Curvature(_) => None,
    }
}

/// Largest error of `s` on the case, in units of the tolerance (must be <= 1).
fn check(case: &Case, s: &CubicSpline) -> f64 {
    // Scale from the points inside the domain only, so that the far extrapolation points
    // (large values) do not loosen the floor for the others.
    let (a, b) = s.domain();
    let mut scale = [0.0f64; 3];
    for p in case.points.iter().filter(|p| p[0] >= a && p[0] <= b) {
        for k in 0..3 {
            scale[k] = scale[k].max(p[k + 1].abs());
        }
    }
    let mut worst = 0.0f64;
    let mut cursor = s.cursor();
    for p in &case.points {
        let got = s.eval(p[0]);
        let via_cursor = cursor.eval(p[0]);
        assert_eq!(
            got, via_cursor,
            "{}: cursor differs at t = {}",
            case.name, p[0]
        );
        let got = [got.0, got.1, got.2];
        for k in 0..3 {
            let want = p[k + 1];
            let tol = REL * want.abs().max(FLOOR / REL * scale[k]);
            let err = (got[k] - want).abs();
            assert!(
                err <= tol,
                "{}: d{k} at t = {}: got {}, scipy {}, error {err:e} > {tol:e}",
                case.name,
                p[0],
                got[k],
                want
            );
            worst = worst.max(err / tol);
        }
    }
    worst
}

#[test]
fn matches_scipy_cubic_spline() {
    let cases = parse(include_str!("data/scipy_reference.txt"));
    // 8 knot sets x 8 end-condition pairs + 1 large-offset case.
    assert_eq!(cases.len(), 65);
    let mut worst = 0.0f64;
    let mut via_new = 0;
    for case in &cases {
        let s = CubicSpline::with_end_conditions(&case.knots, &case.values, case.start, case.end)
            .unwrap();
        assert!(case.points.len() >= 3 * (case.knots.len() - 1) + 8);
        worst = worst.max(check(case, &s));
        if let (Some(a), Some(b)) = (as_boundary(case.start), as_boundary(case.end)) {
            let t = CubicSpline::new(&case.knots, &case.values, a, b).unwrap();
            assert_eq!(s, t, "{}: new and with_end_conditions differ", case.name);
            via_new += 1;
        }
    }
    assert_eq!(via_new, 5 * 8 + 1);
    println!("worst error / tolerance over all cases: {worst:.3e}");
}

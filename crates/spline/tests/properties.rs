//! Mathematical properties of walkspec-spline's cubic spline, on fixed cases and on random
//! knots, values and end conditions (proptest): interpolation, C2 continuity at interior
//! knots, end conditions, exact reproduction of cubics and lines, derivatives against
//! central finite differences, extrapolation, and the cursor/batch paths.

// Knot-indexed formulas read best with indices.
#![allow(clippy::needless_range_loop)]

use proptest::prelude::*;
use walkspec_spline::{Boundary, CubicSpline, EndCondition};

/// Relative tolerance for quantities produced by the tridiagonal solve (S' continuity, end
/// slopes, reproduced polynomials), against the natural scale of the quantity. The system
/// is strictly diagonally dominant (diagonal 2, off-diagonals summing to <= 1), so Thomas is
/// backward stable with residual ~ a few eps per row, i.e. ~1e-15 relative here (n <= 16);
/// 1e-12 leaves a wide margin yet would catch any wrong coefficient (errors of order 1e-2).
const SOLVE_REL: f64 = 1e-12;
/// f64 unit roundoff.
const EPS: f64 = f64::EPSILON;
/// Rounding of one evaluation of S or S', in ulps of the size of its terms: eq. 10 and the
/// Taylor form take ~10 roundings each; a 20,000-case run needed 11, but a CI run met a case
/// needing ~36 (a difference quotient of two evaluations each rounded to the larger of their
/// terms' sizes); 64 leaves margin, still ~1e-14 relative against the ~1e-2 of a wrong slope.
const FD_ULPS: f64 = 64.0;

/// Scales of S' and S'' over the spline: max |c_j| + max h_j * max |M_j| and max |M_j|.
fn scales(s: &CubicSpline) -> (f64, f64, f64) {
    let (t, f, m) = (s.knots(), s.values(), s.second_derivatives());
    let fmax = f.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mmax = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut cmax = 0.0f64;
    let mut hmax = 0.0f64;
    for j in 0..t.len() - 1 {
        let h = t[j + 1] - t[j];
        hmax = hmax.max(h);
        cmax = cmax.max(((f[j + 1] - f[j]) / h).abs());
    }
    let d1 = cmax + hmax * mmax;
    (
        fmax + hmax * d1,
        d1 + f64::MIN_POSITIVE,
        mmax + f64::MIN_POSITIVE,
    )
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want}, error {:e} > {tol:e}",
        (got - want).abs()
    );
}

/// Every property that holds for any spline, asserted on one.
fn check_spline(t: &[f64], f: &[f64], start: EndCondition, end: EndCondition) {
    let s = CubicSpline::with_end_conditions(t, f, start, end).unwrap();
    let n = t.len();
    assert_eq!(s.len(), n);
    assert_eq!(s.knots(), t);
    assert_eq!(s.values(), f);
    assert_eq!(s.domain(), (t[0], t[n - 1]));
    let (sv, s1, s2) = scales(&s);

    // Interpolation. Exact: eq. 10 in the w form has w = 0 or 1 exactly at the knots.
    for j in 0..n {
        assert_eq!(s.value(t[j]), f[j], "S(t_{j})");
    }

    // C2 at interior knots: evaluate the two neighbouring cubics at the knot. Value and S''
    // are exact (w = 1 on the left piece, w = 0 on the right); S' carries the solve's residual.
    for j in 1..n - 1 {
        let l = s.eval_on_interval(j - 1, t[j]).unwrap();
        let r = s.eval_on_interval(j, t[j]).unwrap();
        assert_eq!(l.0, r.0, "S continuity at t_{j}");
        close(l.1, r.1, SOLVE_REL * s1, &format!("S' continuity at t_{j}"));
        assert_eq!(l.2, r.2, "S'' continuity at t_{j}");
    }

    // End conditions. Curvature ends are exact: M_1 = 2v / 2 and the back substitution adds
    // 0 * M_2.
    for (cond, at, name) in [(start, t[0], "start"), (end, t[n - 1], "end")] {
        match cond {
            EndCondition::Slope(d) => close(s.derivative(at), d, SOLVE_REL * s1, name),
            EndCondition::Curvature(v) => assert_eq!(s.second_derivative(at), v, "{name}"),
        }
    }

    // Derivatives against central differences, inside every piece and outside the domain.
    // On a cubic, (S(t+d) - S(t-d)) / 2d = S'(t) + S''' d^2 / 6 exactly, and S' is quadratic,
    // so its central difference is exact: the tolerance is that truncation term plus the
    // rounding of the difference quotient, a few eps * scale / d.
    let hmin = (0..n - 1)
        .map(|j| t[j + 1] - t[j])
        .fold(f64::INFINITY, f64::min);
    let hmax = (0..n - 1).map(|j| t[j + 1] - t[j]).fold(0.0, f64::max);
    let delta = 1e-3 * hmin;
    let mut pts: Vec<f64> = (0..n - 1)
        .flat_map(|j| [0.2, 0.5, 0.85].map(|a| t[j] + a * (t[j + 1] - t[j])))
        .collect();
    pts.extend([t[0] - 0.7, t[n - 1] + 0.4]);
    for &x in &pts {
        let (_, d1, d2) = s.eval(x);
        let (sp, dp, ddp) = s.eval(x + delta);
        let (sm, dm, ddm) = s.eval(x - delta);
        let jerk = (ddp - ddm) / (2.0 * delta);
        let fd1 = (sp - sm) / (2.0 * delta);
        // Rounding is relative to the local size of S and S' (large when extrapolating).
        // Outside the domain the Taylor terms (up to jerk * dt^3 / 6) can exceed the result.
        let reach = hmax + (t[0] - x).max(x - t[n - 1]).max(0.0);
        let size0 =
            sv.max(sp.abs()).max(sm.abs()) + jerk.abs() * reach.powi(3) + s2 * reach * reach;
        let size1 = s1.max(dp.abs()).max(dm.abs()) + jerk.abs() * reach * reach + s2 * reach;
        let tol1 = jerk.abs() * delta * delta / 6.0 + FD_ULPS * EPS * size0 / delta;
        close(
            fd1,
            d1,
            tol1 + SOLVE_REL * size1,
            &format!("S' vs FD at {x}"),
        );
        let fd2 = (dp - dm) / (2.0 * delta);
        let tol2 = FD_ULPS * EPS * size1 / delta + SOLVE_REL * s2.max(d2.abs());
        close(fd2, d2, tol2, &format!("S'' vs FD at {x}"));
    }

    // Extrapolation continues the end cubics: compare with eq. 10 of the end pieces.
    let span = t[n - 1] - t[0];
    for (x, piece) in [(t[0] - 0.5 * span, 0), (t[n - 1] + 0.5 * span, n - 2)] {
        let got = s.eval(x);
        let want = s.eval_on_interval(piece, x).unwrap();
        // Terms grow like (1 + 0.5 span / h)^3 times the in-domain scales.
        let h = t[piece + 1] - t[piece];
        let grow = (1.0 + 0.5 * span / h + 1.0).powi(3);
        close(got.0, want.0, SOLVE_REL * grow * sv, "extrapolated S");
        close(got.1, want.1, SOLVE_REL * grow * s1, "extrapolated S'");
        close(got.2, want.2, SOLVE_REL * grow * s2, "extrapolated S''");
    }

    // Cursor and batch evaluation give the same bits as independent evaluation.
    let mut ts: Vec<f64> = (0..=50)
        .map(|i| t[0] - 0.1 * span + 1.2 * span * i as f64 / 50.0)
        .collect();
    ts.push(t[0]); // one out-of-order point
    let (mut v, mut a, mut b) = (
        vec![0.0; ts.len()],
        vec![0.0; ts.len()],
        vec![0.0; ts.len()],
    );
    s.eval_sorted_into(&ts, &mut v, &mut a, &mut b).unwrap();
    let mut cursor = s.cursor();
    for (i, &x) in ts.iter().enumerate() {
        let e = s.eval(x);
        assert_eq!((v[i], a[i], b[i]), e, "batch at {x}");
        assert_eq!(cursor.eval(x), e, "cursor at {x}");
        assert_eq!(cursor.interval(), s.interval(x));
    }
}

/// Knots: strictly increasing from a random start with gaps in [0.02, 2] (ratios up to 100).
fn knots_strategy(nmin: usize) -> impl Strategy<Value = Vec<f64>> {
    (
        -5.0..5.0f64,
        prop::collection::vec(0.02..2.0f64, nmin - 1..16),
    )
        .prop_map(|(t0, gaps)| {
            let mut t = vec![t0];
            for g in gaps {
                let next = t[t.len() - 1] + g;
                t.push(next);
            }
            t
        })
}

fn end_strategy() -> impl Strategy<Value = EndCondition> {
    prop_oneof![
        (-10.0..10.0f64).prop_map(EndCondition::Slope),
        (-40.0..40.0f64).prop_map(EndCondition::Curvature),
        Just(EndCondition::Curvature(0.0)),
    ]
}

fn boundary_strategy() -> impl Strategy<Value = Boundary> {
    prop_oneof![
        (-10.0..10.0f64).prop_map(Boundary::Clamped),
        Just(Boundary::Natural)
    ]
}

fn cubic(c: [f64; 4], x: f64) -> (f64, f64, f64) {
    (
        c[0] + x * (c[1] + x * (c[2] + x * c[3])),
        c[1] + x * (2.0 * c[2] + 3.0 * x * c[3]),
        2.0 * c[2] + 6.0 * x * c[3],
    )
}

/// Checks that the spline reproduces the cubic `c` (ascending coefficients) at and between
/// the knots and slightly outside.
fn check_reproduces(s: &CubicSpline, c: [f64; 4]) {
    let t = s.knots();
    let n = t.len();
    let tmax = t[0].abs().max(t[n - 1].abs()) + 1.0;
    // Scales of p, p', p'' on the sampled range.
    let sc = [
        c[0].abs() + tmax * (c[1].abs() + tmax * (c[2].abs() + tmax * c[3].abs())),
        c[1].abs() + tmax * (2.0 * c[2].abs() + 3.0 * tmax * c[3].abs()),
        2.0 * c[2].abs() + 6.0 * tmax * c[3].abs(),
    ];
    // The values p(t_j) carry rounding ~eps * sc[0]; divided differences amplify it by
    // 1/h_min into S' and 1/h_min^2 into S'' (data conditioning, not the solver).
    let hmin = (0..n - 1)
        .map(|j| t[j + 1] - t[j])
        .fold(f64::INFINITY, f64::min);
    let tol = [
        SOLVE_REL * sc[0],
        SOLVE_REL * (sc[1] + sc[0] / hmin),
        SOLVE_REL * (sc[2] + sc[0] / (hmin * hmin)),
    ];
    let span = t[n - 1] - t[0];
    let mut pts: Vec<(f64, f64)> = t.iter().map(|&x| (x, 1.0)).collect();
    pts.extend((0..n - 1).map(|j| (0.5 * (t[j] + t[j + 1]), 1.0)));
    // Outside, the end cubic's jerk (M_n - M_{n-1}) / h_end carries the error of M over the
    // end piece's width: the budget grows like (1 + distance / h_end)^3.
    let grow = |h: f64| (1.0 + 0.3 * span / h).powi(3);
    pts.push((t[0] - 0.3 * span, grow(t[1] - t[0])));
    pts.push((t[n - 1] + 0.3 * span, grow(t[n - 1] - t[n - 2])));
    for (x, g) in pts {
        let got = s.eval(x);
        let want = cubic(c, x);
        close(got.0, want.0, g * tol[0], &format!("p({x})"));
        close(got.1, want.1, g * tol[1], &format!("p'({x})"));
        close(got.2, want.2, g * tol[2], &format!("p''({x})"));
    }
}

fn spline_of_cubic(t: &[f64], c: [f64; 4], start: EndCondition, end: EndCondition) -> CubicSpline {
    let f: Vec<f64> = t.iter().map(|&x| cubic(c, x).0).collect();
    CubicSpline::with_end_conditions(t, &f, start, end).unwrap()
}

#[test]
fn fixed_cases_have_every_property() {
    let uniform = [0.0, 0.5, 1.0, 1.5, 2.0];
    let nonuniform = [-1.0, -0.98, 0.3, 0.35, 2.0, 7.0];
    let ends = [
        EndCondition::Slope(0.0),
        EndCondition::Slope(3.0),
        EndCondition::Curvature(0.0),
        EndCondition::Curvature(-5.0),
    ];
    for t in [
        &[0.0, 1.0][..],
        &[0.0, 0.1, 3.0][..],
        &uniform[..],
        &nonuniform[..],
    ] {
        let f: Vec<f64> = t.iter().map(|&x: &f64| (1.7 * x).sin() + 0.3 * x).collect();
        for &a in &ends {
            for &b in &ends {
                check_spline(t, &f, a, b);
            }
        }
    }
}

#[test]
fn two_knots_clamped_is_the_cubic_hermite() {
    let (t0, t1, f0, f1, d0, d1) = (0.5, 2.0, 1.0, -2.0, 3.0, 0.5);
    let s = CubicSpline::new(
        &[t0, t1],
        &[f0, f1],
        Boundary::Clamped(d0),
        Boundary::Clamped(d1),
    )
    .unwrap();
    let h = t1 - t0;
    for i in 0..=20 {
        let x = t0 - 0.5 + 2.5 * i as f64 / 20.0;
        let u = (x - t0) / h;
        let hermite = (2.0 * u.powi(3) - 3.0 * u * u + 1.0) * f0
            + (u.powi(3) - 2.0 * u * u + u) * h * d0
            + (-2.0 * u.powi(3) + 3.0 * u * u) * f1
            + (u.powi(3) - u * u) * h * d1;
        // Terms are O(10) for |u| <= 1.4; rounding of either form ~1e-15.
        close(s.value(x), hermite, 1e-13, &format!("Hermite at {x}"));
    }
}

#[test]
fn two_knots_natural_is_the_line_and_mixed_ends_work() {
    let s = CubicSpline::new(
        &[1.0, 3.0],
        &[2.0, 6.0],
        Boundary::Natural,
        Boundary::Natural,
    )
    .unwrap();
    assert_eq!(s.second_derivatives(), &[0.0, 0.0]);
    for x in [-1.0, 1.0, 2.2, 3.0, 10.0] {
        let (v, d, dd) = s.eval(x);
        close(v, 2.0 * x, 1e-14 * (1.0 + x.abs()), "line");
        close(d, 2.0, 1e-14, "slope");
        assert_eq!(dd, 0.0);
    }
    // Clamped start, natural end on two knots: 2 M_1 + M_2 = 6/h (c - d), M_2 = 0,
    // here h = 2, c = 2, d = 0.5 -> M_1 = 2.25 (scipy gives the same, see the reference data).
    let s = CubicSpline::new(
        &[1.0, 3.0],
        &[2.0, 6.0],
        Boundary::Clamped(0.5),
        Boundary::Natural,
    )
    .unwrap();
    close(s.second_derivatives()[0], 2.25, 1e-15, "M_1");
    assert_eq!(s.second_derivatives()[1], 0.0);
    close(s.derivative(1.0), 0.5, 1e-15, "S'(t_1)");
    for a in [Boundary::Natural, Boundary::Clamped(-1.0)] {
        for b in [Boundary::Natural, Boundary::Clamped(4.0)] {
            let f = [2.0, 6.0];
            check_spline(&[1.0, 3.0], &f, a.into(), b.into());
        }
    }
}

#[test]
fn natural_ends_reproduce_a_line() {
    let t = [-3.0, -1.0, -0.5, 0.2, 4.0];
    let f: Vec<f64> = t.iter().map(|x| 0.25 - 1.5 * x).collect();
    let s = CubicSpline::new(&t, &f, Boundary::Natural, Boundary::Natural).unwrap();
    check_reproduces(&s, [0.25, -1.5, 0.0, 0.0]);
}

#[test]
fn clamped_ends_reproduce_a_cubic() {
    let c = [0.3, -1.0, 2.0, -0.7];
    let t = [-1.5, -0.2, 0.1, 1.0, 2.5];
    let (_, d0, _) = cubic(c, t[0]);
    let (_, d1, _) = cubic(c, t[4]);
    check_reproduces(
        &spline_of_cubic(&t, c, EndCondition::Slope(d0), EndCondition::Slope(d1)),
        c,
    );
    // A wrong end slope must be visible: the test can fail.
    let wrong = spline_of_cubic(
        &t,
        c,
        EndCondition::Slope(d0 + 0.1),
        EndCondition::Slope(d1),
    );
    assert!((wrong.value(-1.0) - cubic(c, -1.0).0).abs() > 1e-4);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_splines_have_every_property(
        t in knots_strategy(2),
        seed in prop::collection::vec(-10.0..10.0f64, 16),
        start in end_strategy(),
        end in end_strategy(),
    ) {
        let f = &seed[..t.len()];
        check_spline(&t, f, start, end);
    }

    #[test]
    fn random_boundaries_via_new_match_end_conditions(
        t in knots_strategy(2),
        seed in prop::collection::vec(-10.0..10.0f64, 16),
        start in boundary_strategy(),
        end in boundary_strategy(),
    ) {
        let f = &seed[..t.len()];
        let a = CubicSpline::new(&t, f, start, end).unwrap();
        let b = CubicSpline::with_end_conditions(&t, f, start.into(), end.into()).unwrap();
        prop_assert_eq!(&a, &b);
        if let Boundary::Clamped(d) = start {
            let (_, s1, _) = scales(&a);
            close(a.derivative(t[0]), d, SOLVE_REL * s1, "clamped start");
        } else {
            prop_assert_eq!(a.second_derivative(t[0]), 0.0);
        }
        check_spline(&t, f, start.into(), end.into());
    }

    #[test]
    fn random_cubics_are_reproduced(
        t in knots_strategy(2).prop_map(|t| { let m = t[0]; t.iter().map(|x| (x - m) * 0.3 - 1.0).collect::<Vec<_>>() }),
        c in prop::array::uniform4(-3.0..3.0f64),
        slopes in any::<bool>(),
    ) {
        let n = t.len();
        let (_, d0, a0) = cubic(c, t[0]);
        let (_, d1, a1) = cubic(c, t[n - 1]);
        let (start, end) = if slopes {
            (EndCondition::Slope(d0), EndCondition::Slope(d1))
        } else {
            (EndCondition::Curvature(a0), EndCondition::Curvature(a1))
        };
        check_reproduces(&spline_of_cubic(&t, c, start, end), c);
    }

    #[test]
    fn random_lines_are_reproduced_with_natural_ends(
        t in knots_strategy(2),
        a in -10.0..10.0f64,
        b in -10.0..10.0f64,
    ) {
        let f: Vec<f64> = t.iter().map(|x| a + b * x).collect();
        let s = CubicSpline::new(&t, &f, Boundary::Natural, Boundary::Natural).unwrap();
        check_reproduces(&s, [a, b, 0.0, 0.0]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// A linear combination of splines on the same knots is the spline of the combined data
    /// and end conditions (the spline is linear in them): same values, slopes and
    /// curvatures as building it from the combined data, to the solve's rounding.
    #[test]
    fn a_combination_is_the_spline_of_the_combined_data(
        t in knots_strategy(2),
        fa in prop::collection::vec(-10.0..10.0f64, 16),
        fb in prop::collection::vec(-10.0..10.0f64, 16),
        wa in -3.0..3.0f64,
        wb in -3.0..3.0f64,
        sa in -5.0..5.0f64,
        sb in -5.0..5.0f64,
    ) {
        let n = t.len();
        let (fa, fb) = (&fa[..n], &fb[..n]);
        let a = CubicSpline::with_end_conditions(
            &t, fa, EndCondition::Slope(sa), EndCondition::Curvature(0.0)).unwrap();
        let b = CubicSpline::with_end_conditions(
            &t, fb, EndCondition::Slope(sb), EndCondition::Curvature(0.0)).unwrap();
        let c = CubicSpline::combination(&[(wa, &a), (wb, &b)]).unwrap();
        let f: Vec<f64> = fa.iter().zip(fb).map(|(x, y)| wa * x + wb * y).collect();
        let direct = CubicSpline::with_end_conditions(
            &t, &f, EndCondition::Slope(wa * sa + wb * sb), EndCondition::Curvature(0.0)).unwrap();
        // The natural scales of the combination's terms (the combined data may cancel).
        let (sa_, sb_) = (scales(&a), scales(&b));
        let p = wa.abs() * sa_.0 + wb.abs() * sb_.0;
        let d = wa.abs() * sa_.1 + wb.abs() * sb_.1;
        let dd = wa.abs() * sa_.2 + wb.abs() * sb_.2;
        let (span0, span1) = (t[0], t[n - 1]);
        for k in 0..=20 {
            let x = span0 + (span1 - span0) * k as f64 / 20.0;
            let (u, v) = (c.eval(x), direct.eval(x));
            // Both are solves of the same system up to rounding: SOLVE_REL of the terms'
            // natural scales.
            prop_assert!((u.0 - v.0).abs() <= SOLVE_REL * p, "S at {x}: {u:?} {v:?}");
            prop_assert!((u.1 - v.1).abs() <= SOLVE_REL * d, "S' at {x}: {u:?} {v:?}");
            prop_assert!((u.2 - v.2).abs() <= SOLVE_REL * dd, "S'' at {x}: {u:?} {v:?}");
        }
    }
}

#[test]
fn a_combination_needs_the_same_knots() {
    use walkspec_spline::SplineError;
    let a = CubicSpline::new(
        &[0.0, 1.0, 2.0],
        &[0.0, 1.0, 0.0],
        Boundary::Natural,
        Boundary::Natural,
    )
    .unwrap();
    let b = CubicSpline::new(
        &[0.0, 1.5, 2.0],
        &[0.0, 1.0, 0.0],
        Boundary::Natural,
        Boundary::Natural,
    )
    .unwrap();
    assert_eq!(
        CubicSpline::combination(&[(1.0, &a), (2.0, &b)]),
        Err(SplineError::KnotsDiffer { index: 1 })
    );
    assert_eq!(
        CubicSpline::combination(&[]),
        Err(SplineError::KnotsDiffer { index: 0 })
    );
    assert!(matches!(
        CubicSpline::combination(&[(f64::NAN, &a)]),
        Err(SplineError::NonFinite {
            array: "values",
            ..
        })
    ));
}

//! walkspec-spline: clamped and natural cubic splines with first and second derivatives
//! (Huang et al. 1999, Appendix A).
//!
//! A [`CubicSpline`] is built from strictly increasing knots `t_1 < ... < t_n` (`n >= 2`),
//! values `f_j`, and one end condition at each end: a prescribed slope
//! ([`Boundary::Clamped`], [`EndCondition::Slope`]) or second derivative
//! ([`Boundary::Natural`] = zero, [`EndCondition::Curvature`]). Construction solves the
//! tridiagonal system of eqs. 11-12 for the knot second derivatives `M_j` in O(n); evaluation
//! uses eq. 10 in O(log n) (O(1) amortised along increasing times with a [`Cursor`]).
//! The result equals scipy's `CubicSpline(t, f, bc_type=...)` with the same end conditions,
//! including the extrapolation outside `[t_1, t_n]` with the end cubics.
//!
//! Units are the caller's: `[t]` for knots, `[f]` for values, `[f/t]` and `[f/t^2]` for the
//! derivatives. Evaluation at a non-finite time returns NaN; bad input at construction is a
//! [`SplineError`], never a panic. This crate depends on nothing of ours.
//!
//! ```
//! use walkspec_spline::{Boundary, CubicSpline};
//!
//! // Rest-to-rest motion from 0 to 1 over 2 s through a via point.
//! let t = [0.0, 1.0, 2.0];
//! let x = [0.0, 0.6, 1.0];
//! let s = CubicSpline::new(&t, &x, Boundary::Clamped(0.0), Boundary::Clamped(0.0))?;
//! assert_eq!(s.value(1.0), 0.6);
//! assert!(s.derivative(0.0).abs() < 1e-15);
//! let (x, v, a) = s.eval(0.5);
//! assert!(x > 0.0 && v > 0.0 && a.is_finite());
//!
//! // Increasing times: a cursor remembers the last piece.
//! let mut cursor = s.cursor();
//! let samples: Vec<f64> = (0..=20).map(|i| cursor.value(0.1 * i as f64)).collect();
//! assert!(samples.windows(2).all(|w| w[1] >= w[0] - 1e-12));
//!
//! // Natural ends through collinear points: the straight line, extrapolated too.
//! let line = CubicSpline::new(&[0.0, 1.0, 3.0], &[1.0, 3.0, 7.0], Boundary::Natural, Boundary::Natural)?;
//! assert!((line.value(4.0) - 9.0).abs() < 1e-12);
//! assert!(line.value(f64::NAN).is_nan());
//! # Ok::<(), walkspec_spline::SplineError>(())
//! ```

mod bspline;
mod cursor;
mod error;
mod spline;

pub use bspline::UniformBSpline;
pub use cursor::Cursor;
pub use error::SplineError;
pub use spline::{Boundary, CubicSpline, EndCondition};

#[cfg(test)]
mod tests {
    use super::*;

    fn spline(n: usize) -> CubicSpline {
        let t: Vec<f64> = (0..n).map(|i| (i as f64).powf(1.3)).collect();
        let f: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        CubicSpline::new(&t, &f, Boundary::Clamped(1.0), Boundary::Natural).unwrap()
    }

    #[test]
    fn error_is_send_sync_static() {
        fn check<E: std::error::Error + Send + Sync + 'static>() {}
        check::<SplineError>();
    }

    #[test]
    fn interval_from_agrees_with_binary_search_for_every_hint() {
        for n in [2, 3, 4, 7] {
            let s = spline(n);
            let (a, b) = s.domain();
            let ts: Vec<f64> = (0..=80)
                .map(|i| a - 1.0 + (b - a + 2.0) * i as f64 / 80.0)
                .chain(s.knots().iter().copied())
                .collect();
            for &t in &ts {
                let want = s.interval(t);
                assert!(want <= n - 2);
                if t >= a && t < b {
                    assert!(s.knots()[want] <= t && t < s.knots()[want + 1]);
                }
                for hint in 0..n + 2 {
                    assert_eq!(s.interval_from(t, hint), want, "n={n} t={t} hint={hint}");
                }
            }
        }
    }

    #[test]
    fn knots_are_interpolated_exactly() {
        // Eq. 10 in the w form gives f_j at w = 0 and f_{j+1} at w = 1 with no rounding.
        let s = spline(9);
        for (j, (&t, &f)) in s.knots().iter().zip(s.values()).enumerate() {
            assert_eq!(s.value(t), f, "knot {j}");
        }
    }

    #[test]
    fn non_finite_time_gives_nan() {
        let s = spline(4);
        let mut hint = 2;
        for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (a, b, c) = s.eval(t);
            assert!(a.is_nan() && b.is_nan() && c.is_nan());
            assert!(s.value(t).is_nan() && s.derivative(t).is_nan());
            assert!(s.second_derivative(t).is_nan());
            assert!(s.eval_with_hint(t, &mut hint).0.is_nan());
            assert!(s.cursor().eval(t).2.is_nan());
            assert!(s.eval_on_interval(0, t).unwrap().0.is_nan());
        }
        assert_eq!(hint, 2);
    }

    #[test]
    fn eval_on_interval_rejects_missing_piece() {
        let s = spline(3);
        assert!(s.eval_on_interval(1, 0.5).is_some());
        assert!(s.eval_on_interval(2, 0.5).is_none());
        assert_eq!(s.intervals(), 2);
    }
}

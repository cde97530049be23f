//! Least-squares fits by uniform cubic B-splines: a C2 curve that follows sampled data
//! without interpolating its kinks.

use crate::SplineError;

/// A uniform cubic B-spline `s(t) = sum_j c_j beta((t - t0) / h - j)`, `j = -1 ..= n + 1`,
/// over `[t0, t0 + n h]`, with `beta` the cardinal cubic B-spline (support `[-2, 2]`).
/// C2 everywhere; constant (its end value) outside the span.
///
/// Built by [`UniformBSpline::fit`], the least-squares fit to samples: where the data has
/// a kink (a jump of its slope) the fit rounds it over about one knot spacing, so its second
/// derivative stays of order `jump / h` instead of growing with the sampling rate as an
/// interpolating spline's does.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformBSpline {
    t0: f64,
    h: f64,
    n: usize,
    /// Coefficients `c_{-1} ..= c_{n+1}` (`n + 3` of them).
    coef: Vec<f64>,
}

/// The basis of a uniform cubic B-spline at one time: the interval `i`, whether the time is
/// outside the span (`rest`: end value, zero derivatives), and the four basis functions with
/// their first and second derivatives in the knot coordinate (unitless).
struct Basis {
    i: usize,
    rest: bool,
    b: [f64; 4],
    b1: [f64; 4],
    b2: [f64; 4],
}

/// The cardinal cubic B-spline and its first two derivatives at `u`.
#[inline]
fn beta(u: f64) -> (f64, f64, f64) {
    let a = u.abs();
    let s = u.signum();
    if a < 1.0 {
        (
            (4.0 - 6.0 * a * a + 3.0 * a * a * a) / 6.0,
            s * (-2.0 * a + 1.5 * a * a),
            -2.0 + 3.0 * a,
        )
    } else if a < 2.0 {
        let b = 2.0 - a;
        (b * b * b / 6.0, -s * 0.5 * b * b, b)
    } else {
        (0.0, 0.0, 0.0)
    }
}

impl UniformBSpline {
    /// The least-squares fit over `[t0, t0 + intervals h]` to the samples `(times[i],
    /// values[i])` (samples outside the span are ignored): minimises
    /// `sum_i (s(t_i) - y_i)^2`. Needs enough samples in every knot interval for the fit
    /// to be determined (more samples than knots, spread over the span); a tiny ridge
    /// (1e-12 of the diagonal) keeps a sparse interval from making the system singular.
    ///
    /// Errors: `intervals == 0`, a non-finite or non-positive `h`, a non-finite `t0`, a
    /// length mismatch, or a non-finite sample ([`SplineError`]).
    pub fn fit(
        t0: f64,
        h: f64,
        intervals: usize,
        times: &[f64],
        values: &[f64],
    ) -> Result<UniformBSpline, SplineError> {
        let [s] = Self::fit_many(t0, h, intervals, times, [values])?;
        Ok(s)
    }

    /// [`UniformBSpline::fit`] of `K` series of values at the same `times`: the basis
    /// functions, the normal equations' matrix and its factorisation are computed once for
    /// all of them, with the same bits as `K` calls of `fit`.
    ///
    /// Errors: those of `fit`, the input's first (the series in order), then an overflow of
    /// the first series that overflows.
    pub fn fit_many<const K: usize>(
        t0: f64,
        h: f64,
        intervals: usize,
        times: &[f64],
        values: [&[f64]; K],
    ) -> Result<[UniformBSpline; K], SplineError> {
        if intervals == 0 {
            return Err(SplineError::TooFewKnots { found: 1 });
        }
        for (array, v) in [("t0", t0), ("h", h)] {
            if !v.is_finite() || (array == "h" && v <= 0.0) {
                return Err(SplineError::NonFinite {
                    array,
                    index: 0,
                    value: v,
                });
            }
        }
        for values in values {
            if times.len() != values.len() {
                return Err(SplineError::LengthMismatch {
                    array: "values",
                    expected: times.len(),
                    found: values.len(),
                    per: "time",
                });
            }
            for (array, a) in [("times", times), ("values", values)] {
                if let Some((index, &value)) = a.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(SplineError::NonFinite {
                        array,
                        index,
                        value,
                    });
                }
            }
        }
        let m = intervals + 3;
        // Banded normal equations: g[j][d] = G(j, j + d), d = 0..=3; one right-hand side per
        // series.
        let mut g = vec![[0.0f64; 4]; m];
        let mut rhs = vec![[0.0f64; K]; m];
        let span = intervals as f64;
        for (n, &t) in times.iter().enumerate() {
            let u = (t - t0) / h;
            if !(0.0..=span).contains(&u) {
                continue;
            }
            let i = (u.floor() as usize).min(intervals - 1);
            // Basis indices j = i-1 ..= i+2 (coefficient slots i ..= i+3).
            let mut b = [0.0; 4];
            for (k, bk) in b.iter_mut().enumerate() {
                *bk = beta(u - (i as f64 + k as f64 - 1.0)).0;
            }
            for a in 0..4 {
                for (r, y) in rhs[i + a].iter_mut().zip(values) {
                    *r += b[a] * y[n];
                }
                for c in a..4 {
                    g[i + a][c - a] += b[a] * b[c];
                }
            }
        }
        let ridge = 1e-12 * g.iter().map(|r| r[0]).fold(0.0, f64::max).max(1e-300);
        for r in &mut g {
            r[0] += ridge;
        }
        // Banded Cholesky G = L L^T (half-bandwidth 3), in place: l[j][d] = L(j + d, j).
        let mut l = vec![[0.0f64; 4]; m];
        for j in 0..m {
            let mut d = g[j][0];
            for k in 1..4.min(j + 1) {
                d -= l[j - k][k] * l[j - k][k];
            }
            let d = d.max(ridge).sqrt();
            l[j][0] = d;
            for r in 1..4 {
                if j + r >= m {
                    break;
                }
                let mut v = g[j][r];
                for k in 1..4 {
                    if k + r < 4 && k <= j {
                        v -= l[j - k][k] * l[j - k][k + r];
                    }
                }
                l[j][r] = v / d;
            }
        }
        // Forward then backward substitution, each series alike.
        let mut z = rhs;
        for j in 0..m {
            let mut row = z[j];
            for (s, v) in row.iter_mut().enumerate() {
                for k in 1..4.min(j + 1) {
                    *v -= l[j - k][k] * z[j - k][s];
                }
                *v /= l[j][0];
            }
            z[j] = row;
        }
        for j in (0..m).rev() {
            let mut row = z[j];
            for (s, v) in row.iter_mut().enumerate() {
                for k in 1..4 {
                    if j + k < m {
                        *v -= l[j][k] * z[j + k][s];
                    }
                }
                *v /= l[j][0];
            }
            z[j] = row;
        }
        for s in 0..K {
            if let Some((index, value)) = z
                .iter()
                .map(|row| row[s])
                .enumerate()
                .find(|(_, v)| !v.is_finite())
            {
                return Err(SplineError::Overflow { index, value });
            }
        }
        Ok(std::array::from_fn(|s| UniformBSpline {
            t0,
            h,
            n: intervals,
            coef: z.iter().map(|row| row[s]).collect(),
        }))
    }

    /// `(s, s', s'')` at `t` [t]; outside the span the end value with zero derivatives.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self.basis(t) {
            Some(basis) => self.combine(&basis),
            None => (f64::NAN, f64::NAN, f64::NAN),
        }
    }

    /// [`UniformBSpline::eval`] of `K` splines at one `t` [t]: where they share the knot grid
    /// (`t0`, `h`, `n`; as fits to samples at the same times do), the basis functions are
    /// computed once for all of them, with the same bits as `K` calls of `eval`.
    pub fn eval_many<const K: usize>(
        splines: &[UniformBSpline; K],
        t: f64,
    ) -> [(f64, f64, f64); K] {
        let Some(first) = splines.first() else {
            return [(0.0, 0.0, 0.0); K];
        };
        if !splines
            .iter()
            .all(|s| s.t0 == first.t0 && s.h == first.h && s.n == first.n)
        {
            return std::array::from_fn(|k| splines[k].eval(t));
        }
        match first.basis(t) {
            Some(basis) => std::array::from_fn(|k| splines[k].combine(&basis)),
            None => [(f64::NAN, f64::NAN, f64::NAN); K],
        }
    }

    /// The interval and the four basis functions (and their first two derivatives in `u`) at
    /// `t` [t], whether `t` lies outside the span; `None` for a non-finite `t`.
    #[inline]
    fn basis(&self, t: f64) -> Option<Basis> {
        let span = self.n as f64;
        let u = (t - self.t0) / self.h;
        if !u.is_finite() {
            return None;
        }
        let (uc, rest) = if u < 0.0 {
            (0.0, true)
        } else if u > span {
            (span, true)
        } else {
            (u, false)
        };
        // `uc >= 0`: truncation is its floor (without a libm call on baseline x86-64).
        let i = (uc as usize).min(self.n - 1);
        // The four basis functions on the interval, at f = u - i in [0, 1] (beta at
        // f + 1, f, f - 1, f - 2), expanded: no branches.
        let f = uc - i as f64;
        let g = 1.0 - f;
        let (f2, f3) = (f * f, f * f * f);
        Some(Basis {
            i,
            rest,
            b: [
                g * g * g / 6.0,
                (3.0 * f3 - 6.0 * f2 + 4.0) / 6.0,
                (-3.0 * f3 + 3.0 * f2 + 3.0 * f + 1.0) / 6.0,
                f3 / 6.0,
            ],
            b1: [
                -0.5 * g * g,
                1.5 * f2 - 2.0 * f,
                -1.5 * f2 + f + 0.5,
                0.5 * f2,
            ],
            b2: [g, 3.0 * f - 2.0, 1.0 - 3.0 * f, f],
        })
    }

    /// `(s, s', s'')` from the basis at some `t` (see [`UniformBSpline::basis`]).
    // Four index-parallel arrays summed in index order (the order `eval` always had).
    #[allow(clippy::needless_range_loop)]
    #[inline]
    fn combine(&self, basis: &Basis) -> (f64, f64, f64) {
        let c = &self.coef[basis.i..basis.i + 4];
        let (mut s, mut d, mut dd) = (0.0, 0.0, 0.0);
        for k in 0..4 {
            s += c[k] * basis.b[k];
            d += c[k] * basis.b1[k];
            dd += c[k] * basis.b2[k];
        }
        if basis.rest {
            (s, 0.0, 0.0)
        } else {
            (s, d / self.h, dd / (self.h * self.h))
        }
    }

    /// `(t0, h)` [t]: the knots are at `t0 + j h`, `j = 0..=n` (the curve's jerk may jump
    /// there).
    pub fn knot_grid(&self) -> (f64, f64) {
        (self.t0, self.h)
    }

    /// The value at `t` (see [`UniformBSpline::eval`]).
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `eval_many` is `eval` of each spline bit for bit: on a shared grid (inside, at the
    /// knots, outside the span, non-finite times) and on differing grids (the fallback).
    #[test]
    fn eval_many_is_eval_bit_for_bit() {
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
        let fit = |t0: f64, h: f64, n: usize, w: f64| {
            let y: Vec<f64> = t.iter().map(|&x| (w * x).sin() + 0.1 * x * x).collect();
            UniformBSpline::fit(t0, h, n, &t, &y).expect("fits")
        };
        let same = [
            fit(0.0, 0.1, 20, 1.0),
            fit(0.0, 0.1, 20, 3.0),
            fit(0.0, 0.1, 20, 7.0),
        ];
        let mixed = [
            fit(0.0, 0.1, 20, 1.0),
            fit(-0.05, 0.125, 17, 3.0),
            fit(0.0, 0.2, 10, 7.0),
        ];
        let times = (-30..260).map(|k| k as f64 * 0.0083).chain([
            0.0,
            0.1,
            1.0,
            2.0,
            f64::NAN,
            f64::INFINITY,
            -1e300,
        ]);
        let bits = |v: (f64, f64, f64)| (v.0.to_bits(), v.1.to_bits(), v.2.to_bits());
        for x in times {
            for set in [&same, &mixed] {
                let many = UniformBSpline::eval_many(set, x);
                for (s, m) in set.iter().zip(many) {
                    assert_eq!(bits(s.eval(x)), bits(m), "t = {x}");
                }
            }
        }
    }

    /// Cubic B-splines reproduce cubic polynomials: a least-squares fit to exact samples of
    /// one is the polynomial itself, to the rounding of the banded solve and its 1e-12
    /// ridge (1e-9 in value; the derivatives divide by h and h^2).
    #[test]
    fn reproduces_a_cubic_and_its_derivatives() {
        let p = |t: f64| {
            (
                0.3 - 1.2 * t + 0.7 * t * t - 0.2 * t * t * t,
                -1.2 + 1.4 * t - 0.6 * t * t,
                1.4 - 1.2 * t,
            )
        };
        let ts: Vec<f64> = (0..=400).map(|i| 0.01 * i as f64).collect();
        let ys: Vec<f64> = ts.iter().map(|&t| p(t).0).collect();
        let s = UniformBSpline::fit(0.0, 0.25, 16, &ts, &ys).unwrap();
        for i in 0..=96 {
            let t = 0.0413 * i as f64;
            let (v, d, dd) = s.eval(t);
            let (pv, pd, pdd) = p(t);
            assert!(
                (v - pv).abs() < 1e-9 && (d - pd).abs() < 1e-8 && (dd - pdd).abs() < 1e-7,
                "t {t}: {:?} vs {:?}",
                (v, d, dd),
                (pv, pd, pdd)
            );
        }
    }

    /// C2 at the knots: one-sided limits 1e-9 apart differ by the change of smooth pieces
    /// over 2e-9 (second derivative < 100, third < 1e4 here), where a jump would be O(1).
    #[test]
    fn is_c2_and_bounded_at_a_kink() {
        // |t - 1|: a slope jump of 2 at t = 1.
        let ts: Vec<f64> = (0..=2000).map(|i| 0.001 * i as f64).collect();
        let ys: Vec<f64> = ts.iter().map(|&t| (t - 1.0).abs()).collect();
        let h = 0.05;
        let s = UniformBSpline::fit(0.0, h, 40, &ts, &ys).unwrap();
        for j in 1..40 {
            let t = j as f64 * h;
            let (a, b) = (s.eval(t - 1e-9), s.eval(t + 1e-9));
            assert!(
                (a.0 - b.0).abs() < 1e-8 && (a.1 - b.1).abs() < 1e-6 && (a.2 - b.2).abs() < 1e-4,
                "t {t}: {a:?} {b:?}"
            );
        }
        // The kink is rounded over about a knot spacing: curvature of order jump / h, not
        // jump / (sample spacing).
        let worst = ts.iter().map(|&t| s.eval(t).2.abs()).fold(0.0, f64::max);
        assert!(worst < 2.0 * 2.0 / h && worst > 0.5 / h, "{worst}");
        // Away from the kink the fit follows the data.
        assert!((s.value(0.5) - 0.5).abs() < 1e-3 && (s.value(1.6) - 0.6).abs() < 1e-3);
    }

    /// `fit_many` is `fit` of each series bit for bit (one with a kink, one smooth, one
    /// constant; samples beyond the span ignored alike), and names the first bad series'
    /// error.
    #[test]
    fn fit_many_is_fit_bit_for_bit() {
        let t: Vec<f64> = (0..=900).map(|k| k as f64 * 0.0023 - 0.05).collect();
        let kink: Vec<f64> = t.iter().map(|&x| (x - 0.7).abs()).collect();
        let smooth: Vec<f64> = t.iter().map(|&x| (3.0 * x).sin()).collect();
        let flat = vec![0.25; t.len()];
        let many =
            UniformBSpline::fit_many(0.0, 0.05, 40, &t, [&kink, &smooth, &flat]).expect("fits");
        for (m, y) in many.iter().zip([&kink, &smooth, &flat]) {
            let one = UniformBSpline::fit(0.0, 0.05, 40, &t, y).expect("fits");
            assert_eq!(m, &one);
            let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(bits(m.coef.clone()), bits(one.coef));
        }
        let short = &smooth[1..];
        match UniformBSpline::fit_many(0.0, 0.05, 40, &t, [&kink, short]) {
            Err(SplineError::LengthMismatch { found, .. }) => assert_eq!(found, t.len() - 1),
            other => panic!("{other:?}"),
        }
        let mut bad = flat.clone();
        bad[17] = f64::NAN;
        match UniformBSpline::fit_many(0.0, 0.05, 40, &t, [&kink, &smooth, &bad]) {
            Err(SplineError::NonFinite { array, index, .. }) => {
                assert_eq!((array, index), ("values", 17));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(UniformBSpline::fit(0.0, 0.0, 4, &[0.0], &[0.0]).is_err());
        assert!(UniformBSpline::fit(0.0, 0.1, 0, &[0.0], &[0.0]).is_err());
        assert!(UniformBSpline::fit(0.0, 0.1, 4, &[0.0, 0.1], &[0.0]).is_err());
        assert!(UniformBSpline::fit(0.0, 0.1, 4, &[0.0, 0.1], &[0.0, f64::NAN]).is_err());
    }
}

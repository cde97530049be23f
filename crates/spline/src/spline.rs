//! The cubic spline in second-derivative form (Huang et al. 1999, Appendix A, eqs. 10-12).
//!
//! Units: the spline is unit-agnostic. `[t]` is the unit of the knots (abscissae), `[f]` the
//! unit of the values; slopes are in `[f/t]` and second derivatives in `[f/t^2]`.

use crate::error::SplineError;

/// End condition of a clamped or natural spline (the paper's two cases).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    /// Prescribed first derivative at that end [f/t] (scipy `bc_type` `(1, d)`).
    Clamped(f64),
    /// Zero second derivative at that end (scipy `bc_type` `"natural"`, i.e. `(2, 0.0)`).
    Natural,
}

/// General end condition: prescribed first or second derivative at that end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndCondition {
    /// Prescribed first derivative S' at that end [f/t] (scipy `bc_type` `(1, v)`).
    Slope(f64),
    /// Prescribed second derivative S'' at that end [f/t^2] (scipy `bc_type` `(2, v)`).
    Curvature(f64),
}

impl From<Boundary> for EndCondition {
    /// `Clamped(d)` -> `Slope(d)` [f/t]; `Natural` -> `Curvature(0.0)` [f/t^2].
    fn from(b: Boundary) -> Self {
        match b {
            Boundary::Clamped(d) => EndCondition::Slope(d),
            Boundary::Natural => EndCondition::Curvature(0.0),
        }
    }
}

impl EndCondition {
    fn value_and_kind(self) -> (f64, &'static str) {
        match self {
            EndCondition::Slope(v) => (v, "slope"),
            EndCondition::Curvature(v) => (v, "curvature"),
        }
    }
}

/// A C2 cubic spline through `n >= 2` knots, stored as knots `t_j` \[t\], values `f_j` \[f\]
/// and second derivatives `M_j` [f/t^2] (eq. 10).
///
/// Inside `[t_1, t_n]` it is the interpolating cubic spline; outside it continues the end
/// cubic (the same extrapolation as scipy's `CubicSpline` with `extrapolate=True`).
/// Evaluation at a non-finite time returns NaN (value and derivatives alike).
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    values: Vec<f64>,
    m: Vec<f64>,
}

/// Checks the inputs; returns the number of knots.
fn validate(
    knots: &[f64],
    values: &[f64],
    start: EndCondition,
    end: EndCondition,
) -> Result<usize, SplineError> {
    let n = knots.len();
    if n < 2 {
        return Err(SplineError::TooFewKnots { found: n });
    }
    if values.len() != n {
        return Err(SplineError::LengthMismatch {
            array: "values",
            expected: n,
            found: values.len(),
            per: "knot",
        });
    }
    for (array, xs) in [("knots", knots), ("values", values)] {
        if let Some((index, &value)) = xs.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(SplineError::NonFinite {
                array,
                index,
                value,
            });
        }
    }
    if let Some(i) = (1..n).find(|&i| knots[i] <= knots[i - 1]) {
        return Err(SplineError::NotIncreasing {
            index: i,
            previous: knots[i - 1],
            value: knots[i],
        });
    }
    for (name, cond) in [("start", start), ("end", end)] {
        let (value, kind) = cond.value_and_kind();
        if !value.is_finite() {
            return Err(SplineError::NonFiniteBoundary {
                end: name,
                kind,
                value,
            });
        }
    }
    Ok(n)
}

impl CubicSpline {
    /// Clamped or natural spline through `(knots[j], values[j])`.
    ///
    /// `knots` \[t\] strictly increasing, finite, at least 2; `values` \[f\] finite, one per knot.
    /// `start`/`end`: [`Boundary::Clamped`] slope [f/t] or [`Boundary::Natural`].
    /// Equals scipy's `CubicSpline(knots, values, bc_type=(start, end))`.
    /// O(n) time; allocates only the spline's own storage.
    pub fn new(
        knots: &[f64],
        values: &[f64],
        start: Boundary,
        end: Boundary,
    ) -> Result<Self, SplineError> {
        Self::with_end_conditions(knots, values, start.into(), end.into())
    }

    /// The spline `sum_i w_i S_i` of `terms = [(w_i, S_i)]`, all on the same knots: a cubic
    /// spline is linear in its data, so the combination is the spline of the combined
    /// values and second derivatives (it interpolates `sum_i w_i f_ij` with the combined end
    /// conditions). `w_i` [-] finite.
    ///
    /// Errors: no term or splines on different knots ([`SplineError::KnotsDiffer`]); a
    /// non-finite weight or combined coefficient ([`SplineError::NonFinite`] on `values`).
    pub fn combination(terms: &[(f64, &CubicSpline)]) -> Result<Self, SplineError> {
        let Some(&(_, first)) = terms.first() else {
            return Err(SplineError::KnotsDiffer { index: 0 });
        };
        if let Some(index) = terms.iter().position(|(_, s)| s.knots != first.knots) {
            return Err(SplineError::KnotsDiffer { index });
        }
        let n = first.knots.len();
        let mut values = vec![0.0; n];
        let mut m = vec![0.0; n];
        for &(w, s) in terms {
            for j in 0..n {
                values[j] += w * s.values[j];
                m[j] += w * s.m[j];
            }
        }
        for (j, (&v, &mj)) in values.iter().zip(&m).enumerate() {
            if !(v.is_finite() && mj.is_finite()) {
                return Err(SplineError::NonFinite {
                    array: "values",
                    index: j,
                    value: if v.is_finite() { mj } else { v },
                });
            }
        }
        Ok(CubicSpline {
            knots: first.knots.clone(),
            values,
            m,
        })
    }

    /// Spline through `(knots[j], values[j])` with a prescribed first ([`EndCondition::Slope`],
    /// [f/t]) or second ([`EndCondition::Curvature`], [f/t^2]) derivative at each end.
    ///
    /// Solves the tridiagonal system of eqs. 11-12 (end rows as corrected in the method
    /// notes) for the second derivatives `M_j` [f/t^2] by the Thomas algorithm, which is
    /// stable here because every row is strictly diagonally dominant (diagonal 2, off-diagonal
    /// sum at most 1). O(n) time; the three stored vectors are the only allocations (the
    /// values vector doubles as the solver's scratch and is refilled afterwards).
    pub fn with_end_conditions(
        knots: &[f64],
        values: &[f64],
        start: EndCondition,
        end: EndCondition,
    ) -> Result<Self, SplineError> {
        let n = validate(knots, values, start, end)?;
        let f = values;
        // `cp` holds the modified super-diagonal of the Thomas sweep, `m` the modified
        // right-hand side and then the solution. Row i is
        //   lower_i M_{i-1} + 2 M_i + upper_i M_{i+1} = r_i.
        let mut cp = vec![0.0; n];
        let mut m = vec![0.0; n];

        // Row 0 (start condition).
        let h0 = knots[1] - knots[0];
        let c0 = (f[1] - f[0]) / h0;
        let (upper0, r0) = match start {
            // 2 M_1 + M_2 = (6 / h_1) ((f_2 - f_1) / h_1 - d_1)  (corrected eq. 12)
            EndCondition::Slope(d) => (1.0, 6.0 / h0 * (c0 - d)),
            // 2 M_1 = 2 v
            EndCondition::Curvature(v) => (0.0, 2.0 * v),
        };
        cp[0] = upper0 / 2.0;
        m[0] = r0 / 2.0;

        // Interior rows (eq. 11 divided by (h_{j-1} + h_j) / 6):
        //   a_j M_{j-1} + 2 M_j + b_j M_{j+1} = d_j,
        //   a_j = h_{j-1} / (h_{j-1} + h_j), b_j = h_j / (h_{j-1} + h_j),
        //   d_j = 6 (c_j - c_{j-1}) / (h_{j-1} + h_j).
        let mut h_prev = h0;
        let mut c_prev = c0;
        for i in 1..n - 1 {
            let h = knots[i + 1] - knots[i];
            let c = (f[i + 1] - f[i]) / h;
            let sum = h_prev + h;
            let a = h_prev / sum;
            let b = h / sum;
            let r = 6.0 * (c - c_prev) / sum;
            let w = 2.0 - a * cp[i - 1];
            cp[i] = b / w;
            m[i] = (r - a * m[i - 1]) / w;
            h_prev = h;
            c_prev = c;
        }

        // Row n-1 (end condition).
        let (lower, r) = match end {
            // M_{n-1} + 2 M_n = (6 / h_{n-1}) (d_n - (f_n - f_{n-1}) / h_{n-1})
            EndCondition::Slope(d) => (1.0, 6.0 / h_prev * (d - c_prev)),
            // 2 M_n = 2 v
            EndCondition::Curvature(v) => (0.0, 2.0 * v),
        };
        let w = 2.0 - lower * cp[n - 2];
        m[n - 1] = (r - lower * m[n - 2]) / w;

        // Back substitution.
        for i in (0..n - 1).rev() {
            m[i] -= cp[i] * m[i + 1];
        }
        if let Some((index, &value)) = m.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(SplineError::Overflow { index, value });
        }
        // The scratch becomes the stored values.
        cp.copy_from_slice(f);
        Ok(Self {
            knots: knots.to_vec(),
            values: cp,
            m,
        })
    }

    /// The knots `t_j` \[t\], strictly increasing.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The values at the knots `f_j = S(t_j)` \[f\].
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The second derivatives at the knots `M_j = S''(t_j)` [f/t^2] (the solution of eq. 11).
    pub fn second_derivatives(&self) -> &[f64] {
        &self.m
    }

    /// Number of knots `n` (at least 2).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.knots.len()
    }

    /// The interpolation domain `(t_1, t_n)` \[t\]; outside it the spline extrapolates.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// Number of cubic pieces `n - 1`.
    pub fn intervals(&self) -> usize {
        self.knots.len() - 1
    }

    /// Index `j` of the piece used at time `t` \[t\]: `t_j <= t < t_{j+1}`, clamped to
    /// `0..=n-2` (so `t_n` and later use the last piece). O(log n). NaN gives 0.
    pub fn interval(&self, t: f64) -> usize {
        let n = self.knots.len();
        self.knots[1..n - 1].partition_point(|&k| k <= t)
    }

    /// Like [`Self::interval`], starting from a previous answer `hint`: O(1) when `t` lies
    /// in the hinted piece or the next one, O(log n) binary search otherwise. Any `hint`
    /// is accepted (out-of-range hints are clamped).
    pub fn interval_from(&self, t: f64, hint: usize) -> usize {
        let k = &self.knots;
        let n = k.len();
        let last = n - 2;
        let j = hint.min(last);
        if t >= k[j] {
            if j == last || t < k[j + 1] {
                j
            } else if j + 1 == last || t < k[j + 2] {
                j + 1
            } else {
                j + 2 + k[j + 3..n - 1].partition_point(|&x| x <= t)
            }
        } else {
            // t < k[j] (or NaN): the answer lies in 0..j.
            k[1..j.max(1)].partition_point(|&x| x <= t)
        }
    }

    /// Value, first and second derivative `(S, S', S'')` [f, f/t, f/t^2] at `t` \[t\].
    /// O(log n), no allocation. Non-finite `t` gives `(NaN, NaN, NaN)`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        if !t.is_finite() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        self.eval_at(self.interval(t), t)
    }

    /// [`Self::eval`] with the interval `j = self.interval(t)` already known, or known from
    /// a spline with the same knots (its [`Self::interval`] is a function of the knots
    /// alone): the same result, bit for bit, without the search. Curves sharing knots (a
    /// basis) locate `t` once. `j` past the last piece is clamped; non-finite `t` gives NaNs.
    pub fn eval_in(&self, j: usize, t: f64) -> (f64, f64, f64) {
        if !t.is_finite() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        self.eval_at(j.min(self.knots.len() - 2), t)
    }

    /// Like [`Self::eval`], with an interval hint that is read and updated: O(1) amortised
    /// for increasing times (see [`Self::interval_from`]). Start with `*hint = 0`.
    /// A non-finite `t` gives NaNs and leaves the hint unchanged.
    pub fn eval_with_hint(&self, t: f64, hint: &mut usize) -> (f64, f64, f64) {
        if !t.is_finite() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let j = self.interval_from(t, *hint);
        *hint = j;
        self.eval_at(j, t)
    }

    /// Value `S(t)` \[f\] at `t` \[t\]; NaN for non-finite `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// First derivative `S'(t)` [f/t] at `t` \[t\]; NaN for non-finite `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t).1
    }

    /// Second derivative `S''(t)` [f/t^2] at `t` \[t\]; NaN for non-finite `t`.
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.eval(t).2
    }

    /// `(S, S', S'')` [f, f/t, f/t^2] of piece `interval` (the cubic of `[t_j, t_{j+1}]`,
    /// eq. 10) at any `t` \[t\], inside the piece or not; `None` if `interval >= n - 1`.
    /// Useful to take left and right limits at a knot. Non-finite `t` gives NaNs.
    pub fn eval_on_interval(&self, interval: usize, t: f64) -> Option<(f64, f64, f64)> {
        if interval + 1 >= self.knots.len() {
            return None;
        }
        if !t.is_finite() {
            return Some((f64::NAN, f64::NAN, f64::NAN));
        }
        Some(self.piece(interval, t))
    }

    /// Evaluates at every `ts[i]` \[t\] into `values[i]` \[f\], `d1[i]` [f/t], `d2[i]` [f/t^2]
    /// with an interval cursor: O(1) amortised per point when `ts` is increasing (any
    /// order gives correct results, at O(log n) per out-of-order point). No allocation.
    /// Errors if a buffer's length differs from `ts.len()`.
    pub fn eval_sorted_into(
        &self,
        ts: &[f64],
        values: &mut [f64],
        d1: &mut [f64],
        d2: &mut [f64],
    ) -> Result<(), SplineError> {
        for (array, len) in [("values", values.len()), ("d1", d1.len()), ("d2", d2.len())] {
            if len != ts.len() {
                return Err(SplineError::LengthMismatch {
                    array,
                    expected: ts.len(),
                    found: len,
                    per: "time",
                });
            }
        }
        let mut hint = 0;
        for (i, &t) in ts.iter().enumerate() {
            let (s, ds, dds) = self.eval_with_hint(t, &mut hint);
            values[i] = s;
            d1[i] = ds;
            d2[i] = dds;
        }
        Ok(())
    }

    /// Evaluation on piece `j` (already located) at finite `t`; extrapolates outside.
    #[inline]
    fn eval_at(&self, j: usize, t: f64) -> (f64, f64, f64) {
        let n = self.knots.len();
        if t < self.knots[0] {
            self.taylor(0, 0, t)
        } else if t > self.knots[n - 1] {
            self.taylor(n - 2, n - 1, t)
        } else {
            self.piece(j, t)
        }
    }

    /// Eq. 10 on piece `j`, written with `w = (t - t_j) / h_j`:
    /// `S = (1-w) f_j + w f_{j+1} + h^2/6 [M_j ((1-w)^3 - (1-w)) + M_{j+1} (w^3 - w)]`.
    /// At `t = t_j` and `t = t_{j+1}` it returns `f_j` and `f_{j+1}` exactly.
    #[inline]
    fn piece(&self, j: usize, t: f64) -> (f64, f64, f64) {
        let (t0, t1) = (self.knots[j], self.knots[j + 1]);
        let (f0, f1) = (self.values[j], self.values[j + 1]);
        let (m0, m1) = (self.m[j], self.m[j + 1]);
        let h = t1 - t0;
        let w = (t - t0) / h;
        let u = 1.0 - w;
        let h6 = h / 6.0;
        let s = u * f0 + w * f1 + h * h6 * (m0 * (u * u * u - u) + m1 * (w * w * w - w));
        let ds = (f1 - f0) / h + h6 * (m0 * (1.0 - 3.0 * u * u) + m1 * (3.0 * w * w - 1.0));
        let dds = u * m0 + w * m1;
        (s, ds, dds)
    }

    /// The end cubic of piece `j` expanded about its end knot `e` (Taylor form, exact for
    /// a cubic): better conditioned than eq. 10 far outside the piece.
    #[inline]
    fn taylor(&self, j: usize, e: usize, t: f64) -> (f64, f64, f64) {
        let (t0, t1) = (self.knots[j], self.knots[j + 1]);
        let h = t1 - t0;
        let (m0, m1) = (self.m[j], self.m[j + 1]);
        let c = (self.values[j + 1] - self.values[j]) / h;
        let jerk = (m1 - m0) / h;
        let (slope, m_e) = if e == j {
            (c - h * (2.0 * m0 + m1) / 6.0, m0)
        } else {
            (c + h * (m0 + 2.0 * m1) / 6.0, m1)
        };
        let dt = t - self.knots[e];
        let f_e = self.values[e];
        let s = f_e + dt * (slope + dt * (0.5 * m_e + dt * jerk / 6.0));
        let ds = slope + dt * (m_e + 0.5 * dt * jerk);
        let dds = m_e + dt * jerk;
        (s, ds, dds)
    }
}

//! Cubic splines with value, slope and curvature prescribed at both ends.
//!
//! A clamped cubic spline fixes the end slopes; to also fix the end curvatures, one extra
//! knot with a free value is inserted in the first and in the last interval (at their
//! midpoints; at 1/3 and 2/3 when there is a single interval). The spline is linear in its
//! data (values and end slopes), so the two free values solve a 2x2 linear system built
//! from three auxiliary splines. The result is one C2 cubic spline.

use nalgebra::{DMatrix, DVector};
use walkspec_spline::{Boundary, CubicSpline};

use crate::GaitError;

/// Value, slope [f/t] and curvature [f/t^2] at one end.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct EndState {
    /// [f/t] first derivative.
    pub(crate) slope: f64,
    /// [f/t^2] second derivative.
    pub(crate) curvature: f64,
}

impl EndState {
    /// At rest: zero slope and zero curvature.
    pub(crate) const REST: EndState = EndState {
        slope: 0.0,
        curvature: 0.0,
    };
}

/// The C2 cubic spline through `(knots[j], values[j])` (at least 2 knots) with the given
/// slope and curvature at both ends, using two extra free knots (see the module docs).
pub(crate) fn spline_with_ends(
    knots: &[f64],
    values: &[f64],
    start: EndState,
    end: EndState,
) -> Result<CubicSpline, GaitError> {
    let n = knots.len();
    debug_assert!(n >= 2 && values.len() == n);
    let (ta, tb) = if n == 2 {
        let h = knots[1] - knots[0];
        (knots[0] + h / 3.0, knots[0] + 2.0 * h / 3.0)
    } else {
        (
            0.5 * (knots[0] + knots[1]),
            0.5 * (knots[n - 2] + knots[n - 1]),
        )
    };
    // Full knot vector: ta inserted after knots[0], tb before knots[n-1].
    let mut t = Vec::with_capacity(n + 2);
    t.push(knots[0]);
    t.push(ta);
    t.extend_from_slice(&knots[1..n - 1]);
    t.push(tb);
    t.push(knots[n - 1]);
    // Values with the free ones set to (ua, ub); `scale` = 0 zeroes the given values.
    let fill = |ua: f64, ub: f64, scale: f64| -> Vec<f64> {
        let mut f = Vec::with_capacity(n + 2);
        f.push(scale * values[0]);
        f.push(ua);
        f.extend(values[1..n - 1].iter().map(|v| scale * v));
        f.push(ub);
        f.push(scale * values[n - 1]);
        f
    };
    let (t_first, t_last) = (knots[0], knots[n - 1]);
    let clamped = |f: &[f64], s0: f64, s1: f64| {
        CubicSpline::new(&t, f, Boundary::Clamped(s0), Boundary::Clamped(s1))
    };
    let base = clamped(&fill(0.0, 0.0, 1.0), start.slope, end.slope)?;
    let sa = clamped(&fill(1.0, 0.0, 0.0), 0.0, 0.0)?;
    let sb = clamped(&fill(0.0, 1.0, 0.0), 0.0, 0.0)?;
    // Curvatures at both ends: base + ua sa + ub sb = targets (Cramer's rule, its
    // determinant checked; the matrix is well conditioned: each free knot dominates the
    // curvature at its own end).
    let r0 = start.curvature - base.second_derivative(t_first);
    let r1 = end.curvature - base.second_derivative(t_last);
    let (a00, a01) = (sa.second_derivative(t_first), sb.second_derivative(t_first));
    let (a10, a11) = (sa.second_derivative(t_last), sb.second_derivative(t_last));
    let det = a00 * a11 - a01 * a10;
    let scale = (a00 * a11).abs() + (a01 * a10).abs();
    if !(det.abs() > SINGULAR_PIVOT * 2.0 * scale && det.is_finite()) {
        return Err(GaitError::SingularSystem {
            size: 2,
            reason: format!("end-curvature determinant {det:e} of terms {scale:e}"),
        });
    }
    let ua = (r0 * a11 - a01 * r1) / det;
    let ub = (a00 * r1 - a10 * r0) / det;
    Ok(clamped(&fill(ua, ub, 1.0), start.slope, end.slope)?)
}

/// A linear condition on a spline S: `S^(order)(t) - S^(order)(t_ref) = target` (`t_ref`
/// given) or `S^(order)(t) = target`, order 1, 2 or 3. The third derivative is piecewise
/// constant: at a knot it is taken on the interval to its right, except at the last knot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Condition {
    /// [t] where the derivative is taken.
    pub(crate) t: f64,
    /// [t] the reference time whose derivative is subtracted, if any.
    pub(crate) t_ref: Option<f64>,
    /// Derivative order: 1, 2 or 3.
    pub(crate) order: u8,
    /// [f/t^order] required value.
    pub(crate) target: f64,
}

/// Third derivative [f/t^3] of `s` at `t`: on the interval to the right of `t`, or to the
/// left when `from_left` (and always the last interval at the last knot).
pub(crate) fn third_derivative(s: &CubicSpline, t: f64, from_left: bool) -> f64 {
    let k = s.knots();
    let m = s.second_derivatives();
    let n = k.len();
    let p = if from_left {
        k.partition_point(|&x| x < t)
    } else {
        k.partition_point(|&x| x <= t)
    };
    let j = p.saturating_sub(1).min(n - 2);
    (m[j + 1] - m[j]) / (k[j + 1] - k[j])
}

impl Condition {
    /// The condition's left-hand side (without the target) for spline `s`.
    fn apply(&self, s: &CubicSpline) -> f64 {
        let order = self.order;
        let d = |t: f64| match order {
            1 => s.derivative(t),
            2 => s.second_derivative(t),
            _ => third_derivative(s, t, false),
        };
        d(self.t) - self.t_ref.map_or(0.0, d)
    }
}

/// The clamped C2 cubic spline through `(knots[j], values[j])` with end slopes
/// `start_slope`, `end_slope` [f/t], in which the values at the knot indices `free` are
/// unknowns chosen so that every condition of `conds` holds (as many conditions as free
/// values). The spline is linear in its values, so the unknowns solve a small dense linear
/// system built from one base spline and one unit response per free value.
pub(crate) fn spline_with_conditions(
    knots: &[f64],
    values: &[f64],
    start_slope: f64,
    end_slope: f64,
    free: &[usize],
    conds: &[Condition],
) -> Result<CubicSpline, GaitError> {
    let m = free.len();
    debug_assert_eq!(m, conds.len());
    let clamped = |f: &[f64], s0: f64, s1: f64| {
        CubicSpline::new(knots, f, Boundary::Clamped(s0), Boundary::Clamped(s1))
    };
    let mut f = values.to_vec();
    for &i in free {
        f[i] = 0.0;
    }
    let base = clamped(&f, start_slope, end_slope)?;
    // a[(c, j)]: condition c (without its target) of the unit response of free value j.
    let mut a = DMatrix::zeros(m, m);
    let mut unit = vec![0.0; knots.len()];
    for (j, &i) in free.iter().enumerate() {
        unit[i] = 1.0;
        let s = clamped(&unit, 0.0, 0.0)?;
        unit[i] = 0.0;
        for (c, cond) in conds.iter().enumerate() {
            a[(c, j)] = cond.apply(&s);
        }
    }
    let b = DVector::from_iterator(m, conds.iter().map(|c| c.target - c.apply(&base)));
    let u = solve_checked(a, b)?;
    for (j, &i) in free.iter().enumerate() {
        f[i] = u[j];
    }
    Ok(clamped(&f, start_slope, end_slope)?)
}

/// Pivots of the LU factorization at or below this fraction of the largest one (times the
/// dimension) make the system numerically singular: its solution would be rounding noise.
const SINGULAR_PIVOT: f64 = f64::EPSILON;

/// Solves the square system `a u = b` by LU with partial pivoting; a singular or
/// numerically singular `a` (a zero pivot, or one below [`SINGULAR_PIVOT`] relative to the
/// largest) is [`GaitError::SingularSystem`], never a division by zero.
pub(crate) fn solve_checked(a: DMatrix<f64>, b: DVector<f64>) -> Result<DVector<f64>, GaitError> {
    let m = a.nrows();
    if m == 0 {
        return Ok(b);
    }
    let lu = a.lu();
    let pivots = lu.u().diagonal().map(f64::abs);
    let (smallest, largest) = (pivots.min(), pivots.max());
    let singular = |reason: String| GaitError::SingularSystem { size: m, reason };
    if !(largest.is_finite() && smallest > SINGULAR_PIVOT * m as f64 * largest) {
        return Err(singular(format!(
            "smallest LU pivot {smallest:e}, largest {largest:e}"
        )));
    }
    match lu.solve(&b) {
        Some(u) if u.iter().all(|x| x.is_finite()) => Ok(u),
        _ => Err(singular("non-finite solution".into())),
    }
}

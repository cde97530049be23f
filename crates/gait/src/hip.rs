//! One hip coordinate (x or z, one basis function of it) as three C2-joined pieces: the
//! start ramp, the exactly periodic steps, the stop ramp.
//!
//! The periodic steps repeat every step period `T_c` with a drift per step (`D_s` for x, 0
//! for z). They are the middle period of a cubic spline through the periodic knots of
//! `2 SPAN + 1` steps, shifted: the influence of that spline's far ends on its middle decays
//! as `(2 - sqrt 3)^(2 SPAN)` (about 1e-14 for `SPAN = 12`), so the middle period is the
//! periodic spline, and the walk's hip is periodic to rounding for any number of steps. (One
//! global spline with periodicity imposed as conditions at the first single support
//! propagates an unstable mode, `2 + sqrt 3` per knot, that its far end must cancel: beyond
//! about twelve steps rounding wins.) Each ramp is its own spline, joined to the periodic
//! piece with equal value, slope and curvature.

use walkspec_spline::CubicSpline;

use crate::GaitError;
use crate::curve::{Condition, spline_with_conditions};

/// Periodic knots' steps on each side of the middle step of the long spline.
const SPAN: i64 = 12;

/// The periodic knots of one step: `(phase [s] from the step's start, value)` pairs, in
/// phase order within `[0, T_c)`.
pub(crate) type StepKnots = Vec<(f64, f64)>;

/// One hip coordinate (one basis function), see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HipCurve {
    start: CubicSpline,
    periodic: CubicSpline,
    stop: CubicSpline,
    /// [s] Start of step 0 (the periodic piece's phase origin).
    t0: f64,
    /// [s] Step period.
    tc: f64,
    /// Value gained per step by the periodic piece.
    drift: f64,
    /// [s] The joins with the ramps.
    join_start: f64,
    join_stop: f64,
}

/// Where a time falls on a [`HipCurve`] ([`HipCurve::locate`]): the piece, its spline's
/// interval, and the time on that spline [s] (for the periodic piece also the number of
/// whole periods from `t0`, a float).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Located {
    Start(usize, f64),
    Periodic(usize, f64, f64),
    Stop(usize, f64),
}

/// A ramp's data: knot times (in order), their values (the free ones ignored), the indices
/// of the free knots, and the slope and curvature at its two ends.
pub(crate) struct Ramp<'a> {
    pub(crate) knots: &'a [f64],
    pub(crate) values: &'a [f64],
    pub(crate) free: &'a [usize],
}

impl HipCurve {
    /// Builds the curve. `step` holds the periodic knots of step 0 (phases in `[0, T_c)`),
    /// each step adding `drift`; `start` ramps from rest (zero slope and curvature at its
    /// first knot) to the periodic piece at its last knot `join_start`, `stop` from the
    /// periodic piece at its first knot `join_stop` to rest. The ramps' knot values at the
    /// joins are replaced by the periodic piece's.
    pub(crate) fn new(
        step: &StepKnots,
        drift: f64,
        t0: f64,
        tc: f64,
        start: Ramp<'_>,
        stop: Ramp<'_>,
    ) -> Result<HipCurve, GaitError> {
        let mut knots = Vec::with_capacity(step.len() * (2 * SPAN as usize + 1));
        let mut values = Vec::with_capacity(knots.capacity());
        for k in -SPAN..=SPAN {
            for &(phase, v) in step {
                knots.push(k as f64 * tc + phase);
                values.push(v + k as f64 * drift);
            }
        }
        let periodic = CubicSpline::new(
            &knots,
            &values,
            walkspec_spline::Boundary::Natural,
            walkspec_spline::Boundary::Natural,
        )?;
        let mut curve = HipCurve {
            start: periodic.clone(),
            periodic,
            stop: CubicSpline::new(
                &[0.0, 1.0],
                &[0.0, 0.0],
                walkspec_spline::Boundary::Natural,
                walkspec_spline::Boundary::Natural,
            )?,
            t0,
            tc,
            drift,
            join_start: start.knots[start.knots.len() - 1],
            join_stop: stop.knots[0],
        };
        // Start: rest at its first knot, the periodic state at its last.
        let (x, v, a) = curve.periodic_eval(curve.join_start);
        let mut values = start.values.to_vec();
        let n = values.len();
        values[n - 1] = x;
        let cond = |t: f64, target: f64| Condition {
            t,
            t_ref: None,
            order: 2,
            target,
        };
        curve.start = spline_with_conditions(
            start.knots,
            &values,
            0.0,
            v,
            start.free,
            &[cond(start.knots[0], 0.0), cond(curve.join_start, a)],
        )?;
        // Stop: the periodic state at its first knot, rest at its last.
        let (x, v, a) = curve.periodic_eval(curve.join_stop);
        let mut values = stop.values.to_vec();
        values[0] = x;
        curve.stop = spline_with_conditions(
            stop.knots,
            &values,
            v,
            0.0,
            stop.free,
            &[
                cond(curve.join_stop, a),
                cond(stop.knots[stop.knots.len() - 1], 0.0),
            ],
        )?;
        Ok(curve)
    }

    /// The curve `sum_i w_i C_i` of `terms = [(w_i, C_i)]`, curves of the same walk (same
    /// clock and knots): every piece is linear in its data, so the combination is exact.
    /// What the pattern evaluates once the search has fixed the coefficients (one curve
    /// instead of a basis).
    pub(crate) fn combination(terms: &[(f64, &HipCurve)]) -> Result<HipCurve, GaitError> {
        let piece = |f: fn(&HipCurve) -> &CubicSpline| {
            let parts: Vec<(f64, &CubicSpline)> = terms.iter().map(|&(w, c)| (w, f(c))).collect();
            CubicSpline::combination(&parts)
        };
        let Some(&(_, first)) = terms.first() else {
            return Err(walkspec_spline::SplineError::KnotsDiffer { index: 0 }.into());
        };
        Ok(HipCurve {
            start: piece(|c| &c.start)?,
            periodic: piece(|c| &c.periodic)?,
            stop: piece(|c| &c.stop)?,
            drift: terms.iter().map(|&(w, c)| w * c.drift).sum(),
            ..*first
        })
    }

    /// The periodic piece's `(value, rate, acceleration)` at `t` [s] (any time).
    #[inline]
    fn periodic_eval(&self, t: f64) -> (f64, f64, f64) {
        let u = t - self.t0;
        let k = (u / self.tc).floor();
        let (x, v, a) = self.periodic.eval(u - k * self.tc);
        (x + k * self.drift, v, a)
    }

    /// Where `t` [s] falls on this curve (which piece, which spline interval): the same for
    /// every curve with the same clock and knots ([`HipCurve::same_grid`]), so a basis
    /// locates `t` once and evaluates each curve with [`HipCurve::eval_located`].
    #[inline]
    pub(crate) fn locate(&self, t: f64) -> Located {
        if t < self.join_start {
            Located::Start(self.start.interval(t), t)
        } else if t > self.join_stop {
            Located::Stop(self.stop.interval(t), t)
        } else {
            let u = t - self.t0;
            let k = (u / self.tc).floor();
            let local = u - k * self.tc;
            Located::Periodic(self.periodic.interval(local), local, k)
        }
    }

    /// [`HipCurve::eval`] at a time located on a curve of the same grid: the same result,
    /// bit for bit.
    #[inline]
    pub(crate) fn eval_located(&self, at: Located) -> (f64, f64, f64) {
        match at {
            Located::Start(j, t) => self.start.eval_in(j, t),
            Located::Stop(j, t) => self.stop.eval_in(j, t),
            Located::Periodic(j, local, k) => {
                let (x, v, a) = self.periodic.eval_in(j, local);
                (x + k * self.drift, v, a)
            }
        }
    }

    /// Whether `other` has this curve's clock, joins and knots (bit for bit): then
    /// [`HipCurve::locate`] on either serves both.
    pub(crate) fn same_grid(&self, other: &HipCurve) -> bool {
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        };
        let bits = |c: &HipCurve| [c.t0, c.tc, c.join_start, c.join_stop].map(f64::to_bits);
        bits(self) == bits(other)
            && same(self.start.knots(), other.start.knots())
            && same(self.periodic.knots(), other.periodic.knots())
            && same(self.stop.knots(), other.stop.knots())
    }

    /// `(value, rate, acceleration)` at `t` [s] (the ramps extrapolate beyond their ends;
    /// callers clamp to the walk).
    #[inline]
    pub(crate) fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t < self.join_start {
            self.start.eval(t)
        } else if t > self.join_stop {
            self.stop.eval(t)
        } else {
            self.periodic_eval(t)
        }
    }

    /// [s] Every knot time of the walk's curve in `[t_a, t_b]`: the ramps' and the periodic
    /// knots between the joins (for continuity tests).
    #[cfg(test)]
    pub(crate) fn knots(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.start.knots().to_vec();
        let mut k = ((self.join_start - self.t0) / self.tc).floor() as i64;
        loop {
            let base = self.t0 + k as f64 * self.tc;
            let mut any = false;
            for &kt in self.periodic.knots() {
                let local = kt - (kt / self.tc).floor() * self.tc;
                if (0.0..self.tc).contains(&local) && (kt / self.tc).floor() == 0.0 {
                    let t = base + local;
                    if t > self.join_start && t < self.join_stop {
                        out.push(t);
                    }
                    any = true;
                }
            }
            if !any || base > self.join_stop {
                break;
            }
            k += 1;
        }
        out.extend_from_slice(self.stop.knots());
        out.sort_by(f64::total_cmp);
        out
    }
}

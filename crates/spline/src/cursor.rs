//! A cursor for evaluating a spline along increasing times.

use crate::spline::CubicSpline;

/// Evaluates a [`CubicSpline`] while remembering the last piece used: O(1) amortised for
/// increasing (or slowly varying) times, O(log n) for a jump. Holds no buffers; cheap to
/// create and copy.
#[derive(Debug, Clone, Copy)]
pub struct Cursor<'a> {
    spline: &'a CubicSpline,
    interval: usize,
}

impl<'a> Cursor<'a> {
    /// A cursor on `spline`, starting at the first piece.
    pub fn new(spline: &'a CubicSpline) -> Self {
        Self {
            spline,
            interval: 0,
        }
    }

    /// The spline this cursor reads.
    pub fn spline(&self) -> &'a CubicSpline {
        self.spline
    }

    /// Index of the piece used by the last evaluation (0 before any).
    pub fn interval(&self) -> usize {
        self.interval
    }

    /// `(S, S', S'')` [f, f/t, f/t^2] at `t` \[t\]; non-finite `t` gives NaNs.
    pub fn eval(&mut self, t: f64) -> (f64, f64, f64) {
        self.spline.eval_with_hint(t, &mut self.interval)
    }

    /// `S(t)` \[f\] at `t` \[t\]; NaN for non-finite `t`.
    pub fn value(&mut self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// `S'(t)` [f/t] at `t` \[t\]; NaN for non-finite `t`.
    pub fn derivative(&mut self, t: f64) -> f64 {
        self.eval(t).1
    }

    /// `S''(t)` [f/t^2] at `t` \[t\]; NaN for non-finite `t`.
    pub fn second_derivative(&mut self, t: f64) -> f64 {
        self.eval(t).2
    }
}

impl CubicSpline {
    /// A [`Cursor`] for fast evaluation along increasing times.
    pub fn cursor(&self) -> Cursor<'_> {
        Cursor::new(self)
    }
}

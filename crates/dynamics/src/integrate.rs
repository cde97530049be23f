//! Integrators for stiff contact dynamics on a fixed-size state: classical fixed-step RK4,
//! semi-implicit (symplectic) Euler, and adaptive Dormand-Prince 5(4) with error control.
//!
//! Generic over [`OdeSystem`] with a `[f64; N]` state: a step never allocates.

use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;

/// A first-order ODE `dx/dt = f(t, x)` on a fixed-size state.
///
/// For [`IntegratorKind::SemiImplicitEuler`] the state must be mechanical, `x = [q, v]` with
/// `N / 2` positions then `N / 2` velocities and `dq/dt = v`.
pub trait OdeSystem<const N: usize> {
    /// Writes `dx/dt` at time `t` [s] and state `x` into `dxdt`.
    fn rhs(&mut self, t: f64, x: &[f64; N], dxdt: &mut [f64; N]);
}

/// Which integrator a simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Classical 4th-order Runge-Kutta, fixed step `dt` (4 RHS evaluations a step).
    Rk4,
    /// Semi-implicit (symplectic) Euler, fixed step `dt`: `v += dt a(q, v)`, then
    /// `q += dt v` (1 RHS evaluation a step, order 1, bounded energy error).
    SemiImplicitEuler,
    /// Dormand-Prince 5(4), adaptive step under `rtol`/`atol` (6 RHS evaluations a step
    /// with first-same-as-last reuse).
    DormandPrince,
}

/// Error control of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveControl {
    /// [-] Relative tolerance per state component.
    pub rtol: f64,
    /// [state units] Absolute tolerance per state component.
    pub atol: f64,
    /// [s] Smallest step allowed; below it the integration fails.
    pub dt_min: f64,
    /// [s] Largest step allowed.
    pub dt_max: f64,
}

/// Work counters of an [`Integrator`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegratorStats {
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected (retried) steps of the adaptive integrator.
    pub rejected: u64,
}

/// An integrator with its scratch state, sized once for an `N`-dimensional system.
#[derive(Debug, Clone)]
pub struct Integrator<const N: usize> {
    kind: IntegratorKind,
    dt: f64,
    control: AdaptiveControl,
    /// Current step proposal of the adaptive integrator [s].
    h: f64,
    /// First-same-as-last derivative (valid for `fsal_t`, `fsal_x`).
    fsal: Option<(f64, [f64; N], [f64; N])>,
    stats: IntegratorStats,
}

// Dormand-Prince 5(4) tableau.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: b - b_hat (5th minus 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

/// Relative slack when splitting an interval into fixed steps, so that an interval that is
/// an integer multiple of `dt` up to rounding is not given one extra tiny step.
const STEP_SLACK: f64 = 1e-9;

/// [-] Dormand-Prince takes the whole remainder to its end time `t_end` when the proposed
/// step falls short of it by less than this fraction (the error control still accepts or
/// rejects the longer step), instead of the proposal and then a sliver: every 1 ms output
/// time is an end time, and a proposal just under the interval cost two steps per interval.
/// (MATLAB's `ode45` stretches by 10 %.) Measured on the 6-step walk: 96,540 right-hand
/// sides without, 91,062 at 0.07, 89,448 at 0.1, then more again (0.15: 95,214, the stretched
/// steps rejected: 2,038 rejections against 500); 0.07 leaves the figures' integration error
/// as it was (`docs/performance.md`, sixth sitting).
const STRETCH: f64 = 0.07;

/// The Dormand-Prince step [s] from a proposal `proposed` with `remaining` [s] left to the
/// end time: the remainder when the proposal reaches it within a hair, or within
/// [`STRETCH`] unless this step was already rejected (a rejected remainder must shrink),
/// the proposal otherwise.
#[inline]
fn adaptive_step(proposed: f64, remaining: f64, rejected: bool) -> f64 {
    let stretch = if rejected { 0.0 } else { STRETCH };
    if proposed * (1.0 + stretch) >= remaining * (1.0 - STEP_SLACK) {
        remaining
    } else {
        proposed
    }
}

impl<const N: usize> Integrator<N> {
    /// A new integrator. `dt` [s] is the fixed step (and the first trial step of the adaptive
    /// one); `control` is used by [`IntegratorKind::DormandPrince`] only.
    pub fn new(kind: IntegratorKind, dt: f64, control: AdaptiveControl) -> Self {
        const { assert!(N > 0) };
        Integrator {
            kind,
            dt,
            control,
            h: dt.min(control.dt_max),
            fsal: None,
            stats: IntegratorStats::default(),
        }
    }

    /// Which integrator this is.
    pub fn kind(&self) -> IntegratorKind {
        self.kind
    }

    /// The work done so far.
    pub fn stats(&self) -> IntegratorStats {
        self.stats
    }

    /// Forgets the cached derivative and the step proposal (call when the state jumps).
    pub fn reset(&mut self) {
        self.fsal = None;
        self.h = self.dt.min(self.control.dt_max);
        self.stats = IntegratorStats::default();
    }

    /// Advances `x` from `*t` to `t_end` [s], calling `check(sys, t, x)` after every accepted step
    /// (a guard: its error stops the integration at that step). On return `*t == t_end`.
    pub fn advance<S, G>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        x: &mut [f64; N],
        t_end: f64,
        mut check: G,
    ) -> Result<(), DynamicsError>
    where
        S: OdeSystem<N>,
        G: FnMut(&mut S, f64, &[f64; N]) -> Result<(), DynamicsError>,
    {
        if t_end <= *t {
            return Ok(());
        }
        if self.kind == IntegratorKind::SemiImplicitEuler && !N.is_multiple_of(2) {
            return Err(DynamicsError::invalid(
                "state dimension",
                N as f64,
                "even for SemiImplicitEuler (x = [q, v])",
            ));
        }
        match self.kind {
            IntegratorKind::Rk4 | IntegratorKind::SemiImplicitEuler => {
                let t0 = *t;
                let span = t_end - t0;
                let n = ((span / self.dt) - STEP_SLACK).ceil().max(1.0);
                let h = span / n;
                let n = n as u64;
                for i in 1..=n {
                    let ti = t0 + (i - 1) as f64 * h;
                    if self.kind == IntegratorKind::Rk4 {
                        self.rk4_step(sys, ti, x, h);
                    } else {
                        self.euler_step(sys, ti, x, h);
                    }
                    self.stats.steps += 1;
                    *t = if i == n { t_end } else { t0 + i as f64 * h };
                    check(sys, *t, x)?;
                }
                Ok(())
            }
            IntegratorKind::DormandPrince => self.advance_adaptive(sys, t, x, t_end, &mut check),
        }
    }

    fn rk4_step<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, x: &mut [f64; N], h: f64) {
        let mut k1 = [0.0; N];
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        let mut y = [0.0; N];
        sys.rhs(t, x, &mut k1);
        for i in 0..N {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        sys.rhs(t + 0.5 * h, &y, &mut k2);
        for i in 0..N {
            y[i] = x[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, &y, &mut k3);
        for i in 0..N {
            y[i] = x[i] + h * k3[i];
        }
        sys.rhs(t + h, &y, &mut k4);
        for i in 0..N {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.stats.rhs_evals += 4;
    }

    fn euler_step<S: OdeSystem<N>>(&mut self, sys: &mut S, t: f64, x: &mut [f64; N], h: f64) {
        let half = N / 2;
        let mut k = [0.0; N];
        sys.rhs(t, x, &mut k);
        for i in half..N {
            x[i] += h * k[i];
        }
        for i in 0..half {
            x[i] += h * x[i + half];
        }
        self.stats.rhs_evals += 1;
    }

    fn advance_adaptive<S, G>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        x: &mut [f64; N],
        t_end: f64,
        check: &mut G,
    ) -> Result<(), DynamicsError>
    where
        S: OdeSystem<N>,
        G: FnMut(&mut S, f64, &[f64; N]) -> Result<(), DynamicsError>,
    {
        let c = self.control;
        let mut k1 = [0.0; N];
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        let mut k5 = [0.0; N];
        let mut k6 = [0.0; N];
        let mut k7 = [0.0; N];
        let mut y = [0.0; N];
        let mut x_new = [0.0; N];
        while *t < t_end {
            match &self.fsal {
                Some((ft, fx, fk)) if *ft == *t && fx == x => k1 = *fk,
                _ => {
                    sys.rhs(*t, x, &mut k1);
                    self.stats.rhs_evals += 1;
                }
            }
            let mut rejected_here = false;
            loop {
                let remaining = t_end - *t;
                let h = adaptive_step(self.h, remaining, rejected_here);
                let ti = *t;
                for i in 0..N {
                    y[i] = x[i] + h * A21 * k1[i];
                }
                sys.rhs(ti + C2 * h, &y, &mut k2);
                for i in 0..N {
                    y[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
                }
                sys.rhs(ti + C3 * h, &y, &mut k3);
                for i in 0..N {
                    y[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
                }
                sys.rhs(ti + C4 * h, &y, &mut k4);
                for i in 0..N {
                    y[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
                }
                sys.rhs(ti + C5 * h, &y, &mut k5);
                for i in 0..N {
                    y[i] = x[i]
                        + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
                }
                sys.rhs(ti + h, &y, &mut k6);
                for i in 0..N {
                    x_new[i] =
                        x[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
                }
                sys.rhs(ti + h, &x_new, &mut k7);
                self.stats.rhs_evals += 6;
                let mut sum = 0.0;
                for i in 0..N {
                    let e = h
                        * (E1 * k1[i]
                            + E3 * k3[i]
                            + E4 * k4[i]
                            + E5 * k5[i]
                            + E6 * k6[i]
                            + E7 * k7[i]);
                    let scale = c.atol + c.rtol * x[i].abs().max(x_new[i].abs());
                    sum += (e / scale) * (e / scale);
                }
                let err = (sum / N as f64).sqrt();
                if err.is_finite() && err <= 1.0 {
                    let grow = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    let grow = if rejected_here { grow.min(1.0) } else { grow };
                    // A step clipped at t_end (shorter than the proposal) tells little about
                    // the proposal: its error allows growing it only by what a step that
                    // short allows, which overshot (3,709 of 16,103 attempts rejected on
                    // the 6-step walk when the proposal grew by it; 495 keeping it). So the
                    // proposal is kept, unless the short step's own error asks for a
                    // smaller one.
                    self.h = if h < self.h && grow >= 1.0 {
                        self.h
                    } else {
                        h * grow
                    }
                    .clamp(c.dt_min, c.dt_max);
                    *x = x_new;
                    *t = if h == remaining { t_end } else { ti + h };
                    self.fsal = Some((*t, *x, k7));
                    self.stats.steps += 1;
                    check(sys, *t, x)?;
                    break;
                }
                self.stats.rejected += 1;
                rejected_here = true;
                if h <= c.dt_min {
                    // Report a non-finite or runaway trial state as divergence first.
                    check(sys, ti + h, &x_new)?;
                    return Err(DynamicsError::StepTooSmall {
                        time: ti,
                        step: h,
                        min_step: c.dt_min,
                    });
                }
                let shrink = if err.is_finite() {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 1.0)
                } else {
                    0.2
                };
                self.h = (h * shrink).max(c.dt_min);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator {
        omega: f64,
    }
    impl OdeSystem<2> for Oscillator {
        fn rhs(&mut self, _t: f64, x: &[f64; 2], d: &mut [f64; 2]) {
            d[0] = x[1];
            d[1] = -self.omega * self.omega * x[0];
        }
    }

    struct Decay {
        rate: f64,
    }
    impl OdeSystem<1> for Decay {
        fn rhs(&mut self, _t: f64, x: &[f64; 1], d: &mut [f64; 1]) {
            d[0] = -self.rate * x[0];
        }
    }

    fn control() -> AdaptiveControl {
        AdaptiveControl {
            rtol: 1e-8,
            atol: 1e-10,
            dt_min: 1e-12,
            dt_max: 1.0,
        }
    }

    fn ok(_: &mut Oscillator, _: f64, _: &[f64; 2]) -> Result<(), DynamicsError> {
        Ok(())
    }

    /// Error at t = 10 of x'' = -omega^2 x, x(0) = 1, v(0) = 0.
    fn oscillator_error(kind: IntegratorKind, dt: f64) -> f64 {
        let omega = 2.0;
        let mut integ = Integrator::<2>::new(kind, dt, control());
        let (mut t, mut x) = (0.0, [1.0, 0.0]);
        integ
            .advance(&mut Oscillator { omega }, &mut t, &mut x, 10.0, ok)
            .unwrap();
        assert_eq!(t, 10.0);
        ((x[0] - (omega * 10.0).cos()).powi(2) + (x[1] / omega + (omega * 10.0).sin()).powi(2))
            .sqrt()
    }

    #[test]
    fn rk4_is_fourth_order() {
        let e1 = oscillator_error(IntegratorKind::Rk4, 0.02);
        let e2 = oscillator_error(IntegratorKind::Rk4, 0.01);
        let ratio = e1 / e2;
        // Order 4: halving the step divides the error by 2^4 = 16 (+/- 5 % of higher terms).
        assert!((15.2..16.8).contains(&ratio), "ratio {ratio}, e1 {e1:e}");
    }

    #[test]
    fn rk4_decay_matches_closed_form() {
        let mut integ = Integrator::<1>::new(IntegratorKind::Rk4, 0.01, control());
        let (mut t, mut x) = (0.0, [1.0]);
        integ
            .advance(&mut Decay { rate: 3.0 }, &mut t, &mut x, 1.0, |_, _, _| {
                Ok(())
            })
            .unwrap();
        // RK4 on x' = -r x multiplies by the degree-4 Taylor polynomial of exp(-r h) each
        // step: exact up to rounding (1e-13 relative over 100 steps).
        let z: f64 = -0.03;
        let amp = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!((x[0] - amp.powi(100)).abs() < 1e-13 * x[0]);
        // Against the closed form: 100 local errors of z^5 / 120 = 2.0e-10 each.
        let exact = (-3.0_f64).exp();
        assert!((x[0] - exact).abs() < 2.1e-8 * exact);
        assert!((x[0] - exact).abs() > 1.9e-8 * exact);
        assert_eq!(integ.stats().rhs_evals, 400);
        assert_eq!(integ.stats().steps, 100);
    }

    #[test]
    fn semi_implicit_euler_order_one_bounded_energy() {
        let e1 = oscillator_error(IntegratorKind::SemiImplicitEuler, 0.002);
        let e2 = oscillator_error(IntegratorKind::SemiImplicitEuler, 0.001);
        let ratio = e1 / e2;
        // Order 1: the error halves with the step (within 5 %).
        assert!((1.9..2.1).contains(&ratio), "ratio {ratio}");
        // Energy: symplectic, so the energy error stays bounded by O(omega dt) over a long
        // run (10^5 steps, ~3000 periods) instead of growing.
        let omega = 2.0;
        let dt = 0.01;
        let mut integ = Integrator::<2>::new(IntegratorKind::SemiImplicitEuler, dt, control());
        let (mut t, mut x) = (0.0, [1.0, 0.0]);
        let energy = |x: &[f64; 2]| 0.5 * x[1] * x[1] + 0.5 * omega * omega * x[0] * x[0];
        let e0 = energy(&x);
        let mut worst: f64 = 0.0;
        let mut sys = Oscillator { omega };
        for k in 1..=1000 {
            integ
                .advance(&mut sys, &mut t, &mut x, f64::from(k), ok)
                .unwrap();
            worst = worst.max((energy(&x) - e0).abs() / e0);
        }
        // The modified energy differs from the true one by ~omega dt = 0.02 relative.
        assert!(worst < 1.05 * omega * dt, "worst {worst}");
        assert!(worst > 0.1 * omega * dt, "worst {worst}");
    }

    #[test]
    fn dormand_prince_meets_tolerance() {
        for rtol in [1e-6, 1e-9] {
            let c = AdaptiveControl {
                rtol,
                atol: rtol * 1e-2,
                dt_min: 1e-12,
                dt_max: 1.0,
            };
            let mut integ = Integrator::<1>::new(IntegratorKind::DormandPrince, 0.1, c);
            let (mut t, mut x) = (0.0, [1.0]);
            // Stop at several intermediate outputs to exercise step clipping.
            for k in 1..=10 {
                integ
                    .advance(
                        &mut Decay { rate: 2.0 },
                        &mut t,
                        &mut x,
                        0.3 * f64::from(k),
                        |_, _, _| Ok(()),
                    )
                    .unwrap();
                let exact = (-2.0 * t).exp();
                // Global error of a dissipative problem stays within ~10 x the local tolerance.
                assert!(
                    (x[0] - exact).abs() < 10.0 * rtol * exact.max(1e-2),
                    "rtol {rtol} t {t}"
                );
            }
            let s = integ.stats();
            assert!(s.steps > 5 && s.rhs_evals >= 6 * s.steps);
        }
        // Tighter tolerance on the oscillator needs more steps and gives a smaller error.
        let e = oscillator_error(IntegratorKind::DormandPrince, 0.1);
        assert!(e < 1e-6, "e {e:e}");
    }

    /// Outputs a little farther apart than the error control's natural step: every other
    /// step is clipped short at an output time. Its small error must not grow the proposal
    /// (the next full step would then overshoot and be rejected): few rejections, and the
    /// tolerance is met. At 0.05 s, growing the proposal by the clipped step's error was
    /// rejected 375 times in 980 steps; keeping it, 53 times in 1,201.
    #[test]
    fn a_clipped_step_does_not_inflate_the_next_proposal() {
        let omega = 2.0;
        for interval in [0.03, 0.05, 0.07] {
            let mut integ = Integrator::<2>::new(IntegratorKind::DormandPrince, 0.01, control());
            let (mut t, mut x) = (0.0, [1.0, 0.0]);
            let mut sys = Oscillator { omega };
            let n = (30.0 / interval) as u32;
            for k in 1..=n {
                integ
                    .advance(&mut sys, &mut t, &mut x, interval * f64::from(k), ok)
                    .unwrap();
            }
            let s = integ.stats();
            let err = ((x[0] - (omega * t).cos()).powi(2)
                + (x[1] / omega + (omega * t).sin()).powi(2))
            .sqrt();
            assert!(err < 1e-6, "interval {interval}: error {err:e}");
            assert!(
                (s.rejected as f64) < 0.1 * s.steps as f64,
                "interval {interval}: {s:?}"
            );
        }
    }

    /// The remainder is taken when the proposal reaches it within `STRETCH` (not after a
    /// rejection, which must shrink the step), and within a hair of it always.
    #[test]
    fn the_remainder_is_taken_within_the_stretch() {
        let r = 1e-3;
        assert_eq!(adaptive_step(2e-3, r, false), r);
        assert_eq!(adaptive_step(r, r, true), r);
        assert_eq!(adaptive_step(r * (1.0 - 1e-12), r, true), r);
        let within = r / (1.0 + STRETCH) * (1.0 + 1e-9);
        assert_eq!(adaptive_step(within, r, false), r);
        assert_eq!(adaptive_step(within, r, true), within);
        let short = r / (1.0 + STRETCH) * (1.0 - 1e-6);
        assert_eq!(adaptive_step(short, r, false), short);
    }

    #[test]
    fn adaptive_rejects_and_fails_below_min_step() {
        // A stiff decay with dt_min too large for stability: the error control rejects and
        // finally reports the step as too small.
        let c = AdaptiveControl {
            rtol: 1e-6,
            atol: 1e-9,
            dt_min: 0.1,
            dt_max: 1.0,
        };
        let mut integ = Integrator::<1>::new(IntegratorKind::DormandPrince, 0.5, c);
        let (mut t, mut x) = (0.0, [1.0]);
        let r = integ.advance(&mut Decay { rate: 1e4 }, &mut t, &mut x, 1.0, |_, _, _| {
            Ok(())
        });
        assert!(
            matches!(r, Err(DynamicsError::StepTooSmall { .. })),
            "{r:?}"
        );
        assert!(integ.stats().rejected > 0);
    }

    #[test]
    fn check_stops_integration() {
        let mut integ = Integrator::<2>::new(IntegratorKind::Rk4, 0.1, control());
        let (mut t, mut x) = (0.0, [1.0, 0.0]);
        let r = integ.advance(
            &mut Oscillator { omega: 1.0 },
            &mut t,
            &mut x,
            10.0,
            |_, t, _| {
                if t > 0.45 {
                    Err(DynamicsError::invalid("t", t, "<= 0.45 s"))
                } else {
                    Ok(())
                }
            },
        );
        assert!(r.is_err());
        assert!((t - 0.5).abs() < 1e-12);
    }
}

//! Which reduction ratios let a motor drive a joint: torque-speed envelope, thermal (RMS)
//! limit and available gearboxes, each as an interval in the ratio n.

use serde::{Deserialize, Serialize};

use crate::ActuatorError;
use crate::drive::gear_load;
use crate::format::sig;
use crate::motor::Motor;
use crate::series::{JointSeries, trapezoid_weight, window_indices};

/// The three limits a (motor, ratio) pair must meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Limit {
    /// Every operating point inside `|tau_m| <= tau_peak (1 - |omega_m| / omega_0)`.
    Envelope,
    /// RMS motor torque over the window <= rated torque.
    Thermal,
    /// The ratio within the available gearboxes' limits.
    Gearbox,
    /// Every joint torque within the gearbox's repeated peak torque
    /// ([`Motor::gear_peak_torque`]), whatever the ratio.
    GearTorque,
}

/// What sets one end of a feasible range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Bound {
    /// The envelope at the operating point of this time [s].
    Envelope {
        /// [s] Time of the binding operating point.
        time: f64,
    },
    /// The thermal (RMS) limit.
    Thermal,
    /// The gearbox limits.
    Gearbox,
    /// Nothing: the lower end is 0 (the joint needs no torque) or the upper end is infinite
    /// (no speed, no acceleration and no gearbox limit).
    Unbounded,
}

/// The reduction ratios with which a motor meets a joint's demand over a window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum GearRange {
    /// Every ratio in `[min, max]` meets all three limits.
    Feasible {
        /// [-] Smallest feasible ratio (0 if the joint needs no torque).
        min: f64,
        /// [-] Largest feasible ratio (infinite only without speed, acceleration or gearbox limit).
        max: f64,
        /// What sets `min`.
        min_set_by: Bound,
        /// What sets `max`.
        max_set_by: Bound,
        /// [-] The ratio in `[min, max]` with the smallest RMS motor torque (coolest running).
        best: f64,
        /// [-] RMS motor torque at `best` divided by the rated torque (<= 1).
        best_thermal_use: f64,
        /// [-] Envelope utilisation at `best`: max over points of
        /// `|tau_m| / tau_peak + |omega_m| / omega_0` (<= 1).
        best_envelope_use: f64,
    },
    /// No ratio meets all limits.
    Empty {
        /// The limit that fails (see `docs/method/actuator.md` for the order of the tests).
        limit: Limit,
        /// [s] Time of the worst operating point at `ratio` (Envelope: the largest envelope
        /// utilisation; Thermal: the largest |tau_m|; Gearbox: whichever of the two fails
        /// more at the nearest available ratio; GearTorque: the largest joint torque).
        time: f64,
        /// [-] The ratio at which the motor comes closest (Envelope: minimiser of the
        /// worst utilisation; Thermal: minimiser of the RMS torque among the ratios the
        /// envelope allows; Gearbox: the nearest available ratio; GearTorque: the
        /// envelope's best ratio, though no ratio helps).
        ratio: f64,
        /// [-] By how much (> 1). Envelope: the factor by which peak torque and no-load
        /// speed would both have to grow; Thermal: RMS torque / rated torque; Gearbox: the
        /// factor between the needed and the nearest available ratio; GearTorque: peak
        /// joint torque / the gearbox's repeated peak torque.
        factor: f64,
        /// [N m] Motor-side torque shortfall at `ratio`: Envelope: |tau_m| minus the
        /// envelope at the worst point; Thermal: RMS minus rated torque; Gearbox: the
        /// larger of the two. GearTorque: JOINT-side torque over the gearbox's limit.
        excess: f64,
        /// [-] For Gearbox: the ratios the motor would need, `(min, max)`.
        needed: Option<(f64, f64)>,
    },
}

impl GearRange {
    /// `Some((min, max))` when feasible.
    pub fn range(&self) -> Option<(f64, f64)> {
        match *self {
            GearRange::Feasible { min, max, .. } => Some((min, max)),
            GearRange::Empty { .. } => None,
        }
    }

    /// Why the range is empty, in words: which limit fails, where and by how much (numbers
    /// to four significant figures); `None` when feasible. The one wording of the CLI
    /// (`walkspec gears`, `walkspec fit`) and the explorer.
    pub fn empty_reason(&self) -> Option<String> {
        let GearRange::Empty {
            limit,
            time,
            ratio,
            factor,
            excess,
            needed,
        } = self
        else {
            return None;
        };
        Some(match limit {
            Limit::Envelope => format!(
                "torque-speed envelope exceeded at t = {} s even at the best ratio {}: peak torque and no-load speed would need x{} ({} N m short on the motor shaft)",
                sig(*time),
                sig(*ratio),
                sig(*factor),
                sig(*excess)
            ),
            Limit::Thermal => format!(
                "thermal limit: RMS motor torque {}x the rated torque at the coolest ratio {} ({} N m over), worst at t = {} s",
                sig(*factor),
                sig(*ratio),
                sig(*excess),
                sig(*time)
            ),
            Limit::Gearbox => {
                let need = needed.map_or_else(String::new, |(a, b)| {
                    format!("needs a ratio in [{}, {}], ", sig(a), sig(b))
                });
                format!(
                    "gearbox: {need}the nearest available is {} (x{} away; {} N m short there at t = {} s)",
                    sig(*ratio),
                    sig(*factor),
                    sig(*excess),
                    sig(*time)
                )
            }
            Limit::GearTorque => format!(
                "gearbox torque: the joint needs {} N m at t = {} s, x{} the gearbox's repeated peak torque, whatever the ratio",
                sig(*excess + (*excess / (*factor - 1.0))),
                sig(*time),
                sig(*factor)
            ),
        })
    }
}

/// All three limits evaluated at one ratio (see [`check_ratio`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioCheck {
    /// [-] The ratio checked.
    pub ratio: f64,
    /// Whether every point satisfies `|tau_m| <= tau_peak (1 - |omega_m| / omega_0)`.
    pub envelope_ok: bool,
    /// [-] Worst envelope utilisation `|tau_m| / tau_peak + |omega_m| / omega_0`.
    pub envelope_use: f64,
    /// [s] Time of the worst envelope utilisation.
    pub worst_time: f64,
    /// [N m] `|tau_m| - tau_peak (1 - |omega_m| / omega_0)` at the worst point (> 0 fails).
    pub worst_excess: f64,
    /// [N m] RMS motor torque over the window.
    pub rms_torque: f64,
    /// [-] `rms_torque / rated_torque`.
    pub thermal_use: f64,
    /// Whether `rms_torque <= rated_torque`.
    pub thermal_ok: bool,
    /// [N m] Largest |tau_m|.
    pub peak_motor_torque: f64,
    /// [s] Time of the largest |tau_m|.
    pub peak_motor_torque_time: f64,
    /// [rad/s] Largest motor speed |n * speed|.
    pub peak_motor_speed: f64,
    /// Whether the ratio is within the gearbox limits (true when there are none).
    pub in_gearbox: bool,
}

impl RatioCheck {
    /// True when all three limits hold.
    pub fn feasible(&self) -> bool {
        self.envelope_ok && self.thermal_ok && self.in_gearbox
    }
}

/// The operating points of a window seen through one motor.
struct Demand<'a> {
    t: &'a [f64],
    speed: &'a [f64],
    accel: &'a [f64],
    torque: &'a [f64],
    first: usize,
    last: usize,
    eta: f64,
    inertia: f64,
    peak: f64,
    no_load: f64,
    rated: f64,
    /// Trapezoidal sums over the window: sum w c^2, sum w c a, sum w a^2, sum w.
    c2: f64,
    ca: f64,
    a2: f64,
    duration: f64,
}

/// A closed interval of ratios, with the indices of the points that bind its ends.
#[derive(Debug, Clone, Copy)]
struct Interval {
    lo: f64,
    hi: f64,
    lo_at: Option<usize>,
    hi_at: Option<usize>,
}

/// `{ n > 0 : a n^2 - p n + b <= 0 }` for `p > 0`: always one interval or empty.
/// Lower end `b / q`, upper end `q / a` (or infinite for `a <= 0`), with
/// `q = (p + sqrt(p^2 - 4 a b)) / 2`, the cancellation-free form of the roots.
#[inline]
fn quadratic_interval(a: f64, p: f64, b: f64) -> Option<(f64, f64)> {
    let disc = p * p - 4.0 * a * b;
    if disc < 0.0 {
        // a > 0: the parabola stays above zero; a < 0 (then b < 0): it stays below.
        return if a > 0.0 {
            None
        } else {
            Some((0.0, f64::INFINITY))
        };
    }
    let q = 0.5 * (p + disc.sqrt());
    let lo = (b / q).max(0.0);
    let hi = if a > 0.0 { q / a } else { f64::INFINITY };
    Some((lo, hi))
}

impl<'a> Demand<'a> {
    fn new(
        motor: &Motor,
        series: &JointSeries<'a>,
        window: (f64, f64),
    ) -> Result<Self, ActuatorError> {
        motor.validate()?;
        let t = series.t();
        let (first, last) = window_indices(t, window)?;
        let mut d = Demand {
            t,
            speed: series.speed(),
            accel: series.accel(),
            torque: series.torque(),
            first,
            last,
            eta: motor.gear_efficiency,
            inertia: motor.rotor_inertia,
            peak: motor.peak_torque,
            no_load: motor.no_load_speed,
            rated: motor.rated_torque,
            c2: 0.0,
            ca: 0.0,
            a2: 0.0,
            duration: t[last] - t[first],
        };
        for i in first..=last {
            let w = trapezoid_weight(t, first, last, i);
            let c = d.load(i);
            let a = d.accel[i];
            d.c2 += w * c * c;
            d.ca += w * c * a;
            d.a2 += w * a * a;
        }
        Ok(d)
    }

    /// [N m] `n` times the motor torque that carries the joint torque at point `i`
    /// (`crate::drive`'s load: `tau / eta` driving, `tau eta` back-driven).
    #[inline]
    fn load(&self, i: usize) -> f64 {
        gear_load(self.torque[i], self.speed[i], self.eta)
    }

    /// [N m] Motor torque at point `i` and ratio `n`: `load / n + J_m n accel`.
    #[inline]
    fn motor_torque(&self, i: usize, n: f64) -> f64 {
        self.load(i) / n + self.inertia * n * self.accel[i]
    }

    /// [N m] RMS motor torque at ratio `n` (closed form from the trapezoidal sums; at
    /// `n = inf` the limit, 0 without an inertial term).
    fn rms(&self, n: f64) -> f64 {
        let j2a2 = self.inertia * self.inertia * self.a2;
        let mean_sq = if n.is_infinite() {
            if j2a2 == 0.0 { 0.0 } else { f64::INFINITY }
        } else {
            (self.c2 / (n * n) + 2.0 * self.inertia * self.ca + j2a2 * n * n) / self.duration
        };
        mean_sq.max(0.0).sqrt()
    }

    /// Ratios whose envelope utilisation is <= `s` at every point (`s = 1`: the envelope).
    fn envelope_interval(&self, s: f64) -> Option<Interval> {
        let p = s * self.peak;
        let k = self.peak / self.no_load;
        let mut out = Interval {
            lo: 0.0,
            hi: f64::INFINITY,
            lo_at: None,
            hi_at: None,
        };
        for i in self.first..=self.last {
            let c = self.load(i);
            let ja = self.inertia * self.accel[i];
            let kw = k * self.speed[i].abs();
            let (lo1, hi1) = quadratic_interval(ja + kw, p, c)?;
            let (lo2, hi2) = quadratic_interval(kw - ja, p, -c)?;
            let (lo, hi) = (lo1.max(lo2), hi1.min(hi2));
            if lo > out.lo {
                out.lo = lo;
                out.lo_at = Some(i);
            }
            if hi < out.hi {
                out.hi = hi;
                out.hi_at = Some(i);
            }
            if out.lo > out.hi {
                return None;
            }
        }
        Some(out)
    }

    /// Ratios whose RMS motor torque is <= `rated`: with m = n^2,
    /// `J^2 A2 m^2 + (2 J CA - D rated^2) m + C2 <= 0`.
    fn thermal_interval(&self) -> Option<(f64, f64)> {
        let j = self.inertia;
        let a = j * j * self.a2;
        let b = 2.0 * j * self.ca - self.duration * self.rated * self.rated;
        let c = self.c2;
        if b >= 0.0 {
            return None;
        }
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let q = 0.5 * (-b + disc.sqrt());
        let m_lo = c / q;
        let m_hi = if a > 0.0 { q / a } else { f64::INFINITY };
        Some((m_lo.sqrt(), m_hi.sqrt()))
    }

    /// [-] The ratio minimising the RMS motor torque: `(C2 / (J^2 A2))^(1/4)`
    /// (infinite when there is no inertial term).
    fn rms_optimal_ratio(&self) -> f64 {
        let a = self.inertia * self.inertia * self.a2;
        if a > 0.0 {
            (self.c2 / a).sqrt().sqrt()
        } else {
            f64::INFINITY
        }
    }

    fn check(&self, n: f64, gear: (f64, f64)) -> RatioCheck {
        let k = self.peak / self.no_load;
        let mut out = RatioCheck {
            ratio: n,
            envelope_ok: true,
            envelope_use: f64::NEG_INFINITY,
            worst_time: self.t[self.first],
            worst_excess: f64::NEG_INFINITY,
            rms_torque: self.rms(n),
            thermal_use: 0.0,
            thermal_ok: false,
            peak_motor_torque: f64::NEG_INFINITY,
            peak_motor_torque_time: self.t[self.first],
            peak_motor_speed: 0.0,
            in_gearbox: gear.0 <= n && n <= gear.1,
        };
        out.thermal_use = out.rms_torque / self.rated;
        out.thermal_ok = out.rms_torque <= self.rated;
        for i in self.first..=self.last {
            let tm = self.motor_torque(i, n).abs();
            let wm = n * self.speed[i].abs();
            let capability = self.peak * (1.0 - wm / self.no_load);
            if tm > capability {
                out.envelope_ok = false;
            }
            let usage = tm / self.peak + wm / self.no_load;
            if usage > out.envelope_use {
                out.envelope_use = usage;
                out.worst_time = self.t[i];
                out.worst_excess = tm + k * wm - self.peak;
            }
            if tm > out.peak_motor_torque {
                out.peak_motor_torque = tm;
                out.peak_motor_torque_time = self.t[i];
            }
            out.peak_motor_speed = out.peak_motor_speed.max(wm);
        }
        out
    }

    fn feasible(&self, n: f64, gear: (f64, f64)) -> bool {
        self.check(n, gear).feasible()
    }

    /// Minimises the worst envelope utilisation over all ratios by bisection on the level
    /// `s` (each sublevel set is an interval, so the level sets nest): returns the
    /// minimising ratio.
    fn envelope_optimum(&self) -> f64 {
        // Any ratio gives an upper bound on the optimal level; start from the ratio that
        // balances the largest load torque against the largest speed.
        let (mut c_max, mut w_max) = (0.0f64, 0.0f64);
        for i in self.first..=self.last {
            c_max = c_max.max(self.load(i).abs());
            w_max = w_max.max(self.speed[i].abs());
        }
        let n0 = if c_max > 0.0 && w_max > 0.0 {
            (c_max * self.no_load / (self.peak * w_max)).sqrt()
        } else {
            1.0
        };
        let mut hi = self.check(n0, (0.0, f64::INFINITY)).envelope_use.max(1.0) * 2.0;
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.envelope_interval(mid).is_some() {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo <= 1e-13 * hi {
                break;
            }
        }
        match self.envelope_interval(hi) {
            Some(iv) if iv.hi.is_finite() => 0.5 * (iv.lo + iv.hi),
            Some(iv) => iv.lo.max(f64::MIN_POSITIVE),
            None => n0,
        }
    }
}

/// Checks one reduction ratio `n` [-] (finite, > 0) against all three limits over the
/// samples of `window` [s]; see [`gear_range`] for the model.
pub fn check_ratio(
    motor: &Motor,
    series: &JointSeries<'_>,
    window: (f64, f64),
    n: f64,
) -> Result<RatioCheck, ActuatorError> {
    if !(n.is_finite() && n > 0.0) {
        return Err(ActuatorError::InvalidArgument {
            field: "ratio",
            value: n,
            allowed: "finite and > 0",
        });
    }
    let demand = Demand::new(motor, series, window)?;
    Ok(demand.check(n, gear_limits(motor)))
}

fn gear_limits(motor: &Motor) -> (f64, f64) {
    motor
        .gear_ratios
        .map_or((0.0, f64::INFINITY), |g| (g.min, g.max))
}

/// The range of reduction ratios n with which `motor` meets the joint's demand over the
/// samples of `window` [s].
///
/// Model, per operating point (joint torque tau [N m], speed w [rad/s], accel a [rad/s^2]):
/// motor speed `n w`; motor torque `tau_m = c / n + J_m n a` with `c = tau / eta` when the
/// motor drives the load (`tau w >= 0`) and `c = tau eta` when the load back-drives it
/// (`tau w < 0`); `J_m n a` accelerates the rotor (n^2 J_m a reflected to the joint).
/// Limits: envelope `|tau_m| <= tau_peak (1 - n |w| / omega_0)` at every point (a
/// quadratic inequality in n per sign, solved exactly), thermal
/// `RMS(tau_m) <= tau_rated` (a quadratic in n^2 from trapezoidal sums, solved exactly),
/// and `n` within `motor.gear_ratios`. Each is an interval in n; the result is their
/// intersection, with its ends moved inward by a few ulps if rounding would put them
/// outside a direct check ([`check_ratio`]).
///
/// Errors: an invalid motor or window.
pub fn gear_range(
    motor: &Motor,
    series: &JointSeries<'_>,
    window: (f64, f64),
) -> Result<GearRange, ActuatorError> {
    let d = Demand::new(motor, series, window)?;
    let gear = gear_limits(motor);

    // 0. The gearbox's repeated peak torque: independent of the ratio.
    if let Some(limit) = motor.gear_peak_torque {
        let (first, last) = window_indices(series.t(), window)?;
        let torque = series.torque();
        let i = (first..=last)
            .max_by(|&a, &b| torque[a].abs().total_cmp(&torque[b].abs()))
            .expect("a window has samples");
        let peak = torque[i].abs();
        if peak > limit {
            return Ok(GearRange::Empty {
                limit: Limit::GearTorque,
                time: series.t()[i],
                ratio: d.envelope_optimum(),
                factor: peak / limit,
                excess: peak - limit,
                needed: None,
            });
        }
    }

    // 1. The envelope alone.
    let Some(env) = d.envelope_interval(1.0) else {
        let n = d.envelope_optimum();
        let c = d.check(n, gear);
        return Ok(GearRange::Empty {
            limit: Limit::Envelope,
            time: c.worst_time,
            ratio: n,
            factor: c.envelope_use,
            excess: c.worst_excess,
            needed: None,
        });
    };
    // 2. The thermal limit alone, then 3. within the envelope's ratios.
    let thermal = d.thermal_interval();
    let th = match thermal {
        Some(th) if th.0.max(env.lo) <= th.1.min(env.hi) => th,
        _ => {
            let n_opt = d.rms_optimal_ratio();
            let n = if thermal.is_none() {
                n_opt
            } else {
                n_opt.clamp(env.lo, env.hi)
            };
            let c = d.check(n, gear);
            return Ok(GearRange::Empty {
                limit: Limit::Thermal,
                time: c.peak_motor_torque_time,
                ratio: n,
                factor: c.thermal_use,
                excess: c.rms_torque - d.rated,
                needed: None,
            });
        }
    };
    // 4. The gearbox limits.
    let (need_lo, need_hi) = (env.lo.max(th.0), env.hi.min(th.1));
    if need_hi < gear.0 || need_lo > gear.1 {
        let (n, factor) = if need_hi < gear.0 {
            (gear.0, gear.0 / need_hi)
        } else {
            (gear.1, need_lo / gear.1)
        };
        let c = d.check(n, gear);
        let thermal_excess = c.rms_torque - d.rated;
        let (time, excess) = if c.worst_excess >= thermal_excess {
            (c.worst_time, c.worst_excess)
        } else {
            (c.peak_motor_torque_time, thermal_excess)
        };
        return Ok(GearRange::Empty {
            limit: Limit::Gearbox,
            time,
            ratio: n,
            factor,
            excess,
            needed: Some((need_lo, need_hi)),
        });
    }

    // Feasible: the intersection, and what binds each end (ties: envelope, thermal, gearbox).
    let env_bound =
        |at: Option<usize>| at.map_or(Bound::Unbounded, |i| Bound::Envelope { time: d.t[i] });
    let mut min = env.lo;
    let mut min_set_by = if env.lo > 0.0 {
        env_bound(env.lo_at)
    } else {
        Bound::Unbounded
    };
    if th.0 > min {
        (min, min_set_by) = (th.0, Bound::Thermal);
    }
    if gear.0 > min {
        (min, min_set_by) = (gear.0, Bound::Gearbox);
    }
    let mut max = env.hi;
    let mut max_set_by = env_bound(env.hi_at);
    if th.1 < max {
        (max, max_set_by) = (th.1, Bound::Thermal);
    }
    if gear.1 < max {
        (max, max_set_by) = (gear.1, Bound::Gearbox);
    }
    let (min, max) = nudge_inward(&d, gear, min, max);
    let best = d.rms_optimal_ratio().clamp(min, max);
    let (best_thermal_use, best_envelope_use) = if best.is_finite() && best > 0.0 {
        let c = d.check(best, gear);
        (c.thermal_use, c.envelope_use)
    } else {
        // best = inf only when no point has speed or acceleration: both uses tend to 0.
        (0.0, 0.0)
    };
    Ok(GearRange::Feasible {
        min,
        max,
        min_set_by,
        max_set_by,
        best,
        best_thermal_use,
        best_envelope_use,
    })
}

/// Moves `min` up and `max` down by growing multiples of 1e-15 (relative) until the direct
/// check accepts them; the analytic ends are exact up to rounding, so a few steps suffice.
/// If the ends would cross (a range that is a single point up to rounding), both become
/// the midpoint of the analytic range.
fn nudge_inward(d: &Demand<'_>, gear: (f64, f64), min: f64, max: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (min, max);
    if lo > 0.0 && lo.is_finite() {
        let mut step = lo * 1e-15;
        for _ in 0..60 {
            if d.feasible(lo, gear) {
                break;
            }
            lo += step;
            step *= 2.0;
        }
    }
    if hi.is_finite() && hi > 0.0 {
        let mut step = hi * 1e-15;
        for _ in 0..60 {
            if d.feasible(hi, gear) {
                break;
            }
            hi -= step;
            step *= 2.0;
        }
    }
    if lo > hi {
        let mid = 0.5 * (min + max);
        (mid, mid)
    } else {
        (lo, hi)
    }
}

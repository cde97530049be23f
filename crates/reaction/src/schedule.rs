//! When each contact point carries load, and how its share ramps in and out.

use walkspec_gait::Pattern;
use walkspec_model::Side;

use crate::ReactionError;

/// Contact points in the dynamics' order `[heel_R, toe_R, heel_L, toe_L]`.
pub const POINTS: usize = 4;

/// Index of the contact point of an event: `[heel_R, toe_R, heel_L, toe_L]`.
pub(crate) fn point_index(side: Side, heel: bool) -> usize {
    let foot = match side {
        Side::Right => 0,
        Side::Left => 2,
    };
    foot + if heel { 0 } else { 1 }
}

/// The planned contact intervals of the four points and the ramps of their load weights.
///
/// A point's weight `w(t)` in `[0, 1]` is zero outside its planned contact, rises from zero
/// at touch-down and falls back to zero at lift-off, each over its own ramp time along the
/// quintic smoothstep `u^3 (10 - 15 u + 6 u^2)` (zero rate and curvature at both ends), and
/// is one in between. The load-sharing rule gives each point a share proportional to its
/// weight ([`crate::distribute`]), so a point's load starts and ends smoothly exactly at its
/// planned events.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSchedule {
    /// Per point, its contact intervals `(start, end)` [s] in time order (infinite ends
    /// for the standing at the walk's start and end).
    intervals: [Vec<(f64, f64)>; POINTS],
    /// Per point and interval, the ramp times `(in, out)` [s].
    ramps: [Vec<(f64, f64)>; POINTS],
    /// [s] The shortest ramp time.
    ramp: f64,
}

/// Quintic smoothstep of `u` clamped to `[0, 1]` (its rounding can overshoot 1 by an ulp:
/// clamped too, so a weight is never above 1).
#[inline]
fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    (u * u * u * (10.0 + u * (-15.0 + 6.0 * u))).min(1.0)
}

impl ContactSchedule {
    /// The schedule of `pattern`'s contact events with load ramps of `ramp` [s], in
    /// `(0, 0.5]` and at most half of every contact interval.
    ///
    /// Errors: [`ReactionError::InvalidField`] for a ramp out of range (the message names
    /// the shortest contact interval).
    pub fn new(pattern: &Pattern, ramp: f64) -> Result<ContactSchedule, ReactionError> {
        ContactSchedule::with_ramps(pattern, ramp, |_, _, _| (ramp, ramp))
    }

    /// As [`ContactSchedule::new`], each contact interval `(start, end)` of point `i`
    /// getting the ramps `(in, out) = ramps(i, start, end)` [s] (an infinite end needs no
    /// ramp), each clamped to `[ramp, (end - start) / 2]`.
    pub fn with_ramps(
        pattern: &Pattern,
        ramp: f64,
        mut ramps: impl FnMut(usize, f64, f64) -> (f64, f64),
    ) -> Result<ContactSchedule, ReactionError> {
        if !(ramp.is_finite() && ramp > 0.0 && ramp <= 0.5) {
            return Err(ReactionError::invalid(
                "ramp",
                ramp,
                "finite and in (0, 0.5] s",
            ));
        }
        let mut intervals: [Vec<(f64, f64)>; POINTS] = Default::default();
        let mut start = [f64::NEG_INFINITY; POINTS];
        for e in pattern.contact_events() {
            let i = point_index(e.side, e.kind.is_heel());
            if e.kind.starts_contact() {
                start[i] = e.time;
            } else {
                intervals[i].push((start[i], e.time));
                start[i] = f64::NAN;
            }
        }
        for i in 0..POINTS {
            if !start[i].is_nan() {
                intervals[i].push((start[i], f64::INFINITY));
            }
        }
        let shortest = intervals
            .iter()
            .flatten()
            .map(|(a, b)| b - a)
            .fold(f64::INFINITY, f64::min);
        if 2.0 * ramp > shortest {
            return Err(ReactionError::invalid(
                "ramp",
                ramp,
                format!("at most half the shortest contact interval, {shortest} s"),
            ));
        }
        let ramps: [Vec<(f64, f64)>; POINTS] = std::array::from_fn(|i| {
            intervals[i]
                .iter()
                .map(|&(a, b)| {
                    let (r_in, r_out) = ramps(i, a, b);
                    let half = 0.5 * (b - a);
                    let clamp = |r: f64| {
                        if r.is_finite() {
                            r.clamp(ramp, half.max(ramp))
                        } else {
                            ramp
                        }
                    };
                    (clamp(r_in), clamp(r_out))
                })
                .collect()
        });
        Ok(ContactSchedule {
            intervals,
            ramps,
            ramp,
        })
    }

    /// [s] The shortest ramp time.
    pub fn ramp(&self) -> f64 {
        self.ramp
    }

    /// [s] The ramp times `(in, out)` of point `i`'s contact intervals.
    pub fn ramps(&self, i: usize) -> &[(f64, f64)] {
        &self.ramps[i]
    }

    /// [s] The planned contact intervals of point `i` (`[heel_R, toe_R, heel_L, toe_L]`).
    pub fn intervals(&self, i: usize) -> &[(f64, f64)] {
        &self.intervals[i]
    }

    /// [-] The load weights of the four points at `t` [s].
    pub fn weights(&self, t: f64) -> [f64; POINTS] {
        std::array::from_fn(|i| {
            self.intervals[i]
                .iter()
                .zip(&self.ramps[i])
                .find(|((a, b), _)| t > *a && t < *b)
                .map_or(0.0, |((a, b), (r_in, r_out))| {
                    smoothstep((t - a) / r_in) * smoothstep((b - t) / r_out)
                })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkspec_gait::{WalkParams, plan};
    use walkspec_model::Biped;

    /// The quintic smoothstep: 0 and 1 at its ends with zero slope and curvature there,
    /// symmetric about its middle, monotone.
    #[test]
    fn smoothstep_is_c2_at_both_ends() {
        assert_eq!((smoothstep(0.0), smoothstep(1.0)), (0.0, 1.0));
        assert_eq!((smoothstep(-1.0), smoothstep(2.0)), (0.0, 1.0));
        let e = 1e-4;
        for u in [0.0, 1.0] {
            // One-sided differences from inside: slope ~ 30 u^2 (1 - u)^2 -> 0 as e^2.
            let inside = if u == 0.0 { e } else { 1.0 - e };
            let slope = (smoothstep(inside) - smoothstep(u)).abs() / e;
            assert!(slope < 1e-6, "slope {slope} at {u}");
        }
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            // A few roundings of O(1) terms.
            assert!((smoothstep(u) + smoothstep(1.0 - u) - 1.0).abs() < 1e-14);
            assert!(smoothstep(u + 1e-3) >= smoothstep(u));
        }
    }

    /// The weights of the default walk: 0 outside the planned contact intervals, 1 inside
    /// them one ramp from their ends, in [0, 1] everywhere; a point's weight turns on only
    /// within its own intervals; the ramps stay inside their intervals.
    #[test]
    fn weights_follow_the_planned_contacts() {
        let pattern = plan(&Biped::huang1999(), &WalkParams::huang1999()).unwrap();
        let ramp = 0.04;
        let s = ContactSchedule::new(&pattern, ramp).unwrap();
        let n = 6640;
        for k in 0..=n {
            let t = pattern.duration() * k as f64 / n as f64;
            let w = s.weights(t);
            for (i, &wi) in w.iter().enumerate() {
                assert!((0.0..=1.0).contains(&wi), "t {t} point {i}: {wi}");
                let inside = s.intervals(i).iter().find(|(a, b)| t > *a && t < *b);
                match inside {
                    None => assert_eq!(wi, 0.0, "t {t} point {i}"),
                    Some((a, b)) if t > a + ramp && t < b - ramp => {
                        assert_eq!(wi, 1.0, "t {t} point {i}")
                    }
                    Some(_) => {}
                }
            }
        }
        for i in 0..POINTS {
            for ((a, b), (r_in, r_out)) in s.intervals(i).iter().zip(s.ramps(i)) {
                assert!(r_in + r_out <= b - a + 1e-12, "{a} {b} {r_in} {r_out}");
            }
        }
        // A ramp out of range: an error naming the field.
        let err = ContactSchedule::new(&pattern, 0.6).unwrap_err().to_string();
        assert!(err.contains("ramp"), "{err}");
    }
}

//! The highest hip a walk allows (for the paper's Fig. 9).

use std::cell::RefCell;

use walkspec_model::Biped;

use crate::pattern::plan_reusing;
use crate::plan::WalkPlan;
use crate::search::{Found, best_steady};
use crate::{GaitError, Pattern, WalkParams};

/// [m] Bisection stops when the bracket is narrower than this: a millimetre, well below the
/// hip-height steps of the paper's sweeps (centimetres).
const HEIGHT_TOL: f64 = 1e-3;

/// [m] The margin [`highest_hip`] requires of the walk (under the walk's rule, every
/// sample): a walk planned to the very edge of its support cannot be walked.
pub const HIGHEST_HIP_MARGIN: f64 = 0.01;

/// The walk with hip heights raised by `delta` [m] planned: its whole-walk margin minus
/// [`HIGHEST_HIP_MARGIN`] [m] (>= 0: feasible), or why it is infeasible whatever the margin
/// (it does not plan, or a knee is bent less than `min_knee_bend` [rad] at a sample).
fn excess(
    biped: &Biped,
    params: &WalkParams,
    delta: f64,
    min_knee_bend: f64,
    steadies: &Steadies,
) -> Result<(f64, Pattern), String> {
    let mut p = params.clone();
    p.hip_height_min += delta;
    p.hip_height_max += delta;
    let (pattern, steady) =
        plan_reusing(biped, &p, steadies.get(delta)).map_err(|e| e.to_string())?;
    steadies.put(delta, steady);
    let m = pattern.search().margin.overall;
    if m.is_nan() {
        return Err("the margin is NaN".into());
    }
    let (t0, t1) = (0.0, pattern.duration());
    let n = ((t1 - t0) * p.sample_rate).floor() as usize;
    for i in 0..=n {
        let t = i as f64 / p.sample_rate;
        let s = pattern.eval(t);
        let knee = s.q[4].min(s.q[7]);
        if knee < min_knee_bend {
            return Err(format!(
                "at t = {t:.4} s a knee is bent {knee:.5} rad, less than min_knee_bend = {min_knee_bend} rad"
            ));
        }
    }
    Ok((m - HIGHEST_HIP_MARGIN, pattern))
}

/// Why `excess` makes a height infeasible, in words.
fn infeasible(e: &Result<f64, String>) -> Option<String> {
    match e {
        Ok(x) if *x >= 0.0 => None,
        Ok(x) => Some(format!(
            "the best margin is {:.5} m, less than {HIGHEST_HIP_MARGIN} m",
            x + HIGHEST_HIP_MARGIN
        )),
        Err(why) => Some(why.clone()),
    }
}

/// The steady steps alone with hip heights raised by `delta` [m]: their best margin (knees
/// bent at least `min_knee_bend` there) minus [`HIGHEST_HIP_MARGIN`] [m], `None` if they do
/// not plan. An upper bound of [`excess`] (the whole walk contains the steady steps, and its
/// steady optimum is a candidate here) at about a tenth of its cost (no start or stop).
fn steady_excess(
    biped: &Biped,
    params: &WalkParams,
    delta: f64,
    min_knee_bend: f64,
    steadies: &Steadies,
) -> Option<f64> {
    if let Some(found) = steadies.get(delta) {
        return Some(found.margin - HIGHEST_HIP_MARGIN);
    }
    let mut p = params.clone();
    p.hip_height_min += delta;
    p.hip_height_max += delta;
    p.search.min_knee_bend = p.search.min_knee_bend.max(min_knee_bend);
    p.validate(biped).ok()?;
    let plan = WalkPlan::new(biped, &p).ok()?;
    let found = best_steady(&plan, &p).ok()?;
    steadies.put(delta, found);
    Some(found.margin - HIGHEST_HIP_MARGIN)
}

/// The steady searches made so far, by height offset [m] (bit for bit), for a plan at the
/// same height to take instead of searching again: what [`steady_excess`] and [`excess`]
/// search is the same walk under the same settings when `min_knee_bend` does not tighten the
/// walk's own `search.min_knee_bend` (otherwise nothing is kept).
struct Steadies {
    shared: bool,
    found: RefCell<Vec<(u64, Found<2>)>>,
}

impl Steadies {
    fn new(params: &WalkParams, min_knee_bend: f64) -> Self {
        let own = params.search.min_knee_bend;
        Steadies {
            shared: own.max(min_knee_bend).to_bits() == own.to_bits(),
            found: RefCell::new(Vec::new()),
        }
    }

    fn get(&self, delta: f64) -> Option<Found<2>> {
        let key = delta.to_bits();
        self.found
            .borrow()
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, f)| *f)
    }

    fn put(&self, delta: f64, found: Found<2>) {
        if self.shared && self.get(delta).is_none() {
            self.found.borrow_mut().push((delta.to_bits(), found));
        }
    }
}

/// The largest `delta` in `[lo, hi)` passing `f` (`f(delta) >= 0`, `None` failing outright),
/// to [`HEIGHT_TOL`], given `f(lo) = f_lo >= 0` and `f(hi) = f_hi` failing. Regula falsi
/// with the Illinois modification (Dowell & Jarratt 1971) on the bracket, kept at least
/// `HEIGHT_TOL / 2` inside it so that it closes; a bisection step where `f` has no value.
/// A smooth margin needs three or four evaluations instead of bisection's seven.
fn last_feasible(
    mut lo: f64,
    mut f_lo: f64,
    mut hi: f64,
    mut f_hi: Option<f64>,
    f: impl Fn(f64) -> Option<f64>,
) -> f64 {
    // Which end moved last: an end kept twice has its value halved (Illinois).
    let mut kept = 0i8;
    while hi - lo > HEIGHT_TOL {
        let pad = 0.5 * HEIGHT_TOL;
        let x = match f_hi {
            Some(fh) if fh < 0.0 && f_lo > fh => lo + (hi - lo) * f_lo / (f_lo - fh),
            _ => 0.5 * (lo + hi),
        }
        .clamp(lo + pad, hi - pad);
        match f(x) {
            Some(v) if v >= 0.0 => {
                lo = x;
                f_lo = v;
                if kept == 1 {
                    f_hi = f_hi.map(|h| 0.5 * h);
                }
                kept = 1;
            }
            v => {
                hi = x;
                f_hi = v;
                if kept == -1 {
                    f_lo *= 0.5;
                }
                kept = -1;
            }
        }
    }
    lo
}

/// The same walk with the highest hip the legs reach: `H_hmin` and `H_hmax` raised together
/// (their difference kept) while every knee stays bent at least `min_knee_bend` [rad] at
/// every sample and the planned margin (under the walk's rule, start and stop included)
/// stays at least [`HIGHEST_HIP_MARGIN`]. The steady steps alone bound the height from above
/// (cheap: no start or stop search); a bracketed root search on whole walks follows where
/// the start or the stop limits it lower.
///
/// If `params` itself fails these conditions, the hip is first lowered in 1 cm steps until
/// they hold (down to `H_hmin` = `l_an` + 0.1 m). Feasibility is assumed monotone in the
/// height (a higher hip stretches the legs more). Measured on Fig. 9's walks (15 slope pairs,
/// both timings): every height from the walk's own up to the result, in 1 mm steps, is
/// feasible, so the result is the highest height below which all are. Result to within
/// 1e-3 m.
///
/// Errors: `min_knee_bend` not finite or outside `[0, 1]` rad; no height works.
pub fn highest_hip(
    biped: &Biped,
    params: &WalkParams,
    min_knee_bend: f64,
) -> Result<WalkParams, GaitError> {
    highest_hip_pattern(biped, params, min_knee_bend).map(|p| p.params().clone())
}

/// [`highest_hip`] and the walk planned at that height (the plan the search made there,
/// not made again).
///
/// Errors: as [`highest_hip`].
pub fn highest_hip_pattern(
    biped: &Biped,
    params: &WalkParams,
    min_knee_bend: f64,
) -> Result<Pattern, GaitError> {
    if !(min_knee_bend.is_finite() && (0.0..=1.0).contains(&min_knee_bend)) {
        return Err(GaitError::invalid(
            "min_knee_bend",
            min_knee_bend,
            "finite and in [0, 1] rad",
        ));
    }
    params.validate_fields(biped)?;
    let floor = biped.foot.ankle_height + 0.1;
    // The highest feasible walk planned so far.
    let best: RefCell<Option<(f64, Pattern)>> = RefCell::new(None);
    let steadies = Steadies::new(params, min_knee_bend);
    let full = |d: f64| -> Result<f64, String> {
        let (x, pattern) = excess(biped, params, d, min_knee_bend, &steadies)?;
        if x >= 0.0 {
            let mut b = best.borrow_mut();
            if b.as_ref().is_none_or(|(bd, _)| d > *bd) {
                *b = Some((d, pattern));
            }
        }
        Ok(x)
    };
    let mut lo = 0.0;
    let mut at_lo = full(lo);
    while let Some(w) = infeasible(&at_lo) {
        lo -= 0.01;
        if params.hip_height_min + lo < floor {
            return Err(GaitError::NoHipHeight {
                reason: format!(
                    "no hip height down to H_hmin = {floor:.3} m works; at H_hmin = {:.4} m: {w}",
                    params.hip_height_min + lo + 0.01
                ),
            });
        }
        at_lo = full(lo);
    }
    let f_lo = at_lo.unwrap_or(0.0);
    let hi = biped.standing_hip_height() - params.hip_height_max;
    let steady = |d: f64| steady_excess(biped, params, d, min_knee_bend, &steadies);
    let top = match steady(hi) {
        Some(v) if v >= 0.0 => hi,
        v => last_feasible(lo, steady(lo).unwrap_or(f_lo).max(0.0), hi, v, steady),
    };
    if top > lo {
        lo = match full(top) {
            Ok(v) if v >= 0.0 => top,
            v => last_feasible(lo, f_lo, top, v.ok(), |d| full(d).ok()),
        };
    }
    match best.into_inner() {
        Some((d, pattern)) if d == lo => Ok(pattern),
        _ => {
            let mut p = params.clone();
            p.hip_height_min += lo;
            p.hip_height_max += lo;
            plan_reusing(biped, &p, steadies.get(lo)).map(|(pattern, _)| pattern)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn found(margin: f64) -> Found<2> {
        Found {
            best: [0.1, 0.2],
            margin,
            tried: 3,
            grid: 2,
            infeasible: 1,
        }
    }

    /// The steady searches are kept by height, bit for bit, and only where the search's knee
    /// bound is the walk's own (a tighter one is another search).
    #[test]
    fn steady_searches_are_kept_only_for_the_walks_own_knee_bound() {
        let p = WalkParams::huang1999();
        let own = p.search.min_knee_bend;
        let kept = Steadies::new(&p, own);
        kept.put(0.01, found(0.03));
        assert_eq!(kept.get(0.01), Some(found(0.03)));
        assert_eq!(kept.get(0.010000000000000002), None);
        // The first search at a height stays.
        kept.put(0.01, found(0.04));
        assert_eq!(kept.get(0.01), Some(found(0.03)));
        let looser = Steadies::new(&p, 0.5 * own);
        looser.put(0.0, found(0.02));
        assert_eq!(looser.get(0.0), Some(found(0.02)));
        let tighter = Steadies::new(&p, own + 0.05);
        tighter.put(0.0, found(0.02));
        assert_eq!(tighter.get(0.0), None);
    }
}

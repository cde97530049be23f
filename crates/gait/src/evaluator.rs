//! One hip candidate's margin over a window of the walk's samples: the frames computed once
//! per sample (feet, hip height, hip-x basis, support interval), the evaluation order (the
//! samples that limited the best candidate first) and the early exit below a threshold.
//! The searches ([`crate::search`], the transitions) only choose candidates.

use std::ops::Range;

use walkspec_zmp::{MarginReport, SupportRule, signed_margin};

use crate::plan::{Frame, HipCoefficients, HipParams, WalkPlan, leg_failure, sample_times, zmp_of};
use crate::search::SearchReport;
use crate::{GaitError, WalkParams};

/// Outcome of one candidate.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Outcome {
    /// Its margin [m] (every sample evaluated).
    Margin(f64),
    /// Abandoned: some sample's margin is strictly below the threshold.
    Below,
    /// Infeasible at time [s], with the reason.
    Infeasible(f64, String),
}

/// Precomputed samples and the evaluation order.
pub(crate) struct Evaluator<'a> {
    pub(crate) plan: &'a WalkPlan,
    pub(crate) frames: Vec<Frame>,
    /// Support intervals under the search's rule, one per frame.
    pub(crate) support: Vec<(f64, f64)>,
    /// The frames of the current objective.
    pub(crate) window: Range<usize>,
    /// [m] Margins above this count as this (the transitions need not beat the steady
    /// steps); `+inf` for the steady search.
    cap: f64,
    /// [rad] Smallest knee bend allowed.
    pub(crate) knee: KneeBound,
    /// [N] Least vertical load at which a quick ZMP is trusted ([`LOAD_FLOOR`] of the weight).
    load_floor: f64,
    /// Frames to try first: the best candidate's smallest margins...
    first_margin: Vec<usize>,
    /// ... and its most stretched knees.
    first_stretch: Vec<usize>,
}

/// The `CRITICAL` smallest margins of a candidate, kept without allocation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Critical {
    idx: [usize; CRITICAL],
    m: [f64; CRITICAL],
    len: usize,
}

impl Critical {
    fn new() -> Self {
        Critical {
            idx: [0; CRITICAL],
            m: [f64::INFINITY; CRITICAL],
            len: 0,
        }
    }

    /// Keeps `(i, m)` if it is among the smallest margins seen.
    #[inline]
    fn insert(&mut self, i: usize, m: f64) {
        if self.len < CRITICAL {
            self.idx[self.len] = i;
            self.m[self.len] = m;
            self.len += 1;
            return;
        }
        // Replace the largest kept margin if m is smaller.
        let (mut w, mut wm) = (0, self.m[0]);
        for k in 1..CRITICAL {
            if self.m[k] > wm {
                w = k;
                wm = self.m[k];
            }
        }
        if m < wm {
            self.idx[w] = i;
            self.m[w] = m;
        }
    }

    fn indices(&self) -> Vec<usize> {
        let mut v: Vec<(f64, usize)> = (0..self.len).map(|k| (self.m[k], self.idx[k])).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        v.into_iter().map(|x| x.1).collect()
    }
}

/// How many critical samples are tried first.
const CRITICAL: usize = 24;

/// [m per m of |ZMP x|, at least 1 m] Bound on the difference between the quick ZMP
/// ([`Frame::chain_zmp`]) and the exact one ([`frame_state`]): their link sines and cosines
/// differ by a few ulp, and the ZMP sums seven terms of ~600 N m over a load of ~600 N, so the
/// two differ by ~1e-15 of |x| (tested to 1e-12 in `quick_state_is_frame_state_to_rounding`);
/// 1e-11 leaves a factor of ten over the test.
const QUICK_EPS: f64 = 1e-11;

/// [-] A quick ZMP is trusted only where the vertical load is at least this fraction of the
/// robot's weight: near a vanishing load the sign of the load (feasibility) and the ZMP's
/// magnitude are left to the exact evaluation.
const LOAD_FLOOR: f64 = 1e-3;

/// Most samples kept as candidates for the smallest exact margin; more (exact ties) and the
/// whole window is evaluated exactly.
const NEAR: usize = 8;

/// The samples whose exact margin may be the smallest: indices and lower bounds [m].
struct Near {
    idx: [usize; NEAR],
    lower: [f64; NEAR],
    len: usize,
    overflow: bool,
}

impl Near {
    fn new() -> Self {
        Near {
            idx: [0; NEAR],
            lower: [0.0; NEAR],
            len: 0,
            overflow: false,
        }
    }

    /// Drops the samples whose lower bound exceeds `upper` [m].
    #[inline]
    fn retain_below(&mut self, upper: f64) {
        let mut k = 0;
        for j in 0..self.len {
            if self.lower[j] <= upper {
                self.idx[k] = self.idx[j];
                self.lower[k] = self.lower[j];
                k += 1;
            }
        }
        self.len = k;
    }

    #[inline]
    fn push(&mut self, i: usize, lower: f64) {
        if self.idx[..self.len].contains(&i) {
            return;
        }
        if self.len == NEAR {
            self.overflow = true;
            return;
        }
        self.idx[self.len] = i;
        self.lower[self.len] = lower;
        self.len += 1;
    }
}

impl<'a> Evaluator<'a> {
    pub(crate) fn new(plan: &'a WalkPlan, params: &WalkParams) -> Self {
        Self::over(plan, params, f64::NEG_INFINITY, f64::INFINITY)
    }

    /// As [`Evaluator::new`] with only the frames at times `lo <= t < hi` [s]: what a search
    /// confined to that window by [`Evaluator::set_window`] reads, the same frames in the
    /// same order (so the same results, bit for bit), without building the rest of the walk.
    pub(crate) fn over(plan: &'a WalkPlan, params: &WalkParams, lo: f64, hi: f64) -> Self {
        let rule = params.search.rule;
        let tl = &plan.timeline;
        // Outside [t_a, t_b] the pattern holds the end poses: one frame for each suffices.
        let times = || {
            sample_times(tl, params.sample_rate)
                .map(|t| t.clamp(tl.t_a, tl.t_b))
                .filter(|&tt| lo <= tt && tt < hi)
        };
        // Sized once (at most one frame per time): a frame is about 600 bytes, and growing
        // the vector copied them.
        let mut frames: Vec<Frame> = Vec::with_capacity(times().count());
        for tt in times() {
            if frames.last().is_some_and(|f| f.t == tt) {
                continue;
            }
            frames.push(plan.frame(tt));
        }
        let support = frames
            .iter()
            .map(|f| f.support(rule).expect("a foot always touches"))
            .collect();
        let all = 0..frames.len();
        Evaluator {
            plan,
            frames,
            support,
            window: all,
            cap: f64::INFINITY,
            knee: KneeBound::new(params.search.min_knee_bend),
            load_floor: LOAD_FLOOR
                * plan.biped.link_masses().iter().sum::<f64>()
                * plan.biped.gravity,
            first_margin: Vec::new(),
            first_stretch: Vec::new(),
        }
    }

    /// Whether the support interval of frame `i` differs from that of a neighbouring frame
    /// (the last sample before or the first after a heel strike, a pivot or a lift-off).
    pub(crate) fn support_changes_at(&self, i: usize) -> bool {
        let s = &self.support;
        (i > 0 && s[i] != s[i - 1]) || (i + 1 < s.len() && s[i] != s[i + 1])
    }

    /// Restricts the objective to the frames with `lo <= t < hi` [s] and forgets the
    /// critical samples.
    pub(crate) fn set_window(&mut self, lo: f64, hi: f64) {
        let a = self.frames.partition_point(|f| f.t < lo);
        let b = self.frames.partition_point(|f| f.t < hi);
        self.window = a..b;
        self.first_margin.clear();
        self.first_stretch.clear();
    }

    /// Margin of the hip-x coefficients `c` over the window, abandoned below `threshold`
    /// [m], with its critical samples when evaluated in full.
    ///
    /// The same outcome, bit for bit, as evaluating every sample exactly ([`frame_state`]) in
    /// the same order, at a fraction of the cost: each sample is first evaluated without
    /// trigonometry ([`Frame::chains`], [`Frame::chain_zmp`]), which decides feasibility
    /// exactly as [`frame_state`] (the same chain arithmetic, the same knee angle) and gives
    /// the margin to within [`QUICK_EPS`]. A sample is evaluated exactly only where that bound
    /// leaves the outcome open: its margin within the bound of `threshold`, a ZMP failure or
    /// a nearly vanishing vertical load, and, for a candidate evaluated in full, the samples
    /// that may hold the smallest exact margin (usually one). The critical samples are ranked
    /// by the quick margins: they only order later evaluations.
    pub(crate) fn eval(&self, c: &HipCoefficients, threshold: f64) -> (Outcome, Critical) {
        let b = &self.plan.biped;
        let exact = |i: usize| -> Result<f64, (f64, String)> {
            let f = &self.frames[i];
            let (_, x) = frame_state(b, f, c, self.knee.min).map_err(|r| (f.t, r))?;
            Ok(signed_margin(x, self.support[i]).min(self.cap))
        };
        let mut crit = Critical::new();
        // The samples that may hold the smallest exact margin: (index, lower bound [m]) with
        // every lower bound at most `upper`, the least upper bound of the exact minimum.
        let mut near = Near::new();
        let mut upper = f64::INFINITY;
        let head = self
            .first_margin
            .iter()
            .chain(self.first_stretch.iter())
            .copied();
        for i in head.chain(self.window.clone()) {
            let f = &self.frames[i];
            let (hip, legs) = match f.chains(b, c) {
                Ok(k) => k,
                Err((side, e)) => return (Outcome::Infeasible(f.t, leg_failure(side, &e)), crit),
            };
            if let Err(r) = self.knee.check(&legs) {
                return (Outcome::Infeasible(f.t, r), crit);
            }
            // On terrain (a support line) the quick sums, which take the ZMP on level ground,
            // do not apply: every sample is exact.
            let quick = match f.chain_zmp(b, &hip, &legs) {
                Ok((x, load)) if load >= self.load_floor && f.line.is_none() => {
                    let m = signed_margin(x, self.support[i]).min(self.cap);
                    Some((m, QUICK_EPS * x.abs().max(1.0)))
                }
                _ => None,
            };
            let (m, eps) = match quick {
                Some((m, eps)) if m - eps >= threshold => (m, eps),
                Some((m, eps)) if m + eps < threshold => return (Outcome::Below, crit),
                // Undecided by the bound, or a ZMP the quick sums cannot vouch for: exactly.
                _ => match exact(i) {
                    Ok(m) if m < threshold => return (Outcome::Below, crit),
                    Ok(m) => (m, 0.0),
                    Err((t, r)) => return (Outcome::Infeasible(t, r), crit),
                },
            };
            crit.insert(i, m);
            if m + eps < upper {
                upper = m + eps;
                near.retain_below(upper);
            }
            if m - eps <= upper {
                near.push(i, m - eps);
            }
        }
        // Every sample is feasible and at or above the threshold: the smallest exact margin
        // is among the near ones (all of them when too many tied).
        let min = if near.overflow {
            let mut min = f64::INFINITY;
            for i in self.window.clone() {
                min = min.min(exact(i).expect("decided feasible above"));
            }
            min
        } else {
            near.idx[..near.len]
                .iter()
                .map(|&i| exact(i).expect("decided feasible above"))
                .fold(f64::INFINITY, f64::min)
        };
        (Outcome::Margin(min), crit)
    }

    /// What the transitions' SLP reads of candidate `c` at frame `i`: the ZMP x [m], the hip
    /// motion and the joint accelerations `[hip, knee, ankle]` of the right and the left leg
    /// [rad/s^2], or why the candidate is infeasible there (the reasons of [`frame_state`]).
    /// Without trigonometry where it can ([`Frame::chains`], [`Frame::chain_zmp`]): the same
    /// feasibility decisions and accelerations, bit for bit, and the ZMP to rounding (a few
    /// ulp of |x|); the exact [`frame_state`] where the quick sums do not apply (a support
    /// line, a vertical load below the floor).
    pub(crate) fn slp_state(
        &self,
        i: usize,
        c: &HipCoefficients,
    ) -> Result<(f64, walkspec_model::Motion2, [[f64; 3]; 2]), String> {
        let b = &self.plan.biped;
        let f = &self.frames[i];
        let (hip, legs) = f.chains(b, c).map_err(|(side, e)| leg_failure(side, &e))?;
        self.knee.check(&legs)?;
        let trunk = hip.acc.pitch;
        let acc = [
            legs[0].joint_accel(trunk, f.right.acc.pitch),
            legs[1].joint_accel(trunk, f.left.acc.pitch),
        ];
        match f.chain_zmp(b, &hip, &legs) {
            Ok((x, load)) if load >= self.load_floor && f.line.is_none() => Ok((x, hip, acc)),
            _ => {
                let (_, x) = frame_state(b, f, c, self.knee.min)?;
                Ok((x, hip, acc))
            }
        }
    }

    /// Tries the samples that limited `critical`'s candidate first from now on.
    pub(crate) fn try_first(&mut self, critical: &Critical) {
        self.first_margin = critical.indices();
    }

    /// Sets the samples tried first: the `CRITICAL` smallest margins of `c` in the window and
    /// the `CRITICAL` most stretched legs (a feasible candidate only).
    pub(crate) fn focus(&mut self, c: &HipCoefficients) {
        let b = &self.plan.biped;
        let mut margins = Vec::with_capacity(self.window.len());
        let mut stretch = Vec::with_capacity(self.window.len());
        for i in self.window.clone() {
            let f = &self.frames[i];
            let Ok(k) = f.kin(b, c) else { return };
            let Ok(x) = zmp_of(b, f.line, &k) else { return };
            margins.push((signed_margin(x, self.support[i]), i));
            // Smallest knee bend first.
            stretch.push((k.q[4].min(k.q[7]), i));
        }
        margins.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        stretch.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        self.first_margin = margins.iter().take(CRITICAL).map(|m| m.1).collect();
        self.first_stretch = stretch.iter().take(CRITICAL).map(|m| m.1).collect();
    }

    /// Full margin reports of `hip` over every sample time of the walk: the search's rule
    /// (whole, steady, start, stop) and both rules (whole and steady). Errors when
    /// infeasible.
    pub(crate) fn report(
        &self,
        hip: HipParams,
        params: &WalkParams,
    ) -> Result<SearchReport, GaitError> {
        self.report_with(hip, params, false)
    }

    /// [`Evaluator::report`]; with `steady_only`, only the steady window's samples are
    /// evaluated (the screening plan's: its start and stop are not searched, so their margins
    /// would describe nothing): the whole-walk, start and stop reports are then empty.
    pub(crate) fn report_with(
        &self,
        hip: HipParams,
        params: &WalkParams,
        steady_only: bool,
    ) -> Result<SearchReport, GaitError> {
        let b = &self.plan.biped;
        let c = hip.coefficients();
        let tl = &self.plan.timeline;
        let (ws, we) = tl.steady_window();
        let (t_start, t_stop) = transition_windows(tl);
        let mut whole = MarginReport::new();
        let mut steady = MarginReport::new();
        let mut start = MarginReport::new();
        let mut stop = MarginReport::new();
        let mut sh = MarginReport::new();
        let mut sh_steady = MarginReport::new();
        let mut pa = MarginReport::new();
        let mut pa_steady = MarginReport::new();
        // Every sample time of the pattern (the stand samples repeat the end frames).
        let mut j = 0;
        for t in sample_times(tl, params.sample_rate) {
            let tt = t.clamp(tl.t_a, tl.t_b);
            while self.frames[j].t < tt {
                j += 1;
            }
            let f = &self.frames[j];
            let infeasible = |reason: String| GaitError::Infeasible {
                x_sd: hip.x_sd,
                x_ed: hip.x_ed,
                time: t,
                reason,
            };
            let in_steady = t >= ws && t < we;
            if steady_only && !in_steady {
                continue;
            }
            let (_, x) = frame_state(b, f, &c, params.search.min_knee_bend).map_err(infeasible)?;
            let m = signed_margin(x, self.support[j]);
            let msh = signed_margin(x, f.support(SupportRule::SoleHull));
            let mpa = signed_margin(x, f.support(SupportRule::PivotAware));
            whole.add(t, m, f.contacts);
            sh.add(t, msh, f.contacts);
            pa.add(t, mpa, f.contacts);
            if in_steady {
                steady.add(t, m, f.contacts);
                sh_steady.add(t, msh, f.contacts);
                pa_steady.add(t, mpa, f.contacts);
            }
            if tt < t_start {
                start.add(t, m, f.contacts);
            }
            if tt >= t_stop {
                stop.add(t, m, f.contacts);
            }
        }
        Ok(SearchReport {
            x_sd: hip.x_sd,
            x_ed: hip.x_ed,
            hip,
            rule: params.search.rule,
            margin: whole,
            steady,
            start,
            stop,
            sole_hull: sh,
            sole_hull_steady: sh_steady,
            pivot_aware: pa,
            pivot_aware_steady: pa_steady,
            candidates: 0,
            grid_candidates: 0,
            infeasible: 0,
        })
    }
}

/// [s] `(end of the start window, start of the stop window)`: the start's knots change the
/// hip only before the first single support (`t0 + T_d`); the stop's only after the last
/// heel strike (`t0 + N T_c`).
pub(crate) fn transition_windows(tl: &crate::timeline::Timeline) -> (f64, f64) {
    (tl.t0 + tl.td, tl.t0 + tl.steps as f64 * tl.tc)
}

/// The kinematics and the ZMP x [m] of frame `f` with the hip of coefficients `c`, or why
/// a candidate is infeasible there: a leg out of reach (or stretched), a knee bent less than
/// `min_knee_bend` [rad], no ZMP (no vertical load).
pub(crate) fn frame_state(
    b: &walkspec_model::Biped,
    f: &Frame,
    c: &HipCoefficients,
    min_knee_bend: f64,
) -> Result<(crate::plan::Kin, f64), String> {
    let k = f.kin(b, c).map_err(|(side, e)| leg_failure(side, &e))?;
    knee_check(&k, min_knee_bend)?;
    let x = zmp_of(b, f.line, &k).map_err(zmp_reason)?;
    Ok((k, x))
}

/// Whether both knees of `k` are bent at least `min` [rad]; else why not, in words.
fn knee_check(k: &crate::plan::Kin, min: f64) -> Result<(), String> {
    for (side, knee) in [("right", k.q[4]), ("left", k.q[7])] {
        if knee < min {
            return Err(knee_reason(side, knee, min));
        }
    }
    Ok(())
}

fn knee_reason(side: &str, knee: f64, min: f64) -> String {
    format!("the {side} knee is bent {knee:.4} rad, less than search.min_knee_bend = {min} rad")
}

/// The smallest knee bend of the search, with its cosine for a check without `atan2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KneeBound {
    /// [rad] `search.min_knee_bend`.
    pub(crate) min: f64,
    /// [1] `cos(min) - KNEE_COS_BAND`: a knee whose cosine is below this is bent more than
    /// `min` whatever the rounding of `atan2` and `cos`.
    cos_sure: f64,
}

/// [1] Band of the knee's cosine within which [`KneeBound`] decides by the knee's `atan2`
/// exactly as [`frame_state`] does (both are within a few ulp of the true values, 1e-16).
const KNEE_COS_BAND: f64 = 1e-9;

impl KneeBound {
    pub(crate) fn new(min: f64) -> Self {
        KneeBound {
            min,
            cos_sure: min.cos() - KNEE_COS_BAND,
        }
    }

    /// The decision of [`knee_check`] for the chains' knees: both bent at least `min`.
    #[inline]
    fn check(&self, legs: &[walkspec_model::LegChain; 2]) -> Result<(), String> {
        for (side, ch) in [("right", &legs[0]), ("left", &legs[1])] {
            if ch.knee.1 >= self.cos_sure {
                let knee = ch.knee_angle();
                if knee < self.min {
                    return Err(knee_reason(side, knee, self.min));
                }
            }
        }
        Ok(())
    }
}

/// [`frame_state`] for the searches' inner loops ([`Frame::chains`], [`Frame::chain_zmp`]: no
/// trigonometry): the ZMP x [m] to rounding and the same decisions and reasons, with the
/// candidate's hip and leg chains. ([`Evaluator::eval`] inlines it with its fallbacks.)
#[cfg(test)]
pub(crate) fn quick_state(
    b: &walkspec_model::Biped,
    f: &Frame,
    c: &HipCoefficients,
    knee: &KneeBound,
) -> Result<(walkspec_model::Motion2, [walkspec_model::LegChain; 2], f64), String> {
    let (hip, legs) = f.chains(b, c).map_err(|(side, e)| leg_failure(side, &e))?;
    knee.check(&legs)?;
    let (x, _) = f
        .chain_zmp(b, &hip, &legs)
        .map_err(|e| zmp_reason(zmp_error(e)))?;
    Ok((hip, legs, x))
}

/// The error [`zmp_of`] gives for a ZMP failure.
#[cfg(test)]
fn zmp_error(e: walkspec_zmp::ZmpError) -> GaitError {
    GaitError::Infeasible {
        x_sd: f64::NAN,
        x_ed: f64::NAN,
        time: f64::NAN,
        reason: e.to_string(),
    }
}

fn zmp_reason(e: GaitError) -> String {
    match e {
        GaitError::Infeasible { reason, .. } => reason,
        other => other.to_string(),
    }
}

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
    min_knee_bend: f64,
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

impl<'a> Evaluator<'a> {
    pub(crate) fn new(plan: &'a WalkPlan, params: &WalkParams) -> Self {
        let rule = params.search.rule;
        let tl = &plan.timeline;
        // Outside [t_a, t_b] the pattern holds the end poses: one frame for each suffices.
        let mut frames: Vec<Frame> = Vec::new();
        for t in sample_times(tl, params.sample_rate) {
            let tt = t.clamp(tl.t_a, tl.t_b);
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
            min_knee_bend: params.search.min_knee_bend,
            first_margin: Vec::new(),
            first_stretch: Vec::new(),
        }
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
    pub(crate) fn eval(&self, c: &HipCoefficients, threshold: f64) -> (Outcome, Critical) {
        let b = &self.plan.biped;
        let one = |i: usize| -> Result<f64, (f64, String)> {
            let f = &self.frames[i];
            let (_, x) = frame_state(b, f, c, self.min_knee_bend).map_err(|r| (f.t, r))?;
            Ok(signed_margin(x, self.support[i]).min(self.cap))
        };
        let mut crit = Critical::new();
        let mut min = f64::INFINITY;
        let head = self
            .first_margin
            .iter()
            .chain(self.first_stretch.iter())
            .copied();
        for i in head.chain(self.window.clone()) {
            match one(i) {
                Ok(m) => {
                    if m < threshold {
                        return (Outcome::Below, crit);
                    }
                    min = min.min(m);
                    crit.insert(i, m);
                }
                Err((t, r)) => return (Outcome::Infeasible(t, r), crit),
            }
        }
        (Outcome::Margin(min), crit)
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
            let (_, x) = frame_state(b, f, &c, params.search.min_knee_bend).map_err(infeasible)?;
            let m = signed_margin(x, self.support[j]);
            let msh = signed_margin(x, f.support(SupportRule::SoleHull));
            let mpa = signed_margin(x, f.support(SupportRule::PivotAware));
            whole.add(t, m, f.contacts);
            sh.add(t, msh, f.contacts);
            pa.add(t, mpa, f.contacts);
            if t >= ws && t < we {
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
            return Err(format!(
                "the {side} knee is bent {knee:.4} rad, less than search.min_knee_bend = {min} rad"
            ));
        }
    }
    Ok(())
}

fn zmp_reason(e: GaitError) -> String {
    match e {
        GaitError::Infeasible { reason, .. } => reason,
        other => other.to_string(),
    }
}

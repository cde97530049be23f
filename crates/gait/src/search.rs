//! The `(x_sd, x_ed)` search for the largest stability margin (section 2.2, Fig. 3).
//!
//! A candidate's margin is the minimum over the walk's sample times of the signed distance
//! from the ZMP to the sole-hull support interval. Only the hip x changes between
//! candidates: the feet, the hip height, the hip-x basis functions and the support intervals
//! are computed once per sample ([`Frame`]); a candidate costs two leg IKs, one
//! `link_states` and one ZMP per sample, with no allocation.
//!
//! Coarse grid (in parallel), then a compass search with 8 neighbours around the best point,
//! halving its step when no neighbour improves, until the step is below the tolerance.
//! Branch and bound: a candidate is abandoned as soon as one sample's margin falls below
//! the best margin known, and the samples that limited the best candidate are tried first.
//! The result does not depend on the thread count: each batch of candidates is evaluated
//! against a threshold fixed before the batch (a candidate is only abandoned when strictly
//! worse than an evaluated one, so the best is always evaluated in full), and ties go to
//! the lowest index.

use rayon::prelude::*;
use walkspec_zmp::{MarginReport, SupportRule, signed_margin};

use crate::plan::{Frame, WalkPlan, leg_failure, sample_times, zmp_of};
use crate::{GaitError, WalkParams};

/// What the search found (or, for [`crate::plan_with`], the margins of the given
/// `(x_sd, x_ed)`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchReport {
    /// [m] The chosen x_sd.
    pub x_sd: f64,
    /// [m] The chosen x_ed.
    pub x_ed: f64,
    /// [m] Sole-hull margin over the whole walk (the search objective), per phase.
    pub margin: MarginReport,
    /// [m] Sole-hull margin over the steady window ([`crate::Pattern::steady_window`]).
    pub steady: MarginReport,
    /// [m] Pivot-aware margin over the whole walk (diagnostic, see `docs/method/zmp.md`).
    pub pivot_aware: MarginReport,
    /// [m] Pivot-aware margin over the steady window (diagnostic).
    pub pivot_aware_steady: MarginReport,
    /// Candidates evaluated (0 for [`crate::plan_with`]).
    pub candidates: usize,
    /// Candidates of the coarse grid.
    pub grid_candidates: usize,
    /// Candidates that were infeasible (a leg out of reach or stretched, or no ZMP).
    pub infeasible: usize,
}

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
    plan: &'a WalkPlan,
    frames: Vec<Frame>,
    /// Sole-hull support intervals, one per frame.
    support: Vec<(f64, f64)>,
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

/// Candidates evaluated in parallel against one threshold.
const CHUNK: usize = 8;

/// How many critical samples are tried first.
const CRITICAL: usize = 24;

impl<'a> Evaluator<'a> {
    pub(crate) fn new(plan: &'a WalkPlan, params: &WalkParams) -> Self {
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
            .map(|f| {
                f.support(SupportRule::SoleHull)
                    .expect("a foot always touches")
            })
            .collect();
        Evaluator {
            plan,
            frames,
            support,
            first_margin: Vec::new(),
            first_stretch: Vec::new(),
        }
    }

    /// Margin of `(x_sd, x_ed)`, abandoned below `threshold` [m], with its critical samples
    /// when evaluated in full.
    pub(crate) fn eval(&self, x_sd: f64, x_ed: f64, threshold: f64) -> (Outcome, Critical) {
        let b = &self.plan.biped;
        let one = |i: usize| -> Result<f64, (f64, String)> {
            let f = &self.frames[i];
            let k = f
                .kin(b, x_sd, x_ed)
                .map_err(|(side, e)| (f.t, leg_failure(side, &e)))?;
            let x = zmp_of(b, &k).map_err(|e| (f.t, zmp_reason(e)))?;
            Ok(signed_margin(x, self.support[i]))
        };
        let mut crit = Critical::new();
        let mut min = f64::INFINITY;
        let head = self
            .first_margin
            .iter()
            .chain(self.first_stretch.iter())
            .copied();
        for i in head.chain(0..self.frames.len()) {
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

    /// Sets the samples tried first: the `CRITICAL` smallest margins of `(x_sd, x_ed)` and
    /// the `CRITICAL` most stretched legs (a feasible candidate only).
    fn focus(&mut self, x_sd: f64, x_ed: f64) {
        let b = &self.plan.biped;
        let mut margins = Vec::with_capacity(self.frames.len());
        let mut stretch = Vec::with_capacity(self.frames.len());
        for (i, f) in self.frames.iter().enumerate() {
            let Ok(k) = f.kin(b, x_sd, x_ed) else { return };
            let Ok(x) = zmp_of(b, &k) else { return };
            margins.push((signed_margin(x, self.support[i]), i));
            // Smallest knee bend first.
            stretch.push((k.q[4].min(k.q[7]), i));
        }
        margins.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        stretch.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        self.first_margin = margins.iter().take(CRITICAL).map(|m| m.1).collect();
        self.first_stretch = stretch.iter().take(CRITICAL).map(|m| m.1).collect();
    }

    /// Full margin reports of `(x_sd, x_ed)`: whole walk and steady window, sole hull and
    /// pivot-aware. Errors when infeasible.
    pub(crate) fn report(
        &self,
        x_sd: f64,
        x_ed: f64,
        params: &WalkParams,
    ) -> Result<SearchReport, GaitError> {
        let b = &self.plan.biped;
        let (ws, we) = self.plan.timeline.steady_window();
        let mut whole = MarginReport::new();
        let mut steady = MarginReport::new();
        let mut pa = MarginReport::new();
        let mut pa_steady = MarginReport::new();
        // Every sample time of the pattern (the stand samples repeat the end frames).
        let tl = &self.plan.timeline;
        let mut j = 0;
        for t in sample_times(tl, params.sample_rate) {
            let tt = t.clamp(tl.t_a, tl.t_b);
            while self.frames[j].t < tt {
                j += 1;
            }
            let f = &self.frames[j];
            let infeasible = |reason: String| GaitError::Infeasible {
                x_sd,
                x_ed,
                time: t,
                reason,
            };
            let k = f
                .kin(b, x_sd, x_ed)
                .map_err(|(side, e)| infeasible(leg_failure(side, &e)))?;
            let x = zmp_of(b, &k).map_err(|e| infeasible(zmp_reason(e)))?;
            let m = signed_margin(x, self.support[j]);
            let mp = signed_margin(x, f.support(SupportRule::PivotAware));
            whole.add(t, m, f.contacts);
            pa.add(t, mp, f.contacts);
            if t >= ws && t < we {
                steady.add(t, m, f.contacts);
                pa_steady.add(t, mp, f.contacts);
            }
        }
        Ok(SearchReport {
            x_sd,
            x_ed,
            margin: whole,
            steady,
            pivot_aware: pa,
            pivot_aware_steady: pa_steady,
            candidates: 0,
            grid_candidates: 0,
            infeasible: 0,
        })
    }
}

fn zmp_reason(e: GaitError) -> String {
    match e {
        GaitError::Infeasible { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// Evaluates candidates in parallel against a fixed threshold [m]; outcomes in input
/// order. The threshold is fixed for the batch so that every candidate's outcome (margin,
/// abandoned, or infeasible) is the same whatever the thread count.
fn batch(ev: &Evaluator<'_>, cands: &[(f64, f64)], threshold: f64) -> Vec<(Outcome, Critical)> {
    cands
        .par_iter()
        .map(|&(s, e)| ev.eval(s, e, threshold))
        .collect()
}

/// Index and margin of the best evaluated outcome (lowest index on ties).
fn best_of(outcomes: &[(Outcome, Critical)]) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, o) in outcomes.iter().enumerate() {
        if let Outcome::Margin(m) = o.0
            && best.is_none_or(|b| m > b.1)
        {
            best = Some((i, m));
        }
    }
    best
}

/// Runs the search on a validated walk; returns the report of the optimum.
pub(crate) fn search(plan: &WalkPlan, params: &WalkParams) -> Result<SearchReport, GaitError> {
    let s = &params.search;
    let mut ev = Evaluator::new(plan, params);
    let n = s.grid;
    let axis = |(lo, hi): (f64, f64), i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    let mut grid = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            grid.push((axis(s.x_sd, i), axis(s.x_ed, j)));
        }
    }
    // The centre first, in full: it seeds the threshold and the critical samples.
    let centre = (n / 2) * n + n / 2;
    let c0 = ev.eval(grid[centre].0, grid[centre].1, f64::NEG_INFINITY);
    if let Outcome::Margin(_) = c0.0 {
        ev.focus(grid[centre].0, grid[centre].1);
    }
    let mut threshold = match c0.0 {
        Outcome::Margin(m) => m,
        _ => f64::NEG_INFINITY,
    };
    // The rest from the centre outward, in chunks evaluated in parallel; the threshold
    // rises between chunks (chunk boundaries are fixed, so outcomes stay deterministic).
    let mut order: Vec<usize> = (0..grid.len()).filter(|&i| i != centre).collect();
    let dist = |i: usize| {
        let (a, b) = (
            (i / n) as i64 - (n / 2) as i64,
            (i % n) as i64 - (n / 2) as i64,
        );
        a * a + b * b
    };
    order.sort_by_key(|&i| (dist(i), i));
    let mut outcomes: Vec<(Outcome, Critical)> =
        vec![(Outcome::Below, Critical::new()); grid.len()];
    outcomes[centre] = c0.clone();
    for chunk in order.chunks(CHUNK) {
        let cands: Vec<(f64, f64)> = chunk.iter().map(|&i| grid[i]).collect();
        let out = batch(&ev, &cands, threshold);
        for (&i, o) in chunk.iter().zip(out) {
            if let Outcome::Margin(m) = o.0 {
                threshold = threshold.max(m);
            }
            outcomes[i] = o;
        }
    }
    let mut tried = grid.len();
    let mut infeasible = outcomes
        .iter()
        .filter(|o| matches!(o.0, Outcome::Infeasible(..)))
        .count();
    let Some((bi, mut cur_m)) = best_of(&outcomes) else {
        let reason = match &c0.0 {
            Outcome::Infeasible(t, r) => format!(
                "the central candidate (x_sd = {:.4} m, x_ed = {:.4} m) fails at t = {t:.4} s: {r}",
                grid[centre].0, grid[centre].1
            ),
            _ => "every candidate is infeasible".to_string(),
        };
        return Err(GaitError::NoFeasibleCandidate {
            x_sd: s.x_sd,
            x_ed: s.x_ed,
            tried,
            reason,
        });
    };
    let mut cur = grid[bi];
    ev.focus(cur.0, cur.1);
    // Compass search.
    let mut step = (
        0.5 * (s.x_sd.1 - s.x_sd.0) / (n - 1) as f64,
        0.5 * (s.x_ed.1 - s.x_ed.0) / (n - 1) as f64,
    );
    const DIRS: [(f64, f64); 8] = [
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (1.0, 1.0),
        (1.0, -1.0),
        (-1.0, 1.0),
        (-1.0, -1.0),
    ];
    for _ in 0..s.refine {
        if step.0 < s.tolerance && step.1 < s.tolerance {
            break;
        }
        let cands: Vec<(f64, f64)> = DIRS
            .iter()
            .map(|d| {
                (
                    (cur.0 + d.0 * step.0).clamp(s.x_sd.0, s.x_sd.1),
                    (cur.1 + d.1 * step.1).clamp(s.x_ed.0, s.x_ed.1),
                )
            })
            .filter(|c| *c != cur)
            .collect();
        let out = batch(&ev, &cands, cur_m);
        tried += cands.len();
        infeasible += out
            .iter()
            .filter(|o| matches!(o.0, Outcome::Infeasible(..)))
            .count();
        match best_of(&out) {
            Some((i, m)) if m > cur_m => {
                cur = cands[i];
                cur_m = m;
                ev.first_margin = out[i].1.indices();
            }
            _ => {
                step = (0.5 * step.0, 0.5 * step.1);
            }
        }
    }
    let mut report = ev.report(cur.0, cur.1, params)?;
    report.candidates = tried;
    report.grid_candidates = grid.len();
    report.infeasible = infeasible;
    debug_assert!(report.margin.overall == cur_m || cur_m.is_nan());
    Ok(report)
}

/// Margin reports of a given `(x_sd, x_ed)` (no search).
pub(crate) fn evaluate(
    plan: &WalkPlan,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
) -> Result<SearchReport, GaitError> {
    Evaluator::new(plan, params).report(x_sd, x_ed, params)
}

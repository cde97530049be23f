//! The hip-x search for the largest stability margin (section 2.2, Fig. 3).
//!
//! A candidate's margin is the minimum over a window of the walk's sample times of the
//! signed distance from the ZMP to the support interval under the search's rule
//! ([`crate::SearchSettings::rule`]). Three searches run in turn, each over the samples its
//! parameters change:
//! 1. the paper's `(x_sd, x_ed)` over the steady window (the hip is exactly periodic from the
//!    first single support on, whatever the start and stop knots);
//! 2. the start's two knots over the samples before the first single support;
//! 3. the stop's two knots over the samples from the last heel strike on.
//!
//! The feet, the hip height, the hip-x basis functions and the support intervals are
//! computed once per sample ([`Frame`]); a candidate costs two leg IKs, one `link_states`
//! and one ZMP per sample, with no allocation.
//!
//! Each search: a coarse grid (in parallel), then a compass search with 8 neighbours around
//! the best point, halving its step when no neighbour improves, until the step is below the
//! tolerance. Branch and bound: a candidate is abandoned as soon as one sample's margin
//! falls below the best margin known, and the samples that limited the best candidate are
//! tried first. The result does not depend on the thread count: each batch of candidates is
//! evaluated against a threshold fixed before the batch (a candidate is only abandoned when
//! strictly worse than an evaluated one, so the best is always evaluated in full), and ties
//! go to the lowest index.

use rayon::prelude::*;
use walkspec_zmp::{MarginReport, SupportRule, signed_margin};

use crate::evaluator::{Critical, Evaluator, Outcome, frame_state, transition_windows};
use crate::plan::{HipCoefficients, HipParams, WalkPlan};
use crate::{GaitError, WalkParams};

/// What the search found (or, for [`crate::plan_with`], the margins of the given
/// `(x_sd, x_ed)` with the transitions searched).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchReport {
    /// [m] The chosen x_sd.
    pub x_sd: f64,
    /// [m] The chosen x_ed.
    pub x_ed: f64,
    /// [m] Every hip-x parameter chosen: `(x_sd, x_ed)` and the start's and stop's knots.
    pub hip: HipParams,
    /// The rule whose margin was maximised.
    pub rule: SupportRule,
    /// [m] Margin under `rule` over the whole walk, standing to standing, per phase.
    pub margin: MarginReport,
    /// [m] Margin under `rule` over the steady window ([`crate::Pattern::steady_window`]):
    /// the objective of `(x_sd, x_ed)`.
    pub steady: MarginReport,
    /// [m] Margin under `rule` before the first single support (stand and start-up): the
    /// objective of the start's knots.
    pub start: MarginReport,
    /// [m] Margin under `rule` from the last heel strike on (stop and stand): the objective
    /// of the stop's knots.
    pub stop: MarginReport,
    /// [m] Sole-hull margin (the paper's classic rule) over the whole walk.
    pub sole_hull: MarginReport,
    /// [m] Sole-hull margin over the steady window.
    pub sole_hull_steady: MarginReport,
    /// [m] Pivot-aware margin over the whole walk (see `docs/method/zmp.md`).
    pub pivot_aware: MarginReport,
    /// [m] Pivot-aware margin over the steady window.
    pub pivot_aware_steady: MarginReport,
    /// Candidates evaluated, all three searches.
    pub candidates: usize,
    /// Candidates of the coarse grids.
    pub grid_candidates: usize,
    /// Candidates that were infeasible (a leg out of reach or stretched, or no ZMP).
    pub infeasible: usize,
}

/// Candidates evaluated in parallel against one threshold.
const CHUNK: usize = 8;

/// Evaluates candidates in parallel against a fixed threshold [m]; outcomes in input
/// order. The threshold is fixed for the batch so that every candidate's outcome (margin,
/// abandoned, or infeasible) is the same whatever the thread count.
fn batch(
    ev: &Evaluator<'_>,
    cands: &[HipCoefficients],
    threshold: f64,
) -> Vec<(Outcome, Critical)> {
    cands.par_iter().map(|c| ev.eval(c, threshold)).collect()
}

/// [m] Margins closer than this count as equal. Candidates often tie exactly (the margin
/// set by a sample the candidates do not move), and round-off would then pick among them
/// at random: with the tolerance, ties go to the first in order whatever the rounding.
const MARGIN_TIE: f64 = 1e-12;

/// Whether margin `m` beats `best` [m] by more than [`MARGIN_TIE`].
#[inline]
fn better(m: f64, best: f64) -> bool {
    m > best + MARGIN_TIE
}

/// Index and margin of the best evaluated outcome, ties (within [`MARGIN_TIE`]) going to
/// the first in `order`.
fn best_in_order(
    outcomes: &[(Outcome, Critical)],
    order: impl IntoIterator<Item = usize>,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for i in order {
        if let Outcome::Margin(m) = outcomes[i].0
            && best.is_none_or(|b| better(m, b.1))
        {
            best = Some((i, m));
        }
    }
    best
}

/// A box of `D` parameters searched by a grid and a compass search.
struct Space<const D: usize> {
    /// `(min, max)` per parameter [m].
    range: [(f64, f64); D],
    /// Grid points per parameter (>= 2).
    points: [usize; D],
    /// Where ties go: grid points are tried (and win ties) nearest this point first, the
    /// distance measured in grid steps.
    preferred: [f64; D],
    /// Parameter names for messages.
    names: [&'static str; D],
}

impl<const D: usize> Space<D> {
    fn spacing(&self, d: usize) -> f64 {
        (self.range[d].1 - self.range[d].0) / (self.points[d] - 1) as f64
    }

    /// Every grid point, nearest the preferred point first (then in index order).
    fn grid(&self) -> Vec<[f64; D]> {
        let total: usize = self.points.iter().product();
        let mut pts: Vec<([f64; D], f64, usize)> = (0..total)
            .map(|mut i| {
                let mut x = [0.0; D];
                let mut dist = 0.0;
                for d in (0..D).rev() {
                    let k = i % self.points[d];
                    i /= self.points[d];
                    x[d] = self.range[d].0 + self.spacing(d) * k as f64;
                    let u = (x[d] - self.preferred[d]) / self.spacing(d);
                    dist += u * u;
                }
                (x, dist, 0)
            })
            .collect();
        for (i, p) in pts.iter_mut().enumerate() {
            p.2 = i;
        }
        pts.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.cmp(&b.2)));
        pts.into_iter().map(|p| p.0).collect()
    }

    fn describe(&self, x: &[f64; D]) -> String {
        let parts: Vec<String> = (0..D)
            .map(|d| format!("{} = {:.4} m", self.names[d], x[d]))
            .collect();
        parts.join(", ")
    }
}

/// What one search found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Found<const D: usize> {
    /// The best point of the search space [m].
    pub(crate) best: [f64; D],
    /// [m] Its margin.
    pub(crate) margin: f64,
    /// Candidates evaluated, of them on the grid, and infeasible.
    pub(crate) tried: usize,
    pub(crate) grid: usize,
    pub(crate) infeasible: usize,
}

/// Why one search found nothing feasible: candidates tried and the first (preferred)
/// candidate's failure in words.
struct NotFound {
    tried: usize,
    reason: String,
}

/// Grid plus compass search of `D` parameters in `space` over the evaluator's current
/// window; `coef(x)` gives the hip coefficients of a candidate.
fn search_box<const D: usize>(
    ev: &mut Evaluator<'_>,
    space: &Space<D>,
    s: &crate::SearchSettings,
    coef: impl Fn(&[f64; D]) -> HipCoefficients,
) -> Result<Found<D>, NotFound> {
    let grid = space.grid();
    // The preferred point first, in full: it seeds the threshold and the critical samples.
    let c0 = ev.eval(&coef(&grid[0]), f64::NEG_INFINITY);
    if let Outcome::Margin(_) = c0.0 {
        ev.focus(&coef(&grid[0]));
    }
    let mut threshold = match c0.0 {
        Outcome::Margin(m) => m,
        _ => f64::NEG_INFINITY,
    };
    // The rest outward, in chunks evaluated in parallel; the threshold rises between chunks
    // (chunk boundaries are fixed, so outcomes stay deterministic).
    let mut outcomes: Vec<(Outcome, Critical)> = Vec::with_capacity(grid.len());
    outcomes.push(c0.clone());
    for chunk in grid[1..].chunks(CHUNK) {
        let cands: Vec<HipCoefficients> = chunk.iter().map(&coef).collect();
        let out = batch(ev, &cands, threshold);
        for o in out {
            if let Outcome::Margin(m) = o.0 {
                threshold = threshold.max(m);
            }
            outcomes.push(o);
        }
    }
    let mut tried = grid.len();
    let mut infeasible = outcomes
        .iter()
        .filter(|o| matches!(o.0, Outcome::Infeasible(..)))
        .count();
    let Some((bi, mut cur_m)) = best_in_order(&outcomes, 0..outcomes.len()) else {
        let reason = match &c0.0 {
            Outcome::Infeasible(t, r) => format!(
                "the first candidate ({}) fails at t = {t:.4} s: {r}",
                space.describe(&grid[0])
            ),
            _ => "every candidate is infeasible".to_string(),
        };
        return Err(NotFound { tried, reason });
    };
    let mut cur = grid[bi];
    ev.focus(&coef(&cur));
    // Compass search over every direction of {-1, 0, 1}^D but zero.
    let mut step: [f64; D] = std::array::from_fn(|d| 0.5 * space.spacing(d));
    let dirs: Vec<[f64; D]> = (1..3usize.pow(D as u32))
        .map(|mut i| {
            std::array::from_fn(|_| {
                let v = (i % 3) as f64 - 1.0;
                i /= 3;
                v
            })
        })
        .filter(|d: &[f64; D]| d.iter().any(|&x| x != 0.0))
        .collect();
    for _ in 0..s.refine {
        if step.iter().all(|&h| h < s.tolerance) {
            break;
        }
        let pts: Vec<[f64; D]> = dirs
            .iter()
            .map(|dir| {
                std::array::from_fn(|d| {
                    (cur[d] + dir[d] * step[d]).clamp(space.range[d].0, space.range[d].1)
                })
            })
            .filter(|c| *c != cur)
            .collect();
        let cands: Vec<HipCoefficients> = pts.iter().map(&coef).collect();
        let out = batch(ev, &cands, cur_m);
        tried += cands.len();
        infeasible += out
            .iter()
            .filter(|o| matches!(o.0, Outcome::Infeasible(..)))
            .count();
        match best_in_order(&out, 0..out.len()) {
            Some((i, m)) if better(m, cur_m) => {
                cur = pts[i];
                cur_m = m;
                ev.try_first(&out[i].1);
            }
            _ => {
                for h in &mut step {
                    *h *= 0.5;
                }
            }
        }
    }
    Ok(Found {
        best: cur,
        margin: cur_m,
        tried,
        grid: grid.len(),
        infeasible,
    })
}

/// Counts of candidates over the searches.
#[derive(Default)]
struct Counts {
    tried: usize,
    grid: usize,
    infeasible: usize,
}

impl Counts {
    fn add<const D: usize>(&mut self, f: &Found<D>) {
        self.tried += f.tried;
        self.grid += f.grid;
        self.infeasible += f.infeasible;
    }
}

/// Chooses the start's and then the stop's knots for `(x_sd, x_ed)` (already chosen), with
/// margins above `cap` [m] counted as `cap` (see [`crate::transition`]).
fn search_transitions(
    ev: &mut Evaluator<'_>,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
    cap: f64,
    counts: &mut Counts,
) -> Result<HipParams, GaitError> {
    use crate::transition::{Join, NV, Problem, Which};
    let s = &params.search;
    let ds = params.step_length;
    let h = params.hip_height_min;
    let range = s.transition_range(ds);
    let mut hip = HipParams::centred(x_sd, x_ed, ds, h);
    let (t_start, t_stop) = transition_windows(&ev.plan.timeline);
    let mut bounds = [(-0.5 * ds, 1.5 * ds); NV];
    bounds[0] = range;
    bounds[NV - 1] = (h - s.crouch, h);
    // The SLP's sample spacing (the smoothness term's weight).
    let dt = crate::transition::STRIDE as f64 / params.sample_rate;
    // The periodic hip where the transitions join it (independent of the transitions).
    let periodic = |t: f64, offset: f64| {
        let f = ev.plan.frame(t);
        let m = f.hip(&hip.coefficients());
        Join {
            t,
            x: m.pos.x - offset,
            v: m.vel.x,
        }
    };
    let joins = [
        periodic(t_start, 0.0),
        periodic(t_stop, ev.plan.timeline.steps as f64 * ds),
    ];
    for (which, lo, hi, join) in [
        (Which::Start, f64::NEG_INFINITY, t_start, joins[0]),
        (Which::Stop, t_stop, f64::INFINITY, joins[1]),
    ] {
        ev.set_window(lo, hi);
        let problem = Problem {
            ev,
            which,
            base: hip,
            cap,
            height: h,
            bounds,
            dt,
        };
        let name = match which {
            Which::Start => "start",
            Which::Stop => "stop",
        };
        let sol =
            problem
                .solve(join)
                .map_err(|(tried, reason)| GaitError::NoFeasibleTransition {
                    which: name,
                    range,
                    tried: counts.tried + tried,
                    reason,
                })?;
        counts.tried += sol.evaluations;
        match which {
            Which::Start => hip.start = sol.transition,
            Which::Stop => hip.stop = sol.transition,
        }
    }
    Ok(hip)
}

/// [s] The window of the steady search: one two-step cycle from the start of the steady
/// window, `[t_s, t_s + 2 T_c)`.
fn steady_cycle(plan: &WalkPlan) -> (f64, f64) {
    let (ws, _) = plan.timeline.steady_window();
    (ws, ws + 2.0 * plan.timeline.tc)
}

/// The steady steps' search alone: the best `(x_sd, x_ed)` over one two-step cycle of the
/// steady window and its margin [m], with the evaluator left on that window.
fn search_steady_with(
    ev: &mut Evaluator<'_>,
    plan: &WalkPlan,
    params: &WalkParams,
) -> Result<Found<2>, GaitError> {
    let s = &params.search;
    let (ds, h) = (params.step_length, params.hip_height_min);
    // The hip is exactly periodic over the steady window: one two-step cycle of it is the
    // objective whatever the number of steps.
    let (lo, hi) = steady_cycle(plan);
    ev.set_window(lo, hi);
    let centre = |(lo, hi): (f64, f64)| 0.5 * (lo + hi);
    let space = Space {
        range: [s.x_sd, s.x_ed],
        points: [s.grid, s.grid],
        preferred: [centre(s.x_sd), centre(s.x_ed)],
        names: ["x_sd", "x_ed"],
    };
    search_box(ev, &space, s, |x| {
        HipParams::centred(x[0], x[1], ds, h).coefficients()
    })
    .map_err(|nf| GaitError::NoFeasibleCandidate {
        x_sd: s.x_sd,
        x_ed: s.x_ed,
        tried: nf.tried,
        reason: nf.reason,
    })
}

/// The steady steps' best `(x_sd, x_ed)` and margin [m] under the walk's rule (the search
/// without the start and the stop; [`Found::margin`] is what [`crate::highest_hip`] bisects
/// on before checking whole walks), the same bits as [`search`]'s steady search, so that a
/// plan of the same walk can take it.
pub(crate) fn best_steady(plan: &WalkPlan, params: &WalkParams) -> Result<Found<2>, GaitError> {
    // Only the window the search reads is built (about a fifth of a 6-step walk's frames).
    let (lo, hi) = steady_cycle(plan);
    let mut ev = Evaluator::over(plan, params, lo, hi);
    search_steady_with(&mut ev, plan, params)
}

/// [`best_steady`] on an evaluator of the whole walk's frames (what [`search`] runs), to
/// test that the window's frames suffice.
#[cfg(test)]
pub(crate) fn steady_over_the_whole_walk(
    plan: &WalkPlan,
    params: &WalkParams,
) -> Result<Found<2>, GaitError> {
    let mut ev = Evaluator::new(plan, params);
    search_steady_with(&mut ev, plan, params)
}

/// Runs the search on a validated walk: the steady steps' `(x_sd, x_ed)`, then the start's
/// and the stop's knots; returns the report of the optimum and the steady search's result.
/// A caller that has that result for this very walk and settings passes it as `steady`
/// (from [`best_steady`] or an earlier plan: the same bits, so the same report) and it is
/// not searched again; the steady search leaves nothing in the evaluator the transitions
/// read (each sets its own window).
pub(crate) fn search(
    plan: &WalkPlan,
    params: &WalkParams,
    steady: Option<Found<2>>,
) -> Result<(SearchReport, Found<2>), GaitError> {
    let s = &params.search;
    let mut ev = Evaluator::new(plan, params);
    let mut counts = Counts::default();
    let steady = match steady {
        Some(found) => found,
        None => search_steady_with(&mut ev, plan, params)?,
    };
    counts.add(&steady);
    let [x_sd, x_ed] = steady.best;
    let cap = steady.margin.min(s.transition_margin);
    let hip = search_transitions(&mut ev, params, x_sd, x_ed, cap, &mut counts)?;
    let mut report = ev.report(hip, params)?;
    report.candidates = counts.tried;
    report.grid_candidates = counts.grid;
    report.infeasible = counts.infeasible;
    // The transitions' basis splines are zero in the steady window up to rounding (~1e-14
    // of a metre), so the report's recomputed margin agrees with the search's to rounding.
    debug_assert!((report.steady.overall - steady.margin).abs() < 1e-9);
    Ok((report, steady))
}

/// The steady steps' search of [`search`] alone, the start and the stop left at their centred
/// knots (not searched): the screening plan ([`crate::plan_for_screening`]). Its report holds
/// the steady window's margins only (the whole-walk, start and stop reports are empty).
pub(crate) fn search_steady_only(
    plan: &WalkPlan,
    params: &WalkParams,
) -> Result<SearchReport, GaitError> {
    let mut ev = Evaluator::new(plan, params);
    let steady = search_steady_with(&mut ev, plan, params)?;
    let [x_sd, x_ed] = steady.best;
    let hip = HipParams::centred(x_sd, x_ed, params.step_length, params.hip_height_min);
    let mut report = ev.report_with(hip, params, true)?;
    report.candidates = steady.tried;
    report.grid_candidates = steady.grid;
    report.infeasible = steady.infeasible;
    debug_assert!((report.steady.overall - steady.margin).abs() < 1e-9);
    Ok(report)
}

/// Margin reports of a given `(x_sd, x_ed)` with the start and stop knots searched.
pub(crate) fn evaluate(
    plan: &WalkPlan,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
) -> Result<SearchReport, GaitError> {
    let mut ev = Evaluator::new(plan, params);
    let mut counts = Counts::default();
    // The steady steps first: an infeasible (x_sd, x_ed) is reported as such.
    let (ws, we) = plan.timeline.steady_window();
    ev.set_window(ws, we);
    let c =
        HipParams::centred(x_sd, x_ed, params.step_length, params.hip_height_min).coefficients();
    let cap = match ev.eval(&c, f64::NEG_INFINITY).0 {
        Outcome::Infeasible(time, reason) => {
            return Err(GaitError::Infeasible {
                x_sd,
                x_ed,
                time,
                reason,
            });
        }
        Outcome::Margin(m) => m.min(params.search.transition_margin),
        Outcome::Below => unreachable!("no threshold"),
    };
    let hip = search_transitions(&mut ev, params, x_sd, x_ed, cap, &mut counts)?;
    let mut report = ev.report(hip, params)?;
    report.candidates = counts.tried;
    report.grid_candidates = counts.grid;
    report.infeasible = counts.infeasible;
    Ok(report)
}

/// The steady-window margin of `(x_sd, x_ed)` under the walk's rule: the objective of the
/// `(x_sd, x_ed)` search, without the transitions. Errors when a leg cannot follow the
/// steady steps.
pub(crate) fn steady_report(
    plan: &WalkPlan,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
) -> Result<MarginReport, GaitError> {
    let mut ev = Evaluator::new(plan, params);
    let (ws, we) = plan.timeline.steady_window();
    ev.set_window(ws, we);
    let b = &plan.biped;
    let c =
        HipParams::centred(x_sd, x_ed, params.step_length, params.hip_height_min).coefficients();
    let mut r = MarginReport::new();
    for i in ev.window.clone() {
        let f = &ev.frames[i];
        let infeasible = |reason: String| GaitError::Infeasible {
            x_sd,
            x_ed,
            time: f.t,
            reason,
        };
        let (_, x) = frame_state(b, f, &c, params.search.min_knee_bend).map_err(infeasible)?;
        r.add(f.t, signed_margin(x, ev.support[i]), f.contacts);
    }
    Ok(r)
}

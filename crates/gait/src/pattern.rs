//! The planned walking pattern: joint trajectories of the whole walk, evaluated at any time.

use walkspec_model::{Biped, Motion2, NQ};
use walkspec_zmp::{FootContact, MarginReport, SupportRule, signed_margin};

use crate::plan::{BakedHip, Body, HipParams, WalkPlan, kin_of, sample_times, zmp_of};
use crate::search::{Found, SearchReport, evaluate, search, steady_report};
use crate::timeline::ContactEvent;
use crate::timeline::Phase;
use crate::{GaitError, HeelToe, SwingClearance, WalkParams};

/// The pattern's state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternState {
    /// Generalized coordinates `[x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L,
    /// ankle_L]` [m, m, rad, rad...].
    pub q: [f64; NQ],
    /// Their rates [m/s, rad/s].
    pub v: [f64; NQ],
    /// Their accelerations [m/s^2, rad/s^2].
    pub a: [f64; NQ],
    /// Phase of the walk.
    pub phase: Phase,
    /// How each foot touches the ground, `[right, left]`.
    pub contacts: [FootContact; 2],
}

/// The planned motions the joint trajectories come from, at one time: the hip and both
/// ankles (world frame; what [`Pattern::eval`] feeds the legs' inverse kinematics).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// [m, rad and rates] The hip point and the trunk pitch.
    pub hip: Motion2,
    /// [m, rad and rates] The ankles `[right, left]` and the foot pitches.
    pub ankles: [Motion2; 2],
    /// Phase of the walk.
    pub phase: Phase,
    /// How each foot touches the ground, `[right, left]`.
    pub contacts: [FootContact; 2],
}

/// The plan's body motion as the pattern's public [`BodyMotion`].
fn body_motion(b: &Body) -> BodyMotion {
    BodyMotion {
        hip: b.hip,
        ankles: [b.right, b.left],
        phase: b.phase,
        contacts: b.contacts,
    }
}

/// One sample of a [`Trajectory`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrajectorySample {
    /// [s] Time from the pattern's start.
    pub t: f64,
    /// Phase of the walk.
    pub phase: Phase,
    /// Generalized coordinates [m, rad] (order of `walkspec_model::NQ`).
    pub q: [f64; NQ],
    /// Rates [m/s, rad/s].
    pub v: [f64; NQ],
    /// Accelerations [m/s^2, rad/s^2].
    pub a: [f64; NQ],
    /// [m] World x of the multi-body ZMP (NaN if it does not exist).
    pub zmp_x: f64,
    /// How each foot touches the ground, `[right, left]`.
    pub contacts: [FootContact; 2],
    /// [m] Support interval `(min, max)` along x under the walk's rule (`search.rule`).
    pub support: (f64, f64),
    /// [m] Signed stability margin under the walk's rule (negative outside).
    pub margin: f64,
    /// [m] Signed margin under the sole-hull rule.
    pub margin_sole_hull: f64,
    /// [m] Signed margin under the pivot-aware rule.
    pub margin_pivot_aware: f64,
}

/// The pattern sampled at the walk's sample rate.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Trajectory {
    /// Samples at `t = i / sample_rate`, `i = 0..=floor(duration * sample_rate)`.
    pub samples: Vec<TrajectorySample>,
}

/// A planned walk: foot trajectories (eqs. 1-3), hip height (eq. 4) and hip x (eq. 5) with
/// the chosen `(x_sd, x_ed)`, and the joint trajectories from leg IK.
#[derive(Clone, Debug, PartialEq)]
pub struct Pattern {
    plan: WalkPlan,
    params: WalkParams,
    report: SearchReport,
    /// The searched hip as one curve per coordinate (what `eval` and `body` evaluate).
    hip: BakedHip,
}

/// Validates `params`, searches the hip x for the largest margin under the walk's rule
/// (`search.rule`): `(x_sd, x_ed)` over the steady steps, then the start's and the stop's
/// knots over theirs, and builds the pattern.
///
/// Errors: any validation failure ([`WalkParams::validate`]); no feasible candidate.
pub fn plan(biped: &Biped, params: &WalkParams) -> Result<Pattern, GaitError> {
    plan_reusing(biped, params, None).map(|(pattern, _)| pattern)
}

/// [`plan`] taking the steady search's result when the caller has it for this walk
/// ([`crate::search::best_steady`] or an earlier call, the same bits as searching: the same
/// pattern), and returning it with the pattern (the highest-hip search plans the heights
/// where it bounded the steady steps). `Err` carries nothing of the steady search.
pub(crate) fn plan_reusing(
    biped: &Biped,
    params: &WalkParams,
    steady: Option<Found<2>>,
) -> Result<(Pattern, Found<2>), GaitError> {
    params.validate(biped)?;
    let plan = WalkPlan::new(biped, params)?;
    let (report, steady) = search(&plan, params, steady)?;
    Ok((Pattern::assemble(plan, params, report)?, steady))
}

/// The screening plan: [`plan`]'s steady steps (the same `(x_sd, x_ed)` search, so the same
/// hip, joint motion and margin over [`Pattern::steady_window`], to rounding: the start's and
/// stop's basis curves vanish there to ~1e-14 m) with the start and the stop left at centred
/// knots instead of searched, which is about 60 % of a plan's time. For figures of the steady
/// steps only (design-space screening, `walkspec_explore`): its search report holds the
/// steady window's margins only (the whole-walk, start and stop reports are empty, with no
/// samples), and the pattern is not a walk to simulate or report.
///
/// Errors: as [`plan`]'s steady search (validation, no feasible `(x_sd, x_ed)`).
pub fn plan_for_screening(biped: &Biped, params: &WalkParams) -> Result<Pattern, GaitError> {
    params.validate(biped)?;
    let plan = WalkPlan::new(biped, params)?;
    let report = crate::search::search_steady_only(&plan, params)?;
    Pattern::assemble(plan, params, report)
}

/// Validates `params` and builds the pattern with the given steady-step `x_sd`, `x_ed` [m]
/// (no search of them; the start's and the stop's knots are still searched).
///
/// Errors: validation; `x_sd` or `x_ed` outside `(0, D_s)`; a leg out of reach (or
/// stretched) or no ZMP at some sample time of the steady steps ([`GaitError::Infeasible`]);
/// no feasible start or stop ([`GaitError::NoFeasibleTransition`]).
pub fn plan_with(
    biped: &Biped,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
) -> Result<Pattern, GaitError> {
    params.validate(biped)?;
    check_offsets(params, x_sd, x_ed)?;
    let plan = WalkPlan::new(biped, params)?;
    let report = evaluate(&plan, params, x_sd, x_ed)?;
    Pattern::assemble(plan, params, report)
}

/// [m] The margin of the steady steps under the walk's rule (`search.rule`) for the given
/// `x_sd`, `x_ed` [m]: the objective the `(x_sd, x_ed)` search maximises (eq. 5), for
/// mapping its surface or checking the search against a brute-force grid. The start and
/// the stop do not enter (the hip is periodic over the steady window whatever they are).
///
/// Errors: validation; `x_sd` or `x_ed` outside `(0, D_s)`; a leg out of reach, a knee
/// bent less than `search.min_knee_bend`, or no ZMP at a sample of the steady window.
pub fn steady_margin(
    biped: &Biped,
    params: &WalkParams,
    x_sd: f64,
    x_ed: f64,
) -> Result<MarginReport, GaitError> {
    params.validate(biped)?;
    check_offsets(params, x_sd, x_ed)?;
    let plan = WalkPlan::new(biped, params)?;
    steady_report(&plan, params, x_sd, x_ed)
}

fn check_offsets(params: &WalkParams, x_sd: f64, x_ed: f64) -> Result<(), GaitError> {
    for (name, v) in [("x_sd", x_sd), ("x_ed", x_ed)] {
        if !(v.is_finite() && v > 0.0 && v < params.step_length) {
            return Err(GaitError::invalid(
                name,
                v,
                format!("finite and in (0, D_s = {}) m", params.step_length),
            ));
        }
    }
    Ok(())
}

impl Pattern {
    /// The pattern of a searched `report`: its hip baked into one curve per coordinate.
    fn assemble(
        plan: WalkPlan,
        params: &WalkParams,
        report: SearchReport,
    ) -> Result<Pattern, GaitError> {
        let hip = plan.bake(&report.hip.coefficients())?;
        Ok(Pattern {
            plan,
            params: params.clone(),
            report,
            hip,
        })
    }

    /// State at time `t` [s]: continuous (C2) in `t`, no allocation. Before 0 and after
    /// [`Pattern::duration`] it holds the standing pose at rest.
    ///
    /// If the legs could not reach at `t` (impossible at the sample times, which the plan
    /// checked; between them only for a leg within ~1e-5 rad of straight), the hip-ankle
    /// vector is shortened to just within reach for that leg.
    pub fn eval(&self, t: f64) -> PatternState {
        self.eval_with_body(t).0
    }

    /// [`Pattern::eval`] and [`Pattern::body`] at the same `t` [s], the body evaluated once
    /// (the same bits as the two calls).
    pub fn eval_with_body(&self, t: f64) -> (PatternState, BodyMotion) {
        let b = self.plan.body(&self.hip, t);
        let k = match kin_of(&self.plan.biped, &b.hip, &b.right, &b.left) {
            Ok(k) => k,
            Err(_) => self.plan.kin_within_reach(&b.hip, &b.right, &b.left),
        };
        let state = PatternState {
            q: k.q,
            v: k.v,
            a: k.a,
            phase: b.phase,
            contacts: b.contacts,
        };
        (state, body_motion(&b))
    }

    /// The hip and ankle motions at `t` [s] (see [`BodyMotion`]); outside `[0, duration]`
    /// the standing poses at rest.
    pub fn body(&self, t: f64) -> BodyMotion {
        body_motion(&self.plan.body(&self.hip, t))
    }

    /// The walking phase at `t` [s]: [`Pattern::body`]'s `phase`, from the timeline alone
    /// (no hip or ankle curve is evaluated).
    pub fn phase(&self, t: f64) -> Phase {
        self.plan.timeline.contacts(t).1
    }

    /// [s] Total duration: standing, hip start, `steps` steps, hip stop, standing.
    pub fn duration(&self) -> f64 {
        self.plan.timeline.duration
    }

    /// `(start, end)` [s] of the steady steps: steps 1 to N-2 rounded down to whole two-step
    /// cycles (`2 T_c` each), so both legs swing equally; excludes the start and the stop.
    pub fn steady_window(&self) -> (f64, f64) {
        self.plan.timeline.steady_window()
    }

    /// `(first toe-off start, last foot flat)` [s]: the span of the steps.
    pub fn walking_window(&self) -> (f64, f64) {
        (self.plan.timeline.t0, self.plan.timeline.t_f)
    }

    /// [s] Start of step `k` (0-based; `k = steps` gives the end of the last step): the
    /// paper's `k T_c`, where step k's swing foot (the right for even k, the left for odd k,
    /// ankle from `k D_s` to `(k+2) D_s`) starts its toe pivot. Step 0 starts after the
    /// standing time and one step period of hip start-up: `stand + T_c`.
    pub fn step_time(&self, k: usize) -> f64 {
        self.plan.timeline.t0 + k as f64 * self.plan.timeline.tc
    }

    /// The search's result (or the margins of the given `(x_sd, x_ed)` for [`plan_with`]).
    pub fn search(&self) -> &SearchReport {
        &self.report
    }

    /// The walking parameters.
    pub fn params(&self) -> &WalkParams {
        &self.params
    }

    /// The robot the pattern was planned for.
    pub fn biped(&self) -> &Biped {
        &self.plan.biped
    }

    /// [m] The chosen `(x_sd, x_ed)`.
    pub fn hip_offsets(&self) -> (f64, f64) {
        (self.report.x_sd, self.report.x_ed)
    }

    /// [m] Every chosen hip-x parameter: `(x_sd, x_ed)` and the start's and stop's knots.
    pub fn hip_params(&self) -> HipParams {
        self.report.hip
    }

    /// The heel-toe timing of the walk (`WalkParams::heel_toe`, default resolved).
    pub fn heel_toe(&self) -> HeelToe {
        self.params.heel_toe()
    }

    /// [s] The planned contact events of both feet in time order: heel strikes, foot flats,
    /// heel lifts and toe-offs of every step (with flat feet, `q_b = q_f = 0`, only the
    /// touch-downs and lift-offs of the whole sole).
    pub fn contact_events(&self) -> Vec<ContactEvent> {
        self.plan.timeline.events()
    }

    /// Each swing's clearance over the walk's ground (the terrain, or level ground): the
    /// smallest vertical gap between the sole and the ground in the air, and between the
    /// sole and the ground's edges it passes over (stair noses, ramp kinks). The plan
    /// rejects a walk whose sole dips below the ground at a sample time; this scan is finer
    /// (every 0.5 ms of each airborne phase).
    pub fn swing_clearance(&self) -> Vec<SwingClearance> {
        crate::feasible::swing_clearances(&self.plan, &self.params.terrain)
    }

    /// Samples at the walk's sample rate with the ZMP of `biped` (normally the planning
    /// robot, [`Pattern::biped`]), the support interval under the walk's rule
    /// (`search.rule`) and the signed margins under both rules.
    pub fn sample(&self, biped: &Biped) -> Trajectory {
        let c = self.report.hip.coefficients();
        let rule = self.params.search.rule;
        let samples = sample_times(&self.plan.timeline, self.params.sample_rate)
            .map(|t| {
                let f = self.plan.frame(t);
                let k = match f.kin(&self.plan.biped, &c) {
                    Ok(k) => k,
                    Err(_) => self.plan.kin_within_reach(&f.hip(&c), &f.right, &f.left),
                };
                let zmp = zmp_of(biped, f.line, &k).unwrap_or(f64::NAN);
                let support = f.support(rule).expect("a foot always touches");
                let sole = f
                    .support(SupportRule::SoleHull)
                    .expect("a foot always touches");
                let pivot = f
                    .support(SupportRule::PivotAware)
                    .expect("a foot always touches");
                TrajectorySample {
                    t,
                    phase: f.phase,
                    contacts: f.contacts,
                    q: k.q,
                    v: k.v,
                    a: k.a,
                    zmp_x: zmp,
                    support,
                    margin: signed_margin(zmp, support),
                    margin_sole_hull: signed_margin(zmp, sole),
                    margin_pivot_aware: signed_margin(zmp, pivot),
                }
            })
            .collect();
        Trajectory { samples }
    }
}

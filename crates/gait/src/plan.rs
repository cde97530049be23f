//! The IK-independent parts of a walk: the clock, both feet, the hip height (eq. 4) and the
//! hip x (eq. 5) as a linear function of `(x_sd, x_ed)`; and the per-time evaluation shared
//! by the search, [`crate::Pattern::eval`] and [`crate::Pattern::sample`].

use walkspec_model::{
    Biped, LegChain, LinkState, ModelError, Motion2, NLINKS, NQ, Pose2, Side, leg_chain, leg_ik,
    link_states, whole_body_state, within_reach,
};
use walkspec_spline::CubicSpline;
use walkspec_zmp::{
    FootContact, SupportRule, support_interval_from_points, zmp_on_line_from_states,
    zmp_x_from_states,
};

use crate::foot::{SwingShape, still};
use crate::hip::{HipCurve, Ramp, StepKnots};
use crate::terrain::{Foothold, footholds, hip_ground, support_line, swing_ends};
use crate::timeline::{FootPhase, Phase, Timeline};
use crate::{GaitError, WalkParams};

/// Everything about a walk that does not depend on `(x_sd, x_ed)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct WalkPlan {
    pub(crate) biped: Biped,
    pub(crate) timeline: Timeline,
    pub(crate) swing: SwingShape,
    /// z_h(t) = Z0 + z_start Z1 + z_stop Z2, eq. (4) with the standing heights of the start
    /// and the stop, at rest at both ends.
    pub(crate) hip_z: [HipCurve; HIP_Z_BASIS],
    /// x_h(t) = sum_j c_j B_j(t) with `c = HipParams::coefficients()`, eq. (5) and the start
    /// and stop, at rest at both ends.
    pub(crate) hip_x: [HipCurve; HIP_BASIS],
    /// Whether the curves of `hip_z` (`hip_x`) share one grid ([`HipCurve::same_grid`]),
    /// so that a frame locates its time once for all of them.
    pub(crate) shared_grid: [bool; 2],
    /// The trunk's planned pitch (`trunk_pitch`, `trunk_sway`).
    pub(crate) trunk: Trunk,
    /// The walk on terrain (`None`: level ground at z = 0, the paper's walk).
    pub(crate) ground: Option<GroundPlan>,
}

/// What terrain adds to a walk's plan (see `crate::terrain`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GroundPlan {
    /// Every foot place `0..=steps + 1`.
    pub(crate) holds: Vec<Foothold>,
    /// Each step's own swing.
    pub(crate) swings: Vec<SwingShape>,
    /// [m] The ground height the hip heights are measured from, a function of time [s].
    pub(crate) hip_ground: CubicSpline,
}

/// The trunk's planned pitch [rad]: `phi(t) = trunk_pitch + trunk_sway w(t) sin(2 pi (t -
/// t0) / T_c)`, one oscillation per step (each step the same, as the hip's eq. 5 motion),
/// faded in over the hip's start ramp `[t_a, t0]` and out over its stop ramp `[t_f, t_b]` by
/// `w`, the quintic smoothstep `10 u^3 - 15 u^4 + 6 u^5` (0 with zero rate and acceleration
/// at rest, 1 with zero rate and acceleration at the walk's ends): the pitch is C2 and at
/// rest (`trunk_pitch`, zero rates) while standing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Trunk {
    /// [rad] Constant pitch, `trunk_pitch`.
    pitch: f64,
    /// [rad] Oscillation amplitude, `trunk_sway`.
    sway: f64,
    /// [s] Fade-in window `[t_a, t0]`, steps from `t0` with period `tc`, fade-out `[t_f, t_b]`.
    t_a: f64,
    t0: f64,
    tc: f64,
    t_f: f64,
    t_b: f64,
}

impl Trunk {
    pub(crate) fn new(p: &WalkParams, tl: &Timeline) -> Trunk {
        Trunk {
            pitch: p.trunk_pitch,
            sway: p.trunk_sway,
            t_a: tl.t_a,
            t0: tl.t0,
            tc: tl.tc,
            t_f: tl.t_f,
            t_b: tl.t_b,
        }
    }

    /// [rad, rad/s, rad/s^2] The pitch and its rates at `t` [s] (exactly `(trunk_pitch, 0,
    /// 0)` without sway).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> (f64, f64, f64) {
        if self.sway == 0.0 || t <= self.t_a || t >= self.t_b {
            return (self.pitch, 0.0, 0.0);
        }
        // The fade w(t) and its rates.
        let smooth = |u: f64| {
            let u2 = u * u;
            (
                u2 * u * (10.0 - 15.0 * u + 6.0 * u2),
                30.0 * u2 * (1.0 - u) * (1.0 - u),
                60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
            )
        };
        let (w, wd, wdd) = if t < self.t0 {
            let l = self.t0 - self.t_a;
            let (s, sd, sdd) = smooth((t - self.t_a) / l);
            (s, sd / l, sdd / (l * l))
        } else if t > self.t_f {
            let l = self.t_b - self.t_f;
            let (s, sd, sdd) = smooth((self.t_b - t) / l);
            (s, -sd / l, sdd / (l * l))
        } else {
            (1.0, 0.0, 0.0)
        };
        let om = 2.0 * std::f64::consts::PI / self.tc;
        let (sn, cs) = (om * (t - self.t0)).sin_cos();
        let a = self.sway;
        (
            self.pitch + a * w * sn,
            a * (wd * sn + w * om * cs),
            a * (wdd * sn + 2.0 * wd * om * cs - w * om * om * sn),
        )
    }
}

/// Inner hip-x knots of each transition (the start's ramp and the stop's).
pub const TRANSITION_KNOTS: usize = 4;

/// [s] The hip-x knot times of a transition's ramp, in time order: for the start
/// `[t_a, solved, inner..., solved, t1]` over the start window `[t_a, t1]`; for the stop
/// `[t_n, solved, inner..., solved, t_b]` over `[t_n, t_b]`. They are denser toward the join
/// with the periodic steps (`1 - (1 - u)^1.5` of the window for equally spaced `u`), where
/// the run-up to walking speed (or the stop from it) happens.
pub(crate) fn ramp_knots(tl: &Timeline, start: bool) -> [f64; TRANSITION_KNOTS + 4] {
    let n = (TRANSITION_KNOTS + 3) as f64;
    let (t1, tn) = (tl.t0 + tl.td, tl.t0 + tl.steps as f64 * tl.tc);
    std::array::from_fn(|j| {
        let u = j as f64 / n;
        if start {
            tl.t_a + (t1 - tl.t_a) * (1.0 - (1.0 - u).powf(1.5))
        } else {
            tn + (tl.t_b - tn) * u.powf(1.5)
        }
    })
}

/// Index of the start's first hip-x basis spline (its rest knot; then its inner knots).
const START: usize = 3;
/// Index of the stop's first hip-x basis spline.
const STOP: usize = START + 1 + TRANSITION_KNOTS;

/// Number of hip-x basis splines: the fixed knots, x_sd, x_ed, and each transition's rest
/// knot and inner knots.
pub(crate) const HIP_BASIS: usize = 3 + 2 * (1 + TRANSITION_KNOTS);

/// Number of hip-z basis splines: the fixed knots and the start's and stop's standing heights.
pub(crate) const HIP_Z_BASIS: usize = 3;

/// Coefficients of the hip basis splines of one candidate: x and z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HipCoefficients {
    pub(crate) x: [f64; HIP_BASIS],
    pub(crate) z: [f64; HIP_Z_BASIS],
}

/// One transition of the walk (the start or the stop): its own hip knots.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Transition {
    /// [m] Hip x at rest, measured from the rear ankle (the right ankle's standing place for
    /// the start, the final rear ankle `N D_s` for the stop).
    pub rest_x: f64,
    /// [m] Hip x at the ramp's inner knots, from the same ankle, in time order. The start's
    /// ramp runs from the start of the hip's motion to the first single support, the stop's
    /// from the last heel strike to the hip at rest; its knots are denser toward the
    /// periodic steps, with the rest knot at the far end and a knot solved for the
    /// continuity conditions next to each end.
    pub knots_x: [f64; TRANSITION_KNOTS],
    /// [m] Hip height at rest, `<= H_hmin` (standing lower widens the legs' reach).
    pub rest_z: f64,
}

/// The hip-x parameters of a walk [m]: the paper's `(x_sd, x_ed)` of the steady steps
/// (eq. 5), and the start's and the stop's own knots.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HipParams {
    /// [m] x_sd: the hip behind the stance ankle at the start of single support.
    pub x_sd: f64,
    /// [m] x_ed: the hip ahead of the stance ankle at the end of single support.
    pub x_ed: f64,
    /// The start's knots.
    pub start: Transition,
    /// The stop's knots.
    pub stop: Transition,
}

impl HipParams {
    /// The parameters with start and stop knots at the middle between the feet and standing
    /// at `H_hmin = z` [m], before the transitions are searched.
    pub(crate) fn centred(x_sd: f64, x_ed: f64, ds: f64, z: f64) -> HipParams {
        let t = Transition {
            rest_x: 0.5 * ds,
            knots_x: [0.5 * ds; TRANSITION_KNOTS],
            rest_z: z,
        };
        HipParams {
            x_sd,
            x_ed,
            start: t,
            stop: t,
        }
    }

    /// Coefficients of the hip basis splines.
    #[inline]
    pub(crate) fn coefficients(&self) -> HipCoefficients {
        let mut x = [0.0; HIP_BASIS];
        x[0] = 1.0;
        x[1] = self.x_sd;
        x[2] = self.x_ed;
        for (base, t) in [(START, &self.start), (STOP, &self.stop)] {
            x[base] = t.rest_x;
            x[base + 1..base + 1 + TRANSITION_KNOTS].copy_from_slice(&t.knots_x);
        }
        HipCoefficients {
            x,
            z: [1.0, self.start.rest_z, self.stop.rest_z],
        }
    }
}

/// The IK-independent state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    pub(crate) t: f64,
    /// The hip-z basis functions' (value, rate, acceleration).
    pub(crate) hip_z: [(f64, f64, f64); HIP_Z_BASIS],
    /// The hip-x basis functions' (value, rate, acceleration).
    pub(crate) hip_x: [(f64, f64, f64); HIP_BASIS],
    pub(crate) right: Motion2,
    pub(crate) left: Motion2,
    pub(crate) contacts: [FootContact; 2],
    pub(crate) phase: Phase,
    /// Heel and toe x [m], `[heel_R, toe_R, heel_L, toe_L]`.
    pub(crate) points_x: [f64; 4],
    /// The trunk pitch's (value, rate, acceleration) [rad, rad/s, rad/s^2].
    pub(crate) pitch: (f64, f64, f64),
    /// [1] `(sin, cos)` of the right and the left foot's pitch (candidates do not move the
    /// feet, so the search's link states need no trigonometry: [`Frame::quick`]).
    pub(crate) foot_sc: [(f64, f64); 2],
    /// The support line `(point, unit direction)` [m, -] the ZMP is taken on, on terrain
    /// only (`None`: level ground at z = 0).
    pub(crate) line: Option<([f64; 2], [f64; 2])>,
}

/// The joint kinematics of a hip motion and two ankle motions (each leg's inverse
/// kinematics).
#[inline]
pub(crate) fn kin_of(
    biped: &Biped,
    hip: &Motion2,
    right: &Motion2,
    left: &Motion2,
) -> Result<Kin, (Side, ModelError)> {
    let r = leg_ik(biped, hip, right).map_err(|e| (Side::Right, e))?;
    let l = leg_ik(biped, hip, left).map_err(|e| (Side::Left, e))?;
    let (q, v, a) = whole_body_state(hip, &r, &l);
    Ok(Kin { q, v, a })
}

/// The walk's hip once the search has fixed its coefficients: one curve for x and one for
/// z (the basis combined, [`HipCurve::combination`]), so evaluating the pattern costs two
/// curve evaluations instead of the whole basis.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BakedHip {
    x: HipCurve,
    z: HipCurve,
}

/// The planned bodies at one time from a [`BakedHip`]: hip, ankles, contacts and phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Body {
    pub(crate) hip: Motion2,
    pub(crate) right: Motion2,
    pub(crate) left: Motion2,
    pub(crate) contacts: [FootContact; 2],
    pub(crate) phase: Phase,
}

/// Kinematics of one candidate at one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kin {
    pub(crate) q: [f64; NQ],
    pub(crate) v: [f64; NQ],
    pub(crate) a: [f64; NQ],
}

impl WalkPlan {
    /// Builds the feet and hip splines (fields already validated).
    pub(crate) fn new(biped: &Biped, p: &WalkParams) -> Result<Self, GaitError> {
        let tl = Timeline::new(p);
        let swing = SwingShape::new(biped, p)?;
        let n = p.steps;
        let (tc, td, ds) = (tl.tc, tl.td, tl.ds);
        // Eq. (4): H_hmin at kT_c + T_d/2, H_hmax at kT_c + (T_c + T_d)/2, periodic from the
        // first H_hmin knot (z1) to the last (zn); the start and the stop stand at heights of
        // their own (z_h = Z0 + z_start Z1 + z_stop Z2), their ramps joined to the periodic
        // piece with equal value, slope and curvature (see `hip`).
        let z1 = tl.t0 + 0.5 * td;
        let zn = tl.t0 + n as f64 * tc + 0.5 * td;
        let zstart = [
            tl.t_a,
            tl.t_a + (z1 - tl.t_a) / 3.0,
            tl.t_a + 2.0 * (z1 - tl.t_a) / 3.0,
            z1,
        ];
        let zstop = [
            zn,
            zn + (tl.t_b - zn) / 3.0,
            zn + 2.0 * (tl.t_b - zn) / 3.0,
            tl.t_b,
        ];
        let zcurve = |j: usize| {
            let step: StepKnots = if j == 0 {
                vec![
                    (0.5 * td, p.hip_height_min),
                    (0.5 * (tc + td), p.hip_height_max),
                ]
            } else {
                vec![(0.5 * td, 0.0), (0.5 * (tc + td), 0.0)]
            };
            let rest_start = if j == 1 { 1.0 } else { 0.0 };
            let rest_stop = if j == 2 { 1.0 } else { 0.0 };
            HipCurve::new(
                &step,
                0.0,
                tl.t0,
                tc,
                Ramp {
                    knots: &zstart,
                    values: &[rest_start, 0.0, 0.0, 0.0],
                    free: &[1, 2],
                },
                Ramp {
                    knots: &zstop,
                    values: &[0.0, 0.0, 0.0, rest_stop],
                    free: &[1, 2],
                },
            )
        };
        let hip_z = [zcurve(0)?, zcurve(1)?, zcurve(2)?];
        // Eq. (5): (k+1)D_s - x_sd at kT_c + T_d, (k+1)D_s + x_ed at (k+1)T_c: periodic with
        // a drift of D_s per step from the first single support's start (t1) to the last
        // heel strike (tn); the start's and the stop's own knots (`HipParams`) in ramps
        // joined to it (see `hip` and `ramp_knots`), each with two knots solved for zero
        // acceleration at rest and the periodic curvature at the join.
        let start_knots = ramp_knots(&tl, true);
        let stop_knots = ramp_knots(&tl, false);
        let last = n as f64 * ds;
        let free = [1, TRANSITION_KNOTS + 2];
        let xcurve = |j: usize| {
            let (step, drift): (StepKnots, f64) = match j {
                0 => (vec![(0.0, 0.0), (td, ds)], ds),
                1 => (vec![(0.0, 0.0), (td, -1.0)], 0.0),
                2 => (vec![(0.0, 1.0), (td, 0.0)], 0.0),
                _ => (vec![(0.0, 0.0), (td, 0.0)], 0.0),
            };
            let mut sv = vec![0.0; TRANSITION_KNOTS + 4];
            let mut ev = vec![0.0; TRANSITION_KNOTS + 4];
            if j == START {
                sv[0] = 1.0;
            }
            if (START + 1..START + 1 + TRANSITION_KNOTS).contains(&j) {
                sv[2 + j - START - 1] = 1.0;
            }
            if j == 0 {
                for v in ev.iter_mut().skip(2).take(TRANSITION_KNOTS) {
                    *v = last;
                }
                ev[TRANSITION_KNOTS + 3] = last;
            }
            if j == STOP {
                ev[TRANSITION_KNOTS + 3] = 1.0;
            }
            if (STOP + 1..STOP + 1 + TRANSITION_KNOTS).contains(&j) {
                ev[2 + j - STOP - 1] = 1.0;
            }
            HipCurve::new(
                &step,
                drift,
                tl.t0,
                tc,
                Ramp {
                    knots: &start_knots,
                    values: &sv,
                    free: &free,
                },
                Ramp {
                    knots: &stop_knots,
                    values: &ev,
                    free: &free,
                },
            )
        };
        let mut hip_x = Vec::with_capacity(HIP_BASIS);
        for j in 0..HIP_BASIS {
            hip_x.push(xcurve(j)?);
        }
        let hip_x: [HipCurve; HIP_BASIS] = hip_x.try_into().expect("HIP_BASIS curves");
        let ground = if p.terrain.is_level() {
            None
        } else {
            let holds = footholds(biped, p);
            let swings = (0..n)
                .map(|k| SwingShape::between(biped, p, &swing_ends(p, &holds, k)))
                .collect::<Result<Vec<_>, _>>()?;
            let hip_ground = hip_ground(&tl, &holds)?;
            Some(GroundPlan {
                holds,
                swings,
                hip_ground,
            })
        };
        let shared = |c: &[HipCurve]| c.iter().all(|x| x.same_grid(&c[0]));
        Ok(WalkPlan {
            biped: *biped,
            timeline: tl,
            swing,
            shared_grid: [shared(&hip_z), shared(&hip_x)],
            hip_z,
            hip_x,
            trunk: Trunk::new(p, &tl),
            ground,
        })
    }

    /// [m] The ground height under the hip at `t` [s] (`hip_ground`; at rest outside
    /// `[t_a, t_b]`), `(value, rate, acceleration)`; zero on level ground.
    #[inline]
    fn hip_ground_at(&self, t: f64) -> Option<(f64, f64, f64)> {
        let g = self.ground.as_ref()?;
        let tl = &self.timeline;
        let (p, v, a) = g.hip_ground.eval(t.clamp(tl.t_a, tl.t_b));
        Some(if t <= tl.t_a || t >= tl.t_b {
            (p, 0.0, 0.0)
        } else {
            (p, v, a)
        })
    }

    /// The support line at `t` [s] on terrain (see `crate::terrain::support_line`).
    #[inline]
    fn line_at(&self, t: f64) -> Option<([f64; 2], [f64; 2])> {
        let g = self.ground.as_ref()?;
        let tl = &self.timeline;
        Some(support_line(
            &g.holds,
            [tl.place(Side::Right, t), tl.place(Side::Left, t)],
        ))
    }

    /// One foot's ankle motion (world) at time `t` [s].
    #[inline]
    fn ankle(&self, side: Side, t: f64) -> Motion2 {
        if let Some(g) = &self.ground {
            let idx = |x: f64| (x / self.timeline.ds).round() as usize;
            return match self.timeline.foot(side, t) {
                FootPhase::Still(x) => {
                    let a = g.holds[idx(x)].ankle;
                    still(a.x, a.z, a.pitch)
                }
                FootPhase::Swing { tau, x0 } => {
                    let mut m = g.swings[idx(x0)].ankle(tau);
                    m.pos.x += x0;
                    m
                }
            };
        }
        match self.timeline.foot(side, t) {
            FootPhase::Still(x) => still(x, self.biped.foot.ankle_height, 0.0),
            FootPhase::Swing { tau, x0 } => {
                let mut m = self.swing.ankle(tau);
                m.pos.x += x0;
                m
            }
        }
    }

    /// The IK-independent state at time `t` [s]. Outside `[t_a, t_b]` the hip holds its end
    /// position with zero rate and acceleration.
    #[inline]
    pub(crate) fn frame(&self, t: f64) -> Frame {
        let mut f = self.frame_without_points(t);
        let r = self.swing.heel_toe_x(&f.right);
        let l = self.swing.heel_toe_x(&f.left);
        f.points_x = [r[0], r[1], l[0], l[1]];
        f
    }

    /// A hip curve's `(value, rate, acceleration)` at `t` [s]: at rest (its end values, zero
    /// rates) outside `[t_a, t_b]`.
    #[inline]
    fn hip_curve_at(&self, curve: &HipCurve, t: f64) -> (f64, f64, f64) {
        let tl = &self.timeline;
        self.at_rest_outside(t, curve.eval(t.clamp(tl.t_a, tl.t_b)))
    }

    /// A hip curve's `(value, rate, acceleration)` evaluated at `t` [s] clamped to
    /// `[t_a, t_b]`, with zero rates outside that interval (at rest).
    #[inline]
    fn at_rest_outside(&self, t: f64, (p, v, a): (f64, f64, f64)) -> (f64, f64, f64) {
        let tl = &self.timeline;
        if t <= tl.t_a || t >= tl.t_b {
            (p, 0.0, 0.0)
        } else {
            (p, v, a)
        }
    }

    /// [`WalkPlan::hip_curve_at`] for each curve of a basis, `t` located once when the
    /// curves share a grid (`shared`): the same values, bit for bit.
    #[inline]
    pub(crate) fn hip_basis_at<const N: usize>(
        &self,
        curves: &[HipCurve; N],
        shared: bool,
        t: f64,
    ) -> [(f64, f64, f64); N] {
        if !shared {
            return curves.each_ref().map(|c| self.hip_curve_at(c, t));
        }
        let tl = &self.timeline;
        let at = curves[0].locate(t.clamp(tl.t_a, tl.t_b));
        curves
            .each_ref()
            .map(|c| self.at_rest_outside(t, c.eval_located(at)))
    }

    /// Both ankles' motions `[right, left]` at `t` [s]: [`Frame::right`] and [`Frame::left`]
    /// of [`WalkPlan::frame`] without the hip's basis (what the walk's checks need).
    #[inline]
    pub(crate) fn feet(&self, t: f64) -> [Motion2; 2] {
        [self.ankle(Side::Right, t), self.ankle(Side::Left, t)]
    }

    /// [m] Hip height at `t` [s] of the walk's own knots (standing at `H_hmin` [m]), what the
    /// reach check uses; on terrain over the local ground (`hip_ground`).
    #[inline]
    pub(crate) fn nominal_hip_z(&self, t: f64, h_hmin: f64) -> f64 {
        let at = |j: usize| self.hip_curve_at(&self.hip_z[j], t).0;
        let z = at(0) + h_hmin * (at(1) + at(2));
        match self.hip_ground_at(t) {
            Some(g) => z + g.0,
            None => z,
        }
    }

    /// As [`WalkPlan::frame`] but without the heel and toe points (`points_x` NaN).
    #[inline]
    pub(crate) fn frame_without_points(&self, t: f64) -> Frame {
        let tl = &self.timeline;
        let right = self.ankle(Side::Right, t);
        let left = self.ankle(Side::Left, t);
        let (contacts, phase) = tl.contacts(t);
        let mut hip_z = self.hip_basis_at(&self.hip_z, self.shared_grid[0], t);
        if let Some(g) = self.hip_ground_at(t) {
            hip_z[0] = (hip_z[0].0 + g.0, hip_z[0].1 + g.1, hip_z[0].2 + g.2);
        }
        Frame {
            t,
            hip_z,
            hip_x: self.hip_basis_at(&self.hip_x, self.shared_grid[1], t),
            right,
            left,
            contacts,
            phase,
            points_x: [f64::NAN; 4],
            pitch: self.trunk.at(t),
            foot_sc: [right.pos.pitch.sin_cos(), left.pos.pitch.sin_cos()],
            line: self.line_at(t),
        }
    }
}

impl Frame {
    /// Hip motion for the coefficients `c` ([`HipParams::coefficients`]).
    #[inline]
    pub(crate) fn hip(&self, c: &HipCoefficients) -> Motion2 {
        let combine = |basis: &[(f64, f64, f64)], coef: &[f64]| {
            basis
                .iter()
                .zip(coef)
                .fold((0.0, 0.0, 0.0), |(x, v, a), (b, cj)| {
                    (x + cj * b.0, v + cj * b.1, a + cj * b.2)
                })
        };
        hip_motion(
            combine(&self.hip_x, &c.x),
            combine(&self.hip_z, &c.z),
            self.pitch,
        )
    }

    /// [m] Hip height of the walk's own knots (standing at `H_hmin`), what the reach check
    /// uses ([`WalkPlan::nominal_hip_z`] without the frame).
    #[cfg(test)]
    pub(crate) fn nominal_hip_z(&self, h_hmin: f64) -> f64 {
        self.hip_z[0].0 + h_hmin * (self.hip_z[1].0 + self.hip_z[2].0)
    }

    /// Joint trajectories by leg IK of both legs for the hip-x coefficients `c`.
    #[inline]
    pub(crate) fn kin(
        &self,
        biped: &Biped,
        c: &HipCoefficients,
    ) -> Result<Kin, (Side, ModelError)> {
        kin_of(biped, &self.hip(c), &self.right, &self.left)
    }

    /// The search's view of candidate `c` at this frame, first half: its hip and both legs'
    /// chains ([`walkspec_model::leg_chain`]: no trigonometry), or the failing leg.
    #[inline]
    pub(crate) fn chains(
        &self,
        biped: &Biped,
        c: &HipCoefficients,
    ) -> Result<(Motion2, [LegChain; 2]), (Side, ModelError)> {
        let hip = self.hip(c);
        let r = leg_chain(biped, &hip, &self.right).map_err(|e| (Side::Right, e))?;
        let l = leg_chain(biped, &hip, &self.left).map_err(|e| (Side::Left, e))?;
        Ok((hip, [r, l]))
    }

    /// Second half: the ZMP x [m] (ground at z = 0) of the hip and chains of
    /// [`Frame::chains`], with no trigonometry but the trunk pitch's `sin_cos` (the feet's are
    /// the frame's). Equal to [`zmp_of`] of [`Frame::kin`] to rounding (a few ulp): the link
    /// pitches' sines and cosines come from the legs' geometry instead of `sin_cos` of the
    /// IK's `atan2` angles.
    /// Returns the ZMP x [m] and the vertical load `sum m_i (zdd_i + g)` [N] it divides by.
    #[inline]
    pub(crate) fn chain_zmp(
        &self,
        biped: &Biped,
        hip: &Motion2,
        legs: &[LegChain; 2],
    ) -> Result<(f64, f64), walkspec_zmp::ZmpError> {
        chain_zmp(
            biped,
            hip,
            [(&legs[0], &self.right), (&legs[1], &self.left)],
            self.foot_sc,
        )
    }

    /// Support interval [m] under `rule`.
    #[inline]
    pub(crate) fn support(&self, rule: SupportRule) -> Option<(f64, f64)> {
        support_interval_from_points(&self.points_x, self.contacts, rule)
    }
}

/// A moving link frame for [`chain_zmp`]: origin state, pitch rate and acceleration, and
/// the pitch's sine and cosine (the arithmetic of `walkspec_model`'s link frames).
struct ChainFrame {
    o: walkspec_model::PointState,
    w: f64,
    al: f64,
    s: f64,
    c: f64,
}

impl ChainFrame {
    #[inline(always)]
    fn point(&self, local: [f64; 2]) -> walkspec_model::PointState {
        let rx = self.c * local[0] + self.s * local[1];
        let rz = -self.s * local[0] + self.c * local[1];
        let w2 = self.w * self.w;
        walkspec_model::PointState {
            pos: [self.o.pos[0] + rx, self.o.pos[1] + rz],
            vel: [self.o.vel[0] + self.w * rz, self.o.vel[1] - self.w * rx],
            acc: [
                self.o.acc[0] + self.al * rz - w2 * rx,
                self.o.acc[1] - self.al * rx - w2 * rz,
            ],
        }
    }

    /// The ZMP sums of this link: `(m (zdd + g) x - m xdd z - I w', m (zdd + g))`, as
    /// `walkspec_zmp::zmp_x_from_states` adds them (ground at z = 0), of the link of mass
    /// `m` [kg], pitch inertia `i` [kg m^2] and centre of mass `com` (link frame) [m].
    #[inline(always)]
    fn zmp_terms(&self, com: [f64; 2], m: f64, i: f64, g: f64) -> (f64, f64) {
        let p = self.point(com);
        let fz = m * (p.acc[1] + g);
        (
            fz * p.pos[0] - m * p.acc[0] * (p.pos[1] - 0.0) - i * self.al,
            fz,
        )
    }
}

/// The ZMP x [m] (ground at z = 0) and the vertical load [N] from the hip motion, each leg's
/// chain and ankle motion, and the feet's `(sin, cos)` of pitch: `walkspec_zmp::
/// zmp_x_from_states` of the seven link states, summed in the same link order, without
/// building them (no trigonometry but the trunk's `sin_cos`). Errors as that function.
#[inline]
fn chain_zmp(
    b: &Biped,
    hip: &Motion2,
    legs: [(&LegChain, &Motion2); 2],
    foot_sc: [(f64, f64); 2],
) -> Result<(f64, f64), walkspec_zmp::ZmpError> {
    let g = b.gravity;
    let o = walkspec_model::PointState {
        pos: [hip.pos.x, hip.pos.z],
        vel: [hip.vel.x, hip.vel.z],
        acc: [hip.acc.x, hip.acc.z],
    };
    let (s0, c0) = hip.pos.pitch.sin_cos();
    let trunk = ChainFrame {
        o,
        w: hip.vel.pitch,
        al: hip.acc.pitch,
        s: s0,
        c: c0,
    };
    let (mut num, mut den) = (0.0, 0.0);
    let mut add = |(n, d): (f64, f64)| {
        den += d;
        num += n;
    };
    add(trunk.zmp_terms(b.trunk.com, b.trunk.mass, b.trunk.inertia, g));
    for ((ch, ankle), (sf, cf)) in legs.into_iter().zip(foot_sc) {
        let thigh = ChainFrame {
            o,
            w: ch.rate[0],
            al: ch.accel[0],
            s: ch.thigh.0,
            c: ch.thigh.1,
        };
        let shin = ChainFrame {
            o: thigh.point([0.0, -b.thigh.length]),
            w: ch.rate[1],
            al: ch.accel[1],
            s: ch.shin.0,
            c: ch.shin.1,
        };
        let foot = ChainFrame {
            o: shin.point([0.0, -b.shin.length]),
            w: ankle.vel.pitch,
            al: ankle.acc.pitch,
            s: sf,
            c: cf,
        };
        add(thigh.zmp_terms(b.thigh.com, b.thigh.mass, b.thigh.inertia, g));
        add(shin.zmp_terms(b.shin.com, b.shin.mass, b.shin.inertia, g));
        add(foot.zmp_terms(b.foot.com, b.foot.mass, b.foot.inertia, g));
    }
    walkspec_zmp::zmp_from_sums(num, den).map(|x| (x, den))
}

/// ZMP x [m] of a candidate's kinematics: on level ground at z = 0 (`line` `None`), else
/// the world x of the ZMP on the support line `(point, unit direction)` [m, -].
#[inline]
pub(crate) fn zmp_of(
    biped: &Biped,
    line: Option<([f64; 2], [f64; 2])>,
    k: &Kin,
) -> Result<f64, GaitError> {
    let states: [LinkState; NLINKS] = link_states(biped, &k.q, &k.v, &k.a);
    let zmp = match line {
        None => zmp_x_from_states(biped, &states, 0.0),
        Some((p, u)) => zmp_on_line_from_states(biped, &states, p, u).map(|c| c[0]),
    };
    zmp.map_err(|e| GaitError::Infeasible {
        x_sd: f64::NAN,
        x_ed: f64::NAN,
        time: f64::NAN,
        reason: e.to_string(),
    })
}

/// Sample times of a walk: `i / rate` for `i = 0..=floor(duration * rate)`.
pub(crate) fn sample_times(tl: &Timeline, rate: f64) -> impl Iterator<Item = f64> + '_ {
    let n = (tl.duration * rate + 1e-9).floor() as usize;
    (0..=n).map(move |i| i as f64 / rate)
}

impl WalkPlan {
    /// Fallback kinematics for a time where a leg cannot reach (see [`crate::Pattern::eval`]):
    /// that leg's ankle target is pulled toward the hip to just within reach.
    pub(crate) fn kin_within_reach(&self, hip: &Motion2, right: &Motion2, left: &Motion2) -> Kin {
        let b = &self.biped;
        let pull = |a: &Motion2| within_reach(b, hip, a);
        kin_of(b, hip, &pull(right), &pull(left)).unwrap_or(Kin {
            q: [
                hip.pos.x,
                hip.pos.z,
                hip.pos.pitch,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            v: [0.0; NQ],
            a: [0.0; NQ],
        })
    }

    /// The hip of coefficients `c` as one curve per coordinate.
    pub(crate) fn bake(&self, c: &HipCoefficients) -> Result<BakedHip, GaitError> {
        let x: Vec<(f64, &HipCurve)> = c.x.iter().copied().zip(&self.hip_x).collect();
        let z: Vec<(f64, &HipCurve)> = c.z.iter().copied().zip(&self.hip_z).collect();
        Ok(BakedHip {
            x: HipCurve::combination(&x)?,
            z: HipCurve::combination(&z)?,
        })
    }

    /// The planned bodies at `t` [s] with the baked hip (at rest outside `[t_a, t_b]`),
    /// equal to [`WalkPlan::frame_without_points`] with [`Frame::hip`] to rounding.
    #[inline]
    pub(crate) fn body(&self, hip: &BakedHip, t: f64) -> Body {
        let (contacts, phase) = self.timeline.contacts(t);
        let mut z = self.hip_curve_at(&hip.z, t);
        if let Some(g) = self.hip_ground_at(t) {
            z = (z.0 + g.0, z.1 + g.1, z.2 + g.2);
        }
        Body {
            hip: hip_motion(self.hip_curve_at(&hip.x, t), z, self.trunk.at(t)),
            right: self.ankle(Side::Right, t),
            left: self.ankle(Side::Left, t),
            contacts,
            phase,
        }
    }
}

/// The hip motion of `x`, `z` and the trunk `pitch`, each given as `(value, rate,
/// acceleration)` [m, m/s, m/s^2; rad, rad/s, rad/s^2].
#[inline]
fn hip_motion(x: (f64, f64, f64), z: (f64, f64, f64), pitch: (f64, f64, f64)) -> Motion2 {
    let pose = |x: f64, z: f64, pitch: f64| Pose2 { x, z, pitch };
    Motion2 {
        pos: pose(x.0, z.0, pitch.0),
        vel: pose(x.1, z.1, pitch.1),
        acc: pose(x.2, z.2, pitch.2),
    }
}

/// Why a leg's inverse kinematics failed, in words.
pub(crate) fn leg_failure(side: Side, e: &ModelError) -> String {
    let side = match side {
        Side::Right => "right",
        Side::Left => "left",
    };
    match e {
        ModelError::Unreachable {
            distance,
            min_reach,
            max_reach,
            ..
        } => format!(
            "the {side} leg cannot reach its ankle: hip-ankle distance {distance:.6} m outside [{min_reach}, {max_reach}] m"
        ),
        ModelError::Singular { distance } => format!(
            "the {side} leg is stretched straight (hip-ankle distance {distance:.6} m, knee bend below ~2e-5 rad)"
        ),
        other => format!("{side} leg: {other}"),
    }
}

#[cfg(test)]
mod trunk_tests {
    use super::*;

    fn walk(pitch: f64, sway: f64) -> WalkParams {
        WalkParams {
            trunk_pitch: pitch,
            trunk_sway: sway,
            ..WalkParams::huang1999()
        }
    }

    /// With the same hip point and ankles, inclining the trunk by phi turns every hip joint
    /// angle by -phi (the thigh keeps its world pitch) and leaves knees and ankles as they
    /// are: the joint angles are relative to the inclined trunk.
    #[test]
    fn hip_angles_shift_by_the_incline_where_the_legs_are_unchanged() {
        let b = Biped::huang1999();
        let phi = 0.2;
        let (upright, leaning) = (
            WalkPlan::new(&b, &walk(0.0, 0.0)).unwrap(),
            WalkPlan::new(&b, &walk(phi, 0.0)).unwrap(),
        );
        let c = HipParams::centred(0.1, 0.1, 0.5, 0.74).coefficients();
        let tl = upright.timeline;
        let mut t = 0.0;
        while t < tl.duration {
            let (k0, k1) = (
                upright.frame(t).kin(&b, &c).unwrap(),
                leaning.frame(t).kin(&b, &c).unwrap(),
            );
            assert_eq!((k1.q[2], k1.v[2], k1.a[2]), (phi, 0.0, 0.0), "t {t}");
            assert_eq!((k0.q[2], k0.v[2], k0.a[2]), (0.0, 0.0, 0.0), "t {t}");
            for hip in [3, 6] {
                assert!((k1.q[hip] - (k0.q[hip] - phi)).abs() < 1e-12, "t {t}");
                assert!((k1.v[hip] - k0.v[hip]).abs() < 1e-9, "t {t}");
                assert!((k1.a[hip] - k0.a[hip]).abs() < 1e-9, "t {t}");
            }
            for j in [0, 1, 4, 5, 7, 8] {
                assert!((k1.q[j] - k0.q[j]).abs() < 1e-12, "t {t} q[{j}]");
            }
            t += 0.05;
        }
    }

    /// Standing still (all rates zero) the ZMP is the centre of mass: inclining the trunk
    /// moves it by the trunk's mass share times its centre of mass's move,
    /// `m_0 (c_x (cos phi - 1) + c_z sin phi) / M` (the trunk's centre of mass `(c_x, c_z)`
    /// in its frame, turned by phi toward +x).
    #[test]
    fn the_zmp_moves_with_the_trunk_centre_of_mass_at_a_standing_pose() {
        let b = Biped::huang1999();
        let c = HipParams::centred(0.1, 0.1, 0.5, 0.74).coefficients();
        let t = 0.2; // standing: before t_a = 0.5 s
        let zmp = |phi: f64| {
            let plan = WalkPlan::new(&b, &walk(phi, 0.0)).unwrap();
            let k = plan.frame(t).kin(&b, &c).unwrap();
            assert!(k.v.iter().chain(&k.a).all(|x| *x == 0.0));
            zmp_of(&b, None, &k).unwrap()
        };
        let z0 = zmp(0.0);
        let [cx, cz] = b.trunk.com;
        for phi in [-0.3_f64, 0.1, 0.25] {
            let hand = b.trunk.mass * (cx * (phi.cos() - 1.0) + cz * phi.sin()) / b.total_mass();
            let moved = zmp(phi) - z0;
            assert!((moved - hand).abs() < 1e-12, "phi {phi}: {moved} vs {hand}");
            assert!(hand.abs() > 1e-3, "a visible move");
        }
    }

    /// The sway: `trunk_pitch` while standing, rates the derivatives of the pitch (central
    /// differences), continuous through the fade's ends, the full oscillation between them.
    #[test]
    fn sway_is_c2_and_at_rest_while_standing() {
        let b = Biped::huang1999();
        let (p0, a) = (0.1, 0.05);
        let plan = WalkPlan::new(&b, &walk(p0, a)).unwrap();
        let tr = plan.trunk;
        let tl = plan.timeline;
        assert_eq!(tr.at(0.0), (p0, 0.0, 0.0));
        assert_eq!(tr.at(tl.t_a), (p0, 0.0, 0.0));
        assert_eq!(tr.at(tl.t_b), (p0, 0.0, 0.0));
        assert_eq!(tr.at(tl.duration), (p0, 0.0, 0.0));
        let h = 1e-5;
        let mut t = tl.t_a + 1e-3;
        while t < tl.t_b {
            let (p, v, acc) = tr.at(t);
            let (pm, vm, _) = tr.at(t - h);
            let (pp, vp, _) = tr.at(t + h);
            assert!((v - (pp - pm) / (2.0 * h)).abs() < 1e-7, "t {t}: rate");
            assert!(
                (acc - (vp - vm) / (2.0 * h)).abs() < 1e-5,
                "t {t}: acceleration"
            );
            assert!((p - p0).abs() <= a + 1e-15, "t {t}");
            t += 0.0137;
        }
        // Continuity of value, rate and acceleration at the fade's ends.
        for edge in [tl.t_a, tl.t0, tl.t_f, tl.t_b] {
            let (l, r) = (tr.at(edge - 1e-9), tr.at(edge + 1e-9));
            assert!(
                (l.0 - r.0).abs() < 1e-9 && (l.1 - r.1).abs() < 1e-7,
                "{edge}"
            );
            assert!((l.2 - r.2).abs() < 1e-5, "{edge}: {l:?} {r:?}");
        }
        // Between the fades: the full sine, a quarter period after a step's start.
        let (p, _, _) = tr.at(tl.t0 + 1.25 * tl.tc);
        assert!((p - (p0 + a)).abs() < 1e-12);
    }
}

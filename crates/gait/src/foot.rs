//! Foot trajectories, eqs. (1)-(3): one swing's shape, shared by every step on level ground.
//!
//! Local time `tau` [s] runs from the step's start (`k T_c`) to the end of the heel pivot;
//! positions are relative to the swing's start ankle x (`k D_s`). The toe pivot starts at
//! `T_s` and the heel pivot ends at `T_e` after heel strike: `(T_s, T_e) = (0, T_d)` for the
//! paper's simultaneous pivots, `(T_f, T_f)` for the sequential heel-toe timing.
//! - The foot pitch `theta(tau)` is one C2 cubic spline through `0` (flat, `tau = T_s`),
//!   `+q_b` (lift-off, `T_d`), `-q_f` (heel strike, `T_c`) and `0` (flat, `T_c + T_e`), with
//!   zero rate and zero acceleration at both flat ends (two extra free knots); in sequence
//!   also through `0` at the apex `T_o` (level foot at the highest point).
//! - During the toe pivot `[T_s, T_d]` the ankle is derived from the pitch so the toe stays
//!   exactly at `(l_af, 0)`; during the heel pivot `[T_c, T_c + T_e]` so the heel stays at
//!   `(2 D_s - l_ab, 0)`. At `T_d` and `T_c` this gives eqs. (2)-(3)'s breakpoints exactly.
//! - In the air `[T_d, T_c]` the ankle x and z are C2 cubic splines through the lift-off
//!   point, the apex `(L_ao, H_ao)` at `T_o` and the landing point, with the slope and the
//!   curvature at both ends equal to those of the pivots (two extra free knots each), so
//!   position, velocity and acceleration are continuous at lift-off and landing.

use walkspec_model::{Biped, Motion2, Pose2};
use walkspec_spline::CubicSpline;

use crate::curve::{
    Condition, EndState, spline_with_conditions, spline_with_ends, third_derivative,
};
use crate::{GaitError, HeelToe, WalkParams};

/// One swing's trajectory shape (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SwingShape {
    tc: f64,
    td: f64,
    /// [s] Start of the toe pivot (local time).
    toe_start: f64,
    /// [s] End of the heel pivot (local time).
    heel_end: f64,
    pitch: CubicSpline,
    air_x: CubicSpline,
    air_z: CubicSpline,
    /// Toe point `(l_af, -l_an)` and heel point `(-l_ab, -l_an)` in the foot frame [m].
    toe: [f64; 2],
    heel: [f64; 2],
    /// The still ankle poses before and after the swing [m, rad] (x relative to the swing's
    /// start).
    start: Pose2,
    end: Pose2,
    /// The toe's and the heel's ground points held by the pivots [m].
    toe_pivot: [f64; 2],
    heel_pivot: [f64; 2],
}

/// Where one swing starts and ends [m, rad], x relative to the swing's start `k D_s`:
/// the still ankle poses, the toe's and the heel's ground points the pivots hold, and the
/// ankle height at the apex.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SwingEnds {
    pub(crate) start: Pose2,
    pub(crate) end: Pose2,
    pub(crate) toe_pivot: [f64; 2],
    pub(crate) heel_pivot: [f64; 2],
    pub(crate) apex_z: f64,
    /// The ground's edges `(x, z)` [m] the swing passes over (x relative to the swing's
    /// start; empty on level ground): the toe rises past each one's height before it
    /// reaches it, the heel comes down only beyond it (see [`EDGE_CLEARANCE`]).
    pub(crate) edges: Vec<[f64; 2]>,
    /// The last riser's edge `(x, z)` [m] (x relative to the swing's start) between the
    /// start place's heel and the landing heel, if any: the stair nose the landing heel
    /// comes down past (see `landing_x_via`).
    pub(crate) landing_nose: Option<[f64; 2]>,
}

/// [m] The swing's toe is at least this above an edge ahead of it by the time it is this
/// close to it (horizontally), and the landing heel this far beyond an edge behind it
/// before it comes down to this above it: where the plain swing would come closer, the
/// ankle's x gets a via knot at that time.
pub(crate) const EDGE_CLEARANCE: f64 = 0.02;

impl SwingEnds {
    /// Level ground at z = 0: the ankle from `(0, l_an)` to `(2 D_s, l_an)`, flat.
    pub(crate) fn level(biped: &Biped, params: &WalkParams) -> SwingEnds {
        let stride = 2.0 * params.step_length;
        let (toe, heel) = (biped.toe_point(), biped.heel_point());
        let flat = |x: f64| Pose2 {
            x,
            z: -toe[1],
            pitch: 0.0,
        };
        SwingEnds {
            start: flat(0.0),
            end: flat(stride),
            toe_pivot: [toe[0], 0.0],
            heel_pivot: [stride + heel[0], 0.0],
            apex_z: params.apex_height,
            edges: Vec::new(),
            landing_nose: None,
        }
    }
}

/// World offset `R(th) p` [m] and its first and second derivatives with respect to `th`.
#[inline]
fn rotated(th: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = th.sin_cos();
    [p[0] * c + p[1] * s, -p[0] * s + p[1] * c]
}

/// Ankle motion keeping the foot point `p` (foot frame) fixed at world `pivot` [m] while the
/// foot pitch moves with `(th, thd, thdd)` [rad, rad/s, rad/s^2]: `ankle = pivot - R(th) p`.
#[inline]
fn pivot_ankle(pivot: [f64; 2], p: [f64; 2], th: f64, thd: f64, thdd: f64) -> Motion2 {
    let w = rotated(th, p);
    // d/dt R(th) p = thd (w_z, -w_x); d2/dt2 = thdd (w_z, -w_x) - thd^2 (w_x, w_z).
    Motion2 {
        pos: Pose2 {
            x: pivot[0] - w[0],
            z: pivot[1] - w[1],
            pitch: th,
        },
        vel: Pose2 {
            x: -thd * w[1],
            z: thd * w[0],
            pitch: thd,
        },
        acc: Pose2 {
            x: -(thdd * w[1] - thd * thd * w[0]),
            z: -(-thdd * w[0] - thd * thd * w[1]),
            pitch: thdd,
        },
    }
}

impl SwingShape {
    /// Builds the swing of `params` for `biped`'s foot (fields already validated).
    pub(crate) fn new(biped: &Biped, params: &WalkParams) -> Result<Self, GaitError> {
        Self::between(biped, params, &SwingEnds::level(biped, params))
    }

    /// Builds one swing between the still poses of `ends` (on level ground
    /// [`SwingEnds::level`]; on terrain each step has its own). The pitch goes from the start
    /// pose's to `+q_b` more at lift-off, to `q_f` less than the end pose's at heel strike and
    /// to the end pose's (in sequence through their mean at the apex); the apex ankle height
    /// is `ends.apex_z`.
    pub(crate) fn between(
        biped: &Biped,
        params: &WalkParams,
        ends: &SwingEnds,
    ) -> Result<Self, GaitError> {
        let tc = params.step_period;
        let td = params.double_support;
        let toe = biped.toe_point();
        let heel = biped.heel_point();
        let heel_toe = params.heel_toe();
        let (toe_start, heel_end) = heel_toe.pivot_times(tc, td);
        let (p0, p1) = (ends.start.pitch, ends.end.pitch);
        // In sequence the pivots are shorter and turn the foot faster; the foot is then held
        // level at the swing's apex (the paper sets no pitch there), else the heel of a low
        // swing grazes the ground before landing.
        let pitch = match heel_toe {
            HeelToe::Simultaneous => spline_with_ends(
                &[toe_start, td, tc, heel_end],
                &[
                    p0,
                    p0 + params.lift_off_slope,
                    p1 - params.landing_slope,
                    p1,
                ],
                EndState::REST,
                EndState::REST,
            )?,
            HeelToe::Sequential { .. } => spline_with_ends(
                &[toe_start, td, params.apex_time, tc, heel_end],
                &[
                    p0,
                    p0 + params.lift_off_slope,
                    0.5 * (p0 + p1),
                    p1 - params.landing_slope,
                    p1,
                ],
                EndState::REST,
                EndState::REST,
            )?,
        };
        let (th, thd, thdd) = pitch.eval(td);
        let lift = pivot_ankle(ends.toe_pivot, toe, th, thd, thdd);
        let (th, thd, thdd) = pitch.eval(tc);
        let land = pivot_ankle(ends.heel_pivot, heel, th, thd, thdd);
        let to = params.apex_time;
        // The ankle x through lift-off, the apex and landing, and the landing via `(t, x)`
        // if any (between the apex and landing).
        let build_x = |via: Option<(f64, f64)>| {
            let (mut knots, mut values) = (vec![td, to], vec![lift.pos.x, params.apex_forward]);
            if let Some((t, x)) = via {
                knots.push(t);
                values.push(x);
            }
            knots.push(tc);
            values.push(land.pos.x);
            spline_with_ends(
                &knots,
                &values,
                EndState {
                    slope: lift.vel.x,
                    curvature: lift.acc.x,
                },
                EndState {
                    slope: land.vel.x,
                    curvature: land.acc.x,
                },
            )
        };
        let air_x = build_x(None)?;
        let build_z = |air_x: &CubicSpline, vias: [Option<(f64, f64)>; 2]| {
            // z also gets its third derivative at both ends, so that the toe leaves the
            // ground (and the heel reaches it) along +-J (t - t_end)^3 / 6, not below
            // ground: J is the jerk of a cubic rise to the clearance H_ao - l_an over the
            // time to (from) the apex.
            let j_up = 6.0 * (ends.apex_z - ends.start.z) / (to - td).powi(3);
            let j_down = -6.0 * (ends.apex_z - ends.end.z) / (tc - to).powi(3);
            let point_jerk = |p: [f64; 2], t: f64, from_left: bool| {
                // z offset f(th) = -p_x sin th + p_z cos th of a foot point; its second
                // derivative in th is -f and its third -f1 (f1 the first).
                let (th, w, al) = pitch.eval(t);
                let jerk = third_derivative(&pitch, t, from_left);
                let (s, c) = th.sin_cos();
                let f = -p[0] * s + p[1] * c;
                let f1 = -p[0] * c - p[1] * s;
                -f1 * w * w * w - 3.0 * f * w * al + f1 * jerk
            };
            // On a slope `a` (grade) the pivot point leaves (reaches) the ground along its
            // normal with that jerk: `-sin a x''' + cos a z''' = J` for the point's x and z
            // jerks (zero slope: z''' = J).
            let point_x_jerk = |p: [f64; 2], t: f64, from_left: bool| {
                // x offset g(th) = p_x cos th + p_z sin th; g'' = -g and g''' = -g'.
                let (th, w, al) = pitch.eval(t);
                let jerk = third_derivative(&pitch, t, from_left);
                let (s, c) = th.sin_cos();
                let g = p[0] * c + p[1] * s;
                let g1 = -p[0] * s + p[1] * c;
                -g1 * w * w * w - 3.0 * g * w * al + g1 * jerk
            };
            let normal = |grade: f64, jerk: f64, x_jerk: f64| {
                let (s, c) = grade.sin_cos();
                (jerk + s * x_jerk) / c
            };
            let toe_x_jerk = third_derivative(air_x, td, false) + point_x_jerk(toe, td, false);
            let heel_x_jerk = third_derivative(air_x, tc, true) + point_x_jerk(heel, tc, true);
            let lift_jerk =
                normal(-ends.start.pitch, j_up, toe_x_jerk) - point_jerk(toe, td, false);
            let land_jerk =
                normal(-ends.end.pitch, j_down, heel_x_jerk) - point_jerk(heel, tc, true);
            let third = |a: f64, b: f64| [a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0];
            let cond = |t: f64, order: u8, target: f64| Condition {
                t,
                t_ref: None,
                order,
                target,
            };
            // Two free knots after lift-off (before the rise's via, if any) and two before
            // landing (after the fall's via), solved for the end conditions.
            let mut knots = vec![td];
            let mut values = vec![lift.pos.z];
            let rise_end = vias[0].map_or(to, |v| v.0);
            let fall_start = vias[1].map_or(to, |v| v.0);
            knots.extend(third(td, rise_end));
            values.extend([0.0, 0.0]);
            if let Some(v) = vias[0] {
                knots.push(v.0);
                values.push(v.1);
            }
            knots.push(to);
            values.push(ends.apex_z);
            if let Some(v) = vias[1] {
                knots.push(v.0);
                values.push(v.1);
            }
            let n = knots.len();
            knots.extend(third(fall_start, tc));
            values.extend([0.0, 0.0]);
            knots.push(tc);
            values.push(land.pos.z);
            spline_with_conditions(
                &knots,
                &values,
                lift.vel.z,
                land.vel.z,
                &[1, 2, n, n + 1],
                &[
                    cond(td, 2, lift.acc.z),
                    cond(tc, 2, land.acc.z),
                    cond(td, 3, lift_jerk),
                    cond(tc, 3, land_jerk),
                ],
            )
        };
        let mut air_x = air_x;
        let mut air_z = build_z(&air_x, [None, None])?;
        if !ends.edges.is_empty() {
            // Where the plain swing passes an edge too low, the ankle height gets a via knot
            // (the first edge on the rise, the last on the fall).
            let mut vias = edge_vias(
                &pitch,
                &air_x,
                &air_z,
                [toe, heel],
                &ends.edges,
                [td, to, tc],
            );
            if let (Some(_), Some(nose)) = (vias[1], ends.landing_nose) {
                // A stair nose behind the landing: the landing via in x, then the rise's via
                // and the fall's via over the nose found again along the new x.
                if let Some((t, x)) = landing_x_via(&pitch, heel, ends, nose, [to, tc]) {
                    air_x = build_x(Some((t, x)))?;
                    let plain = build_z(&air_x, [None, None])?;
                    let rise = edge_vias(
                        &pitch,
                        &air_x,
                        &plain,
                        [toe, heel],
                        &ends.edges,
                        [td, to, tc],
                    )[0];
                    vias = [rise, nose_via(&pitch, &air_x, &plain, heel, nose, [to, t])];
                }
            }
            if vias != [None, None] {
                air_z = build_z(&air_x, vias)?;
            }
        }
        Ok(SwingShape {
            tc,
            td,
            toe_start,
            heel_end,
            pitch,
            air_x,
            air_z,
            toe,
            heel,
            start: ends.start,
            end: ends.end,
            toe_pivot: ends.toe_pivot,
            heel_pivot: ends.heel_pivot,
        })
    }

    /// Ankle motion (position relative to the swing's start ankle x) at local time `tau` [s]:
    /// still before the toe pivot starts and after the heel pivot ends.
    #[inline]
    pub(crate) fn ankle(&self, tau: f64) -> Motion2 {
        if tau <= self.toe_start {
            return still(self.start.x, self.start.z, self.start.pitch);
        }
        if tau >= self.heel_end {
            return still(self.end.x, self.end.z, self.end.pitch);
        }
        let (th, thd, thdd) = self.pitch.eval(tau);
        if tau < self.td {
            pivot_ankle(self.toe_pivot, self.toe, th, thd, thdd)
        } else if tau < self.tc {
            let (x, xd, xdd) = self.air_x.eval(tau);
            let (z, zd, zdd) = self.air_z.eval(tau);
            Motion2 {
                pos: Pose2 { x, z, pitch: th },
                vel: Pose2 {
                    x: xd,
                    z: zd,
                    pitch: thd,
                },
                acc: Pose2 {
                    x: xdd,
                    z: zdd,
                    pitch: thdd,
                },
            }
        } else {
            pivot_ankle(self.heel_pivot, self.heel, th, thd, thdd)
        }
    }

    /// Heel and toe x [m] (same frame as the ankle) of a foot with ankle `a`.
    #[inline]
    pub(crate) fn heel_toe_x(&self, a: &Motion2) -> [f64; 2] {
        [
            a.pos.x + rotated(a.pos.pitch, self.heel)[0],
            a.pos.x + rotated(a.pos.pitch, self.toe)[0],
        ]
    }
}

/// A still pose.
#[inline]
pub(crate) fn still(x: f64, z: f64, pitch: f64) -> Motion2 {
    Motion2 {
        pos: Pose2 { x, z, pitch },
        ..Motion2::default()
    }
}

/// [s] How long before heel strike the landing heel is past the stair nose behind its
/// landing point (see [`landing_x_via`]): 4 [`VIA_GAP`].
const LANDING_DESCENT: f64 = 0.08;

/// [m/s^2] Down a stair the heel is past the nose as long before heel strike as a fall from
/// `EDGE_CLEARANCE` above the nose to the landing tread takes at this constant acceleration
/// (0.45 g; 0.28 s for a 0.15 m riser), if that is longer than [`LANDING_DESCENT`].
const DESCENT_ACCEL: f64 = 4.4;

/// The landing via in x, `(t [s], ankle x [m])`, for the stair nose `nose` behind the
/// landing heel: at `t = T_c - LANDING_DESCENT` (down a stair: see [`DESCENT_ACCEL`]) the
/// heel is halfway from the nose to its landing point (horizontally), so it comes down onto
/// the tread past the nose instead of passing the nose in the last moments before heel
/// strike. `None` when `t` would come within [`VIA_GAP`] of the apex time `T_o` (`times`
/// `[T_o, T_c]`).
fn landing_x_via(
    pitch: &CubicSpline,
    heel: [f64; 2],
    ends: &SwingEnds,
    nose: [f64; 2],
    times: [f64; 2],
) -> Option<(f64, f64)> {
    let [to, tc] = times;
    let drop = nose[1] - ends.heel_pivot[1];
    let descent = if drop > 1e-9 {
        (2.0 * (drop + EDGE_CLEARANCE) / DESCENT_ACCEL)
            .sqrt()
            .max(LANDING_DESCENT)
    } else {
        LANDING_DESCENT
    };
    let t = tc - descent;
    if t < to + VIA_GAP {
        return None;
    }
    let x = 0.5 * (nose[0] + ends.heel_pivot[0]);
    Some((t, x - rotated(pitch.value(t), heel)[0]))
}

/// The fall's via in z over `nose` once the landing via has moved the swing's x:
/// `(t [s], ankle z [m])` at the first time `t` in `[T_o + VIA_GAP, t_x]` the heel is over
/// the nose (`times` `[T_o, t_x]`, `t_x` the landing via's time, when the heel is past it),
/// the ankle height that puts the heel `EDGE_CLEARANCE` above it; `None` when the swing
/// `air_z` without a fall via already passes that high.
fn nose_via(
    pitch: &CubicSpline,
    air_x: &CubicSpline,
    air_z: &CubicSpline,
    heel: [f64; 2],
    nose: [f64; 2],
    times: [f64; 2],
) -> Option<(f64, f64)> {
    let [to, tx] = times;
    let a = to + VIA_GAP;
    let at = |i: usize| a + (tx - a) * i as f64 / VIA_SCAN as f64;
    let t = (0..=VIA_SCAN)
        .map(at)
        .find(|&t| air_x.value(t) + rotated(pitch.value(t), heel)[0] >= nose[0])
        .unwrap_or(tx);
    let z = nose[1] + EDGE_CLEARANCE - rotated(pitch.value(t), heel)[1];
    (air_z.value(t) < z).then_some((t, z))
}

/// [s] A via knot is kept at least this far from the swing's other knots.
const VIA_GAP: f64 = 0.02;

/// Scan steps of a swing's airborne phase when looking for the via knots.
const VIA_SCAN: usize = 800;

/// The via knots `[rise, fall]`, each `(t [s], ankle z [m])` or `None`, that lift the swing
/// over `edges` (`(x, z)` [m], x relative to the swing's start): on the rise `(T_d, T_o)`,
/// for the first edge ahead of the lift-off toe that the toe reaches (horizontally within
/// `EDGE_CLEARANCE`) less than `EDGE_CLEARANCE` above it, the ankle height at that time
/// that puts the toe `EDGE_CLEARANCE` above it; on the fall `(T_o, T_c)`, the same for the
/// heel and the last edge behind the landing heel. `points` are the toe and the heel in the
/// foot frame, `times` `[T_d, T_o, T_c]`. The via times keep [`VIA_GAP`] from `T_d`, `T_o`
/// and `T_c`.
fn edge_vias(
    pitch: &CubicSpline,
    air_x: &CubicSpline,
    air_z: &CubicSpline,
    points: [[f64; 2]; 2],
    edges: &[[f64; 2]],
    times: [f64; 3],
) -> [Option<(f64, f64)>; 2] {
    let [td, to, tc] = times;
    let point = |p: [f64; 2], t: f64| {
        let th = pitch.value(t);
        let w = rotated(th, p);
        ([air_x.value(t) + w[0], air_z.value(t) + w[1]], w[1])
    };
    let (toe, heel) = (points[0], points[1]);
    let at = |i: usize| td + (tc - td) * i as f64 / VIA_SCAN as f64;
    let inside = |t: f64, a: f64, b: f64| t > a + VIA_GAP && t < b - VIA_GAP;
    let clamp = |t: f64, a: f64, b: f64| {
        if a + 2.0 * VIA_GAP < b - 2.0 * VIA_GAP {
            t.clamp(a + 2.0 * VIA_GAP, b - 2.0 * VIA_GAP)
        } else {
            t
        }
    };
    let mut rise = None;
    for e in edges {
        if point(toe, td).0[0] >= e[0] {
            continue;
        }
        // The first time the toe is within EDGE_CLEARANCE of the edge horizontally.
        let Some(t) = (0..=VIA_SCAN)
            .map(at)
            .find(|&t| point(toe, t).0[0] >= e[0] - EDGE_CLEARANCE)
        else {
            continue;
        };
        let (p, off) = point(toe, t);
        if p[1] < e[1] + EDGE_CLEARANCE {
            let t = clamp(t, td, to);
            if inside(t, td, to) {
                rise = Some((t, e[1] + EDGE_CLEARANCE - point(toe, t).1.min(off)));
            }
            break;
        }
    }
    let mut fall = None;
    for e in edges.iter().rev() {
        if point(heel, tc).0[0] <= e[0] {
            continue;
        }
        // The last time the heel is within EDGE_CLEARANCE of the edge horizontally.
        let Some(t) = (0..=VIA_SCAN)
            .rev()
            .map(at)
            .find(|&t| point(heel, t).0[0] <= e[0] + EDGE_CLEARANCE)
        else {
            continue;
        };
        let (p, off) = point(heel, t);
        if p[1] < e[1] + EDGE_CLEARANCE {
            let t = clamp(t, to, tc);
            if inside(t, to, tc) {
                fall = Some((t, e[1] + EDGE_CLEARANCE - point(heel, t).1.min(off)));
            }
            break;
        }
    }
    [rise, fall]
}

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
    /// [m] 2 D_s: the swing's length.
    stride: f64,
    pitch: CubicSpline,
    air_x: CubicSpline,
    air_z: CubicSpline,
    /// Toe point `(l_af, -l_an)` and heel point `(-l_ab, -l_an)` in the foot frame [m].
    toe: [f64; 2],
    heel: [f64; 2],
}

/// World offset `R(th) p` [m] and its first and second derivatives with respect to `th`.
#[inline]
fn rotated(th: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = th.sin_cos();
    [p[0] * c + p[1] * s, -p[0] * s + p[1] * c]
}

/// Ankle motion keeping the foot point `p` (foot frame) fixed at world `(px, 0)` while the
/// foot pitch moves with `(th, thd, thdd)`: `ankle = P - R(th) p`.
#[inline]
fn pivot_ankle(px: f64, p: [f64; 2], th: f64, thd: f64, thdd: f64) -> Motion2 {
    let w = rotated(th, p);
    // d/dt R(th) p = thd (w_z, -w_x); d2/dt2 = thdd (w_z, -w_x) - thd^2 (w_x, w_z).
    Motion2 {
        pos: Pose2 {
            x: px - w[0],
            z: -w[1],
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
        let tc = params.step_period;
        let td = params.double_support;
        let stride = 2.0 * params.step_length;
        let toe = biped.toe_point();
        let heel = biped.heel_point();
        let heel_toe = params.heel_toe();
        let (toe_start, heel_end) = heel_toe.pivot_times(tc, td);
        // In sequence the pivots are shorter and turn the foot faster; the foot is then held
        // level at the swing's apex (the paper sets no pitch there), else the heel of a low
        // swing grazes the ground before landing.
        let pitch = match heel_toe {
            HeelToe::Simultaneous => spline_with_ends(
                &[toe_start, td, tc, heel_end],
                &[0.0, params.lift_off_slope, -params.landing_slope, 0.0],
                EndState::REST,
                EndState::REST,
            )?,
            HeelToe::Sequential { .. } => spline_with_ends(
                &[toe_start, td, params.apex_time, tc, heel_end],
                &[0.0, params.lift_off_slope, 0.0, -params.landing_slope, 0.0],
                EndState::REST,
                EndState::REST,
            )?,
        };
        let (th, thd, thdd) = pitch.eval(td);
        let lift = pivot_ankle(toe[0], toe, th, thd, thdd);
        let (th, thd, thdd) = pitch.eval(tc);
        let land = pivot_ankle(stride + heel[0], heel, th, thd, thdd);
        let knots = [td, params.apex_time, tc];
        let air_x = spline_with_ends(
            &knots,
            &[lift.pos.x, params.apex_forward, land.pos.x],
            EndState {
                slope: lift.vel.x,
                curvature: lift.acc.x,
            },
            EndState {
                slope: land.vel.x,
                curvature: land.acc.x,
            },
        )?;
        // z also gets its third derivative at both ends, so that the toe leaves the ground
        // (and the heel reaches it) along +-J (t - t_end)^3 / 6, not below ground: J is the
        // jerk of a cubic rise to the clearance H_ao - l_an over the time to (from) the apex.
        let clearance = params.apex_height - biped.foot.ankle_height;
        let to = params.apex_time;
        let j_up = 6.0 * clearance / (to - td).powi(3);
        let j_down = -6.0 * clearance / (tc - to).powi(3);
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
        let lift_jerk = j_up - point_jerk(toe, td, false);
        let land_jerk = j_down - point_jerk(heel, tc, true);
        let third = |a: f64, b: f64| [a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0];
        let [z1, z2] = third(td, to);
        let [z4, z5] = third(to, tc);
        let cond = |t: f64, order: u8, target: f64| Condition {
            t,
            t_ref: None,
            order,
            target,
        };
        let air_z = spline_with_conditions(
            &[td, z1, z2, to, z4, z5, tc],
            &[
                lift.pos.z,
                0.0,
                0.0,
                params.apex_height,
                0.0,
                0.0,
                land.pos.z,
            ],
            lift.vel.z,
            land.vel.z,
            &[1, 2, 4, 5],
            &[
                cond(td, 2, lift.acc.z),
                cond(tc, 2, land.acc.z),
                cond(td, 3, lift_jerk),
                cond(tc, 3, land_jerk),
            ],
        )?;
        Ok(SwingShape {
            tc,
            td,
            toe_start,
            heel_end,
            stride,
            pitch,
            air_x,
            air_z,
            toe,
            heel,
        })
    }

    /// Ankle motion (position relative to the swing's start ankle x) at local time `tau` [s]:
    /// still before the toe pivot starts and after the heel pivot ends.
    #[inline]
    pub(crate) fn ankle(&self, tau: f64) -> Motion2 {
        if tau <= self.toe_start {
            return still(0.0, -self.toe[1], 0.0);
        }
        if tau >= self.heel_end {
            return still(self.stride, -self.toe[1], 0.0);
        }
        let (th, thd, thdd) = self.pitch.eval(tau);
        if tau < self.td {
            pivot_ankle(self.toe[0], self.toe, th, thd, thdd)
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
            pivot_ankle(self.stride + self.heel[0], self.heel, th, thd, thdd)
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

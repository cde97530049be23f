//! The IK-independent parts of a walk: the clock, both feet, the hip height (eq. 4) and the
//! hip x (eq. 5) as a linear function of `(x_sd, x_ed)`; and the per-time evaluation shared
//! by the search, [`crate::Pattern::eval`] and [`crate::Pattern::sample`].

use walkspec_model::{
    Biped, LinkState, ModelError, Motion2, NLINKS, NQ, Pose2, Side, leg_ik, link_states,
};
use walkspec_spline::CubicSpline;
use walkspec_zmp::{FootContact, SupportRule, support_interval_from_points, zmp_x_from_states};

use crate::curve::{Condition, EndState, spline_with_conditions, spline_with_ends};
use crate::foot::{SwingShape, still};
use crate::timeline::{FootPhase, Phase, Timeline};
use crate::{GaitError, WalkParams};

/// Everything about a walk that does not depend on `(x_sd, x_ed)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct WalkPlan {
    pub(crate) biped: Biped,
    pub(crate) timeline: Timeline,
    pub(crate) swing: SwingShape,
    /// z_h(t), eq. (4), at rest at both ends.
    pub(crate) hip_z: CubicSpline,
    /// x_h(t) = base + x_sd * per_sd + x_ed * per_ed, eq. (5), at rest at both ends.
    pub(crate) hip_x: [CubicSpline; 3],
}

/// The IK-independent state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    pub(crate) t: f64,
    /// Hip height (x filled in per candidate), trunk upright.
    pub(crate) hip_z: (f64, f64, f64),
    /// The three hip-x basis functions' (value, rate, acceleration).
    pub(crate) hip_x: [(f64, f64, f64); 3],
    pub(crate) right: Motion2,
    pub(crate) left: Motion2,
    pub(crate) contacts: [FootContact; 2],
    pub(crate) phase: Phase,
    /// Heel and toe x [m], `[heel_R, toe_R, heel_L, toe_L]`.
    pub(crate) points_x: [f64; 4],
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
        // Eq. (4): H_hmin at kT_c + T_d/2 (k = 0..=N), H_hmax at kT_c + (T_c + T_d)/2.
        let mut zk = vec![tl.t_a];
        let mut zv = vec![p.hip_height_min];
        for k in 0..=n {
            let s = tl.t0 + k as f64 * tc;
            zk.push(s + 0.5 * td);
            zv.push(p.hip_height_min);
            if k < n {
                zk.push(s + 0.5 * (tc + td));
                zv.push(p.hip_height_max);
            }
        }
        zk.push(tl.t_b);
        zv.push(p.hip_height_min);
        let hip_z = spline_with_ends(&zk, &zv, EndState::REST, EndState::REST)?;
        // Eq. (5): (k+1)D_s - x_sd at kT_c + T_d, (k+1)D_s + x_ed at (k+1)T_c, k = 0..N;
        // at rest at both ends, with two free knots in the start ramp and two in the stop
        // ramp: zero acceleration at both ends, and the hip's speed and acceleration at the
        // first single support's start equal to those at the same instant two steps later,
        // so every step from the first single support on is the steady, periodic one (see
        // docs/method/gait.md).
        let t1 = tl.t0 + td;
        let tn = tl.t0 + n as f64 * tc;
        // The hip starts at rest `run` behind its first single-support knot and stops `run`
        // beyond its last one: a cubic run-up x ~ t^3 over the start ramp and the first
        // double support (T_c + T_d) reaches the mean walking speed D_s / T_c after
        // (D_s / T_c)(T_c + T_d) / 3.
        let run = ds / tc * (tl.t0 - tl.t_a + td) / 3.0;
        let mut xk = vec![tl.t_a];
        let mut base = vec![ds - run];
        let mut per_sd = vec![-1.0];
        let mut per_ed = vec![0.0];
        let mut free = vec![];
        let fr = [1.0 / 3.0, 2.0 / 3.0];
        for f in fr {
            free.push(xk.len());
            xk.push(tl.t_a + f * (t1 - tl.t_a));
            base.push(0.0);
            per_sd.push(0.0);
            per_ed.push(0.0);
        }
        for k in 0..n {
            let s = tl.t0 + k as f64 * tc;
            let stance = (k + 1) as f64 * ds;
            xk.push(s + td);
            base.push(stance);
            per_sd.push(-1.0);
            per_ed.push(0.0);
            xk.push(s + tc);
            base.push(stance);
            per_sd.push(0.0);
            per_ed.push(1.0);
        }
        for f in fr {
            free.push(xk.len());
            xk.push(tn + f * (tl.t_b - tn));
            base.push(0.0);
            per_sd.push(0.0);
            per_ed.push(0.0);
        }
        xk.push(tl.t_b);
        base.push(n as f64 * ds + run);
        per_sd.push(0.0);
        per_ed.push(1.0);
        let der = |t: f64, t_ref: Option<f64>, order: u8| Condition {
            t,
            t_ref,
            order,
            target: 0.0,
        };
        let conds = [
            der(tl.t_a, None, 2),
            der(t1, Some(t1 + 2.0 * tc), 1),
            der(t1, Some(t1 + 2.0 * tc), 2),
            der(tl.t_b, None, 2),
        ];
        let build = |v: &[f64]| spline_with_conditions(&xk, v, 0.0, 0.0, &free, &conds);
        let hip_x = [build(&base)?, build(&per_sd)?, build(&per_ed)?];
        Ok(WalkPlan {
            biped: *biped,
            timeline: tl,
            swing,
            hip_z,
            hip_x,
        })
    }

    /// One foot's ankle motion (world) at time `t` [s].
    #[inline]
    fn ankle(&self, side: Side, t: f64) -> Motion2 {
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

    /// As [`WalkPlan::frame`] but without the heel and toe points (`points_x` NaN): what
    /// `Pattern::eval` needs.
    #[inline]
    pub(crate) fn frame_without_points(&self, t: f64) -> Frame {
        let tl = &self.timeline;
        let rest = t <= tl.t_a || t >= tl.t_b;
        let th = t.clamp(tl.t_a, tl.t_b);
        let at = |s: &CubicSpline| {
            let (p, v, a) = s.eval(th);
            if rest { (p, 0.0, 0.0) } else { (p, v, a) }
        };
        let right = self.ankle(Side::Right, t);
        let left = self.ankle(Side::Left, t);
        let (contacts, phase) = tl.contacts(t);
        Frame {
            t,
            hip_z: at(&self.hip_z),
            hip_x: [at(&self.hip_x[0]), at(&self.hip_x[1]), at(&self.hip_x[2])],
            right,
            left,
            contacts,
            phase,
            points_x: [f64::NAN; 4],
        }
    }
}

impl Frame {
    /// Hip motion for `(x_sd, x_ed)` [m].
    #[inline]
    pub(crate) fn hip(&self, x_sd: f64, x_ed: f64) -> Motion2 {
        let [b, s, e] = self.hip_x;
        Motion2 {
            pos: Pose2 {
                x: b.0 + x_sd * s.0 + x_ed * e.0,
                z: self.hip_z.0,
                pitch: 0.0,
            },
            vel: Pose2 {
                x: b.1 + x_sd * s.1 + x_ed * e.1,
                z: self.hip_z.1,
                pitch: 0.0,
            },
            acc: Pose2 {
                x: b.2 + x_sd * s.2 + x_ed * e.2,
                z: self.hip_z.2,
                pitch: 0.0,
            },
        }
    }

    /// Joint trajectories by leg IK of both legs for `(x_sd, x_ed)` [m].
    #[inline]
    pub(crate) fn kin(
        &self,
        biped: &Biped,
        x_sd: f64,
        x_ed: f64,
    ) -> Result<Kin, (Side, ModelError)> {
        let hip = self.hip(x_sd, x_ed);
        let r = leg_ik(biped, &hip, &self.right).map_err(|e| (Side::Right, e))?;
        let l = leg_ik(biped, &hip, &self.left).map_err(|e| (Side::Left, e))?;
        Ok(Kin {
            q: [
                hip.pos.x, hip.pos.z, 0.0, r.angle[0], r.angle[1], r.angle[2], l.angle[0],
                l.angle[1], l.angle[2],
            ],
            v: [
                hip.vel.x, hip.vel.z, 0.0, r.speed[0], r.speed[1], r.speed[2], l.speed[0],
                l.speed[1], l.speed[2],
            ],
            a: [
                hip.acc.x, hip.acc.z, 0.0, r.accel[0], r.accel[1], r.accel[2], l.accel[0],
                l.accel[1], l.accel[2],
            ],
        })
    }

    /// Support interval [m] under `rule`.
    #[inline]
    pub(crate) fn support(&self, rule: SupportRule) -> Option<(f64, f64)> {
        support_interval_from_points(&self.points_x, self.contacts, rule)
    }
}

/// ZMP x [m] of a candidate's kinematics (ground at z = 0).
#[inline]
pub(crate) fn zmp_of(biped: &Biped, k: &Kin) -> Result<f64, GaitError> {
    let states: [LinkState; NLINKS] = link_states(biped, &k.q, &k.v, &k.a);
    zmp_x_from_states(biped, &states, 0.0).map_err(|e| GaitError::Infeasible {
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

/// Checks that some hip x lets both legs reach their ankles at every sample time: with the
/// hip at height z and ankles at (x_R, z_R), (x_L, z_L), the best hip x minimises the larger
/// hip-ankle distance; that distance must not exceed the leg length.
pub(crate) fn check_reach(biped: &Biped, p: &WalkParams) -> Result<(), GaitError> {
    let plan = WalkPlan::new(biped, p)?;
    let leg = biped.leg_length();
    let mut worst: Option<(f64, f64, f64, &'static str)> = None;
    for t in sample_times(&plan.timeline, p.sample_rate) {
        let f = plan.frame(t);
        let z = f.hip_z.0;
        let (dist, side) = min_max_distance(z, &f.right, &f.left);
        if dist > leg && worst.is_none_or(|w| dist > w.1) {
            worst = Some((t, dist, z, side));
        }
    }
    match worst {
        None => Ok(()),
        Some((time, distance, hip_z, side)) => Err(GaitError::Unreachable {
            time,
            side,
            hip_z,
            distance,
            leg_length: leg,
            h_hmin: p.hip_height_min,
            h_hmax: p.hip_height_max,
        }),
    }
}

/// `min over x of max(|hip - right|, |hip - left|)` [m] for a hip at height `z`, and the
/// ankle that is farther at that x. The larger of two convex functions of x is minimal at
/// the minimiser of one of them (x = that ankle's x) or where they cross (equal distances,
/// linear in x): the smallest of these three candidates.
pub(crate) fn min_max_distance(z: f64, r: &Motion2, l: &Motion2) -> (f64, &'static str) {
    let (a1, h1) = (r.pos.x, z - r.pos.z);
    let (a2, h2) = (l.pos.x, z - l.pos.z);
    let d2 = |x: f64, a: f64, h: f64| (x - a) * (x - a) + h * h;
    let eval = |x: f64| {
        let (dr, dl) = (d2(x, a1, h1), d2(x, a2, h2));
        if dr >= dl {
            (dr, "right")
        } else {
            (dl, "left")
        }
    };
    let mut best = eval(a1);
    for x in [
        a2,
        0.5 * (a1 + a2) + (h2 * h2 - h1 * h1) / (2.0 * (a2 - a1)),
    ] {
        if x.is_finite() {
            let c = eval(x);
            if c.0 < best.0 {
                best = c;
            }
        }
    }
    (best.0.sqrt(), best.1)
}

impl WalkPlan {
    /// Fallback kinematics for a time where a leg cannot reach (see [`crate::Pattern::eval`]):
    /// that leg's ankle target is pulled toward the hip to just within reach.
    pub(crate) fn kin_within_reach(&self, f: &Frame, x_sd: f64, x_ed: f64) -> Kin {
        let b = &self.biped;
        let hip = f.hip(x_sd, x_ed);
        let reach = b.leg_length() - 1e-6;
        let pull = |a: &Motion2| {
            let (dx, dz) = (a.pos.x - hip.pos.x, a.pos.z - hip.pos.z);
            let d = dx.hypot(dz);
            let mut m = *a;
            if d > reach {
                m.pos.x = hip.pos.x + dx * reach / d;
                m.pos.z = hip.pos.z + dz * reach / d;
            }
            m
        };
        let mut g = *f;
        g.right = pull(&f.right);
        g.left = pull(&f.left);
        g.kin(b, x_sd, x_ed).unwrap_or(Kin {
            q: [hip.pos.x, hip.pos.z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            v: [0.0; NQ],
            a: [0.0; NQ],
        })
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

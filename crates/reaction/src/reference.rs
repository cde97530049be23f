//! The joint reference that walks the pattern on a compliant ground.
//!
//! The pattern places every contact point exactly on the ground. A compliant ground carries
//! a load only when the point sinks into it (eq. 7: `F_n = K delta^1.5` at rest): under the
//! pattern's own joint motion the robot would stand on points sunk by equal amounts, not by
//! the ones its planned load needs, so it tips onto them, its heels strike tens of
//! milliseconds early and its base drifts from the plan. The reference here lowers each
//! contact point by the penetration its planned load needs ([`crate::distribute`] with the
//! weights of a [`crate::ContactSchedule`], through the normal law's static inverse): with
//! the base on the planned hip, the simulated ground then carries exactly the planned
//! reaction, every point touches down and lifts off when the pattern says, and the motion
//! the drives follow differs from the pattern's by the penetrations (a millimetre or two).
//!
//! The per-foot corrections (ankle x, z and foot pitch) are computed at `rate` and fitted
//! by least-squares cubic B-splines with knots `smoothing` apart ([`ReferenceSettings`]),
//! so the reference is C2 and its joint speeds and accelerations come from the legs'
//! inverse kinematics analytically.

use walkspec_dynamics::{Data, Ground, JointTarget, Model, NormalLaw, NormalLawConfig};
use walkspec_gait::{FootContact, Pattern, PatternState};
use walkspec_model::{Biped, LegJoints, Motion2, Pose2, leg_ik, whole_body_state, within_reach};
use walkspec_model::{NQ, NV};
use walkspec_spline::UniformBSpline;

use crate::ReactionError;
use crate::distribute::{Reaction, distribute};
use crate::schedule::{ContactSchedule, POINTS};
use crate::table::{KnotGrid, ReferenceTable, check_accel_tol};

/// Settings of a [`GroundReference`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSettings {
    /// [s] Shortest time over which a contact point's load ramps in after touch-down and out
    /// before lift-off, in `(0, 0.5]` and at most half of every contact interval (default
    /// 0.04 s).
    pub ramp: f64,
    /// [m/s] A ramp lasts at least `delta / ramp_rate`, `delta` the point's planned
    /// penetration at its end (without the ramp), so that the penetration changes at about
    /// this rate or less, in `(0, 1]` (default 0.02 m/s, the default ground's transition
    /// velocity `v_t`). A viscous sole (eq. 7 with a small `v_t`) cannot load or unload
    /// faster than about `v_t`: a heavily loaded heel lifting (the start-up's first step)
    /// needs a longer ramp than the lightly loaded heels of the steady steps.
    pub ramp_rate: f64,
    /// [s] Longest ramp, in `[ramp, 0.5]` (default 0.12 s).
    pub max_ramp: f64,
    /// [Hz] Rate at which the planned reaction and the penetrations are computed and then
    /// interpolated, in `[50, 1e5]` (default 500 Hz).
    pub rate: f64,
    /// [s] Knot spacing of the least-squares cubic B-spline through the corrections, in
    /// `[2 / rate, 0.1]` (default 0.005 s). The planned reaction has kinks (a cubic spline's
    /// jerk jumps at its knots; a point unloading): interpolated, a kink becomes an
    /// acceleration spike that grows with the sampling rate and that the stiff contact turns
    /// into force spikes; the fit rounds it over about one spacing (the free base of the real
    /// system does the same), and still resolves the load ramps.
    pub smoothing: f64,
    /// Whether the feet are lowered by the ground's penetration (default `true`); `false`
    /// gives the pattern's own joint motion (for comparison).
    pub compensate: bool,
    /// [s] Grid step of the tabulated reference ([`crate::ReferenceTable`]: the exact
    /// reference at `k table_step` and at the corrections' B-spline knots, quintic Hermite
    /// between), `0` or in `[1e-5, 5e-3]`; `0` evaluates the pattern, the corrections and
    /// the legs' inverse kinematics at every call (default 1e-3; `docs/performance.md`).
    pub table_step: f64,
    /// [rad/s^2, m/s^2] The table's cells whose quintics could miss a jerk jump of the
    /// reference inside them (a pattern's spline knot between nodes; the corrections' knots
    /// are nodes) by more than this acceleration fall back to the exact evaluation
    /// ([`crate::ReferenceTable::build_with_knots`]), positive, `inf` for none (default
    /// 0.05).
    pub table_accel_tol: f64,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        ReferenceSettings {
            ramp: 0.04,
            ramp_rate: 0.02,
            max_ramp: 0.12,
            rate: 500.0,
            smoothing: 0.005,
            compensate: true,
            table_step: 1e-3,
            table_accel_tol: 0.05,
        }
    }
}

impl ReferenceSettings {
    /// Checks every field; the error names the field, its value and the range.
    pub fn validate(&self) -> Result<(), ReactionError> {
        if !(self.ramp.is_finite() && self.ramp > 0.0 && self.ramp <= 0.5) {
            return Err(ReactionError::invalid(
                "ramp",
                self.ramp,
                "finite and in (0, 0.5] s",
            ));
        }
        if !(self.rate.is_finite() && (50.0..=1e5).contains(&self.rate)) {
            return Err(ReactionError::invalid(
                "rate",
                self.rate,
                "finite and in [50, 1e5] Hz",
            ));
        }
        if !(self.ramp_rate.is_finite() && self.ramp_rate > 0.0 && self.ramp_rate <= 1.0) {
            return Err(ReactionError::invalid(
                "ramp_rate",
                self.ramp_rate,
                "finite and in (0, 1] m/s",
            ));
        }
        if !(self.max_ramp.is_finite() && self.max_ramp >= self.ramp && self.max_ramp <= 0.5) {
            return Err(ReactionError::invalid(
                "max_ramp",
                self.max_ramp,
                format!("finite and in [ramp = {}, 0.5] s", self.ramp),
            ));
        }
        let min = 2.0 / self.rate;
        if !(self.smoothing.is_finite() && self.smoothing >= min && self.smoothing <= 0.1) {
            return Err(ReactionError::invalid(
                "smoothing",
                self.smoothing,
                format!("finite and in [2 / rate = {min}, 0.1] s"),
            ));
        }
        if !(self.table_step == 0.0
            || (self.table_step.is_finite() && (1e-5..=5e-3).contains(&self.table_step)))
        {
            return Err(ReactionError::invalid(
                "table_step",
                self.table_step,
                "0 (exact) or finite and in [1e-5, 5e-3] s",
            ));
        }
        check_accel_tol(self.table_accel_tol)
    }
}

/// The joint state the drives follow, with the base's planned motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceState {
    /// Generalized coordinates [m, m, rad x7]: the planned hip and the joints that put the
    /// feet where the ground carries the planned reaction.
    pub q: [f64; NQ],
    /// Their rates [m/s, rad/s].
    pub v: [f64; NV],
    /// Their accelerations [m/s^2, rad/s^2].
    pub a: [f64; NV],
}

/// The ground-compensated joint reference of a pattern (see the module docs).
#[derive(Debug, Clone)]
pub struct GroundReference {
    pattern: Pattern,
    schedule: ContactSchedule,
    /// Corrections `[dx_R, dz_R, dpitch_R, dx_L, dz_L, dpitch_L]` [m, m, rad] of the
    /// ankles, or `None` without compensation.
    corrections: Option<Vec<UniformBSpline>>,
    /// [m] The deepest planned penetration over the walk.
    deepest: f64,
    /// [-] The ground law's exponent at rest (the sharing rule's springs).
    exponent: f64,
    /// The tabulated reference over the walk (`settings.table_step > 0`).
    table: Option<ReferenceTable>,
}

/// World offset `R(th) p` [m] of a foot-frame point `p`.
#[inline]
fn rotated(th: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = th.sin_cos();
    [p[0] * c + p[1] * s, -p[0] * s + p[1] * c]
}

/// The correction `(dx, dz, dpitch)` [m, m, rad] of the ankle `a` that moves the heel and
/// toe (foot frame `heel`, `toe`) by `-depth * normal` each: the foot's pitch follows the
/// heel-to-toe line, its middle the middle of the two points.
fn foot_correction(
    a: &Pose2,
    heel: [f64; 2],
    toe: [f64; 2],
    depth: [f64; 2],
    normal: [f64; 2],
) -> [f64; 3] {
    if depth == [0.0, 0.0] {
        return [0.0; 3];
    }
    let (rh, rt) = (rotated(a.pitch, heel), rotated(a.pitch, toe));
    let ph = [
        a.x + rh[0] - depth[0] * normal[0],
        a.z + rh[1] - depth[0] * normal[1],
    ];
    let pt = [
        a.x + rt[0] - depth[1] * normal[0],
        a.z + rt[1] - depth[1] * normal[1],
    ];
    // In the foot frame the toe is straight ahead of the heel, so the pitch is the angle of
    // the heel-to-toe line: (dx, dz) = L (cos th, -sin th).
    let d0 = [rt[0] - rh[0], rt[1] - rh[1]];
    let d1 = [pt[0] - ph[0], pt[1] - ph[1]];
    let dpitch = (-d1[1]).atan2(d1[0]) - (-d0[1]).atan2(d0[0]);
    let pitch = a.pitch + dpitch;
    let mid = [0.5 * (heel[0] + toe[0]), 0.5 * (heel[1] + toe[1])];
    let rm = rotated(pitch, mid);
    let ax = 0.5 * (ph[0] + pt[0]) - rm[0];
    let az = 0.5 * (ph[1] + pt[1]) - rm[1];
    [ax - a.x, az - a.z, dpitch]
}

impl GroundReference {
    /// The reference of `pattern` on `ground` for the robot of `model` (the pattern's robot).
    ///
    /// Errors: invalid settings (named field, value, range); a ramp longer than half a
    /// contact interval of the pattern.
    pub fn new(
        model: &Model,
        data: &mut Data,
        ground: &Ground,
        pattern: &Pattern,
        settings: &ReferenceSettings,
    ) -> Result<GroundReference, ReactionError> {
        settings.validate()?;
        let exponent = ground.normal.static_exponent();
        let schedule = planned_schedule(model, data, ground, pattern, settings)?;
        let mut reference = GroundReference {
            pattern: pattern.clone(),
            schedule,
            corrections: None,
            deepest: 0.0,
            exponent,
            table: None,
        };
        if !settings.compensate {
            reference.tabulate(settings.table_step, settings.table_accel_tol)?;
            return Ok(reference);
        }
        let duration = pattern.duration();
        let n = (duration * settings.rate).ceil() as usize;
        let dt = duration / n as f64;
        let biped = pattern.biped();
        let (heel, toe) = (biped.heel_point(), biped.toe_point());
        let mut times = Vec::with_capacity(n + 1);
        let mut values: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(n + 1)).collect();
        let mut deepest: f64 = 0.0;
        let mut depth = [0.0; POINTS];
        // Whether depth_for may use its known sides: a property of the law, once.
        let monotone = monotone_to_rounding(&ground.normal);
        // On terrain: per sample and foot, the tangent [-] and the slip speed [m/s] the
        // friction law needs for the planned tangential load (NaN: unloaded).
        let terrain = !ground.terrain.is_empty();
        let mut slip: [Vec<(f64, [f64; 2])>; 2] = [Vec::new(), Vec::new()];
        for k in 0..=n {
            let t = if k == n { duration } else { k as f64 * dt };
            let (state, body) = pattern.eval_with_body(t);
            let r = reference.reaction_at(model, data, t, &state);
            // The ground's normal under each foot (one line: the same for both).
            let normals = body.ankles.map(|a| ground.normal_at(a.pos.x));
            for (i, d) in depth.iter_mut().enumerate() {
                let f = r.forces[i];
                let normal = normals[i / 2];
                let fn_ = f[0] * normal[0] + f[1] * normal[1];
                *d = if fn_ <= 0.0 {
                    // Unloaded: lifted by the body's tilt (negative), smoothly through zero
                    // and saturating at MAX_LIFT (the tilt's extrapolation grows without
                    // bound as the ZMP nears the last loaded point).
                    let l = r.spring_load[i];
                    let lift = ground.normal.static_depth(-l);
                    -MAX_LIFT * (lift / MAX_LIFT).tanh()
                } else if k == 0 {
                    // The walk starts at rest: the static depth.
                    ground.normal.static_depth(fn_)
                } else {
                    depth_for(&ground.normal, monotone, fn_, d.max(0.0), dt)
                };
            }
            deepest = depth.iter().copied().fold(deepest, f64::max);
            if terrain {
                for (foot, out) in slip.iter_mut().enumerate() {
                    let nn = normals[foot];
                    let tan = [nn[1], -nn[0]];
                    let (mut ft, mut fnn) = (0.0, 0.0);
                    for f in &r.forces[2 * foot..2 * foot + 2] {
                        ft += f[0] * tan[0] + f[1] * tan[1];
                        fnn += f[0] * nn[0] + f[1] * nn[1];
                    }
                    let v = if fnn > SLIP_MIN_LOAD {
                        let fr = &ground.friction;
                        let ratio = (ft / (fr.mu * fnn)).clamp(-SLIP_MAX_RATIO, SLIP_MAX_RATIO);
                        -fr.transition_velocity * ratio.atanh()
                    } else {
                        f64::NAN
                    };
                    out.push((v, tan));
                }
            }
            for foot in 0..2 {
                let c = foot_correction(
                    &body.ankles[foot].pos,
                    heel,
                    toe,
                    [depth[2 * foot], depth[2 * foot + 1]],
                    normals[foot],
                );
                for j in 0..3 {
                    values[3 * foot + j].push(c[j]);
                }
            }
            times.push(t);
        }
        if terrain {
            for (foot, sl) in slip.iter().enumerate() {
                let slide = slide(sl, dt);
                for (k, (&d, &(_, tan))) in slide.iter().zip(sl).enumerate() {
                    values[3 * foot][k] += d * tan[0];
                    values[3 * foot + 1][k] += d * tan[1];
                }
            }
        }
        // Pad with the rest values beyond both ends (the walk starts and ends at rest) so
        // that the fit is flat there, then fit.
        let pad = (3.0 * settings.smoothing / dt).ceil() as usize;
        let mut t_fit = Vec::with_capacity(times.len() + 2 * pad);
        for k in (1..=pad).rev() {
            t_fit.push(-(k as f64) * dt);
        }
        t_fit.extend_from_slice(&times);
        for k in 1..=pad {
            t_fit.push(duration + k as f64 * dt);
        }
        let t_start = -(pad as f64) * dt;
        let intervals = ((t_fit[t_fit.len() - 1] - t_start) / settings.smoothing).ceil() as usize;
        let h = (t_fit[t_fit.len() - 1] - t_start) / intervals as f64;
        let y: [Vec<f64>; 6] = std::array::from_fn(|j| {
            let v = &values[j];
            let mut y = Vec::with_capacity(t_fit.len());
            y.extend(std::iter::repeat_n(v[0], pad));
            y.extend_from_slice(v);
            y.extend(std::iter::repeat_n(v[v.len() - 1], pad));
            y
        });
        // The six fits share their times: one factorisation (the same bits as six fits).
        let splines = UniformBSpline::fit_many(
            t_start,
            h,
            intervals,
            &t_fit,
            y.each_ref().map(Vec::as_slice),
        )?;
        reference.corrections = Some(Vec::from(splines));
        reference.deepest = deepest;
        reference.tabulate(settings.table_step, settings.table_accel_tol)?;
        Ok(reference)
    }

    /// Builds the table of the exact reference with grid step `step` [s] over the walk
    /// (none for `step == 0`).
    fn tabulate(&mut self, step: f64, accel_tol: f64) -> Result<(), ReactionError> {
        // The corrections' jerk jumps at their knots: nodes of the table.
        let knots = self.corrections.as_ref().and_then(|c| c.first()).map(|c| {
            let (origin, spacing) = c.knot_grid();
            KnotGrid { origin, spacing }
        });
        self.table = if step > 0.0 {
            Some(ReferenceTable::build_with_knots(
                step,
                knots,
                self.pattern.duration(),
                accel_tol,
                |t| self.eval_exact(t),
            )?)
        } else {
            None
        };
        Ok(())
    }

    /// The tabulated reference, if the settings asked for one.
    pub fn table(&self) -> Option<&ReferenceTable> {
        self.table.as_ref()
    }

    /// The pattern the reference follows.
    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    /// The contact schedule (load weights) of the planned reaction.
    pub fn schedule(&self) -> &ContactSchedule {
        &self.schedule
    }

    /// [m] The deepest planned penetration of any contact point over the walk (0 without
    /// compensation).
    pub fn deepest_penetration(&self) -> f64 {
        self.deepest
    }

    /// The planned ground reaction at `t` [s]: the pattern's motion's wrench shared over the
    /// contact points by the schedule's weights.
    pub fn reaction(&self, model: &Model, data: &mut Data, t: f64) -> Reaction {
        self.reaction_at(model, data, t, &self.pattern.eval(t))
    }

    /// [`GroundReference::reaction`] at `t` [s] for the pattern's state there, `s =
    /// pattern().eval(t)`, which the caller has already evaluated (the same bits, without
    /// evaluating the pattern again).
    pub fn reaction_at(
        &self,
        model: &Model,
        data: &mut Data,
        t: f64,
        s: &PatternState,
    ) -> Reaction {
        distribute(
            model,
            data,
            &s.q,
            &s.v,
            &s.a,
            self.schedule.weights(t),
            self.exponent,
        )
    }

    /// The ankles `[right, left]` at `t` [s], lowered by the planned penetrations.
    pub fn ankles(&self, t: f64) -> [Motion2; 2] {
        self.lowered(t, self.pattern.body(t).ankles)
    }

    /// The planned `ankles` at `t` [s] lowered by the corrections.
    #[inline]
    fn lowered(&self, t: f64, ankles: [Motion2; 2]) -> [Motion2; 2] {
        let mut out = ankles;
        if let Some(c) = &self.corrections {
            let tt = t.clamp(0.0, self.pattern.duration());
            let rest = t != tt;
            // The six fits share one knot grid: their basis once (the same bits as six
            // `eval`s).
            let all: Option<&[UniformBSpline; 6]> = c.as_slice().try_into().ok();
            let six = all.map(|s| UniformBSpline::eval_many(s, tt));
            for (foot, m) in out.iter_mut().enumerate() {
                let e = |j: usize| {
                    let (x, v, a) = match &six {
                        Some(v) => v[3 * foot + j],
                        None => c[3 * foot + j].eval(tt),
                    };
                    if rest { (x, 0.0, 0.0) } else { (x, v, a) }
                };
                let (dx, dz, dp) = (e(0), e(1), e(2));
                m.pos.x += dx.0;
                m.vel.x += dx.1;
                m.acc.x += dx.2;
                m.pos.z += dz.0;
                m.vel.z += dz.1;
                m.acc.z += dz.2;
                m.pos.pitch += dp.0;
                m.vel.pitch += dp.1;
                m.acc.pitch += dp.2;
            }
        }
        out
    }

    /// The reference state at `t` [s]: the table's interpolation where there is a table
    /// (`settings.table_step > 0`, within its span), else [`GroundReference::eval_exact`].
    #[inline]
    pub fn eval(&self, t: f64) -> ReferenceState {
        match self.table.as_ref().and_then(|tab| tab.eval(t)) {
            Some(s) => s,
            None => self.eval_exact(t),
        }
    }

    /// The exact reference state at `t` [s]: the planned hip and the joints by the legs'
    /// inverse kinematics to the lowered ankles. A leg that cannot reach its lowered ankle (a
    /// knee within the penetration of straight) is pulled to just within reach.
    pub fn eval_exact(&self, t: f64) -> ReferenceState {
        let body = self.pattern.body(t);
        let ankles = self.lowered(t, body.ankles);
        let biped = self.pattern.biped();
        let hip = body.hip;
        let [r, l] = ankles.map(|ankle| leg(biped, &hip, &ankle));
        let (q, v, a) = whole_body_state(&hip, &r, &l);
        ReferenceState { q, v, a }
    }

    /// The six joints of [`GroundReference::eval`] as a motion driver's target.
    pub fn joint_target(&self, t: f64) -> JointTarget {
        if let Some(j) = self.table.as_ref().and_then(|tab| tab.eval_joints(t)) {
            return j;
        }
        let s = self.eval_exact(t);
        let j = walkspec_model::joint_part;
        JointTarget {
            q: j(&s.q),
            v: j(&s.v),
            a: j(&s.a),
        }
    }
}

/// [N] A foot carrying less than this along its normal does not slip (its slide holds).
const SLIP_MIN_LOAD: f64 = 1.0;

/// [-] The largest tangential-to-friction-limit ratio the slip compensation follows.
const SLIP_MAX_RATIO: f64 = 0.95;

/// [m] A foot's slide along the ground over the samples (spacing `dt` [s]): the integral
/// of its slip speeds while loaded (`slips[k].0` [m/s], NaN unloaded), and over each
/// unloaded stretch (a swing) a straight line from the slide at lift-off back to zero at the
/// next touch-down (the swing lands where planned; a stretch to the end of the walk holds).
fn slide(slips: &[(f64, [f64; 2])], dt: f64) -> Vec<f64> {
    let n = slips.len();
    let mut out = vec![0.0; n];
    let mut d = 0.0;
    let mut k = 0;
    while k < n {
        if slips[k].0.is_nan() {
            let start = k;
            while k < n && slips[k].0.is_nan() {
                k += 1;
            }
            let ends = k < n;
            for (j, o) in out.iter_mut().enumerate().take(k).skip(start) {
                let u = (j - start + 1) as f64 / (k - start + 1) as f64;
                *o = if ends { d * (1.0 - u) } else { d };
            }
            if ends {
                d = 0.0;
            }
            continue;
        }
        d += slips[k].0 * dt;
        out[k] = d;
        k += 1;
    }
    out
}

/// The contact schedule of `pattern` on `ground` with load-dependent ramps: each ramp
/// lasts `max(ramp, delta / ramp_rate)` (at most `max_ramp`), `delta` the penetration of the
/// point's load one shortest ramp inside its contact interval with every touching point fully
/// weighted (see [`ReferenceSettings`]).
///
/// Errors: invalid settings; a shortest ramp longer than half a contact interval.
pub fn planned_schedule(
    model: &Model,
    data: &mut Data,
    ground: &Ground,
    pattern: &Pattern,
    settings: &ReferenceSettings,
) -> Result<ContactSchedule, ReactionError> {
    settings.validate()?;
    let exponent = ground.normal.static_exponent();
    let mut load_depth = |i: usize, t: f64| {
        let (s, body) = pattern.eval_with_body(t);
        let w = touching(s.contacts);
        let r = distribute(model, data, &s.q, &s.v, &s.a, w, exponent);
        let f = r.forces[i];
        let normal = ground.normal_at(body.ankles[i / 2].pos.x);
        ground
            .normal
            .static_depth(f[0] * normal[0] + f[1] * normal[1])
    };
    let (r0, rate, rmax) = (settings.ramp, settings.ramp_rate, settings.max_ramp);
    ContactSchedule::with_ramps(pattern, r0, |i, a, b| {
        let mut len = |t: f64| (load_depth(i, t) / rate).clamp(r0, rmax);
        let r_in = if a.is_finite() { len(a + r0) } else { r0 };
        let r_out = if b.is_finite() { len(b - r0) } else { r0 };
        (r_in, r_out)
    })
}

/// Weights 1 for the points `[heel_R, toe_R, heel_L, toe_L]` that touch under the feet's
/// contacts `[right, left]`, 0 for the others.
pub fn touching(feet: [FootContact; 2]) -> [f64; POINTS] {
    std::array::from_fn(|j| {
        let on = match feet[j / 2] {
            FootContact::Flat => true,
            FootContact::ToePivot => j % 2 == 1,
            FootContact::HeelPivot => j % 2 == 0,
            FootContact::Air => false,
        };
        if on { 1.0 } else { 0.0 }
    })
}

/// [m] A weighted point the body's tilt lifts off is raised at most about this much (a
/// smooth saturation, `tanh`): enough to keep its correction smooth through zero.
const MAX_LIFT: f64 = 5e-4;

/// [m] Bisection steps of [`depth_for`]: the bracket (at most a few centimetres) shrinks
/// below 1e-14 m.
const DEPTH_ITERATIONS: usize = 50;

/// Steps of [`secant_root`] at most; it usually needs three to six.
const SECANT_STEPS: usize = 24;

/// [-] [`secant_root`] stops where the computed force meets the asked one to this relative
/// difference: about 50 ulps, a relative depth error of about 7e-15 (`n ~ d^1.5`).
const FORCE_TOL: f64 = 1e-14;

/// The root of `n(d) = force` in `(0, hi]` [m] (`f_hi = n(hi)`, at least `force`; `n(0) =
/// 0`; `n ~ d^p` at rest) by secant steps kept inside the bracket the evaluations so far
/// give (its middle where a step would leave it): from the static depth `stat`, a step along
/// the law at rest (`d (force / n(d))^(1/p)`), then secants, until the force is met to
/// [`FORCE_TOL`] or the bracket is a relative 1e-15 wide (a root on a jump of the law: its
/// middle). `Err` with the bracket `(a, b)` if neither happens within [`SECANT_STEPS`].
fn secant_root(
    n: impl Fn(f64) -> f64,
    force: f64,
    p: f64,
    stat: f64,
    hi: f64,
    f_hi: f64,
) -> Result<f64, (f64, f64)> {
    let (mut a, mut b) = (0.0f64, hi);
    if (f_hi - force).abs() <= FORCE_TOL * force {
        return Ok(hi);
    }
    let mut x = stat.min(hi);
    let mut last: Option<(f64, f64)> = None;
    for _ in 0..SECANT_STEPS {
        let fx = n(x);
        if fx < force {
            a = a.max(x);
        } else {
            b = b.min(x);
        }
        if (fx - force).abs() <= FORCE_TOL * force {
            return Ok(x);
        }
        if b - a <= 1e-15 * b {
            return Ok(0.5 * (a + b));
        }
        let next = match last {
            None => x * rest_ratio(force / fx, p),
            Some((xp, fp)) => x - (fx - force) * (x - xp) / (fx - fp),
        };
        last = Some((x, fx));
        x = if next > a && next < b {
            next
        } else {
            0.5 * (a + b)
        };
    }
    Err((a, b))
}

/// `r^(1/p)` [-], with `cbrt` for Hertz's `p = 1.5` (`powf` costs several times more).
#[inline]
fn rest_ratio(r: f64, p: f64) -> f64 {
    if p == 1.5 {
        (r * r).cbrt()
    } else if p == 1.0 {
        r
    } else {
        r.powf(1.0 / p)
    }
}

/// Whether the computed force of `law` at the end of a step is monotone in the depth up to
/// a relative 2e-14 (so that the root [`secant_root`] meets to [`FORCE_TOL`] is the root, to
/// rounding, and not a wiggle of it):
/// - the spring-damper's `K d + D (d - prev) / h` with `K, D >= 0`: every operation rounds
///   monotonically, so it is monotone exactly;
/// - Hertz's `K (1 + c g(rate)) d sqrt(d)` likewise, but for the `tanh` of the damping shape
///   `g`, within a few ulps (~4e-16) of the exact, monotone one: that moves the force by a
///   relative `(2 c ulps + 3 eps (1 + c)) / (1 - c)` at most (the shape is at least `1 - c`),
///   below 2e-14 for a damping ratio `c <= 0.9` (a restitution of 0.23 or more; the default
///   ground's is 0.4, `c = 0.72`, 4e-15). A nearly plastic ground (`c` near 1) has shapes
///   near zero on rebound, where rounding is relatively larger: the plain bisection.
fn monotone_to_rounding(law: &NormalLawConfig) -> bool {
    match law {
        NormalLawConfig::SpringDamper(l) => l.stiffness >= 0.0 && l.damping >= 0.0,
        NormalLawConfig::Hertz(l) => {
            let c = l.damping_ratio();
            (0.0..=0.9).contains(&c) && l.stiffness() >= 0.0 && l.transition_velocity > 0.0
        }
    }
}

/// [m] The depth at the end of a step of `h` [s] from depth `prev` [m] at which the normal
/// law carries `force` [N] with the depth rate `(depth - prev) / h` of that step (implicit
/// Euler): the law's force grows with the depth at the step's end (the depth and its rate
/// both grow), so the root is unique; it lies between 0 and a depth that surely carries the
/// force. Where the law jumps (eq. 7's damping shape at `|rate| = v_t`) the root is the
/// jump.
///
/// Where [`monotone_to_rounding`] holds (`monotone`, decided once per reference, not per
/// call) the root is found by [`secant_root`] (about five evaluations of the law on the
/// default ground), falling back to the bisection of what bracket it leaves; otherwise by a
/// plain bisection of 50 steps (51 evaluations).
fn depth_for(law: &impl NormalLaw, monotone: bool, force: f64, prev: f64, h: f64) -> f64 {
    if force <= 0.0 {
        return 0.0;
    }
    let n = |d: f64| law.normal_force(d, (d - prev) / h);
    let mut lo = 0.0;
    // At or beyond `prev` the rate is >= 0, so the force is at least the static one.
    let stat = law.static_depth(force);
    let mut hi = prev.max(stat) * (1.0 + 1e-12) + 1e-15;
    let f_hi = n(hi);
    if f_hi < force {
        // Only a law whose force falls with a penetrating rate could get here.
        return hi;
    }
    if monotone {
        match secant_root(n, force, law.static_exponent(), stat, hi, f_hi) {
            Ok(d) => return d,
            Err((a, b)) => (lo, hi) = (a, b),
        }
    }
    for _ in 0..DEPTH_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if n(mid) < force {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Joint angles, speeds and accelerations of one leg, the ankle pulled to 1 um within reach
/// if need be (keeping its speed and acceleration); all zero should even that fail (a hip
/// or ankle motion that is not finite).
fn leg(biped: &Biped, hip: &Motion2, ankle: &Motion2) -> LegJoints {
    if let Ok(j) = leg_ik(biped, hip, ankle) {
        return j;
    }
    let m = within_reach(biped, hip, ankle);
    leg_ik(biped, hip, &m).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkspec_dynamics::Hertz;

    /// [`depth_for`] with the law's own [`monotone_to_rounding`], as the reference's build
    /// calls it.
    fn depth_for_law(law: &NormalLawConfig, force: f64, prev: f64, h: f64) -> f64 {
        depth_for(law, monotone_to_rounding(law), force, prev, h)
    }

    fn hertz() -> Hertz {
        Hertz {
            youngs_modulus: 2.8e7,
            radius: 0.05,
            restitution: 0.4,
            transition_velocity: 0.02,
        }
    }

    /// The depth carries the force at the rate of the step that reaches it: the law
    /// evaluated there returns the force to the bisection's resolution (50 halvings of a
    /// millimetre-sized bracket: 1e-15 m, a relative force error far below 1e-9); at rest it
    /// is the static depth; no force, no depth.
    #[test]
    fn depth_for_inverts_the_law_with_its_rate() {
        let law = NormalLawConfig::Hertz(hertz());
        let h = 2e-3;
        for force in [1.0, 50.0, 300.0, 600.0] {
            let d_static = law.static_depth(force);
            // From rest at that depth: rate zero, the static depth.
            let d = depth_for_law(&law, force, d_static, h);
            assert!((d - d_static).abs() < 1e-12, "{d} vs {d_static}");
            // Loading from shallower: the damping carries part, so less depth is needed.
            for prev in [0.0, 0.5 * d_static] {
                let d = depth_for_law(&law, force, prev, h);
                let back = law.normal_force(d, (d - prev) / h);
                assert!((back - force).abs() < 1e-9 * force, "{force}: {back}");
                assert!(d <= d_static && d >= prev, "{prev} {d} {d_static}");
            }
            // Unloading from deeper: less damping support, more depth than the static one
            // would need at the slower rate... but never beyond the previous depth.
            let prev = 2.0 * d_static;
            let d = depth_for_law(&law, force, prev, h);
            let back = law.normal_force(d, (d - prev) / h);
            assert!((back - force).abs() < 1e-9 * force || d == 0.0, "{back}");
        }
        assert_eq!(depth_for_law(&law, 0.0, 1e-3, h), 0.0);
        assert_eq!(depth_for_law(&law, -5.0, 1e-3, h), 0.0);
    }

    /// The plain bisection of 50 steps, the law evaluated at every midpoint: `depth_for`'s
    /// own path for a law not monotone to rounding.
    fn plain_bisection(law: &impl NormalLaw, force: f64, prev: f64, h: f64) -> f64 {
        depth_for(law, false, force, prev, h)
    }

    /// A law that counts its evaluations.
    struct Counted<L> {
        law: L,
        calls: std::cell::Cell<usize>,
    }

    impl<L: NormalLaw> NormalLaw for Counted<L> {
        fn normal_force(&self, depth: f64, depth_rate: f64) -> f64 {
            self.calls.set(self.calls.get() + 1);
            self.law.normal_force(depth, depth_rate)
        }
        fn static_depth(&self, force: f64) -> f64 {
            self.law.static_depth(force)
        }
        fn static_exponent(&self) -> f64 {
            self.law.static_exponent()
        }
    }

    /// xorshift64*: a deterministic uniform in [0, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The secant's root is the plain bisection's to a relative 1e-13 (both carry the force
    /// to their resolution) over 20,000 random steps per law (forces 1 mN to 2 kN, previous
    /// depths zero, static or 0.01 to 100 times the static depth, steps of 0.1, 2 and 20
    /// ms): the default Hertz ground, one with a tiny transition velocity (most rates beyond
    /// it, many roots on the shape's jump), one at the largest damping ratio the secant is
    /// used for (0.9), the spring-damper with and without damping; with the tiny transition
    /// velocity, some (25) roots are on the jump. For the default ground the secant
    /// evaluates the law fewer than 6 times a call (4.7 on these cases; the plain
    /// bisection: 51).
    #[test]
    fn depth_secant_agrees_with_the_plain_bisection() {
        let laws = [
            NormalLawConfig::Hertz(hertz()),
            NormalLawConfig::Hertz(Hertz {
                transition_velocity: 1e-4,
                ..hertz()
            }),
            NormalLawConfig::Hertz(Hertz {
                restitution: 0.23,
                ..hertz()
            }),
            NormalLawConfig::SpringDamper(walkspec_dynamics::SpringDamper {
                stiffness: 2e5,
                damping: 2e3,
            }),
            NormalLawConfig::SpringDamper(walkspec_dynamics::SpringDamper {
                stiffness: 2e5,
                damping: 0.0,
            }),
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for (i, law) in laws.iter().enumerate() {
            assert!(monotone_to_rounding(law), "law {i}");
            let counted = Counted {
                law: *law,
                calls: std::cell::Cell::new(0),
            };
            let cases = 20_000;
            let mut on_jump = 0;
            for _ in 0..cases {
                let force = 1e-3 * 10f64.powf(6.3 * uniform(&mut state));
                let stat = law.static_depth(force);
                let prev = match (4.0 * uniform(&mut state)) as usize {
                    0 => 0.0,
                    1 => stat,
                    _ => stat * 10f64.powf(4.0 * uniform(&mut state) - 2.0),
                };
                let h = [1e-4, 2e-3, 2e-2][(3.0 * uniform(&mut state)) as usize];
                let want = plain_bisection(law, force, prev, h);
                let got = depth_for(&counted, true, force, prev, h);
                assert!(
                    (got - want).abs() <= 1e-13 * want,
                    "law {i}: force {force} prev {prev} h {h}: {got} vs {want}"
                );
                if let NormalLawConfig::Hertz(hz) = law {
                    let rate = (got - prev) / h;
                    if (rate.abs() - hz.transition_velocity).abs() <= 1e-9 * hz.transition_velocity
                    {
                        on_jump += 1;
                    }
                }
            }
            let per_call = counted.calls.get() as f64 / cases as f64;
            if i == 0 {
                assert!(per_call < 6.0, "{per_call} evaluations a call");
            }
            if i == 1 {
                assert!(on_jump >= 10, "{on_jump} roots on the jump");
            }
        }
    }

    /// A root on the jump of Hertz's damping shape (at a depth rate of `v_t`: the force
    /// jumps from `tanh(2.5)` to the full damping): on the jump, as the plain bisection.
    #[test]
    fn depth_secant_finds_a_root_on_the_shape_jump() {
        let law = hertz();
        let config = NormalLawConfig::Hertz(law);
        let (prev, h) = (1e-4, 2e-3);
        let jump = prev + law.transition_velocity * h;
        let k = law.stiffness() * jump * jump.sqrt();
        let c = law.damping_ratio();
        for u in [0.01, 0.5, 0.99] {
            let force = k * (1.0 + c * (2.5f64.tanh() + u * (1.0 - 2.5f64.tanh())));
            let d = depth_for_law(&config, force, prev, h);
            let plain = plain_bisection(&law, force, prev, h);
            assert!((d - plain).abs() < 1e-15 * jump, "{d} vs {plain}");
            assert!((d - jump).abs() < 1e-15 * jump, "{d} vs {jump}");
        }
    }

    /// The secant is used only where the computed force is monotone to rounding: not for a
    /// nearly plastic Hertz ground (damping ratio above 0.9), nor a negative damping.
    #[test]
    fn depth_secant_only_for_laws_monotone_to_rounding() {
        assert!(monotone_to_rounding(&NormalLawConfig::Hertz(hertz())));
        for restitution in [0.0, 0.2] {
            let law = NormalLawConfig::Hertz(Hertz {
                restitution,
                ..hertz()
            });
            assert!(!monotone_to_rounding(&law), "{restitution}");
        }
        let pulling = NormalLawConfig::SpringDamper(walkspec_dynamics::SpringDamper {
            stiffness: 2e5,
            damping: -1.0,
        });
        assert!(!monotone_to_rounding(&pulling));
    }

    #[test]
    fn table_settings_are_checked() {
        let ok = ReferenceSettings::default();
        for (step, tol) in [
            (0.0, 0.01),
            (1e-5, 0.01),
            (5e-3, f64::INFINITY),
            (1e-3, 1e-9),
        ] {
            let s = ReferenceSettings {
                table_step: step,
                table_accel_tol: tol,
                ..ok
            };
            assert!(s.validate().is_ok(), "{step} {tol}");
        }
        for step in [-1e-3, 9e-6, 5.1e-3, f64::NAN, f64::INFINITY] {
            let s = ReferenceSettings {
                table_step: step,
                ..ok
            };
            let e = s.validate().unwrap_err().to_string();
            assert!(
                e.contains("table_step") && e.contains("[1e-5, 5e-3]"),
                "{e}"
            );
        }
        for tol in [0.0, -1.0, f64::NAN] {
            let s = ReferenceSettings {
                table_accel_tol: tol,
                ..ok
            };
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("table_accel_tol"), "{e}");
        }
    }

    #[test]
    fn a_foot_slides_while_loaded_and_its_swing_takes_it_back() {
        let nan = f64::NAN;
        let t = [1.0, 0.0];
        // Loaded at -2 mm/s for 4 samples (dt = 0.5 s), a swing of 3, loaded again, a final
        // unloaded stretch (the walk's end) holds.
        let v = [
            -2e-3, -2e-3, -2e-3, -2e-3, nan, nan, nan, 1e-3, 1e-3, nan, nan,
        ];
        let slips: Vec<(f64, [f64; 2])> = v.iter().map(|&x| (x, t)).collect();
        let d = slide(&slips, 0.5);
        let want = [
            -1e-3, -2e-3, -3e-3, -4e-3, -3e-3, -2e-3, -1e-3, 0.5e-3, 1e-3, 1e-3, 1e-3,
        ];
        for (a, b) in d.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{d:?}");
        }
    }
}

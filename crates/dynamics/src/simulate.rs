//! Simulation of the biped on the ground (Huang et al. 1999, eq. 9 with eqs. 6-8):
//! motion-driven (as DADS: joints follow a pattern, the base is free, the drive torques are
//! measured) and torque-driven (all nine coordinates free under a controller's torques).
//!
//! One [`Simulator`] holds the model, its workspace and the integrators, sized once; stepping
//! never allocates, outputs are preallocated with their final capacity.

use serde::{Deserialize, Serialize};
use walkspec_model::Biped;

use crate::algorithms::{aba_with_contacts, base_inertia, contact_points, rnea_with_contacts};
use crate::contact::{Ground, PointContact};
use crate::data::Data;
use crate::error::{DynamicsError, StateSnapshot};
use crate::integrate::{AdaptiveControl, Integrator, IntegratorKind, IntegratorStats, OdeSystem};
use crate::model::Model;

/// Parameters of a simulation run. Every field has a default (see [`SimParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// The integrator (default [`IntegratorKind::DormandPrince`]: on stiff contact it reaches
    /// a given torque accuracy with the fewest RHS evaluations, see
    /// `docs/method/dynamics-sim.md`).
    pub integrator: IntegratorKind,
    /// [s] Fixed step of RK4 and semi-implicit Euler (an output interval is split into
    /// equal steps of at most `dt`); first trial step of Dormand-Prince (default 1e-3).
    pub dt: f64,
    /// [s] Interval of the output samples, independent of the steps (default 1e-3).
    pub output_interval: f64,
    /// [-] Relative tolerance of Dormand-Prince (default 1e-5).
    pub rtol: f64,
    /// [m, m/s, rad, rad/s] Absolute tolerance of Dormand-Prince (default 1e-7).
    pub atol: f64,
    /// [s] Smallest step of Dormand-Prince; needing less is an error (default 1e-9).
    pub dt_min: f64,
    /// [s] Largest step of Dormand-Prince (default 1e-2).
    pub dt_max: f64,
    /// [m] Divergence guard: largest penetration of any contact point (default 0.05).
    pub max_penetration: f64,
    /// [m/s] Divergence guard: largest speed of the hip point (default 20).
    pub max_base_speed: f64,
    /// [rad/s] Divergence guard: largest trunk or joint angular speed (default 200).
    pub max_angular_speed: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            integrator: IntegratorKind::DormandPrince,
            dt: 1e-3,
            output_interval: 1e-3,
            rtol: 1e-5,
            atol: 1e-7,
            dt_min: 1e-9,
            dt_max: 1e-2,
            max_penetration: 0.05,
            max_base_speed: 20.0,
            max_angular_speed: 200.0,
        }
    }
}

impl SimParams {
    /// Checks every field; the error names the first bad field, its value and the range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let pos = |field: &str, x: f64, unit: &str| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(DynamicsError::invalid(
                    field,
                    x,
                    format!("finite and > 0 {unit}"),
                ))
            }
        };
        pos("dt", self.dt, "s")?;
        pos("output_interval", self.output_interval, "s")?;
        pos("rtol", self.rtol, "")?;
        pos("atol", self.atol, "")?;
        pos("dt_min", self.dt_min, "s")?;
        pos("dt_max", self.dt_max, "s")?;
        if self.dt_min > self.dt_max {
            return Err(DynamicsError::invalid(
                "dt_min",
                self.dt_min,
                format!("<= dt_max = {} s", self.dt_max),
            ));
        }
        pos("max_penetration", self.max_penetration, "m")?;
        pos("max_base_speed", self.max_base_speed, "m/s")?;
        pos("max_angular_speed", self.max_angular_speed, "rad/s")?;
        Ok(())
    }

    /// Parses a RON document (missing fields take their defaults) and validates it.
    pub fn from_ron_str(text: &str) -> Result<SimParams, DynamicsError> {
        let p: SimParams = ron::from_str(text).map_err(|e| DynamicsError::from_ron(&e))?;
        p.validate()?;
        Ok(p)
    }

    fn control(&self) -> AdaptiveControl {
        AdaptiveControl {
            rtol: self.rtol,
            atol: self.atol,
            dt_min: self.dt_min,
            dt_max: self.dt_max,
        }
    }
}

/// Joint angles, speeds and accelerations in the order
/// `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointTarget {
    /// [rad] Joint angles.
    pub q: [f64; 6],
    /// [rad/s] Joint speeds.
    pub v: [f64; 6],
    /// [rad/s^2] Joint accelerations.
    pub a: [f64; 6],
}

/// A joint-torque controller of the torque-driven mode: writes the six joint torques [N m]
/// at time `t` [s] from the state `q`, `v` (nine each). Closures
/// `FnMut(f64, &[f64; 9], &[f64; 9], &mut [f64; 6])` are controllers.
pub trait Controller {
    /// Writes the joint torques [N m] `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    fn torque(&mut self, t: f64, q: &[f64; 9], v: &[f64; 9], tau: &mut [f64; 6]);
}

impl<F: FnMut(f64, &[f64; 9], &[f64; 9], &mut [f64; 6])> Controller for F {
    #[inline]
    fn torque(&mut self, t: f64, q: &[f64; 9], v: &[f64; 9], tau: &mut [f64; 6]) {
        self(t, q, v, tau)
    }
}

/// PD tracking with feed-forward and torque saturation:
/// `tau = clamp(tau_ff + kp (q_ref - q) + kd (v_ref - v), -limit, limit)` per joint.
///
/// `reference(t, target, tau_ff)` writes the reference motion and the feed-forward torque
/// [N m] (`tau_ff` is zeroed before each call).
#[derive(Debug, Clone)]
pub struct PdFeedForward<R> {
    /// [N m/rad] Proportional gains per joint.
    pub kp: [f64; 6],
    /// [N m s/rad] Derivative gains per joint.
    pub kd: [f64; 6],
    /// [N m] Torque limits per joint (symmetric, > 0; `f64::INFINITY` for none).
    pub torque_limit: [f64; 6],
    /// The reference: `FnMut(t [s], &mut JointTarget, &mut [f64; 6] feed-forward [N m])`.
    pub reference: R,
    target: JointTarget,
}

impl<R: FnMut(f64, &mut JointTarget, &mut [f64; 6])> PdFeedForward<R> {
    /// A controller from gains, limits and a reference.
    pub fn new(kp: [f64; 6], kd: [f64; 6], torque_limit: [f64; 6], reference: R) -> Self {
        PdFeedForward {
            kp,
            kd,
            torque_limit,
            reference,
            target: JointTarget::default(),
        }
    }
}

impl<R: FnMut(f64, &mut JointTarget, &mut [f64; 6])> Controller for PdFeedForward<R> {
    fn torque(&mut self, t: f64, q: &[f64; 9], v: &[f64; 9], tau: &mut [f64; 6]) {
        *tau = [0.0; 6];
        (self.reference)(t, &mut self.target, tau);
        for j in 0..6 {
            let u = tau[j]
                + self.kp[j] * (self.target.q[j] - q[3 + j])
                + self.kd[j] * (self.target.v[j] - v[3 + j]);
            tau[j] = u.clamp(-self.torque_limit[j], self.torque_limit[j]);
        }
    }
}

/// The output of a simulation: samples at a fixed interval, independent of the steps.
///
/// Every field is a vector with one entry per sample, in time order. Vectors are reserved
/// to their final length before a run starts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimOutput {
    /// [s] Sample times.
    pub t: Vec<f64>,
    /// [m, m, rad, rad x 6] Generalized coordinates.
    pub q: Vec<[f64; 9]>,
    /// [m/s, m/s, rad/s x 7] Generalized velocities.
    pub v: Vec<[f64; 9]>,
    /// [m/s^2, m/s^2, rad/s^2 x 7] Generalized accelerations.
    pub a: Vec<[f64; 9]>,
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`: those the
    /// drives must supply (motion-driven) or the controller applied (torque-driven).
    pub tau: Vec<[f64; 6]>,
    /// [N] World-frame contact forces `[fx, fz]` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub contact_force: Vec<[[f64; 2]; 4]>,
    /// [m] Penetration depth per point (negative: above the ground).
    pub penetration: Vec<[f64; 4]>,
    /// [m] Centre of pressure x: `sum F_n,k x_k / sum F_n,k` over the contact points' world x;
    /// `None` when the total normal force is not positive (no contact).
    pub cop_x: Vec<Option<f64>>,
    /// [N] Total normal force `sum F_n,k` (along the ground normal).
    pub normal_force: Vec<f64>,
    /// Integrator work of the run (steps, RHS evaluations including one per sample).
    pub stats: IntegratorStats,
}

impl SimOutput {
    /// An empty output with room for `samples` samples.
    pub fn with_capacity(samples: usize) -> Self {
        SimOutput {
            t: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples),
            v: Vec::with_capacity(samples),
            a: Vec::with_capacity(samples),
            tau: Vec::with_capacity(samples),
            contact_force: Vec::with_capacity(samples),
            penetration: Vec::with_capacity(samples),
            cop_x: Vec::with_capacity(samples),
            normal_force: Vec::with_capacity(samples),
            stats: IntegratorStats::default(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Removes every sample, keeping the capacity.
    pub fn clear(&mut self) {
        self.t.clear();
        self.q.clear();
        self.v.clear();
        self.a.clear();
        self.tau.clear();
        self.contact_force.clear();
        self.penetration.clear();
        self.cop_x.clear();
        self.normal_force.clear();
        self.stats = IntegratorStats::default();
    }

    fn reserve_total(&mut self, samples: usize) {
        let more = samples.saturating_sub(self.t.len());
        self.t.reserve(more);
        self.q.reserve(more);
        self.v.reserve(more);
        self.a.reserve(more);
        self.tau.reserve(more);
        self.contact_force.reserve(more);
        self.penetration.reserve(more);
        self.cop_x.reserve(more);
        self.normal_force.reserve(more);
    }

    fn push(&mut self, s: &Sample) {
        self.t.push(s.t);
        self.q.push(s.q);
        self.v.push(s.v);
        self.a.push(s.a);
        self.tau.push(s.tau);
        self.contact_force.push(s.forces);
        self.penetration.push(s.depth);
        self.cop_x.push(s.cop_x);
        self.normal_force.push(s.normal_force);
    }
}

/// Everything evaluated at one state.
#[derive(Debug, Clone, Copy, Default)]
struct Sample {
    t: f64,
    q: [f64; 9],
    v: [f64; 9],
    a: [f64; 9],
    tau: [f64; 6],
    forces: [[f64; 2]; 4],
    depth: [f64; 4],
    cop_x: Option<f64>,
    normal_force: f64,
}

impl Sample {
    fn is_finite(&self) -> bool {
        self.q
            .iter()
            .chain(&self.v)
            .chain(&self.a)
            .chain(&self.tau)
            .chain(self.forces.iter().flatten())
            .chain(&self.depth)
            .all(|x| x.is_finite())
            && self.normal_force.is_finite()
    }
}

/// Smallest total normal force [N] for which the centre of pressure is defined: below it
/// the ratio is dominated by rounding (the robot weighs ~600 N).
const COP_MIN_FORCE: f64 = 1e-9;

/// Contact forces and depths of the four points; centre of pressure and total normal force.
#[inline]
fn contacts(
    model: &Model,
    data: &mut Data,
    ground: &Ground,
    q: &[f64; 9],
    v: &[f64; 9],
    forces: &mut [[f64; 2]; 4],
    depth: &mut [f64; 4],
) -> (Option<f64>, f64) {
    let points = contact_points(model, data, q, v);
    let mut total = 0.0;
    let mut moment = 0.0;
    for k in 0..4 {
        let c: PointContact = ground.contact(points[k].pos, points[k].vel);
        forces[k] = c.force;
        depth[k] = c.depth;
        total += c.normal;
        moment += c.normal * points[k].pos[0];
    }
    let cop = if total > COP_MIN_FORCE {
        Some(moment / total)
    } else {
        None
    };
    (cop, total)
}

/// Solves the 3x3 symmetric positive definite system `m x = b` by Cholesky.
#[inline]
fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> [f64; 3] {
    let l00 = m[0][0].sqrt();
    let l10 = m[1][0] / l00;
    let l20 = m[2][0] / l00;
    let l11 = (m[1][1] - l10 * l10).sqrt();
    let l21 = (m[2][1] - l20 * l10) / l11;
    let l22 = (m[2][2] - l20 * l20 - l21 * l21).sqrt();
    let y0 = b[0] / l00;
    let y1 = (b[1] - l10 * y0) / l11;
    let y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
    let x2 = y2 / l22;
    let x1 = (y1 - l21 * x2) / l11;
    let x0 = (y0 - l10 * x1 - l20 * x2) / l00;
    [x0, x1, x2]
}

/// Motion-driven system: state `[x_b, z_b, phi_b, vx_b, vz_b, w_b]`.
struct MotionSystem<'a, J> {
    model: &'a Model,
    data: &'a mut Data,
    ground: &'a Ground,
    joints: &'a mut J,
    target: JointTarget,
    guards: Guards,
}

impl<J: FnMut(f64, &mut JointTarget)> MotionSystem<'_, J> {
    fn full_state(&mut self, t: f64, x: &[f64; 6]) -> ([f64; 9], [f64; 9]) {
        (self.joints)(t, &mut self.target);
        let mut q = [0.0; 9];
        let mut v = [0.0; 9];
        q[..3].copy_from_slice(&x[..3]);
        v[..3].copy_from_slice(&x[3..]);
        q[3..].copy_from_slice(&self.target.q);
        v[3..].copy_from_slice(&self.target.v);
        (q, v)
    }

    /// Full evaluation: base acceleration and, if `torques`, the drive torques.
    fn evaluate(&mut self, t: f64, x: &[f64; 6], torques: bool) -> Sample {
        let (q, v) = self.full_state(t, x);
        let mut s = Sample {
            t,
            q,
            v,
            ..Sample::default()
        };
        let (cop, total) = contacts(
            self.model,
            self.data,
            self.ground,
            &q,
            &v,
            &mut s.forces,
            &mut s.depth,
        );
        s.cop_x = cop;
        s.normal_force = total;
        let mut a = [0.0; 9];
        a[3..].copy_from_slice(&self.target.a);
        // rnea_with_contacts(q, v, [0, a_j], F)_b = rnea_b - (J^T F)_b.
        let r = rnea_with_contacts(self.model, self.data, &q, &v, &a, &s.forces);
        let rb = [-r[0], -r[1], -r[2]];
        let mbb = base_inertia(self.model, self.data, &q);
        let ab = solve3(&mbb, &rb);
        a[..3].copy_from_slice(&ab);
        s.a = a;
        if torques {
            let tau = rnea_with_contacts(self.model, self.data, &q, &v, &a, &s.forces);
            s.tau.copy_from_slice(&tau[3..]);
        }
        s
    }
}

impl<J: FnMut(f64, &mut JointTarget)> OdeSystem<6> for MotionSystem<'_, J> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64; 6], dxdt: &mut [f64; 6]) {
        let s = self.evaluate(t, x, false);
        dxdt[..3].copy_from_slice(&x[3..]);
        dxdt[3..].copy_from_slice(&s.a[..3]);
    }
}

/// Torque-driven system: state `[q (9), v (9)]`.
struct TorqueSystem<'a, C> {
    model: &'a Model,
    data: &'a mut Data,
    ground: &'a Ground,
    controller: &'a mut C,
    guards: Guards,
}

impl<C: Controller> TorqueSystem<'_, C> {
    fn evaluate(&mut self, t: f64, x: &[f64; 18]) -> Sample {
        let (q, v) = split18(x);
        let mut s = Sample {
            t,
            q,
            v,
            ..Sample::default()
        };
        self.controller.torque(t, &q, &v, &mut s.tau);
        let (cop, total) = contacts(
            self.model,
            self.data,
            self.ground,
            &q,
            &v,
            &mut s.forces,
            &mut s.depth,
        );
        s.cop_x = cop;
        s.normal_force = total;
        let mut tau9 = [0.0; 9];
        tau9[3..].copy_from_slice(&s.tau);
        s.a = *aba_with_contacts(self.model, self.data, &q, &v, &tau9, &s.forces);
        s
    }
}

impl<C: Controller> OdeSystem<18> for TorqueSystem<'_, C> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64; 18], dxdt: &mut [f64; 18]) {
        let s = self.evaluate(t, x);
        dxdt[..9].copy_from_slice(&x[9..]);
        dxdt[9..].copy_from_slice(&s.a);
    }
}

#[inline]
fn split18(x: &[f64; 18]) -> ([f64; 9], [f64; 9]) {
    let mut q = [0.0; 9];
    let mut v = [0.0; 9];
    q.copy_from_slice(&x[..9]);
    v.copy_from_slice(&x[9..]);
    (q, v)
}

/// The divergence guards of [`SimParams`].
#[derive(Debug, Clone, Copy)]
struct Guards {
    max_penetration: f64,
    max_base_speed: f64,
    max_angular_speed: f64,
}

impl Guards {
    fn new(p: &SimParams) -> Self {
        Guards {
            max_penetration: p.max_penetration,
            max_base_speed: p.max_base_speed,
            max_angular_speed: p.max_angular_speed,
        }
    }

    /// Checks a full state; the error is [`DynamicsError::Diverged`] at `t`.
    fn check(
        &self,
        model: &Model,
        data: &mut Data,
        ground: &Ground,
        t: f64,
        q: &[f64; 9],
        v: &[f64; 9],
    ) -> Result<(), DynamicsError> {
        let diverged = |reason: String| DynamicsError::Diverged {
            time: t,
            reason,
            state: Box::new(StateSnapshot { q: *q, v: *v }),
        };
        if let Some(i) = q.iter().chain(v).position(|x| !x.is_finite()) {
            let what = if i < 9 { "q" } else { "v" };
            return Err(diverged(format!("non-finite {what}[{}]", i % 9)));
        }
        let speed = v[0].hypot(v[1]);
        if speed > self.max_base_speed {
            return Err(diverged(format!(
                "base speed {speed:.6} m/s beyond the guard {} m/s",
                self.max_base_speed
            )));
        }
        if let Some(i) = v[2..].iter().position(|w| w.abs() > self.max_angular_speed) {
            return Err(diverged(format!(
                "angular speed v[{}] = {:.6} rad/s beyond the guard {} rad/s",
                i + 2,
                v[i + 2],
                self.max_angular_speed
            )));
        }
        let points = contact_points(model, data, q, v);
        for (k, p) in points.iter().enumerate() {
            let d = ground.depth(p.pos);
            if d > self.max_penetration {
                return Err(diverged(format!(
                    "penetration of contact point {k} {d:.6} m beyond the guard {} m",
                    self.max_penetration
                )));
            }
        }
        Ok(())
    }
}

/// The simulator: model, workspace, ground, parameters and integrators, sized once.
///
/// Runs write into a caller-owned [`SimOutput`]; the steps never allocate.
///
/// ```
/// use walkspec_dynamics::{Ground, JointTarget, SimOutput, SimParams, Simulator};
/// use walkspec_model::Biped;
///
/// let biped = Biped::huang1999();
/// let mut sim = Simulator::new(&biped, Ground::huang1999(), SimParams::default()).unwrap();
/// // Stand still in the zero pose, starting settled on the ground.
/// let z = sim.static_base_height(&[0.0; 9]).unwrap();
/// let hold = |_t: f64, j: &mut JointTarget| *j = JointTarget::default();
/// let mut out = SimOutput::default();
/// sim.run_motion_driven(0.0, [0.0, z, 0.0], [0.0; 3], 0.1, hold, &mut out).unwrap();
/// assert_eq!(out.len(), 101);
/// let weight = biped.total_mass() * biped.gravity;
/// assert!((out.normal_force[100] / weight - 1.0).abs() < 1e-2);
/// ```
#[derive(Debug, Clone)]
pub struct Simulator {
    model: Model,
    data: Data,
    ground: Ground,
    params: SimParams,
    motion: Integrator<6>,
    torque: Integrator<18>,
}

/// Relative slack on the number of output samples, so that a span that is an integer
/// multiple of the output interval up to rounding gets its last sample.
const SAMPLE_SLACK: f64 = 1e-9;

/// Most output samples of one run (~2.5 GB of output): beyond it a run is refused rather
/// than reserving unbounded memory.
const MAX_SAMPLES: f64 = 1e7;

impl Simulator {
    /// A simulator of `biped` on `ground` with `params` (both validated).
    pub fn new(biped: &Biped, ground: Ground, params: SimParams) -> Result<Self, DynamicsError> {
        ground.validate()?;
        params.validate()?;
        let model = Model::new(biped);
        let data = Data::new(&model);
        Ok(Simulator {
            motion: Integrator::new(params.integrator, params.dt, params.control()),
            torque: Integrator::new(params.integrator, params.dt, params.control()),
            model,
            data,
            ground,
            params,
        })
    }

    /// The multibody model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The ground.
    pub fn ground(&self) -> &Ground {
        &self.ground
    }

    /// The parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// Number of output samples of a run over `[t0, t_end]` [s]: `t0` and every multiple of
    /// the output interval after it up to `t_end`.
    pub fn sample_count(&self, t0: f64, t_end: f64) -> usize {
        let span = (t_end - t0).max(0.0);
        let n = (span / self.params.output_interval + SAMPLE_SLACK).floor();
        n.min(MAX_SAMPLES) as usize + 1
    }

    fn checked_sample_count(&self, t0: f64, t_end: f64) -> Result<usize, DynamicsError> {
        check_times(t0, t_end)?;
        let n = ((t_end - t0) / self.params.output_interval + SAMPLE_SLACK).floor();
        if n > MAX_SAMPLES {
            return Err(DynamicsError::invalid(
                "t_end",
                t_end,
                format!(
                    "at most {MAX_SAMPLES:e} output intervals of {} s after t0 = {t0} s",
                    self.params.output_interval
                ),
            ));
        }
        Ok(n as usize + 1)
    }

    /// Motion-driven simulation (as DADS): the joints follow `joints(t, target)`, the base
    /// coordinates `(x_b, z_b, phi_b)` are integrated under gravity and contact from
    /// `base_q` [m, m, rad] and `base_v` [m/s, m/s, rad/s] at `t0` [s] to `t_end` [s].
    ///
    /// Base acceleration: `M_bb a_b = (J^T F)_b - rnea(q, v, [0, 0, 0, a_j])_b`; drive
    /// torques `tau_j = rnea_with_contacts(q, v, [a_b, a_j], F)[3..9]`. Samples are appended
    /// to `out` (reserved first). Stops with [`DynamicsError::Diverged`] on a non-finite
    /// state or a guard, with the samples before it kept.
    pub fn run_motion_driven<J: FnMut(f64, &mut JointTarget)>(
        &mut self,
        t0: f64,
        base_q: [f64; 3],
        base_v: [f64; 3],
        t_end: f64,
        mut joints: J,
        out: &mut SimOutput,
    ) -> Result<(), DynamicsError> {
        let n = self.checked_sample_count(t0, t_end)?;
        out.reserve_total(out.len() + n);
        self.motion.reset();
        let mut x = [
            base_q[0], base_q[1], base_q[2], base_v[0], base_v[1], base_v[2],
        ];
        let mut t = t0;
        let guards = Guards::new(&self.params);
        let mut sys = MotionSystem {
            model: &self.model,
            data: &mut self.data,
            ground: &self.ground,
            joints: &mut joints,
            target: JointTarget::default(),
            guards,
        };
        let mut extra = 0;
        let result = (|| {
            for k in 0..n {
                let tk = if k == 0 {
                    t0
                } else {
                    t0 + k as f64 * self.params.output_interval
                };
                self.motion
                    .advance(&mut sys, &mut t, &mut x, tk, motion_check)?;
                if k == 0 {
                    // `advance` checks every state it steps to; only the initial state
                    // (sample 0, no step taken) is checked here.
                    motion_check(&mut sys, t, &x)?;
                }
                let s = sys.evaluate(t, &x, true);
                extra += 1;
                push_checked(out, &s)?;
            }
            Ok(())
        })();
        out.stats = add_stats(out.stats, self.motion.stats(), extra);
        result
    }

    /// One motion-driven advance of the base state `x = [x_b, z_b, phi_b, vx_b, vz_b, w_b]`
    /// from `*t` to `*t + dt` [s] with the configured integrator, without output (the
    /// allocation-free inner loop of [`Simulator::run_motion_driven`]).
    pub fn step_motion_driven<J: FnMut(f64, &mut JointTarget)>(
        &mut self,
        t: &mut f64,
        x: &mut [f64; 6],
        dt: f64,
        mut joints: J,
    ) -> Result<(), DynamicsError> {
        let guards = Guards::new(&self.params);
        let mut sys = MotionSystem {
            model: &self.model,
            data: &mut self.data,
            ground: &self.ground,
            joints: &mut joints,
            target: JointTarget::default(),
            guards,
        };
        let t_end = *t + dt;
        self.motion.advance(&mut sys, t, x, t_end, motion_check)
    }

    /// Torque-driven simulation: all nine coordinates integrated from `q0`, `v0` at `t0`
    /// [s] to `t_end` [s] under the joint torques of `controller` and the contact forces
    /// (`aba_with_contacts`). Samples are appended to `out`; errors as in
    /// [`Simulator::run_motion_driven`].
    pub fn run_torque_driven<C: Controller>(
        &mut self,
        t0: f64,
        q0: [f64; 9],
        v0: [f64; 9],
        t_end: f64,
        mut controller: C,
        out: &mut SimOutput,
    ) -> Result<(), DynamicsError> {
        let n = self.checked_sample_count(t0, t_end)?;
        out.reserve_total(out.len() + n);
        self.torque.reset();
        let mut x = [0.0; 18];
        x[..9].copy_from_slice(&q0);
        x[9..].copy_from_slice(&v0);
        let mut t = t0;
        let guards = Guards::new(&self.params);
        let mut sys = TorqueSystem {
            model: &self.model,
            data: &mut self.data,
            ground: &self.ground,
            controller: &mut controller,
            guards,
        };
        let mut extra = 0;
        let result = (|| {
            for k in 0..n {
                let tk = if k == 0 {
                    t0
                } else {
                    t0 + k as f64 * self.params.output_interval
                };
                self.torque
                    .advance(&mut sys, &mut t, &mut x, tk, torque_check)?;
                if k == 0 {
                    // `advance` checks every state it steps to; only the initial state
                    // (sample 0, no step taken) is checked here.
                    torque_check(&mut sys, t, &x)?;
                }
                let s = sys.evaluate(t, &x);
                extra += 1;
                push_checked(out, &s)?;
            }
            Ok(())
        })();
        out.stats = add_stats(out.stats, self.torque.stats(), extra);
        result
    }

    /// One torque-driven advance of `x = [q (9), v (9)]` from `*t` to `*t + dt` [s], without
    /// output (the inner loop of [`Simulator::run_torque_driven`]).
    pub fn step_torque_driven<C: Controller>(
        &mut self,
        t: &mut f64,
        x: &mut [f64; 18],
        dt: f64,
        mut controller: C,
    ) -> Result<(), DynamicsError> {
        let guards = Guards::new(&self.params);
        let mut sys = TorqueSystem {
            model: &self.model,
            data: &mut self.data,
            ground: &self.ground,
            controller: &mut controller,
            guards,
        };
        let t_end = *t + dt;
        self.torque.advance(&mut sys, t, x, t_end, torque_check)
    }

    /// [m] The hip height `z_b` at which the robot in pose `q` (its `z_b` ignored), at
    /// rest, is carried by the ground: the vertical contact forces sum to its weight.
    /// Bisection between first touch and a penetration of `SimParams::max_penetration`.
    pub fn static_base_height(&mut self, q: &[f64; 9]) -> Result<f64, DynamicsError> {
        static_base_height(
            &self.model,
            &mut self.data,
            &self.ground,
            q,
            self.params.max_penetration,
        )
    }
}

fn check_times(t0: f64, t_end: f64) -> Result<(), DynamicsError> {
    if !t0.is_finite() {
        return Err(DynamicsError::invalid("t0", t0, "finite [s]"));
    }
    if !(t_end.is_finite() && t_end >= t0) {
        return Err(DynamicsError::invalid(
            "t_end",
            t_end,
            format!("finite and >= t0 = {t0} s"),
        ));
    }
    Ok(())
}

fn add_stats(base: IntegratorStats, run: IntegratorStats, extra: u64) -> IntegratorStats {
    IntegratorStats {
        rhs_evals: base.rhs_evals + run.rhs_evals + extra,
        steps: base.steps + run.steps,
        rejected: base.rejected + run.rejected,
    }
}

fn push_checked(out: &mut SimOutput, s: &Sample) -> Result<(), DynamicsError> {
    if !s.is_finite() {
        return Err(DynamicsError::Diverged {
            time: s.t,
            reason: "non-finite acceleration, torque or contact force".into(),
            state: Box::new(StateSnapshot { q: s.q, v: s.v }),
        });
    }
    out.push(s);
    Ok(())
}

fn motion_check<J: FnMut(f64, &mut JointTarget)>(
    sys: &mut MotionSystem<'_, J>,
    t: f64,
    x: &[f64; 6],
) -> Result<(), DynamicsError> {
    let (q, v) = sys.full_state(t, x);
    sys.guards.check(sys.model, sys.data, sys.ground, t, &q, &v)
}

fn torque_check<C: Controller>(
    sys: &mut TorqueSystem<'_, C>,
    t: f64,
    x: &[f64; 18],
) -> Result<(), DynamicsError> {
    let (q, v) = split18(x);
    sys.guards.check(sys.model, sys.data, sys.ground, t, &q, &v)
}

/// Bisection steps of [`static_base_height`]: the bracket (<= 5 cm) shrinks below 1e-15 m.
const STATIC_ITERATIONS: usize = 60;

/// [m] The hip height `z_b` at which the robot in pose `q` (its `z_b` ignored), at rest,
/// is carried by `ground`: the vertical contact forces sum to the weight `m g`. Bisection
/// on `z_b` between first touch and a penetration of `max_penetration` [m].
pub fn static_base_height(
    model: &Model,
    data: &mut Data,
    ground: &Ground,
    q: &[f64; 9],
    max_penetration: f64,
) -> Result<f64, DynamicsError> {
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(DynamicsError::invalid(format!("q[{i}]"), q[i], "finite"));
    }
    if !(max_penetration.is_finite() && max_penetration > 0.0) {
        return Err(DynamicsError::invalid(
            "max_penetration",
            max_penetration,
            "finite and > 0 m",
        ));
    }
    let weight = model.total_mass() * model.gravity();
    let v = [0.0; 9];
    let mut qz = *q;
    let mut vertical = |z: f64, data: &mut Data| {
        qz[1] = z;
        let mut forces = [[0.0; 2]; 4];
        let mut depth = [0.0; 4];
        contacts(model, data, ground, &qz, &v, &mut forces, &mut depth);
        (forces.iter().map(|f| f[1]).sum::<f64>(), depth)
    };
    // First touch: raise the hip by the deepest point's depth (depth changes by cos(slope)
    // per metre of height).
    let (_, depth) = vertical(q[1], data);
    let deepest = depth.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let per_metre = ground.slope.cos();
    let z_touch = q[1] + deepest / per_metre;
    let mut hi = z_touch;
    let mut lo = z_touch - max_penetration / per_metre;
    let (f_lo, _) = vertical(lo, data);
    if f_lo < weight {
        return Err(DynamicsError::NoStaticHeight {
            reason: format!(
                "vertical contact force {f_lo:.3} N at the deepest allowed penetration {max_penetration} m is below the weight {weight:.3} N"
            ),
        });
    }
    for _ in 0..STATIC_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        let (f, _) = vertical(mid, data);
        if f > weight {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_solves() {
        let m = [[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 2.0]];
        let b = [1.0, -2.0, 0.3];
        let x = solve3(&m, &b);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| m[i][j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn params_defaults_ron_and_validation() {
        let p = SimParams::from_ron_str("(dt: 1e-4)").unwrap();
        assert_eq!(p.dt, 1e-4);
        assert_eq!(p.output_interval, SimParams::default().output_interval);
        assert!(matches!(
            SimParams::from_ron_str("(dtt: 1e-4)"),
            Err(DynamicsError::Parse { .. })
        ));
        let e = SimParams::from_ron_str("(dt: -1.0)").unwrap_err();
        assert_eq!(
            e.to_string(),
            "field `dt` = -1 is invalid: must be finite and > 0 s"
        );
        let p = SimParams::from_ron_str("(integrator: DormandPrince)").unwrap();
        assert_eq!(p.integrator, IntegratorKind::DormandPrince);
    }

    #[test]
    fn sample_count_includes_both_ends() {
        let sim = Simulator::new(
            &Biped::huang1999(),
            Ground::huang1999(),
            SimParams::default(),
        )
        .unwrap();
        assert_eq!(sim.sample_count(0.0, 0.9), 901);
        assert_eq!(sim.sample_count(0.3, 0.3), 1);
    }

    #[test]
    fn pd_saturates() {
        let mut pd = PdFeedForward::new([100.0; 6], [10.0; 6], [5.0; 6], |_t, r, ff| {
            r.q = [1.0; 6];
            ff[0] = 1.0;
        });
        let mut tau = [0.0; 6];
        pd.torque(0.0, &[0.0; 9], &[0.0; 9], &mut tau);
        assert_eq!(tau, [5.0; 6]);
        let mut q = [0.0; 9];
        q[3..].copy_from_slice(&[1.0; 6]);
        pd.torque(0.0, &q, &[0.0; 9], &mut tau);
        assert_eq!(tau, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
}

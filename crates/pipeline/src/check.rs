//! The actuator check: does the robot still walk the planned steps when its joints are
//! torque-driven by PD + feed-forward tracking with the torques saturated at what the chosen
//! motor and gear can deliver?

use walkspec_actuator::{ActuatorError, Drive};
use walkspec_dynamics::{IntegratorKind, SimOutput, SimParams};
use walkspec_gait::Pattern;
use walkspec_model::{NJ, NQ, NV, joint_part};

use crate::error::{PipelineError, Stage};
use crate::estimate::estimate_into;
use crate::workspace::{Inputs, Workspace, build_reference, simulate_reference, start_state};

/// Checks the six drives, naming a bad field as `limits[j].field`.
fn validate_limits(limits: &[Drive; 6]) -> Result<(), PipelineError> {
    for (j, d) in limits.iter().enumerate() {
        if let Err(ActuatorError::InvalidArgument {
            field,
            value,
            allowed,
        }) = d.validate()
        {
            return Err(PipelineError::invalid(
                format!("limits[{j}].{field}"),
                value,
                allowed,
            ));
        }
    }
    Ok(())
}

/// Which torques feed the tracking controller forward.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedForward {
    /// The inverse-dynamics estimate of the pattern (no extra simulation): sampled at the
    /// walk's rate, it leaves the open-loop-unstable base drifting by centimetres.
    Estimate,
    /// The motion-driven simulation's drive torques (one more simulation; default): with
    /// the ground-compensated reference they are the torques that walk the plan, and the PD
    /// only corrects what the limits take away.
    MotionDriven,
    /// None: PD alone.
    None,
}

/// Settings of [`check_actuators_with`]. [`CheckParams::default`] gives the values below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckParams {
    /// [N m/rad] Proportional gains `[hip, knee, ankle]`, both legs (default 1000, 1000, 400).
    pub kp: [f64; 3],
    /// [N m s/rad] Derivative gains `[hip, knee, ankle]` (default 30, 30, 5).
    pub kd: [f64; 3],
    /// The feed-forward torques (default [`FeedForward::MotionDriven`]).
    pub feed_forward: FeedForward,
    /// [rad] Fallen when the trunk pitch is more than this off the planned pitch,
    /// `|phi_b - phi_planned| > fall_pitch` (default 0.5).
    pub fall_pitch: f64,
    /// [m] Fallen when the hip drops below this height above the ground at x_b
    /// (default 0.5: well below any walking hip height of a 0.9 m leg).
    pub fall_height: f64,
    /// Simulation settings of the check; `None` (default): the inputs' settings with the
    /// adaptive Dormand-Prince integrator. The torque-driven robot has stiff modes the
    /// motion-driven one has not (a light foot sliding behind PD joints under tanh
    /// friction, slope mu F_n / v_t ~ 1e4 N s/m): fixed-step RK4 at 0.5 ms turns them into
    /// a step-to-step oscillation whose sampled contact forces no longer match the
    /// momentum rate (see docs/method/pipeline.md).
    pub sim: Option<SimParams>,
}

impl Default for CheckParams {
    fn default() -> Self {
        CheckParams {
            kp: [1000.0, 1000.0, 400.0],
            kd: [30.0, 30.0, 5.0],
            feed_forward: FeedForward::MotionDriven,
            fall_pitch: 0.5,
            fall_height: 0.5,
            sim: None,
        }
    }
}

/// The outcome of the torque-driven check.
#[derive(Debug, Clone)]
pub struct ActuatorCheck {
    /// Whether the robot fell: trunk pitch more than `fall_pitch` off the plan, hip below `fall_height`,
    /// or the simulation diverged.
    pub fell: bool,
    /// [s] When it fell (first sample beyond a threshold, or the divergence time).
    pub fall_time: Option<f64>,
    /// Why it fell, in words (`None` if it did not).
    pub fall_reason: Option<String>,
    /// [m] Distance the hip travelled along x, start to end (or to the fall).
    pub distance: f64,
    /// [m] Distance the planned hip travels over the whole walk.
    pub planned_distance: f64,
    /// [rad] Largest |q_j - q_ref,j| over the six joints and the samples before a fall.
    pub max_tracking_error: f64,
    /// [rad] RMS of q_j - q_ref,j over the six joints and the samples before a fall.
    pub rms_tracking_error: f64,
    /// [-] Per joint, the fraction of samples whose torque sat at the limit.
    pub saturated_fraction: [f64; NJ],
    /// The torque-driven simulation (its `tau` are the saturated torques applied).
    pub simulation: SimOutput,
}

/// [`check_actuators_with`] with [`CheckParams::default`].
pub fn check_actuators(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
    limits: &[Drive; 6],
) -> Result<ActuatorCheck, PipelineError> {
    check_actuators_with(ws, inputs, pattern, limits, &CheckParams::default())
}

/// Relative slack under which a torque counts as saturated (round-off of the clamp).
const SATURATION_TOL: f64 = 1e-9;

/// The torque-driven simulation of `pattern` from the settled standing pose: all nine
/// coordinates free, joint torques `clamp(tau_ff + kp e + kd e_dot, lo, hi)` with the
/// reference motion from the pattern and `(lo, hi)` what each drive of `limits` (joint
/// order `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`) can give at the current joint
/// speed and the reference's joint acceleration (`Drive::joint_torque_range`: the motor
/// envelope through the gear, with its efficiency and the torque its rotor takes).
///
/// A divergence is not an error here: it counts as a fall.
pub fn check_actuators_with(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
    limits: &[Drive; 6],
    params: &CheckParams,
) -> Result<ActuatorCheck, PipelineError> {
    validate_limits(limits)?;
    ws.ensure(inputs);
    // The drives track the ground-compensated reference from its static equilibrium.
    let reference = build_reference(ws, inputs, pattern)?;
    let q0 = start_state(ws, inputs, &reference)?;
    // Feed-forward samples on a uniform grid.
    let (ff_t0, ff_dt, ff): (f64, f64, Vec<[f64; NJ]>) = match params.feed_forward {
        FeedForward::Estimate => {
            let e = estimate_into(ws, inputs, &reference)?;
            let dt = 1.0 / inputs.walk.sample_rate;
            (0.0, dt, e.tau)
        }
        FeedForward::MotionDriven => {
            let out = simulate_reference(ws, &reference, &q0)?;
            (0.0, inputs.sim.output_interval, out.tau)
        }
        FeedForward::None => (0.0, 1.0, vec![[0.0; 6]]),
    };
    let kp = [
        params.kp[0],
        params.kp[1],
        params.kp[2],
        params.kp[0],
        params.kp[1],
        params.kp[2],
    ];
    let kd = [
        params.kd[0],
        params.kd[1],
        params.kd[2],
        params.kd[0],
        params.kd[1],
        params.kd[2],
    ];
    let duration = pattern.duration();
    let mut controller = |t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]| {
        let s = reference.eval(t);
        let (qr, vr, ar) = (joint_part(&s.q), joint_part(&s.v), joint_part(&s.a));
        let u = interpolate(&ff, ff_t0, ff_dt, t);
        for j in 0..6 {
            let cmd = u[j] + kp[j] * (qr[j] - q[3 + j]) + kd[j] * (vr[j] - v[3 + j]);
            let (lo, hi) = limits[j].joint_torque_range(v[3 + j], ar[j]);
            tau[j] = cmd.clamp(lo, hi);
        }
    };
    let sim_params = params.sim.unwrap_or(SimParams {
        integrator: IntegratorKind::DormandPrince,
        ..inputs.sim
    });
    let sim = ws.simulator_with(sim_params, Stage::Check)?;
    let mut out = SimOutput::with_capacity(sim.sample_count(0.0, duration));
    let run = sim.run_torque_driven(0.0, q0, [0.0; 9], duration, &mut controller, &mut out);
    let mut fall_time = None;
    let mut fall_reason = None;
    // Scan for the first fallen sample.
    let ground = ws.ground;
    let ground_z = |x: f64| ground.height_at(x);
    let mut last_ok = out.len();
    for (k, q) in out.q.iter().enumerate() {
        let height = q[1] - ground_z(q[0]);
        // Off the planned trunk pitch (0 for an upright walk; `trunk_pitch` leans it).
        let planned = reference.eval(out.t[k]).q[2];
        let reason = if (q[2] - planned).abs() > params.fall_pitch {
            Some(format!(
                "trunk pitch {:.3} rad, {:.3} rad off the plan's {:.3} rad: beyond {:.3} rad",
                q[2],
                q[2] - planned,
                planned,
                params.fall_pitch
            ))
        } else if height < params.fall_height {
            Some(format!(
                "hip height {:.3} m below {:.3} m",
                height, params.fall_height
            ))
        } else {
            None
        };
        if let Some(r) = reason {
            fall_time = Some(out.t[k]);
            fall_reason = Some(r);
            last_ok = k;
            break;
        }
    }
    if let Err(e) = run
        && fall_time.is_none()
    {
        match e {
            walkspec_dynamics::DynamicsError::Diverged { time, .. } => {
                fall_time = Some(time);
                fall_reason = Some(format!("diverged: {e}"));
            }
            other => return Err(PipelineError::dynamics(Stage::Check)(other)),
        }
    }
    let used = &out.q[..last_ok];
    let mut max_err = 0.0_f64;
    let mut sum_sq = 0.0;
    let mut count = 0usize;
    let mut saturated = [0usize; 6];
    for (k, q) in used.iter().enumerate() {
        let s = reference.eval(out.t[k]);
        let (qr, ar) = (joint_part(&s.q), joint_part(&s.a));
        for j in 0..6 {
            let e = q[3 + j] - qr[j];
            max_err = max_err.max(e.abs());
            sum_sq += e * e;
            count += 1;
            let (lo, hi) = limits[j].joint_torque_range(out.v[k][3 + j], ar[j]);
            let slack = SATURATION_TOL * (hi - lo).abs().max(f64::MIN_POSITIVE);
            if out.tau[k][j] >= hi - slack || out.tau[k][j] <= lo + slack {
                saturated[j] += 1;
            }
        }
    }
    let n = used.len().max(1) as f64;
    let distance = match (out.q.first(), used.last()) {
        (Some(a), Some(b)) => b[0] - a[0],
        _ => 0.0,
    };
    let plan_start = pattern.eval(0.0).q[0];
    let plan_end = pattern.eval(duration).q[0];
    Ok(ActuatorCheck {
        fell: fall_time.is_some(),
        fall_time,
        fall_reason,
        distance,
        planned_distance: plan_end - plan_start,
        max_tracking_error: max_err,
        rms_tracking_error: if count > 0 {
            (sum_sq / count as f64).sqrt()
        } else {
            0.0
        },
        saturated_fraction: saturated.map(|s| s as f64 / n),
        simulation: out,
    })
}

/// Linear interpolation in uniformly sampled rows (`t0 + k dt`), held at the ends.
fn interpolate(rows: &[[f64; NJ]], t0: f64, dt: f64, t: f64) -> [f64; NJ] {
    let s = ((t - t0) / dt).max(0.0);
    let k = s.floor() as usize;
    if k + 1 >= rows.len() {
        return rows[rows.len() - 1];
    }
    let w = s - k as f64;
    let (a, b) = (rows[k], rows[k + 1]);
    std::array::from_fn(|j| a[j] + w * (b[j] - a[j]))
}

//! The one-call pipeline: plan the walk, drive the joints along it in the motion-driven
//! simulation, extract the actuator specifications.

use walkspec_dynamics::SimOutput;
use walkspec_gait::{Pattern, Trajectory};
use walkspec_model::{NQ, joint_part};
use walkspec_reaction::GroundReference;

use crate::error::{PipelineError, Stage};
use crate::estimate::{Estimate, estimate_known};
use crate::specs::Specs;
use crate::tracking::{BaseDeviation, Tracking};
use crate::workspace::{Inputs, Workspace, build_reference, simulate_reference, start_state};

/// Every intermediate and result of one pipeline run.
#[derive(Debug, Clone)]
pub struct Results {
    /// The planned walk (foot and hip trajectories, joint motion, search report).
    pub pattern: Pattern,
    /// The joint reference the drives follow: the pattern with each contact point lowered by
    /// the penetration its planned load needs on the ground (`walkspec_reaction`).
    pub reference: GroundReference,
    /// The planned walk sampled at the walk's sample rate (q, v, a, phase, ZMP, margin).
    pub trajectory: Trajectory,
    /// [m, m, rad x7] The initial state the simulation starts from: the reference at t = 0,
    /// in static equilibrium (the base on the planned hip, each point sunk for its planned
    /// load); without compensation, the pattern's pose with the base height from the
    /// static-height helper.
    pub initial_q: [f64; NQ],
    /// The motion-driven simulation (base free, joints driven along the pattern).
    pub simulation: SimOutput,
    /// [s] The steady window (start and stop steps excluded), from the pattern.
    pub steady_window: (f64, f64),
    /// [s] The whole walk, `(0, duration)`.
    pub whole_window: (f64, f64),
    /// Specifications from the simulated joint torques and the prescribed joint motion,
    /// over the steady window and the whole walk.
    pub specs: Specs,
    /// How far the simulated base strayed from the planned hip.
    pub base_deviation: BaseDeviation,
    /// The inverse-dynamics estimate of the same walk (always `Some` from [`run`] and
    /// [`run_with`]; an `Option` so callers may drop it to save memory).
    pub estimate: Option<Estimate>,
    /// Whether the simulated robot walked the plan: contact events, centre of pressure
    /// against the planned ZMP, simulated against estimated torques.
    pub tracking: Tracking,
}

/// Runs the whole pipeline with a fresh [`Workspace`]: see [`run_with`].
pub fn run(inputs: &Inputs) -> Result<Results, PipelineError> {
    let mut ws = Workspace::new(inputs);
    run_with(&mut ws, inputs)
}

/// Runs the whole pipeline in `ws`: plan (`walkspec_gait::plan`), build the
/// ground-compensated joint reference, simulate with the joints driven along it from its
/// static equilibrium, extract the specifications from the simulated torques, compare the
/// base with the planned hip, compute the estimate and measure the tracking.
pub fn run_with(ws: &mut Workspace, inputs: &Inputs) -> Result<Results, PipelineError> {
    ws.ensure(inputs);
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk)
        .map_err(PipelineError::gait(Stage::Plan))?;
    run_pattern(ws, inputs, pattern)
}

/// [`run_with`] for an already planned `pattern` (of `inputs.walk` on `inputs.robot`).
pub fn run_pattern(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: Pattern,
) -> Result<Results, PipelineError> {
    ws.ensure(inputs);
    let trajectory = pattern.sample(&inputs.robot);
    let reference = build_reference(ws, inputs, &pattern)?;
    let initial_q = start_state(ws, inputs, &reference)?;
    let simulation = simulate_reference(ws, &reference, &initial_q)?;
    let steady_window = pattern.steady_window();
    let whole_window = (0.0, pattern.duration());
    let step_period = inputs.walk.step_period;
    ws.clear_rows();
    for (k, &t) in simulation.t.iter().enumerate() {
        let target = reference.eval(t);
        ws.t.push(t);
        ws.angle.push(joint_part(&target.q));
        ws.speed.push(joint_part(&target.v));
        ws.accel.push(joint_part(&target.a));
        ws.torque.push(simulation.tau[k]);
    }
    let specs = ws.specs(steady_window, whole_window, step_period, Stage::Specs)?;
    // The tracking's inverse dynamics at the output times include most of the estimate's
    // samples (those at the same times, bit for bit): measured first, they are not redone.
    let mut known = Vec::new();
    let (tracking, base_deviation) =
        Tracking::measure(ws, inputs, &reference, &simulation, &mut known);
    let estimate = estimate_known(ws, inputs, &reference, &known)?;
    Ok(Results {
        pattern,
        reference,
        trajectory,
        initial_q,
        simulation,
        steady_window,
        whole_window,
        specs,
        base_deviation,
        estimate: Some(estimate),
        tracking,
    })
}

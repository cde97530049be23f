//! The one-call pipeline: plan the walk, drive the joints along it in the motion-driven
//! simulation, extract the actuator specifications; and the reusable [`Workspace`].

use walkspec_actuator::{JointKind, JointName, JointSpec, Specs, specs_from_series};
use walkspec_dynamics::{Data, Ground, Model, SimOutput, SimParams, Simulator};
use walkspec_gait::{ContactEvent, Pattern, Phase, Trajectory, WalkParams};
use walkspec_model::Biped;
use walkspec_reaction::{GroundReference, ReferenceSettings};

use crate::error::{PipelineError, Stage};
use crate::estimate::{Estimate, estimate_into};
use crate::tracking::Tracking;

/// Everything one pipeline run needs: the robot, the ground, the walk and the simulation
/// settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Inputs {
    /// The robot (lengths [m], masses [kg], inertias [kg m^2]).
    pub robot: Biped,
    /// The ground (contact and friction laws).
    pub ground: Ground,
    /// The walk (the paper's parameters).
    pub walk: WalkParams,
    /// The simulation settings (integrator, step [s], output rate).
    pub sim: SimParams,
    /// The ground-compensated joint reference's settings (load ramps, smoothing).
    pub reference: ReferenceSettings,
}

impl Inputs {
    /// The bundled defaults: `Biped::huang1999()`, `Ground::huang1999()`,
    /// `WalkParams::huang1999()`, `SimParams::default()` (Dormand-Prince, output every
    /// 1 ms), `ReferenceSettings::default()`.
    pub fn huang1999() -> Inputs {
        Inputs {
            robot: Biped::huang1999(),
            ground: Ground::huang1999(),
            walk: WalkParams::huang1999(),
            sim: SimParams::default(),
            reference: ReferenceSettings::default(),
        }
    }
}

/// The largest deviation of the simulated (free) base from the planned hip, over the walk.
///
/// The base is not driven: only the six joints follow the pattern, so the hip goes where the
/// contact forces push it. A small deviation means the pattern is dynamically consistent
/// with the ground model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseDeviation {
    /// [m] max |x_b - x_h| (simulated base minus planned hip, along x).
    pub x: f64,
    /// [m] max |z_b - z_h|.
    pub z: f64,
    /// [rad] max |phi_b - phi_h| (planned trunk pitch: 0 on level ground).
    pub pitch: f64,
    /// [m] x_b - x_h at the end of the walk (the distance gained or lost).
    pub final_x: f64,
    /// [s] When the largest |phi_b - phi_h| occurred.
    pub pitch_time: f64,
}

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
    pub initial_q: [f64; 9],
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

/// Reusable state of the pipeline for one (robot, ground, simulation settings): the
/// simulator (its model, workspace and integrators), a dynamics `Model`/`Data` pair for the
/// inverse dynamics, and the series buffers of the specification arithmetic. One per sweep
/// worker; calls with different robot, ground or settings rebuild it (cheap, no run state).
#[derive(Debug, Clone)]
pub struct Workspace {
    pub(crate) robot: Biped,
    pub(crate) ground: Ground,
    pub(crate) sim_params: SimParams,
    pub(crate) sim: Option<Simulator>,
    /// The torque-driven check's simulator and its settings (built on first use).
    pub(crate) check_sim: Option<(SimParams, Simulator)>,
    pub(crate) model: Model,
    pub(crate) data: Data,
    pub(crate) t: Vec<f64>,
    pub(crate) angle: Vec<[f64; 6]>,
    pub(crate) speed: Vec<[f64; 6]>,
    pub(crate) accel: Vec<[f64; 6]>,
    pub(crate) torque: Vec<[f64; 6]>,
}

impl Workspace {
    /// A workspace for the robot, ground and simulation settings of `inputs` (its walk is
    /// not used). Invalid ground or settings are reported by the first run.
    pub fn new(inputs: &Inputs) -> Workspace {
        let model = Model::new(&inputs.robot);
        let data = Data::new(&model);
        Workspace {
            robot: inputs.robot,
            ground: inputs.ground,
            sim_params: inputs.sim,
            sim: Simulator::new(&inputs.robot, inputs.ground, inputs.sim).ok(),
            check_sim: None,
            model,
            data,
            t: Vec::new(),
            angle: Vec::new(),
            speed: Vec::new(),
            accel: Vec::new(),
            torque: Vec::new(),
        }
    }

    /// The dynamics model of the workspace's robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The robot the workspace was built for.
    pub fn robot(&self) -> &Biped {
        &self.robot
    }

    /// Rebuilds the workspace if `inputs` has another robot, ground or settings.
    pub(crate) fn ensure(&mut self, inputs: &Inputs) {
        if self.robot != inputs.robot
            || self.ground != inputs.ground
            || self.sim_params != inputs.sim
        {
            *self = Workspace::new(inputs);
        }
    }

    /// The simulator, or the error that prevented building it (invalid ground or settings).
    pub(crate) fn simulator(&mut self, stage: Stage) -> Result<&mut Simulator, PipelineError> {
        if self.sim.is_none() {
            let sim = Simulator::new(&self.robot, self.ground, self.sim_params)
                .map_err(PipelineError::dynamics(stage))?;
            self.sim = Some(sim);
        }
        Ok(self.sim.as_mut().expect("just built"))
    }

    /// A simulator with other settings `params` (the torque-driven check's), kept for reuse.
    pub(crate) fn simulator_with(
        &mut self,
        params: SimParams,
        stage: Stage,
    ) -> Result<&mut Simulator, PipelineError> {
        if self.check_sim.as_ref().is_none_or(|(p, _)| *p != params) {
            let sim = Simulator::new(&self.robot, self.ground, params)
                .map_err(PipelineError::dynamics(stage))?;
            self.check_sim = Some((params, sim));
        }
        Ok(&mut self.check_sim.as_mut().expect("just built").1)
    }

    pub(crate) fn clear_rows(&mut self) {
        self.t.clear();
        self.angle.clear();
        self.speed.clear();
        self.accel.clear();
        self.torque.clear();
    }

    /// Specifications from the rows currently in the buffers.
    pub(crate) fn specs(
        &self,
        steady: (f64, f64),
        whole: (f64, f64),
        step_period: f64,
        stage: Stage,
    ) -> Result<Specs, PipelineError> {
        specs_from_series(
            &self.t,
            &self.angle,
            &self.speed,
            &self.accel,
            &self.torque,
            steady,
            whole,
            step_period,
        )
        .map_err(PipelineError::actuator(stage))
    }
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
        ws.angle.push(joints(&target.q));
        ws.speed.push(joints(&target.v));
        ws.accel.push(joints(&target.a));
        ws.torque.push(simulation.tau[k]);
    }
    let specs = ws.specs(steady_window, whole_window, step_period, Stage::Specs)?;
    let base_deviation = base_deviation(&pattern, &simulation);
    let estimate = estimate_into(ws, inputs, &reference)?;
    let tracking = Tracking::measure(ws, inputs, &reference, &simulation);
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

/// The six joint entries `q[3..9]` of a generalized vector.
pub(crate) fn joints(x: &[f64; 9]) -> [f64; 6] {
    [x[3], x[4], x[5], x[6], x[7], x[8]]
}

/// The ground-compensated reference of `pattern` with the inputs' ground and settings.
pub(crate) fn build_reference(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
) -> Result<GroundReference, PipelineError> {
    GroundReference::new(
        &ws.model,
        &mut ws.data,
        &inputs.ground,
        pattern,
        &inputs.reference,
    )
    .map_err(PipelineError::reaction(Stage::Reference))
}

/// The simulation's initial state: the reference at t = 0 (static equilibrium on the
/// compliant ground); without compensation the pattern's pose lowered to where the ground
/// holds it.
pub(crate) fn start_state(
    ws: &mut Workspace,
    inputs: &Inputs,
    reference: &GroundReference,
) -> Result<[f64; 9], PipelineError> {
    let mut q = reference.eval(0.0).q;
    if !inputs.reference.compensate {
        let sim = ws.simulator(Stage::Settle)?;
        q[1] = sim
            .static_base_height(&q)
            .map_err(PipelineError::dynamics(Stage::Settle))?;
    }
    Ok(q)
}

pub(crate) fn simulate_reference(
    ws: &mut Workspace,
    reference: &GroundReference,
    q0: &[f64; 9],
) -> Result<SimOutput, PipelineError> {
    let sim = ws.simulator(Stage::Simulate)?;
    let duration = reference.pattern().duration();
    let mut out = SimOutput::with_capacity(sim.sample_count(0.0, duration));
    sim.run_motion_driven(
        0.0,
        [q0[0], q0[1], q0[2]],
        [0.0; 3],
        duration,
        |t, target| *target = reference.joint_target(t),
        &mut out,
    )
    .map_err(PipelineError::dynamics(Stage::Simulate))?;
    Ok(out)
}

fn base_deviation(pattern: &Pattern, sim: &SimOutput) -> BaseDeviation {
    let mut d = BaseDeviation {
        x: 0.0,
        z: 0.0,
        pitch: 0.0,
        final_x: 0.0,
        pitch_time: 0.0,
    };
    for (k, &t) in sim.t.iter().enumerate() {
        let plan = pattern.eval(t).q;
        let q = &sim.q[k];
        let dx = q[0] - plan[0];
        d.x = d.x.max(dx.abs());
        d.z = d.z.max((q[1] - plan[1]).abs());
        let dp = (q[2] - plan[2]).abs();
        if dp > d.pitch {
            d.pitch = dp;
            d.pitch_time = t;
        }
        d.final_x = dx;
    }
    d
}

/// Where in the walk a peak sits: the planned phase and the nearest planned contact event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakContext {
    /// [s] The peak's time.
    pub time: f64,
    /// The planned phase at that time.
    pub phase: Phase,
    /// The planned contact event nearest in time (`None` for a walk without events).
    pub event: Option<ContactEvent>,
}

impl PeakContext {
    /// The context of a peak at `time` [s] in `pattern`.
    pub fn at(pattern: &Pattern, time: f64) -> PeakContext {
        PeakContext {
            time,
            phase: pattern.eval(time).phase,
            event: pattern
                .contact_events()
                .into_iter()
                .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs())),
        }
    }

    /// [s] The peak's time minus the nearest event's (> 0: after it); 0 without events.
    pub fn since_event(&self) -> f64 {
        self.event.map_or(0.0, |e| self.time - e.time)
    }
}

/// Where one kind's peak of one quantity sits, for a sweep point (what a report needs to
/// explain a trend without rerunning the point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSite {
    /// The joint (right or left) that sets the peak (the right one on a tie).
    pub joint: JointName,
    /// The peak |x| [N m, rad/s or W].
    pub value: f64,
    /// The signed value there [N m, rad/s or W].
    pub signed: f64,
    /// [s] When.
    pub time: f64,
    /// [s] How long |x| stays above 90 % of the peak.
    pub duration: f64,
    /// The planned phase then.
    pub phase: Phase,
    /// [-] How far into its step, in `[0, 1)` (from the steady window's start, in steps).
    pub into_step: f64,
    /// [N] The simulated vertical ground force on the right and the left foot then.
    pub feet_force: [f64; 2],
}

impl PeakSite {
    /// `[quantity][kind]` sites of the steady window: quantity 0 torque, 1 speed, 2 power;
    /// kind hip, knee, ankle.
    pub fn of(results: &Results, step_period: f64) -> [[PeakSite; 3]; 3] {
        let sim = &results.simulation;
        let steady = &results.specs.steady;
        std::array::from_fn(|quantity| {
            JointKind::ALL.map(|kind| {
                let pick = |j: JointName| {
                    let s = &steady[j.index()];
                    match quantity {
                        0 => s.peak_torque,
                        1 => s.peak_speed,
                        _ => s.peak_power,
                    }
                };
                let [jr, jl] = kind.joints();
                let (joint, p) = if pick(jr).value >= pick(jl).value {
                    (jr, pick(jr))
                } else {
                    (jl, pick(jl))
                };
                let k = sim
                    .t
                    .partition_point(|&t| t < p.time)
                    .min(sim.t.len().saturating_sub(1));
                let feet_force = sim
                    .contact_force
                    .get(k)
                    .map_or([0.0; 2], |f| [f[0][1] + f[1][1], f[2][1] + f[3][1]]);
                PeakSite {
                    joint,
                    value: p.value,
                    signed: p.signed,
                    time: p.time,
                    duration: p.duration,
                    phase: results.pattern.eval(p.time).phase,
                    into_step: ((p.time - results.steady_window.0) / step_period).rem_euclid(1.0),
                    feet_force,
                }
            })
        })
    }
}

/// Per joint kind, the larger-of-the-two-legs figures of one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindSummary {
    /// Hip, knee or ankle.
    pub kind: JointKind,
    /// [N m] Peak |torque|, max over the two legs.
    pub peak_torque: f64,
    /// [s] When that peak torque occurs.
    pub peak_torque_time: f64,
    /// The joint (right or left) that sets the peak torque.
    pub peak_torque_joint: JointName,
    /// The planned phase at the peak torque (a simulated heel strike can come before the
    /// planned landing, so a single-support phase here may hold an impact).
    pub peak_torque_phase: Phase,
    /// [s] How long the torque stays above 90 % of that peak ([`walkspec_actuator::Peak`]).
    pub peak_torque_duration: f64,
    /// The planned contact event nearest the peak torque.
    pub peak_torque_event: Option<ContactEvent>,
    /// [rad/s] Peak |speed|, max over the two legs.
    pub peak_speed: f64,
    /// [s] When that peak speed occurs.
    pub peak_speed_time: f64,
    /// [W] Peak |power|, max over the two legs.
    pub peak_power: f64,
    /// [N m] RMS torque, max over the two legs.
    pub rms_torque: f64,
    /// [J] Energy per step (positive plus returned work, per step), max over the two legs.
    pub energy_per_step: f64,
}

impl KindSummary {
    /// Hip, knee and ankle of six joint specifications (larger of the two legs each), with
    /// the phases of the peaks from `pattern`.
    pub fn of(specs: &[JointSpec; 6], pattern: &Pattern) -> [KindSummary; 3] {
        JointKind::ALL.map(|kind| {
            let [jr, jl] = kind.joints();
            let (r, l) = (&specs[jr.index()], &specs[jl.index()]);
            let (tq, tq_joint) = if l.peak_torque.value > r.peak_torque.value {
                (l.peak_torque, jl)
            } else {
                (r.peak_torque, jr)
            };
            let at = PeakContext::at(pattern, tq.time);
            let sp = if l.peak_speed.value > r.peak_speed.value {
                l.peak_speed
            } else {
                r.peak_speed
            };
            KindSummary {
                kind,
                peak_torque: tq.value,
                peak_torque_time: tq.time,
                peak_torque_joint: tq_joint,
                peak_torque_phase: at.phase,
                peak_torque_duration: tq.duration,
                peak_torque_event: at.event,
                peak_speed: sp.value,
                peak_speed_time: sp.time,
                peak_power: r.peak_power.value.max(l.peak_power.value),
                rms_torque: r.rms_torque.max(l.rms_torque),
                energy_per_step: r.energy_per_step.max(l.energy_per_step),
            }
        })
    }
}

/// What a sweep keeps of one run: the walk used, the planner's choices and the per-kind
/// specifications over the steady steps, from the simulation and from the estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSummary {
    /// The swept parameter values, sorted by name (units of each parameter).
    pub parameters: Vec<(String, f64)>,
    /// The walk actually run (after a `Highest` adjustment): read `H_ao`, `q_b`, ... here.
    pub walk: WalkParams,
    /// [m] The hip heights used, `(H_hmax, H_hmin)` (after a `Highest` adjustment).
    pub hip_height: (f64, f64),
    /// [m] The searched x_sd (hip behind the stance ankle at the start of single support).
    pub x_sd: f64,
    /// [m] The searched x_ed (hip ahead of the stance ankle at its end).
    pub x_ed: f64,
    /// [m] ZMP stability margin under the walk's rule (`search.rule`: pivot-aware by
    /// default, sole hull for the paper's timing) over the steady steps.
    pub margin_steady: f64,
    /// [m] The same over the whole walk, standing to standing.
    pub margin_whole: f64,
    /// Hip, knee, ankle over the steady window, from the simulated torques.
    pub steady: [KindSummary; 3],
    /// Hip, knee, ankle over the steady window, from the inverse-dynamics estimate.
    pub estimate_steady: [KindSummary; 3],
    /// How far the simulated base strayed from the planned hip.
    pub base_deviation: BaseDeviation,
    /// Whether the simulated robot walked the plan (events, centre of pressure, torques).
    pub tracking: Tracking,
    /// `[quantity][kind]`: where the steady peaks of torque, speed and power sit.
    pub peak_sites: [[PeakSite; 3]; 3],
}

impl PointSummary {
    /// Summarizes a run of `inputs` with the swept `parameters`. The estimate figures are
    /// those of `results.estimate`, or computed here when it is `None`.
    pub fn new(
        ws: &mut Workspace,
        inputs: &Inputs,
        results: &Results,
        parameters: &[(String, f64)],
    ) -> Result<PointSummary, PipelineError> {
        let estimate_steady = match &results.estimate {
            Some(e) => KindSummary::of(&e.specs.steady, &results.pattern),
            None => KindSummary::of(
                &estimate_into(ws, inputs, &results.reference)?.specs.steady,
                &results.pattern,
            ),
        };
        let report = results.pattern.search();
        Ok(PointSummary {
            parameters: parameters.to_vec(),
            walk: inputs.walk.clone(),
            hip_height: (inputs.walk.hip_height_max, inputs.walk.hip_height_min),
            x_sd: report.x_sd,
            x_ed: report.x_ed,
            margin_steady: report.steady.overall,
            margin_whole: report.margin.overall,
            steady: KindSummary::of(&results.specs.steady, &results.pattern),
            estimate_steady,
            base_deviation: results.base_deviation,
            tracking: results.tracking.clone(),
            peak_sites: PeakSite::of(results, inputs.walk.step_period),
        })
    }
}

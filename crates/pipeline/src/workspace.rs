//! The reusable state of the pipeline ([`Workspace`]: simulators, the dynamics Model/Data
//! pair, series buffers) and the [`Inputs`] it is built for; the stages every driver shares
//! (the ground-compensated reference, the start state, the motion-driven simulation).

use walkspec_actuator::{ActuatorError, JointColumns};
use walkspec_dynamics::{Data, Ground, Model, SimOutput, SimParams, Simulator};
use walkspec_gait::{Pattern, WalkParams};
use walkspec_model::{Biped, JointName};
use walkspec_model::{NJ, NQ, NV};
use walkspec_reaction::{GroundReference, ReferenceSettings};

use crate::error::{PipelineError, Stage};
use crate::specs::{Specs, specs_from_series};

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
    /// The simulated ground: `ground`'s laws with the shape of the walk's terrain
    /// (`walkspec_dynamics::Ground::with_terrain`; the ground itself on level ground).
    pub fn sim_ground(&self) -> Result<Ground, walkspec_dynamics::DynamicsError> {
        self.ground.with_terrain(&self.walk.terrain)
    }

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
    pub(crate) angle: Vec<[f64; NJ]>,
    pub(crate) speed: Vec<[f64; NJ]>,
    pub(crate) accel: Vec<[f64; NJ]>,
    pub(crate) torque: Vec<[f64; NJ]>,
}

impl Workspace {
    /// A workspace for the robot, ground and simulation settings of `inputs` (of its walk
    /// only the terrain, which shapes the simulated ground: [`Inputs::sim_ground`]). Invalid
    /// ground or settings are reported by the first run.
    pub fn new(inputs: &Inputs) -> Workspace {
        let model = Model::new(&inputs.robot);
        let data = Data::new(&model);
        let ground = inputs.sim_ground().unwrap_or(inputs.ground);
        Workspace {
            robot: inputs.robot,
            ground,
            sim_params: inputs.sim,
            sim: Simulator::new(&inputs.robot, ground, inputs.sim).ok(),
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
            || Ok(self.ground) != inputs.sim_ground()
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

    /// The six joints' rows of the last [`crate::estimate`] with this workspace, as columns
    /// labelled by joint name (angle [rad], speed [rad/s], acceleration [rad/s^2] and torque
    /// [N m] per sample: the planned motion with the estimated torques), for per-joint
    /// analyses such as `walkspec_actuator::gear_range` without copying the series out.
    /// ([`crate::run_with`] ends with its estimate, so these are the estimate's rows after it
    /// too; the simulation's are [`crate::simulated_joint_columns`].)
    ///
    /// Errors: no rows yet, or rows unusable as [`JointColumns::from_rows`] says.
    pub fn joint_columns(&self) -> Result<JointColumns<NJ>, ActuatorError> {
        JointColumns::from_rows(
            JointName::ALL.map(JointName::name),
            &self.t,
            &self.angle,
            &self.speed,
            &self.accel,
            &self.torque,
        )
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

/// The ground-compensated reference of `pattern` with the inputs' ground and settings.
pub(crate) fn build_reference(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
) -> Result<GroundReference, PipelineError> {
    inputs
        .sim_ground()
        .map_err(PipelineError::dynamics(Stage::Reference))?;
    GroundReference::new(
        &ws.model,
        &mut ws.data,
        &ws.ground,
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
) -> Result<[f64; NV], PipelineError> {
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
    q0: &[f64; NQ],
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

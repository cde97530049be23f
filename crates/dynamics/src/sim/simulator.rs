//! The [`Simulator`]: model, workspace, ground, parameters and integrators sized once, and
//! the one run/step loop shared by both driving modes.

use walkspec_model::Biped;
use walkspec_model::{NQ, NV};

use super::controller::{Controller, JointTarget};
use super::guards::Guards;
use super::output::SimOutput;
use super::settings::SimParams;
use super::static_height::static_base_height;
use super::system::{DrivenSystem, MotionDriven, NX_MOTION, NX_TORQUE, Plant, TorqueDriven};
use crate::contact::Ground;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::integrate::{Integrator, IntegratorStats};
use crate::model::Model;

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
    motion: Integrator<NX_MOTION>,
    torque: Integrator<NX_TORQUE>,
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

    /// The plant both modes act on and the two integrators, borrowed apart.
    fn parts(
        &mut self,
    ) -> (
        Plant<'_>,
        &mut Integrator<NX_MOTION>,
        &mut Integrator<NX_TORQUE>,
    ) {
        let plant = Plant {
            model: &self.model,
            data: &mut self.data,
            ground: &self.ground,
            guards: Guards::new(&self.params),
        };
        (plant, &mut self.motion, &mut self.torque)
    }

    /// Motion-driven simulation (as DADS): the joints follow `joints(t, target)` (a function
    /// of `t` alone: it is called once per distinct time, a repeated time reusing the last
    /// target it wrote), the base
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
        let interval = self.params.output_interval;
        let x = [
            base_q[0], base_q[1], base_q[2], base_v[0], base_v[1], base_v[2],
        ];
        let (plant, motion, _) = self.parts();
        let mut sys = MotionDriven::new(plant, &mut joints);
        run(motion, &mut sys, t0, x, n, interval, out)
    }

    /// One motion-driven advance of the base state `x = [x_b, z_b, phi_b, vx_b, vz_b, w_b]`
    /// from `*t` to `*t + dt` [s] with the configured integrator, without output (the
    /// allocation-free inner loop of [`Simulator::run_motion_driven`]).
    pub fn step_motion_driven<J: FnMut(f64, &mut JointTarget)>(
        &mut self,
        t: &mut f64,
        x: &mut [f64; NX_MOTION],
        dt: f64,
        mut joints: J,
    ) -> Result<(), DynamicsError> {
        let (plant, motion, _) = self.parts();
        step(motion, &mut MotionDriven::new(plant, &mut joints), t, x, dt)
    }

    /// Torque-driven simulation: all nine coordinates integrated from `q0`, `v0` at `t0`
    /// [s] to `t_end` [s] under the joint torques of `controller` and the contact forces
    /// (`aba_with_contacts`). Samples are appended to `out`; errors as in
    /// [`Simulator::run_motion_driven`].
    pub fn run_torque_driven<C: Controller>(
        &mut self,
        t0: f64,
        q0: [f64; NQ],
        v0: [f64; NV],
        t_end: f64,
        mut controller: C,
        out: &mut SimOutput,
    ) -> Result<(), DynamicsError> {
        let n = self.checked_sample_count(t0, t_end)?;
        let interval = self.params.output_interval;
        let mut x = [0.0; NX_TORQUE];
        x[..NQ].copy_from_slice(&q0);
        x[NQ..].copy_from_slice(&v0);
        let (plant, _, torque) = self.parts();
        let mut sys = TorqueDriven::new(plant, &mut controller);
        run(torque, &mut sys, t0, x, n, interval, out)
    }

    /// One torque-driven advance of `x = [q (9), v (9)]` from `*t` to `*t + dt` [s], without
    /// output (the inner loop of [`Simulator::run_torque_driven`]).
    pub fn step_torque_driven<C: Controller>(
        &mut self,
        t: &mut f64,
        x: &mut [f64; NX_TORQUE],
        dt: f64,
        mut controller: C,
    ) -> Result<(), DynamicsError> {
        let (plant, _, torque) = self.parts();
        step(
            torque,
            &mut TorqueDriven::new(plant, &mut controller),
            t,
            x,
            dt,
        )
    }

    /// [m] The hip height `z_b` at which the robot in pose `q` (its `z_b` ignored), at
    /// rest, is carried by the ground: the vertical contact forces sum to its weight.
    /// Bisection between first touch and a penetration of `SimParams::max_penetration`.
    pub fn static_base_height(&mut self, q: &[f64; NQ]) -> Result<f64, DynamicsError> {
        static_base_height(
            &self.model,
            &mut self.data,
            &self.ground,
            q,
            self.params.max_penetration,
        )
    }
}

/// The run loop of both modes: `n` output samples of `sys` from state `x` at `t0` [s], one
/// every `interval` [s], appended to `out` (reserved first). The integrator is reset; every
/// state it steps to is checked by the guards, and so is the initial state.
fn run<const N: usize, S: DrivenSystem<N>>(
    integrator: &mut Integrator<N>,
    sys: &mut S,
    t0: f64,
    mut x: [f64; N],
    n: usize,
    interval: f64,
    out: &mut SimOutput,
) -> Result<(), DynamicsError> {
    out.reserve_total(out.len() + n);
    integrator.reset();
    let mut t = t0;
    let mut extra = 0;
    let result = (|| {
        for k in 0..n {
            let tk = if k == 0 { t0 } else { t0 + k as f64 * interval };
            integrator.advance(sys, &mut t, &mut x, tk, |s: &mut S, t, x| s.check(t, x))?;
            if k == 0 {
                // `advance` checks every state it steps to; only the initial state
                // (sample 0, no step taken) is checked here.
                sys.check(t, &x)?;
            }
            let s = sys.sample(t, &x)?;
            extra += 1;
            out.push_checked(&s)?;
        }
        Ok(())
    })();
    out.stats = add_stats(out.stats, integrator.stats(), extra);
    result
}

/// The step of both modes: advances `x` from `*t` to `*t + dt` [s], guards checked, no
/// output.
fn step<const N: usize, S: DrivenSystem<N>>(
    integrator: &mut Integrator<N>,
    sys: &mut S,
    t: &mut f64,
    x: &mut [f64; N],
    dt: f64,
) -> Result<(), DynamicsError> {
    let t_end = *t + dt;
    integrator.advance(sys, t, x, t_end, |s: &mut S, t, x| s.check(t, x))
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

#[cfg(test)]
mod tests {
    use super::*;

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
}

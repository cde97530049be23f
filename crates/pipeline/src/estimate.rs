//! The fast estimate without simulation: inverse dynamics along the planned motion with the
//! planned ground reaction (`walkspec_reaction::distribute` with the contact schedule's
//! weights), the reaction the ground-compensated reference makes the simulated ground carry.

use crate::specs::Specs;
use walkspec_dynamics::rnea_with_contacts;
use walkspec_gait::{Pattern, PatternState};
use walkspec_model::{NJ, NQ, NV, joint_part};
use walkspec_reaction::{GroundReference, ReferenceSettings, distribute};

use crate::error::{PipelineError, Stage};
use crate::workspace::{Inputs, Workspace};

/// Joint torques and ground forces along the planned motion, from inverse dynamics alone.
///
/// Sampled at the walk's sample rate, `t_k = k / sample_rate` over `[0, duration]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// [s] Sample times.
    pub t: Vec<f64>,
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]` per sample.
    pub tau: Vec<[f64; NJ]>,
    /// [N] Ground force `(f_x, f_z)` on `[heel_R, toe_R, heel_L, toe_L]` per sample.
    pub forces: Vec<[[f64; 2]; 4]>,
    /// [N, N, N m] The wrench at the hip point the distributed forces fail to supply
    /// (`rnea_with_contacts(..)[0..3]`): zero while the ZMP lies inside the contact points'
    /// hull, nonzero when the distribution had to clip.
    pub residual: Vec<[f64; 3]>,
    /// Specifications from the estimated torques and the planned joint motion.
    pub specs: Specs,
}

impl Estimate {
    /// [N m] The largest |residual moment| over the samples (0 when the ZMP never leaves
    /// the contact hull).
    pub fn max_residual_moment(&self) -> f64 {
        self.residual.iter().fold(0.0, |m, r| m.max(r[2].abs()))
    }

    /// [N m] The estimated joint torques at `t` [s], linearly interpolated between samples
    /// (held at the ends).
    pub fn tau_at(&self, t: f64) -> [f64; NJ] {
        let n = self.t.len();
        if n == 0 {
            return [0.0; 6];
        }
        let k = self.t.partition_point(|&x| x <= t);
        if k == 0 {
            return self.tau[0];
        }
        if k >= n {
            return self.tau[n - 1];
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        std::array::from_fn(|j| self.tau[k - 1][j] + w * (self.tau[k][j] - self.tau[k - 1][j]))
    }
}

/// The inverse-dynamics estimate of `pattern` (planned for `inputs.walk` on `inputs.robot`).
///
/// Per sample: the wrench the ground must supply is `rnea(q, v, a)[0..3]`; it is shared
/// over the contact points by the planned reaction (a rigid body on springs of the ground
/// law's exponent, each point's share ramping in after touch-down and out before lift-off;
/// `walkspec_reaction`); the joint torques are `rnea_with_contacts(q, v, a, forces)[3..9]`.
/// Specifications over the pattern's steady window and the whole walk.
pub fn estimate(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
) -> Result<Estimate, PipelineError> {
    estimate_in(ws, inputs, pattern, None)
}

/// [`estimate`] over the samples inside `window` [s] only (`k / sample_rate` in `window`):
/// the same values at those samples, and `specs.whole` over `window` (so equal to
/// `specs.steady` when `window` is the steady window). For screening many walks by their
/// steady steps at a fraction of the cost.
pub fn estimate_window(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
    window: (f64, f64),
) -> Result<Estimate, PipelineError> {
    estimate_in(ws, inputs, pattern, Some(window))
}

/// The planned reaction of `pattern` without compensation, then the estimate over `window`
/// (`None`: every sample).
fn estimate_in(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
    window: Option<(f64, f64)>,
) -> Result<Estimate, PipelineError> {
    ws.ensure(inputs);
    // The workspace's ground is the walk's terrain (a bad combination is reported here).
    inputs
        .sim_ground()
        .map_err(PipelineError::dynamics(Stage::Estimate))?;
    let settings = ReferenceSettings {
        compensate: false,
        // Evaluated once per sample: a table would cost more than it saves.
        table_step: 0.0,
        ..inputs.reference
    };
    let reference = GroundReference::new(&ws.model, &mut ws.data, &ws.ground, pattern, &settings)
        .map_err(PipelineError::reaction(Stage::Estimate))?;
    estimate_over(ws, inputs, &reference, window, &[])
}

pub(crate) fn estimate_into(
    ws: &mut Workspace,
    inputs: &Inputs,
    reference: &GroundReference,
) -> Result<Estimate, PipelineError> {
    estimate_over(ws, inputs, reference, None, &[])
}

/// [`estimate_into`] with the samples another pass already computed at the same times
/// (`known[k]`: sample `k`, the same bits as computing it here).
pub(crate) fn estimate_known(
    ws: &mut Workspace,
    inputs: &Inputs,
    reference: &GroundReference,
    known: &[Option<KnownSample>],
) -> Result<Estimate, PipelineError> {
    estimate_over(ws, inputs, reference, None, known)
}

/// One sample of the estimate, computed by another pass at the sample's time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct KnownSample {
    /// [s] The time (exactly the estimate's `k / sample_rate`, capped at the duration).
    pub(crate) t: f64,
    /// The pattern's state there.
    pub(crate) state: PatternState,
    /// [N] The planned reaction's forces there.
    pub(crate) forces: [[f64; 2]; 4],
    /// [N, N, N m, N m x6] `rnea_with_contacts` of the state with those forces.
    pub(crate) tau: [f64; NV],
}

/// [s] The time of the estimate's sample `k` at `rate` [Hz] over `duration` [s].
#[inline]
pub(crate) fn sample_time(k: usize, rate: f64, duration: f64) -> f64 {
    (k as f64 / rate).min(duration)
}

/// The number of the estimate's samples at `rate` [Hz] over `duration` [s] (0 for a rate
/// that is not finite and positive).
pub(crate) fn sample_count(rate: f64, duration: f64) -> usize {
    if !(rate.is_finite() && rate > 0.0) {
        return 0;
    }
    // Round-off guard: the last sample is kept when k / rate lands within 1e-9 s of the end.
    ((duration * rate) + 1e-9).floor() as usize + 1
}

fn estimate_over(
    ws: &mut Workspace,
    inputs: &Inputs,
    reference: &GroundReference,
    window: Option<(f64, f64)>,
    known: &[Option<KnownSample>],
) -> Result<Estimate, PipelineError> {
    let pattern = reference.pattern();
    let duration = pattern.duration();
    let rate = inputs.walk.sample_rate;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(PipelineError::invalid(
            "walk.sample_rate",
            rate,
            "finite and > 0 Hz",
        ));
    }
    let n = sample_count(rate, duration);
    let mut t_out = Vec::with_capacity(n);
    let mut tau_out = Vec::with_capacity(n);
    let mut forces_out = Vec::with_capacity(n);
    let mut residual_out = Vec::with_capacity(n);
    ws.clear_rows();
    // The samples inside the window (edges widened by a relative 1e-9, as the specs' windows).
    let (first, last) = match window {
        None => (0, n - 1),
        Some((a, b)) => {
            let a = ((a - 1e-9 * a.abs()) * rate).ceil().max(0.0) as usize;
            let b = (((b + 1e-9 * b.abs()) * rate).floor() as usize).min(n - 1);
            (a.min(n - 1), b)
        }
    };
    for k in first..=last {
        let t = sample_time(k, rate, duration);
        let (s, forces, tau) = match known.get(k).copied().flatten() {
            Some(row) if row.t.to_bits() == t.to_bits() => (row.state, row.forces, row.tau),
            _ => {
                let s = pattern.eval(t);
                let r = reference.reaction_at(&ws.model, &mut ws.data, t, &s);
                let tau = *rnea_with_contacts(&ws.model, &mut ws.data, &s.q, &s.v, &s.a, &r.forces);
                (s, r.forces, tau)
            }
        };
        let tj = joint_part(&tau);
        t_out.push(t);
        tau_out.push(tj);
        forces_out.push(forces);
        residual_out.push([tau[0], tau[1], tau[2]]);
        ws.t.push(t);
        ws.angle.push(joint_part(&s.q));
        ws.speed.push(joint_part(&s.v));
        ws.accel.push(joint_part(&s.a));
        ws.torque.push(tj);
    }
    let specs = ws.specs(
        pattern.steady_window(),
        window.unwrap_or((0.0, duration)),
        inputs.walk.step_period,
        Stage::Estimate,
    )?;
    Ok(Estimate {
        t: t_out,
        tau: tau_out,
        forces: forces_out,
        residual: residual_out,
        specs,
    })
}

/// The estimate at one state: the distributed ground forces and the joint torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateEstimate {
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    pub tau: [f64; NJ],
    /// [N] Ground force `(f_x, f_z)` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub forces: [[f64; 2]; 4],
    /// [N, N, N m] What the distributed forces fail to supply at the hip point.
    pub residual: [f64; 3],
}

/// The estimate's inverse dynamics at one state `q`, `v`, `a` (nine each: [m, m, rad x7]
/// and their rates) with the contact points `contact` (`[heel_R, toe_R, heel_L, toe_L]`)
/// able to carry load, each fully weighted, as springs of the ground law's exponent.
pub fn estimate_state(
    ws: &mut Workspace,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
    contact: [bool; 4],
) -> StateEstimate {
    use walkspec_dynamics::NormalLaw;
    let w = contact.map(|c| if c { 1.0 } else { 0.0 });
    let p = ws.ground.normal.static_exponent();
    let r = distribute(&ws.model, &mut ws.data, q, v, a, w, p);
    let tau = *rnea_with_contacts(&ws.model, &mut ws.data, q, v, a, &r.forces);
    StateEstimate {
        tau: joint_part(&tau),
        forces: r.forces,
        residual: [tau[0], tau[1], tau[2]],
    }
}

//! The fast estimate without simulation: inverse dynamics along the planned motion with the
//! ground reaction the motion itself requires (see `distribute` for the distribution rule).

use walkspec_actuator::Specs;
use walkspec_dynamics::rnea_with_contacts;
use walkspec_gait::{FootContact, Pattern};

use crate::distribute::distribute;
use crate::error::{PipelineError, Stage};
use crate::run::{Inputs, Workspace, joints};

/// Joint torques and ground forces along the planned motion, from inverse dynamics alone.
///
/// Sampled at the walk's sample rate, `t_k = k / sample_rate` over `[0, duration]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// [s] Sample times.
    pub t: Vec<f64>,
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]` per sample.
    pub tau: Vec<[f64; 6]>,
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
}

/// The inverse-dynamics estimate of `pattern` (planned for `inputs.walk` on `inputs.robot`).
///
/// Per sample: the wrench the ground must supply is `rnea(q, v, a)[0..3]`; it is
/// distributed over the contact points the pattern has in contact by the lever rule (the
/// centre of pressure equals the ZMP, clipped to the contact hull); the joint torques are
/// `rnea_with_contacts(q, v, a, forces)[3..9]`. Specifications over the pattern's steady
/// window and the whole walk.
pub fn estimate(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
) -> Result<Estimate, PipelineError> {
    ws.ensure(inputs);
    estimate_into(ws, inputs, pattern)
}

pub(crate) fn estimate_into(
    ws: &mut Workspace,
    inputs: &Inputs,
    pattern: &Pattern,
) -> Result<Estimate, PipelineError> {
    let duration = pattern.duration();
    let rate = inputs.walk.sample_rate;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(PipelineError::invalid(
            "walk.sample_rate",
            rate,
            "finite and > 0 Hz",
        ));
    }
    // Round-off guard: the last sample is kept when k / rate lands within 1e-9 s of the end.
    let n = ((duration * rate) + 1e-9).floor() as usize + 1;
    let mut t_out = Vec::with_capacity(n);
    let mut tau_out = Vec::with_capacity(n);
    let mut forces_out = Vec::with_capacity(n);
    let mut residual_out = Vec::with_capacity(n);
    ws.clear_rows();
    for k in 0..n {
        let t = (k as f64 / rate).min(duration);
        let s = pattern.eval(t);
        let r = distribute(
            &ws.model,
            &mut ws.data,
            &s.q,
            &s.v,
            &s.a,
            contact_points_of(s.contacts),
        );
        let tau = *rnea_with_contacts(&ws.model, &mut ws.data, &s.q, &s.v, &s.a, &r.forces);
        let tj = joints(&tau);
        t_out.push(t);
        tau_out.push(tj);
        forces_out.push(r.forces);
        residual_out.push([tau[0], tau[1], tau[2]]);
        ws.t.push(t);
        ws.angle.push(joints(&s.q));
        ws.speed.push(joints(&s.v));
        ws.accel.push(joints(&s.a));
        ws.torque.push(tj);
    }
    let specs = ws.specs(
        pattern.steady_window(),
        (0.0, duration),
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

/// Which of `[heel_R, toe_R, heel_L, toe_L]` touch, from the pattern's foot contacts
/// `[right, left]`: a flat foot on heel and toe, a toe (heel) pivot on its toe (heel) alone.
pub(crate) fn contact_points_of(feet: [FootContact; 2]) -> [bool; 4] {
    let mut out = [false; 4];
    for (f, c) in feet.iter().enumerate() {
        let (heel, toe) = match c {
            FootContact::Flat => (true, true),
            FootContact::ToePivot => (false, true),
            FootContact::HeelPivot => (true, false),
            FootContact::Air => (false, false),
        };
        out[2 * f] = heel;
        out[2 * f + 1] = toe;
    }
    out
}

/// The estimate at one state: the distributed ground forces and the joint torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateEstimate {
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    pub tau: [f64; 6],
    /// [N] Ground force `(f_x, f_z)` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub forces: [[f64; 2]; 4],
    /// [N, N, N m] What the distributed forces fail to supply at the hip point.
    pub residual: [f64; 3],
}

/// The estimate's inverse dynamics at one state `q`, `v`, `a` (nine each: [m, m, rad x7]
/// and their rates) with the contact points `contact` (`[heel_R, toe_R, heel_L, toe_L]`)
/// able to carry load: the distribution rule of [`estimate`], then `rnea_with_contacts`.
pub fn estimate_state(
    ws: &mut Workspace,
    q: &[f64; 9],
    v: &[f64; 9],
    a: &[f64; 9],
    contact: [bool; 4],
) -> StateEstimate {
    let r = distribute(&ws.model, &mut ws.data, q, v, a, contact);
    let tau = *rnea_with_contacts(&ws.model, &mut ws.data, q, v, a, &r.forces);
    StateEstimate {
        tau: joints(&tau),
        forces: r.forces,
        residual: [tau[0], tau[1], tau[2]],
    }
}

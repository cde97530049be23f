//! Joint references and controllers of the torque-driven mode: [`JointTarget`], the
//! [`Controller`] trait and the PD controller with feed-forward [`PdFeedForward`].

use walkspec_model::{NJ, NQ, NV};

/// Joint angles, speeds and accelerations in the order
/// `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointTarget {
    /// [rad] Joint angles.
    pub q: [f64; NJ],
    /// [rad/s] Joint speeds.
    pub v: [f64; NJ],
    /// [rad/s^2] Joint accelerations.
    pub a: [f64; NJ],
}

/// A joint-torque controller of the torque-driven mode: writes the six joint torques [N m]
/// at time `t` [s] from the state `q`, `v` (nine each). Closures
/// `FnMut(f64, &[f64; NQ], &[f64; NV], &mut [f64; NJ])` are controllers.
pub trait Controller {
    /// Writes the joint torques [N m] `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    fn torque(&mut self, t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]);
}

impl<F: FnMut(f64, &[f64; NQ], &[f64; NV], &mut [f64; NJ])> Controller for F {
    #[inline]
    fn torque(&mut self, t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]) {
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
    pub kp: [f64; NJ],
    /// [N m s/rad] Derivative gains per joint.
    pub kd: [f64; NJ],
    /// [N m] Torque limits per joint (symmetric, > 0; `f64::INFINITY` for none).
    pub torque_limit: [f64; NJ],
    /// The reference: `FnMut(t [s], &mut JointTarget, &mut [f64; NJ] feed-forward [N m])`.
    pub reference: R,
    target: JointTarget,
}

impl<R: FnMut(f64, &mut JointTarget, &mut [f64; NJ])> PdFeedForward<R> {
    /// A controller from gains, limits and a reference.
    pub fn new(kp: [f64; NJ], kd: [f64; NJ], torque_limit: [f64; NJ], reference: R) -> Self {
        PdFeedForward {
            kp,
            kd,
            torque_limit,
            reference,
            target: JointTarget::default(),
        }
    }
}

impl<R: FnMut(f64, &mut JointTarget, &mut [f64; NJ])> Controller for PdFeedForward<R> {
    fn torque(&mut self, t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]) {
        *tau = [0.0; NJ];
        (self.reference)(t, &mut self.target, tau);
        for j in 0..6 {
            let u = tau[j]
                + self.kp[j] * (self.target.q[j] - q[3 + j])
                + self.kd[j] * (self.target.v[j] - v[3 + j]);
            tau[j] = u.clamp(-self.torque_limit[j], self.torque_limit[j]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pd_saturates() {
        let mut pd = PdFeedForward::new([100.0; 6], [10.0; 6], [5.0; 6], |_t, r, ff| {
            r.q = [1.0; 6];
            ff[0] = 1.0;
        });
        let mut tau = [0.0; 6];
        pd.torque(0.0, &[0.0; 9], &[0.0; 9], &mut tau);
        assert_eq!(tau, [5.0; 6]);
        let mut q = [0.0; NQ];
        q[3..].copy_from_slice(&[1.0; 6]);
        pd.torque(0.0, &q, &[0.0; 9], &mut tau);
        assert_eq!(tau, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
}

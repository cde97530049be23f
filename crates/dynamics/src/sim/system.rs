//! The two driving modes of eq. (9) as ODE systems over their own state:
//!
//! - motion-driven ([`MotionDriven`], state `[x_b, z_b, phi_b, vx_b, vz_b, w_b]`): the
//!   joints follow a reference, the base is free; the base acceleration solves
//!   `M_bb a_b = (J^T F)_b - rnea(q, v, [0, 0, 0, a_j])_b` and the drive torques are
//!   measured by inverse dynamics;
//! - torque-driven ([`TorqueDriven`], state `[q (9), v (9)]`): all nine coordinates are free
//!   under a controller's joint torques (`aba_with_contacts`).
//!
//! Both share a [`Plant`] (model, workspace, ground, guards) and implement
//! [`DrivenSystem`], which the single run/step loop of the simulator is generic over.

use nalgebra::{Matrix3, Vector3};
use walkspec_model::{NJ, NQ, NV};

/// Size of the motion-driven ODE state: the base's coordinates and velocities
/// (`[x_b, z_b, phi_b, xd_b, zd_b, phid_b]`; the joints are prescribed).
pub(super) const NX_MOTION: usize = 2 * (NQ - NJ);

/// Size of the torque-driven ODE state: every coordinate, then every velocity.
pub(super) const NX_TORQUE: usize = NQ + NV;

use super::controller::{Controller, JointTarget};
use super::guards::{Guards, diverged};
use super::output::Sample;
use super::pressure::{contacts, contacts_at};
use crate::algorithms::{LinkPasses, aba_with_contacts};
use crate::contact::Ground;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::integrate::OdeSystem;
use crate::model::Model;

/// What both driving modes act on: the model and its workspace, the ground and the guards.
pub(super) struct Plant<'a> {
    pub(super) model: &'a Model,
    pub(super) data: &'a mut Data,
    pub(super) ground: &'a Ground,
    pub(super) guards: Guards,
}

impl Plant<'_> {
    /// The guard check of the full state `q`, `v` at `t` [s].
    #[inline]
    fn check(&mut self, t: f64, q: &[f64; NQ], v: &[f64; NV]) -> Result<(), DynamicsError> {
        self.guards
            .check(self.model, self.data, self.ground, t, q, v)
    }

    /// A sample at `(t, q, v)` with the contact forces, depths, centre of pressure and total
    /// normal force filled in (accelerations and torques zero).
    #[inline]
    fn contact_sample(&mut self, t: f64, q: [f64; NQ], v: [f64; NV]) -> Sample {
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
        s
    }
}

/// A driving mode: an ODE system over its own state of `N` entries that can also check a
/// state against the guards and evaluate a full output sample at it.
pub(super) trait DrivenSystem<const N: usize>: OdeSystem<N> {
    /// The guard check of state `x` at `t` [s] ([`DynamicsError::Diverged`] on failure).
    fn check(&mut self, t: f64, x: &[f64; N]) -> Result<(), DynamicsError>;

    /// Everything at state `x` and time `t` [s], drive torques included.
    fn sample(&mut self, t: f64, x: &[f64; N]) -> Result<Sample, DynamicsError>;
}

/// Solves `M_bb a_b = r_b` for the base acceleration [m/s^2, m/s^2, rad/s^2] by a stack
/// Cholesky factorization of the 3x3 base inertia (lower triangle read); `None` when `M_bb`
/// is not positive definite (only at a non-finite state: it is the composite inertia of
/// bodies with positive masses and inertias).
#[inline]
fn base_acceleration(mbb: &[[f64; 3]; 3], rb: &[f64; 3]) -> Option<[f64; 3]> {
    let m = Matrix3::from_fn(|i, j| mbb[i][j]);
    let chol = m.cholesky()?;
    Some(chol.solve(&Vector3::from(*rb)).into())
}

/// Motion-driven system: state `[x_b, z_b, phi_b, vx_b, vz_b, w_b]` [m, m, rad, m/s, m/s,
/// rad/s]; the joints follow `joints(t, target)`.
pub(super) struct MotionDriven<'a, J> {
    plant: Plant<'a>,
    joints: &'a mut J,
    target: JointTarget,
    /// [s] The time `target` holds (NaN before the first call): the integrator asks for the
    /// same time repeatedly (Dormand-Prince's last two stages, the guard after a step, the
    /// output sample), and the reference is a function of time alone.
    target_t: f64,
    /// The last evaluation, kept in place (written over, not rebuilt: it is on the hot
    /// path): an accepted step ends at the state its last stage was evaluated at, and both
    /// the guard after it and the output sample there (with cut steps, every sample) ask
    /// that state again.
    last: LastEvaluation,
}

/// What [`MotionDriven::evaluate`] found at one state (drive torques not included).
struct LastEvaluation {
    /// The bit patterns of the state's `(t, x)`; `None` before the first evaluation (the
    /// other fields then hold nothing evaluated).
    key: Option<[u64; 1 + NX_MOTION]>,
    /// The sample at that state, its torques zero.
    sample: Sample,
    /// The link passes at that state (for the drive torques).
    passes: LinkPasses,
    /// [m] World positions of the four contact points (for the penetration guard).
    positions: [[f64; 2]; 4],
    /// Whether the base inertia was factorized (else the base accelerations are NaN).
    ok: bool,
}

/// The bit patterns of `(t, x)`, to recognise a state evaluated before exactly.
#[inline]
fn state_key(t: f64, x: &[f64; NX_MOTION]) -> [u64; 1 + NX_MOTION] {
    let mut k = [t.to_bits(); 1 + NX_MOTION];
    for (k, x) in k[1..].iter_mut().zip(x) {
        *k = x.to_bits();
    }
    k
}

impl<'a, J: FnMut(f64, &mut JointTarget)> MotionDriven<'a, J> {
    pub(super) fn new(plant: Plant<'a>, joints: &'a mut J) -> Self {
        MotionDriven {
            joints,
            target: JointTarget::default(),
            target_t: f64::NAN,
            last: LastEvaluation {
                key: None,
                sample: Sample::default(),
                passes: LinkPasses::new(plant.model, &[0.0; NQ], &[0.0; NV]),
                positions: [[0.0; 2]; 4],
                ok: false,
            },
            plant,
        }
    }

    /// The full state `(q, v)` at `t` [s]: the base from `x`, the joints from the reference.
    fn full_state(&mut self, t: f64, x: &[f64; NX_MOTION]) -> ([f64; NQ], [f64; NV]) {
        // The same time as the last call (bit for bit): its target again.
        if t.to_bits() != self.target_t.to_bits() {
            (self.joints)(t, &mut self.target);
            self.target_t = t;
        }
        let mut q = [0.0; NQ];
        let mut v = [0.0; NV];
        q[..3].copy_from_slice(&x[..3]);
        v[..3].copy_from_slice(&x[3..]);
        q[3..].copy_from_slice(&self.target.q);
        v[3..].copy_from_slice(&self.target.v);
        (q, v)
    }

    /// Evaluates the state `x` at `t` [s] into `self.last`: the contact forces and the base
    /// acceleration, without the drive torques (a state evaluated last is not evaluated
    /// again).
    ///
    /// One position and velocity pass over the links serves the contact points, inverse
    /// dynamics and the base inertia ([`LinkPasses`]; the same bits as the stand-alone
    /// functions).
    fn evaluate(&mut self, t: f64, x: &[f64; NX_MOTION]) -> &LastEvaluation {
        let key = state_key(t, x);
        if self.last.key == Some(key) {
            return &self.last;
        }
        let (q, v) = self.full_state(t, x);
        let model = self.plant.model;
        let last = &mut self.last;
        last.key = Some(key);
        last.passes = LinkPasses::new(model, &q, &v);
        let points = last.passes.contact_points(model);
        last.positions = std::array::from_fn(|k| points[k].pos);
        let s = &mut last.sample;
        s.t = t;
        s.q = q;
        s.v = v;
        s.tau = [0.0; NJ];
        let (cop, total) = contacts_at(self.plant.ground, &points, &mut s.forces, &mut s.depth);
        s.cop_x = cop;
        s.normal_force = total;
        let mut a = [0.0; NV];
        a[3..].copy_from_slice(&self.target.a);
        // rnea_with_contacts(q, v, [0, a_j], F)_b = rnea_b - (J^T F)_b.
        let r = last.passes.rnea_with_contacts(model, &a, &s.forces);
        let rb = [-r[0], -r[1], -r[2]];
        let ab = base_acceleration(&last.passes.base_inertia(), &rb);
        a[..3].copy_from_slice(&ab.unwrap_or([f64::NAN; 3]));
        s.a = a;
        last.ok = ab.is_some();
        last
    }
}

impl<J: FnMut(f64, &mut JointTarget)> OdeSystem<NX_MOTION> for MotionDriven<'_, J> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64; NX_MOTION], dxdt: &mut [f64; NX_MOTION]) {
        let a = self.evaluate(t, x).sample.a;
        dxdt[..3].copy_from_slice(&x[3..]);
        dxdt[3..].copy_from_slice(&a[..3]);
    }
}

impl<J: FnMut(f64, &mut JointTarget)> DrivenSystem<NX_MOTION> for MotionDriven<'_, J> {
    fn check(&mut self, t: f64, x: &[f64; NX_MOTION]) -> Result<(), DynamicsError> {
        let (q, v) = self.full_state(t, x);
        if self.last.key == Some(state_key(t, x)) {
            // The state of the last evaluation: its contact points are known.
            let Plant { ground, guards, .. } = &self.plant;
            guards.check_speeds(t, &q, &v)?;
            guards.check_depths(ground, &self.last.positions, t, &q, &v)
        } else {
            self.plant.check(t, &q, &v)
        }
    }

    fn sample(&mut self, t: f64, x: &[f64; NX_MOTION]) -> Result<Sample, DynamicsError> {
        let model = self.plant.model;
        let last = self.evaluate(t, x);
        let mut s = last.sample;
        if !last.ok {
            return Err(diverged(
                t,
                &s.q,
                &s.v,
                "the base inertia M_bb is not positive definite (Cholesky failed)".into(),
            ));
        }
        let tau = last.passes.rnea_with_contacts(model, &s.a, &s.forces);
        s.tau.copy_from_slice(&tau[3..]);
        Ok(s)
    }
}

/// Torque-driven system: state `[q (9), v (9)]` [m, m, rad x 7, m/s, m/s, rad/s x 7]; the
/// joint torques come from the controller.
pub(super) struct TorqueDriven<'a, C> {
    plant: Plant<'a>,
    controller: &'a mut C,
}

impl<'a, C: Controller> TorqueDriven<'a, C> {
    pub(super) fn new(plant: Plant<'a>, controller: &'a mut C) -> Self {
        TorqueDriven { plant, controller }
    }

    fn evaluate(&mut self, t: f64, x: &[f64; NX_TORQUE]) -> Sample {
        let (q, v) = split_state(x);
        let mut tau = [0.0; NJ];
        self.controller.torque(t, &q, &v, &mut tau);
        let mut s = self.plant.contact_sample(t, q, v);
        s.tau = tau;
        let mut tau9 = [0.0; NV];
        tau9[3..].copy_from_slice(&s.tau);
        let Plant { model, data, .. } = &mut self.plant;
        s.a = *aba_with_contacts(model, data, &q, &v, &tau9, &s.forces);
        s
    }
}

impl<C: Controller> OdeSystem<NX_TORQUE> for TorqueDriven<'_, C> {
    #[inline]
    fn rhs(&mut self, t: f64, x: &[f64; NX_TORQUE], dxdt: &mut [f64; NX_TORQUE]) {
        let s = self.evaluate(t, x);
        dxdt[..NQ].copy_from_slice(&x[NQ..]);
        dxdt[NQ..].copy_from_slice(&s.a);
    }
}

impl<C: Controller> DrivenSystem<NX_TORQUE> for TorqueDriven<'_, C> {
    fn check(&mut self, t: f64, x: &[f64; NX_TORQUE]) -> Result<(), DynamicsError> {
        let (q, v) = split_state(x);
        self.plant.check(t, &q, &v)
    }

    fn sample(&mut self, t: f64, x: &[f64; NX_TORQUE]) -> Result<Sample, DynamicsError> {
        Ok(self.evaluate(t, x))
    }
}

#[inline]
fn split_state(x: &[f64; NX_TORQUE]) -> ([f64; NQ], [f64; NV]) {
    let mut q = [0.0; NQ];
    let mut v = [0.0; NV];
    q.copy_from_slice(&x[..NQ]);
    v.copy_from_slice(&x[NQ..]);
    (q, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_acceleration_solves_and_refuses_indefinite() {
        let m = [[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 2.0]];
        let b = [1.0, -2.0, 0.3];
        let x = base_acceleration(&m, &b).unwrap();
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| m[i][j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-14);
        }
        let indefinite = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(base_acceleration(&indefinite, &b), None);
        let nan = [[f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert_eq!(base_acceleration(&nan, &b), None);
    }
}

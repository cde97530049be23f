//! The per-call workspace `Data`: every buffer the algorithms write.
//!
//! All spatial quantities are planar and expressed in world-aligned axes about the current hip
//! point (a world-fixed point that coincides with the hip at this instant): motion vectors
//! `(vx, vz, w)` [m/s, m/s, rad/s], force vectors `(fx, fz, n)` [N, N, N m], rigid-body
//! inertias as `(m, m cx, m cz, I_o)` [kg, kg m, kg m, kg m^2] with `c` the centre of mass
//! relative to the hip point and `I_o` the pitch inertia about the hip point.

use nalgebra::SMatrix;

use crate::model::{Model, NB};

/// Position, velocity and velocity-product ("bias") acceleration of one contact point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPointState {
    /// [m] World position `(x, z)`.
    pub pos: [f64; 2],
    /// [m/s] World velocity `(vx, vz)` (equal to `J v`).
    pub vel: [f64; 2],
    /// [m/s^2] Acceleration at zero generalized acceleration, `Jdot v` `(ax, az)`, without
    /// gravity: the point's acceleration is `J a + Jdot v`.
    pub bias_acc: [f64; 2],
}

/// Preallocated workspace of the algorithms (Pinocchio's `Data`).
///
/// Create it once per [`Model`] with [`Data::new`] and reuse it for every call: no algorithm
/// allocates. Results are returned as references into it and stay valid until the next call.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nv: usize,
    pub(crate) nbodies: usize,
    /// Sine and cosine of each body's absolute pitch.
    pub(crate) sc: [[f64; 2]; NB],
    /// [m] Each body's frame origin (its proximal joint) relative to the hip point.
    pub(crate) origin: [[f64; 2]; NB],
    /// [m] Each body's centre of mass relative to the hip point.
    pub(crate) com: [[f64; 2]; NB],
    /// Each body's inertia `(m, m cx, m cz, I_o)` about the hip point.
    pub(crate) inertia: [[f64; 4]; NB],
    /// Composite inertias (same layout).
    pub(crate) composite: [[f64; 4]; NB],
    /// Spatial velocities.
    pub(crate) v: [[f64; 3]; NB],
    /// Spatial accelerations.
    pub(crate) a: [[f64; 3]; NB],
    /// Spatial forces.
    pub(crate) f: [[f64; 3]; NB],
    /// Velocity-product accelerations `v_parent x S qd`.
    pub(crate) c: [[f64; 3]; NB],
    /// Articulated inertias, symmetric `(xx, xz, xw, zz, zw, ww)`.
    pub(crate) ia: [[f64; 6]; NB],
    /// Articulated bias forces.
    pub(crate) pa: [[f64; 3]; NB],
    /// `U = IA S`.
    pub(crate) u: [[f64; 3]; NB],
    /// `1 / (S^T U)`.
    pub(crate) dinv: [f64; NB],
    /// `tau - S^T pA`.
    pub(crate) uu: [f64; NB],
    /// [N, N, N m] Output of rnea and its variants.
    pub(crate) tau: [f64; 9],
    /// [N, N, N m] Output of nonlinear_effects.
    pub(crate) nle: [f64; 9],
    /// [m/s^2, m/s^2, rad/s^2] Output of aba.
    pub(crate) ddq: [f64; 9],
    /// Output of crba.
    pub(crate) m: SMatrix<f64, 9, 9>,
    /// Output of contact_jacobian.
    pub(crate) jc: SMatrix<f64, 8, 9>,
    /// Output of contact_points.
    pub(crate) contacts: [ContactPointState; 4],
}

impl Data {
    /// Allocates the workspace for `model` (once; the algorithms never allocate).
    pub fn new(model: &Model) -> Data {
        Data {
            nv: Model::NV,
            nbodies: model.mass.len(),
            sc: [[0.0, 1.0]; NB],
            origin: [[0.0; 2]; NB],
            com: [[0.0; 2]; NB],
            inertia: [[0.0; 4]; NB],
            composite: [[0.0; 4]; NB],
            v: [[0.0; 3]; NB],
            a: [[0.0; 3]; NB],
            f: [[0.0; 3]; NB],
            c: [[0.0; 3]; NB],
            ia: [[0.0; 6]; NB],
            pa: [[0.0; 3]; NB],
            u: [[0.0; 3]; NB],
            dinv: [0.0; NB],
            uu: [0.0; NB],
            tau: [0.0; 9],
            nle: [0.0; 9],
            ddq: [0.0; 9],
            m: SMatrix::zeros(),
            jc: SMatrix::zeros(),
            contacts: [ContactPointState::default(); 4],
        }
    }
}

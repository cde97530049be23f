//! The per-call workspace `Data`: every buffer the algorithms write (their results), and the
//! contact-point state type.

use nalgebra::SMatrix;
use walkspec_model::NV;

use crate::model::Model;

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
/// allocates. Results are returned as references into it and stay valid until the next call
/// of the same algorithm. The per-body intermediates of the recursions live on the stack
/// (fixed-size arrays the optimiser keeps in registers), so `Data` holds only results.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nv: usize,
    pub(crate) nbodies: usize,
    /// [N, N, N m] Output of rnea and its variants.
    pub(crate) tau: [f64; NV],
    /// [N, N, N m] Output of nonlinear_effects.
    pub(crate) nle: [f64; NV],
    /// [m/s^2, m/s^2, rad/s^2] Output of aba.
    pub(crate) ddq: [f64; NV],
    /// [m] Output of center_of_mass.
    pub(crate) com: [f64; 2],
    /// Output of crba.
    pub(crate) m: SMatrix<f64, NV, NV>,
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
            tau: [0.0; NV],
            nle: [0.0; NV],
            ddq: [0.0; NV],
            com: [0.0; 2],
            m: SMatrix::zeros(),
            jc: SMatrix::zeros(),
            contacts: [ContactPointState::default(); 4],
        }
    }
}

//! walkspec-dynamics: planar floating-base multibody dynamics of the seven-link biped, ground
//! contact laws, integrators and simulation (Huang et al. 1999, eqs. 6-9).
//!
//! # Multibody core: eq. (9)
//!
//! `M(q) qdd + H(q, qd) = T + D(q) F` for the planar biped with a floating base, in the
//! Pinocchio style: an immutable [`Model`] built once from a [`walkspec_model::Biped`], a
//! preallocated [`Data`] workspace, and free functions that never allocate and return
//! references into the workspace:
//!
//! - [`rnea`] (inverse dynamics `M a + h`), [`nonlinear_effects`] (`h = H(q, qd)`),
//!   [`crba`] (`M(q)`), [`aba`] (forward dynamics), and the contact variants
//!   [`rnea_with_contacts`] (`rnea - D F`) and [`aba_with_contacts`];
//! - [`center_of_mass`], [`kinetic_energy`], [`potential_energy`], [`momentum`],
//!   [`base_inertia`] (the 3x3 base block of `M`);
//! - contact-point kinematics [`contact_points`] and the contact Jacobian
//!   [`contact_jacobian`] (`D(q)` is its transpose).
//!
//! Coordinates (the project's contract, `docs/method.md`):
//! `q = [x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]` [m, m, rad x7],
//! the base being the chain prismatic-x, prismatic-z, revolute-y at the hip point; the first
//! three generalized forces are the world-frame force along x [N], along z [N] and the moment
//! about +y at the hip point [N m] (what Pinocchio gives for the same URDF chain). Contact
//! points are `[heel_R, toe_R, heel_L, toe_L]`, contact forces world-frame `(f_x, f_z)` [N].
//! Slices of the wrong length panic (documented under `# Panics`); nothing else does.
//!
//! ```
//! use walkspec_dynamics::{aba, crba, rnea, Data, Model};
//! use walkspec_model::Biped;
//!
//! let model = Model::new(&Biped::huang1999());
//! let mut data = Data::new(&model);
//! let q = [0.0, 0.9, 0.0, 0.2, 0.3, -0.1, -0.2, 0.1, 0.0];
//! let v = [0.5, 0.0, 0.1, 1.0, -1.0, 0.5, -1.0, 0.5, 0.0];
//! let a = [0.0, 0.0, 0.0, 2.0, 1.0, -1.0, 0.0, 3.0, 1.0];
//! let tau = *rnea(&model, &mut data, &q, &v, &a);
//! // Forward dynamics inverts inverse dynamics.
//! let a2 = aba(&model, &mut data, &q, &v, &tau);
//! assert!(a.iter().zip(a2).all(|(x, y)| (x - y).abs() < 1e-10));
//! // The mass matrix' translational block is the total mass [kg].
//! let m = crba(&model, &mut data, &q);
//! assert!((m[(0, 0)] - 60.0).abs() < 1e-12 && (m[(1, 1)] - 60.0).abs() < 1e-12);
//! ```

// ---- multibody core: Model, Data, rnea / crba / aba / nonlinear_effects, energies,
// ---- contact-point kinematics and Jacobians (owner: dyncore helper; edit only this block)
mod algorithms;
mod core_trig;
mod data;
mod model;

pub use algorithms::{
    aba, aba_with_contacts, base_inertia, center_of_mass, check_data, contact_jacobian,
    contact_points, crba, kinetic_energy, momentum, nonlinear_effects, potential_energy, rnea,
    rnea_with_contacts,
};
pub use data::{ContactPointState, Data};
pub use model::Model;

// ---- contact laws, ground, integrators, simulation, errors (owner: dynsim helper; edit only this block)
mod contact;
mod error;
mod integrate;
mod simulate;

pub use contact::{
    Friction, Ground, HERTZ_FACTOR, Hertz, NormalLaw, NormalLawConfig, PointContact, SpringDamper,
};
pub use error::{DynamicsError, StateSnapshot};
pub use integrate::{AdaptiveControl, Integrator, IntegratorKind, IntegratorStats, OdeSystem};
pub use simulate::{
    Controller, JointTarget, PdFeedForward, SimOutput, SimParams, Simulator, static_base_height,
};

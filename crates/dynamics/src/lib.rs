//! walkspec-dynamics: planar floating-base multibody dynamics of the seven-link biped, ground
//! contact laws, integrators and simulation (Huang et al. 1999, eqs. 6-9).
//!
//! # What this crate owns, and what it must not know
//!
//! It owns the physics of the robot on the ground: the equations of motion
//! `M(q) qdd + H(q, qd) = T + D(q) F` (eq. 9) and their algorithms, the contact laws of
//! eqs. (6)-(8) [N, m, m/s], the integrators [s], the two simulation modes with their
//! settings, guards and output, and the static base height [m]. Everything is in SI units
//! (lengths [m], angles [rad], masses [kg], forces [N], torques [N m], times [s]).
//!
//! It must not know the walking pattern, the gait parameters, the ZMP criterion, the
//! actuators or any file layout: the robot comes in as a [`walkspec_model::Biped`], joint
//! motions and controllers as closures (or a [`Controller`]), settings as values or RON
//! strings; results go out as plain arrays and [`SimOutput`]. The algorithms and an
//! integrator step never allocate.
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
//! - [`center_of_mass`] (needs the workspace), and the workspace-free [`kinetic_energy`],
//!   [`potential_energy`], [`momentum`] and [`base_inertia`] (the 3x3 base block of `M`);
//! - contact-point kinematics [`contact_points`] and the contact Jacobian
//!   [`contact_jacobian`] (`D(q)` is its transpose);
//! - [`rnea_and_contact_points`]: both from one pass over the links (the same bits as the two
//!   calls).
//!
//! Coordinates (the project's contract, `docs/method.md`):
//! `q = [x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]` [m, m, rad x7],
//! the base being the chain prismatic-x, prismatic-z, revolute-y at the hip point; the first
//! three generalized forces are the world-frame force along x [N], along z [N] and the moment
//! about +y at the hip point [N m] (what Pinocchio gives for the same URDF chain). Contact
//! points are `[heel_R, toe_R, heel_L, toe_L]`, contact forces world-frame `(f_x, f_z)` [N].
//! Slices of the wrong length panic (documented under `# Panics`); nothing else does.
//!
//! # Contact, integration and simulation
//!
//! [`Ground`] with its normal laws ([`SpringDamper`] eq. 6, [`Hertz`] eq. 7) and [`Friction`]
//! (eq. 8); [`Integrator`] (RK4, semi-implicit Euler, Dormand-Prince) over any [`OdeSystem`];
//! [`Simulator`] runs the motion-driven mode (joints follow a reference, base free, drive
//! torques measured) and the torque-driven mode (all coordinates free under a controller),
//! configured by [`SimParams`]; errors are [`DynamicsError`].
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
//!
//! The robot's size is in the types (`&[f64; NQ]` coordinates, `&[f64; NV]` velocities and
//! forces, `walkspec_model::{NQ, NV, NJ}`): a vector of the wrong length does not compile.
//!
//! ```compile_fail
//! # use walkspec_dynamics::{Data, Model, rnea};
//! # let model = Model::new(&walkspec_model::Biped::huang1999());
//! # let mut data = Data::new(&model);
//! let short = [0.0; 8];
//! let _ = rnea(&model, &mut data, &[0.0; 9], &short, &[0.0; 9]);
//! ```

mod algorithms;
mod contact;
mod core_tanh;
mod data;
mod error;
mod integrate;
mod model;
mod sim;
#[cfg(test)]
mod test_rng;

// Multibody core: model, workspace and the algorithms of eq. (9).
pub use algorithms::{
    aba, aba_with_contacts, base_inertia, center_of_mass, check_data, contact_jacobian,
    contact_points, crba, kinetic_energy, momentum, nonlinear_effects, potential_energy, rnea,
    rnea_and_contact_points, rnea_with_contacts,
};
pub use data::{ContactPointState, Data};
pub use model::Model;
// Ground and contact laws, eqs. (6)-(8).
pub use contact::{
    Friction, Ground, GroundTerrain, HERTZ_FACTOR, Hertz, MAX_TERRAIN_PIECES, NormalLaw,
    NormalLawConfig, PointContact, SpringDamper,
};
// Integrators.
pub use integrate::{AdaptiveControl, Integrator, IntegratorKind, IntegratorStats, OdeSystem};
// Simulation.
pub use sim::{
    Controller, JointTarget, PdFeedForward, SimOutput, SimParams, Simulator, static_base_height,
};
// Errors.
pub use error::{DynamicsError, StateSnapshot};

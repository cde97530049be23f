//! walkspec-dynamics: planar floating-base multibody dynamics of the seven-link biped, ground
//! contact laws, integrators and simulation (Huang et al. 1999, eqs. 6-9).
//!
//! (Crate documentation and example: written by the multibody-core owner.)

// ---- multibody core: Model, Data, rnea / crba / aba / nonlinear_effects, energies,
// ---- contact-point kinematics and Jacobians (owner: dyncore helper; edit only this block)
mod algorithms;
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

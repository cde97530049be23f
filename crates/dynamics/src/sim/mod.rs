//! Simulation of the biped on the ground (Huang et al. 1999, eq. 9 with eqs. 6-8):
//! motion-driven (as DADS: joints follow a pattern, the base is free, the drive torques are
//! measured) and torque-driven (all nine coordinates free under a controller's torques).
//!
//! One [`Simulator`] holds the model, its workspace and the integrators, sized once; stepping
//! never allocates, outputs are preallocated with their final capacity. One concern a file:
//!
//! - `settings`: [`SimParams`] (integrator, steps, tolerances, guards; RON);
//! - `controller`: [`JointTarget`], [`Controller`], [`PdFeedForward`];
//! - `system`: the two driving modes as ODE systems (base solve by stack Cholesky);
//! - `pressure`: contact forces of the four points, centre of pressure, normal force;
//! - `guards`: the divergence guards;
//! - `output`: [`SimOutput`] and the per-state sample;
//! - `static_height`: [`static_base_height`] (bisection);
//! - `simulator`: [`Simulator`] and the one run/step loop of both modes.

mod controller;
mod guards;
mod output;
mod pressure;
mod settings;
mod simulator;
mod static_height;
mod system;

pub use controller::{Controller, JointTarget, PdFeedForward};
pub use output::SimOutput;
pub use settings::SimParams;
pub use simulator::Simulator;
pub use static_height::static_base_height;

//! walkspec-explore: design-space exploration. Which walks can a robot and its motors do, and
//! what does each joint pay in torque, speed, power and energy as stability, speed or hip
//! height are traded?
//!
//! Owns: the space file ([`Space`]: ranges of walk parameters, objectives, constraints, the
//! seed), the two-stage search (a Latin-hypercube screening by plan + inverse-dynamics
//! estimate, then NSGA-II refinement, both on the cheap estimate; then full simulation of the
//! front), and the exploration directory (its resumable journal and its output files).
//! Not owned: planning, simulation and specs (walkspec-pipeline), motors (walkspec-actuator).

pub mod design;
pub mod front;
pub mod nsga2;
pub mod rng;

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
mod error;
mod evaluate;
pub mod front;
mod journal;
pub mod nsga2;
mod output;
pub mod rng;
mod run;
mod space;

pub use error::ExploreError;
pub use evaluate::{Fidelity, Outcome, evaluate, figures};
pub use journal::{DirJournal, Journal, NoJournal};
pub use output::{OutputFile, files, walk_path};
pub use run::{DESIGN_BATCH, Exploration, FRONT_BATCH, Options, Progress, Record, Stage, explore};
pub use space::{
    Bound, Constraints, FIGURES, FrontStage, Goal, Limits, N_FIGURES, NOT_EXPLORED, Objective,
    Screen, Space, explorable, figure_index,
};

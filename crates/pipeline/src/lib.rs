//! walkspec-pipeline: one call from (robot, ground, walk) to actuator specifications.
//!
//! Orchestration only (no physics or planning of its own, no file access):
//! 1. plan the walk (`walkspec_gait::plan`: foot and hip trajectories, the (x_sd, x_ed)
//!    search for the largest ZMP margin, joint motion);
//! 2. build the ground-compensated joint reference (`walkspec_reaction`: each contact point
//!    lowered by the penetration its planned load needs on the compliant ground) and
//!    simulate it from its static equilibrium with the six joints driven along it and the
//!    base free (`walkspec_dynamics`, eqs. 6-9);
//! 3. extract the specifications from the simulated joint torques and the prescribed joint
//!    motion, over the steady steps and the whole walk (`walkspec_actuator`).
//!
//! 4. measure whether the simulated robot walked the plan ([`Tracking`]: base deviation,
//!    contact events, centre of pressure against the planned ZMP, torques against the
//!    estimate).
//!
//! 5. the energy: [`walk_energy`] (the six joints' mechanical work per metre walked and the
//!    cost of transport) and [`fits`] (per joint kind, the catalogue's motors that fit and
//!    the electrical energy per metre they draw).
//!
//! Every intermediate is kept in [`Results`]. Beside it: the fast inverse-dynamics
//! [`estimate`] (no simulation), the torque-driven [`check_actuators`] of chosen motors and
//! gears, and parameter sweeps ([`SweepSpec`], [`expand`], [`run_sweep`]) run in parallel
//! with one [`Workspace`] per worker and results in input order.
//!
//! ```no_run
//! use walkspec_pipeline::{Inputs, run};
//! let results = run(&Inputs::huang1999())?;
//! let knee = results.specs.max_over_legs().steady[1];
//! println!("knee: {:.1} N m, {:.2} rad/s", knee.peak_torque, knee.peak_speed);
//! # Ok::<(), walkspec_pipeline::PipelineError>(())
//! ```

mod check;
mod energy;
mod error;
mod estimate;
mod run;
mod specs;
mod summary;
mod sweep;
mod tracking;
mod workspace;

pub use check::{ActuatorCheck, CheckParams, FeedForward, check_actuators, check_actuators_with};
pub use energy::{
    KindFit, MotorFit, WalkEnergy, estimated_joint_columns, fits, fits_every_joint,
    fits_of_estimate, fits_of_results, least_electrical_energy_per_m, walk_energy, walked_distance,
};
pub use error::{PipelineError, Stage};
pub use estimate::{Estimate, StateEstimate, estimate, estimate_state, estimate_window};
pub use run::{Results, run, run_pattern, run_with};
pub use specs::{
    KindPeaks, MaxOverLegs, SpecWindow, Specs, max_over_legs, simulated_joint_columns,
    specs_from_series,
};
pub use summary::{KindSummary, PeakContext, PeakSite, PointSummary};
pub use sweep::{
    FALL_PITCH, HipMode, PointOutcome, SweepPoint, SweepSeries, SweepSpec, expand, expand_for,
    run_point, run_sweep, sweep_parameters,
};
pub use tracking::{
    BaseDeviation, CONTACT_THRESHOLD, CopTracking, EventSeen, TorqueAgreement, Tracking, WALKED,
    WalkedFigure, walked_values,
};
pub use workspace::{Inputs, Workspace};

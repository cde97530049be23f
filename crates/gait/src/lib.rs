//! walkspec-gait: from walking parameters to the walking pattern of Huang et al. 1999,
//! section 2: foot trajectories (eqs. 1-3, toe and heel pivots kept on the ground), hip
//! height (eq. 4), hip x (eq. 5) chosen by a search over `(x_sd, x_ed)` for the largest ZMP
//! stability margin (Appendix B), and joint trajectories by leg inverse kinematics.
//!
//! No dynamics and no contact model: stability is judged by the ZMP alone.
//!
//! ```
//! use walkspec_gait::{WalkParams, plan};
//! use walkspec_model::Biped;
//! let robot = Biped::huang1999();
//! let pattern = plan(&robot, &WalkParams::huang1999()).unwrap();
//! assert!(pattern.search().margin.overall > 0.0);
//! let s = pattern.eval(0.5 * pattern.duration());
//! assert!(s.q[4] > 0.0); // the right knee is bent
//! ```

mod curve;
mod error;
mod evaluator;
mod feasible;
mod foot;
mod highest;
mod hip;
mod params;
mod pattern;
mod plan;
mod qp;
mod search;
mod terrain;
mod timeline;
mod transition;

pub use error::GaitError;
pub use feasible::SwingClearance;
pub use highest::{HIGHEST_HIP_MARGIN, highest_hip, highest_hip_pattern};
pub use params::{HeelToe, SearchSettings, WalkParams};
pub use pattern::{
    BodyMotion, Pattern, PatternState, Trajectory, TrajectorySample, plan, plan_for_screening,
    plan_with, steady_margin,
};
pub use plan::{HipParams, TRANSITION_KNOTS, Transition};
pub use search::SearchReport;
pub use timeline::{ContactEvent, EventKind, Phase};
pub use walkspec_zmp::{FootContact, MarginReport, SupportRule};

#[cfg(test)]
mod tests;

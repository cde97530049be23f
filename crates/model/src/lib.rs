//! walkspec-model: the planar seven-link biped of Huang et al. 1999 and its kinematics.
//!
//! Owns the robot description ([`Biped`], SI units, RON via serde), the generalized
//! coordinates' order and signs, planar forward kinematics (link poses, centres of mass,
//! heel and toe points, with velocities and accelerations) and leg inverse kinematics.
//! It knows nothing about dynamics, contact, gaits or files beyond parsing a RON string.
//!
//! Conventions (the project's contract, `docs/method.md`): world x forward, z up; angles
//! are rotations about +y, positive turning +z toward +x (trunk pitched forward, foot
//! toe-down, leg swung backward, knee flexed).
//!
//! ```
//! use walkspec_model::Biped;
//! let robot = Biped::huang1999();
//! assert_eq!(robot.total_mass(), 60.0);
//! assert!((robot.standing_hip_height() - 0.90).abs() < 1e-12);
//! ```

mod biped;
mod error;
mod ik;
mod kinematics;

pub use biped::{Biped, Foot, Link};
pub use error::ModelError;
pub use ik::{LegJoints, Motion2, Pose2, leg_ik, whole_body_ik};
pub use kinematics::{
    FootPoint, LinkState, NLINKS, PointState, Side, ankle_motion, center_of_mass,
    center_of_mass_state, foot_point, hip_motion, link_poses, link_states,
};

/// Number of generalized coordinates (and velocities):
/// `[x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
pub const NQ: usize = 9;

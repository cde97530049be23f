//! walkspec-model: the planar seven-link biped of Huang et al. 1999 and its kinematics.
//!
//! Owns the robot description ([`Biped`], SI units, RON via serde), the generalized
//! coordinates' order and signs, planar forward kinematics (link poses, centres of mass,
//! heel and toe points, with velocities and accelerations) and leg inverse kinematics.
//! It knows nothing about dynamics, contact, gaits or files beyond parsing a RON or URDF
//! string (`biped_from_urdf_str`: the planar biped in a URDF tree, its joint limits beside it).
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
//!
//! Leg inverse kinematics and its forward check (knees must stay bent: a stretched leg is
//! [`ModelError::Singular`], its joint speeds being undefined):
//!
//! ```
//! use walkspec_model::{Biped, Motion2, Pose2, Side, ankle_motion, whole_body_ik};
//! let robot = Biped::huang1999();
//! let at = |x, z, pitch| Motion2 { pos: Pose2 { x, z, pitch }, ..Motion2::default() };
//! let hip = at(0.0, 0.85, 0.0);
//! let (right, left) = (at(0.1, 0.1, 0.0), at(-0.1, 0.1, 0.0));
//! let (q, v, a) = whole_body_ik(&robot, &hip, &right, &left)?;
//! assert!(q[4] > 0.0 && q[7] > 0.0); // knees flexed forward
//! let ankle = ankle_motion(&robot, &q, &v, &a, Side::Right);
//! assert!((ankle.pos.x - 0.1).abs() < 1e-12 && (ankle.pos.z - 0.1).abs() < 1e-12);
//! # Ok::<(), walkspec_model::ModelError>(())
//! ```

mod biped;
pub mod core_atan2;
pub mod core_trig;
mod error;
mod ik;
mod joints;
mod kinematics;
mod terrain;
mod urdf;
mod urdf_xml;

pub use biped::{Biped, Foot, Link};
pub use error::ModelError;
pub use ik::{
    LegChain, LegJoints, Motion2, Pose2, leg_chain, leg_ik, whole_body_ik, whole_body_state,
    within_reach,
};
pub use joints::{JointKind, JointName};
pub use kinematics::{
    FootPoint, LinkState, NLINKS, PointState, Side, ankle_motion, center_of_mass,
    center_of_mass_state, foot_point, hip_motion, link_poses, link_states,
};
pub use terrain::{GroundPiece, GroundPlane, Terrain};
pub use urdf::{JointLimit, PLANAR_TOLERANCE, URDF_GRAVITY, UrdfRobot, biped_from_urdf_str};

/// Number of generalized coordinates (and velocities):
/// `[x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
pub const NQ: usize = 9;

/// Number of generalized velocities (the same order as the coordinates).
pub const NV: usize = 9;

/// Number of actuated joints, `q[3..9]` in [`JointName::ALL`] order.
pub const NJ: usize = 6;

/// The joint entries `x[3..9]` of a generalized vector (coordinates [rad], velocities
/// [rad/s], accelerations [rad/s^2] or forces [N m]), in [`JointName::ALL`] order.
#[inline]
pub fn joint_part(x: &[f64; NQ]) -> [f64; NJ] {
    std::array::from_fn(|j| x[3 + j])
}

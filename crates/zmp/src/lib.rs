//! walkspec-zmp: the multi-body zero-moment point of a planar motion, the support interval
//! and the signed stability margin (Huang et al. 1999, Appendix B).
//!
//! The ZMP is the point on the ground about which the moments of gravity and of the inertia
//! forces of all seven links sum to zero ([`zmp_x`]). The stable region in the sagittal plane
//! is an interval of the ground ([`support_interval`]) under one of two rules
//! ([`SupportRule`]); the stability margin is the signed distance from the ZMP to the nearer
//! end of that interval ([`signed_margin`]), negative outside, and its minimum over a motion,
//! overall and per phase, is a [`MarginReport`].
//!
//! Knows nothing about how a motion was planned: it takes `(q, v, a)` and foot contacts.
//!
//! ```
//! use walkspec_model::{Biped, NQ};
//! use walkspec_zmp::{zmp_x, support_interval, signed_margin, FootContact, SupportRule};
//! let robot = Biped::huang1999();
//! let mut q = [0.0; NQ];
//! q[1] = robot.standing_hip_height();
//! let zero = [0.0; NQ];
//! // Standing still: the ZMP is under the centre of mass.
//! let x = zmp_x(&robot, &q, &zero, &zero, 0.0).unwrap();
//! let region = support_interval(&robot, &q, [FootContact::Flat; 2], SupportRule::SoleHull).unwrap();
//! assert!(signed_margin(x, region) > 0.09);
//! ```

mod error;
mod margin;
mod support;
mod zmp;

pub use error::ZmpError;
pub use margin::{MarginReport, signed_margin};
pub use support::{FootContact, SupportRule, support_interval, support_interval_from_points};
pub use zmp::{link_masses, zmp_from_sums, zmp_on_line_from_states, zmp_x, zmp_x_from_states};

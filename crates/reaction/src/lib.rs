//! walkspec-reaction: the ground reaction a planned walk needs, shared over the contact
//! points, and the joint reference that produces it on a compliant ground.
//!
//! - [`ContactSchedule`]: when each of the four contact points (`[heel_R, toe_R, heel_L,
//!   toe_L]`) carries load, from the pattern's contact events, with smooth load ramps.
//! - [`distribute`]: the wrench a planned motion needs (inverse dynamics of its base rows)
//!   shared over the weighted points with the centre of pressure on the ZMP.
//! - [`GroundReference`]: the joint motion that lowers each contact point by the
//!   penetration the ground's normal law needs for its planned load, so that the simulated
//!   robot stands, rolls and lifts its feet as planned.
//!
//! Knows the robot, the pattern and the ground law; runs no simulation.
//!
//! ```
//! use walkspec_dynamics::{Data, Ground, Model};
//! use walkspec_gait::{WalkParams, plan};
//! use walkspec_model::Biped;
//! use walkspec_reaction::{GroundReference, ReferenceSettings};
//! let robot = Biped::huang1999();
//! let pattern = plan(&robot, &WalkParams::huang1999()).unwrap();
//! let model = Model::new(&robot);
//! let mut data = Data::new(&model);
//! let r = GroundReference::new(&model, &mut data, &Ground::huang1999(), &pattern,
//!     &ReferenceSettings::default()).unwrap();
//! // Standing at t = 0: the planned reaction carries the weight.
//! let fz: f64 = r.reaction(&model, &mut data, 0.0).forces.iter().map(|f| f[1]).sum();
//! assert!((fz - robot.total_mass() * robot.gravity).abs() < 1e-9 * fz);
//! // The feet sink about a millimetre.
//! assert!(r.deepest_penetration() > 5e-4 && r.deepest_penetration() < 5e-3);
//! ```

mod distribute;
mod error;
mod reference;
mod schedule;
mod table;

pub use distribute::{Reaction, distribute};
pub use error::ReactionError;
pub use reference::{
    GroundReference, ReferenceSettings, ReferenceState, planned_schedule, touching,
};
pub use schedule::{ContactSchedule, POINTS};
pub use table::{KnotGrid, MAX_NODES, ReferenceTable};

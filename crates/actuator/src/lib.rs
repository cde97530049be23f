//! walkspec-actuator: what each joint's actuator must deliver for a walking pattern, and
//! which motor and reduction ratio fit (Huang, Kajita et al. 1999, section 4 and conclusion).
//!
//! Pure arithmetic on time series: it depends on none of the other walkspec crates and knows
//! nothing about robots, gaits or simulation. Inputs are validated views of sampled joint
//! angle [rad], speed [rad/s], acceleration [rad/s^2] and torque [N m] against time [s]
//! ([`JointSeries`], or rows of several joints via [`JointColumns`]).
//!
//! - [`joint_spec`]: peak torque, speed and power, RMS torque, positive and negative work,
//!   energy per step, operating points over a time window.
//! - [`Motor`] (RON, [`load_motors_ron`]) and [`gear_range`]: the reduction ratios for
//!   which a motor meets the torque-speed envelope, the thermal (RMS) limit and the
//!   available gearboxes, with reflected rotor inertia and gear efficiency.
//! - [`Drive`]: a motor behind one ratio seen from the joint, the same model the other way
//!   round: the joint torques it can give at a speed and acceleration (for torque-limited
//!   simulations).
//! - [`electrical_energy`]: the energy a motor behind a ratio draws from its supply (copper
//!   loss from the torque constant and winding resistance, plus mechanical power, with or
//!   without [`Regeneration`]); [`fit_motor`]: whether one motor at one ratio fits a group of
//!   joints (a robot's two knees), the ratio range and the energy at the coolest ratio.
//!
//! ```
//! use walkspec_actuator::{GearRange, JointSeries, Motor, RatioLimits, gear_range, joint_spec};
//! // A joint holding 20 N m still for one second.
//! let t = [0.0, 0.5, 1.0];
//! let zero = [0.0; 3];
//! let torque = [20.0; 3];
//! let s = JointSeries::new(&t, &zero, &zero, &zero, &torque)?;
//! let spec = joint_spec(&s, (0.0, 1.0), 0.5)?;
//! assert_eq!(spec.rms_torque, 20.0);
//! let motor = Motor {
//!     name: "m".into(),
//!     rated_torque: 0.2,
//!     peak_torque: 2.0,
//!     no_load_speed: 800.0,
//!     rated_speed: 700.0,
//!     rotor_inertia: 1e-5,
//!     gear_efficiency: 0.8,
//!     gear_ratios: Some(RatioLimits { min: 50.0, max: 160.0 }),
//!     gear_peak_torque: None,
//!     torque_constant: None,
//!     winding_resistance: None,
//!     mass: None,
//! };
//! // Thermal: 20 / (0.8 n) <= 0.2 needs n >= 125; the gearboxes stop at 160.
//! let range = gear_range(&motor, &s, (0.0, 1.0))?.range().unwrap();
//! assert!((range.0 - 125.0).abs() < 1e-9 && range.1 == 160.0);
//! # Ok::<(), walkspec_actuator::ActuatorError>(())
//! ```

mod drive;
mod energy;
mod error;
mod format;
mod gear;
mod motor;
mod series;
mod spec;

pub use drive::Drive;
pub use energy::{
    ElectricalEnergy, Fit, NoFit, Regeneration, electrical_constants, electrical_energy, fit_motor,
};
pub use error::ActuatorError;
pub use format::sig;
pub use gear::{Bound, GearRange, Limit, RatioCheck, check_ratio, gear_range};
pub use motor::{Motor, RatioLimits, load_motors_ron};
pub use series::{JointColumns, JointSeries};
pub use spec::{JointSpec, Peak, joint_spec};

//! Electrical energy of a joint's drive from the motor model, and which motors fit a joint
//! (all of several series, e.g. a robot's right and left knee) with the energy they draw.
//!
//! Per operating point, with the motor torque `tau_m` of [`Drive::motor_torque`] (gear
//! losses and rotor inertia included) and the motor speed `omega_m = n w`: winding current
//! `i = tau_m / k_t`, copper loss `i^2 R`, electrical power `P_e = tau_m omega_m + i^2 R`.
//! Friction inside the motor, iron losses and the drive electronics' losses are neglected.
//! Power the load returns (`P_e < 0`) is booked by [`Regeneration`]. Integrals are
//! trapezoidal over the window's samples, as in [`crate::joint_spec`].

use serde::{Deserialize, Serialize};

use crate::ActuatorError;
use crate::drive::{Drive, gear_load};
use crate::format::sig;
use crate::gear::{GearRange, gear_range};
use crate::motor::Motor;
use crate::series::{JointSeries, trapezoid_weight, window_indices};

/// How the energy books electrical power the motor returns (`P_e < 0`: the load
/// back-drives it faster than the copper loss burns the power).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Regeneration {
    /// Not recovered: negative electrical power counts as zero (the drive burns it in a
    /// brake resistor).
    Off,
    /// Recovered into the supply: negative electrical power counts as `efficiency` [-] times
    /// itself, `efficiency` in [0, 1] (1: all of it; 0: the same as `Off`).
    On {
        /// [-] Fraction of the returned power the supply gets back, in [0, 1].
        efficiency: f64,
    },
}

impl Regeneration {
    /// [-] The fraction of negative power booked: 0 for `Off`, the efficiency for `On`.
    /// Errors: an efficiency outside [0, 1].
    pub fn recovered_fraction(self) -> Result<f64, ActuatorError> {
        match self {
            Regeneration::Off => Ok(0.0),
            Regeneration::On { efficiency } if (0.0..=1.0).contains(&efficiency) => Ok(efficiency),
            Regeneration::On { efficiency } => Err(ActuatorError::InvalidArgument {
                field: "regeneration.efficiency",
                value: efficiency,
                allowed: "in [0, 1]",
            }),
        }
    }
}

/// One drive's electrical energy over a window (see the module docs for the model).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElectricalEnergy {
    /// [-] The reduction ratio used.
    pub ratio: f64,
    /// [s] Duration of the window's samples (last minus first time inside it).
    pub duration: f64,
    /// [J] The energy the supply gives: `drawn + f returned`, `f` the recovered fraction of
    /// [`Regeneration`] (0 without regeneration).
    pub energy: f64,
    /// [J] `trapz(max(P_e, 0))`: what the motor draws (>= 0).
    pub drawn: f64,
    /// [J] `trapz(min(P_e, 0))`: what it returns, as a number <= 0.
    pub returned: f64,
    /// [J] `trapz(tau_m omega_m)`: the net mechanical work on the motor shaft.
    pub mechanical: f64,
    /// [J] `trapz(i^2 R)`: the copper loss (>= 0).
    pub copper: f64,
    /// [A] RMS winding current over the window.
    pub rms_current: f64,
}

/// The motor's torque constant [N m/A] and winding resistance [ohm], or an error naming the
/// first of them the catalogue entry lacks.
pub fn electrical_constants(motor: &Motor) -> Result<(f64, f64), ActuatorError> {
    let missing = |field: &'static str| ActuatorError::MissingMotorField {
        motor: motor.name.clone(),
        field,
        needed_for: "the electrical energy",
    };
    let k_t = motor
        .torque_constant
        .ok_or_else(|| missing("torque_constant"))?;
    let r = motor
        .winding_resistance
        .ok_or_else(|| missing("winding_resistance"))?;
    Ok((k_t, r))
}

/// The electrical energy [J] `motor` behind reduction `ratio` [-] (finite, > 0) draws to
/// give the joint `series` over the samples of `window` [s], with `regeneration` booking the
/// power it returns.
///
/// Errors: an invalid motor, ratio, window or regeneration efficiency; a motor without
/// `torque_constant` or `winding_resistance` ([`ActuatorError::MissingMotorField`]).
///
/// ```
/// use walkspec_actuator::{JointSeries, Motor, Regeneration, electrical_energy};
/// // 10 N m at 2 rad/s for 1 s through a lossless 100:1 gear: 0.1 N m at 200 rad/s on the
/// // motor, 20 W mechanical; i = 0.1 / 0.05 = 2 A, copper 2^2 * 0.5 = 2 W.
/// let t = [0.0, 0.5, 1.0];
/// let (speed, torque, zero) = ([2.0; 3], [10.0; 3], [0.0; 3]);
/// let s = JointSeries::new(&t, &zero, &speed, &zero, &torque)?;
/// let motor = Motor {
///     name: "m".into(),
///     rated_torque: 0.2,
///     peak_torque: 2.0,
///     no_load_speed: 800.0,
///     rated_speed: 700.0,
///     rotor_inertia: 1e-5,
///     gear_efficiency: 1.0,
///     gear_ratios: None,
///     gear_peak_torque: None,
///     torque_constant: Some(0.05),
///     winding_resistance: Some(0.5),
///     mass: None,
/// };
/// let e = electrical_energy(&motor, 100.0, &s, (0.0, 1.0), Regeneration::Off)?;
/// assert!((e.energy - 22.0).abs() < 1e-12 && (e.copper - 2.0).abs() < 1e-12);
/// # Ok::<(), walkspec_actuator::ActuatorError>(())
/// ```
pub fn electrical_energy(
    motor: &Motor,
    ratio: f64,
    series: &JointSeries<'_>,
    window: (f64, f64),
    regeneration: Regeneration,
) -> Result<ElectricalEnergy, ActuatorError> {
    let drive = Drive::new(motor, ratio)?;
    let (k_t, r) = electrical_constants(motor)?;
    let recovered = regeneration.recovered_fraction()?;
    let t = series.t();
    let (first, last) = window_indices(t, window)?;
    let (speed, accel, torque) = (series.speed(), series.accel(), series.torque());
    let (mut drawn, mut returned, mut mechanical, mut copper, mut current_sq) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in first..=last {
        let w = trapezoid_weight(t, first, last, i);
        let tau_m = drive.motor_torque(torque[i], speed[i], accel[i]);
        let p_mech = tau_m * ratio * speed[i];
        let current = tau_m / k_t;
        let p_copper = current * current * r;
        let p = p_mech + p_copper;
        drawn += w * p.max(0.0);
        returned += w * p.min(0.0);
        mechanical += w * p_mech;
        copper += w * p_copper;
        current_sq += w * current * current;
    }
    let duration = t[last] - t[first];
    Ok(ElectricalEnergy {
        ratio,
        duration,
        energy: drawn + recovered * returned,
        drawn,
        returned,
        mechanical,
        copper,
        rms_current: (current_sq / duration).sqrt(),
    })
}

/// Why a motor does not fit a group of joints ([`fit_motor`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum NoFit {
    /// One joint's range is empty: its index in the group and the range (with the binding
    /// limit, [`GearRange::Empty`]).
    Empty {
        /// Index of the joint in the group (e.g. 0 right, 1 left).
        joint: usize,
        /// The empty range.
        range: GearRange,
    },
    /// Every joint has a range but they do not overlap: no single ratio serves them all.
    Disjoint {
        /// [-] Each joint's `(min, max)` ratio, in group order.
        ranges: Vec<(f64, f64)>,
    },
}

impl NoFit {
    /// In words: which limit fails, where and by how much (`labels` names the group's
    /// joints, e.g. `["knee_r", "knee_l"]`; a missing label prints the index).
    pub fn describe(&self, labels: &[&str]) -> String {
        let label = |j: usize| {
            labels
                .get(j)
                .map_or_else(|| format!("#{j}"), |s| s.to_string())
        };
        match self {
            NoFit::Empty { joint, range } => format!(
                "{}: {}",
                label(*joint),
                range.empty_reason().unwrap_or_default()
            ),
            NoFit::Disjoint { ranges } => {
                let each: Vec<String> = ranges
                    .iter()
                    .enumerate()
                    .map(|(j, (lo, hi))| format!("{} {} .. {}", label(j), sig(*lo), sig(*hi)))
                    .collect();
                format!(
                    "no one ratio fits all: the joints' ranges do not overlap ({})",
                    each.join(", ")
                )
            }
        }
    }
}

/// A motor that fits every joint of a group with one ratio ([`fit_motor`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// [-] Smallest ratio that fits every joint of the group.
    pub min: f64,
    /// [-] Largest ratio that fits every joint of the group (infinite only without any speed,
    /// acceleration or gearbox limit).
    pub max: f64,
    /// [-] The ratio in `[min, max]` of least copper loss summed over the group (the coolest
    /// running, as [`GearRange::Feasible`]'s `best` for one joint):
    /// `(sum C2 / (J_m^2 sum A2))^(1/4)` clamped into the range (`min`, or `max` if `min` is
    /// 0, when there is no inertial term).
    pub ratio: f64,
    /// [J] Electrical energy at `ratio` summed over the group's drives (one motor per joint),
    /// or why it cannot be computed (the motor lacks `torque_constant` or
    /// `winding_resistance`).
    pub energy: Result<f64, ActuatorError>,
    /// [J] Each joint's electrical energy at `ratio`, in group order (empty when `energy` is
    /// an error).
    pub per_joint: Vec<ElectricalEnergy>,
}

/// Whether `motor` fits every series of `group` (one drive of this motor per joint, all at
/// the same ratio) over `window` [s], with the ratio range, and the electrical energy at the
/// ratio of least copper loss in it (`regeneration` books the returned power).
///
/// `Ok(Ok(fit))` when it fits, `Ok(Err(why))` when it does not; `Err` for an invalid motor
/// or window. `group` must not be empty.
pub fn fit_motor(
    motor: &Motor,
    group: &[JointSeries<'_>],
    window: (f64, f64),
    regeneration: Regeneration,
) -> Result<Result<Fit, NoFit>, ActuatorError> {
    if group.is_empty() {
        return Err(ActuatorError::InvalidArgument {
            field: "group",
            value: 0.0,
            allowed: "at least one joint series",
        });
    }
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    let mut ranges = Vec::with_capacity(group.len());
    for (joint, series) in group.iter().enumerate() {
        let range = gear_range(motor, series, window)?;
        match range.range() {
            Some(r) => {
                lo = lo.max(r.0);
                hi = hi.min(r.1);
                ranges.push(r);
            }
            None => return Ok(Err(NoFit::Empty { joint, range })),
        }
    }
    if lo > hi {
        return Ok(Err(NoFit::Disjoint { ranges }));
    }
    // Least copper loss: sum over the group of trapz((c / n + J a n)^2), c the gear load.
    let (mut c2, mut a2) = (0.0, 0.0);
    for series in group {
        let t = series.t();
        let (first, last) = window_indices(t, window)?;
        for i in first..=last {
            let w = trapezoid_weight(t, first, last, i);
            let c = gear_load(series.torque()[i], series.speed()[i], motor.gear_efficiency);
            let a = motor.rotor_inertia * series.accel()[i];
            c2 += w * c * c;
            a2 += w * a * a;
        }
    }
    let optimum = if a2 > 0.0 {
        (c2 / a2).sqrt().sqrt()
    } else {
        f64::INFINITY
    };
    let mut ratio = optimum.clamp(lo, hi);
    if !(ratio.is_finite() && ratio > 0.0) {
        // No inertial term and an unbounded range, or a joint needing no torque.
        ratio = if lo > 0.0 {
            lo
        } else {
            hi.clamp(f64::MIN_POSITIVE, 1.0)
        };
    }
    let mut per_joint = Vec::with_capacity(group.len());
    let mut energy = Ok(0.0);
    for series in group {
        match electrical_energy(motor, ratio, series, window, regeneration) {
            Ok(e) => {
                if let Ok(total) = &mut energy {
                    *total += e.energy;
                }
                per_joint.push(e);
            }
            Err(e) => {
                energy = Err(e);
                per_joint.clear();
                break;
            }
        }
    }
    Ok(Ok(Fit {
        min: lo,
        max: hi,
        ratio,
        energy,
        per_joint,
    }))
}

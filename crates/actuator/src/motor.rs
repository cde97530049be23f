//! DC motor and gearbox data (RON), validated.

use serde::{Deserialize, Serialize};

use crate::ActuatorError;

/// The range of reduction ratios the available gearboxes offer (continuous, inclusive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioLimits {
    /// [-] Smallest available ratio (joint turns once per `min` motor turns), > 0.
    pub min: f64,
    /// [-] Largest available ratio, >= `min`.
    pub max: f64,
}

/// A DC motor (brushed or brushless) with its gearbox: the data that decide which
/// reduction ratios suit a joint ([`crate::gear_range`]).
///
/// Torques and speeds are on the motor shaft. The torque-speed envelope is the straight
/// line from `peak_torque` at standstill to zero torque at `no_load_speed`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// Label, unique within a catalogue, non-empty.
    pub name: String,
    /// [N m] Rated (continuous, thermal) torque on the motor shaft, > 0.
    pub rated_torque: f64,
    /// [N m] Peak torque at standstill (stall or intermittent limit), >= `rated_torque`.
    pub peak_torque: f64,
    /// [rad/s] No-load speed at the supply voltage, > 0.
    pub no_load_speed: f64,
    /// [rad/s] Rated speed, in (0, `no_load_speed`]; data only (not a constraint of the
    /// gear range: the envelope already bounds the speed).
    pub rated_speed: f64,
    /// [kg m^2] Rotor inertia (add the gearbox input inertia here if known), >= 0.
    pub rotor_inertia: f64,
    /// [-] Gear efficiency, in (0, 1]; applied as described in [`crate::gear_range`].
    pub gear_efficiency: f64,
    /// Available gearbox ratios, if restricted (`None`: any ratio > 0).
    #[serde(default)]
    pub gear_ratios: Option<RatioLimits>,
    /// [N m] The gearbox's torque limit at its output (the joint) for the peak of every
    /// cycle (a harmonic drive's "repeated peak torque", not its momentary shock limit), if
    /// the catalogue gives one (`None`: not checked): no joint torque in the window may
    /// exceed it, whatever the ratio. > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear_peak_torque: Option<f64>,
    /// [N m/A] Torque constant k_t: motor torque per ampere of winding current (in SI units
    /// also the back-EMF constant in V s/rad), > 0, if known. Needed for the electrical
    /// energy ([`crate::electrical_energy`]), not for the gear range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_constant: Option<f64>,
    /// [ohm] Terminal (winding) resistance R, phase to phase, > 0, if known: the copper loss
    /// is `i^2 R` with `i = tau_m / k_t`. Needed for the electrical energy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub winding_resistance: Option<f64>,
    /// [kg] Mass of the motor (the gearbox's only where the catalogue entry says so), > 0, if
    /// known: `walkspec fit` lists the lightest fitting motors first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
}

impl Motor {
    /// Parses one motor from RON and validates it.
    pub fn from_ron_str(text: &str) -> Result<Motor, ActuatorError> {
        let motor: Motor = ron::from_str(text).map_err(|e| ActuatorError::from_ron(&e))?;
        motor.validate()?;
        Ok(motor)
    }

    /// Serializes to pretty RON (the inverse of [`Motor::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a Motor of a string and numbers always serializes")
    }

    /// [N m / (rad/s)] Slope of the envelope: `peak_torque / no_load_speed`.
    pub fn envelope_slope(&self) -> f64 {
        self.peak_torque / self.no_load_speed
    }

    /// Checks every field against its range (see the field docs); the error names the
    /// motor, the first bad field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), ActuatorError> {
        let bad = |field: &'static str, value: f64, allowed: String| {
            Err(ActuatorError::InvalidMotor {
                motor: self.name.clone(),
                field,
                value,
                allowed,
            })
        };
        if self.name.trim().is_empty() {
            return bad("name", f64::NAN, "a non-empty string".to_string());
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.rated_torque) {
            return bad(
                "rated_torque",
                self.rated_torque,
                "finite and > 0 N m".into(),
            );
        }
        if !(self.peak_torque.is_finite() && self.peak_torque >= self.rated_torque) {
            return bad(
                "peak_torque",
                self.peak_torque,
                format!("finite and >= rated_torque = {} N m", self.rated_torque),
            );
        }
        if !positive(self.no_load_speed) {
            return bad(
                "no_load_speed",
                self.no_load_speed,
                "finite and > 0 rad/s".into(),
            );
        }
        if !(positive(self.rated_speed) && self.rated_speed <= self.no_load_speed) {
            return bad(
                "rated_speed",
                self.rated_speed,
                format!("in (0, no_load_speed = {}] rad/s", self.no_load_speed),
            );
        }
        if !(self.rotor_inertia.is_finite() && self.rotor_inertia >= 0.0) {
            return bad(
                "rotor_inertia",
                self.rotor_inertia,
                "finite and >= 0 kg m^2".into(),
            );
        }
        if !(self.gear_efficiency > 0.0 && self.gear_efficiency <= 1.0) {
            return bad("gear_efficiency", self.gear_efficiency, "in (0, 1]".into());
        }
        if let Some(t) = self.gear_peak_torque
            && !positive(t)
        {
            return bad("gear_peak_torque", t, "finite and > 0 N m".into());
        }
        for (field, value, allowed) in [
            (
                "torque_constant",
                self.torque_constant,
                "finite and > 0 N m/A",
            ),
            (
                "winding_resistance",
                self.winding_resistance,
                "finite and > 0 ohm",
            ),
            ("mass", self.mass, "finite and > 0 kg"),
        ] {
            if let Some(x) = value
                && !positive(x)
            {
                return bad(field, x, allowed.into());
            }
        }
        if let Some(limits) = self.gear_ratios {
            if !positive(limits.min) {
                return bad("gear_ratios.min", limits.min, "finite and > 0".into());
            }
            if !(limits.max.is_finite() && limits.max >= limits.min) {
                return bad(
                    "gear_ratios.max",
                    limits.max,
                    format!("finite and >= gear_ratios.min = {}", limits.min),
                );
            }
        }
        Ok(())
    }
}

/// Parses a catalogue: a RON list of motors `[ (name: "...", ...), ... ]`, validates each
/// and checks that names are unique. Takes the text, not a path (no file access here).
pub fn load_motors_ron(text: &str) -> Result<Vec<Motor>, ActuatorError> {
    let motors: Vec<Motor> = ron::from_str(text).map_err(|e| ActuatorError::from_ron(&e))?;
    for (i, motor) in motors.iter().enumerate() {
        motor.validate().map_err(|e| match e {
            ActuatorError::InvalidMotor {
                motor,
                field,
                value,
                allowed,
            } if field == "name" => ActuatorError::InvalidMotor {
                motor: format!("motors[{i}] {motor:?}"),
                field,
                value,
                allowed,
            },
            other => other,
        })?;
        if let Some(first) = motors[..i].iter().position(|m| m.name == motor.name) {
            return Err(ActuatorError::DuplicateMotor {
                name: motor.name.clone(),
                first,
                second: i,
            });
        }
    }
    Ok(motors)
}

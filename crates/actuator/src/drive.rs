//! The motor-through-gear model, in one place: what the motor must give for a joint torque
//! (demand, used by [`crate::gear_range`]) and what joint torques a motor behind a given
//! ratio can give (supply, [`Drive::joint_torque_range`], used by torque-limited
//! simulations).
//!
//! With reduction ratio `n`, gear efficiency `eta` and rotor inertia `J_m`, a joint torque
//! `tau` [N m] at joint speed `w` [rad/s] and acceleration `a` [rad/s^2] needs the motor
//! torque `tau_m = L(tau, w) / n + J_m n a`, where the load `L = tau / eta` when the motor
//! drives (`tau w >= 0`) and `L = tau eta` when the load back-drives it (`tau w < 0`); the
//! motor turns at `n w`. It can give `|tau_m| <= tau_peak (1 - n |w| / w_0)` (never below 0).

use crate::{ActuatorError, Motor};

/// [N m] `n` times the motor torque that carries the joint torque `tau` [N m] at joint speed
/// `speed` [rad/s] through a gear of efficiency `eta` [-]: `tau / eta` when the motor drives
/// (`tau speed >= 0`), `tau eta` when the load back-drives it.
#[inline]
pub(crate) fn gear_load(tau: f64, speed: f64, eta: f64) -> f64 {
    if tau * speed >= 0.0 {
        tau / eta
    } else {
        tau * eta
    }
}

/// The inverse of [`gear_load`] in `tau` for a fixed speed (the load is increasing in `tau`).
#[inline]
fn joint_torque_of_load(load: f64, speed: f64, eta: f64) -> f64 {
    // Driving when the joint torque has the sign of the speed (or the speed is 0); the
    // load has the sign of the torque.
    if load * speed >= 0.0 {
        load * eta
    } else {
        load / eta
    }
}

/// A motor behind a gear of one reduction ratio, seen from the joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// [N m] Motor peak torque at standstill (on the motor shaft).
    pub peak_torque: f64,
    /// [rad/s] Motor no-load speed (`f64::INFINITY`: no speed limit).
    pub no_load_speed: f64,
    /// [kg m^2] Rotor inertia (on the motor shaft).
    pub rotor_inertia: f64,
    /// [-] Gear efficiency, in (0, 1].
    pub gear_efficiency: f64,
    /// [-] Reduction ratio (motor turns per joint turn), > 0.
    pub ratio: f64,
}

impl Drive {
    /// `motor` behind a gear of reduction `ratio` [-] (finite, > 0; not checked against the
    /// motor's available gearboxes).
    pub fn new(motor: &Motor, ratio: f64) -> Result<Drive, ActuatorError> {
        motor.validate()?;
        let drive = Drive {
            peak_torque: motor.peak_torque,
            no_load_speed: motor.no_load_speed,
            rotor_inertia: motor.rotor_inertia,
            gear_efficiency: motor.gear_efficiency,
            ratio,
        };
        drive.validate()?;
        Ok(drive)
    }

    /// An ideal drive: `peak_torque` [N m] at the joint at any speed and acceleration (ratio
    /// 1, lossless, no rotor inertia, no speed limit).
    pub fn ideal(peak_torque: f64) -> Drive {
        Drive {
            peak_torque,
            no_load_speed: f64::INFINITY,
            rotor_inertia: 0.0,
            gear_efficiency: 1.0,
            ratio: 1.0,
        }
    }

    /// Checks every field against its range (see the field docs); the error names the field.
    pub fn validate(&self) -> Result<(), ActuatorError> {
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "peak_torque",
                self.peak_torque,
                self.peak_torque.is_finite() && self.peak_torque >= 0.0,
                "finite and >= 0 N m",
            ),
            (
                "no_load_speed",
                self.no_load_speed,
                self.no_load_speed > 0.0,
                "> 0 rad/s (infinity allowed)",
            ),
            (
                "rotor_inertia",
                self.rotor_inertia,
                self.rotor_inertia.is_finite() && self.rotor_inertia >= 0.0,
                "finite and >= 0 kg m^2",
            ),
            (
                "gear_efficiency",
                self.gear_efficiency,
                self.gear_efficiency > 0.0 && self.gear_efficiency <= 1.0,
                "in (0, 1]",
            ),
            (
                "ratio",
                self.ratio,
                self.ratio.is_finite() && self.ratio > 0.0,
                "finite and > 0",
            ),
        ];
        match checks.into_iter().find(|c| !c.2) {
            Some((field, value, _, allowed)) => Err(ActuatorError::InvalidArgument {
                field,
                value,
                allowed,
            }),
            None => Ok(()),
        }
    }

    /// [N m] The motor torque that gives joint torque `tau` [N m] at joint speed `speed`
    /// [rad/s] and acceleration `accel` [rad/s^2]: `L(tau, speed) / n + J_m n accel`.
    #[inline]
    pub fn motor_torque(&self, tau: f64, speed: f64, accel: f64) -> f64 {
        gear_load(tau, speed, self.gear_efficiency) / self.ratio
            + self.rotor_inertia * self.ratio * accel
    }

    /// [N m] The motor torque magnitude available at joint speed `speed` [rad/s]:
    /// `tau_peak (1 - n |speed| / w_0)`, never below 0.
    #[inline]
    pub fn available_motor_torque(&self, speed: f64) -> f64 {
        (self.peak_torque * (1.0 - self.ratio * speed.abs() / self.no_load_speed)).max(0.0)
    }

    /// [N m] The joint torques `(lowest, highest)` the drive can give at joint speed `speed`
    /// [rad/s] while the joint accelerates at `accel` [rad/s^2]: every `tau` in the range has
    /// `|motor_torque(tau, speed, accel)| <= available_motor_torque(speed)`. Part of the
    /// motor's torque accelerates its own rotor (`J_m n accel`), so the range is not
    /// symmetric when `accel != 0`.
    #[inline]
    pub fn joint_torque_range(&self, speed: f64, accel: f64) -> (f64, f64) {
        let n = self.ratio;
        let available = self.available_motor_torque(speed);
        let rotor = self.rotor_inertia * n * accel;
        let eta = self.gear_efficiency;
        (
            joint_torque_of_load(n * (-available - rotor), speed, eta),
            joint_torque_of_load(n * (available - rotor), speed, eta),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive() -> Drive {
        Drive {
            peak_torque: 2.0,
            no_load_speed: 800.0,
            rotor_inertia: 1e-5,
            gear_efficiency: 0.8,
            ratio: 100.0,
        }
    }

    /// The ends of the range need exactly the available motor torque, and the range is the
    /// envelope seen through the gear.
    #[test]
    fn range_ends_use_the_whole_envelope() {
        let d = drive();
        for &speed in &[-5.0, -1.0, 0.0, 0.5, 3.0] {
            for &accel in &[-200.0, 0.0, 150.0] {
                let (lo, hi) = d.joint_torque_range(speed, accel);
                let avail = d.available_motor_torque(speed);
                assert!(lo <= hi, "{speed} {accel}");
                let tol = 1e-12 * d.peak_torque;
                assert!((d.motor_torque(hi, speed, accel) - avail).abs() < tol);
                assert!((d.motor_torque(lo, speed, accel) + avail).abs() < tol);
                // Just inside needs less, just outside more.
                let mid = 0.5 * (lo + hi);
                assert!(d.motor_torque(mid, speed, accel).abs() < avail + tol);
            }
        }
    }

    #[test]
    fn figures_by_hand() {
        let d = drive();
        // At rest, driving: tau = n eta tau_peak = 100 * 0.8 * 2 = 160 N m.
        assert_eq!(d.joint_torque_range(0.0, 0.0), (-160.0, 160.0));
        // At 4 rad/s the motor turns at 400 of 800 rad/s: half the peak. A positive torque
        // drives (80 N m at the joint); a negative one is back-driven: |tau| = 1 * 100 / 0.8.
        let (lo, hi) = d.joint_torque_range(4.0, 0.0);
        assert!((hi - 80.0).abs() < 1e-12 && (lo + 125.0).abs() < 1e-12);
        // Accelerating at 100 rad/s^2 takes J n a = 0.1 N m of the motor's 2 N m.
        let (lo, hi) = d.joint_torque_range(0.0, 100.0);
        assert!((hi - 0.8 * 100.0 * 1.9).abs() < 1e-12);
        assert!((lo + 0.8 * 100.0 * 2.1).abs() < 1e-12);
        // Beyond the no-load speed nothing is left but what the rotor's deceleration gives.
        assert_eq!(d.available_motor_torque(9.0), 0.0);
        assert_eq!(
            Drive::ideal(50.0).joint_torque_range(1e6, 1e6),
            (-50.0, 50.0)
        );
    }

    #[test]
    fn bad_fields_are_named() {
        let mut d = drive();
        d.ratio = -1.0;
        let e = d.validate().unwrap_err().to_string();
        assert!(e.contains("ratio") && e.contains("-1"), "{e}");
        d = drive();
        d.peak_torque = f64::NAN;
        assert!(
            d.validate()
                .unwrap_err()
                .to_string()
                .contains("peak_torque")
        );
    }
}

//! The simulation settings [`SimParams`]: integrator, steps, output interval, tolerances and
//! divergence guards, with their defaults, validation and RON form.

use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;
use crate::integrate::{AdaptiveControl, IntegratorKind};

/// Parameters of a simulation run. Every field has a default (see [`SimParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// The integrator (default [`IntegratorKind::DormandPrince`]: on stiff contact it reaches
    /// a given torque accuracy with the fewest RHS evaluations, see
    /// `docs/method/dynamics-sim.md`).
    pub integrator: IntegratorKind,
    /// [s] Fixed step of RK4 and semi-implicit Euler (an output interval is split into
    /// equal steps of at most `dt`); first trial step of Dormand-Prince (default 1e-3).
    pub dt: f64,
    /// [s] Interval of the output samples, independent of the steps (default 1e-3).
    pub output_interval: f64,
    /// [-] Relative tolerance of Dormand-Prince (default 1e-5).
    pub rtol: f64,
    /// [m, m/s, rad, rad/s] Absolute tolerance of Dormand-Prince (default 1e-7).
    pub atol: f64,
    /// [s] Smallest step of Dormand-Prince; needing less is an error (default 1e-9).
    pub dt_min: f64,
    /// [s] Largest step of Dormand-Prince (default 1e-2).
    pub dt_max: f64,
    /// [m] Divergence guard: largest penetration of any contact point (default 0.05).
    pub max_penetration: f64,
    /// [m/s] Divergence guard: largest speed of the hip point (default 20).
    pub max_base_speed: f64,
    /// [rad/s] Divergence guard: largest trunk or joint angular speed (default 200).
    pub max_angular_speed: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            integrator: IntegratorKind::DormandPrince,
            dt: 1e-3,
            output_interval: 1e-3,
            rtol: 1e-5,
            atol: 1e-7,
            dt_min: 1e-9,
            dt_max: 1e-2,
            max_penetration: 0.05,
            max_base_speed: 20.0,
            max_angular_speed: 200.0,
        }
    }
}

impl SimParams {
    /// Checks every field; the error names the first bad field, its value and the range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let pos = |field: &str, x: f64, unit: &str| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(DynamicsError::invalid(
                    field,
                    x,
                    format!("finite and > 0 {unit}"),
                ))
            }
        };
        pos("dt", self.dt, "s")?;
        pos("output_interval", self.output_interval, "s")?;
        pos("rtol", self.rtol, "")?;
        pos("atol", self.atol, "")?;
        pos("dt_min", self.dt_min, "s")?;
        pos("dt_max", self.dt_max, "s")?;
        if self.dt_min > self.dt_max {
            return Err(DynamicsError::invalid(
                "dt_min",
                self.dt_min,
                format!("<= dt_max = {} s", self.dt_max),
            ));
        }
        pos("max_penetration", self.max_penetration, "m")?;
        pos("max_base_speed", self.max_base_speed, "m/s")?;
        pos("max_angular_speed", self.max_angular_speed, "rad/s")?;
        Ok(())
    }

    /// Parses a RON document (missing fields take their defaults) and validates it.
    pub fn from_ron_str(text: &str) -> Result<SimParams, DynamicsError> {
        let p: SimParams = ron::from_str(text).map_err(|e| DynamicsError::from_ron(&e))?;
        p.validate()?;
        Ok(p)
    }

    /// The error control of the adaptive integrator.
    pub(super) fn control(&self) -> AdaptiveControl {
        AdaptiveControl {
            rtol: self.rtol,
            atol: self.atol,
            dt_min: self.dt_min,
            dt_max: self.dt_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_defaults_ron_and_validation() {
        let p = SimParams::from_ron_str("(dt: 1e-4)").unwrap();
        assert_eq!(p.dt, 1e-4);
        assert_eq!(p.output_interval, SimParams::default().output_interval);
        assert!(matches!(
            SimParams::from_ron_str("(dtt: 1e-4)"),
            Err(DynamicsError::Parse { .. })
        ));
        let e = SimParams::from_ron_str("(dt: -1.0)").unwrap_err();
        assert_eq!(
            e.to_string(),
            "field `dt` = -1 is invalid: must be finite and > 0 s"
        );
        let p = SimParams::from_ron_str("(integrator: DormandPrince)").unwrap();
        assert_eq!(p.integrator, IntegratorKind::DormandPrince);
    }
}

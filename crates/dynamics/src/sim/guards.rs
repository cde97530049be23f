//! The divergence guards of [`SimParams`]: a state is refused when it is not finite, the
//! hip or any angle turns too fast, or a contact point sinks too deep.

use super::settings::SimParams;
use crate::algorithms::contact_points;
use crate::contact::Ground;
use crate::data::Data;
use crate::error::{DynamicsError, StateSnapshot};
use crate::model::Model;
use walkspec_model::{NQ, NV};

/// The divergence guards of [`SimParams`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Guards {
    /// [m] Largest penetration of any contact point.
    max_penetration: f64,
    /// [m/s] Largest speed of the hip point.
    max_base_speed: f64,
    /// [rad/s] Largest trunk or joint angular speed.
    max_angular_speed: f64,
}

impl Guards {
    pub(super) fn new(p: &SimParams) -> Self {
        Guards {
            max_penetration: p.max_penetration,
            max_base_speed: p.max_base_speed,
            max_angular_speed: p.max_angular_speed,
        }
    }

    /// Checks a full state `q` [m, m, rad x 7], `v` [m/s, m/s, rad/s x 7]; the error is
    /// [`DynamicsError::Diverged`] at `t` [s].
    pub(super) fn check(
        &self,
        model: &Model,
        data: &mut Data,
        ground: &Ground,
        t: f64,
        q: &[f64; NQ],
        v: &[f64; NV],
    ) -> Result<(), DynamicsError> {
        self.check_speeds(t, q, v)?;
        let points = contact_points(model, data, q, v);
        let positions = std::array::from_fn(|k| points[k].pos);
        self.check_depths(ground, &positions, t, q, v)
    }

    /// The finiteness and speed guards of [`Guards::check`].
    pub(super) fn check_speeds(
        &self,
        t: f64,
        q: &[f64; NQ],
        v: &[f64; NV],
    ) -> Result<(), DynamicsError> {
        let diverged = |reason: String| diverged(t, q, v, reason);
        if let Some(i) = q.iter().chain(v).position(|x| !x.is_finite()) {
            let what = if i < 9 { "q" } else { "v" };
            return Err(diverged(format!("non-finite {what}[{}]", i % 9)));
        }
        let speed = v[0].hypot(v[1]);
        if speed > self.max_base_speed {
            return Err(diverged(format!(
                "base speed {speed:.6} m/s beyond the guard {} m/s",
                self.max_base_speed
            )));
        }
        if let Some(i) = v[2..].iter().position(|w| w.abs() > self.max_angular_speed) {
            return Err(diverged(format!(
                "angular speed v[{}] = {:.6} rad/s beyond the guard {} rad/s",
                i + 2,
                v[i + 2],
                self.max_angular_speed
            )));
        }
        Ok(())
    }

    /// The penetration guard of [`Guards::check`], from the contact points' world positions
    /// `positions` [m] at the state `q`, `v` (for the diagnostic).
    pub(super) fn check_depths(
        &self,
        ground: &Ground,
        positions: &[[f64; 2]; 4],
        t: f64,
        q: &[f64; NQ],
        v: &[f64; NV],
    ) -> Result<(), DynamicsError> {
        let diverged = |reason: String| diverged(t, q, v, reason);
        for (k, &p) in positions.iter().enumerate() {
            let d = ground.depth(p);
            if d > self.max_penetration {
                return Err(diverged(format!(
                    "penetration of contact point {k} {d:.6} m beyond the guard {} m",
                    self.max_penetration
                )));
            }
        }
        Ok(())
    }
}

/// [`DynamicsError::Diverged`] at `t` [s] in the state `q`, `v`, for `reason`.
pub(super) fn diverged(t: f64, q: &[f64; NQ], v: &[f64; NV], reason: String) -> DynamicsError {
    DynamicsError::Diverged {
        time: t,
        reason,
        state: Box::new(StateSnapshot { q: *q, v: *v }),
    }
}

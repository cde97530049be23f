//! The static base height: the hip height at which a pose at rest is carried by the ground,
//! found by bisection between first touch and the deepest allowed penetration.

use super::pressure::contacts;
use crate::contact::Ground;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::model::Model;
use walkspec_model::{NQ, NV};

/// Bisection steps of [`static_base_height`]: the bracket (<= 5 cm) shrinks below 1e-15 m.
const STATIC_ITERATIONS: usize = 60;

/// [m] The hip height `z_b` at which the robot in pose `q` (its `z_b` ignored), at rest,
/// is carried by `ground`: the vertical contact forces sum to the weight `m g`. Bisection
/// on `z_b` between first touch and a penetration of `max_penetration` [m].
pub fn static_base_height(
    model: &Model,
    data: &mut Data,
    ground: &Ground,
    q: &[f64; NQ],
    max_penetration: f64,
) -> Result<f64, DynamicsError> {
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(DynamicsError::invalid(format!("q[{i}]"), q[i], "finite"));
    }
    if !(max_penetration.is_finite() && max_penetration > 0.0) {
        return Err(DynamicsError::invalid(
            "max_penetration",
            max_penetration,
            "finite and > 0 m",
        ));
    }
    let weight = model.total_mass() * model.gravity();
    let v = [0.0; NV];
    let mut qz = *q;
    let mut vertical = |z: f64, data: &mut Data| {
        qz[1] = z;
        let mut forces = [[0.0; 2]; 4];
        let mut depth = [0.0; 4];
        contacts(model, data, ground, &qz, &v, &mut forces, &mut depth);
        (forces.iter().map(|f| f[1]).sum::<f64>(), depth)
    };
    // First touch: raise the hip by the deepest point's depth (depth changes by cos(slope)
    // per metre of height).
    let (_, depth) = vertical(q[1], data);
    let deepest = depth.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let per_metre = ground.slope.cos();
    let z_touch = q[1] + deepest / per_metre;
    let mut hi = z_touch;
    let mut lo = z_touch - max_penetration / per_metre;
    let (f_lo, _) = vertical(lo, data);
    if f_lo < weight {
        return Err(DynamicsError::NoStaticHeight {
            reason: format!(
                "vertical contact force {f_lo:.3} N at the deepest allowed penetration {max_penetration} m is below the weight {weight:.3} N"
            ),
        });
    }
    for _ in 0..STATIC_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        let (f, _) = vertical(mid, data);
        if f > weight {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

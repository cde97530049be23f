//! The ground's action at one state: the contact forces and depths of the four points, and
//! their aggregate, the centre of pressure and the total normal force.

use crate::algorithms::contact_points;
use crate::contact::{Ground, PointContact};
use crate::data::{ContactPointState, Data};
use crate::model::Model;
use walkspec_model::{NQ, NV};

/// Smallest total normal force [N] for which the centre of pressure is defined: below it
/// the ratio is dominated by rounding (the robot weighs ~600 N).
const COP_MIN_FORCE: f64 = 1e-9;

/// Writes the world-frame contact forces [N] and the depths [m] of
/// `[heel_R, toe_R, heel_L, toe_L]` at `q`, `v`; returns the centre of pressure x [m] (`None`
/// below [`COP_MIN_FORCE`]) and the total normal force [N].
#[inline]
pub(super) fn contacts(
    model: &Model,
    data: &mut Data,
    ground: &Ground,
    q: &[f64; NQ],
    v: &[f64; NV],
    forces: &mut [[f64; 2]; 4],
    depth: &mut [f64; 4],
) -> (Option<f64>, f64) {
    let points = *contact_points(model, data, q, v);
    contacts_at(ground, &points, forces, depth)
}

/// [`contacts`] from the contact points' states `points`.
#[inline]
pub(super) fn contacts_at(
    ground: &Ground,
    points: &[ContactPointState; 4],
    forces: &mut [[f64; 2]; 4],
    depth: &mut [f64; 4],
) -> (Option<f64>, f64) {
    let mut total = 0.0;
    let mut moment = 0.0;
    for k in 0..4 {
        let c: PointContact = ground.contact(points[k].pos, points[k].vel);
        forces[k] = c.force;
        depth[k] = c.depth;
        total += c.normal;
        moment += c.normal * points[k].pos[0];
    }
    let cop = if total > COP_MIN_FORCE {
        Some(moment / total)
    } else {
        None
    };
    (cop, total)
}

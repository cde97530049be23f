//! What a walk must satisfy before any hip is searched: the swing foot's heel and toe stay
//! above the ground, and the legs can reach both ankles from some hip at the allowed
//! heights.

use walkspec_model::{Biped, Motion2};

use crate::plan::{WalkPlan, sample_times};
use crate::{GaitError, WalkParams};

/// [m] How far a swing foot's heel or toe may dip below the ground in the air before the
/// walk is rejected: rounding only (the pivots hold their point to ~1e-12 m).
const CLEARANCE_TOL: f64 = 1e-9;

/// Checks that both feet keep their heel and toe above the ground at every sample time:
/// the swing foot may only touch with its pivot point (the foot trajectories do not depend
/// on the hip, so this is one pass).
pub(crate) fn check_clearance(plan: &WalkPlan, p: &WalkParams) -> Result<(), GaitError> {
    let b = &plan.biped;
    let (heel, toe) = (b.heel_point(), b.toe_point());
    for t in sample_times(&plan.timeline, p.sample_rate) {
        let [right, left] = plan.feet(t);
        for (side, m) in [("right", &right), ("left", &left)] {
            let (s, c) = m.pos.pitch.sin_cos();
            for (name, pt) in [("heel", heel), ("toe", toe)] {
                let z = m.pos.z - pt[0] * s + pt[1] * c;
                if z < -CLEARANCE_TOL {
                    return Err(GaitError::Relation {
                        fields: "H_ao, q_b, q_f, T_o".into(),
                        relation: "the swing foot stays above the ground".into(),
                        detail: format!(
                            "at t = {t:.4} s the {side} {name} is {:.3} mm below the ground (H_ao = {} m, q_b = {} rad, q_f = {} rad, T_o = {} s)",
                            -1e3 * z,
                            p.apex_height,
                            p.lift_off_slope,
                            p.landing_slope,
                            p.apex_time
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Checks that some hip x lets both legs reach their ankles at every sample time: with the
/// hip at height z and ankles at (x_R, z_R), (x_L, z_L), the best hip x minimises the larger
/// hip-ankle distance; that distance must not exceed the leg length.
pub(crate) fn check_reach(biped: &Biped, p: &WalkParams) -> Result<(), GaitError> {
    let plan = WalkPlan::new(biped, p)?;
    check_clearance(&plan, p)?;
    let leg = biped.leg_length();
    let mut worst: Option<(f64, f64, f64, &'static str)> = None;
    for t in sample_times(&plan.timeline, p.sample_rate) {
        let [right, left] = plan.feet(t);
        let z = plan.nominal_hip_z(t, p.hip_height_min);
        let (dist, side) = min_max_distance(z, &right, &left);
        if dist > leg && worst.is_none_or(|w| dist > w.1) {
            worst = Some((t, dist, z, side));
        }
    }
    match worst {
        None => Ok(()),
        Some((time, distance, hip_z, side)) => Err(GaitError::Unreachable {
            time,
            side,
            hip_z,
            distance,
            leg_length: leg,
            h_hmin: p.hip_height_min,
            h_hmax: p.hip_height_max,
        }),
    }
}

/// `min over x of max(|hip - right|, |hip - left|)` [m] for a hip at height `z`, and the
/// ankle that is farther at that x. The larger of two convex functions of x is minimal at
/// the minimiser of one of them (x = that ankle's x) or where they cross (equal distances,
/// linear in x): the smallest of these three candidates.
pub(crate) fn min_max_distance(z: f64, r: &Motion2, l: &Motion2) -> (f64, &'static str) {
    let (a1, h1) = (r.pos.x, z - r.pos.z);
    let (a2, h2) = (l.pos.x, z - l.pos.z);
    let d2 = |x: f64, a: f64, h: f64| (x - a) * (x - a) + h * h;
    let eval = |x: f64| {
        let (dr, dl) = (d2(x, a1, h1), d2(x, a2, h2));
        if dr >= dl {
            (dr, "right")
        } else {
            (dl, "left")
        }
    };
    let mut best = eval(a1);
    for x in [
        a2,
        0.5 * (a1 + a2) + (h2 * h2 - h1 * h1) / (2.0 * (a2 - a1)),
    ] {
        if x.is_finite() {
            let c = eval(x);
            if c.0 < best.0 {
                best = c;
            }
        }
    }
    (best.0.sqrt(), best.1)
}

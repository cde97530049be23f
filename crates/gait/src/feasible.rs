//! What a walk must satisfy before any hip is searched: the swing foot's heel and toe stay
//! above the ground, and the legs can reach both ankles from some hip at the allowed
//! heights.

use walkspec_model::{Biped, Motion2, Side, Terrain};

use crate::terrain::sole_gap;

use crate::plan::{WalkPlan, sample_times};
use crate::{GaitError, WalkParams};

/// [m] How far a swing foot's heel or toe may dip below the ground in the air before the
/// walk is rejected: rounding only (the pivots hold their point to ~1e-12 m).
const CLEARANCE_TOL: f64 = 1e-9;

/// Checks that both feet keep their heel and toe above the ground at every sample time:
/// the swing foot may only touch with its pivot point (the foot trajectories do not depend
/// on the hip, so this is one pass).
pub(crate) fn check_clearance(plan: &WalkPlan, p: &WalkParams) -> Result<(), GaitError> {
    if !p.terrain.is_level() {
        return check_terrain_clearance(plan, p);
    }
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

/// World heel and toe points `(x, z)` [m] of a foot with ankle motion `m`.
fn sole(b: &Biped, m: &Motion2) -> ([f64; 2], [f64; 2]) {
    let (s, c) = m.pos.pitch.sin_cos();
    let at = |p: [f64; 2]| [m.pos.x + p[0] * c + p[1] * s, m.pos.z - p[0] * s + p[1] * c];
    (at(b.heel_point()), at(b.toe_point()))
}

/// On terrain: both soles stay above the ground and its edges at every sample time (only a
/// pivot point touches; see [`crate::terrain::sole_gap`]).
fn check_terrain_clearance(plan: &WalkPlan, p: &WalkParams) -> Result<(), GaitError> {
    let b = &plan.biped;
    for t in sample_times(&plan.timeline, p.sample_rate) {
        let f = plan.frame(t);
        for (side, m) in [("right", &f.right), ("left", &f.left)] {
            let (heel, toe) = sole(b, m);
            let (gap, edge) = sole_gap(&p.terrain, heel, toe);
            if gap < -CLEARANCE_TOL {
                let over = match edge {
                    Some(x) => format!("the ground's edge at x = {x} m"),
                    None => "the ground".to_string(),
                };
                return Err(GaitError::Relation {
                    fields: "terrain, H_ao, L_ao, T_o, q_b, q_f".into(),
                    relation: "the swing foot stays above the ground and its edges".into(),
                    detail: format!(
                        "at t = {t:.4} s the {side} sole (heel at x = {:.4} m, toe at x = {:.4} m) is {:.3} mm below {over} (H_ao = {} m, L_ao = {} m, T_o = {} s)",
                        heel[0],
                        toe[0],
                        -1e3 * gap,
                        p.apex_height,
                        p.apex_forward,
                        p.apex_time
                    ),
                });
            }
        }
    }
    Ok(())
}

/// [Hz] Rate of the clearance scan of each swing's airborne phase.
const CLEARANCE_RATE: f64 = 2000.0;

/// How far one swing foot stays above the ground in the air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingClearance {
    /// The step (0-based; the right foot swings in even steps).
    pub step: usize,
    /// Which foot swings.
    pub side: Side,
    /// [m] Smallest vertical gap between the sole (heel to toe) and the ground over the
    /// airborne phase `[k T_c + T_d, (k+1) T_c]`, scanned every 0.5 ms.
    pub min_gap: f64,
    /// [s] When (pattern clock).
    pub time: f64,
    /// [m] Smallest vertical gap between the sole and the ground's edges (stair noses,
    /// ramp kinks) it passes over, `None` when it passes over none.
    pub edge_gap: Option<f64>,
    /// [m] x of that edge (NaN when none).
    pub edge_x: f64,
}

/// Each swing's clearance over `terrain` (level ground: `Terrain::default()`).
pub(crate) fn swing_clearances(plan: &WalkPlan, terrain: &Terrain) -> Vec<SwingClearance> {
    let b = &plan.biped;
    let tl = &plan.timeline;
    let mut out = Vec::with_capacity(tl.steps);
    for k in 0..tl.steps {
        let side = if k % 2 == 0 { Side::Right } else { Side::Left };
        let s = tl.t0 + k as f64 * tl.tc;
        let (a, e) = (s + tl.td, s + tl.tc);
        let n = ((e - a) * CLEARANCE_RATE).ceil().max(1.0) as usize;
        let mut c = SwingClearance {
            step: k,
            side,
            min_gap: f64::INFINITY,
            time: f64::NAN,
            edge_gap: None,
            edge_x: f64::NAN,
        };
        for i in 0..=n {
            let t = a + (e - a) * i as f64 / n as f64;
            let f = plan.frame_without_points(t);
            let m = if k % 2 == 0 { &f.right } else { &f.left };
            let (heel, toe) = sole(b, m);
            let (gap, _) = sole_gap(terrain, heel, toe);
            if gap < c.min_gap {
                c.min_gap = gap;
                c.time = t;
            }
            let (lo, hi) = (heel[0].min(toe[0]), heel[0].max(toe[0]));
            for edge in terrain.edges() {
                if edge[0] >= lo && edge[0] <= hi {
                    let w = toe[0] - heel[0];
                    let z = heel[1] + (toe[1] - heel[1]) * (edge[0] - heel[0]) / w;
                    let g = z - edge[1];
                    if c.edge_gap.is_none_or(|old| g < old) {
                        c.edge_gap = Some(g);
                        c.edge_x = edge[0];
                    }
                }
            }
        }
        out.push(c);
    }
    out
}

//! The walk on terrain (`WalkParams::terrain`, piecewise planes): where each foot rests
//! (footholds), each swing's ends, the ground height the hip follows, the support line the
//! ZMP is taken on, the terrain's validation and the swing foot's clearance over the ground
//! and its edges. Level ground (no terrain) never comes here: its plan is the paper's.
//!
//! Footholds: foot place `j` (`0..=steps + 1`; the right foot starts on 0, the left on 1,
//! step k swings from place k to place k + 2) is the foot flat on the ground plane under
//! `x_j = j D_s` with the sole point below the ankle at `(x_j, h(x_j))`: pitch `-slope`
//! (the terrain's slope is a grade, positive rising forward), ankle
//! `(x_j - l_an sin slope, h + l_an cos slope)`.

use walkspec_model::{Biped, GroundPlane, Pose2, Terrain};
use walkspec_spline::CubicSpline;

use crate::curve::{EndState, spline_with_ends};
use crate::foot::SwingEnds;
use crate::timeline::Timeline;
use crate::{GaitError, WalkParams};

/// [m] How far every foothold's sole must stay from the ends of its ground piece.
pub(crate) const EDGE_GAP: f64 = 0.01;

/// [rad] The steepest slope a terrain piece may have (20 degrees).
pub(crate) const MAX_SLOPE: f64 = 0.35;

/// [m] Slopes and heights within this are the same plane (rounding of the inputs).
const SAME_PLANE: f64 = 1e-12;

/// [m] An edge less than this above the start and the landing planes is on them.
const PROTRUDES: f64 = 1e-9;

/// One foot place: the foot flat on its ground plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Foothold {
    /// The ground plane under the foot, through the sole point below the ankle.
    pub(crate) plane: GroundPlane,
    /// The still ankle pose [m, rad] (world).
    pub(crate) ankle: Pose2,
    /// [m] World heel and toe points `(x, z)` of the flat foot (on the plane).
    pub(crate) heel: [f64; 2],
    pub(crate) toe: [f64; 2],
}

/// World offset `R(th) p` [m] of the foot-frame point `p`.
fn rotated(th: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = th.sin_cos();
    [p[0] * c + p[1] * s, -p[0] * s + p[1] * c]
}

/// The foot place `j` of `p` on `terrain` (see the module docs).
pub(crate) fn foothold(biped: &Biped, p: &WalkParams, j: usize) -> Foothold {
    let x = j as f64 * p.step_length;
    let plane0 = p.terrain.plane_at(x);
    let plane = GroundPlane {
        point: [x, plane0.height(x)],
        slope: plane0.slope,
    };
    let pitch = -plane.slope;
    let lan = biped.foot.ankle_height;
    let off = rotated(pitch, [0.0, -lan]);
    let ankle = Pose2 {
        x: x - off[0],
        z: plane.point[1] - off[1],
        pitch,
    };
    let at = |q: [f64; 2]| {
        let w = rotated(pitch, q);
        [ankle.x + w[0], ankle.z + w[1]]
    };
    Foothold {
        plane,
        ankle,
        heel: at(biped.heel_point()),
        toe: at(biped.toe_point()),
    }
}

/// Every foot place `0..=steps + 1`.
pub(crate) fn footholds(biped: &Biped, p: &WalkParams) -> Vec<Foothold> {
    (0..=p.steps + 1).map(|j| foothold(biped, p, j)).collect()
}

/// The ends of step `k`'s swing (place k to place k + 2), x relative to `k D_s`. The apex
/// ankle height `H_ao` is measured from the highest ground under the swing (the higher
/// of the two places and every edge between them).
pub(crate) fn swing_ends(p: &WalkParams, holds: &[Foothold], k: usize) -> SwingEnds {
    let x0 = k as f64 * p.step_length;
    let (a, b) = (&holds[k], &holds[k + 2]);
    let rel = |q: Pose2| Pose2 { x: q.x - x0, ..q };
    let ground = p.terrain.max_height(a.toe[0], b.heel[0]);
    let ground = ground.max(a.plane.point[1]).max(b.plane.point[1]);
    SwingEnds {
        start: rel(a.ankle),
        end: rel(b.ankle),
        toe_pivot: [a.toe[0] - x0, a.toe[1]],
        heel_pivot: [b.heel[0] - x0, b.heel[1]],
        apex_z: ground + p.apex_height,
        // Only the edges above the start or the landing plane (extended) can meet the
        // sole: a kink a ramp makes with the level, or a piece boundary on one plane, lies on
        // them and is passed like the ground itself.
        edges: p
            .terrain
            .edges()
            .filter(|e| e[0] > a.heel[0] && e[0] < b.toe[0])
            .filter(|e| e[1] > a.plane.height(e[0]).min(b.plane.height(e[0])) + PROTRUDES)
            .map(|e| [e[0] - x0, e[1]])
            .collect(),
        landing_nose: p
            .terrain
            .risers()
            .filter(|e| e[0] > a.heel[0] && e[0] < b.heel[0])
            .last()
            .map(|e| [e[0] - x0, e[1]]),
    }
}

/// [m] The ground height the hip height (eq. 4) is measured from, as a C2 spline of the
/// pattern's time: at the middle of step k's double support the mean height of places k
/// and k + 1, at the middle of its single support that of the stance place k + 1; at rest
/// (zero rate and acceleration) at `t_a` and `t_b` with the standing feet's mean.
pub(crate) fn hip_ground(tl: &Timeline, holds: &[Foothold]) -> Result<CubicSpline, GaitError> {
    let h = |j: usize| holds[j].plane.point[1];
    let n = tl.steps;
    let (tc, td) = (tl.tc, tl.td);
    let mut knots = vec![tl.t_a];
    let mut values = vec![0.5 * (h(0) + h(1))];
    for k in 0..n {
        let s = tl.t0 + k as f64 * tc;
        knots.push(s + 0.5 * td);
        values.push(0.5 * (h(k) + h(k + 1)));
        knots.push(s + 0.5 * (tc + td));
        values.push(h(k + 1));
    }
    knots.push(tl.t0 + n as f64 * tc + 0.5 * td);
    values.push(0.5 * (h(n) + h(n + 1)));
    knots.push(tl.t_b);
    values.push(0.5 * (h(n) + h(n + 1)));
    spline_with_ends(&knots, &values, EndState::REST, EndState::REST)
}

/// The line the ZMP is taken on, `(point, unit direction)` [m, -]: the plane under the
/// only touching foot; in double support the plane both feet stand on, or when they stand
/// on different planes (stairs, the foot of a ramp) the line through their two sole
/// points below the ankles (the virtual support plane of non-coplanar contacts, Sardain
/// and Bessonnet 2004). `places` are the touching feet's places `[right, left]`.
pub(crate) fn support_line(holds: &[Foothold], places: [Option<usize>; 2]) -> ([f64; 2], [f64; 2]) {
    let plane = |j: usize| holds[j].plane;
    match places {
        [Some(a), Some(b)] => {
            let (pa, pb) = (plane(a), plane(b));
            if pa.same_as(&pb, SAME_PLANE) {
                (pa.point, pa.direction())
            } else {
                let (r, f) = if pa.point[0] <= pb.point[0] {
                    (pa, pb)
                } else {
                    (pb, pa)
                };
                let d = [f.point[0] - r.point[0], f.point[1] - r.point[1]];
                let len = d[0].hypot(d[1]);
                (r.point, [d[0] / len, d[1] / len])
            }
        }
        [Some(a), None] | [None, Some(a)] => (plane(a).point, plane(a).direction()),
        [None, None] => ([0.0, 0.0], [1.0, 0.0]),
    }
}

/// Checks the terrain (fields already checked otherwise): pieces' `from` finite and
/// strictly increasing, heights finite in [-10, 10] m, slopes in [-MAX_SLOPE, MAX_SLOPE];
/// every foot place's sole on one piece at least [`EDGE_GAP`] from its ends; and
/// `ground_slopes` (eq. 1's foot pitches `(q_s(k), q_e(k))`, the project's sign: minus the
/// grade) empty or equal to the places' (`-slope` of places k and k + 2).
pub(crate) fn validate(biped: &Biped, p: &WalkParams) -> Result<(), GaitError> {
    let t: &Terrain = &p.terrain;
    for (i, piece) in t.pieces.iter().enumerate() {
        if !piece.from.is_finite() {
            return Err(GaitError::invalid(
                format!("terrain[{i}].from"),
                piece.from,
                "a finite number (m)",
            ));
        }
        if i > 0 && piece.from <= t.pieces[i - 1].from {
            return Err(GaitError::invalid(
                format!("terrain[{i}].from"),
                piece.from,
                format!(
                    "greater than terrain[{}].from = {} m (pieces in increasing x)",
                    i - 1,
                    t.pieces[i - 1].from
                ),
            ));
        }
        if !(piece.height.is_finite() && piece.height.abs() <= 10.0) {
            return Err(GaitError::invalid(
                format!("terrain[{i}].height"),
                piece.height,
                "finite and in [-10, 10] m",
            ));
        }
        if !(piece.slope.is_finite() && piece.slope.abs() <= MAX_SLOPE) {
            return Err(GaitError::invalid(
                format!("terrain[{i}].slope"),
                piece.slope,
                format!("finite and in [-{MAX_SLOPE}, {MAX_SLOPE}] rad (20 degrees)"),
            ));
        }
    }
    let holds = footholds(biped, p);
    for (j, f) in holds.iter().enumerate() {
        let i = t.piece_index(f.plane.point[0]);
        let lo = i.map_or(f64::NEG_INFINITY, |i| t.pieces[i].from);
        let hi = t
            .pieces
            .get(i.map_or(0, |i| i + 1))
            .map_or(f64::INFINITY, |q| q.from);
        let (a, b) = (f.heel[0].min(f.toe[0]), f.heel[0].max(f.toe[0]));
        if a - lo < EDGE_GAP || hi - b < EDGE_GAP {
            let foot = if j % 2 == 0 { "right" } else { "left" };
            return Err(GaitError::Relation {
                fields: "terrain, D_s".into(),
                relation: format!(
                    "every foot place's sole lies on one ground piece, at least {EDGE_GAP} m from its ends"
                ),
                detail: format!(
                    "foot place {j} (the {foot} foot at x = {:.4} m) has its sole over [{a:.4}, {b:.4}] m, its piece spans [{lo}, {hi}] m",
                    f.plane.point[0]
                ),
            });
        }
    }
    for (k, &(qs, qe)) in p.ground_slopes.iter().enumerate() {
        let want = [-holds[k].plane.slope, -holds[k + 2].plane.slope];
        for (which, (v, w)) in [(0, (qs, want[0])), (1, (qe, want[1]))] {
            if (v - w).is_nan() || (v - w).abs() > 1e-9 {
                return Err(GaitError::invalid(
                    format!("ground_slopes[{k}].{which}"),
                    v,
                    format!(
                        "{w} rad: the foot's pitch flat on the terrain under foot place {} (minus the terrain's slope; or leave ground_slopes empty)",
                        k + 2 * which
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// [m] Vertical gap between a foot's sole (the segment from `heel` to `toe`, world
/// `(x, z)` [m]) and the ground: the smallest of the heel's and the toe's height above the
/// ground and the sole's height above every edge between them (the ground being piecewise
/// linear, these are the only candidates). Also whether the smallest is over an edge, and
/// that edge's x.
pub(crate) fn sole_gap(t: &Terrain, heel: [f64; 2], toe: [f64; 2]) -> (f64, Option<f64>) {
    let mut gap = (heel[1] - t.height(heel[0])).min(toe[1] - t.height(toe[0]));
    let mut at = None;
    let (a, b) = if heel[0] <= toe[0] {
        (heel, toe)
    } else {
        (toe, heel)
    };
    for e in t.edges() {
        if e[0] >= a[0] && e[0] <= b[0] {
            let w = b[0] - a[0];
            let z = if w > 0.0 {
                a[1] + (b[1] - a[1]) * (e[0] - a[0]) / w
            } else {
                a[1].min(b[1])
            };
            if z - e[1] < gap {
                gap = z - e[1];
                at = Some(e[0]);
            }
        }
    }
    (gap, at)
}

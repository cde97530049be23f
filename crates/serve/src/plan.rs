//! `POST /api/plan`: the planned walk (`walkspec_gait::plan`) as JSON: the search's result
//! and margins, stick-figure frames at [`FRAME_RATE`], and the ZMP with its support interval
//! at the walk's sample rate (`Pattern::sample`, what `walkspec plan` writes to
//! trajectory.csv).

use serde::Serialize;
use serde_json::Value;
use walkspec_gait::{Pattern, WalkParams};
use walkspec_model::{Biped, FootPoint, NQ, Side, foot_point, link_poses};

use crate::error::ApiError;

/// [Hz] Rate of the stick-figure frames (and of `/api/specs`'s ground forces).
pub(crate) const FRAME_RATE: f64 = 50.0;

/// The points of one frame, in order: what `frames.points[k][i]` is.
pub(crate) const POINT_NAMES: [&str; 10] = [
    "trunk_top",
    "hip",
    "knee_r",
    "ankle_r",
    "heel_r",
    "toe_r",
    "knee_l",
    "ankle_l",
    "heel_l",
    "toe_l",
];

/// The answer of `/api/plan`.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct PlanAnswer {
    pub(crate) walk: Value,
    pub(crate) x_sd: f64,
    pub(crate) x_ed: f64,
    pub(crate) margin: f64,
    pub(crate) margin_whole: f64,
    pub(crate) duration: f64,
    pub(crate) step_period: f64,
    pub(crate) steady_window: [f64; 2],
    pub(crate) point_names: [&'static str; 10],
    pub(crate) frames: Frames,
    pub(crate) zmp: Zmp,
}

/// Stick-figure frames: world `[x, z]` [m] of each point of [`POINT_NAMES`] per time.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Frames {
    pub(crate) t: Vec<f64>,
    pub(crate) points: Vec<[[f64; 2]; 10]>,
}

/// The planned ZMP [m] (null where it does not exist), the support interval `[lo, hi]` [m]
/// under the walk's rule and the phase name, per sample.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Zmp {
    pub(crate) t: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) support: Vec<[f64; 2]>,
    pub(crate) phase: Vec<&'static str>,
}

/// The walk as walk-file JSON.
pub(crate) fn walk_json(walk: &WalkParams) -> Value {
    serde_json::to_value(walk).unwrap_or(Value::Null)
}

/// Plans `walk` for `robot`; a walk the planner cannot plan is a 400.
pub(crate) fn plan(robot: &Biped, walk: &WalkParams) -> Result<Pattern, ApiError> {
    walkspec_gait::plan(robot, walk).map_err(|e| ApiError::gait("the walk cannot be planned: ", &e))
}

/// Times `k / rate` from 0 to `duration` [s] (the last one kept within 1e-9 s of the end).
pub(crate) fn times(duration: f64, rate: f64) -> impl Iterator<Item = f64> {
    let n = ((duration * rate) + 1e-9).floor() as usize + 1;
    (0..n).map(move |k| (k as f64 / rate).min(duration))
}

/// The world `[x, z]` of the points of [`POINT_NAMES`] at coordinates `q`.
pub(crate) fn stick_figure(robot: &Biped, q: &[f64; NQ]) -> [[f64; 2]; 10] {
    let links = link_poses(robot, q);
    let trunk = links[0];
    let (s, c) = trunk.pitch.sin_cos();
    let top = [
        trunk.origin[0] + robot.trunk.length * s,
        trunk.origin[1] + robot.trunk.length * c,
    ];
    let zero = [0.0; NQ];
    let point = |side, p| foot_point(robot, q, &zero, &zero, side, p).pos;
    [
        top,
        trunk.origin,
        links[2].origin,
        links[3].origin,
        point(Side::Right, FootPoint::Heel),
        point(Side::Right, FootPoint::Toe),
        links[5].origin,
        links[6].origin,
        point(Side::Left, FootPoint::Heel),
        point(Side::Left, FootPoint::Toe),
    ]
}

/// The answer for a planned `pattern` of `robot`.
pub(crate) fn answer(robot: &Biped, pattern: &Pattern) -> PlanAnswer {
    let walk = pattern.params();
    let r = pattern.search();
    let duration = pattern.duration();
    let (t0, t1) = pattern.steady_window();
    let frame_t: Vec<f64> = times(duration, FRAME_RATE).collect();
    let points = frame_t
        .iter()
        .map(|&t| stick_figure(robot, &pattern.eval(t).q))
        .collect();
    let traj = pattern.sample(robot);
    let n = traj.samples.len();
    let mut zmp = Zmp {
        t: Vec::with_capacity(n),
        x: Vec::with_capacity(n),
        support: Vec::with_capacity(n),
        phase: Vec::with_capacity(n),
    };
    for s in &traj.samples {
        zmp.t.push(s.t);
        zmp.x.push(s.zmp_x);
        zmp.support.push([s.support.0, s.support.1]);
        zmp.phase.push(s.phase.name());
    }
    PlanAnswer {
        walk: walk_json(walk),
        x_sd: r.x_sd,
        x_ed: r.x_ed,
        margin: r.steady.overall,
        margin_whole: r.margin.overall,
        duration,
        step_period: walk.step_period,
        steady_window: [t0, t1],
        point_names: POINT_NAMES,
        frames: Frames { t: frame_t, points },
        zmp,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Standing straight at rest: the points sit where the robot's lengths put them.
    #[test]
    fn the_stick_figure_of_the_zero_pose() {
        let robot = Biped::huang1999();
        let mut q = [0.0; NQ];
        q[1] = robot.standing_hip_height();
        let p = stick_figure(&robot, &q);
        let near =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        let h = q[1];
        assert!(near(p[0], [0.0, h + robot.trunk.length]));
        assert!(near(p[1], [0.0, h]));
        assert!(near(p[2], [0.0, h - robot.thigh.length]));
        assert!(near(p[3], [0.0, robot.foot.ankle_height]));
        assert!(near(p[4], [-robot.foot.heel_length, 0.0]));
        assert!(near(p[5], [robot.foot.toe_length, 0.0]));
        assert!(near(p[9], p[5]));
    }

    #[test]
    fn times_cover_the_walk() {
        let t: Vec<f64> = times(1.0, 50.0).collect();
        assert_eq!(t.len(), 51);
        assert_eq!(t[50], 1.0);
    }
}

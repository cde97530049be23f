//! Unit tests of the trajectory internals: breakpoints of eqs. (1)-(5), pivots, ground
//! clearance, continuity at every breakpoint, rest at both ends, periodicity.

use walkspec_model::{Biped, Motion2, Side};

use crate::WalkParams;
use crate::plan::WalkPlan;
use crate::timeline::{FootPhase, Phase};

/// Breakpoint values are computed by the same closed forms (pivot kinematics, spline
/// interpolation): equal to rounding, 1e-12.
const TOL_KNOT: f64 = 1e-12;
/// The pivot point is fixed by construction; rounding of sin/cos of ~1 m lengths: 1e-9 m.
const TOL_PIVOT: f64 = 1e-9;
/// One-sided limits are taken `EPS` before and after a breakpoint.
const EPS: f64 = 1e-9;
/// Jumps allowed across a breakpoint for a C2 trajectory: value changes by at most
/// |v| 2 EPS ~ 1e-8, rate by |a| 2 EPS ~ 1e-7, acceleration by |jerk| 2 EPS with jerks of
/// up to ~1e3 m/s^3 (rad/s^3): 1e-5. A real discontinuity of the acceleration of this
/// pattern is of order 1 m/s^2.
const TOL_JUMP: [f64; 3] = [1e-7, 1e-6, 1e-4];

fn setup() -> (Biped, WalkParams, WalkPlan) {
    setup_with(WalkParams::huang1999())
}

fn setup_with(p: WalkParams) -> (Biped, WalkParams, WalkPlan) {
    let b = Biped::huang1999();
    p.validate(&b).unwrap();
    let plan = WalkPlan::new(&b, &p).unwrap();
    (b, p, plan)
}

/// Hip-x coefficients of `(x_sd, x_ed)` with the start and stop knots centred.
fn hc(x_sd: f64, x_ed: f64) -> crate::plan::HipCoefficients {
    let p = WalkParams::huang1999();
    crate::plan::HipParams::centred(x_sd, x_ed, p.step_length, p.hip_height_min).coefficients()
}

/// Hip height of the walk's own knots (standing at H_hmin) at `f`.
fn hz(f: &crate::plan::Frame) -> f64 {
    f.nominal_hip_z(WalkParams::huang1999().hip_height_min)
}

fn comps(m: &Motion2) -> [[f64; 3]; 3] {
    [
        [m.pos.x, m.vel.x, m.acc.x],
        [m.pos.z, m.vel.z, m.acc.z],
        [m.pos.pitch, m.vel.pitch, m.acc.pitch],
    ]
}

fn check_continuous(name: &str, t: f64, before: [[f64; 3]; 3], after: [[f64; 3]; 3]) {
    for c in 0..3 {
        for d in 0..3 {
            let jump = (before[c][d] - after[c][d]).abs();
            assert!(
                jump < TOL_JUMP[d],
                "{name} at t = {t}: component {c} derivative {d} jumps by {jump}"
            );
        }
    }
}

#[test]
fn foot_breakpoints_of_eqs_1_to_3() {
    let (b, p, plan) = setup();
    let (lan, lab, laf) = (b.foot.ankle_height, b.foot.heel_length, b.foot.toe_length);
    let (qb, qf, ds) = (p.lift_off_slope, p.landing_slope, p.step_length);
    let tl = plan.timeline;
    for k in 0..p.steps {
        let side = if k % 2 == 0 { Side::Right } else { Side::Left };
        let s = tl.t0 + k as f64 * p.step_period;
        let kd = k as f64 * ds;
        let table = [
            (s, kd, lan, 0.0),
            (
                s + p.double_support,
                kd + laf * (1.0 - qb.cos()) + lan * qb.sin(),
                lan * qb.cos() + laf * qb.sin(),
                qb,
            ),
            (
                s + p.step_period,
                kd + 2.0 * ds - lab * (1.0 - qf.cos()) - lan * qf.sin(),
                lan * qf.cos() + lab * qf.sin(),
                -qf,
            ),
            (
                s + p.step_period + p.double_support,
                kd + 2.0 * ds,
                lan,
                0.0,
            ),
        ];
        for (t, x, z, pitch) in table {
            let a = plan.frame(t);
            let m = if side == Side::Right { a.right } else { a.left };
            assert!(
                (m.pos.x - x).abs() < TOL_KNOT,
                "k {k} t {t}: x {} vs {x}",
                m.pos.x
            );
            assert!(
                (m.pos.z - z).abs() < TOL_KNOT,
                "k {k} t {t}: z {} vs {z}",
                m.pos.z
            );
            assert!((m.pos.pitch - pitch).abs() < TOL_KNOT, "k {k} t {t}: pitch");
        }
        // Apex (x, z) at kT_c + T_o.
        let a = plan.frame(s + p.apex_time);
        let m = if side == Side::Right { a.right } else { a.left };
        assert!((m.pos.x - (kd + p.apex_forward)).abs() < TOL_KNOT);
        assert!((m.pos.z - p.apex_height).abs() < TOL_KNOT);
        // At rest at both ends of the swing.
        for t in [s, s + p.step_period + p.double_support] {
            let a = plan.frame(t);
            let m = if side == Side::Right { a.right } else { a.left };
            for v in [m.vel.x, m.vel.z, m.vel.pitch, m.acc.x, m.acc.z, m.acc.pitch] {
                assert!(v.abs() < TOL_KNOT, "k {k} t {t}: not at rest ({v})");
            }
        }
    }
}

/// The walks of the figures' sweeps: flat feet (Fig. 9, q = 0), steep slopes, high and low
/// clearance (Fig. 7), and the default.
fn variants() -> Vec<WalkParams> {
    let d = WalkParams::huang1999();
    let mut out = vec![d.clone(), d.paper_timing()];
    for (qb, qf, hao) in [
        (0.0, 0.0, 0.15),
        (0.5, 0.5, 0.15),
        (0.1, 0.4, 0.25),
        (0.35, 0.35, 0.12),
    ] {
        let mut p = d.clone();
        p.lift_off_slope = qb;
        p.landing_slope = qf;
        p.apex_height = hao;
        out.push(p);
    }
    out
}

#[test]
fn pivots_stay_put_feet_stay_above_ground_stance_foot_still() {
    for p in variants() {
        pivots_and_ground(p);
    }
}

fn pivots_and_ground(p: WalkParams) {
    let (b, p, plan) = setup_with(p);
    let tl = plan.timeline;
    let toe = b.toe_point();
    let heel = b.heel_point();
    let world = |m: &Motion2, pt: [f64; 2]| {
        let (s, c) = m.pos.pitch.sin_cos();
        [
            m.pos.x + pt[0] * c + pt[1] * s,
            m.pos.z - pt[0] * s + pt[1] * c,
        ]
    };
    let n = (tl.duration * 1000.0) as usize;
    let mut lowest = f64::INFINITY;
    for i in 0..=n {
        let t = i as f64 / 1000.0;
        let f = plan.frame(t);
        for (side, m) in [(Side::Right, f.right), (Side::Left, f.left)] {
            let h = world(&m, heel);
            let o = world(&m, toe);
            lowest = lowest.min(h[1]).min(o[1]);
            assert!(
                h[1] > -TOL_PIVOT && o[1] > -TOL_PIVOT,
                "t {t}: a foot below ground: heel {} toe {} (q_b {}, q_f {}, H_ao {})",
                h[1],
                o[1],
                p.lift_off_slope,
                p.landing_slope,
                p.apex_height
            );
            match tl.foot(side, t) {
                FootPhase::Still(x) => {
                    assert!((m.pos.x - x).abs() < TOL_KNOT && m.vel.x == 0.0 && m.acc.z == 0.0);
                    assert!((h[1]).abs() < TOL_PIVOT && o[1].abs() < TOL_PIVOT);
                }
                FootPhase::Swing { tau, x0 } => {
                    if tau < p.double_support {
                        assert!(o[1].abs() < TOL_PIVOT, "t {t}: toe off the ground");
                        assert!((o[0] - (x0 + toe[0])).abs() < TOL_PIVOT, "t {t}: toe slips");
                        assert!(m.pos.pitch >= -TOL_KNOT, "toe pivot turns the heel down");
                    } else if tau >= p.step_period {
                        assert!(h[1].abs() < TOL_PIVOT, "t {t}: heel off the ground");
                        let hx = x0 + 2.0 * p.step_length + heel[0];
                        assert!((h[0] - hx).abs() < TOL_PIVOT, "t {t}: heel slips");
                        assert!(m.pos.pitch <= TOL_KNOT, "heel pivot turns the toe down");
                    } else if tau > p.double_support + 0.01 && tau < p.step_period - 0.01 {
                        assert!(h[1] > 0.0 && o[1] > 0.0, "t {t}: swing foot touches");
                    }
                }
            }
        }
    }
    assert!(lowest > -TOL_PIVOT);
}

#[test]
fn continuity_at_every_breakpoint() {
    let (_, p, plan) = setup();
    let tl = plan.timeline;
    let mut times = vec![tl.t_a, tl.t0, tl.t_f, tl.t_b];
    for k in 0..=p.steps {
        let s = tl.t0 + k as f64 * p.step_period;
        for dt in [
            0.0,
            0.5 * p.double_support,
            p.double_support,
            p.apex_time,
            0.5 * (p.step_period + p.double_support),
            p.step_period,
        ] {
            times.push(s + dt);
        }
    }
    for c in plan.hip_x.iter().chain(plan.hip_z.iter()) {
        times.extend(c.knots());
    }
    let (x_sd, x_ed) = (0.18, 0.15);
    for &t in &times {
        let (a, c) = (plan.frame(t - EPS), plan.frame(t + EPS));
        check_continuous("right ankle", t, comps(&a.right), comps(&c.right));
        check_continuous("left ankle", t, comps(&a.left), comps(&c.left));
        check_continuous(
            "hip",
            t,
            comps(&a.hip(&hc(x_sd, x_ed))),
            comps(&c.hip(&hc(x_sd, x_ed))),
        );
    }
    // The test can fail: a point inside a swing against one 1 ms later differs by far more.
    let (a, c) = (plan.frame(tl.t0 + 0.3), plan.frame(tl.t0 + 0.301));
    assert!((a.right.acc.x - c.right.acc.x).abs() > TOL_JUMP[2]);
}

#[test]
fn hip_breakpoints_of_eqs_4_and_5_and_rest_at_both_ends() {
    let (_, p, plan) = setup();
    let tl = plan.timeline;
    let (tc, td, ds) = (p.step_period, p.double_support, p.step_length);
    let (x_sd, x_ed) = (0.17, 0.14);
    for k in 0..p.steps {
        let s = tl.t0 + k as f64 * tc;
        let f = plan.frame(s + 0.5 * td);
        assert!((hz(&f) - p.hip_height_min).abs() < TOL_KNOT);
        let f = plan.frame(s + 0.5 * (tc + td));
        assert!((hz(&f) - p.hip_height_max).abs() < TOL_KNOT);
        let stance = (k + 1) as f64 * ds;
        let h = plan.frame(s + td).hip(&hc(x_sd, x_ed));
        assert!(
            (h.pos.x - (stance - x_sd)).abs() < TOL_KNOT,
            "eq. 5 x_sd, step {k}"
        );
        let h = plan.frame(s + tc).hip(&hc(x_sd, x_ed));
        assert!(
            (h.pos.x - (stance + x_ed)).abs() < TOL_KNOT,
            "eq. 5 x_ed, step {k}"
        );
        assert!(h.pos.pitch == 0.0 && h.vel.pitch == 0.0 && h.acc.pitch == 0.0);
    }
    let last = tl.t0 + p.steps as f64 * tc + 0.5 * td;
    assert!((hz(&plan.frame(last)) - p.hip_height_min).abs() < TOL_KNOT);
    // At rest (zero speed and acceleration) at both ends, approached continuously.
    for t in [tl.t_a, tl.t_b] {
        for tt in [t - EPS, t, t + EPS] {
            let h = plan.frame(tt).hip(&hc(x_sd, x_ed));
            for v in [h.vel.x, h.vel.z, h.acc.x, h.acc.z] {
                assert!(v.abs() < TOL_JUMP[1], "hip not at rest near t = {t}: {v}");
            }
        }
    }
}

#[test]
fn hip_is_periodic_from_the_first_single_support() {
    let (_, p, plan) = setup();
    let tl = plan.timeline;
    let two = 2.0 * p.step_period;
    let (x_sd, x_ed) = (0.19, 0.15);
    // Periodicity up to the rounding amplified by the spline solve: 1e-9.
    let tol = 1e-9;
    let t1 = tl.t0 + p.double_support;
    let mut t = t1;
    while t + two <= tl.t0 + p.steps as f64 * p.step_period + 1e-12 {
        let a = plan.frame(t).hip(&hc(x_sd, x_ed));
        let c = plan.frame(t + two).hip(&hc(x_sd, x_ed));
        assert!(
            (c.pos.x - a.pos.x - 2.0 * p.step_length).abs() < tol,
            "t {t}"
        );
        assert!(
            (c.vel.x - a.vel.x).abs() < tol,
            "t {t}: {} vs {}",
            c.vel.x,
            a.vel.x
        );
        assert!((c.acc.x - a.acc.x).abs() < 1e3 * tol, "t {t}");
        t += 0.01;
    }
}

#[test]
fn phases_and_contacts() {
    use walkspec_zmp::FootContact::{Air, Flat, HeelPivot, ToePivot};
    // The paper's simultaneous pivots: rear toe and front heel over the whole T_d.
    let (_, p, plan) = setup_with(WalkParams::huang1999().paper_timing());
    let tl = plan.timeline;
    let (tc, td) = (p.step_period, p.double_support);
    let at = |t: f64| tl.contacts(t);
    assert_eq!(at(tl.t0 + 0.5 * td), ([ToePivot, Flat], Phase::Double));
    assert_eq!(
        at(tl.t0 + tc + 0.5 * td),
        ([HeelPivot, ToePivot], Phase::Double)
    );
    // In sequence (the default, T_f = T_d / 2): the front foot flattens, then the rear heel
    // lifts.
    let (_, p, plan) = setup();
    let tl = plan.timeline;
    let (tc, td) = (p.step_period, p.double_support);
    let tf = match p.heel_toe() {
        crate::HeelToe::Sequential { flat_time } => flat_time,
        crate::HeelToe::Simultaneous => unreachable!("the default is sequential"),
    };
    assert!((tf - 0.5 * td).abs() < 1e-15);
    let at = |t: f64| tl.contacts(t);
    assert_eq!(at(0.0), ([Flat, Flat], Phase::Stand));
    assert_eq!(at(tl.t0 + 0.5 * tf), ([Flat, Flat], Phase::Double));
    assert_eq!(
        at(tl.t0 + 0.5 * (tf + td)),
        ([ToePivot, Flat], Phase::Double)
    );
    assert_eq!(at(tl.t0 + 0.5 * tc), ([Air, Flat], Phase::SingleLeft));
    assert_eq!(
        at(tl.t0 + tc + 0.5 * tf),
        ([HeelPivot, Flat], Phase::Double)
    );
    assert_eq!(
        at(tl.t0 + tc + 0.5 * (tf + td)),
        ([Flat, ToePivot], Phase::Double)
    );
    assert_eq!(at(tl.t0 + 1.5 * tc), ([Flat, Air], Phase::SingleRight));
    assert_eq!(at(tl.t_f + 0.01), ([Flat, Flat], Phase::Stand));
    assert_eq!(Phase::SingleRight.name(), "single_r");
    assert_eq!(Phase::SingleLeft.name(), "single_l");
    assert_eq!(Phase::Double.name(), "double");
    assert_eq!(Phase::Stand.name(), "stand");
}

#[test]
fn reach_check_distance_matches_a_dense_scan() {
    use crate::feasible::min_max_distance;
    use crate::foot::still;
    // Dense scan at 1e-5 m steps: the scan's minimum is within (1e-5)^2 / (2 h) of the true
    // one for a crossing, or exactly at an ankle x (which the scan hits).
    for (r, l, z) in [
        ((0.0, 0.1), (0.5, 0.1), 0.8),
        ((0.0, 0.13), (0.5, 0.1), 0.75),
        ((0.2, 0.2), (0.25, 0.1), 0.8),
        ((0.3, 0.1), (0.3, 0.15), 0.7),
    ] {
        let (ra, la) = (still(r.0, r.1, 0.0), still(l.0, l.1, 0.0));
        let (d, _) = min_max_distance(z, &ra, &la);
        let mut scan = f64::INFINITY;
        let mut x = -0.5;
        while x <= 1.0 {
            let dr = (x - r.0).hypot(z - r.1);
            let dl = (x - l.0).hypot(z - l.1);
            scan = scan.min(dr.max(dl));
            x += 1e-5;
        }
        assert!(d <= scan + 1e-12 && scan - d < 1e-8, "{d} vs scan {scan}");
    }
}

#[test]
fn spline_conditions_are_met() {
    use crate::curve::{
        Condition, EndState, spline_with_conditions, spline_with_ends, third_derivative,
    };
    // Solved conditions hold to rounding of a 4x4 solve on unit responses: 1e-9.
    let tol = 1e-9;
    let s = spline_with_ends(
        &[0.0, 0.4, 1.0],
        &[0.0, 1.0, 0.5],
        EndState {
            slope: 0.3,
            curvature: -2.0,
        },
        EndState {
            slope: -0.1,
            curvature: 4.0,
        },
    )
    .unwrap();
    assert!((s.derivative(0.0) - 0.3).abs() < tol && (s.second_derivative(0.0) + 2.0).abs() < tol);
    assert!((s.derivative(1.0) + 0.1).abs() < tol && (s.second_derivative(1.0) - 4.0).abs() < tol);
    assert!((s.value(0.4) - 1.0).abs() < 1e-12);
    let c = |t: f64, t_ref: Option<f64>, order: u8, target: f64| Condition {
        t,
        t_ref,
        order,
        target,
    };
    let knots = [0.0, 0.3, 0.6, 1.0, 1.3, 1.6, 2.0, 2.3, 2.6, 3.0];
    let values = [0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 3.0, 0.0, 0.0, 4.0];
    let s = spline_with_conditions(
        &knots,
        &values,
        0.0,
        0.0,
        &[1, 2, 7, 8],
        &[
            c(0.0, None, 2, 0.0),
            c(1.0, Some(2.0), 1, 0.0),
            c(3.0, None, 3, 5.0),
            c(3.0, None, 2, 1.0),
        ],
    )
    .unwrap();
    assert!(s.second_derivative(0.0).abs() < tol);
    assert!((s.derivative(1.0) - s.derivative(2.0)).abs() < tol);
    assert!((third_derivative(&s, 3.0, true) - 5.0).abs() < tol);
    assert!((s.second_derivative(3.0) - 1.0).abs() < tol);
    assert!(s.derivative(0.0).abs() < 1e-12 && s.derivative(3.0).abs() < 1e-12);
    for (t, v) in knots
        .iter()
        .zip(values.iter())
        .filter(|(t, _)| ![0.3, 0.6, 2.3, 2.6].contains(*t))
    {
        assert!((s.value(*t) - v).abs() < 1e-12);
    }
}

#[test]
fn eval_fallback_pulls_an_unreachable_ankle_within_reach() {
    let (b, _, plan) = setup();
    let mut f = plan.frame(plan.timeline.t0 + 0.5);
    // Move the right ankle 0.9 m below the hip: beyond the 0.8 m leg.
    let hip = f.hip(&hc(0.18, 0.15));
    f.right.pos.x = hip.pos.x;
    f.right.pos.z = hip.pos.z - 0.9;
    assert!(f.kin(&b, &hc(0.18, 0.15)).is_err());
    let k = plan.kin_within_reach(&hip, &f.right, &f.left);
    assert!(
        k.q.iter()
            .chain(k.v.iter())
            .chain(k.a.iter())
            .all(|x| x.is_finite())
    );
    // The leg is then straight to within the 1e-6 m pull: knee bend ~ sqrt(8e-6 / 0.32).
    assert!(k.q[4] > 0.0 && k.q[4] < 0.01, "knee {}", k.q[4]);
}

/// The baked hip (the basis combined into one curve per coordinate) equals the basis
/// evaluation to rounding: the combined coefficients sum 13 terms of up to ~1 m, 1e-12.
#[test]
fn baked_hip_equals_the_basis() {
    for p in variants() {
        let (_, _, plan) = setup_with(p);
        let c = hc(0.18, 0.15);
        let hip = plan.bake(&c).unwrap();
        let end = plan.timeline.duration;
        for i in 0..=2000 {
            let t = -0.1 + (end + 0.2) * i as f64 / 2000.0;
            let f = plan.frame_without_points(t);
            let b = plan.body(&hip, t);
            let (want, got) = (comps(&f.hip(&c)), comps(&b.hip));
            for (w, g) in want.iter().flatten().zip(got.iter().flatten()) {
                assert!((w - g).abs() < TOL_KNOT, "t = {t}: {want:?} vs {got:?}");
            }
            assert_eq!(
                (b.right, b.left, b.contacts, b.phase),
                (f.right, f.left, f.contacts, f.phase)
            );
        }
    }
}

#[test]
fn singular_conditions_are_an_error() {
    use crate::GaitError;
    use crate::curve::{Condition, solve_checked, spline_with_conditions};
    use nalgebra::{DMatrix, DVector};
    // The same condition twice: the 2x2 system is exactly singular.
    let cond = Condition {
        t: 0.0,
        t_ref: None,
        order: 2,
        target: 0.0,
    };
    let e = spline_with_conditions(
        &[0.0, 0.3, 0.6, 1.0],
        &[0.0, 0.0, 0.0, 1.0],
        0.0,
        0.0,
        &[1, 2],
        &[cond, cond],
    )
    .unwrap_err();
    assert!(
        matches!(e, GaitError::SingularSystem { size: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().starts_with("singular 2x2 system"), "{e}");
    // Zero matrix, and a pivot at rounding level of the largest: refused.
    let b = DVector::from_vec(vec![1.0, 2.0]);
    assert!(solve_checked(DMatrix::zeros(2, 2), b.clone()).is_err());
    let near = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + f64::EPSILON]);
    assert!(solve_checked(near, b.clone()).is_err());
    // A regular system solves.
    let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
    let u = solve_checked(a, b).unwrap();
    assert!((u[0] - 0.2).abs() < 1e-15 && (u[1] - 0.6).abs() < 1e-15);
}

/// The searches' trig-free candidate evaluation (`quick_state`: leg chains, the ZMP from them;
/// `Evaluator::slp_state`, the transitions' SLP's, with its exact fallback) against the exact one (`frame_state`: leg IK, `link_states`, `zmp_x_from_states`) at every
/// frame of the walk for a grid of `(x_sd, x_ed)` reaching well outside the feasible box:
/// the same feasibility and the same reason when infeasible, the same joint accelerations bit
/// for bit, and the ZMP to rounding. The link pitches' sines and cosines differ by a few ulp
/// (sin/cos of the `atan2` angles against the legs' geometry); the ZMP sums seven links' terms
/// of ~600 N m over a vertical load of ~600 N: 1e-12 m is a thousand times the rounding,
/// relative to |ZMP| where a vanishing load (candidates far outside the box) sends it to
/// tens of metres.
#[test]
fn quick_state_and_slp_state_are_frame_state_to_rounding() {
    use crate::evaluator::{Evaluator, KneeBound, frame_state, quick_state};
    const TOL_ZMP: f64 = 1e-12;
    let (b, p, plan) = setup();
    let ev = Evaluator::new(&plan, &p);
    let min = p.search.min_knee_bend;
    let knee = KneeBound::new(min);
    let (mut feasible, mut infeasible) = (0, 0);
    for i in 0..=10 {
        for j in 0..=10 {
            let c = hc(-0.1 + 0.05 * i as f64, -0.1 + 0.05 * j as f64);
            for (n, f) in ev.frames.iter().enumerate() {
                // The transitions' SLP reads the same quick state (with the exact fallback).
                match (frame_state(&b, f, &c, min), ev.slp_state(n, &c)) {
                    (Ok((k, x)), Ok((xs, hip, [r, l]))) => {
                        let tol = TOL_ZMP * x.abs().max(1.0);
                        assert!((x - xs).abs() <= tol, "t = {}: zmp {x} vs {xs}", f.t);
                        assert_eq!(hip, f.hip(&c));
                        for (got, want) in r.iter().chain(&l).zip(&k.a[3..]) {
                            assert_eq!(got.to_bits(), want.to_bits(), "t = {}", f.t);
                        }
                    }
                    (Err(a), Err(q)) => same_reason(&a, &q, f.t),
                    (a, q) => panic!(
                        "t = {}: frame_state {:?} but slp_state {:?}",
                        f.t,
                        a.map(|r| r.1),
                        q.map(|r| r.0)
                    ),
                }
                match (frame_state(&b, f, &c, min), quick_state(&b, f, &c, &knee)) {
                    (Ok((k, x)), Ok((hip, legs, xq))) => {
                        feasible += 1;
                        let tol = TOL_ZMP * x.abs().max(1.0);
                        assert!((x - xq).abs() <= tol, "t = {}: zmp {x} vs {xq}", f.t);
                        let r = legs[0].joint_accel(hip.acc.pitch, f.right.acc.pitch);
                        let l = legs[1].joint_accel(hip.acc.pitch, f.left.acc.pitch);
                        for (got, want) in r.iter().chain(&l).zip(&k.a[3..]) {
                            assert_eq!(got.to_bits(), want.to_bits(), "t = {}", f.t);
                        }
                        assert_eq!(legs[0].knee_angle().to_bits(), k.q[4].to_bits());
                        assert_eq!(legs[1].knee_angle().to_bits(), k.q[7].to_bits());
                    }
                    (Err(a), Err(q)) => {
                        infeasible += 1;
                        same_reason(&a, &q, f.t);
                    }
                    (a, q) => panic!(
                        "t = {}: frame_state {:?} but quick_state {:?}",
                        f.t,
                        a.map(|r| r.1),
                        q.map(|r| r.2)
                    ),
                }
            }
        }
    }
    assert!(
        feasible > 1000 && infeasible > 1000,
        "{feasible} / {infeasible}"
    );
}

/// Two reasons equal word for word, their numbers (the vertical load of a ZMP failure) to
/// 1e-12 relative.
fn same_reason(a: &str, b: &str, t: f64) {
    let (wa, wb): (Vec<&str>, Vec<&str>) = (a.split(' ').collect(), b.split(' ').collect());
    assert_eq!(wa.len(), wb.len(), "t = {t}: {a} vs {b}");
    for (x, y) in wa.iter().zip(&wb) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) => assert!(
                (u - v).abs() <= 1e-12 * u.abs().max(1.0),
                "t = {t}: {a} vs {b}"
            ),
            _ => assert_eq!(x, y, "t = {t}: {a} vs {b}"),
        }
    }
}

/// The knee check without `atan2` decides as the exact one at its boundary: with the smallest
/// knee bend set to a candidate's knee angle exactly, one ulp above and one below.
#[test]
fn knee_bound_decides_as_the_angle_at_the_boundary() {
    use crate::evaluator::{Evaluator, KneeBound, frame_state, quick_state};
    let (b, p, plan) = setup();
    let ev = Evaluator::new(&plan, &p);
    let c = hc(0.18, 0.13);
    let mut checked = 0;
    for f in ev.frames.iter().step_by(37) {
        let (_, legs) = f.chains(&b, &c).expect("the default candidate is feasible");
        let knee = legs[0].knee_angle().min(legs[1].knee_angle());
        for min in [knee.next_down(), knee, knee.next_up()] {
            let exact = frame_state(&b, f, &c, min).map(|r| r.1);
            let quick = quick_state(&b, f, &c, &KneeBound::new(min)).map(|r| r.2);
            assert_eq!(exact.is_ok(), quick.is_ok(), "t = {}, min = {min}", f.t);
            assert_eq!(exact.err(), quick.err());
            checked += 1;
        }
        assert!(frame_state(&b, f, &c, knee.next_up()).is_err());
    }
    assert!(checked > 30);
}

/// `Evaluator::eval` (quick samples, exact ones only where the bound leaves the outcome open)
/// gives the outcome of evaluating every sample exactly in the same order, bit for bit: the
/// margin, `Below` or the same infeasibility and reason, for a grid of candidates inside and
/// outside the feasible box, against thresholds from none to just around each candidate's
/// own margin (where the exact fallback decides).
#[test]
fn eval_is_the_exact_evaluation_bit_for_bit() {
    eval_is_exact_for(WalkParams::huang1999());
}

/// The same with an inclined, swaying trunk (the quick path's trunk pitch comes from the hip
/// motion, not from zero).
#[test]
fn eval_is_the_exact_evaluation_bit_for_bit_with_a_leaning_trunk() {
    let mut p = WalkParams::huang1999();
    p.trunk_pitch = 0.12;
    p.trunk_sway = 0.04;
    eval_is_exact_for(p);
}

fn eval_is_exact_for(p: WalkParams) {
    use crate::evaluator::{Evaluator, Outcome, frame_state};
    use walkspec_zmp::signed_margin;
    let (b, p, plan) = setup_with(p);
    let mut ev = Evaluator::new(&plan, &p);
    let (ws, _) = plan.timeline.steady_window();
    ev.set_window(ws, ws + 2.0 * plan.timeline.tc);
    let min = p.search.min_knee_bend;
    let exact = |ev: &Evaluator<'_>, c: &crate::plan::HipCoefficients, threshold: f64| {
        let mut lo = f64::INFINITY;
        for i in ev.window.clone() {
            let f = &ev.frames[i];
            match frame_state(&b, f, c, min) {
                Ok((_, x)) => {
                    let m = signed_margin(x, ev.support[i]);
                    if m < threshold {
                        return Outcome::Below;
                    }
                    lo = lo.min(m);
                }
                Err(r) => return Outcome::Infeasible(f.t, r),
            }
        }
        Outcome::Margin(lo)
    };
    let (mut margins, mut below, mut infeasible) = (0, 0, 0);
    for i in 0..=12 {
        for j in 0..=12 {
            let c = hc(-0.1 + 0.04 * i as f64, -0.1 + 0.04 * j as f64);
            let full = exact(&ev, &c, f64::NEG_INFINITY);
            assert_eq!(ev.eval(&c, f64::NEG_INFINITY).0, full, "({i}, {j})");
            let Outcome::Margin(m) = full else {
                infeasible += 1;
                continue;
            };
            margins += 1;
            for t in [m - 1e-3, m - 1e-13, m, m + 1e-13, m + 1e-3] {
                let want = exact(&ev, &c, t);
                if want == Outcome::Below {
                    below += 1;
                }
                assert_eq!(ev.eval(&c, t).0, want, "({i}, {j}) threshold {t}");
            }
        }
    }
    assert!(
        margins > 20 && below > 20 && infeasible > 20,
        "{margins} {below} {infeasible}"
    );
}

/// The highest-hip search's steady bound builds only the steady cycle's frames: the same
/// result (best `(x_sd, x_ed)`, margin, candidate counts), bit for bit, as the plan's steady
/// search over the whole walk's frames (default walk, paper timing, foot slopes, more steps,
/// the hip raised); and a plan given that result is the plan that searched it.
#[test]
fn best_steady_over_its_window_is_the_whole_walks_bit_for_bit() {
    use crate::search::{best_steady, steady_over_the_whole_walk};
    let mut walks = vec![
        WalkParams::huang1999(),
        WalkParams::huang1999().paper_timing(),
    ];
    let mut sloped = WalkParams::huang1999();
    sloped.lift_off_slope = 0.35;
    sloped.landing_slope = 0.2;
    walks.push(sloped);
    let mut long = WalkParams::huang1999();
    long.steps = 9;
    walks.push(long);
    let mut high = WalkParams::huang1999();
    high.hip_height_min += 0.03;
    high.hip_height_max += 0.03;
    walks.push(high);
    let b = Biped::huang1999();
    for p in walks {
        let (_, p, plan) = setup_with(p);
        let window = best_steady(&plan, &p).unwrap();
        let whole = steady_over_the_whole_walk(&plan, &p).unwrap();
        let bits = |f: &crate::search::Found<2>| {
            (
                f.best.map(f64::to_bits),
                f.margin.to_bits(),
                f.tried,
                f.grid,
                f.infeasible,
            )
        };
        assert_eq!(bits(&window), bits(&whole));
        let (searched, found) = crate::pattern::plan_reusing(&b, &p, None).unwrap();
        assert_eq!(bits(&found), bits(&whole));
        let (given, _) = crate::pattern::plan_reusing(&b, &p, Some(window)).unwrap();
        assert_eq!(format!("{given:?}"), format!("{searched:?}"));
        assert_eq!(
            format!("{searched:?}"),
            format!("{:?}", crate::plan(&b, &p).unwrap())
        );
    }
}

/// A frame locates its time once for a basis of hip curves sharing a grid: the basis of every
/// walk here shares it, and the values are those of evaluating each curve, bit for bit, at
/// times across the walk, on its knots and joins, and beyond both ends (at rest).
#[test]
fn a_hip_basis_located_once_is_each_curve_evaluated_bit_for_bit() {
    let ron = |name: &str| {
        let path = format!(
            "{}/../../fixtures/walks/{name}.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        WalkParams::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    };
    let mut long = WalkParams::huang1999();
    long.steps = 11;
    let walks = [
        WalkParams::huang1999(),
        WalkParams::huang1999().paper_timing(),
        long,
        ron("stairs_up"),
        ron("ramp_10deg"),
    ];
    for p in walks {
        let (_, _, plan) = setup_with(p);
        assert_eq!(plan.shared_grid, [true, true]);
        let tl = &plan.timeline;
        let mut times: Vec<f64> = (0..=4000)
            .map(|k| tl.t_a - 0.5 + (tl.t_b - tl.t_a + 1.0) * k as f64 / 4000.0)
            .collect();
        for c in [&plan.hip_x[0], &plan.hip_z[0]] {
            times.extend(c.knots());
        }
        times.extend([tl.t_a, tl.t_b]);
        for &t in &times {
            let pairs = [
                (
                    plan.hip_basis_at(&plan.hip_x, true, t).to_vec(),
                    plan.hip_basis_at(&plan.hip_x, false, t).to_vec(),
                ),
                (
                    plan.hip_basis_at(&plan.hip_z, true, t).to_vec(),
                    plan.hip_basis_at(&plan.hip_z, false, t).to_vec(),
                ),
            ];
            for (once, each) in pairs {
                for (a, b) in once.iter().zip(&each) {
                    let bits = |x: &(f64, f64, f64)| [x.0, x.1, x.2].map(f64::to_bits);
                    assert_eq!(bits(a), bits(b), "t = {t}");
                }
            }
        }
    }
}

//! Forward kinematics: the zero pose by hand, the rotation sign convention, and every
//! analytic velocity and acceleration against central finite differences of positions.

// Index loops read like the maths here (the same index into several arrays and closures).
#![allow(clippy::needless_range_loop)]

use proptest::prelude::*;
use walkspec_model::{
    Biped, FootPoint, LinkState, NLINKS, NQ, PointState, Side, ankle_motion, center_of_mass,
    center_of_mass_state, foot_point, hip_motion, link_poses, link_states,
};

/// Exact-arithmetic checks (sums of a few products of decimal lengths): a few ulps of 1 m.
const TOL_EXACT: f64 = 1e-14;
/// Finite-difference step [s]. Derivatives are central differences with one Richardson step
/// (steps H and H/2), so truncation is O(H^4): about H^4/30 |x^(5)| (velocity) and
/// H^4/90 |x^(6)| (acceleration), under 1e-9 for pitch rates up to ~10 rad/s on 1 m arms;
/// the round-off of the second difference is ~16 eps |x| / H^2 ~ 4e-9. Both well below the
/// tolerance.
const H: f64 = 1e-3;
/// Tolerance on analytic vs finite-difference derivatives (see `H`): over 100x the estimates.
const TOL_FD: f64 = 1e-6;

fn robot() -> Biped {
    Biped::huang1999()
}

/// Standing: all joint angles zero, hip point at (0, 0.90).
fn zero_pose() -> [f64; NQ] {
    let mut q = [0.0; NQ];
    q[1] = 0.90;
    q
}

/// q(t) = q0 + v0 t + a0 t^2 / 2 plus a cubic term, so that v(t), a(t) vary along the path.
fn path(q0: &[f64; NQ], v0: &[f64; NQ], a0: &[f64; NQ], t: f64) -> [[f64; NQ]; 3] {
    let mut q = [0.0; NQ];
    let mut v = [0.0; NQ];
    let mut a = [0.0; NQ];
    for i in 0..NQ {
        let j = 0.3 * (i as f64 - 4.0); // a jerk, so the path is not just a parabola
        q[i] = q0[i] + v0[i] * t + 0.5 * a0[i] * t * t + j * t * t * t / 6.0;
        v[i] = v0[i] + a0[i] * t + 0.5 * j * t * t;
        a[i] = a0[i] + j * t;
    }
    [q, v, a]
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:.15}, want {want:.15}, |diff| {:.3e} > {tol:.1e}",
        (got - want).abs()
    );
}

/// Central first and second differences of a scalar function of t at 0, Richardson-extrapolated
/// from steps H and H/2.
fn fd(f: impl Fn(f64) -> f64) -> (f64, f64) {
    let f0 = f(0.0);
    let central = |h: f64| {
        let (fp, fm) = (f(h), f(-h));
        ((fp - fm) / (2.0 * h), (fp - 2.0 * f0 + fm) / (h * h))
    };
    let (d1a, d2a) = central(H);
    let (d1b, d2b) = central(0.5 * H);
    ((4.0 * d1b - d1a) / 3.0, (4.0 * d2b - d2a) / 3.0)
}

#[test]
fn zero_pose_hip_is_090_above_the_soles_heel_and_toe_on_the_ground() {
    let b = robot();
    let q = zero_pose();
    let z = [0.0; NQ];
    for side in [Side::Right, Side::Left] {
        let heel = foot_point(&b, &q, &z, &z, side, FootPoint::Heel);
        let toe = foot_point(&b, &q, &z, &z, side, FootPoint::Toe);
        assert_close("heel x", heel.pos[0], -0.10, TOL_EXACT);
        assert_close("heel z", heel.pos[1], 0.0, TOL_EXACT);
        assert_close("toe x", toe.pos[0], 0.13, TOL_EXACT);
        assert_close("toe z", toe.pos[1], 0.0, TOL_EXACT);
        assert_eq!(heel.vel, [0.0, 0.0]);
        let ankle = ankle_motion(&b, &q, &z, &z, side);
        assert_close("ankle x", ankle.pos.x, 0.0, TOL_EXACT);
        assert_close("ankle z", ankle.pos.z, 0.10, TOL_EXACT);
        assert_eq!(ankle.pos.pitch, 0.0);
    }
    assert_close("hip height", q[1] - 0.0, b.standing_hip_height(), TOL_EXACT);
    let links = link_poses(&b, &q);
    // Knee at 0.50 m, ankle at 0.10 m, legs straight down.
    let want_origin = [
        [0.0, 0.90],
        [0.0, 0.90],
        [0.0, 0.50],
        [0.0, 0.10],
        [0.0, 0.90],
        [0.0, 0.50],
        [0.0, 0.10],
    ];
    for (i, l) in links.iter().enumerate() {
        assert_close("origin x", l.origin[0], want_origin[i][0], TOL_EXACT);
        assert_close("origin z", l.origin[1], want_origin[i][1], TOL_EXACT);
        assert_eq!(l.pitch, 0.0);
    }
}

#[test]
fn zero_pose_center_of_mass_by_hand() {
    // Trunk 36 kg at z = 0.90 + 0.30; thighs 2 x 7.0 kg at 0.70; shins 2 x 3.7 kg at 0.30;
    // feet 2 x 1.3 kg at (0.015, 0.10 - 0.05). Total 60 kg.
    // x = 2 * 1.3 * 0.015 / 60 = 0.00065 m;
    // z = (36 * 1.2 + 14 * 0.7 + 7.4 * 0.3 + 2.6 * 0.05) / 60 = 55.35 / 60 = 0.9225 m.
    let com = center_of_mass(&robot(), &zero_pose());
    assert_close("com x", com[0], 0.00065, TOL_EXACT);
    assert_close("com z", com[1], 0.9225, TOL_EXACT);
}

#[test]
fn a_bent_pose_by_hand() {
    // Trunk pitched 0.1 rad, right hip 0.3, knee 0.6, ankle -0.2; left leg straight back 0.
    let b = robot();
    let mut q = zero_pose();
    q[0] = 0.25;
    q[2] = 0.1;
    q[3] = 0.3;
    q[4] = 0.6;
    q[5] = -0.2;
    let links = link_poses(&b, &q);
    let (t1, t2, t3) = (0.4_f64, 1.0_f64, 0.8_f64); // absolute pitches
    let knee = [0.25 - 0.4 * t1.sin(), 0.90 - 0.4 * t1.cos()];
    let ankle = [knee[0] - 0.4 * t2.sin(), knee[1] - 0.4 * t2.cos()];
    assert_close("knee x", links[2].origin[0], knee[0], TOL_EXACT);
    assert_close("knee z", links[2].origin[1], knee[1], TOL_EXACT);
    assert_close("ankle x", links[3].origin[0], ankle[0], TOL_EXACT);
    assert_close("ankle z", links[3].origin[1], ankle[1], TOL_EXACT);
    assert_close("foot pitch", links[3].pitch, t3, TOL_EXACT);
    // Toe (0.13, -0.10) in the foot frame: R(th) p = (c px + s pz, -s px + c pz).
    let toe = foot_point(&b, &q, &[0.0; NQ], &[0.0; NQ], Side::Right, FootPoint::Toe);
    let (s, c) = t3.sin_cos();
    assert_close(
        "toe x",
        toe.pos[0],
        ankle[0] + c * 0.13 - s * 0.10,
        TOL_EXACT,
    );
    assert_close(
        "toe z",
        toe.pos[1],
        ankle[1] - s * 0.13 - c * 0.10,
        TOL_EXACT,
    );
    // Trunk COM (0, 0.30) pitched forward by 0.1 rad moves forward: +z toward +x.
    assert_close(
        "trunk com x",
        links[0].com[0],
        0.25 + 0.3 * 0.1_f64.sin(),
        TOL_EXACT,
    );
    // A positive hip angle swings the leg backward: the knee is behind the hip.
    assert!(links[2].origin[0] < q[0]);
}

#[test]
fn rotation_rate_sign_convention() {
    // One thigh rotating at omega about +y, everything else at rest: the knee's velocity is
    // omega (rz, -rx) with r = knee - hip, as derived in the crate docs; check it against a
    // finite difference too.
    let b = robot();
    let mut q = zero_pose();
    q[3] = 0.4;
    let mut v = [0.0; NQ];
    v[3] = 1.5;
    let a = [0.0; NQ];
    let s = link_states(&b, &q, &v, &a);
    let r = [
        s[2].origin[0] - s[1].origin[0],
        s[2].origin[1] - s[1].origin[1],
    ];
    let knee_vel = ankle_free_knee_velocity(&b, &q, &v);
    assert_close("knee vx", knee_vel[0], 1.5 * r[1], 1e-12);
    assert_close("knee vz", knee_vel[1], -1.5 * r[0], 1e-12);
    // Knee below the hip (rz < 0) and omega > 0: the knee moves backward (-x).
    assert!(knee_vel[0] < 0.0);
}

/// Knee velocity by finite differences of the knee position under q + v t.
fn ankle_free_knee_velocity(b: &Biped, q: &[f64; NQ], v: &[f64; NQ]) -> [f64; 2] {
    let at = |t: f64, k: usize| {
        let mut qt = *q;
        for i in 0..NQ {
            qt[i] += v[i] * t;
        }
        link_poses(b, &qt)[2].origin[k]
    };
    [fd(|t| at(t, 0)).0, fd(|t| at(t, 1)).0]
}

fn check_point(what: &str, p: &PointState, pos: impl Fn(f64) -> [f64; 2]) {
    for k in 0..2 {
        let (d1, d2) = fd(|t| pos(t)[k]);
        assert_close(&format!("{what} vel[{k}]"), p.vel[k], d1, TOL_FD);
        assert_close(&format!("{what} acc[{k}]"), p.acc[k], d2, TOL_FD);
    }
}

fn check_states_against_fd(q0: [f64; NQ], v0: [f64; NQ], a0: [f64; NQ]) {
    let b = robot();
    let s: [LinkState; NLINKS] = link_states(&b, &q0, &v0, &a0);
    let poses = |t: f64| link_poses(&b, &path(&q0, &v0, &a0, t)[0]);
    for i in 0..NLINKS {
        let (w, al) = fd(|t| poses(t)[i].pitch);
        assert_close(&format!("link {i} pitch rate"), s[i].pitch_rate, w, TOL_FD);
        assert_close(&format!("link {i} pitch acc"), s[i].pitch_acc, al, TOL_FD);
        let p = PointState {
            pos: s[i].com,
            vel: s[i].com_vel,
            acc: s[i].com_acc,
        };
        check_point(&format!("link {i} com"), &p, |t| poses(t)[i].com);
        // The positions in link_states equal those of link_poses.
        assert_eq!(s[i].com, poses(0.0)[i].com);
        assert_eq!(s[i].origin, poses(0.0)[i].origin);
    }
    let com = center_of_mass_state(&b, &q0, &v0, &a0);
    check_point("robot com", &com, |t| {
        center_of_mass(&b, &path(&q0, &v0, &a0, t)[0])
    });
    for side in [Side::Right, Side::Left] {
        for fp in [FootPoint::Heel, FootPoint::Toe] {
            let p = foot_point(&b, &q0, &v0, &a0, side, fp);
            check_point(&format!("{side:?} {fp:?}"), &p, |t| {
                let z = [0.0; NQ];
                foot_point(&b, &path(&q0, &v0, &a0, t)[0], &z, &z, side, fp).pos
            });
        }
        let m = ankle_motion(&b, &q0, &v0, &a0, side);
        let pos = |t: f64| {
            let z = [0.0; NQ];
            let m = ankle_motion(&b, &path(&q0, &v0, &a0, t)[0], &z, &z, side);
            [m.pos.x, m.pos.z, m.pos.pitch]
        };
        let got = [
            [m.vel.x, m.acc.x],
            [m.vel.z, m.acc.z],
            [m.vel.pitch, m.acc.pitch],
        ];
        for k in 0..3 {
            let (d1, d2) = fd(|t| pos(t)[k]);
            assert_close(&format!("{side:?} ankle vel[{k}]"), got[k][0], d1, TOL_FD);
            assert_close(&format!("{side:?} ankle acc[{k}]"), got[k][1], d2, TOL_FD);
        }
    }
}

#[test]
fn link_states_derivatives_match_finite_differences_walking_like_state() {
    let q = [0.1, 0.86, 0.05, -0.3, 0.4, -0.1, 0.25, 0.6, -0.35];
    let v = [0.6, -0.05, 0.2, 1.5, -2.0, 0.8, -1.2, 2.5, -1.0];
    let a = [0.5, 1.0, -0.7, 3.0, -4.0, 2.0, -5.0, 6.0, 1.5];
    check_states_against_fd(q, v, a);
}

#[test]
fn hip_motion_copies_the_base_coordinates() {
    let q = [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let v = [4.0, 5.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let a = [7.0, 8.0, 9.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let m = hip_motion(&q, &v, &a);
    assert_eq!([m.pos.x, m.pos.z, m.pos.pitch], [1.0, 2.0, 3.0]);
    assert_eq!([m.vel.x, m.vel.z, m.vel.pitch], [4.0, 5.0, 6.0]);
    assert_eq!([m.acc.x, m.acc.z, m.acc.pitch], [7.0, 8.0, 9.0]);
}

#[test]
fn link_poses_has_zero_rates() {
    let q = [0.1, 0.86, 0.05, -0.3, 0.4, -0.1, 0.25, 0.6, -0.35];
    for l in link_poses(&robot(), &q) {
        assert_eq!(l.com_vel, [0.0, 0.0]);
        assert_eq!(l.com_acc, [0.0, 0.0]);
        assert_eq!((l.pitch_rate, l.pitch_acc), (0.0, 0.0));
    }
}

fn arr9(lo: f64, hi: f64) -> impl Strategy<Value = [f64; NQ]> {
    proptest::array::uniform9(lo..hi)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn link_states_derivatives_match_finite_differences_random(
        q in arr9(-1.5, 1.5), v in arr9(-3.0, 3.0), a in arr9(-5.0, 5.0)
    ) {
        check_states_against_fd(q, v, a);
    }
}

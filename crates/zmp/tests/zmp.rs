//! Checks of the ZMP against independent computations, the support intervals by hand and
//! the margin's sign.

use walkspec_model::{Biped, Motion2, NQ, Pose2, center_of_mass, link_states, whole_body_ik};
use walkspec_zmp::{
    FootContact, MarginReport, SupportRule, ZmpError, signed_margin, support_interval, zmp_x,
};

/// Exact arithmetic identities (same formula reordered) hold to rounding: 1e-12 m.
const TOL_EXACT: f64 = 1e-12;
/// Central differences with step 1e-5 s of momenta of order 10-100 N s: truncation
/// ~h^2 |d3/dt3| ~ 1e-8 and rounding ~1e-16 * 100 / 1e-5 ~ 1e-9 relative; divided by a
/// vertical load of ~600 N the ZMP error stays far below 1e-7 m.
const TOL_MOMENTUM: f64 = 1e-7;

fn robot() -> Biped {
    Biped::huang1999()
}

fn standing(b: &Biped) -> [f64; NQ] {
    let mut q = [0.0; NQ];
    q[1] = b.standing_hip_height();
    q
}

/// A smooth, non-trivial whole-body motion: every coordinate a sum of sinusoids.
fn motion(t: f64) -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
    let base = [0.1, 0.85, 0.05, -0.2, 0.4, -0.2, 0.3, 0.2, -0.1];
    let amp = [0.05, 0.02, 0.1, 0.3, 0.25, 0.2, 0.35, 0.3, 0.15];
    let w = [3.0, 7.0, 5.0, 4.0, 6.5, 8.0, 3.5, 5.5, 9.0];
    let ph = [0.0, 0.3, 1.0, 0.5, 2.0, 1.5, 0.7, 0.2, 2.5];
    let mut q = [0.0; NQ];
    let mut v = [0.0; NQ];
    let mut a = [0.0; NQ];
    for i in 0..NQ {
        let arg = w[i] * t + ph[i];
        q[i] = base[i] + amp[i] * arg.sin();
        v[i] = amp[i] * w[i] * arg.cos();
        a[i] = -amp[i] * w[i] * w[i] * arg.sin();
    }
    (q, v, a)
}

/// Linear momentum (x, z) [N s] and angular momentum about the world origin [N m s].
fn momenta(b: &Biped, q: &[f64; NQ], v: &[f64; NQ]) -> ([f64; 2], f64) {
    let zero = [0.0; NQ];
    let links = link_states(b, q, v, &zero);
    let m = walkspec_zmp::link_masses(b);
    let inertia = [
        b.trunk.inertia,
        b.thigh.inertia,
        b.shin.inertia,
        b.foot.inertia,
        b.thigh.inertia,
        b.shin.inertia,
        b.foot.inertia,
    ];
    let mut p = [0.0; 2];
    let mut l = 0.0;
    for i in 0..7 {
        let s = &links[i];
        p[0] += m[i] * s.com_vel[0];
        p[1] += m[i] * s.com_vel[1];
        // (r x m v)_y = r_z (m v_x) - r_x (m v_z), plus the spin I w.
        l += m[i] * (s.com[1] * s.com_vel[0] - s.com[0] * s.com_vel[1]) + inertia[i] * s.pitch_rate;
    }
    (p, l)
}

/// The ZMP from Newton-Euler on the whole robot: ground reaction = momentum rate minus
/// gravity, its moment about the origin = angular momentum rate minus gravity's moment;
/// the reaction acts at (p, h) with zero moment there. Rates by central differences of the
/// momenta computed from link_states positions and velocities only (no accelerations).
fn zmp_from_momentum(b: &Biped, t: f64, h: f64) -> f64 {
    let dt = 1e-5;
    let (qp, vp, _) = motion(t + dt);
    let (qm, vm, _) = motion(t - dt);
    let (pp, lp) = momenta(b, &qp, &vp);
    let (pm, lm) = momenta(b, &qm, &vm);
    let dp = [(pp[0] - pm[0]) / (2.0 * dt), (pp[1] - pm[1]) / (2.0 * dt)];
    let dl = (lp - lm) / (2.0 * dt);
    let (q, _, _) = motion(t);
    let zero = [0.0; NQ];
    let links = link_states(b, &q, &zero, &zero);
    let m = walkspec_zmp::link_masses(b);
    let mtot: f64 = m.iter().sum();
    let g = b.gravity;
    let fx = dp[0];
    let fz = dp[1] + mtot * g;
    // Gravity's moment about the origin: sum (r x (0, -m g))_y = sum m g x.
    let grav: f64 = (0..7).map(|i| m[i] * g * links[i].com[0]).sum();
    let moment_grf = dl - grav;
    // Moment of F applied at (p, h): h F_x - p F_z.
    (h * fx - moment_grf) / fz
}

#[test]
fn static_pose_zmp_is_com_x() {
    let b = robot();
    let zero = [0.0; NQ];
    for t in [0.0, 0.3, 1.1, 2.7] {
        let (q, _, _) = motion(t);
        let com = center_of_mass(&b, &q);
        let x = zmp_x(&b, &q, &zero, &zero, 0.0).unwrap();
        assert!((x - com[0]).abs() < TOL_EXACT, "t {t}: {x} vs {}", com[0]);
        // The ground height does not matter without accelerations.
        let x2 = zmp_x(&b, &q, &zero, &zero, 0.37).unwrap();
        assert!((x2 - com[0]).abs() < TOL_EXACT);
    }
}

#[test]
fn zmp_matches_momentum_rates() {
    let b = robot();
    let mut worst: f64 = 0.0;
    for k in 0..40 {
        let t = 0.05 * k as f64;
        for h in [0.0, 0.05] {
            let (q, v, a) = motion(t);
            let x = zmp_x(&b, &q, &v, &a, h).unwrap();
            let reference = zmp_from_momentum(&b, t, h);
            worst = worst.max((x - reference).abs());
        }
    }
    assert!(worst < TOL_MOMENTUM, "worst ZMP difference {worst} m");
}

#[test]
fn inertia_term_sign_with_a_single_spinning_link() {
    // A robot whose trunk COM sits on the hip point; the hip is fixed and the legs are kept
    // still in the world (hip angles = -phi_b), so the only motion is the trunk spinning
    // about its own COM with angular acceleration alpha. The ground must supply the moment
    // I alpha about +y: the ZMP shifts by -I alpha / (M g) (backward for alpha > 0).
    let mut b = robot();
    b.trunk.com = [0.0, 0.0];
    let mut q = standing(&b);
    let mut v = [0.0; NQ];
    let mut a = [0.0; NQ];
    let (phi, omega, alpha) = (0.2, 0.0, 3.0);
    q[2] = phi;
    q[3] = -phi;
    q[6] = -phi;
    v[2] = omega;
    v[3] = -omega;
    v[6] = -omega;
    a[2] = alpha;
    a[3] = -alpha;
    a[6] = -alpha;
    let com = center_of_mass(&b, &q);
    let x = zmp_x(&b, &q, &v, &a, 0.0).unwrap();
    let expected = com[0] - b.trunk.inertia * alpha / (b.total_mass() * b.gravity);
    assert!((x - expected).abs() < TOL_EXACT, "{x} vs {expected}");
    assert!(x < com[0]);
}

#[test]
fn no_vertical_load_is_an_error() {
    let b = robot();
    let q = standing(&b);
    let v = [0.0; NQ];
    let mut a = [0.0; NQ];
    a[1] = -2.0 * b.gravity;
    match zmp_x(&b, &q, &v, &a, 0.0) {
        Err(ZmpError::NoVerticalLoad { vertical_force }) => {
            assert!((vertical_force + b.total_mass() * b.gravity).abs() < 1e-9)
        }
        other => panic!("expected NoVerticalLoad, got {other:?}"),
    }
    let msg = zmp_x(&b, &q, &v, &a, 0.0).unwrap_err().to_string();
    assert!(msg.contains("must be > 0"), "{msg}");
    assert!(matches!(
        zmp_x(&b, &q, &v, &[0.0; NQ], f64::NAN),
        Err(ZmpError::NonFinite { .. })
    ));
}

fn still(x: f64, z: f64, pitch: f64) -> Motion2 {
    Motion2 {
        pos: Pose2 { x, z, pitch },
        ..Motion2::default()
    }
}

/// Pose with the hip at (xh, zh) and ankles placed as given (x, z, pitch).
fn pose(b: &Biped, xh: f64, zh: f64, r: (f64, f64, f64), l: (f64, f64, f64)) -> [f64; NQ] {
    whole_body_ik(
        b,
        &still(xh, zh, 0.0),
        &still(r.0, r.1, r.2),
        &still(l.0, l.1, l.2),
    )
    .unwrap()
    .0
}

fn check_interval(got: Option<(f64, f64)>, lo: f64, hi: f64) {
    let (a, c) = got.expect("an interval");
    assert!(
        (a - lo).abs() < TOL_EXACT && (c - hi).abs() < TOL_EXACT,
        "({a}, {c}) vs ({lo}, {hi})"
    );
}

#[test]
fn support_intervals_by_hand() {
    let b = robot();
    let (lab, laf, lan) = (0.10, 0.13, 0.10);
    use FootContact::{Air, Flat, HeelPivot, ToePivot};
    // Standing, feet together under the hip at x = 0.2.
    let mut q = standing(&b);
    q[0] = 0.2;
    for rule in [SupportRule::SoleHull, SupportRule::PivotAware] {
        check_interval(
            support_interval(&b, &q, [Flat, Flat], rule),
            0.2 - lab,
            0.2 + laf,
        );
        check_interval(
            support_interval(&b, &q, [Flat, Air], rule),
            0.2 - lab,
            0.2 + laf,
        );
        assert!(support_interval(&b, &q, [Air, Air], rule).is_none());
    }
    // Feet apart: right ankle at 0, left at 0.5, both flat.
    let q = pose(&b, 0.25, 0.8, (0.0, lan, 0.0), (0.5, lan, 0.0));
    for rule in [SupportRule::SoleHull, SupportRule::PivotAware] {
        check_interval(
            support_interval(&b, &q, [Flat, Flat], rule),
            -lab,
            0.5 + laf,
        );
        check_interval(
            support_interval(&b, &q, [Air, Flat], rule),
            0.5 - lab,
            0.5 + laf,
        );
        check_interval(support_interval(&b, &q, [Flat, Air], rule), -lab, laf);
    }
    // Rear (right) foot pivoting on its toe at x = laf, front (left) foot on its heel at 0.6 - lab.
    let qb: f64 = 0.3;
    let qf: f64 = 0.2;
    let r = (
        laf * (1.0 - qb.cos()) + lan * qb.sin(),
        lan * qb.cos() + laf * qb.sin(),
        qb,
    );
    let l = (
        0.6 - lab * (1.0 - qf.cos()) - lan * qf.sin(),
        lan * qf.cos() + lab * qf.sin(),
        -qf,
    );
    let q = pose(&b, 0.3, 0.8, r, l);
    // Sole hull: rear foot's heel (raised, its x) to the front foot's toe (raised, its x).
    let rear_heel = r.0 - lab * qb.cos() - lan * qb.sin();
    let front_toe = l.0 + laf * qf.cos() + lan * qf.sin();
    check_interval(
        support_interval(&b, &q, [ToePivot, HeelPivot], SupportRule::SoleHull),
        rear_heel,
        front_toe,
    );
    // Pivot-aware: only the touching points, [rear toe, front heel].
    check_interval(
        support_interval(&b, &q, [ToePivot, HeelPivot], SupportRule::PivotAware),
        laf,
        0.6 - lab,
    );
    // One pivot point alone is a degenerate interval.
    check_interval(
        support_interval(&b, &q, [ToePivot, Air], SupportRule::PivotAware),
        laf,
        laf,
    );
}

#[test]
fn margin_sign_and_report() {
    assert_eq!(signed_margin(0.05, (0.0, 0.2)), 0.05);
    assert_eq!(signed_margin(0.15, (0.0, 0.2)), 0.05000000000000002);
    assert!(signed_margin(-0.01, (0.0, 0.2)) < 0.0);
    assert!(signed_margin(0.25, (0.0, 0.2)) < 0.0);
    assert_eq!(signed_margin(0.2, (0.0, 0.2)), 0.0);
    assert_eq!(signed_margin(0.1, None), f64::NEG_INFINITY);
    use FootContact::{Air, Flat, ToePivot};
    let r = MarginReport::from_samples([
        (0.0, 0.08, [Flat, Flat]),
        (0.1, 0.03, [Flat, Air]),
        (0.2, 0.05, [ToePivot, Flat]),
        (0.3, 0.04, [Air, Flat]),
    ]);
    assert_eq!(r.overall, 0.03);
    assert_eq!(r.time_of_min, 0.1);
    assert_eq!(r.single, 0.03);
    assert_eq!(r.double, 0.05);
    assert_eq!(r.samples, 4);
    let e = MarginReport::new();
    assert_eq!(e.single, f64::INFINITY);
}

#[test]
fn error_is_send_sync_static() {
    fn check<T: Send + Sync + 'static + std::error::Error>() {}
    check::<ZmpError>();
}

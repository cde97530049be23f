//! Leg inverse kinematics: FK(IK(x)) = x, IK(FK(q)) = q with speeds and accelerations,
//! analytic derivatives against finite differences of IK along smooth paths, the knee's
//! sign, and every error (unreachable, singular, non-finite).

use proptest::prelude::*;
use walkspec_model::{
    Biped, LegJoints, ModelError, Motion2, NQ, Pose2, Side, ankle_motion, hip_motion, leg_chain,
    leg_ik, link_states, whole_body_ik,
};

/// Round trips FK(IK(x)) and IK(FK(q)): a few dozen flops of O(1) numbers, each within an
/// ulp, amplified at most 1/sin(knee) <= 20 by the knee's law of cosines for knee >= 0.05:
/// well under 1e-12.
const TOL_IDENTITY: f64 = 1e-12;
/// Joint speeds and accelerations recovered from FK's (relative): the 2x2 solve amplifies
/// round-off by the Jacobian's condition number (<= 2/knee ~ 40 here), ~1e-14 in all.
const TOL_RATES: f64 = 1e-10;
/// Finite-difference step [s] (central differences with one Richardson step, steps H and
/// H/2: O(H^4) truncation, ~1e-10 for these paths; round-off of the second difference
/// ~16 eps / H^2 ~ 4e-9 rad/s^2).
const H: f64 = 1e-3;
/// Analytic vs finite-difference IK derivatives: 100x the error estimates above.
const TOL_FD: f64 = 1e-6;

fn robot() -> Biped {
    Biped::huang1999()
}

fn pose(x: f64, z: f64, pitch: f64) -> Motion2 {
    Motion2 {
        pos: Pose2 { x, z, pitch },
        ..Motion2::default()
    }
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:.15}, want {want:.15}, |diff| {:.3e} > {tol:.1e}",
        (got - want).abs()
    );
}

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

/// Checks IK(FK(q, v, a)) = (q, v, a) for both legs and FK(IK(x)) = x.
fn round_trip(q: [f64; NQ], v: [f64; NQ], a: [f64; NQ]) {
    let b = robot();
    let hip = hip_motion(&q, &v, &a);
    let right = ankle_motion(&b, &q, &v, &a, Side::Right);
    let left = ankle_motion(&b, &q, &v, &a, Side::Left);
    let (q2, v2, a2) = whole_body_ik(&b, &hip, &right, &left).expect("reachable, bent knees");
    for i in 0..NQ {
        assert_close(&format!("q[{i}]"), q2[i], q[i], TOL_IDENTITY);
        let sv = 1.0 + v[i].abs();
        assert_close(&format!("v[{i}]"), v2[i], v[i], TOL_RATES * sv);
        let sa = 1.0 + a[i].abs() + v.iter().map(|x| x * x).sum::<f64>();
        assert_close(&format!("a[{i}]"), a2[i], a[i], TOL_RATES * sa);
    }
    for (side, target) in [(Side::Right, right), (Side::Left, left)] {
        let m = ankle_motion(&b, &q2, &v2, &a2, side);
        assert_close("ankle x", m.pos.x, target.pos.x, TOL_IDENTITY);
        assert_close("ankle z", m.pos.z, target.pos.z, TOL_IDENTITY);
        assert_close("foot pitch", m.pos.pitch, target.pos.pitch, TOL_IDENTITY);
    }
}

#[test]
fn a_walking_like_pose_round_trips() {
    round_trip(
        [0.1, 0.86, 0.05, -0.3, 0.4, -0.1, 0.25, 0.6, -0.35],
        [0.6, -0.05, 0.2, 1.5, -2.0, 0.8, -1.2, 2.5, -1.0],
        [0.5, 1.0, -0.7, 3.0, -4.0, 2.0, -5.0, 6.0, 1.5],
    );
}

#[test]
fn standing_with_bent_knees_by_hand() {
    // Hip straight above the ankle at distance d: knee = acos((d^2 - 2 l^2) / (2 l^2)),
    // thigh forward by half the knee angle (hip = -knee/2), ankle = -knee/2.
    let b = robot();
    let d: f64 = 0.75;
    let hip = pose(0.3, 0.85, 0.0);
    let ankle = pose(0.3, 0.85 - d, 0.0);
    let j = leg_ik(&b, &hip, &ankle).unwrap();
    let knee = ((d * d - 2.0 * 0.16) / (2.0 * 0.16)).acos();
    assert_close("knee", j.angle[1], knee, TOL_IDENTITY);
    assert_close("hip", j.angle[0], -0.5 * knee, TOL_IDENTITY);
    assert_close("ankle", j.angle[2], -0.5 * knee, TOL_IDENTITY);
    assert_eq!(j.speed, [0.0; 3]);
    assert_eq!(j.accel, [0.0; 3]);
    // The hip rises straight up at 0.1 m/s: the thigh turns backward (hip speed > 0), the
    // knee straightens (knee speed < 0).
    let mut hip_up = hip;
    hip_up.vel.z = 0.1;
    let j = leg_ik(&b, &hip_up, &ankle).unwrap();
    assert!(j.speed[0] > 0.0 && j.speed[1] < 0.0, "{j:?}");
    // d (knee)/dt = -d d / (l^2 sin knee) for equal links: d = 2 l cos(knee/2).
    assert_close(
        "knee speed",
        j.speed[1],
        -0.1 * d / (0.16 * knee.sin()),
        1e-12,
    );
}

#[test]
fn trunk_pitch_shifts_the_hip_angle_only() {
    let b = robot();
    let ankle = pose(0.05, 0.1, 0.0);
    let upright = leg_ik(&b, &pose(0.0, 0.85, 0.0), &ankle).unwrap();
    let pitched = leg_ik(&b, &pose(0.0, 0.85, 0.2), &ankle).unwrap();
    assert_close(
        "hip",
        pitched.angle[0],
        upright.angle[0] - 0.2,
        TOL_IDENTITY,
    );
    assert_close("knee", pitched.angle[1], upright.angle[1], TOL_IDENTITY);
    assert_close("ankle", pitched.angle[2], upright.angle[2], TOL_IDENTITY);
}

/// A smooth hip and ankle path with derivatives, evaluated at time t [s].
fn smooth_path(t: f64) -> (Motion2, Motion2) {
    let w = 7.0; // [rad/s], a fast step cycle
    let m = |p: [f64; 3], amp: [f64; 3], ph: [f64; 3]| {
        let f = |k: usize, d: u32| {
            let arg = w * t + ph[k];
            let amp = amp[k];
            match d {
                0 => p[k] + amp * arg.sin(),
                1 => amp * w * arg.cos(),
                _ => -amp * w * w * arg.sin(),
            }
        };
        Motion2 {
            pos: Pose2 {
                x: f(0, 0),
                z: f(1, 0),
                pitch: f(2, 0),
            },
            vel: Pose2 {
                x: f(0, 1),
                z: f(1, 1),
                pitch: f(2, 1),
            },
            acc: Pose2 {
                x: f(0, 2),
                z: f(1, 2),
                pitch: f(2, 2),
            },
        }
    };
    let hip = m([0.3, 0.84, 0.05], [0.1, 0.02, 0.05], [0.0, 0.5, 1.0]);
    let ankle = m([0.3, 0.13, 0.1], [0.2, 0.05, 0.3], [1.3, 2.0, 0.7]);
    (hip, ankle)
}

#[test]
fn ik_rates_match_finite_differences_of_ik_along_a_path() {
    let b = robot();
    for k in 0..40 {
        let t0 = 0.023 * k as f64;
        let ik = |t: f64| {
            let (h, a) = smooth_path(t0 + t);
            leg_ik(&b, &h, &a).unwrap()
        };
        let j: LegJoints = ik(0.0);
        for i in 0..3 {
            let (d1, d2) = fd(|t| ik(t).angle[i]);
            assert_close(&format!("t={t0} speed[{i}]"), j.speed[i], d1, TOL_FD);
            assert_close(&format!("t={t0} accel[{i}]"), j.accel[i], d2, TOL_FD);
        }
    }
}

#[test]
fn unreachable_target_names_distance_and_leg_length() {
    let b = robot();
    let err = leg_ik(&b, &pose(0.0, 0.9, 0.0), &pose(0.3, 0.0, 0.0)).unwrap_err();
    let msg = err.to_string();
    let d = (0.3f64 * 0.3 + 0.9 * 0.9).sqrt();
    assert!(
        matches!(err, ModelError::Unreachable { side: "leg", distance, max_reach, .. }
            if (distance - d).abs() < 1e-15 && max_reach == 0.8),
        "{err:?}"
    );
    assert!(msg.contains(&format!("{d:.6}")), "{msg}");
    assert!(msg.contains("0.800000"), "{msg}");
    assert!(msg.contains("leg"), "{msg}");
    // whole_body_ik says which leg.
    let hip = pose(0.0, 0.85, 0.0);
    let ok = pose(0.0, 0.1, 0.0);
    let far = pose(0.0, -0.5, 0.0);
    let e = whole_body_ik(&b, &hip, &ok, &far).unwrap_err();
    assert!(
        matches!(e, ModelError::Unreachable { side: "left", .. }),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("left leg"), "{e}");
    let e = whole_body_ik(&b, &hip, &far, &ok).unwrap_err();
    assert!(
        matches!(e, ModelError::Unreachable { side: "right", .. }),
        "{e:?}"
    );
}

#[test]
fn too_short_is_unreachable_when_thigh_and_shin_differ() {
    let mut b = robot();
    b.shin.length = 0.30; // shortest reach 0.10 m
    let e = leg_ik(&b, &pose(0.0, 0.9, 0.0), &pose(0.0, 0.85, 0.0)).unwrap_err();
    assert!(
        matches!(e, ModelError::Unreachable { min_reach, .. } if (min_reach - 0.1).abs() < 1e-15),
        "{e:?}"
    );
    // Just inside, still bent enough: fine, and FK gives back the target.
    let j = leg_ik(&b, &pose(0.0, 0.9, 0.0), &pose(0.0, 0.75, 0.0)).unwrap();
    assert!(j.angle[1] > 2.0);
}

#[test]
fn stretched_leg_is_singular_and_just_beyond_is_unreachable() {
    let b = robot();
    let hip = pose(0.0, 0.9, 0.0);
    // Exactly stretched (the zero pose): angles exist, speeds do not.
    let e = leg_ik(&b, &hip, &pose(0.0, 0.1, 0.0)).unwrap_err();
    assert!(
        matches!(e, ModelError::Singular { distance } if distance == 0.8),
        "{e:?}"
    );
    assert!(e.to_string().contains("0.800000000000"), "{e}");
    // Within the 1e-12 m band either side: still singular, not unreachable.
    for dz in [-0.5e-12, 0.5e-12] {
        let e = leg_ik(&b, &hip, &pose(0.0, 0.1 - dz, 0.0)).unwrap_err();
        assert!(matches!(e, ModelError::Singular { .. }), "{dz}: {e:?}");
    }
    // Beyond the band: unreachable.
    let e = leg_ik(&b, &hip, &pose(0.0, 0.1 - 1e-11, 0.0)).unwrap_err();
    assert!(matches!(e, ModelError::Unreachable { .. }), "{e:?}");
    // Ill-conditioned, knee ~1e-5 rad (d = 0.8 cos(5e-6)): singular. Knee 1e-3 rad: fine.
    let d = 0.8 * (0.5e-5f64).cos();
    let e = leg_ik(&b, &hip, &pose(0.0, 0.9 - d, 0.0)).unwrap_err();
    assert!(matches!(e, ModelError::Singular { .. }), "{e:?}");
    let d = 0.8 * (0.5e-3f64).cos();
    let j = leg_ik(&b, &hip, &pose(0.0, 0.9 - d, 0.0)).unwrap();
    assert_close("knee", j.angle[1], 1e-3, 1e-9);
}

#[test]
fn folded_leg_is_singular() {
    let b = robot();
    let e = leg_ik(&b, &pose(0.0, 0.9, 0.0), &pose(0.0, 0.9, 0.0)).unwrap_err();
    assert!(
        matches!(e, ModelError::Singular { distance } if distance == 0.0),
        "{e:?}"
    );
}

#[test]
fn non_finite_inputs_are_named() {
    let b = robot();
    let hip = pose(0.0, 0.85, 0.0);
    let ankle = pose(0.0, 0.1, 0.0);
    let mut h = hip;
    h.vel.z = f64::NAN;
    assert_eq!(
        leg_ik(&b, &h, &ankle),
        Err(ModelError::NonFinite { what: "hip.vel.z" })
    );
    let mut a = ankle;
    a.acc.pitch = f64::INFINITY;
    assert_eq!(
        leg_ik(&b, &hip, &a),
        Err(ModelError::NonFinite {
            what: "ankle.acc.pitch"
        })
    );
    let e = whole_body_ik(&b, &hip, &ankle, &a).unwrap_err();
    assert_eq!(e.to_string(), "non-finite input: left_ankle.acc.pitch");
    let mut a = ankle;
    a.pos.x = f64::NEG_INFINITY;
    let e = whole_body_ik(&b, &hip, &a, &ankle).unwrap_err();
    assert_eq!(
        e,
        ModelError::NonFinite {
            what: "right_ankle.pos.x"
        }
    );
}

fn arr9(lo: [f64; NQ], hi: [f64; NQ]) -> impl Strategy<Value = [f64; NQ]> {
    let s: Vec<_> = (0..NQ).map(|i| lo[i]..hi[i]).collect();
    s.prop_map(|v| {
        let mut a = [0.0; NQ];
        a.copy_from_slice(&v);
        a
    })
}

/// `leg_chain` is `leg_ik` without its two `atan2`: the same errors for the same inputs, its
/// knee angle and joint accelerations bit for bit, and link pitches whose sines and cosines
/// are those of the absolute angles `leg_ik` gives, with the absolute rates `leg_ik`'s speeds
/// summed.
fn check_chain_against_ik(hip: &Motion2, ankle: &Motion2) -> Result<(), TestCaseError> {
    // The absolute angles summed from `leg_ik`'s (trunk pitch up to 3 rad, hip angle and knee
    // up to pi: sums up to ~7 rad, half an ulp 4.4e-16 each of two additions) plus the ulp of
    // `atan2`, `sin` and the chain's own products: 4e-15.
    const TOL_SC: f64 = 4e-15;
    let b = robot();
    match (leg_ik(&b, hip, ankle), leg_chain(&b, hip, ankle)) {
        (Ok(j), Ok(ch)) => {
            prop_assert_eq!(ch.knee_angle().to_bits(), j.angle[1].to_bits());
            let acc = ch.joint_accel(hip.acc.pitch, ankle.acc.pitch);
            for (k, (got, want)) in acc.iter().zip(&j.accel).enumerate() {
                prop_assert_eq!(got.to_bits(), want.to_bits(), "accel {}", k);
            }
            let th1 = hip.pos.pitch + j.angle[0];
            let th2 = th1 + j.angle[1];
            for (what, (s, c), th) in [("thigh", ch.thigh, th1), ("shin", ch.shin, th2)] {
                prop_assert!(
                    (s - th.sin()).abs() <= TOL_SC,
                    "{} sin {} vs {}",
                    what,
                    s,
                    th.sin()
                );
                prop_assert!(
                    (c - th.cos()).abs() <= TOL_SC,
                    "{} cos {} vs {}",
                    what,
                    c,
                    th.cos()
                );
            }
            let w1 = hip.vel.pitch + j.speed[0];
            let w2 = w1 + j.speed[1];
            prop_assert!((ch.rate[0] - w1).abs() <= 1e-12 * (1.0 + w1.abs()));
            prop_assert!((ch.rate[1] - w2).abs() <= 1e-12 * (1.0 + w2.abs()));
            // The link states the chain gives (thigh and shin of a right leg) are the
            // kinematics' to rounding.
            let mut q = [0.0; NQ];
            let mut v = [0.0; NQ];
            let mut a = [0.0; NQ];
            for (dst, src) in [(&mut q, &hip.pos), (&mut v, &hip.vel), (&mut a, &hip.acc)] {
                dst[..3].copy_from_slice(&[src.x, src.z, src.pitch]);
            }
            q[3..6].copy_from_slice(&j.angle);
            v[3..6].copy_from_slice(&j.speed);
            a[3..6].copy_from_slice(&j.accel);
            let st = link_states(&b, &q, &v, &a);
            prop_assert!((st[1].pitch_acc - ch.accel[0]).abs() <= 1e-9 * (1.0 + ch.accel[0].abs()));
            prop_assert!((st[2].pitch_acc - ch.accel[1]).abs() <= 1e-9 * (1.0 + ch.accel[1].abs()));
        }
        (Err(e1), Err(e2)) => prop_assert_eq!(format!("{e1:?}"), format!("{e2:?}")),
        (r1, r2) => prop_assert!(false, "leg_ik {:?} but leg_chain {:?}", r1, r2),
    }
    Ok(())
}

#[test]
fn leg_chain_errors_are_leg_iks() {
    let b = robot();
    let hip = pose(0.0, 0.8, 0.0);
    // Out of reach, stretched, folded, non-finite.
    for ankle in [
        pose(0.0, -0.5, 0.0),
        pose(0.0, 0.8 - b.leg_length(), 0.0),
        pose(0.0, 0.8, 0.0),
        pose(f64::NAN, 0.3, 0.0),
    ] {
        check_chain_against_ik(&hip, &ankle).unwrap();
        assert!(leg_chain(&b, &hip, &ankle).is_err());
    }
    let mut bad_hip = hip;
    bad_hip.acc.z = f64::INFINITY;
    let e = leg_chain(&b, &bad_hip, &pose(0.1, 0.4, 0.0)).unwrap_err();
    assert_eq!(e, ModelError::NonFinite { what: "hip.acc.z" });
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// `leg_chain` against `leg_ik` for random hip and ankle motions, reachable or not.
    #[test]
    fn leg_chain_is_leg_ik_without_atan2(
        hx in -1.0..1.0f64, hz in 0.0..1.5f64, phi in -3.0..3.0f64,
        dist in 0.0..0.85f64, dir in -3.1..3.1f64, pitch in -1.0..1.0f64,
        vel in arr9([-2.0; NQ], [2.0; NQ]), acc in arr9([-5.0; NQ], [5.0; NQ]),
    ) {
        let mut hip = pose(hx, hz, phi);
        let mut ankle = pose(hx + dist * dir.sin(), hz - dist * dir.cos(), pitch);
        hip.vel = Pose2 { x: vel[0], z: vel[1], pitch: vel[2] };
        hip.acc = Pose2 { x: acc[0], z: acc[1], pitch: acc[2] };
        ankle.vel = Pose2 { x: vel[3], z: vel[4], pitch: vel[5] };
        ankle.acc = Pose2 { x: acc[3], z: acc[4], pitch: acc[5] };
        check_chain_against_ik(&hip, &ankle)?;
    }

    /// IK(FK(q)) = q and FK(IK(x)) = x for random poses with knees bent 0.05..2.8 rad,
    /// including speeds and accelerations.
    #[test]
    fn round_trip_random(
        q in arr9(
            [-1.0, 0.3, -0.6, -1.5, 0.05, -1.0, -1.5, 0.05, -1.0],
            [1.0, 1.2, 0.6, 1.5, 2.8, 1.0, 1.5, 2.8, 1.0],
        ),
        v in arr9([-2.0; NQ], [2.0; NQ]),
        a in arr9([-5.0; NQ], [5.0; NQ]),
    ) {
        round_trip(q, v, a);
    }

    /// Any reachable target: the knee is never negative, and FK(IK(x)) = x.
    #[test]
    fn knee_never_negative_and_fk_of_ik_is_identity(
        hx in -1.0..1.0f64, hz in 0.0..1.5f64, phi in -3.0..3.0f64,
        dist in 0.001..0.7999f64, dir in -3.1..3.1f64, pitch in -1.0..1.0f64,
    ) {
        let b = robot();
        let hip = pose(hx, hz, phi);
        let ankle = pose(hx + dist * dir.sin(), hz - dist * dir.cos(), pitch);
        match leg_ik(&b, &hip, &ankle) {
            Ok(j) => {
                prop_assert!(j.angle[1] >= 0.0, "knee {}", j.angle[1]);
                let mut q = [0.0; NQ];
                q[..3].copy_from_slice(&[hx, hz, phi]);
                q[3..6].copy_from_slice(&j.angle);
                let z = [0.0; NQ];
                let m = ankle_motion(&b, &q, &z, &z, Side::Right);
                prop_assert!((m.pos.x - ankle.pos.x).abs() <= TOL_IDENTITY);
                prop_assert!((m.pos.z - ankle.pos.z).abs() <= TOL_IDENTITY);
                prop_assert!((m.pos.pitch - pitch).abs() <= TOL_IDENTITY);
                // The knee point is ahead of the hip-ankle line (or on it): the cross
                // product of (ankle - hip) and (knee - hip) has the forward sign: "ahead" of a
                // downward hip-ankle vector (ax, az) is its normal (-az, ax), +x when upright.
                let knee = walkspec_model::link_poses(&b, &q)[2].origin;
                let (ax, az) = (ankle.pos.x - hx, ankle.pos.z - hz);
                let (kx, kz) = (knee[0] - hx, knee[1] - hz);
                prop_assert!(ax * kz - az * kx >= -1e-12, "knee behind the line");
            }
            Err(e) => {
                // Only the nearly folded or nearly stretched ends are singular.
                prop_assert!(matches!(e, ModelError::Singular { .. }), "{e:?}");
                prop_assert!(!(0.01..0.7999).contains(&dist), "{dist}: {e:?}");
            }
        }
    }
}

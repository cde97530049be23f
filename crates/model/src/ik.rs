//! Leg inverse kinematics: from hip and ankle motions to hip, knee and ankle joint angles,
//! speeds and accelerations, in closed form (law of cosines, then a 2x2 Jacobian solve for
//! the derivatives; no finite differences).

use crate::{Biped, ModelError, NQ};

/// A planar pose: position `(x, z)` and pitch, world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose2 {
    /// [m] Forward position (or its derivative: [m/s], [m/s^2]).
    pub x: f64,
    /// [m] Height (or its derivative: [m/s], [m/s^2]).
    pub z: f64,
    /// [rad] Absolute pitch about +y (or its derivative: [rad/s], [rad/s^2]).
    pub pitch: f64,
}

/// A planar pose and its first and second time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion2 {
    /// [m, m, rad] Pose.
    pub pos: Pose2,
    /// [m/s, m/s, rad/s] First time derivative of `pos`.
    pub vel: Pose2,
    /// [m/s^2, m/s^2, rad/s^2] Second time derivative of `pos`.
    pub acc: Pose2,
}

/// Joint angles [rad], speeds [rad/s] and accelerations [rad/s^2] of one leg,
/// in the order `[hip, knee, ankle]` (relative angles, see the crate docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegJoints {
    /// [rad] `[hip, knee, ankle]`; knee >= 0 (flexed forward, as a person's).
    pub angle: [f64; 3],
    /// [rad/s] Time derivatives of `angle`.
    pub speed: [f64; 3],
    /// [rad/s^2] Second time derivatives of `angle`.
    pub accel: [f64; 3],
}

/// [m] Band around the longest (and shortest) reach treated as the stretched (folded)
/// singularity rather than as out of reach: a distance within this of `l_th + l_sh` has a
/// well-defined angle (knee 0) but no joint speeds.
pub(crate) const REACH_TOL: f64 = 1e-12;

/// Smallest reciprocal condition number (sigma_min / sigma_max) of the leg's 2x2 position
/// Jacobian for which speeds and accelerations are returned. For equal thigh and shin it is
/// about knee/2, so 1e-5 means a knee bend under about 2e-5 rad is singular; the speeds'
/// round-off is then amplified at most 1e5 times (relative error below 1e-10).
pub(crate) const RCOND_MIN: f64 = 1e-5;

const LEG_NAMES: [[&str; 9]; 2] = [
    [
        "hip.pos.x",
        "hip.pos.z",
        "hip.pos.pitch",
        "hip.vel.x",
        "hip.vel.z",
        "hip.vel.pitch",
        "hip.acc.x",
        "hip.acc.z",
        "hip.acc.pitch",
    ],
    [
        "ankle.pos.x",
        "ankle.pos.z",
        "ankle.pos.pitch",
        "ankle.vel.x",
        "ankle.vel.z",
        "ankle.vel.pitch",
        "ankle.acc.x",
        "ankle.acc.z",
        "ankle.acc.pitch",
    ],
];

const WHOLE_NAMES: [[&str; 9]; 2] = [
    [
        "right_ankle.pos.x",
        "right_ankle.pos.z",
        "right_ankle.pos.pitch",
        "right_ankle.vel.x",
        "right_ankle.vel.z",
        "right_ankle.vel.pitch",
        "right_ankle.acc.x",
        "right_ankle.acc.z",
        "right_ankle.acc.pitch",
    ],
    [
        "left_ankle.pos.x",
        "left_ankle.pos.z",
        "left_ankle.pos.pitch",
        "left_ankle.vel.x",
        "left_ankle.vel.z",
        "left_ankle.vel.pitch",
        "left_ankle.acc.x",
        "left_ankle.acc.z",
        "left_ankle.acc.pitch",
    ],
];

/// The nine values of a motion: position, velocity, acceleration, each `(x, z, pitch)`.
#[inline(always)]
fn motion_values(m: &Motion2) -> [f64; 9] {
    [
        m.pos.x,
        m.pos.z,
        m.pos.pitch,
        m.vel.x,
        m.vel.z,
        m.vel.pitch,
        m.acc.x,
        m.acc.z,
        m.acc.pitch,
    ]
}

/// `Ok` if all nine values of `m` are finite, else the error naming the first that is not
/// (`names` in [`motion_values`]' order).
#[inline(always)]
fn check_finite(m: &Motion2, names: &[&'static str; 9]) -> Result<(), ModelError> {
    // Branch-free test (the common case): `x * 0` is zero for a finite `x` and NaN for an
    // infinite or NaN one, so one sum (pairwise: a short dependency chain) tests all nine.
    let z = motion_values(m).map(|v| v * 0.0);
    let sum = ((z[0] + z[1]) + (z[2] + z[3])) + ((z[4] + z[5]) + (z[6] + z[7])) + z[8];
    if sum == 0.0 {
        Ok(())
    } else {
        first_non_finite(m, names)
    }
}

/// The error of [`check_finite`] (a non-finite value is rare: out of line).
#[cold]
#[inline(never)]
fn first_non_finite(m: &Motion2, names: &[&'static str; 9]) -> Result<(), ModelError> {
    for (v, name) in motion_values(m).iter().zip(names.iter()) {
        if !v.is_finite() {
            return Err(ModelError::NonFinite { what: name });
        }
    }
    Ok(())
}

/// `ankle` with its position pulled toward the hip to `1e-6` m within the leg's reach
/// (`l_th + l_sh`) when it lies beyond it; its speed and acceleration kept. The fallback for
/// a planned time between samples where a leg would not reach (see [`leg_ik`]).
pub fn within_reach(biped: &Biped, hip: &Motion2, ankle: &Motion2) -> Motion2 {
    let reach = biped.leg_length() - 1e-6;
    let (dx, dz) = (ankle.pos.x - hip.pos.x, ankle.pos.z - hip.pos.z);
    let d = dx.hypot(dz);
    let mut m = *ankle;
    if d > reach {
        m.pos.x = hip.pos.x + dx * reach / d;
        m.pos.z = hip.pos.z + dz * reach / d;
    }
    m
}

/// Inverse kinematics of one leg.
///
/// `hip`: hip point `(x_b, z_b)` [m] and trunk pitch `phi_b` [rad], with derivatives.
/// `ankle`: ankle joint `(x, z)` [m] and the foot's absolute pitch [rad], with derivatives.
/// Returns `[hip, knee, ankle]` joint angles with the knee flexed forward (knee >= 0, the knee
/// point ahead of the hip-ankle line), and their analytic speeds and accelerations.
///
/// Errors: [`ModelError::NonFinite`] for a non-finite input;
/// [`ModelError::Unreachable`] (side `"leg"`) when the hip-ankle distance is more than
/// `1e-12` m outside `[|l_th - l_sh|, l_th + l_sh]`; [`ModelError::Singular`] when the leg is
/// stretched (distance within `1e-12` m of `l_th + l_sh`) or folded, or its Jacobian's
/// reciprocal condition number is below `1e-5` (knee bend under ~2e-5 rad for the
/// default robot): there the angles exist but the joint speeds are ill-defined.
pub fn leg_ik(biped: &Biped, hip: &Motion2, ankle: &Motion2) -> Result<LegJoints, ModelError> {
    check_finite(hip, &LEG_NAMES[0])?;
    check_finite(ankle, &LEG_NAMES[1])?;
    solve(
        biped,
        hip,
        ankle,
        "leg",
        crate::core_trig::sin_cos(hip.pos.pitch),
    )
}

/// The absolute pitches of one leg's thigh and shin from its inverse kinematics, as sines
/// and cosines with their rates: everything [`leg_ik`] computes before its two `atan2`, so a
/// caller that needs link positions and accelerations (the ZMP of a gait search's candidate)
/// gets them without trigonometry.
///
/// Pitches are absolute (world), about +y; `th1` is the thigh's, `th2 = th1 + knee` the
/// shin's, with `R(th) = [[cos th, sin th], [-sin th, cos th]]` as in the kinematics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegChain {
    /// [1] `(sin knee, cos knee)`, knee in `[0, pi]`.
    pub knee: (f64, f64),
    /// [1] `(sin th1, cos th1)` of the thigh.
    pub thigh: (f64, f64),
    /// [1] `(sin th2, cos th2)` of the shin.
    pub shin: (f64, f64),
    /// [rad/s] Absolute rates `[th1', th2']`.
    pub rate: [f64; 2],
    /// [rad/s^2] Absolute accelerations `[th1'', th2'']`.
    pub accel: [f64; 2],
}

impl LegChain {
    /// [rad] The knee angle in `[0, pi]` (the one `atan2` of [`leg_ik`]'s knee).
    #[inline]
    pub fn knee_angle(&self) -> f64 {
        crate::core_atan2::atan2(self.knee.0, self.knee.1)
    }

    /// [rad/s^2] Joint accelerations `[hip, knee, ankle]` for the trunk's pitch acceleration
    /// `trunk_acc` and the foot's `foot_acc` [rad/s^2]: what [`leg_ik`] returns as `accel`,
    /// bit for bit.
    #[inline]
    pub fn joint_accel(&self, trunk_acc: f64, foot_acc: f64) -> [f64; 3] {
        let [th1dd, th2dd] = self.accel;
        [th1dd - trunk_acc, th2dd - th1dd, foot_acc - th2dd]
    }
}

/// One leg's chain ([`LegChain`]) by the closed form of [`leg_ik`], without its `atan2`
/// (no trigonometry at all: one square root).
///
/// Errors as [`leg_ik`]: [`ModelError::NonFinite`], [`ModelError::Unreachable`] (side
/// `"leg"`), [`ModelError::Singular`].
#[inline]
pub fn leg_chain(biped: &Biped, hip: &Motion2, ankle: &Motion2) -> Result<LegChain, ModelError> {
    check_finite(hip, &LEG_NAMES[0])?;
    check_finite(ankle, &LEG_NAMES[1])?;
    chain(biped, hip, ankle, "leg")
}

/// The chain, inputs already known finite.
#[inline(always)]
fn chain(
    biped: &Biped,
    hip: &Motion2,
    ankle: &Motion2,
    side: &'static str,
) -> Result<LegChain, ModelError> {
    let l1 = biped.thigh.length;
    let l2 = biped.shin.length;
    let max_reach = l1 + l2;
    let min_reach = (l1 - l2).abs();

    // Hip-to-ankle vector, world frame, and its derivatives.
    let dx = ankle.pos.x - hip.pos.x;
    let dz = ankle.pos.z - hip.pos.z;
    // (sqrt of the sum of squares rather than hypot: faster, and exact enough for lengths
    // of order 1 m; only |dx|, |dz| beyond 1e150 m would overflow, to an unreachable inf.)
    let d = (dx * dx + dz * dz).sqrt();
    if d > max_reach + REACH_TOL || d < min_reach - REACH_TOL {
        return Err(ModelError::Unreachable {
            side,
            distance: d,
            min_reach,
            max_reach,
            leg_length: max_reach,
        });
    }

    // Stretched or folded within round-off: the angles exist but the speeds do not (and the
    // direction below needs d > 0).
    if d >= max_reach - REACH_TOL || d <= min_reach + REACH_TOL {
        return Err(ModelError::Singular { distance: d });
    }

    // Knee angle by the law of cosines, in factored form for accuracy near both ends:
    // 1 - cos k = (L - d)(L + d) / (2 l1 l2), 1 + cos k = (d - m)(d + m) / (2 l1 l2),
    // L = l1 + l2, m = |l1 - l2|; the knee is taken in [0, pi] (flexed forward).
    let two_l1l2 = 2.0 * l1 * l2;
    let one_minus_c = (max_reach - d) * (max_reach + d) / two_l1l2;
    let one_plus_c = (d - min_reach) * (d + min_reach) / two_l1l2;
    let sin_k = (one_minus_c * one_plus_c).sqrt();
    let cos_k = 0.5 * (one_plus_c - one_minus_c);

    // Without further trigonometry: write the hip->ankle vector as -d (sin psi, cos psi)
    // (world). The thigh's absolute pitch is th1 = psi - beta with
    // (sin beta, cos beta) = (l2 sin k, l1 + l2 cos k) / d, and th2 = th1 + k is the shin's.
    let inv_d = 1.0 / d;
    let (sp, cp) = (-dx * inv_d, -dz * inv_d);
    let (sb, cb) = (l2 * sin_k * inv_d, (l1 + l2 * cos_k) * inv_d);
    let s1 = sp * cb - cp * sb;
    let c1 = cp * cb + sp * sb;
    let s2 = s1 * cos_k + c1 * sin_k;
    let c2 = c1 * cos_k - s1 * sin_k;

    // The ankle relative to the hip is p = -(l1 u(th1) + l2 u(th2)), u(th) = (sin, cos).
    // pd = J [th1d, th2d] with J = [[-l1 c1, -l2 c2], [l1 s1, l2 s2]], det J = -l1 l2 sin k;
    // pdd = J [th1dd, th2dd] + l1 u(th1) th1d^2 + l2 u(th2) th2d^2.
    let det = -l1 * l2 * sin_k;
    // sigma_max^2 of J: the larger eigenvalue of J^T J (trace l1^2 + l2^2, determinant det^2).
    let tr = l1 * l1 + l2 * l2;
    let lmax = 0.5 * (tr + (tr * tr - 4.0 * det * det).max(0.0).sqrt());
    let rcond = det.abs() / lmax;
    if rcond < RCOND_MIN {
        return Err(ModelError::Singular { distance: d });
    }
    let inv = 1.0 / det;
    let pdx = ankle.vel.x - hip.vel.x;
    let pdz = ankle.vel.z - hip.vel.z;
    let th1d = inv * l2 * (s2 * pdx + c2 * pdz);
    let th2d = -inv * l1 * (s1 * pdx + c1 * pdz);
    let w1 = th1d * th1d;
    let w2 = th2d * th2d;
    let rx = ankle.acc.x - hip.acc.x - (l1 * s1 * w1 + l2 * s2 * w2);
    let rz = ankle.acc.z - hip.acc.z - (l1 * c1 * w1 + l2 * c2 * w2);
    let th1dd = inv * l2 * (s2 * rx + c2 * rz);
    let th2dd = -inv * l1 * (s1 * rx + c1 * rz);
    Ok(LegChain {
        knee: (sin_k, cos_k),
        thigh: (s1, c1),
        shin: (s2, c2),
        rate: [th1d, th2d],
        accel: [th1dd, th2dd],
    })
}

/// The closed form, inputs already known finite: the chain, then the joint angles.
#[inline]
fn solve(
    biped: &Biped,
    hip: &Motion2,
    ankle: &Motion2,
    side: &'static str,
    (s0, c0): (f64, f64),
) -> Result<LegJoints, ModelError> {
    let ch = chain(biped, hip, ankle, side)?;
    let knee = ch.knee_angle();
    let (s1, c1) = ch.thigh;
    // Hip angle = th1 - phi_b, taken in (-pi, pi]; `(s0, c0)` is the sine and cosine of
    // phi_b, the trunk's pitch (shared by both legs).
    let phi = hip.pos.pitch;
    let hip_angle = crate::core_atan2::atan2(s1 * c0 - c1 * s0, c1 * c0 + s1 * s0);
    let angle = [hip_angle, knee, ankle.pos.pitch - (phi + hip_angle + knee)];
    let [th1d, th2d] = ch.rate;
    Ok(LegJoints {
        angle,
        speed: [th1d - hip.vel.pitch, th2d - th1d, ankle.vel.pitch - th2d],
        accel: ch.joint_accel(hip.acc.pitch, ankle.acc.pitch),
    })
}

/// Inverse kinematics of the whole robot: `(q, v, a)` in the order of [`NQ`] from the hip
/// motion (`q[0..3]`) and both ankle motions (see [`leg_ik`]).
///
/// Errors as [`leg_ik`], with `side` `"right"` or `"left"` in [`ModelError::Unreachable`]
/// and input names such as `right_ankle.pos.x` in [`ModelError::NonFinite`].
#[allow(clippy::type_complexity)]
pub fn whole_body_ik(
    biped: &Biped,
    hip: &Motion2,
    right_ankle: &Motion2,
    left_ankle: &Motion2,
) -> Result<([f64; NQ], [f64; NQ], [f64; NQ]), ModelError> {
    check_finite(hip, &LEG_NAMES[0])?;
    check_finite(right_ankle, &WHOLE_NAMES[0])?;
    check_finite(left_ankle, &WHOLE_NAMES[1])?;
    let trunk = crate::core_trig::sin_cos(hip.pos.pitch);
    let r = solve(biped, hip, right_ankle, "right", trunk)?;
    let l = solve(biped, hip, left_ankle, "left", trunk)?;
    Ok(whole_body_state(hip, &r, &l))
}

/// The whole robot's `(q, v, a)` in the order of [`NQ`] [m, rad and rates]: the hip motion
/// (`[x_b, z_b, phi_b]` and their rates) followed by the right and the left leg's joints.
#[allow(clippy::type_complexity)]
#[inline]
pub fn whole_body_state(
    hip: &Motion2,
    right: &LegJoints,
    left: &LegJoints,
) -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
    let join = |base: [f64; 3], r: [f64; 3], l: [f64; 3]| {
        [
            base[0], base[1], base[2], r[0], r[1], r[2], l[0], l[1], l[2],
        ]
    };
    let (p, v, a) = (&hip.pos, &hip.vel, &hip.acc);
    (
        join([p.x, p.z, p.pitch], right.angle, left.angle),
        join([v.x, v.z, v.pitch], right.speed, left.speed),
        join([a.x, a.z, a.pitch], right.accel, left.accel),
    )
}

//! Planar forward kinematics of the seven-link biped: link poses, centres of mass, heel and toe
//! points, ankle and hip motions, each with analytic velocities and accelerations.
//!
//! Convention (method notes): a point `p` of a link at absolute pitch `th` is at
//! `origin + R(th) p` with `R(th) = [[cos th, sin th], [-sin th, cos th]]` acting on `(x, z)`.
//! For a world offset `r = (rx, rz)` rotating at `omega` about +y,
//! `d/dt r = omega (rz, -rx)` and `d2/dt2 r = alpha (rz, -rx) - omega^2 (rx, rz)`.
//! Everything is straight-line code on the stack: no allocation, one `sin_cos` per link
//! ([`crate::core_trig`]: the same bits on every machine).

use crate::core_trig::{sin_cos, sin_cos7};
use crate::{Biped, Motion2, NQ, Pose2};

/// Number of links, in the order `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L, foot_L]`.
pub const NLINKS: usize = 7;

/// Which leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The right leg: `q[3..6]`, links 1..=3.
    Right,
    /// The left leg: `q[6..9]`, links 4..=6.
    Left,
}

impl Side {
    /// Index of the leg's hip coordinate in `q` (3 for right, 6 for left).
    #[inline]
    fn hip_index(self) -> usize {
        match self {
            Side::Right => 3,
            Side::Left => 6,
        }
    }
}

/// A contact point of the sole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FootPoint {
    /// The heel: `(-l_ab, -l_an)` in the foot frame.
    Heel,
    /// The toe: `(l_af, -l_an)` in the foot frame.
    Toe,
}

/// Kinematic state of one link, all in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkState {
    /// [m] Position of the link's proximal joint (trunk: the hip point).
    pub origin: [f64; 2],
    /// [rad] Absolute pitch (about +y, positive turning +z toward +x).
    pub pitch: f64,
    /// [m] Centre of mass position.
    pub com: [f64; 2],
    /// [m/s] Centre of mass velocity.
    pub com_vel: [f64; 2],
    /// [rad/s] Absolute pitch rate.
    pub pitch_rate: f64,
    /// [m/s^2] Centre of mass acceleration.
    pub com_acc: [f64; 2],
    /// [rad/s^2] Absolute pitch acceleration.
    pub pitch_acc: f64,
}

/// Position, velocity and acceleration of a point, in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointState {
    /// [m] Position `(x, z)`.
    pub pos: [f64; 2],
    /// [m/s] Velocity.
    pub vel: [f64; 2],
    /// [m/s^2] Acceleration.
    pub acc: [f64; 2],
}

/// A moving link frame: origin state plus pitch, its rate and acceleration, and its sin/cos.
#[derive(Clone, Copy)]
struct Frame {
    o: PointState,
    th: f64,
    w: f64,
    al: f64,
    s: f64,
    c: f64,
}

impl Frame {
    /// The frame at origin `o`, pitch `th` [rad] with rate `w` [rad/s] and acceleration
    /// `al` [rad/s^2], and `(sin th, cos th)` = `sc`.
    #[inline(always)]
    fn new(o: PointState, th: f64, w: f64, al: f64, sc: (f64, f64)) -> Frame {
        let (s, c) = sc;
        Frame { o, th, w, al, s, c }
    }

    /// State of the point at `local` (link frame) carried by this frame.
    #[inline(always)]
    fn point(&self, local: [f64; 2]) -> PointState {
        let rx = self.c * local[0] + self.s * local[1];
        let rz = -self.s * local[0] + self.c * local[1];
        let w2 = self.w * self.w;
        PointState {
            pos: [self.o.pos[0] + rx, self.o.pos[1] + rz],
            vel: [self.o.vel[0] + self.w * rz, self.o.vel[1] - self.w * rx],
            acc: [
                self.o.acc[0] + self.al * rz - w2 * rx,
                self.o.acc[1] - self.al * rx - w2 * rz,
            ],
        }
    }

    #[inline(always)]
    fn link_state(&self, com_local: [f64; 2]) -> LinkState {
        let com = self.point(com_local);
        LinkState {
            origin: self.o.pos,
            pitch: self.th,
            com: com.pos,
            com_vel: com.vel,
            pitch_rate: self.w,
            com_acc: com.acc,
            pitch_acc: self.al,
        }
    }
}

/// The trunk frame: origin at the hip point, pitch `phi_b` (its sine and cosine `sc`).
#[inline(always)]
fn trunk_frame(q: &[f64; NQ], v: &[f64; NQ], a: &[f64; NQ], sc: (f64, f64)) -> Frame {
    let o = PointState {
        pos: [q[0], q[1]],
        vel: [v[0], v[1]],
        acc: [a[0], a[1]],
    };
    Frame::new(o, q[2], v[2], a[2], sc)
}

/// The absolute pitches [rad] of one leg's thigh, shin and foot, the trunk's being `trunk`.
#[inline(always)]
fn leg_pitches(trunk: f64, q: &[f64; NQ], side: Side) -> [f64; 3] {
    let i = side.hip_index();
    let thigh = trunk + q[i];
    let shin = thigh + q[i + 1];
    [thigh, shin, shin + q[i + 2]]
}

/// The foot frame of one leg alone (the trunk's and the leg's sines and cosines one at a
/// time).
#[inline(always)]
fn foot_frame(biped: &Biped, q: &[f64; NQ], v: &[f64; NQ], a: &[f64; NQ], side: Side) -> Frame {
    let trunk = trunk_frame(q, v, a, sin_cos(q[2]));
    let sc = leg_pitches(trunk.th, q, side).map(sin_cos);
    let [_, _, foot] = leg_frames(biped, &trunk, q, v, a, side, sc);
    foot
}

/// The thigh, shin and foot frames of one leg, given the trunk frame and the sines and
/// cosines `sc` of the leg's [`leg_pitches`].
#[inline(always)]
fn leg_frames(
    biped: &Biped,
    trunk: &Frame,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
    side: Side,
    sc: [(f64, f64); 3],
) -> [Frame; 3] {
    let i = side.hip_index();
    let th = leg_pitches(trunk.th, q, side);
    let thigh = Frame::new(trunk.o, th[0], trunk.w + v[i], trunk.al + a[i], sc[0]);
    let knee = thigh.point([0.0, -biped.thigh.length]);
    let shin = Frame::new(knee, th[1], thigh.w + v[i + 1], thigh.al + a[i + 1], sc[1]);
    let ankle = shin.point([0.0, -biped.shin.length]);
    let foot = Frame::new(ankle, th[2], shin.w + v[i + 2], shin.al + a[i + 2], sc[2]);
    [thigh, shin, foot]
}

/// State of every link, world frame, in the order
/// `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L, foot_L]`.
///
/// `q` [m, m, rad, rad...], `v` its time derivative, `a` its second time derivative, in the
/// order of [`NQ`]. The seven pitches' sines and cosines at once
/// ([`crate::core_trig::sin_cos7`]), no allocation.
pub fn link_states(
    biped: &Biped,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
) -> [LinkState; NLINKS] {
    let [r0, r1, r2] = leg_pitches(q[2], q, Side::Right);
    let [l0, l1, l2] = leg_pitches(q[2], q, Side::Left);
    let sc = sin_cos7(&[q[2], r0, r1, r2, l0, l1, l2]).map(|[s, c]| (s, c));
    let trunk = trunk_frame(q, v, a, sc[0]);
    let [th_r, sh_r, ft_r] = leg_frames(biped, &trunk, q, v, a, Side::Right, [sc[1], sc[2], sc[3]]);
    let [th_l, sh_l, ft_l] = leg_frames(biped, &trunk, q, v, a, Side::Left, [sc[4], sc[5], sc[6]]);
    [
        trunk.link_state(biped.trunk.com),
        th_r.link_state(biped.thigh.com),
        sh_r.link_state(biped.shin.com),
        ft_r.link_state(biped.foot.com),
        th_l.link_state(biped.thigh.com),
        sh_l.link_state(biped.shin.com),
        ft_l.link_state(biped.foot.com),
    ]
}

/// Pose of every link (as [`link_states`] with zero velocity and acceleration, so the rate
/// and acceleration fields are zero).
pub fn link_poses(biped: &Biped, q: &[f64; NQ]) -> [LinkState; NLINKS] {
    let z = [0.0; NQ];
    link_states(biped, q, &z, &z)
}

/// [m] Whole-robot centre of mass `(x, z)`, world frame.
pub fn center_of_mass(biped: &Biped, q: &[f64; NQ]) -> [f64; 2] {
    let z = [0.0; NQ];
    center_of_mass_state(biped, q, &z, &z).pos
}

/// Whole-robot centre of mass with its velocity [m/s] and acceleration [m/s^2], world frame:
/// the mass-weighted mean of the seven link states.
pub fn center_of_mass_state(
    biped: &Biped,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
) -> PointState {
    let links = link_states(biped, q, v, a);
    let masses = biped.link_masses();
    let mut out = PointState::default();
    let mut total = 0.0;
    for (m, l) in masses.iter().zip(links.iter()) {
        total += m;
        for k in 0..2 {
            out.pos[k] += m * l.com[k];
            out.vel[k] += m * l.com_vel[k];
            out.acc[k] += m * l.com_acc[k];
        }
    }
    for k in 0..2 {
        out.pos[k] /= total;
        out.vel[k] /= total;
        out.acc[k] /= total;
    }
    out
}

/// Heel or toe of one foot: position [m], velocity [m/s], acceleration [m/s^2], world frame.
///
/// Computes only that leg's chain (four [`crate::core_trig::sin_cos`]).
pub fn foot_point(
    biped: &Biped,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
    side: Side,
    point: FootPoint,
) -> PointState {
    let foot = foot_frame(biped, q, v, a, side);
    let local = match point {
        FootPoint::Heel => biped.heel_point(),
        FootPoint::Toe => biped.toe_point(),
    };
    foot.point(local)
}

/// Ankle joint position `(x, z)` [m] and the foot's absolute pitch [rad], with first and
/// second time derivatives: the forward map whose inverse is [`crate::leg_ik`]'s `ankle`.
pub fn ankle_motion(
    biped: &Biped,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
    side: Side,
) -> Motion2 {
    let foot = foot_frame(biped, q, v, a, side);
    Motion2 {
        pos: Pose2 {
            x: foot.o.pos[0],
            z: foot.o.pos[1],
            pitch: foot.th,
        },
        vel: Pose2 {
            x: foot.o.vel[0],
            z: foot.o.vel[1],
            pitch: foot.w,
        },
        acc: Pose2 {
            x: foot.o.acc[0],
            z: foot.o.acc[1],
            pitch: foot.al,
        },
    }
}

/// Hip point `(x_b, z_b)` [m] and trunk pitch `phi_b` [rad] with first and second time
/// derivatives: `q[0..3]`, `v[0..3]`, `a[0..3]`.
pub fn hip_motion(q: &[f64; NQ], v: &[f64; NQ], a: &[f64; NQ]) -> Motion2 {
    Motion2 {
        pos: Pose2 {
            x: q[0],
            z: q[1],
            pitch: q[2],
        },
        vel: Pose2 {
            x: v[0],
            z: v[1],
            pitch: v[2],
        },
        acc: Pose2 {
            x: a[0],
            z: a[1],
            pitch: a[2],
        },
    }
}

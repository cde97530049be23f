//! What the simulation tests and benches share.

use std::f64::consts::PI;

use walkspec_dynamics::{JointTarget, Simulator};

/// Walking-like joint motion: both legs swing in antiphase at the paper's T_c = 0.9 s (hip
/// +/- 0.15 rad, knee 0 to 0.3 rad), the ankles keep the feet parallel to the trunk. The feet
/// scuff, slide and strike the ground: a hard test of stiff contact.
pub(crate) fn walk_like(t: f64, j: &mut JointTarget) {
    const A: f64 = 0.15;
    let w = 2.0 * PI / 0.9;
    for (leg, phase) in [(0usize, 0.0), (1, PI)] {
        let (s, c) = (w * t + phase).sin_cos();
        let h = [A * s, A * w * c, -A * w * w * s];
        let k = [A * (1.0 - c), A * w * s, A * w * w * c];
        j.q[3 * leg..3 * leg + 3].copy_from_slice(&[h[0], k[0], -(h[0] + k[0])]);
        j.v[3 * leg..3 * leg + 3].copy_from_slice(&[h[1], k[1], -(h[1] + k[1])]);
        j.a[3 * leg..3 * leg + 3].copy_from_slice(&[h[2], k[2], -(h[2] + k[2])]);
    }
}

/// The base coordinates `[x_b, z_b, phi_b]` [m, m, rad] that start [`walk_like`] at rest on
/// `sim`'s ground: its joints at `t = 0`, the base at their static height.
pub(crate) fn walk_like_start(sim: &mut Simulator) -> [f64; 3] {
    let mut q = [0.0; 9];
    let mut j = JointTarget::default();
    walk_like(0.0, &mut j);
    q[3..].copy_from_slice(&j.q);
    [0.0, sim.static_base_height(&q).unwrap(), 0.0]
}

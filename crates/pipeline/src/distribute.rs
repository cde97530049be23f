//! The ground reaction a planned motion needs, and its distribution over the contact points.
//!
//! `rnea(q, v, a)[0..3]` is the net external wrench `(F_x, F_z, M_y)` the ground must supply
//! at the hip point for the motion to happen (the base has no actuator). Every contact point
//! `i` in contact carries a share `s_i >= 0` (sum 1) of the total force `F = (F_x, F_z)`; its
//! moment about the hip point is `s_i m_i` with `m_i = r_z,i F_x - r_x,i F_z`, `r_i` the point
//! relative to the hip. The shares are chosen by the lever rule between the two adjacent points
//! (ordered by `m_i`) that bracket the required moment `M_y`: the centre of pressure then equals
//! the ZMP of the motion, and the load spreads over as few points as possible. Points with the
//! same `m_i` (the two heels of feet side by side) share their load equally. When `M_y` lies
//! outside every point's range (the ZMP beyond the contact hull), everything goes on the
//! nearest extreme point and the unbalanced moment is left as a residual.

use walkspec_dynamics::{Data, Model, contact_points, rnea};

/// Two contact points whose moments differ by less than `SAME_POINT_TOL * |F|` [m] are
/// treated as one location (1e-9 m: far below any geometric feature, far above round-off).
const SAME_POINT_TOL: f64 = 1e-9;

/// The distributed ground reaction for one planned sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reaction {
    /// [N] World-frame force `(f_x, f_z)` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub forces: [[f64; 2]; 4],
    /// [N, N, N m] The wrench the ground must supply at the hip point.
    pub required: [f64; 3],
}

/// Distributes the wrench `rnea(q, v, a)[0..3]` over the points flagged in `contact`.
/// With no point in contact or a total vertical force <= 0 (the ground cannot pull), all
/// forces are zero.
pub(crate) fn distribute(
    model: &Model,
    data: &mut Data,
    q: &[f64; 9],
    v: &[f64; 9],
    a: &[f64; 9],
    contact: [bool; 4],
) -> Reaction {
    let w = *rnea(model, data, q, v, a);
    let required = [w[0], w[1], w[2]];
    let pts = contact_points(model, data, q, v);
    let (fx, fz) = (w[0], w[1]);
    let mut forces = [[0.0; 2]; 4];
    if fz <= 0.0 || !contact.iter().any(|&c| c) {
        return Reaction { forces, required };
    }
    // Moment about the hip point of the whole force applied at each contact point.
    let mut order = [(0usize, 0.0f64); 4];
    let mut n = 0;
    for (k, in_contact) in contact.iter().enumerate() {
        if *in_contact {
            let r = [pts[k].pos[0] - q[0], pts[k].pos[1] - q[1]];
            order[n] = (k, r[1] * fx - r[0] * fz);
            n += 1;
        }
    }
    let order = &mut order[..n];
    order.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
    // Group coincident locations.
    let tol = SAME_POINT_TOL * fx.hypot(fz);
    let mut groups: [(usize, usize, f64); 4] = [(0, 0, 0.0); 4]; // (start, len, moment)
    let mut ng = 0;
    for (i, &(_, m)) in order.iter().enumerate() {
        if ng > 0 && (m - groups[ng - 1].2).abs() <= tol {
            groups[ng - 1].1 += 1;
        } else {
            groups[ng] = (i, 1, m);
            ng += 1;
        }
    }
    let groups = &groups[..ng];
    let mut share = [0.0; 4]; // per group
    let target = w[2];
    if ng == 1 || target <= groups[0].2 {
        share[0] = 1.0;
    } else if target >= groups[ng - 1].2 {
        share[ng - 1] = 1.0;
    } else {
        let j = (0..ng - 1)
            .find(|&j| target <= groups[j + 1].2)
            .unwrap_or(ng - 2);
        let s = (target - groups[j].2) / (groups[j + 1].2 - groups[j].2);
        share[j] = 1.0 - s;
        share[j + 1] = s;
    }
    for (g, &(start, len, _)) in groups.iter().enumerate() {
        let each = share[g] / len as f64;
        for &(k, _) in &order[start..start + len] {
            forces[k] = [each * fx, each * fz];
        }
    }
    Reaction { forces, required }
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkspec_dynamics::rnea_with_contacts;
    use walkspec_model::{Biped, link_poses};

    /// Static moments are sums of a handful of products of O(10 kg m) terms: the hand
    /// computation and the recursion agree to a few ulps; 1e-9 relative leaves room for
    /// the different summation order and nothing more.
    const TOL_STATIC: f64 = 1e-9;

    /// Standing on the right foot, left leg lifted, everything at rest.
    fn one_leg_pose() -> [f64; 9] {
        // Right leg slightly bent with the foot flat (hip + knee + ankle = 0), left leg
        // swung forward and folded, trunk leaning slightly forward.
        let phi = 0.02;
        let (h, k) = (-0.15, 0.3);
        [0.0, 0.0, phi, h, k, -(phi + h + k), -0.4, 0.7, -0.2]
    }

    /// Moment about `about_x` of the weights of `links` (link order of walkspec-model).
    fn weight_moment(biped: &Biped, q: &[f64; 9], links: &[usize], about_x: f64) -> f64 {
        let poses = link_poses(biped, q);
        let m = biped.link_masses();
        links
            .iter()
            .map(|&i| m[i] * biped.gravity * (poses[i].com[0] - about_x))
            .sum()
    }

    #[test]
    fn standing_on_one_foot_gives_the_static_moments() {
        let biped = Biped::huang1999();
        let model = Model::new(&biped);
        let mut data = Data::new(&model);
        let mut q = one_leg_pose();
        // Put the right sole on the ground: x of the right ankle at 0 and z so heel/toe at 0.
        let poses = link_poses(&biped, &q);
        let ankle = poses[3].origin;
        q[0] -= ankle[0];
        q[1] += biped.foot.ankle_height - ankle[1];
        let zero = [0.0; 9];
        let r = distribute(
            &model,
            &mut data,
            &q,
            &zero,
            &zero,
            [true, true, false, false],
        );
        // All the weight on the right foot, nothing on the left, no friction needed.
        let w = biped.total_mass() * biped.gravity;
        let fz = r.forces[0][1] + r.forces[1][1];
        assert!((fz - w).abs() <= TOL_STATIC * w, "fz {fz} vs {w}");
        assert_eq!(r.forces[2], [0.0, 0.0]);
        assert_eq!(r.forces[3], [0.0, 0.0]);
        assert!(r.forces[0][0].abs() <= TOL_STATIC * w);
        assert!(
            r.forces[0][1] > 0.0 && r.forces[1][1] > 0.0,
            "COM inside the sole"
        );
        let tau = *rnea_with_contacts(&model, &mut data, &q, &zero, &zero, &r.forces);
        // Base rows balanced.
        for (i, &b) in tau[..3].iter().enumerate() {
            assert!(b.abs() <= TOL_STATIC * w, "base row {i}: {b}");
        }
        let poses = link_poses(&biped, &q);
        let x = |i: usize| poses[i].origin[0];
        // Stance leg: the weights of everything above the joint (the parent side).
        let expect = [
            weight_moment(&biped, &q, &[0, 4, 5, 6], x(1)), // hip_R: trunk + left leg
            weight_moment(&biped, &q, &[0, 1, 4, 5, 6], x(2)), // knee_R: + right thigh
            weight_moment(&biped, &q, &[0, 1, 2, 4, 5, 6], x(3)), // ankle_R: + right shin
            // Swing leg: minus the weights below the joint (the child side).
            -weight_moment(&biped, &q, &[4, 5, 6], x(4)),
            -weight_moment(&biped, &q, &[5, 6], x(5)),
            -weight_moment(&biped, &q, &[6], x(6)),
        ];
        let scale = w * 0.1;
        for j in 0..6 {
            let got = tau[3 + j];
            assert!(
                (got - expect[j]).abs() <= TOL_STATIC * expect[j].abs().max(scale * 1e-3),
                "joint {j}: {got} vs hand {}",
                expect[j]
            );
        }
        // Sanity of the hand computation itself: a forward lean loads the ankle positively.
        assert!(expect[2].abs() > 1.0);
    }

    #[test]
    fn lever_rule_puts_the_pressure_centre_on_the_zmp_and_clips() {
        let biped = Biped::huang1999();
        let model = Model::new(&biped);
        let mut data = Data::new(&model);
        let zero = [0.0; 9];
        // Both feet flat side by side (zero pose, soles on the ground), COM over x = 0.
        let mut q = [0.0; 9];
        q[1] = biped.standing_hip_height();
        let r = distribute(&model, &mut data, &q, &zero, &zero, [true; 4]);
        // Symmetric: heel_R = heel_L, toe_R = toe_L.
        assert_eq!(r.forces[0], r.forces[2]);
        assert_eq!(r.forces[1], r.forces[3]);
        let w = biped.total_mass() * biped.gravity;
        let com_x = walkspec_model::center_of_mass(&biped, &q)[0];
        let fz: f64 = r.forces.iter().map(|f| f[1]).sum();
        let cop = (r.forces[0][1] + r.forces[2][1]) * -biped.foot.heel_length / fz
            + (r.forces[1][1] + r.forces[3][1]) * biped.foot.toe_length / fz;
        assert!((fz - w).abs() <= TOL_STATIC * w);
        assert!(
            (cop - com_x).abs() <= TOL_STATIC,
            "cop {cop} vs com {com_x}"
        );
        // Shift the whole robot's COM beyond the toes by leaning: all load on the toes.
        let mut lean = q;
        lean[2] = 0.8;
        let r = distribute(&model, &mut data, &lean, &zero, &zero, [true; 4]);
        assert_eq!(r.forces[0], [0.0, 0.0]);
        assert_eq!(r.forces[2], [0.0, 0.0]);
        assert!(r.forces[1][1] > 0.0);
        let tau = *rnea_with_contacts(&model, &mut data, &lean, &zero, &zero, &r.forces);
        assert!(
            tau[2].abs() > 1.0,
            "an unbalanced moment remains: {}",
            tau[2]
        );
        // No contact: no force.
        let r = distribute(&model, &mut data, &q, &zero, &zero, [false; 4]);
        assert_eq!(r.forces, [[0.0; 2]; 4]);
    }
}

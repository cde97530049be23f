//! Hand-derived cases: the locked robot as one rigid body (base rows of rnea = single-body
//! Newton-Euler with total mass, COM and composite inertia), a closed-form double pendulum
//! (one leg with the base held and the ankle locked: thigh, then shin+foot as one link), and
//! the static standing pose.

use walkspec_dynamics::{Data, Model, center_of_mass, crba, rnea};
use walkspec_model::Biped;

/// Closed forms evaluate the same physics with a few dozen flops on terms up to ~1e3:
/// 1e-12 relative to the largest term is above rounding and far below any modelling error.
const TOL: f64 = 1e-12;

fn rot(th: f64, p: [f64; 2]) -> [f64; 2] {
    [
        th.cos() * p[0] + th.sin() * p[1],
        -th.sin() * p[0] + th.cos() * p[1],
    ]
}

fn check(what: &str, a: &[f64], b: &[f64]) {
    let scale = b.iter().chain(a).fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= TOL * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

/// (mass, world COM, pitch inertia about own COM) of the seven links at `q`.
fn links(b: &Biped, q: &[f64; 9]) -> Vec<(f64, [f64; 2], f64)> {
    let hip = [q[0], q[1]];
    let plus = |a: [f64; 2], c: [f64; 2]| [a[0] + c[0], a[1] + c[1]];
    let mut out = vec![(
        b.trunk.mass,
        plus(hip, rot(q[2], b.trunk.com)),
        b.trunk.inertia,
    )];
    for leg in [3usize, 6] {
        let t1 = q[2] + q[leg];
        let t2 = t1 + q[leg + 1];
        let t3 = t2 + q[leg + 2];
        let knee = plus(hip, rot(t1, [0.0, -b.thigh.length]));
        let ankle = plus(knee, rot(t2, [0.0, -b.shin.length]));
        out.push((
            b.thigh.mass,
            plus(hip, rot(t1, b.thigh.com)),
            b.thigh.inertia,
        ));
        out.push((b.shin.mass, plus(knee, rot(t2, b.shin.com)), b.shin.inertia));
        out.push((
            b.foot.mass,
            plus(ankle, rot(t3, b.foot.com)),
            b.foot.inertia,
        ));
    }
    out
}

#[test]
fn locked_robot_obeys_single_body_newton_euler() {
    // Joints locked (joint velocities and accelerations zero): the robot is one rigid body with
    // mass m, COM c and inertia I_c about c. With the hip accelerating at (ax, az), pitch rate w
    // and pitch acceleration al, the COM (r = c - hip) accelerates at
    // a_c = (ax + al r_z - w^2 r_x, az - al r_x - w^2 r_z) (rotation about +y: d r/dt = w (r_z, -r_x)).
    // The base must supply F = m (a_c + g e_z) and, about the hip, n = I_c al + r_z F_x - r_x F_z.
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    let poses = [
        [0.3, 0.85, 0.1, 0.4, 0.7, -0.2, -0.3, 0.2, 0.1],
        [-1.0, 0.7, -0.4, -0.2, 1.1, 0.3, 0.5, 0.05, -0.4],
        [2.0, 1.0, 0.7, 0.0, 0.0, 0.0, 0.9, 1.3, 0.6],
    ];
    let bases = [
        [0.5, -1.0, 2.0, 3.0, -4.0, 1.5],
        [-2.0, 0.3, -1.2, -0.7, 9.0, -3.0],
    ];
    for q in poses {
        let ls = links(&b, &q);
        let m: f64 = ls.iter().map(|l| l.0).sum();
        let c = ls.iter().fold([0.0, 0.0], |s, l| {
            [s[0] + l.0 * l.1[0] / m, s[1] + l.0 * l.1[1] / m]
        });
        let i_c: f64 = ls
            .iter()
            .map(|l| l.2 + l.0 * ((l.1[0] - c[0]).powi(2) + (l.1[1] - c[1]).powi(2)))
            .sum();
        let r = [c[0] - q[0], c[1] - q[1]];
        for [vx, vz, w, ax, az, al] in bases {
            let v = [vx, vz, w, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            let a = [ax, az, al, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            let tau = *rnea(&model, &mut data, &q, &v, &a);
            let acx = ax + al * r[1] - w * w * r[0];
            let acz = az - al * r[0] - w * w * r[1];
            let fx = m * acx;
            let fz = m * (acz + b.gravity);
            let n = i_c * al + r[1] * fx - r[0] * fz;
            check("base rows", &tau[..3], &[fx, fz, n]);
        }
        let com = center_of_mass(&model, &mut data, &q);
        check("centre of mass", &com, &c);
    }
}

#[test]
fn one_leg_is_a_closed_form_double_pendulum() {
    // Base held still (x_b, z_b, phi_b fixed), right ankle locked at a fixed angle: the right
    // leg is a double pendulum, link 1 = thigh about the hip, link 2 = shin + foot about the
    // knee, whatever the left leg does (the hip and knee torques only see their subtree).
    // With absolute angles t1 = phi + hip, t2 = t1 + knee, link inertias about their proximal
    // joints J1 = I1 + m1|c1|^2, J2 (shin + foot about the knee), link-2 first moment
    // m2 c2 in the shin frame, and beta(knee) = (0, -1) . R(knee) c2 = s c2x - c c2z:
    //   M11 = J1 + J2 + m2 l1^2 + 2 m2 l1 beta, M12 = J2 + m2 l1 beta, M22 = J2,
    //   h1 = m2 l1 beta' (2 w1 w2 + w2^2), h2 = -m2 l1 beta' w1^2 (w1 = hip rate, w2 = knee rate),
    //   g_i = dV/dt_i, V = g (m1 z_c1 + m2 z_c2).
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    let (l1, g) = (b.thigh.length, b.gravity);
    let (m1, c1) = (b.thigh.mass, b.thigh.com);
    let j1 = b.thigh.inertia + m1 * (c1[0] * c1[0] + c1[1] * c1[1]);
    for (phi, hip, knee, ankle, w1, w2, a1, a2) in [
        (0.0_f64, 0.3, 0.5, 0.2, 1.0, -2.0, 3.0, 4.0),
        (0.2, -0.6, 1.2, -0.3, -2.5, 0.7, -1.0, 6.0),
        (-0.3, 0.9, 0.1, 0.5, 0.4, 3.0, 8.0, -5.0),
    ] {
        // Link 2 in the shin frame: shin COM, foot COM through the locked ankle.
        let ms = b.shin.mass;
        let mf = b.foot.mass;
        let m2 = ms + mf;
        let fc = rot(ankle, b.foot.com);
        let fc = [fc[0], fc[1] - b.shin.length];
        let c2 = [
            (ms * b.shin.com[0] + mf * fc[0]) / m2,
            (ms * b.shin.com[1] + mf * fc[1]) / m2,
        ];
        let j2 = b.shin.inertia
            + ms * (b.shin.com[0].powi(2) + b.shin.com[1].powi(2))
            + b.foot.inertia
            + mf * (fc[0] * fc[0] + fc[1] * fc[1]);
        let (s, c) = f64::sin_cos(knee);
        let beta = s * c2[0] - c * c2[1];
        let dbeta = c * c2[0] + s * c2[1];
        let m11 = j1 + j2 + m2 * l1 * l1 + 2.0 * m2 * l1 * beta;
        let m12 = j2 + m2 * l1 * beta;
        let m22 = j2;
        let h1 = m2 * l1 * dbeta * (2.0 * w1 * w2 + w2 * w2);
        let h2 = -m2 * l1 * dbeta * w1 * w1;
        let t1 = phi + hip;
        let t2 = t1 + knee;
        // z of R(t) p is -sin(t) p_x + cos(t) p_z; its t-derivative is -cos(t) p_x - sin(t) p_z.
        let dz = |t: f64, p: [f64; 2]| -t.cos() * p[0] - t.sin() * p[1];
        let g2 = g * m2 * dz(t2, c2);
        let g1 = g * (m1 * dz(t1, c1) + m2 * dz(t1, [0.0, -l1])) + g2;
        let tau_hip = m11 * a1 + m12 * a2 + h1 + g1;
        let tau_knee = m12 * a1 + m22 * a2 + h2 + g2;
        let q = [0.4, 0.8, phi, hip, knee, ankle, 0.3, 0.6, -0.1];
        let v = [0.0, 0.0, 0.0, w1, w2, 0.0, 1.5, -2.0, 0.7];
        let a = [0.0, 0.0, 0.0, a1, a2, 0.0, -3.0, 2.0, 5.0];
        let tau = *rnea(&model, &mut data, &q, &v, &a);
        check("hip and knee torques", &tau[3..5], &[tau_hip, tau_knee]);
        let m = *crba(&model, &mut data, &q);
        check(
            "leg mass matrix",
            &[m[(3, 3)], m[(3, 4)], m[(4, 4)]],
            &[m11, m12, m22],
        );
    }
}

#[test]
fn standing_still_needs_weight_support_and_ankle_torques() {
    // Zero pose, at rest: the base carries the weight m g, and each joint holds what hangs
    // below it. Only the foot COM is off the vertical line (x = +0.015 m ahead of the ankle),
    // so every leg joint holds -m_f g 0.015 (a forward COM tips toward +pitch) and the base
    // pitch moment is twice that.
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    let mut q = [0.0; 9];
    q[1] = b.standing_hip_height();
    let tau = *rnea(&model, &mut data, &q, &[0.0; 9], &[0.0; 9]);
    let mg = b.total_mass() * b.gravity;
    let t_leg = -b.foot.mass * b.gravity * b.foot.com[0];
    check(
        "standing",
        &tau,
        &[
            0.0,
            mg,
            2.0 * t_leg,
            t_leg,
            t_leg,
            t_leg,
            t_leg,
            t_leg,
            t_leg,
        ],
    );
}

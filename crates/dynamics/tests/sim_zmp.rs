//! ZMP = centre of pressure: in a motion-driven run with moving joints (a slow knee bend
//! while standing), the ZMP computed from the simulated motion (Appendix B's multi-body
//! formula over `walkspec_model::link_states`) equals the centre of pressure of the
//! simulated contact forces.

use walkspec_dynamics::{
    Data, Ground, JointTarget, Model, SimOutput, SimParams, Simulator, rnea_with_contacts,
};
use walkspec_model::{Biped, link_states};

/// [s] Period of the knee bend.
const PERIOD: f64 = 2.0;
/// [rad] Peak knee flexion.
const BEND: f64 = 0.4;

/// Both legs bend alike: hip = -k/2, knee = k, ankle = -k/2 keeps the feet flat and under
/// the hip (equal thigh and shin), k = BEND (1 - cos(w t)) / 2.
fn knee_bend(t: f64, j: &mut JointTarget) {
    let w = 2.0 * std::f64::consts::PI / PERIOD;
    let (s, c) = (w * t).sin_cos();
    let (k, kd, kdd) = (
        0.5 * BEND * (1.0 - c),
        0.5 * BEND * w * s,
        0.5 * BEND * w * w * c,
    );
    for leg in 0..2 {
        j.q[3 * leg..3 * leg + 3].copy_from_slice(&[-0.5 * k, k, -0.5 * k]);
        j.v[3 * leg..3 * leg + 3].copy_from_slice(&[-0.5 * kd, kd, -0.5 * kd]);
        j.a[3 * leg..3 * leg + 3].copy_from_slice(&[-0.5 * kdd, kdd, -0.5 * kdd]);
    }
}

/// [m] Multi-body ZMP, ground z = 0:
/// `[sum m (zdd + g) x - sum m xdd z - sum I w_dot] / sum m (zdd + g)`.
/// The inertia term's sign: with pitch about +y, the y moment of a force f at r is
/// `r_z f_x - r_x f_z` and the angular momentum is `+I w`, so it enters with a minus
/// (`inertia_sign = -1`; `+1` is the wrong sign, used to show the test can tell).
fn zmp_x(biped: &Biped, q: &[f64; 9], v: &[f64; 9], a: &[f64; 9], inertia_sign: f64) -> f64 {
    let links = link_states(biped, q, v, a);
    let mass = [
        (biped.trunk.mass, biped.trunk.inertia),
        (biped.thigh.mass, biped.thigh.inertia),
        (biped.shin.mass, biped.shin.inertia),
        (biped.foot.mass, biped.foot.inertia),
        (biped.thigh.mass, biped.thigh.inertia),
        (biped.shin.mass, biped.shin.inertia),
        (biped.foot.mass, biped.foot.inertia),
    ];
    let g = biped.gravity;
    let (mut num, mut den) = (0.0, 0.0);
    for (l, (m, inertia)) in links.iter().zip(mass) {
        let [x, z] = l.com;
        let [xdd, zdd] = l.com_acc;
        num += m * (zdd + g) * x - m * xdd * z + inertia_sign * inertia * l.pitch_acc;
        den += m * (zdd + g);
    }
    num / den
}

#[test]
fn zmp_equals_centre_of_pressure() {
    let biped = Biped::huang1999();
    let params = SimParams {
        output_interval: 0.01,
        ..SimParams::default()
    };
    let mut sim = Simulator::new(&biped, Ground::huang1999(), params).unwrap();
    let z = sim.static_base_height(&[0.0; 9]).unwrap();
    let mut out = SimOutput::default();
    sim.run_motion_driven(
        0.0,
        [0.0, z, 0.0],
        [0.0; 3],
        2.0 * PERIOD,
        knee_bend,
        &mut out,
    )
    .unwrap();
    let model = Model::new(&biped);
    let mut data = Data::new(&model);
    let mut worst_base: f64 = 0.0;
    let mut worst_tau: f64 = 0.0;
    let mut worst_exact: f64 = 0.0;
    let mut worst_raw: f64 = 0.0;
    let mut worst_wrong_sign: f64 = 0.0;
    let mut zmp_range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..out.len() {
        // The recorded motion satisfies eq. 9 with the recorded forces: zero generalized
        // force on the free base, and the recorded drive torques on the joints.
        let r = rnea_with_contacts(
            &model,
            &mut data,
            &out.q[k],
            &out.v[k],
            &out.a[k],
            &out.contact_force[k],
        );
        worst_base = worst_base.max(r[0].abs().max(r[1].abs()).max(r[2].abs()));
        worst_tau = (0..6).fold(worst_tau, |w, j| w.max((r[3 + j] - out.tau[k][j]).abs()));
        let zmp = zmp_x(&biped, &out.q[k], &out.v[k], &out.a[k], -1.0);
        let wrong = zmp_x(&biped, &out.q[k], &out.v[k], &out.a[k], 1.0);
        let cop = out.cop_x[k].expect("both feet stay down");
        let fz: f64 = out.contact_force[k].iter().map(|f| f[1]).sum();
        // The contact points sit `depth` below the ground line: their friction forces add
        // a moment z_c f_x about the ground point. Exact ZMP of the contact forces:
        // [sum x_c f_z - sum z_c f_x] / sum f_z with z_c = -depth.
        let lever: f64 = (0..4)
            .map(|c| out.penetration[k][c].max(0.0) * out.contact_force[k][c][0])
            .sum();
        let exact = cop + lever / fz;
        worst_exact = worst_exact.max((zmp - exact).abs());
        worst_wrong_sign = worst_wrong_sign.max((wrong - exact).abs());
        // Bound of that correction: the deepest point times the friction over the load.
        let fx_abs: f64 = out.contact_force[k].iter().map(|f| f[0].abs()).sum();
        let depth_max = out.penetration[k].iter().copied().fold(0.0, f64::max);
        let bound = depth_max * fx_abs / fz + 1e-12;
        assert!(
            (zmp - cop).abs() <= bound * (1.0 + 1e-6) + 1e-9,
            "t {}",
            out.t[k]
        );
        worst_raw = worst_raw.max((zmp - cop).abs());
        zmp_range = (zmp_range.0.min(zmp), zmp_range.1.max(zmp));
    }
    println!(
        "base residual {worst_base:.1e} N; ZMP vs CoP: exact form {worst_exact:.2e} m (wrong I sign {worst_wrong_sign:.2e} m), raw CoP {worst_raw:.2e} m, ZMP range [{:.4}, {:.4}] m",
        zmp_range.0, zmp_range.1
    );
    // Base residual: rounding of ~600 N forces (measured 2.8e-13 N); torques bit-equal.
    assert!(worst_base < 1e-9, "base residual {worst_base:e}");
    assert_eq!(worst_tau, 0.0);
    // The base acceleration solves the same Newton-Euler balance the ZMP formula sums, so
    // the two agree to rounding: measured 2e-17 m; 1e-12 m leaves room for the ~1e3 N m
    // moments' rounding on other platforms.
    assert!(worst_exact < 1e-12, "{worst_exact:e}");
    // With the inertia term's sign flipped the agreement is lost by orders of magnitude.
    assert!(worst_wrong_sign > 1e-6, "{worst_wrong_sign:e}");
    // The motion moves the ZMP by centimetres, so the test is not trivially satisfied.
    assert!(zmp_range.1 - zmp_range.0 > 5e-3, "{zmp_range:?}");
    // The raw CoP (contact points' x, normal-force weighted) differs by the friction's
    // lever arm, at most depth (1.1 mm) x friction / load (~1 %): measured 1.24e-5 m.
    assert!(worst_raw < 2e-5, "{worst_raw:e}");
}

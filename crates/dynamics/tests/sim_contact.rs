//! Contact laws in motion: a point mass dropped on the Hertz ground (eq. 7) rebounds with
//! speed ratio C_r, the Hertz force never pulls while the spring-damper (eq. 6) does on a
//! separating contact, a sliding point decelerates at mu g (eq. 8), and the whole robot,
//! dropped flat with its joints locked, rebounds with about C_r.

use walkspec_dynamics::{
    AdaptiveControl, DynamicsError, Ground, Hertz, Integrator, IntegratorKind, JointTarget,
    NormalLawConfig, OdeSystem, SimOutput, SimParams, Simulator,
};
use walkspec_model::Biped;

/// A point mass in the sagittal plane on a ground: state `[x, z, vx, vz]`.
struct PointMass {
    ground: Ground,
    mass: f64,
    gravity: f64,
    /// Smallest and largest normal force seen while penetrating [N].
    min_normal: f64,
    max_normal: f64,
}

impl OdeSystem<4> for PointMass {
    fn rhs(&mut self, _t: f64, x: &[f64; 4], d: &mut [f64; 4]) {
        let c = self.ground.contact([x[0], x[1]], [x[2], x[3]]);
        if c.depth > 0.0 {
            self.min_normal = self.min_normal.min(c.normal);
            self.max_normal = self.max_normal.max(c.normal);
        }
        d[0] = x[2];
        d[1] = x[3];
        d[2] = c.force[0] / self.mass;
        d[3] = c.force[1] / self.mass - self.gravity;
    }
}

fn integrator(kind: IntegratorKind, dt: f64) -> Integrator<4> {
    Integrator::new(
        kind,
        dt,
        AdaptiveControl {
            rtol: 1e-10,
            atol: 1e-12,
            dt_min: 1e-12,
            dt_max: 1e-3,
        },
    )
}

fn no_check(_: &mut PointMass, _: f64, _: &[f64; 4]) -> Result<(), DynamicsError> {
    Ok(())
}

/// Drops a point mass at `speed` [m/s] onto `ground` (no gravity, touching at t = 0) and
/// returns the final vertical speed, the normal-force range seen and whether it separated.
fn drop_point(ground: Ground, speed: f64) -> (f64, f64, f64, bool) {
    let mut sys = PointMass {
        ground,
        mass: 15.0,
        gravity: 0.0,
        min_normal: f64::INFINITY,
        max_normal: f64::NEG_INFINITY,
    };
    let mut integ = integrator(IntegratorKind::DormandPrince, 1e-5);
    let (mut t, mut x) = (0.0, [0.0, 0.0, 0.0, -speed]);
    // Contact lasts a few ms; 0.1 s is long after separation (no gravity: it flies away).
    integ
        .advance(&mut sys, &mut t, &mut x, 0.1, no_check)
        .unwrap();
    (x[3], sys.min_normal, sys.max_normal, x[1] > 0.0)
}

fn hertz_of(g: &Ground) -> Hertz {
    match g.normal {
        NormalLawConfig::Hertz(h) => h,
        NormalLawConfig::SpringDamper(_) => panic!("not a Hertz ground"),
    }
}

#[test]
fn point_mass_rebounds_with_restitution() {
    let ground = Ground::huang1999();
    let c_r = hertz_of(&ground).restitution;
    for speed in [0.5, 1.0, 2.0] {
        let (rebound, min_normal, _, separated) = drop_point(ground, speed);
        assert!(separated);
        let ratio = rebound / speed;
        // Exact C_r for |v_p| >> v_t; inside the band |v_p| < v_t = 0.02 m/s (near the
        // deepest point and at separation, where the force is small) tanh softens the
        // damping. Measured deviation: 4.1e-4 at 0.5 m/s, 1.0e-4 at 1 m/s, 3e-5 at 2 m/s
        // (~ (v_t / v)^2); the bound 1e-3 (0.5 / v) leaves a factor >= 2.5.
        println!("Hertz point drop at {speed} m/s: rebound ratio {ratio:.5} (C_r {c_r})");
        assert!(
            (ratio - c_r).abs() < 1e-3 * (0.5 / speed),
            "speed {speed}: ratio {ratio}"
        );
        assert!(min_normal >= 0.0, "Hertz pulled: {min_normal}");
    }
}

#[test]
fn spring_damper_pulls_on_separation_hertz_does_not() {
    let (_, sd_min, sd_max, separated) = drop_point(Ground::spring_damper(), 1.0);
    println!(
        "spring-damper normal force range during a 1 m/s drop: [{sd_min:.1}, {sd_max:.1}] N, separated: {separated}"
    );
    // Critically damped for 15 kg (D = 2 sqrt(K m) = 3000 N s/m, w = 100 rad/s): depth =
    // v0 t exp(-w t), so F = m v0 w exp(-w t) (2 - w t) turns negative at t = 2 / w and the
    // ground holds the mass back: it creeps out but never separates. The pull peaks at
    // -m v0 w exp(-3) = -74.7 N; 0.1 N allows for the integration error.
    assert!(!separated);
    assert!(
        (sd_min + 15.0 * 100.0 * (-3.0_f64).exp()).abs() < 0.1,
        "min {sd_min}"
    );
    let (_, h_min, h_max, separated) = drop_point(Ground::huang1999(), 1.0);
    assert!(separated);
    assert!(
        h_min >= 0.0 && h_max > 1000.0,
        "Hertz range [{h_min}, {h_max}]"
    );
}

#[test]
fn sliding_point_decelerates_at_mu_g() {
    let ground = Ground::huang1999();
    let (mass, g) = (15.0, 9.81);
    let h = hertz_of(&ground);
    // Start at the static depth: the normal force equals the weight and, the motion being
    // horizontal, stays equal to it.
    let depth = (mass * g / h.stiffness()).powf(2.0 / 3.0);
    let mut sys = PointMass {
        ground,
        mass,
        gravity: g,
        min_normal: f64::INFINITY,
        max_normal: f64::NEG_INFINITY,
    };
    let mut integ = integrator(IntegratorKind::Rk4, 1e-4);
    let v0 = 1.0;
    let (mut t, mut x) = (0.0, [0.0, -depth, v0, 0.0]);
    let t_end = 0.05;
    integ
        .advance(&mut sys, &mut t, &mut x, t_end, no_check)
        .unwrap();
    let decel = (v0 - x[2]) / t_end;
    let expect = ground.friction.mu * g;
    // tanh(v / v_t) = tanh(>= 27) = 1 to 1e-23 and F_n = m g to integrator precision:
    // the deceleration is mu g to ~1e-10 relative.
    assert!(
        (decel - expect).abs() < 1e-9 * expect,
        "decel {decel} vs {expect}"
    );
    assert!(
        (x[1] + depth).abs() < 1e-12,
        "vertical drift {}",
        x[1] + depth
    );
}

#[test]
fn locked_robot_dropped_flat_rebounds_with_about_restitution() {
    // No gravity: a pure impact of the rigid robot (joints locked at zero, motion-driven)
    // whose four sole points touch at t = 0 at 0.3 m/s.
    let mut biped = Biped::huang1999();
    biped.gravity = 0.0;
    let params = SimParams {
        rtol: 1e-9,
        atol: 1e-11,
        dt_min: 1e-12,
        ..SimParams::default()
    };
    let ground = Ground::huang1999();
    let mut sim = Simulator::new(&biped, ground, params).unwrap();
    let mut out = SimOutput::default();
    let speed = 0.3;
    let hold = |_t: f64, j: &mut JointTarget| *j = JointTarget::default();
    sim.run_motion_driven(
        0.0,
        [0.0, 0.9, 0.0],
        [0.0, -speed, 0.0],
        0.1,
        hold,
        &mut out,
    )
    .unwrap();
    let k = out.len() - 1;
    assert!(out.penetration[k].iter().all(|d| *d < 0.0), "separated");
    let ratio = out.v[k][1] / speed;
    let c_r = hertz_of(&ground).restitution;
    println!(
        "robot drop at {speed} m/s: rebound ratio {ratio:.4}, pitch rate {:.4} rad/s",
        out.v[k][2]
    );
    // The centre of mass is not over the middle of the support (heel 0.10 m behind, toe
    // 0.13 m ahead of the ankle), so the impact also sets the robot pitching and the four
    // points do not unload together; the ratio is measured 0.4009 (pitch rate -0.006
    // rad/s after the bounce). 1 % of C_r bounds it.
    assert!((ratio - c_r).abs() < 0.01 * c_r, "ratio {ratio}");
    assert!(out.normal_force.iter().all(|f| *f >= 0.0));
}

#[test]
fn point_slides_down_a_slope_at_g_sin_minus_mu_cos() {
    // Slope 0.3 rad (tan = 0.31) with mu = 0.2: the point slides; along the slope its
    // acceleration is g (sin s - mu cos s) once the slip is >> v_t.
    let mut ground = Ground::huang1999();
    ground.slope = 0.3;
    ground.height = 0.1;
    ground.friction.mu = 0.2;
    let (mass, g) = (15.0, 9.81);
    let (sin, cos) = ground.slope.sin_cos();
    let h = hertz_of(&ground);
    let depth = (mass * g * cos / h.stiffness()).powf(2.0 / 3.0);
    // Start at rest on the line at x = 1 m, sunk to the static normal depth.
    let n = ground.normal_direction();
    let on = [1.0, 0.1 + 0.3_f64.tan()];
    let x0 = [on[0] - depth * n[0], on[1] - depth * n[1], 0.0, 0.0];
    let mut sys = PointMass {
        ground,
        mass,
        gravity: g,
        min_normal: f64::INFINITY,
        max_normal: f64::NEG_INFINITY,
    };
    let mut integ = integrator(IntegratorKind::Rk4, 1e-4);
    let (mut t, mut x) = (0.0, x0);
    integ
        .advance(&mut sys, &mut t, &mut x, 0.5, no_check)
        .unwrap();
    let t_dir = ground.tangent();
    let along = |x: &[f64; 4]| x[2] * t_dir[0] + x[3] * t_dir[1];
    let v1 = along(&x);
    integ
        .advance(&mut sys, &mut t, &mut x, 1.0, no_check)
        .unwrap();
    let v2 = along(&x);
    let accel = (v2 - v1) / 0.5;
    let expect = -g * (sin - 0.2 * cos);
    // Slip ~0.4-0.9 m/s >> v_t = 0.02 m/s: tanh = 1 to 1e-17; the normal force stays at
    // m g cos s (motion along the line). 1e-9 relative is the integrator's accuracy.
    assert!(
        (accel - expect).abs() < 1e-9 * expect.abs(),
        "{accel} vs {expect}"
    );
    assert!((ground.depth([x[0], x[1]]) - depth).abs() < 1e-12);
}

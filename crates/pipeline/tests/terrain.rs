//! Walks on terrain through the pipeline: the fixtures walk in the simulation (its ground
//! the same piecewise planes) within the consistent-walking thresholds (`WALKED`); the
//! inverse-dynamics estimate along the plan (the planned reaction shared over the touching
//! points) shows the knee power, the hip torque and power and the legs' positive work of
//! climbing stairs and a ramp above the same walk on level ground, and the knees' negative
//! work of going down stairs; the planned ZMP on the
//! support plane is where the planned reaction crosses it.

use walkspec_gait::WalkParams;
use walkspec_model::{JointName, Terrain};
use walkspec_pipeline::{Inputs, SpecWindow, WALKED, Workspace, estimate, run, walked_values};

fn fixture(name: &str) -> WalkParams {
    let path = format!(
        "{}/../../fixtures/walks/{name}.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    WalkParams::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Steady-window `[knee peak torque, knee peak power, hip peak torque, hip peak power, knee
/// positive work, hip positive work, knee RMS torque, ankle peak torque, knee negative work]`
/// of the estimate [N m, W, J], the larger of both legs (work: both legs summed).
fn demand(walk: WalkParams) -> [f64; 9] {
    let inputs = Inputs {
        walk,
        ..Inputs::huang1999()
    };
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut ws = Workspace::new(&inputs);
    let e = estimate(&mut ws, &inputs, &pattern).unwrap();
    let s = |j: JointName| e.specs.joint(SpecWindow::Steady, j).clone();
    let (kr, kl) = (s(JointName::KneeR), s(JointName::KneeL));
    let (hr, hl) = (s(JointName::HipR), s(JointName::HipL));
    [
        kr.peak_torque.value.max(kl.peak_torque.value),
        kr.peak_power.value.max(kl.peak_power.value),
        hr.peak_torque.value.max(hl.peak_torque.value),
        hr.peak_power.value.max(hl.peak_power.value),
        kr.positive_work + kl.positive_work,
        hr.positive_work + hl.positive_work,
        kr.rms_torque.max(kl.rms_torque),
        s(JointName::AnkleR)
            .peak_torque
            .value
            .max(s(JointName::AnkleL).peak_torque.value),
        kr.negative_work + kl.negative_work,
    ]
}

#[test]
fn climbing_needs_more_knee_power_and_work_than_level_walking() {
    for name in ["stairs_up", "ramp_10deg"] {
        let walk = fixture(name);
        let mut level = walk.clone();
        level.terrain = Terrain::default();
        let (up, flat) = (demand(walk), demand(level));
        eprintln!(
            "{name}: [knee N m, knee W, hip N m, hip W, knee J+, hip J+, knee RMS N m, ankle N m, knee J-] {up:.1?} vs level {flat:.1?}"
        );
        // Both: the knee's peak power and the knees' positive work clearly up (the legs lift
        // the body: 0.15 m a step on the stairs, 0.06 m on the ramp).
        assert!(
            up[1] > 1.15 * flat[1],
            "{name}: knee power {up:?} vs {flat:?}"
        );
        assert!(
            up[4] > 1.8 * flat[4],
            "{name}: knee work {up:?} vs {flat:?}"
        );
        if name == "stairs_up" {
            // The hip's peak power and work up (its power by 44 %, its work twice), its peak
            // torque a little (6 %); the knee's peak torque up a little (4 %: the hip heights
            // over the local ground keep the stance knee about as bent as on level ground).
            // No landing spike: the ankle's peak is level walking's within 10 %, the hip's
            // below 1.3 times.
            assert!(
                up[2] > flat[2] && up[2] < 1.3 * flat[2],
                "{name}: hip torque {up:?} vs {flat:?}"
            );
            assert!(
                up[3] > 1.3 * flat[3],
                "{name}: hip power {up:?} vs {flat:?}"
            );
            assert!(up[5] > 1.8 * flat[5], "{name}: hip work {up:?} vs {flat:?}");
            assert!(
                up[0] > flat[0] && up[0] < 1.15 * flat[0],
                "{name}: knee torque {up:?} vs {flat:?}"
            );
            assert!(
                (up[7] / flat[7] - 1.0).abs() < 0.1,
                "{name}: ankle torque {up:?} vs {flat:?}"
            );
        } else {
            // On the ramp the hips' positive work rises too; the peak torques do not (the
            // knee's is 4 % below level walking's, the hip's 21 %).
            assert!(
                up[5] > 1.05 * flat[5],
                "{name}: hip work {up:?} vs {flat:?}"
            );
            assert!(
                up[0] < flat[0] && up[2] < flat[2],
                "{name}: {up:?} vs {flat:?}"
            );
        }
    }
}

#[test]
fn going_down_stairs_the_knees_brake_the_body() {
    // Down the stairs the knees do a fifth of level walking's positive work and four times
    // its negative work (lowering the 60 kg robot 0.15 m a step, 88 J); the knee's peak
    // torque is 10 % above level walking's, the hip's (the swing hip braking the leg's fall
    // down two risers, 150 ms before heel strike) a third above. Level walking here has the
    // descent's timing (T_o = 0.47 s).
    let walk = fixture("stairs_down");
    let mut level = walk.clone();
    level.terrain = Terrain::default();
    let (down, flat) = (demand(walk), demand(level));
    eprintln!("stairs_down: {down:.1?} vs level {flat:.1?}");
    assert!(
        down[8] < 3.0 * flat[8],
        "knee negative work {down:?} vs {flat:?}"
    );
    assert!(
        down[4] < 0.5 * flat[4],
        "knee positive work {down:?} vs {flat:?}"
    );
    assert!(
        down[0] > 1.05 * flat[0] && down[0] < 1.2 * flat[0],
        "knee torque {down:?} vs {flat:?}"
    );
    assert!(
        down[2] > 1.2 * flat[2] && down[2] < 1.5 * flat[2],
        "hip torque {down:?} vs {flat:?}"
    );
}

#[test]
fn both_fixtures_walk_in_simulation_within_the_walked_thresholds() {
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let inputs = Inputs {
            walk: fixture(name),
            ..Inputs::huang1999()
        };
        let r = run(&inputs).unwrap();
        let v = walked_values(&r.base_deviation, &r.tracking);
        let mut level = inputs.clone();
        level.walk.terrain = Terrain::default();
        let rl = run(&level).unwrap();
        let vl = walked_values(&rl.base_deviation, &rl.tracking);
        for (k, f) in WALKED.iter().enumerate() {
            eprintln!(
                "{name}: {}: {} (level {})",
                f.name,
                f.show(v[k]),
                f.show(vl[k])
            );
        }
        for (k, f) in WALKED.iter().enumerate() {
            assert!(f.holds(v[k]), "{name}: {} = {}", f.name, f.show(v[k]));
        }
        // The simulated swing foot touches nothing in the air (no stair nose, no ramp):
        // zero force on its heel and toe whenever the plan has it airborne 50 ms either side
        // (within ~25 ms of lift-off the toe still carries up to 0.3 N, leaving the
        // compliant ground a few micrometres late).
        let sim = &r.simulation;
        let mut airborne = 0;
        for (k, &t) in sim.t.iter().enumerate() {
            for side in 0..2 {
                let air = |t: f64| !r.pattern.eval(t).contacts[side].touches();
                if air(t) && air(t - 0.05) && air(t + 0.05) {
                    airborne += 1;
                    for i in [2 * side, 2 * side + 1] {
                        assert_eq!(sim.contact_force[k][i], [0.0, 0.0], "{name} t = {t}");
                    }
                }
            }
        }
        assert!(airborne > 1000, "{name}: {airborne}");
    }
}

/// The foot place `(x, z)` [m] of a touching foot with ankle x `ax` [m]: `j D_s` on the
/// ground, `j` the nearest place (a pivoting ankle is within 0.1 m of its place's x).
fn place(terrain: &Terrain, ds: f64, ax: f64) -> [f64; 2] {
    let x = (ax / ds).round() * ds;
    [x, terrain.height(x)]
}

#[test]
fn the_zmp_on_the_support_plane_is_where_the_planned_reaction_crosses_it() {
    // The planned reaction (walkspec_reaction::distribute: forces parallel to the wrench
    // the motion needs, shared over the touching points, applied through rnea) acts along
    // a line through the share-weighted centroid of the points; where that line crosses the
    // support line (the stance foot's plane, the common plane, or the line through both
    // foot places on different planes) must be the planned ZMP, at every sample where the
    // distribution supplies the whole wrench (no residual moment).
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let inputs = Inputs {
            walk: fixture(name),
            ..Inputs::huang1999()
        };
        let b = inputs.robot;
        let terrain = &inputs.walk.terrain;
        let pattern = walkspec_gait::plan(&b, &inputs.walk).unwrap();
        let mut ws = Workspace::new(&inputs);
        let e = estimate(&mut ws, &inputs, &pattern).unwrap();
        let traj = pattern.sample(&b);
        let (mut checked, mut on_virtual, mut worst) = (0, 0, 0.0_f64);
        for (k, s) in traj.samples.iter().enumerate() {
            assert!((e.t[k] - s.t).abs() < 1e-12);
            let f = e.forces[k];
            let total: f64 = f.iter().map(|p| p[1]).sum();
            if e.residual[k][2].abs() > 1e-6 || total < 100.0 || s.t <= 0.0 {
                continue;
            }
            let body = pattern.body(s.t);
            let pts: Vec<[f64; 2]> = body
                .ankles
                .iter()
                .flat_map(|a| {
                    let (sn, cs) = a.pos.pitch.sin_cos();
                    [b.heel_point(), b.toe_point()].map(|p| {
                        [
                            a.pos.x + p[0] * cs + p[1] * sn,
                            a.pos.z - p[0] * sn + p[1] * cs,
                        ]
                    })
                })
                .collect();
            let c = [
                (0..4).map(|i| f[i][1] * pts[i][0]).sum::<f64>() / total,
                (0..4).map(|i| f[i][1] * pts[i][1]).sum::<f64>() / total,
            ];
            let fsum = [f.iter().map(|p| p[0]).sum::<f64>(), total];
            // The support line, by the plan's rule.
            let touching: Vec<[f64; 2]> = (0..2)
                .filter(|&i| s.contacts[i].touches())
                .map(|i| place(terrain, inputs.walk.step_length, body.ankles[i].pos.x))
                .collect();
            let plane = |p: [f64; 2]| {
                let g = terrain.plane_at(p[0]);
                (p, g.direction(), g)
            };
            let (p0, u) = match touching.as_slice() {
                [p] => {
                    let (p, u, _) = plane(*p);
                    (p, u)
                }
                [a, bb] => {
                    let (pa, ua, ga) = plane(*a);
                    let (_, _, gb) = plane(*bb);
                    if ga.same_as(&gb, 1e-12) {
                        (pa, ua)
                    } else {
                        on_virtual += 1;
                        let (r, q) = if a[0] <= bb[0] { (a, bb) } else { (bb, a) };
                        let d = [q[0] - r[0], q[1] - r[1]];
                        let l = d[0].hypot(d[1]);
                        (*r, [d[0] / l, d[1] / l])
                    }
                }
                _ => continue,
            };
            // C + lambda F = p0 + mu u.
            let det = fsum[0] * (-u[1]) - (-u[0]) * fsum[1];
            let rhs = [p0[0] - c[0], p0[1] - c[1]];
            let lambda = (rhs[0] * (-u[1]) - (-u[0]) * rhs[1]) / det;
            let x = c[0] + lambda * fsum[0];
            worst = worst.max((x - s.zmp_x).abs());
            assert!(
                (x - s.zmp_x).abs() < 1e-12,
                "{name} t = {}: crossing {x} vs ZMP {} residual {:?}",
                s.t,
                s.zmp_x,
                e.residual[k]
            );
            checked += 1;
        }
        eprintln!(
            "{name}: {checked} samples checked, {on_virtual} on a virtual plane, worst {worst:e} m"
        );
        assert!(checked > 1000, "{name}: {checked}");
        assert!(on_virtual > 40, "{name}: {on_virtual}");
    }
}

#[test]
fn a_terrain_on_a_tilted_ground_file_is_refused() {
    // The terrain gives the ground's shape: a ground file with its own slope is refused by
    // the simulation and the estimate alike, naming the field.
    let mut inputs = Inputs {
        walk: fixture("stairs_up"),
        ..Inputs::huang1999()
    };
    inputs.ground.slope = 0.05;
    let e = run(&inputs).unwrap_err().to_string();
    assert!(e.contains("`slope` = 0.05") && e.contains("terrain"), "{e}");
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut ws = Workspace::new(&inputs);
    let e = estimate(&mut ws, &inputs, &pattern)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`slope` = 0.05"), "{e}");
}

//! The full default pipeline: specs finite and equal to the estimate's, the stance ankle's
//! torque from statics and the ZMP, the two legs alike, the energy
//! balance of a steady step, the estimate against the simulation in single support, the
//! base deviation, determinism of a reused workspace, and error context.

use std::sync::OnceLock;

use walkspec_dynamics::{Data, Model, contact_points, kinetic_energy, potential_energy};
use walkspec_gait::Phase;
use walkspec_model::{JointKind, Side, ankle_motion, center_of_mass_state, link_states};
use walkspec_pipeline::{
    Inputs, PipelineError, Results, Stage, WALKED, Workspace, estimate_state, run, run_with,
    walked_values,
};
use walkspec_zmp::zmp_x;

fn default_run() -> &'static (Inputs, Results) {
    static RUN: OnceLock<(Inputs, Results)> = OnceLock::new();
    RUN.get_or_init(|| {
        let inputs = Inputs::huang1999();
        let results = run(&inputs).expect("the default walk runs");
        (inputs, results)
    })
}

/// Indices of the simulation samples inside `window` [s].
fn samples_in(results: &Results, window: (f64, f64)) -> Vec<usize> {
    let t = &results.simulation.t;
    (0..t.len())
        .filter(|&k| t[k] >= window.0 - 1e-9 && t[k] <= window.1 + 1e-9)
        .collect()
}

#[test]
fn default_specs_are_finite_and_agree_with_the_estimate() {
    let (_, r) = default_run();
    let e = r.estimate.as_ref().expect("filled by run");
    for spec in r
        .specs
        .steady
        .iter()
        .chain(&r.specs.whole)
        .chain(&e.specs.steady)
    {
        for x in [
            spec.peak_torque.value,
            spec.peak_speed.value,
            spec.peak_power.value,
            spec.rms_torque,
            spec.positive_work,
            spec.negative_work,
        ] {
            assert!(x.is_finite());
        }
    }
    let sim = r.specs.max_over_legs().steady;
    let est = e.specs.max_over_legs().steady;
    for (s, e) in sim.iter().zip(&est) {
        println!(
            "{:?}: simulated peak {:.1} N m, {:.3} rad/s, {:.1} W; estimate peak {:.1} N m, {:.3} rad/s",
            s.kind, s.peak_torque, s.peak_speed, s.peak_power, e.peak_torque, e.peak_speed
        );
    }
    // The simulation carries the same body weight: every joint's steady RMS torque within
    // 5 % of the inverse dynamics of the plan (the drive torques are the plan's; the whole
    // comparison, peaks included, is `the_simulated_robot_walks_the_plan`).
    for j in 0..6 {
        let (a, b) = (r.specs.steady[j].rms_torque, e.specs.steady[j].rms_torque);
        println!("joint {j}: RMS torque simulated {a:.2} N m, estimate {b:.2} N m");
        assert!((a - b).abs() <= 0.05 * b, "joint {j}: {a} vs {b}");
    }
    // Speeds are prescribed: simulation and estimate agree to the sampling (1 ms vs 5 ms).
    for (s, e) in sim.iter().zip(&est) {
        assert!(
            (s.peak_speed - e.peak_speed).abs() < 0.02 * e.peak_speed,
            "{s:?} {e:?}"
        );
    }
}

/// In single support the stance foot rests flat: the estimate's ankle torque must balance,
/// about the ankle, the whole ground reaction acting at the ZMP (its force from the centre
/// of mass acceleration, `F = M (a_com + g z)`; `walkspec_zmp::zmp_x`) and the foot's weight.
/// An independent statics check of the inverse dynamics and the force distribution.
#[test]
fn stance_ankle_torque_balances_the_reaction_at_the_zmp() {
    let (inputs, r) = default_run();
    let robot = &inputs.robot;
    let e = r.estimate.as_ref().expect("filled by run");
    let (m, g) = (robot.total_mass(), robot.gravity);
    let m_foot = robot.foot.mass;
    let mut worst = 0.0_f64;
    let mut peak = 0.0_f64;
    let mut checked = 0;
    for (k, &t) in e.t.iter().enumerate() {
        let s = r.pattern.eval(t);
        let (side, joint, foot_link) = match s.phase {
            Phase::SingleRight => (Side::Right, 2, 3),
            Phase::SingleLeft => (Side::Left, 5, 6),
            _ => continue,
        };
        let com = center_of_mass_state(robot, &s.q, &s.v, &s.a);
        let (fx, fz) = (m * com.acc[0], m * (com.acc[1] + g));
        let xp = zmp_x(robot, &s.q, &s.v, &s.a, inputs.ground.height).unwrap();
        let ankle = ankle_motion(robot, &s.q, &s.v, &s.a, side).pos;
        let foot = link_states(robot, &s.q, &s.v, &s.a)[foot_link];
        // Moments about +y at the ankle: ground force (fx, fz) at (xp, ground), the foot's
        // weight at its centre of mass; the joint torque acts on the foot and cancels both.
        let rz = inputs.ground.height - ankle.z;
        let ground = rz * fx - (xp - ankle.x) * fz;
        let weight = (foot.com[0] - ankle.x) * m_foot * g;
        let expected = -(ground + weight);
        worst = worst.max((e.tau[k][joint] - expected).abs());
        peak = peak.max(expected.abs());
        checked += 1;
    }
    println!(
        "{checked} single-support samples: worst |tau_ankle - statics| {worst:.2e} N m (peak {peak:.1} N m)"
    );
    assert!(checked > 100);
    // The foot is at rest and its inertia plays no part: agreement to round-off.
    assert!(worst <= 1e-9 * peak, "{worst} N m of {peak} N m");
}

#[test]
fn the_simulated_robot_walks_the_plan() {
    // The acceptance figures for the default walk: the free base on the planned hip,
    // every contact event when planned, the centre of pressure on the planned ZMP, the drive
    // torques those of the plan's inverse dynamics.
    let (_, r) = default_run();
    let d = r.base_deviation;
    let tr = &r.tracking;
    println!("base deviation: {d:?}");
    println!(
        "events: worst {:.4} s over {}; CoP within 1 cm on {}/{} single-support samples (worst {:.4} m)",
        tr.worst_event_offset(),
        tr.events.len(),
        tr.cop.within,
        tr.cop.samples,
        tr.cop.worst
    );
    assert!(d.x <= 0.01 && d.z <= 0.01 && d.pitch <= 0.01, "{d:?}");
    // The same bounds as the published ones (`WALKED`, what `walkspec specs` prints).
    for (f, v) in WALKED.iter().zip(walked_values(&d, tr)) {
        assert!(
            f.holds(v),
            "{}: {} beyond {}",
            f.name,
            f.show(v),
            f.show(f.bound)
        );
    }
    assert_eq!(tr.events.len(), 4 * r.pattern.params().steps);
    for e in &tr.events {
        assert!(
            e.seen.is_some_and(|s| (s - e.event.time).abs() <= 0.010),
            "{e:?} seen {:?}",
            e.offset()
        );
    }
    assert!(
        tr.cop.samples > 400 && tr.cop.fraction() >= 0.95,
        "{:?}",
        tr.cop
    );
    for (j, a) in tr.torques.iter().enumerate() {
        println!(
            "joint {j}: single-support peak {:.1} / {:.1} N m ({:+.1} %), whole {:.1} / {:.1} N m ({:+.1} %), steady RMS {:.2} / {:.2} N m ({:+.1} %)",
            a.single_peak.0,
            a.single_peak.1,
            100.0 * (a.single_ratio() - 1.0),
            a.whole_peak.0,
            a.whole_peak.1,
            100.0 * (a.whole_ratio() - 1.0),
            a.steady_rms.0,
            a.steady_rms.1,
            100.0 * (a.rms_ratio() - 1.0)
        );
        assert!((a.single_ratio() - 1.0).abs() <= 0.10, "joint {j}: {a:?}");
        assert!((a.whole_ratio() - 1.0).abs() <= 0.30, "joint {j}: {a:?}");
        assert!((a.rms_ratio() - 1.0).abs() <= 0.05, "joint {j}: {a:?}");
    }
}

#[test]
fn the_simulation_starts_in_static_equilibrium() {
    // The first state is the reference at t = 0: the base on the planned hip, each contact
    // point sunk for its planned load. The ground then carries the weight and its moment
    // from the first sample: the base barely moves over the initial standing.
    let (inputs, r) = default_run();
    let q0 = r.pattern.eval(0.0).q;
    assert_eq!(&r.initial_q[..3], &q0[..3]);
    let w = inputs.robot.total_mass() * inputs.robot.gravity;
    let fz0: f64 = r.simulation.contact_force[0].iter().map(|f| f[1]).sum();
    assert!((fz0 - w).abs() < 1e-6 * w, "{fz0} vs {w}");
    let stand = inputs.walk.stand;
    for (k, &t) in r
        .simulation
        .t
        .iter()
        .enumerate()
        .filter(|(_, t)| **t <= stand)
    {
        let q = r.simulation.q[k];
        // Micrometres and microradians: at rest the contact forces balance the weight and
        // its moment; the friction law has no stiction, so the standing robot creeps by the
        // micrometres the tiny horizontal residuals of the fitted corrections ask for.
        assert!(
            (q[0] - q0[0]).abs() < 1e-5
                && (q[1] - q0[1]).abs() < 1e-6
                && (q[2] - q0[2]).abs() < 1e-5,
            "t {t}: {:?}",
            &q[..3]
        );
    }
}

fn leg_differences(specs: &[walkspec_actuator::JointSpec; 6], what: &str) -> [f64; 3] {
    let mut worst = [0.0_f64; 3]; // peak torque, peak speed, RMS torque
    for kind in JointKind::ALL {
        let [a, b] = kind.joints().map(|j| &specs[j.index()]);
        for (i, (x, y)) in [
            (a.peak_torque.value, b.peak_torque.value),
            (a.peak_speed.value, b.peak_speed.value),
            (a.rms_torque, b.rms_torque),
        ]
        .into_iter()
        .enumerate()
        {
            let rel = (x - y).abs() / x.abs().max(y.abs());
            println!("{what} {kind:?} [{i}]: right {x:.4}, left {y:.4}, rel diff {rel:.2e}");
            worst[i] = worst[i].max(rel);
        }
    }
    worst
}

#[test]
fn the_two_legs_give_the_same_steady_specs() {
    let (_, r) = default_run();
    // The planned motion is periodic with 2 T_c and the steady window holds whole cycles:
    // the estimate's legs agree but for the 5 ms sampling of the peaks.
    let est = leg_differences(&r.estimate.as_ref().unwrap().specs.steady, "estimate");
    assert!(est.iter().all(|&d| d < 0.01), "estimate {est:?}");
    // The simulation: speeds are prescribed (same to the sampling); the torques are not
    // periodic, the free base drifting from step to step and each heel strike hitting at
    // its own speed: RMS torques within 25 %, peaks only reported.
    let sim = leg_differences(&r.specs.steady, "simulation");
    println!(
        "worst relative differences [peak torque, peak speed, RMS torque]: estimate {est:?}, simulation {sim:?}"
    );
    assert!(sim[1] < 0.01, "simulation speeds {sim:?}");
    assert!(sim[2] < 0.25, "simulation RMS torques {sim:?}");
}

#[test]
fn energy_balance_closes_over_a_steady_step() {
    let (inputs, r) = default_run();
    let model = Model::new(&inputs.robot);
    let mut data = Data::new(&model);
    let (s0, _) = r.steady_window;
    let window = (s0, s0 + inputs.walk.step_period);
    let idx = samples_in(r, window);
    let sim = &r.simulation;
    let mut p_joint = Vec::with_capacity(idx.len());
    let mut p_contact = Vec::with_capacity(idx.len());
    for &k in &idx {
        let (q, v) = (&sim.q[k], &sim.v[k]);
        p_joint.push((0..6).map(|j| sim.tau[k][j] * v[3 + j]).sum::<f64>());
        let pts = contact_points(&model, &mut data, q, v);
        p_contact.push(
            (0..4)
                .map(|c| {
                    let f = sim.contact_force[k][c];
                    f[0] * pts[c].vel[0] + f[1] * pts[c].vel[1]
                })
                .sum::<f64>(),
        );
    }
    let trapz = |p: &[f64]| {
        (1..idx.len())
            .map(|i| 0.5 * (p[i] + p[i - 1]) * (sim.t[idx[i]] - sim.t[idx[i - 1]]))
            .sum::<f64>()
    };
    let energy = |k: usize| {
        kinetic_energy(&model, &sim.q[k], &sim.v[k]) + potential_energy(&model, &sim.q[k])
    };
    let (first, last) = (idx[0], idx[idx.len() - 1]);
    let de = energy(last) - energy(first);
    let w_joint = trapz(&p_joint);
    let w_contact = trapz(&p_contact);
    let abs_work = trapz(&p_joint.iter().map(|p| p.abs()).collect::<Vec<_>>());
    let residual = w_joint + w_contact - de;
    println!(
        "step {window:?}: joint work {w_joint:.4} J, contact work {w_contact:.4} J, dE {de:.4} J, residual {residual:.3e} J ({:.2e} of the absolute joint work {abs_work:.3} J)",
        residual.abs() / abs_work
    );
    // Trapezoidal integration of 1 ms samples of a power with heel-strike transients of a
    // few ms: about 1 % of the absolute work.
    assert!(residual.abs() < 0.02 * abs_work, "residual {residual}");
}

/// Single-support samples of the steady window: (simulation index, stance offset 0 or 3),
/// where the simulation too has only the stance foot loaded.
fn single_support(r: &Results) -> Vec<(usize, usize)> {
    let (s0, s1) = r.steady_window;
    let mut out = Vec::new();
    for (k, &t) in r.simulation.t.iter().enumerate() {
        if t < s0 || t > s1 {
            continue;
        }
        let stance = match r.pattern.eval(t).phase {
            Phase::SingleRight => 0,
            Phase::SingleLeft => 3,
            _ => continue,
        };
        // The compliant ground keeps a lifting foot loaded for a while after the plan
        // lifts it, and a free base lands the swing heel early: skip those samples.
        let swing = if stance == 0 { [2, 3] } else { [0, 1] };
        if swing
            .iter()
            .all(|&c| r.simulation.contact_force[k][c][1] == 0.0)
        {
            out.push((k, stance));
        }
    }
    out
}

#[test]
fn estimate_inverse_dynamics_reproduces_the_simulated_torques() {
    // The estimate's method (distribute the wrench the base rows require, then
    // rnea_with_contacts) applied to the simulated states gives the simulated drive
    // torques: in single support the foot's resultant wrench is fixed by the motion, and
    // the joint torques depend on nothing else. Round-off only: the simulation solves the
    // same equations in another order (base block solve, then rnea_with_contacts).
    const TOL_SAME_EQUATIONS: f64 = 1e-6;
    let (inputs, r) = default_run();
    let mut ws = Workspace::new(inputs);
    let sim = &r.simulation;
    let samples = single_support(r);
    assert!(samples.len() > 100, "{} samples", samples.len());
    let mut worst = 0.0_f64;
    for &(k, _) in &samples {
        let loaded = std::array::from_fn(|c| sim.contact_force[k][c][1] > 0.0);
        let e = estimate_state(&mut ws, &sim.q[k], &sim.v[k], &sim.a[k], loaded);
        let scale = sim.tau[k].iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        for j in 0..6 {
            worst = worst.max((e.tau[j] - sim.tau[k][j]).abs() / scale);
        }
    }
    println!(
        "{} samples: worst |tau_est - tau_sim| / max|tau_sim| = {worst:.2e}",
        samples.len()
    );
    assert!(worst < TOL_SAME_EQUATIONS, "{worst}");
}

#[test]
fn a_reused_workspace_gives_the_same_bits() {
    let (inputs, r) = default_run();
    let mut ws = Workspace::new(inputs);
    let a = run_with(&mut ws, inputs).unwrap();
    let b = run_with(&mut ws, inputs).unwrap();
    let bits = |r: &Results| -> Vec<u64> {
        r.simulation
            .tau
            .iter()
            .flatten()
            .chain(r.simulation.q.iter().flatten())
            .map(|x| x.to_bits())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(bits(&a), bits(r));
}

#[test]
fn a_failing_stage_is_named() {
    let mut inputs = Inputs::huang1999();
    inputs.walk.hip_height_max = 2.0;
    inputs.walk.hip_height_min = 1.9;
    match run(&inputs) {
        Err(e @ PipelineError::Gait { .. }) => {
            assert!(matches!(
                e,
                PipelineError::Gait {
                    stage: Stage::Plan,
                    ..
                }
            ));
            assert!(e.to_string().starts_with("planning the walk: "), "{e}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a hip 2 m high cannot be planned"),
    }
}

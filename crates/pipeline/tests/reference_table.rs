//! The tabulated joint reference (`ReferenceSettings::table_step`, quintic Hermite between
//! exact nodes) against the exact one on the default walk: its interpolation error on a
//! dense set of times, exactness at the nodes, and (ignored, `--release --nocapture`) the
//! change of every spec and WALKED figure next to the integrator's own error against a
//! tight-tolerance simulation (Dormand-Prince rtol 1e-10, as `sim_accuracy`), for the table
//! in docs/performance.md.

use std::time::Instant;

use walkspec_dynamics::SimParams;
use walkspec_pipeline::{Inputs, Results, WALKED, run, walked_values};
use walkspec_reaction::GroundReference;

fn reference_with(inputs: &Inputs, step: f64, tol: f64) -> GroundReference {
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).expect("plans");
    let model = walkspec_dynamics::Model::new(&inputs.robot);
    let mut data = walkspec_dynamics::Data::new(&model);
    let settings = walkspec_reaction::ReferenceSettings {
        table_step: step,
        table_accel_tol: tol,
        ..inputs.reference
    };
    GroundReference::new(&model, &mut data, &inputs.ground, &pattern, &settings).expect("ref")
}

/// Largest (q, v, a) errors [rad, rad/s, rad/s^2] of the table's joints against the exact
/// reference over `n` times spread over the walk (off the nodes).
fn table_error(r: &GroundReference, n: usize) -> [f64; 3] {
    let d = r.pattern().duration();
    let mut e = [0.0_f64; 3];
    for j in 0..n {
        let t = d * (j as f64 + 0.5) / n as f64;
        let (s, x) = (r.eval(t), r.eval_exact(t));
        for i in 3..9 {
            e[0] = e[0].max((s.q[i] - x.q[i]).abs());
            e[1] = e[1].max((s.v[i] - x.v[i]).abs());
            e[2] = e[2].max((s.a[i] - x.a[i]).abs());
        }
    }
    e
}

/// At every node the table is the exact reference (bit for bit); between nodes its joints are
/// within bounds set by the grid step: the reference is C2 but its jerk jumps at the
/// pattern's spline knots (the swing ankle's jerk jumps by up to ~6e4 rad/s^3, e.g. from
/// -3.6e4 to +2.0e4 rad/s^3 at t = 3.4175 s) and at the ankle corrections' B-spline knots;
/// a jump `J` inside a cell leaves an acceleration error of about `J h / 20` (3 rad/s^2 at
/// h = 1 ms, measured 2.9 over 2e5 times, 1.3 over the 2e4 here), a rate error `~J h^2 / 50`
/// and a position error `~J h^3 / 500`: the bounds 2e-7 rad, 1e-3 rad/s and 4 rad/s^2. A
/// step of a quarter of that shrinks the acceleration's error at least twice (first order
/// in h: the jumps dominate; smooth stretches are `O(h^4)`).
#[test]
fn the_table_is_exact_at_nodes_and_close_between() {
    let inputs = Inputs::huang1999();
    let r = reference_with(&inputs, 1e-3, f64::INFINITY);
    let table = r.table().expect("a table");
    assert!(table.end() >= r.pattern().duration());
    for k in (0..(r.pattern().duration() / 1e-3) as usize).step_by(7) {
        let t = k as f64 * 1e-3;
        assert_eq!(r.eval(t), r.eval_exact(t), "node {k}");
    }
    let e1 = table_error(&r, 20_011);
    assert!(
        e1[0] < 2e-7 && e1[1] < 1e-3 && e1[2] < 4.0,
        "h = 1 ms: {e1:?}"
    );
    let e4 = table_error(&reference_with(&inputs, 2.5e-4, f64::INFINITY), 20_011);
    assert!(e4[2] < 0.5 * e1[2], "h = 0.25 ms: {e4:?} vs {e1:?}");
    // With the exact fallback (tolerance 0.01 rad/s^2, the jumps' cells left to the exact
    // reference: 10 % of them at 1 ms) the acceleration error is a few times the tolerance
    // (the detector estimates `J h / 20` from the quintics' end-jerk mismatch; measured 3.5
    // times over 2e5 times on this walk and on the paper-timing walk): bound 5 times, and
    // the smooth rest is O(h^4)-small in the position and rate.
    let f = reference_with(&inputs, 1e-3, 0.01);
    let share = f.table().expect("a table").exact_share();
    assert!(share > 0.02 && share < 0.2, "{share}");
    let ef = table_error(&f, 20_011);
    assert!(
        ef[0] < 1e-8 && ef[1] < 2e-5 && ef[2] < 0.05,
        "h = 1 ms, tol 0.01: {ef:?}"
    );
    // Outside the walk the reference is the exact one (at rest).
    let d = r.pattern().duration();
    for t in [-0.01, table.end() + 1e-3] {
        assert_eq!(r.eval(t), r.eval_exact(t), "{t} of {d}");
    }
}

/// Without compensation (the pattern's own joint motion), the table follows the pattern's
/// joints to the same bounds: no ground correction is involved, so the table is a pure
/// interpolation of the pattern.
#[test]
fn without_compensation_the_table_follows_the_pattern() {
    let mut inputs = Inputs::huang1999();
    inputs.reference.compensate = false;
    let r = reference_with(&inputs, 1e-3, f64::INFINITY);
    let e = table_error(&r, 10_007);
    assert!(e[0] < 2e-7 && e[1] < 1e-3 && e[2] < 4.0, "{e:?}");
    let d = r.pattern().duration();
    for j in 0..997 {
        let t = d * j as f64 / 997.0;
        let (s, p) = (r.eval_exact(t), r.pattern().eval(t));
        for i in 3..9 {
            assert!((s.q[i] - p.q[i]).abs() < 1e-12, "{t} {i}");
        }
    }
}

/// Standing still the reference is constant (over the first 0.3 s of the walk's 0.5 s
/// `stand`; the ankle corrections' least-squares fit starts to move ~0.15 s before the hip
/// does, and wiggles by ~1e-9 rad/s^2 at t = 0): the table's quintics reproduce it to
/// rounding, and the motion-driven simulation of that stand with the table gives the exact
/// reference's steps and torques (to 1e-8 N m of ~80 N m: the rounding-level differences
/// of the reference, through the stiff contact).
#[test]
fn standing_the_table_changes_nothing() {
    let inputs = Inputs::huang1999();
    let exact = reference_with(&inputs, 0.0, 0.01);
    let table = reference_with(&inputs, 1e-3, f64::INFINITY);
    assert!(exact.table().is_none());
    let stand = 0.6 * inputs.walk.stand;
    for j in 0..4001 {
        let t = stand * j as f64 / 4001.0;
        let (s, x) = (table.eval(t), exact.eval(t));
        for i in 0..9 {
            assert!((s.q[i] - x.q[i]).abs() < 1e-14, "q {t} {i}");
            assert!((s.v[i] - x.v[i]).abs() < 1e-11, "v {t} {i}");
            assert!((s.a[i] - x.a[i]).abs() < 1e-8, "a {t} {i}");
        }
    }
    let ground = inputs.sim_ground().expect("ground");
    let run = |r: &GroundReference| {
        let mut sim = walkspec_dynamics::Simulator::new(&inputs.robot, ground, inputs.sim)
            .expect("simulator");
        let q0 = r.eval(0.0).q;
        let mut out = walkspec_dynamics::SimOutput::default();
        sim.run_motion_driven(
            0.0,
            [q0[0], q0[1], q0[2]],
            [0.0; 3],
            stand,
            |t, target| *target = r.joint_target(t),
            &mut out,
        )
        .expect("stands");
        out
    };
    let (a, b) = (run(&exact), run(&table));
    assert_eq!(a.len(), b.len());
    assert_eq!(a.stats.rhs_evals, b.stats.rhs_evals);
    for (x, y) in a.tau.iter().zip(&b.tau) {
        for j in 0..6 {
            assert!((x[j] - y[j]).abs() < 1e-8, "{x:?} {y:?}");
        }
    }
}

/// The default setting is the exact reference: `eval` is `eval_exact`, bit for bit.
#[test]
fn by_default_the_reference_is_exact() {
    let inputs = Inputs::huang1999();
    assert_eq!(inputs.reference.table_step, 0.0);
    let r = reference_with(&inputs, inputs.reference.table_step, 0.01);
    assert!(r.table().is_none());
    let d = r.pattern().duration();
    for j in 0..503 {
        let t = d * j as f64 / 503.0;
        assert_eq!(r.eval(t), r.eval_exact(t));
        let x = r.eval_exact(t);
        assert_eq!(r.joint_target(t).q, walkspec_model::joint_part(&x.q));
    }
}

fn figures(r: &Results) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (w, specs) in [("steady", &r.specs.steady), ("whole", &r.specs.whole)] {
        for (j, s) in specs.iter().enumerate() {
            out.push((format!("{w} j{j} peak torque"), s.peak_torque.value));
            out.push((format!("{w} j{j} peak speed"), s.peak_speed.value));
            out.push((format!("{w} j{j} peak power"), s.peak_power.value));
            out.push((format!("{w} j{j} rms torque"), s.rms_torque));
        }
    }
    for (f, v) in WALKED
        .iter()
        .zip(walked_values(&r.base_deviation, &r.tracking))
    {
        out.push((format!("WALKED {}", f.name), v));
    }
    out
}

/// (largest relative change of a spec figure and its name, of a WALKED figure and its name,
/// largest and rms torque difference [N m]) between two runs.
fn compare(a: &Results, b: &Results) -> (f64, String, f64, String, f64, f64) {
    let (fa, fb) = (figures(a), figures(b));
    let (mut spec, mut sname, mut walked, mut wname) = (0.0_f64, String::new(), 0.0, String::new());
    for ((name, x), (_, y)) in fa.iter().zip(&fb) {
        let rel = (x - y).abs() / x.abs().max(1e-300);
        if name.starts_with("WALKED") {
            if rel > walked {
                (walked, wname) = (rel, name.clone());
            }
        } else if rel > spec {
            (spec, sname) = (rel, name.clone());
        }
    }
    let (ta, tb) = (&a.simulation.tau, &b.simulation.tau);
    let n = ta.len().min(tb.len());
    let (mut max, mut sum) = (0.0_f64, 0.0);
    for k in 0..n {
        for j in 0..6 {
            let e = ta[k][j] - tb[k][j];
            max = max.max(e.abs());
            sum += e * e;
        }
    }
    (
        spec,
        sname,
        walked,
        wname,
        max,
        (sum / (6 * n) as f64).sqrt(),
    )
}

fn timed_run(inputs: &Inputs) -> (Results, f64) {
    let t0 = Instant::now();
    let r = run(inputs).expect("runs");
    (r, t0.elapsed().as_secs_f64() * 1e3)
}

/// (grid step [s], acceleration tolerance of the exact fallback [rad/s^2]) measured.
const CONFIGS: [(f64, f64); 8] = [
    (1e-3, f64::INFINITY),
    (5e-4, f64::INFINITY),
    (2.5e-4, f64::INFINITY),
    (1e-3, 0.01),
    (5e-4, 0.01),
    (2.5e-4, 0.01),
    (1e-3, 1e-3),
    (5e-4, 1e-3),
];

/// The table of docs/performance.md (release, `--ignored --nocapture`).
#[test]
#[ignore = "measurement: cargo test --release -p walkspec-pipeline --test reference_table -- --ignored --nocapture"]
fn tabulated_against_exact_and_tight_reference() {
    let default = Inputs::huang1999();
    let mut paper = Inputs::huang1999();
    paper.walk = paper.walk.paper_timing();
    for (walk, inputs) in [("default", default), ("paper timing", paper)] {
        let mut tight = inputs.clone();
        tight.sim = SimParams {
            rtol: 1e-10,
            atol: 1e-12,
            dt_min: 1e-13,
            ..inputs.sim
        };
        let (reference, ms) = timed_run(&tight);
        println!(
            "{walk}: tight reference (exact reference, rtol 1e-10): {} RHS, {ms:.0} ms",
            reference.simulation.stats.rhs_evals
        );
        let (exact, ms) = timed_run(&inputs);
        let (s, sn, w, wn, max, rms) = compare(&exact, &reference);
        println!(
            "| {walk} | exact | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | {ms:.0} |",
            exact.simulation.stats.rhs_evals
        );
        for (step, tol) in CONFIGS {
            let mut tab = inputs.clone();
            tab.reference.table_step = step;
            tab.reference.table_accel_tol = tol;
            let (r, ms) = timed_run(&tab);
            let (s, sn, w, wn, max, rms) = compare(&r, &exact);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} | vs exact | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | {ms:.0} |",
                r.simulation.stats.rhs_evals
            );
            let (s, sn, w, wn, max, rms) = compare(&r, &reference);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | | |"
            );
            // Both at the tight tolerance: the table's own effect, without the default
            // tolerance's step-sequence noise.
            let mut tight_tab = tight.clone();
            tight_tab.reference.table_step = step;
            tight_tab.reference.table_accel_tol = tol;
            let (rt, _) = timed_run(&tight_tab);
            let (s, sn, w, wn, max, rms) = compare(&rt, &reference);
            println!(
                "| {walk} | table {step:.2e} tol {tol:e} at rtol 1e-10 | vs tight | {s:.2e} ({sn}) | {w:.2e} ({wn}) | {max:.3e} | {rms:.3e} | {} | |",
                rt.simulation.stats.rhs_evals
            );
            let e = table_error(&r.reference, 50_021);
            println!(
                "  table error (q, v, a) joints: {:.3e} {:.3e} {:.3e}",
                e[0], e[1], e[2]
            );
        }
    }
}

#[test]
#[ignore = "measurement: the table's acceleration error and exact share per step and tolerance"]
fn table_error_per_step_and_tolerance() {
    let mut paper = Inputs::huang1999();
    paper.walk = paper.walk.paper_timing();
    for (walk, mut inputs) in [("default", Inputs::huang1999()), ("paper timing", paper)] {
        for tol in [f64::INFINITY, 0.1, 0.01, 0.001] {
            inputs.reference.table_accel_tol = tol;
            for step in [1e-3, 5e-4, 2.5e-4] {
                let r = reference_with(&inputs, step, tol);
                let e = table_error(&r, 200_003);
                let share = r.table().expect("table").exact_share();
                println!(
                    "| {walk} | {step:.2e} | {tol:e} | {:.1} % | {:.2e} | {:.2e} | {:.2e} |",
                    100.0 * share,
                    e[0],
                    e[1],
                    e[2]
                );
            }
        }
    }
}

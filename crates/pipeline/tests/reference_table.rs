//! The tabulated joint reference (`ReferenceSettings::table_step`, quintic Hermite between
//! exact nodes, cells with a jerk jump left to the exact reference) against the exact one on
//! the default walk: its interpolation error on a dense set of times, exactness at the
//! nodes, a stand it must not change, the exact default. The figures' changes against the
//! integrator's own error are measured by `examples/reference_table.rs`.

#[path = "common/table.rs"]
mod table;

use table::{reference_with, table_error};
use walkspec_pipeline::Inputs;
use walkspec_reaction::GroundReference;

/// At every node the table is the exact reference (bit for bit); between nodes its joints are
/// within bounds set by the grid step. The reference is C2 but its jerk jumps at the ankle
/// corrections' B-spline knots (4.998 ms apart on this walk; the ankle's jerk jumps by up
/// to ~6e4 rad/s^3 around the load ramps), which are nodes of the table, and, by less, at
/// the pattern's spline knots, on multiples of 4 ms for this walk's whole-millisecond
/// timing, so on grid nodes: every jump is on a node, where it costs the interpolation
/// nothing, and the errors are the smooth stretches' `O(h^6)`, `O(h^5)`, `O(h^4)`
/// (measured 1.0e-10 rad, 4.1e-7 rad/s and 4.9e-3 rad/s^2 over 2e5 times, 1.0e-10,
/// 2.6e-7 and 4.1e-3 over the 2e4 here; on the grid alone, 6.9e-8, 2.6e-4 and 2.95): the
/// bounds 5e-10 rad, 2e-6 rad/s and 0.02 rad/s^2. A step of a quarter of that shrinks the
/// acceleration's error at least four times (measured ten), and the exact fallback finds no
/// cell to take.
#[test]
fn the_table_is_exact_at_nodes_and_close_between() {
    let inputs = Inputs::huang1999();
    let r = reference_with(&inputs, 1e-3, f64::INFINITY);
    let table = r.table().expect("a table");
    assert_eq!(table.step(), 1e-3);
    assert!(table.end() >= r.pattern().duration());
    // Every node but the last (the end of the last cell, at `u = 1`: to rounding).
    let times = table.node_times();
    for (k, &t) in times[..times.len() - 1].iter().enumerate().step_by(7) {
        assert_eq!(r.eval(t), r.eval_exact(t), "node {k}");
    }
    let e1 = table_error(&r, 20_011);
    assert!(
        e1[0] < 5e-10 && e1[1] < 2e-6 && e1[2] < 0.02,
        "h = 1 ms: {e1:?}"
    );
    let e4 = table_error(&reference_with(&inputs, 2.5e-4, f64::INFINITY), 20_011);
    assert!(e4[2] < 0.25 * e1[2], "h = 0.25 ms: {e4:?} vs {e1:?}");
    // No jump inside a cell for the fallback to take: its exact cells are the narrow ones
    // alone (a correction knot within 0.02 ms of a grid node, 0.7 % of the cells).
    let f = reference_with(&inputs, 1e-3, 0.05);
    let share = f.table().expect("a table").exact_share();
    assert_eq!(share, table.exact_share());
    assert!(share < 0.01, "{share}");
    // Outside the walk the reference is the exact one (at rest).
    let d = r.pattern().duration();
    for t in [-0.01, table.end() + 1e-3] {
        assert_eq!(r.eval(t), r.eval_exact(t), "{t} of {d}");
    }
}

/// Where the pattern's knots fall between nodes (the stairs fixture: its swings' knots are
/// not on the 1 ms grid), the jumps inside cells are found and their cells alone left to the
/// exact reference (0.2 % of the cells besides the 0.7 % narrow ones, measured): without the
/// fallback the worst acceleration error is 0.32 rad/s^2 (2e5 times), with it within the
/// 0.05 rad/s^2 tolerance (0.029 measured).
#[test]
fn jumps_between_nodes_are_left_to_the_exact_reference() {
    let path = format!(
        "{}/../../fixtures/walks/stairs_up.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let walk =
        walkspec_gait::WalkParams::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let inputs = Inputs {
        walk,
        ..Inputs::huang1999()
    };
    let plain = reference_with(&inputs, 1e-3, f64::INFINITY);
    let through = table_error(&plain, 20_011);
    assert!(through[2] > 0.1, "{through:?}");
    let f = reference_with(&inputs, 1e-3, 0.05);
    let narrow = plain.table().expect("a table").exact_share();
    let share = f.table().expect("a table").exact_share();
    assert!(
        share > narrow && share < narrow + 0.005,
        "{share} vs {narrow}"
    );
    let e = table_error(&f, 20_011);
    assert!(e[2] < 0.05, "{e:?}");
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
    let exact = reference_with(&inputs, 0.0, 0.05);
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

/// The default setting is the 1 ms table with the exact fallback; with `table_step` 0 the
/// reference is exact: `eval` is `eval_exact`, bit for bit.
#[test]
fn by_default_the_reference_is_tabulated_and_zero_step_is_exact() {
    let inputs = Inputs::huang1999();
    assert_eq!(inputs.reference.table_step, 1e-3);
    assert_eq!(inputs.reference.table_accel_tol, 0.05);
    let r = reference_with(&inputs, 0.0, 0.05);
    assert!(r.table().is_none());
    let d = r.pattern().duration();
    for j in 0..503 {
        let t = d * j as f64 / 503.0;
        assert_eq!(r.eval(t), r.eval_exact(t));
        let x = r.eval_exact(t);
        assert_eq!(r.joint_target(t).q, walkspec_model::joint_part(&x.q));
    }
    let r = reference_with(&inputs, inputs.reference.table_step, 0.05);
    assert!(r.table().is_some());
}

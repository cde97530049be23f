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
/// within bounds set by the grid step: the reference is C2 but its jerk jumps at the ankle
/// corrections' B-spline knots (every 5 ms; the ankle's jerk jumps by up to ~6e4 rad/s^3
/// around the load ramps, e.g. from -3.6e4 to +2.0e4 rad/s^3 at t = 3.4175 s) and, by less,
/// at the pattern's spline knots; a jump `J` inside a cell leaves an acceleration error of
/// about `J h / 20` (3 rad/s^2 at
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
    // With the exact fallback (tolerance 0.05 rad/s^2, the jumps' cells left to the exact
    // reference: 10 % of them at 1 ms) the acceleration error is within the tolerance (the
    // detector bounds one jump's error by `h / 4` times the quintics' end-jerk mismatch;
    // measured 0.035 over 2e5 times on this walk and on the paper-timing walk), and the
    // smooth rest is O(h^4)-small in the position and rate.
    let f = reference_with(&inputs, 1e-3, 0.05);
    let share = f.table().expect("a table").exact_share();
    assert!(share > 0.02 && share < 0.2, "{share}");
    let ef = table_error(&f, 20_011);
    assert!(
        ef[0] < 1e-8 && ef[1] < 2e-5 && ef[2] < 0.05,
        "h = 1 ms, tol 0.05: {ef:?}"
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

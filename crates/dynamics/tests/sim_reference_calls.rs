//! The motion-driven simulation asks its joint reference once per distinct time: the
//! integrator's repeated times (Dormand-Prince's last two stages at `t + h`, the guard after
//! each step, the output samples) reuse the last target. The reference is a function of time,
//! so the run is the same; the calls drop by at least one in seven right-hand sides.

use std::cell::RefCell;

use walkspec_dynamics::{Ground, JointTarget, SimOutput, SimParams, Simulator};
use walkspec_model::Biped;

mod common;
use common::{walk_like, walk_like_start};

#[test]
fn the_reference_is_asked_once_per_distinct_time() {
    let mut sim = Simulator::new(
        &Biped::huang1999(),
        Ground::huang1999(),
        SimParams::default(),
    )
    .unwrap();
    let base = walk_like_start(&mut sim);
    let times = RefCell::new(Vec::new());
    let counting = |t: f64, j: &mut JointTarget| {
        times.borrow_mut().push(t);
        walk_like(t, j);
    };
    let mut out = SimOutput::default();
    sim.run_motion_driven(0.0, base, [0.0; 3], 1.0, counting, &mut out)
        .expect("walks");
    let times = times.into_inner();
    assert!(
        times.windows(2).all(|w| w[0].to_bits() != w[1].to_bits()),
        "a time asked twice in a row"
    );
    let rhs = out.stats.rhs_evals;
    assert!(rhs > 1000, "{rhs} right-hand sides");
    // Every accepted step's last two stages share t + h; the guards and the samples add
    // calls at times already asked.
    assert!(
        7 * times.len() as u64 <= 6 * rhs + 7 * (out.len() as u64 + 1),
        "{} reference calls for {rhs} right-hand sides",
        times.len()
    );
    // The same run as one whose reference is recomputed every time (the sample's joints are
    // the reference's at its time).
    for (t, q) in out.t.iter().zip(&out.q) {
        let mut j = JointTarget::default();
        walk_like(*t, &mut j);
        assert_eq!(&q[3..], &j.q[..]);
    }
}

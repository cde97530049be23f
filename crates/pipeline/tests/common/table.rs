//! Shared by `tests/reference_table.rs` and `examples/reference_table.rs`: the ground
//! reference of a walk with a given table setting, and the table's joint errors against the
//! exact reference.

use walkspec_pipeline::Inputs;
use walkspec_reaction::GroundReference;

/// The ground reference of `inputs`' walk with table step `step` [s] (0: exact) and exact
/// fallback tolerance `tol` [rad/s^2].
pub(crate) fn reference_with(inputs: &Inputs, step: f64, tol: f64) -> GroundReference {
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
pub(crate) fn table_error(r: &GroundReference, n: usize) -> [f64; 3] {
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

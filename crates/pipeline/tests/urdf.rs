//! The Table 1 robot read from URDF (`fixtures/robots/biped7.urdf`) walks as the bundled one:
//! the same plan (x_sd, x_ed, margin) and the same inverse-dynamics specifications.

use walkspec_model::{Biped, biped_from_urdf_str};
use walkspec_pipeline::{Inputs, Workspace, estimate};

const FIXTURE: &str = include_str!("../../../fixtures/robots/biped7.urdf");

/// Relative agreement of two numbers at the description's 1e-12, grown by the plan's and the
/// inverse dynamics' arithmetic (both run the same code on numbers within round-off).
fn agree(what: &str, a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs()),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn the_urdf_robot_plans_and_specs_as_table_1() {
    let urdf = biped_from_urdf_str(FIXTURE).unwrap().biped;
    let table1 = Biped::huang1999();
    let mut inputs = Inputs::huang1999();
    let walk = inputs.walk.clone();
    let plans = [&urdf, &table1].map(|b| walkspec_gait::plan(b, &walk).unwrap());
    let (a, b) = (plans[0].search(), plans[1].search());
    agree("x_sd", a.x_sd, b.x_sd, 1e-9);
    agree("x_ed", a.x_ed, b.x_ed, 1e-9);
    agree("margin", a.margin.overall, b.margin.overall, 1e-9);
    agree("steady margin", a.steady.overall, b.steady.overall, 1e-9);

    let mut specs = Vec::new();
    for (robot, pattern) in [&urdf, &table1].into_iter().zip(&plans) {
        inputs.robot = *robot;
        let mut ws = Workspace::new(&inputs);
        specs.push(estimate(&mut ws, &inputs, pattern).unwrap().specs);
    }
    for (x, y) in specs[0].steady.iter().zip(&specs[1].steady) {
        agree(
            "peak torque",
            x.peak_torque.value,
            y.peak_torque.value,
            1e-9,
        );
        agree("peak speed", x.peak_speed.value, y.peak_speed.value, 1e-9);
        agree("peak power", x.peak_power.value, y.peak_power.value, 1e-9);
        agree("rms torque", x.rms_torque, y.rms_torque, 1e-9);
        agree("positive work", x.positive_work, y.positive_work, 1e-9);
    }
}

//! The weak-hip lever (the paper's Fig. 1): what inclining the trunk does to the joints'
//! peak torques, by the inverse-dynamics estimate along the plan.

use walkspec_pipeline::{Inputs, SpecWindow, Workspace, estimate, walk_energy};

/// (trunk_pitch [rad], steady peak torques hip, knee, ankle [N m] max over legs, RMS hip
/// [N m], mechanical J/m, margin [m]).
fn figures(pitch: f64) -> (f64, [f64; 3], f64, f64, f64) {
    let mut inputs = Inputs::huang1999();
    inputs.walk.trunk_pitch = pitch;
    let pattern = walkspec_gait::plan(&inputs.robot, &inputs.walk).unwrap();
    let mut ws = Workspace::new(&inputs);
    let e = estimate(&mut ws, &inputs, &pattern).unwrap();
    let peaks = e.specs.max_over_legs().steady.map(|k| k.peak_torque);
    let rms_hip = e.specs.steady[0]
        .rms_torque
        .max(e.specs.steady[3].rms_torque);
    let energy = walk_energy(&e.specs, SpecWindow::Steady, &pattern, &inputs.robot).unwrap();
    (
        pitch,
        peaks,
        rms_hip,
        energy.energy_per_m,
        pattern.search().margin.overall,
    )
}

/// Measured (estimate, default walk, steady steps, the larger leg), N m:
///
/// | trunk_pitch [rad] | hip | knee | ankle |
/// |---|---|---|---|
/// | -0.10 | 78.00 | 129.32 | 47.76 |
/// | -0.05 | 73.28 | 126.59 | 47.73 |
/// |  0    | 76.93 | 123.75 | 47.72 |
/// | +0.10 | 84.32 | 118.00 | 47.62 |
/// | +0.30 | 98.80 | 105.83 | 47.47 |
///
/// The simulation (`walkspec specs`) agrees on the knee (125.1, 119.3, 107.1 N m at 0,
/// 0.1, 0.3 rad) and on the hip's RMS torque growing with a forward lean (33.0, 34.8, 42.4
/// N m); its hip peak is least upright (68.5 N m; 73.8 at -0.05, 70.4 at 0.1, 88.6 at
/// 0.3): the estimate's hip peak is a short transient the simulation does not reach.
///
/// Leaning forward relieves the KNEE (the support leg's knee moment falls as the trunk's
/// weight moves ahead of it) and loads the hip (which now holds the leaning trunk); the
/// hip's peak is least at a slight backward lean. The ankle hardly changes (the hip search
/// keeps the ZMP, hence the ankle's moment, where it was). The stability margin stays
/// within 0.2 mm of the upright walk's.
#[test]
fn forward_incline_relieves_the_knee_and_loads_the_hip() {
    let rows: Vec<_> = [-0.1, -0.05, 0.0, 0.1, 0.3]
        .into_iter()
        .map(figures)
        .collect();
    for (p, [h, k, a], rms, e, m) in &rows {
        println!(
            "trunk_pitch {p:5.2}: hip {h:7.2} knee {k:7.2} ankle {a:7.2} N m, hip rms {rms:6.2} N m, {e:6.2} J/m, margin {m:.4} m"
        );
    }
    let at = |p: f64| rows.iter().find(|r| r.0 == p).unwrap();
    let (up, fwd, far, back) = (at(0.0), at(0.1), at(0.3), at(-0.05));
    // Knee: -4.6 % at 0.1 rad, -14.5 % at 0.3 rad.
    assert!(fwd.1[1] < 0.97 * up.1[1] && far.1[1] < 0.9 * up.1[1]);
    // Hip: +9.6 % at 0.1 rad; least near -0.05 rad (-4.7 %).
    assert!(fwd.1[0] > 1.05 * up.1[0] && back.1[0] < 0.97 * up.1[0]);
    assert!(at(-0.1).1[0] > back.1[0]);
    // Ankle within 1 %, margin within 1 mm.
    for r in &rows {
        assert!((r.1[2] / up.1[2] - 1.0).abs() < 0.01, "{r:?}");
        assert!((r.4 - up.4).abs() < 1e-3, "{r:?}");
    }
}

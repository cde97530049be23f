//! Walks on terrain through the pipeline: the inverse-dynamics estimate along the plan (the
//! planned reaction shared over the touching points) shows the knee power, the hip torque
//! and power and the legs' positive work of climbing stairs and a ramp above the same walk
//! on level ground; the simulation, whose
//! ground is one plane, refuses a terrain naming the field.

use walkspec_gait::WalkParams;
use walkspec_model::{JointName, Terrain};
use walkspec_pipeline::{Inputs, SpecWindow, Workspace, estimate, run};

fn fixture(name: &str) -> WalkParams {
    let path = format!(
        "{}/../../fixtures/walks/{name}.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    WalkParams::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Steady-window `[knee peak torque, knee peak power, hip peak torque, hip peak power, knee
/// positive work, hip positive work, knee RMS torque, ankle peak torque]` of the estimate
/// [N m, W, J], the larger of both legs (work: both legs summed).
fn demand(walk: WalkParams) -> [f64; 8] {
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
            "{name}: [knee N m, knee W, hip N m, hip W, knee J+, hip J+, knee RMS N m, ankle N m] {up:.1?} vs level {flat:.1?}"
        );
        // Both: the knee's peak power and the knees' positive work clearly up (the legs lift
        // the body: 0.15 m a step on the stairs, 0.07 m on the ramp).
        assert!(
            up[1] > 1.15 * flat[1],
            "{name}: knee power {up:?} vs {flat:?}"
        );
        assert!(
            up[4] > 2.0 * flat[4],
            "{name}: knee work {up:?} vs {flat:?}"
        );
        if name == "stairs_up" {
            // The hip's peak torque and power several times level walking's; the knee's peak
            // torque about level walking's (the hip heights over the local ground keep the
            // stance knee as bent as on level ground).
            assert!(
                up[2] > 2.0 * flat[2],
                "{name}: hip torque {up:?} vs {flat:?}"
            );
            assert!(
                up[3] > 2.0 * flat[3],
                "{name}: hip power {up:?} vs {flat:?}"
            );
            assert!(up[5] > 2.0 * flat[5], "{name}: hip work {up:?} vs {flat:?}");
            assert!((up[0] / flat[0] - 1.0).abs() < 0.15, "{name}: knee torque");
        } else {
            // On the ramp the knee's peak torque rises too.
            assert!(
                up[0] > 1.05 * flat[0],
                "{name}: knee torque {up:?} vs {flat:?}"
            );
        }
    }
}

#[test]
fn the_simulation_refuses_a_terrain_naming_it() {
    let inputs = Inputs {
        walk: fixture("stairs_up"),
        ..Inputs::huang1999()
    };
    let err = run(&inputs).unwrap_err().to_string();
    assert!(err.contains("`walk.terrain` = 4"), "{err}");
    assert!(err.contains("not simulated"), "{err}");
}

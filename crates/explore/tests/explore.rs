//! End-to-end explorations of a small space: the front's invariants, determinism across
//! thread counts, and stop-and-resume equal to an uninterrupted run.

use walkspec_explore::{
    DirJournal, ExploreError, NoJournal, Options, Space, explore, files, nsga2::dominates,
};
use walkspec_pipeline::Inputs;

const SPACE: &str = r#"(
    name: "small",
    seed: 7,
    parameters: {"T_c": (0.8, 1.0), "H_hmax": (0.76, 0.80)},
    objectives: ["max margin", "min peak_torque_knee"],
    screen: (initial: 12, population: 8, generations: 2),
    front: (simulate: 3),
)"#;

fn run(space: &Space, jobs: usize) -> Vec<walkspec_explore::OutputFile> {
    let ex = explore(
        space,
        &Inputs::huang1999(),
        &[],
        &mut NoJournal,
        &Options {
            jobs: Some(jobs),
            ..Options::default()
        },
        &|_, _| {},
    )
    .unwrap();
    files(&ex, space).unwrap()
}

#[test]
fn the_front_is_non_dominated_and_the_same_for_any_thread_count() {
    let space = Space::from_ron_str(SPACE).unwrap();
    let one = run(&space, 1);
    let two = run(&space, 2);
    assert_eq!(one, two, "--jobs 1 and 2 differ");
    let front = String::from_utf8(one[0].bytes.clone()).unwrap();
    eprintln!("{front}");
    let rows: Vec<Vec<String>> = front
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert!(!rows.is_empty());
    // Columns: walk, H_hmax, T_c, margin (3), ..., peak_torque_knee (5).
    let obj: Vec<[f64; 2]> = rows
        .iter()
        .map(|r| [-r[3].parse::<f64>().unwrap(), r[5].parse::<f64>().unwrap()])
        .collect();
    for a in &obj {
        for b in &obj {
            assert!(!dominates(a, b), "{a:?} dominates {b:?}");
        }
    }
}

#[test]
fn a_stopped_run_resumes_to_the_same_files() {
    let space = Space::from_ron_str(SPACE).unwrap();
    let whole = run(&space, 2);
    let dir = tempfile::tempdir().unwrap();
    let inputs = Inputs::huang1999();
    let mut stops = 0;
    let resumed = loop {
        let mut journal = DirJournal::new(dir.path(), 1);
        let r = explore(
            &space,
            &inputs,
            &[],
            &mut journal,
            &Options {
                jobs: Some(2),
                max_new_batches: Some(1),
                ..Options::default()
            },
            &|_, _| {},
        );
        match r {
            Ok(ex) => break files(&ex, &space).unwrap(),
            Err(ExploreError::Stopped { batches: 1 }) => stops += 1,
            Err(e) => panic!("{e}"),
        }
    };
    // 1 design batch + 2 generations + 1 front batch: stopped after each but the last.
    assert_eq!(stops, 3);
    assert_eq!(resumed, whole);
}

#[test]
fn motor_fit_and_electrical_energy_use_the_catalogue() {
    let motors = walkspec_actuator::load_motors_ron(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/motors/catalogue.ron"
        ))
        .unwrap(),
    )
    .unwrap();
    let space = Space::from_ron_str(
        r#"(
        name: "motors",
        seed: 3,
        parameters: {"T_c": (0.85, 1.0), "H_hmax": (0.76, 0.80)},
        objectives: ["max margin", "min electrical_energy_per_m"],
        constraints: (fits_motors: true),
        screen: (initial: 8, population: 4, generations: 1),
        front: (simulate: 2, require_walked: false),
    )"#,
    )
    .unwrap();
    assert!(space.needs_motors());
    let ex = explore(
        &space,
        &Inputs::huang1999(),
        &motors,
        &mut NoJournal,
        &Options::default(),
        &|_, _| {},
    )
    .unwrap();
    assert!(!ex.front.is_empty());
    for &i in &ex.front {
        let r = &ex.records[i];
        assert_eq!(r.outcome.unfit_kinds, 0, "{}", r.status);
        let e =
            r.outcome.figures[walkspec_explore::figure_index("electrical_energy_per_m").unwrap()];
        let m = r.outcome.figures[walkspec_explore::figure_index("energy_per_m").unwrap()];
        // Copper and gear losses: the electrical energy exceeds the mechanical positive work.
        assert!(
            e.is_finite() && e > m,
            "electrical {e} J/m vs mechanical {m} J/m"
        );
    }
}

/// Screening plans the steady steps only: its figures equal those of the full plan's
/// estimate to 1e-9 relative (upright, leaning and high-hip walks).
#[test]
fn screened_figures_equal_the_full_plans_estimate() {
    use walkspec_explore::{Fidelity, evaluate, figures};
    let inputs = Inputs::huang1999();
    let mut ws = walkspec_pipeline::Workspace::new(&inputs);
    for (pitch, hmax, tc) in [(0.0, 0.78, 0.9), (0.1, 0.78, 0.85), (-0.05, 0.76, 1.05)] {
        let mut walk = inputs.walk.clone();
        walk.trunk_pitch = pitch;
        walk.hip_height_max = hmax;
        walk.step_period = tc;
        let got = evaluate(&mut ws, &inputs, &walk, Fidelity::Screen, &[]);
        let full_inputs = walkspec_pipeline::Inputs {
            walk: walk.clone(),
            ..inputs.clone()
        };
        let pattern = walkspec_gait::plan(&inputs.robot, &walk).unwrap();
        let est = walkspec_pipeline::estimate(&mut ws, &full_inputs, &pattern).unwrap();
        let want = figures(&pattern, &est.specs, &inputs.robot).unwrap();
        for (i, (a, b)) in got.figures.iter().zip(&want).enumerate() {
            if b.is_nan() {
                assert!(a.is_nan());
                continue;
            }
            assert!(
                (a - b).abs() <= 1e-9 * b.abs(),
                "{}: screened {a} vs full {b}",
                walkspec_explore::FIGURES[i]
            );
        }
    }
}

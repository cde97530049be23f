//! Property tests: mutated valid files and arbitrary bytes fed to every loader and to the
//! command line (in-process and through the real binary). The outcome is always a value or a
//! clean error, never a panic.
//!
//! Case counts: each in-process loader property runs `LOADER_CASES`; the in-process command
//! line runs `CLI_CASES`; the real binary (one process per case) `BINARY_CASES`.

mod common;

use common::{Mutation, assert_clean_error, fixture, mutate, mutations, put, run};
use proptest::prelude::*;

/// Cases per in-process loader property: parsing takes microseconds.
const LOADER_CASES: u32 = 1000;
/// Cases of the in-process command line (each may run a short plan).
const CLI_CASES: u32 = 128;
/// Cases through the real binary (each spawns a process).
const BINARY_CASES: u32 = 64;

fn cfg(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        // Fixed seed: the same cases every run, so the suite's time is reproducible.
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_0001),
        ..ProptestConfig::default()
    }
}

/// A loader under test: parses and validates a text, the error as its message.
type Loader = fn(&str) -> Result<(), String>;

/// A one-point sweep: the base of the mutated sweeps the command line runs (a full sweep per
/// case would be slow).
const MINI_SWEEP: &str = "(name: \"mini\", set: {\"D_s\": 0.5}, hip: [Fixed], series: [(label: \"H_ao\", points: [{\"H_ao\": 0.18}])], dense: 0)";

fn robot(t: &str) -> Result<(), String> {
    walkspec_model::Biped::from_ron_str(t)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn ground(t: &str) -> Result<(), String> {
    walkspec_dynamics::Ground::from_ron_str(t)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn motors(t: &str) -> Result<(), String> {
    walkspec_actuator::load_motors_ron(t)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn walk(t: &str) -> Result<(), String> {
    walkspec_gait::WalkParams::from_ron_str(t)
        .and_then(|w| w.validate(&walkspec_model::Biped::huang1999()))
        .map_err(|e| e.to_string())
}

fn sim(t: &str) -> Result<(), String> {
    walkspec_dynamics::SimParams::from_ron_str(t)
        .map(drop)
        .map_err(|e| e.to_string())
}

fn sweep(t: &str) -> Result<(), String> {
    walkspec_pipeline::SweepSpec::from_ron_str(t)
        .map(drop)
        .map_err(|e| e.to_string())
}

/// Every loader of the command line, by kind, with a valid file to mutate (built once).
fn loaders() -> &'static [(&'static str, String, Loader)] {
    static ALL: std::sync::OnceLock<Vec<(&'static str, String, Loader)>> =
        std::sync::OnceLock::new();
    ALL.get_or_init(|| {
        vec![
            ("robot", fixture("robots/huang1999.ron"), robot),
            ("ground", fixture("ground/huang1999.ron"), ground),
            ("ground", fixture("ground/spring_damper.ron"), ground),
            ("motors", fixture("motors/catalogue.ron"), motors),
            ("walk", fixture("walks/huang1999.ron"), walk),
            ("sim", init_sim_ron(), sim),
            ("sweep", MINI_SWEEP.to_string(), sweep),
            ("sweep", fixture("sweeps/fig9.ron"), sweep),
        ]
    })
}

/// The `sim.ron` that `walkspec init` writes.
fn init_sim_ron() -> String {
    let d = tempfile::tempdir().expect("temp dir");
    let dir = d.path().join("init");
    let o = run(&["init", dir.to_str().expect("UTF-8")]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    std::fs::read_to_string(dir.join("sim.ron")).expect("sim.ron")
}

#[test]
fn bundled_files_load() {
    for (kind, text, load) in loaders() {
        assert_eq!(load(text), Ok(()), "{kind}");
    }
}

#[test]
fn mutation_helper_edits_numbers_words_and_length() {
    let t = "(a: 1.5, b: -2e3)";
    assert_eq!(
        mutate(
            t,
            &[Mutation::Number {
                index: 1,
                with: "NaN"
            }]
        ),
        b"(a: 1.5, b: NaN)"
    );
    assert_eq!(
        mutate(t, &[Mutation::DropWord { index: 0 }]),
        b"(: 1.5, b: -2e3)"
    );
    assert_eq!(mutate(t, &[Mutation::Truncate { at: 4 }]), b"(a: ");
}

/// Error messages of the library loaders: one line, no final period, non-empty.
fn check_message(kind: &str, m: &str) {
    assert!(!m.is_empty(), "{kind}: empty message");
    assert!(!m.ends_with('.'), "{kind}: final period: {m}");
}

proptest! {
    #![proptest_config(cfg(LOADER_CASES))]

    #[test]
    fn mutated_files_load_or_fail_cleanly(which in 0usize..60, m in mutations()) {
        let all = loaders();
        let (kind, text, load) = &all[which % all.len()];
        let bytes = mutate(text, &m);
        if let Err(e) = load(&String::from_utf8_lossy(&bytes)) {
            check_message(kind, &e);
        }
    }

    #[test]
    fn arbitrary_bytes_fail_cleanly_in_process(which in 0usize..60, bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let all = loaders();
        let (kind, _, load) = &all[which % all.len()];
        if let Err(e) = load(&String::from_utf8_lossy(&bytes)) {
            check_message(kind, &e);
        }
        cli_case(kind, &bytes)?;
    }

    #[test]
    fn arbitrary_text_fails_cleanly(which in 0usize..60, text in "\\PC{0,200}") {
        let all = loaders();
        let (kind, _, load) = &all[which % all.len()];
        if let Err(e) = load(&text) {
            check_message(kind, &e);
        }
    }
}

/// Runs one command in-process on a mutated `kind` file; the outcome is 0 or a clean 1/2.
/// The command that reads a `kind` file, with its option: robot and walk files go to
/// `plan`, ground and simulation settings to `simulate`, motors to `gears`, sweeps to `sweep`.
fn command_for(kind: &str) -> [&'static str; 2] {
    match kind {
        "robot" => ["plan", "--robot"],
        "walk" => ["plan", "--walk"],
        "ground" => ["simulate", "--ground"],
        "sim" => ["simulate", "--sim"],
        "sweep" => ["sweep", "--sweep"],
        _ => ["gears", "--motors"],
    }
}

/// The outcome of a run is success or a clean error with exit status 1 or 2.
fn check_outcome(code: i32, stderr: &str) -> Result<(), TestCaseError> {
    prop_assert!([0, 1, 2].contains(&code), "exit {}", code);
    if code != 0 {
        assert_clean_error(stderr);
    }
    Ok(())
}

/// Runs the command reading a `kind` file in-process on `bytes`.
fn cli_case(kind: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let d = tempfile::tempdir().expect("temp dir");
    let file = put(d.path(), "input.ron", bytes);
    let out = d.path().join("out");
    let out = out.to_str().expect("UTF-8");
    let [cmd, flag] = command_for(kind);
    let o = run(&[cmd, flag, &file, "--out", out]);
    check_outcome(o.code, &o.stderr)
}

proptest! {
    #![proptest_config(cfg(CLI_CASES))]

    #[test]
    fn cli_in_process_survives_mutated_files(which in 0usize..60, m in mutations()) {
        // Multi-point sweeps would run many simulations per case: only the one-point sweep.
        let all: Vec<_> = loaders()
            .iter()
            .filter(|(k, t, _)| *k != "sweep" || t == MINI_SWEEP)
            .collect();
        let (kind, text, _) = all[which % all.len()];
        cli_case(kind, &mutate(text, &m))?;
    }
}

proptest! {
    #![proptest_config(cfg(BINARY_CASES))]

    #[test]
    fn binary_survives_arbitrary_bytes(which in 0usize..60, bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let all = loaders();
        let (kind, _, _) = &all[which % all.len()];
        let d = tempfile::tempdir().expect("temp dir");
        let file = put(d.path(), "input.ron", &bytes);
        let [cmd, flag] = command_for(kind);
        let o = common::exec(d.path(), &[cmd, flag, &file]);
        check_outcome(o.code, &o.stderr)?;
        // Arbitrary bytes are never a valid input file.
        prop_assert_eq!(o.code, 2, "{}", o.stderr);
    }
}

//! Integration tests of `simulate`, `specs`, `gears` and `sweep` through the real binary:
//! exact headers, contents, exit statuses, and that a failed run leaves no partial file and
//! replaces no earlier result.

mod common;

use common::{
    SIMULATION_HEADER, SPECS_HEADER, TRAJECTORY_HEADER, assert_clean_error, exec, fixture, put,
    read_csv, temporaries,
};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

fn parse(f: &str) -> f64 {
    f.parse().unwrap_or_else(|_| panic!("not a number: {f:?}"))
}

#[test]
fn simulate_writes_trajectory_and_simulation_csv() {
    let d = tmp();
    let o = exec(d.path(), &["simulate", "--out", "res"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout.contains("motion-driven simulation"),
        "{}",
        o.stdout
    );
    let (th, trows) = read_csv(&d.path().join("res/trajectory.csv"));
    assert_eq!(th, TRAJECTORY_HEADER);
    assert!(!trows.is_empty());
    let (sh, rows) = read_csv(&d.path().join("res/simulation.csv"));
    assert_eq!(sh, SIMULATION_HEADER);
    assert!(rows.len() > 1000, "{} rows", rows.len());
    let mut last = f64::NEG_INFINITY;
    let mut with_cop = 0;
    for r in &rows {
        assert_eq!(r.len(), 43, "{r:?}");
        let t = parse(&r[0]);
        assert!(t > last);
        last = t;
        for f in &r[1..42] {
            assert!(parse(f).is_finite(), "{f}");
        }
        if !r[42].is_empty() {
            assert!(parse(&r[42]).is_finite());
            with_cop += 1;
        }
    }
    // The robot stands or walks on the ground throughout: a centre of pressure almost always.
    assert!(
        with_cop * 10 > rows.len() * 9,
        "{with_cop} of {}",
        rows.len()
    );
    assert!(temporaries(&d.path().join("res")).is_empty());
}

#[test]
fn specs_writes_csv_and_ron_and_prints_the_table() {
    let d = tmp();
    let o = exec(d.path(), &["specs", "--out", "res"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for needle in [
        "peak torque [N m]",
        "peak speed [rad/s]",
        "steady steps",
        "whole walk",
        "knee_l",
        "above 90 % [ms]",
        "nearest planned contact event",
        "inverse-dynamics estimate",
    ] {
        assert!(
            o.stdout.contains(needle),
            "{needle:?} missing:\n{}",
            o.stdout
        );
    }
    let (h, rows) = read_csv(&d.path().join("res/specs.csv"));
    assert_eq!(h, SPECS_HEADER);
    let joints: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        joints,
        ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"]
    );
    let ron_text = std::fs::read_to_string(d.path().join("res/specs.ron")).expect("specs.ron");
    let specs: walkspec_pipeline::Specs = ron::from_str(&ron_text).expect("specs.ron parses");
    for (r, s) in rows.iter().zip(&specs.steady) {
        // The CSV holds exactly the numbers of specs.ron's steady window.
        assert_eq!(parse(&r[1]), s.peak_torque.value);
        assert_eq!(parse(&r[2]), s.peak_speed.value);
        assert_eq!(parse(&r[3]), s.peak_power.value);
        assert_eq!(parse(&r[4]), s.rms_torque);
        assert_eq!(parse(&r[5]), s.positive_work);
        assert_eq!(parse(&r[6]), s.negative_work);
        assert!(s.peak_torque.value > 0.0 && s.negative_work <= 0.0);
        // A peak lasts a positive time, no longer than the window.
        assert!(s.peak_torque.duration > 0.0 && s.peak_torque.duration <= s.end - s.start);
    }
    // The comparison table: the simulated knee's steady peak within 10 % of the estimate
    // (simulated / estimated, the fourth column of the knee_r line after the first table).
    let knee = o
        .stdout
        .lines()
        .filter(|l| l.starts_with("knee_r"))
        .nth(3)
        .expect("knee_r in the comparison table");
    let cells: Vec<f64> = knee.split_whitespace().skip(1).map(parse).collect();
    assert_eq!(cells.len(), 9, "{knee}");
    assert!((cells[2] - cells[0] / cells[1]).abs() < 1e-3, "{knee}");
    assert!((cells[2] - 1.0).abs() < 0.10, "{knee}");
    for f in ["trajectory.csv", "simulation.csv"] {
        assert!(d.path().join("res").join(f).exists(), "{f}");
    }
}

/// Simulation settings whose divergence guard trips at once: the run fails after planning.
const TRIPPING_SIM: &str = "(max_penetration: 1e-7)";

#[test]
fn a_failed_run_leaves_no_partial_file_and_keeps_earlier_results() {
    let d = tmp();
    let res = d.path().join("res");
    std::fs::create_dir(&res).expect("mkdir");
    std::fs::write(res.join("trajectory.csv"), "previous results\n").expect("write");
    let sim = put(d.path(), "sim.ron", TRIPPING_SIM);
    for cmd in ["simulate", "specs"] {
        let o = exec(d.path(), &[cmd, "--sim", &sim, "--out", "res"]);
        assert_eq!(o.code, 1, "{cmd}: {}", o.stderr);
        assert_clean_error(&o.stderr);
        assert!(
            o.stderr.starts_with("walkspec: error: the run failed: "),
            "{}",
            o.stderr
        );
        assert_eq!(
            std::fs::read_to_string(res.join("trajectory.csv")).expect("read"),
            "previous results\n",
            "{cmd} replaced an earlier result"
        );
        for f in ["simulation.csv", "specs.csv", "specs.ron"] {
            assert!(!res.join(f).exists(), "{cmd} left {f}");
        }
        assert!(temporaries(&res).is_empty(), "{:?}", temporaries(&res));
    }
}

#[test]
fn gears_prints_ranges_and_explains_empty_ones() {
    let d = tmp();
    // The bundled catalogue plus a motor far too weak for any joint.
    let mut motors = fixture("motors/catalogue.ron");
    let end = motors.rfind(']').expect("list end");
    motors.insert_str(
        end,
        "    (name: \"tiny\", rated_torque: 0.001, peak_torque: 0.002, no_load_speed: 100.0, rated_speed: 90.0, rotor_inertia: 1e-7, gear_efficiency: 0.9, gear_ratios: Some((min: 10.0, max: 20.0))),\n",
    );
    let m = put(d.path(), "motors.ron", motors);
    let o = exec(d.path(), &["gears", "--motors", &m, "--out", "res"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.contains("ratio range"), "{}", o.stdout);
    let (h, rows) = read_csv(&d.path().join("res/gears.csv"));
    assert_eq!(
        h,
        "motor,joint,feasible,min_ratio,max_ratio,best_ratio,min_set_by,max_set_by,failing_limit,fail_time,fail_ratio,fail_factor,fail_excess"
    );
    let bundled = walkspec_actuator::load_motors_ron(&fixture("motors/catalogue.ron"))
        .expect("catalogue")
        .len();
    assert_eq!(rows.len(), (bundled + 1) * 6);
    let tiny: Vec<_> = rows.iter().filter(|r| r[0] == "tiny").collect();
    assert_eq!(tiny.len(), 6);
    for r in tiny {
        assert_eq!(r[2], "false", "{r:?}");
        assert!(
            ["envelope", "thermal", "gearbox"].contains(&r[8].as_str()),
            "{r:?}"
        );
        assert!(parse(&r[11]) > 1.0, "fails by a factor > 1: {r:?}");
    }
    // The default walk fits at least one bundled motor at every joint (the issue-11
    // criterion), and the size-20 gearbox's repeated peak torque rules it out at the knee.
    for joint in ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"] {
        let fits: Vec<&str> = rows
            .iter()
            .filter(|r| r[1] == joint && r[2] == "true")
            .map(|r| r[0].as_str())
            .collect();
        assert!(!fits.is_empty(), "no bundled motor fits {joint}");
    }
    let small_knee = rows
        .iter()
        .find(|r| r[0] == "brushless-180w-eci52-csg20-class" && r[1] == "knee_r")
        .expect("row");
    assert_eq!(
        (small_knee[2].as_str(), small_knee[8].as_str()),
        ("false", "gear-torque"),
        "{small_knee:?}"
    );
    let tiny_lines: Vec<&str> = o.stdout.lines().filter(|l| l.starts_with("tiny")).collect();
    assert_eq!(tiny_lines.len(), 6);
    for l in tiny_lines {
        assert!(l.contains("empty"), "{l}");
        assert!(l.contains("t = "), "says where: {l}");
    }
}

fn sweep_text(points: &str) -> String {
    format!("(name: \"mini\", series: [(label: \"H_ao\", points: [{points}])], dense: 3)")
}

#[test]
fn sweep_runs_points_in_parallel_with_identical_results() {
    let d = tmp();
    let s = put(
        d.path(),
        "s.ron",
        sweep_text("{\"H_ao\": 0.16}, {\"H_ao\": 0.18}"),
    );
    let a = exec(
        d.path(),
        &["sweep", "--sweep", &s, "--jobs", "1", "--out", "a"],
    );
    assert_eq!(a.code, 0, "{}", a.stderr);
    let b = exec(
        d.path(),
        &["sweep", "--sweep", &s, "--jobs", "2", "--out", "b"],
    );
    assert_eq!(b.code, 0, "{}", b.stderr);
    let ta = std::fs::read(d.path().join("a/sweep.csv")).expect("a");
    let tb = std::fs::read(d.path().join("b/sweep.csv")).expect("b");
    assert_eq!(ta, tb, "results independent of --jobs");
    let (h, rows) = read_csv(&d.path().join("a/sweep.csv"));
    assert!(h.starts_with("index,series,point,hip,H_ao,status,error,H_hmax,H_hmin,x_sd,x_ed,margin_steady,margin_whole,hip_peak_torque,"), "{h}");
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[5], "ok", "{r:?}");
        assert_eq!(r[6], "");
    }
    assert_eq!(parse(&rows[1][4]), 0.18);
    // No progress bar text when stderr is not a terminal.
    assert!(a.stderr.is_empty(), "{}", a.stderr);
    let dense = exec(d.path(), &["sweep", "--sweep", &s, "--dense", "--out", "c"]);
    assert_eq!(dense.code, 0, "{}", dense.stderr);
    assert_eq!(read_csv(&d.path().join("c/sweep.csv")).1.len(), 3);
}

#[test]
fn failed_sweep_points_are_marked_and_exit_1() {
    let d = tmp();
    let s = put(
        d.path(),
        "s.ron",
        sweep_text("{\"H_ao\": 0.16}, {\"H_ao\": 0.18}"),
    );
    let sim = put(d.path(), "sim.ron", TRIPPING_SIM);
    let o = exec(
        d.path(),
        &["sweep", "--sweep", &s, "--sim", &sim, "--out", "res"],
    );
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr.contains("2 of 2 sweep points failed"),
        "{}",
        o.stderr
    );
    let (_, rows) = read_csv(&d.path().join("res/sweep.csv"));
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[5], "failed", "{r:?}");
        assert!(!r[6].is_empty(), "a reason: {r:?}");
    }
}

#[test]
fn an_unreachable_point_fails_alone_and_the_others_finish() {
    let d = tmp();
    let text = "(name: \"mix\", series: [(label: \"D_s\", points: [{\"D_s\": 0.4}, {\"D_s\": 1.0}, {\"D_s\": 0.5}])])";
    let s = put(d.path(), "s.ron", text);
    let o = exec(d.path(), &["sweep", "--sweep", &s, "--out", "res"]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr
            .starts_with("walkspec: error: 1 of 3 sweep points failed"),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("row 1 (series `D_s`, point 1"),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("unreachable"), "{}", o.stderr);
    let (_, rows) = read_csv(&d.path().join("res/sweep.csv"));
    let status: Vec<&str> = rows.iter().map(|r| r[5].as_str()).collect();
    assert_eq!(status, ["ok", "failed", "ok"]);
    assert!(rows[1][6].contains("unreachable"), "{:?}", rows[1]);
    assert!(parse(&rows[0][12]).is_finite() && parse(&rows[2][12]).is_finite());
}

#[test]
fn bad_sweeps_exit_2_before_running() {
    let d = tmp();
    for (text, expect) in [
        (sweep_text("{\"H_a0\": 0.16}"), "unknown parameter `H_a0`"),
        (sweep_text(""), "no points"),
        (sweep_text("{\"H_ao\": NaN}"), "H_ao"),
        (sweep_text("{\"T_d\": 0.95}"), "T_d"),
        ("(name: \"x\", series: [])".to_string(), "series"),
        ("(name: \"x\", series: [], colour: 1)".to_string(), "colour"),
    ] {
        let s = put(d.path(), "s.ron", &text);
        let o = exec(d.path(), &["sweep", "--sweep", &s]);
        assert_eq!(o.code, 2, "{text}: {}", o.stderr);
        assert_clean_error(&o.stderr);
        let first = o.stderr.lines().next().unwrap_or("");
        assert!(first.contains(&format!("sweep file `{s}`")), "{first}");
        assert!(first.contains(expect), "{expect:?} in {first:?}");
        assert!(!d.path().join("walkspec-out").exists());
    }
    let s = put(
        d.path(),
        "s.ron",
        "(name: \"x\", series: [(label: \"a\", points: [{\"H_ao\": 0.16}])])",
    );
    let o = exec(d.path(), &["sweep", "--sweep", &s, "--dense"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("no dense variant"), "{}", o.stderr);
}

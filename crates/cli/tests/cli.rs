//! Integration tests of the real `walkspec` binary: usage, exit statuses, messages for bad
//! files, `init`, and the output files' headers.

mod common;

use common::{assert_clean_error, exec, fixture, put};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

#[test]
fn help_explains_every_command_and_units() {
    let d = tmp();
    let o = exec(d.path(), &["--help"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for cmd in ["plan", "simulate", "specs", "gears", "fit", "sweep", "init"] {
        assert!(o.stdout.contains(cmd), "--help misses {cmd}: {}", o.stdout);
    }
    let o = exec(d.path(), &["simulate", "--help"]);
    assert_eq!(o.code, 0);
    for unit in ["[m]", "[kg]", "[Pa]", "[N/m]", "[rad]", "walkspec-out"] {
        assert!(
            o.stdout.contains(unit),
            "simulate --help misses {unit}: {}",
            o.stdout
        );
    }
    let o = exec(d.path(), &["sweep", "--help"]);
    assert!(o.stdout.contains("--jobs"), "{}", o.stdout);
}

#[test]
fn usage_errors_exit_2() {
    let d = tmp();
    for args in [
        &[][..],
        &["fly"],
        &["plan", "--robt", "r.ron"],
        &["plan", "--robot"],
        &["sweep"],
        &["sweep", "--sweep", "s.ron", "--jobs", "0"],
        &["sweep", "--sweep", "s.ron", "--jobs", "many"],
        &["init"],
    ] {
        let o = exec(d.path(), args);
        assert_eq!(o.code, 2, "{args:?}: {} {}", o.stdout, o.stderr);
    }
}

#[test]
fn version_exits_0() {
    let d = tmp();
    let o = exec(d.path(), &["--version"]);
    assert_eq!(o.code, 0);
    assert!(o.stdout.starts_with("walkspec "), "{}", o.stdout);
}

/// A bad input file given to `walkspec CMD --FLAG file`: exit 2, one line naming the file (as
/// `KIND file`), containing `expect`, and nothing written.
fn check_bad(cmd: &str, flag: &str, kind: &str, bytes: &[u8], expect: &str) {
    let d = tmp();
    let path = put(d.path(), "bad input.ron", bytes);
    let o = exec(d.path(), &[cmd, &format!("--{flag}"), &path]);
    assert_eq!(o.code, 2, "{cmd} --{flag}: {}", o.stderr);
    assert_clean_error(&o.stderr);
    let first = o.stderr.lines().next().unwrap_or("");
    assert!(first.contains(&format!("{kind} file `{path}`")), "{first}");
    assert!(first.contains(expect), "expected {expect:?} in {first:?}");
    assert_eq!(o.stderr.lines().count(), 1, "one line: {}", o.stderr);
    assert!(
        !d.path().join("walkspec-out").exists(),
        "nothing written on bad input"
    );
}

fn check_bad_robot(bytes: &[u8], expect: &str) {
    check_bad("plan", "robot", "robot", bytes, expect);
}

#[test]
fn bad_robot_files_exit_2_with_the_file_line_and_column() {
    let good = fixture("robots/huang1999.ron");
    check_bad_robot(
        &good.replace("gravity", "gravitty").into_bytes(),
        "line 9, column 5",
    );
    check_bad_robot(&good.replace("gravity: 9.81,", "").into_bytes(), "gravity");
    check_bad_robot(
        &good.replace("mass: 36.0", "mass: \"36\"").into_bytes(),
        "line 10, column",
    );
    check_bad_robot(
        &good.replace("mass: 36.0", "mass: -36.0").into_bytes(),
        "trunk.mass",
    );
    check_bad_robot(
        &good.replace("mass: 36.0", "mass: NaN").into_bytes(),
        "trunk.mass",
    );
    check_bad_robot(
        &good.replace("length: 0.40", "length: 0.0").into_bytes(),
        "thigh.length",
    );
    check_bad_robot(
        &good.replace("inertia: 0.01", "inertia: inf").into_bytes(),
        "foot.inertia",
    );
    check_bad_robot(&good.as_bytes()[..good.len() / 2], "line");
    check_bad_robot(b"", "is empty");
    check_bad_robot(b"(gravity: 9.81, \xff)", "not valid UTF-8");
}

#[test]
fn missing_and_directory_files_exit_2() {
    let d = tmp();
    let o = exec(d.path(), &["plan", "--robot", "nope.ron"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr
            .contains("robot file `nope.ron` cannot be read: no such file"),
        "{}",
        o.stderr
    );
    let o = exec(d.path(), &["plan", "--robot", "."]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("robot file `.` is a directory"),
        "{}",
        o.stderr
    );
}

#[test]
fn init_writes_the_bundled_files_and_refuses_to_overwrite() {
    let d = tmp();
    let o = exec(d.path(), &["init", "start"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let dir = d.path().join("start");
    let robot = std::fs::read_to_string(dir.join("robot.ron")).expect("robot.ron");
    assert_eq!(robot, fixture("robots/huang1999.ron"));
    assert_eq!(
        walkspec_model::Biped::from_ron_str(&robot).expect("parses"),
        walkspec_model::Biped::huang1999()
    );
    for (name, fixture_path) in [
        ("ground.ron", "ground/huang1999.ron"),
        ("walk.ron", "walks/huang1999.ron"),
        ("motors.ron", "motors/catalogue.ron"),
        ("sweep.ron", "sweeps/fig7.ron"),
    ] {
        let text = std::fs::read_to_string(dir.join(name)).expect(name);
        assert_eq!(text, fixture(fixture_path), "{name}");
    }
    let sim = std::fs::read_to_string(dir.join("sim.ron")).expect("sim.ron");
    assert_eq!(
        walkspec_dynamics::SimParams::from_ron_str(&sim).expect("sim.ron parses"),
        walkspec_dynamics::SimParams::default()
    );
    let walk = std::fs::read_to_string(dir.join("walk.ron")).expect("walk.ron");
    assert_eq!(
        walkspec_gait::WalkParams::from_ron_str(&walk).expect("walk.ron parses"),
        walkspec_gait::WalkParams::huang1999()
    );

    // A second init refuses, names the file and changes nothing.
    std::fs::write(dir.join("robot.ron"), "edited").expect("edit");
    let o = exec(d.path(), &["init", "start"]);
    assert_eq!(o.code, 2);
    assert_clean_error(&o.stderr);
    assert!(o.stderr.contains("refusing to overwrite"), "{}", o.stderr);
    assert!(o.stderr.contains("robot.ron"), "{}", o.stderr);
    assert_eq!(
        std::fs::read_to_string(dir.join("robot.ron")).expect("read"),
        "edited"
    );

    // --force replaces.
    let o = exec(d.path(), &["init", "start", "--force"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(
        std::fs::read_to_string(dir.join("robot.ron")).expect("read"),
        robot
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("list")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "temporaries left: {leftovers:?}");
}

#[test]
fn init_into_a_file_exits_2() {
    let d = tmp();
    let f = put(d.path(), "file", "x");
    let o = exec(d.path(), &["init", &f]);
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("is not a directory"), "{}", o.stderr);
}

#[test]
fn bad_ground_files_exit_2_naming_the_field() {
    let good = fixture("ground/huang1999.ron");
    let bad = |from: &str, to: &str, expect: &str| {
        assert!(good.contains(from), "{from}");
        check_bad(
            "simulate",
            "ground",
            "ground",
            good.replace(from, to).as_bytes(),
            expect,
        );
    };
    bad("Hertz((", "Rubber((", "line 16, column");
    bad("radius: 0.05", "radius: -0.05", "normal.radius");
    bad("restitution: 0.4", "restitution: 1.5", "normal.restitution");
    bad("slope: 0.0", "slope: 1.0", "slope");
    bad("mu: 0.9", "mu: NaN", "friction.mu");
    bad("mu: 0.9,", "", "mu");
    check_bad("simulate", "ground", "ground", b"", "is empty");
}

#[test]
fn bad_motor_files_exit_2_naming_the_motor_and_field() {
    let good = fixture("motors/catalogue.ron");
    let bad = |from: &str, to: &str, expect: &str| {
        assert!(good.contains(from), "{from}");
        check_bad(
            "gears",
            "motors",
            "motors",
            good.replacen(from, to, 1).as_bytes(),
            expect,
        );
    };
    bad("peak_torque: 2.5", "peak_torque: 0.1", "peak_torque");
    bad(
        "gear_efficiency: 0.7",
        "gear_efficiency: 1.7",
        "gear_efficiency",
    );
    bad(
        "\"brushless-200w-ec4pole30-class\"",
        "\"brushed-150w-re40-class\"",
        "brushed-150w-re40-class",
    );
    bad("rated_torque: 0.17,", "", "rated_torque");
    check_bad("gears", "motors", "motors", b"[]", "lists no motor");
    bad(
        "winding_resistance: Some(1.16)",
        "winding_resistance: Some(-1.16)",
        "winding_resistance",
    );
    check_bad("fit", "motors", "motors", b"[]", "lists no motor");
}

/// `walkspec fit --estimate`: per joint kind the fitting motors lightest first, fit.csv with
/// its header; a motor without electrical data fits without an energy; a bad
/// `--regeneration` is exit 2 naming it.
#[test]
fn fit_lists_the_fitting_motors_lightest_first() {
    let d = tmp();
    // The bundled catalogue without the frameless motor's winding resistance.
    let motors = fixture("motors/catalogue.ron").replacen("winding_resistance: Some(0.4),", "", 1);
    let path = put(d.path(), "motors.ron", motors.as_bytes());
    let o = exec(
        d.path(),
        &["fit", "--estimate", "--motors", &path, "--out", "o"],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.contains("knee (knee_r and knee_l"), "{}", o.stdout);
    let csv = std::fs::read_to_string(d.path().join("o/fit.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "joint,motor,mass,fits,min_ratio,max_ratio,ratio,electrical_energy_per_m,reason"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 15, "five motors x three kinds: {csv}");
    for kind in ["hip", "knee", "ankle"] {
        let of: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == kind).collect();
        let fitting: Vec<&&Vec<&str>> = of.iter().take_while(|r| r[3] == "true").collect();
        assert!(
            of[fitting.len()..]
                .iter()
                .all(|r| r[3] == "false" && !r[8].is_empty())
        );
        let masses: Vec<f64> = fitting.iter().map(|r| r[2].parse().unwrap()).collect();
        assert!(
            masses.windows(2).all(|m| m[0] <= m[1]),
            "{kind}: {masses:?}"
        );
        for r in &fitting {
            let (lo, hi, n): (f64, f64, f64) = (
                r[4].parse().unwrap(),
                r[5].parse().unwrap(),
                r[6].parse().unwrap(),
            );
            assert!(lo <= n && n <= hi, "{r:?}");
            if r[1] == "frameless-85mm-csg25-class" {
                assert_eq!((r[7], r[8]), ("", "no winding_resistance"), "{r:?}");
            } else {
                assert!(r[7].parse::<f64>().unwrap() > 0.0, "{r:?}");
            }
        }
    }
    // The knee of the default walk: only the frameless motor fits (docs/cli.md).
    assert!(
        rows.iter()
            .any(|r| r[0] == "knee" && r[1] == "frameless-85mm-csg25-class" && r[3] == "true")
    );
    for bad in ["1.5", "-0.1", "NaN"] {
        let flag = format!("--regeneration={bad}");
        let o = exec(d.path(), &["fit", "--estimate", &flag, "--out", "p"]);
        assert_eq!(o.code, 2, "{bad}: {}", o.stderr);
        assert!(o.stderr.contains("--regeneration"), "{}", o.stderr);
        assert!(!d.path().join("p").exists());
    }
    let o = exec(
        d.path(),
        &["fit", "--estimate", "--regeneration", "1", "--out", "q"],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.contains("recovered at 1"), "{}", o.stdout);
}

#[test]
fn bad_simulation_settings_exit_2() {
    check_bad("simulate", "sim", "simulation settings", b"(dt: 0.0)", "dt");
    check_bad(
        "simulate",
        "sim",
        "simulation settings",
        b"(dt: 1e-3, stepz: 3)",
        "stepz",
    );
    check_bad(
        "specs",
        "sim",
        "simulation settings",
        b"(integrator: Euler)",
        "Euler",
    );
}

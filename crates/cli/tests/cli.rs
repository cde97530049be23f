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
    for cmd in ["plan", "simulate", "specs", "gears", "sweep", "init"] {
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

/// A bad robot file: exit 2, the first line names the file, and contains `expect`.
fn check_bad_robot(bytes: &[u8], expect: &str) {
    let d = tmp();
    let path = put(d.path(), "bad robot.ron", bytes);
    let o = exec(d.path(), &["plan", "--robot", &path]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    let first = o.stderr.lines().next().unwrap_or("");
    assert!(first.contains(&format!("robot file `{path}`")), "{first}");
    assert!(first.contains(expect), "expected {expect:?} in {first:?}");
    assert_eq!(o.stderr.lines().count(), 1, "one line: {}", o.stderr);
    assert!(
        !d.path().join("walkspec-out").exists(),
        "nothing written on bad input"
    );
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
    let ground = std::fs::read_to_string(dir.join("ground.ron")).expect("ground.ron");
    assert_eq!(ground, fixture("ground/huang1999.ron"));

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

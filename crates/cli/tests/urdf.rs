//! `--robot FILE.urdf` and `walkspec init --from-urdf`: the Table 1 robot in URDF runs exactly
//! as the bundled one, `init` writes its commented robot file, bad URDF files exit 2 naming
//! the joint.

mod common;

use common::{assert_clean_error, exec, fixtures, put};

fn urdf_path() -> String {
    fixtures()
        .join("robots/biped7.urdf")
        .to_str()
        .expect("UTF-8 path")
        .to_string()
}

#[test]
fn specs_from_the_urdf_robot_are_the_bundled_robots() {
    let d = tempfile::tempdir().expect("temp dir");
    let urdf = urdf_path();
    let o = exec(d.path(), &["specs", "--robot", &urdf, "--out", "a"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let o = exec(d.path(), &["specs", "--out", "b"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for name in ["trajectory.csv", "simulation.csv", "specs.csv", "specs.ron"] {
        let read = |dir: &str| std::fs::read(d.path().join(dir).join(name)).expect(name);
        assert!(read("a") == read("b"), "{name} differs");
    }
}

#[test]
fn init_from_urdf_writes_the_commented_robot_file() {
    let d = tempfile::tempdir().expect("temp dir");
    let urdf = urdf_path();
    let o = exec(d.path(), &["init", "--from-urdf", &urdf, "start"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let dir = d.path().join("start");
    let robot = std::fs::read_to_string(dir.join("robot.ron")).expect("robot.ron");
    assert!(
        robot.contains("read from the URDF file `biped7.urdf`"),
        "{robot}"
    );
    assert!(robot.contains("link `right_shin` <mass>"), "{robot}");
    assert!(robot.contains("joint `left_knee`"), "{robot}");
    assert_eq!(
        walkspec_model::Biped::from_ron_str(&robot).expect("parses"),
        walkspec_model::Biped::huang1999()
    );
    for name in [
        "ground.ron",
        "walk.ron",
        "motors.ron",
        "sweep.ron",
        "sim.ron",
    ] {
        assert!(dir.join(name).is_file(), "{name}");
    }
    // And the written file runs as the URDF does.
    let o = exec(
        d.path(),
        &["plan", "--robot", "start/robot.ron", "--out", "p"],
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
}

#[test]
fn bad_urdf_files_exit_2_naming_the_joint_and_write_nothing() {
    let d = tempfile::tempdir().expect("temp dir");
    let good = std::fs::read_to_string(urdf_path()).expect("fixture");
    let bad = good.replacen(
        "<joint name=\"left_ankle\" type=\"revolute\">",
        "<joint name=\"left_ankle\" type=\"prismatic\">",
        1,
    );
    let f = put(d.path(), "bad.URDF", bad);
    let o = exec(d.path(), &["plan", "--robot", &f, "--out", "p"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr.contains("robot file") && o.stderr.contains("`left_ankle`"),
        "{}",
        o.stderr
    );
    assert!(!d.path().join("p").exists());
    let o = exec(d.path(), &["init", "--from-urdf", &f, "start"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("`left_ankle`"), "{}", o.stderr);
    assert!(!d.path().join("start").exists());
}

#[test]
fn specs_say_which_urdf_limits_the_walk_breaks() {
    let d = tempfile::tempdir().expect("temp dir");
    let good = std::fs::read_to_string(urdf_path()).expect("fixture");
    // The fixture's limits (10 rad, 1e6 rad/s, 1e6 N m) hold everywhere.
    let o = exec(d.path(), &["specs", "--robot", &urdf_path(), "--out", "a"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let table = |stdout: &str| -> Vec<String> {
        let from = stdout
            .find("against the URDF's joint limits")
            .expect("limits table");
        stdout[from..]
            .lines()
            .skip(3)
            .take(6)
            .map(str::to_string)
            .collect()
    };
    for row in table(&o.stdout) {
        assert!(row.ends_with(" -"), "{row}");
    }
    // Knees limited to 60 N m and the right hip to 1 rad/s: the walk breaks those.
    let tight = good
        .replace(
            "<child link=\"right_shin\"/>",
            "<child link=\"right_shin\"/><limit lower=\"-10\" upper=\"10\" effort=\"60\" velocity=\"1e6\"/>",
        )
        .replacen(
            "<limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_thigh\">",
            "<limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1\"/>\n  </joint>\n  <link name=\"right_thigh\">",
            1,
        );
    // One <limit> per joint: drop right_knee's original.
    let tight = tight.replacen(
        "<axis xyz=\"0.0 1.0 0.0\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_shin\">",
        "<axis xyz=\"0.0 1.0 0.0\"/>\n  </joint>\n  <link name=\"right_shin\">",
        1,
    );
    let f = put(d.path(), "tight.urdf", tight);
    let o = exec(d.path(), &["specs", "--robot", &f, "--out", "b"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let rows = table(&o.stdout);
    assert!(
        rows[0].starts_with("hip_r") && rows[0].ends_with(" velocity"),
        "{rows:?}"
    );
    assert!(
        rows[1].starts_with("knee_r") && rows[1].ends_with(" effort"),
        "{rows:?}"
    );
    for row in &rows[2..] {
        assert!(row.ends_with(" -"), "{row}");
    }
}

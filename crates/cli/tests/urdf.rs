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

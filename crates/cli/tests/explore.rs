//! `walkspec explore` end to end: the front's walk files reproduce its rows through
//! `walkspec specs`, the files do not depend on --jobs, a run stopped by Ctrl-C (SIGINT) and
//! rerun ends with the files of an uninterrupted run, and bad or hopeless spaces exit 2 / 1.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::bin;
use walkspec_pipeline::Specs;

const SMALL: &str = r#"(
    name: "small",
    seed: 11,
    parameters: {"T_c": (0.85, 1.0), "H_hmax": (0.76, 0.79)},
    objectives: ["max margin", "min peak_torque_knee", "min energy_per_m"],
    screen: (initial: 8, population: 4, generations: 1),
    front: (simulate: 2, require_walked: false),
)"#;

fn read(dir: &Path, rel: &str) -> Vec<u8> {
    std::fs::read(dir.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Every output file of an exploration directory (journal excluded), by relative path.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for sub in ["", "walks"] {
        let d = dir.join(sub);
        let mut names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.file_type().unwrap().is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        for n in names {
            let rel = if sub.is_empty() {
                n
            } else {
                format!("{sub}/{n}")
            };
            out.push((rel.clone(), read(dir, &rel)));
        }
    }
    out
}

fn explore(space: &Path, out: &Path, jobs: &str) -> assert_cmd::assert::Assert {
    bin()
        .args(["explore", "--space"])
        .arg(space)
        .arg("--out")
        .arg(out)
        .args(["--jobs", jobs])
        .assert()
}

#[test]
fn front_rows_are_reproduced_by_their_walk_files_and_jobs_do_not_matter() {
    let tmp = tempfile::tempdir().unwrap();
    let space = tmp.path().join("space.ron");
    std::fs::write(&space, SMALL).unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    explore(&space, &a, "1").success();
    explore(&space, &b, "2").success();
    assert_eq!(
        outputs(&a),
        outputs(&b),
        "--jobs 1 and --jobs 2 wrote different files"
    );
    for f in [
        "front.csv",
        "all.csv",
        "front_objectives.png",
        "front_parallel.svg",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }

    let front = String::from_utf8(read(&a, "front.csv")).unwrap();
    let mut lines = front.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert!(!rows.is_empty());
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-300);
    for row in &rows {
        // The walk file through `walkspec specs`: the row's figures to 1e-9 relative.
        let specs_dir = tmp
            .path()
            .join(format!("specs-{}", row[0].replace('/', "-")));
        bin()
            .args(["specs", "--walk"])
            .arg(a.join(&row[0]))
            .arg("--out")
            .arg(&specs_dir)
            .assert()
            .success();
        let specs: Specs =
            ron::from_str(&String::from_utf8(read(&specs_dir, "specs.ron")).unwrap()).unwrap();
        let peaks = specs.max_over_legs().steady;
        for (k, kind) in ["hip", "knee", "ankle"].iter().enumerate() {
            let got: f64 = row[col(&format!("peak_torque_{kind}"))].parse().unwrap();
            assert!(
                rel(got, peaks[k].peak_torque) < 1e-9,
                "{kind}: {got} vs {}",
                peaks[k].peak_torque
            );
            let got: f64 = row[col(&format!("peak_power_{kind}"))].parse().unwrap();
            assert!(rel(got, peaks[k].peak_power) < 1e-9);
            let got: f64 = row[col(&format!("peak_speed_{kind}"))].parse().unwrap();
            assert!(rel(got, peaks[k].peak_speed) < 1e-9);
            // RMS torque: the larger of the kind's two joints.
            let rms = [k, k + 3]
                .map(|j| specs.steady[j].rms_torque)
                .into_iter()
                .fold(0.0f64, f64::max);
            let got: f64 = row[col(&format!("rms_torque_{kind}"))].parse().unwrap();
            assert!(rel(got, rms) < 1e-9, "rms {kind}: {got} vs {rms}");
        }
        let walk =
            walkspec_gait::WalkParams::from_ron_str(&String::from_utf8(read(&a, &row[0])).unwrap())
                .unwrap();
        let robot = walkspec_model::Biped::huang1999();
        let pattern = walkspec_gait::plan(&robot, &walk).unwrap();
        let energy = walkspec_pipeline::walk_energy(
            &specs,
            walkspec_pipeline::SpecWindow::Steady,
            &pattern,
            &robot,
        )
        .unwrap();
        for (name, want) in [
            ("energy_per_m", energy.energy_per_m),
            ("cost_of_transport", energy.cost_of_transport),
        ] {
            let got: f64 = row[col(name)].parse().unwrap();
            assert!(rel(got, want) < 1e-9, "{name} {got} vs {want}");
        }
        let got: f64 = row[col("margin")].parse().unwrap();
        assert!(rel(got, pattern.search().steady.overall) < 1e-9);
    }
}

#[test]
fn a_run_stopped_by_sigint_resumes_to_the_uninterrupted_files() {
    // Two design batches (256 + 44 walks): the signal lands after the first is journalled.
    let space_text = SMALL
        .replace(
            "initial: 8, population: 4, generations: 1",
            "initial: 300, population: 4, generations: 0",
        )
        .replace("simulate: 2", "simulate: 1");
    let tmp = tempfile::tempdir().unwrap();
    let space = tmp.path().join("space.ron");
    std::fs::write(&space, space_text).unwrap();
    let whole = tmp.path().join("whole");
    explore(&space, &whole, "2").success();

    // The signal can lose the race: on a loaded machine the run may end between the first
    // batch's journal appearing and the signal's delivery (the remaining 44 walks and the
    // simulation take a few hundred ms). Such an attempt stopped nothing and is made again in
    // a fresh directory; the assertions hold for every attempt the signal did stop.
    let mut stopped = None;
    for attempt in 0..5 {
        let dir = tmp.path().join(format!("stopped-{attempt}"));
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_walkspec"))
            .args(["explore", "--jobs", "2", "--space"])
            .arg(&space)
            .arg("--out")
            .arg(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let first = dir.join("journal/i0-design-0.txt");
        let start = Instant::now();
        while !first.exists() {
            assert!(
                start.elapsed() < Duration::from_secs(300),
                "no batch journalled"
            );
            if let Some(status) = child.try_wait().unwrap() {
                panic!("explore ended before its first batch was journalled: {status}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let killed = std::process::Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        if status.success() {
            // The run ended before the signal: its files are the uninterrupted run's.
            assert_eq!(outputs(&dir), outputs(&whole), "attempt {attempt}");
            continue;
        }
        if dir.join("front.csv").exists() {
            // The signal landed after the last output was written: nothing was stopped.
            continue;
        }
        stopped = Some(dir);
        break;
    }
    let dir = stopped.expect("in five attempts the signal never landed before the run ended");
    explore(&space, &dir, "1").success();
    assert_eq!(outputs(&dir), outputs(&whole));
}

#[test]
fn bad_spaces_exit_2_naming_the_field_and_hopeless_ones_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let space = tmp.path().join("space.ron");
    for (text, expect) in [
        (SMALL.replace("\"T_c\": (0.85, 1.0)", "\"T_x\": (0.85, 1.0)"), "`parameters` names `T_x`"),
        (SMALL.replace("(0.85, 1.0)", "(1.0, 0.85)"), "`parameters.T_c`"),
        (SMALL.replace("(0.85, 1.0)", "(NaN, 1.0)"), "`parameters.T_c.min` = NaN"),
        (
            SMALL.replace(
                "front:",
                "constraints: (min: {\"margin\": Value(0.5)}, max: {\"margin\": Value(0.1)}), front:",
            ),
            "`constraints.margin` contradicts itself",
        ),
    ] {
        std::fs::write(&space, text).unwrap();
        let out = explore(&space, &tmp.path().join("o"), "1").code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(stderr.contains(expect), "expected {expect:?} in: {stderr}");
    }
    // A margin no walk reaches: nothing feasible, exit 1, the constraint named.
    std::fs::write(
        &space,
        SMALL.replace(
            "front:",
            "constraints: (min: {\"margin\": Value(0.2)}), front:",
        ),
    )
    .unwrap();
    let out = explore(&space, &tmp.path().join("o"), "1").code(1);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("no feasible walk") && stderr.contains("`margin >= 0.2` removed the most"),
        "{stderr}"
    );
}

#[test]
fn sharded_islands_merge_into_the_one_machine_files() {
    let space_text = SMALL.replace(
        "screen: (initial: 8, population: 4, generations: 1)",
        "screen: (initial: 6, population: 4, generations: 1, islands: 3)",
    );
    let tmp = tempfile::tempdir().unwrap();
    let space = tmp.path().join("space.ron");
    std::fs::write(&space, space_text).unwrap();
    let whole = tmp.path().join("whole");
    explore(&space, &whole, "2").success();

    let dir = tmp.path().join("sharded");
    let shard = |k: &str| {
        bin()
            .args(["explore", "--jobs", "1", "--shard", k, "--space"])
            .arg(&space)
            .arg("--out")
            .arg(&dir)
            .assert()
    };
    shard("2/2").success();
    // One shard missing: merge names it.
    let out = bin().arg("merge").arg(&dir).assert().code(1);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("missing shards 1 of 2"), "{stderr}");
    shard("1/2").success();
    bin().arg("merge").arg(&dir).assert().success();
    let strip = |files: Vec<(String, Vec<u8>)>| -> Vec<(String, Vec<u8>)> {
        files
            .into_iter()
            .filter(|(n, _)| n != "explore.inputs.ron")
            .collect()
    };
    assert_eq!(strip(outputs(&dir)), outputs(&whole));
    // More shards than islands is a usage error.
    let out = shard("1/4").code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("screen.islands"), "{stderr}");
}

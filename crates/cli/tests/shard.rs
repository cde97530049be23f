//! Sharded sweeps: every `--shard K/N` of a sweep, merged by `walkspec merge`, gives the
//! one-machine `sweep.csv` byte for byte, whatever N and the order the shards finish in; a
//! missing shard is exit 1 naming it; a bad shard spec is exit 2; the Slurm scripts are
//! written with absolute paths and parse as bash.

mod common;

use std::path::Path;

use common::{assert_clean_error, fixtures, run};

fn sweep_file() -> String {
    fixtures().join("sweeps/fig7.ron").display().to_string()
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn merged_shards_equal_the_one_machine_run() {
    let tmp = tempfile::tempdir().unwrap();
    let local = tmp.path().join("local");
    let o = run(&["sweep", "--sweep", &sweep_file(), "--out", &s(&local)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let expected = std::fs::read(local.join("sweep.csv")).unwrap();
    // 5 points: N = 1, 2 (uneven shards) and 5 (one point each), run in reverse order.
    for n in [1usize, 2, 5] {
        let out = tmp.path().join(format!("n{n}"));
        for k in (1..=n).rev() {
            let o = run(&[
                "sweep",
                "--sweep",
                &sweep_file(),
                "--out",
                &s(&out),
                "--shard",
                &format!("{k}/{n}"),
                "--jobs",
                "1",
            ]);
            assert_eq!(o.code, 0, "{}", o.stderr);
            assert!(out.join(format!("shards/sweep.{k}-of-{n}.csv")).exists());
        }
        let o = run(&["merge", &s(&out)]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert!(
            o.stdout
                .starts_with(&format!("merged {n} shards: 5 points")),
            "{}",
            o.stdout
        );
        let merged = std::fs::read(out.join("sweep.csv")).unwrap();
        assert!(merged == expected, "N = {n}: merged sweep.csv differs");
        // No temporary file is left behind.
        let leftovers: Vec<_> = std::fs::read_dir(out.join("shards"))
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
}

#[test]
fn a_missing_shard_is_named_and_bad_shards_are_usage_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    for k in [1, 3] {
        let o = run(&[
            "sweep",
            "--sweep",
            &sweep_file(),
            "--out",
            &s(&out),
            "--shard",
            &format!("{k}/4"),
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
    }
    let o = run(&["merge", &s(&out)]);
    assert_eq!(o.code, 1);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr.contains("missing shards 2, 4 of 4"),
        "{}",
        o.stderr
    );
    assert!(!out.join("sweep.csv").exists());
    for bad in ["0/4", "5/4", "2", "a/b", "1/0"] {
        let o = run(&["sweep", "--sweep", &sweep_file(), "--shard", bad]);
        assert_eq!(o.code, 2, "{bad}: {}", o.stderr);
        assert!(o.stderr.contains("is not a shard"), "{bad}: {}", o.stderr);
    }
    let o = run(&["merge", &s(&tmp.path().join("nothing"))]);
    assert_eq!(o.code, 2, "{}", o.stderr);
}

#[test]
fn slurm_scripts_use_absolute_paths_and_parse_as_bash() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cluster");
    let o = run(&[
        "slurm",
        "sweep",
        "--sweep",
        &sweep_file(),
        "--tasks",
        "4",
        "--out",
        &s(&out),
        "--partition",
        "short",
        "--time",
        "00:10:00",
        "--cpus-per-task",
        "2",
        "--sbatch",
        "--account=lab",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let task = std::fs::read_to_string(out.join("task.sh")).unwrap();
    let root = std::fs::canonicalize(&out).unwrap();
    for line in [
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --partition=short",
        "#SBATCH --time=00:10:00",
        "#SBATCH --account=lab",
        "--shard \"${SLURM_ARRAY_TASK_ID}/4\"",
    ] {
        assert!(task.contains(line), "task.sh lacks `{line}`:\n{task}");
    }
    assert!(
        task.contains(&format!("--out '{}'", root.display())),
        "{task}"
    );
    let submit = std::fs::read_to_string(out.join("submit.sh")).unwrap();
    assert!(
        submit.contains("sbatch --parsable --array=\"$array\""),
        "{submit}"
    );
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    for script in ["task.sh", "merge.sh", "submit.sh"] {
        let ok = std::process::Command::new("bash")
            .arg("-n")
            .arg(out.join(script))
            .status()
            .unwrap()
            .success();
        assert!(ok, "{script} does not parse");
    }
    // More tasks than points: every task must hold a point.
    let o = run(&[
        "slurm",
        "sweep",
        "--sweep",
        &sweep_file(),
        "--tasks",
        "6",
        "--out",
        &s(&out),
    ]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("more than the sweep's 5 points"),
        "{}",
        o.stderr
    );
}

//! `cargo xtask cluster-test`: walkspec's Slurm sweep and exploration on a real (one-node, localhost) Slurm
//! cluster. Installs Debian's `slurm-wlm` and `munge` if absent, starts `munged`, `slurmctld`
//! and `slurmd` with a private key and configuration under `target/cluster-test/`, checks the
//! cluster with a plain array plus an `afterok` job, then
//!
//! 1. runs the default sweep (`fixtures/sweeps/fig7.ron`) on this machine,
//! 2. writes the Slurm scripts with `walkspec slurm sweep --tasks N`, submits them with
//!    `submit.sh`, waits for the array and its merge job, and compares the merged `sweep.csv`
//!    with the local one byte for byte,
//! 3. submits again and cancels array task 2 before it runs: the merge job never runs,
//!    `walkspec merge` fails naming shard 2, no shard 2 file exists; `submit.sh --missing`
//!    cancels the stale merge job, reruns task 2 alone and merges, and that `sweep.csv` must
//!    again be the local one byte for byte,
//! 4. runs a small exploration (one island per task) locally and as `walkspec slurm explore`
//!    (islands screened by the array, the front simulated by the merge job) and compares
//!    `front.csv`, `all.csv` and every walk file byte for byte,
//!
//! and stops the daemons it started, by their pids, also on failure.

mod cluster;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{Context, anyhow, bail};

use crate::flags::ClusterTest;
use cluster::{Cluster, PARTITION, output};

/// The sweep run locally and on the cluster, relative to the workspace root.
const SWEEP: &str = "fixtures/sweeps/fig7.ron";

/// Time spent in each step, for the summary.
#[derive(Default)]
struct Timings(Vec<(String, Duration)>);

impl Timings {
    fn step<T>(&mut self, what: &str, f: impl FnOnce() -> anyhow::Result<T>) -> anyhow::Result<T> {
        eprintln!("cluster-test: {what}");
        let start = Instant::now();
        let value = f().with_context(|| format!("step failed: {what}"))?;
        self.0.push((what.to_string(), start.elapsed()));
        Ok(value)
    }
}

pub(crate) fn run(root: &Path, opts: &ClusterTest) -> anyhow::Result<()> {
    let started = Instant::now();
    if opts.tasks < 2 {
        bail!("--tasks must be at least 2 (task 2 is the one cancelled)");
    }
    let timeout = Duration::from_secs(opts.timeout);
    let base = root.join("target/cluster-test");
    fs::create_dir_all(&base)?;
    let mut t = Timings::default();

    t.step("slurm-wlm and munge installed", cluster::ensure_installed)?;
    let mut cluster = t.step("one-node cluster started", || {
        Cluster::start(&base.join("cluster"))
    })?;
    eprintln!(
        "cluster-test: node {} with {} CPUs; SLURM_CONF={}",
        cluster.node,
        cluster.cpus,
        cluster.dir().join("slurm.conf").display()
    );
    t.step("smoke test: sbatch --wrap array + afterok job", || {
        smoke(&mut cluster, opts.tasks, timeout)
    })?;
    if opts.smoke {
        drop(cluster);
        summary(&t, started);
        return Ok(());
    }

    let bin = match std::env::var_os("WALKSPEC") {
        // A walkspec built elsewhere (an installed or release binary).
        Some(bin) => {
            eprintln!(
                "cluster-test: walkspec from $WALKSPEC: {}",
                bin.to_string_lossy()
            );
            PathBuf::from(bin)
        }
        None => t.step("cargo build -p walkspec", || {
            crate::tools::build_walkspec(root)
        })?,
    };
    let local = base.join("local");
    let out1 = base.join("slurm");
    let out2 = base.join("slurm-missing");
    for dir in [&local, &out1, &out2] {
        if dir.exists() {
            fs::remove_dir_all(dir).with_context(|| format!("removing {}", dir.display()))?;
        }
    }
    let sweep_arg = format!("--sweep={SWEEP}");
    t.step("local sweep (walkspec sweep)", || {
        output(
            Command::new(&bin)
                .args(["sweep", &sweep_arg, "--out"])
                .arg(rel(root, &local))
                .current_dir(root),
            "walkspec sweep",
        )
    })?;
    let expected = local.join("sweep.csv");
    let expected_bytes =
        fs::read(&expected).with_context(|| format!("reading {}", expected.display()))?;
    let points = count_rows(&expected_bytes);
    eprintln!(
        "cluster-test: local sweep.csv: {} bytes, {points} rows",
        expected_bytes.len()
    );

    // Run 1: the whole array, then the merge job.
    t.step("run 1: walkspec slurm sweep", || {
        write_scripts(&bin, root, &out1, opts.tasks)
    })?;
    let jobs = t.step("run 1: submit.sh", || submit(&cluster, &out1, &[]))?;
    eprintln!(
        "cluster-test: array job {} ({} tasks), merge job {}",
        jobs.array, opts.tasks, jobs.merge
    );
    t.step("run 1: array and merge jobs ran", || {
        let stuck = cluster.wait_jobs(&jobs.ids(), timeout)?;
        if !stuck.is_empty() {
            bail!(
                "jobs {} will never run (DependencyNeverSatisfied): an array task failed\n{}",
                stuck.join(","),
                job_report(&cluster, &jobs, &out1)
            );
        }
        expect_completed(&cluster, &jobs, opts.tasks, &out1)
    })?;
    t.step("run 1: merged sweep.csv equals the local one", || {
        same_bytes(&expected_bytes, &expected, &out1.join("sweep.csv"))
    })?;

    // Run 2: task 2 cancelled before it starts (the partition is down while submitting, so
    // no task can start first), then only the missing task resubmitted.
    t.step("run 2: walkspec slurm sweep", || {
        write_scripts(&bin, root, &out2, opts.tasks)
    })?;
    let jobs2 = t.step("run 2: submit.sh, cancel array task 2", || {
        set_partition(&cluster, "DOWN")?;
        // Whatever fails in between, the partition goes up again before the error is shown.
        let submitted = submit(&cluster, &out2, &[]).and_then(|jobs| {
            cluster.run("scancel", &[&format!("{}_2", jobs.array)])?;
            Ok(jobs)
        });
        set_partition(&cluster, "UP")?;
        let jobs = submitted?;
        eprintln!(
            "cluster-test: array job {} ({} tasks), merge job {}; cancelled {}_2",
            jobs.array, opts.tasks, jobs.merge, jobs.array
        );
        Ok(jobs)
    })?;
    t.step("run 2: tasks ended, merge job never runs", || {
        let stuck = cluster.wait_jobs(&jobs2.ids(), timeout)?;
        if stuck != [jobs2.merge.clone()] {
            bail!(
                "expected the merge job {} alone left pending (DependencyNeverSatisfied), \
                 found {stuck:?}\n{}",
                jobs2.merge,
                job_report(&cluster, &jobs2, &out2)
            );
        }
        // The stale merge job stays pending: `submit.sh --missing` cancels it.
        // A task cancelled while pending leaves no record (the array's record just drops it);
        // every other task must have completed.
        let cancelled = format!("{}_2", jobs2.array);
        let states = cluster.job_states(&jobs2.array)?;
        let others = states.iter().filter(|(id, _, _)| id != &cancelled);
        let bad: Vec<String> = states
            .iter()
            .filter(|(id, state, _)| {
                if id == &cancelled {
                    state != "CANCELLED"
                } else {
                    state != "COMPLETED"
                }
            })
            .map(|(id, state, code)| format!("{id} {state} (exit {code})"))
            .collect();
        if !bad.is_empty() || others.count() != opts.tasks - 1 {
            bail!(
                "expected task 2 cancelled and the other {} tasks COMPLETED, found {}\n{}",
                opts.tasks - 1,
                bad.join(", "),
                job_report(&cluster, &jobs2, &out2)
            );
        }
        if out2.join("sweep.csv").exists() {
            bail!(
                "{} exists although the merge job never ran",
                out2.join("sweep.csv").display()
            );
        }
        Ok(())
    })?;
    t.step(
        "run 2: no shard 2 file, walkspec merge fails naming shard 2",
        || {
            check_shards(&out2, opts.tasks, &[2])?;
            let out = Command::new(&bin)
                .arg("merge")
                .arg(&out2)
                .output()
                .context("cannot run walkspec merge")?;
            let stderr = String::from_utf8_lossy(&out.stderr);
            if out.status.code() != Some(1) {
                bail!(
                    "walkspec merge with shard 2 missing exited {} (expected 1): {}",
                    out.status,
                    stderr.trim()
                );
            }
            let numbers: Vec<&str> = stderr
                .split(|c: char| !c.is_ascii_digit())
                .filter(|s| !s.is_empty())
                .collect();
            if !numbers.contains(&"2") {
                bail!(
                    "walkspec merge's message does not name shard 2: {}",
                    stderr.trim()
                );
            }
            eprintln!("cluster-test: walkspec merge: {}", stderr.trim());
            if out2.join("sweep.csv").exists() {
                bail!("walkspec merge wrote sweep.csv although shard 2 is missing");
            }
            Ok(())
        },
    )?;
    let jobs3 = t.step(
        "run 2: submit.sh --missing (cancels the stale merge job)",
        || {
            let jobs = submit(&cluster, &out2, &["--missing"])?;
            eprintln!(
                "cluster-test: array job {}, merge job {}",
                jobs.array, jobs.merge
            );
            // If submit.sh did not cancel the merge job that can never run, the test does, so
            // that the cluster ends empty; but that is a failure of submit.sh --missing.
            let start = Instant::now();
            while !cluster
                .queue(std::slice::from_ref(&jobs2.merge))?
                .is_empty()
            {
                if start.elapsed() > Duration::from_secs(10) {
                    cluster.run("scancel", &[&jobs2.merge])?;
                    bail!(
                        "submit.sh --missing left the stale merge job {} pending",
                        jobs2.merge
                    );
                }
                std::thread::sleep(Duration::from_millis(200));
            }
            let states = cluster.job_states(&jobs2.merge)?;
            if states.iter().any(|(_, state, _)| state != "CANCELLED") {
                bail!(
                    "the stale merge job {} ended {states:?}, expected CANCELLED",
                    jobs2.merge
                );
            }
            eprintln!("cluster-test: stale merge job {} cancelled", jobs2.merge);
            Ok(jobs)
        },
    )?;
    t.step("run 2: missing task and merge job ran", || {
        let stuck = cluster.wait_jobs(&jobs3.ids(), timeout)?;
        if !stuck.is_empty() {
            bail!(
                "jobs {} will never run (DependencyNeverSatisfied)\n{}",
                stuck.join(","),
                job_report(&cluster, &jobs3, &out2)
            );
        }
        let states = cluster.job_states(&jobs3.array)?;
        let tasks: Vec<&str> = states.iter().map(|(id, _, _)| id.as_str()).collect();
        if tasks != [format!("{}_2", jobs3.array)] {
            bail!("submit.sh --missing should submit task 2 alone, submitted {tasks:?}");
        }
        expect_completed(&cluster, &jobs3, 1, &out2)
    })?;
    t.step("run 2: merged sweep.csv equals the local one", || {
        check_shards(&out2, opts.tasks, &[])?;
        same_bytes(&expected_bytes, &expected, &out2.join("sweep.csv"))
    })?;

    // Run 3: an exploration, its islands sharded over the array, the front simulated by the
    // merge job.
    let space = base.join("space.ron");
    fs::write(&space, explore_space(opts.tasks))?;
    let local_ex = base.join("local-explore");
    let out3 = base.join("slurm-explore");
    for dir in [&local_ex, &out3] {
        if dir.exists() {
            fs::remove_dir_all(dir).with_context(|| format!("removing {}", dir.display()))?;
        }
    }
    t.step("local exploration (walkspec explore)", || {
        output(
            Command::new(&bin)
                .args(["explore", "--space"])
                .arg(&space)
                .arg("--out")
                .arg(&local_ex),
            "walkspec explore",
        )
    })?;
    t.step("run 3: walkspec slurm explore", || {
        output(
            Command::new(&bin)
                .args(["slurm", "explore", "--space"])
                .arg(rel(root, &space))
                .arg("--tasks")
                .arg(opts.tasks.to_string())
                .arg("--out")
                .arg(rel(root, &out3))
                .args(["--cpus-per-task", "1", "--partition", PARTITION])
                .current_dir(root),
            "walkspec slurm explore",
        )
    })?;
    let jobs4 = t.step("run 3: submit.sh", || submit(&cluster, &out3, &[]))?;
    t.step("run 3: array and merge jobs ran", || {
        let stuck = cluster.wait_jobs(&jobs4.ids(), timeout)?;
        if !stuck.is_empty() {
            bail!(
                "jobs {} will never run: an array task failed\n{}",
                stuck.join(","),
                job_report(&cluster, &jobs4, &out3)
            );
        }
        expect_completed(&cluster, &jobs4, opts.tasks, &out3)
    })?;
    let compared = t.step(
        "run 3: front.csv, all.csv and walks/ equal the local run",
        || {
            let mut names = vec!["front.csv".to_string(), "all.csv".to_string()];
            let mut walks: Vec<String> = fs::read_dir(local_ex.join("walks"))?
                .flatten()
                .map(|e| format!("walks/{}", e.file_name().to_string_lossy()))
                .collect();
            walks.sort();
            names.extend(walks);
            for name in &names {
                let want = local_ex.join(name);
                let bytes =
                    fs::read(&want).with_context(|| format!("reading {}", want.display()))?;
                same_bytes(&bytes, &want, &out3.join(name))?;
            }
            Ok(names.len())
        },
    )?;

    drop(cluster);
    summary(&t, started);
    eprintln!(
        "cluster-test: passed: {points} sweep points in {} array tasks, sweep.csv identical to \
         the local run twice (all tasks; task 2 cancelled and resubmitted with --missing); an \
         exploration of {} islands in {} tasks, {compared} files identical to the local run",
        opts.tasks, opts.tasks, opts.tasks
    );
    Ok(())
}

/// A small exploration with one island per array task (about a second of screening each).
fn explore_space(islands: usize) -> String {
    format!(
        "(\n    name: \"cluster\",\n    seed: 5,\n    parameters: {{\"T_c\": (0.85, 1.0), \"H_hmax\": (0.76, 0.79)}},\n    \
         objectives: [\"max margin\", \"min peak_torque_knee\"],\n    \
         screen: (initial: 8, population: 4, generations: 1, islands: {islands}),\n    \
         front: (simulate: 3, require_walked: false),\n)\n"
    )
}

/// The array and merge job ids printed by `submit.sh`.
struct Jobs {
    array: String,
    merge: String,
}

impl Jobs {
    fn ids(&self) -> Vec<String> {
        vec![self.array.clone(), self.merge.clone()]
    }
}

/// A path relative to the root when it is below it (what a user would type).
fn rel(root: &Path, path: &Path) -> PathBuf {
    path.strip_prefix(root).unwrap_or(path).to_path_buf()
}

/// The plain-Slurm check: an array of `tasks` tasks each writing a file, and a job depending
/// on all of them (`afterok`) concatenating the files.
fn smoke(cluster: &mut Cluster, tasks: usize, timeout: Duration) -> anyhow::Result<()> {
    let dir = cluster.dir().join("smoke");
    fs::create_dir_all(&dir)?;
    let d = dir.display();
    let array = cluster
        .run(
            "sbatch",
            &[
                "--parsable",
                &format!("--array=1-{tasks}"),
                &format!("--output={d}/%A_%a.out"),
                &format!("--wrap=echo $SLURM_ARRAY_TASK_ID > {d}/task.$SLURM_ARRAY_TASK_ID"),
            ],
        )?
        .trim()
        .to_string();
    let merge = cluster
        .run(
            "sbatch",
            &[
                "--parsable",
                &format!("--dependency=afterok:{array}"),
                &format!("--output={d}/merge.out"),
                &format!("--wrap=cat {d}/task.* | sort -n > {d}/merged"),
            ],
        )?
        .trim()
        .to_string();
    eprintln!("cluster-test: smoke array job {array}, dependent job {merge}");
    let jobs = Jobs { array, merge };
    let stuck = cluster.wait_jobs(&jobs.ids(), timeout)?;
    if !stuck.is_empty() {
        bail!(
            "smoke jobs {} never ran; {}",
            stuck.join(","),
            cluster.logs()
        );
    }
    expect_completed(cluster, &jobs, tasks, &dir)?;
    let merged = fs::read_to_string(dir.join("merged")).context("the dependent job's output")?;
    let want: String = (1..=tasks).map(|i| format!("{i}\n")).collect();
    if merged != want {
        bail!("the dependent job wrote {merged:?}, expected {want:?}");
    }
    Ok(())
}

/// `walkspec slurm sweep --sweep SWEEP --tasks N --out OUT --cpus-per-task 1`, with paths
/// relative to the root as a user would type them (the scripts must make them absolute).
fn write_scripts(bin: &Path, root: &Path, out: &Path, tasks: usize) -> anyhow::Result<()> {
    output(
        Command::new(bin)
            .args(["slurm", "sweep", "--sweep", SWEEP, "--tasks"])
            .arg(tasks.to_string())
            .arg("--out")
            .arg(rel(root, out))
            .args(["--cpus-per-task", "1", "--partition", PARTITION])
            .current_dir(root),
        "walkspec slurm sweep",
    )?;
    for file in ["submit.sh", "task.sh", "merge.sh"] {
        if !out.join(file).is_file() {
            bail!("walkspec slurm sweep wrote no {}", out.join(file).display());
        }
    }
    Ok(())
}

/// Runs `bash OUT/submit.sh ARGS` from the cluster's folder (not the root: the scripts must
/// not depend on the directory they are submitted from) and parses its job ids.
fn submit(cluster: &Cluster, out: &Path, args: &[&str]) -> anyhow::Result<Jobs> {
    let stdout = output(
        cluster
            .cmd("bash")
            .arg(out.join("submit.sh"))
            .args(args)
            .current_dir(cluster.dir()),
        &format!("bash {}/submit.sh {}", out.display(), args.join(" ")),
    )?;
    parse_submit(&stdout)
}

/// The ids in `submit.sh`'s line `array job <ID> (<N> tasks), merge job <ID>`.
fn parse_submit(stdout: &str) -> anyhow::Result<Jobs> {
    let after = |line: &str, key: &str| -> Option<String> {
        let rest = &line[line.find(key)? + key.len()..];
        let id: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        (!id.is_empty()).then_some(id)
    };
    stdout
        .lines()
        .find_map(|line| {
            Some(Jobs {
                array: after(line, "array job ")?,
                merge: after(line, "merge job ")?,
            })
        })
        .ok_or_else(|| {
            anyhow!(
                "submit.sh printed no line `array job <ID> (<N> tasks), merge job <ID>`:\n{stdout}"
            )
        })
}

fn set_partition(cluster: &Cluster, state: &str) -> anyhow::Result<()> {
    cluster
        .run(
            "scontrol",
            &[
                "update",
                &format!("PartitionName={PARTITION}"),
                &format!("State={state}"),
            ],
        )
        .map(drop)
}

/// Fails unless the array's `tasks` tasks and the merge job all ended COMPLETED.
fn expect_completed(
    cluster: &Cluster,
    jobs: &Jobs,
    tasks: usize,
    out: &Path,
) -> anyhow::Result<()> {
    let array = cluster.job_states(&jobs.array)?;
    let merge = cluster.job_states(&jobs.merge)?;
    let bad: Vec<String> = array
        .iter()
        .chain(&merge)
        .filter(|(_, state, _)| state != "COMPLETED")
        .map(|(id, state, code)| format!("{id} {state} (exit {code})"))
        .collect();
    if !bad.is_empty() || array.len() != tasks || merge.len() != 1 {
        bail!(
            "expected {tasks} array tasks and the merge job COMPLETED; {}\n{}",
            if bad.is_empty() {
                format!("found {} array records", array.len())
            } else {
                bad.join(", ")
            },
            job_report(cluster, jobs, out)
        );
    }
    Ok(())
}

/// Job states and the jobs' own logs (`OUT/logs/`), for an error message.
fn job_report(cluster: &Cluster, jobs: &Jobs, out: &Path) -> String {
    let mut text = String::new();
    for id in jobs.ids() {
        match cluster.job_states(&id) {
            Ok(states) => {
                for (id, state, code) in states {
                    text.push_str(&format!("job {id}: {state} (exit {code})\n"));
                }
            }
            Err(e) => text.push_str(&format!("job {id}: {e}\n")),
        }
    }
    for dir in [out.join("logs"), out.to_path_buf()] {
        let Ok(entries) = fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension()
                    .is_some_and(|e| e == "out" || e == "err" || e == "log")
            })
            .collect();
        files.sort();
        for f in files {
            let body = fs::read_to_string(&f).unwrap_or_default();
            let lines: Vec<&str> = body.lines().collect();
            text.push_str(&format!(
                "--- {}:\n{}\n",
                f.display(),
                lines[lines.len().saturating_sub(20)..].join("\n")
            ));
        }
    }
    text.push_str("the daemons' logs:\n");
    text.push_str(&cluster.logs());
    text
}

/// Checks `OUT/shards/`: the shard files `sweep.K-of-N.csv` of every task except `missing`,
/// and nothing else (no partial or temporary file).
fn check_shards(out: &Path, tasks: usize, missing: &[usize]) -> anyhow::Result<()> {
    let dir = out.join("shards");
    let mut found: Vec<String> = fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    let mut want: Vec<String> = (1..=tasks)
        .filter(|k| !missing.contains(k))
        .map(|k| format!("sweep.{k}-of-{tasks}.csv"))
        .collect();
    want.sort();
    if found != want {
        bail!(
            "{} holds {found:?}, expected exactly {want:?}",
            dir.display()
        );
    }
    Ok(())
}

/// Data rows of a CSV file (lines after the header).
fn count_rows(bytes: &[u8]) -> usize {
    bytes
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        .saturating_sub(1)
}

/// Fails unless `got` holds exactly `want` (the bytes of `want_path`), naming the first
/// differing line.
fn same_bytes(want: &[u8], want_path: &Path, got: &Path) -> anyhow::Result<()> {
    let bytes = fs::read(got).with_context(|| format!("reading {}", got.display()))?;
    if bytes == want {
        eprintln!(
            "cluster-test: {} is byte-identical to {} ({} bytes)",
            got.display(),
            want_path.display(),
            bytes.len()
        );
        return Ok(());
    }
    let a = String::from_utf8_lossy(want);
    let b = String::from_utf8_lossy(&bytes);
    let line = a
        .lines()
        .zip(b.lines())
        .position(|(x, y)| x != y)
        .unwrap_or_else(|| a.lines().count().min(b.lines().count()));
    bail!(
        "{} ({} bytes, {} lines) differs from {} ({} bytes, {} lines), first at line {}:\n  \
         local: {:?}\n  slurm: {:?}",
        got.display(),
        bytes.len(),
        b.lines().count(),
        want_path.display(),
        want.len(),
        a.lines().count(),
        line + 1,
        a.lines().nth(line).unwrap_or("(end of file)"),
        b.lines().nth(line).unwrap_or("(end of file)")
    );
}

fn summary(t: &Timings, started: Instant) {
    eprintln!("cluster-test: summary");
    for (what, d) in &t.0 {
        eprintln!("  {:>7.1} s  {what}", d.as_secs_f64());
    }
    eprintln!("  {:>7.1} s  total", started.elapsed().as_secs_f64());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn submit_line_parses() {
        let jobs = parse_submit("array job 12 (4 tasks), merge job 13\n").unwrap();
        assert_eq!((jobs.array.as_str(), jobs.merge.as_str()), ("12", "13"));
        assert!(parse_submit("Submitted batch job 12\n").is_err());
    }

    #[test]
    fn slurm_fields_parse() {
        let f = cluster::fields("NodeName=vm CPUs=2 Boards=1 RealMemory=24105");
        assert_eq!(f.get("CPUs"), Some(&"2"));
        assert_eq!(f.get("RealMemory"), Some(&"24105"));
    }
}

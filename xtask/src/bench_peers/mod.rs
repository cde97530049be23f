//! `cargo xtask bench-peers`: walkspec timed side by side with Pinocchio and MuJoCo on the same
//! 9-DoF planar biped, in one sitting, interleaved, several rounds; one table of medians.
//!
//! Not part of CI. The peers' benchmarks are the scripts of `../shared/peers` (relative to the
//! project root): `bench_pinocchio.sh` (C++, g++ -O3 -march=native against the `pin` wheel's
//! headers) and `bench_mujoco.sh` (C against the `mujoco` wheel's libmujoco). They need a
//! virtualenv holding `pin`, `cmeel-eigen` and `mujoco`, made here if missing, outside the
//! repository (default `$HOME/.cache/walkspec-peers/venv`). Their binaries go to
//! `$HOME/.cache/walkspec-peers/bin`.
//!
//! walkspec's side: the criterion bench `walkspec-dynamics/multibody` (median of
//! `estimates.json`), and, timed here in a release build (the command re-runs itself with
//! `cargo run --release` when built without optimisations), simulation steps with four foot
//! contacts in both simulation modes, mirroring MuJoCo's `stand` and `drop` scenarios, the
//! gait planner's default walk with its search, and the whole pipeline on a 6-step walk.

mod criterion;
mod peers;
mod table;
mod timings;
mod venv;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::flags::BenchPeers;
use criterion::run_walkspec_multibody;
use peers::{build_peers, run_mujoco, run_pinocchio};
use table::{Rows, table};
use timings::{run_walkspec_pipeline, run_walkspec_plan, run_walkspec_sim};
use venv::ensure_venv;

/// Environment variable marking the release re-run (so it does not re-run itself again).
const REEXEC_ENV: &str = "WALKSPEC_BENCH_PEERS_RELEASE";

/// Sizes of one run.
struct Sizes {
    rounds: usize,
    pin_calls: u64,
    mj_steps: u64,
    ws_steps: u64,
    plan_reps: usize,
    warm_up: &'static str,
    measure: &'static str,
}

impl Sizes {
    fn new(quick: bool, rounds: Option<usize>) -> Sizes {
        if quick {
            Sizes {
                rounds: rounds.unwrap_or(1),
                pin_calls: 50_000,
                mj_steps: 20_000,
                ws_steps: 20_000,
                plan_reps: 5,
                warm_up: "0.5",
                measure: "1",
            }
        } else {
            Sizes {
                rounds: rounds.unwrap_or(3),
                pin_calls: 300_000,
                mj_steps: 60_000,
                ws_steps: 60_000,
                plan_reps: 15,
                warm_up: "1",
                measure: "2",
            }
        }
    }
}

/// Where things live.
struct Paths {
    root: PathBuf,
    peers: PathBuf,
    venv: PathBuf,
    bin: PathBuf,
    criterion: PathBuf,
    /// Run the peers' binaries directly instead of through their scripts (`--skip-build`).
    direct: bool,
}

/// Runs the whole comparison and prints the table.
pub(crate) fn run(root: &Path, cmd: &BenchPeers) -> Result<()> {
    if cfg!(debug_assertions) && std::env::var_os(REEXEC_ENV).is_none() {
        return reexec_release(root);
    }
    if cmd.rounds == Some(0) {
        bail!("--rounds 0 is out of range: at least 1 round is needed");
    }
    let sizes = Sizes::new(cmd.quick, cmd.rounds);
    let cache = cache_dir()?;
    let peers = match &cmd.peers {
        Some(p) => p.clone(),
        None => root.join("../shared/peers"),
    };
    let peers = peers.canonicalize().with_context(|| {
        format!(
            "the peers' scripts folder {} is missing (pass --peers DIR)",
            peers.display()
        )
    })?;
    for f in ["bench_pinocchio.sh", "bench_mujoco.sh", "models/biped7.xml"] {
        if !peers.join(f).is_file() {
            bail!("{} has no {f}: not the peers' folder", peers.display());
        }
    }
    let venv = cmd.venv.clone().unwrap_or_else(|| cache.join("venv"));
    let venv = absolute(&venv)?;
    let root_abs = root
        .canonicalize()
        .context("cannot resolve the project root")?;
    if venv.starts_with(&root_abs) {
        bail!(
            "--venv {} is inside the repository: put the virtualenv outside it",
            venv.display()
        );
    }
    let paths = Paths {
        root: root_abs,
        peers,
        venv,
        bin: cache.join("bin"),
        criterion: cache.join("criterion"),
        direct: cmd.skip_build,
    };
    std::fs::create_dir_all(&paths.bin)
        .with_context(|| format!("cannot create {}", paths.bin.display()))?;

    println!("bench-peers: {}", machine_note());
    if cmd.skip_build {
        for b in ["bench_pinocchio", "bench_mujoco"] {
            if !paths.bin.join(b).is_file() {
                bail!(
                    "--skip-build: {} is missing: run once without --skip-build",
                    paths.bin.join(b).display()
                );
            }
        }
    } else {
        ensure_venv(&paths.venv)?;
        build_peers(&paths)?;
    }

    let mut rows = Rows::default();
    for r in 0..sizes.rounds {
        println!("round {}/{} (load {})", r + 1, sizes.rounds, load_average());
        run_pinocchio(&paths, &sizes, &mut rows)?;
        run_walkspec_multibody(&paths, &sizes, &mut rows)?;
        run_mujoco(&paths, &sizes, &mut rows)?;
        run_walkspec_sim(&sizes, &mut rows)?;
        run_walkspec_plan(&sizes, &mut rows)?;
        run_walkspec_pipeline(&sizes, &mut rows)?;
    }
    println!("\n{}", table(&rows));
    println!("bench-peers: done ({})", machine_note());
    Ok(())
}

/// Re-runs this command from a release build (walkspec's code must be timed optimised).
fn reexec_release(root: &Path) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| OsString::from("cargo"));
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    println!("bench-peers: re-running from a release build (cargo run --release -p xtask)");
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["run", "--release", "--quiet", "-p", "xtask", "--"])
        .args(args)
        .env(REEXEC_ENV, "1")
        .status()
        .context("cannot start cargo for the release build")?;
    if !status.success() {
        bail!("the release run of bench-peers failed ({status})");
    }
    Ok(())
}

/// `$HOME/.cache/walkspec-peers`.
fn cache_dir() -> Result<PathBuf> {
    let home = std::env::var_os("HOME")
        .filter(|h| !h.is_empty())
        .context("HOME is not set: pass --venv and set HOME for the cache folder")?;
    Ok(PathBuf::from(home).join(".cache/walkspec-peers"))
}

fn absolute(p: &Path) -> Result<PathBuf> {
    if p.is_absolute() {
        Ok(p.to_path_buf())
    } else {
        Ok(std::env::current_dir()
            .context("cannot read the current folder")?
            .join(p))
    }
}

/// Runs a command, returning its standard output; a failure carries its standard error.
fn output(cmd: &mut Command, what: &str) -> Result<String> {
    let out = cmd
        .output()
        .with_context(|| format!("cannot start {what}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(15).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        bail!("{what} failed ({}):\n{}", out.status, tail.join("\n"));
    }
    String::from_utf8(out.stdout).with_context(|| format!("{what} printed non-UTF-8 output"))
}

/// `nproc`, CPU model and load average.
fn machine_note() -> String {
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".to_string());
    format!("{cpus} CPUs, {model}, load average {}", load_average())
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".to_string())
}

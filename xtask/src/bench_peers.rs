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

use std::ffi::OsString;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use walkspec_model::{NJ, NQ, NV};

use anyhow::{Context, Result, bail};
use walkspec_dynamics::{Ground, IntegratorKind, JointTarget, SimParams, Simulator};
use walkspec_model::Biped;

use crate::flags::BenchPeers;

/// Environment variable marking the release re-run (so it does not re-run itself again).
const REEXEC_ENV: &str = "WALKSPEC_BENCH_PEERS_RELEASE";

/// The crouch of MuJoCo's `stand` scenario [rad]: hip -0.25, knee 0.5, ankle -0.25 per leg
/// (soles flat, ankle under the hip), as in `bench_mujoco.c`.
const POSE: [f64; NJ] = [-0.25, 0.5, -0.25, -0.25, 0.5, -0.25];
/// [rad] The symmetry break of `bench_mujoco.c` on the right hip.
const HIP_NUDGE: f64 = 1e-3;
/// [N m/rad] and [N m s/rad]: the PD servos of `biped7.xml` (kp = 1000, kv = 10).
const KP: f64 = 1000.0;
/// See [`KP`].
const KD: f64 = 10.0;
/// [m] Release height of the `drop` scenario above standing, as in `bench_mujoco.c`.
const DROP_LIFT: f64 = 0.10;
/// [s] Simulated time of one episode (the state is reset between episodes, untimed).
const EPISODE: f64 = 2.0;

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

/// Whether `venv` can import pinocchio and mujoco and holds Eigen's headers.
fn venv_ready(venv: &Path) -> bool {
    let python = venv.join("bin/python");
    if !python.is_file() {
        return false;
    }
    let ok = Command::new(&python)
        .args(["-c", "import pinocchio, mujoco"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    ok && site_packages(venv)
        .map(|s| s.join("cmeel.prefix/include/eigen3").is_dir())
        .unwrap_or(false)
}

fn site_packages(venv: &Path) -> Option<PathBuf> {
    let lib = std::fs::read_dir(venv.join("lib")).ok()?;
    lib.filter_map(|e| e.ok())
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("python3"))
        })
        .map(|p| p.join("site-packages"))
}

/// Makes the virtualenv with the peers' wheels if it is not ready.
fn ensure_venv(venv: &Path) -> Result<()> {
    if venv_ready(venv) {
        println!("venv: {} (ready)", venv.display());
        return Ok(());
    }
    output(
        Command::new("python3").arg("--version"),
        "python3 (is Python 3 installed and on PATH?)",
    )?;
    if !venv.join("bin/python").is_file() {
        println!("venv: creating {}", venv.display());
        output(
            Command::new("python3").args(["-m", "venv"]).arg(venv),
            "python3 -m venv (the venv module may need the python3-venv package)",
        )?;
    }
    println!("venv: pip install numpy scipy pin cmeel-eigen mujoco (a few minutes)");
    output(
        Command::new(venv.join("bin/pip")).args([
            "install",
            "-q",
            "numpy",
            "scipy",
            "pin",
            "cmeel-eigen",
            "mujoco",
        ]),
        "pip install of the peers' wheels (network or PyPI problem?)",
    )?;
    if !venv_ready(venv) {
        bail!(
            "the virtualenv {} still cannot import pinocchio and mujoco or lacks Eigen's headers",
            venv.display()
        );
    }
    Ok(())
}

/// Compiles the peers' benchmarks through their scripts (each run for a trivial size).
fn build_peers(p: &Paths) -> Result<()> {
    for (tool, what) in [
        ("g++", "Pinocchio's benchmark"),
        ("gcc", "MuJoCo's benchmark"),
    ] {
        output(
            Command::new(tool).arg("--version"),
            &format!("{tool} (needed to compile {what})"),
        )?;
    }
    println!("build: Pinocchio benchmark (about 2 minutes on 2 cores, only when out of date)");
    peer_script(p, "bench_pinocchio.sh", &["1", "1"])?;
    println!("build: MuJoCo benchmark");
    peer_script(p, "bench_mujoco.sh", &["1", "1"])?;
    Ok(())
}

/// Runs a peer script with `VENV` and `OUT_BIN` set, from the project root, through the
/// relative path `../shared/peers` when that is where the peers are.
fn peer_script(p: &Paths, script: &str, args: &[&str]) -> Result<String> {
    let rel = Path::new("../shared/peers");
    let dir = match p.root.join(rel).canonicalize() {
        Ok(d) if d == p.peers => rel.to_path_buf(),
        _ => p.peers.clone(),
    };
    let bin = p.bin.join(script.trim_end_matches(".sh"));
    output(
        Command::new("bash")
            .current_dir(&p.root)
            .arg(dir.join(script))
            .args(args)
            .env("VENV", &p.venv)
            .env("OUT_BIN", bin),
        script,
    )
}

/// Medians collected over the rounds: `(operation, walkspec [ns or 1/s], peer label, peer
/// value)`, keyed by operation.
#[derive(Default)]
struct Rows {
    /// `(key, samples)`.
    values: Vec<(String, Vec<f64>)>,
    notes: Vec<String>,
}

impl Rows {
    fn push(&mut self, key: &str, value: f64) {
        match self.values.iter_mut().find(|(k, _)| k == key) {
            Some((_, v)) => v.push(value),
            None => self.values.push((key.to_string(), vec![value])),
        }
    }

    fn median(&self, key: &str) -> Option<f64> {
        let (_, v) = self.values.iter().find(|(k, _)| k == key)?;
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        Some(s[s.len() / 2])
    }

    fn note(&mut self, text: String) {
        if !self.notes.contains(&text) {
            self.notes.push(text);
        }
    }
}

/// Parses `name   median  1234.5 ns ...` lines of the Pinocchio benchmark.
fn parse_pinocchio(text: &str, rows: &mut Rows) -> Result<()> {
    let mut found = 0;
    for line in text.lines() {
        if line.starts_with("pinocchio ") {
            rows.note(line.trim().to_string());
            continue;
        }
        let Some((name, rest)) = line.split_once(" median ") else {
            continue;
        };
        let Some(ns) = rest
            .split_whitespace()
            .next()
            .and_then(|x| x.parse::<f64>().ok())
        else {
            continue;
        };
        rows.push(&format!("pin:{}", name.trim()), ns);
        found += 1;
    }
    if found == 0 {
        bail!("no timing found in the Pinocchio benchmark's output:\n{text}");
    }
    Ok(())
}

/// Parses the MuJoCo benchmark: `Euler stand dt=0.0001 median 155000 steps/s ... BADQACC=0`
/// and `standing, contacts on : mj_forward median 6800 ns/call, mj_inverse median 4200 ...`.
fn parse_mujoco(text: &str, rows: &mut Rows) -> Result<()> {
    let mut found = 0;
    for line in text.lines() {
        if line.starts_with("MuJoCo ") {
            rows.note(line.trim().to_string());
            continue;
        }
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() > 4 && t[2].starts_with("dt=") && t[3] == "median" {
            let sps: f64 = t[4]
                .parse()
                .with_context(|| format!("bad steps/s in MuJoCo's line {line:?}"))?;
            let dt = t[2].trim_start_matches("dt=");
            rows.push(&format!("mj:{} {} dt={dt}", t[0], t[1]), sps);
            if let Some(bad) = line.split("BADQACC=").nth(1)
                && bad.trim() != "0"
            {
                rows.note(format!(
                    "MuJoCo {} {} dt={dt} was unstable (BADQACC={})",
                    t[0],
                    t[1],
                    bad.trim()
                ));
            }
            found += 1;
        } else if let Some((head, rest)) = line.split_once(": mj_forward median ") {
            let contact = if head.contains("contacts on") {
                "contact"
            } else {
                "free"
            };
            let fwd = rest
                .split_whitespace()
                .next()
                .and_then(|x| x.parse::<f64>().ok());
            let inv = rest
                .split_once("mj_inverse median ")
                .and_then(|(_, r)| r.split_whitespace().next())
                .and_then(|x| x.parse::<f64>().ok());
            if let (Some(f), Some(i)) = (fwd, inv) {
                rows.push(&format!("mj:forward {contact}"), f);
                rows.push(&format!("mj:inverse {contact}"), i);
                found += 1;
            }
        }
    }
    if found == 0 {
        bail!("no timing found in the MuJoCo benchmark's output:\n{text}");
    }
    Ok(())
}

fn run_pinocchio(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let n = s.pin_calls.to_string();
    let text = if p.direct {
        // --skip-build: run the binary the script built, as the script would.
        output(
            Command::new(p.bin.join("bench_pinocchio")).args([n.as_str(), "1"]),
            "the Pinocchio benchmark",
        )?
    } else {
        peer_script(p, "bench_pinocchio.sh", &[n.as_str(), "1"])?
    };
    parse_pinocchio(&text, rows)
}

fn run_mujoco(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let n = s.mj_steps.to_string();
    let model = p.peers.join("models/biped7.xml");
    let text = if p.direct {
        output(
            Command::new(p.bin.join("bench_mujoco"))
                .arg(&model)
                .args([n.as_str(), "1"]),
            "the MuJoCo benchmark",
        )?
    } else {
        peer_script(p, "bench_mujoco.sh", &[n.as_str(), "1"])?
    };
    parse_mujoco(&text, rows)
}

/// The criterion benches of `walkspec-dynamics/multibody` whose medians are read.
const MULTIBODY: [&str; 6] = [
    "rnea",
    "nonlinear_effects",
    "crba",
    "aba",
    "center_of_mass",
    "contact_points",
];

fn run_walkspec_multibody(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| OsString::from("cargo"));
    output(
        Command::new(cargo)
            .current_dir(&p.root)
            .args([
                "bench",
                "--quiet",
                "-p",
                "walkspec-dynamics",
                "--bench",
                "multibody",
                "--",
                "--warm-up-time",
                s.warm_up,
                "--measurement-time",
                s.measure,
                "--noplot",
            ])
            .env("CRITERION_HOME", &p.criterion)
            .env_remove(REEXEC_ENV),
        "cargo bench -p walkspec-dynamics --bench multibody",
    )?;
    for name in MULTIBODY {
        let file = p
            .criterion
            .join("multibody")
            .join(name)
            .join("new/estimates.json");
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("criterion wrote no {}", file.display()))?;
        let ns =
            criterion_median(&text).with_context(|| format!("no median in {}", file.display()))?;
        rows.push(&format!("ws:{name}"), ns);
    }
    Ok(())
}

/// The median's point estimate [ns] of a criterion `estimates.json`.
fn criterion_median(json: &str) -> Option<f64> {
    /// The part of `estimates.json` read here (criterion writes more).
    #[derive(serde::Deserialize)]
    struct Estimates {
        median: Estimate,
    }
    #[derive(serde::Deserialize)]
    struct Estimate {
        point_estimate: f64,
    }
    serde_json::from_str::<Estimates>(json)
        .ok()
        .map(|e| e.median.point_estimate)
}

/// The two walkspec simulation modes.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// All nine coordinates free under PD joint torques (MuJoCo's servo model).
    Torque,
    /// Joints driven along the crouch, base free (the paper's DADS setting).
    Motion,
}

/// One walkspec simulation scenario: an episode of [`EPISODE`] from the crouch, standing
/// (`lift = 0`) or dropped from `lift` [m].
struct Episode {
    sim: Simulator,
    q0: [f64; NQ],
}

impl Episode {
    fn new(kind: IntegratorKind, dt: f64, lift: f64) -> Result<Episode> {
        let params = SimParams {
            integrator: kind,
            dt,
            output_interval: dt,
            rtol: 1e-10,
            atol: 1e-12,
            dt_min: 1e-12,
            ..SimParams::default()
        };
        let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params)
            .context("walkspec simulator")?;
        let mut q0 = [0.0; 9];
        q0[3..].copy_from_slice(&POSE);
        q0[3] += HIP_NUDGE;
        q0[1] = sim.static_base_height(&q0).context("standing height")? + lift;
        Ok(Episode { sim, q0 })
    }

    /// Runs `steps` steps of `dt` [s] from the initial state, restarting after every
    /// [`EPISODE`]; returns the time spent stepping [s] and the base `(z, pitch)` after each
    /// step of the last episode into `trace` (if given).
    fn run(
        &mut self,
        mode: Mode,
        dt: f64,
        steps: u64,
        mut trace: Option<&mut Vec<[f64; 2]>>,
    ) -> Result<f64> {
        let per_episode = (EPISODE / dt).round() as u64;
        let mut done = 0;
        let mut spent = 0.0;
        let mut joints = |_t: f64, j: &mut JointTarget| {
            j.q = POSE;
            j.q[0] += HIP_NUDGE;
            j.v = [0.0; 6];
            j.a = [0.0; 6];
        };
        let mut pd = |_t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]| {
            for j in 0..6 {
                let r = if j == 0 { POSE[0] + HIP_NUDGE } else { POSE[j] };
                tau[j] = KP * (r - q[3 + j]) - KD * v[3 + j];
            }
        };
        while done < steps {
            let n = per_episode.min(steps - done);
            if let Some(tr) = trace.as_deref_mut() {
                tr.clear();
            }
            let mut t = 0.0;
            match mode {
                Mode::Torque => {
                    let mut x = [0.0; 18];
                    x[..9].copy_from_slice(&self.q0);
                    let t0 = Instant::now();
                    for _ in 0..n {
                        self.sim
                            .step_torque_driven(&mut t, &mut x, dt, &mut pd)
                            .context("walkspec torque-driven step")?;
                        if let Some(tr) = trace.as_deref_mut() {
                            tr.push([x[1], x[2]]);
                        }
                    }
                    spent += t0.elapsed().as_secs_f64();
                    std::hint::black_box(&x);
                }
                Mode::Motion => {
                    let mut x = [self.q0[0], self.q0[1], self.q0[2], 0.0, 0.0, 0.0];
                    let t0 = Instant::now();
                    for _ in 0..n {
                        self.sim
                            .step_motion_driven(&mut t, &mut x, dt, &mut joints)
                            .context("walkspec motion-driven step")?;
                        if let Some(tr) = trace.as_deref_mut() {
                            tr.push([x[1], x[2]]);
                        }
                    }
                    spent += t0.elapsed().as_secs_f64();
                    std::hint::black_box(&x);
                }
            }
            done += n;
        }
        Ok(spent)
    }
}

fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Torque => "torque",
        Mode::Motion => "motion",
    }
}

fn kind_name(k: IntegratorKind) -> &'static str {
    match k {
        IntegratorKind::SemiImplicitEuler => "Euler",
        IntegratorKind::Rk4 => "RK4",
        _ => "DoPri",
    }
}

/// Simulation steps per second with four contacts, both modes, semi-implicit Euler and RK4,
/// dt 1e-4 and 1e-3, standing and dropped; plus the accuracy of each against a tight
/// Dormand-Prince reference (largest base height error over the drop episode).
fn run_walkspec_sim(s: &Sizes, rows: &mut Rows) -> Result<()> {
    for mode in [Mode::Torque, Mode::Motion] {
        for kind in [IntegratorKind::SemiImplicitEuler, IntegratorKind::Rk4] {
            for dt in [1e-4, 1e-3] {
                for (scenario, lift) in [("stand", 0.0), ("drop", DROP_LIFT)] {
                    let key = format!(
                        "ws:sim {} {} {scenario} dt={dt}",
                        mode_name(mode),
                        kind_name(kind)
                    );
                    // A diverging scenario is reported, not fatal: the others still run.
                    let timed = Episode::new(kind, dt, lift)
                        .and_then(|mut ep| ep.run(mode, dt, s.ws_steps, None));
                    match timed {
                        Ok(spent) => rows.push(&key, s.ws_steps as f64 / spent),
                        Err(e) => {
                            rows.note(format!("{}: {e:#}", &key[3..]));
                            rows.push(&format!("div:{key}"), 1.0);
                            continue;
                        }
                    }
                    let acc_key = format!("acc:{key}");
                    if rows.median(&acc_key).is_none() {
                        match accuracy(mode, kind, dt, lift) {
                            Ok(err) => rows.push(&acc_key, err),
                            Err(e) => rows.note(format!("accuracy of {}: {e:#}", &key[3..])),
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// [m] Largest base-height error over one episode against Dormand-Prince at rtol 1e-10,
/// both sampled every `dt`.
fn accuracy(mode: Mode, kind: IntegratorKind, dt: f64, lift: f64) -> Result<f64> {
    let steps = (EPISODE / dt).round() as u64;
    let mut a = Vec::with_capacity(steps as usize);
    let mut b = Vec::with_capacity(steps as usize);
    Episode::new(kind, dt, lift)?.run(mode, dt, steps, Some(&mut a))?;
    Episode::new(IntegratorKind::DormandPrince, dt, lift)?.run(mode, dt, steps, Some(&mut b))?;
    Ok(a.iter()
        .zip(&b)
        .map(|(x, y)| (x[0] - y[0]).abs())
        .fold(0.0, f64::max))
}

/// The gait planner on the default walk (pattern and (x_sd, x_ed) search) [ns per plan].
fn run_walkspec_plan(s: &Sizes, rows: &mut Rows) -> Result<()> {
    let robot = Biped::huang1999();
    let walk = walkspec_gait::WalkParams::huang1999();
    let mut times = Vec::with_capacity(s.plan_reps);
    for _ in 0..s.plan_reps {
        let t0 = Instant::now();
        let p = walkspec_gait::plan(&robot, &walk).context("planning the default walk")?;
        times.push(t0.elapsed().as_secs_f64() * 1e9);
        std::hint::black_box(&p);
    }
    times.sort_by(f64::total_cmp);
    rows.push("ws:plan default", times[times.len() / 2]);
    rows.note(format!("default walk: {} steps", walk.steps));
    Ok(())
}

/// The whole pipeline on the default walk lengthened to 6 steps (plan with search, settle,
/// motion-driven simulation, specifications, estimate) [ns per run], one workspace reused.
fn run_walkspec_pipeline(s: &Sizes, rows: &mut Rows) -> Result<()> {
    let mut inputs = walkspec_pipeline::Inputs::huang1999();
    inputs.walk.steps = 6;
    let mut ws = walkspec_pipeline::Workspace::new(&inputs);
    let reps = s.plan_reps.div_ceil(3);
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        let r = walkspec_pipeline::run_with(&mut ws, &inputs)
            .context("the pipeline on the 6-step walk")?;
        times.push(t0.elapsed().as_secs_f64() * 1e9);
        std::hint::black_box(&r);
    }
    times.sort_by(f64::total_cmp);
    rows.push("ws:pipeline 6 steps", times[times.len() / 2]);
    rows.note(format!(
        "pipeline: simulation with {:?}, dt {} s, output every {} s",
        inputs.sim.integrator, inputs.sim.dt, inputs.sim.output_interval
    ));
    Ok(())
}

/// One row of the table.
struct Line {
    op: String,
    walkspec: String,
    peer: String,
    ratio: String,
    target: String,
}

/// Formats the table: per-call times [ns] (peer / walkspec = speed-up) and steps per second
/// (walkspec / peer = speed-up).
fn table(rows: &Rows) -> String {
    let mut lines = Vec::new();
    // Where Pinocchio has two variants (LOCAL and WORLD conventions), the faster one.
    let ns_pairs: [(&str, &str, &[&str], Option<f64>); 6] = [
        ("rnea", "ws:rnea", &["pin:rnea"], Some(8.0)),
        (
            "aba",
            "ws:aba",
            &["pin:aba (default LOCAL)", "pin:aba (WORLD)"],
            Some(8.0),
        ),
        (
            "nonlinear_effects",
            "ws:nonlinear_effects",
            &["pin:nonLinearEffects"],
            Some(8.0),
        ),
        (
            "crba",
            "ws:crba",
            &["pin:crba (default LOCAL)", "pin:crba (WORLD)"],
            Some(3.0),
        ),
        (
            "center_of_mass",
            "ws:center_of_mass",
            &["pin:centerOfMass(q)"],
            None,
        ),
        (
            "contact_points (fk q, v)",
            "ws:contact_points",
            &["pin:forwardKinematics(q,v,a)"],
            None,
        ),
    ];
    for (op, w, peers, target) in ns_pairs {
        let best = peers
            .iter()
            .filter_map(|p| rows.median(p).map(|v| (*p, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let (Some(wv), Some((p, pv))) = (rows.median(w), best) else {
            continue;
        };
        let ratio = pv / wv;
        lines.push(Line {
            op: op.to_string(),
            walkspec: format!("{wv:.0} ns"),
            peer: format!("{pv:.0} ns ({})", &p[4..]),
            ratio: format!("{ratio:.2}x"),
            target: target.map_or(String::new(), |t| {
                format!(">= {t}x: {}", if ratio >= t { "met" } else { "MISSED" })
            }),
        });
    }
    for mode in ["torque", "motion"] {
        for (kind, peer) in [("Euler", "Euler"), ("RK4", "RK4")] {
            for scenario in ["stand", "drop"] {
                for dt in ["0.0001", "0.001"] {
                    let w = format!("ws:sim {mode} {kind} {scenario} dt={dt}");
                    let p = format!("mj:{peer} {scenario} dt={dt}");
                    let Some(pv) = rows.median(&p) else {
                        continue;
                    };
                    let Some(wv) = rows.median(&w) else {
                        if rows.median(&format!("div:{w}")).is_some() {
                            lines.push(Line {
                                op: format!(
                                    "sim step, {mode}-driven, {kind}, {scenario}, dt {dt} s"
                                ),
                                walkspec: "diverged (see note)".to_string(),
                                peer: format!("{:.0} k/s (MuJoCo {peer})", pv / 1e3),
                                ratio: "-".to_string(),
                                target: "unstable at this dt".to_string(),
                            });
                        }
                        continue;
                    };
                    let acc = rows.median(&format!("acc:{w}"));
                    let ratio = wv / pv;
                    lines.push(Line {
                        op: format!("sim step, {mode}-driven, {kind}, {scenario}, dt {dt} s"),
                        walkspec: match acc {
                            Some(e) => format!("{:.0} k/s (err {e:.1e} m)", wv / 1e3),
                            None => format!("{:.0} k/s", wv / 1e3),
                        },
                        peer: format!("{:.0} k/s (MuJoCo {peer})", pv / 1e3),
                        ratio: format!("{ratio:.2}x"),
                        target: format!(">= 5x: {}", if ratio >= 5.0 { "met" } else { "MISSED" }),
                    });
                }
            }
        }
    }
    if let Some(v) = rows.median("ws:pipeline 6 steps") {
        lines.push(Line {
            op: "pipeline (plan, simulate, specs), 6-step walk".to_string(),
            walkspec: format!("{:.0} ms", v / 1e6),
            peer: "-".to_string(),
            ratio: "-".to_string(),
            target: format!("<= 250 ms: {}", if v <= 250e6 { "met" } else { "MISSED" }),
        });
    }
    if let Some(v) = rows.median("ws:plan default") {
        lines.push(Line {
            op: "plan + search, default walk".to_string(),
            walkspec: format!("{:.2} ms", v / 1e6),
            peer: "-".to_string(),
            ratio: "-".to_string(),
            target: format!("<= 20 ms: {}", if v <= 20e6 { "met" } else { "MISSED" }),
        });
    }
    let w = [
        "operation".len(),
        "walkspec".len(),
        "peer".len(),
        "speed-up".len(),
        "target".len(),
    ];
    let mut w = w;
    for l in &lines {
        w[0] = w[0].max(l.op.len());
        w[1] = w[1].max(l.walkspec.len());
        w[2] = w[2].max(l.peer.len());
        w[3] = w[3].max(l.ratio.len());
        w[4] = w[4].max(l.target.len());
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| {:<a$} | {:>b$} | {:>c$} | {:>d$} | {:<e$} |",
        "operation",
        "walkspec",
        "peer",
        "speed-up",
        "target",
        a = w[0],
        b = w[1],
        c = w[2],
        d = w[3],
        e = w[4]
    );
    let _ = writeln!(
        out,
        "|{}|{}:|{}:|{}:|{}|",
        "-".repeat(w[0] + 2),
        "-".repeat(w[1] + 1),
        "-".repeat(w[2] + 1),
        "-".repeat(w[3] + 1),
        "-".repeat(w[4] + 2)
    );
    for l in &lines {
        let _ = writeln!(
            out,
            "| {:<a$} | {:>b$} | {:>c$} | {:>d$} | {:<e$} |",
            l.op,
            l.walkspec,
            l.peer,
            l.ratio,
            l.target,
            a = w[0],
            b = w[1],
            c = w[2],
            d = w[3],
            e = w[4]
        );
    }
    let _ = writeln!(
        out,
        "\nspeed-up: peer time / walkspec time (per call), walkspec / peer steps per second (simulation);"
    );
    let _ = writeln!(
        out,
        "medians over the rounds; err: largest base-height deviation over a 2 s episode from Dormand-Prince at rtol 1e-10"
    );
    for n in &rows.notes {
        let _ = writeln!(out, "note: {n}");
    }
    let _ = writeln!(
        out,
        "\nevery round ([ns] per call, [1/s] steps, [m] errors; pin: Pinocchio, mj: MuJoCo, ws: walkspec):"
    );
    for (key, values) in &rows.values {
        if key.starts_with("div:") {
            continue;
        }
        let v: Vec<String> = values
            .iter()
            .map(|x| {
                if x.abs() < 1.0 {
                    format!("{x:.3e}")
                } else {
                    format!("{x:.1}")
                }
            })
            .collect();
        let _ = writeln!(out, "  {key}: {}", v.join(" "));
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_peers_outputs_and_criterion() {
        let pin = "pinocchio 3.4.0, Eigen 3.4.0, N=1000 calls x 1 rounds (median ns/call)\n\
                   rnea                                     median   1300.5 ns   rounds: 1300.5\n\
                   aba (default LOCAL)                      median   2230.0 ns   rounds: 2230.0\n";
        let mj = "MuJoCo 3.3.0, model m.xml: nq=9\n\
                  Euler        stand     dt=0.0001 median     155000 steps/s (6.45 us/step)  rounds: 155000  | end of episode: ncon=4.0 solver_iter=1.0 base_z=0.8 pitch=0.0 BADQACC=0\n\
                  standing, contacts on : mj_forward median 6800 ns/call, mj_inverse median 4200 ns/call (ncon=4) rounds fwd: 6800 inv: 4200\n";
        let mut rows = Rows::default();
        parse_pinocchio(pin, &mut rows).unwrap();
        parse_mujoco(mj, &mut rows).unwrap();
        assert_eq!(rows.median("pin:rnea"), Some(1300.5));
        assert_eq!(rows.median("pin:aba (default LOCAL)"), Some(2230.0));
        assert_eq!(rows.median("mj:Euler stand dt=0.0001"), Some(155000.0));
        assert_eq!(rows.median("mj:forward contact"), Some(6800.0));
        assert_eq!(rows.median("mj:inverse contact"), Some(4200.0));
        assert!(parse_pinocchio("garbage", &mut rows).is_err());
        let est = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0},"point_estimate":1.5,"standard_error":0.1},"median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":100.0,"upper_bound":120.0},"point_estimate":110.25,"standard_error":0.1}}"#;
        assert_eq!(criterion_median(est), Some(110.25));
        assert_eq!(criterion_median("{}"), None);
    }

    #[test]
    fn table_compares_with_the_faster_peer_variant() {
        let mut rows = Rows::default();
        rows.push("ws:aba", 100.0);
        rows.push("pin:aba (default LOCAL)", 1000.0);
        rows.push("pin:aba (WORLD)", 750.0);
        let t = table(&rows);
        let line = t.lines().find(|l| l.starts_with("| aba")).unwrap();
        assert!(line.contains("750 ns (aba (WORLD))"), "{line}");
        assert!(line.contains("7.50x") && line.contains("MISSED"), "{line}");
    }
}

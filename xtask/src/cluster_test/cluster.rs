//! A one-node Slurm cluster on localhost, for `cargo xtask cluster-test`: Debian's `slurm-wlm`
//! and `munge` (installed with apt-get if absent), a private munge key and socket, a
//! `slurm.conf` whose state, spool, log and pid files all live in one fresh folder, and the
//! three daemons (`munged`, `slurmctld`, `slurmd`) started in the foreground as children of
//! this process. Dropping the [`Cluster`] cancels its jobs and stops exactly those daemons, by
//! their pids, whatever happened in between.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::io::Read as _;
use std::os::unix::fs::PermissionsExt as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

use anyhow::{Context, anyhow, bail};

/// The programs the test needs, and the Debian package of each.
const PROGRAMS: [(&str, &str); 8] = [
    ("munged", "munge"),
    ("slurmctld", "slurm-wlm"),
    ("slurmd", "slurm-wlm"),
    ("sbatch", "slurm-wlm"),
    ("squeue", "slurm-wlm"),
    ("scancel", "slurm-wlm"),
    ("scontrol", "slurm-wlm"),
    ("sinfo", "slurm-wlm"),
];

/// The partition every job lands in.
pub(crate) const PARTITION: &str = "debug";

/// Lines of each log shown in an error.
const LOG_TAIL: usize = 40;

/// Whether `program` is on the PATH (or in /usr/sbin, where Debian puts the daemons).
fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/sbin"), PathBuf::from("/sbin")])
        .map(|dir| dir.join(program))
        .find(|p| p.is_file())
}

/// Installs `slurm-wlm` and `munge` with apt-get if any of their programs is missing (as root).
pub(crate) fn ensure_installed() -> anyhow::Result<()> {
    // The daemons run as root here (SlurmUser=root), and apt-get needs root.
    let uid = output(Command::new("id").arg("-u"), "id -u")?;
    if uid.trim() != "0" {
        bail!("cluster-test runs the Slurm daemons as root and installs packages: run it as root");
    }
    let mut missing: Vec<&str> = PROGRAMS
        .iter()
        .filter(|(program, _)| which(program).is_none())
        .map(|&(_, package)| package)
        .collect();
    missing.dedup();
    if missing.is_empty() {
        return Ok(());
    }
    eprintln!(
        "cluster-test: installing Debian's {} (apt-get)",
        missing.join(" and ")
    );
    crate::tools::apt_install(&missing, "the cluster test runs slurm-wlm and munge")?;
    for (program, package) in PROGRAMS {
        if which(program).is_none() {
            bail!("apt-get installed {package} but {program} is still missing");
        }
    }
    Ok(())
}

/// A daemon this process started, with the files its output goes to.
struct Daemon {
    name: &'static str,
    child: Child,
    /// The daemon's own log file and the file its stdout and stderr go to.
    logs: [PathBuf; 2],
}

/// The running one-node cluster. Dropping it cancels its jobs and stops its daemons.
pub(crate) struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    /// The node's name (this machine's, as slurmd sees it) and its CPUs.
    pub(crate) node: String,
    pub(crate) cpus: usize,
    daemons: Vec<Daemon>,
}

/// `name=value` pairs of one line of Slurm output (`slurmd -C`, `scontrol -o show job`).
pub(crate) fn fields(line: &str) -> BTreeMap<&str, &str> {
    line.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .collect()
}

/// A free TCP port on this machine (a race with other programs is possible but unlikely).
fn free_ports() -> anyhow::Result<(u16, u16)> {
    let a = std::net::TcpListener::bind("0.0.0.0:0").context("no free TCP port")?;
    let b = std::net::TcpListener::bind("0.0.0.0:0").context("no free TCP port")?;
    Ok((a.local_addr()?.port(), b.local_addr()?.port()))
}

/// The last `n` lines of a text file, or a note why there are none. Lines about the PMIx MPI
/// plugin (absent on this node, harmless: `MpiDefault=none`) are left out.
fn tail(path: &Path, n: usize) -> String {
    match fs::read_to_string(path) {
        Ok(text) => {
            let lines: Vec<&str> = text
                .lines()
                .filter(|l| !l.contains("pmix") && !l.contains("PMIx"))
                .collect();
            lines[lines.len().saturating_sub(n)..].join("\n")
        }
        Err(e) => format!("({e})"),
    }
}

impl Cluster {
    /// Writes the key and configuration into `dir` (made fresh) and starts the daemons; returns
    /// once `sinfo` shows the node idle.
    pub(crate) fn start(dir: &Path) -> anyhow::Result<Self> {
        if dir.exists() {
            fs::remove_dir_all(dir).with_context(|| format!("removing {}", dir.display()))?;
        }
        for sub in ["state", "spool", "log"] {
            fs::create_dir_all(dir.join(sub))
                .with_context(|| format!("creating {}", dir.display()))?;
        }
        let dir = dir
            .canonicalize()
            .with_context(|| format!("{}", dir.display()))?;
        let socket = dir.join("munge.sock");
        // A Unix socket's path must fit in sockaddr_un (108 bytes with the terminating NUL).
        if socket.as_os_str().len() > 100 {
            bail!(
                "the munge socket's path {} is too long for a Unix socket: run from a shorter \
                 checkout path",
                socket.display()
            );
        }
        // What slurmd finds on this machine is what the node must be configured with, or
        // slurmctld marks the node invalid.
        let probe = output(Command::new("slurmd").arg("-C"), "slurmd -C")?;
        let first = probe.lines().next().unwrap_or_default();
        let probed = fields(first);
        let node = probed
            .get("NodeName")
            .map(|s| s.to_string())
            .ok_or_else(|| anyhow!("`slurmd -C` printed no NodeName: {first:?}"))?;
        let cpus: usize = probed
            .get("CPUs")
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| anyhow!("`slurmd -C` printed no CPUs: {first:?}"))?;
        let memory: u64 = probed
            .get("RealMemory")
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| anyhow!("`slurmd -C` printed no RealMemory: {first:?}"))?;
        let nproc = std::thread::available_parallelism().map_or(1, |n| n.get());
        if nproc != cpus {
            eprintln!(
                "cluster-test: note: slurmd sees {cpus} CPUs, this process may use {nproc}; \
                 the node is configured with {cpus}"
            );
        }

        let key = dir.join("munge.key");
        let mut bytes = vec![0u8; 1024];
        fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut bytes))
            .context("reading /dev/urandom for the munge key")?;
        fs::write(&key, &bytes)?;
        fs::set_permissions(&key, fs::Permissions::from_mode(0o400))?;

        let (ctld_port, slurmd_port) = free_ports()?;
        let d = |name: &str| dir.join(name).display().to_string();
        let conf_text = format!(
            "# One-node cluster of `cargo xtask cluster-test`; every path is in this folder.\n\
             ClusterName=walkspec-test\n\
             SlurmctldHost={node}\n\
             SlurmctldPort={ctld_port}\n\
             SlurmdPort={slurmd_port}\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             CredType=cred/munge\n\
             AuthInfo=socket={socket}\n\
             MpiDefault=none\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\n\
             SchedulerType=sched/backfill\n\
             ReturnToService=2\n\
             AccountingStorageType=accounting_storage/none\n\
             JobCompType=jobcomp/none\n\
             MailProg=/bin/true\n\
             StateSaveLocation={state}\n\
             SlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={ctld_pid}\n\
             SlurmdPidFile={slurmd_pid}\n\
             SlurmctldLogFile={ctld_log}\n\
             SlurmdLogFile={slurmd_log}\n\
             NodeName={node} CPUs={cpus} RealMemory={memory} State=UNKNOWN\n\
             PartitionName={PARTITION} Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            socket = socket.display(),
            state = d("state"),
            spool = d("spool"),
            ctld_pid = d("slurmctld.pid"),
            slurmd_pid = d("slurmd.pid"),
            ctld_log = d("log/slurmctld.log"),
            slurmd_log = d("log/slurmd.log"),
        );
        let conf = dir.join("slurm.conf");
        fs::write(&conf, conf_text)?;

        let mut cluster = Cluster {
            dir: dir.clone(),
            conf: conf.clone(),
            node,
            cpus,
            daemons: Vec::new(),
        };
        let mut munged = Command::new("munged");
        munged
            .args(["--foreground", "--force"])
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--pid-file={}", d("munged.pid")))
            .arg(format!("--log-file={}", d("log/munged.log")))
            .arg(format!("--seed-file={}", d("munged.seed")));
        cluster.spawn("munged", munged, "log/munged.log")?;
        cluster.wait_until("munged creates its socket", Duration::from_secs(10), |_| {
            Ok(socket.exists())
        })?;
        let mut ctld = Command::new("slurmctld");
        ctld.arg("-D").arg("-f").arg(&conf);
        cluster.spawn("slurmctld", ctld, "log/slurmctld.log")?;
        let mut slurmd = Command::new("slurmd");
        slurmd.arg("-D").arg("-f").arg(&conf);
        cluster.spawn("slurmd", slurmd, "log/slurmd.log")?;
        cluster.wait_until("sinfo shows the node idle", Duration::from_secs(60), |c| {
            let out = c.cmd("sinfo").args(["-h", "-N", "-o", "%N %t"]).output()?;
            let text = String::from_utf8_lossy(&out.stdout);
            Ok(out.status.success()
                && text
                    .lines()
                    .any(|l| l.split_whitespace().nth(1) == Some("idle")))
        })?;
        Ok(cluster)
    }

    /// Starts one daemon, its stdout and stderr into `log/<name>.out`.
    fn spawn(&mut self, name: &'static str, mut cmd: Command, log: &str) -> anyhow::Result<()> {
        let out = self.dir.join(format!("log/{name}.out"));
        let file = fs::File::create(&out)?;
        let child = cmd
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(file.try_clone()?)
            .stderr(file)
            .spawn()
            .with_context(|| format!("cannot start {name}"))?;
        eprintln!("cluster-test: started {name} (pid {})", child.id());
        self.daemons.push(Daemon {
            name,
            child,
            logs: [self.dir.join(log), out],
        });
        Ok(())
    }

    /// The cluster's folder.
    pub(crate) fn dir(&self) -> &Path {
        &self.dir
    }

    /// A command with `SLURM_CONF` pointing at this cluster's configuration.
    pub(crate) fn cmd(&self, program: &str) -> Command {
        let mut cmd = Command::new(program);
        cmd.env("SLURM_CONF", &self.conf);
        cmd
    }

    /// Runs a client command of this cluster and returns its stdout; fails with its stderr.
    pub(crate) fn run(&self, program: &str, args: &[&str]) -> anyhow::Result<String> {
        let what = format!("{program} {}", args.join(" "));
        output(self.cmd(program).args(args), &what)
    }

    /// Fails if a daemon has exited, with its logs.
    pub(crate) fn check_alive(&mut self) -> anyhow::Result<()> {
        for d in &mut self.daemons {
            if let Some(st) = d.child.try_wait()? {
                let logs = d
                    .logs
                    .iter()
                    .map(|p| format!("--- {}:\n{}", p.display(), tail(p, LOG_TAIL)))
                    .collect::<Vec<_>>()
                    .join("\n");
                bail!("{} exited ({st}):\n{logs}", d.name);
            }
        }
        Ok(())
    }

    /// The tail of every daemon's log, for an error message: its own log file (slurmctld and
    /// slurmd write the same lines there as on stderr, with timestamps), else its stderr
    /// (munged in the foreground logs to stderr only; errors before a log file is opened).
    pub(crate) fn logs(&self) -> String {
        let mut text = String::new();
        for d in &self.daemons {
            let nonempty = |p: &&PathBuf| fs::metadata(p).is_ok_and(|m| m.len() > 0);
            if let Some(p) = d.logs.iter().find(nonempty) {
                let _ = writeln!(text, "--- {}:\n{}", p.display(), tail(p, LOG_TAIL));
            } else {
                let _ = writeln!(text, "--- {}: (no output yet)", d.name);
            }
        }
        text
    }

    /// Polls `ready` every 200 ms until it holds; fails after `timeout` (or when a daemon
    /// exits) with the daemons' logs.
    fn wait_until(
        &mut self,
        what: &str,
        timeout: Duration,
        mut ready: impl FnMut(&Self) -> anyhow::Result<bool>,
    ) -> anyhow::Result<()> {
        let start = Instant::now();
        loop {
            self.check_alive()?;
            if ready(self)? {
                return Ok(());
            }
            if start.elapsed() > timeout {
                bail!(
                    "timed out after {} s waiting until {what}; the daemons' logs:\n{}",
                    timeout.as_secs(),
                    self.logs()
                );
            }
            sleep(Duration::from_millis(200));
        }
    }

    /// The jobs in the queue (`squeue -h -o "%i %T %r"`), restricted to `ids` if given: one
    /// `(id, state, reason)` per line, array tasks as `<array>_<task>` or `<array>_[..]`.
    pub(crate) fn queue(&self, ids: &[String]) -> anyhow::Result<Vec<(String, String, String)>> {
        let mut cmd = self.cmd("squeue");
        cmd.args(["-h", "-o", "%i %T %r"]);
        if !ids.is_empty() {
            cmd.arg("-j").arg(ids.join(","));
        }
        let out = cmd.output().context("cannot run squeue")?;
        let stderr = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() {
            // Jobs that ended long ago are purged and then are "invalid" ids: nothing queued.
            if stderr.contains("Invalid job id") {
                return Ok(Vec::new());
            }
            bail!("squeue failed ({}): {}", out.status, stderr.trim());
        }
        Ok(String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| {
                let mut it = l.split_whitespace();
                Some((
                    it.next()?.to_string(),
                    it.next()?.to_string(),
                    it.next().unwrap_or_default().to_string(),
                ))
            })
            .collect())
    }

    /// Waits until none of `ids` is queued, printing the queue whenever it changes. Jobs left
    /// pending whose dependency can never be satisfied are returned rather than waited for.
    pub(crate) fn wait_jobs(
        &mut self,
        ids: &[String],
        timeout: Duration,
    ) -> anyhow::Result<Vec<String>> {
        let start = Instant::now();
        let mut last = String::new();
        loop {
            self.check_alive()?;
            let queue = self.queue(ids)?;
            let shown = queue
                .iter()
                .map(|(id, state, reason)| format!("{id} {state} ({reason})"))
                .collect::<Vec<_>>()
                .join(", ");
            if shown != last {
                eprintln!(
                    "cluster-test:   [{:5.1} s] {}",
                    start.elapsed().as_secs_f64(),
                    if shown.is_empty() {
                        "queue empty"
                    } else {
                        &shown
                    }
                );
                last = shown;
            }
            if queue.is_empty() {
                return Ok(Vec::new());
            }
            if queue.iter().all(|(_, state, reason)| {
                state == "PENDING" && reason == "DependencyNeverSatisfied"
            }) {
                return Ok(queue.into_iter().map(|(id, _, _)| id).collect());
            }
            if start.elapsed() > timeout {
                bail!(
                    "jobs {} still queued after {} s: {last}\nthe daemons' logs:\n{}",
                    ids.join(","),
                    timeout.as_secs(),
                    self.logs()
                );
            }
            sleep(Duration::from_millis(500));
        }
    }

    /// Final states of the records of job `id` (an array's tasks each have one) as
    /// `(id, JobState, ExitCode)`, from `scontrol -o show job` (no accounting database here;
    /// slurmctld keeps ended jobs for MinJobAge, 300 s by default).
    pub(crate) fn job_states(&self, id: &str) -> anyhow::Result<Vec<(String, String, String)>> {
        let text = self.run("scontrol", &["-o", "show", "job", id])?;
        Ok(text
            .lines()
            .map(|line| {
                let f = fields(line);
                let get = |k: &str| f.get(k).copied().unwrap_or("?").to_string();
                let name = match (f.get("ArrayJobId"), f.get("ArrayTaskId")) {
                    (Some(a), Some(t)) => format!("{a}_{t}"),
                    _ => get("JobId"),
                };
                (name, get("JobState"), get("ExitCode"))
            })
            .collect())
    }

    /// Cancels whatever is still queued on this cluster (only this cluster's jobs: the
    /// clients talk to its own slurmctld) and waits briefly until the queue is empty.
    fn cancel_all(&self) {
        let Ok(queue) = self.queue(&[]) else { return };
        if queue.is_empty() {
            return;
        }
        let ids: Vec<String> = queue.into_iter().map(|(id, _, _)| id).collect();
        eprintln!("cluster-test: cancelling leftover jobs {}", ids.join(","));
        let _ = self.cmd("scancel").args(&ids).status();
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(15) {
            if self.queue(&[]).map_or(true, |q| q.is_empty()) {
                break;
            }
            sleep(Duration::from_millis(300));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        self.cancel_all();
        // Stop in the reverse order of starting: slurmd, slurmctld, then munged. SIGTERM first
        // (each daemon saves its state and exits), SIGKILL after 10 s.
        while let Some(mut d) = self.daemons.pop() {
            let pid = d.child.id();
            if let Ok(Some(_)) = d.child.try_wait() {
                eprintln!("cluster-test: {} (pid {pid}) had already exited", d.name);
                continue;
            }
            let _ = Command::new("kill")
                .args(["-TERM", &pid.to_string()])
                .status();
            let start = Instant::now();
            let mut stopped = false;
            while start.elapsed() < Duration::from_secs(10) {
                if let Ok(Some(_)) = d.child.try_wait() {
                    stopped = true;
                    break;
                }
                sleep(Duration::from_millis(100));
            }
            if !stopped {
                let _ = d.child.kill();
                let _ = d.child.wait();
            }
            eprintln!(
                "cluster-test: stopped {} (pid {pid}{})",
                d.name,
                if stopped { "" } else { ", killed" }
            );
        }
    }
}

/// Runs `cmd` and returns its stdout; fails with its stderr when it exits nonzero.
pub(crate) fn output(cmd: &mut Command, what: &str) -> anyhow::Result<String> {
    let out: Output = cmd
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("cannot run {what}"))?;
    if !out.status.success() {
        bail!(
            "{what} failed ({}):\n{}{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

//! The command line's options (clap derive). Every `--help` line states the unit.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// From a biped robot's walking pattern to the specifications of its joint actuators
/// (after Huang, Kajita et al., IROS 1999).
///
/// SI units everywhere: m, s, rad, kg, N, N m, W, J. Files not given default to the bundled
/// Huang 1999 robot, ground and walk; `walkspec init DIR` writes editable copies of them.
/// Exit status: 0 success, 1 a run that failed (e.g. the simulation diverged, sweep points
/// failed), 2 bad input (usage, unreadable or invalid file, impossible values).
#[derive(Debug, Parser)]
#[command(name = "walkspec", version, propagate_version = true)]
pub(crate) struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Plan the walking pattern: the hip x search for the largest ZMP stability margin.
    ///
    /// Prints the heel-toe timing, the optimum (x_sd, x_ed) [m] for the steady steps, the
    /// start's and stop's standing hip, and the stability margins [m] (steady steps, start,
    /// stop and whole walk, per phase, under the objective rule and the other one) and writes
    /// DIR/trajectory.csv (one row per sample: time, phase, coordinates, speeds,
    /// accelerations, ZMP and support interval).
    Plan(PlanArgs),
    /// Run the motion-driven simulation: joints follow the plan, the base is free, contact
    /// forces come from the ground law.
    ///
    /// Writes DIR/trajectory.csv and DIR/simulation.csv (coordinates, speeds, accelerations,
    /// joint torques, contact forces, centre of pressure).
    Simulate(SimulateArgs),
    /// Compute the per-joint actuator specifications and print them as a table.
    ///
    /// Peak torque [N m], peak speed [rad/s], peak power [W], RMS torque [N m], positive and
    /// negative work [J] over the steady steps. Writes DIR/trajectory.csv,
    /// DIR/simulation.csv, DIR/specs.csv and DIR/specs.ron (steady steps and whole walk).
    Specs(SimulateArgs),
    /// The reduction-ratio range of each motor for each joint.
    ///
    /// An empty range names the limit that fails (torque, speed, RMS torque...), where and by
    /// how much. Writes DIR/gears.csv.
    Gears(GearsArgs),
    /// Which motors of the catalogue fit each joint, lightest first, and the electrical
    /// energy they draw.
    ///
    /// Per joint kind (hip, knee, ankle: both legs, one motor each at one ratio, over the
    /// steady steps of the simulation or, with --estimate, of the inverse-dynamics
    /// estimate): the fitting motors with their ratio range, the coolest ratio and the
    /// electrical energy per metre walked [J/m] there, then the others with the binding
    /// limit. Writes DIR/fit.csv.
    Fit(FitArgs),
    /// Run a parameter sweep (same file format as fixtures/sweeps/) in parallel.
    ///
    /// Writes DIR/sweep.csv, one row per point with a `status` and an `error` column. Points
    /// that fail (unreachable, diverged) are marked and the others finish; the exit status is
    /// then 1 with a summary.
    Sweep(SweepArgs),
    /// Write editable copies of the default robot, ground, walk, motors and sweep files.
    ///
    /// With --from-urdf FILE, robot.ron is the planar biped read from that URDF file, a
    /// comment on each value saying where in the file it came from.
    Init(InitArgs),
    /// Serve the interactive explorer: a page in the browser that plans walks and shows
    /// their specifications as you move the sliders.
    ///
    /// Prints `walkspec serve: listening on http://HOST:PORT/` first (the real port when
    /// --port 0 picks a free one), then serves until Ctrl-C. The page calls a JSON API
    /// (GET /api/defaults, POST /api/plan, POST /api/specs; docs/cli.md describes it) on the
    /// bundled ground with the default simulation settings, as `walkspec specs` runs.
    #[cfg(feature = "serve")]
    Serve(ServeArgs),
    /// Combine the shard files of a sharded sweep (`sweep --shard K/N`) in DIR/shards into
    /// DIR/sweep.csv, byte for byte the file the one-machine run writes.
    ///
    /// A missing shard is exit 1 naming the missing shard numbers; points that failed are exit
    /// 1 after writing, as for `sweep`.
    Merge(MergeArgs),
    /// Write the Slurm job scripts of a sharded run: DIR/submit.sh submits a job array (one
    /// shard per task) and a merge job that depends on it.
    #[command(subcommand)]
    Slurm(SlurmCommand),
    /// Design-space exploration: which walks in the space file's ranges the robot (and its
    /// motors) can do, screened by plan + inverse-dynamics estimate, refined by NSGA-II,
    /// the front simulated; writes front.csv, all.csv, walks/ and the front's pictures.
    /// Stopped (Ctrl-C) and rerun, it continues where it stopped.
    Explore(ExploreArgs),
}

/// A subset of a sweep's points: shard `K` of `N` (1-based) holds the points whose index `i`
/// has `i mod N = K - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shard {
    /// [-] This shard, in `1..=count`.
    pub(crate) index: usize,
    /// [-] Number of shards, >= 1.
    pub(crate) count: usize,
}

impl Shard {
    /// Whether point `i` (0-based) belongs to this shard.
    pub(crate) fn holds(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }

    /// The shard's file name: `sweep.K-of-N.csv`.
    pub(crate) fn file_name(&self) -> String {
        format!("sweep.{}-of-{}.csv", self.index, self.count)
    }
}

/// Parses `K/N` with `1 <= K <= N`.
pub(crate) fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("`{text}` is not a shard: write K/N with 1 <= K <= N, e.g. 2/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index == 0 || index > count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

/// Options of `merge`.
#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The output directory of the sharded run (holding `shards/`); DIR/sweep.csv is written
    /// there.
    #[arg(value_name = "DIR")]
    pub(crate) dir: PathBuf,
}

/// The runs `slurm` writes job scripts for.
#[derive(Debug, Subcommand)]
pub(crate) enum SlurmCommand {
    /// A sweep as a job array of `--tasks` shards plus a merge job (`afterok`).
    ///
    /// Writes DIR/submit.sh, DIR/task.sh, DIR/merge.sh and DIR/logs/. `bash DIR/submit.sh`
    /// submits both jobs and prints their ids; `bash DIR/submit.sh --missing` submits only the
    /// tasks whose shard file is absent, and a new merge job.
    Sweep(SlurmSweepArgs),
    /// Job scripts for an exploration on a Slurm cluster: its islands sharded over a job
    /// array (`explore --shard`), then a merge job that simulates the front.
    ///
    /// Writes DIR/submit.sh, DIR/task.sh, DIR/merge.sh and DIR/logs/. `bash DIR/submit.sh`
    /// submits both jobs and prints their ids; `bash DIR/submit.sh --missing` submits only the
    /// tasks that did not finish (their journalled batches are kept), and a new merge job.
    Explore(SlurmExploreArgs),
}

/// Options of `slurm sweep`.
#[derive(Debug, Args)]
pub(crate) struct SlurmSweepArgs {
    #[command(flatten)]
    pub(crate) inputs: SweepInputs,
    #[command(flatten)]
    pub(crate) slurm: SlurmOptions,
}

/// Options of `slurm explore`.
#[derive(Debug, Args)]
pub(crate) struct SlurmExploreArgs {
    #[command(flatten)]
    pub(crate) inputs: ExploreInputs,
    #[command(flatten)]
    pub(crate) slurm: SlurmOptions,
}

/// The Slurm options shared by `slurm sweep` and `slurm explore`.
#[derive(Debug, Args)]
pub(crate) struct SlurmOptions {
    /// Number of array tasks (shards) [count, >= 1].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) tasks: u32,
    /// Output directory of the run (scripts, logs, shards and the merged results); on a
    /// cluster, a shared file system every node sees.
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
    /// Slurm partition (`sbatch --partition`). Default: the cluster's default partition.
    #[arg(long, value_name = "NAME")]
    pub(crate) partition: Option<String>,
    /// Time limit of each task (`sbatch --time`, e.g. 00:30:00). Default: the partition's.
    #[arg(long, value_name = "TIME")]
    pub(crate) time: Option<String>,
    /// CPUs of each task [count, >= 1]: its worker threads (for explore also the merge
    /// job's, which simulates the front).
    #[arg(long, value_name = "C", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub(crate) cpus_per_task: u16,
    /// Extra `#SBATCH` lines for both jobs, e.g. `--sbatch "--account=lab"` (repeatable).
    #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
    pub(crate) sbatch: Vec<String>,
}

/// The robot and walk files.
#[derive(Debug, Args)]
pub(crate) struct RobotWalk {
    /// Robot description (RON): link lengths [m], masses [kg], inertias [kg m^2], centres of
    /// mass [m], gravity [m/s^2]; or a URDF file (name ending in .urdf) holding a planar
    /// seven-link biped (docs/method/model.md). Default: the bundled Huang 1999 robot (Table 1).
    #[arg(long, value_name = "ROBOT.ron|.urdf")]
    pub(crate) robot: Option<PathBuf>,
    /// Walking parameters (RON): step length [m], times [s], heights [m], foot slopes [rad],
    /// number of steps. Default: the bundled Huang 1999 walk.
    #[arg(long, value_name = "WALK.ron")]
    pub(crate) walk: Option<PathBuf>,
}

/// The output directory.
#[derive(Debug, Args)]
pub(crate) struct OutDir {
    /// Directory for the result files (created if missing; existing result files are replaced
    /// only when the run succeeds).
    #[arg(long, value_name = "DIR", default_value = crate::output::DEFAULT_OUT)]
    pub(crate) out: PathBuf,
}

/// Options of `plan`.
#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    #[command(flatten)]
    pub(crate) files: RobotWalk,
    #[command(flatten)]
    pub(crate) out: OutDir,
}

/// Options of `simulate` and `specs`.
#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    pub(crate) files: RobotWalk,
    /// Ground contact law (RON): height [m], slope [rad], normal law (Hertz: Young's modulus
    /// [Pa], radius [m], restitution [-], transition speed [m/s]; or spring-damper: stiffness
    /// [N/m], damping [N s/m]), friction (mu [-], transition speed [m/s]).
    /// Default: the bundled Huang 1999 ground.
    #[arg(long, value_name = "GROUND.ron")]
    pub(crate) ground: Option<PathBuf>,
    /// Simulation settings (RON, every field optional): integrator (Rk4, SemiImplicitEuler,
    /// DormandPrince), step dt [s] (default 1e-3), output_interval [s] (default 1e-3),
    /// tolerances, divergence guards. Default: all defaults.
    #[arg(long, value_name = "SIM.ron")]
    pub(crate) sim: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) out: OutDir,
}

/// Options of `gears`.
#[derive(Debug, Args)]
pub(crate) struct GearsArgs {
    #[command(flatten)]
    pub(crate) sim: SimulateArgs,
    /// Motor catalogue (RON): per motor its torques [N m], speeds [rad/s], rotor inertia
    /// [kg m^2] and gear efficiency [-]. Default: the bundled catalogue.
    #[arg(long, value_name = "MOTORS.ron")]
    pub(crate) motors: Option<PathBuf>,
}

/// Options of `fit`.
#[derive(Debug, Args)]
pub(crate) struct FitArgs {
    #[command(flatten)]
    pub(crate) sim: SimulateArgs,
    /// Motor catalogue (RON), as for `gears`; the electrical energy needs each motor's
    /// torque_constant [N m/A] and winding_resistance [ohm], the order its mass [kg].
    /// Default: the bundled catalogue.
    #[arg(long, value_name = "MOTORS.ron")]
    pub(crate) motors: Option<PathBuf>,
    /// Use the inverse-dynamics estimate along the plan (no simulation; much faster)
    /// instead of the simulated torques and motion.
    #[arg(long)]
    pub(crate) estimate: bool,
    /// Let the drives recover the power the joints return, with this efficiency [-] in
    /// [0, 1]. Default: no regeneration (returned power is lost).
    #[arg(long, value_name = "EFFICIENCY")]
    pub(crate) regeneration: Option<f64>,
}

/// What a sweep runs: the sweep file, the robot, ground and simulation settings of every
/// point, and which variant (`sweep` and `slurm sweep` take the same).
#[derive(Debug, Args)]
pub(crate) struct SweepInputs {
    /// Sweep description (RON): base robot, ground and walk, the parameter varied and its
    /// values (same format as fixtures/sweeps/).
    #[arg(long, value_name = "SWEEP.ron")]
    pub(crate) sweep: PathBuf,
    /// Robot of every point (RON or URDF, as for `plan`). Default: the bundled Huang 1999
    /// robot.
    #[arg(long, value_name = "ROBOT.ron|.urdf")]
    pub(crate) robot: Option<PathBuf>,
    /// Ground of every point (RON, as for `simulate`). Default: the bundled Huang 1999 ground.
    #[arg(long, value_name = "GROUND.ron")]
    pub(crate) ground: Option<PathBuf>,
    /// Simulation settings of every point (RON, as for `simulate`). Default: all defaults.
    #[arg(long, value_name = "SIM.ron")]
    pub(crate) sim: Option<PathBuf>,
    /// Run the sweep's dense variant: `dense` evenly spaced points per series between its
    /// first and last point (the file's `dense` field, >= 2).
    #[arg(long)]
    pub(crate) dense: bool,
}

/// Options of `sweep`.
#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    #[command(flatten)]
    pub(crate) inputs: SweepInputs,
    #[command(flatten)]
    pub(crate) out: OutDir,
    /// Worker threads [count, >= 1]. Default: one per CPU core. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub(crate) jobs: Option<u16>,
    /// Run only shard K of N (`K/N`, 1 <= K <= N: the points whose row index i has
    /// i mod N = K - 1) and write DIR/shards/sweep.K-of-N.csv; `walkspec merge DIR` then
    /// writes DIR/sweep.csv. A shard whose points failed still exits 0 (the rows say why).
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub(crate) shard: Option<Shard>,
}

/// The input files of `explore` and `slurm explore` (also what a sharded exploration records
/// in its directory, as absolute paths, for `walkspec merge`).
#[derive(Debug, Clone, Args, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ExploreInputs {
    /// Space file (RON): explored parameter ranges, objectives, constraints, seed, sizes
    /// (see docs/explore.md; `walkspec init` writes an example). On Slurm its
    /// `screen.islands` must be at least --tasks.
    #[arg(long, value_name = "SPACE.ron")]
    pub(crate) space: PathBuf,
    /// Robot (RON or URDF, as for `plan`). Default: the bundled Huang 1999 robot.
    #[arg(long, value_name = "ROBOT.ron|.urdf")]
    pub(crate) robot: Option<PathBuf>,
    /// Ground (RON, as for `simulate`). Default: the bundled Huang 1999 ground.
    #[arg(long, value_name = "GROUND.ron")]
    pub(crate) ground: Option<PathBuf>,
    /// Simulation settings (RON, as for `simulate`). Default: all defaults.
    #[arg(long, value_name = "SIM.ron")]
    pub(crate) sim: Option<PathBuf>,
    /// Motor catalogue (RON) for the `fits_motors` constraint. Default: the bundled one.
    #[arg(long, value_name = "MOTORS.ron")]
    pub(crate) motors: Option<PathBuf>,
}

/// Options of `explore`.
#[derive(Debug, Args)]
pub(crate) struct ExploreArgs {
    #[command(flatten)]
    pub(crate) inputs: ExploreInputs,
    #[command(flatten)]
    pub(crate) out: OutDir,
    /// Worker threads [count, >= 1]. Default: one per CPU core. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub(crate) jobs: Option<u16>,
    /// Screen only the islands of shard K of N (island i with i mod N = K - 1) into
    /// DIR/journal; rerunning without --shard then simulates the front from the journal.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub(crate) shard: Option<Shard>,
}

/// Options of `serve`.
#[cfg(feature = "serve")]
#[derive(Debug, Args)]
pub(crate) struct ServeArgs {
    /// TCP port to listen on; 0 picks a free one (the printed URL shows it).
    #[arg(long, value_name = "P", default_value_t = 8080)]
    pub(crate) port: u16,
    /// Address or host name to listen on. The default serves this machine only; 0.0.0.0
    /// would open the explorer to the network (it has no authentication).
    #[arg(long, value_name = "H", default_value = "127.0.0.1")]
    pub(crate) host: String,
    /// Robot description (RON or URDF), as for `plan`. Default: the bundled Huang 1999 robot.
    #[arg(long, value_name = "ROBOT.ron|.urdf")]
    pub(crate) robot: Option<PathBuf>,
    /// Motor catalogue (RON), as for `gears`: the page's gear ranges. Default: the bundled
    /// catalogue.
    #[arg(long, value_name = "MOTORS.ron")]
    pub(crate) motors: Option<PathBuf>,
}

/// Options of `init`.
#[derive(Debug, Args)]
pub(crate) struct InitArgs {
    /// Directory to write the files into (created if missing).
    #[arg(value_name = "DIR")]
    pub(crate) dir: PathBuf,
    /// Overwrite files that already exist.
    #[arg(long)]
    pub(crate) force: bool,
    /// Write `robot.ron` from this URDF file (the planar biped in it; a comment on each value
    /// says where it came from) instead of the bundled robot.
    #[arg(long, value_name = "FILE.urdf")]
    pub(crate) from_urdf: Option<PathBuf>,
}

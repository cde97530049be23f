//! Command-line flags of `cargo xtask`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// walkspec's project automation.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", version, about, long_about = None)]
pub(crate) struct Xtask {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Rerun the paper's sweeps (Figs. 7-9: foot clearance, hip height, foot slopes) through the
    /// full pipeline in parallel and write CSV data, plots, an animation and report.md.
    ReproduceFigures(ReproduceFigures),
    /// Check house rules over the source tree: every .rs file opens with `//!`, no
    /// `#[ignore]` or `#[should_panic]`, no trailing whitespace, no tabs in Rust sources; no
    /// machine-specific absolute paths (under /work, /home, /tmp or /Users) in any tracked text
    /// file.
    Tidy,
    /// Time walkspec side by side with Pinocchio and MuJoCo on the same robot (interleaved
    /// rounds, medians) and print one table; not part of CI.
    BenchPeers(BenchPeers),
    /// The explorer of `walkspec serve` in a real browser: installs Debian's chromium and
    /// playwright-core if absent, starts the server on a free port, moves the H_ao slider and
    /// compares the displayed knee peak torque with `/api/specs`; no console errors; saves a
    /// screenshot.
    BrowserTest(BrowserTest),
    /// The Slurm sweep on a real one-node Slurm cluster on localhost: installs Debian's
    /// slurm-wlm and munge if absent (as root), starts munged, slurmctld and slurmd under
    /// target/cluster-test/, runs fig7's sweep as an array plus a merge job and compares the
    /// merged sweep.csv with a local run byte for byte, then again with task 2 cancelled and
    /// resubmitted by `submit.sh --missing`; stops the daemons it started. `WALKSPEC=path`
    /// tests that binary instead of building target/debug/walkspec.
    ClusterTest(ClusterTest),
}

/// Options of `cluster-test`.
#[derive(Debug, Args)]
pub(crate) struct ClusterTest {
    /// Array tasks of each Slurm run (>= 2; task 2 is the one cancelled in the second run).
    #[arg(long, default_value_t = 4)]
    pub(crate) tasks: usize,
    /// Only start the cluster and run a plain `sbatch --wrap` array with an afterok job (no
    /// walkspec).
    #[arg(long)]
    pub(crate) smoke: bool,
    /// Seconds to wait for each batch of jobs before failing.
    #[arg(long, default_value_t = 300)]
    pub(crate) timeout: u64,
}

/// Options of `browser-test`.
#[derive(Debug, Args)]
pub(crate) struct BrowserTest {
    /// Where to save the screenshot (default target/browser-test/explorer.png); a relative
    /// path is taken from the workspace root.
    #[arg(long)]
    pub(crate) screenshot: Option<PathBuf>,
}

/// Options of `bench-peers`.
#[derive(Debug, Args)]
pub(crate) struct BenchPeers {
    /// Virtualenv with pin, cmeel-eigen and mujoco, made if missing; must be outside the
    /// repository (default: $HOME/.cache/walkspec-peers/venv).
    #[arg(long)]
    pub(crate) venv: Option<PathBuf>,
    /// Do not set up the virtualenv or compile the peers: run the binaries of a previous run.
    #[arg(long)]
    pub(crate) skip_build: bool,
    /// Short runs (fewer calls, steps and rounds): a first look, noisier.
    #[arg(long)]
    pub(crate) quick: bool,
    /// Interleaved rounds whose median is reported (default 3, or 1 with --quick).
    #[arg(long)]
    pub(crate) rounds: Option<usize>,
    /// Folder of the peers' scripts (default: ../shared/peers from the project root).
    #[arg(long)]
    pub(crate) peers: Option<PathBuf>,
}

/// Options of `reproduce-figures`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceFigures {
    /// Run only one figure's sweep (`terrain`: the stairs and ramp figure).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(
        crate::figures::FIGURES.map(|f| f.name)
    ))]
    pub(crate) only: Option<String>,
    /// Output folder (created if missing); a relative path is taken from the workspace root.
    #[arg(long, default_value = "target/figures")]
    pub(crate) out: PathBuf,
    /// Worker threads (default: all cores). Results are identical for any value.
    #[arg(long)]
    pub(crate) jobs: Option<usize>,
    /// Also run the dense sweeps (about 25 points per parameter) drawn as curves.
    #[arg(long)]
    pub(crate) dense: bool,
    /// Then compare the run with the reference files in fixtures/golden/ (the CSVs it wrote,
    /// within a relative 1e-9 with an absolute floor of 1e-12; report.md, the default walk's
    /// `walkspec specs` output and docs/results.md's generated tables exactly) and exit 1
    /// listing every difference. With --dense the dense CSVs are compared too.
    #[arg(long, conflicts_with = "bless")]
    pub(crate) check: bool,
    /// Then rewrite fixtures/golden/ and docs/results.md's generated tables from the run
    /// (implies --dense; not with --only). Commit them with the reason for the change.
    #[arg(long, conflicts_with = "only")]
    pub(crate) bless: bool,
}

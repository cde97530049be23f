//! Project automation for walkspec, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! Commands:
//! - `reproduce-figures`: rerun the paper's sweeps (Figs. 7-9) and the terrain figure (stairs
//!   and ramp, default gait) and write data, plots and a report.
//! - `tidy`: house-rule checks over the source tree (also run as a test by `cargo test`).
//! - `browser-test`: the explorer of `walkspec serve` in a real browser.
//! - `cluster-test`: the Slurm sweep on a real one-node Slurm cluster on localhost.

mod anim;
mod bench_peers;
mod browser_test;
mod cluster_test;
mod figures;
mod flags;
mod golden;
mod plots;
mod report;
mod rows;
mod tidy;
mod tools;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let flags = flags::Xtask::parse();
    let root = project_root();
    let result = match flags.command {
        flags::Command::ReproduceFigures(cmd) => figures::command(&root, &cmd),
        flags::Command::Tidy => tidy::run(&root),
        flags::Command::BenchPeers(cmd) => bench_peers::run(&root, &cmd),
        flags::Command::BrowserTest(cmd) => browser_test::run(&root, &cmd),
        flags::Command::ClusterTest(cmd) => cluster_test::run(&root, &cmd),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root: the parent of this crate's manifest directory.
fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

//! The commands: load inputs (bundled defaults when a file is not given), run the library,
//! print a summary, write the result files.

mod explore;
mod init;
mod merge;
mod plan;
#[cfg(feature = "serve")]
mod serve;
mod simulate;
mod slurm;
mod sweep;

use std::io::Write;
use std::path::Path;

use walkspec_actuator::{Motor, load_motors_ron};
use walkspec_dynamics::{Ground, SimParams};
use walkspec_gait::{GaitError, WalkParams};
use walkspec_model::{Biped, JointLimit, NJ};

use crate::args::Command;
use crate::error::{CliError, CliResult};
use crate::input::load;

/// Runs one parsed command. Results and summaries go to `stdout`; the progress bar of
/// `sweep` draws on the process's stderr (hidden when it is not a terminal); errors are
/// returned to the caller.
pub(crate) fn dispatch(command: Command, stdout: &mut dyn Write) -> CliResult<()> {
    match command {
        Command::Init(a) => init::run(&a, stdout),
        Command::Plan(a) => plan::run(&a, stdout),
        Command::Simulate(a) => simulate::run(&a, simulate::Stage::Simulate, stdout),
        Command::Specs(a) => simulate::run(&a, simulate::Stage::Specs, stdout),
        Command::Gears(a) => simulate::gears(&a, stdout),
        Command::Fit(a) => simulate::fit(&a, stdout),
        Command::Sweep(a) => sweep::run(&a, stdout),
        Command::Merge(a) => merge::run(&a, stdout),
        Command::Slurm(c) => slurm::run(&c, stdout),
        Command::Explore(a) => explore::run(&a, stdout),
        #[cfg(feature = "serve")]
        Command::Serve(a) => serve::run(&a, stdout),
    }
}

/// `path` made absolute (it must exist): the paths job scripts and recorded inputs hold.
pub(crate) fn absolute(path: &Path, what: &str) -> CliResult<std::path::PathBuf> {
    std::fs::canonicalize(path)
        .map_err(|e| CliError::input(format!("{what} `{}`: {e}", path.display())))
}

/// The robot: the file if given (a `.urdf` file by the URDF mapping of
/// `walkspec_model::biped_from_urdf_str`, anything else as RON), else the bundled Huang 1999
/// robot.
pub(crate) fn robot(path: Option<&Path>) -> CliResult<Biped> {
    robot_and_limits(path).map(|(robot, _)| robot)
}

/// The robot as [`robot`] loads it, and the joint limits when the file is URDF (in
/// [`walkspec_model::JointName::ALL`] order).
pub(crate) fn robot_and_limits(
    path: Option<&Path>,
) -> CliResult<(Biped, Option<[JointLimit; NJ]>)> {
    match path {
        Some(p) if is_urdf(p) => {
            load("robot", p, walkspec_model::biped_from_urdf_str).map(|r| (r.biped, Some(r.limits)))
        }
        Some(p) => load("robot", p, Biped::from_ron_str).map(|r| (r, None)),
        None => Ok((Biped::huang1999(), None)),
    }
}

/// Whether a robot file is URDF: its extension is `urdf` (any case).
pub(crate) fn is_urdf(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

/// The ground: the file if given, else the bundled Huang 1999 ground (Hertz law).
pub(crate) fn ground(path: Option<&Path>) -> CliResult<Ground> {
    match path {
        Some(p) => load("ground", p, Ground::from_ron_str),
        None => Ok(Ground::huang1999()),
    }
}

/// The bundled motor catalogue (`fixtures/motors/catalogue.ron`).
pub(crate) const BUNDLED_MOTORS: &str = include_str!("../../../../fixtures/motors/catalogue.ron");

/// The motor catalogue: the file if given, else the bundled one. An empty list is invalid.
pub(crate) fn motors(path: Option<&Path>) -> CliResult<Vec<Motor>> {
    let list = match path {
        Some(p) => load("motors", p, load_motors_ron)?,
        None => load_motors_ron(BUNDLED_MOTORS).map_err(|e| {
            CliError::failed(format!("the bundled motor catalogue is invalid: {e}"))
        })?,
    };
    if list.is_empty() {
        let shown = path.map_or_else(|| "(bundled)".to_string(), |p| p.display().to_string());
        return Err(CliError::input(format!(
            "motors file `{shown}` lists no motor: give at least one"
        )));
    }
    Ok(list)
}

/// The simulation settings: the file if given (missing fields take their defaults), else all
/// defaults.
pub(crate) fn sim_params(path: Option<&Path>) -> CliResult<SimParams> {
    match path {
        Some(p) => load("simulation settings", p, SimParams::from_ron_str),
        None => Ok(SimParams::default()),
    }
}

/// The walk: the file if given, else the bundled Huang 1999 walk; validated against the
/// robot (orderings, ranges, the hip within the legs' reach), errors naming the file (and,
/// when the legs cannot reach, the robot).
pub(crate) fn walk(
    path: Option<&Path>,
    robot: &Biped,
    robot_path: Option<&Path>,
) -> CliResult<WalkParams> {
    let (walk, shown) = match path {
        Some(p) => (
            load("walk", p, WalkParams::from_ron_str)?,
            format!("walk file `{}`", p.display()),
        ),
        None => (WalkParams::huang1999(), "the bundled walk".to_string()),
    };
    walk.validate(robot).map_err(|e| {
        let for_robot = if path.is_none() || matches!(e, GaitError::Unreachable { .. }) {
            match robot_path {
                Some(r) => format!(" (with robot file `{}`)", r.display()),
                None => " (with the bundled Huang 1999 robot)".to_string(),
            }
        } else {
            String::new()
        };
        CliError::input(format!("{shown}{for_robot}: {e}"))
    })?;
    Ok(walk)
}

/// (steps, D_s [m], T_c [s]) of a walk, for the summaries.
pub(crate) fn walk_numbers(w: &WalkParams) -> (usize, f64, f64) {
    (w.steps, w.step_length, w.step_period)
}

/// Prints the paths written.
pub(crate) fn print_written(out: &mut dyn Write, paths: &[std::path::PathBuf]) {
    for p in paths {
        let _ = writeln!(out, "wrote {}", p.display());
    }
}

//! The commands: load inputs (bundled defaults when a file is not given), run the library,
//! print a summary, write the result files.

mod init;

use std::io::Write;
use std::path::Path;

use walkspec_model::Biped;

use crate::args::Command;
use crate::error::{CliError, CliResult};
use crate::input::load;

/// Runs one parsed command.
pub(crate) fn dispatch(
    command: Command,
    stdout: &mut dyn Write,
    _stderr: &mut dyn Write,
) -> CliResult<()> {
    match command {
        Command::Init(a) => init::run(&a, stdout),
        Command::Plan(a) => {
            let _robot = robot(a.files.robot.as_deref())?;
            Err(not_available("plan", "walkspec-gait"))
        }
        Command::Simulate(a) | Command::Specs(a) => {
            let _robot = robot(a.files.robot.as_deref())?;
            Err(not_available("simulate/specs", "walkspec-pipeline"))
        }
        Command::Gears(a) => {
            let _robot = robot(a.sim.files.robot.as_deref())?;
            Err(not_available("gears", "walkspec-actuator"))
        }
        Command::Sweep(_) => Err(not_available("sweep", "walkspec-pipeline")),
    }
}

/// The error of a command whose library is not in this build.
fn not_available(command: &str, krate: &str) -> CliError {
    CliError::failed(format!(
        "`walkspec {command}` is not available yet in this build: it needs {krate}, which has not landed"
    ))
}

/// The robot: the file if given, else the bundled Huang 1999 robot.
pub(crate) fn robot(path: Option<&Path>) -> CliResult<Biped> {
    match path {
        Some(p) => load("robot", p, Biped::from_ron_str),
        None => Ok(Biped::huang1999()),
    }
}

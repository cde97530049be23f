//! walkspec, the command line: walking pattern, simulation, actuator specifications and gear
//! ranges for your own biped (after Huang, Kajita et al., IROS 1999).
//!
//! The binary is a thin wrapper around [`run`], which tests call in-process. The user guide is
//! `docs/cli.md`; `walkspec --help` and `walkspec <command> --help` explain every option.

mod args;
mod commands;
mod error;
mod input;
mod output;
mod specs_csv;
mod tables;

use std::ffi::OsString;
use std::io::Write;

use clap::Parser;

pub use error::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};

/// Parses `args` (the first item is the program name) and runs the command, writing results
/// to `stdout` and messages to `stderr`. Returns the exit status: [`EXIT_OK`],
/// [`EXIT_FAILED`] (a run that failed) or [`EXIT_BAD_INPUT`] (usage or invalid input).
///
/// Never panics on any input (a panic would be a bug; the binary still catches it).
pub fn run<I, T>(args: I, stdout: &mut dyn Write, stderr: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match args::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            let text = e.render().to_string();
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = stdout.write_all(text.as_bytes());
                    EXIT_OK
                }
                // A missing command or argument, an unknown option, a bad value: usage errors.
                _ => {
                    let _ = stderr.write_all(text.as_bytes());
                    EXIT_BAD_INPUT
                }
            };
        }
    };
    match commands::dispatch(cli.command, stdout) {
        Ok(()) => EXIT_OK,
        Err(e) => {
            let _ = writeln!(stderr, "walkspec: error: {e}");
            e.exit_code()
        }
    }
}

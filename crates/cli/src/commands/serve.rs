//! `walkspec serve`: loads the robot and motors, resolves the address and hands them to
//! `walkspec_serve::run`, which prints the URL and serves until Ctrl-C.

use std::io::Write;
use std::net::ToSocketAddrs;

use walkspec_dynamics::Ground;
use walkspec_serve::{Limits, ServeConfig, ServeError};

use crate::args::ServeArgs;
use crate::error::{CliError, CliResult};

/// `serve`.
pub(crate) fn run(args: &ServeArgs, out: &mut dyn Write) -> CliResult<()> {
    let robot = super::robot(args.robot.as_deref())?;
    let motors = super::motors(args.motors.as_deref())?;
    let addr = (args.host.as_str(), args.port)
        .to_socket_addrs()
        .ok()
        .and_then(|mut a| a.next())
        .ok_or_else(|| {
            CliError::input(format!(
                "--host `{}` is not an address or a known host name",
                args.host
            ))
        })?;
    let config = ServeConfig {
        addr,
        robot,
        motors,
        ground: Ground::huang1999(),
        limits: Limits::default(),
    };
    walkspec_serve::run(config, out).map_err(|e| match e {
        ServeError::Bind { .. } => CliError::input(e.to_string()),
        other => CliError::failed(other.to_string()),
    })
}

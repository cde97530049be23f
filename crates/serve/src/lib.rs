//! walkspec-serve: `walkspec serve`, the interactive explorer's HTTP edge.
//!
//! Owns the routes, the JSON in and out, and the limits of each request (body size, time):
//! - `GET /` and `GET /assets/{name}`: the page and its scripts and styles, compiled into
//!   the binary from `crates/serve/assets/` (a fixed table: no client-given path is read);
//! - `GET /api/defaults`: the bundled walk, slider ranges for its numeric fields, the motors;
//! - `POST /api/plan`: the planned walk (`walkspec_gait::plan`): margins, stick-figure
//!   frames, ZMP and support interval;
//! - `POST /api/specs`: the actuator specifications from the inverse-dynamics estimate
//!   (`walkspec_pipeline::estimate`) or the full simulation (`walkspec_pipeline::run`, what
//!   `walkspec specs` runs), the torque, speed and power series, the ground forces and the
//!   gear ranges of each motor (`walkspec_actuator::gear_range`).
//!
//! The API contract (fields, units, errors) is `docs/cli.md`, section `walkspec serve`.
//!
//! It has no physics of its own: every number comes from walkspec-gait, walkspec-pipeline
//! and walkspec-actuator, called on a blocking thread (`tokio::task::spawn_blocking`) so that
//! requests run in parallel and the event loop never waits on a computation. Tokio and axum
//! stay in this crate: the library crates below it remain synchronous.
//!
//! ```no_run
//! use walkspec_serve::{Limits, ServeConfig, run};
//! let config = ServeConfig {
//!     addr: "127.0.0.1:0".parse().unwrap(),
//!     robot: walkspec_model::Biped::huang1999(),
//!     ground: walkspec_dynamics::Ground::huang1999(),
//!     motors: Vec::new(),
//!     limits: Limits::default(),
//! };
//! // Prints `walkspec serve: listening on http://127.0.0.1:PORT/`, serves until Ctrl-C.
//! run(config, &mut std::io::stdout())?;
//! # Ok::<(), walkspec_serve::ServeError>(())
//! ```

mod assets;
mod config;
mod defaults;
mod error;
mod plan;
mod request;
mod routes;
mod server;
mod specs;

pub use config::{Limits, ServeConfig, ServeError, ServeState};
pub use routes::router;
pub use server::{listening_line, run, serve};

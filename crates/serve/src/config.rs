//! What a server is started with ([`ServeConfig`], [`Limits`]), the state every request
//! shares ([`ServeState`]) and what can stop it ([`ServeError`]).

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use walkspec_actuator::Motor;
use walkspec_dynamics::Ground;
use walkspec_model::Biped;

/// The limits every request is held to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// [bytes] Largest request body accepted; a larger one is answered 400. Default 64 KiB.
    pub body_bytes: usize,
    /// [s] Longest a request may wait for and run its computation before it is answered 503
    /// (a computation already started runs on to its end on its blocking thread, holding its
    /// slot). Default 60 s.
    pub request_time: Duration,
    /// Computations run at once; further requests wait for a slot (within `request_time`), so
    /// many large requests cannot take the machine. Default twice the available cores.
    pub computations: usize,
    /// [-] Most steps a walk may have here (a longer one is a 400 naming `steps`: the answer
    /// would be megabytes; `walkspec specs` takes up to 1000). Default 40.
    pub max_steps: usize,
    /// [Hz] Highest `sample_rate` a walk may have here (400 naming `sample_rate`). Default
    /// 1000 Hz.
    pub max_sample_rate: f64,
}

impl Default for Limits {
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        Limits {
            body_bytes: 64 * 1024,
            request_time: Duration::from_secs(60),
            computations: 2 * cores,
            max_steps: 40,
            max_sample_rate: 1000.0,
        }
    }
}

/// Everything `walkspec serve` needs: where to listen and what every request plans for.
#[derive(Debug, Clone, PartialEq)]
pub struct ServeConfig {
    /// The address to listen on (port 0: any free port; the printed URL shows the real one).
    pub addr: SocketAddr,
    /// The robot every walk is planned and simulated for.
    pub robot: Biped,
    /// The motor catalogue of `/api/specs`'s gear ranges (may be empty: no `fit` entries).
    pub motors: Vec<Motor>,
    /// The ground of the simulation (`simulate: true`) and of the planned reaction.
    pub ground: Ground,
    /// Body size and time limits.
    pub limits: Limits,
}

/// The state the routes share: the robot, ground, motors and limits (cheap to clone).
#[derive(Debug, Clone)]
pub struct ServeState {
    pub(crate) inner: Arc<Shared>,
}

#[derive(Debug)]
pub(crate) struct Shared {
    pub(crate) robot: Biped,
    pub(crate) ground: Ground,
    pub(crate) motors: Vec<Motor>,
    pub(crate) limits: Limits,
    /// One permit per computation that may run at once ([`Limits::computations`]).
    pub(crate) slots: Arc<tokio::sync::Semaphore>,
}

impl ServeState {
    /// The state of a server for `robot`, `ground` and `motors`, under `limits`.
    pub fn new(robot: Biped, ground: Ground, motors: Vec<Motor>, limits: Limits) -> ServeState {
        ServeState {
            inner: Arc::new(Shared {
                robot,
                ground,
                motors,
                limits,
                slots: Arc::new(tokio::sync::Semaphore::new(limits.computations.max(1))),
            }),
        }
    }

    /// The state of `config` (its address is not part of it).
    pub fn from_config(config: &ServeConfig) -> ServeState {
        ServeState::new(
            config.robot,
            config.ground,
            config.motors.clone(),
            config.limits,
        )
    }
}

/// Why the server could not start or stopped with an error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ServeError {
    /// The address could not be bound (in use, not local, no permission).
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address asked for.
        addr: SocketAddr,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The async runtime could not be built, or serving failed.
    #[error("server: {0}")]
    Io(#[from] std::io::Error),
}

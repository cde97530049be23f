//! The command line's error: a message and the exit status it maps to.

use std::fmt;

/// Exit status of a successful run.
pub const EXIT_OK: i32 = 0;
/// Exit status of a run that failed (simulation diverged, sweep points failed, I/O error).
pub const EXIT_FAILED: i32 = 1;
/// Exit status of bad input: usage, an unreadable or invalid file, an impossible parameter.
pub const EXIT_BAD_INPUT: i32 = 2;

/// Why a command stopped: the message starts with one clear sentence; the kind picks the exit
/// status.
#[derive(Debug)]
pub(crate) struct CliError {
    kind: Kind,
    message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    BadInput,
    Failed,
}

impl CliError {
    /// Bad input (exit 2): usage, unreadable or invalid file, impossible values.
    pub(crate) fn input(message: impl Into<String>) -> Self {
        CliError {
            kind: Kind::BadInput,
            message: message.into(),
        }
    }

    /// A run that failed (exit 1).
    pub(crate) fn failed(message: impl Into<String>) -> Self {
        CliError {
            kind: Kind::Failed,
            message: message.into(),
        }
    }

    /// The process exit status for this error.
    pub(crate) fn exit_code(&self) -> i32 {
        match self.kind {
            Kind::BadInput => EXIT_BAD_INPUT,
            Kind::Failed => EXIT_FAILED,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Result of a command.
pub(crate) type CliResult<T> = Result<T, CliError>;

//! The CLI's two kinds of failure and their exit codes.

use std::fmt;

/// Exit code for bad input: a bad file, flag or value.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a failure: the input was fine, the work did not succeed (no path, a back end bug).
pub const EXIT_FAILURE: u8 = 1;

/// A CLI error: bad input (exit 2) or a failure (exit 1).
pub enum CliError {
    /// The user gave something wrong.
    BadInput(anyhow::Error),
    /// The work failed.
    Failed(anyhow::Error),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadInput(_) => EXIT_BAD_INPUT,
            CliError::Failed(_) => EXIT_FAILURE,
        }
    }
}

impl fmt::Debug for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self} (exit {})", self.exit_code())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = match self {
            CliError::BadInput(e) | CliError::Failed(e) => e,
        };
        write!(f, "{e:#}")
    }
}

impl From<anyhow::Error> for CliError {
    fn from(e: anyhow::Error) -> Self {
        CliError::Failed(e)
    }
}

/// Result of a subcommand.
pub type CliResult<T = ()> = Result<T, CliError>;

/// Marks an error as the user's.
pub trait OrBadInput<T> {
    /// Turns the error into [`CliError::BadInput`].
    fn or_bad_input(self) -> CliResult<T>;
}

impl<T, E: Into<anyhow::Error>> OrBadInput<T> for Result<T, E> {
    fn or_bad_input(self) -> CliResult<T> {
        self.map_err(|e| CliError::BadInput(e.into()))
    }
}

/// A bad-input error from a message.
pub fn bad_input(msg: impl fmt::Display) -> CliError {
    CliError::BadInput(anyhow::anyhow!("{msg}"))
}

/// A failure from a message.
pub fn failed(msg: impl fmt::Display) -> CliError {
    CliError::Failed(anyhow::anyhow!("{msg}"))
}

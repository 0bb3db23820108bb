//! Errors of the command line, with their exit codes: 2 for bad input (a scenario value, an
//! argument, an output folder that cannot be used), 1 for a failure while running, and a closed
//! standard output, which ends the command quietly.

use std::fmt;
use std::path::Path;
pub use waylay_scenario::InputError;

/// What a command can fail with.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (exit code 2).
    Input(String),
    /// A failure while running (exit code 1).
    Run(String),
    /// Standard output was closed (`| head`): stop quietly.
    BrokenPipe,
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) => 2,
            Self::Run(_) => 1,
            Self::BrokenPipe => 0,
        }
    }
    /// A run failure from anything displayable.
    pub fn run(e: impl fmt::Display) -> Self {
        Self::Run(e.to_string())
    }
    /// An I/O failure on `path`.
    pub fn io(path: &Path, e: impl fmt::Display) -> Self {
        Self::Run(format!("{}: {e}", path.display()))
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(m) | Self::Run(m) => f.write_str(m),
            Self::BrokenPipe => f.write_str("standard output closed"),
        }
    }
}

impl From<InputError> for CliError {
    fn from(e: InputError) -> Self {
        Self::Input(e.to_string())
    }
}

/// The result type of the commands.
pub type CliResult<T> = Result<T, CliError>;

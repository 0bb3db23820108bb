//! Errors of the command line, with their exit codes: 2 for bad input, 1 for a failure while
//! running.

use std::fmt;
use std::path::Path;

/// A value in a scenario that is not accepted, located in its file where possible.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    /// The file.
    pub file: String,
    /// 1-based line and column of the offending key, if found.
    pub position: Option<(usize, usize)>,
    /// The key path (`robot.mass`).
    pub path: String,
    /// The message: the value and what is accepted.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some((l, c)) => write!(f, "{}:{l}:{c}: ", self.file)?,
            None => write!(f, "{}: ", self.file)?,
        }
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// What a command can fail with.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (exit code 2).
    Input(String),
    /// A failure while running (exit code 1).
    Run(String),
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) => 2,
            Self::Run(_) => 1,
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

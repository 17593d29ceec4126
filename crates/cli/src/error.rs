//! Errors of the command line and their exit statuses.

use std::fmt;

/// An error with the exit status it maps to: 2 for bad input, 1 for a failed run.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (config key, value, file, argument): exit status 2.
    BadInput(anyhow::Error),
    /// The run failed (numerical blow-up, I/O): exit status 1.
    Failed(anyhow::Error),
}

impl CliError {
    /// The process exit status.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::Failed(_) => 1,
        }
    }

    /// A bad-input error from anything displayable.
    pub fn bad(e: impl Into<anyhow::Error>) -> Self {
        CliError::BadInput(e.into())
    }

    /// A failed-run error from anything displayable.
    pub fn failed(e: impl Into<anyhow::Error>) -> Self {
        CliError::Failed(e.into())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::BadInput(e) | CliError::Failed(e) => {
                if f.alternate() {
                    write!(f, "{e:#}")
                } else {
                    write!(f, "{e}")
                }
            }
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Failed(e.into())
    }
}

//! `ornithopter`: simulate the flapping-wing vehicle, sweep and optimise its design.
//!
//! The library behind the `ornithopter` binary: [`Cli`] is the command-line grammar
//! (docs/architecture.md "Command-line contract") and [`dispatch`] runs a parsed command;
//! `main` only parses, calls [`dispatch`] and maps a [`CliError`] to the exit status.

mod args;
mod calibrate;
pub mod cli;
pub mod error;
mod load;
mod optimize;
mod output;
mod plot;
mod run_cmd;
mod step_cmd;
mod study;
pub mod sweep;

pub use cli::{dispatch, Cli};
pub use error::CliError;

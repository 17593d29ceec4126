//! `ornithopter`: simulate the flapping-wing vehicle, sweep and optimise its design.

use std::process::ExitCode;

use clap::Parser;
use ornithopter::{dispatch, Cli};

fn main() -> ExitCode {
    match dispatch(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(e.exit_code())
        }
    }
}

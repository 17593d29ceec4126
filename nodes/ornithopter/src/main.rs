//! `ornithopter`: simulate the flapping-wing vehicle, sweep and optimise its design.

mod calibrate;
mod cli;
mod error;
mod load;
mod optimize;
mod output;
mod plot;
mod run_cmd;
mod study;
mod sweep;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(e.exit_code())
        }
    }
}

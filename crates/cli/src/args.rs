//! Arguments shared by the commands.

use std::path::PathBuf;

/// Arguments shared by every command that builds a config.
#[derive(Debug, Clone, clap::Args)]
pub struct ConfigArgs {
    /// ROS 2 parameter file (default: the built-in defaults, equal to config/ornithopter.yaml).
    pub config: Option<PathBuf>,
    /// Override a parameter, e.g. `--set kinematics.frequency_hz=4` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

//! Building the checked config from a file, `--set` overrides and flags.

use ornithopter_config::{Config, Overrides};

use crate::cli::ConfigArgs;
use crate::error::CliError;

/// Reads the file (or the defaults), applies `--set` then the extra overrides, validates.
pub fn config(args: &ConfigArgs, extra: &[(&str, f64)]) -> Result<Config, CliError> {
    let mut overrides = Overrides::parse_all(&args.set).map_err(CliError::bad)?;
    for (key, value) in extra {
        overrides.push(key, *value);
    }
    match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::bad(anyhow::anyhow!("cannot read {}: {e}", path.display()))
            })?;
            Config::from_yaml_str(&text, None, &overrides)
                .map_err(|e| CliError::bad(anyhow::anyhow!("{}: {e}", path.display())))
        }
        None => Config::from_overrides(&overrides).map_err(CliError::bad),
    }
}

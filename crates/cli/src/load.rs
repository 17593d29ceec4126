//! Where every command's config comes from: the parameter file of the config arguments (or
//! the built-in defaults) and the `--set` items, read and checked once into a [`Base`];
//! [`Base::config`] builds every checked config from it, the same way for `run`, every
//! sweep point, study and optimiser evaluation.

use anyhow::anyhow;
use ornithopter_config::{Config, ConfigError, Overrides};

use crate::args::ConfigArgs;
use crate::error::CliError;

/// Where every config of a command starts: a parameter file (or the defaults) and `--set`
/// items.
#[derive(Debug, Clone, PartialEq)]
pub struct Base {
    /// Text of the parameter file, `None` for the built-in defaults.
    pub file_text: Option<String>,
    /// `KEY=VALUE` overrides applied after the file and before the point's own values.
    pub set: Vec<String>,
}

impl Base {
    /// The checked config of a point: file, then `set`, then the point's `(key, value)`s.
    ///
    /// The point's values go through the same `KEY=VALUE` parser as `ornithopter run --set`,
    /// so `run --set KEY=VALUE` with the row's strings builds the identical config.
    pub fn config(&self, point: &[(&str, &str)]) -> Result<Config, ConfigError> {
        let mut items = self.set.clone();
        items.extend(point.iter().map(|(k, v)| format!("{k}={v}")));
        self.build(Overrides::parse_all(&items)?)
    }

    /// The checked config with the typed values `extra` applied after `set` (`run`'s
    /// flags, e.g. `--duration`).
    pub fn config_with(&self, extra: &[(&str, f64)]) -> Result<Config, ConfigError> {
        let mut overrides = Overrides::parse_all(&self.set)?;
        for (key, value) in extra {
            overrides.push(key, *value);
        }
        self.build(overrides)
    }

    fn build(&self, overrides: Overrides) -> Result<Config, ConfigError> {
        match &self.file_text {
            Some(text) => Config::from_yaml_str(text, None, &overrides),
            None => Config::from_overrides(&overrides),
        }
    }
}

/// The base of the config arguments, with `sim.max_cycles` set to the cycle cap if given.
/// Bad `--set` items and an unreadable file are reported as such, before anything runs.
pub fn base(args: &ConfigArgs, max_cycles: Option<u32>) -> Result<Base, CliError> {
    let mut set = args.set.clone();
    if let Some(n) = max_cycles {
        set.push(format!("sim.max_cycles={n}"));
    }
    Overrides::parse_all(&set).map_err(CliError::bad)?;
    let file_text = match &args.config {
        Some(path) => Some(
            std::fs::read_to_string(path)
                .map_err(|e| CliError::bad(anyhow!("cannot read {}: {e}", path.display())))?,
        ),
        None => None,
    };
    Ok(Base { file_text, set })
}

/// The checked config of the arguments with the typed values `extra` (errors of the file
/// name it).
pub fn config(args: &ConfigArgs, extra: &[(&str, f64)]) -> Result<Config, CliError> {
    base(args, None)?
        .config_with(extra)
        .map_err(|e| match &args.config {
            Some(path) => CliError::bad(anyhow!("{}: {e}", path.display())),
            None => CliError::bad(e),
        })
}

//! The one error type of configuration.

use std::fmt::Display;

/// A parameter file or override that cannot be used; the message names the key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The file is not YAML, or not a ROS parameter file.
    #[error("parameter file: {0}")]
    Syntax(String),
    /// A key is unknown or has the wrong type.
    #[error("parameter `{key}`: {message}")]
    Schema {
        /// Full dotted key path.
        key: String,
        /// What serde found wrong (unknown field, wrong type...).
        message: String,
    },
    /// A value breaks a range or consistency rule.
    #[error("parameter `{key}` = {value}: {rule}")]
    Invalid {
        /// Full dotted key path.
        key: String,
        /// The value as given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// A `--set` / `-p` override is malformed.
    #[error("override `{0}`: expected KEY=VALUE (or KEY:=VALUE) with a dotted key")]
    Override(String),
}

impl ConfigError {
    /// An `Invalid` error for `key` holding `value`.
    pub fn invalid(key: &str, value: impl Display, rule: impl Into<String>) -> Self {
        ConfigError::Invalid {
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// The dotted key this error is about, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Schema { key, .. } | ConfigError::Invalid { key, .. } => Some(key),
            _ => None,
        }
    }
}

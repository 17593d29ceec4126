//! Reading a ROS 2 parameter file and applying overrides.
//!
//! A ROS parameter file maps node names (or the `/**` wildcard) to `ros__parameters`.
//! Nested maps and dotted keys are the same parameter (`sim: {step_s: ..}` ≡ `sim.step_s`).

use serde_norway::{Mapping, Value};

use crate::error::ConfigError;
use crate::schema::Config;

impl Config {
    /// Reads a parameter file's text, applies the overrides in order, and validates.
    ///
    /// `node` selects node-specific entries (e.g. `/left/motor`) that are merged over the
    /// `/**` wildcard entry; `None` reads the wildcard entry only.
    pub fn from_yaml_str(
        text: &str,
        node: Option<&str>,
        overrides: &Overrides,
    ) -> Result<Self, ConfigError> {
        from_yaml_str(text, node, overrides)
    }

    /// The defaults with the overrides applied, validated (no file).
    pub fn from_overrides(overrides: &Overrides) -> Result<Self, ConfigError> {
        from_yaml_str("/**:\n  ros__parameters: {}\n", None, overrides)
    }
}

/// Ordered `KEY=VALUE` overrides (from `--set` or `-p key:=value`), applied after the file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides(Vec<(String, Value)>);

impl Overrides {
    /// No overrides.
    pub fn new() -> Self {
        Self::default()
    }

    /// Parses and appends `KEY=VALUE` or `KEY:=VALUE`.
    pub fn push_str(&mut self, text: &str) -> Result<(), ConfigError> {
        let (key, value) = parse_override(text)?;
        self.0.push((key, value));
        Ok(())
    }

    /// Appends an already typed value.
    pub fn push(&mut self, key: &str, value: impl Into<Value>) {
        self.0.push((key.to_string(), value.into()));
    }

    /// Builds from a list of `KEY=VALUE` strings.
    pub fn parse_all<S: AsRef<str>>(items: &[S]) -> Result<Self, ConfigError> {
        let mut out = Self::new();
        for item in items {
            out.push_str(item.as_ref())?;
        }
        Ok(out)
    }

    /// The overrides in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Value)> {
        self.0.iter().map(|(k, v)| (k.as_str(), v))
    }
}

/// Splits `KEY=VALUE` (or ROS's `KEY:=VALUE`) and reads VALUE as a YAML scalar or list.
pub fn parse_override(text: &str) -> Result<(String, Value), ConfigError> {
    let (key, raw) = if let Some((k, v)) = text.split_once(":=") {
        (k, v)
    } else if let Some((k, v)) = text.split_once('=') {
        (k, v)
    } else {
        return Err(ConfigError::Override(text.to_string()));
    };
    let key = key.trim();
    let valid_key = !key.is_empty()
        && key.split('.').all(|part| {
            !part.is_empty() && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        });
    if !valid_key {
        return Err(ConfigError::Override(text.to_string()));
    }
    let value: Value =
        serde_norway::from_str(raw.trim()).map_err(|_| ConfigError::Override(text.to_string()))?;
    Ok((key.to_string(), value))
}

pub(crate) fn from_yaml_str(
    text: &str,
    node: Option<&str>,
    overrides: &Overrides,
) -> Result<Config, ConfigError> {
    let doc: Value =
        serde_norway::from_str(text).map_err(|e| ConfigError::Syntax(e.to_string()))?;
    let Value::Mapping(entries) = doc else {
        return Err(ConfigError::Syntax(
            "expected a map of node names (or `/**`) to `ros__parameters`".into(),
        ));
    };
    let mut tree = Mapping::new();
    let mut found = false;
    // The wildcard first, then the node's own entry over it.
    let wanted: Vec<&str> = std::iter::once("/**").chain(node).collect();
    for name in wanted {
        for (k, v) in &entries {
            if k.as_str() != Some(name) {
                continue;
            }
            let params = v
                .get("ros__parameters")
                .ok_or_else(|| ConfigError::Syntax(format!("`{name}` has no `ros__parameters`")))?;
            let Value::Mapping(params) = params else {
                return Err(ConfigError::Syntax(format!(
                    "`{name}.ros__parameters` must be a map"
                )));
            };
            for (pk, pv) in params {
                let key = pk
                    .as_str()
                    .ok_or_else(|| ConfigError::Syntax(format!("non-string key under `{name}`")))?;
                insert_dotted(&mut tree, key, pv.clone())?;
            }
            found = true;
        }
    }
    if !found {
        return Err(ConfigError::Syntax(
            "no `/**: ros__parameters:` entry (ROS 2 parameter file form)".into(),
        ));
    }
    for (key, value) in overrides.iter() {
        insert_dotted(&mut tree, key, value.clone())?;
    }
    let config: Config = serde_path_to_error::deserialize(Value::Mapping(tree)).map_err(|e| {
        ConfigError::Schema {
            key: e.path().to_string(),
            message: e.inner().to_string(),
        }
    })?;
    config.validate()?;
    Ok(config)
}

/// Inserts `value` at a dotted `key`, merging maps (a nested map value is merged key by key).
fn insert_dotted(tree: &mut Mapping, key: &str, value: Value) -> Result<(), ConfigError> {
    let mut parts = key.split('.').peekable();
    let mut node = tree;
    while let Some(part) = parts.next() {
        let k = Value::String(part.to_string());
        if parts.peek().is_none() {
            match (node.get_mut(&k), value) {
                (Some(Value::Mapping(existing)), Value::Mapping(new)) => {
                    for (nk, nv) in new {
                        let nk = nk.as_str().ok_or_else(|| {
                            ConfigError::Syntax(format!("non-string key under `{key}`"))
                        })?;
                        insert_dotted(existing, nk, nv)?;
                    }
                }
                (_, Value::Mapping(new)) => {
                    let mut fresh = Mapping::new();
                    for (nk, nv) in new {
                        let nk = nk.as_str().ok_or_else(|| {
                            ConfigError::Syntax(format!("non-string key under `{key}`"))
                        })?;
                        insert_dotted(&mut fresh, nk, nv)?;
                    }
                    node.insert(k, Value::Mapping(fresh));
                }
                (_, value) => {
                    node.insert(k, value);
                }
            }
            return Ok(());
        }
        let entry = node
            .entry(k)
            .or_insert_with(|| Value::Mapping(Mapping::new()));
        if !entry.is_mapping() {
            *entry = Value::Mapping(Mapping::new());
        }
        let Value::Mapping(next) = entry else {
            return Err(ConfigError::Syntax(format!("`{key}` is not a map")));
        };
        node = next;
    }
    Ok(())
}

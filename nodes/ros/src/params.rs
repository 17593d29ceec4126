//! The node's parameters from its ROS arguments: `--params-file` files merged in order
//! (`/**` and the node's own entry), then `-p` overrides, through the config schema.

use std::path::Path;

use ornithopter_config::{Config, ConfigError, Overrides};
use serde_norway::{Mapping, Value};

use crate::args::{ArgError, NodeIdentity, RosArgs};

/// Reads the node's [`Config`] and `use_sim_time` from its arguments.
///
/// Parameter files are merged in order (later entries win, key by key); `use_sim_time` is
/// taken out of them (from `/**` and then the node's own entry) because it is a ROS
/// parameter, not one of ours; `-p` overrides apply last, those with a `node:` prefix only if
/// it names this node. With no file the documented defaults are the base.
pub fn load_config(
    args: &RosArgs,
    node: &NodeIdentity,
    read: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<(Config, bool), ArgError> {
    let fqn = node.fqn();
    let mut merged = Mapping::new();
    let mut use_sim_time = None;
    for path in &args.params_files {
        let text = read(path).map_err(|e| ArgError::File {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let doc: Value = serde_norway::from_str(&text).map_err(|e| ArgError::File {
            path: path.display().to_string(),
            message: format!("not YAML: {e}"),
        })?;
        let Value::Mapping(entries) = doc else {
            return Err(ConfigError::Syntax(format!(
                "{}: expected a map of node names to `ros__parameters`",
                path.display()
            ))
            .into());
        };
        for (key, mut entry) in entries {
            let name = key.as_str().unwrap_or_default().to_string();
            if let Some(Value::Mapping(params)) = entry.get_mut("ros__parameters") {
                if let Some(v) = params.remove("use_sim_time") {
                    if name == "/**" || name == fqn || name == fqn.trim_start_matches('/') {
                        use_sim_time = Some(v.as_bool().ok_or_else(|| {
                            ConfigError::invalid("use_sim_time", format!("{v:?}"), "must be a bool")
                        })?);
                    }
                }
            }
            // ROS accepts the node key with or without the leading slash.
            let name = if name != "/**" && !name.starts_with('/') {
                format!("/{name}")
            } else {
                name
            };
            // Dotted keys become nested maps first, so that later files win key by key
            // whichever of the two spellings each file uses.
            if let Some(Value::Mapping(params)) = entry.get_mut("ros__parameters") {
                *params = nest(std::mem::take(params));
            }
            merge(&mut merged, Value::String(name), entry);
        }
    }
    if merged.is_empty() {
        merged.insert(
            Value::String("/**".into()),
            serde_norway::from_str("ros__parameters: {}").map_err(|e| {
                ConfigError::Syntax(format!("internal default parameter document: {e}"))
            })?,
        );
    } else if !merged.contains_key("/**") {
        // Node-specific entries alone are a valid ROS file; our loader wants the wildcard.
        merged.insert(
            Value::String("/**".into()),
            serde_norway::from_str("ros__parameters: {}").map_err(|e| {
                ConfigError::Syntax(format!("internal default parameter document: {e}"))
            })?,
        );
    }
    let text = serde_norway::to_string(&Value::Mapping(merged))
        .map_err(|e| ConfigError::Syntax(format!("re-encoding the merged files: {e}")))?;
    let mut overrides = Overrides::new();
    for (prefix, item) in &args.params {
        if prefix
            .as_deref()
            .is_some_and(|p| p != node.name && p != fqn)
        {
            continue;
        }
        overrides.push_str(item)?;
    }
    let config = Config::from_yaml_str(&text, Some(&fqn), &overrides)?;
    Ok((config, args.use_sim_time.or(use_sim_time).unwrap_or(false)))
}

/// `{"a.b": 1, "a": {"c": 2}}` → `{"a": {"b": 1, "c": 2}}` (in order, later keys win).
fn nest(params: Mapping) -> Mapping {
    let mut out = Mapping::new();
    for (key, value) in params {
        let value = match value {
            Value::Mapping(m) => Value::Mapping(nest(m)),
            v => v,
        };
        match key.as_str() {
            Some(k) if k.contains('.') => {
                let mut parts: Vec<&str> = k.split('.').collect();
                let mut v = value;
                while parts.len() > 1 {
                    let last = parts.pop().unwrap_or_default();
                    let mut m = Mapping::new();
                    m.insert(Value::String(last.to_string()), v);
                    v = Value::Mapping(m);
                }
                merge(&mut out, Value::String(parts[0].to_string()), v);
            }
            _ => merge(&mut out, key, value),
        }
    }
    out
}

/// Deep-merges `value` into `map[key]` (maps key by key, anything else replaced).
fn merge(map: &mut Mapping, key: Value, value: Value) {
    match (map.get_mut(&key), value) {
        (Some(Value::Mapping(existing)), Value::Mapping(new)) => {
            for (k, v) in new {
                merge(existing, k, v);
            }
        }
        (_, value) => {
            map.insert(key, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    fn no_files(_: &Path) -> std::io::Result<String> {
        Err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "no such file",
        ))
    }

    use crate::args::parse;

    /// `-p` values go through the config schema: an unknown key or an out-of-range value is
    /// an error naming the key, as `--set` does.
    #[test]
    fn parameters_reach_the_config_with_key_names_in_errors() {
        let id = NodeIdentity::resolve("/left", "motor", &RosArgs::default());
        let a = parse(&argv(
            "--ros-args -p sim.step_s:=0.001 -p drive.mode:=voltage",
        ))
        .unwrap();
        let (cfg, sim_time) = load_config(&a, &id, &no_files).unwrap();
        assert_eq!(cfg.sim.step_s, 0.001);
        assert_eq!(cfg.step_ns(), 1_000_000);
        assert!(!sim_time);
        let a = parse(&argv("--ros-args -p sim.no_such_key:=1")).unwrap();
        let err = load_config(&a, &id, &no_files).unwrap_err();
        assert!(err.to_string().contains("sim.no_such_key"), "{err}");
        let a = parse(&argv("--ros-args -p sim.step_s:=-1.0")).unwrap();
        let err = load_config(&a, &id, &no_files).unwrap_err();
        assert!(err.to_string().contains("sim.step_s"), "{err}");
        let a = parse(&argv("--ros-args --params-file /nope.yaml")).unwrap();
        let err = load_config(&a, &id, &no_files).unwrap_err();
        assert!(err.to_string().contains("/nope.yaml"), "{err}");
    }

    /// Files merge in order, the node's own entry wins over `/**`, `use_sim_time` is taken
    /// out of the file (it is not one of our keys), `-p` wins over files, and a `node:`
    /// prefixed `-p` applies only to that node.
    #[test]
    fn files_merge_and_node_entries_override() {
        let base = "/**:\n  ros__parameters:\n    use_sim_time: true\n    sim:\n      step_s: 0.001\n      duration_s: 1.0\n";
        let extra = "/left/motor:\n  ros__parameters:\n    drive:\n      voltage_v: 5.0\nright/motor:\n  ros__parameters:\n    drive.voltage_v: 6.0\n/**:\n  ros__parameters:\n    sim.duration_s: 0.5\n";
        let read = |p: &Path| -> std::io::Result<String> {
            match p.to_str() {
                Some("base.yaml") => Ok(base.to_string()),
                Some("extra.yaml") => Ok(extra.to_string()),
                _ => no_files(p),
            }
        };
        let a = parse(&argv(
            "--ros-args --params-file base.yaml --params-file extra.yaml -p motor:drive.supply_limit_v:=12.0",
        ))
        .unwrap();
        let left = NodeIdentity::resolve("/left", "motor", &a);
        let (cfg, sim_time) = load_config(&a, &left, &read).unwrap();
        assert!(sim_time);
        assert_eq!(cfg.sim.step_s, 0.001);
        assert_eq!(cfg.sim.duration_s, 0.5);
        assert_eq!(cfg.drive.voltage_v, 5.0);
        assert_eq!(cfg.drive.supply_limit_v, 12.0);
        let right = NodeIdentity::resolve("/right", "motor", &a);
        let (cfg, _) = load_config(&a, &right, &read).unwrap();
        assert_eq!(cfg.drive.voltage_v, 6.0);
        let wing = NodeIdentity::resolve("/left", "wing", &a);
        let (cfg, _) = load_config(&a, &wing, &read).unwrap();
        assert_eq!(
            cfg.drive.voltage_v, 7.4,
            "the default, no entry for /left/wing"
        );
        assert_eq!(
            cfg.drive.supply_limit_v, 11.1,
            "`motor:` prefix is not this node"
        );
        // The command line wins over the file for use_sim_time too.
        let a = parse(&argv(
            "--ros-args --params-file base.yaml -p use_sim_time:=false",
        ))
        .unwrap();
        assert!(!load_config(&a, &left, &read).unwrap().1);
    }
}

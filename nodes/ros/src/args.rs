//! ROS 2 command-line arguments, parsed by us (ros2-client does not).
//!
//! Accepted, as rcl does: everything between `--ros-args` and `--` (or the end) is a ROS
//! argument; several `--ros-args` blocks may appear.
//!
//! | form | meaning |
//! |---|---|
//! | `-r __ns:=/left`, `--remap __ns:=/left` | node namespace |
//! | `-r __node:=motor` | node base name |
//! | `-r from:=to`, `-r node:from:=to` | topic remap (fully qualified after resolution) |
//! | `-p key:=value`, `--param key:=value`, `-p node:key:=value` | parameter override |
//! | `-p use_sim_time:=true` | take ROS time from `/clock` (no config key) |
//! | `--params-file FILE` | ROS 2 parameter file, several are merged in order |
//! | `--log-level LEVEL`, `--log-level name:=LEVEL` | log filter |
//! | `--enable-/--disable-{rosout,stdout,external-lib}-logs` | accepted, no effect |
//!
//! Anything else inside `--ros-args` is [`ArgError::Unknown`]; a flag without its value or a
//! value without `:=` is [`ArgError::Malformed`]. Arguments outside `--ros-args` are returned
//! to the node binary in [`RosArgs::user_args`] (each binary says which it accepts).
//! All of this is pure: files are read by the caller-supplied reader of
//! [`crate::params::load_config`].

use std::path::PathBuf;

use ornithopter_config::ConfigError;

/// Why the command line cannot be used. Binaries exit with status 2 on any of these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArgError {
    /// A flag inside `--ros-args` that ROS 2 does not define (or we do not support).
    #[error("unknown ROS argument `{0}` (see `--help`)")]
    Unknown(String),
    /// A known flag whose value is missing or has the wrong form.
    #[error("malformed ROS argument `{flag} {value}`: {rule}")]
    Malformed {
        /// The flag, e.g. `-r`.
        flag: String,
        /// What followed it (empty if nothing did).
        value: String,
        /// What was expected.
        rule: String,
    },
    /// A parameter file that cannot be read.
    #[error("--params-file {path}: {message}")]
    File {
        /// The path as given.
        path: String,
        /// The I/O error.
        message: String,
    },
    /// The parameters themselves are wrong (names the key).
    #[error(transparent)]
    Config(#[from] ConfigError),
}

/// The ROS arguments of one node process.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RosArgs {
    /// `-r __ns:=...`: namespace, always absolute (`/left`).
    pub namespace: Option<String>,
    /// `-r __node:=...`: node base name.
    pub node_name: Option<String>,
    /// Topic remaps `(from, to)` in order, with the node prefix (if any) kept in `node`.
    pub remaps: Vec<Remap>,
    /// Parameter overrides `(node prefix, "key:=value")` in order, `use_sim_time` excluded.
    pub params: Vec<(Option<String>, String)>,
    /// `--params-file` paths in order.
    pub params_files: Vec<PathBuf>,
    /// `-p use_sim_time:=...` if given on the command line.
    pub use_sim_time: Option<bool>,
    /// `--log-level` (a `tracing` filter directive).
    pub log_level: Option<String>,
    /// Arguments outside `--ros-args`, in order.
    pub user_args: Vec<String>,
}

/// One `-r from:=to`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remap {
    /// `node:` prefix: the remap applies only to the node of that base name.
    pub node: Option<String>,
    /// Name to replace (relative names resolve against the node's namespace).
    pub from: String,
    /// Replacement.
    pub to: String,
}

/// Parses a full command line (without the program name).
pub fn parse(args: &[String]) -> Result<RosArgs, ArgError> {
    let mut out = RosArgs::default();
    let mut in_ros = false;
    let mut i = 0;
    while i < args.len() {
        let arg = args[i].as_str();
        i += 1;
        if !in_ros {
            if arg == "--ros-args" {
                in_ros = true;
            } else {
                out.user_args.push(arg.to_string());
            }
            continue;
        }
        match arg {
            "--ros-args" => {}
            "--" => in_ros = false,
            "-r" | "--remap" => {
                let value = value_of(args, &mut i, arg)?;
                parse_remap(&mut out, arg, value)?;
            }
            "-p" | "--param" => {
                let value = value_of(args, &mut i, arg)?;
                parse_param(&mut out, arg, value)?;
            }
            "--params-file" => {
                let value = value_of(args, &mut i, arg)?;
                out.params_files.push(PathBuf::from(value));
            }
            "--log-level" => {
                let value = value_of(args, &mut i, arg)?;
                out.log_level = Some(parse_log_level(arg, value)?);
            }
            "--enable-rosout-logs"
            | "--disable-rosout-logs"
            | "--enable-stdout-logs"
            | "--disable-stdout-logs"
            | "--enable-external-lib-logs"
            | "--disable-external-lib-logs" => {}
            other => return Err(ArgError::Unknown(other.to_string())),
        }
    }
    Ok(out)
}

/// The value after `flag`, or `Malformed` if there is none.
fn value_of<'a>(args: &'a [String], i: &mut usize, flag: &str) -> Result<&'a str, ArgError> {
    let Some(value) = args.get(*i) else {
        return Err(ArgError::Malformed {
            flag: flag.to_string(),
            value: String::new(),
            rule: "a value must follow".into(),
        });
    };
    *i += 1;
    Ok(value.as_str())
}

/// Splits `[prefix:]name:=value` at the first `:=`; the prefix is what precedes a single `:`.
fn split_assignment<'a>(
    flag: &str,
    text: &'a str,
) -> Result<(Option<&'a str>, &'a str, &'a str), ArgError> {
    let Some((lhs, rhs)) = text.split_once(":=") else {
        return Err(ArgError::Malformed {
            flag: flag.to_string(),
            value: text.to_string(),
            rule: "expected NAME:=VALUE".into(),
        });
    };
    let (prefix, name) = match lhs.split_once(':') {
        Some((p, n)) => (Some(p), n),
        None => (None, lhs),
    };
    if name.is_empty() || prefix.is_some_and(str::is_empty) {
        return Err(ArgError::Malformed {
            flag: flag.to_string(),
            value: text.to_string(),
            rule: "empty name before `:=`".into(),
        });
    }
    Ok((prefix, name, rhs))
}

fn parse_remap(out: &mut RosArgs, flag: &str, text: &str) -> Result<(), ArgError> {
    let (prefix, from, to) = split_assignment(flag, text)?;
    let malformed = |rule: &str| ArgError::Malformed {
        flag: flag.to_string(),
        value: text.to_string(),
        rule: rule.to_string(),
    };
    match from {
        "__ns" => {
            if !valid_namespace(to) {
                return Err(malformed(
                    "a namespace is `/` or `/`-separated tokens of [A-Za-z0-9_] not starting with a digit",
                ));
            }
            out.namespace = Some(to.trim_end_matches('/').to_string()).map(|s| {
                if s.is_empty() {
                    "/".to_string()
                } else {
                    s
                }
            });
        }
        "__node" | "__name" => {
            if !valid_token(to) {
                return Err(malformed(
                    "a node name is one token of [A-Za-z0-9_] not starting with a digit",
                ));
            }
            out.node_name = Some(to.to_string());
        }
        _ => {
            if from.starts_with("__") {
                return Err(malformed("only __ns and __node are special remaps"));
            }
            if !valid_topic(from) || !valid_topic(to) {
                return Err(malformed(
                    "topic names are `/`-separated tokens of [A-Za-z0-9_~]",
                ));
            }
            out.remaps.push(Remap {
                node: prefix.map(str::to_string),
                from: from.to_string(),
                to: to.to_string(),
            });
        }
    }
    Ok(())
}

fn parse_param(out: &mut RosArgs, flag: &str, text: &str) -> Result<(), ArgError> {
    let (prefix, name, value) = split_assignment(flag, text)?;
    if name == "use_sim_time" {
        let parsed = match value.trim() {
            "true" | "True" | "TRUE" => true,
            "false" | "False" | "FALSE" => false,
            _ => {
                return Err(ArgError::Malformed {
                    flag: flag.to_string(),
                    value: text.to_string(),
                    rule: "use_sim_time must be true or false".into(),
                })
            }
        };
        out.use_sim_time = Some(parsed);
        return Ok(());
    }
    // Checks the form now (the key and the YAML value); the schema is checked at load.
    let item = format!("{name}:={value}");
    ornithopter_config::parse_override(&item)?;
    out.params.push((prefix.map(str::to_string), item));
    Ok(())
}

fn parse_log_level(flag: &str, text: &str) -> Result<String, ArgError> {
    const LEVELS: [&str; 6] = ["trace", "debug", "info", "warn", "error", "fatal"];
    let (name, level) = match text.split_once(":=") {
        Some((n, l)) => (Some(n), l),
        None => (None, text),
    };
    let level = level.to_ascii_lowercase();
    if !LEVELS.contains(&level.as_str()) {
        return Err(ArgError::Malformed {
            flag: flag.to_string(),
            value: text.to_string(),
            rule: "level is one of trace, debug, info, warn, error, fatal".into(),
        });
    }
    let level = if level == "fatal" {
        "error".into()
    } else {
        level
    };
    Ok(match name {
        Some(n) => format!("{n}={level}"),
        None => level,
    })
}

/// One name token: `[A-Za-z_][A-Za-z0-9_]*`.
pub fn valid_token(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `/` or `/tok/tok...` (a trailing `/` tolerated).
fn valid_namespace(s: &str) -> bool {
    if s == "/" {
        return true;
    }
    let Some(rest) = s.strip_prefix('/') else {
        return false;
    };
    rest.trim_end_matches('/').split('/').all(valid_token)
}

/// Absolute (`/a/b`), relative (`a/b`) or private (`~/a`) topic name.
fn valid_topic(s: &str) -> bool {
    let body = s
        .strip_prefix("~/")
        .or_else(|| s.strip_prefix('/'))
        .unwrap_or(s);
    !body.is_empty() && body.split('/').all(valid_token)
}

/// The node's identity after remapping: namespace and base name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NodeIdentity {
    /// Absolute namespace, `/` for the root.
    pub namespace: String,
    /// Base name.
    pub name: String,
}

impl NodeIdentity {
    /// The default identity overridden by `-r __ns:=` and `-r __node:=`.
    pub fn resolve(default_namespace: &str, default_name: &str, args: &RosArgs) -> Self {
        Self {
            namespace: args
                .namespace
                .clone()
                .unwrap_or_else(|| default_namespace.to_string()),
            name: args
                .node_name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
        }
    }

    /// Fully qualified name, e.g. `/left/motor`.
    pub fn fqn(&self) -> String {
        if self.namespace == "/" {
            format!("/{}", self.name)
        } else {
            format!("{}/{}", self.namespace, self.name)
        }
    }

    /// Resolves a topic name as rcl does: absolute stays, `~/x` is under the node's fully
    /// qualified name, relative is under the namespace; then the first matching remap applies.
    pub fn resolve_topic(&self, name: &str, remaps: &[Remap]) -> String {
        let resolved = self.absolute(name);
        for remap in remaps {
            if remap.node.as_deref().is_some_and(|n| n != self.name) {
                continue;
            }
            if self.absolute(&remap.from) == resolved {
                return self.absolute(&remap.to);
            }
        }
        resolved
    }

    fn absolute(&self, name: &str) -> String {
        if name.starts_with('/') {
            name.to_string()
        } else if let Some(rest) = name.strip_prefix("~/") {
            format!("{}/{}", self.fqn(), rest)
        } else if self.namespace == "/" {
            format!("/{name}")
        } else {
            format!("{}/{}", self.namespace, name)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    /// The form `ros2 run`/`ros2 launch` produce: namespace, name, file, parameters.
    #[test]
    fn parses_what_launch_passes() {
        let a = parse(&argv(
            "--ros-args -r __node:=motor -r __ns:=/left --params-file /tmp/p.yaml \
             -p use_sim_time:=true -p sim.step_s:=0.001 --log-level warn",
        ))
        .unwrap();
        assert_eq!(a.namespace.as_deref(), Some("/left"));
        assert_eq!(a.node_name.as_deref(), Some("motor"));
        assert_eq!(a.params_files, vec![PathBuf::from("/tmp/p.yaml")]);
        assert_eq!(a.use_sim_time, Some(true));
        assert_eq!(a.params, vec![(None, "sim.step_s:=0.001".to_string())]);
        assert_eq!(a.log_level.as_deref(), Some("warn"));
        assert!(a.user_args.is_empty());
        let id = NodeIdentity::resolve("/", "motor_node", &a);
        assert_eq!(id.fqn(), "/left/motor");
    }

    /// Arguments outside `--ros-args` (before it, or after `--`) belong to the program.
    #[test]
    fn user_args_are_kept_apart() {
        let a = parse(&argv("--window 8 --ros-args -r __ns:=/right -- --verbose")).unwrap();
        assert_eq!(a.user_args, argv("--window 8 --verbose"));
        assert_eq!(a.namespace.as_deref(), Some("/right"));
    }

    /// Every malformed form is a named error, not a panic or a silent skip.
    #[test]
    fn malformed_and_unknown_are_named() {
        let cases: [(&str, &str); 9] = [
            ("--ros-args --frobnicate", "--frobnicate"),
            ("--ros-args -r", "-r"),
            ("--ros-args -r __ns=left", "__ns=left"),
            ("--ros-args -r __ns:=left", "__ns:=left"),
            ("--ros-args -r __node:=9lives", "9lives"),
            ("--ros-args -p sim.step_s", "sim.step_s"),
            ("--ros-args -p use_sim_time:=maybe", "use_sim_time"),
            ("--ros-args --params-file", "--params-file"),
            ("--ros-args --log-level loud", "loud"),
        ];
        for (line, named) in cases {
            let err = parse(&argv(line)).expect_err(line).to_string();
            assert!(err.contains(named), "`{line}` gave `{err}`");
        }
    }

    /// Topic resolution: absolute, relative (under the namespace), private (under the node),
    /// and remaps matched after resolution, node-prefixed ones only for that node.
    #[test]
    fn topics_resolve_and_remap() {
        let a = parse(&argv(
            "--ros-args -r __ns:=/left -r __node:=wing -r state:=/debug/state -r motor:odom:=/x",
        ))
        .unwrap();
        let id = NodeIdentity::resolve("/", "wing_node", &a);
        assert_eq!(id.resolve_topic("/clock", &a.remaps), "/clock");
        assert_eq!(
            id.resolve_topic("wing/wrench", &a.remaps),
            "/left/wing/wrench"
        );
        assert_eq!(id.resolve_topic("~/x", &a.remaps), "/left/wing/x");
        assert_eq!(id.resolve_topic("state", &a.remaps), "/debug/state");
        assert_eq!(id.resolve_topic("/left/state", &a.remaps), "/debug/state");
        assert_eq!(id.resolve_topic("odom", &a.remaps), "/left/odom");
        let root = NodeIdentity::resolve("/", "body", &RosArgs::default());
        assert_eq!(root.fqn(), "/body");
        assert_eq!(root.resolve_topic("body/odom", &[]), "/body/odom");
    }
}

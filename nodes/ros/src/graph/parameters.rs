//! The ROS parameter services of a node (`ros2 param list/get/describe/set`), as rcl serves
//! them: `NODE/list_parameters`, `get_parameters`, `get_parameter_types`,
//! `describe_parameters`, `set_parameters`, `set_parameters_atomically`
//! (`rcl_interfaces/srv/*`), answered from the node's own parameters.
//!
//! [`ParameterTable`] is the pure part: the parameters a node uses (the sections of the
//! parameter file its physics reads, plus `use_sim_time`), named by their dotted keys as in
//! `config/ornithopter.yaml` and the launch file (`sim.step_s`, `motor.resistance_ohm`),
//! with the values the node runs with (the file, then the `-p` overrides), their ROS types
//! and descriptors, and rcl's answer to each request. [`serve`] puts the six servers on a
//! node; the node answers between its steps ([`crate::transport::DdsNode::answer_requests`]).
//!
//! Every parameter is read-only: the suite is checked bit for bit against the embedded run
//! (docs/ros.md), which holds one parameter set for the whole run, and the two run-time
//! inputs it has are topics (`/{side}/motor/voltage_cmd`, `/sim/command`). A set request is
//! answered with `successful = false` and the reason (restart with `-p KEY:=VALUE`).

use std::collections::BTreeMap;

use ornithopter_config::Config;
use ros2_client::dds::Server;
use ros2_client::parameters::raw::{
    Parameter, ParameterDescriptor, ParameterType, ParameterValue, SetParametersResult,
};
use ros2_client::rcl_interfaces as srv;
use ros2_client::Message;
use serde_norway::Value;

use crate::transport::{DdsNode, Responder, TransportError};

/// The shipped parameter file: its comments are the descriptions of the keys.
const PARAMETER_FILE: &str = include_str!("../../../../config/ornithopter.yaml");

/// `ListParameters.Request.DEPTH_RECURSIVE`.
pub const DEPTH_RECURSIVE: u64 = 0;

/// A parameter value that has no ROS parameter type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{name}`: {rule}")]
pub struct ParameterError {
    /// Dotted key.
    pub name: String,
    /// What is wrong.
    pub rule: String,
}

/// What the sections of the parameter file are (the `Config` fields' documentation).
fn section_title(section: &str) -> &'static str {
    match section {
        "sim" => "lock-step clock and run control",
        "flight" => "flight condition: speed, incidence, air",
        "kinematics" => "flapping kinematics of the mechanism",
        "drive" => "how the crank is driven",
        "motor" => "DC motor and gear (eq 1)",
        "linkage" => "link lengths of the 4-bar / 5-bar mechanism (eq 2-24)",
        "wing" => "wing geometry, mass and torsion (eq 56-66)",
        "aero" => "quasi-steady strip aerodynamics with stall (eq 42-50)",
        "body" => "rigid body (eq 25-37) and body drag",
        "tail" => "horizontal tail (eq 54-55)",
        _ => "ornithopter parameter",
    }
}

/// The unit a key's suffix names (docs/parameters.md: units are in the key names), longest
/// suffix first; `None` for dimensionless keys and choices.
pub fn unit_of(key: &str) -> Option<&'static str> {
    const UNITS: [(&str, &str); 20] = [
        ("_nms_per_rad", "N·m·s/rad"),
        ("_nm_per_a", "N·m/A"),
        ("_v_per_radps", "V/(rad/s)"),
        ("_v_per_rad", "V/rad"),
        ("_per_rad", "1/rad"),
        ("_kgpm3", "kg/m³"),
        ("_mps2", "m/s²"),
        ("_mps", "m/s"),
        ("_kgm2", "kg·m²"),
        ("_kgm", "kg·m"),
        ("_nm2", "N·m²"),
        ("_m2", "m²"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_s", "s"),
        ("_hz", "Hz"),
        ("_deg", "deg"),
        ("_v", "V"),
        ("_ohm", "Ω"),
        ("_h", "H"),
    ];
    UNITS
        .iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map(|&(_, unit)| unit)
}

/// The comment of every key of a parameter file (`step_s: 0.000125  # coupling step h, s`),
/// by dotted key below `ros__parameters` (`sim.step_s`).
pub fn key_comments(text: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    // (indentation, key) of the enclosing maps.
    let mut stack: Vec<(usize, String)> = Vec::new();
    for line in text.lines() {
        let body = line.trim_start();
        if body.is_empty() || body.starts_with('#') {
            continue;
        }
        let indent = line.len() - body.len();
        let Some((key, rest)) = body.split_once(':') else {
            continue;
        };
        while stack.last().is_some_and(|(i, _)| *i >= indent) {
            stack.pop();
        }
        let key = key.trim().to_string();
        let (value, comment) = match rest.split_once('#') {
            Some((v, c)) => (v.trim(), c.trim()),
            None => (rest.trim(), ""),
        };
        let path: Vec<&str> = stack
            .iter()
            .map(|(_, k)| k.as_str())
            .skip_while(|k| *k != "ros__parameters")
            .skip(1)
            .chain(std::iter::once(key.as_str()))
            .collect();
        if !comment.is_empty()
            && !value.is_empty()
            && stack.iter().any(|(_, k)| k == "ros__parameters")
        {
            out.insert(path.join("."), comment.to_string());
        }
        if value.is_empty() {
            stack.push((indent, key));
        }
    }
    out
}

/// A `ParameterValue` of type `NOT_SET`.
fn not_set() -> ParameterValue {
    ParameterValue {
        ptype: ParameterType::NOT_SET,
        boolean_value: false,
        int_value: 0,
        double_value: 0.0,
        string_value: String::new(),
        byte_array: Vec::new(),
        bool_array: Vec::new(),
        int_array: Vec::new(),
        double_array: Vec::new(),
        string_array: Vec::new(),
    }
}

/// The ROS parameter value of a YAML value of the config: bool, integer, double, string, or
/// an array of one of them.
pub fn ros_value(name: &str, v: &Value) -> Result<ParameterValue, ParameterError> {
    let bad = |rule: &str| ParameterError {
        name: name.to_string(),
        rule: rule.to_string(),
    };
    let mut p = not_set();
    match v {
        Value::Bool(b) => {
            p.ptype = ParameterType::BOOL;
            p.boolean_value = *b;
        }
        Value::Number(n) if n.is_f64() => {
            p.ptype = ParameterType::DOUBLE;
            p.double_value = n.as_f64().ok_or_else(|| bad("not a double"))?;
        }
        Value::Number(n) => {
            p.ptype = ParameterType::INTEGER;
            p.int_value = n
                .as_i64()
                .ok_or_else(|| bad("integer beyond the 64-bit signed range"))?;
        }
        Value::String(s) => {
            p.ptype = ParameterType::STRING;
            p.string_value = s.clone();
        }
        Value::Sequence(items) => {
            let elems = items
                .iter()
                .map(|i| ros_value(name, i))
                .collect::<Result<Vec<_>, _>>()?;
            match elems.first().map(|e| e.ptype) {
                Some(ParameterType::DOUBLE) => {
                    p.ptype = ParameterType::DOUBLE_ARRAY;
                    p.double_array = elems.iter().map(|e| e.double_value).collect();
                }
                Some(ParameterType::INTEGER) => {
                    p.ptype = ParameterType::INTEGER_ARRAY;
                    p.int_array = elems.iter().map(|e| e.int_value).collect();
                }
                Some(ParameterType::BOOL) => {
                    p.ptype = ParameterType::BOOL_ARRAY;
                    p.bool_array = elems.iter().map(|e| e.boolean_value).collect();
                }
                Some(ParameterType::STRING) => {
                    p.ptype = ParameterType::STRING_ARRAY;
                    p.string_array = elems.iter().map(|e| e.string_value.clone()).collect();
                }
                _ => {
                    return Err(bad(
                        "an array of bools, integers, doubles or strings expected",
                    ))
                }
            }
            if elems.iter().any(|e| e.ptype != elems[0].ptype) {
                return Err(bad("array elements of different types"));
            }
        }
        _ => return Err(bad("no ROS parameter type for this value")),
    }
    Ok(p)
}

/// One parameter: its value and descriptor.
#[derive(Debug, Clone)]
struct Entry {
    value: ParameterValue,
    descriptor: ParameterDescriptor,
}

/// A node's parameters and rcl's answers to the parameter service requests.
#[derive(Debug, Clone)]
pub struct ParameterTable {
    /// By name (sorted: `ros2 param list` prints them in this order).
    entries: BTreeMap<String, Entry>,
}

impl ParameterTable {
    /// The parameters of a node that reads `sections` of `cfg` (`["sim", "motor", ...]`),
    /// plus `use_sim_time`. Values are `cfg`'s (the parameter file with the overrides),
    /// descriptions the shipped file's comments with the section and unit.
    pub fn new(
        cfg: &Config,
        sections: &[&str],
        use_sim_time: bool,
    ) -> Result<Self, ParameterError> {
        let tree = serde_norway::to_value(cfg).map_err(|e| ParameterError {
            name: "(config)".into(),
            rule: e.to_string(),
        })?;
        let comments = key_comments(PARAMETER_FILE);
        let mut entries = BTreeMap::new();
        for &section in sections {
            let Some(Value::Mapping(keys)) = tree.get(section) else {
                return Err(ParameterError {
                    name: section.to_string(),
                    rule: "no such section of the parameter file".into(),
                });
            };
            for (key, v) in keys {
                let name = format!("{section}.{}", key.as_str().unwrap_or_default());
                let value = ros_value(&name, v)?;
                let mut description = section_title(section).to_string();
                if let Some(unit) = unit_of(&name) {
                    description.push_str(&format!("; unit {unit}"));
                }
                if let Some(c) = comments.get(&name) {
                    description.push_str(&format!("; {c}"));
                }
                entries.insert(name.clone(), Entry::new(name, value, description));
            }
        }
        let mut sim_time = not_set();
        sim_time.ptype = ParameterType::BOOL;
        sim_time.boolean_value = use_sim_time;
        entries.insert(
            "use_sim_time".into(),
            Entry::new(
                "use_sim_time".into(),
                sim_time,
                "stamps follow /clock (ROS time) instead of the system clock".into(),
            ),
        );
        Ok(Self { entries })
    }

    /// Every name, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.keys().map(String::as_str)
    }

    /// `ListParameters`: the names under any of `prefixes` (all when empty) at most `depth`
    /// separators below it (0 = any depth), and the prefixes of the names listed (rcl's
    /// rule: the name up to its last `.`).
    pub fn list(&self, req: &srv::ListParametersRequest) -> srv::ListParametersResult {
        let dots = |s: &str| s.matches('.').count() as u64;
        let within = |rest: &str| req.depth == DEPTH_RECURSIVE || dots(rest) < req.depth;
        let mut result = srv::ListParametersResult {
            names: Vec::new(),
            prefixes: Vec::new(),
        };
        for name in self.entries.keys() {
            let listed = if req.prefixes.is_empty() {
                within(name)
            } else {
                req.prefixes.iter().any(|p| {
                    name == p
                        || name
                            .strip_prefix(p.as_str())
                            .and_then(|r| r.strip_prefix('.'))
                            .is_some_and(within)
                })
            };
            if !listed {
                continue;
            }
            result.names.push(name.clone());
            if let Some((prefix, _)) = name.rsplit_once('.') {
                if !result.prefixes.iter().any(|p| p == prefix) {
                    result.prefixes.push(prefix.to_string());
                }
            }
        }
        result
    }

    /// `GetParameters`: the values in the order asked; none at all if a name is unknown
    /// (rclcpp's answer for a parameter that was never declared).
    pub fn get(&self, names: &[String]) -> Vec<ParameterValue> {
        names
            .iter()
            .map(|n| self.entries.get(n).map(|e| e.value.clone()))
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default()
    }

    /// `GetParameterTypes`: the type of each name, `NOT_SET` for an unknown one.
    pub fn types(&self, names: &[String]) -> Vec<u8> {
        names
            .iter()
            .map(|n| {
                self.entries
                    .get(n)
                    .map_or(ParameterType::NOT_SET, |e| e.value.ptype)
            })
            .collect()
    }

    /// `DescribeParameters`: the descriptors in the order asked; none if a name is unknown.
    pub fn describe(&self, names: &[String]) -> Vec<ParameterDescriptor> {
        names
            .iter()
            .map(|n| self.entries.get(n).map(|e| e.descriptor.clone()))
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default()
    }

    /// `SetParameters`: one refusal per parameter (every parameter is read-only).
    pub fn set(&self, params: &[Parameter]) -> Vec<SetParametersResult> {
        params.iter().map(|p| self.refuse(&p.name)).collect()
    }

    /// `SetParametersAtomically`: refused, with the reason of the first parameter.
    pub fn set_atomically(&self, params: &[Parameter]) -> SetParametersResult {
        match params.first() {
            Some(p) => self.refuse(&p.name),
            None => SetParametersResult {
                successful: true,
                reason: String::new(),
            },
        }
    }

    fn refuse(&self, name: &str) -> SetParametersResult {
        let reason = if self.entries.contains_key(name) {
            format!(
                "parameter `{name}` is read-only: fixed when the node starts (restart it with \
                 -p {name}:=VALUE; docs/ros.md, ROS graph conventions)"
            )
        } else {
            format!("parameter `{name}` is not declared by this node")
        };
        SetParametersResult {
            successful: false,
            reason,
        }
    }
}

impl Entry {
    fn new(name: String, value: ParameterValue, description: String) -> Self {
        let descriptor = ParameterDescriptor {
            r#type: value.ptype,
            name,
            description,
            additional_constraints: "read-only: fixed when the node starts".into(),
            read_only: true,
            dynamic_typing: false,
            floating_point_range: Vec::new(),
            integer_range: Vec::new(),
        };
        Self { value, descriptor }
    }
}

/// The six parameter servers of a node and its table.
struct ParameterServices {
    table: ParameterTable,
    list: Server<srv::ListParametersRequest, srv::ListParametersResponse>,
    get: Server<srv::GetParametersRequest, srv::GetParametersResponse>,
    types: Server<srv::GetParameterTypesRequest, srv::GetParameterTypesResponse>,
    describe: Server<srv::DescribeParametersRequest, srv::DescribeParametersResponse>,
    set: Server<srv::SetParametersRequest, srv::SetParametersResponse>,
    set_atomically: Server<srv::SetParametersRequest, srv::SetParametersAtomicallyResponse>,
}

/// Answers every pending request of `server` with `answer`; a request that does not decode
/// or a reply that cannot be written is logged and dropped (the client times out).
fn answer_all<Req, Resp>(
    node: &str,
    service: &str,
    server: &Server<Req, Resp>,
    answer: impl Fn(&Req) -> Resp,
) -> usize
where
    Req: Message + 'static,
    Resp: Message + 'static,
{
    let mut n = 0;
    loop {
        match server.receive_request() {
            Ok(Some((id, req))) => {
                n += 1;
                tracing::debug!(node, "{service}: request {id:?}");
                if let Err(e) = server.send_response(id, answer(&req)) {
                    tracing::warn!(node, "{service}: reply not sent: {e:?}");
                }
            }
            Ok(None) => return n,
            Err(e) => {
                tracing::warn!(node, "{service}: bad request: {e:?}");
                n += 1;
            }
        }
    }
}

impl Responder for ParameterServices {
    fn answer(&mut self, node: &str) -> usize {
        let t = &self.table;
        answer_all(node, "list_parameters", &self.list, |r| {
            srv::ListParametersResponse { result: t.list(r) }
        }) + answer_all(node, "get_parameters", &self.get, |r| {
            srv::GetParametersResponse {
                values: t.get(&r.names),
            }
        }) + answer_all(node, "get_parameter_types", &self.types, |r| {
            srv::GetParameterTypesResponse {
                values: t.types(&r.names),
            }
        }) + answer_all(node, "describe_parameters", &self.describe, |r| {
            srv::DescribeParametersResponse {
                values: t.describe(&r.names),
            }
        }) + answer_all(node, "set_parameters", &self.set, |r| {
            srv::SetParametersResponse {
                results: t.set(&r.parameter),
            }
        }) + answer_all(
            node,
            "set_parameters_atomically",
            &self.set_atomically,
            |r| srv::SetParametersAtomicallyResponse {
                result: t.set_atomically(&r.parameter),
            },
        )
    }
}

/// Puts rcl's six parameter services of `table` on `node` (`~/list_parameters`, ...).
pub fn serve(node: &mut DdsNode, table: ParameterTable) -> Result<(), TransportError> {
    const PKG: &str = "rcl_interfaces";
    let services = ParameterServices {
        list: node.server("~/list_parameters", (PKG, "ListParameters"))?,
        get: node.server("~/get_parameters", (PKG, "GetParameters"))?,
        types: node.server("~/get_parameter_types", (PKG, "GetParameterTypes"))?,
        describe: node.server("~/describe_parameters", (PKG, "DescribeParameters"))?,
        set: node.server("~/set_parameters", (PKG, "SetParameters"))?,
        set_atomically: node.server(
            "~/set_parameters_atomically",
            (PKG, "SetParametersAtomically"),
        )?,
        table,
    };
    node.add_responder(Box::new(services));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> ParameterTable {
        ParameterTable::new(&Config::default(), &["sim", "motor", "wing"], true).unwrap()
    }

    fn strings(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    /// Values and types are the config's, by the Rust type of each field: `sim.step_s` is a
    /// double 0.0005, `sim.max_cycles` an integer 40, `sim.coupling` the string `correct`,
    /// `wing.outer_chords_m` a double array of five; only the sections asked for appear.
    #[test]
    fn values_and_types_are_the_configs() {
        let t = table();
        let v = t.get(&strings(&[
            "sim.step_s",
            "sim.max_cycles",
            "sim.coupling",
            "wing.outer_chords_m",
            "use_sim_time",
        ]));
        assert_eq!(v.len(), 5);
        assert_eq!(
            (v[0].ptype, v[0].double_value),
            (ParameterType::DOUBLE, 0.0005)
        );
        assert_eq!((v[1].ptype, v[1].int_value), (ParameterType::INTEGER, 40));
        assert_eq!(
            (v[2].ptype, v[2].string_value.as_str()),
            (ParameterType::STRING, "correct")
        );
        assert_eq!(v[3].ptype, ParameterType::DOUBLE_ARRAY);
        assert_eq!(
            v[3].double_array,
            Config::default().wing.outer_chords_m.to_vec()
        );
        assert_eq!(
            (v[4].ptype, v[4].boolean_value),
            (ParameterType::BOOL, true)
        );
        assert!(t.names().all(|n| n == "use_sim_time"
            || n.starts_with("sim.")
            || n.starts_with("motor.")
            || n.starts_with("wing.")));
        assert_eq!(
            t.types(&strings(&["motor.gear_ratio", "body.mass_kg"])),
            [ParameterType::DOUBLE, ParameterType::NOT_SET]
        );
        // rclcpp answers no values at all when one name is not declared.
        assert!(t.get(&strings(&["sim.step_s", "body.mass_kg"])).is_empty());
    }

    /// rcl's list rule: all names without prefixes; with a prefix the names under it at most
    /// `depth` separators deeper; prefixes are the listed names up to their last `.`.
    #[test]
    fn list_follows_rcl() {
        let t = table();
        let all = t.list(&srv::ListParametersRequest {
            prefixes: vec![],
            depth: DEPTH_RECURSIVE,
        });
        assert_eq!(all.names.len(), t.names().count());
        assert_eq!(all.prefixes, strings(&["motor", "sim", "wing"]));
        let motor = t.list(&srv::ListParametersRequest {
            prefixes: strings(&["motor"]),
            depth: 1,
        });
        assert!(motor.names.contains(&"motor.gear_ratio".to_string()));
        assert!(motor.names.iter().all(|n| n.starts_with("motor.")));
        assert_eq!(motor.prefixes, strings(&["motor"]));
        // Depth 1 without prefixes: only names without a separator.
        let top = t.list(&srv::ListParametersRequest {
            prefixes: vec![],
            depth: 1,
        });
        assert_eq!(top.names, strings(&["use_sim_time"]));
        assert!(top.prefixes.is_empty());
    }

    /// Descriptors carry the name, type, a description with the unit and the file's comment,
    /// and read_only; every set is refused with a reason naming the parameter.
    #[test]
    fn descriptors_and_refused_sets() {
        let t = table();
        let d = t.describe(&strings(&["sim.step_s", "motor.resistance_ohm"]));
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].name, "sim.step_s");
        assert_eq!(d[0].r#type, ParameterType::DOUBLE);
        assert!(d.iter().all(|d| d.read_only && !d.dynamic_typing));
        assert!(
            d[0].description.contains("unit s") && d[0].description.contains("coupling step h"),
            "{}",
            d[0].description
        );
        assert!(
            d[1].description.contains("DC motor") && d[1].description.contains("Ω"),
            "{}",
            d[1].description
        );
        let p = Parameter {
            name: "sim.step_s".into(),
            value: not_set(),
        };
        let r = t.set(std::slice::from_ref(&p));
        assert_eq!(r.len(), 1);
        assert!(!r[0].successful && r[0].reason.contains("`sim.step_s` is read-only"));
        let r = t.set_atomically(&[Parameter {
            name: "nope".into(),
            ..p
        }]);
        assert!(!r.successful && r.reason.contains("not declared"));
    }

    /// The comments of the shipped file are found under their dotted keys, nested maps
    /// below `ros__parameters` followed by indentation; keys without a comment have none.
    #[test]
    fn comments_of_the_shipped_file() {
        let c = key_comments(PARAMETER_FILE);
        assert!(
            c["sim.step_s"].starts_with("coupling step h, s"),
            "{:?}",
            c.get("sim.step_s")
        );
        assert!(c["drive.mode"].contains("ideal | voltage | speed"));
        assert!(!c.contains_key("motor.resistance_ohm"));
        assert!(!c.contains_key("sim"));
        let text = "/**:\n  ros__parameters:\n    a:\n      b: 1 # one\n    c: 2  # two\n";
        let c = key_comments(text);
        assert_eq!(c["a.b"], "one");
        assert_eq!(c["c"], "two");
    }

    /// Units from the key suffixes, longest first (`_kgm2` is not `_m2`, `_v_per_rad` not
    /// `_per_rad`); choices and counts have none.
    #[test]
    fn units_from_suffixes() {
        assert_eq!(unit_of("motor.rotor_inertia_kgm2"), Some("kg·m²"));
        assert_eq!(unit_of("drive.speed_ki_v_per_rad"), Some("V/rad"));
        assert_eq!(unit_of("aero.lift_slope_per_rad"), Some("1/rad"));
        assert_eq!(unit_of("motor.inductance_h"), Some("H"));
        assert_eq!(unit_of("sim.max_cycles"), None);
        assert_eq!(unit_of("drive.mode"), None);
    }
}

//! ROS 2 interface type hashes, RIHS01 (REP-2011), computed from `.msg` definitions.
//!
//! Jazzy's rmw implementations put `typehash=RIHS01_<sha256 hex>;` into every endpoint's
//! USER_DATA and `ros2 topic info -v` shows it. The hash is the SHA-256 of one JSON text,
//! the type's *type description*, as `rosidl_generator_type_description` writes it:
//!
//! ```text
//! {"type_description": {"type_name": "pkg/msg/T", "fields": [F, ...]},
//!  "referenced_type_descriptions": [every nested type, recursively, sorted by name]}
//! F = {"name": "x", "type": {"type_id": N, "capacity": C, "string_capacity": S,
//!      "nested_type_name": "pkg/msg/U" or ""}}
//! ```
//!
//! with `", "` and `": "` as separators, no newlines and ASCII only (Python's
//! `json.dumps(..., separators=(', ', ': '))`); default values are left out of the hash,
//! constants are not fields. `type_id` is the `FieldType` constant of
//! `type_description_interfaces` (1 nested, 2..=22 the primitives and strings), plus 48
//! for a fixed array (`capacity` = its length), 96 for a bounded sequence (`capacity` = its
//! bound), 144 for an unbounded one. msgs/tests/type_hash.rs checks every hash against the
//! ones Jazzy's own generator computed for the same `.msg` files.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use sha2::{Digest, Sha256};

/// Why a type hash cannot be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TypeHashError {
    /// A `.msg` line that is neither a field, a constant, a comment nor blank.
    #[error("{type_name}: cannot parse line {line:?}: {why}")]
    Parse {
        /// `pkg/msg/Name` of the definition.
        type_name: String,
        /// The offending line.
        line: String,
        /// What is wrong.
        why: &'static str,
    },
    /// A nested type that has no definition in the registry.
    #[error("{type_name}: nested type {nested} is not defined")]
    Unknown {
        /// The type that uses it.
        type_name: String,
        /// The missing type.
        nested: String,
    },
}

/// One field of a type description.
#[derive(Debug, Clone, PartialEq, Eq)]
struct FieldType {
    type_id: u32,
    capacity: u64,
    string_capacity: u64,
    /// `pkg/msg/Name` of a nested type, else empty.
    nested: String,
}

/// `.msg` definitions by full type name (`pkg/msg/Name`), the unit of hashing.
#[derive(Debug, Clone, Default)]
pub struct TypeRegistry {
    /// type name -> fields (name, type) in order.
    types: BTreeMap<String, Vec<(String, FieldType)>>,
}

/// The `.msg` definitions of the standard types the suite's topics use (field lines as
/// ROS 2 Jazzy defines them; comments and constants do not enter the hash).
pub const STANDARD_DEFINITIONS: &[(&str, &str)] = &[
    ("builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec"),
    (
        "std_msgs/msg/Header",
        "builtin_interfaces/Time stamp\nstring frame_id",
    ),
    ("std_msgs/msg/Float64", "float64 data"),
    ("std_msgs/msg/String", "string data"),
    (
        "geometry_msgs/msg/Vector3",
        "float64 x\nfloat64 y\nfloat64 z",
    ),
    ("geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z"),
    (
        "geometry_msgs/msg/Quaternion",
        "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1",
    ),
    (
        "geometry_msgs/msg/Pose",
        "Point position\nQuaternion orientation",
    ),
    (
        "geometry_msgs/msg/PoseWithCovariance",
        "Pose pose\nfloat64[36] covariance",
    ),
    ("geometry_msgs/msg/Twist", "Vector3 linear\nVector3 angular"),
    (
        "geometry_msgs/msg/TwistWithCovariance",
        "Twist twist\nfloat64[36] covariance",
    ),
    ("geometry_msgs/msg/Wrench", "Vector3 force\nVector3 torque"),
    (
        "geometry_msgs/msg/WrenchStamped",
        "std_msgs/Header header\nWrench wrench",
    ),
    (
        "geometry_msgs/msg/Transform",
        "Vector3 translation\nQuaternion rotation",
    ),
    (
        "geometry_msgs/msg/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\nTransform transform",
    ),
    (
        "nav_msgs/msg/Odometry",
        "std_msgs/Header header\nstring child_frame_id\n\
         geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist",
    ),
    (
        "sensor_msgs/msg/JointState",
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n\
         float64[] effort",
    ),
    ("rosgraph_msgs/msg/Clock", "builtin_interfaces/Time clock"),
    (
        "tf2_msgs/msg/TFMessage",
        "geometry_msgs/TransformStamped[] transforms",
    ),
];

/// `ornithopter_msgs` as in this crate's `msg/` directory.
pub const ORNITHOPTER_DEFINITIONS: &[(&str, &str)] = &[
    (
        "ornithopter_msgs/msg/MotorState",
        include_str!("../msg/MotorState.msg"),
    ),
    (
        "ornithopter_msgs/msg/WingState",
        include_str!("../msg/WingState.msg"),
    ),
    (
        "ornithopter_msgs/msg/BodyState",
        include_str!("../msg/BodyState.msg"),
    ),
    (
        "ornithopter_msgs/msg/PerformanceMetrics",
        include_str!("../msg/PerformanceMetrics.msg"),
    ),
    (
        "ornithopter_msgs/msg/PowerFlow",
        include_str!("../msg/PowerFlow.msg"),
    ),
    (
        "ornithopter_msgs/msg/StepGrant",
        include_str!("../msg/StepGrant.msg"),
    ),
    (
        "ornithopter_msgs/msg/StepDone",
        include_str!("../msg/StepDone.msg"),
    ),
    (
        "ornithopter_msgs/msg/BondWindow",
        include_str!("../msg/BondWindow.msg"),
    ),
];

/// `FieldType` ids of the primitive and string types (`type_description_interfaces`).
fn primitive_id(name: &str) -> Option<u32> {
    Some(match name {
        "int8" => 2,
        // .msg `char` is IDL uint8, `byte` is IDL octet (rosidl_adapter).
        "uint8" | "char" => 3,
        "int16" => 4,
        "uint16" => 5,
        "int32" => 6,
        "uint32" => 7,
        "int64" => 8,
        "uint64" => 9,
        "float32" => 10,
        "float64" => 11,
        "bool" => 15,
        "byte" => 16,
        "string" => 17,
        "wstring" => 18,
        _ => return None,
    })
}

const NESTED: u32 = 1;
const BOUNDED_STRING: u32 = 21;
const BOUNDED_WSTRING: u32 = 22;
const ARRAY: u32 = 48;
const BOUNDED_SEQUENCE: u32 = 96;
const UNBOUNDED_SEQUENCE: u32 = 144;

impl TypeRegistry {
    /// The standard types and `ornithopter_msgs`.
    pub fn suite() -> Result<Self, TypeHashError> {
        let mut registry = Self::default();
        for (name, text) in STANDARD_DEFINITIONS.iter().chain(ORNITHOPTER_DEFINITIONS) {
            registry.add(name, text)?;
        }
        Ok(registry)
    }

    /// Adds the `.msg` text `text` of `type_name` (`pkg/msg/Name`). Nested types without a
    /// package resolve to `pkg`; `Header` alone is `std_msgs/msg/Header`, as in rosidl.
    pub fn add(&mut self, type_name: &str, text: &str) -> Result<(), TypeHashError> {
        let pkg = type_name.split('/').next().unwrap_or_default();
        let mut fields = Vec::new();
        for raw in text.lines() {
            let line = raw.split('#').next().unwrap_or_default().trim();
            if line.is_empty() {
                continue;
            }
            let error = |why| TypeHashError::Parse {
                type_name: type_name.to_string(),
                line: raw.to_string(),
                why,
            };
            let mut words = line.split_whitespace();
            let (Some(ty), Some(name)) = (words.next(), words.next()) else {
                return Err(error("expected `TYPE NAME`"));
            };
            if name.contains('=') || words.clone().next().is_some_and(|w| w.starts_with('=')) {
                continue; // a constant: not a field
            }
            fields.push((
                name.to_string(),
                field_type(pkg, ty).ok_or_else(|| error("unknown type"))?,
            ));
        }
        self.types.insert(type_name.to_string(), fields);
        Ok(())
    }

    /// Type names in the registry, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.types.keys().map(String::as_str)
    }

    /// The hashed JSON text of `type_name` (see the module doc).
    pub fn hashable_description(&self, type_name: &str) -> Result<String, TypeHashError> {
        let mut referenced = BTreeSet::new();
        let mut queue = vec![type_name.to_string()];
        while let Some(current) = queue.pop() {
            let fields = self.fields(&current, type_name)?;
            for (_, ty) in fields {
                if !ty.nested.is_empty() && referenced.insert(ty.nested.clone()) {
                    queue.push(ty.nested.clone());
                }
            }
        }
        let mut out = String::from("{\"type_description\": ");
        self.write_individual(&mut out, type_name)?;
        out.push_str(", \"referenced_type_descriptions\": [");
        for (i, name) in referenced.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.write_individual(&mut out, name)?;
        }
        out.push_str("]}");
        Ok(out)
    }

    /// `RIHS01_` + the lower-case hex SHA-256 of [`Self::hashable_description`].
    pub fn rihs01(&self, type_name: &str) -> Result<String, TypeHashError> {
        let digest = Sha256::digest(self.hashable_description(type_name)?.as_bytes());
        let mut out = String::from("RIHS01_");
        for byte in digest {
            let _ = write!(out, "{byte:02x}");
        }
        Ok(out)
    }

    fn fields(&self, name: &str, user: &str) -> Result<&[(String, FieldType)], TypeHashError> {
        self.types
            .get(name)
            .map(Vec::as_slice)
            .ok_or_else(|| TypeHashError::Unknown {
                type_name: user.to_string(),
                nested: name.to_string(),
            })
    }

    fn write_individual(&self, out: &mut String, name: &str) -> Result<(), TypeHashError> {
        let fields = self.fields(name, name)?;
        // Names are ROS identifiers ([A-Za-z0-9_/]): nothing to escape in JSON.
        let _ = write!(out, "{{\"type_name\": \"{name}\", \"fields\": [");
        for (i, (field, ty)) in fields.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            let _ = write!(
                out,
                "{{\"name\": \"{field}\", \"type\": {{\"type_id\": {}, \"capacity\": {}, \
                 \"string_capacity\": {}, \"nested_type_name\": \"{}\"}}}}",
                ty.type_id, ty.capacity, ty.string_capacity, ty.nested
            );
        }
        out.push_str("]}");
        Ok(())
    }
}

/// The field type of `.msg` type text `ty` (e.g. `float64[3]`, `string<=8[]`,
/// `std_msgs/Header`, `Wrench`) in package `pkg`.
fn field_type(pkg: &str, ty: &str) -> Option<FieldType> {
    let (base, suffix) = match ty.find('[') {
        Some(i) if ty.ends_with(']') => (&ty[..i], Some(&ty[i + 1..ty.len() - 1])),
        Some(_) => return None,
        None => (ty, None),
    };
    let (id_offset, capacity) = match suffix {
        None => (0, 0),
        Some("") => (UNBOUNDED_SEQUENCE, 0),
        Some(bound) => match bound.strip_prefix("<=") {
            Some(max) => (BOUNDED_SEQUENCE, max.parse().ok()?),
            None => (ARRAY, bound.parse().ok()?),
        },
    };
    let (type_id, string_capacity, nested) = if let Some(max) = base.strip_prefix("string<=") {
        (BOUNDED_STRING, max.parse().ok()?, String::new())
    } else if let Some(max) = base.strip_prefix("wstring<=") {
        (BOUNDED_WSTRING, max.parse().ok()?, String::new())
    } else if let Some(id) = primitive_id(base) {
        (id, 0, String::new())
    } else {
        let nested = match base.split_once('/') {
            Some((p, name)) => format!("{p}/msg/{name}"),
            None if base == "Header" => "std_msgs/msg/Header".to_string(),
            None => format!("{pkg}/msg/{base}"),
        };
        if !nested
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/')
        {
            return None;
        }
        (NESTED, 0, nested)
    };
    Some(FieldType {
        type_id: type_id + id_offset,
        capacity,
        string_capacity,
        nested,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The field type ids follow `type_description_interfaces/msg/FieldType`: a fixed array
    /// adds 48, a bounded sequence 96, an unbounded one 144; bounds go to `capacity`, string
    /// bounds to `string_capacity`.
    #[test]
    fn field_types_map_to_the_field_type_constants() {
        let t = |s| field_type("p", s).expect(s);
        assert_eq!(t("float64").type_id, 11);
        assert_eq!((t("float64[3]").type_id, t("float64[3]").capacity), (59, 3));
        assert_eq!((t("uint8[<=4]").type_id, t("uint8[<=4]").capacity), (99, 4));
        assert_eq!(t("string[]").type_id, 161);
        assert_eq!(
            (t("string<=8").type_id, t("string<=8").string_capacity),
            (21, 8)
        );
        assert_eq!(t("Foo").nested, "p/msg/Foo");
        assert_eq!(t("Header").nested, "std_msgs/msg/Header");
        assert_eq!(t("geometry_msgs/Vector3[]").type_id, 145);
        assert!(field_type("p", "float64[x]").is_none());
    }

    /// Constants, comments and default values are not part of the description.
    #[test]
    fn constants_and_defaults_do_not_change_the_hash() {
        let mut a = TypeRegistry::default();
        a.add("p/msg/A", "float64 x\n")
            .unwrap_or_else(|e| panic!("{e}"));
        let mut b = TypeRegistry::default();
        b.add(
            "p/msg/A",
            "# doc\nint32 LIMIT=3\nfloat64 x 1.5  # default\n",
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(a.rihs01("p/msg/A"), b.rihs01("p/msg/A"));
    }

    /// A nested type that is not defined is an error naming it.
    #[test]
    fn unknown_nested_type_is_named() {
        let mut r = TypeRegistry::default();
        r.add("p/msg/A", "Missing m")
            .unwrap_or_else(|e| panic!("{e}"));
        let err = r.rihs01("p/msg/A").expect_err("must fail");
        assert!(err.to_string().contains("p/msg/Missing"), "{err}");
    }
}

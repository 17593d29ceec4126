//! The Rust mirrors of `src/ros/` against the ROS interface files `msg/*.msg`.
//!
//! ros2-client puts a message on the wire as plain CDR of its serde form, in field
//! declaration order, and a ROS peer (rclpy, Cyclone, Fast DDS) reads it with the layout
//! its code generator derived from the `.msg` file. The two agree only if names, types,
//! array lengths and order are identical; these tests check each of those independently:
//! the declared `FIELDS` lists against the parsed files, the serde field order against
//! `FIELDS`, and the CDR bytes the Rust struct produces against a CDR reader driven only by
//! the parsed `.msg` file.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod support;

use std::collections::BTreeSet;
use std::fmt::Debug;
use std::path::Path;

use byteorder::{ByteOrder, LittleEndian};
use ornithopter_msgs::bonds;
use ornithopter_msgs::ros::builtin_interfaces::Time;
use ornithopter_msgs::ros::std_msgs::Header;
use ornithopter_msgs::ros::{msg, RosMessage, ORNITHOPTER_MSGS};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::{json, Value};
use support::{
    msg_dir, owned, parse_file, serde_order, short, CdrReader, Filler, ROS_HEADER, ROS_TIME,
};

/// Every file in `msg/` has a Rust mirror and vice versa, and `CMakeLists.txt` generates
/// each exactly once; `package.xml` declares what `rosidl_generate_interfaces` needs.
/// (A forgotten file would build a ROS package without the type, or a Rust type no ROS
/// peer can decode.)
#[test]
fn every_msg_file_is_mirrored_and_generated() {
    let on_disk: BTreeSet<String> = std::fs::read_dir(msg_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|f| f.ends_with(".msg"))
        .map(|f| f.trim_end_matches(".msg").to_string())
        .collect();
    let mirrored: BTreeSet<String> = ORNITHOPTER_MSGS
        .iter()
        .map(|(t, _)| short(t).to_string())
        .collect();
    assert_eq!(on_disk, mirrored);
    assert_eq!(
        mirrored.len(),
        ORNITHOPTER_MSGS.len(),
        "a type is listed twice"
    );

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cmake = std::fs::read_to_string(root.join("CMakeLists.txt")).unwrap();
    for name in &on_disk {
        let entry = format!("\"msg/{name}.msg\"");
        assert_eq!(
            cmake.matches(&entry).count(),
            1,
            "{entry} in CMakeLists.txt"
        );
    }
    for needle in [
        "project(ornithopter_msgs)",
        "rosidl_generate_interfaces(${PROJECT_NAME}",
        "DEPENDENCIES std_msgs builtin_interfaces",
        "ament_package()",
    ] {
        assert!(cmake.contains(needle), "CMakeLists.txt lacks {needle}");
    }
    let xml = std::fs::read_to_string(root.join("package.xml")).unwrap();
    for needle in [
        "<package format=\"3\">",
        "<name>ornithopter_msgs</name>",
        "<buildtool_depend>ament_cmake</buildtool_depend>",
        "<buildtool_depend>rosidl_default_generators</buildtool_depend>",
        "<depend>std_msgs</depend>",
        "<depend>builtin_interfaces</depend>",
        "<exec_depend>rosidl_default_runtime</exec_depend>",
        "<member_of_group>rosidl_interface_packages</member_of_group>",
        "<build_type>ament_cmake</build_type>",
    ] {
        assert!(xml.contains(needle), "package.xml lacks {needle}");
    }
}

/// Each struct's declared `FIELDS` equal its `.msg` file line by line: same names, types,
/// array lengths, order; and every message starts with `std_msgs/Header header`.
#[test]
fn declared_fields_equal_msg_files() {
    for (type_name, fields) in ORNITHOPTER_MSGS {
        let parsed = parse_file(type_name);
        assert_eq!(
            parsed.first(),
            Some(&("header".to_string(), "std_msgs/Header".to_string())),
            "{type_name} must start with std_msgs/Header header"
        );
        let declared = owned(fields);
        for (i, (p, d)) in parsed.iter().zip(&declared).enumerate() {
            assert_eq!(p, d, "{type_name}: field {i} differs (.msg vs Rust)");
        }
        assert_eq!(parsed.len(), declared.len(), "{type_name}: field count");
    }
    assert_eq!(<Header as RosMessage>::FIELDS, ROS_HEADER);
    assert_eq!(<Time as RosMessage>::FIELDS, ROS_TIME);
}

fn check_serde_order<T: RosMessage + Serialize + Default>() {
    let names: Vec<&str> = T::FIELDS.iter().map(|(n, _)| *n).collect();
    assert_eq!(serde_order(&T::default()), names, "{}", T::TYPE_NAME);
}

/// serde visits every struct's fields in exactly the `FIELDS` order (CDR has no field
/// names: the visit order is the wire order).
#[test]
fn serde_visits_fields_in_declared_order() {
    check_serde_order::<Time>();
    check_serde_order::<Header>();
    check_serde_order::<msg::MotorState>();
    check_serde_order::<msg::WingState>();
    check_serde_order::<msg::BodyState>();
    check_serde_order::<msg::PerformanceMetrics>();
    check_serde_order::<msg::PowerFlow>();
    check_serde_order::<msg::StepGrant>();
    check_serde_order::<msg::StepDone>();
    check_serde_order::<msg::BondWindow>();
}

fn check_cdr_layout<T>()
where
    T: RosMessage + Serialize + DeserializeOwned + PartialEq + Debug,
{
    let layout = parse_file(T::TYPE_NAME);
    let sample = Filler(0).object(&layout);
    let value: T = serde_json::from_value(sample.clone())
        .unwrap_or_else(|e| panic!("{}: sample does not fit the Rust struct: {e}", T::TYPE_NAME));
    let bytes = cdr_encoding::to_vec::<T, LittleEndian>(&value).unwrap();
    let mut reader = CdrReader {
        bytes: &bytes,
        pos: 0,
    };
    let decoded = reader.object(&layout);
    assert_eq!(
        decoded,
        sample,
        "{}: CDR bytes vs .msg layout",
        T::TYPE_NAME
    );
    assert_eq!(reader.pos, bytes.len(), "{}: trailing bytes", T::TYPE_NAME);
    let (back, used) = cdr_encoding::from_bytes::<T, LittleEndian>(&bytes).unwrap();
    assert_eq!(back, value, "{}: CDR round trip", T::TYPE_NAME);
    assert_eq!(used, bytes.len());
}

/// Each struct's CDR bytes, read back by a reader that knows only the `.msg` file, give the
/// value of every field at its place: sample values are all distinct, so a swapped,
/// missing, mistyped (f32 for float64, u32 for uint64) or mis-sized field changes the bytes
/// at the `.msg` offsets and fails. The CDR decoder then restores the struct exactly.
#[test]
fn cdr_bytes_follow_msg_layout() {
    check_cdr_layout::<msg::MotorState>();
    check_cdr_layout::<msg::WingState>();
    check_cdr_layout::<msg::BodyState>();
    check_cdr_layout::<msg::PerformanceMetrics>();
    check_cdr_layout::<msg::PowerFlow>();
    check_cdr_layout::<msg::StepGrant>();
    check_cdr_layout::<msg::StepDone>();
    check_cdr_layout::<msg::BondWindow>();
}

/// The header's wire size is fixed by the ROS definition: sec (4) + nanosec (4) +
/// frame_id length (4) + "base_link" + NUL (10) = 22 bytes, then a float64 is aligned to
/// offset 24. Checked on BodyState's first float, whose bytes must sit at 24..32.
#[test]
fn header_then_float_alignment() {
    let mut m = msg::BodyState::from(bonds::BodyState::default());
    m.tail_force_n[0] = 1.5;
    let bytes = cdr_encoding::to_vec::<_, LittleEndian>(&m).unwrap();
    assert_eq!(&bytes[12..22], b"base_link\0");
    assert_eq!(&bytes[22..24], &[0, 0]);
    assert_eq!(LittleEndian::read_f64(&bytes[24..32]), 1.5);
    // 22 header bytes + 2 padding + 12 float64 arrays elements + 3 float64 scalars.
    assert_eq!(bytes.len(), 24 + 8 * (12 + 3));
}

/// A bond struct with distinct values in every field (same shapes and types as its serde
/// form: f64, u32 or bool, scalars or arrays).
fn sample_bond<B: Serialize + DeserializeOwned + Default>(stamp_ns: i64) -> (B, Value) {
    fn kind(v: &Value) -> &'static str {
        match v {
            Value::Bool(_) => "bool",
            Value::Number(n) if n.is_u64() => "uint32",
            Value::Number(_) => "float64",
            other => panic!("unexpected bond field {other}"),
        }
    }
    let mut filler = Filler(100);
    let shape = serde_json::to_value(B::default()).unwrap();
    let mut map = serde_json::Map::new();
    for (name, v) in shape.as_object().unwrap() {
        let filled = match v {
            _ if name == "stamp_ns" => json!(stamp_ns),
            Value::Array(a) => Value::Array(a.iter().map(|e| filler.scalar(kind(e))).collect()),
            scalar => filler.scalar(kind(scalar)),
        };
        map.insert(name.clone(), filled);
    }
    let value = Value::Object(map);
    (serde_json::from_value(value.clone()).unwrap(), value)
}

/// 12 345 678.901 234 567 s: needs all of sec and nanosec.
const STAMP_NS: i64 = 12_345_678_901_234_567;

/// `m` (a message as JSON) holds every field of `bond` (as JSON) under the same name, the
/// bond's fields after `stamp_ns` are the message's fields after `header`, in order, and the
/// header is stamped [`STAMP_NS`] in `frame_id`.
fn check_same_fields<M: RosMessage>(
    bond_names: &[String],
    bond: &Value,
    m: &Value,
    frame_id: &str,
) {
    let msg_names: Vec<String> = M::FIELDS.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(
        bond_names,
        &msg_names[1..],
        "{}: bond vs message fields",
        M::TYPE_NAME
    );
    for name in bond_names {
        assert_eq!(m[name], bond[name], "{}.{name}", M::TYPE_NAME);
    }
    assert_eq!(
        m["header"],
        json!({"stamp": {"sec": 12_345_678, "nanosec": 901_234_567}, "frame_id": frame_id})
    );
}

fn check_bond_mirror<B, M>(frame_id: &str)
where
    B: Serialize + DeserializeOwned + Default + PartialEq + Debug + Copy,
    M: RosMessage + Serialize + From<B>,
    for<'a> B: From<&'a M>,
{
    let (bond, bond_json) = sample_bond::<B>(STAMP_NS);
    let bond_names = serde_order(&bond);
    assert_eq!(bond_names[0], "stamp_ns");
    let m = M::from(bond);
    let m_json = serde_json::to_value(&m).unwrap();
    check_same_fields::<M>(&bond_names[1..], &bond_json, &m_json, frame_id);
    assert_eq!(B::from(&m), bond, "{}: bond round trip", M::TYPE_NAME);
}

/// Bond → ROS message → bond is the identity (bit for bit: f64 copied, stamp split
/// exactly), every bond field lands in the message field of the same name and place, and
/// the header carries the stamp as sec/nanosec and the documented frame. Struct, mirror and
/// conversions are derived from one declaration (`src/messages.rs`): a generator that left
/// a field out or put it elsewhere fails here.
#[test]
fn bond_conversions_copy_every_field() {
    check_bond_mirror::<bonds::MotorState, msg::MotorState>("");
    check_bond_mirror::<bonds::WingState, msg::WingState>("");
    check_bond_mirror::<bonds::BodyState, msg::BodyState>(bonds::BODY_FRAME);
    check_bond_mirror::<bonds::PowerFlow, msg::PowerFlow>("");

    // CycleMetrics has no stamp: the message gets the closing step's.
    let (cycle, cycle_json) = sample_bond::<bonds::CycleMetrics>(0);
    let m = msg::PerformanceMetrics::from_bond(STAMP_NS, &cycle);
    let m_json = serde_json::to_value(&m).unwrap();
    let names = serde_order(&cycle);
    check_same_fields::<msg::PerformanceMetrics>(&names, &cycle_json, &m_json, "");
    assert_eq!(bonds::CycleMetrics::from(&m), cycle);
}

/// The DDS type names follow the ROS mapping `pkg/msg/T` → `pkg::msg::dds_::T_`.
#[test]
fn dds_type_names_follow_ros_mapping() {
    fn check<T: RosMessage>() {
        let mut parts = T::TYPE_NAME.split('/');
        let (pkg, kind, name) = (parts.next(), parts.next(), parts.next());
        let expect = format!(
            "{}::{}::dds_::{}_",
            pkg.unwrap(),
            kind.unwrap(),
            name.unwrap()
        );
        assert_eq!(T::DDS_TYPE_NAME, expect);
    }
    check::<Time>();
    check::<Header>();
    check::<msg::MotorState>();
    check::<msg::WingState>();
    check::<msg::BodyState>();
    check::<msg::PerformanceMetrics>();
    check::<msg::PowerFlow>();
    check::<msg::StepGrant>();
    check::<msg::StepDone>();
    check::<msg::BondWindow>();
}

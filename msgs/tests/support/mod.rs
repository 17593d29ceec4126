//! `.msg` layouts for the interface test: a parser of the ROS interface grammar, sample
//! values for every field, a CDR reader driven only by a layout, and serde's field order.
// Test support: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use byteorder::{ByteOrder, LittleEndian};
use serde::de::{IgnoredAny, MapAccess, Visitor};
use serde::Serialize;
use serde_json::{json, Value};

/// `std_msgs/msg/Header.msg` and `builtin_interfaces/msg/Time.msg` of ROS 2 Jazzy (their
/// field lines, comments removed): the definitions a ROS peer compiles in.
pub const ROS_HEADER: &[(&str, &str)] =
    &[("stamp", "builtin_interfaces/Time"), ("frame_id", "string")];
pub const ROS_TIME: &[(&str, &str)] = &[("sec", "int32"), ("nanosec", "uint32")];

pub fn msg_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("msg")
}

/// Short name of a ROS type name: `ornithopter_msgs/msg/MotorState` → `MotorState`.
pub fn short(type_name: &str) -> &str {
    type_name.rsplit('/').next().unwrap_or(type_name)
}

/// Field lines of a `.msg` file as `(name, type)`, in file order.
///
/// Grammar (ROS 2 interface definition): `#` starts a comment; a field line is
/// `TYPE NAME [DEFAULT]`; a constant line is `TYPE NAME=VALUE` (we define none, so one is an
/// error here). Names must match `[a-z][a-z0-9_]*` without `__` or a trailing `_`.
pub fn parse_msg(text: &str) -> Vec<(String, String)> {
    let mut fields = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        assert!(
            !line.contains('='),
            "line {}: constants are not expected: {raw}",
            n + 1
        );
        let mut words = line.split_whitespace();
        let ty = words.next().unwrap().to_string();
        let name = words
            .next()
            .unwrap_or_else(|| panic!("line {}: no field name", n + 1));
        assert!(
            words.next().is_none(),
            "line {}: default values are not expected",
            n + 1
        );
        let ok = name.starts_with(|c: char| c.is_ascii_lowercase())
            && name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
            && !name.contains("__")
            && !name.ends_with('_');
        assert!(ok, "line {}: `{name}` is not a valid ROS field name", n + 1);
        fields.push((name.to_string(), ty));
    }
    fields
}

pub fn parse_file(type_name: &str) -> Vec<(String, String)> {
    let path = msg_dir().join(format!("{}.msg", short(type_name)));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    parse_msg(&text)
}

/// Elements of a field: one, a fixed array `T[n]`, or an unbounded sequence `T[]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Count {
    /// A scalar or nested message.
    One,
    /// `T[n]`: n elements, no length on the wire.
    Fixed(usize),
    /// `T[]`: a u32 length on the wire, then the elements.
    Sequence,
}

/// Elements in the sample value of an unbounded sequence.
pub const SEQUENCE_SAMPLE_LEN: usize = 3;

/// Splits `float64[15]` into (`float64`, Fixed(15)) and `float64[]` into (`float64`, Sequence).
pub fn split_array(ty: &str) -> (&str, Count) {
    match ty.split_once('[') {
        None => (ty, Count::One),
        Some((base, "]")) => (base, Count::Sequence),
        Some((base, rest)) => {
            let len = rest
                .trim_end_matches(']')
                .parse()
                .expect("fixed array length");
            (base, Count::Fixed(len))
        }
    }
}

/// Field list of a nested type, as a ROS peer knows it.
pub fn nested(ty: &str) -> &'static [(&'static str, &'static str)] {
    match ty {
        "std_msgs/Header" => ROS_HEADER,
        "builtin_interfaces/Time" => ROS_TIME,
        other => panic!("unexpected nested type {other}"),
    }
}

pub fn owned(fields: &[(&str, &str)]) -> Vec<(String, String)> {
    fields
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect()
}

/// Collects the keys of a serialised struct in the order serde emits them.
pub struct KeyOrder(pub Vec<String>);

impl<'de> serde::Deserialize<'de> for KeyOrder {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = KeyOrder;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a struct")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<KeyOrder, A::Error> {
                let mut keys = Vec::new();
                while let Some(k) = map.next_key::<String>()? {
                    map.next_value::<IgnoredAny>()?;
                    keys.push(k);
                }
                Ok(KeyOrder(keys))
            }
        }
        d.deserialize_map(V)
    }
}

/// Field names in serde's serialisation order (serde_json writes them in visit order).
pub fn serde_order<T: Serialize>(value: &T) -> Vec<String> {
    let text = serde_json::to_string(value).unwrap();
    serde_json::from_str::<KeyOrder>(&text).unwrap().0
}

/// Distinct, exactly representable sample values for every field of a `.msg` layout.
pub struct Filler(pub u32);

impl Filler {
    pub fn next(&mut self) -> u32 {
        self.0 += 1;
        self.0
    }

    pub fn scalar(&mut self, ty: &str) -> Value {
        let k = self.next();
        match ty {
            // k + 1/8 with alternating sign: distinct and exact in f64 and in JSON.
            "float64" => {
                json!(if k.is_multiple_of(2) { 1.0 } else { -1.0 } * (f64::from(k) + 0.125))
            }
            "int32" => json!(-(k as i32) * 1000),
            "uint32" | "uint64" => json!(u64::from(k) * 1_000_003),
            "bool" => json!(k % 2 == 1),
            "string" => json!(format!("/node_{k}")),
            nested_ty => self.object(&owned(nested(nested_ty))),
        }
    }

    pub fn field(&mut self, ty: &str) -> Value {
        match split_array(ty) {
            (base, Count::One) => self.scalar(base),
            (base, Count::Fixed(n)) => Value::Array((0..n).map(|_| self.scalar(base)).collect()),
            (base, Count::Sequence) => Value::Array(
                (0..SEQUENCE_SAMPLE_LEN)
                    .map(|_| self.scalar(base))
                    .collect(),
            ),
        }
    }

    pub fn object(&mut self, fields: &[(String, String)]) -> Value {
        let mut map = serde_json::Map::new();
        for (name, ty) in fields {
            map.insert(name.clone(), self.field(ty));
        }
        Value::Object(map)
    }
}

/// An XCDR1 reader driven only by a `.msg` layout: primitives aligned to their size from
/// the start of the payload, strings as u32 length (NUL included) + bytes + NUL, fixed
/// arrays as their elements without a length, sequences as a u32 length then the elements,
/// nested messages inline.
pub struct CdrReader<'a> {
    /// The CDR payload (no encapsulation header).
    pub bytes: &'a [u8],
    /// Read position, bytes from the start of the payload.
    pub pos: usize,
}

impl CdrReader<'_> {
    pub fn take(&mut self, size: usize) -> &[u8] {
        self.pos = self.pos.div_ceil(size) * size;
        let s = &self.bytes[self.pos..self.pos + size];
        self.pos += size;
        s
    }

    pub fn scalar(&mut self, ty: &str) -> Value {
        match ty {
            "float64" => json!(LittleEndian::read_f64(self.take(8))),
            "int32" => json!(LittleEndian::read_i32(self.take(4))),
            "uint32" => json!(LittleEndian::read_u32(self.take(4))),
            "uint64" => json!(LittleEndian::read_u64(self.take(8))),
            "bool" => {
                let b = self.take(1)[0];
                assert!(b <= 1, "bool byte {b}");
                json!(b == 1)
            }
            "string" => {
                let len = LittleEndian::read_u32(self.take(4)) as usize;
                let s = &self.bytes[self.pos..self.pos + len];
                self.pos += len;
                assert_eq!(s.last(), Some(&0), "string must end in NUL");
                json!(std::str::from_utf8(&s[..len - 1]).unwrap())
            }
            nested_ty => self.object(&owned(nested(nested_ty))),
        }
    }

    pub fn object(&mut self, fields: &[(String, String)]) -> Value {
        let mut map = serde_json::Map::new();
        for (name, ty) in fields {
            let v = match split_array(ty) {
                (base, Count::One) => self.scalar(base),
                (base, Count::Fixed(n)) => {
                    Value::Array((0..n).map(|_| self.scalar(base)).collect())
                }
                (base, Count::Sequence) => {
                    let n = LittleEndian::read_u32(self.take(4)) as usize;
                    Value::Array((0..n).map(|_| self.scalar(base)).collect())
                }
            };
            map.insert(name.clone(), v);
        }
        Value::Object(map)
    }
}

"""ROS 2 message definitions the suite exchanges, for peers that have no ROS installed.

One registry, written once, used by every backend that needs it: the Cyclone DDS peer
builds its IDL dataclasses from it, the Fast DDS peer gets its IDL file from it, and
the tests build and read messages as plain dicts shaped by it.

- Standard types: their `.msg` field lines as ROS 2 Jazzy defines them (comments and
  constants dropped; field order and types are the wire format).
- `ornithopter_msgs`: parsed from `msgs/msg/*.msg` of this repository, so the peers
  always use exactly the files the Rust mirrors are checked against.

Wire mapping (ROS 2 rosidl → DDS): type `pkg/msg/T` is `pkg::msg::dds_::T_`, topic `/a/b`
is `rt/a/b`, `char` and `byte` are `uint8`, `T[N]` is an array, `T[]` a sequence,
`string<=N` a bounded string (sent like a string).
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass
from typing import Any

REPO = pathlib.Path(__file__).resolve().parents[2]
MSG_DIR = REPO / "msgs" / "msg"

PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string",
}

STANDARD = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "std_msgs/Float64": "float64 data",
    "std_msgs/String": "string data",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/Pose": "Point position\nQuaternion orientation",
    "geometry_msgs/PoseWithCovariance": "Pose pose\nfloat64[36] covariance",
    "geometry_msgs/Twist": "Vector3 linear\nVector3 angular",
    "geometry_msgs/TwistWithCovariance": "Twist twist\nfloat64[36] covariance",
    "geometry_msgs/Wrench": "Vector3 force\nVector3 torque",
    "geometry_msgs/WrenchStamped": "std_msgs/Header header\nWrench wrench",
    "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation",
    "geometry_msgs/TransformStamped":
        "std_msgs/Header header\nstring child_frame_id\nTransform transform",
    "nav_msgs/Odometry":
        "std_msgs/Header header\nstring child_frame_id\n"
        "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist",
    "sensor_msgs/JointState":
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
        "float64[] effort",
    "rosgraph_msgs/Clock": "builtin_interfaces/Time clock",
    "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms",
    "rcl_interfaces/Log":
        "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\n"
        "string function\nuint32 line",
    # The ROS graph (rmw_dds_common, Iron and newer: 16-byte gids).
    "rmw_dds_common/Gid": "char[16] data",
    "rmw_dds_common/NodeEntitiesInfo":
        "string<=256 node_namespace\nstring<=256 node_name\nGid[] reader_gid_seq\n"
        "Gid[] writer_gid_seq",
    "rmw_dds_common/ParticipantEntitiesInfo": "Gid gid\nNodeEntitiesInfo[] node_entities_info_seq",
}


@dataclass(frozen=True)
class Field:
    """One field of a message: `base` is a primitive or a `pkg/Name` type."""

    name: str
    base: str
    #: None = scalar, an int = fixed array of that length, -1 = unbounded sequence.
    array: int | None = None

    @property
    def primitive(self) -> bool:
        return self.base in PRIMITIVES


@dataclass(frozen=True)
class MsgSpec:
    """A message type: `pkg/Name` with its fields in wire order."""

    pkg: str
    name: str
    fields: tuple[Field, ...]

    @property
    def key(self) -> str:
        return f"{self.pkg}/{self.name}"

    @property
    def ros_name(self) -> str:
        """`pkg/msg/Name`, as rclpy and `ros2 topic` spell it."""
        return f"{self.pkg}/msg/{self.name}"

    @property
    def dds_name(self) -> str:
        """`pkg::msg::dds_::Name_`, the DDS type name every ROS 2 rmw uses."""
        return f"{self.pkg}::msg::dds_::{self.name}_"


def parse(pkg: str, name: str, text: str) -> MsgSpec:
    """Parses `.msg` text: `TYPE NAME` lines; comments, blank lines and constants skipped."""
    fields = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        ty, fname, *rest = line.split()
        if "=" in fname or (rest and rest[0].startswith("=")):
            continue  # a constant: not on the wire
        array = None
        if ty.endswith("]"):
            ty, dim = ty[:-1].split("[", 1)
            array = -1 if dim == "" or dim.startswith("<=") else int(dim)
        if ty.startswith("string<="):
            ty = "string"
        if ty not in PRIMITIVES and "/" not in ty:
            ty = f"{pkg}/{ty}"
        fields.append(Field(fname, ty, array))
    return MsgSpec(pkg, name, tuple(fields))


def _load() -> dict[str, MsgSpec]:
    specs = {}
    for key, text in STANDARD.items():
        pkg, name = key.split("/")
        specs[key] = parse(pkg, name, text)
    for path in sorted(MSG_DIR.glob("*.msg")):
        spec = parse("ornithopter_msgs", path.stem, path.read_text())
        specs[spec.key] = spec
    return specs


REGISTRY: dict[str, MsgSpec] = _load()


def spec(type_name: str) -> MsgSpec:
    """The spec of `pkg/msg/Name` or `pkg/Name`."""
    parts = type_name.split("/")
    key = f"{parts[0]}/{parts[-1]}"
    try:
        return REGISTRY[key]
    except KeyError:
        raise KeyError(f"unknown message type {type_name}; known: {sorted(REGISTRY)}") from None


def dependencies(type_name: str) -> list[MsgSpec]:
    """The type and every type it embeds, dependencies first (IDL declaration order)."""
    out: list[MsgSpec] = []

    def visit(s: MsgSpec) -> None:
        for f in s.fields:
            if not f.primitive:
                visit(spec(f.base))
        if s not in out:
            out.append(s)

    visit(spec(type_name))
    return out


def default_value(type_name: str) -> dict[str, Any]:
    """A message as a dict with every field zero/empty (what a ROS constructor gives)."""
    def field_default(f: Field) -> Any:
        if f.array == -1:
            return []
        one = _scalar_default(f.base) if f.primitive else default_value(f.base)
        if f.array is None:
            return one
        return [_scalar_default(f.base) if f.primitive else default_value(f.base)
                for _ in range(f.array)]

    return {f.name: field_default(f) for f in spec(type_name).fields}


def _scalar_default(base: str) -> Any:
    if base == "bool":
        return False
    if base == "string":
        return ""
    if base.startswith("float"):
        return 0.0
    return 0


def stamp_ns(msg: dict[str, Any]) -> int:
    """`header.stamp` (or a bare Time) of a message dict in integer ns."""
    t = msg["header"]["stamp"] if "header" in msg else msg
    return int(t["sec"]) * 1_000_000_000 + int(t["nanosec"])


def finite(values) -> bool:
    """All values finite (floats) — recursive over lists and dicts."""
    if isinstance(values, dict):
        return all(finite(v) for v in values.values())
    if isinstance(values, (list, tuple)):
        return all(finite(v) for v in values)
    if isinstance(values, float):
        return math.isfinite(values)
    return True


# -- IDL text (for fastddsgen) ----------------------------------------------------------

_IDL_PRIMITIVE = {
    "bool": "boolean", "byte": "uint8", "char": "uint8", "float32": "float",
    "float64": "double", "int8": "int8", "uint8": "uint8", "int16": "int16",
    "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64",
    "uint64": "uint64", "string": "string",
}


def idl(type_names: list[str]) -> str:
    """An OMG IDL 4 file declaring the given types and everything they embed, with the
    module nesting `pkg::msg::dds_` and the `_` suffix of the ROS 2 wire names."""
    ordered: list[MsgSpec] = []
    for t in type_names:
        for s in dependencies(t):
            if s not in ordered:
                ordered.append(s)
    lines = ["// Generated by tests/integration/interfaces.py from the ROS message definitions.",
             ""]
    for s in ordered:
        lines.append(f"module {s.pkg} {{ module msg {{ module dds_ {{")
        lines.append(f"  @final struct {s.name}_ {{")
        for f in s.fields:
            if f.primitive:
                ty = _IDL_PRIMITIVE[f.base]
            else:
                p, n = f.base.split("/")
                ty = f"{p}::msg::dds_::{n}_"
            if f.array == -1:
                lines.append(f"    sequence<{ty}> {f.name};")
            elif f.array is not None:
                lines.append(f"    {ty} {f.name}[{f.array}];")
            else:
                lines.append(f"    {ty} {f.name};")
        lines.append("  };")
        lines.append("}; }; };")
        lines.append("")
    return "\n".join(lines)

"""The peers' message definitions, checked without the node suite.

The Cyclone peer builds its IDL types from `interfaces.REGISTRY`; these tests pin that the
registry holds exactly the repository's `.msg` files and that Cyclone's encoding of them is
the plain-CDR (XCDR1) layout the Rust mirrors produce (msgs/tests/ros_interfaces.rs checks
the Rust side against the same files).
"""

from __future__ import annotations

import math
import struct

import pytest

from . import interfaces

# The Cyclone peer's own IDL types: nothing of them exists where cyclonedds is not installed
# (the rclpy environment, whose peer uses rosidl's generated classes; test_type_hashes checks
# those against the repository's definitions).
cyclone = pytest.importorskip("tests.integration.backends.cyclone",
                              reason="cyclonedds not installed: checks the Cyclone peer's "
                                     "IDL types only (the rclpy peer uses rosidl's)")

OURS = sorted(p.stem for p in interfaces.MSG_DIR.glob("*.msg"))


def test_registry_holds_every_msg_file_with_a_header_first():
    """Every `msgs/msg/*.msg` is in the registry under `ornithopter_msgs/`, starts with
    `std_msgs/Header header` and uses only primitives, fixed arrays, unbounded sequences
    (`BondWindow.values`) and known types."""
    assert OURS, "no .msg files found"
    for name in OURS:
        spec = interfaces.spec(f"ornithopter_msgs/msg/{name}")
        assert spec.fields[0] == interfaces.Field("header", "std_msgs/Header")
        for f in spec.fields:
            assert f.primitive or f.base in interfaces.REGISTRY, (name, f)
            assert f.array is None or f.array > 0 or f.array == -1, (name, f)


def _sample(type_name: str, counter: list[int]) -> dict:
    """Distinct values in every field; floats k + 0.1 need all 53 bits of a double."""
    out = {}
    for f in interfaces.spec(type_name).fields:
        def one():
            counter[0] += 1
            k = counter[0]
            if not f.primitive:
                return _sample(f.base, counter)
            return {"float64": k + 0.1, "bool": k % 2 == 1, "string": f"/node_{k}",
                    "int32": -k}.get(f.base, k)
        # A sequence gets three distinct elements (its length is on the wire too).
        count = 3 if f.array == -1 else f.array
        out[f.name] = [one() for _ in range(count)] if count else one()
    return out


@pytest.mark.parametrize("name", OURS)
def test_cyclone_round_trips_every_ornithopter_type(name):
    """Encode → decode through Cyclone's own XCDR1 (de)serialiser returns every field
    exactly (a wrong type in the registry, e.g. float32 for float64, would round values)."""
    type_name = f"ornithopter_msgs/msg/{name}"
    value = _sample(type_name, [0])
    cls = cyclone.idl_class(type_name)
    data = cyclone.to_idl(type_name, value).serialize(use_version_2=False)
    assert cyclone.from_idl(type_name, cls.deserialize(data)) == value


def test_cyclone_layout_matches_plain_cdr():
    """BodyState with frame `base_link`: 4-byte encapsulation (CDR little-endian, 00 01),
    then sec (4) + nanosec (4) + frame_id length (4) + "base_link\\0" (10) = 22 bytes, two
    padding bytes to align the first float64 to 24, then 12 array elements and 3 scalars of
    8 bytes: the same bytes the Rust mirror's CDR encoder writes (its test
    header_then_float_alignment)."""
    value = interfaces.default_value("ornithopter_msgs/msg/BodyState")
    value["header"]["frame_id"] = "base_link"
    value["tail_force_n"][0] = 1.5
    value["external_work_j"] = -math.pi
    data = cyclone.to_idl("ornithopter_msgs/msg/BodyState", value).serialize(
        use_version_2=False)
    assert data[:4] == b"\x00\x01\x00\x00"
    body = data[4:]
    assert body[12:22] == b"base_link\x00"
    assert struct.unpack_from("<d", body, 24)[0] == 1.5
    assert len(body) == 24 + 8 * (12 + 3)
    assert struct.unpack_from("<d", body, len(body) - 8)[0] == -math.pi


def test_idl_names_follow_the_ros_mapping():
    """The Fast DDS IDL nests `pkg::msg::dds_` and suffixes `_`, as every ROS 2 rmw names
    its DDS types, and declares dependencies before use."""
    text = interfaces.idl(["geometry_msgs/msg/WrenchStamped"])
    assert text.index("struct Time_") < text.index("struct Header_") < text.index(
        "struct WrenchStamped_")
    assert "module geometry_msgs { module msg { module dds_ {" in text
    assert "std_msgs::msg::dds_::Header_ header;" in text
    assert cyclone.dds_topic("/left/wing/wrench") == "rt/left/wing/wrench"
    assert cyclone.idl_class("geometry_msgs/msg/WrenchStamped").__name__ == "WrenchStamped_"

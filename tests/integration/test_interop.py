"""The node suite seen and commanded by an independent ROS 2 / DDS peer.

One suite, two backends (`--backend cyclone`, the CI default, or `--backend rclpy`): every
assertion goes through the `Peer` interface only, with the standard ROS topic names and
types a Jazzy user would use (`ros2 topic echo /left/wing/wrench`, `ros2 topic pub
/left/motor/voltage_cmd std_msgs/msg/Float64 ...`, `ros2 node list`).

The suite runs in voltage drive (so the voltage command has an effect) at real time
(`sim.realtime_factor` 1) with a 1 ms step and exchange step, long enough for the whole
module.
"""

from __future__ import annotations

import math
import re
import signal
import time

import pytest

from . import checks
from .interfaces import REPO, finite, stamp_ns
from .suite import NODES

STEP_NS = 1_000_000
SUPPLY_LIMIT_V = 11.1
START_V = 7.4
SUITE_PARAMS = {
    "drive.mode": "voltage",
    "drive.voltage_v": START_V,
    "drive.supply_limit_v": SUPPLY_LIMIT_V,
    "sim.step_s": STEP_NS / 1e9,
    # Bonds exchanged every step, so the standard topics carry every step (at a longer
    # exchange step they carry one sample per exchange step: docs/coupling.md).
    "sim.exchange_step_s": STEP_NS / 1e9,
    "sim.realtime_factor": 1.0,
    "sim.duration_s": 3600.0,
    "use_sim_time": True,  # as the launch file starts the nodes
}
#: This module also runs against the compose suite (`--suite external`), which
#: tests/docker/compose.ci.yaml starts with exactly these `SUITE_PARAMS`.
EXTERNAL_SUITE = True
#: Longest wait for the suite to come up (start-up, discovery, first steps), s.
STARTUP_S = 60.0
#: Longest wait for a stream to cover a sim-time window once running, s (at real time a
#: window of w s takes w s; the margin absorbs a loaded machine).
STREAM_S = 30.0

WRENCH = "geometry_msgs/msg/WrenchStamped"
MOTOR_STATE = "ornithopter_msgs/msg/MotorState"
FLOAT64 = "std_msgs/msg/Float64"

#: Set once a voltage command was sent: the wings are no longer mirror images after it.
_commanded: list[float] = []


def _publish_voltage(peer, side: str, volts: float) -> None:
    _commanded.append(volts)
    peer.publish(f"/{side}/motor/voltage_cmd", FLOAT64, {"data": volts})


#: A topic each node publishes (docs/ros.md), to tell a node the graph lacks from one that
#: is not there at all.
OWN_TOPIC = {
    "/left/motor": "/left/wing/joint_states", "/right/motor": "/right/wing/joint_states",
    "/left/wing": "/left/wing/wrench", "/right/wing": "/right/wing/wrench",
    "/body": "/body/odom", "/aggregator": "/performance", "/sim_clock": "/clock",
}
#: What rmw reports as the node of an endpoint whose node it has no `ros_discovery_info` for.
UNKNOWN_NODE = "_CREATED_BY_BARE_DDS_APP_/_CREATED_BY_BARE_DDS_APP_"


def _missing_from_graph(peer, missing: set[str]) -> None:
    """Fails unless every node in `missing` is a known gap of the rclpy (Fast DDS) graph: its
    publisher matched (the peer lists it, under rmw's unknown-node name) but the graph never
    applied the node's `ros_discovery_info` sample (docs/ros.md, ROS graph conventions); then
    the test is reported as an expected failure naming the nodes."""
    if peer.name != "rclpy":
        return
    for node in sorted(missing):
        endpoints = peer.topic_endpoints(OWN_TOPIC[node], timeout=5.0)
        owners = {n for kind, n, _ in endpoints if kind == "pub"}
        assert UNKNOWN_NODE in owners, f"{node}: not in the graph and no publisher of " \
            f"{OWN_TOPIC[node]} without a node: {endpoints}"
    pytest.xfail(f"Fast DDS graph lacks {sorted(missing)}: their endpoints matched, their "
                 "ros_discovery_info samples were not applied")


def test_every_node_is_in_the_ros_graph(suite, peer):
    """`ros2 node list` sees each node under its documented name: every node process is its
    own participant and announces its node in `ros_discovery_info`."""
    expected = {fqn for _, _, fqn in NODES}
    seen = peer.node_names(timeout=STARTUP_S, expect=expected)
    assert not suite.dead(), suite.all_logs()
    if not expected <= seen:
        _missing_from_graph(peer, expected - seen)
    assert expected <= seen, f"missing {sorted(expected - seen)}; seen {sorted(seen)}"


#: Per node, endpoints `ros2 node info` must list: (pub | sub, topic, type) as docs/ros.md
#: documents them (the standard topics and the aggregator's outputs).
NODE_INFO = {
    **{f"/{side}/motor": {
        ("pub", f"/{side}/wing/joint_states", "sensor_msgs/msg/JointState"),
        ("pub", "/tf", "tf2_msgs/msg/TFMessage"),
        ("sub", f"/{side}/motor/voltage_cmd", "std_msgs/msg/Float64"),
    } for side in ("left", "right")},
    **{f"/{side}/wing": {
        ("pub", f"/{side}/wing/wrench", WRENCH),
    } for side in ("left", "right")},
    "/body": {
        ("pub", "/body/odom", "nav_msgs/msg/Odometry"),
        ("pub", "/tf", "tf2_msgs/msg/TFMessage"),
    },
    "/aggregator": {
        ("pub", "/performance", "ornithopter_msgs/msg/PerformanceMetrics"),
        ("pub", "/power_flow", "ornithopter_msgs/msg/PowerFlow"),
    },
    "/sim_clock": {
        ("pub", "/clock", "rosgraph_msgs/msg/Clock"),
        ("pub", "/sim/status", "std_msgs/msg/String"),
        ("sub", "/sim/command", "std_msgs/msg/String"),
    },
}


def _graph_queries(peer):
    try:
        peer.node_endpoints("/sim_clock", timeout=0.0)
    except NotImplementedError as e:
        pytest.skip(f"{e}: `ros2 node info` queries run with --backend rclpy")


def test_node_info_lists_the_documented_topics(suite, peer):
    """`ros2 node info /left/motor` (rclpy's get_publisher/subscriber_names_and_types_by_node,
    which map `ros_discovery_info` to the DDS endpoints): every node lists the publishers and
    subscriptions docs/ros.md gives it, with their ROS type names."""
    _graph_queries(peer)
    absent = set()
    for node, expected in NODE_INFO.items():
        seen = peer.node_endpoints(node, timeout=STARTUP_S, expect=expected)
        if not seen:
            absent.add(node)
            continue
        assert expected <= seen, f"{node}: missing {sorted(expected - seen)}; seen {sorted(seen)}"
    if absent:
        _missing_from_graph(peer, absent)
    assert not absent, f"not in the graph: {sorted(absent)}"


def _jazzy_hash(type_name: str) -> str:
    """The RIHS01 hash of `type_name` that Jazzy's generator computes
    (msgs/tests/type_hashes.txt, checked by tests/integration/test_type_hashes.py)."""
    for line in (REPO / "msgs" / "tests" / "type_hashes.txt").read_text().splitlines():
        if line.startswith(type_name + " "):
            return line.split(" ", 1)[1]
    raise KeyError(type_name)


def test_type_hashes_on_the_wire(suite, peer):
    """`ros2 topic info -v /left/wing/wrench`: the rclpy peer's own reader announces the
    RIHS01 hash of geometry_msgs/msg/WrenchStamped that msgs/src/type_hash.rs computes (both
    are Jazzy's); the suite's writer announces none (`INVALID`): RustDDS 0.15.1 sends an empty
    USER_DATA for every local endpoint and has no way to set it (docs/ros.md, Type hashes).
    Matching does not need the hash: the reader gets the wrench. The suite's readers announce
    none either: `/left/wing/effort_window` (a bond window) is read by `/body`."""
    _graph_queries(peer)
    with checks.subscribed(peer, "/left/wing/wrench", WRENCH, depth=10) as buf:
        endpoints = peer.topic_endpoints("/left/wing/wrench", timeout=STARTUP_S,
                                         expect_nodes=["/left/wing"])
        buf.wait_for(timeout=STARTUP_S, what="at all")
    bond = peer.topic_endpoints("/left/wing/effort_window", timeout=STARTUP_S,
                                expect_nodes=["/left/wing", "/body"])
    expected = _jazzy_hash(WRENCH)
    # The suite's writer and reader, under their node names (or rmw's unknown-node name
    # where the graph lacks the node, see test_every_node_is_in_the_ros_graph).
    writer = {kind: h for kind, node, h in endpoints
              if node in ("/left/wing", UNKNOWN_NODE)}
    reader = {kind: h for kind, node, h in bond if node in ("/body", UNKNOWN_NODE)}
    assert writer.get("pub") == "INVALID", endpoints
    assert reader.get("sub") == "INVALID", bond
    ours = {(kind, node): h for kind, node, h in endpoints}
    peers = [h for (kind, node), h in ours.items()
             if kind == "sub" and node.rsplit("/", 1)[-1].startswith("ornithopter_test_peer_")]
    assert peers == [expected], endpoints


#: The sections of the parameter file each node reads (nodes/ros/src/roster.rs,
#: `Binary::parameter_sections`): what it serves besides `use_sim_time`.
PARAMETER_SECTIONS = {
    **{f"/{side}/motor": ("sim", "kinematics", "drive", "motor", "linkage", "wing")
       for side in ("left", "right")},
    **{f"/{side}/wing": ("sim", "flight", "kinematics", "wing", "aero")
       for side in ("left", "right")},
    "/body": ("sim", "flight", "body", "tail"),
    "/aggregator": ("sim", "motor"),
    "/sim_clock": ("sim",),
}
#: rcl_interfaces/msg/ParameterType of a Python value of the parameter file.
PARAMETER_TYPE = {bool: 1, int: 2, float: 3, str: 4}
DOUBLE_ARRAY = 8
#: Longest wait for one parameter service call (the server's discovery of a new client
#: included), s.
SERVICE_S = 20.0


def _expected_parameters(node: str) -> dict:
    """The parameters `node` runs with, by dotted key: the shipped parameter file's `/**`
    entry (sections of the node) with `SUITE_PARAMS` over it, and `use_sim_time`."""
    import yaml

    from .suite import PARAMS_FILE

    tree = yaml.safe_load(PARAMS_FILE.read_text())["/**"]["ros__parameters"]
    out = {f"{section}.{key}": value for section in PARAMETER_SECTIONS[node]
           for key, value in tree[section].items()}
    out["use_sim_time"] = False
    out.update({k: v for k, v in SUITE_PARAMS.items() if k in out})
    return out


def _ros_value(v: dict):
    """The Python value of an rcl_interfaces/msg/ParameterValue dict, by its type."""
    field = {1: "bool_value", 2: "integer_value", 3: "double_value", 4: "string_value",
             DOUBLE_ARRAY: "double_array_value"}[v["type"]]
    return v[field]


def _type_of(value) -> int:
    if isinstance(value, list):
        assert all(isinstance(x, float) for x in value), value
        return DOUBLE_ARRAY
    return PARAMETER_TYPE[type(value)]


def _call(peer, node: str, service: str, request: dict, timeout: float = SERVICE_S) -> dict:
    try:
        return peer.call_service(f"{node}/{service}", f"rcl_interfaces/srv/{_SRV[service]}",
                                 request, timeout=timeout)
    except NotImplementedError as e:
        pytest.skip(f"{e} (the request/reply mapping of an rmw): parameter services are "
                    "queried with --backend rclpy")


_SRV = {"list_parameters": "ListParameters", "get_parameters": "GetParameters",
        "get_parameter_types": "GetParameterTypes",
        "describe_parameters": "DescribeParameters", "set_parameters": "SetParameters",
        "set_parameters_atomically": "SetParametersAtomically"}


#: Names per get/describe request in the tests: the reply stays one RTPS DATA submessage
#: (below about 1.3 kB). Larger replies are sent as DATA_FRAG, which RustDDS 0.15.1 writes
#: with a stray byte before the inline QoS that carries the reply's related sample
#: identity, so a Fast DDS client drops them (docs/ros.md, ROS graph conventions).
CHUNK = 8
#: Descriptors per describe request (each carries its description: up to about 250 bytes).
DESCRIBE_CHUNK = 4


def _chunks(names: list[str], n: int = CHUNK):
    for i in range(0, len(names), n):
        yield names[i:i + n]


@pytest.mark.parametrize("node", [fqn for _, _, fqn in NODES])
def test_parameters_list_get_and_describe(suite, peer, node):
    """`ros2 param list NODE`, `ros2 param get`, `ros2 param describe` (rcl_interfaces
    services `NODE/list_parameters`, ...): the node lists exactly the parameters of the
    sections it reads plus `use_sim_time`, section by section (prefix `motor`, depth 1),
    with the dotted names of the parameter file; each value equals the file's (with this
    module's `-p` overrides) and has the ROS type of the file's YAML value (a YAML float is
    a double, an integer an integer, a list of floats a double array); an unknown name has
    type NOT_SET; each descriptor names the parameter, has that type, a description, and
    is read-only."""
    expected = _expected_parameters(node)
    listed = set()
    for section in PARAMETER_SECTIONS[node]:
        r = _call(peer, node, "list_parameters", {"prefixes": [section], "depth": 1})["result"]
        assert r["prefixes"] == [section], r
        listed |= set(r["names"])
    top = _call(peer, node, "list_parameters", {"prefixes": [], "depth": 1})["result"]
    assert top == {"names": ["use_sim_time"], "prefixes": []}, top
    assert sorted(listed | set(top["names"])) == sorted(expected)
    for names in _chunks(sorted(expected)):
        values = _call(peer, node, "get_parameters", {"names": names})["values"]
        assert len(values) == len(names)
        for name, v in zip(names, values):
            assert v["type"] == _type_of(expected[name]), (name, v)
            assert _ros_value(v) == expected[name], name
        types = _call(peer, node, "get_parameter_types", {"names": names + ["no.such"]})
        assert types["types"] == [_type_of(expected[n]) for n in names] + [0]
    for names in _chunks(sorted(expected), DESCRIBE_CHUNK):
        described = _call(peer, node, "describe_parameters", {"names": names})["descriptors"]
        assert [d["name"] for d in described] == names
        for d in described:
            assert d["type"] == _type_of(expected[d["name"]]), d
            assert d["read_only"] and d["description"], d
    (step,) = _call(peer, node, "describe_parameters", {"names": ["sim.step_s"]})["descriptors"]
    assert "unit s" in step["description"] and "coupling step h" in step["description"], step


#: Nodes whose whole parameter list is one reply too large for a DATA submessage (see
#: CHUNK): `ros2 param list` of them loses the reply to the RustDDS DATA_FRAG defect.
LIST_TOO_LARGE = {"/left/motor", "/right/motor", "/left/wing", "/right/wing"}


@pytest.mark.parametrize("node", [fqn for _, _, fqn in NODES])
def test_ros2_param_list_in_one_request(suite, peer, node):
    """`ros2 param list NODE` asks for every name at once (no prefix, depth 0). The nodes
    whose list fits one DATA submessage answer it with every parameter; for the others the
    reply is sent fragmented and a Fast DDS client drops it (known defect, docs/ros.md):
    reported as an expected failure naming the node; an answer must be complete."""
    expected = _expected_parameters(node)
    # The server is there and answers a small request (the client is discovered).
    _call(peer, node, "list_parameters", {"prefixes": ["sim"], "depth": 1})
    try:
        r = _call(peer, node, "list_parameters", {"prefixes": [], "depth": 0},
                  timeout=8.0 if node in LIST_TOO_LARGE else SERVICE_S)["result"]
    except AssertionError as e:
        if node in LIST_TOO_LARGE and "no response" in str(e):
            pytest.xfail(f"{node}: fragmented reply dropped by the Fast DDS client ({e})")
        raise
    assert sorted(r["names"]) == sorted(expected)
    assert sorted(r["prefixes"]) == sorted(PARAMETER_SECTIONS[node])


def test_setting_a_parameter_is_refused_with_the_reason(suite, peer):
    """`ros2 param set /left/motor motor.resistance_ohm 3.0`: every parameter is fixed when
    the node starts (docs/ros.md), so the node answers `successful: false` with a reason
    naming the parameter, one result per parameter (SetParameters) or one for all
    (SetParametersAtomically), and the value stays the file's."""
    node, name = "/left/motor", "motor.resistance_ohm"
    before = _expected_parameters(node)[name]
    new = {"name": name, "value": {"type": 3, "double_value": 2 * before}}
    undeclared = {"name": "motor.no_such_key", "value": {"type": 3, "double_value": 1.0}}
    results = _call(peer, node, "set_parameters", {"parameters": [new, undeclared]})["results"]
    assert [r["successful"] for r in results] == [False, False], results
    assert f"`{name}` is read-only" in results[0]["reason"], results
    assert "not declared" in results[1]["reason"], results
    result = _call(peer, node, "set_parameters_atomically", {"parameters": [new]})["result"]
    assert not result["successful"] and "read-only" in result["reason"], result
    (value,) = _call(peer, node, "get_parameters", {"names": [name]})["values"]
    assert value["double_value"] == before


def test_wing_wrench_is_physical_and_mirrored(suite, peer):
    """`/left/wing/wrench` as `geometry_msgs/WrenchStamped`: frame `base_link`, finite, stamps
    integer multiples of the coupling step in strict sequence (reliable reader: no gap), and
    magnitudes of a 20 g wing flapping at a few Hz: its inertial load m·ω²·A·r is ~2 N and the
    aerodynamic load ½ρV²S·CL ~1 N, so |F| < 20 N and |M| < 5 N·m, and not identically zero.

    Mirror symmetry: both wings have the same parameters and voltage, the body is fixed, so
    the right half-wing is the mirror image of the left about the body x-z plane. A force
    (polar vector) mirrors to (Fx, -Fy, Fz), a moment r×F (axial vector) to (-Mx, My, -Mz),
    at every common stamp."""
    with checks.subscribed(peer, "/left/wing/wrench", WRENCH, depth=5000) as left, \
            checks.subscribed(peer, "/right/wing/wrench", WRENCH, depth=5000) as right:
        _check_wrenches(left, right)


def _check_wrenches(left, right) -> None:
    first = checks.wait_until_stamp(left, 0, STARTUP_S)
    t0 = stamp_ns(first)
    span = 500 * STEP_NS  # 0.5 s: more than two flapping cycles
    msgs = checks.window(left, t0, t0 + span, STREAM_S)
    assert len(msgs) == span // STEP_NS, "reliable reader missed samples"
    stamps = [stamp_ns(m) for m in msgs]
    assert all(s % STEP_NS == 0 for s in stamps), "stamps are not step times k*h"
    assert all(b - a == STEP_NS for a, b in zip(stamps, stamps[1:])), "stamps not in sequence"
    forces = [checks.norm(m["wrench"]["force"]) for m in msgs]
    torques = [checks.norm(m["wrench"]["torque"]) for m in msgs]
    for m in msgs:
        assert m["header"]["frame_id"] == "base_link"
        assert finite(m["wrench"]), m
    assert max(forces) < 20.0 and max(torques) < 5.0, (max(forces), max(torques))
    assert max(forces) > 0.05, "the flapping wing exerts no force"

    if _commanded:
        pytest.skip("a voltage command was sent before: wings no longer symmetric")
    checks.wait_until_stamp(right, t0 + span, STREAM_S)
    by_stamp = {stamp_ns(m): m["wrench"] for m in right.messages()}
    common = [m for m in msgs if stamp_ns(m) in by_stamp]
    assert len(common) >= len(msgs) // 2, "left and right streams share too few stamps"
    for m in common:
        lf, lt = m["wrench"]["force"], m["wrench"]["torque"]
        r = by_stamp[stamp_ns(m)]
        rf, rt = r["force"], r["torque"]
        mirrored = [(lf["x"], rf["x"]), (lf["y"], -rf["y"]), (lf["z"], rf["z"]),
                    (lt["x"], -rt["x"]), (lt["y"], rt["y"]), (lt["z"], -rt["z"])]
        for a, b in mirrored:
            assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12), (stamp_ns(m), m, r)


def test_best_effort_echo_receives_the_wrench(suite, peer):
    """`ros2 topic echo --qos-reliability best_effort /left/wing/wrench` works too: the
    suite's reliable writers match best-effort readers."""
    with checks.subscribed(peer, "/left/wing/wrench", WRENCH, reliable=False,
                           depth=100) as buf:
        msgs = buf.wait_count(20, timeout=STARTUP_S)
    assert all(m["header"]["frame_id"] == "base_link" for m in msgs)
    stamps = [stamp_ns(m) for m in msgs]
    assert stamps == sorted(set(stamps)), "best-effort samples out of order or repeated"


def test_tf_carries_the_wing_joint_angles(suite, peer):
    """`/tf` (`tf2_msgs/TFMessage`) holds `base_link -> {side}_inner -> {side}_outer`, each a
    unit quaternion about the body x axis whose angle is the hinge angle of the flow bond at
    the same step: |2·atan2(qx, qw)| = |γ1| (inner) and |γ2| (outer) of
    `/{side}/wing/joint_states` (positions [γ1, γ2, λ]); and, the wings being mirror images,
    the left and right rotations are opposite."""
    with checks.subscribed(peer, "/tf", "tf2_msgs/msg/TFMessage", depth=1000) as tf, \
            checks.subscribed(peer, "/left/wing/joint_states", "sensor_msgs/msg/JointState",
                              depth=5000) as joints:
        checks.live_stamp(joints, STEP_NS, STARTUP_S)
        # /tf (telemetry) may match later than the joint states: take 0.1 s of it from its
        # first sample on, and the joint states up to its end.
        tf_ns = lambda m: max(stamp_ns(t) for t in m["transforms"])  # noqa: E731
        f0 = tf_ns(tf.wait_for(lambda m: bool(m["transforms"]), timeout=STARTUP_S,
                               what="with transforms"))
        f1 = tf_ns(tf.wait_for(lambda m: bool(m["transforms"]) and tf_ns(m) >= f0 + 100 * STEP_NS,
                               timeout=STREAM_S, what="0.1 s after the first"))
        checks.wait_until_stamp(joints, f1, STREAM_S)
        tf_msgs = tf.messages()
    gammas = {stamp_ns(m): m["position"] for m in joints.messages()}
    parents = {}
    angles: dict[tuple[str, int], float] = {}
    for msg in tf_msgs:
        for t in msg["transforms"]:
            q = t["transform"]["rotation"]
            parents[t["child_frame_id"]] = t["header"]["frame_id"]
            assert math.isclose(math.hypot(q["x"], q["y"], q["z"], q["w"]), 1.0,
                                rel_tol=1e-12), t
            assert stamp_ns(t) % STEP_NS == 0
            if t["child_frame_id"].endswith(("_inner", "_outer")):
                assert q["y"] == 0.0 and q["z"] == 0.0, "wing rotations are about body x"
                angles[(t["child_frame_id"], stamp_ns(t))] = 2 * math.atan2(q["x"], q["w"])
    for side in ("left", "right"):
        assert parents.get(f"{side}_inner") == "base_link", parents
        assert parents.get(f"{side}_outer") == f"{side}_inner", parents
    checked = 0
    for (frame, t), angle in angles.items():
        if frame.startswith("left") and t in gammas:
            gamma = gammas[t][0 if frame.endswith("_inner") else 1]
            assert math.isclose(abs(angle), abs(gamma), rel_tol=1e-9, abs_tol=1e-12), (
                frame, t, angle, gamma)
            checked += 1
    assert checked >= 2, "no /tf sample shares a stamp with the joint states"
    if not _commanded:
        for (frame, t), angle in angles.items():
            other = angles.get((frame.replace("left", "right"), t))
            if frame.startswith("left") and other is not None:
                assert math.isclose(angle, -other, rel_tol=1e-9, abs_tol=1e-12), (frame, t)


def test_power_flow_obeys_the_motor_laws(suite, peer):
    """`/power_flow` (`ornithopter_msgs/PowerFlow`), left and right entries: the electrical
    input is V·I of the motor state at the same step, the armature loss is ra·I² with the
    configured ra = 1.5 Ω (`motor.resistance_ohm`), friction loss B·ω² ≥ 0, the fuselage
    drag takes power (≤ 0), and the energy audit closes (residual < 5 %)."""
    with checks.subscribed(peer, "/power_flow", "ornithopter_msgs/msg/PowerFlow",
                           depth=1000) as flows, \
            checks.subscribed(peer, "/left/motor/state", MOTOR_STATE, depth=5000) as states:
        checks.live_stamp(states, STEP_NS, STARTUP_S)
        # /power_flow (every 10 ms) may match later than the motor state: take 0.1 s of it
        # from its first sample on, and the motor states up to its end.
        f0 = stamp_ns(flows.wait_for(timeout=STARTUP_S, what="at all"))
        f1 = stamp_ns(checks.wait_until_stamp(flows, f0 + 100 * STEP_NS, STREAM_S))
        checks.wait_until_stamp(states, f1, STREAM_S)
    by_stamp = {stamp_ns(m): m for m in states.messages()}
    checked = 0
    for f in flows.messages():
        assert finite(f), f
        assert all(x >= 0.0 for x in f["resistive_loss_w"] + f["friction_loss_w"]), f
        assert f["drag_w"] <= 0.0
        assert 0.0 <= f["energy_audit_residual"] < 0.05
        m = by_stamp.get(stamp_ns(f))
        if m is None:
            continue
        checked += 1
        assert math.isclose(f["electrical_in_w"][0], m["voltage_v"] * m["current_a"],
                            rel_tol=1e-12, abs_tol=1e-15), (f, m)
        assert math.isclose(f["resistive_loss_w"][0], 1.5 * m["current_a"] ** 2,
                            rel_tol=1e-12, abs_tol=1e-15), (f, m)
    assert checked >= 2, "no /power_flow sample shares a stamp with the motor states"


def test_clock_follows_the_steps_at_the_requested_pace(suite, peer):
    """`/clock` (`rosgraph_msgs/Clock`) carries every step time k*h, strictly increasing, and at
    `sim.realtime_factor` 1 sim time never runs ahead of wall time: over a wall interval Δ
    the clock advances at most Δ (plus the run-ahead window and scheduling slack, bounded
    here by 0.25 s), and it does advance.

    The pace is anchored at the run's start: a suite that fell behind (a loaded machine)
    catches up to the wall clock, which is not running ahead of it, as fast as it can. So
    the interval is measured from a moment the suite is not catching up fast: a 1 s wall
    interval in which the clock advanced by 0.05-1.05 s. A suite still catching up at up to
    1.05x stays within the bound below (2.1 s in 2 s), and one that cannot keep real time
    (the containers of a slow or loaded machine) is measured too: it must still advance and
    stay behind the wall. (With 0.8-1.2x, a suite catching up at 1.15x was taken for on pace
    and the check failed with 2.29 s in 2.01 s; with a lower end of 0.9x and then 0.5x, the
    container suite of a slower machine never was.)"""
    with checks.subscribed(peer, "/clock", "rosgraph_msgs/msg/Clock", depth=5000) as buf:
        buf.wait_for(timeout=STARTUP_S, what="at all")
        deadline = time.monotonic() + STREAM_S
        while True:
            w0 = time.monotonic()
            c0 = _clock_ns(buf)
            time.sleep(1.0)
            rate = (_clock_ns(buf) - c0) / 1e9 / (time.monotonic() - w0)
            on_pace = 0.05 <= rate <= 1.05
            if on_pace or time.monotonic() > deadline:
                break
        assert on_pace, f"the suite never ran at 0.05-1.05x the wall clock for 1 s (last {rate:.2f}x)"
        w0 = time.monotonic()
        c0 = _clock_ns(buf)
        time.sleep(2.0)
        c1 = _clock_ns(buf)
        wall = time.monotonic() - w0
    clocks = [stamp_ns(m["clock"]) for m in buf.messages()]
    assert all(c % STEP_NS == 0 for c in clocks), "clock is not at step times"
    assert all(b > a for a, b in zip(clocks, clocks[1:])), "clock not strictly increasing"
    # One sample per step (docs/architecture.md, topic `/clock`). Telemetry never blocks the simulation, so a sample may
    # be dropped when a reader's reliable window is full; at RTF 1 that is rare.
    steps = [b - a for a, b in zip(clocks, clocks[1:])]
    one_step = sum(1 for d in steps if d == STEP_NS)
    assert one_step >= 0.95 * len(steps), f"only {one_step} of {len(steps)} /clock samples one step apart"
    advanced_s = (c1 - c0) / 1e9
    assert advanced_s > 0.05, f"clock advanced only {advanced_s} s in {wall:.2f} s"
    assert advanced_s <= wall + 0.25, f"clock ran ahead: {advanced_s} s in {wall:.2f} s"


def test_performance_is_published_every_cycle(suite, peer):
    """`/performance` (`ornithopter_msgs/PerformanceMetrics`): one message per flapping
    cycle, cycles numbered consecutively and contiguous in time (t_start of cycle n+1 =
    t_end of n), frequency = 1/(t_end - t_start), stamped at or after the cycle's end, and
    the ratios of eq 69 and the drivetrain efficiency consistent with the powers."""
    with checks.subscribed(peer, "/performance",
                           "ornithopter_msgs/msg/PerformanceMetrics") as buf:
        msgs = buf.wait_count(3, timeout=STARTUP_S + 10.0)[:3]
    for a, b in zip(msgs, msgs[1:]):
        assert b["cycle"] == a["cycle"] + 1, "a cycle was skipped or repeated"
        assert b["t_start_s"] == a["t_end_s"], "cycles not contiguous"
    for m in msgs:
        assert finite(m), m
        duration = m["t_end_s"] - m["t_start_s"]
        assert duration > 0
        assert math.isclose(m["frequency_hz"], 1.0 / duration, rel_tol=1e-9)
        assert 1.0 < m["frequency_hz"] < 20.0, m["frequency_hz"]
        assert stamp_ns(m) >= m["t_end_s"] * 1e9 - 1.0, "closed before it ended"
        assert stamp_ns(m) % STEP_NS == 0
        assert m["p_elec_w"] > 0.0, "the motors draw no power"
        if m["p_flap_w"] != 0.0:
            assert math.isclose(m["efficiency"], m["p_useful_w"] / m["p_flap_w"],
                                rel_tol=1e-9, abs_tol=1e-12)
        assert math.isclose(m["drivetrain_efficiency"], m["p_flap_w"] / m["p_elec_w"],
                            rel_tol=1e-9, abs_tol=1e-12)
        assert 0.0 <= m["energy_audit_residual"] < 0.05, m["energy_audit_residual"]


def _clock_ns(buf) -> int:
    buf.wait_for(timeout=STREAM_S, what="at all")
    return max(stamp_ns(m["clock"]) for m in buf.messages())


def _mean_crank_rate(states, t0_ns: int, t1_ns: int) -> float:
    window = checks.window(states, t0_ns, t1_ns, STREAM_S)
    assert len(window) > (t1_ns - t0_ns) // STEP_NS // 2, "too few motor states"
    return checks.mean([m["crank_rate_radps"] for m in window])


def _applied(states, volts: float, after_ns: int, timeout: float) -> int:
    """Stamp of the first motor state after `after_ns` reporting `volts` applied."""
    m = states.wait_for(lambda m: stamp_ns(m) > after_ns and m["voltage_v"] == volts,
                        timeout=timeout, what=f"with voltage_v == {volts}")
    return stamp_ns(m)


def test_voltage_command_sets_the_crank_rate(suite, peer):
    """A voltage on `/left/motor/voltage_cmd` (`std_msgs/Float64`) is applied at a step
    boundary (the motor state reports it from that step on, and the node logs that step),
    and the crank follows: a DC motor's steady speed rises with its voltage (ω ≈ (V - ra·I)/Ke
    with a load that grows with speed), so the mean crank rate over whole cycles is higher
    at 10 V than at 7.4 V and lower at 5 V. The right motor, not commanded, keeps 7.4 V.

    The right motor's states are read only after the left one's windows: the peer takes
    every sample in Python, the suite's nodes keep most of two cores busy at this pace, and
    with both 1 kHz streams at once a loaded machine's peer once kept only 116 of a
    window's 500 left states."""
    with checks.subscribed(peer, "/left/motor/state", MOTOR_STATE, depth=5000) as left:
        _check_voltage_response(suite, peer, left)
    with checks.subscribed(peer, "/right/motor/state", MOTOR_STATE, depth=5000) as right:
        checks.live_stamp(right, STEP_NS, STARTUP_S)
        assert checks.newest(right, STREAM_S)["voltage_v"] == START_V, \
            "the right motor was commanded"


def _check_voltage_response(suite, peer, left) -> None:
    now = checks.live_stamp(left, STEP_NS, STARTUP_S)
    settle, span = 600 * STEP_NS, 500 * STEP_NS
    rates = {}
    # The start-up transient from rest is over after `settle`; then measure at 7.4 V.
    base = max(now, 1_000 * STEP_NS)
    rates[START_V] = _mean_crank_rate(left, base + settle, base + settle + span)
    for volts in (10.0, 5.0):
        sent_at = checks.latest_stamp(left, STREAM_S)
        _publish_voltage(peer, "left", volts)
        t_applied = _applied(left, volts, sent_at, STREAM_S)
        log = suite.wait_log("/left/motor",
                             lambda text: f"applied at step {t_applied // STEP_NS}" in text,
                             timeout=5.0)
        assert "voltage command applied" in log
        rates[volts] = _mean_crank_rate(left, t_applied + settle, t_applied + settle + span)
        later = checks.wait_until_stamp(left, t_applied + settle + span, STREAM_S)
        assert later["voltage_v"] == volts, "the applied voltage changed by itself"
    assert rates[10.0] > 1.1 * rates[START_V], rates
    assert rates[START_V] > 1.1 * rates[5.0], rates
    assert all(r > 0 for r in rates.values()), rates


@pytest.mark.parametrize("bad", [math.nan, math.inf, 2 * SUPPLY_LIMIT_V])
def test_invalid_voltage_is_rejected_and_the_run_goes_on(suite, peer, bad):
    """NaN, infinite or beyond `drive.supply_limit_v`: the motor node warns (naming the
    rejected command) and keeps its applied voltage; the simulation goes on (later steps
    are still published, no node exits)."""
    with checks.subscribed(peer, "/left/motor/state", MOTOR_STATE, depth=5000) as states:
        _check_rejected(suite, peer, states, bad)


def _in_force() -> float:
    """The voltage the left motor must be using: the last valid command sent, else the
    parameter file's."""
    valid = [v for v in _commanded if math.isfinite(v) and abs(v) <= SUPPLY_LIMIT_V]
    return valid[-1] if valid else START_V


def _check_rejected(suite, peer, states, bad: float) -> None:
    applied = _in_force()
    # The reader may lag behind the suite (rclpy takes samples in Python): start from the
    # first state that shows the voltage in force, then watch 3 s of sim time.
    live = checks.live_stamp(states, STEP_NS, STARTUP_S)
    sent_at = stamp_ns(states.wait_for(
        lambda m: stamp_ns(m) >= live and m["voltage_v"] == applied, timeout=STREAM_S,
        what=f"with voltage_v == {applied}"))
    log_before = suite.logs("/left/motor").count("rejected")
    _publish_voltage(peer, "left", bad)
    suite.wait_log("/left/motor",
                   lambda text: text.count("rejected") > log_before, timeout=10.0)
    tail = suite.logs("/left/motor").split("\n")
    warning = [line for line in tail if "rejected" in line][-1]
    assert "WARN" in warning.upper(), warning
    # The run goes on: 3 s of sim time after the command, the voltage is unchanged.
    later = checks.wait_until_stamp(states, sent_at + 3_000 * STEP_NS, STREAM_S)
    assert later["voltage_v"] == applied
    assert all(m["voltage_v"] == applied for m in states.messages() if stamp_ns(m) > sent_at)
    assert not suite.dead(), suite.all_logs()


def test_node_logs_go_to_rosout(suite, peer):
    """`ros2 topic echo /rosout` (`rcl_interfaces/msg/Log`): a rejected voltage command's
    warning reaches /rosout as rcl would publish it, with the node's logger name
    `left.motor`, level WARN (30), the source location, and the same text as the node's
    stderr line."""
    def from_motor(m):
        return m["name"] == "left.motor" and "rejected" in m["msg"]

    with checks.subscribed(peer, "/rosout", "rcl_interfaces/msg/Log", depth=1000) as logs:
        # A line logged before the motor's /rosout writer matched our reader is not resent
        # (volatile reader): command again, a bounded number of times, until one arrives.
        m = None
        for _ in range(6):
            before = suite.logs("/left/motor").count("rejected")
            _publish_voltage(peer, "left", math.nan)
            suite.wait_log("/left/motor", lambda text: text.count("rejected") > before,
                           timeout=10.0)
            try:
                m = logs.wait_for(from_motor, timeout=5.0, what="from left.motor")
                break
            except AssertionError:
                continue
        assert m is not None, f"/rosout: no line from left.motor ({len(logs)} received)"
    assert m["level"] == 30, m
    assert m["file"].endswith(".rs") and m["line"] > 0 and m["function"], m
    stderr_line = [line for line in suite.logs("/left/motor").splitlines()
                   if "rejected" in line][-1]
    assert m["msg"] in stderr_line, (m["msg"], stderr_line)
    assert stamp_ns(m["stamp"]) > 1_000_000_000_000_000_000, "not a wall-clock stamp"


def _wait_status(buf, prefix: str) -> str:
    """The first kept `/sim/status` text that starts with `prefix`."""
    return buf.wait_for(lambda m: m["data"].startswith(prefix), timeout=STREAM_S,
                        what=f"starting with {prefix!r}")["data"]


def _step_of(status: str) -> int:
    """K of a status line `... at step K [run <id>]` (docs/ros.md, "The lock-step protocol")."""
    match = re.search(r"at step (\d+)(?: \[run [0-9a-f]{16}\])?$", status)
    assert match, f"no step in the status line {status!r}"
    return int(match.group(1))


def test_pause_single_step_and_resume(suite, peer):
    """`/sim/command` (`std_msgs/String`): `pause` stops the lock-step (status `paused at
    step K`; neither `/clock` nor the motor state moves for a second of wall time), `step 5`
    runs exactly five more steps (status K + 5; the last motor state 5·h later), `resume`
    runs on (status `running ...`, the clock advances)."""
    cmd = "std_msgs/msg/String"
    with checks.subscribed(peer, "/sim/status", cmd, depth=100) as status, \
            checks.subscribed(peer, "/left/motor/state", MOTOR_STATE, depth=5000) as states, \
            checks.subscribed(peer, "/clock", "rosgraph_msgs/msg/Clock", depth=5000) as clock:
        checks.live_stamp(states, STEP_NS, STARTUP_S)
        try:
            peer.publish("/sim/command", cmd, {"data": "pause"})
            _wait_status(status, "paused at step")
            # Steps granted before the pause (the run-ahead window) still complete, and a
            # reader may still be catching up: wait until the motor state settles.
            last_state = _settled_stamp(states, STREAM_S)
            paused = _step_of(status.messages()[-1]["data"])
            last_clock = _clock_ns(clock)
            time.sleep(1.0)
            assert _step_of(status.messages()[-1]["data"]) == paused, "ran on while paused"
            assert checks.latest_stamp(states, STREAM_S) == last_state, "ran on while paused"
            assert _clock_ns(clock) == last_clock, "clock ran on while paused"

            peer.publish("/sim/command", cmd, {"data": "step 5"})
            status.wait_for(lambda m: m["data"].startswith("paused at step")
                            and _step_of(m["data"]) != paused, timeout=STREAM_S,
                            what="after `step 5`")
            time.sleep(0.5)
            assert _step_of(status.messages()[-1]["data"]) == paused + 5
            assert _settled_stamp(states, STREAM_S) == last_state + 5 * STEP_NS
        finally:
            status.clear()
            peer.publish("/sim/command", cmd, {"data": "resume"})
        _wait_status(status, "running")
        c0 = _clock_ns(clock)
        checks.wait_until_stamp(states, last_state + 200 * STEP_NS, STREAM_S)
        assert _clock_ns(clock) > c0


def _settled_stamp(buf, timeout: float) -> int:
    """The latest stamp once it has not changed for 1 s (a running suite never settles:
    then this fails after `timeout` s)."""
    deadline = time.monotonic() + timeout
    last, since = checks.latest_stamp(buf, timeout), time.monotonic()
    while time.monotonic() - since < 1.0:
        assert time.monotonic() < deadline, f"{buf.topic} still advancing while paused"
        time.sleep(0.1)
        now = checks.latest_stamp(buf, timeout)
        if now != last:
            last, since = now, time.monotonic()
    return last


def test_suite_stops_cleanly_on_sigint(suite):
    """Ctrl-C (SIGINT to every node) ends every process within the bounded wait, without
    SIGKILL: nothing hangs. The nodes were started with SIGINT ignored, as a script's
    background job inherits it (suite.py, `_as_background_job`), so only a handler of their
    own stops them; each ends with 128 + SIGINT = 130 (stopped before the run was over:
    nodes/ros/src/node_binary.rs), not killed (-9) and not failed (1)."""
    if suite.external:
        pytest.skip("the compose suite's processes are not ours: tests/docker/ci.sh stops "
                    "its containers with SIGINT and checks that none had to be killed")
    status = suite.stop(timeout=10.0)
    wrong = {n: s for n, s in status.items() if s != 128 + signal.SIGINT}
    assert not wrong, f"exit status other than 130: {wrong}\n{suite.all_logs()}"

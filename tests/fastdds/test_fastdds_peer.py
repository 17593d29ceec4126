"""The Fast DDS peer and the suite's test backend agree on the wire, without the nodes.

Two independent DDS implementations (eProsima Fast DDS in C++, and the selected backend:
Cyclone DDS from Python in CI) exchange the ROS types the interop tests use, with the ROS 2
naming and loopback-only discovery. This pins the IDL, QoS and transport configuration of
the Fast DDS peer, so a failure of test_fastdds_suite.py points at the node suite.
"""

from __future__ import annotations

import time

import pytest

from .conftest import events, start_peer

WRENCH = "geometry_msgs/msg/WrenchStamped"
MOTOR_STATE = "ornithopter_msgs/msg/MotorState"


def test_fastdds_peer_exchanges_ros_types_with_the_backend(fastdds_peer, peer, domain_id,
                                                           backend):
    """The backend publishes 5 wrenches (distinct, exactly representable values) and motor
    states; the Fast DDS peer must print each wrench's stamp, frame and six components
    exactly (17 significant digits round-trip a double), then publish its voltage, which the
    backend must receive unchanged; the motor state reporting that voltage ends the peer."""
    if backend == "rclpy":
        # In a trial rclpy on rmw_fastrtps_cpp (Fast DDS 2.14) and this loopback-only peer
        # (Debian's Fast DDS 2.9) did not discover each other within 12 s (rclpy's participant
        # also bound a non-loopback address; cause not pinned down). The node suite itself
        # talks to both, which test_fastdds_suite.py checks.
        pytest.skip("rclpy's Fast DDS and the loopback-only Fast DDS peer do not match")
    volts = 8.25
    voltages = peer.subscribe("/left/motor/voltage_cmd", "std_msgs/msg/Float64")
    proc = start_peer(fastdds_peer, "--domain", str(domain_id), "--side", "left",
                      "--count", "5", "--voltage", str(volts), "--wait-state",
                      "--timeout", "40")
    sent = []
    deadline = time.monotonic() + 45.0
    k = 0
    while proc.poll() is None and time.monotonic() < deadline:
        k += 1
        wrench = {"header": {"stamp": {"sec": k, "nanosec": 1000 * k}, "frame_id": "base_link"},
                  "wrench": {"force": {"x": 0.5 * k, "y": -0.25 * k, "z": 1.0 + k},
                             "torque": {"x": 0.125, "y": -k / 1024, "z": 3.0}}}
        peer.publish("/left/wing/wrench", WRENCH, wrench)
        sent.append(wrench)
        got = voltages.messages()
        state_v = got[-1]["data"] if got else 0.0
        peer.publish("/left/motor/state", MOTOR_STATE,
                     {"header": {"stamp": {"sec": k, "nanosec": 0}}, "voltage_v": state_v,
                      "crank_rate_radps": 40.0})
        time.sleep(0.05)
    rc, evs, err = events(proc, timeout=5.0)
    assert rc == 0, (rc, evs[-3:], err[-2000:])
    by_sec = {w["header"]["stamp"]["sec"]: w for w in sent}
    wrenches = [e for e in evs if e["event"] == "wrench"]
    assert len(wrenches) >= 5
    for e in wrenches:
        w = by_sec[e["sec"]]
        assert e["nanosec"] == w["header"]["stamp"]["nanosec"]
        assert e["frame_id"] == "base_link"
        f, t = w["wrench"]["force"], w["wrench"]["torque"]
        assert e["force"] == [f["x"], f["y"], f["z"]]
        assert e["torque"] == [t["x"], t["y"], t["z"]]
    assert [m["data"] for m in voltages.messages()] == [volts]
    states = [e for e in evs if e["event"] == "motor_state"]
    assert states and states[-1]["voltage_v"] == volts
    assert states[-1]["crank_rate_radps"] == 40.0

"""The node suite with a Fast DDS peer, ROS 2 Jazzy's default middleware.

The C++ peer (tests/fastdds/peer.cpp, built in the test run from an IDL of the ROS types)
subscribes to the right wing's wrench and motor state and commands the right motor's
voltage, as a Jazzy node on rmw_fastrtps_cpp would. The selected backend watches the same
topics at the same time: two independent DDS implementations must decode the same samples
to the same doubles.
"""

from __future__ import annotations

from tests.integration import checks
from tests.integration.interfaces import stamp_ns

from .conftest import events, start_peer

STEP_NS = 1_000_000
SUITE_PARAMS = {
    "drive.mode": "voltage",
    "drive.voltage_v": 7.4,
    "sim.step_s": STEP_NS / 1e9,
    # Every step on the standard topics (docs/coupling.md: one sample per exchange step).
    "sim.exchange_step_s": STEP_NS / 1e9,
    "sim.realtime_factor": 1.0,
    "sim.duration_s": 3600.0,
}
WRENCH = "geometry_msgs/msg/WrenchStamped"
MOTOR_STATE = "ornithopter_msgs/msg/MotorState"


def test_fastdds_peer_receives_wrench_and_commands_voltage(fastdds_peer, suite, peer,
                                                           domain_id):
    """Fast DDS receives 200 consecutive wrenches (frame base_link, stamps k*h), each equal
    bit for bit to the backend's sample of the same stamp; its 9 V command is applied by
    the right motor at a step boundary (the motor state reports 9 V to both peers, the node
    logs the step)."""
    volts = 9.0
    with checks.subscribed(peer, "/right/wing/wrench", WRENCH, depth=20000) as wrenches, \
            checks.subscribed(peer, "/right/motor/state", MOTOR_STATE, depth=20000) as states:
        # Join a running suite (as a user's node would), not its start-up discovery.
        wrenches.wait_for(timeout=60.0, what="from the running suite")
        proc = start_peer(fastdds_peer, "--domain", str(domain_id), "--side", "right",
                          "--count", "200", "--voltage", str(volts), "--wait-state",
                          "--timeout", "90")
        rc, evs, err = events(proc, timeout=100.0)
        assert rc == 0, (rc, evs[-3:], err[-2000:], suite.all_logs())
        applied = states.wait_for(lambda m: m["voltage_v"] == volts, timeout=10.0)
    t_applied = stamp_ns(applied)
    suite.wait_log("/right/motor",
                   lambda text: f"applied at step {t_applied // STEP_NS}" in text, timeout=5.0)

    fast = [e for e in evs if e["event"] == "wrench"]
    assert len(fast) >= 200
    stamps = [e["sec"] * 1_000_000_000 + e["nanosec"] for e in fast]
    assert all(s % STEP_NS == 0 for s in stamps)
    assert all(b - a == STEP_NS for a, b in zip(stamps, stamps[1:])), "gap in the sequence"
    seen = {stamp_ns(m): m["wrench"] for m in wrenches.messages()}
    common = [(s, e) for s, e in zip(stamps, fast) if s in seen]
    assert len(common) >= 100, "the two peers share too few samples"
    for s, e in common:
        assert e["frame_id"] == "base_link"
        w = seen[s]
        assert e["force"] == [w["force"]["x"], w["force"]["y"], w["force"]["z"]], s
        assert e["torque"] == [w["torque"]["x"], w["torque"]["y"], w["torque"]["z"]], s
    fast_states = [e for e in evs if e["event"] == "motor_state"]
    assert fast_states[-1]["voltage_v"] == volts
    assert not suite.dead(), suite.all_logs()

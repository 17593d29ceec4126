"""msgs/tests/type_hashes.txt (the RIHS01 hashes msgs/src/type_hash.rs is checked against)
is what ROS 2 Jazzy's own generator computes now: the JSON files that
rosidl_generator_type_description wrote for the wheels' standard packages and for
ornithopter_msgs / tf2_msgs generated from this repository (tests/docker/build_interfaces.sh).
Runs where those installs are on AMENT_PREFIX_PATH (the rclpy environment); the fixture
can therefore not go stale when a .msg file changes."""

from __future__ import annotations

import pytest

from tests.docker import type_hashes

from .interfaces import REPO


def test_fixture_equals_jazzys_generated_hashes():
    try:
        fresh = {t: type_hashes.jazzy_hash(t) for t in type_hashes.type_names()}
    except FileNotFoundError as e:
        pytest.skip(f"Jazzy's generated type descriptions not installed here: {e}")
    lines = (REPO / "msgs" / "tests" / "type_hashes.txt").read_text().splitlines()
    fixture = dict(line.split(" ", 1) for line in lines if line and not line.startswith("#"))
    assert fixture == fresh, "regenerate: python3 tests/docker/type_hashes.py > msgs/tests/type_hashes.txt"

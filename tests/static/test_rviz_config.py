"""config/ornithopter.rviz: valid YAML of RViz 2's layout showing the model and the TF tree
in the `odom` frame, on the contract's topics."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import yaml


@pytest.fixture(scope="module")
def rviz(repo):
    return yaml.safe_load((repo / "config" / "ornithopter.rviz").read_text())


@pytest.fixture(scope="module")
def displays(rviz):
    return {d["Class"]: d for d in rviz["Visualization Manager"]["Displays"]}


def test_fixed_frame_is_odom(rviz):
    """The world frame the body publishes odom -> base_link in."""
    assert rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == "odom"


def test_robot_model_from_robot_description(displays):
    """RobotModel reads robot_state_publisher's /robot_description, which is published
    transient-local once: the display's subscription must be transient-local too."""
    model = displays["rviz_default_plugins/RobotModel"]
    assert model["Value"] is True
    assert model["Description Source"] == "Topic"
    assert model["Description Topic"]["Value"] == "/robot_description"
    assert model["Description Topic"]["Durability Policy"] == "Transient Local"


def test_tf_display_on(displays):
    """The TF display shows odom, base_link and the wing frames."""
    assert displays["rviz_default_plugins/TF"]["Value"] is True


def test_wrench_displays_on_contract_topics(rviz):
    """The wing wrenches are drawn from /left/wing/wrench and /right/wing/wrench, with a
    best-effort subscription (the suite's telemetry writers accept either kind)."""
    wrenches = [d for d in rviz["Visualization Manager"]["Displays"]
                if d["Class"] == "rviz_default_plugins/Wrench"]
    assert sorted(d["Topic"]["Value"] for d in wrenches) == \
        ["/left/wing/wrench", "/right/wing/wrench"]
    for d in wrenches:
        assert d["Topic"]["Reliability Policy"] in ("Best Effort", "Reliable")


def test_view_follows_the_body(rviz, repo):
    """The orbit camera tracks base_link, a frame of the URDF, so the model stays in view
    while the body moves in odom."""
    view = rviz["Visualization Manager"]["Views"]["Current"]
    assert view["Class"] == "rviz_default_plugins/Orbit"
    urdf = ET.parse(repo / "config" / "ornithopter.urdf").getroot()
    assert view["Target Frame"] in {link.get("name") for link in urdf.findall("link")}

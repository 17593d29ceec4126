"""config/launch/ornithopter.launch.py: parses, imports only the ROS launch API, and
builds the whole suite with the contract's node names, the params file and use_sim_time.

The file is executed against recording fakes of Jazzy's launch API (fake_launch.py), whose
signatures are Jazzy's, so what it asks of launch/launch_ros is checked without ROS."""

from __future__ import annotations

import ast
import os
import shutil

import pytest

import fake_launch as fl
from contract import SUITE_NODES

LAUNCH = os.path.join("config", "launch", "ornithopter.launch.py")
#: Modules a ROS 2 launch file may import here: the launch API and the standard library's
#: os (for paths). Anything else would not exist in the container's ros-core image.
ALLOWED_IMPORTS = {"os", "launch", "launch_ros", "ament_index_python"}


@pytest.fixture(scope="module")
def tree(repo):
    return ast.parse((repo / LAUNCH).read_text(), filename=LAUNCH)


@pytest.fixture(scope="module")
def share(repo, tmp_path_factory):
    """A share/ornithopter directory laid out as the ament package installs it."""
    share = tmp_path_factory.mktemp("share") / "ornithopter"
    (share / "config").mkdir(parents=True)
    (share / "launch").mkdir()
    for name in ("ornithopter.yaml", "ornithopter.urdf", "ornithopter.rviz"):
        shutil.copy(repo / "config" / name, share / "config" / name)
    shutil.copy(repo / LAUNCH, share / "launch")
    return share


@pytest.fixture(scope="module")
def description(share):
    return fl.load_launch_file(share / "launch" / "ornithopter.launch.py", share)


@pytest.fixture(scope="module")
def nodes(description):
    return [e for e in description.entities if isinstance(e, fl.Node)]


@pytest.fixture(scope="module")
def arguments(description):
    return {e.name: e for e in description.entities if isinstance(e, fl.DeclareLaunchArgument)}


def test_parses_and_defines_generate_launch_description(tree):
    """`ros2 launch` imports the file and calls generate_launch_description() without
    arguments."""
    functions = {f.name: f for f in tree.body if isinstance(f, ast.FunctionDef)}
    assert "generate_launch_description" in functions
    args = functions["generate_launch_description"].args
    assert not (args.args or args.posonlyargs or args.kwonlyargs or args.vararg or args.kwarg)


def test_imports_only_the_launch_api(tree):
    """Every import is of launch, launch_ros, ament_index_python or os."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots = {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "relative import in a launch file"
            roots = {node.module.split(".")[0]}
        else:
            continue
        assert roots <= ALLOWED_IMPORTS, f"line {node.lineno}: imports {roots - ALLOWED_IMPORTS}"


def test_rmw_agnostic(tree):
    """No string in the code (docstrings aside) names an RMW or RMW_IMPLEMENTATION: the
    middleware is chosen by the environment only."""
    docstrings = {
        id(body[0].value)
        for body in [tree.body] + [f.body for f in ast.walk(tree) if isinstance(f, ast.FunctionDef)]
        if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and id(node) not in docstrings:
            assert "rmw" not in node.value.lower(), f"line {node.lineno}: {node.value!r}"


def test_starts_every_suite_node_by_its_contract_name(nodes):
    """The suite's nodes, by fully qualified name and binary, are exactly the contract's
    (/left/motor ... /sim_clock), each once, from the package `ornithopter`."""
    suite = [n for n in nodes if n.package == "ornithopter"]
    names = [n.full_name for n in suite]
    assert sorted(names) == sorted(SUITE_NODES)
    for node in suite:
        assert node.executable == SUITE_NODES[node.full_name], node.full_name


def test_every_suite_node_gets_params_file_and_use_sim_time(nodes, params):
    """parameters = [params_file, {use_sim_time, sim.realtime_factor, sim.duration_s,
    sim.step_s, sim.exchange_step_s}]
    from the launch arguments, so that launch_ros passes `--params-file FILE --params-file
    TMP`; the sim keys are keys of the parameter file (dotted as the nodes read them),
    and nothing else of the file is overridden."""
    params_file = fl.LaunchConfiguration("params_file")
    expected = {
        "use_sim_time": fl.LaunchConfiguration("use_sim_time"),
        "sim.realtime_factor": fl.LaunchConfiguration("realtime_factor"),
        "sim.duration_s": fl.LaunchConfiguration("duration_s"),
        "sim.step_s": fl.LaunchConfiguration("step_s"),
        "sim.exchange_step_s": fl.LaunchConfiguration("exchange_step_s"),
    }
    for node in (n for n in nodes if n.package == "ornithopter"):
        assert node.parameters[0] == params_file, node.full_name
        overrides = [p for p in node.parameters[1:] if isinstance(p, dict)]
        assert overrides == [expected], node.full_name
        for key in expected:
            if key != "use_sim_time":
                section, name = key.split(".")
                assert name in params[section], key
        assert not node.remappings, f"{node.full_name}: contract topics must not be remapped"


def test_launch_arguments_and_defaults(arguments, share):
    """params_file defaults to the installed share/ornithopter/config/ornithopter.yaml,
    use_sim_time to true; rviz (off) and rviz_config (the installed view) exist."""
    assert arguments["params_file"].default_value == str(share / "config" / "ornithopter.yaml")
    assert arguments["use_sim_time"].default_value == "true"
    assert arguments["rviz"].default_value == "false"
    assert float(arguments["realtime_factor"].default_value) == 1.0
    assert float(arguments["duration_s"].default_value) > 0
    assert arguments["rviz_config"].default_value == str(share / "config" / "ornithopter.rviz")
    for name in ("params_file", "rviz_config"):
        assert os.path.isfile(arguments[name].default_value), name


def test_robot_state_publisher_gets_the_urdf(nodes, share):
    """robot_state_publisher gets the URDF text as a string-typed parameter (a plain str
    would be parsed as YAML by launch_ros) and use_sim_time."""
    rsp = [n for n in nodes if n.package == "robot_state_publisher"]
    assert len(rsp) == 1
    (params,) = rsp[0].parameters
    description = params["robot_description"]
    assert isinstance(description, fl.ParameterValue)
    assert description.value_type is str
    assert description.value == (share / "config" / "ornithopter.urdf").read_text()
    assert params["use_sim_time"] == fl.LaunchConfiguration("use_sim_time")


def test_rviz_is_optional_with_the_shipped_view(nodes):
    """rviz2 starts only with rviz:=true, loading rviz_config."""
    (rviz,) = [n for n in nodes if n.package == "rviz2"]
    assert isinstance(rviz.condition, fl.IfCondition)
    assert rviz.condition.predicate_expression == fl.LaunchConfiguration("rviz")
    assert rviz.arguments == ["-d", fl.LaunchConfiguration("rviz_config")]


def test_suite_stops_with_the_sim_clock(nodes):
    """/sim_clock ending (run over, or a stalled node reported) shuts the launch down."""
    (clock,) = [n for n in nodes if n.full_name == "/sim_clock"]
    assert isinstance(clock.on_exit, fl.Shutdown)


def test_fakes_reject_what_jazzy_rejects(share, tmp_path):
    """The fakes are strict: a keyword Jazzy's Node does not take is a TypeError (so the
    checks above could fail on a misspelt argument)."""
    bad = tmp_path / "bad.launch.py"
    bad.write_text(
        "from launch import LaunchDescription\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([Node(package='p', executable='e', node_name='n')])\n")
    with pytest.raises(TypeError):
        fl.load_launch_file(bad, share)

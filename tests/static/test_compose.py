"""docker/compose.yaml: valid YAML of the Compose specification with the suite, tests and
viewer services, one ROS domain and a selectable RMW, building targets the Dockerfile has.

`docker compose config` needs the Compose plugin, which CI machines do not have; these
checks hold the file to what that command and `docker compose up/run` rely on."""

from __future__ import annotations

import re

import pytest
import yaml

from contract import RMW_DEFAULT, RMW_OPTIONS

#: Top-level keys the Compose specification defines (extension fields start with `x-`).
COMPOSE_TOP_LEVEL = {"name", "services", "networks", "volumes", "configs", "secrets",
                     "include", "version"}
#: Service keys used here, all from the Compose specification's service definition.
SERVICE_KEYS = {"image", "build", "command", "environment", "profiles", "depends_on",
                "network_mode", "ipc", "init", "stop_signal", "stop_grace_period", "volumes"}


@pytest.fixture(scope="module")
def compose(repo):
    return yaml.safe_load((repo / "docker" / "compose.yaml").read_text())


@pytest.fixture(scope="module")
def services(compose):
    return compose["services"]


@pytest.fixture(scope="module")
def stages(repo):
    """Stage names of docker/Dockerfile (`FROM ... AS name`)."""
    text = (repo / "docker" / "Dockerfile").read_text()
    return re.findall(r"^FROM\s+\S+\s+AS\s+(\S+)\s*$", text, flags=re.MULTILINE)


def test_top_level_is_compose_spec(compose):
    """Only Compose-spec top-level keys (plus `x-` extensions); the project name is
    fixed so container names do not depend on the checkout's directory."""
    assert set(k for k in compose if not k.startswith("x-")) <= COMPOSE_TOP_LEVEL
    assert compose["name"] == "ornithopter"


def test_services_named(services):
    """`suite` (the launch file), `tests` (the rclpy suite) and `rviz` (the viewer)."""
    assert set(services) == {"suite", "tests", "rviz"}
    for name, service in services.items():
        assert set(service) <= SERVICE_KEYS, f"{name}: {set(service) - SERVICE_KEYS}"


def test_builds_from_the_repository_with_existing_stages(services, repo, stages):
    """Every service builds docker/Dockerfile with the repository root as context (the
    Dockerfile copies msgs/, config/, tests/ from there) and a target stage it defines;
    the tests run in the same image as the suite."""
    for name, service in services.items():
        build = service["build"]
        context = (repo / "docker" / build["context"]).resolve()
        assert context == repo, name
        assert (context / build["dockerfile"]).is_file(), name
        assert build["target"] in stages, f"{name}: no stage {build['target']}"
    assert services["tests"]["image"] == services["suite"]["image"]
    assert services["suite"]["build"]["target"] == stages[-1], "suite is the default target"


def _env(service) -> dict[str, str]:
    env = service["environment"]
    if isinstance(env, list):
        env = dict(item.split("=", 1) for item in env)
    return env


def test_one_ros_domain_and_a_selectable_rmw(services):
    """All services share ROS_DOMAIN_ID (default 0, overridable from the shell) and take
    RMW_IMPLEMENTATION from the shell, Fast DDS by default."""
    envs = {name: _env(s) for name, s in services.items()}
    domains = {e["ROS_DOMAIN_ID"] for e in envs.values()}
    assert domains == {"${ROS_DOMAIN_ID:-0}"}
    rmws = {e["RMW_IMPLEMENTATION"] for e in envs.values()}
    assert rmws == {f"${{RMW_IMPLEMENTATION:-{RMW_DEFAULT}}}"}
    for env in envs.values():
        assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"


def test_every_rmw_option_is_installed(repo):
    """The image installs the default RMW and the Cyclone option (apt package names are
    the RMW names with `-` for `_`)."""
    text = (repo / "docker" / "Dockerfile").read_text()
    for rmw in (RMW_DEFAULT, *RMW_OPTIONS):
        assert f'"ros-${{ROS_DISTRO}}-{rmw.replace("_", "-")}"' in text, rmw


def test_suite_service_runs_the_installed_launch_file(services, repo):
    """`ros2 launch ornithopter ornithopter.launch.py`: the package the ament CMakeLists
    declares and the launch file it installs."""
    command = services["suite"]["command"]
    assert command[:2] == ["ros2", "launch"]
    package, launch_file = command[2:]
    cmake = (repo / "docker" / "ament" / "ornithopter" / "CMakeLists.txt").read_text()
    assert re.search(rf"^project\({package}\b", cmake, flags=re.MULTILINE)
    assert f"launch/{launch_file}" in cmake
    assert (repo / "config" / "launch" / launch_file).is_file()


def test_tests_service_runs_the_rclpy_backend(services, repo):
    """The tests service runs pytest on tests/integration with `--backend rclpy`, a
    backend the suite knows, and only when asked for (profile `test`)."""
    command = services["tests"]["command"]
    assert command[0] == "pytest"
    paths = [a for a in command[1:] if not a.startswith("-")]
    assert "tests/integration" in paths
    assert (repo / "tests" / "integration").is_dir()
    i = command.index("--backend")
    assert command[i + 1] == "rclpy"
    registry = (repo / "tests" / "integration" / "backends" / "__init__.py").read_text()
    assert '"rclpy": "rclpy_backend"' in registry
    assert (repo / "tests" / "integration" / "backends" / "rclpy_backend.py").is_file()
    assert services["tests"]["profiles"] == ["test"]


def test_viewer_joins_the_suite_network_namespace(services):
    """The suite's DDS participants are loopback-only, so rviz2 reaches them only from
    inside the suite's network namespace (and IPC namespace, for Fast DDS shared memory),
    and starts only with the `viewer` profile."""
    rviz = services["rviz"]
    assert rviz["network_mode"] == "service:suite"
    assert rviz["ipc"] == "service:suite"
    assert services["suite"]["ipc"] == "shareable"
    assert rviz["profiles"] == ["viewer"]
    assert "suite" in rviz["depends_on"]
    assert "DISPLAY" in _env(rviz)


def test_suite_stops_cleanly(services):
    """`docker compose down` sends SIGINT (what ros2 launch handles) with an init process
    reaping the node processes, and waits long enough for the launch to stop them."""
    suite = services["suite"]
    assert suite["stop_signal"] == "SIGINT"
    assert suite["init"] is True
    seconds = int(re.fullmatch(r"(\d+)s", suite["stop_grace_period"]).group(1))
    assert seconds >= 10

"""Options and fixtures shared by the Python tests (tests/integration, tests/fastdds).

- `--backend cyclone|rclpy` (or `$ORNITHOPTER_TEST_BACKEND`): the independent DDS peer the
  integration suite watches and commands the nodes with. `cyclone` (Python `cyclonedds`,
  no ROS needed) is the default and what CI runs; `rclpy` needs a sourced ROS 2 Jazzy with
  `ornithopter_msgs` built (the container of docker/).
- Each test module that starts the node suite gets a fresh DDS domain id in 1..40 (or
  `$ORNITHOPTER_TEST_DOMAIN` + module index), so concurrent runs on one machine do not see
  each other's nodes. Not above 101: the RTPS ports of domains 102-232 fall in Linux's
  ephemeral port range (32768-60999), where any socket of the machine may hold a
  participant's port; ROS 2 recommends 0-101 for that reason. The Rust tests use 48-77,
  the container suite 65.
- `suite`: the node suite of a module, configured by the module's `SUITE_PARAMS`
  (parameter overrides, `-p key:=value`), running for the whole module and stopped
  (SIGINT, then SIGKILL after a bounded wait) at its end; `peer`: a peer of the selected
  backend on the module's domain.
- `--suite external` (or `$ORNITHOPTER_SUITE`): the suite was started outside the run (the
  compose suite of tests/docker/compose.ci.yaml, every node its own container, started with
  test_interop's `SUITE_PARAMS`) on `$ROS_DOMAIN_ID`; only modules that set
  `EXTERNAL_SUITE = True` run, the rest skip saying why.
"""

from __future__ import annotations

import itertools
import os
import pathlib
import random
import shutil
import time

import pytest

BACKENDS = ("cyclone", "rclpy")

# Loopback only for every node, peer and tool the tests start (see the module docstring),
# except against an external suite: there the compose file of tests/docker sets the range
# of its private network (SUBNET, the Jazzy default, between the containers).
if os.environ.get("ORNITHOPTER_SUITE", "local") != "external":
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)

_domains = itertools.count()


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--backend",
        default=os.environ.get("ORNITHOPTER_TEST_BACKEND", "cyclone"),
        choices=BACKENDS,
        help="DDS peer of the integration suite (default: cyclone, or "
             "$ORNITHOPTER_TEST_BACKEND)",
    )
    parser.addoption(
        "--suite",
        default=os.environ.get("ORNITHOPTER_SUITE", "local"),
        choices=("local", "external"),
        help="local: each test module starts the node suite itself (default); external: "
             "the suite already runs on $ROS_DOMAIN_ID (the node containers of "
             "tests/docker/compose.ci.yaml), its logs in $ORNITHOPTER_SUITE_LOGS",
    )


@pytest.fixture(scope="session")
def backend(request: pytest.FixtureRequest) -> str:
    """Name of the selected peer backend."""
    return request.config.getoption("--backend")


@pytest.fixture(scope="session")
def domain_base() -> int:
    """First domain id of this pytest run."""
    pinned = os.environ.get("ORNITHOPTER_TEST_DOMAIN")
    if pinned:
        return int(pinned)
    return random.SystemRandom().randrange(1, 41)


@pytest.fixture(scope="session")
def external_suite(request: pytest.FixtureRequest) -> bool:
    """Whether the node suite runs outside this test run (`--suite external`)."""
    return request.config.getoption("--suite") == "external"


@pytest.fixture(scope="module")
def domain_id(domain_base: int, external_suite: bool) -> int:
    """A domain id of the module's own (ROS_DOMAIN_ID of its node suite and peers): with
    `$ORNITHOPTER_TEST_DOMAIN` pinned, that id plus the module's index; else in 1..40."""
    if external_suite:
        return int(os.environ.get("ROS_DOMAIN_ID", "0"))
    if os.environ.get("ORNITHOPTER_TEST_DOMAIN"):
        return domain_base + next(_domains)
    return 1 + (domain_base - 1 + next(_domains)) % 40


#: (module, kept log directory, suite) of every module whose tests failed, for the summary.
_FAILED_SUITES: list[tuple[str, pathlib.Path, object]] = []


@pytest.fixture(scope="module")
def suite(request: pytest.FixtureRequest, domain_id: int, external_suite: bool,
          tmp_path_factory, peer):
    """The node suite of this module, started on its own domain after the module's peer
    joined it (as a user whose `ros2` tools run before the launch; a Fast DDS participant
    that joined a running suite on the loaded 2-core machine was seen to miss a node for
    minutes). When a test of the module failed, the nodes' logs are kept under
    `target/test-logs/<module>` and their error and warning lines are shown in the run's
    summary."""
    from tests.integration.interfaces import REPO
    from tests.integration.suite import ExternalSuite, Suite

    module = request.module.__name__.rsplit(".", 1)[-1]
    params = dict(getattr(request.module, "SUITE_PARAMS", {}))
    if external_suite:
        if getattr(request.module, "EXTERNAL_SUITE", False) is not True:
            pytest.skip(f"{module} needs a node suite of its own (its parameters, or its "
                        "processes to signal): runs with --suite local")
        yield ExternalSuite(domain_id=domain_id,
                            log_dir=pathlib.Path(os.environ["ORNITHOPTER_SUITE_LOGS"]),
                            params=params)
        return
    failed_before = request.session.testsfailed
    s = _start_seen_by(peer, lambda: Suite(domain_id=domain_id,
                                           log_dir=tmp_path_factory.mktemp(f"suite_{module}"),
                                           params=params))
    yield s
    s.stop()
    if request.session.testsfailed > failed_before:
        kept = REPO / "target" / "test-logs" / module
        shutil.rmtree(kept, ignore_errors=True)
        shutil.copytree(s.log_dir, kept)
        _FAILED_SUITES.append((module, kept, s))


#: How long the peer may take to see every node of a fresh suite in its ROS graph, s.
GRAPH_AT_START_S = 20.0
#: Suites started in all when the peer's graph lacks a node at the start.
SUITE_STARTS = 3


def _start_seen_by(peer, make_suite):
    """Starts a suite and waits until `peer` sees each of its nodes in the ROS graph.

    Jazzy's rmw_fastrtps_cpp (Fast DDS 2.14) sometimes misses discovery data of a node
    that started after it: the node's `ros_discovery_info` sample and its earliest
    endpoints (its `/rosout` writer, its parameter services) never reach the peer's graph,
    for as long as it is watched (docs/ros.md, "ROS graph conventions", known gap). That is
    decided at the start: then the suite is stopped and started again, at most
    `SUITE_STARTS` times in all, each restart printed; the tests then check everything as
    always (what is still missing fails or is reported as the known gap)."""
    for attempt in range(1, SUITE_STARTS + 1):
        s = make_suite().start()
        expected = set(s.processes)
        try:
            seen = peer.node_names(timeout=GRAPH_AT_START_S, expect=expected)
        except NotImplementedError:
            return s
        missing = expected - seen
        if not missing or attempt == SUITE_STARTS:
            return s
        print(f"\n[suite] start {attempt}: the {peer.name} peer's ROS graph lacks "
              f"{sorted(missing)} after {GRAPH_AT_START_S:.0f} s (known discovery gap); "
              "starting the suite again", flush=True)
        s.stop()
        # The stopped nodes leave the peer's graph before the next ones join it.
        deadline = time.monotonic() + 30.0
        while peer.node_names(timeout=0.0) & expected and time.monotonic() < deadline:
            time.sleep(0.5)
    raise AssertionError("unreachable")


def pytest_terminal_summary(terminalreporter) -> None:
    for module, kept, s in _FAILED_SUITES:
        terminalreporter.section(f"node logs of {module} (kept in {kept})")
        for node in s.processes:
            # Our own errors and warnings, and the final message lines a node prints.
            lines = [line for line in s.logs(node).splitlines()
                     if ("ornithopter" in line and (" ERROR " in line or " WARN " in line))
                     or (line and not line[0].isspace() and not line.startswith("20"))]
            terminalreporter.write_line(f"--- {node}:")
            for line in lines[-15:]:
                terminalreporter.write_line("  " + line[:300])


@pytest.fixture(scope="module")
def peer(backend: str, domain_id: int):
    """An independent DDS peer of the selected backend on the module's domain."""
    from tests.integration.backends import make_peer

    p = make_peer(backend, domain_id)
    yield p
    p.close()

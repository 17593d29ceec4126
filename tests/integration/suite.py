"""Starts and stops the real node suite (the `ornithopter_ros` binaries) for a test module.

Each node is its own process, started as a ROS 2 user would:
`motor_node --ros-args -r __ns:=/left --params-file config/ornithopter.yaml -p key:=value`,
with `ROS_DOMAIN_ID` set to the module's fresh domain. Binaries are found in
`$ORNITHOPTER_BIN_DIR`, else in the release output of
`cargo build --release -p ornithopter_ros` (`$CARGO_TARGET_DIR` or `target/`).
stdout/stderr of every node go to files, readable while the suite runs. `stop()` sends
SIGINT, waits a bounded time, then kills: nothing outlives the module.

`ExternalSuite` stands for a suite the test run did not start (`--suite external`: the
node containers of tests/docker/compose.ci.yaml): the same names, its logs read from the
files the containers write (`$ORNITHOPTER_SUITE_LOGS/<node>.stderr`), no process control.
"""

from __future__ import annotations

import os
import pathlib
import re
import shutil
import signal
import subprocess
import time
from typing import Callable
from dataclasses import dataclass, field

from ..children import die_with_parent
from .interfaces import REPO

#: (binary, namespace or None, fully qualified node name), in start order.
NODES = [
    ("motor_node", "/left", "/left/motor"),
    ("motor_node", "/right", "/right/motor"),
    ("wing_node", "/left", "/left/wing"),
    ("wing_node", "/right", "/right/wing"),
    ("body_node", None, "/body"),
    ("aggregator_node", None, "/aggregator"),
    ("sim_clock_node", None, "/sim_clock"),
]

#: The shipped parameter file; `$ORNITHOPTER_PARAMS_FILE` replaces it (e.g. to run binaries
#: of another revision with its own file).
PARAMS_FILE = pathlib.Path(os.environ.get("ORNITHOPTER_PARAMS_FILE",
                                          REPO / "config" / "ornithopter.yaml"))

_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def bin_dir() -> pathlib.Path:
    """Where the node binaries are (see the module doc)."""
    env = os.environ.get("ORNITHOPTER_BIN_DIR")
    if env:
        return pathlib.Path(env)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release"


def missing_binaries() -> list[str]:
    d = bin_dir()
    return sorted({b for b, _, _ in NODES if not (d / b).is_file()})


#: Pause between the starts of two node processes, s. Seven RustDDS participants started
#: at the same instant made a Jazzy Fast DDS peer miss discovery data of some of them
#: (their `ros_discovery_info` sample, their first endpoints) in about two starts out of
#: three; started 0.2-0.5 s apart, in none of 13 (docs/ros.md, "ROS graph conventions").
START_GAP_S = 0.3


@dataclass
class Process:
    node: str
    popen: subprocess.Popen
    stdout: pathlib.Path
    stderr: pathlib.Path


@dataclass
class Suite:
    """A running node suite on `domain_id`; logs under `log_dir`."""

    #: Started by this test run (see `ExternalSuite`).
    external = False

    domain_id: int
    log_dir: pathlib.Path
    params: dict[str, object] = field(default_factory=dict)
    processes: dict[str, Process] = field(default_factory=dict)

    @property
    def checkpoint_dir(self) -> pathlib.Path:
        return self.log_dir / "checkpoints"

    def start(self) -> "Suite":
        missing = missing_binaries()
        if missing:
            raise FileNotFoundError(
                f"node binaries {missing} not in {bin_dir()}: run "
                "`cargo build --release -p ornithopter_ros` or set ORNITHOPTER_BIN_DIR")
        self.log_dir.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ)
        env["ROS_DOMAIN_ID"] = str(self.domain_id)
        env.setdefault("RUST_LOG", "info")
        env["NO_COLOR"] = "1"  # plain log lines: the tests search them
        # Checkpoints (kept by a node stopped mid-run, for a restart) stay in the log
        # directory and are removed by `stop`.
        env["ORNITHOPTER_CHECKPOINT_DIR"] = str(self.checkpoint_dir)
        overrides = []
        for key, value in self.params.items():
            overrides += ["-p", f"{key}:={_param_text(value)}"]
        for binary, ns, node in NODES:
            args = [str(bin_dir() / binary), "--ros-args"]
            if ns:
                args += ["-r", f"__ns:={ns}"]
            args += ["--params-file", str(PARAMS_FILE), *overrides]
            stem = node.strip("/").replace("/", "_")
            out = self.log_dir / f"{stem}.stdout"
            err = self.log_dir / f"{stem}.stderr"
            with open(out, "wb") as o, open(err, "wb") as e:
                popen = subprocess.Popen(args, stdout=o, stderr=e, stdin=subprocess.DEVNULL,
                                         env=env, cwd=REPO, start_new_session=True,
                                         preexec_fn=_as_background_job())
            self.processes[node] = Process(node, popen, out, err)
            time.sleep(START_GAP_S)
        return self

    def stderr(self, node: str) -> str:
        """Everything node `node` (e.g. `/left/motor`) wrote to stderr so far."""
        return self.processes[node].stderr.read_text(errors="replace")

    def logs(self, node: str) -> str:
        """stdout and stderr of `node` (log lines may go to either), ANSI colours removed."""
        p = self.processes[node]
        text = p.stdout.read_text(errors="replace") + p.stderr.read_text(errors="replace")
        return _ANSI.sub("", text)

    def all_logs(self, tail: int = 1500) -> str:
        """The last `tail` characters of every node's logs, for failure messages."""
        return "\n".join(f"--- {n}:\n{self.logs(n)[-tail:]}" for n in self.processes)

    def wait_log(self, node: str, predicate, timeout: float) -> str:
        """Waits until `predicate(logs)` holds for `node`'s logs; returns them."""
        deadline = time.monotonic() + timeout
        while True:
            text = self.logs(node)
            if predicate(text):
                return text
            if time.monotonic() > deadline:
                raise AssertionError(f"{node}: expected log output not seen within "
                                     f"{timeout} s; log tail:\n{text[-2000:]}")
            time.sleep(0.1)

    def dead(self) -> dict[str, int]:
        """Nodes that have exited, with their exit status."""
        return {n: p.popen.returncode for n, p in self.processes.items()
                if p.popen.poll() is not None}

    def stop(self, timeout: float = 5.0) -> dict[str, int | None]:
        """SIGINT to every node, then SIGKILL to whatever is still alive after `timeout` s.
        Returns the exit status of each node."""
        for p in self.processes.values():
            if p.popen.poll() is None:
                _signal_group(p.popen, signal.SIGINT)
        deadline = time.monotonic() + timeout
        for p in self.processes.values():
            try:
                p.popen.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                _signal_group(p.popen, signal.SIGKILL)
                p.popen.wait(5.0)
        shutil.rmtree(self.checkpoint_dir, ignore_errors=True)
        return {n: p.popen.returncode for n, p in self.processes.items()}


def stop_process(popen: subprocess.Popen, timeout: float = 5.0) -> int | None:
    """SIGINT to a node process started in its own session, SIGKILL after `timeout` s."""
    if popen.poll() is None:
        _signal_group(popen, signal.SIGINT)
        try:
            popen.wait(timeout)
        except subprocess.TimeoutExpired:
            _signal_group(popen, signal.SIGKILL)
            popen.wait(5.0)
    return popen.returncode


def _as_background_job() -> Callable[[], None]:
    """A `preexec_fn` that starts a node as a background job of a script would be: SIGINT
    ignored (and an ignored disposition survives exec). The node binaries catch it
    themselves, as rclcpp does, so Ctrl-C and `ros2 launch` still stop them
    (nodes/ros/src/stop_signal.rs). The node gets SIGTERM when the test process dies before
    its teardown (tests/children.py)."""
    on_parent_death = die_with_parent(signal.SIGTERM)

    def prepare() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        on_parent_death()

    return prepare


def _signal_group(popen: subprocess.Popen, sig: int) -> None:
    """Signals the node's own process group (it was started in a new session)."""
    try:
        os.killpg(popen.pid, sig)
    except ProcessLookupError:
        pass


def _param_text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


@dataclass
class ExternalSuite:
    """A node suite started by someone else (one container per node) on `domain_id`, each
    node writing its stdout and stderr to `log_dir/<node>.stderr` (`/left/motor` ->
    `left_motor.stderr`). Tests that need to signal or watch the node processes skip."""

    domain_id: int
    log_dir: pathlib.Path
    params: dict[str, object] = field(default_factory=dict)
    #: No processes of ours; `Suite` code paths iterate over this.
    processes: dict[str, Process] = field(default_factory=dict)
    external = True

    def start(self) -> "ExternalSuite":
        return self

    def _path(self, node: str) -> pathlib.Path:
        names = {fqn for _, _, fqn in NODES}
        if node not in names:
            raise KeyError(f"no node {node} in the suite; known: {sorted(names)}")
        return self.log_dir / (node.strip("/").replace("/", "_") + ".stderr")

    def stderr(self, node: str) -> str:
        path = self._path(node)
        return path.read_text(errors="replace") if path.exists() else ""

    def logs(self, node: str) -> str:
        return _ANSI.sub("", self.stderr(node))

    def all_logs(self, tail: int = 1500) -> str:
        return "\n".join(f"--- {fqn}:\n{self.logs(fqn)[-tail:]}" for _, _, fqn in NODES)

    wait_log = Suite.wait_log

    def dead(self) -> dict[str, int]:
        """Not observable from here: the containers' exit status is checked by whoever
        started them (tests/docker/ci.sh)."""
        return {}

    def stop(self, timeout: float = 5.0) -> dict[str, int | None]:
        """Nothing to stop: the suite's owner stops it."""
        return {}

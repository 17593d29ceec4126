"""Fixtures of the Fast DDS peer tests: the peer executable, built once per run."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

from tests.integration.interfaces import REPO

from . import build


@pytest.fixture(scope="session")
def fastdds_peer() -> pathlib.Path:
    """The built Fast DDS peer. Skipped where Fast DDS is not installed, except in CI
    (`CI` set), where tests/run_all.sh installs it and its absence is a failure."""
    missing = build.missing_tools()
    if missing:
        message = f"Fast DDS peer needs {missing} (see tests/apt-packages.txt)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return build.build(target / "fastdds-peer")


def start_peer(exe: pathlib.Path, *args: str) -> subprocess.Popen:
    """Starts the peer with `args`; its JSON event lines are read by `events`."""
    return subprocess.Popen([str(exe), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)


def events(proc: subprocess.Popen, timeout: float) -> tuple[int, list[dict], str]:
    """Waits for the peer to exit (killing it after `timeout` s): exit status, its events
    in order, its stderr."""
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
    parsed = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return proc.returncode, parsed, err

"""Builds the Fast DDS peer (`peer.cpp`) during the test run.

Steps: write the IDL of the ROS types the peer exchanges (from the same registry the Cyclone
peer uses, so both peers share one definition of every message), generate its C++ type
support with Debian's `fastddsgen`, compile against Debian's `libfastrtps-dev`. The output
goes to a directory named after a hash of every input, so an unchanged peer is not rebuilt.
"""

from __future__ import annotations

import hashlib
import pathlib
import shutil
import subprocess

from tests.integration import interfaces

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = HERE / "peer.cpp"
#: ROS types the peer uses (plus everything they embed).
TYPES = ["geometry_msgs/msg/WrenchStamped", "ornithopter_msgs/msg/MotorState",
         "std_msgs/msg/Float64"]
IDL_NAME = "RosTypes.idl"


def missing_tools() -> list[str]:
    """Tools of the build that are not installed (see tests/apt-packages.txt)."""
    need = ["fastddsgen", "g++"]
    missing = [t for t in need if shutil.which(t) is None]
    if not pathlib.Path("/usr/include/fastdds/dds/domain/DomainParticipant.hpp").is_file():
        missing.append("libfastrtps-dev")
    return missing


def build(cache_root: pathlib.Path) -> pathlib.Path:
    """The path of the built peer executable (building it if needed)."""
    idl = interfaces.idl(TYPES)
    digest = hashlib.sha256((idl + SOURCE.read_text()).encode()).hexdigest()[:16]
    out = cache_root / digest
    exe = out / "fastdds_peer"
    if exe.is_file():
        return exe
    out.mkdir(parents=True, exist_ok=True)
    (out / IDL_NAME).write_text(idl)
    _run(["fastddsgen", "-replace", "-d", str(out), str(out / IDL_NAME)], out)
    stem = IDL_NAME.removesuffix(".idl")
    _run(["g++", "-std=c++17", "-O1", "-o", str(exe) + ".tmp", str(SOURCE),
          str(out / f"{stem}.cxx"), str(out / f"{stem}PubSubTypes.cxx"),
          f"-I{out}", "-lfastrtps", "-lfastcdr", "-lpthread"], out)
    pathlib.Path(str(exe) + ".tmp").rename(exe)
    return exe


def _run(cmd: list[str], cwd: pathlib.Path) -> None:
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n"
                           f"{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")

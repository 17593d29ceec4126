"""docker/Dockerfile, its ignore file, entry point and the ament package `ornithopter`:
the recipe builds what the suite needs from pinned inputs, installs it where
`ros2 run`/`ros2 launch` find it, and ships no compiler in the runtime image.

No Docker engine here: the Dockerfile is read as text (instructions joined over line
continuations) and held to the stage layout docs/docker.md describes."""

from __future__ import annotations

import json
import re
import shlex
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import pytest

from contract import BINARIES

#: Stages in order; the last is the default target.
STAGES = ["rust-build", "ros-build", "runtime", "viewer", "suite"]
#: What must never be installed into or copied to the runtime image.
COMPILERS = re.compile(r"\b(build-essential|gcc|g\+\+|clang|rustup|rustc|cargo|cmake)\b")


@dataclass
class Stage:
    name: str
    base: str
    #: (instruction, arguments) in order, continuation lines joined.
    instructions: list[tuple[str, str]] = field(default_factory=list)

    def args(self, instruction: str) -> list[str]:
        return [a for i, a in self.instructions if i == instruction]


def _instructions(text: str) -> list[tuple[str, str]]:
    out, current = [], ""
    for raw in text.splitlines():
        line = raw.strip()
        if not current and (not line or line.startswith("#")):
            continue
        if current and line.startswith("#"):
            continue  # a comment inside a continued instruction
        if line.endswith("\\"):
            current += line[:-1] + " "
            continue
        current += line
        word, _, rest = current.partition(" ")
        out.append((word.upper(), rest.strip()))
        current = ""
    return out


@pytest.fixture(scope="module")
def dockerfile(repo):
    """(global ARG defaults, stages) of docker/Dockerfile."""
    args: dict[str, str] = {}
    stages: list[Stage] = []
    for instruction, rest in _instructions((repo / "docker" / "Dockerfile").read_text()):
        if instruction == "FROM":
            m = re.fullmatch(r"(\S+)\s+AS\s+(\S+)", rest, flags=re.IGNORECASE)
            assert m, f"unnamed stage: FROM {rest}"
            stages.append(Stage(m.group(2), m.group(1)))
        elif not stages:
            assert instruction == "ARG", f"{instruction} before the first FROM"
            name, _, default = rest.partition("=")
            args[name] = default
        else:
            stages[-1].instructions.append((instruction, rest))
    return args, stages


@pytest.fixture(scope="module")
def stages(dockerfile):
    return {s.name: s for s in dockerfile[1]}


def _resolve(base: str, args: dict[str, str]) -> str:
    return re.sub(r"\$\{(\w+)\}", lambda m: args[m.group(1)], base)


def test_stage_layout(dockerfile):
    """rust-build, ros-build, runtime, viewer, suite in that order: the default target
    (`docker build` without --target) is the suite image, built on runtime."""
    _, stages = dockerfile
    assert [s.name for s in stages] == STAGES
    by_name = {s.name: s for s in stages}
    assert by_name["suite"].base == "runtime"
    assert by_name["viewer"].base == "runtime"


def test_external_bases_are_official_jazzy_images_pinned_by_digest(dockerfile):
    """Every stage not built on another stage starts from the official ros:jazzy image,
    fixed by its index digest (a tag alone moves with every rebuild upstream); the build
    stages use ros-base, the runtime ros-core of the same distribution."""
    args, stages = dockerfile
    names = {s.name for s in stages}
    for stage in stages:
        if stage.base in names:
            continue
        image = _resolve(stage.base, args)
        assert re.fullmatch(r"ros:jazzy-ros-(base|core)-noble@sha256:[0-9a-f]{64}", image), \
            f"{stage.name}: {image}"
    assert "ros-base" in _resolve(stages[0].base, args)
    assert "ros-core" in _resolve(next(s for s in stages if s.name == "runtime").base, args)


def test_rust_toolchain_is_pinned_and_verified(stages, repo):
    """rustup-init comes from a versioned archive URL and is checked against a sha256 per
    architecture before it runs; the toolchain is a fixed release, at least the
    workspace's rust-version; cargo builds with --locked (Cargo.lock's versions)."""
    rust = stages["rust-build"]
    args = dict(a.partition("=")[::2] for a in rust.args("ARG"))
    assert re.fullmatch(r"\d+\.\d+\.\d+", args["RUSTUP_VERSION"])
    for arch in ("X86_64", "AARCH64"):
        assert re.fullmatch(r"[0-9a-f]{64}", args[f"RUSTUP_SHA256_{arch}"]), arch
    run = " ".join(rust.args("RUN"))
    assert "rustup/archive/${RUSTUP_VERSION}/" in run
    assert "sha256sum --check" in run
    assert run.index("sha256sum --check") < run.index("/tmp/rustup-init -y")
    toolchain = tuple(int(x) for x in args["RUST_TOOLCHAIN"].split("."))
    assert len(toolchain) == 3
    workspace = tomllib.loads((repo / "Cargo.toml").read_text())
    minimum = tuple(int(x) for x in workspace["workspace"]["package"]["rust-version"].split("."))
    assert toolchain[:len(minimum)] >= minimum
    assert "cargo build --release --locked" in run


def test_binaries_built_copied_and_installed_agree(stages, repo):
    """The binaries the rust stage's output is copied from, the ament package installs,
    and the contract names (every suite node's binary and the CLI) are one list."""
    copied = []
    for arg in stages["ros-build"].args("COPY"):
        if arg.startswith("--from=rust-build") and "/target/release/" in arg:
            *sources, _dest = arg.split()[1:]
            copied += [s.rsplit("/", 1)[1] for s in sources]
    assert sorted(copied) == sorted(BINARIES)
    cmake = (repo / "docker" / "ament" / "ornithopter" / "CMakeLists.txt").read_text()
    listed = re.search(r"set\(_binaries\s([^)]*)\)", cmake).group(1).split()
    assert sorted(listed) == sorted(BINARIES)


def test_cargo_builds_the_packages_that_own_the_binaries(stages, repo):
    """`cargo build -p ornithopter_ros --bins -p ornithopter`: each node binary is a bin
    target of nodes/ros (src/bin/NAME.rs or a [[bin]] entry), and `ornithopter` is the
    CLI crate's binary."""
    run = " ".join(stages["rust-build"].args("RUN"))
    assert "-p ornithopter_ros --bins" in run and "-p ornithopter" in run
    ros = tomllib.loads((repo / "nodes" / "ros" / "Cargo.toml").read_text())
    assert ros["package"]["name"] == "ornithopter_ros"
    declared = {b["name"] for b in ros.get("bin", [])}
    bin_dir = repo / "nodes" / "ros" / "src" / "bin"
    found = declared | ({p.stem for p in bin_dir.glob("*.rs")} if bin_dir.is_dir() else set())
    for binary in BINARIES:
        if binary != "ornithopter":
            assert binary in found, f"nodes/ros has no binary {binary}"
    cli = tomllib.loads((repo / "crates" / "cli" / "Cargo.toml").read_text())
    assert cli["package"]["name"] == "ornithopter"


def test_copied_sources_exist(dockerfile, repo):
    """Every COPY from the build context names a file or directory of the repository."""
    _, stages = dockerfile
    for stage in stages:
        for arg in stage.args("COPY"):
            if arg.startswith("--from="):
                continue
            *sources, _dest = shlex.split(arg)
            for source in sources:
                if source == ".":
                    continue
                assert (repo / source).exists(), f"{stage.name}: COPY {source}"


def test_runtime_has_no_toolchain(stages):
    """Nothing installed into runtime, viewer or suite is a compiler or build tool, and
    the runtime copies only the install tree (and, with ROS_FROM=wheels, the wheels'
    venv) from ros-build (not the rust stage); a final check in the image fails the build
    if rustc or cargo is present."""
    for name in ("runtime", "viewer", "suite"):
        for instruction, arg in stages[name].instructions:
            if instruction == "RUN" and "apt-get install" in arg:
                assert not COMPILERS.search(arg), f"{name}: {arg}"
            if instruction == "COPY" and arg.startswith("--from="):
                assert arg.startswith(("--from=ros-build /opt/ornithopter ",
                                       "--from=ros-build /opt/ros-wheels ")), f"{name}: {arg}"
    runtime_run = " ".join(stages["runtime"].args("RUN"))
    assert "command -v rustc" in runtime_run and "exit 1" in runtime_run


def test_colcon_builds_messages_and_package_into_the_copied_prefix(stages):
    """colcon installs ornithopter_msgs and ornithopter into /opt/ornithopter, the tree
    the runtime copies and its entry point sources."""
    run = " ".join(stages["ros-build"].args("RUN"))
    assert "colcon build" in run
    assert "--install-base /opt/ornithopter" in run
    assert "--merge-install" in run
    copies = stages["ros-build"].args("COPY")
    assert "msgs/ src/ornithopter_msgs/" in copies
    assert "docker/ament/ornithopter/ src/ornithopter/" in copies


def test_runtime_environment_and_entry_point(stages, repo):
    """The entry point sources ROS and the install tree and then runs the command; the
    integration suite finds the installed binaries through ORNITHOPTER_BIN_DIR, which is
    where the ament package puts them (lib/ornithopter)."""
    runtime = stages["runtime"]
    env = " ".join(runtime.args("ENV"))
    assert "ORNITHOPTER_BIN_DIR=/opt/ornithopter/lib/ornithopter" in env
    assert "RMW_IMPLEMENTATION=rmw_fastrtps_cpp" in env
    assert "CYCLONEDDS_URI=file:///opt/ornithopter/cyclonedds.xml" in env
    entry = (repo / "docker" / "entrypoint.sh").read_text()
    lines = [line.strip() for line in entry.splitlines()
             if line.strip() and not line.strip().startswith("#")]
    assert lines[0] == "set -e"
    assert 'source "/opt/ros/${ROS_DISTRO}/setup.bash"' in lines
    assert "source /opt/ornithopter/setup.bash" in lines
    assert lines[-1] == 'exec "$@"'
    assert runtime.args("ENTRYPOINT") == ['["/bin/bash", "/opt/ornithopter/entrypoint.sh"]']


def test_dockerignore_keeps_build_outputs_out(repo):
    """The Dockerfile-specific ignore file (BuildKit reads docker/Dockerfile.dockerignore
    for docker/Dockerfile) keeps target/, .git and the venv out of the context."""
    lines = (repo / "docker" / "Dockerfile.dockerignore").read_text().splitlines()
    entries = {line.strip() for line in lines if line.strip() and not line.startswith("#")}
    assert {".git", ".venv", "target"} <= entries


def test_ament_package_manifest(repo):
    """package.xml (format 3) names the package `ornithopter`, builds with ament_cmake
    and depends at run time on the interfaces and the launch tools it uses."""
    root = ET.parse(repo / "docker" / "ament" / "ornithopter" / "package.xml").getroot()
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == "ornithopter"
    assert root.findtext("buildtool_depend") == "ament_cmake"
    assert root.findtext("export/build_type") == "ament_cmake"
    exec_depends = {e.text for e in root.findall("exec_depend")}
    assert {"ornithopter_msgs", "launch", "launch_ros", "robot_state_publisher"} <= exec_depends


def test_ament_package_installs_config_and_launch(repo):
    """The package installs every file the launch file reads from share/ornithopter/config
    and the launch file under share/ornithopter/launch, from files that exist."""
    cmake = (repo / "docker" / "ament" / "ornithopter" / "CMakeLists.txt").read_text()
    files = re.search(r"set\(_config_files ([^)]*)\)", cmake).group(1).split()
    assert sorted(files) == ["ornithopter.rviz", "ornithopter.urdf", "ornithopter.yaml"]
    for name in files:
        assert (repo / "config" / name).is_file(), name
    assert "DESTINATION share/${PROJECT_NAME}/config" in cmake
    assert re.search(r"launch/ornithopter\.launch\.py\"\s+DESTINATION share/\$\{PROJECT_NAME\}"
                     r"/launch", cmake)
    assert "DESTINATION lib/${PROJECT_NAME}" in cmake


def test_viewer_runs_rviz_on_the_installed_view_with_sim_time(stages):
    """The viewer starts rviz2 with the view the ament package installs
    (share/ornithopter/config) and use_sim_time, since every stamp of the suite, /tf
    included, is sim time from /clock (wall time would age every transform out)."""
    (cmd,) = stages["viewer"].args("CMD")
    argv = json.loads(cmd)
    assert argv[:3] == ["rviz2", "-d",
                        "/opt/ornithopter/share/ornithopter/config/ornithopter.rviz"]
    assert argv[3:] == ["--ros-args", "-p", "use_sim_time:=true"]
    run = " ".join(stages["viewer"].args("RUN"))
    assert '"ros-${ROS_DISTRO}-rviz2"' in run

"""tests/integration/backends/rclpy_backend.py, checked without ROS: it is read as Python
source (rclpy is not importable here), so that the container's run of the integration
suite does not fail on an interface mismatch with the backend registry or `base.Peer`."""

from __future__ import annotations

import ast

import pytest

BACKENDS = ("tests", "integration", "backends")


@pytest.fixture(scope="module")
def backend(repo):
    path = repo.joinpath(*BACKENDS, "rclpy_backend.py")
    return ast.parse(path.read_text(), filename=str(path))


@pytest.fixture(scope="module")
def base(repo):
    path = repo.joinpath(*BACKENDS, "base.py")
    return ast.parse(path.read_text(), filename=str(path))


def _class(tree: ast.Module, name: str) -> ast.ClassDef:
    (cls,) = [n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == name]
    return cls


def _methods(cls: ast.ClassDef) -> dict[str, ast.FunctionDef]:
    return {n.name: n for n in cls.body if isinstance(n, ast.FunctionDef)}


def _signature(f: ast.FunctionDef) -> tuple:
    a = f.args
    return ([x.arg for x in a.posonlyargs + a.args], [x.arg for x in a.kwonlyargs],
            [ast.unparse(d) for d in a.defaults], [ast.unparse(d) for d in a.kw_defaults])


def test_entry_point(backend):
    """`make_peer(domain_id)` at module level returns the backend's Peer class, as
    `backends.make_peer` calls it."""
    functions = {n.name: n for n in backend.body if isinstance(n, ast.FunctionDef)}
    make_peer = functions["make_peer"]
    assert [a.arg for a in make_peer.args.args] == ["domain_id"]
    (ret,) = [n for n in ast.walk(make_peer) if isinstance(n, ast.Return)]
    assert isinstance(ret.value, ast.Call) and ast.unparse(ret.value.func) == "RclpyPeer"


def test_peer_implements_the_interface_with_its_signatures(backend, base):
    """RclpyPeer subclasses Peer, has the name `rclpy` the registry and `--backend` use,
    and defines every method of base.Peer (abstract or not, unsubscribe included) with the
    same parameters and defaults."""
    peer = _class(backend, "RclpyPeer")
    assert [ast.unparse(b) for b in peer.bases] == ["Peer"]
    names = [n for n in peer.body if isinstance(n, ast.Assign)
             and ast.unparse(n.targets[0]) == "name"]
    assert names and ast.literal_eval(names[0].value) == "rclpy"
    ours = _methods(peer)
    for name, method in _methods(_class(base, "Peer")).items():
        if name.startswith("__"):
            continue
        assert name in ours, f"RclpyPeer lacks {name}"
        assert _signature(ours[name]) == _signature(method), name


def test_imports_only_ros_and_the_standard_library(backend):
    """The backend imports rclpy, rosidl_runtime_py, the standard library and its own
    package, all present in the Jazzy image; nothing from the Cyclone backend."""
    allowed = {"__future__", "importlib", "itertools", "os", "threading", "time", "typing",
               "rclpy", "rosidl_runtime_py"}
    for node in ast.walk(backend):
        if isinstance(node, ast.Import):
            roots = {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                assert node.module == "base", f"line {node.lineno}: relative import"
                continue
            roots = {node.module.split(".")[0]}
        else:
            continue
        assert roots <= allowed, f"line {node.lineno}: {roots - allowed}"

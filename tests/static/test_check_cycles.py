"""`.ci/check_cycles.py` finds module rings, and only rings.

Each test writes a small crate to a temporary directory and runs the script on it with
`--root`: a ring must fail naming every module on it, an acyclic graph must pass. The last
test runs it on this repository.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
from pathlib import PurePosixPath

REPO = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = REPO / ".ci" / "check_cycles.py"


def crate(tmp_path: pathlib.Path, files: dict) -> pathlib.Path:
    """A package `demo` under tmp_path with the given source files (paths relative to its
    `src` directory, a nested one as a `PurePosixPath`)."""
    (tmp_path / "Cargo.toml").write_text('[package]\nname = "demo"\nversion = "0.1.0"\n')
    for rel, text in files.items():
        path = tmp_path / "src" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def check(root: pathlib.Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(SCRIPT), "--root", str(root)], capture_output=True, text=True
    )


def test_a_ring_of_three_siblings_is_named(tmp_path):
    """a → b → c → a through `use crate::`, `super::` and a path in code: fails, naming
    the ring in order with the file and line of each use."""
    root = crate(
        tmp_path,
        {
            "lib.rs": "mod a;\nmod b;\nmod c;\n",
            "a.rs": "use crate::b::B;\npub struct A;\n",
            "b.rs": "use super::c;\npub struct B;\nfn f() { c::g(); }\n",
            "c.rs": "pub fn g() { let _ = crate::a::A; }\n",
        },
    )
    out = check(root)
    assert out.returncode == 1, out.stdout
    assert "crate::a -> crate::b -> crate::c -> crate::a" in out.stderr
    assert "a.rs:1" in out.stderr and "c.rs:1" in out.stderr


def test_a_re_export_is_followed_to_the_defining_module(tmp_path):
    """The root re-exports `b::B`; `a` uses `crate::B` and `b` uses `crate::a::A`: the
    reference through the re-export is an edge to `b`, so a ↔ b is a ring, not an edge to
    the root."""
    root = crate(
        tmp_path,
        {
            "lib.rs": "mod a;\nmod b;\npub use b::B;\n",
            "a.rs": "use crate::B;\npub struct A;\n",
            "b.rs": "pub struct B(crate::a::A);\n",
        },
    )
    out = check(root)
    assert out.returncode == 1
    assert "crate::a -> crate::b -> crate::a" in out.stderr


def test_parent_and_child_using_each_other_is_a_ring(tmp_path):
    """A `mod.rs` calling its child while the child uses an item of the `mod.rs` is a
    ring; comments and strings that name modules are not references."""
    root = crate(
        tmp_path,
        {
            "lib.rs": "mod p;\n",
            PurePosixPath("p", "mod.rs"): "mod q;\npub struct S;\npub fn f() { q::g(); }\n",
            PurePosixPath("p", "q.rs"): "pub fn g() { let _ = super::S; }\n",
        },
    )
    out = check(root)
    assert out.returncode == 1
    assert "crate::p -> crate::p::q -> crate::p" in out.stderr


def test_a_layered_crate_passes(tmp_path):
    """A facade root re-exporting from layers that only use lower layers, inline test
    modules using `super::*`, and module names in comments and strings: acyclic."""
    root = crate(
        tmp_path,
        {
            "lib.rs": "mod base;\nmod top;\npub use top::T;\npub use base::B;\n",
            "base.rs": (
                "// crate::top is above this module\npub struct B;\n"
                'const NAME: &str = "crate::top::T";\n'
                "#[cfg(test)]\nmod tests {\n    use super::*;\n    fn t() { let _ = B; }\n}\n"
            ),
            "top.rs": "use crate::base::B;\npub struct T(B);\n",
        },
    )
    out = check(root)
    assert out.returncode == 0, out.stderr


def test_the_repository_is_acyclic():
    """Every crate of this workspace has an acyclic module graph."""
    out = check(REPO)
    assert out.returncode == 0, out.stderr

#!/usr/bin/env python3
"""The repository explains itself: every file a comment or document names must exist here.

Scans every tracked (and new, not ignored) text file of the repository and fails with the
list of offenders when
- a path-like reference (`docs/model.md`, `nodes/wing/src/aero.rs`, a Markdown link target)
  names no file or directory of the repository, resolved against the repository root, the
  referring file's directory or any directory between them; or
- a file mentions the design notes that lived outside the repository (the two upper-case
  notes named in `FORBIDDEN` below) or the directory they lived in: the model is specified in
  docs/model.md and the design in docs/architecture.md.

Run from anywhere: `python3 .ci/check_refs.py` (exit status 0 = clean, 1 = offenders listed).
tests/run_all.sh runs it after the lint and doc checks.
"""

from __future__ import annotations

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Built from parts so that this file does not match itself.
FORBIDDEN = re.compile(
    r"\b(?:" + "MODEL" + r"|" + "DESIGN" + r")\.md\b|\.\./" + "shared" + r"\b|/work/" + "shared"
)

# File name endings that make a token a file reference.
EXTENSIONS = (
    "md|rs|py|toml|yaml|yml|msg|sh|xml|urdf|xacro|rviz|txt|json|cpp|hpp|h|idl|cfg|ini"
)
# A relative path with at least one directory part, ending in a known extension.
PATH_TOKEN = re.compile(
    r"(?<![\w$.{}<>*/~:@-])((?:\.{1,2}/)*(?:[\w.-]+/)+[\w.-]+\.(?:" + EXTENSIONS + r"))(?![\w/])"
)
# Markdown link targets: [text](target) or [text](target#anchor).
MD_LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)\s]*)?\)")

# Prefixes of paths that name outputs, install locations (a colcon `share/` tree) or places
# outside the repository, not repository files.
OUTPUT_PREFIXES = ("out/", "target/", ".venv/", "build/", "install/", "log/", "share/", "/")
# Upper-case placeholders of command synopses (`DIR/summary.md`, `src/bin/NAME.rs`).
PLACEHOLDERS = {"DIR", "NAME", "FILE", "CRATE", "KEY", "SIDE", "NS", "OUT"}
# ROS interface paths (`std_msgs/msg/Header.msg`) name installed packages, not our files.
ROS_PACKAGE = re.compile(r"^[a-z0-9_]+_(?:msgs|interfaces)/")
# Files not scanned: generated or third-party content.
SKIP_FILES = {"Cargo.lock"}


def tracked_files() -> list[pathlib.Path]:
    """Tracked and new (not ignored) files of the repository."""
    try:
        out = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
            cwd=ROOT,
            check=True,
            capture_output=True,
        ).stdout.decode()
        names = [n for n in out.split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", "target", ".venv", "out", "__pycache__"}
        names = [
            str(p.relative_to(ROOT))
            for p in ROOT.rglob("*")
            if p.is_file() and not skip.intersection(p.relative_to(ROOT).parts)
        ]
    return [ROOT / n for n in sorted(set(names)) if (ROOT / n).is_file()]


def read_text(path: pathlib.Path) -> str | None:
    """The file's text, or None for a binary file."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def resolves(token: str, referrer: pathlib.Path) -> bool:
    """`token` names an existing path from the root, the referrer's directory or any
    directory between the two (a crate's own `tests/`, a doc's sibling `parameters.md`)."""
    directory = referrer.parent
    while True:
        if (directory / token).exists():
            return True
        if directory == ROOT or ROOT not in directory.parents:
            break
        directory = directory.parent
    return (ROOT / token).exists()


def references(text: str) -> list[tuple[int, str]]:
    """(line number, token) of every path-like reference in `text`."""
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        tokens = {m.group(1) for m in PATH_TOKEN.finditer(line)}
        for m in MD_LINK.finditer(line):
            target = m.group(1)
            # Not a URL (`https:`) nor a rustdoc intra-doc link (`crate::jet::Jet`).
            if not re.match(r"^[a-z][a-z0-9+.-]*:", target) and "::" not in target:
                tokens.add(target)
        for token in sorted(tokens):
            parts = re.split(r"[/.]", token)
            if (
                token.startswith(OUTPUT_PREFIXES)
                or f"{token}/" in OUTPUT_PREFIXES
                or PLACEHOLDERS.intersection(parts)
                or ROS_PACKAGE.match(token)
            ):
                continue
            found.append((number, token))
    return found


def check() -> list[str]:
    """Every offence, as `path:line: reason`."""
    problems = []
    for path in tracked_files():
        rel = path.relative_to(ROOT)
        if rel.name in SKIP_FILES:
            continue
        text = read_text(path)
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), start=1):
            if FORBIDDEN.search(line) and path != pathlib.Path(__file__).resolve():
                problems.append(
                    f"{rel}:{number}: names a note outside the repository "
                    f"(point into docs/model.md or docs/architecture.md instead)"
                )
        for number, token in references(text):
            if not resolves(token, path):
                problems.append(f"{rel}:{number}: `{token}` does not exist in the repository")
    return problems


def main() -> int:
    problems = check()
    for p in problems:
        print(p)
    if problems:
        print(f"check_refs: {len(problems)} reference(s) to fix", file=sys.stderr)
        return 1
    print("check_refs: every reference resolves inside the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main())

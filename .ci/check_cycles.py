#!/usr/bin/env python3
"""No module of a crate depends on itself around a ring: the module graph of every crate is
acyclic.

For every crate target of the workspace (a package's library and binary roots `lib.rs`
and `main.rs` in its `src` directory, and each file of its `src/bin`, `tests`, `examples`
and `benches` directories) the module tree is followed
from the root through its `mod name;` declarations (and `#[path]` attributes), and every
reference from one module to another is an edge:

- `use` trees, expanded (`use crate::a::{b, c::d}`, `use super::*`, `pub use child::X`);
- paths in code that start with `crate::`, `$crate::`, `super::` or `self::`;
- paths that start with the name of a child module (`child::f()`, `use child::X`).

A path resolves to the deepest module it names (`crate::sweep::point::run_point` is the
module `sweep::point`, `crate::Base` the crate root), so a re-export does not hide where an
item lives. Inline modules (`mod tests { .. }`) count as the file that holds them.
Comments, strings and character literals are ignored.

A module that uses another which (directly or around a ring of modules) uses it back is a
cycle: the script names the ring with its files and fails. Parent and child are no
exception: a `mod.rs` that calls into its child while the child uses items of the `mod.rs`
is a cycle too (move the shared items into a module of their own).

Run from anywhere: `python3 .ci/check_cycles.py` (exit status 0 = acyclic, 1 = cycles
listed; `--graph` also prints every crate's module graph). tests/run_all.sh runs it beside
.ci/check_refs.py; tests/static/test_check_cycles.py checks that it finds rings.
"""

from __future__ import annotations

import pathlib
import re
import sys
from dataclasses import dataclass, field

ROOT = pathlib.Path(__file__).resolve().parents[1]
SKIP_DIRS = {"target", ".git", ".venv", "out", "node_modules"}


# --- Rust source, stripped of comments and literals -------------------------------------


def strip(src: str) -> str:
    """`src` with comments removed and string/char literals emptied (offsets kept: every
    removed character becomes a space, newlines stay)."""
    out = list(src)
    n = len(src)
    i = 0

    def blank(a: int, b: int) -> None:
        for k in range(a, min(b, n)):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif src.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            blank(i, j)
            i = j
        elif c in "rb" and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")):
            m = re.match(r'(?:br|rb|r)(#*)"', src[i:])
            if m:
                close = '"' + m.group(1)
                j = src.find(close, i + m.end())
                j = n if j < 0 else j + len(close)
                blank(i, j)
                i = j
            elif src.startswith('b"', i):
                i = skip_string(src, i + 1, blank)
            elif src.startswith("b'", i):
                i = skip_char(src, i + 1, blank)
            else:
                i += 1
        elif c == '"':
            i = skip_string(src, i, blank)
        elif c == "'":
            i = skip_char(src, i, blank)
        else:
            i += 1
    return "".join(out)


def skip_string(src: str, i: int, blank) -> int:
    """Blanks the string literal starting at the quote `src[i]`; returns the index after it."""
    j = i + 1
    while j < len(src) and src[j] != '"':
        j += 2 if src[j] == "\\" else 1
    blank(i, j + 1)
    return j + 1


def skip_char(src: str, i: int, blank) -> int:
    """Blanks a character literal at `src[i]` (a quote); a lifetime (`'a`) is left alone."""
    if src.startswith("\\", i + 1):
        j = src.find("'", i + 2)
        j = len(src) if j < 0 else j
        blank(i, j + 1)
        return j + 1
    if i + 2 < len(src) and src[i + 2] == "'":
        blank(i, i + 3)
        return i + 3
    return i + 1


# --- Module trees ---------------------------------------------------------------------


@dataclass(eq=False)
class Module:
    """One module: its path from the crate root, its file, its child modules."""

    path: tuple[str, ...]
    file: pathlib.Path
    children: dict[str, "Module"] = field(default_factory=dict)
    # Inline modules are part of their file: `owner` is the file's module.
    owner: "Module | None" = None
    # Names its `use` declarations bring in (and may re-export): name → path; glob imports.
    imports: dict[str, list[str]] = field(default_factory=dict)
    globs: list[list[str]] = field(default_factory=list)
    # Stripped source of its file (to tell an item defined here from an imported one).
    code: str = ""

    def file_module(self) -> "Module":
        return self.owner.file_module() if self.owner else self


@dataclass
class Crate:
    """One crate target: its root module and every module by path."""

    name: str
    root: Module
    modules: dict[tuple[str, ...], Module] = field(default_factory=dict)
    # (file module path, stripped source, [(start, end, module)] spans of inline modules).
    sources: list[tuple[Module, str, list[tuple[int, int, Module]]]] = field(default_factory=list)


PATH_ATTR = re.compile(r'#\[path\s*=\s*"([^"]+)"\]')
MOD_DECL = re.compile(
    r"(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))?\s+)?\bmod\s+([A-Za-z_]\w*)\s*([;{])"
)


def child_file(parent: pathlib.Path, is_dir_owner: bool, name: str) -> pathlib.Path | None:
    """The file of `mod name;` declared in `parent`."""
    base = parent.parent if is_dir_owner else parent.with_suffix("")
    for cand in (base / f"{name}.rs", base / name / "mod.rs"):
        if cand.is_file():
            return cand
    return None


def load_module(crate: Crate, module: Module, dir_owner: bool) -> None:
    """Reads the module's file: its inline modules and child files, recursively."""
    raw = module.file.read_text(encoding="utf-8")
    code = strip(raw)
    module.code = code
    spans: list[tuple[int, int, Module]] = []
    # Inline modules: a stack of (brace depth at which it closes, module).
    stack: list[tuple[int, Module]] = []
    depth = 0
    decls = {m.start(): m for m in MOD_DECL.finditer(code)}
    i = 0
    while i < len(code):
        m = decls.get(i)
        current = stack[-1][1] if stack else module
        if m is not None:
            name, kind = m.group(1), m.group(2)
            if kind == "{":
                inline = Module(current.path + (name,), module.file, owner=module, code=code)
                current.children[name] = inline
                crate.modules[inline.path] = inline
                depth += 1
                stack.append((depth, inline))
                spans.append((m.end(), -1, inline))
                i = m.end()
                continue
            # `mod name;`: a file (a #[path] attribute among its attributes wins).
            attr = PATH_ATTR.search(raw[m.start() : m.end()])
            if attr:
                target = (module.file.parent / attr.group(1)).resolve()
                target = target if target.is_file() else None
            elif current is module:
                target = child_file(module.file, dir_owner, name)
            else:
                target = None  # a file module inside an inline module: not used here
            if target is not None:
                child = Module(current.path + (name,), target)
                current.children[name] = child
                crate.modules[child.path] = child
                load_module(crate, child, target.name == "mod.rs" or attr is not None)
            i = m.end()
            continue
        if code[i] == "{":
            depth += 1
        elif code[i] == "}":
            if stack and stack[-1][0] == depth:
                _, inline = stack.pop()
                for k, (a, b, mod) in enumerate(spans):
                    if mod is inline and b < 0:
                        spans[k] = (a, i, mod)
            depth -= 1
        i += 1
    crate.sources.append((module, code, spans))


def module_at(file_module: Module, spans, offset: int) -> Module:
    """The innermost (inline) module at `offset` of the file."""
    best = file_module
    best_len = None
    for a, b, mod in spans:
        if a <= offset <= (b if b >= 0 else offset) and (best_len is None or b - a < best_len):
            best, best_len = mod, b - a
    return best


# --- References -----------------------------------------------------------------------

USE = re.compile(r"\buse\s+([^;]+);")
PREFIXED = re.compile(r"(?<![\w:])(\$crate|crate|super|self)((?:\s*::\s*[A-Za-z_]\w*)+)")
BARE = re.compile(r"(?<![\w:$.])([a-z_]\w*)\s*::\s*(?=[A-Za-z_{*])")


def imported_names(tree: str) -> list[tuple[str, list[str]]]:
    """`(name, path)` of every name a use tree brings in: `a::{b as c, d::*}` →
    [("c", [a, b]), ("*", [a, d])]."""
    out = []
    aliased = re.sub(r"\s+as\s+([A-Za-z_]\w*)", r"@\1", tree)
    for segs in expand_use(aliased, keep_alias=True):
        last = segs[-1]
        if last == "*":
            out.append(("*", segs[:-1]))
        elif "@" in last:
            path_last, alias = last.split("@", 1)
            out.append((alias, segs[:-1] + [path_last]))
        else:
            out.append((last, segs))
    return out


def expand_use(tree: str, keep_alias: bool = False) -> list[list[str]]:
    """`a::{b, c::{d, self}}` → [[a, b], [a, c, d], [a, c]] (a glob `a::*` is `[a]`, or
    `[a, *]` with `keep_alias`)."""
    tree = re.sub(r"\s+", "", tree if keep_alias else strip_alias(tree))
    out: list[list[str]] = []

    def parse(s: str, i: int, prefix: list[str]) -> int:
        segs = list(prefix)
        while i < len(s):
            if s[i] == "{":
                i += 1
                while i < len(s) and s[i] != "}":
                    i = parse(s, i, segs)
                    if i < len(s) and s[i] == ",":
                        i += 1
                return i + 1
            m = re.match(r"\$?[A-Za-z_]\w*(?:@[A-Za-z_]\w*)?|\*", s[i:])
            if not m:
                break
            word = m.group(0)
            i += m.end()
            if word.split("@")[0] == "self" and segs:
                if "@" in word:
                    segs[-1] += word[4:]  # `a::{self as b}` is `a as b`
            elif word != "*" or keep_alias:
                segs.append(word)
            if s.startswith("::", i):
                i += 2
                continue
            break
        out.append(segs)
        return i

    parse(tree, 0, [])
    return [p for p in out if p]


def strip_alias(text: str) -> str:
    """`a::b as c` → `a::b` (the alias names the same module)."""
    return re.sub(r"\s+as\s+[A-Za-z_]\w*", "", text)


DEFINES = r"\b(?:struct|enum|union|fn|trait|type|const|static|mod|macro_rules!)\s+{}\b"


def defines(module: Module, name: str) -> bool:
    """Whether the file of `module` defines an item `name` (rather than importing it)."""
    return re.search(DEFINES.format(re.escape(name)), module.code) is not None


def resolve(crate: Crate, here: Module, segs: list[str], depth: int = 0) -> Module | None:
    """The module where the item `segs` names (seen from `here`) is defined, following the
    `use` declarations that bring it into a module (re-exports); the deepest module on the
    way if the rest are not modules; None for other crates."""
    first = segs[0]
    if first in ("crate", "$crate"):
        base, rest = crate.root, segs[1:]
    elif first in ("super", "self"):
        base, rest = here, segs
        while rest and rest[0] in ("super", "self"):
            if rest[0] == "super":
                if not base.path:
                    return None
                base = crate.modules[base.path[:-1]]
            rest = rest[1:]
    elif first in here.children:
        base, rest = here, segs
    else:
        return None
    for i, seg in enumerate(rest):
        nxt = base.children.get(seg)
        if nxt is None and depth < 8 and not defines(base, seg):
            if seg in base.imports:
                return follow(crate, base, base.imports[seg] + rest[i + 1 :], depth)
            for glob in base.globs:
                target = resolve(crate, base, glob + [seg], depth + 1)
                if target is not None and defines(target, seg):
                    return target
            if base.globs:
                return follow(crate, base, base.globs[0] + rest[i:], depth)
        if nxt is None:
            break
        base = nxt
    return base


def follow(crate: Crate, base: Module, segs: list[str], depth: int) -> Module | None:
    """Resolves an imported path from the module that imports it; an import from another
    crate ends at that crate (None)."""
    return resolve(crate, base, segs, depth + 1)


def references(crate: Crate) -> dict[Module, dict[Module, int]]:
    """Edges between file modules, each with the line of its first reference."""
    edges: dict[Module, dict[Module, int]] = {}
    for file_module, code, spans in crate.sources:
        for m in USE.finditer(code):
            here = module_at(file_module, spans, m.start())
            for name, segs in imported_names(m.group(1)):
                if name == "*":
                    here.globs.append(segs)
                elif name not in ("self", "super", "crate"):
                    here.imports.setdefault(name, segs)
    for file_module, code, spans in crate.sources:
        found: list[tuple[int, list[str]]] = []
        for m in USE.finditer(code):
            for segs in expand_use(m.group(1)):
                found.append((m.start(), segs))
        for m in PREFIXED.finditer(code):
            segs = [m.group(1)] + [s for s in re.split(r"\s*::\s*", m.group(2).strip()) if s]
            found.append((m.start(), segs))
        for m in BARE.finditer(code):
            here = module_at(file_module, spans, m.start())
            if m.group(1) in here.children:
                found.append((m.start(), [m.group(1)]))
        for offset, segs in found:
            here = module_at(file_module, spans, offset)
            target = resolve(crate, here, segs)
            if target is None:
                continue
            a, b = here.file_module(), target.file_module()
            if a is b:
                continue
            line = code.count("\n", 0, offset) + 1
            edges.setdefault(a, {}).setdefault(b, line)
    return edges


# --- Cycles ---------------------------------------------------------------------------


def cycles(edges: dict[Module, dict[Module, int]]) -> list[tuple[list[Module], list[Module]]]:
    """Per strongly connected component of more than one module (Tarjan): its shortest
    ring through its first module, and all its modules."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on: set[int] = set()
    stack: list[Module] = []
    comps: list[list[Module]] = []
    counter = [0]
    nodes = {id(m): m for m in edges}
    for targets in edges.values():
        for t in targets:
            nodes[id(t)] = t

    def visit(v: Module) -> None:
        index[id(v)] = low[id(v)] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(id(v))
        for w in edges.get(v, {}):
            if id(w) not in index:
                visit(w)
                low[id(v)] = min(low[id(v)], low[id(w)])
            elif id(w) in on:
                low[id(v)] = min(low[id(v)], index[id(w)])
        if low[id(v)] == index[id(v)]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(id(w))
                comp.append(w)
                if w is v:
                    break
            if len(comp) > 1:
                comps.append(comp)

    sys.setrecursionlimit(10000)
    for v in sorted(nodes.values(), key=lambda m: m.path):
        if id(v) not in index:
            visit(v)
    rings = []
    for comp in comps:
        members = {id(m) for m in comp}
        start = min(comp, key=lambda m: m.path)
        rings.append((shortest_ring(start, edges, members), sorted(comp, key=lambda m: m.path)))
    return rings


def shortest_ring(start: Module, edges, members: set[int]) -> list[Module]:
    """The shortest path start → … → start inside the component (breadth first)."""
    prev: dict[int, Module] = {}
    frontier = [start]
    seen = {id(start)}
    while frontier:
        nxt = []
        for v in frontier:
            for w in edges.get(v, {}):
                if id(w) not in members:
                    continue
                if w is start:
                    ring = [v]
                    while ring[-1] is not start:
                        ring.append(prev[id(ring[-1])])
                    return list(reversed(ring))
                if id(w) not in seen:
                    seen.add(id(w))
                    prev[id(w)] = v
                    nxt.append(w)
        frontier = nxt
    return [start]


# --- Crates of the workspace ------------------------------------------------------------


def crate_roots(root: pathlib.Path) -> list[tuple[str, pathlib.Path]]:
    """`(label, root file)` of every target of every package under `root`."""
    roots = []
    for manifest in sorted(root.rglob("Cargo.toml")):
        rel = manifest.relative_to(root)
        if SKIP_DIRS.intersection(rel.parts) or "[package]" not in manifest.read_text():
            continue
        pkg = manifest.parent
        name = re.search(r'^name\s*=\s*"([^"]+)"', manifest.read_text(), re.M)
        label = name.group(1) if name else str(rel.parent)
        for f in ("lib.rs", "main.rs"):
            if (pkg / "src" / f).is_file():
                roots.append((f"{label} (src/{f})", pkg / "src" / f))
        for d in ("src/bin", "tests", "examples", "benches"):
            for f in sorted((pkg / d).glob("*.rs")) if (pkg / d).is_dir() else []:
                roots.append((f"{label} ({d}/{f.name})", f))
            for f in sorted((pkg / d).glob("*/main.rs")) if (pkg / d).is_dir() else []:
                roots.append((f"{label} ({d}/{f.parent.name})", f))
    return roots


def name_of(m: Module) -> str:
    return "::".join(("crate",) + m.path)


def main(argv: list[str]) -> int:
    show_graph = "--graph" in argv
    # `--root DIR`: check another tree (the tests of this script use one).
    root = pathlib.Path(argv[argv.index("--root") + 1]).resolve() if "--root" in argv else ROOT
    failures = []
    for label, root_file in crate_roots(root):
        top = Module((), root_file)
        crate = Crate(label, top, {(): top})
        load_module(crate, top, True)
        edges = references(crate)
        if show_graph:
            print(f"{label}:")
            for a in sorted(edges, key=lambda m: m.path):
                targets = sorted(edges[a], key=lambda m: m.path)
                print(f"  {name_of(a)} -> " + ", ".join(name_of(b) for b in targets))
        for ring, comp in cycles(edges):
            hops = []
            for a, b in zip(ring, ring[1:] + ring[:1]):
                line = edges[a][b]
                hops.append(
                    f"    {name_of(a)} uses {name_of(b)} "
                    f"({a.file.relative_to(root)}:{line})"
                )
            failures.append(
                f"{label}: module cycle "
                + " -> ".join(name_of(m) for m in ring + ring[:1])
                + "\n"
                + "\n".join(hops)
                + (
                    "\n    (the modules "
                    + ", ".join(name_of(m) for m in comp)
                    + " all reach each other)"
                    if len(comp) > len(ring)
                    else ""
                )
            )
    if failures:
        print("check_cycles: modules that depend on themselves around a ring:", file=sys.stderr)
        for f in failures:
            print(f, file=sys.stderr)
        return 1
    print("check_cycles: the module graph of every crate is acyclic")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

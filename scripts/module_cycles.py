#!/usr/bin/env python3
"""Checks that the modules of every Rust crate of the workspace depend on
each other without a circle.

Within each module, its child modules (siblings of one another) form a
graph: A -> B when code in A or below it names an item of B or below it
(`crate::…`, `super::…`, `self::…` paths, re-exports followed to the
module that defines the item). Test code (`#[cfg(test)]` items) and
comments are not read. A child naming its parent is allowed (a `mod.rs`
shares its types with its children); two siblings naming each other,
directly or round a longer circle, is not.

The core's layers are checked too ([`FORBIDDEN`]): firmware links
`control` (and the leaves it uses) alone, so `control` names nothing of
`model`, `tuning` or `registry`, and the models name nothing of the
controllers.

Usage: scripts/module_cycles.py [CRATE_DIR ...]  (default: every crate of
the workspace). Exits 1 and prints each circle when there is one.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CRATES = [
    "crates/quadsmc-core",
    "crates/quadsmc-sim",
    "crates/quadsmc-cli",
    "crates/quadsmc-py",
    "crates/quadsmc-ffi",
    "benches",
    "fuzz",
    "examples/firmware-cortex-m4",
]

Module = tuple[str, ...]

# (crate, a module, a module it must not name, why).
FORBIDDEN = [
    ("crates/quadsmc-core", ("control",), ("model",), "firmware links control without the models"),
    ("crates/quadsmc-core", ("control",), ("tuning",), "the gain rules sit above the controllers"),
    ("crates/quadsmc-core", ("control",), ("registry",), "the registry sits above the controllers"),
    ("crates/quadsmc-core", ("model",), ("control",), "the models share only leaves with the controllers"),
    ("crates/quadsmc-core", ("model",), ("tuning",), "the gain rules sit above the models"),
    ("crates/quadsmc-core", ("model",), ("registry",), "the registry sits above the models"),
]


def strip_comments(text: str) -> str:
    """The text without `//` comments and `/* */` blocks (strings kept as
    they are: no source file names a module inside a string)."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def matching_brace(text: str, open_at: int) -> int:
    """The index just past the `}` that closes the `{` at `open_at`."""
    depth = 0
    for i in range(open_at, len(text)):
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return len(text)


def strip_tests(text: str) -> str:
    """The text without the items under `#[cfg(test)]`: a `mod … { }`
    block, or one item up to its `;` or its closing brace."""
    out = []
    pos = 0
    for m in re.finditer(r"#\[cfg\(test\)\]", text):
        if m.start() < pos:
            continue
        out.append(text[pos : m.start()])
        semi = text.find(";", m.end())
        brace = text.find("{", m.end())
        if brace != -1 and (semi == -1 or brace < semi):
            pos = matching_brace(text, brace)
        else:
            pos = semi + 1 if semi != -1 else len(text)
    out.append(text[pos:])
    return "".join(out)


def modules_of(src: Path) -> dict[Module, Path]:
    """Every module file of a crate, by its path from the crate root."""
    found: dict[Module, Path] = {}
    for root_name in ("lib.rs", "main.rs"):
        if (src / root_name).exists():
            found[()] = src / root_name
            break
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src)
        if rel.parts[0] == "bin" or rel.name in ("lib.rs", "main.rs") and len(rel.parts) == 1:
            continue
        parts = list(rel.with_suffix("").parts)
        if parts[-1] == "mod":
            parts.pop()
        found[tuple(parts)] = f
    return found


PATH = r"(?:crate|super|self)(?:\s*::\s*(?:\w+|\{))+"


def expand(text: str, start: int) -> tuple[list[list[str]], int]:
    """The paths a use tree starting at `start` names, as segment lists,
    and where the tree ends. `a::b::{c, d::e}` gives [a,b,c], [a,b,d,e]."""
    segments: list[str] = []
    i = start
    while True:
        m = re.match(r"\s*(\w+|\{)", text[i:])
        if not m:
            return [segments], i
        tok = m.group(1)
        i += m.end()
        if tok == "{":
            end = matching_brace(text, i - 1)
            inner = text[i : end - 1]
            paths: list[list[str]] = []
            depth, item_start = 0, 0
            for j, ch in enumerate(inner + ","):
                if ch == "{":
                    depth += 1
                elif ch == "}":
                    depth -= 1
                elif ch == "," and depth == 0:
                    item = inner[item_start:j].strip()
                    item_start = j + 1
                    if item and item != "self":
                        sub, _ = expand(item, 0)
                        paths += [segments + p for p in sub]
                    elif item == "self":
                        paths.append(list(segments))
            return paths, end
        segments.append(tok)
        sep = re.match(r"\s*::", text[i:])
        if not sep:
            return [segments], i
        i += sep.end()


def references(text: str) -> list[list[str]]:
    """Every `crate::`/`super::`/`self::` path of the text."""
    found: list[list[str]] = []
    for m in re.finditer(r"\b(?:crate|super|self)\s*::", text):
        paths, _ = expand(text, m.start())
        found += paths
    return found


def reexports(text: str, here: Module) -> dict[str, list[str]]:
    """The names a module re-exports (`pub use …;`, any visibility), each
    with the absolute path of what it names."""
    table: dict[str, list[str]] = {}
    for m in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+", text):
        paths, end = expand(text, m.end())
        alias = re.match(r"\s*as\s+(\w+)", text[end:]) if len(paths) == 1 else None
        for p in paths:
            table[alias.group(1) if alias else p[-1]] = absolute(p, here)
    return table


def absolute(path: list[str], here: Module) -> list[str]:
    """`path` as seen from the module `here`, from the crate root; a path
    that starts with neither `crate`, `super` nor `self` is taken as a
    child of `here` (`pub use rows::Row;`)."""
    if not path:
        return []
    if path[0] == "crate":
        return path[1:]
    base = list(here)
    rest = list(path)
    if rest[0] == "self":
        rest.pop(0)
    while rest and rest[0] == "super":
        rest.pop(0)
        base = base[:-1]
    return base + rest


def resolve(
    path: list[str],
    modules: dict[Module, Path],
    exports: dict[Module, dict[str, list[str]]],
    depth: int = 0,
) -> Module:
    """The module that defines what the absolute `path` names: its longest
    prefix that is a module, re-exports followed."""
    prefix: Module = ()
    for seg in path:
        if prefix + (seg,) in modules:
            prefix = prefix + (seg,)
            continue
        target = exports.get(prefix, {}).get(seg)
        if target is not None and depth < 16 and target != path:
            return resolve(target, modules, exports, depth + 1)
        break
    return prefix


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Each strongly connected set of more than one node, as a list."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def check(crate: Path) -> list[str]:
    """The circles of one crate, each as a printable line."""
    modules = modules_of(crate / "src")
    texts = {m: strip_tests(strip_comments(f.read_text())) for m, f in modules.items()}
    exports = {m: reexports(t, m) for m, t in texts.items()}
    edges: set[tuple[Module, Module]] = set()
    for m, text in texts.items():
        for ref in references(text):
            target = resolve(absolute(ref, m), modules, exports)
            if target != m:
                edges.add((m, target))
    problems = []
    name = str(crate.relative_to(ROOT))
    for rule_crate, low, high, why in FORBIDDEN:
        if rule_crate != name:
            continue
        for a, b in sorted(edges):
            if a[: len(low)] == low and b[: len(high)] == high:
                path_a, path_b = "::".join(a), "::".join(b)
                problems.append(f"{name}: {path_a} names {path_b} ({why})")
    for parent in modules:
        children = {c for c in modules if len(c) == len(parent) + 1 and c[:-1] == parent}
        graph: dict[str, set[str]] = {c[-1]: set() for c in children}
        for a, b in edges:
            if len(a) > len(parent) and len(b) > len(parent) and a[: len(parent)] == parent == b[: len(parent)]:
                ca, cb = a[len(parent)], b[len(parent)]
                if ca != cb:
                    graph[ca].add(cb)
        for circle in circles(graph):
            where = "::".join(("crate",) + parent)
            problems.append(f"{name}: {where}: circle {' <-> '.join(circle)}")
    return problems


def main() -> int:
    crates = [ROOT / c for c in (sys.argv[1:] or CRATES)]
    problems = [p for c in crates if (c / "src").is_dir() for p in check(c)]
    for p in problems:
        print(f"module_cycles: {p}")
    if problems:
        return 1
    print(f"module_cycles: no circle in {len(crates)} crates")
    return 0


if __name__ == "__main__":
    sys.exit(main())

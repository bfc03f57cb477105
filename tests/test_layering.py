"""The package's rooms import only downwards (docs/architecture.md), and no two modules
import each other, even through function-level imports: checked on the source with ``ast``.

A module may import its own room, a room on its own layer, or any layer below; an import
of a layer above fails with the importing file, line and both rooms named.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "fgs_verify"

#: Top to bottom, as docs/architecture.md draws them. A room is a subpackage or a top-level
#: module of ``fgs_verify`` (without ``.py``).
LAYERS: tuple[frozenset[str], ...] = tuple(frozenset(x) for x in (
    {"commands", "cli", "__main__", "notes_once"},
    {"api", "project_init"},
    {"report", "trade", "interchange", "robust"},
    {"verify", "validation", "credibility"},
    {"trace"},
    {"campaign"},
    {"sim", "model_summary", "model_assumptions"},
    {"disturbance", "sensors", "optics", "pointing", "control", "plant", "estimation",
     "identify"},
    {"spec", "units", "errors", "arrays", "decimate", "seeds", "normals", "plotting", "_lazy",
     "file_modes",
     "builtin_project", "__init__"},
))
LEVEL = {room: i for i, layer in enumerate(LAYERS) for room in layer}


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__" and len(parts) > 1:
            parts = parts[:-1]
        out[".".join(["fgs_verify", *parts])] = path
    return out


MODULES = _modules()


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> list[str]:
    """The ``fgs_verify`` modules an ``ImportFrom`` names (submodules when they exist)."""
    if node.level:
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[:len(base) - node.level + 1]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    if not target.startswith("fgs_verify"):
        return []
    subs = [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in MODULES]
    return subs or [target]


def imports() -> list[tuple[str, int, str]]:
    """(importing module, line, imported fgs_verify module) for every import statement,
    module-level or inside functions."""
    out = []
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        is_package = path.name == "__init__.py"
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                out += [(module, node.lineno, a.name) for a in node.names
                        if a.name.startswith("fgs_verify")]
            elif isinstance(node, ast.ImportFrom):
                out += [(module, node.lineno, t) for t in _resolve(module, is_package, node)]
    return out


def room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_room_has_a_layer():
    rooms = {room(m) for m in MODULES} - {"schemas", "templates", "example_project"}
    assert rooms <= set(LEVEL), f"place these in LAYERS and docs/architecture.md: " \
                                f"{sorted(rooms - set(LEVEL))}"


def test_no_room_imports_a_room_above_it():
    bad = []
    for src, line, dst in imports():
        a, b = room(src), room(dst)
        if b in LEVEL and a in LEVEL and LEVEL[b] < LEVEL[a]:
            bad.append(f"{MODULES[src].relative_to(PACKAGE)}:{line}: {a} imports {dst} "
                       f"({b} is above {a})")
    assert not bad, "\n".join(bad)


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one member (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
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

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def test_no_import_circle_between_modules():
    edges: dict[str, set[str]] = {}
    for src, _, dst in imports():
        # a package's __init__ importing its own submodules (lazily or not) is not a circle
        # of two rooms; every other pair of modules counts, function-level imports included
        if dst in MODULES and dst != src and not dst.startswith(src + "."):
            edges.setdefault(src, set()).add(dst)
    assert _cycles(edges) == []


@pytest.mark.parametrize("source, lower", [
    ("from ..verify.project import Project\n", "campaign"),
    ("from fgs_verify.commands import run\n", "api"),
])
def test_the_check_finds_an_upward_import(source, lower):
    """The rule itself can fail: an upward import written into a lower room is caught."""
    tree = ast.parse(source)
    node = tree.body[0]
    module = f"fgs_verify.{lower}.x"
    targets = (_resolve(module, False, node) if isinstance(node, ast.ImportFrom)
               else [a.name for a in node.names])
    assert any(LEVEL[room(t)] < LEVEL[lower] for t in targets)


def test_the_cycle_finder_finds_a_circle():
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [["a", "b"]]

"""The house rules of docs/architecture.md, held on the source: every import of er_dvlp
(module level, inside functions, under TYPE_CHECKING) runs down the layers or stays in
its room, no import circle, no module over the size limit.

The imports are read with ``ast`` (nothing is imported), so an arrow that only a lazy
import or a type annotation draws counts as much as one at the top of a file.
"""

from __future__ import annotations

import ast
import fnmatch
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "er_dvlp"

#: The layers, bottom first, and the rooms in each (docs/architecture.md draws them).
#: A module may import from a lower layer and from its own room; rooms of one layer do
#: not import each other. Patterns are module names below ``er_dvlp``.
LAYERS: list[tuple[int, str, tuple[str, ...]]] = [
    (0, "base", ("errors", "warnings", "hookspecs", "frames", "_frames_core", "_triangles",
                 "_kernels",
                 "_kernels.*", "_shipped", "_failures", "_interrupt", "_output")),
    (1, "model", ("_parts", "_reader", "_robot_dict", "robot", "jacobian", "bodies",
                  "context", "_auto")),
    (2, "formats", ("formats", "formats.*")),
    (2, "solvers", ("solvers", "solvers.*")),
    (3, "host", ("plugins", "_loader", "cplugin", "cplugin._*", "host", "_hostlike",
                 "_calls", "_jog", "path", "_results", "_select", "_targets", "_answers",
                 "vendor")),
    (4, "top", ("", "__main__", "cli", "_cli_*", "*._cli", "_format", "templates",
                "testing", "testing.*", "reach", "reach.*", "plot", "tutorial", "exercise")),
]
#: Largest module [lines].
MAX_LINES = 400


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        parts = list(p.relative_to(PKG).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (p, is_pkg)
    return out


MODULES = _modules()


def _imports(name: str) -> set[str]:
    """The er_dvlp modules ``name`` imports (relative to er_dvlp; "" is the package)."""
    path, is_pkg = MODULES[name]
    here = (["er_dvlp"] + (name.split(".") if name else []))
    base = here if is_pkg else here[:-1]
    got: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                root = base[:len(base) - (node.level - 1)]
                mod = ".".join(root + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            targets = [mod] + [f"{mod}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            if t != "er_dvlp" and not t.startswith("er_dvlp."):
                continue
            rel = t.removeprefix("er_dvlp").removeprefix(".")
            if rel in MODULES and rel != name:
                got.add(rel)
    # a child importing its own package's __init__ (``from . import x`` reads it) is no arrow
    return {m for m in got if not (name.startswith(m + ".") or (m == "" and name))}


GRAPH = {m: _imports(m) for m in MODULES}


def _layer(name: str) -> tuple[int, str]:
    for rank, room, patterns in reversed(LAYERS):  # top first: formats._cli is a command
        if any(fnmatch.fnmatchcase(name, p) for p in patterns):
            return rank, room
    raise AssertionError(f"er_dvlp.{name} has no layer: place it in tests/test_layers.py "
                         "LAYERS and in docs/architecture.md")


def test_every_module_has_a_layer():
    for m in MODULES:
        _layer(m)


def test_no_import_runs_up_or_across():
    bad = []
    for a, targets in GRAPH.items():
        ra, rooma = _layer(a)
        for b in sorted(targets):
            rb, roomb = _layer(b)
            if rb > ra or (rb == ra and roomb != rooma):
                bad.append(f"er_dvlp.{a} ({rooma}) imports er_dvlp.{b} ({roomb})")
    assert not bad, "imports that run up or across the layers:\n" + "\n".join(bad)


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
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


def test_no_import_circle():
    assert _circles(GRAPH) == []


def test_the_circle_finder_finds_a_circle():
    # the check above must be able to fail: a planted circle, lazy import included
    planted = {**GRAPH, "robot": GRAPH["robot"] | {"formats"},
               "formats": GRAPH["formats"] | {"robot"}}
    assert any({"robot", "formats"} <= set(c) for c in _circles(planted))


def test_a_lazy_import_counts(tmp_path):
    # _imports reads function bodies and TYPE_CHECKING blocks too (context imports robot
    # at the top; the host imports path lazily and under TYPE_CHECKING)
    assert "robot" in GRAPH["context"] and "path" in GRAPH["host"]


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_is_too_long(name):
    n = len(MODULES[name][0].read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"er_dvlp.{name}: {n} lines (limit {MAX_LINES}); split it by room"

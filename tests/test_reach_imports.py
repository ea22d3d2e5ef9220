"""The reach package's modules import each other one way only (no circle, lazy imports
inside functions counted): read from their source with ast."""

from __future__ import annotations

import ast
from pathlib import Path

import er_dvlp.reach

PKG = Path(er_dvlp.reach.__file__).parent


def _graph() -> dict[str, set[str]]:
    mods = {p.stem for p in PKG.glob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for m in mods:
        tree = ast.parse((PKG / f"{m}.py").read_text(encoding="utf-8"))
        for node in ast.walk(tree):  # every import, at the top or inside a function
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    graph[m].add(node.module.split(".")[0])
                else:
                    graph[m].update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                    and node.module.startswith("er_dvlp.reach."):
                graph[m].add(node.module.split(".")[2])
    return {m: {d for d in deps if d in mods and d != m} for m, deps in graph.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        path.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                return [*path[path.index(d):], d]
            if d not in state and (found := visit(d)):
                return found
        path.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_the_reach_modules_import_in_no_circle():
    graph = _graph()
    assert "_compute" in graph["_cli"]  # the graph is read at all
    assert _cycle(graph) is None, " -> ".join(_cycle(graph) or [])


def test_the_cycle_finder_finds_a_circle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]

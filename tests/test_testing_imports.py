"""The kit's modules import one way: no module of er_dvlp.testing imports another that
imports it back, module-level, lazily inside a function or under TYPE_CHECKING (issue 24
counted the circle strategies <-> _singular)."""

from __future__ import annotations

import ast

from conftest import ROOT

PKG = ROOT / "er_dvlp" / "testing"


def _imports(path):
    """The er_dvlp.testing modules a file imports anywhere in it (every import
    statement, wherever it stands)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1:  # from . import x / from .x import y
                if node.module:
                    out.add(node.module.split(".")[0])
                else:
                    out.update(a.name for a in node.names)
            elif node.level == 0 and (node.module or "").startswith("er_dvlp.testing"):
                rest = node.module.split(".")[2:]
                out.update([rest[0]] if rest else [a.name for a in node.names])
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("er_dvlp.testing."):
                    out.add(a.name.split(".")[2])
    modules = {p.stem for p in PKG.glob("*.py")}
    return {m for m in out if m in modules}


def _graph():
    return {p.stem: _imports(p) - {p.stem} for p in PKG.glob("*.py")}


def _cycles(graph):
    """Every module that lies on a cycle, with one cycle through it."""
    found = {}
    for start in graph:
        stack = [(start, [start])]
        seen = set()
        while stack:
            node, path = stack.pop()
            for nxt in graph[node]:
                if nxt == start:
                    found.setdefault(start, [*path, start])
                elif nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, [*path, nxt]))
    return found


def test_the_graph_sees_lazy_imports():
    g = _graph()
    assert "_singular" in g["strategies"]  # a lazy import inside a function
    assert "_box" in g["_singular"]


def test_strategies_and_singular_import_one_way():
    # failed before: _singular imported strategies.sampling_box (lazily), strategies
    # imports _singular (lazily)
    g = _graph()
    assert "strategies" not in g["_singular"]
    assert not {"strategies", "_singular"} & set(_cycles(g)), _cycles(g)


def test_no_module_of_the_kit_imports_in_a_circle():
    assert _cycles(_graph()) == {}

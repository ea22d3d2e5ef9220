"""``er-dvlp new-plugin --batch`` / ``--numba``: finished solvers that pass the kit as
written (the printed ``check it:`` command is run as printed), whose batch answers are
their one-target answers, and the plain skeleton unchanged."""

from __future__ import annotations

import ast
import os
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import er_dvlp as er
from er_dvlp._shipped import shipped
from er_dvlp.templates import plugin_source

ENV = {**os.environ, "ER_DVLP_NO_ENTRY_POINTS": "1"}


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "er_dvlp", *args], capture_output=True,
                          text=True, cwd=cwd, env=ENV)


@pytest.mark.parametrize(("style", "slot"), [("batch", 9), ("numba", 8)])
def test_the_printed_check_command_passes(tmp_path, style, slot):
    folder = tmp_path / "my plugins"  # a space: the printed command is quoted
    made = _cli("new-plugin", f"fast_{style}", "--slot", str(slot), f"--{style}", "--dir",
                str(folder), cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    line = next(x for x in made.stdout.splitlines() if x.startswith("check it:"))
    argv = shlex.split(line.split(":", 1)[1])
    assert argv[:2] == ["er-dvlp", "check"]
    checked = _cli(*argv[1:], cwd=tmp_path)
    assert checked.returncode == 0, checked.stdout[-3000:] + checked.stderr[-2000:]
    assert "0 failed" in checked.stdout


@pytest.mark.parametrize("style", ["batch", "numba"])
def test_batch_answers_are_the_one_target_answers(tmp_path, monkeypatch, style):
    import numba

    # numba compiles the plugin's core now and re-reads NUMBA_NUM_THREADS when it does:
    # an earlier test of the run may have launched its threads under another value,
    # which numba refuses to change (as in test_solver_ur)
    monkeypatch.setenv("NUMBA_NUM_THREADS", str(numba.config.NUMBA_NUM_THREADS))
    path = tmp_path / f"fast_{style}.py"
    path.write_text(plugin_source(f"fast_{style}", 7, style), encoding="utf-8")
    h = er.Host(shipped("tutorial", "robots", "kr125_universal.toml"), plugins=[path],
                entry_points=False)
    r = h.robot
    Q = np.random.default_rng(7).uniform(np.maximum(r.lower, -3), np.minimum(r.upper, 3),
                                         (200, 6))
    T = r.forward(Q)
    T[:10, :3, 3] *= 3.0  # out of reach
    batch = h.inverse(T, number=7)
    ref = h.inverse(T, number=17)  # the built-in on the same robot
    for i in range(len(T)):
        one = h.inverse(T[i], number=7)
        np.testing.assert_array_equal(batch.warnings[i], one.warnings)
        np.testing.assert_array_equal(batch.q[i], one.q)
    assert (batch.warnings[:10] == er.WARN_UNREACH).all()
    reached = (batch.warnings == er.WARN_OK).any(axis=1)
    assert reached[10:].all() and ((ref.warnings == er.WARN_OK).any(axis=1) == reached).all()


def test_the_batch_style_has_no_python_loop():
    tree = ast.parse(plugin_source("x", 5, "batch"))
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef)
              and n.name == "inverse_batch")
    loops = [n for n in ast.walk(fn) if isinstance(n, ast.For | ast.While | ast.comprehension)]
    assert loops == []  # neither over the targets nor over the configurations


def test_the_numba_style_compiles_its_core_with_the_cache():
    src = plugin_source("x", 5, "numba")
    assert src.count("@numba.njit(cache=True)") == 3
    assert "_solve_all(np.ascontiguousarray(T), _params(), q, w)" in src


def test_the_plain_skeleton_is_unchanged_and_unknown_styles_refused():
    assert "WARN_NO_INVKIN" in plugin_source("x", 5)
    with pytest.raises(er.PluginError, match="style"):
        plugin_source("x", 5, "fortran")

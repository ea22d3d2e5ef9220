"""Same seed, same verdict: the kit's search does not depend on what ran before it in
the process, nor on whether the API or the CLI runs it (issue 25)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
from conftest import ROBOTS, ROOT

import er_dvlp as er
from er_dvlp.testing import check_kinematics
from er_dvlp.testing.mutants import MUTANTS, mutant_source


def _solved(monkeypatch, **kw):
    """The targets the check solves, in order (bytes), and its results."""
    seen: list[bytes] = []
    inverse = er.Host.inverse

    def recording(self, T, *a, **k):
        seen.append(np.asarray(T).tobytes())
        return inverse(self, T, *a, **k)

    monkeypatch.setattr(er.Host, "inverse", recording)
    report = check_kinematics(ROBOTS / "kr125_dh.toml", 17, sweep=0, seed=3, **kw)
    monkeypatch.setattr(er.Host, "inverse", inverse)
    return seen, [(r.name, r.passed, r.examples, r.tried) for r in report.results]


def test_the_examples_of_a_seed_do_not_depend_on_the_modules_imported_before(monkeypatch):
    # Hypothesis draws now and then a constant from the source of the "local" modules
    # imported so far (an editable install, the user's script, plugin files): a process
    # that had imported other modules drew other examples for the same seed, and the
    # Panda's tracks-path verdict of 14 depended on the tests that ran before. Failed
    # before: the second run solved other targets.
    from hypothesis.internal.conjecture import providers
    from hypothesis.internal.constants_ast import Constants

    props = ["ok-reaches-target", "ok-on-any-target", "never-unreach-singular"]
    first = _solved(monkeypatch, examples=40, properties=props)
    assert len(first[0]) >= 3 * 40
    # another process, or the same one later: modules with other constants imported
    pool = Constants(floats={0.1 * i + 0.0123 for i in range(-1800, 1800)},
                     integers=set(range(-400, 400)))
    monkeypatch.setattr(providers, "_get_local_constants", lambda: pool)
    providers.CONSTANTS_CACHE.cache.clear()
    try:
        second = _solved(monkeypatch, examples=40, properties=props)
    finally:
        monkeypatch.undo()
        providers.CONSTANTS_CACHE.cache.clear()
    assert second == first
    assert providers._get_local_constants is not None  # restored after the check


def test_a_loaded_hypothesis_profile_does_not_change_the_examples(monkeypatch):
    from hypothesis import settings

    props = ["ok-reaches-target", "robust"]
    first = _solved(monkeypatch, examples=30, properties=props)
    settings.register_profile("kit25-other", max_examples=7, derandomize=False,
                              deadline=1)
    before = settings.default
    settings.load_profile("kit25-other")
    try:
        second = _solved(monkeypatch, examples=30, properties=props)
    finally:
        settings.register_profile("kit25-restore", before)
        settings.load_profile("kit25-restore")
    assert second == first


def test_the_api_and_the_cli_find_the_same_counterexamples(tmp_path):
    # the API here runs in the test suite's process (many modules imported), the CLI in
    # a fresh one: the same seed must give the same verdicts, examples and
    # counterexamples (a check_kinematics call once failed where the CLI passed)
    bug = next(m for m in MUTANTS if m.name == "wrong wrist flip (q6 not turned)")
    plugin = tmp_path / "my_bug.py"
    plugin.write_text(mutant_source(bug, "kuka"))
    robot = ROBOTS / "kr125_universal.toml"
    props = ["ok-reaches-target", "original-among-ok", "stable-labels", "robust"]
    api = check_kinematics(robot, 11, plugins=[plugin], entry_points=False, examples=30,
                           seed=5, sweep=0, properties=props)
    cmd = [sys.executable, "-m", "er_dvlp", "check", str(robot), "--kin", "11",
           "--plugins", str(plugin), "--no-entry-points", "--examples", "30", "--seed",
           "5", "--sweep", "0", "--quiet", "--json"]
    for p in props:
        cmd += ["--property", p]
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    cli = json.loads(out.stdout)
    assert out.returncode == (0 if api.passed else 1), out.stderr
    assert not api.passed  # the bug is found
    assert [r["name"] for r in cli["properties"]] == [r.name for r in api.results]
    for r, c in zip(api.results, cli["properties"], strict=True):
        assert (r.passed, r.examples, r.tried) == (c["passed"], c["examples"], c["tried"])
        if r.counterexample is not None:
            assert np.array_equal(np.array(c["counterexample"]["q"]), r.counterexample.q)
            assert c["counterexample"]["config"] == r.counterexample.config


def test_a_larger_budget_tries_the_smaller_budgets_examples_first(monkeypatch):
    # Hypothesis shapes its first examples by the budget (a tenth of max_examples, up to
    # 50, are kept small), so --examples 1000 drew other examples than --examples 100
    # and could miss what the smaller run found (the 5-axis plugin's stable-labels alarm
    # came at 100 and went at 1000). Failed before: the first examples differed.
    for name in ("ok-reaches-target", "never-unreach-singular", "stable-labels"):
        seen = {n: _solved(monkeypatch, examples=n, properties=[name]) for n in (8, 60, 150)}
        for n, (_, results) in seen.items():
            assert results[0][2] == n  # each run ends at its own budget
        for small, large in ((8, 60), (60, 150)):
            a, b = seen[small][0], seen[large][0]
            assert len(b) > len(a) and b[:len(a)] == a, (name, small, large)


def test_a_larger_budget_finds_every_failure_a_smaller_one_finds(tmp_path):
    # the verdicts: every property a small budget fails, a larger one fails too, at the
    # same example (so with the same counterexample)
    bug = next(m for m in MUTANTS if m.name == "configuration count that lies (no back "
               "configurations)")
    plugin = tmp_path / "my_bug.py"
    plugin.write_text(mutant_source(bug, "kuka"))
    robot = ROBOTS / "kr125_universal.toml"
    props = ["ok-reaches-target", "original-among-ok", "distinct-configurations",
             "swe-exactly", "robust"]
    runs = {n: check_kinematics(robot, 11, plugins=[plugin], entry_points=False, examples=n,
                                seed=1, sweep=0, properties=props) for n in (5, 20, 60)}
    failed = {n: {r.name: r.counterexample for r in rep.results if not r.passed}
              for n, rep in runs.items()}
    assert failed[5]  # the smallest budget finds something already
    for small, large in ((5, 20), (20, 60)):
        assert set(failed[small]) <= set(failed[large]), (small, large)
        for name, cx in failed[small].items():
            assert np.array_equal(cx.q, failed[large][name].q), name

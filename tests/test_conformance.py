"""The conformance kit: it passes on correct solvers and catches every injected bug."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROBOTS, ROOT
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er
from er_dvlp.testing import PROPERTIES, check_kinematics, format_report
from er_dvlp.testing import strategies as ers
from er_dvlp.testing.mutants import MUTANTS, kill_rate, mutant_source

CORRECT = [("kr125_dh", 11), ("kr125_universal", 10), ("kr125_universal", 17),
           ("kr125_standard", 15), ("abb_irb2400", 17), ("sr6_dh", 13), ("sr6_universal", 12),
           ("sr6_universal", 19), ("ur5_dh", 18)]


@pytest.mark.parametrize("name, kin", CORRECT)
def test_the_kit_passes_on_correct_solvers(name, kin):
    report = check_kinematics(ROBOTS / f"{name}.toml", kin, examples=30, seed=1, sweep=500)
    assert report.passed, format_report(report)
    assert len(report.results) == len(PROPERTIES)
    assert report.sweep_targets > 500  # the sweep ran, and is counted per property
    assert sum(r.sweep for r in report.results) > 0


@pytest.mark.parametrize("series, sid", [("kuka-universal", "08"), ("kuka-dh", "08"),
                                         ("scara-universal", "06"), ("scara-dh", "06")])
def test_the_kit_passes_on_the_last_tutorial_stages(series, sid):
    from er_dvlp import tutorial as tut

    s = tut.stage(series, sid)
    report = check_kinematics(s.robot, None, plugins=[s.path], examples=25,
                              entry_points=False, sweep=300,
                              properties=["ok-reaches-target", "original-among-ok",
                                          "distinct-configurations", "unreach-far",
                                          "swe-exactly", "robust"])
    assert report.passed, format_report(report)


def test_every_injected_bug_is_caught_with_the_default_search_budget():
    # the search alone (the sweep only adds catches); 14's family: tests/test_kit_profiles.py
    rows = kill_rate(sweep=0, families=("kuka", "scara"))
    missed = [r["mutant"] for r in rows if not r["killed"]]
    assert not missed
    assert len(rows) == len([m for m in MUTANTS if m.family != "numerical"]) >= 12


@pytest.mark.parametrize("family", ["kuka", "scara"])
def test_the_unmutated_harness_passes_so_every_kill_is_the_bug(tmp_path, family):
    from er_dvlp.testing.mutants import ROBOTS as MUTANT_ROBOTS

    src = mutant_source(None, family)
    assert "from . import" not in src  # one self-contained plugin file
    plugin = tmp_path / "clean.py"
    plugin.write_text(src)
    for robot, kin in MUTANT_ROBOTS[family]:
        report = check_kinematics(ROOT / robot, kin, plugins=[plugin], entry_points=False,
                                  examples=30, sweep=500)
        assert report.passed, format_report(report)


def test_counterexample_is_shrunk_and_readable(tmp_path):
    bad = next(m for m in MUTANTS if m.name.startswith("missing l6z"))
    plugin = tmp_path / "bad.py"
    plugin.write_text(mutant_source(bad, "kuka"))
    for sweep in (0, 2000):  # found by the search, then by the sweep
        report = check_kinematics(ROBOTS / "kr125_universal.toml", 11, plugins=[plugin],
                                  entry_points=False, examples=100, sweep=sweep,
                                  properties=["ok-reaches-target"])
        (res,) = report.failures
        assert res.found_in == ("search" if sweep == 0 else "sweep")
        cx = res.counterexample
        assert cx.config is not None and cx.q is not None
        # shrunk toward round degree values: whole or half degrees, or a range end
        r = report.robot
        deg = np.degrees(cx.q)
        simple = np.isclose(deg * 2, np.round(deg * 2)) | np.isclose(cx.q, r.lower) \
            | np.isclose(cx.q, r.upper)
        assert simple.all(), deg
        assert res.worst is not None and res.worst.extra["miss"] >= cx.extra["miss"]
        text = format_report(report)
        assert "counterexample for ok-reaches-target" in text and "er-dvlp ik" in text


def test_cli_check_exit_codes_and_table(tmp_path):
    good = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "sr6_dh", "--kin", "13",
                           "--examples", "15", "--sweep", "300", "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    assert good.returncode == 0, good.stdout + good.stderr
    closed = sum("closed-form" in p.kinds for p in PROPERTIES.values())  # the rest: numerical
    assert f"{closed} passed, 0 failed, {len(PROPERTIES) - closed} skipped" in good.stdout
    bad = next(m for m in MUTANTS if m.name == "SCARA: missing l4z")
    plugin = tmp_path / "bad.py"
    plugin.write_text(mutant_source(bad, "scara"))
    p = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "sr6_dh", "--kin", "12",
                        "--plugins", str(plugin), "--no-entry-points", "--examples", "30",
                        "--sweep", "300", "--seed", "3"], capture_output=True, text=True,
                       cwd=ROOT)
    assert p.returncode == 1
    assert "FAILED" in p.stdout and "joints (deg/mm)" in p.stdout
    assert "er-dvlp check" in p.stdout and "--seed 3" in p.stdout
    line = p.stdout.split("reproduce:")[1].splitlines()[0]
    assert "--no-entry-points" in line
    # the reproduce line, run as printed, solves exactly the counterexample's target
    argv = shlex.split(line.strip())
    assert argv[:2] == ["er-dvlp", "ik"] and "--pose-json" in argv
    exact = np.array(json.loads(argv[argv.index("--pose-json") + 1]))
    ik = subprocess.run([sys.executable, "-m", "er_dvlp", *argv[1:], "--json"],
                        capture_output=True, text=True, cwd=ROOT)
    assert ik.returncode in (0, 1), ik.stderr
    assert json.loads(ik.stdout)["configurations"]
    same = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "sr6_dh", "--kin", "12",
                           "--plugins", str(plugin), "--no-entry-points", "--examples", "30",
                           "--sweep", "300", "--seed", "3", "--json", "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    first = next(r for r in json.loads(same.stdout)["properties"] if r["counterexample"])
    assert np.array_equal(exact, np.array(first["counterexample"]["target"]))  # bit for bit
    assert "checking sweep" in p.stderr and "checking robust" in p.stderr  # a log
    j = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "sr6_dh", "--kin", "12",
                        "--plugins", str(plugin), "--no-entry-points", "--examples", "30",
                        "--sweep", "300", "--json", "--quiet"], capture_output=True, text=True,
                       cwd=ROOT)
    out = json.loads(j.stdout)
    assert out["passed"] is False and j.returncode == 1


def test_pytest_plugin_runs_the_properties_as_tests(tmp_path):
    (tmp_path / "test_mine.py").write_text(
        "from pathlib import Path\n\n"
        "from hypothesis.configuration import storage_directory\n\n\n"
        "def test_fixtures(er_robot, er_host, er_kin):\n"
        "    assert er_robot.dofs == 4 and er_kin == 13\n"
        "    Path('home.txt').write_text(str(storage_directory(intent_to_write=False).path))\n")
    (tmp_path / "robot.toml").write_text((ROBOTS / "sr6_dh.toml").read_text().replace(
        "bodies/", str(ROBOTS / "bodies") + "/"))
    p = subprocess.run([sys.executable, "-m", "pytest", "-v", "-p", "no:cacheprovider",
                        "--er-robot", "robot.toml", "--er-kin", "13",
                        "--er-examples", "10", "--er-sweep", "200"], capture_output=True,
                       text=True, cwd=tmp_path, env={**os.environ, "XDG_CACHE_HOME":
                                                     str(tmp_path / "cache")})
    assert p.returncode == 0, p.stdout + p.stderr
    n = len(PROPERTIES) + 1  # the properties and the user's own test
    closed = sum("closed-form" in p.kinds for p in PROPERTIES.values())  # rest: skipped
    assert f"{closed + 1} passed, {n - closed - 1} skipped" in p.stdout
    assert f"collected {n} items" in p.stdout
    assert "er[ok-reaches-target] PASSED" in p.stdout  # readable node ids
    assert not (tmp_path / ".hypothesis").exists()  # kept out of the user's folder
    # Hypothesis' files (if it writes any) go to the user cache folder
    assert (tmp_path / "home.txt").read_text() == str(tmp_path / "cache" / "er_dvlp"
                                                      / "hypothesis")
    plain = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"],
                           capture_output=True, text=True, cwd=tmp_path)
    assert "1 skipped" in plain.stdout  # no --er-robot: the fixtures skip


def test_unknown_property_is_a_clear_error():
    with pytest.raises(er.ErDvlpError, match="unknown properties"):
        check_kinematics(ROBOTS / "sr6_dh.toml", 13, properties=["nope"])


@settings(max_examples=20)
@given(st.data())
def test_strategies_stay_inside_the_ranges_and_reach(data):
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    q = data.draw(ers.joint_vectors(r))
    assert r.within_range(q)
    T = data.draw(ers.unreachable_targets(r))
    assert np.linalg.norm(T[:3, 3]) > 3000
    q_s = data.draw(ers.singular_joint_vectors(r))
    sv = np.linalg.svd(r.jacobian(q_s), compute_uv=False)
    assert sv[-1] < 1e-6 * sv[0] * 1e3
    er.check_frame(data.draw(ers.random_frames()))
    T_s = data.draw(ers.shoulder_singular_targets(er.load_robot(ROBOTS / "abb_irb2400.toml")))
    er.check_frame(T_s)


@settings(max_examples=10)
@given(ers.scaras())
def test_solver_19_reaches_a_pose_of_random_scaras(robot):
    h = er.Host(robot, entry_points=False)
    res = h.inverse(h.forward(np.array([0.3, 0.5, 10.0, 0.2])), number=19)
    assert res.ok.any() or (res.warnings == er.WARN_SINGULAR).any()


def _opw_plugin(tmp_path, name: str, lines: str):
    """A slot-9 plugin around solver 17's answer ``q, w`` for the KR 125/2: ``lines``
    (indented 4) compute and return its answer from ``bTt``, ``q`` and ``w``."""
    plugin = tmp_path / f"{name}.py"
    plugin.write_text(
        "import math\n"
        "import numpy as np\n"
        "import er_dvlp as er\n"
        "from er_dvlp.solvers import opw\n"
        "def inverse(bTt):\n"
        "    q, w = opw.solve(er.context.current().robot, bTt[None])\n"
        + lines +
        "@er.hookimpl\n"
        "def er_register_kinematics(register):\n"
        f"    register(slot=9, name='DLL #8 {name}', inverse=inverse, configs=8)\n")
    return plugin


def test_stable_labels_catches_a_plugin_that_swaps_configurations(tmp_path):
    plugin = _opw_plugin(tmp_path, "swapper",
                         "    order = [1, 0, 3, 2, 5, 4, 7, 6] if bTt[1, 3] > 0 else "
                         "list(range(8))\n"
                         "    return [(q[0, k], w[0, k]) for k in order]\n")
    report = check_kinematics(ROBOTS / "kr125_universal.toml", 9, plugins=[plugin],
                              entry_points=False, examples=100, sweep=0,
                              properties=["stable-labels", "ok-reaches-target"])
    by = {r.name: r for r in report.results}
    assert by["ok-reaches-target"].passed  # every answer is right ...
    assert not by["stable-labels"].passed  # ... but the labels swap at y = 0


def test_a_plugin_answering_degrees_fails_without_the_hosts_degrees_warning(tmp_path):
    """The kit judges answers by where their FK leads: a plugin that answers in degrees
    fails ok-reaches-target, and the host's "degrees passed as radians?" RangeWarning,
    meant for a caller's own joints, is not raised from the kit's FK of the answers."""
    import warnings

    plugin = _opw_plugin(tmp_path, "degrees",
                         "    return [(np.degrees(q[0, k]), w[0, k]) for k in range(8)]\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        report = check_kinematics(ROBOTS / "kr125_universal.toml", 9, plugins=[plugin],
                                  entry_points=False, examples=20, sweep=300,
                                  properties=["ok-reaches-target"])
    assert not report.passed
    assert not [w for w in caught if issubclass(w.category, er.RangeWarning)]


def test_a_plugin_that_raises_for_some_targets_gets_a_report_not_an_exception(tmp_path):
    """The sweep solves its targets in one batch; a plugin raising for one of them made
    the whole check raise. Now the check reports it as a counterexample with the target
    (shrunk like any other) and the plugin's error."""
    plugin = _opw_plugin(tmp_path, "raiser",
                         "    if bTt[0, 3] > 1500:\n"
                         "        math.acos(1.5)\n"
                         "    return [(q[0, k], w[0, k]) for k in range(8)]\n")
    report = check_kinematics(ROBOTS / "kr125_universal.toml", 9, plugins=[plugin],
                              entry_points=False, examples=20, sweep=300,
                              properties=["ok-reaches-target", "original-among-ok"])
    assert not report.passed
    cx = report.failures[0].counterexample
    assert cx is not None and cx.target[0, 3] > 1500 and cx.got == "an error"
    assert "inverse raised ValueError: math domain error" in format_report(report)


def test_the_kit_finds_the_reports_upright_projection_in_the_scara_stages():
    """Stage 03 on turns a tilted target upright and says OK (correction 6 of
    docs/tutorial/README.md); the finished plugin says Unreach."""
    from er_dvlp import tutorial as tut

    s = tut.stage("scara-dh", "06")
    stage = check_kinematics(s.robot, None, plugins=[s.path], entry_points=False,
                             examples=100, properties=["ok-on-any-target"], sweep=1000)
    assert not stage.passed
    cx = stage.failures[0].counterexample
    assert er.rotation_angle(np.eye(4), cx.target) > 1e-3  # a tilted target
    final = check_kinematics(ROBOTS / "sr6_dh.toml", 13, examples=100,
                             properties=["ok-on-any-target"], sweep=1000)
    assert final.passed


def test_cli_check_takes_the_solvers_tolerances():
    p = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "kr125_dh", "--kin", "14",
                        "--tol-mm", "0.1", "--tol-deg", "0.1", "--examples", "20", "--quiet",
                        "--sweep", "100",
                        "--property", "ok-reaches-target", "--property", "ok-on-any-target"],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stdout + p.stderr
    strict = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "kr125_dh", "--kin",
                             "14", "--examples", "20", "--sweep", "100", "--quiet", "--property",
                             "ok-on-any-target", "--tol-mm", "1e-6", "--tol-deg", "1e-6"],
                            capture_output=True, text=True, cwd=ROOT)
    assert strict.returncode == 1  # its 0.1 mm OKs miss a 1e-6 mm tolerance
    default = subprocess.run([sys.executable, "-m", "er_dvlp", "check", "kr125_dh", "--kin",
                              "14", "--examples", "20", "--sweep", "100", "--quiet",
                              "--property", "ok-on-any-target"],
                             capture_output=True, text=True, cwd=ROOT)
    assert default.returncode == 0, default.stdout  # 14's own declared tolerance

"""Kit profiles by solver kind: built-in 14 passes its own kit on four arms (6 and 7
axes) at its declared tolerance, and every planted bug of 14 is caught."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS, ROOT

import er_dvlp as er
from er_dvlp.solvers import numerical as nm
from er_dvlp.testing import check_kinematics, format_report, kit_tolerance
from er_dvlp.testing.mutants import MUTANTS, kill_rate, mutant_source
from er_dvlp.testing.mutants import ROBOTS as MUTANT_ROBOTS

DATA = ROOT / "tests" / "data"
ARMS = [ROBOTS / "kr125_dh.toml", DATA / "ur5e.urdf", DATA / "panda.urdf",
        DATA / "iiwa14.urdf"]


@pytest.mark.parametrize("path", ARMS, ids=lambda p: p.stem)
def test_14_passes_its_own_kit_on_6_and_7_axis_arms(path):
    # failed before: ok-reaches-target at 1e-6 mm, stable-labels, straight-trace
    # ("Inconsistent results from replaying"), never-unreach-reachable on 7 axes.
    # Run as a user runs it (the CLI, in a process of its own). In the whole suite's
    # process the Panda's tracks-path verdict once depended on what ran before:
    # Hypothesis drew constants from the modules imported so far; the kit's search no
    # longer does (test_kit_reproducible.py holds it).
    import json
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "er_dvlp", "check", str(path), "--kin", "14",
                        "--examples", "25", "--seed", "0", "--sweep", "1500", "--quiet",
                        "--json"], capture_output=True, text=True)
    report = json.loads(p.stdout)
    assert p.returncode == 0 and report["passed"], p.stdout[-3000:] + p.stderr[-2000:]
    by = {r["name"]: r for r in report["properties"]}
    for name in ("original-among-ok", "distinct-configurations", "stable-labels"):
        assert by[name]["skipped"].startswith("not for a numerical solver")
    for name in ("converges-nearby", "tracks-path", "straight-trace"):
        assert by[name]["examples"] > 0 and not by[name]["skipped"]


def test_a_numerical_slot_is_checked_at_its_declared_tolerance():
    host = er.Host(ROBOTS / "kr125_dh.toml")
    tol = kit_tolerance(host, 14)
    assert tol.mm == pytest.approx(0.1) and tol.rad == pytest.approx(0.1 * er.RAD)
    assert tol.trace_mm == pytest.approx(0.2)  # two points anywhere within 0.1 mm
    closed = kit_tolerance(host, 11)
    assert (closed.mm, closed.rad) == (1e-6, 1e-6)
    given = kit_tolerance(host, 14, er.testing.Tolerance(mm=0.01, rad=0.01))
    assert (given.mm, given.rad) == (0.01, 0.01)


def test_a_masked_orientation_is_declared_as_positions_only(tmp_path):
    f = tmp_path / "r.toml"
    f.write_text((ROBOTS / "kr125_dh.toml").read_text().split("# Bodies")[0]
                 + "\n[numerical]\nmask = [1, 1, 1, 0, 0, 0]\ntol_trans = 0.5\n")
    assert nm.tolerance(er.load_robot(f)) == (0.5, np.inf)


def test_restart_points_do_not_depend_on_the_targets_last_bits():
    # the stream was seeded by the target's bits: a target and the same one 1e-13 off
    # (a pose rounded for the command line) could differ in success
    r = er.load_robot(DATA / "iiwa14.urdf")
    rng = np.random.default_rng(5)
    T = r.forward(rng.uniform(r.lower, r.upper, (300, 7)))
    T2 = T.copy()
    T2[:, :3, 3] += 1e-13 * rng.standard_normal((300, 3))
    opt = nm.NumericalOptions(restarts=3)  # few restarts: some targets need them
    a = nm.solve(r, T, np.zeros(7), opt)
    b = nm.solve(r, T2, np.zeros(7), opt)
    assert np.array_equal(a.converged, b.converged)
    assert a.iterations.sum() > 2 * 300  # the restarts were at work
    assert np.abs(a.q - b.q).max() < 1e-6


def test_default_restarts_solve_every_random_target_of_a_7_axis_arm():
    for name in ("panda", "iiwa14"):
        r = er.load_robot(DATA / f"{name}.urdf")
        rng = np.random.default_rng(0)
        T = r.forward(rng.uniform(r.lower, r.upper, (3000, 7)))
        res = nm.solve(r, T, np.zeros(7))
        assert res.converged.all(), name


def test_a_profile_is_checked_when_registered(tmp_path):
    with pytest.raises(ValueError, match="kind"):
        er.SolverProfile("iterative")
    with pytest.raises(ValueError, match="mm, rad"):
        er.SolverProfile("numerical", tolerance=(0.0, 1.0))
    p = tmp_path / "bad.py"
    p.write_text("import er_dvlp as er\n\n@er.hookimpl\ndef er_register_kinematics(register):\n"
                 "    register(slot=3, name='x', inverse=lambda t: None, configs=1,\n"
                 "             profile='numerical')\n")
    with pytest.raises(er.PluginError, match=r"profile must be an er_dvlp\.SolverProfile"):
        er.Host(ROBOTS / "kr125_dh.toml", plugins=[p], entry_points=False)


def test_the_unmutated_numerical_plugin_passes(tmp_path):
    plugin = tmp_path / "num.py"
    plugin.write_text(mutant_source(None, "numerical"))
    for robot, kin in MUTANT_ROBOTS["numerical"]:
        report = check_kinematics(ROOT / robot, kin, plugins=[plugin], entry_points=False,
                                  examples=25, sweep=1000)
        assert report.passed, format_report(report)


def test_every_planted_bug_of_14_is_caught():
    rows = kill_rate(examples=25, sweep=1000, families=("numerical",))
    assert len(rows) == len([m for m in MUTANTS if m.family == "numerical"]) >= 7
    missed = [r["mutant"] for r in rows if not r["killed"]]
    assert not missed, rows

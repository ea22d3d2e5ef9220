"""Special targets, not only special joints: a wrist point or the TIP on axis 1
(straight above the base) in the strategies, the sweep and the paths of stable-labels;
the 5-axis corpus arm (tests/plugins/corpus/five_axis.py) passes correct and fails
buggy at the default search budget."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS, ROOT
from hypothesis import given, settings

import er_dvlp as er
from er_dvlp.testing import check_kinematics, format_report
from er_dvlp.testing import strategies as ers
from er_dvlp.testing._singular import (
    _axis_points,
    _off_axis,
    axis_one,
    on_axis_one,
    special_vectors,
)

CORPUS = ROOT / "tests" / "plugins" / "corpus"
FIVE, FIVE_PLUGIN = CORPUS / "five_axis.toml", CORPUS / "five_axis.py"
HOSTS = {"five_axis": (FIVE, [FIVE_PLUGIN]), "kr125_dh": (ROBOTS / "kr125_dh.toml", []),
         "ur5_dh": (ROBOTS / "ur5_dh.toml", [])}


def _host(name):
    path, plugins = HOSTS[name]
    return er.Host(path, plugins=plugins, entry_points=False)


def _nearest_offset(host, Q):
    c, w = axis_one(host)
    return np.min([np.linalg.norm(_off_axis(host.robot, Q, m, c, w), axis=1)
                   for m in _axis_points(host.robot)], axis=0)


@pytest.mark.parametrize("name", list(HOSTS))
def test_joints_with_a_point_on_axis_1_are_found_for_any_arm(name):
    host = _host(name)
    c, w = axis_one(host)
    assert np.allclose(w, [0, 0, 1]) and np.allclose(c, 0, atol=1e-9)  # axis 1: base z
    Q, D = on_axis_one(host)
    assert len(Q) >= 50 and bool(np.all(host.robot.within_range(Q)))
    assert float(_nearest_offset(host, Q).max()) < 1e-9 * 3000  # on axis 1
    assert np.allclose(np.linalg.norm(D, axis=1), 1) and not D[:, 0].any()


def test_a_scara_and_a_plugin_robot_have_none():
    sr6 = er.Host(ROBOTS / "sr6_dh.toml", entry_points=False)
    assert len(on_axis_one(sr6)[0]) == 0  # its arm never folds onto axis 1


@settings(max_examples=20, deadline=None)
@given(ex=ers.axis_one_crossings(er.load_robot(FIVE)))
def test_crossing_paths_carry_a_point_across_axis_1(ex):
    q, dq = ex
    h = er.Host(FIVE, entry_points=False)
    c, w = axis_one(h)
    r = h.robot
    ends = np.stack([q, q + dq])
    # some point's offset from axis 1 turns round (it crosses the axis in between)
    crossed = [float(np.prod(_off_axis(r, ends, m, c, w), axis=0).sum()) < 0
               for m in _axis_points(r)]
    assert any(crossed)


def test_the_sweep_has_special_targets_on_axis_1():
    host = _host("kr125_dh")
    S = special_vectors(host, 1000, np.random.default_rng(0))
    on = _nearest_offset(host, S) < 1e-6
    assert on.sum() >= 200  # a fifth of them


def test_a_bug_only_on_axis_1_is_caught(tmp_path):
    # slot 7 calls every target whose wrist point lies on axis 1 Unreach (the 6-axis
    # arm's shoulder singularity, which the 5-axis arm does not have there): random
    # joints never put it there, so this failed before the special targets
    report = check_kinematics(FIVE, 7, plugins=[FIVE_PLUGIN], entry_points=False,
                              examples=100, sweep=0, properties=[
                                  "never-unreach-reachable", "never-unreach-singular"])
    failed = {r.name for r in report.results if not r.passed}
    assert failed & {"never-unreach-reachable", "never-unreach-singular"}, \
        format_report(report)
    cx = next(r.counterexample for r in report.results if r.name in failed)
    q = cx.q
    assert _nearest_offset(_host("five_axis"), q[None])[0] < 1e-6


@pytest.mark.parametrize("slot,passes", [(2, True), (3, False), (4, False), (5, False),
                                         (6, False)])
def test_five_axis_stable_labels_at_the_default_budget(slot, passes):
    # 2: correct with label_of; 3: correct without it (the flip cannot be told from a
    # swap); 4: back labels swapped; 5, 6: front from the sign of x (with and without
    # label_of). Before: 2 and 3 passed only because the search never crossed axis 1,
    # 4 passed at the default budget and at 1000 (the numbers)
    report = check_kinematics(FIVE, slot, plugins=[FIVE_PLUGIN], entry_points=False,
                              examples=100, sweep=0, properties=["stable-labels"])
    assert report.passed == passes, format_report(report)
    if slot == 3:
        assert "label_of" in report.results[0].counterexample.error


def test_the_correct_five_axis_plugin_passes_the_whole_kit():
    report = check_kinematics(FIVE, 2, plugins=[FIVE_PLUGIN], entry_points=False,
                              examples=20, sweep=500)
    assert report.passed, format_report(report)

"""stable-labels and a label that must flip at a regular pose: the 5-axis arm of the
corpus (tests/plugins/corpus/five_axis.py) declares where its "front" label flips with
SolverProfile(label_of=...); the kit accepts that flip, checks the declaration for
meaning and still catches real label swaps."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import er_dvlp as er
from er_dvlp.testing import Tolerance
from er_dvlp.testing._paths import stable_labels
from er_dvlp.testing.properties import PropertyFailed

CORPUS = ROOT / "tests" / "plugins" / "corpus"
FIVE = CORPUS / "five_axis.toml"
FIVE_PLUGIN = CORPUS / "five_axis.py"
#: a path along which the wrist point crosses axis 1 (q2 from 60 to 77 deg, q3 = 40):
#: a regular pose (smallest relative singular value 0.066 all along)
CROSSING = (np.radians([20.0, 60.0, 40.0, 30.0, 10.0]), np.radians([0.0, 17.0, 0, 0, 0]))


@pytest.fixture(scope="module")
def host():
    return er.Host(FIVE, plugins=[FIVE_PLUGIN], entry_points=False)


def _wrist_ahead(host, q):
    w = host.robot.link_frames(q)[4, :3, 3]
    return float(w[0] * np.cos(q[0]) + w[1] * np.sin(q[0]))


def test_the_path_crosses_axis_1_at_a_regular_pose(host):
    from er_dvlp.testing import _tolerance as tp

    q, dq = CROSSING
    path = q + np.linspace(0, 1, 12)[:, None] * dq
    ahead = [_wrist_ahead(host, p) for p in path]
    assert ahead[0] > 100 and ahead[-1] < -50
    assert float(tp.singularity(host, path).min()) > 0.05


def test_the_correct_plugin_solves_the_arm(host):
    r = host.robot
    Q = np.random.default_rng(0).uniform(r.lower, r.upper, (300, 5))
    for q in Q:
        T = host.forward(q)
        res = host.inverse(T, number=2)
        d = np.abs(np.angle(np.exp(1j * (res.q - q)))).max(axis=1)
        assert d.min() < 1e-9
        for k in np.flatnonzero(res.warnings == er.WARN_OK):
            Tk = host.forward(res.q[k])
            assert np.linalg.norm(Tk[:3, 3] - T[:3, 3]) < 1e-9


def test_an_undeclared_flip_is_a_jump(host):
    # slot 3: the same closed form without label_of: the kit cannot tell the flip from
    # a swap and says how to declare it (before label_of this was the only verdict, a
    # false alarm no correct plugin could avoid)
    with pytest.raises(PropertyFailed, match="label_of") as e:
        stable_labels(host, 3, CROSSING, Tolerance())
    assert "jumps by 3.14 rad" in str(e.value)


def test_a_declared_flip_where_the_labels_quantity_vanishes_passes(host):
    stable_labels(host, 2, CROSSING, Tolerance())  # raises nothing


def test_swapped_labels_are_caught_with_a_label_of_declared(host):
    # slot 4: the back configurations' elbow labels swapped: the branch that was
    # "front, elbow up" goes on as "back, elbow up", which slot 4 calls configuration 3
    with pytest.raises(PropertyFailed, match="jumps"):
        stable_labels(host, 4, CROSSING, Tolerance())
    # and on a path with no flip at all: its configurations carry the other label
    q = np.radians([20.0, 100.0, 40.0, 30.0, 10.0])
    assert _wrist_ahead(host, q) < 0
    with pytest.raises(PropertyFailed, match="do not carry its label"):
        stable_labels(host, 4, (q, np.radians([5.0, 2, 2, 2, 2])), Tolerance())


def test_a_label_of_that_depends_on_where_the_arm_points_is_refused(host):
    # slot 5: "front" from the sign of the wrist point's x, declared as such: a label
    # swap on the regular plane x = 0 cannot be excused by declaring it
    q = np.radians([60.0, 60.0, 40.0, 30.0, 10.0])
    with pytest.raises(PropertyFailed, match="axis 1 turns"):
        stable_labels(host, 5, (q, np.radians([2.0, 2, 2, 2, 2])), Tolerance())


def test_a_profile_refuses_a_label_of_that_is_no_function():
    with pytest.raises(ValueError, match="label_of"):
        er.SolverProfile(label_of=3)

"""Built-in 19: Bosch TurboSCARA SR series (any RRTR SCARA)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er
from er_dvlp.solvers import scara


def _host(name):
    return er.Host(ROBOTS / f"{name}.toml", entry_points=False)


def _diff(robot, a, b):
    d = np.where(robot.rotary, np.abs(np.angle(np.exp(1j * (a - b)))), np.abs(a - b))
    return d.max(axis=-1)


@pytest.mark.parametrize("name", ["sr6_universal", "sr6_dh"])
def test_round_trip_1000_joint_vectors(name):
    h = _host(name)
    r = h.robot
    Q = np.random.default_rng(2).uniform(r.lower, r.upper, (1000, 4))
    T = r.forward(Q)
    res = h.inverse(T, number=19)
    assert res.q.shape == (1000, 2, 4)
    err = np.abs(r.forward(res.q) - T[:, None]).max(axis=(-1, -2))
    assert err[res.ok].max() < 1e-6
    assert ((_diff(r, res.q, Q[:, None]) < 1e-9) & res.ok).any(axis=1).all()


def test_right_and_left_arm():
    h = _host("sr6_universal")
    q = np.array([0.2, 0.8, -50.0, 0.3])
    res = h.inverse(h.robot.forward(q), number=19)
    assert scara.CONFIG_LABELS == ("right arm", "left arm")
    assert res.q[0, 1] > 0 > res.q[1, 1]  # forearm counter-clockwise / clockwise
    np.testing.assert_allclose(res.q[0], q, atol=1e-12)


def test_unreach_outside_the_annulus_and_for_a_tilted_tool():
    h = _host("sr6_dh")
    far = er.trans(700.0, 0.0, 600.0)
    assert (h.inverse(far, number=19).warnings == er.WARN_UNREACH).all()
    inner = er.trans(30.0, 0.0, 600.0)  # closer to axis 1 than 330 - 270
    assert (h.inverse(inner, number=19).warnings == er.WARN_UNREACH).all()
    tilted = h.robot.forward(np.array([0.2, 0.8, -50.0, 0.3])) @ er.rob_kin_rot(er.ROT_X, 0.01)
    assert (h.inverse(tilted, number=19).warnings == er.WARN_UNREACH).all()


def test_stretched_arm_is_singular():
    h = _host("sr6_universal")
    res = h.inverse(h.robot.forward(np.array([0.4, 0.0, -20.0, 0.1])), number=19)
    assert (res.warnings == er.WARN_SINGULAR).all()


def test_stroke_beyond_range_is_swe_exceed():
    h = _host("sr6_universal")
    q = np.array([0.4, 0.9, 50.0, 0.1])  # stroke +50 mm, range -200..0
    res = h.inverse(h.robot.forward(q), number=19)
    assert res.warnings[0] == er.WARN_SWE_EXCEED
    np.testing.assert_allclose(res.q[0], q, atol=1e-9)


@settings(max_examples=40)
@given(st.floats(100, 600), st.floats(100, 600), st.floats(-300, 300), st.floats(-300, 0),
       st.sampled_from([1, -1]), st.sampled_from([1, -1]), st.floats(-90, 90))
def test_random_scaras(l1, l2, l4z, base_z, d2, d4, off1):
    robot = er.Robot.from_dict({"name": "random SCARA", "kinematics": "universal",
                                "base": {"xyz": [0.0, 0.0, base_z]},
                                "joints": [
                                    {"motion": "Rz", "x": l1, "offset": off1},
                                    {"motion": "Rz", "x": l2, "direction": d2},
                                    {"motion": "Tz"},
                                    {"motion": "Rz", "z": l4z, "direction": d4}]})
    Q = np.random.default_rng(0).uniform([-3, -3, -200, -3], [3, 3, 0, 3], (50, 4))
    T = robot.forward(Q)
    q, w = scara.solve(robot, T)
    ok = w == er.WARN_OK
    err = np.abs(robot.forward(q) - T[:, None]).max(axis=(-1, -2))
    assert err[ok].max(initial=0) < 1e-6
    assert ((_diff(robot, q, Q[:, None]) < 1e-6) & (w != er.WARN_UNREACH)).any(axis=1).all()


@pytest.mark.parametrize("name", ["kr125_dh", "kr125_standard"])
def test_non_scaras_are_refused(name):
    with pytest.raises(er.KinematicsError, match="not an RRTR SCARA"):
        _host(name).inverse(np.eye(4), number=19)


def test_a_tool_axis_turned_upside_down_is_unreach_in_both_configurations():
    """The SR6's TIP z axis is parallel to its vertical axes: a target with the z axis
    turned over (a = -z) is no turn about z, and no configuration may call it OK."""
    robot = er.load_robot("tutorial/robots/sr6_dh.toml")
    T = robot.forward(np.array([0.3, -0.4, 120.0, 0.2]))
    flip = np.diag([1.0, -1.0, -1.0, 1.0])  # a turn of pi about the TIP's x axis
    res = er.Host(robot, entry_points=False).inverse(T @ flip, number=19)
    assert (res.warnings == er.WARN_UNREACH).all()

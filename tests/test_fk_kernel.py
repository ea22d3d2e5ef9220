"""The compiled chain kernel against the descriptions' definitions, written out here.

The reference builds each robot's TIP frame as a product of 4x4 elementary matrices
straight from the DH / universal / standard definitions (docs/robot-files.md), with no
code of the SDK's chain; the kernel must agree on every shipped robot and on random
robots of each description, for FK, link frames and the geometric Jacobian.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest
from conftest import ROBOTS
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er

DEG = np.pi / 180.0


def rot(axis: int, t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    i, j = (axis + 1) % 3, (axis + 2) % 3
    M = np.eye(4)
    M[i, i], M[i, j], M[j, i], M[j, j] = c, -s, s, c
    return M


def tr(x: float, y: float, z: float) -> np.ndarray:
    M = np.eye(4)
    M[:3, 3] = x, y, z
    return M


def reference_frames(robot: er.Robot, q: np.ndarray) -> list[np.ndarray]:
    """Base frame, then the frame after each joint, for one joint vector q (rad, mm)."""
    T = robot.base.copy()
    out = [T]
    std = robot.standard
    lens = None if std is None else [
        (std["l1x"], std["l1y"], std["l1z"]), (std["l2x"], std["l2y"], std["l2z"]),
        (std["l3x"], std["l3y"], std["l3z"]), (0, 0, 0), (0, 0, std["l5z"]), (0, 0, 0)]
    for i, (j, qi) in enumerate(zip(robot.joints, q, strict=True)):
        theta = j.direction * qi - j.offset
        if j.dh is not None:  # Rz(theta) Tz(d) Tx(a) Rx(alpha), theta or d moving
            d = j.dh
            if d.type == "R":
                M = rot(2, d.theta + theta) @ tr(0, 0, d.d) @ tr(d.a, 0, 0) @ rot(0, d.alfa)
            else:
                M = rot(2, d.theta) @ tr(0, 0, d.d + theta) @ tr(d.a, 0, 0) @ rot(0, d.alfa)
        else:  # universal and standard: the motion, then the axis' lengths
            ax = "xyz".index(j.motion[1])
            motion = rot(ax, theta) if j.motion[0] == "R" else tr(*(np.eye(3)[ax] * theta))
            x, y, z = lens[i] if lens is not None else (j.x, j.y, j.z)
            M = motion @ tr(x, y, z)
        T = T @ M
        out.append(T)
    return out


def reference_jacobian(robot: er.Robot, q: np.ndarray) -> np.ndarray:
    """Geometric Jacobian from the reference frames: joint i moves about/along the z axis
    of the frame before it (DH), or its motion axis (universal), through its origin."""
    fr = reference_frames(robot, q)
    p = fr[-1][:3, 3]
    J = np.zeros((6, robot.dofs))
    for i, j in enumerate(robot.joints):
        B = fr[i]
        w = B[:3, "xyz".index(j.motion[1])]
        if j.rotary:
            J[:3, i], J[3:, i] = np.cross(w, p - B[:3, 3]), w
        else:
            J[:3, i] = w
        J[:, i] *= j.direction
    return J


SHIPPED = [p.stem for p in sorted(ROBOTS.glob("*.toml"))]


def _joints(robot: er.Robot, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-3.0, 3.0, (n, robot.dofs)) * np.where(robot.rotary, 1.0, 300.0)


@pytest.mark.parametrize("stem", SHIPPED)
def test_shipped_robots_agree_with_the_definitions(stem):
    robot = er.load_robot(ROBOTS / f"{stem}.toml")
    Q = _joints(robot, 20, seed=3)
    ref = np.array([reference_frames(robot, q) for q in Q])  # (20, dofs + 1, 4, 4)
    np.testing.assert_allclose(robot.forward(Q), ref[:, -1], rtol=0, atol=1e-9)
    for q, r in zip(Q, ref, strict=True):
        np.testing.assert_allclose(robot.forward(q), r[-1], rtol=0, atol=1e-9)
    links = robot.link_frames(Q)
    np.testing.assert_allclose(links[:, 1:robot.dofs + 1], ref[:, 1:], rtol=0, atol=1e-9)
    J = np.array([reference_jacobian(robot, q) for q in Q])
    np.testing.assert_allclose(robot.jacobian(Q), J, rtol=0, atol=1e-9)


finite = st.floats(-600.0, 600.0, allow_nan=False, allow_infinity=False)
angle = st.floats(-180.0, 180.0, allow_nan=False, allow_infinity=False)
common = {"offset": angle, "direction": st.sampled_from([1, -1])}
universal_joint = st.fixed_dictionaries({
    "motion": st.sampled_from(["Rx", "Ry", "Rz", "Tx", "Ty", "Tz"]), "x": finite, "y": finite,
    "z": finite, **common})
dh_joint = st.fixed_dictionaries({
    "type": st.sampled_from(["R", "T"]), "theta": angle, "d": finite, "a": finite,
    "alpha": st.one_of(st.sampled_from([0.0, 90.0, -90.0, 180.0]), angle), **common})
base = st.fixed_dictionaries({"xyz": st.lists(finite, min_size=3, max_size=3),
                              "abc": st.lists(angle, min_size=3, max_size=3)})


@st.composite
def random_robots(draw: st.DrawFn) -> er.Robot:
    kind = draw(st.sampled_from(["universal", "dh", "standard"]))
    data: dict = {"name": f"random {kind}", "kinematics": kind, "base": draw(base)}
    if kind == "standard":
        data["joints"] = draw(st.lists(st.fixed_dictionaries(common), min_size=6, max_size=6))
        keys = ("l1x", "l1y", "l1z", "l2x", "l2y", "l2z", "l3x", "l3y", "l3z", "l5z")
        data["standard"] = {k: draw(finite) for k in keys}
    else:
        data["joints"] = draw(st.lists(universal_joint if kind == "universal" else dh_joint,
                                       min_size=1, max_size=8))
    return er.Robot.from_dict(data)


@settings(max_examples=60, deadline=None)
@given(robot=random_robots(), seed=st.integers(0, 2**16))
def test_random_robots_of_each_description_agree_with_the_definitions(robot, seed):
    Q = _joints(robot, 4, seed)
    ref = np.array([reference_frames(robot, q) for q in Q])
    np.testing.assert_allclose(robot.forward(Q), ref[:, -1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(robot.forward(Q[1]), ref[1, -1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(robot.link_frames(Q)[:, :robot.dofs + 1], ref, rtol=0,
                               atol=1e-9)
    J = np.array([reference_jacobian(robot, q) for q in Q])
    np.testing.assert_allclose(robot.jacobian(Q), J, rtol=0, atol=1e-9)


def test_single_is_the_batch_of_one_bit_for_bit():
    r = er.load_robot(ROBOTS / "kr125_universal.toml")
    Q = _joints(r, 50, seed=5)
    B = r.forward(Q)
    assert all(np.array_equal(r.forward(q), B[i]) for i, q in enumerate(Q))
    assert np.array_equal(r.forward(Q.reshape(5, 10, 6)), B.reshape(5, 10, 4, 4))
    assert np.array_equal(r.forward(Q.tolist()), B)  # lists, too


def test_read_only_strided_and_integer_inputs():
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    Q = _joints(r, 6, seed=1)
    want = r.forward(Q)
    ro = Q.copy()
    ro.setflags(write=False)
    np.testing.assert_array_equal(r.forward(ro), want)
    np.testing.assert_array_equal(r.forward(ro[2]), want[2])
    np.testing.assert_array_equal(r.forward(np.asfortranarray(Q)), want)
    np.testing.assert_array_equal(r.forward(np.concatenate([Q, Q], 1)[:, ::2][:, :6]),
                                  r.forward(np.concatenate([Q, Q], 1)[:, ::2][:, :6].copy()))
    np.testing.assert_array_equal(r.forward(np.broadcast_to(Q[0], (3, 6))),
                                  np.broadcast_to(want[0], (3, 4, 4)))
    np.testing.assert_array_equal(r.forward(np.zeros(6, dtype=np.int32)), r.forward(np.zeros(6)))


# --- non-finite and non-numeric joints -------------------------------------------------

@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_joints_give_nan_frames_single_and_batch_without_warnings(bad):
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    Q = _joints(r, 3, seed=4)
    good = r.forward(Q)
    Q[1, 2] = bad
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning either
        single = r.forward(Q[1])
        batch = r.forward(Q)
        links = r.link_frames(Q)
        J = r.jacobian(Q)
        tcp = r.forward_tcp(Q[1])
    assert single.shape == (4, 4) and np.isnan(single).all()
    assert np.isnan(batch[1]).all() and np.isnan(tcp).all()
    np.testing.assert_array_equal(batch[[0, 2]], good[[0, 2]])  # the others unaffected
    assert np.isnan(links[1]).all() and np.isfinite(links[[0, 2]]).all()
    assert np.isnan(J[1]).all() and np.isfinite(J[[0, 2]]).all()


@pytest.mark.parametrize("q, says", [
    (["a"] * 6, r"shape \(6,\) and dtype <U1"),
    (np.zeros(6, dtype=complex), r"shape \(6,\) and dtype complex128"),
    ([1j, 0, 0, 0, 0, 0], "complex128"),
    (np.array([None] * 6), "dtype object"),
    (np.array(["1"] * 12, dtype=object).reshape(2, 6), r"shape \(2, 6\) and dtype object"),
    ([[0.0] * 6, [0.0] * 5], "ragged"),
])
def test_joints_that_are_not_real_numbers_are_a_frame_error(q, says):
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    for f in (r.forward, r.forward_tcp, r.jacobian, r.link_frames):
        with pytest.raises(er.FrameError, match="real numbers") as info:
            f(q)
        assert info.match(says) and r.name in str(info.value)


def test_python_numbers_in_an_object_array_are_accepted():
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    q = np.array([0.1, 0, 0.2, 0, 0.3, np.float32(0.5)], dtype=object)
    np.testing.assert_array_equal(r.forward(q), r.forward(q.astype(float)))


def test_plugin_robot_has_no_chain():
    r = er.load_robot(ROBOTS.parent.parent / "tests" / "plugins" / "palletizer.toml")
    assert r.kinematics == "plugin"
    for f in (r.forward, r.jacobian, r.link_frames):
        with pytest.raises(er.KinematicsError, match="Host"):
            f(np.zeros(r.dofs))


def test_loading_a_robot_does_not_import_numba():
    # numba comes in with the first forward kinematics, not with the package or a robot
    code = ("import sys, er_dvlp as er; r = er.load_robot(sys.argv[1]); "
            "assert 'numba' not in sys.modules, 'numba at load'; r.forward([0.0] * 6); "
            "assert 'numba' in sys.modules")
    p = subprocess.run([sys.executable, "-c", code, str(ROBOTS / "kr125_dh.toml")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr

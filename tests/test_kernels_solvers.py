"""The compiled solvers 15, 17, 19: one absolute reach tolerance (issue 10), single ==
batch bit for bit through the host, and random robots on random stands round-tripping."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOTS
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import frames, opw_robots, scaras

import er_dvlp as er
from er_dvlp.solvers import opw, scara
from er_dvlp.solvers._common import REACH_TOL

OK_MM = 1e-6  # the OK tolerance of the conformance kit
INSIDE = (0.0, 3e-8, 5e-8)  # beyond reach by less than REACH_TOL [mm]
OUTSIDE = (2e-7, 1e-6, 3e-6, 1e-5)  # beyond it (issue 10: 1e-6 .. 1e-5 were Singular)


def _miss(robot, q, T):
    return np.abs(robot.forward(q) - T).max(axis=(-1, -2))


def _stretched_opw(robot, q, delta):
    """Target of ``q`` with the arm stretched, its wrist centre moved ``delta`` mm
    farther from axis 2 within the arm plane."""
    g = opw.geometry(robot)
    bias = robot._bias
    m = robot.theta(q) + bias
    m[2] = g.s3 * -float(np.arctan2(g.L3v[1], g.L3v[0]) - np.arctan2(g.L2v[1], g.L2v[0]))
    q = robot.q_from_theta(m - bias)
    T = robot.forward(q)
    c = T[:3, :3] @ g.c_tip + T[:3, 3]
    F = robot.link_frames(q)[1]  # frame before axis 2's motion: origin on axis 2
    u = F[:3, robot.joints[1].axis]
    d = c - F[:3, 3]
    d -= (d @ u) * u
    T[:3, 3] += delta * d / np.linalg.norm(d)
    return T


@pytest.mark.parametrize("name", ["kr125_universal", "kr125_dh", "kr125_standard",
                                  "abb_irb2400", "fanuc_r2000ic"])
def test_beyond_reach_is_unreach_or_reached(name):
    robot = er.load_robot(ROBOTS / f"{name}.toml")
    q = np.array([0.3, -0.2, 0.0, 0.4, 0.9, -0.3])
    unreach0 = None
    for delta in INSIDE + OUTSIDE:
        T = _stretched_opw(robot, q, delta)
        qs, w = opw.solve(robot, T[None])
        reached = w[0] != er.WARN_UNREACH
        assert _miss(robot, qs[0][reached], T).max(initial=0) <= OK_MM, delta
        if unreach0 is None:  # delta 0: the 4 stretched configurations are reached
            unreach0 = int((~reached).sum())
            assert (w[0][reached] != er.WARN_OK).sum() >= 4  # Singular (or SWE Exceed)
        # beyond REACH_TOL exactly those 4 turn Unreach
        assert (~reached).sum() == unreach0 + (0 if delta < REACH_TOL else 4), (delta, w)


def test_the_reach_tolerance_is_the_same_in_every_description():
    robots = [er.load_robot(ROBOTS / f"kr125_{d}.toml") for d in ("universal", "dh",
                                                                 "standard")]
    q = np.array([-0.7, 0.1, 0.0, -1.0, 0.5, 2.0])
    for delta in INSIDE + OUTSIDE:
        T = _stretched_opw(robots[0], q, delta)
        ws = [opw.solve(r, T[None])[1] for r in robots]
        for w in ws[1:]:
            np.testing.assert_array_equal(w, ws[0])


@pytest.mark.parametrize("name", ["sr6_universal", "sr6_dh"])
def test_scara_beyond_reach_is_unreach_or_reached(name):
    robot = er.load_robot(ROBOTS / f"{name}.toml")
    g = scara.geometry(robot)
    bias = robot._bias
    m = robot.theta(np.array([0.4, 0.0, -50.0, 0.2])) + bias
    m[1] = g.signs[1] * -float(np.arctan2(g.L2v[1], g.L2v[0])
                               - np.arctan2(g.L1v[1], g.L1v[0]))
    T0 = robot.forward(robot.q_from_theta(m - bias))
    TA = np.linalg.inv(g.A) @ T0
    c = TA[:3, :3] @ g.c_tip + TA[:3, 3]
    out = g.A[:3, :3] @ np.array([c[0], c[1], 0.0]) / np.hypot(c[0], c[1])
    for delta in INSIDE + OUTSIDE:
        T = T0.copy()
        T[:3, 3] += delta * out
        qs, w = scara.solve(robot, T[None])
        expected = er.WARN_SINGULAR if delta < REACH_TOL else er.WARN_UNREACH
        assert (w[0] == expected).all(), (delta, w)
        if delta < REACH_TOL:
            assert _miss(robot, qs[0], T).max() <= OK_MM


@pytest.mark.parametrize("name, number", [("kr125_standard", 15), ("kr125_dh", 17),
                                          ("sr6_dh", 19)])
def test_host_single_calls_give_the_batch_bits(name, number):
    h = er.Host(ROBOTS / f"{name}.toml", entry_points=False)
    r = h.robot
    lo = np.where(np.isfinite(r.lower), r.lower, -np.pi)
    hi = np.where(np.isfinite(r.upper), r.upper, np.pi)
    T = r.forward(np.random.default_rng(8).uniform(lo - 0.2, hi + 0.2, (40, r.dofs)))
    batch = h.inverse(T, number=number)
    assert {er.WARN_OK, er.WARN_SWE_EXCEED} <= set(batch.warnings.ravel().tolist())
    for i in range(len(T)):
        one = h.inverse(T[i], number=number)
        np.testing.assert_array_equal(one.q, batch.q[i])
        np.testing.assert_array_equal(one.warnings, batch.warnings[i])


def _angle_diff(robot, a, b):
    d = np.abs(a - b)
    return np.where(robot.rotary, np.abs(np.angle(np.exp(1j * (a - b)))), d).max(axis=-1)


def _round_trip(robot, n, seed, number):
    h = er.Host(robot, entry_points=False)
    Q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, robot.dofs))
    if robot.dofs == 4:
        Q[:, 2] = np.random.default_rng(seed).uniform(-200.0, 0.0, n)
    T = robot.forward(Q)
    res = h.inverse(T, number=number)
    ok = res.warnings == er.WARN_OK
    assert _miss(robot, res.q, T[:, None])[ok].max(initial=0) < 1e-6
    same = _angle_diff(robot, res.q, Q[:, None]) < 1e-6
    assert (same & (res.warnings != er.WARN_UNREACH)).any(axis=1).all()
    for i in range(0, n, 7):
        one = h.inverse(T[i], number=number)
        np.testing.assert_array_equal(one.q, res.q[i])


@settings(max_examples=30, deadline=None)
@given(opw_robots(), frames(), st.integers(0, 2**31))
def test_random_arms_on_random_stands_round_trip(robot, base, seed):
    _round_trip(robot.replace(base=base), 40, seed, 17)


@settings(max_examples=30, deadline=None)
@given(scaras(), st.floats(-3.0, 3.0), st.integers(0, 2**31))
def test_random_scaras_on_turned_stands_round_trip(robot, turn, seed):
    base = er.rob_kin_rot(er.ROT_Z, turn) @ robot.base
    _round_trip(robot.replace(base=base), 40, seed, 19)


def test_threads_solving_large_batches_at_once_get_the_answers_of_one():
    import threading

    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    s = er.load_robot(ROBOTS / "sr6_dh.toml")
    T = r.forward(np.random.default_rng(3).uniform(-2.0, 2.0, (3000, 6)))
    U = s.forward(np.random.default_rng(4).uniform([-2, -2, -200, -2], [2, 2, 0, 2],
                                                   (3000, 4)))
    want = opw.solve(r, T), scara.solve(s, U)
    got: list[bool] = []

    def work(k):
        for _ in range(5):
            q, w = opw.solve(r, T) if k % 2 else scara.solve(s, U)
            ref = want[k % 2 == 0]
            got.append(np.array_equal(q, ref[0]) and np.array_equal(w, ref[1]))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == [True] * 20


def test_the_kernels_use_the_documented_tolerances():
    from er_dvlp._kernels import load

    K, S = load("opw"), load("scara")
    assert (K.SINGULAR_TOL, K.ELBOW_TOL) == (opw.SINGULAR_TOL, opw.ELBOW_TOL)
    assert S.ELBOW_TOL == opw.ELBOW_TOL
    r = er.load_robot(ROBOTS / "sr6_dh.toml")
    assert scara.params(r)[S.P_REACH] == REACH_TOL == opw.params(
        er.load_robot(ROBOTS / "kr125_dh.toml"))[K.P_REACH]
    assert scara.params(r)[S.P_TILT] == scara.TILT_TOL


def test_built_ins_register_their_configuration_labels():
    kr = er.Host(ROBOTS / "kr125_standard.toml", entry_points=False)
    sr = er.Host(ROBOTS / "sr6_dh.toml", entry_points=False)
    assert kr.entry(17).labels == opw.CONFIG_LABELS == kr.entry(15).labels
    assert sr.entry(19).labels == scara.CONFIG_LABELS == ("right arm", "left arm")


def _atan2_batch():
    import math

    import numba

    from er_dvlp._kernels._scalar import atan2

    @numba.njit
    def run(y, x, out, ref):  # type: ignore[no-untyped-def]
        for i in range(y.size):
            out[i] = atan2(y[i], x[i])
            ref[i] = math.atan2(y[i], x[i])

    return run


def test_the_kernels_atan2_is_within_2_5_ulp_of_the_true_angle():
    """The solver kernels' own atan2 (half the cost of libm's) against atan2 in extended
    precision, over the plane, wide exponents, near the axes and diagonals and on the
    unit circle; where long double is only double, against libm's (within 3 ulp)."""
    run = _atan2_batch()
    rng = np.random.default_rng(7)
    n = 100_000
    t = rng.uniform(-4.0, 4.0, n)
    sets = {
        "plane": (rng.normal(size=n), rng.normal(size=n)),
        "exponents": (rng.normal(size=n) * 10.0 ** rng.uniform(-300, 300, n),
                      rng.normal(size=n) * 10.0 ** rng.uniform(-300, 300, n)),
        "near the axes": (rng.normal(size=n) * 1e-9, rng.normal(size=n)),
        "near the diagonals": (1.0 + rng.normal(size=n) * 1e-6,
                               np.sign(rng.normal(size=n)) * (1.0 + rng.normal(size=n) * 1e-9)),
        "octant borders": (np.tan(np.pi / 8) * (1.0 + rng.normal(size=n) * 1e-12),
                           np.sign(rng.normal(size=n))),
        "unit circle": (np.sin(t), np.cos(t)),
    }
    extended = np.finfo(np.longdouble).precision > np.finfo(np.float64).precision
    for name, (y, x) in sets.items():
        out, lib = np.empty(n), np.empty(n)
        run(y, x, out, lib)
        if extended:
            ref = np.arctan2(y.astype(np.longdouble), x.astype(np.longdouble))
            err = np.abs((out - ref).astype(np.float64)) / np.spacing(np.abs(out))
            assert err.max() <= 2.5, (name, err.max())
        else:  # pragma: no cover - platforms without extended precision
            assert (np.abs(out - lib) / np.spacing(np.abs(lib))).max() <= 3.0, name


def test_the_kernels_atan2_keeps_libms_special_values():
    """Signed zeros, exact axes, infinities and NaN: what math.atan2 gives, sign and all."""
    import math

    run = _atan2_batch()
    inf, nan = math.inf, math.nan
    pairs = [(0.0, 1.0), (-0.0, 1.0), (0.0, -1.0), (-0.0, -1.0), (0.0, 0.0), (-0.0, -0.0),
             (0.0, -0.0), (1.0, 0.0), (-1.0, -0.0), (1.0, 1.0), (-1.0, -1.0), (3.0, -3.0),
             (inf, 1.0), (1.0, -inf), (-inf, inf), (nan, 1.0), (1.0, nan), (5e-324, 1.0),
             (1.0, 5e-324), (1e308, 1e-308), (-1e-308, -1e308)]
    y = np.array([p[0] for p in pairs])
    x = np.array([p[1] for p in pairs])
    out, lib = np.empty(len(pairs)), np.empty(len(pairs))
    run(y, x, out, lib)
    for p, a, b in zip(pairs, out, lib, strict=True):
        assert (math.isnan(a) and math.isnan(b)) or (
            a == b and math.copysign(1.0, a) == math.copysign(1.0, b)), (p, a, b)

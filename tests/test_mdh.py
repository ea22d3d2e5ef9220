"""kinematics = "mdh" (Craig): the Panda's published table, the standard-DH rewrite."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er
from er_dvlp.robot import Robot

# Franka Emika Panda, modified DH (Craig) as Franka publishes it: a [m], d [m], alpha, theta
PANDA = [  # (a_{i-1}, d_i, alpha_{i-1})
    (0.0, 0.333, 0.0), (0.0, 0.0, -math.pi / 2), (0.0, 0.316, math.pi / 2),
    (0.0825, 0.0, math.pi / 2), (-0.0825, 0.384, -math.pi / 2), (0.0, 0.0, math.pi / 2),
    (0.088, 0.0, math.pi / 2)]


def Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def Tx(a):
    T = np.eye(4)
    T[0, 3] = a
    return T


def Tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def panda_file() -> dict:
    return {"name": "Panda", "kinematics": "mdh", "joints": [
        {"a": a * 1000, "d": d * 1000, "alpha": math.degrees(al)} for a, d, al in PANDA]}


def test_panda_fk_is_the_product_of_craigs_four_matrices_per_row():
    r = Robot.from_dict(panda_file())
    rng = np.random.default_rng(7)
    for q in [np.zeros(7), *rng.uniform(-2.8, 2.8, (5, 7))]:
        T = np.eye(4)
        for (a, d, al), th in zip(PANDA, q, strict=True):
            T = T @ Rx(al) @ Tx(a * 1000) @ Rz(th) @ Tz(d * 1000)
        assert np.abs(r.forward(q) - T).max() < 1e-9
    # at zero the flange axis points down, 88 mm forward, 333 + 316 + 384 - 0 mm up
    T0 = r.forward(np.zeros(7))
    np.testing.assert_allclose(T0[:3, 3], [88.0, 0.0, 1033.0], atol=1e-9)
    np.testing.assert_allclose(T0[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_inq_rob_dh_activ_gives_the_table_as_written_and_the_convention():
    r = Robot.from_dict(panda_file())
    t = r.dh_table()
    assert t.convention == "mdh"
    assert [round(x.a, 9) for x in t] == [round(a * 1000, 9) for a, _, _ in PANDA]
    assert t[1].alfa == pytest.approx(-math.pi / 2)
    dh = er.load_robot("tutorial/robots/kr125_dh.toml").dh_table()
    assert dh.convention == "dh"


def test_prismatic_mdh_row_theta_is_a_fixed_rotation():
    data = {"name": "p", "kinematics": "mdh", "joints": [
        {"type": "T", "theta": 30.0, "d": 100.0, "a": 50.0, "alpha": 90.0},
        {"type": "R", "a": 200.0, "alpha": -90.0, "d": 10.0}]}
    r = Robot.from_dict(data)
    q = np.array([25.0, 0.4])
    T = (Rx(math.pi / 2) @ Tx(50) @ Rz(math.radians(30)) @ Tz(125.0)
         @ Rx(-math.pi / 2) @ Tx(200) @ Rz(0.4) @ Tz(10.0))
    assert np.abs(r.forward(q) - T).max() < 1e-9


row = st.tuples(st.sampled_from("RT"), st.floats(-180, 180), st.floats(-500, 500),
                st.floats(-500, 500), st.floats(-180, 180), st.floats(-30, 30),
                st.sampled_from([1, -1]))


@settings(max_examples=40, deadline=None)
@given(rows=st.lists(row, min_size=1, max_size=7),
       base=st.lists(st.floats(-100, 100), min_size=6, max_size=6),
       q=st.lists(st.floats(-3, 3), min_size=7, max_size=7))
def test_an_mdh_file_and_its_standard_dh_rewrite_give_the_same_tip(rows, base, q):
    """Craig's rows regrouped: Rx(alpha_0) Tx(a_0) joins the base, row i of the standard
    table takes a_i, alpha_i of MDH row i+1, the last standard row has a = alpha = 0."""
    def joint(t, th, d, a, al, off, di):
        return {"type": t, "theta": th, "d": d, "a": a, "alpha": al, "offset": off,
                "direction": di}
    bt = {"xyz": base[:3], "abc": base[3:]}
    mdh = {"name": "m", "kinematics": "mdh", "base": bt,
           "joints": [joint(*r) for r in rows]}
    n = len(rows)
    std = []
    for i, (t, th, d, _a, _al, off, di) in enumerate(rows):
        a, al = (rows[i + 1][3], rows[i + 1][4]) if i + 1 < n else (0.0, 0.0)
        std.append(joint(t, th, d, a, al, off, di))
    B = er.xyzabc_to_frame(np.array([*base[:3], *np.radians(base[3:])]))
    B2 = B @ Rx(math.radians(rows[0][4])) @ Tx(rows[0][3])
    xyzabc = er.frame_to_xyzabc(B2)
    dh = {"name": "d", "kinematics": "dh",
          "base": {"xyz": list(xyzabc[:3]), "abc": list(np.degrees(xyzabc[3:]))},
          "joints": std}
    rm, rd = Robot.from_dict(mdh), Robot.from_dict(dh)
    qq = np.array(q[:n])
    assert np.abs(rm.forward(qq) - rd.forward(qq)).max() < 1e-9
    # and the converter finds the same rewrite
    from er_dvlp.formats import convert_robot

    rc = convert_robot(rm, "dh")
    assert np.abs(rc.forward(qq) - rm.forward(qq)).max() < 1e-9


def test_solver_17_and_the_jacobian_work_on_an_mdh_arm():
    # the KR 6 R700 as a modified-DH table (written by the converter), solved by 17
    from er_dvlp.formats import convert_robot

    kr6 = er.load_robot("tutorial/robots/kr6_r700.toml")
    r = convert_robot(kr6, "mdh")
    assert r.kinematics == "mdh" and r.inverse is not None and r.inverse.number == 17
    host = er.Host(r)
    q = np.radians([20, -30, 40, 50, 60, 70])
    res = host.inverse(r.forward(q))
    ok = res.warnings == er.WARN_OK
    assert ok.any()
    for qs in res.q[ok]:
        assert np.abs(r.forward(qs) - r.forward(q)).max() < 1e-6
    np.testing.assert_allclose(r.jacobian(q), kr6.jacobian(q), atol=1e-9)


@pytest.mark.parametrize("source", ["mdh", "urdf-opw", "urdf-scara"])
def test_the_conformance_kit_passes_on_mdh_and_imported_robots(source):
    from er_dvlp.formats import convert_robot
    from er_dvlp.testing import check_kinematics

    data = Path(__file__).parent / "data"
    robot = {"mdh": lambda: convert_robot(er.load_robot("tutorial/robots/kr6_r700.toml"),
                                          "mdh"),
             "urdf-opw": lambda: er.load_robot(data / "abb_irb2400.urdf"),
             "urdf-scara": lambda: er.load_robot(data / "epson_ls6.urdf")}[source]()
    report = check_kinematics(robot, examples=8, seed=1, entry_points=False)
    assert report.passed, [r.name for r in report.failures]

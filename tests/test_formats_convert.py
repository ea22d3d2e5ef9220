"""Every description converts to chain exactly; the other targets where they can."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er
from er_dvlp.cli import main
from er_dvlp.formats import ConversionError, convert_robot, to_toml
from er_dvlp.robot import Robot

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = [p for p in sorted((ROOT / "tutorial" / "robots").glob("*"))
          if p.suffix in (".toml", ".yaml")] + sorted((ROOT / "tests" / "data").glob("*.urdf"))


def _q(r: Robot, n: int = 40, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(r.lower), r.lower, np.where(r.rotary, -math.pi, -500))
    hi = np.where(np.isfinite(r.upper), r.upper, np.where(r.rotary, math.pi, 500))
    return rng.uniform(lo, hi, (n, r.dofs))


def _same(a: Robot, b: Robot) -> None:
    q = _q(a)
    assert np.abs(a.forward(q) - b.forward(q)).max() < 1e-9
    np.testing.assert_allclose(a.lower, b.lower, rtol=1e-15)  # deg <-> rad in files
    np.testing.assert_array_equal(a.tool, b.tool)


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: p.name)
def test_every_shipped_robot_converts_to_chain_and_back_through_a_file(path, tmp_path):
    r = er.load_robot(path)
    c = convert_robot(r, "chain")
    assert c.kinematics == "chain"
    _same(r, c)
    f = tmp_path / "chain.toml"
    f.write_text(to_toml(c, tmp_path))
    _same(r, er.load_robot(f))
    for to in ("dh", "mdh", "universal"):
        try:
            x = convert_robot(r, to)
        except ConversionError as exc:
            assert "use" in str(exc)  # says why and what to use instead
            continue
        _same(r, x)
        g = tmp_path / f"{to}.toml"
        g.write_text(to_toml(x, tmp_path))
        y = er.load_robot(g)
        assert y.kinematics == to
        _same(r, y)


def test_known_refusals_say_why():
    data = {"name": "t", "kinematics": "chain", "joints": [
        {"type": "R", "axis": [0, 0, 1]}, {"type": "fixed", "xyz": [100, 0, 0],
                                           "abc": [0, 30, 0]}]}
    r = Robot.from_dict(data)
    # the TIP turned 30 deg about y after a z axis: no universal, no standard DH
    with pytest.raises(ConversionError, match="not parallel to a coordinate axis"):
        convert_robot(r, "universal")
    with pytest.raises(ConversionError, match="x axis is not perpendicular"):
        convert_robot(r, "dh")
    # UR5e's URDF turns by 1.570796327, not pi/2: nearly DH, and refused as such
    ur = er.load_robot(ROOT / "tests" / "data" / "ur5e.urdf")
    with pytest.raises(ConversionError, match="use chain"):
        convert_robot(ur, "dh")
    with pytest.raises(ConversionError, match="unknown description"):
        convert_robot(r, "sdh")


angle = st.floats(-180, 180)
length = st.floats(-800, 800)


@settings(max_examples=30, deadline=None)
@given(kin=st.sampled_from(["dh", "mdh", "universal", "standard"]), n=st.integers(1, 7),
       data=st.data())
def test_random_robots_of_every_description_convert_to_chain_exactly(kin, n, data):
    extra: dict[str, object] = {}
    if kin == "standard":
        n = 6
        extra = {"standard": {k: data.draw(length) for k in (
            "l1x", "l1y", "l1z", "l2x", "l2y", "l2z", "l3x", "l3y", "l3z", "l5z")}}
    joints = []
    for _ in range(n):
        t = data.draw(st.sampled_from("RT"))
        common = {"offset": data.draw(st.floats(-90, 90)),
                  "direction": data.draw(st.sampled_from([1, -1]))}
        if kin == "standard":
            j: dict[str, object] = {}
            common["direction"] = 1 if t == "R" else -1  # any: standard joints are all R
        elif kin == "universal":
            j = {"motion": t + data.draw(st.sampled_from("xyz")), "x": data.draw(length),
                 "y": data.draw(length), "z": data.draw(length)}
        else:
            j = {"type": t, "theta": data.draw(angle), "d": data.draw(length),
                 "a": data.draw(length), "alpha": data.draw(angle)}
        joints.append({**j, **common})
    base = {"xyz": [data.draw(length) for _ in range(3)],
            "abc": [data.draw(angle) for _ in range(3)]}
    r = Robot.from_dict({"name": "rnd", "kinematics": kin, "base": base, "joints": joints,
                         **extra})
    c = convert_robot(r, "chain")
    _same(r, c)
    if kin in ("dh", "universal"):  # back: exact, or refused (nearly parallel axes)
        try:
            back = convert_robot(c, kin)
        except ConversionError as exc:
            assert "chain" in str(exc)
        else:
            _same(r, back)


def test_chain_files_take_rpy_or_abc_and_fold_fixed_joints():
    a = Robot.from_dict({"name": "a", "kinematics": "chain", "joints": [
        {"type": "fixed", "xyz": [0, 0, 100], "rpy": [90, 0, 0]},
        {"type": "R", "xyz": [10, 0, 0], "axis": [0, 1, 1]},
        {"type": "T", "xyz": [0, 50, 0], "abc": [0, 0, -90], "axis": [1, 0, 0]},
        {"type": "fixed", "xyz": [0, 0, 5]}]})
    assert a.dofs == 2
    q = np.array([0.7, 30.0])
    # URDF rpy = (roll, pitch, yaw): R = Rz(yaw) Ry(pitch) Rx(roll); abc is KUKA's A B C
    F1 = er.trans(0, 0, 100) @ er.rob_kin_rot(0, math.pi / 2) @ er.trans(10, 0, 0)
    u = np.array([0, 1, 1]) / math.sqrt(2)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    R = np.eye(4)
    R[:3, :3] = np.eye(3) + math.sin(0.7) * K + (1 - math.cos(0.7)) * K @ K
    F2 = F1 @ R @ er.trans(0, 50, 0) @ er.rob_kin_rot(0, -math.pi / 2) @ er.trans(30, 0, 0)
    assert np.abs(a.forward(q) - F2 @ er.trans(0, 0, 5)).max() < 1e-9


def test_convert_command_takes_base_and_tip_links(tmp_path, capsys):
    urdf = ROOT / "tests" / "data" / "abb_irb2400.urdf"
    assert main(["convert", str(urdf), "--to", "chain", "--base-link", "link_1",
                 "--tip-link", "link_5"]) == 0
    assert capsys.readouterr().out.count("[[joints]]") == 4
    assert main(["convert", str(urdf), "--to", "chain", "--tip-link", "nope"]) == 2
    assert "no link named 'nope'" in capsys.readouterr().err


def test_convert_command(tmp_path, capsys):
    out = tmp_path / "kr6_dh.toml"
    assert main(["convert", "kr6_r700", "--to", "dh", "-o", str(out)]) == 0
    _same(er.load_robot(ROOT / "tutorial" / "robots" / "kr6_r700.toml"), er.load_robot(out))
    capsys.readouterr()
    assert main(["convert", "kr6_r700", "--to", "chain"]) == 0
    assert 'kinematics = "chain"' in capsys.readouterr().out
    pal = ROOT / "tests" / "plugins" / "palletizer.toml"
    assert main(["convert", str(pal), "--to", "chain"]) == 2
    err = capsys.readouterr().err
    assert "plugin" in err and "Traceback" not in err


@pytest.mark.parametrize("joint,field,text", [
    ({"type": "P"}, "joints[0].type", "'fixed'"),
    ({"type": "R", "rpy": [0, 0, 0], "abc": [0, 0, 0]}, "joints[0].abc", "not both"),
    ({"type": "R", "axis": [0, 0, 0]}, "joints[0].axis", "non-zero"),
    ({"type": "fixed", "range": [0, 1]}, "joints[0].range", "unknown key"),
    ({"type": "R", "d": 5.0}, "joints[0].d", "unknown key"),
])
def test_bad_chain_tables_name_the_field(joint, field, text):
    with pytest.raises(er.RobotFileError, match=text) as exc:
        Robot.from_dict({"name": "b", "kinematics": "chain", "joints": [joint]})
    assert exc.value.field == field


def test_a_chain_of_only_fixed_joints_is_refused():
    with pytest.raises(er.RobotFileError, match="at least one 'R' or 'T'"):
        Robot.from_dict({"name": "b", "kinematics": "chain", "joints": [{"type": "fixed"}]})

"""Robot files from the wild: what an import assumed or dropped is said, never silent."""

from __future__ import annotations

import subprocess
import sys
import warnings

import pytest
from conftest import ROOT

import er_dvlp as er
from er_dvlp.errors import RobotFileError
from er_dvlp.formats import RobotFileWarning

DATA = ROOT / "tests" / "data"


def _edit_joint_origin(text: str, joint: str, origin: str) -> str:
    i = text.index(f'<joint name="{joint}"')
    j = text.index("<origin", i)
    k = text.index("/>", j)
    return text[:j] + origin + text[k:]


def test_a_near_family_arm_says_why_17_does_not_apply_and_by_how_much(tmp_path):
    # failed before: an arm 10 nm off the OPW family dropped to 14 without a word
    p = tmp_path / "near.urdf"
    p.write_text(_edit_joint_origin((DATA / "abb_irb2400.urdf").read_text(), "joint_6",
                                    '<origin xyz="0 0.00000001 0" rpy="0 0 0"'))
    with pytest.warns(RobotFileWarning) as got:
        r = er.load_robot(p)
    # 16 takes it (axes 1, 2 meet): every solution, not 14's one; the warning names it
    assert r.inverse.number == 16
    msg = " ".join(str(w.message) for w in got)
    assert "solver 17 (OPW) does not apply: axis 6 is 1e-05 mm off the wrist centre" in msg
    assert "solver 16 (general 6R) is selected" in msg
    assert "tolerance" in msg and "mm" in msg
    with pytest.raises(er.KinematicsError, match="in any mounting") as exc:
        er.Host(r).inverse(r.forward([0.1] * 6), number=17)
    assert "vertical" not in str(exc.value)  # 17 solves wall, ceiling and tilted mounts


def test_a_far_family_arm_is_not_warned_about(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RobotFileWarning)
        # a UR: no OPW arm, and no warning about 17; its own closed form is 18
        assert er.load_robot(DATA / "ur5e.urdf").inverse.number == 18


def test_17_states_the_angle_off_perpendicular():
    r = er.load_robot(DATA / "ur5e.urdf")
    with pytest.raises(er.KinematicsError, match=r"off|mm|deg"):
        er.Host(r).inverse(r.forward([0.1] * 6), number=17)


def test_a_revolute_joint_without_limit_warns(tmp_path):
    # failed before: it silently became unlimited
    p = tmp_path / "nolimit.urdf"
    text = (DATA / "abb_irb2400.urdf").read_text()
    i = text.index('<joint name="joint_2"')
    j = text.index("<limit", i)
    k = text.index("/>", j) + 2
    p.write_text(text[:j] + text[k:])
    with pytest.warns(RobotFileWarning, match="joint 'joint_2' is revolute but has no <limit"):
        r = er.load_robot(p)
    assert r.lower[1] == -float("inf")


def test_a_xacro_file_is_told_how_to_expand(tmp_path):
    p = tmp_path / "arm.urdf.xacro"
    p.write_text((DATA / "abb_irb2400.urdf").read_text())
    with pytest.raises(RobotFileError, match=r"xacro arm\.urdf\.xacro > arm\.urdf"):
        er.load_robot(p)
    out = subprocess.run([sys.executable, "-m", "er_dvlp", "fk", str(p), "--q", *"000000"],
                         capture_output=True, text=True)
    assert out.returncode == 2 and "not valid TOML" not in out.stderr
    assert "xacro arm.urdf.xacro > arm.urdf" in out.stderr


def test_14s_options_are_settable_for_a_urdf_robot_on_ik_check_and_reach(tmp_path):
    # failed before: --tol-mm/--tol-deg of 14 had no command-line form for a URDF robot
    urdf = str(DATA / "ur5e.urdf")
    ik = subprocess.run([sys.executable, "-m", "er_dvlp", "ik", urdf, "--kin", "14", "--pose",
                         "400", "100", "500", "180", "0", "0", "--numerical", "tol_trans=0.5",
                         "--numerical", "tol_rot=0.5", "--json"],
                        capture_output=True, text=True)
    assert ik.returncode == 0, ik.stderr
    import json

    got = json.loads(ik.stdout)
    assert got["tolerance"]["mm"] == 0.5  # ik judges at 14's tolerance as set
    assert got["configurations"][0]["warning"] == "OK"
    assert 1e-3 < got["configurations"][0]["error_mm"] <= 0.5  # stopped at the loose bound
    bad = subprocess.run([sys.executable, "-m", "er_dvlp", "check", urdf, "--kin", "14",
                          "--numerical", "tol_trans=-1", "--quiet"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "--numerical: tol_trans: must be > 0" in bad.stderr
    chk = subprocess.run([sys.executable, "-m", "er_dvlp", "check", urdf, "--kin", "14",
                          "--numerical", "tol_trans=0.01", "--numerical", "tol_rot=0.01",
                          "--property", "ok-reaches-target", "--sweep", "300", "--examples",
                          "10", "--quiet", "--json"], capture_output=True, text=True)
    assert chk.returncode == 0, chk.stdout + chk.stderr
    assert "--numerical tol_trans=0.01" in json.loads(chk.stdout)["command"]
    reach = subprocess.run([sys.executable, "-m", "er_dvlp", "reach", urdf, "--box", "300",
                            "400", "0", "100", "400", "500", "--step", "100", "--orientations",
                            "fixed:180,0,0", "-o", str(tmp_path / "m.npz"), "--quiet",
                            "--numerical", "tol_trans=0.2", "--numerical", "restarts=2"],
                           capture_output=True, text=True)
    assert reach.returncode == 0, reach.stderr
    unknown = subprocess.run([sys.executable, "-m", "er_dvlp", "reach", urdf, "--box", "0",
                              "1", "0", "1", "0", "1", "--step", "1", "-o",
                              str(tmp_path / "n.npz"), "--numerical", "tolerance=1"],
                             capture_output=True, text=True)
    assert unknown.returncode == 2 and "allowed here: tol_rot, tol_trans" in unknown.stderr

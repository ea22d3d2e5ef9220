"""The input boundary of robot files: encodings, the path argument, and plugins that a
robot file may load only from its own folder unless the user trusts it."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er
from er_dvlp.cli import main

HERE = Path(__file__).parent
ROBOT = (ROBOTS.parent / "kuka-dh" / "DH_3_Ax.toml").read_text(encoding="utf-8")  # 3 axes
NAME = "KR 125/2 tutorial: DH_3_Ax"


def _err(capsys) -> str:
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("er-dvlp: error: "), cap.err
    return lines[0]


@pytest.mark.parametrize("data, says", [
    (("# Gelenkwinkel in Grad, Ma\u00dfe in mm\n" + ROBOT).encode("latin-1"),
     "is not UTF-8: byte 0xDF at line 1, column 27 (byte offset 26)"),
    (("# rob\n" + ROBOT + "# \u00e9\n").encode("utf-8")[:-3] + b"\xe9\n", "is not UTF-8"),
    (ROBOT.encode("utf-16"), "is UTF-16 encoded"),
    (ROBOT.encode("utf-16-be"), "NUL byte at line 1, byte offset 0"),
    (bytes(range(256)), "is not a text file"),
])
def test_a_robot_file_that_is_not_utf8_is_a_robot_file_error(tmp_path, capsys, data, says):
    f = tmp_path / "r.toml"
    f.write_bytes(data)
    with pytest.raises(er.RobotFileError, match=re.escape(says)) as info:
        er.load_robot(f)
    assert info.value.path == str(f)
    assert main(["fk", str(f), "--q", "0", "0", "0"]) == 2
    line = _err(capsys)
    assert str(f) in line and says in line


def test_a_utf8_byte_order_mark_is_fine(tmp_path):
    f = tmp_path / "r.toml"
    f.write_bytes(b"\xef\xbb\xbf" + ROBOT.encode("utf-8"))
    np.testing.assert_allclose(
        er.load_robot(f).forward(np.zeros(3)),
        er.load_robot(ROBOTS.parent / "kuka-dh" / "DH_3_Ax.toml").forward(np.zeros(3)))


def test_robots_dir_lists_a_bad_file_as_an_error_row_and_goes_on(tmp_path, capsys):
    (tmp_path / "a_latin1.toml").write_bytes(("# \u00e4\n" + ROBOT).encode("latin-1"))
    (tmp_path / "b_utf16.toml").write_bytes(ROBOT.encode("utf-16"))
    (tmp_path / "c_good.toml").write_text(ROBOT, encoding="utf-8")
    (tmp_path / "d_folder.toml").mkdir()
    assert main(["robots", "--dir", str(tmp_path), "--json"]) == 0
    rows = {r["file"]: r for r in json.loads(capsys.readouterr().out)["robots"]}
    assert "is not UTF-8" in rows["a_latin1.toml"]["error"]
    assert "UTF-16" in rows["b_utf16.toml"]["error"]
    assert "cannot read" in rows["d_folder.toml"]["error"]
    assert rows["c_good.toml"]["name"] == NAME
    assert main(["robots", "--dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count(" ERROR ") == 3 and NAME in out


def test_robots_dir_that_is_no_folder(tmp_path, capsys):
    assert main(["robots", "--dir", str(tmp_path / "nope")]) == 2
    assert "not a folder" in _err(capsys)


@pytest.mark.parametrize("arg", [None, 42, 1.5, ["r.toml"], b"r.toml"])
def test_load_robot_of_something_that_is_no_path_is_a_typed_error(arg):
    with pytest.raises(er.RobotFileError, match="given by its path"):
        er.load_robot(arg)


# --- plugins named by a robot file ---------------------------------------------------

PALLET = (HERE / "plugins" / "palletizer.toml").read_text(encoding="utf-8")
PLUGIN = (HERE / "plugins" / "palletizer.py").read_text(encoding="utf-8")


def _pallet(folder: Path, entry: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    f = folder / "p.toml"
    f.write_text(PALLET.replace('plugins = ["palletizer.py"]', f"plugins = [{entry!r}]"),
                 encoding="utf-8")
    return f


@pytest.mark.parametrize("where", ["outside", "absolute"])
def test_robot_file_plugins_outside_its_folder_are_refused(tmp_path, capsys, where):
    (tmp_path / "elsewhere.py").write_text(PLUGIN)
    entry = "../elsewhere.py" if where == "outside" else str(tmp_path / "elsewhere.py")
    robot = _pallet(tmp_path / "robot", entry)
    with pytest.raises(er.RobotFileError, match=r"plugins\[0\]") as info:
        er.load_robot(robot)
    msg = str(info.value)
    assert str(robot) in msg and "allow_outside_plugins=True" in msg
    assert ("absolute" if where == "absolute" else "leaves the robot file's folder") in msg
    assert main(["fk", str(robot), "--q", "0", "0", "0", "0"]) == 2
    assert "--trust-robot-plugins" in _err(capsys)
    # trusted explicitly: loaded, and the plugin's forward kinematics runs
    r = er.load_robot(robot, allow_outside_plugins=True)
    assert r.plugins == ((tmp_path / "elsewhere.py").resolve(),)
    assert main(["fk", str(robot), "--q", "0", "0", "0", "0", "--trust-robot-plugins",
                 "--no-entry-points", "--json"]) == 0
    pose = json.loads(capsys.readouterr().out)["pose"]
    assert pose["X"] == pytest.approx(250.0 + 1200.0)


def test_an_absolute_path_is_refused_even_inside_the_folder(tmp_path):
    robot = _pallet(tmp_path, str(tmp_path / "palletizer.py"))
    with pytest.raises(er.RobotFileError, match="absolute path"):
        er.load_robot(robot)


@pytest.mark.parametrize("entry", ["palletizer.py", "sub/palletizer.py", "sub", "./sub/",
                                   "sub/../palletizer.py"])
def test_robot_file_plugins_inside_its_folder_load(tmp_path, entry):
    (tmp_path / "palletizer.py").write_text(PLUGIN)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "palletizer.py").write_text(PLUGIN)
    r = er.load_robot(_pallet(tmp_path, entry))
    assert r.plugins == ((tmp_path / entry).resolve(),)


def test_a_symlink_that_leaves_the_folder_is_refused(tmp_path):
    (tmp_path / "elsewhere.py").write_text(PLUGIN)
    (tmp_path / "robot").mkdir()
    (tmp_path / "robot" / "kin.py").symlink_to(tmp_path / "elsewhere.py")
    with pytest.raises(er.RobotFileError, match="leaves the robot file's folder"):
        er.load_robot(_pallet(tmp_path / "robot", "kin.py"))


def test_check_trusts_robot_plugins_only_when_told(tmp_path, capsys):
    (tmp_path / "elsewhere.py").write_text(PLUGIN)
    robot = _pallet(tmp_path / "robot", "../elsewhere.py")
    argv = ["check", str(robot), "--examples", "5", "--property", "ok-reaches-target",
            "--no-entry-points", "--quiet"]
    assert main(argv) == 2
    assert "--trust-robot-plugins" in _err(capsys)
    assert main([*argv, "--trust-robot-plugins"]) == 0
    assert "1 passed, 0 failed" in capsys.readouterr().out
    assert main([*argv, "--trust-robot-plugins", "--json"]) == 0
    command = json.loads(capsys.readouterr().out)["command"]
    assert "--trust-robot-plugins --examples 5" in command  # the reproduce line keeps it

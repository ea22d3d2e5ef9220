from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er
from er_dvlp.cli import main

HERE = Path(__file__).parent


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "er_dvlp", *args], capture_output=True,
                          text=True, cwd=cwd, env={"PATH": "", "ER_DVLP_NO_ENTRY_POINTS": "1"})


def test_robots_lists_the_shipped_files(capsys):
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    for stem in ("kr125_dh", "kr125_universal", "kr125_standard", "sr6_dh", "sr6_universal"):
        assert f"{stem}.toml" in out


def test_fk_json_gives_the_pose_in_mm_and_deg(capsys):
    assert main(["fk", "kr125_dh", "--q", "0", "0", "0", "0", "0", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    pose = out["pose"]
    np.testing.assert_allclose([pose[k] for k in "XYZB"], [1620, 0, 1910, 90], atol=1e-9)
    np.testing.assert_allclose(out["matrix"], er.load_robot(ROBOTS / "kr125_dh.toml").forward(
        np.zeros(6)), atol=1e-12)


def test_fk_text(capsys):
    assert main(["fk", str(ROBOTS / "sr6_dh.toml"), "--q", "0", "90", "-100", "0"]) == 0
    out = capsys.readouterr().out
    assert "330.000" in out and "270.000" in out and "530.000" in out


@pytest.mark.parametrize(
    "args, says",
    [
        (["fk", "nope.toml", "--q", "0"], "nope.toml: no such file"),
        (["fk", "kr125_dh", "--q", "0", "0"], "has 6 axes"),
        (["ik", "kr125_dh", "--pose", "0", "0", "0", "0", "0", "0", "--kin", "9"],
         "no kinematics on slot 9"),
        (["ik", "kr125_dh", "--pose", "0", "0", "0", "0", "0", "0", "--plugins", "x.py"],
         "does not exist"),
        (["new-plugin", "my-kuka", "--slot", "3"], "identifier"),
        (["new-plugin", "k", "--slot", "14"], "2..13"),
    ],
)
def test_bad_input_exits_2_with_one_message_and_no_traceback(tmp_path, args, says):
    p = run(*args, cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    assert says in p.stderr and "Traceback" not in p.stderr
    assert p.stderr.startswith("er-dvlp: error: ")


def test_malformed_robot_file_exits_2(tmp_path):
    bad = tmp_path / "r.toml"
    bad.write_text('name = "x"\nkinematics = "dh"\n[[joints]]\ntype = "Q"\n')
    p = run("fk", str(bad), "--q", "0")
    assert p.returncode == 2 and f"{bad}: joints[0].type" in p.stderr


def test_new_plugin_loads_and_runs_at_once(tmp_path):
    p = run("new-plugin", "my_kuka", "--slot", "9", "--dir", str(tmp_path))
    assert p.returncode == 0, p.stderr
    plugin = tmp_path / "my_kuka.py"
    p = run("ik", "kr125_universal", "--pose", "1620", "0", "1910", "0", "90", "0", "--kin",
            "9", "--plugins", str(plugin), "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["name"] == "DLL #8 my_kuka"
    assert out["configurations"][0]["warning"] == "No InvKin"
    assert any("z lengths: 865 1000 1000 0 0 210" in m for m in out["messages"])
    again = run("new-plugin", "my_kuka", "--slot", "9", "--dir", str(tmp_path))
    assert again.returncode == 2 and "--force" in again.stderr


def test_kinematics_lists_numbers_and_names(tmp_path, capsys):
    main(["new-plugin", "kuka_a", "--slot", "10", "--dir", str(tmp_path)])
    capsys.readouterr()
    assert main(["kinematics", "--plugins", str(tmp_path), "--no-entry-points"]) == 0
    assert "10 - DLL #9 kuka_a" in capsys.readouterr().out


def test_ik_prints_messages_and_round_trip_error(capsys):
    pal = str(HERE / "plugins" / "palletizer.toml")
    assert main(["fk", pal, "--q", "10", "20", "5", "0", "--json"]) == 0
    pose = json.loads(capsys.readouterr().out)["pose"]
    assert main(["ik", pal, "--pose", *map(str, pose.values())]) == 0
    out = capsys.readouterr().out
    assert "20 - Palletizer" in out and out.count(" OK ") == 2
    assert "e-1" in out  # round-trip errors of ~1e-13 mm


def test_a_command_of_cli_itself_imports_no_command_module():
    """ik, fk, robots ... skip the command modules (check imports hypothesis, reach its
    map helpers: a start-up's share); --help and an unknown command still list them."""
    code = ("import sys\nfrom er_dvlp.cli import COMMAND_MODULES, main\n"
            "main(['robots'])\n"
            "print([m for m in (*COMMAND_MODULES, 'er_dvlp.testing', 'hypothesis')"
            " if m in sys.modules])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={"PATH": "", "ER_DVLP_NO_ENTRY_POINTS": "1"})
    assert out.stdout.strip().splitlines()[-1] == "[]"
    listing = run("--help").stdout
    for command in ("check", "reach", "convert", "ik"):
        assert f"    {command} " in listing
    wrong = run("ikk", "kr125_dh")
    assert wrong.returncode == 2 and "check" in wrong.stderr

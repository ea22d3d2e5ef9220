"""What the commands report: a configuration flagged reached that misses its target, a
trace measured against its commanded line, JSON without NaN, progress on long runs."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from test_cli_errors import messages

import er_dvlp as er
from er_dvlp import _format
from er_dvlp._format import Progress, emit_json, json_safe
from er_dvlp.cli import main

HERE = Path(__file__).parent
PALLET = (HERE / "plugins" / "palletizer.toml").read_text(encoding="utf-8")
PLUGIN = (HERE / "plugins" / "palletizer.py").read_text(encoding="utf-8")
Q0 = ["17.19", "22.92", "11.46", "5.73"]  # deg: 0.3 0.4 0.2 0.1 rad


def no_nan_json(text: str):
    return json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in the JSON output"))


def pallet(folder: Path, change: str = "") -> Path:
    """The palletizer robot with its plugin; ``change`` is put at the top of inverse()."""
    head = "def inverse(bTt):\n"
    (folder / "palletizer.py").write_text(PLUGIN.replace(head, head + change))
    f = folder / "p.toml"
    f.write_text(PALLET)
    return f


def target_of(robot: Path, capsys) -> list[str]:
    assert main(["fk", str(robot), "--q", *Q0, "--json", "--no-entry-points"]) == 0
    return [repr(v) for v in json.loads(capsys.readouterr().out)["pose"].values()]


# --- ik ------------------------------------------------------------------------------


def test_ik_of_a_correct_plugin_exits_0_with_no_misses(tmp_path, capsys):
    robot = pallet(tmp_path)
    pose = target_of(robot, capsys)
    assert main(["ik", str(robot), "--pose", *pose, "--no-entry-points"]) == 0
    out = capsys.readouterr().out
    assert "misses" not in out and out.count(" OK ") == 2
    assert main(["ik", str(robot), "--pose", *pose, "--no-entry-points", "--json"]) == 0
    assert no_nan_json(capsys.readouterr().out)["misses"] == []


def test_ik_marks_an_ok_configuration_that_misses_and_exits_1(tmp_path, capsys):
    good = pallet(tmp_path)
    pose = target_of(good, capsys)
    (tmp_path / "bad").mkdir()
    bad = pallet(tmp_path / "bad", "    L3 = 1.02 * 1200.0\n")  # a forearm 2 % too long
    assert main(["ik", str(bad), "--pose", *pose, "--no-entry-points"]) == 1
    out = capsys.readouterr().out
    assert out.count("<-- OK but misses the target") == 2
    assert "FAILED: 2 configuration(s) flagged reached miss the target" in out
    assert main(["ik", str(bad), "--pose", *pose, "--no-entry-points", "--json"]) == 1
    res = no_nan_json(capsys.readouterr().out)
    assert res["misses"] == [0, 1]
    assert all(c["error_mm"] > 1.0 for c in res["configurations"])


def test_ik_json_of_unset_joints_is_null_not_nan(tmp_path, capsys):
    robot = pallet(tmp_path, "    return [(np.full(4, np.nan), er.WARN_UNREACH)] * 2\n")
    pose = ["1000", "0", "500", "0", "180", "0"]
    assert main(["ik", str(robot), "--pose", *pose, "--no-entry-points", "--json"]) == 0
    cfgs = no_nan_json(capsys.readouterr().out)["configurations"]
    assert [c["warning"] for c in cfgs] == ["Unreach", "Unreach"]
    assert all(c["q"] is None and c["error_mm"] is None for c in cfgs)
    assert main(["ik", str(robot), "--pose", *pose, "--no-entry-points"]) == 0
    assert "nan" not in capsys.readouterr().out


def test_emit_json_writes_null_for_every_non_finite_number(capsys):
    emit_json({"a": math.nan, "b": [np.inf, -np.inf, 1.5], "c": np.array([[np.nan, 2.0]]),
               "d": np.float32(np.nan), "e": np.int64(3), "f": (np.bool_(True), Path("x"))})
    assert no_nan_json(capsys.readouterr().out) == {
        "a": None, "b": [None, None, 1.5], "c": [[None, 2.0]], "d": None, "e": 3,
        "f": [True, "x"]}
    assert json_safe({1: 2.0}) == {"1": 2.0}


# --- trace ---------------------------------------------------------------------------

plt = pytest.importorskip("matplotlib.pyplot")


def test_trace_steps_pairs_each_step_with_its_commanded_point():
    from er_dvlp.plot import trace_deviation, trace_steps

    nan = [np.nan] * 3
    C = [[1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]]  # three steps from the start (0, 0, 0)
    # rows: the start and every step (NaN where failed); failed are rows
    trace = SimpleNamespace(points=[[0.0, 0, 0], [1.0, 0, 0], nan, [3.0, 0.5, 0]],
                            failed=(2,), targets=[[0.0, 0, 0], *C])
    c, p = trace_steps(trace)
    np.testing.assert_array_equal(c, C)
    np.testing.assert_array_equal(p, [[1.0, 0, 0], nan, [3.0, 0.5, 0]])
    np.testing.assert_array_equal(trace_deviation(trace), [0.0, np.nan, 0.5])


def _red_crosses(png: Path) -> float:
    img = plt.imread(png)[..., :3]
    return float(((img[..., 0] > 0.75) & (img[..., 1] < 0.15) & (img[..., 2] < 0.15)).mean())


def test_trace_of_a_correct_inverse_passes(tmp_path, capsys):
    robot = pallet(tmp_path)
    png = tmp_path / "t.png"
    assert main(["trace", str(robot), "--q", *Q0, "--jog", "100", "-50", "30", "--steps",
                 "10", "--no-entry-points", "-o", str(png)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("passed: configuration ") and "40 of 40 steps reached" in first
    assert _red_crosses(png) == 0.0


def test_trace_of_a_wrong_inverse_fails_against_the_commanded_line(tmp_path, capsys):
    robot = pallet(tmp_path, "    L3 = 1.02 * 1200.0\n")
    assert main(["trace", str(robot), "--q", *Q0, "--jog", "200", "0", "0", "--steps", "10",
                 "--passes", "1", "--no-entry-points", "-o", str(tmp_path / "t.png")]) == 1
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("FAILED: off the commanded line by up to ")


def test_trace_with_steps_not_reached_fails_and_draws_them(tmp_path, capsys):
    robot = pallet(tmp_path)
    png = tmp_path / "t.png"
    assert main(["trace", str(robot), "--q", *Q0, "--jog", "5000", "0", "0", "--steps", "20",
                 "--passes", "1", "--no-entry-points", "-o", str(png)]) == 1
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("FAILED: ") and " steps not reached" in first
    n = int(first.split("FAILED: ")[1].split(" steps")[0])
    assert 0 < n < 20 and f"{20 - n} of 20 steps reached" in first
    assert _red_crosses(png) > 1e-4  # the commanded points not reached, as red crosses


# --- progress ------------------------------------------------------------------------


def test_progress_waits_for_its_delay_then_logs_one_line_per_phase():
    buf = io.StringIO()
    p = Progress("checking", "examples", ["a", "b"], stream=buf, tty=False, delay=3600.0)
    p("a", 1, 10)
    assert buf.getvalue() == ""  # a quick run shows nothing
    p.delay = 0.0
    for i in range(10):
        p("a", i, 10)
    p("b", 1, 5)
    p.close()
    assert buf.getvalue() == "checking a (1/2, 10 examples)\nchecking b (2/2, 5 examples)\n"


def test_progress_on_a_terminal_redraws_one_bar_and_ends_its_line():
    buf = io.StringIO()
    with Progress("solving", "targets", stream=buf, tty=True, delay=0.0) as p:
        p("targets", 1, 4)
        p("targets", 1, 4)  # no change, no redraw
        p("targets", 4, 4)
    text = buf.getvalue()
    assert text.count("\r") == 2 and text.endswith("\n") and "\n" not in text[:-1]
    assert "[" + "#" * 30 + "]" in text and "4/4" in text


def test_progress_quiet_writes_nothing():
    buf = io.StringIO()
    with Progress("x", "y", stream=buf, tty=True, delay=0.0, quiet=True) as p:
        p("a", 1, 2)
    assert buf.getvalue() == ""


def test_tutorial_run_shows_progress_on_stderr_when_it_takes_long(monkeypatch, capsys):
    monkeypatch.setattr(_format.Progress, "delay", 0.0)
    assert main(["tutorial", "run", "scara-dh", "04"]) == 0
    lines = messages(capsys.readouterr().err)
    assert len(lines) == 1 and lines[0].startswith("tutorial scara-dh 04: sample targets (")
    assert lines[0].endswith(" targets)")
    monkeypatch.setattr(_format.Progress, "delay", 3600.0)
    assert main(["tutorial", "run", "scara-dh", "04"]) == 0
    assert messages(capsys.readouterr().err) == []


def test_ik_holds_the_numerical_solver_to_its_own_tolerance(capsys):
    argv = ["ik", "kr125_dh", "--pose", "1500", "300", "1600", "20", "60", "10", "--kin", "14"]
    assert main([*argv, "--json"]) == 0  # converged to 0.1 mm / 0.1 deg, EASY-ROB's default
    res = no_nan_json(capsys.readouterr().out)
    assert res["tolerance"] == {"mm": 0.1, "rad": pytest.approx(0.1 * np.pi / 180)}
    err = res["configurations"][0]["error_mm"]
    assert res["configurations"][0]["warning"] == "OK" and 1e-9 < err < 0.1
    assert main([*argv, "--tol-mm", f"{err / 2}"]) == 1
    assert "<-- OK but misses the target" in capsys.readouterr().out
    assert main([*argv, "--tol-mm", "0"]) == 2


def test_ik_pose_json_takes_the_target_exactly(capsys):
    """--pose-json solves the very frame written (no round trip through X Y Z A B C)."""
    robot = er.load_robot("tutorial/robots/kr125_dh.toml")
    T = robot.forward(np.array([0.3, -0.5, 0.7, 0.2, 0.9, -0.4]))
    assert main(["ik", "kr125_dh", "--pose-json", json.dumps(T.tolist()), "--kin", "17",
                 "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    want = er.Host(robot).inverse(T, number=17)
    for k, row in enumerate(got["configurations"]):
        q = np.array(row["q"]) * np.where(robot.rotary, er.RAD, 1.0)
        np.testing.assert_allclose(q, want.q[k], rtol=0, atol=1e-12)
    assert main(["ik", "kr125_dh", "--pose-json", "[[1, 0], [0, 1]]"]) == 2
    assert "--pose-json" in capsys.readouterr().err

"""The command line never prints a traceback: every bad input is one message and exit 2;
Ctrl-C is "interrupted" and 130; a bug of er_dvlp is still one message."""

from __future__ import annotations

import json
import warnings

import pytest
from conftest import stderr_lines

from er_dvlp import cli
from er_dvlp._cli_guard import clean_message
from er_dvlp.cli import main

POSE = ["1500", "300", "1600", "20", "60", "10"]
Q6 = ["0", "-20", "30", "0", "45", "0"]


messages = stderr_lines


def one_error(capsys, code: int, argv: list[str]) -> str:
    """Run ``argv``; assert exit ``code`` and one line on stderr, no traceback; return it."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        got = main(argv)
    cap = capsys.readouterr()
    assert got == code, cap.err
    assert "Traceback" not in cap.err and "Warning" not in cap.err, cap.err
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)]
    lines = messages(cap.err)
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("er-dvlp: ")
    return lines[0]


@pytest.mark.parametrize("argv, says", [
    (["fk", "kr125_dh", "--q", "inf", "0", "0", "0", "0", "0"], "argument --q: 'inf'"),
    (["fk", "kr125_dh", "--q", "nan", "0", "0", "0", "0", "0"], "argument --q: 'nan'"),
    (["fk", "kr125_dh", "--q", "-Infinity", "0", "0", "0", "0", "0"], "argument --q"),
    (["show", "kr125_dh", "--q", "nan", "0", "0", "0", "0", "0", "-o", "x.png"],
     "argument --q: 'nan'"),
    (["ik", "kr125_dh", "--pose", "nan", "0", "1000", "0", "0", "0"], "argument --pose: 'nan'"),
    (["ik", "kr125_dh", "--pose", *POSE, "--current", "inf", "0", "0", "0", "0", "0"],
     "argument --current: 'inf'"),
    (["trace", "sr6_dh", "--q", "0", "0", "0", "0", "--jog", "0", "nan", "0", "-o", "t.png"],
     "argument --jog: 'nan'"),
    (["show", "kr125_dh", "--q", *Q6, "--elev", "inf", "-o", "x.png"], "argument --elev"),
    (["fk", "kr125_dh", "--q", "1e999", "0", "0", "0", "0", "0"], "not a finite number"),
    (["fk", "kr125_dh", "--q", "abc"], "argument --q: 'abc' is not a number"),
])
def test_non_finite_numbers_are_refused_when_parsing_naming_the_option(capsys, argv, says):
    line = one_error(capsys, 2, argv)
    assert line.startswith("er-dvlp: error: ") and says in line


def test_a_pose_far_out_prints_no_numpy_warning_and_json_has_no_infinity(capsys):
    # the finished KUKA plugin squares 1e308: an overflow, today a RuntimeWarning per call
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(["ik", "kr125_dh", "--pose", "1e308", "0", "0", "0", "0", "0",
                     "--json"]) == 0
    cap = capsys.readouterr()
    assert "Warning" not in cap.err and "overflow" not in cap.err and not caught
    out = json.loads(cap.out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert {c["warning"] for c in out["configurations"]} == {"Unreach"}
    assert all(c["error_mm"] is None for c in out["configurations"])  # inf -> null


@pytest.mark.parametrize("argv, says", [
    (["ik", "kr125_dh", "--pose", *POSE, "--kin", "19"], "not an RRTR SCARA"),
    (["ik", "sr6_dh", "--pose", "300", "100", "400", "0", "0", "0", "--kin", "17"],
     "not an ortho-parallel arm"),
])
def test_a_built_in_refusal_is_its_one_message(capsys, argv, says):
    line = one_error(capsys, 2, argv)
    assert says in line and "File " not in line


def test_argparse_errors_are_one_line_too(capsys):
    line = one_error(capsys, 2, ["fk", "kr125_dh"])
    assert "required: --q" in line and "er-dvlp fk --help" in line
    assert "usage:" not in line
    assert "invalid choice" in one_error(capsys, 2, ["nope"])
    assert "required: COMMAND" in one_error(capsys, 2, [])


def test_help_is_exit_0(capsys):
    assert main(["--help"]) == 0
    assert "130" in capsys.readouterr().out  # the epilog lists the exit codes


def test_messages_name_the_option_the_user_typed(capsys):
    line = one_error(capsys, 2, ["ik", "kr125_dh", "--pose", *POSE, "--current", "0", "0"])
    assert "--current needs 6 values, got 2" in line
    line = one_error(capsys, 2, ["fk", "kr125_dh", "--q", "0", "0"])
    assert "--q needs 6 values, got 2" in line


@pytest.mark.parametrize("name, near", [
    ("kr125", "kr125_dh, kr125_standard, kr125_universal"),
    ("kr125_d", "kr125_dh"),
    ("sr6_hd", "sr6_dh"),
    ("kr125.toml", "kr125_dh, kr125_standard, kr125_universal"),
])
def test_an_unknown_robot_name_suggests_the_near_shipped_ones(capsys, name, near):
    line = one_error(capsys, 2, ["fk", name, "--q", "0"])
    assert f"{name}: no such file" in line and near in line


def test_an_unknown_name_far_from_all_says_where_the_list_is(capsys):
    line = one_error(capsys, 2, ["fk", "zzzzqqq", "--q", "0"])
    assert "er-dvlp robots" in line


def test_new_plugin_into_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("x")
    line = one_error(capsys, 2, ["new-plugin", "k", "--slot", "5", "--dir", str(f)])
    assert f"--dir {f}" in line and "not a folder" in line
    line = one_error(capsys, 2, ["new-plugin", "k", "--slot", "5", "--dir", str(f / "sub")])
    assert "--dir" in line


@pytest.mark.parametrize("where, says", [
    ("nofolder/x.png", "does not exist"),
    ("afile/x.png", "does not exist"),
    ("adir.png", "cannot write"),
])
def test_show_into_a_missing_or_unwritable_place(tmp_path, capsys, where, says):
    pytest.importorskip("matplotlib")
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir.png").mkdir()
    line = one_error(capsys, 2, ["show", "kr125_dh", "--q", *Q6, "-o", str(tmp_path / where)])
    assert says in line


def test_a_plugin_syntax_error_shows_the_plugins_own_lines_only(tmp_path, capsys):
    bad = tmp_path / "bad_syntax.py"
    bad.write_text("import er_dvlp\n\ndef inverse(bTt:\n    pass\n")
    assert main(["ik", "kr125_dh", "--pose", *POSE, "--kin", "5", "--plugins", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("er-dvlp: error: ") and err.count("er-dvlp:") == 1
    assert str(bad) in err and "line 3" in err and "SyntaxError" in err
    for noise in ("Traceback", "<frozen", "importlib", "er_dvlp/plugins.py"):
        assert noise not in err


def test_clean_message_keeps_plugin_frames_and_drops_internal_ones():
    from pathlib import Path

    import er_dvlp

    pkg = Path(er_dvlp.__file__).parent
    msg = (f'slot 5 (plugin x): inverse raised ValueError: boom\n'
           f'  File "{pkg}/host.py", line 10, in _call\n    ans = e.inverse(target)\n'
           f'    ^^^^^^^^^^^^^^^^^\n'
           f'  File "/home/me/my_kin.py", line 7, in inverse\n    raise ValueError("boom")\n'
           f'  File "<frozen importlib._bootstrap>", line 241, in _call_with_frames_removed\n')
    assert clean_message(msg).splitlines() == [
        "slot 5 (plugin x): inverse raised ValueError: boom",
        '  File "/home/me/my_kin.py", line 7, in inverse', '    raise ValueError("boom")']


def _raise(exc: BaseException):
    def cmd(args):
        raise exc
    return cmd


@pytest.mark.parametrize("exc, code, says", [
    (KeyboardInterrupt(), 130, "er-dvlp: interrupted"),
    (ValueError("boom"), 2, "er-dvlp: internal error: ValueError: boom; please report"),
    (SystemExit(7), 2, "er-dvlp: error: sys.exit(7) was called"),
    (PermissionError(13, "Permission denied", "/x/y.toml"), 2,
     "er-dvlp: error: /x/y.toml: Permission denied"),
])
def test_main_turns_every_exception_into_one_message(monkeypatch, capsys, exc, code, says):
    monkeypatch.setattr(cli, "cmd_robots", _raise(exc))
    line = one_error(capsys, code, ["robots"])
    assert line.startswith(says)


def test_broken_pipe_is_quiet(monkeypatch, capsys):
    monkeypatch.setattr(cli, "cmd_robots", _raise(BrokenPipeError()))
    assert main(["robots"]) == 0
    assert messages(capsys.readouterr().err) == []


@pytest.mark.parametrize("argv, kind", [
    (["ik", "kr125_dh", "--pose", *POSE, "--kin", "19", "--json"], "KinematicsError"),
    (["fk", "nope.toml", "--q", "0", "--json"], "RobotFileError"),
    (["fk", "kr125_dh", "--q", "nan", "--json"], "UsageError"),
])
def test_json_errors_are_one_object_on_stdout_and_the_message_on_stderr(capsys, argv, kind):
    assert main(argv) == 2
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert set(out) == {"error", "kind"} and out["kind"] == kind
    assert messages(cap.err) == [f"er-dvlp: error: {out['error']}"]


def test_json_interrupt(monkeypatch, capsys):
    monkeypatch.setattr(cli, "cmd_fk", _raise(KeyboardInterrupt()))
    assert main(["fk", "kr125_dh", "--q", "0", "--json"]) == 130
    assert json.loads(capsys.readouterr().out) == {"error": "interrupted",
                                                   "kind": "KeyboardInterrupt"}


def test_a_python_warning_is_one_line(monkeypatch, capsys):
    def cmd(args):
        warnings.warn("axis 2 is 4583 deg beyond its range: degrees passed as radians?",
                      UserWarning, stacklevel=1)
        return 0

    monkeypatch.setattr(cli, "cmd_robots", cmd)
    assert main(["robots"]) == 0
    assert messages(capsys.readouterr().err) == [
        "er-dvlp: warning: axis 2 is 4583 deg beyond its range: degrees passed as radians?"]

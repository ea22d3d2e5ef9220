"""What the host refuses from a plugin (typed errors naming plugin and slot, the host
usable after) and what it accepts: issue 10, sections 1 and 2."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er

BAD = Path(__file__).parent / "plugins" / "bad_answers.py"
KR_U = ROBOTS / "kr125_universal.toml"


@pytest.fixture
def bad():
    h = er.Host(KR_U, plugins=[BAD], entry_points=False, env=False)
    mod = next(p for p in h.plugin_manager.get_plugins() if hasattr(p, "MODE"))
    mod.MODE.update(m="ok", w=0)
    mod.SEEN.clear()
    yield h, mod
    mod.MODE.update(m="ok", w=0)


def still_works(h):
    res = h.inverse(np.eye(4), number=6)
    assert res.warning_names() == ["OK", "Singular"]


def write(folder: Path, name: str, text: str) -> Path:
    p = folder / name
    p.write_text(textwrap.dedent(text))
    return p


# --- warnings must be integer codes -------------------------------------------------


@pytest.mark.parametrize("w", [0.9, -0.5, "0", True, 2.5, np.float64(0.0), np.bool_(False),
                               None])
def test_warnings_that_are_not_integers_are_refused(bad, w):
    h, mod = bad
    mod.MODE.update(m="warning", w=w)
    with pytest.raises(er.KinematicsError, match="integer WARN_") as info:
        h.inverse(np.eye(4), number=6)
    assert "slot 6" in str(info.value) and "bad answers" in str(info.value)
    mod.MODE["m"] = "ok"
    still_works(h)


@pytest.mark.parametrize("w", [0.9, -0.5, "0", True, 2.5, np.float64(0.0)])
def test_warnings_written_into_the_buffer_must_be_integers(bad, w):
    """inq_warnings()[k] = 0.9 would be cast to 0 (OK) by numpy: the buffer refuses it."""
    h, mod = bad
    mod.MODE.update(m="buffer-warning", w=w)
    with pytest.raises(er.KinematicsError, match="integer WARN_") as info:
        h.inverse(np.eye(4), number=6)
    assert "slot 6" in str(info.value) and "inq_warnings()[0]" in str(info.value)
    mod.MODE.update(m="buffer-warning", w=er.WARN_SINGULAR)  # an integer code is fine
    assert h.inverse(np.eye(4), number=6).warning_names() == ["Singular", "OK"]
    mod.MODE["m"] = "ok"
    still_works(h)


@pytest.mark.parametrize("w", [0, np.int32(2), np.int64(3), np.uint8(1), er.WARN_SINGULAR])
def test_integer_warnings_of_any_integer_type_are_accepted(bad, w):
    h, mod = bad
    mod.MODE.update(m="warning", w=w)
    res = h.inverse(np.eye(4), number=6)
    assert res.warnings.tolist() == [int(w), 0] and res.warnings.dtype == np.int64


def test_warnings_in_a_batch_answer_must_be_an_integer_array(bad):
    h, mod = bad
    mod.MODE["m"] = "batch-bool"
    with pytest.raises(er.KinematicsError, match=r"slot 7.*integer WARN_"):
        h.inverse(np.stack([np.eye(4)] * 3), number=7)
    mod.MODE["m"] = "ok"
    assert h.inverse(np.stack([np.eye(4)] * 3), number=7).q.shape == (3, 2, 6)


def test_a_dict_answer_is_refused(bad):
    h, mod = bad
    mod.MODE["m"] = "dict"
    with pytest.raises(er.KinematicsError, match="inverse returned dict"):
        h.inverse(np.eye(4), number=6)
    mod.MODE["m"] = "ok"
    still_works(h)


def test_an_endless_generator_is_read_only_up_to_configs_plus_one(bad):
    h, mod = bad
    mod.MODE["m"] = "endless"
    with pytest.raises(er.KinematicsError, match="more than the 2 configurations"):
        h.inverse(np.eye(4), number=6)
    mod.MODE["m"] = "ok"
    still_works(h)


# --- unset joints of configurations that are not reached -----------------------------


def test_unreach_may_come_as_none_or_nan_and_one_such_target_never_aborts_a_batch(bad):
    h, _ = bad
    T = np.stack([er.trans(x, 0, 0) for x in (0.0, 2000.0, 10.0)])
    res = h.inverse(T, number=6)
    assert res.warnings.tolist() == [[0, 2], [1, 1], [0, 2]]
    assert np.isnan(res.q[1]).all() and np.isfinite(res.q[[0, 2]]).all()
    one = h.inverse(T[1], number=6)
    assert one.warning_names() == ["Unreach", "Unreach"] and np.isnan(one.q).all()


def test_easy_rob_style_unreach_left_untouched_is_nan(bad):
    h, mod = bad
    mod.MODE["m"] = "unset"
    res = h.inverse(np.eye(4), number=6)
    assert res.warning_names() == ["OK", "Unreach"]
    np.testing.assert_array_equal(res.q[0], np.full(6, 0.5))
    assert np.isnan(res.q[1]).all()


def test_no_joints_for_an_ok_configuration_is_refused_and_says_what_inq_q_holds(bad):
    h, mod = bad
    mod.MODE["m"] = "none-ok"
    with pytest.raises(er.KinematicsError, match=r"configuration 0 \(OK\)") as info:
        h.inverse(np.eye(4), number=6)
    assert "inq_q(k) holds NaN" in str(info.value) and "WARN_CNFG" in str(info.value)


# --- what the plugin gets cannot change the caller, the host or the robot ------------


def test_inverse_batch_gets_a_read_only_copy_of_the_callers_targets(bad):
    h, mod = bad
    T = np.stack([er.trans(x, 0, 0) for x in (1.0, 2.0)])
    before = T.copy()
    mod.MODE["m"] = "batch-write"
    with pytest.raises(er.KinematicsError, match="read-only"):
        h.inverse(T, number=7)
    mod.MODE["m"] = "batch-sneak"
    h.inverse(T, number=7)
    np.testing.assert_array_equal(T, before)
    assert mod.SEEN["batch"]


def test_inq_arrays_cannot_be_made_writable(bad):
    h, mod = bad
    h.move_to(np.full(6, 0.1))
    tool, base = h.robot.tool.copy(), h.robot.base.copy()
    mod.MODE["m"] = "readonly"
    h.inverse(np.eye(4), number=6)
    assert mod.SEEN == {"inq_q_solut": "refused", "inq_tTw": "refused", "inq_bT0": "refused"}
    np.testing.assert_array_equal(h.q, np.full(6, 0.1))
    np.testing.assert_array_equal(h.robot.tool, tool)
    np.testing.assert_array_equal(h.robot.base, base)


def test_results_are_read_only(bad):
    h, _ = bad
    res = h.inverse(np.eye(4), number=6)
    with pytest.raises(ValueError):
        res.q[0, 0] = 1.0
    with pytest.raises(AttributeError):
        res.q = np.zeros((2, 6))


# --- exits, interrupts, recursion -----------------------------------------------------


def test_sys_exit_in_inverse_is_a_kinematics_error_naming_the_slot(bad):
    h, mod = bad
    mod.MODE["m"] = "exit"
    with pytest.raises(er.KinematicsError, match=r"slot 6 .*sys\.exit\(3\)"):
        h.inverse(np.eye(4), number=6)
    mod.MODE["m"] = "ok"
    still_works(h)


def test_ctrl_c_in_inverse_still_stops_but_says_where(bad):
    h, mod = bad
    mod.MODE["m"] = "ctrl-c"
    with pytest.raises(KeyboardInterrupt) as info:
        h.inverse(np.eye(4), number=6)
    where = " ".join(map(str, info.value.args)) + " ".join(info.value.__notes__)
    assert "slot 6" in where and "bad_answers.py" in where
    mod.MODE["m"] = "ok"
    still_works(h)


def test_infinite_recursion_is_a_short_message(bad):
    h, mod = bad
    mod.MODE["m"] = "recursion"
    with pytest.raises(er.KinematicsError, match="RecursionError") as info:
        h.inverse(np.eye(4), number=6)
    msg = str(info.value)
    assert len(msg) < 2000 and msg.count("\n") < 16, msg
    assert "bad_answers.py" in msg and "more times" in msg


def test_sys_exit_and_ctrl_c_at_import(tmp_path):
    ex = write(tmp_path, "exits.py", "import sys\nsys.exit(7)\n")
    with pytest.raises(er.PluginError, match=r"exits\.py called sys\.exit\(7\) at import"):
        er.Host(KR_U, plugins=[ex], entry_points=False)
    ki = write(tmp_path, "ctrlc.py", "raise KeyboardInterrupt\n")
    with pytest.raises(KeyboardInterrupt) as info:
        er.Host(KR_U, plugins=[ki], entry_points=False)
    assert "ctrlc.py" in str(info.value) and "at import" in str(info.value)


def test_syntax_error_shows_the_plugins_own_line_and_caret(tmp_path):
    p = write(tmp_path, "typo_syntax.py", "import numpy\n\ndef inverse(bTt)\n    return None\n")
    with pytest.raises(er.PluginError) as info:
        er.Host(KR_U, plugins=[p], entry_points=False)
    msg = str(info.value)
    assert str(p) in msg and "line 3" in msg and "^" in msg and "SyntaxError" in msg
    assert "importlib" not in msg and "<frozen" not in msg


def test_a_failing_plugin_of_a_robot_file_names_the_file_and_the_field(tmp_path):
    write(tmp_path, "broken.py", "x = 1 / 0\n")
    (tmp_path / "bodies").symlink_to(ROBOTS / "bodies")
    robot = write(tmp_path, "r.toml", 'plugins = ["broken.py"]\n' + KR_U.read_text())
    with pytest.raises(er.PluginError) as info:
        er.Host(robot, entry_points=False)
    msg = str(info.value)
    assert str(robot) in msg and "'plugins'" in msg and "broken.py" in msg
    assert "ZeroDivisionError" in msg


def test_a_builtins_refusal_is_its_one_message():
    h = er.Host(KR_U, entry_points=False)
    with pytest.raises(er.KinematicsError) as info:
        h.inverse(np.eye(4), number=15)
    msg = str(info.value)
    assert "[standard]" in msg and "\n" not in msg and "File " not in msg
    h6 = er.Host(KR_U, entry_points=False)
    with pytest.raises(er.KinematicsError) as info:
        h6.inverse(np.eye(4), number=19)
    assert "\n" not in str(info.value) and "File " not in str(info.value)


# --- typed errors for bad arguments ---------------------------------------------------


def test_one_plugin_path_as_a_string_is_one_path(tmp_path, monkeypatch):
    p = tmp_path / "m"
    p.mkdir()
    write(p, "x.py", "raise RuntimeError('a character of the path was imported')\n")
    monkeypatch.chdir(tmp_path)
    h = er.Host(KR_U, plugins=str(BAD), entry_points=False)
    assert h.entry(6).name == "DLL #5 bad answers"
    h = er.Host(KR_U, plugins=BAD, entry_points=False)
    assert h.entry(7).name == "DLL #6 bad batch"


@pytest.mark.parametrize("robot", [42, None, 1.5, [str(KR_U)]])
def test_host_of_something_that_is_no_robot(robot):
    with pytest.raises(er.ErDvlpError, match="not a robot"):
        er.Host(robot)


@pytest.mark.parametrize("kw", [{"number": [17]}, {"number": "17"}, {"number": True},
                                {"number": 17.0}, {"sub_id": "a"}, {"sub_id": 1.5},
                                {"sub_id": True}, {"sub_id": 100}, {"sub_id": -1}])
def test_bad_number_and_sub_id_are_kinematics_errors(kw):
    h = er.Host(KR_U, entry_points=False)
    kw.setdefault("number", 17)
    with pytest.raises(er.KinematicsError):
        h.inverse(h.forward(np.full(6, 0.2)), **kw)
    assert h.inverse(h.forward(np.full(6, 0.2)), number=np.int64(17), sub_id=0).number == 17


@pytest.mark.parametrize("kw", [{"steps": 2.5}, {"steps": 0}, {"passes": "2"},
                                {"passes": True}, {"frame": "base"}])
def test_bad_jog_arguments_are_kinematics_errors(kw):
    h = er.Host(KR_U, entry_points=False, q=np.full(6, 0.2))
    with pytest.raises(er.KinematicsError):
        h.jog_tcp(10.0, 0.0, 0.0, number=17, **kw)


@pytest.mark.parametrize("target, says", [
    (np.eye(4) * (1 + 1e-3j), "complex"),
    (np.eye(4).astype(object) + 1e-3j, "not a numeric array|complex"),
    ([["a"] * 4] * 4, "numbers"),
    (np.eye(4, dtype=bool), "numbers"),
    ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, None]], "not a numeric|NaN"),
])
def test_complex_and_non_numeric_targets_are_frame_errors(target, says):
    h = er.Host(KR_U, entry_points=False)
    with pytest.raises(er.FrameError, match=says):
        h.inverse(target, number=17)
    assert h.inverse(np.eye(4).astype(int).tolist(), number=17).configs == 8


def test_sys_exit_in_the_registration_hook_is_a_plugin_error(tmp_path):
    p = write(tmp_path, "exit_hook.py", """
        import sys
        import er_dvlp as er

        @er.hookimpl
        def er_register_kinematics(register):
            sys.exit("bye")
    """)
    with pytest.raises(er.PluginError, match=r"exit_hook\.py.*sys\.exit\('bye'\)"):
        er.Host(KR_U, plugins=[p], entry_points=False)

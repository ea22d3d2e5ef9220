from __future__ import annotations

import logging
import textwrap
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er

HERE = Path(__file__).parent
KR_U = ROBOTS / "kr125_universal.toml"

ECHO = '''
import numpy as np
import er_dvlp as er

CALLS = []

def inverse(bTt):
    CALLS.append((er.inq_num_dofs(), er.inq_invkin_sub(), er.inq_q_solut().copy(),
                  bTt.copy()))
    er.info_line_msg("called")
    for k in range(er.inq_num_configs()):
        er.inq_q(k)[:] = er.inq_q_solut() + k
        er.inq_warnings()[k] = er.WARN_OK

@er.hookimpl
def er_register_kinematics(register):
    register(slot={slot}, name="DLL #{dll} echo", inverse=inverse, configs={configs})
'''


def write(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    if not (folder / "bodies").exists():  # copies of shipped robot files need their meshes
        (folder / "bodies").symlink_to(ROBOTS / "bodies")
    p = folder / name
    p.write_text(textwrap.dedent(text))
    return p


def echo(folder: Path, name: str = "echo.py", slot: int = 5, configs: int = 2) -> Path:
    return write(folder, name, ECHO.format(slot=slot, dll=slot - 1, configs=configs))


@pytest.fixture(autouse=True)
def _no_env(monkeypatch):
    monkeypatch.delenv("ER_DVLP_PLUGINS", raising=False)
    monkeypatch.delenv("ER_DVLP_NO_ENTRY_POINTS", raising=False)


def user_slots(h):
    return [e.slot for e in h.kinematics() if not e.builtin]


def host(*plugins, robot=KR_U, **kw):
    kw.setdefault("entry_points", False)
    return er.Host(robot, plugins=plugins, **kw)


# --- discovery -------------------------------------------------------------------


def test_plugin_from_a_file_is_called_with_robot_sub_id_and_current_joints(tmp_path):
    h = host(echo(tmp_path))
    h.move_to(np.full(6, 0.25))
    res = h.inverse(np.eye(4), number=5, sub_id=7)
    mod = h.plugin_manager.get_plugins()
    calls = next(p for p in mod if hasattr(p, "CALLS")).CALLS
    dofs, sub, q_solut, target = calls[-1]
    assert (dofs, sub) == (6, 7)
    np.testing.assert_array_equal(q_solut, np.full(6, 0.25))
    np.testing.assert_array_equal(target, np.eye(4))
    np.testing.assert_array_equal(res.q, [np.full(6, 0.25), np.full(6, 1.25)])
    assert res.warning_names() == ["OK", "OK"]
    assert res.messages == ("called",)
    assert (res.number, res.sub_id, res.name) == (5, 7, "DLL #4 echo")


def test_plugins_from_a_folder(tmp_path):
    echo(tmp_path, "a.py", slot=5)
    echo(tmp_path, "b.py", slot=6)
    write(tmp_path, "_helper.py", "raise RuntimeError('private files are not plugins')\n")
    assert user_slots(host(tmp_path)) == [5, 6]


def test_plugins_from_the_environment(tmp_path, monkeypatch):
    a, b = echo(tmp_path / "x", slot=3), echo(tmp_path / "y", slot=4)
    monkeypatch.setenv("ER_DVLP_PLUGINS", f"{a}{__import__('os').pathsep}{b.parent}")
    assert user_slots(host()) == [3, 4]
    assert user_slots(host(env=False)) == []


def test_plugins_of_the_robot_file_are_relative_to_it(tmp_path):
    echo(tmp_path / "kin", slot=8)
    text = 'plugins = ["kin/echo.py"]\n' + KR_U.read_text()
    robot = write(tmp_path, "robot.toml", text)
    assert user_slots(host(robot=robot)) == [8]


def test_nothing_is_loaded_from_the_working_directory(tmp_path, monkeypatch):
    echo(tmp_path, slot=9)
    monkeypatch.chdir(tmp_path)
    assert user_slots(host()) == []


def test_entry_points_are_discovered_and_can_be_switched_off(tmp_path, monkeypatch):
    pkg = tmp_path / "site"
    echo(pkg, "fake_kin_plugin.py", slot=30)
    info = pkg / "fake_kin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: fake-kin\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[er_dvlp]\nfake = fake_kin_plugin\n")
    monkeypatch.syspath_prepend(str(pkg))
    h = er.Host(KR_U)
    assert 30 in user_slots(h)  # beside this distribution's own user_kin plugins
    assert h.entry(30).plugin == "fake"
    assert user_slots(er.Host(KR_U, entry_points=False)) == []
    monkeypatch.setenv("ER_DVLP_NO_ENTRY_POINTS", "1")
    assert user_slots(er.Host(KR_U)) == []


def test_import_failure_names_the_file_and_the_plugins_own_line(tmp_path):
    bad = write(tmp_path, "broken.py", "import numpy\n\nx = 1\ny = x / 0\n")
    with pytest.raises(er.PluginError) as info:
        host(bad)
    msg = str(info.value)
    assert str(bad) in msg and "ZeroDivisionError" in msg and "line 4" in msg


def test_missing_plugin_path(tmp_path):
    with pytest.raises(er.PluginError, match="does not exist"):
        host(tmp_path / "nope.py")


def test_misspelled_hook_is_an_error_not_silence(tmp_path):
    p = write(tmp_path, "typo.py", """
        import er_dvlp as er
        @er.hookimpl
        def er_register_kinematic(register):
            pass
    """)
    with pytest.raises(er.PluginError, match="er_register_kinematic"):
        host(p)


def test_file_without_hook_is_an_error(tmp_path):
    p = write(tmp_path, "nohook.py", "def er_register_kinematics(register):\n    pass\n")
    with pytest.raises(er.PluginError, match=r"@er_dvlp\.hookimpl"):
        host(p)


# --- slot rules --------------------------------------------------------------------


def test_two_plugins_on_one_slot_names_both(tmp_path):
    a, b = echo(tmp_path / "a", "first.py", slot=5), echo(tmp_path / "b", "second.py", slot=5)
    with pytest.raises(er.PluginError) as info:
        host(a, b)
    assert "first.py" in str(info.value) and "second.py" in str(info.value)
    assert "slot 5" in str(info.value)


@pytest.mark.parametrize(
    "slot, configs, extra, says",
    [
        (1, 2, "", "out of range"),
        (100, 2, "", "out of range"),
        (14, 1, "", "built-in"),
        (17, 8, "", "built-in"),
        (5, 9, "", "0..8"),
        (5, 2, ", forward=lambda q: None", "only a slot from 16"),
    ],
)
def test_bad_registrations(tmp_path, slot, configs, extra, says):
    text = ECHO.format(slot=slot, dll=slot - 1, configs=configs).replace(
        f"configs={configs})", f"configs={configs}{extra})")
    p = write(tmp_path, "bad.py", text)
    with pytest.raises(er.PluginError, match=says) as info:
        host(p)
    assert "bad.py" in str(info.value)


def test_unknown_slot_says_what_is_registered(tmp_path):
    h = host(echo(tmp_path))
    says = r"no kinematics on slot 9 \(registered: 5, 14, 15, 16, 17, 18, 19\)"
    with pytest.raises(er.KinematicsError, match=says):
        h.inverse(np.eye(4), number=9)


# --- answers and failures -----------------------------------------------------------

PAIRS = '''
import numpy as np
import er_dvlp as er
MODE = {{"m": "ok"}}

def inverse(bTt):
    m = MODE["m"]
    if m == "raise":
        raise ValueError("boom in the plugin")
    if m == "nan":
        return [(np.full(6, np.nan), er.WARN_OK)] * 2
    if m == "short":
        return [(np.zeros(5), er.WARN_OK)] * 2
    if m == "few":
        return [(np.zeros(6), er.WARN_OK)]
    if m == "code":
        return [(np.zeros(6), 42)] * 2
    if m == "int":
        return 3
    if m == "mutate":
        bTt[0, 3] = 1.0
    return [(np.zeros(6), er.WARN_OK), (np.ones(6), er.WARN_SINGULAR)]

@er.hookimpl
def er_register_kinematics(register):
    register(slot=6, name="DLL #5 pairs", inverse=inverse, configs=2)
'''


@pytest.fixture
def pairs(tmp_path):
    h = host(write(tmp_path, "pairs.py", PAIRS.format()))
    mod = next(p for p in h.plugin_manager.get_plugins() if hasattr(p, "MODE"))
    return h, mod.MODE


def test_return_style_pairs(pairs):
    h, _ = pairs
    res = h.inverse(np.eye(4), number=6)
    assert res.warnings.tolist() == [er.WARN_OK, er.WARN_SINGULAR]
    np.testing.assert_array_equal(res.q[1], np.ones(6))


@pytest.mark.parametrize(
    "mode, says",
    [
        ("raise", "inverse raised ValueError: boom in the plugin"),
        ("nan", "NaN or inf"),
        ("short", "not a \\(q, warning\\) pair"),
        ("few", "returned 1 configurations, 2 expected"),
        ("code", "warning 42, not a WARN_"),
        ("int", "return None"),
        ("mutate", "read-only"),
    ],
)
def test_plugin_failures_are_typed_errors_and_the_host_goes_on(pairs, mode, says):
    h, state = pairs
    state["m"] = mode
    with pytest.raises(er.KinematicsError, match=says) as info:
        h.inverse(np.eye(4), number=6)
    assert "slot 6" in str(info.value) and "DLL #5 pairs" in str(info.value)
    state["m"] = "ok"
    assert h.inverse(np.eye(4), number=6).warnings[0] == er.WARN_OK


def test_plugin_traceback_shows_the_plugin_line(pairs):
    h, state = pairs
    state["m"] = "raise"
    with pytest.raises(er.KinematicsError, match=r"pairs\.py.*line 9"):
        h.inverse(np.eye(4), number=6)


@pytest.mark.parametrize(
    "target, says",
    [
        (np.full((4, 4), np.nan), "NaN"),
        (np.eye(3), "shape"),
        (np.diag([1.0, 1.0, 1.01, 1.0]), "orthonormal"),
        (np.zeros((2, 4, 4)), "last row"),
        (np.broadcast_to(np.eye(4), (2, 2, 4, 4)), r"\(N, 4, 4\)"),
    ],
)
def test_bad_targets_are_refused_before_any_plugin_runs(tmp_path, target, says):
    h = host(echo(tmp_path))
    calls = next(p for p in h.plugin_manager.get_plugins() if hasattr(p, "CALLS")).CALLS
    with pytest.raises(er.FrameError, match=says):
        h.inverse(target, number=5)
    assert calls == []


def test_batch_equals_one_by_one(tmp_path):
    h = host(echo(tmp_path))
    T = np.stack([er.trans(x, 0, 0) for x in (1.0, 2.0, 3.0)])
    res = h.inverse(T, number=5)
    assert res.q.shape == (3, 2, 6) and res.warnings.shape == (3, 2)
    for i in range(3):
        one = h.inverse(T[i], number=5)
        np.testing.assert_array_equal(res.q[i], one.q)


def test_messages_belong_to_their_call(tmp_path):
    h = host(echo(tmp_path))
    assert h.inverse(np.stack([np.eye(4)] * 3), number=5).messages == ("called",) * 3
    assert h.inverse(np.eye(4), number=5).messages == ("called",)
    assert h.inverse(np.eye(4), number=5).messages == ("called",)


def test_messages_reach_the_logger(tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="er_dvlp.messages")
    host(echo(tmp_path)).inverse(np.eye(4), number=5)
    assert "called" in caplog.text


def test_robot_file_selection_and_config_count(tmp_path):
    text = KR_U.read_text().replace("number = 11", "number = 5").replace(
        "configs = 8", "configs = 1")
    robot = write(tmp_path, "r.toml", text)
    res = host(echo(tmp_path / "p"), robot=robot).inverse(np.eye(4))
    assert res.number == 5 and res.configs == 1  # the file asks for fewer: it gets fewer
    more = write(tmp_path, "r8.toml", text.replace("configs = 1", "configs = 8"))
    res = host(echo(tmp_path / "p"), robot=more).inverse(np.eye(4))
    assert res.configs == 2 and "asks for 8" in res.messages[0]


def test_no_selection_is_a_clear_error(tmp_path):
    text = KR_U.read_text().split("[inverse]")[0] + KR_U.read_text().split("configs = 8")[1]
    robot = write(tmp_path, "r.toml", text)
    with pytest.raises(er.KinematicsError, match="no inverse kinematics selected"):
        host(robot=robot).inverse(np.eye(4))


# --- a robot whose forward kinematics comes from its plugin -----------------------


def test_palletizer_brings_its_own_forward():
    h = er.Host(HERE / "plugins" / "palletizer.toml", entry_points=False)
    with pytest.raises(er.KinematicsError, match="comes from the plugin"):
        h.robot.forward(np.zeros(4))
    rng = np.random.default_rng(5)
    for q in rng.uniform(h.robot.lower, h.robot.upper, (200, 4)):
        T = h.forward(q)
        res = h.inverse(T)
        assert res.number == 20
        hits = [np.abs(h.forward(qk) - T).max() for qk, w in zip(res.q, res.warnings,
                                                                  strict=True) if w == 0]
        assert hits and max(hits) < 1e-9
        assert min(np.abs(np.angle(np.exp(1j * (qk - q)))).max() for qk in res.q) < 1e-9
    assert h.forward(np.zeros((3, 4))).shape == (3, 4, 4)


def test_plugin_robot_without_forward_plugin(tmp_path):
    text = (HERE / "plugins" / "palletizer.toml").read_text().replace(
        'plugins = ["palletizer.py"]\n', "")
    with pytest.raises(er.KinematicsError, match="registers forward"):
        host(robot=write(tmp_path, "p.toml", text))


# --- state, configurations and the TCP trace ---------------------------------------


@pytest.fixture
def pallet():
    return er.Host(HERE / "plugins" / "palletizer.toml", entry_points=False)


def test_move_to_config_drives_to_the_other_elbow(pallet):
    q0 = np.array([0.3, 0.4, 0.2, 0.1])
    pallet.move_to(q0)
    T = pallet.forward(q0)
    moved = []
    for k in (0, 1, 0):
        res = pallet.move_to_config(k)
        np.testing.assert_allclose(pallet.forward(pallet.q), T, atol=1e-9)
        np.testing.assert_array_equal(pallet.q, res.q[k])
        moved.append(pallet.q)
    assert np.abs(moved[0] - moved[1]).max() > 0.1  # the other elbow
    np.testing.assert_allclose(moved[0], moved[2], atol=1e-12)  # and back
    with pytest.raises(er.KinematicsError, match="does not exist"):
        pallet.move_to_config(2)
    with pytest.raises(er.FrameError):
        pallet.move_to(np.zeros(3))


@pytest.mark.parametrize("frame", ["world", "tool"])
def test_jog_trace_of_a_correct_inverse_is_straight(pallet, frame):
    pallet.move_to(np.array([0.3, 0.4, 0.2, 0.1]))
    tr = pallet.jog_tcp(100.0, -50.0, 30.0, frame=frame, steps=10, passes=3)
    assert tr.straightness < 1e-9 and tr.drift < 1e-9 and tr.failed == ()
    assert len(tr.points) == 61 and pallet.trace.shape == (61, 3)
    pallet.clear_trace()
    assert pallet.trace.shape == (0, 3)


def test_jog_trace_of_a_wrong_inverse_is_not(tmp_path):
    src = (HERE / "plugins" / "palletizer.py").read_text()
    # a classic slip: the inverse uses a forearm 2 % longer than the robot's
    head = "def inverse(bTt):\n"
    assert head in src
    bad = src.replace(head, head + "    L3 = 1.02 * 1200.0\n")
    write(tmp_path, "palletizer.py", bad)
    robot = write(tmp_path, "p.toml", (HERE / "plugins" / "palletizer.toml").read_text())
    h = er.Host(robot, entry_points=False)
    h.move_to(np.array([0.3, 0.4, 0.2, 0.1]))
    tr = h.jog_tcp(200.0, 0.0, 0.0, steps=10, passes=2)
    assert tr.straightness > 1.0 or tr.drift > 1.0


BATCH = '''
import numpy as np
import er_dvlp as er
MODE = {{"m": "ok"}}

def inverse(bTt):
    return [(np.zeros(6), er.WARN_OK)]

def inverse_batch(T):
    n = T.shape[0]
    if MODE["m"] == "shape":
        return np.zeros((n, 1, 5)), np.zeros((n, 1), dtype=int)
    if MODE["m"] == "nan":
        return np.full((n, 1, 6), np.nan), np.zeros((n, 1), dtype=int)
    if MODE["m"] == "float":
        return np.ones((n, 1, 6)), np.zeros((n, 1))
    return np.ones((n, 1, 6)), np.zeros((n, 1), dtype=int)

@er.hookimpl
def er_register_kinematics(register):
    register(slot=7, name="DLL #6 batch", inverse=inverse, configs=1,
             inverse_batch=inverse_batch)
'''


def test_a_plugins_own_batch_path_is_used_and_checked(tmp_path):
    h = host(write(tmp_path, "batch.py", BATCH.format()))
    mode = next(p for p in h.plugin_manager.get_plugins() if hasattr(p, "MODE")).MODE
    T = np.stack([np.eye(4)] * 3)
    np.testing.assert_array_equal(h.inverse(T, number=7).q, np.ones((3, 1, 6)))
    np.testing.assert_array_equal(h.inverse(np.eye(4), number=7).q, np.zeros((1, 6)))
    mode["m"] = "shape"
    with pytest.raises(er.KinematicsError, match=r"expected \(3, 1, 6\)"):
        h.inverse(T, number=7)
    mode["m"] = "nan"
    with pytest.raises(er.KinematicsError, match="NaN or inf"):
        h.inverse(T, number=7)
    mode["m"] = "float"  # warnings are integer codes, not floats that look like them
    with pytest.raises(er.KinematicsError, match="integer WARN_"):
        h.inverse(T, number=7)

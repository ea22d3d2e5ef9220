"""Targets, batches, travel ranges and the TCP jog (issue 10 items 6, 8, 10, 11)."""

from __future__ import annotations

import textwrap
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er
from er_dvlp.host import BLOCK, TRACE_TOL

HERE = Path(__file__).parent
KR_U = ROBOTS / "kr125_universal.toml"


@pytest.fixture
def kr():
    return er.Host(KR_U, entry_points=False)


def nearest_rotation(R):
    u, _, vt = np.linalg.svd(R)
    return u @ vt


# --- targets --------------------------------------------------------------------------


def test_a_nearly_orthonormal_target_is_projected_and_solved_to_1e_9(kr):
    q = np.array([0.3, -0.4, 0.5, 0.7, -0.6, 0.2])
    T = kr.forward(q)
    T[:3, :3] *= 1.0 + 1e-7  # accepted: within the frame check's 1e-6
    projected = T.copy()
    projected[:3, :3] = nearest_rotation(T[:3, :3])
    res = kr.inverse(T, number=17)
    ok = [k for k in range(res.configs) if res.warnings[k] == er.WARN_OK]
    assert ok
    for k in ok:
        F = kr.forward(res.q[k])
        assert np.abs(F[:3, 3] - projected[:3, 3]).max() < 1e-9
        assert np.abs(F[:3, :3] - projected[:3, :3]).max() < 1e-12
    batch = kr.inverse(np.stack([T, T]), number=17)
    np.testing.assert_allclose(batch.q[1], res.q, atol=1e-12, equal_nan=True)


def test_a_well_built_target_reaches_the_plugin_bit_for_bit(tmp_path):
    seen = []
    p = tmp_path / "see.py"
    p.write_text(textwrap.dedent('''
        import er_dvlp as er
        SEEN = []
        def inverse(bTt):
            SEEN.append(bTt.copy())
            return [(er.inq_q_solut(), er.WARN_OK)]
        @er.hookimpl
        def er_register_kinematics(register):
            register(slot=5, name="DLL #4 see", inverse=inverse, configs=1)
    '''))
    h = er.Host(KR_U, plugins=[p], entry_points=False)
    seen = next(m for m in h.plugin_manager.get_plugins() if hasattr(m, "SEEN")).SEEN
    T = er.xyzabc_to_frame([100.0, 200.0, 300.0, 0.1, 0.2, 0.3])
    T[3] = (1e-9, 0.0, 0.0, 1.0)  # within tolerance: the plugin sees an exact last row
    h.inverse(T, number=5)
    np.testing.assert_array_equal(seen[-1][:3], T[:3])
    np.testing.assert_array_equal(seen[-1][3], [0, 0, 0, 1])


# --- batches in blocks ----------------------------------------------------------------


def test_a_batch_runs_in_blocks_and_reports_progress(kr):
    rng = np.random.default_rng(3)
    n = 2 * BLOCK + 5
    T = kr.forward(rng.uniform(kr.robot.lower, kr.robot.upper, (n, 6)))
    calls = []
    res = kr.inverse(T, number=17, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(BLOCK, n), (2 * BLOCK, n), (n, n)]
    assert res.q.shape == (n, 8, 6)
    for i in (0, BLOCK - 1, BLOCK, n - 1):
        one = kr.inverse(T[i], number=17)
        np.testing.assert_array_equal(res.warnings[i], one.warnings)
        np.testing.assert_allclose(res.q[i], one.q, atol=1e-12, equal_nan=True)


def test_a_bad_target_in_a_late_block_is_refused_before_any_solving(tmp_path):
    p = tmp_path / "count.py"
    p.write_text(textwrap.dedent('''
        import er_dvlp as er
        CALLS = []
        def inverse(bTt):
            CALLS.append(1)
            return [(er.inq_q_solut(), er.WARN_OK)]
        @er.hookimpl
        def er_register_kinematics(register):
            register(slot=5, name="DLL #4 count", inverse=inverse, configs=1)
    '''))
    h = er.Host(KR_U, plugins=[p], entry_points=False)
    calls = next(m for m in h.plugin_manager.get_plugins() if hasattr(m, "CALLS")).CALLS
    T = np.broadcast_to(np.eye(4), (BLOCK + 10, 4, 4)).copy()
    T[BLOCK + 3, 0, 0] = np.nan
    with pytest.raises(er.FrameError, match=f"target {BLOCK + 3} of the batch"):
        h.inverse(T, number=5)
    assert calls == []


def test_batch_memory_stays_within_twice_the_result():
    scara = er.Host(ROBOTS / "sr6_universal.toml", entry_points=False)
    n = 16 * BLOCK
    rng = np.random.default_rng(11)
    T = scara.forward(rng.uniform(scara.robot.lower, scara.robot.upper, (n, 4)))
    scara.inverse(T[:10], number=19)  # compile and warm up
    result = n * 2 * 4 * 8 + n * 2 * 8  # q float64 (n, 2, 4), warnings int64 (n, 2)
    tracemalloc.start()
    try:
        res = scara.inverse(T, number=19)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert res.q.shape == (n, 2, 4) and (res.warnings == er.WARN_OK).any()
    assert peak <= 2 * result, (peak, result)


# --- travel ranges ---------------------------------------------------------------------


def test_move_to_refuses_joints_outside_their_ranges(kr):
    q = np.zeros(6)
    q[0] = 80.0  # degrees passed as radians on a +-185 deg axis
    with pytest.raises(er.KinematicsError, match=r"axis 1 = 4583\.66 deg") as info:
        kr.move_to(q)
    assert "allow_outside=True" in str(info.value) and "185 deg" in str(info.value)
    np.testing.assert_array_equal(kr.q, np.zeros(6))
    kr.move_to(q, allow_outside=True)
    assert kr.q[0] == 80.0
    kr.move_to(kr.robot.upper.clip(-10, 10))  # the range ends are inside


def test_forward_warns_once_when_degrees_look_like_radians(kr):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        kr.forward(np.array([80.0, 45.0, 0, 0, 0, 0]))
        kr.forward(np.full((5, 6), 0.3))  # in range: no warning
        kr.forward(np.array([[0.0] * 6, [0, 0, 0, 0, 0, 30.0]]))
    msgs = [str(w.message) for w in seen if issubclass(w.category, er.RangeWarning)]
    assert len(msgs) == 2
    assert "axis 1 = 80 rad" in msgs[0] and "axis 6" in msgs[1]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        kr.forward(np.array([np.radians(190), 0, 0, 0, 0, 0]))  # just out: not the mistake


# --- jog against the commanded line ----------------------------------------------------


@pytest.fixture
def pallet():
    return er.Host(HERE / "plugins" / "palletizer.toml", entry_points=False)


def test_a_correct_jog_passes_and_carries_its_commanded_points(pallet):
    pallet.move_to(np.array([0.3, 0.4, 0.2, 0.1]))
    start = pallet.forward_tcp(pallet.q)[:3, 3]
    tr = pallet.jog_tcp(100.0, -50.0, 30.0, steps=10)
    assert tr.targets.shape == tr.points.shape == (11, 3)
    np.testing.assert_allclose(tr.targets[0], start)
    np.testing.assert_allclose(tr.targets[-1], start + np.array([100.0, -50.0, 30.0]), atol=1e-9)
    np.testing.assert_allclose(tr.targets[5], start + 0.5 * np.array([100.0, -50.0, 30.0]),
                               atol=1e-9)
    assert tr.passed and tr.deviation < 1e-9 and tr.tol == TRACE_TOL


def test_a_jog_that_runs_along_the_line_but_too_far_does_not_pass(tmp_path):
    src = (HERE / "plugins" / "palletizer.py").read_text()
    head = "def inverse(bTt):\n"
    # every target scaled about the start point: the points stay on the commanded line
    bad = src.replace(head, head + "    bTt = _scaled(bTt)\n") + textwrap.dedent('''
        START = {}

        def _scaled(bTt):
            import numpy as np
            p0 = START.setdefault("p", bTt[:3, 3].copy())
            T = bTt.copy()
            T[:3, 3] = p0 + 1.05 * (bTt[:3, 3] - p0)
            return T
    ''')
    (tmp_path / "palletizer.py").write_text(bad)
    robot = tmp_path / "p.toml"
    robot.write_text((HERE / "plugins" / "palletizer.toml").read_text())
    h = er.Host(robot, entry_points=False)
    h.move_to(np.array([0.3, 0.4, 0.2, 0.1]))
    tr = h.jog_tcp(0.0, 0.0, 0.0, steps=1)  # fixes START at the start point
    tr = h.jog_tcp(200.0, 0.0, 0.0, steps=10)
    assert tr.straightness < 1e-6  # on the line ...
    assert tr.deviation > 1.0 and not tr.passed  # ... but not where it was sent


def test_steps_not_reached_are_listed_and_the_trace_does_not_pass(pallet):
    pallet.move_to(np.array([0.3, 0.4, 0.2, 0.1]))
    tr = pallet.jog_tcp(1e5, 0.0, 0.0, steps=10)
    assert tr.failed and not tr.passed
    assert np.isnan(tr.points[list(tr.failed)]).all()
    assert np.isfinite(tr.targets).all()
    assert not tr.reached[list(tr.failed)].any() and tr.reached[0]
    assert np.isfinite(pallet.trace).all()

"""Threaded batches (er_dvlp._kernels._parallel): every item once, the first refused one
named, and answers bit for bit those of one thread, through the host and the solvers."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import er_dvlp as er
from er_dvlp._kernels import _parallel
from er_dvlp._shipped import shipped
from er_dvlp._targets import BLOCK

ROBOTS = shipped("tutorial", "robots")


@settings(max_examples=60, deadline=None)
@given(n=st.integers(0, 300), grain=st.integers(1, 40), threads=st.integers(1, 5),
       bad=st.sets(st.integers(0, 299), max_size=4))
def test_run_covers_every_item_once_and_names_the_first_refused(n, grain, threads, bad):
    seen = np.zeros(max(n, 1), dtype=np.int64)
    lock = threading.Lock()
    refused = sorted(b for b in bad if b < n)

    def work(i0: int, i1: int) -> int:
        for i in range(i0, i1):
            if i in refused:
                return i
            with lock:
                seen[i] += 1
        return -1

    got = _parallel.run(n, work, grain, threads=threads)
    if refused:
        assert got == refused[0]
        assert np.all(seen[:refused[0]] == 1)  # every item before it solved, once
    else:
        assert got == -1
        assert np.all(seen[:n] == 1)


def test_run_reports_progress_on_the_calling_thread_and_ends_at_n():
    calls = []
    main = threading.get_ident()

    def progress(done: int, total: int) -> None:
        calls.append((done, total, threading.get_ident()))

    assert _parallel.run(1000, lambda i0, i1: -1, 64, progress, threads=3) == -1
    assert [(d, t) for d, t, _ in calls] == [(min(1000, 64 * (c + 1)), 1000)
                                             for c in range(16)]  # each boundary once
    assert all(t == main for *_, t in calls)


def test_a_helper_threads_exception_reaches_the_caller():
    def work(i0: int, i1: int) -> int:
        if threading.current_thread() is not threading.main_thread():
            raise RuntimeError("helper failed")
        return -1

    with pytest.raises(RuntimeError, match="helper failed"):
        _parallel.run(10_000, work, 1, threads=2)


def test_workers_follows_numba_and_the_affinity():
    import os

    import numba

    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        assert _parallel.workers() == 1
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        assert _parallel.workers() == min(numba.config.NUMBA_NUM_THREADS,
                                          len(os.sched_getaffinity(0)))
    finally:
        numba.set_num_threads(before)


def _targets(robot: er.Robot, n: int, seed: int = 0) -> np.ndarray:
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return robot.forward(np.random.default_rng(seed).uniform(lo, hi, (n, robot.dofs)))


@pytest.mark.parametrize(("stem", "number"), [("kr125_universal", 17), ("ur5_dh", 18),
                                              ("sr6_dh", 19), ("kr125_standard", 15)])
def test_threaded_host_batches_equal_one_thread_bit_for_bit(monkeypatch, stem, number):
    h = er.Host(ROBOTS / f"{stem}.toml", entry_points=False)
    try:
        h.entry(number)
    except er.KinematicsError:
        pytest.skip(f"slot {number} not on {stem}")
    T = _targets(h.robot, 3 * BLOCK + 17)
    T[5, :3, :3] += 1e-9  # one target the check re-orthonormalises
    monkeypatch.setattr(_parallel, "workers", lambda: 1)
    one = h.inverse(T, number=number)
    monkeypatch.setattr(_parallel, "workers", lambda: 3)
    many = h.inverse(T, number=number)
    assert one.q.tobytes() == many.q.tobytes()
    assert one.warnings.tobytes() == many.warnings.tobytes()
    single = h.inverse(T[5], number=number)
    assert single.q.tobytes() == many.q[5].tobytes()


@pytest.mark.parametrize(("stem", "number"), [("kr125_universal", 17), ("ur5_dh", 18),
                                              ("sr6_dh", 19), ("kr125_standard", 15)])
def test_the_fused_check_solves_what_the_single_check_hands_on(stem, number):
    """check_solve reads a frame orthonormal to rounding in place and solves a projected
    one from its copy: each answer is bit for bit that of the one-target path, which
    always solves the checked copy (last row written exactly, rotation projected)."""
    h = er.Host(ROBOTS / f"{stem}.toml", entry_points=False)
    try:
        h.entry(number)
    except er.KinematicsError:
        pytest.skip(f"slot {number} not on {stem}")
    T = _targets(h.robot, 40, seed=3)
    T[1, 3, :3] = [1e-9, -1e-9, 1e-9]  # a last row inside the tolerance, read as is
    T[2, 3, 3] = 1.0 + 1e-9
    T[3, :3, :3] += 1e-9  # projected
    T[4, :3, :3] *= 1.0 + 1e-14  # orthonormal to rounding: read as is
    many = h.inverse(T, number=number)
    for i in range(T.shape[0]):
        one = h.inverse(T[i], number=number)
        assert one.q.tobytes() == many.q[i].tobytes(), i
        assert one.warnings.tobytes() == many.warnings[i].tobytes(), i


def test_the_first_refused_target_of_a_threaded_batch_is_named(monkeypatch):
    h = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    T = _targets(h.robot, 4 * BLOCK)
    T[3 * BLOCK + 1, 0, 0] = np.nan
    T[2 * BLOCK + 7, 3, 0] = 0.5  # the first one: a last row that is no (0, 0, 0, 1)
    monkeypatch.setattr(_parallel, "workers", lambda: 3)
    with pytest.raises(er.FrameError, match=f"target {2 * BLOCK + 7} of the batch"):
        h.inverse(T, number=17)


def test_threaded_solver_batches_equal_one_thread(monkeypatch):
    from er_dvlp.solvers import opw

    r = er.load_robot(ROBOTS / "kr125_universal.toml")
    T = _targets(r, 2 * BLOCK + 3, seed=1)
    monkeypatch.setattr(_parallel, "workers", lambda: 1)
    q1, w1 = opw.solve(r, T)
    monkeypatch.setattr(_parallel, "workers", lambda: 4)
    q2, w2 = opw.solve(r, T)
    assert q1.tobytes() == q2.tobytes() and w1.tobytes() == w2.tobytes()


def test_threaded_forward_kinematics_equal_one_thread(monkeypatch):
    from er_dvlp._kernels import chain

    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    lo, hi = np.maximum(r.lower, -3.0), np.minimum(r.upper, 3.0)
    Q = np.random.default_rng(2).uniform(lo, hi, (2 * chain.GRAIN + 5, r.dofs))
    Q[chain.GRAIN + 1, 2] = np.nan  # a NaN frame in the second chunk
    monkeypatch.setattr(_parallel, "workers", lambda: 1)
    one = r.forward(Q)
    monkeypatch.setattr(_parallel, "workers", lambda: 3)
    many = r.forward(Q)
    assert one.tobytes() == many.tobytes()
    assert np.isnan(many[chain.GRAIN + 1]).all() and np.isfinite(many[chain.GRAIN]).all()
    assert r.forward(Q[7]).tobytes() == many[7].tobytes()


def test_threaded_numerical_batches_equal_one_thread(monkeypatch):
    from er_dvlp._kernels import numerical as kernel
    from er_dvlp.solvers import numerical as nm

    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    T = _targets(r, 3 * kernel.GRAIN + 1, seed=3)
    opt = nm.NumericalOptions(restarts=2)
    monkeypatch.setattr(_parallel, "workers", lambda: 1)
    one = nm.solve(r, T, np.zeros(6), opt)
    monkeypatch.setattr(_parallel, "workers", lambda: 3)
    many = nm.solve(r, T, np.zeros(6), opt)
    assert one.q.tobytes() == many.q.tobytes()
    assert one.warnings.tobytes() == many.warnings.tobytes()

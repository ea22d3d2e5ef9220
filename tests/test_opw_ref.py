"""The C reference of 17's kernel (benchmarks/opw_ref.c, timed by ``bench.py simd``)
computes what the kernel computes: the same warnings, the same joint values within
1e-9 rad on reached configurations. Skipped where gcc is missing."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from conftest import ROBOTS, ROOT

import er_dvlp as er
from er_dvlp._kernels import opw as kernel
from er_dvlp.solvers import opw

sys.path.insert(0, str(ROOT / "benchmarks"))
import opw_ref

pytestmark = pytest.mark.skipif(opw_ref.gcc() is None, reason="no gcc: C reference not built")


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("opw_ref")
    return {kind: opw_ref.solver(opw_ref.build(kind, folder), kind)
            for kind in ("plain", "simd", "libmvec")}


def _targets(robot, n, seed):
    """n poses of joint samples, a tenth pushed out of reach, and some in the wrist's
    gimbal lock (q5 = 0) and on the elbow's stretch (q3 at its singular value)."""
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    Q = np.random.default_rng(seed).uniform(lo, hi, (n, robot.dofs))
    Q[: n // 10, 4] = 0.0
    T = robot.forward(Q)
    T[-n // 10:, :3, 3] *= 3.0
    return T


def _both(K, P, f, T):
    n = len(T)
    q, w = np.empty((n, 8, 6)), np.empty((n, 8), dtype=np.int64)
    K.solve(T, P, q, w)
    qc, wc = np.empty((n, 8, 6)), np.full((n, 8), -7, dtype=np.int64)
    f(T, P, qc, wc)
    return q, w, qc, wc


def _agree(q, w, qc, wc):
    np.testing.assert_array_equal(wc, w)
    reached = w != 1
    diff = np.abs(np.angle(np.exp(1j * (qc - q))))[reached]
    assert diff.max() < 1e-9
    assert (w == 1).any() and (w == 0).any()  # both kinds were exercised


@pytest.mark.parametrize("kind", ["plain", "simd", "libmvec"])
def test_c_reference_agrees_with_the_kernel_on_the_kr125(libs, kind):
    r = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False).robot
    K, P = opw.kernel_of(r)
    q, w, qc, wc = _both(K, P, libs[kind], _targets(r, 5003, seed=3))  # a padded block
    _agree(q, w, qc, wc)
    assert (w == 2).any()  # gimbal-lock targets: Singular where the kernel says so


@pytest.mark.parametrize("name", ["kr125_dh", "abb_irb2400", "kr6_r700", "fanuc_r2000ic"])
def test_plain_c_reference_agrees_on_other_opw_arms(libs, name):
    r = er.Host(ROBOTS / f"{name}.toml", entry_points=False).robot
    K, P = opw.kernel_of(r)
    _agree(*_both(K, P, libs["plain"], _targets(r, 2000, seed=5)))


def test_vectorised_c_refuses_a_layout_it_is_not_written_for(libs):
    r = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False).robot
    P = opw.kernel_of(r)[1].copy()
    P[kernel.P_AX] = 1.0  # axis 1 about y: not the layout the vectorised C is written for
    with pytest.raises(ValueError, match="not the KR 125/2 layout"):
        libs["simd"](np.eye(4)[None], P, np.empty((1, 8, 6)), np.empty((1, 8), np.int64))


def test_loading_the_fast_math_builds_keeps_subnormals(libs):
    # linked with -ffast-math, the library's crtfastmath.o set flush-to-zero for the whole
    # process on loading: the tests that ran after this module then failed
    # (tests/test_solver_opw.py's random robots raised FloatingPointError)
    assert libs  # all three loaded
    assert float(np.array([1e-310])[0] * 1.0) == 1e-310
    assert np.nextafter(0.0, 1.0) * 2.0 > 0.0

"""The one-input shortcuts of the frame helpers (plain math, compiled kernels) against
their numpy batch paths, the NaN and impossible-triangle rules, check_frame's errors,
orthonormalize, and start-up without numba."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from conftest import ROBOTS
from hypothesis import given
from hypothesis import strategies as st
from strategies import frames, rotations

import er_dvlp as er
from er_dvlp.frames import orthonormalize

sides = st.floats(0.0, 1000.0, allow_nan=False) | st.sampled_from([0.0, 1.0, 2.0, 3.0])
angles = st.floats(-7.0, 7.0, allow_nan=False)


@given(sides, sides, sides)
def test_sssa_scalar_is_the_array_answer(a, b, c):
    one = er.sssa(a, b, c)
    assert type(one) is float
    arr = float(er.sssa(np.array([a]), b, c)[0])
    assert one == arr or (np.isnan(one) and np.isnan(arr))  # NaN: sides underflow


@given(sides, sides, angles)
def test_ssa_and_sas_scalars_are_the_array_answers(a, b, alpha):
    # numpy's sin and arcsin may differ from the C library's by one unit in the last place
    ulp = {"rel": 1e-15, "abs": 1e-15}
    assert er.ssa(a, b, alpha) == pytest.approx(float(er.ssa(np.array([a]), b, alpha)[0]), **ulp)
    assert er.sas(a, b, alpha) == pytest.approx(float(er.sas(np.array([a]), b, alpha)[0]), **ulp)


def test_numpy_scalars_take_the_shortcut_too():
    rr = np.sqrt(np.float64(2.0))
    assert type(er.sssa(rr, np.float64(1.0), 1)) is float
    assert er.sssa(rr, 1.0, 1.0) == pytest.approx(np.pi / 2)


@pytest.mark.parametrize("f", [er.sssa, er.ssa, er.sas])
@pytest.mark.parametrize("where", [0, 1, 2])
def test_nan_in_nan_out(f, where):
    args = [3.0, 2.0, 0.5]
    args[where] = np.nan
    assert np.isnan(f(*args))
    arr = [np.array([x, x]) for x in args]
    assert np.isnan(f(*arr)).all()


def test_impossible_triangles_as_documented():
    assert er.sssa(10.0, 1.0, 2.0) == np.pi  # a >= b + c: stretched
    assert er.sssa(0.5, 1.0, 2.0) == 0.0  # a <= |b - c|: folded
    assert er.sssa(0.0, 0.0, 0.0) == 0.0  # both: folded wins
    assert er.ssa(1.0, 3.0, np.pi / 2) == pytest.approx(np.pi / 2)  # sine clipped
    assert er.ssa(0.0, 0.0, 1.0) == 0.0
    for f in (lambda *x: float(er.sssa(*(np.array([v]) for v in x))[0]), er.sssa):
        assert f(10.0, 1.0, 2.0) == np.pi and f(0.5, 1.0, 2.0) == 0.0


@given(st.sampled_from([0, 1, 2]), angles)
def test_rob_kin_rot_scalar_is_the_array_answer(axis, a):
    one = er.rob_kin_rot(axis, a)
    np.testing.assert_allclose(one, er.rob_kin_rot(axis, np.array([a]))[0], rtol=0,
                               atol=1e-15)
    np.testing.assert_allclose(one[:3, :3], er.rot(axis, a), rtol=0, atol=1e-15)


def _batch(f, *frames_):
    """The numpy path: the same call on a batch of one."""
    return f(*(x[None] for x in frames_))[0]


@given(frames(), frames())
def test_single_frame_products_are_the_batch_answers(A, B):
    for f in (er.R_mal_R, er.T_mal_T, er.mul_invT_T):
        np.testing.assert_allclose(f(A, B), _batch(f, A, B), rtol=0, atol=1e-9)
    np.testing.assert_allclose(er.invT(A), _batch(er.invT, A), rtol=0, atol=1e-9)
    np.testing.assert_allclose(er.mul_invT_T(A, B), np.linalg.solve(A, B), atol=1e-9)


def _skewed(rng, n):
    """Frames that are no rotations: random 4 x 4 entries, including the last row."""
    return [rng.normal(size=(4, 4)) * rng.choice([1e-3, 1.0, 1e3]) for _ in range(n)]


def test_shortcuts_are_the_numpy_paths_on_frames_that_are_not_orthonormal():
    """The one-frame kernels use the frame's entries as the numpy paths do (no step
    assumes R^T = R^-1 or a last row (0, 0, 0, 1) beyond what the C helper does)."""
    rng = np.random.default_rng(7)
    F = _skewed(rng, 40)

    def close(one, batch):  # to rounding of the largest entry
        np.testing.assert_allclose(one, batch, rtol=0, atol=1e-14 * np.abs(batch).max())

    for A, B in zip(F, F[::-1], strict=True):
        for f in (er.R_mal_R, er.T_mal_T, er.mul_invT_T):
            close(f(A, B), _batch(f, A, B))
        close(er.invT(A), _batch(er.invT, A))
        for order in er.EulerOrder:
            one = er.frame_to_vec_idx(A, order)
            np.testing.assert_allclose(one, _batch(lambda x, o=order: er.frame_to_vec_idx(x, o),
                                                   A), rtol=0, atol=1e-12)
            v = A[0, :3].copy()
            np.testing.assert_allclose(er.vec_idx_to_frame(v, order), _batch(
                lambda x, o=order: er.vec_idx_to_frame(x, o), v), rtol=0, atol=1e-15)


def test_the_kernels_write_every_entry_of_their_output():
    """The shortcuts hand the kernels an np.empty array: each entry must be written."""
    k = er.frames._hk()
    A, B = _skewed(np.random.default_rng(8), 2)
    v = A[0, :3].copy()
    calls = [(k.mul, (A, B)), (k.mul_rot, (A, B)), (k.inv, (A,)), (k.mul_inv, (A, B)),
             (k.vec_to_frame, (v, 2, 1, 2)), (k.frame_to_vec, (A, 2, 1, 2))]
    for f, args in calls:
        out = np.full(3 if f is k.frame_to_vec else (4, 4), np.nan)
        f(*args, out)
        assert np.isfinite(out).all(), f


def test_shortcuts_take_views_and_read_only_frames():
    big = np.random.default_rng(1).normal(size=(8, 8))
    A = np.asfortranarray(er.xyzabc_to_frame([1.0, 2.0, 3.0, 0.1, 0.2, 0.3]))
    B = er.xyzabc_to_frame([4.0, -2.0, 1.0, -0.4, 0.5, 0.9])
    B.setflags(write=False)
    view = big[::2, ::2]  # not contiguous
    np.testing.assert_allclose(er.T_mal_T(A, B), np.asarray(A) @ B, atol=1e-12)
    np.testing.assert_allclose(er.T_mal_T(view, B), view @ B, atol=1e-12)
    np.testing.assert_allclose(er.R_mal_R(A[:3, :3].copy(), B)[:3, :3], A[:3, :3] @ B[:3, :3],
                               atol=1e-12)
    out = er.invT(B)
    assert out.flags.writeable and out.flags.c_contiguous


@given(st.sampled_from(list(er.EulerOrder)), rotations())
def test_single_frame_angles_are_the_batch_answers(order, R):
    T = np.eye(4)
    T[:3, :3] = R
    v = er.frame_to_vec_idx(T, order)
    np.testing.assert_allclose(v, _batch(lambda x: er.frame_to_vec_idx(x, order), T),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(er.frame_to_vec_idx(R, int(order)), v, rtol=0, atol=0)
    F = er.vec_idx_to_frame(v, order)
    np.testing.assert_allclose(F, _batch(lambda x: er.vec_idx_to_frame(x, order), v),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(F[:3, :3], R, atol=1e-12)


def test_unknown_orders_and_axes_are_still_refused():
    with pytest.raises(ValueError):
        er.frame_to_vec_idx(np.eye(4), 12)
    with pytest.raises(ValueError):
        er.vec_idx_to_frame(np.zeros(3), -1)
    with pytest.raises(ValueError, match="ROT_X"):
        er.rob_kin_rot(3, 0.1)


@pytest.mark.parametrize("bad, match", [
    (np.full((4, 4), np.inf), "NaN or inf"),
    (np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.1, 1]]), "last row"),
    (np.diag([1.0, 1.0, 1.0 + 2e-6, 1.0]), "orthonormal"),
    (np.diag([1.0, -1.0, -1.0, 1.0]) @ np.diag([-1.0, 1.0, 1.0, 1.0]), "det"),
])
def test_check_frame_single_and_batch_refuse_alike(bad, match):
    with pytest.raises(er.FrameError, match=match):
        er.check_frame(bad, "target")
    batch = np.stack([np.eye(4)] * 3 + [bad])
    with pytest.raises(er.FrameError, match=match):
        er.check_frame(batch, "target")


def test_check_frame_names_the_first_bad_frame_and_ranks_errors():
    T = np.stack([np.eye(4)] * 6).reshape(2, 3, 4, 4)
    T[1, 0, 0, 0] = 1.1
    T[1, 2, 1, 1] = 1.1
    with pytest.raises(er.FrameError, match=r"first at index \(1, 0\)"):
        er.check_frame(T)
    T[1, 2, 3, 0] = 0.5  # a bad last row outranks the rotation
    with pytest.raises(er.FrameError, match="last row"):
        er.check_frame(T)
    T[0, 1, 2, 2] = np.nan  # and NaN outranks both
    with pytest.raises(er.FrameError, match="NaN"):
        er.check_frame(T)
    ok = np.eye(4) + np.diag([4e-7, 0, 0, 0])  # within the tolerance: the array itself
    assert er.check_frame(ok) is ok
    assert er.check_frame(np.empty((0, 4, 4))).shape == (0, 4, 4)
    np.testing.assert_array_equal(er.check_frame(np.eye(4).tolist()), np.eye(4))


@given(rotations(), st.floats(-1e-6, 1e-6), st.integers(0, 5))
def test_orthonormalize_finds_the_rotation_back(R, e, k):
    """A rotation times a small symmetric stretch: its polar factor is the rotation."""
    S = np.eye(3)
    i, j = divmod(k, 3)
    S[i, j % 3] += e
    S[j % 3, i] += e
    T = np.eye(4)
    T[:3, :3] = R @ S
    T[:3, 3] = [100.0, -20.0, 5.0]
    out = orthonormalize(T)
    np.testing.assert_allclose(out[:3, :3], R, atol=1e-13)
    np.testing.assert_allclose(out[:3, :3].T @ out[:3, :3], np.eye(3), atol=2e-16 * 8)
    assert abs(np.linalg.det(out[:3, :3]) - 1.0) < 1e-15
    np.testing.assert_array_equal(out[:3, 3], T[:3, 3])
    np.testing.assert_array_equal(out[3], [0.0, 0.0, 0.0, 1.0])


def test_orthonormalize_batches_and_refuses_mirrors():
    T = np.stack([er.xyzabc_to_frame([1, 2, 3, a, 0.2, 0.3]) for a in np.linspace(0, 3, 6)])
    T = T.reshape(2, 3, 4, 4) * np.array([1.0, 1.0, 1.0 + 1e-7, 1.0])  # scaled columns
    out = orthonormalize(T)
    assert out.shape == (2, 3, 4, 4)
    np.testing.assert_allclose(out[1, 2], orthonormalize(T[1, 2]), atol=1e-15)
    mirror = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(er.FrameError, match="mirrored"):
        orthonormalize(mirror)
    with pytest.raises(er.FrameError, match=r"index \(1,\)"):
        orthonormalize(np.stack([np.eye(4), np.zeros((4, 4))]))


def test_an_accepted_target_reaches_the_ok_tolerance_once_orthonormalised():
    """Issue 10: R scaled by 1 + 1e-7 passes the frame check; solved as it is, the OK
    answers miss by ~1e-5 mm, after orthonormalize within the OK tolerance."""
    r = er.load_robot(ROBOTS / "kr125_dh.toml")
    T = r.forward(np.array([0.3, -0.4, 0.2, 0.5, 0.6, -0.7]))
    T[:3, :3] *= 1.0 + 1e-7
    er.check_frame(T, tol=1e-6)
    from er_dvlp.solvers import opw

    q, w = opw.solve(r, orthonormalize(T)[None])
    miss = np.abs(r.forward(q[0]) - orthonormalize(T)).max(axis=(-1, -2))
    assert (w[0] == er.WARN_OK).any()
    assert miss[w[0] == er.WARN_OK].max() < 1e-6
    assert np.abs(orthonormalize(T)[:3, 3] - T[:3, 3]).max() == 0.0


def test_travel_range_shortcut_is_the_batch_answer():
    r = er.load_robot(ROBOTS / "kr125_universal.toml")
    rng = np.random.default_rng(4)
    Q = rng.uniform(-7.0, 7.0, (300, 6))
    Q[::7] = np.nan
    with er.activate(r):
        qb, okb = er.rob_kin_chk_travel_range(Q)
        for i in range(300):
            q1, ok1 = er.rob_kin_chk_travel_range(Q[i])
            np.testing.assert_array_equal(q1, qb[i])
            assert isinstance(ok1, np.bool_) and ok1 == okb[i]
        assert okb.any() and not okb.all()


def test_importing_and_loading_robots_compiles_nothing():
    code = ("import sys, er_dvlp as er\n"
            f"r = er.load_robot({str(ROBOTS / 'kr125_dh.toml')!r})\n"
            "er.frames.frame_to_xyzabc(r.base); er.rob_kin_rot(0, 0.5)\n"
            "er.sssa(3.0, 4.0, 5.0)\n"
            "print('numba' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_the_host_and_the_helpers_check_and_project_frames_alike():
    """One frame check (accepted or not, the same verdict at the same tolerance) and one
    projection: what the host passes to a solver is orthonormalize's frame, except a
    rotation orthonormal to 1e-13, which the host passes on bit for bit."""
    from er_dvlp._kernels import load

    host = load("host")
    rng = np.random.default_rng(9)
    tol = 1e-6
    for n in range(400):
        T = er.xyzabc_to_frame(rng.uniform(-3.0, 3.0, 6) * [500, 500, 500, 1, 1, 1])
        e = [0.0, 1e-14, 1e-9, 4e-7, 1e-6, 3e-6][n % 6]
        T[:3, :3] += e * rng.normal(size=(3, 3))
        if n % 5 == 0:
            T[3, :3] = e * rng.normal(size=3)
        out = np.full((1, 4, 4), np.nan)
        accepted = host.check_target(T, tol, out) == 0
        try:
            er.check_frame(T, tol=tol)
            checked = True
        except er.FrameError:
            checked = False
        assert accepted == checked, n
        if not accepted:
            continue
        R = T[:3, :3]
        if np.abs(R.T @ R - np.eye(3)).max() <= 1e-13:
            np.testing.assert_array_equal(out[0, :3], T[:3])
        else:
            np.testing.assert_array_equal(out[0], orthonormalize(T))
        np.testing.assert_array_equal(out[0, 3], [0.0, 0.0, 0.0, 1.0])
        R = out[0, :3, :3]
        assert np.abs(R.T @ R - np.eye(3)).max() <= 1e-13
    batch = np.stack([er.xyzabc_to_frame([0, 0, 0, 0.1 * i, 0.2, 0.3]) for i in range(5)])
    batch[3, 2, 2] = 1.0 + 2e-6
    assert host.check_targets(batch, tol, np.empty_like(batch)) == 3
    with pytest.raises(er.FrameError, match=r"index \(3,\)"):
        er.check_frame(batch, tol=tol)

"""Kernels of the frame helpers for ONE input (numba): what a C-style plugin calls per
configuration, where numpy's fixed cost per call dominates the arithmetic.

:mod:`er_dvlp.frames` and :func:`er_dvlp.context.rob_kin_chk_travel_range` call these on
a single frame, rotation or joint vector and keep their numpy code for batches; the two
give the same values (to rounding). Frames are 4 x 4 (columns n, o, a, p), read in any
memory layout. The one-input kernels write into ``out``, a C-ordered array the caller
allocates (``np.empty``): numba's boxing of a returned array costs more than the
arithmetic. :func:`check_frames` and :func:`orthonormalize` take batches ``(n, 4, 4)``
(one frame is a batch of one); the frame check and the projection onto the nearest
rotation are the host's (:mod:`er_dvlp._kernels.host`), compiled into these kernels.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import boolean, float64, int64, types, void

from .host import frame_fault, nearest_frame

__all__ = ["check_frames", "frame_to_vec", "inv", "mul", "mul_inv", "mul_rot",
           "orthonormalize", "travel", "vec_to_frame"]

GIMBAL_EPS = 1e-12
RANGE_EPS = 1e-9
TWO_PI = 2.0 * math.pi

F2 = types.Array(float64, 2, "A", readonly=True)
F3 = types.Array(float64, 3, "A", readonly=True)
F1 = types.Array(float64, 1, "A", readonly=True)
OUT2 = float64[:, ::1]
_OPTS = {"cache": True, "error_model": "numpy"}


@numba.njit(void(F2, F2, OUT2), **_OPTS)
def mul(A: np.ndarray, B: np.ndarray, out: np.ndarray) -> None:
    """``out = A @ B`` of two 4 x 4 frames (``T_mal_T``)."""
    for r in range(4):
        for c in range(4):
            out[r, c] = A[r, 0] * B[0, c] + A[r, 1] * B[1, c] + A[r, 2] * B[2, c] \
                + A[r, 3] * B[3, c]


@numba.njit(cache=True, inline="always")
def _last_row(out: np.ndarray) -> None:
    """Write the last row (0, 0, 0, 1) of a frame."""
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@numba.njit(void(F2, F2, OUT2), **_OPTS)
def mul_rot(A: np.ndarray, B: np.ndarray, out: np.ndarray) -> None:
    """``out = R_A @ R_B`` as a frame with zero position (``R_mal_R``); A, B 3 x 3 or
    4 x 4."""
    for r in range(3):
        for c in range(3):
            out[r, c] = A[r, 0] * B[0, c] + A[r, 1] * B[1, c] + A[r, 2] * B[2, c]
        out[r, 3] = 0.0
    _last_row(out)


@numba.njit(void(F2, OUT2), **_OPTS)
def inv(A: np.ndarray, out: np.ndarray) -> None:
    """``out`` = inverse of a frame: ``[R^T, -R^T p]`` (``invT``)."""
    for r in range(3):
        for c in range(3):
            out[r, c] = A[c, r]
        out[r, 3] = -(A[0, r] * A[0, 3] + A[1, r] * A[1, 3] + A[2, r] * A[2, 3])
    _last_row(out)


@numba.njit(void(F2, F2, OUT2), **_OPTS)
def mul_inv(A: np.ndarray, B: np.ndarray, out: np.ndarray) -> None:
    """``out = A^-1 @ B`` of two frames (``mul_invT_T``)."""
    d0 = B[0, 3] - A[0, 3]
    d1 = B[1, 3] - A[1, 3]
    d2 = B[2, 3] - A[2, 3]
    for r in range(3):
        for c in range(3):
            out[r, c] = A[0, r] * B[0, c] + A[1, r] * B[1, c] + A[2, r] * B[2, c]
        out[r, 3] = A[0, r] * d0 + A[1, r] * d1 + A[2, r] * d2
    _last_row(out)


@numba.njit(cache=True, inline="always")
def _rot_entry(axis: int, angle_c: float, angle_s: float, r: int, c: int) -> float:
    """Entry (r, c) of the elementary rotation about ``axis`` (cos, sin given)."""
    u = (axis + 1) % 3
    v = (axis + 2) % 3
    if r == axis or c == axis:
        return 1.0 if r == c else 0.0
    if r == c:
        return angle_c
    if r == v and c == u:
        return angle_s
    return -angle_s


@numba.njit(cache=True, inline="always")
def _rot2_entry(i: int, ci: float, si: float, j: int, cj: float, sj: float, r: int,
                c: int) -> float:
    """Entry (r, c) of ``R_i R_j``, two elementary rotations (cos, sin of each angle):
    computed where it is needed, no 3 x 3 array allocated per call."""
    acc = 0.0
    for m in range(3):
        acc += _rot_entry(i, ci, si, r, m) * _rot_entry(j, cj, sj, m, c)
    return acc


@numba.njit(void(F2, int64, int64, int64, float64[::1]), **_OPTS)
def frame_to_vec(M: np.ndarray, i: int, j: int, k: int, out: np.ndarray) -> None:
    """``out`` = angles (a, b, c) [rad] of ``R = R_i(a) R_j(b) R_k(c)``
    (``frame_to_vec_idx``, same rules: Cardan b in [-pi/2, pi/2], Euler b in [0, pi],
    c = 0 in gimbal lock, a from the rest once b and c are undone)."""
    s = 1.0 if j == (i + 1) % 3 else -1.0  # parity of (i, j, third axis)
    if i != k:
        cb = math.hypot(M[i, i], M[i, j])
        b = math.atan2(s * M[i, k], cb)
        c = math.atan2(-s * M[i, j], M[i, i])
        lock = cb < GIMBAL_EPS
    else:
        kk = 3 - i - j
        sb = math.hypot(M[i, j], M[i, kk])
        b = math.atan2(sb, M[i, i])
        c = math.atan2(M[i, j], s * M[i, kk])
        lock = sb < GIMBAL_EPS
    if lock:
        c = 0.0
    # N = R_j(b) R_k(c); rest = M N^T; a = angle about i of rest (row u of N is enough)
    cos_b, sin_b, cos_c, sin_c = math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    u = (i + 1) % 3
    v = (i + 2) % 3
    n0 = _rot2_entry(j, cos_b, sin_b, k, cos_c, sin_c, u, 0)
    n1 = _rot2_entry(j, cos_b, sin_b, k, cos_c, sin_c, u, 1)
    n2 = _rot2_entry(j, cos_b, sin_b, k, cos_c, sin_c, u, 2)
    rvu = M[v, 0] * n0 + M[v, 1] * n1 + M[v, 2] * n2
    ruu = M[u, 0] * n0 + M[u, 1] * n1 + M[u, 2] * n2
    out[0] = math.atan2(rvu, ruu)
    out[1] = b
    out[2] = c


@numba.njit(void(F1, int64, int64, int64, OUT2), **_OPTS)
def vec_to_frame(v: np.ndarray, i: int, j: int, k: int, out: np.ndarray) -> None:
    """``out`` = frame of ``R = R_i(v0) R_j(v1) R_k(v2)`` (angles in rad) with zero
    position (``vec_idx_to_frame``)."""
    ca, sa = math.cos(v[0]), math.sin(v[0])
    cb, sb = math.cos(v[1]), math.sin(v[1])
    cc, sc = math.cos(v[2]), math.sin(v[2])
    for r in range(3):
        ab0 = _rot2_entry(i, ca, sa, j, cb, sb, r, 0)  # row r of R_i R_j
        ab1 = _rot2_entry(i, ca, sa, j, cb, sb, r, 1)
        ab2 = _rot2_entry(i, ca, sa, j, cb, sb, r, 2)
        for c in range(3):
            acc = 0.0
            acc += ab0 * _rot_entry(k, cc, sc, 0, c)
            acc += ab1 * _rot_entry(k, cc, sc, 1, c)
            acc += ab2 * _rot_entry(k, cc, sc, 2, c)
            out[r, c] = acc
        out[r, 3] = 0.0
    _last_row(out)


@numba.njit(types.UniTuple(int64, 2)(F3, float64), **_OPTS)
def check_frames(T: np.ndarray, tol: float) -> tuple[int, int]:
    """``(code, index)`` of the host's frame check (:func:`.host.frame_fault`) over a
    batch: code 0 all good, 1 NaN or inf somewhere, 2 a last row other than (0, 0, 0, 1),
    3 a rotation part not orthonormal with det +1 within tol (index: the first such
    frame). Codes are ranked 1 > 2 > 3 over the whole batch, as the numpy check raised
    them."""
    worst = 0
    first = -1
    for f in range(T.shape[0]):
        code = frame_fault(T[f], tol)
        if code == 1:
            return 1, f
        if code != 0 and (worst == 0 or code < worst):
            worst = code
            first = f
    return worst, first


@numba.njit(int64(F3, float64[:, :, ::1]), **_OPTS)
def orthonormalize(T: np.ndarray, out: np.ndarray) -> int:
    """``out (n, 4, 4)`` = the frames ``T`` with each rotation part replaced by the nearest
    rotation (:func:`.host.nearest_frame`, always iterated: orthonormal to rounding), the
    position kept, the last row (0, 0, 0, 1). Returns -1, or the index of the first frame
    whose rotation part is not finite, singular or of negative determinant (``out`` is
    then incomplete)."""
    for f in range(T.shape[0]):
        if not nearest_frame(T[f], out[f], -1.0):
            return f
    return -1


@numba.njit(boolean(F1, F2, float64[::1]), **_OPTS)
def travel(q: np.ndarray, L: np.ndarray, out: np.ndarray) -> bool:
    """One joint vector [rad, mm] inside its travel ranges where a +-360 deg alternative
    allows (``travel_range_alternative``): ``q_in`` written to ``out (dofs,)``, returns
    True if every joint is then inside. ``L (3, dofs)``: lower limits, upper limits, 1.0
    for a rotary joint."""
    all_in = True
    for j in range(q.shape[0]):
        v = q[j]
        lo = L[0, j]
        hi = L[1, j]
        if v >= lo - RANGE_EPS and v <= hi + RANGE_EPS:
            out[j] = v
            continue
        if L[2, j] != 0.0 and math.isfinite(lo):
            alt = lo + (v - lo) % TWO_PI
            if alt - TWO_PI >= lo - RANGE_EPS:
                alt -= TWO_PI
            if alt <= hi + RANGE_EPS:
                out[j] = alt
                continue
        out[j] = v
        all_in = False
    return all_in

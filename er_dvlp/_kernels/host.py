"""Kernels of the host's own checks: targets in, answers out (load with
``er_dvlp._kernels.load("host")``).

``check_targets`` checks frames as :func:`er_dvlp.frames.check_frame` does and writes
them, re-orthonormalised, to ``out``; ``bad_answer`` finds the first configuration whose
warning is no WARN_* code or whose joints are not finite where they must be.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["bad_answer", "bad_one", "check_target", "check_targets"]

#: A rotation whose ``R^T R`` differs from identity by more than this is projected onto
#: SO(3); below it the frame is passed on bit for bit (rounding of a well-built frame).
PROJECT_ABOVE = 1e-13


@nb.njit(cache=True)
def _frame(T, tol, out):  # type: ignore[no-untyped-def]
    """Check one frame ``T (4, 4)`` into ``out (4, 4)``; True if it is accepted."""
    for r in range(4):
        for c in range(4):
            v = T[r, c]
            if not np.isfinite(v):
                return False
            out[r, c] = v
    if abs(T[3, 0]) > tol or abs(T[3, 1]) > tol or abs(T[3, 2]) > tol or abs(T[3, 3] - 1.0) > tol:
        return False
    m = np.empty((3, 3))
    x = np.empty((3, 3))
    for it in range(6):
        err = 0.0
        for j in range(3):
            for k in range(j, 3):
                d = out[0, j] * out[0, k] + out[1, j] * out[1, k] + out[2, j] * out[2, k]
                if j == k:
                    d -= 1.0
                err = max(err, abs(d))
        if it == 0:
            det = (out[0, 0] * (out[1, 1] * out[2, 2] - out[1, 2] * out[2, 1])
                   - out[0, 1] * (out[1, 0] * out[2, 2] - out[1, 2] * out[2, 0])
                   + out[0, 2] * (out[1, 0] * out[2, 1] - out[1, 1] * out[2, 0]))
            if err > tol or abs(det - 1.0) > tol:
                return False
        if err <= PROJECT_ABOVE:
            break
        # one Newton-Schulz step X <- X (3 I - X^T X) / 2
        for j in range(3):
            for k in range(3):
                d = out[0, j] * out[0, k] + out[1, j] * out[1, k] + out[2, j] * out[2, k]
                m[j, k] = ((3.0 if j == k else 0.0) - d) * 0.5
        for r in range(3):
            for k in range(3):
                x[r, k] = out[r, 0] * m[0, k] + out[r, 1] * m[1, k] + out[r, 2] * m[2, k]
        for r in range(3):
            for k in range(3):
                out[r, k] = x[r, k]
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0
    return True


@nb.njit(nb.int64(nb.float64[:, :, :], nb.float64, nb.float64[:, :, :]), cache=True)
def check_targets(T, tol, out):  # type: ignore[no-untyped-def]
    """Copy frames ``T (n, 4, 4)`` to ``out``; -1 if all are proper frames (finite, last
    row (0, 0, 0, 1) within ``tol``, rotation orthonormal with det +1 within ``tol``),
    else the index of the first that is not. Accepted rotations that are not orthonormal
    to rounding are projected onto SO(3) (Newton-Schulz steps ``X (3 I - X^T X) / 2``,
    which converge to the nearest rotation); the last row is written exactly."""
    for i in range(T.shape[0]):
        if not _frame(T[i], tol, out[i]):
            return i
    return -1


@nb.njit(nb.int64(nb.float64[:, :], nb.float64, nb.float64[:, :, :]), cache=True)
def check_target(T, tol, out):  # type: ignore[no-untyped-def]
    """:func:`check_targets` of one frame ``T (4, 4)`` into ``out (1, 4, 4)`` (the shape a
    batch solver takes): 0 if accepted, else -1."""
    return 0 if _frame(T, tol, out[0]) else -1


@nb.njit(nb.int64(nb.float64[:, :, :], nb.int64[:, :], nb.int64, nb.int64), cache=True)
def bad_answer(q, w, lo, hi):  # type: ignore[no-untyped-def]
    """First flat index ``i * configs + k`` of a configuration whose warning is outside
    ``lo..hi``, or whose joints are not finite although its warning is OK, Singular or SWE
    Exceed (0, 2, 3); -1 if there is none."""
    n, c, d = q.shape
    for i in range(n):
        for k in range(c):
            code = w[i, k]
            if code < lo or code > hi:
                return i * c + k
            if code == 0 or code == 2 or code == 3:
                for j in range(d):
                    if not np.isfinite(q[i, k, j]):
                        return i * c + k
    return -1


@nb.njit(nb.int64(nb.float64[:, :], nb.int64[:], nb.int64, nb.int64), cache=True)
def bad_one(q, w, lo, hi):  # type: ignore[no-untyped-def]
    """:func:`bad_answer` of one target's ``q (c, d)``, ``w (c,)``: index ``k`` or -1."""
    c, d = q.shape
    for k in range(c):
        code = w[k]
        if code < lo or code > hi:
            return k
        if code == 0 or code == 2 or code == 3:
            for j in range(d):
                if not np.isfinite(q[k, j]):
                    return k
    return -1

"""Kernels of the host's own checks: targets in, answers out (load with
``er_dvlp._kernels.load("host")``).

``check_targets`` checks frames as :func:`er_dvlp.frames.check_frame` does and writes
them, re-orthonormalised, to ``out``; ``bad_answer`` finds the first configuration whose
warning is no WARN_* code or whose joints are not finite where they must be.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["bad_answer", "check_targets"]

#: A rotation whose ``R^T R`` differs from identity by more than this is projected onto
#: SO(3); below it the frame is passed on bit for bit (rounding of a well-built frame).
PROJECT_ABOVE = 1e-13


@nb.njit(nb.int64(nb.float64[:, :, :], nb.float64, nb.float64[:, :, :]), cache=True)
def check_targets(T, tol, out):  # type: ignore[no-untyped-def]
    """Copy frames ``T (n, 4, 4)`` to ``out``; -1 if all are proper frames (finite, last
    row (0, 0, 0, 1) within ``tol``, rotation orthonormal with det +1 within ``tol``),
    else the index of the first that is not. Accepted rotations that are not orthonormal
    to rounding are projected onto SO(3) (Newton-Schulz steps ``X (3 I - X^T X) / 2``,
    which converge to the nearest rotation); the last row is written exactly."""
    n = T.shape[0]
    for i in range(n):
        for r in range(4):
            for c in range(4):
                v = T[i, r, c]
                if not np.isfinite(v):
                    return i
                out[i, r, c] = v
        if (abs(T[i, 3, 0]) > tol or abs(T[i, 3, 1]) > tol or abs(T[i, 3, 2]) > tol
                or abs(T[i, 3, 3] - 1.0) > tol):
            return i
        for it in range(6):
            err = 0.0
            for j in range(3):
                for k in range(j, 3):
                    d = (out[i, 0, j] * out[i, 0, k] + out[i, 1, j] * out[i, 1, k]
                         + out[i, 2, j] * out[i, 2, k])
                    if j == k:
                        d -= 1.0
                    err = max(err, abs(d))
            if it == 0:
                det = (out[i, 0, 0] * (out[i, 1, 1] * out[i, 2, 2] - out[i, 1, 2] * out[i, 2, 1])
                       - out[i, 0, 1] * (out[i, 1, 0] * out[i, 2, 2] - out[i, 1, 2] * out[i, 2, 0])
                       + out[i, 0, 2] * (out[i, 1, 0] * out[i, 2, 1] - out[i, 1, 1] * out[i, 2, 0]))
                if err > tol or abs(det - 1.0) > tol:
                    return i
            if err <= PROJECT_ABOVE:
                break
            # X <- X (3 I - X^T X) / 2
            m = np.empty((3, 3))
            for j in range(3):
                for k in range(3):
                    d = (out[i, 0, j] * out[i, 0, k] + out[i, 1, j] * out[i, 1, k]
                         + out[i, 2, j] * out[i, 2, k])
                    m[j, k] = ((3.0 if j == k else 0.0) - d) * 0.5
            x = np.empty((3, 3))
            for r in range(3):
                for k in range(3):
                    x[r, k] = (out[i, r, 0] * m[0, k] + out[i, r, 1] * m[1, k]
                               + out[i, r, 2] * m[2, k])
            for r in range(3):
                for k in range(3):
                    out[i, r, k] = x[r, k]
        out[i, 3, 0] = 0.0
        out[i, 3, 1] = 0.0
        out[i, 3, 2] = 0.0
        out[i, 3, 3] = 1.0
    return -1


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

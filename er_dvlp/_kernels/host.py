"""Kernels of the host's own checks: targets in, answers out (load with
``er_dvlp._kernels.load("host")``).

``check_targets`` checks frames and writes them, re-orthonormalised, to ``out``;
``bad_answer`` finds the first configuration whose warning is no WARN_* code or whose
joints are not finite where they must be.

The frame check itself (:func:`frame_fault`) and the projection onto the nearest rotation
(:func:`nearest_frame`) are the ones :func:`er_dvlp.frames.check_frame` and
:func:`er_dvlp.frames.orthonormalize` use too: their kernels
(``er_dvlp._kernels.helpers``) import them from here, so this module stays free of the
helpers' compile time (a command solving with 17 or 19 loads only chain, host and its
solver).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["CHUNK", "PROJECT_ABOVE", "bad_answer", "bad_one", "check_chunk", "check_target",
           "check_targets",
           "frame_fault", "frame_use", "nearest_frame"]

#: A rotation whose ``R^T R`` differs from identity by more than this is projected onto
#: SO(3); below it the frame is passed on bit for bit (rounding of a well-built frame).
PROJECT_ABOVE = 1e-13
#: Newton's iteration for the nearest rotation stops once no entry moves by this much.
_CONVERGED = 1e-15
_MAX_STEPS = 30


@nb.njit(cache=True, inline="always")
def _gram_error(X):  # type: ignore[no-untyped-def]
    """``max |R^T R - I|`` over the upper triangle, ``R = X[:3, :3]`` (a NaN product of
    two huge entries comes with an infinite diagonal one)."""
    err = 0.0
    for a in range(3):
        for b in range(a, 3):
            dot = X[0, a] * X[0, b] + X[1, a] * X[1, b] + X[2, a] * X[2, b]
            err = max(err, abs(dot - (1.0 if a == b else 0.0)))
    return err


@nb.njit(cache=True, inline="always")
def frame_fault(T, tol):  # type: ignore[no-untyped-def]
    """What is wrong with frame ``T (4, 4)`` at tolerance ``tol``, in this order: 1 a NaN
    or inf, 2 a last row other than (0, 0, 0, 1) within ``tol``, 3 a rotation part whose
    ``R^T R`` differs from I by more than ``tol`` (any entry) or whose determinant is not
    1 within ``tol``; 0 a proper frame."""
    finite = True
    for r in range(4):
        for c in range(4):
            finite &= math.isfinite(T[r, c])  # no early exit: a branch-free loop
    if not finite:
        return 1
    if abs(T[3, 0]) > tol or abs(T[3, 1]) > tol or abs(T[3, 2]) > tol \
            or abs(T[3, 3] - 1.0) > tol:
        return 2
    det = (T[0, 0] * (T[1, 1] * T[2, 2] - T[1, 2] * T[2, 1])
           - T[0, 1] * (T[1, 0] * T[2, 2] - T[1, 2] * T[2, 0])
           + T[0, 2] * (T[1, 0] * T[2, 1] - T[1, 1] * T[2, 0]))
    if _gram_error(T) > tol or not abs(det - 1.0) <= tol:
        return 3
    return 0


@nb.njit(cache=True, inline="always")
def nearest_frame(T, out, keep):  # type: ignore[no-untyped-def]
    """``out (4, 4)`` = frame ``T`` with its rotation part replaced by the nearest
    rotation (the orthogonal polar factor), the position copied and the last row
    (0, 0, 0, 1) written exactly. A rotation part whose ``R^T R`` differs from I by at
    most ``keep`` is copied bit for bit (``keep < 0``: never). Newton's iteration
    ``R <- (R + R^-T) / 2`` (quadratic, from any invertible R) until no entry moves by
    1e-15, on the nine entries in registers. False if the rotation part is not finite,
    singular or mirrored (det <= 0): no rotation is near it, ``out``'s rotation part is
    left unwritten."""
    for r in range(3):
        out[r, 3] = T[r, 3]
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0
    r00, r01, r02 = T[0, 0], T[0, 1], T[0, 2]
    r10, r11, r12 = T[1, 0], T[1, 1], T[1, 2]
    r20, r21, r22 = T[2, 0], T[2, 1], T[2, 2]
    if keep < 0.0 or _gram_error(T) > keep:
        for _ in range(_MAX_STEPS):
            # cofactor matrix = det * R^-T
            c00 = r11 * r22 - r12 * r21
            c01 = r12 * r20 - r10 * r22
            c02 = r10 * r21 - r11 * r20
            c10 = r02 * r21 - r01 * r22
            c11 = r00 * r22 - r02 * r20
            c12 = r01 * r20 - r00 * r21
            c20 = r01 * r12 - r02 * r11
            c21 = r02 * r10 - r00 * r12
            c22 = r00 * r11 - r01 * r10
            det = r00 * c00 + r01 * c01 + r02 * c02
            if not (det > 0.0 and math.isfinite(det)):
                return False
            h = 0.5 / det
            n00, n01, n02 = 0.5 * r00 + h * c00, 0.5 * r01 + h * c01, 0.5 * r02 + h * c02
            n10, n11, n12 = 0.5 * r10 + h * c10, 0.5 * r11 + h * c11, 0.5 * r12 + h * c12
            n20, n21, n22 = 0.5 * r20 + h * c20, 0.5 * r21 + h * c21, 0.5 * r22 + h * c22
            change = max(abs(n00 - r00), abs(n01 - r01), abs(n02 - r02),
                         abs(n10 - r10), abs(n11 - r11), abs(n12 - r12),
                         abs(n20 - r20), abs(n21 - r21), abs(n22 - r22))
            r00, r01, r02 = n00, n01, n02
            r10, r11, r12 = n10, n11, n12
            r20, r21, r22 = n20, n21, n22
            if change < _CONVERGED:
                break
    out[0, 0], out[0, 1], out[0, 2] = r00, r01, r02
    out[1, 0], out[1, 1], out[1, 2] = r10, r11, r12
    out[2, 0], out[2, 1], out[2, 2] = r20, r21, r22
    return True


@nb.njit(cache=True)
def _frame(T, tol, out):  # type: ignore[no-untyped-def]
    """Check one frame ``T (4, 4)`` into ``out (4, 4)``; True if it is accepted."""
    return frame_fault(T, tol) == 0 and nearest_frame(T, out, PROJECT_ABOVE)


@nb.njit(cache=True, inline="always")
def frame_use(T, tol, out):  # type: ignore[no-untyped-def]
    """How a kernel's fused check-and-solve takes frame ``T (4, 4)``: -1 refused
    (:func:`frame_fault`); 0 accepted as it is, its rotation orthonormal to rounding
    (``PROJECT_ABOVE``: :func:`nearest_frame` would copy its top three rows bit for bit,
    and the kernels read only those), so the solver reads ``T`` itself; 1 accepted and
    projected into ``out`` (:func:`nearest_frame`), which the solver reads instead. The
    answers are those of :func:`check_targets` then the solver, without the copy."""
    if frame_fault(T, tol) != 0:
        return -1
    if _gram_error(T) <= PROJECT_ABOVE:
        return 0
    return 1 if nearest_frame(T, out, -1.0) else -1


#: Targets a kernel's fused check-and-solve checks at a time (:func:`check_chunk`).
CHUNK = 64


@nb.njit(cache=True)
def check_chunk(A, tol, c0, c1, buf):  # type: ignore[no-untyped-def]
    """Check targets ``A[c0:c1]`` (at most :data:`CHUNK`) with :func:`frame_use`; returns
    (the first refused index or -1, how many accepted ones need projecting). Where any
    does, ``buf[i - c0]`` holds every accepted target as :func:`check_targets` writes it
    (projected, or copied), and a kernel's ``check_solve`` solves the chunk from
    ``buf``; where none does (the common case), from ``A`` itself, with no copy."""
    projected = 0
    end = c1
    for i in range(c0, c1):
        u = frame_use(A[i], tol, buf[i - c0])
        if u < 0:
            end = i
            break
        projected += u
    if projected:
        for i in range(c0, end):
            nearest_frame(A[i], buf[i - c0], PROJECT_ABOVE)
    return (-1 if end == c1 else end), projected


@nb.njit(nb.int64(nb.float64[:, :, :], nb.float64, nb.float64[:, :, :]), cache=True)
def check_targets(T, tol, out):  # type: ignore[no-untyped-def]
    """Copy frames ``T (n, 4, 4)`` to ``out``; -1 if all are proper frames (finite, last
    row (0, 0, 0, 1) within ``tol``, rotation orthonormal with det +1 within ``tol``:
    :func:`frame_fault`), else the index of the first that is not. Accepted rotations
    that are not orthonormal to rounding (``PROJECT_ABOVE``) are projected onto the
    nearest rotation (:func:`nearest_frame`); the last row is written exactly."""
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

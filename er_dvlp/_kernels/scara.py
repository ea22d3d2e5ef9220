"""Kernel of solver 19: both configurations of N targets of an RRTR SCARA.

One compiled function, :func:`solve`, serves one target (a batch of one) and batches,
writing each answer straight into the result arrays. The geometry comes in as one float
array built by ``er_dvlp.solvers.scara`` (layout: the ``P_*`` offsets below); the
solution and its rules are documented there and in docs/solvers.md.

Threaded batches run :func:`solve_range` (or, through the host, :func:`check_solve`)
on chunks of :data:`GRAIN` targets, one chunk per thread at a time
(``er_dvlp._kernels._parallel``); :func:`solve` runs on the calling thread.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._scalar import (
    BLOCK_SIG,
    CHECK_SIG,
    RANGE_SIG,
    SOLVER_SIG,
    atan2,
    range1,
    rank,
    sssa_cs,
    wrap1,
)
from .host import CHUNK, check_chunk

__all__ = ["CONFIGS", "DOFS", "GRAIN", "NP", "check_solve", "solve", "solve_range"]

P_AINV = 0      # A^-1, 3 x 4 row-major: base -> frame of axis 1 with z along the axes
P_CTIP = 12     # the wrist point in the TIP frame (3)
P_RTIP0 = 15    # TIP rotation at zero motion in A, 3 x 3 row-major
P_L1V = 24      # axis 1 -> axis 2 (2)
P_L2V = 26      # axis 2 -> wrist point (2)
P_L1 = 28
P_L2 = 29
P_DELTA = 30    # angle(L2v) - angle(L1v)
P_Z0 = 31       # height of the wrist point at zero motion
P_SIGN = 32     # each axis = sign * z (4)
P_REACH = 36    # reach tolerance [mm]
P_TILT = 37     # tilt tolerance [rad]
P_DIR = 38      # joint directions, offsets, DH bias, travel ranges, rotary flags (4 each)
P_OFF = 42
P_BIAS = 46
P_LO = 50
P_HI = 54
P_ROT = 58
NP = 62

#: The elbow rule of er_dvlp.solvers.opw (the same value: tested).
ELBOW_TOL = 1e-5
#: Configurations and joints of one answer.
CONFIGS = 2
DOFS = 4
#: Targets per chunk of a threaded batch (er_dvlp._kernels._parallel).
GRAIN = 4096



@numba.njit(BLOCK_SIG, cache=True)
def _block(T: np.ndarray, P: np.ndarray, d: int, i0: int, i1: int, q: np.ndarray,
           w: np.ndarray) -> None:
    """Both configurations of targets i0..i1-1 into q, w (target i read from T[i - d])."""
    a = P_AINV
    for i in range(i0, i1):
        t = T[i - d]
        # the target in frame A: rotation R, then the wrist point c
        R00 = P[a] * t[0, 0] + P[a + 1] * t[1, 0] + P[a + 2] * t[2, 0]
        R01 = P[a] * t[0, 1] + P[a + 1] * t[1, 1] + P[a + 2] * t[2, 1]
        R02 = P[a] * t[0, 2] + P[a + 1] * t[1, 2] + P[a + 2] * t[2, 2]
        R10 = P[a + 4] * t[0, 0] + P[a + 5] * t[1, 0] + P[a + 6] * t[2, 0]
        R11 = P[a + 4] * t[0, 1] + P[a + 5] * t[1, 1] + P[a + 6] * t[2, 1]
        R12 = P[a + 4] * t[0, 2] + P[a + 5] * t[1, 2] + P[a + 6] * t[2, 2]
        R20 = P[a + 8] * t[0, 0] + P[a + 9] * t[1, 0] + P[a + 10] * t[2, 0]
        R21 = P[a + 8] * t[0, 1] + P[a + 9] * t[1, 1] + P[a + 10] * t[2, 1]
        R22 = P[a + 8] * t[0, 2] + P[a + 9] * t[1, 2] + P[a + 10] * t[2, 2]
        p0 = P[a] * t[0, 3] + P[a + 1] * t[1, 3] + P[a + 2] * t[2, 3] + P[a + 3]
        p1 = P[a + 4] * t[0, 3] + P[a + 5] * t[1, 3] + P[a + 6] * t[2, 3] + P[a + 7]
        p2 = P[a + 8] * t[0, 3] + P[a + 9] * t[1, 3] + P[a + 10] * t[2, 3] + P[a + 11]
        k0, k1, k2 = P[P_CTIP], P[P_CTIP + 1], P[P_CTIP + 2]
        c0 = R00 * k0 + R01 * k1 + R02 * k2 + p0
        c1 = R10 * k0 + R11 * k1 + R12 * k2 + p1
        c2 = R20 * k0 + R21 * k1 + R22 * k2 + p2
        D = math.hypot(c0, c1)
        l1 = P[P_L1]
        l2 = P[P_L2]
        reach = P[P_REACH]
        gamma, _, sg = sssa_cs(D, l1, l2)
        acos_e = math.pi - gamma  # exterior elbow angle, precise when nearly flat
        unreach = D > l1 + l2 + reach or D < abs(l1 - l2) - reach
        singular = abs(sg) < ELBOW_TOL  # |sin(acos_e)|
        # orientation: the rest R R_tip0^T must be a turn about z
        g = P_RTIP0
        d00 = R00 * P[g] + R01 * P[g + 1] + R02 * P[g + 2]
        d10 = R10 * P[g] + R11 * P[g + 1] + R12 * P[g + 2]
        d02 = R00 * P[g + 6] + R01 * P[g + 7] + R02 * P[g + 8]
        d12 = R10 * P[g + 6] + R11 * P[g + 7] + R12 * P[g + 8]
        d22 = R20 * P[g + 6] + R21 * P[g + 7] + R22 * P[g + 8]
        if math.hypot(d02, d12) > P[P_TILT] or d22 < 0.0:  # tilted, or upside down
            unreach = True
        psi = atan2(d10, d00)
        ang_c = atan2(c1, c0)
        for k in range(2):
            phi = (acos_e if k == 0 else -acos_e) - P[P_DELTA]
            cp = math.cos(phi)
            sp = math.sin(phi)
            V0 = P[P_L1V] + cp * P[P_L2V] - sp * P[P_L2V + 1]
            V1 = P[P_L1V + 1] + sp * P[P_L2V] + cp * P[P_L2V + 1]
            rot1 = ang_c - atan2(V1, V0)
            inside = True
            for j in range(4):
                if j == 0:
                    mj = P[P_SIGN] * rot1
                elif j == 1:
                    mj = P[P_SIGN + 1] * phi
                elif j == 2:
                    mj = P[P_SIGN + 2] * (c2 - P[P_Z0])
                else:
                    mj = P[P_SIGN + 3] * (psi - rot1 - phi)
                v = P[P_DIR + j] * ((mj - P[P_BIAS + j]) + P[P_OFF + j])
                rotary = P[P_ROT + j] != 0.0
                if rotary:
                    v = wrap1(v)
                val, ok = range1(v, P[P_LO + j], P[P_HI + j], rotary)
                q[i, k, j] = val
                inside = inside and ok
            w[i, k] = rank(unreach, inside, singular)


@numba.njit(SOLVER_SIG, cache=True, nogil=True)
def solve(T: np.ndarray, P: np.ndarray, q: np.ndarray, w: np.ndarray) -> None:
    """``T (n, 4, 4)`` base -> TIP targets, ``P`` the geometry -> ``q (n, 2, 4)`` joint
    values, ``w (n, 2)`` warning codes, written into the caller's arrays (numpy
    allocates them: its large arrays start on huge pages, numba's would fault in page by
    page). One thread; :func:`solve_range` is the entry point of threaded batches."""
    n = T.shape[0]
    if q.shape[0] != n or q.shape[1] != 2 or q.shape[2] != 4 or w.shape[0] != n \
            or w.shape[1] != 2:
        raise ValueError("scara.solve: q must be (n, 2, 4) and w (n, 2)")
    _block(T, P, 0, 0, n, q, w)


@numba.njit(RANGE_SIG, cache=True, nogil=True)
def solve_range(T: np.ndarray, P: np.ndarray, q: np.ndarray, w: np.ndarray, i0: int,
                i1: int) -> int:
    """:func:`solve` of targets ``i0 .. i1 - 1`` only (one chunk of a threaded batch,
    shapes checked by the caller); -1."""
    _block(T, P, 0, i0, i1, q, w)
    return -1


@numba.njit(CHECK_SIG, cache=True, nogil=True)
def check_solve(A: np.ndarray, tol: float, P: np.ndarray, q: np.ndarray, w: np.ndarray,
                i0: int, i1: int) -> int:
    """The host's check of targets ``A[i0:i1]`` (``er_dvlp._kernels.host.check_targets``:
    refused, or re-orthonormalised into a frame the solver sees) and :func:`solve` of
    each accepted one, in chunks of ``host.CHUNK`` (``host.check_chunk``); the index of
    the first refused target (its and later answers unwritten), or -1."""
    buf = np.empty((CHUNK, 4, 4))
    for c0 in range(i0, i1, CHUNK):
        c1 = min(c0 + CHUNK, i1)
        bad, projected = check_chunk(A, tol, c0, c1, buf)
        end = c1 if bad < 0 else bad
        # all orthonormal to rounding: solved from A itself, else from the checked copies
        src, d = (A, 0) if projected == 0 else (buf, c0)
        _block(src, P, d, c0, end, q, w)  # one call site: compiled once
        if bad >= 0:
            return bad
    return -1

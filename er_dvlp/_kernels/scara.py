"""Kernel of solver 19: both configurations of N targets of an RRTR SCARA.

One compiled function, :func:`solve`, serves one target (a batch of one) and batches,
writing each answer straight into the result arrays. The geometry comes in as one float
array built by ``er_dvlp.solvers.scara`` (layout: the ``P_*`` offsets below); the
solution and its rules are documented there and in docs/solvers.md. Batches of at least
:data:`PARALLEL_MIN` targets run on numba's threads.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from ._scalar import SOLVER_SIG, atan2, range1, rank, sssa_cs, wrap1

__all__ = ["CONFIGS", "DOFS", "NP", "PARALLEL_MIN", "solve"]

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
PARALLEL_MIN = 512
BLOCK = 128


@numba.njit(cache=True)
def _block(T: np.ndarray, P: np.ndarray, i0: int, i1: int, q: np.ndarray,
           w: np.ndarray) -> None:
    """Both configurations of targets i0..i1-1 into q, w."""
    a = P_AINV
    for i in range(i0, i1):
        t = T[i]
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


@numba.njit(SOLVER_SIG, cache=True, parallel=True)
def solve(T: np.ndarray, P: np.ndarray, q: np.ndarray, w: np.ndarray) -> None:
    """``T (n, 4, 4)`` base -> TIP targets, ``P`` the geometry -> ``q (n, 2, 4)`` joint
    values [rad, mm], ``w (n, 2)`` warning codes, written into the caller's arrays."""
    n = T.shape[0]
    if q.shape[0] != n or q.shape[1] != 2 or q.shape[2] != 4 or w.shape[0] != n \
            or w.shape[1] != 2:
        raise ValueError("scara.solve: q must be (n, 2, 4) and w (n, 2)")
    if n < PARALLEL_MIN:
        _block(T, P, 0, n, q, w)
    else:
        blocks = (n + BLOCK - 1) // BLOCK
        for k in prange(blocks):
            _block(T, P, k * BLOCK, min(n, (k + 1) * BLOCK), q, w)

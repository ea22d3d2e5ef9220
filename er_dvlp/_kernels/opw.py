"""Kernel of solvers 17 and 15: all 8 configurations of N targets of an OPW arm.

One compiled function, :func:`solve`, serves one target (a batch of one) and batches; it
writes each answer straight into the result arrays (no temporaries: the memory of a call
is its result). The geometry comes in as one float array built by
``er_dvlp.solvers.opw`` (the layout is the ``P_*`` offsets below); the solution and its
rules are documented there and in docs/solvers.md.

Batches of at least :data:`PARALLEL_MIN` targets run on numba's threads (``prange``;
``NUMBA_NUM_THREADS`` sets how many), smaller ones on the calling thread.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import float64, int64, prange, types

from ._scalar import GIMBAL_EPS, range1, sssa1, wrap1

__all__ = ["NP", "PARALLEL_MIN", "solve"]

# --- layout of the parameter array P -------------------------------------------------
P_AINV = 0      # A^-1, 3 x 4, row-major: base -> frame A of axis 1
P_CTIP = 12     # wrist centre in the TIP frame (3)
P_K = 15        # (C M_tip)^T, 3 x 3 row-major: B = R_t K
P_C = 24        # wrist change of basis C, 3 x 3 row-major
P_P2 = 33       # axis 2 in the arm plane (z, e)
P_L2V = 35      # axis 2 -> axis 3 (2)
P_L3V = 37      # axis 3 -> wrist centre (2)
P_L2 = 39
P_L3 = 40
P_E0 = 41       # e at zero motion, horizontal (2)
P_DELTA = 43    # angle(L3v) - angle(L2v)
P_ALPHA = 44
P_B = 45
P_S2 = 46
P_S3 = 47
P_S6 = 48
P_ZYZ = 49      # 1.0: wrist ZYZ, 0.0: ZYX
P_SING = 50     # shoulder singularity distance [mm]
P_REACH = 51    # reach tolerance [mm]
P_R0 = 52       # rotation of the base frame, 3 x 3 row-major
P_CHAIN = 61    # joints 1..3: axis (0, 1, 2), then the constant rotation, 3 x 3 row-major
P_DIR = 91      # joint directions (6)
P_OFF = 97      # joint offsets (6)
P_BIAS = 103    # DH theta of each joint (6)
P_LO = 109      # travel ranges (6 + 6)
P_HI = 115
NP = 121        # length of P

SINGULAR_TOL = 1e-6
ELBOW_TOL = 1e-5
OK, UNREACH, SINGULAR, SWE_EXCEED = 0, 1, 2, 3
PARALLEL_MIN = 256
BLOCK = 64


@numba.njit(cache=True)
def _block(T: np.ndarray, P: np.ndarray, i0: int, i1: int, q: np.ndarray,
           w: np.ndarray) -> None:
    """The 8 configurations of targets i0..i1-1 into q, w (scratch allocated once)."""
    B = np.empty((3, 3))
    R = np.empty((3, 3))
    tmp = np.empty((3, 3))
    Y = np.empty((3, 3))
    qq = np.empty(6)
    qf = np.empty(6)
    m = np.empty(6)
    for i in range(i0, i1):
        _one(T, P, i, q, w, B, R, tmp, Y, qq, qf, m)


@numba.njit(cache=True)
def _one(T: np.ndarray, P: np.ndarray, i: int, q: np.ndarray, w: np.ndarray, B: np.ndarray,
         R: np.ndarray, tmp: np.ndarray, Y: np.ndarray, qq: np.ndarray, qf: np.ndarray,
         m: np.ndarray) -> None:
    """The 8 configurations of target i into q[i], w[i]."""
    t = T[i]
    # wrist centre in the base frame, then in frame A
    c0 = P[P_CTIP]
    c1 = P[P_CTIP + 1]
    c2 = P[P_CTIP + 2]
    wb0 = t[0, 0] * c0 + t[0, 1] * c1 + t[0, 2] * c2 + t[0, 3]
    wb1 = t[1, 0] * c0 + t[1, 1] * c1 + t[1, 2] * c2 + t[1, 3]
    wb2 = t[2, 0] * c0 + t[2, 1] * c1 + t[2, 2] * c2 + t[2, 3]
    a = P_AINV
    cx0 = P[a] * wb0 + P[a + 1] * wb1 + P[a + 2] * wb2 + P[a + 3]
    cy0 = P[a + 4] * wb0 + P[a + 5] * wb1 + P[a + 6] * wb2 + P[a + 7]
    cz0 = P[a + 8] * wb0 + P[a + 9] * wb1 + P[a + 10] * wb2 + P[a + 11]
    b = P[P_B]
    reach = P[P_REACH]
    zyz = P[P_ZYZ] != 0.0
    s6 = P[P_S6]
    l2 = P[P_L2]
    l3 = P[P_L3]

    # B = R_t K (base coordinates)
    for r in range(3):
        for j in range(3):
            B[r, j] = (t[r, 0] * P[P_K + j] + t[r, 1] * P[P_K + 3 + j]
                       + t[r, 2] * P[P_K + 6 + j])

    # axis 1: shoulder front (+kappa) / back (-kappa)
    rr = math.hypot(cx0, cy0)
    psi = math.atan2(cy0, cx0)
    if rr > 0.0:
        ratio = b / rr
    elif b > 0.0:
        ratio = math.inf
    elif b < 0.0:
        ratio = -math.inf
    else:
        ratio = 0.0
    kappa = math.acos(min(max(ratio, -1.0), 1.0))
    shoulder_unreach = rr < abs(b) - reach
    shoulder_singular = math.sqrt(max(rr * rr - b * b, 0.0)) < P[P_SING]

    for s in range(2):
        side = 1.0 if s == 0 else -1.0
        m1 = psi - P[P_ALPHA] + side * kappa
        cs = math.cos(m1)
        sn = math.sin(m1)
        cx = cs * cx0 + sn * cy0
        cy = -sn * cx0 + cs * cy0
        d0 = cz0 - P[P_P2]
        d1 = (cx * P[P_E0] + cy * P[P_E0 + 1]) - P[P_P2 + 1]
        D = math.hypot(d0, d1)
        elbow_unreach = D > l2 + l3 + reach or D < abs(l2 - l3) - reach
        acos_e = math.pi - sssa1(D, l2, l3)
        elbow_singular = abs(math.sin(acos_e)) < ELBOW_TOL
        ang_d = math.atan2(d1, d0)
        for e in range(2):
            up = 1.0 if e == 0 else -1.0
            phi = side * up * acos_e - P[P_DELTA]
            cp = math.cos(phi)
            sp = math.sin(phi)
            V0 = P[P_L2V] + cp * P[P_L3V] - sp * P[P_L3V + 1]
            V1 = P[P_L2V + 1] + sp * P[P_L3V] + cp * P[P_L3V + 1]
            m2 = P[P_S2] * (ang_d - math.atan2(V1, V0))
            m3 = P[P_S3] * phi
            # rotation after axis 3: the chain of the first three joints
            for r in range(3):
                for j in range(3):
                    R[r, j] = P[P_R0 + 3 * r + j]
            for k in range(3):
                mk = m1 if k == 0 else (m2 if k == 1 else m3)
                base = P_CHAIN + 10 * k
                ax = int(P[base])
                u = (ax + 1) % 3
                v = (ax + 2) % 3
                ck = math.cos(mk)
                sk = math.sin(mk)
                for r in range(3):
                    ru = R[r, u]
                    rv = R[r, v]
                    R[r, u] = ck * ru + sk * rv
                    R[r, v] = ck * rv - sk * ru
                for r in range(3):
                    for j in range(3):
                        tmp[r, j] = (P[base + 1 + 3 * j] * R[r, 0] + P[base + 2 + 3 * j] * R[r, 1]
                                     + P[base + 3 + 3 * j] * R[r, 2])
                for r in range(3):
                    for j in range(3):
                        R[r, j] = tmp[r, j]
            # Y = G^T B with G = R C^T: Y[i, j] = sum_k (C R^T)[i, k] B[k, j]
            for r in range(3):
                for j in range(3):
                    tmp[r, j] = (P[P_C + 3 * r] * R[j, 0] + P[P_C + 3 * r + 1] * R[j, 1]
                                 + P[P_C + 3 * r + 2] * R[j, 2])  # G^T = C R^T
            for r in range(3):
                for j in range(3):
                    Y[r, j] = tmp[r, 0] * B[0, j] + tmp[r, 1] * B[1, j] + tmp[r, 2] * B[2, j]
            if zyz:
                sb = math.hypot(Y[0, 2], Y[1, 2])
                m5 = math.atan2(sb, Y[2, 2])
                m4 = math.atan2(Y[1, 2], Y[0, 2])
                m6 = math.atan2(Y[2, 1], -Y[2, 0])
            else:
                sb = math.hypot(Y[0, 0], Y[1, 0])
                m5 = math.atan2(-Y[2, 0], sb)
                m4 = math.atan2(Y[1, 0], Y[0, 0])
                m6 = math.atan2(Y[2, 1], Y[2, 2])
            if sb < SINGULAR_TOL:
                # next to gimbal lock m4 and m6 alone are noisy: keep m6 (0 in lock) and
                # take m4 from what is left once m5 and m6 are undone (frame_to_vec_idx)
                if sb < GIMBAL_EPS:
                    m6 = 0.0
                cb = math.cos(m5)
                sbb = math.sin(m5)
                cc = math.cos(m6)
                sc = math.sin(m6)
                if zyz:  # row 0 of Ry(m5) Rz(m6)
                    r0, r1, r2 = cb * cc, -cb * sc, sbb
                else:  # row 0 of Ry(m5) Rx(m6)
                    r0, r1, r2 = cb, sbb * sc, sbb * cc
                m4 = math.atan2(Y[1, 0] * r0 + Y[1, 1] * r1 + Y[1, 2] * r2,
                                Y[0, 0] * r0 + Y[0, 1] * r1 + Y[0, 2] * r2)
            m6 = s6 * m6
            if zyz:
                wrist_singular = abs(math.sin(m5)) < SINGULAR_TOL
                f5 = -m5
            else:
                wrist_singular = abs(math.cos(m5)) < SINGULAR_TOL
                f5 = math.pi - m5
            f4 = m4 + math.pi
            f6 = m6 + math.pi * s6
            m[0] = m1
            m[1] = m2
            m[2] = m3
            for wr in range(2):
                if wr == 0:
                    m[3], m[4], m[5] = m4, m5, m6
                    out = qq
                else:
                    m[3], m[4], m[5] = f4, f5, f6
                    out = qf
                for j in range(6):
                    out[j] = P[P_DIR + j] * ((m[j] - P[P_BIAS + j]) + P[P_OFF + j])
            unreach = shoulder_unreach or elbow_unreach
            singular = shoulder_singular or elbow_singular or wrist_singular
            swap = math.sin(qq[4]) < 0.0  # wrist bit 0 = no flip: sin(q5) >= 0
            k0 = 4 * s + 2 * e
            for wr in range(2):
                src = qq if (wr == 0) != swap else qf
                inside = True
                for j in range(6):
                    val, ok = range1(wrap1(src[j]), P[P_LO + j], P[P_HI + j], True)
                    q[i, k0 + wr, j] = val
                    inside = inside and ok
                if unreach:
                    w[i, k0 + wr] = UNREACH
                elif not inside:
                    w[i, k0 + wr] = SWE_EXCEED
                elif singular:
                    w[i, k0 + wr] = SINGULAR
                else:
                    w[i, k0 + wr] = OK


# targets in any layout, read-only or not; the parameters read-only
_SIG = types.Tuple((float64[:, :, ::1], int64[:, ::1]))(
    types.Array(float64, 3, "A", readonly=True), types.Array(float64, 1, "C", readonly=True))


@numba.njit(_SIG, cache=True, parallel=True)
def solve(T: np.ndarray, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``T (n, 4, 4)`` base -> TIP targets, ``P`` the geometry -> ``q (n, 8, 6)`` joint
    values [rad], ``w (n, 8)`` warning codes."""
    n = T.shape[0]
    q = np.empty((n, 8, 6))
    w = np.empty((n, 8), dtype=np.int64)
    if n < PARALLEL_MIN:
        _block(T, P, 0, n, q, w)
    else:
        blocks = (n + BLOCK - 1) // BLOCK
        for k in prange(blocks):
            _block(T, P, k * BLOCK, min(n, (k + 1) * BLOCK), q, w)
    return q, w

"""Kernel of solvers 17 and 15: all 8 configurations of N targets of an OPW arm.

One compiled function, :func:`solve`, serves one target (a batch of one) and batches; it
writes each answer straight into the result arrays (no temporaries: the memory of a call
is its result). The geometry comes in as one float array built by
``er_dvlp.solvers.opw`` (the layout is the ``P_*`` offsets below); the solution and its
rules are documented there and in docs/solvers.md.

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
    GIMBAL_EPS,
    RANGE_EPS,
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

# --- layout of the parameter array P -------------------------------------------------
P_AINV = 0      # A^-1, 3 x 4, row-major: base -> frame A of axis 1
P_CTIP = 12     # wrist centre in the TIP frame (3)
P_K = 15        # (C M_tip)^T, 3 x 3 row-major: B = R_t K
P_C = 24        # wrist change of basis C, 3 x 3 row-major (read through P_C3)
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
P_R0T = 52      # R0^T, R0 the rotation of the base frame, 3 x 3 row-major
P_AX = 61       # local axes (0 x, 1 y, 2 z) of the motions of axes 1..3 (3)
P_POST1T = 64   # Post1^T, Post2^T: the constant rotations after axes 1 and 2, transposed
P_POST2T = 73
P_C3 = 82       # C Post3^T
P_DIR = 91      # joint directions (6)
P_OFF = 97      # joint offsets (6)
P_BIAS = 103    # DH theta of each joint (6)
P_LO = 109      # travel ranges (6 + 6)
P_HI = 115
P_CDELTA = 121  # cos and sin of P_DELTA
P_SDELTA = 122
P_CALPHA = 123  # cos and sin of P_ALPHA
P_SALPHA = 124
P_Q5PLAIN = 125  # 1.0: joint 5 has no offset and no DH bias (q5 = direction * m5)
NP = 126        # length of P

#: The Singular rules of er_dvlp.solvers.opw (the same values: tested).
SINGULAR_TOL = 1e-6
ELBOW_TOL = 1e-5
#: Configurations and joints of one answer.
CONFIGS = 8
DOFS = 6
#: Targets per chunk of a threaded batch (er_dvlp._kernels._parallel).
GRAIN = 4096



# 3 x 3 matrices as 9-tuples, row-major: they stay in registers


@numba.njit(cache=True)
def _mat(P: np.ndarray, at: int) -> tuple[float, ...]:
    """The 3 x 3 matrix stored row-major in P[at:at + 9]."""
    return (P[at], P[at + 1], P[at + 2], P[at + 3], P[at + 4], P[at + 5], P[at + 6],
            P[at + 7], P[at + 8])


@numba.njit(cache=True)
def _mul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, ...]:
    """The product a b."""
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8], a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
            a[3] * b[1] + a[4] * b[4] + a[5] * b[7], a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@numba.njit(cache=True, inline="always")
def _ye(A: tuple[float, ...], B: tuple[float, ...], r: int, c: int) -> float:
    """Entry (r, c) of the product A B."""
    return A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c]


@numba.njit(cache=True)
def _turn(M: tuple[float, ...], ax: int, c: float, s: float) -> tuple[float, ...]:
    """``Rot(ax, angle)^T M`` for the cosine c and sine s of the angle: with u, v the
    axes after ax (cyclic), row u becomes c M_u + s M_v and row v c M_v - s M_u."""
    if ax == 0:
        return (M[0], M[1], M[2],
                c * M[3] + s * M[6], c * M[4] + s * M[7], c * M[5] + s * M[8],
                c * M[6] - s * M[3], c * M[7] - s * M[4], c * M[8] - s * M[5])
    if ax == 1:
        return (c * M[0] - s * M[6], c * M[1] - s * M[7], c * M[2] - s * M[8],
                M[3], M[4], M[5],
                c * M[6] + s * M[0], c * M[7] + s * M[1], c * M[8] + s * M[2])
    return (c * M[0] + s * M[3], c * M[1] + s * M[4], c * M[2] + s * M[5],
            c * M[3] - s * M[0], c * M[4] - s * M[1], c * M[5] - s * M[2],
            M[6], M[7], M[8])


@numba.njit(cache=True, error_model="numpy")
def _one(T: np.ndarray, P: np.ndarray, t: int, i: int, q: np.ndarray,
         w: np.ndarray) -> None:
    """The 8 configurations of target i into q[i], w[i].

    The wrist rotation is ``Y = C R3^T R_t K`` with ``R3`` the rotation after axis 3,
    ``R3 = R0 Rot1(m1) Post1 Rot2(m2) Post2 Rot3(m3) Post3``, evaluated from the right:
    ``X = R0^T R_t K`` once, ``X1 = Post1^T Rot1^T X`` per shoulder, then
    ``Y = (C Post3^T) Rot3^T Post2^T Rot2^T X1`` per elbow.
    """
    # wrist centre in the base frame, then in frame A
    c0 = P[P_CTIP]
    c1 = P[P_CTIP + 1]
    c2 = P[P_CTIP + 2]
    wb0 = T[t, 0, 0] * c0 + T[t, 0, 1] * c1 + T[t, 0, 2] * c2 + T[t, 0, 3]
    wb1 = T[t, 1, 0] * c0 + T[t, 1, 1] * c1 + T[t, 1, 2] * c2 + T[t, 1, 3]
    wb2 = T[t, 2, 0] * c0 + T[t, 2, 1] * c1 + T[t, 2, 2] * c2 + T[t, 2, 3]
    a = P_AINV
    cx0 = P[a] * wb0 + P[a + 1] * wb1 + P[a + 2] * wb2 + P[a + 3]
    cy0 = P[a + 4] * wb0 + P[a + 5] * wb1 + P[a + 6] * wb2 + P[a + 7]
    cz0 = P[a + 8] * wb0 + P[a + 9] * wb1 + P[a + 10] * wb2 + P[a + 11]
    b = P[P_B]
    reach = P[P_REACH]
    zyz = P[P_ZYZ] != 0.0
    s2 = P[P_S2]
    s3 = P[P_S3]
    s6 = P[P_S6]
    l2 = P[P_L2]
    l3 = P[P_L3]
    ax1 = int(P[P_AX])
    ax2 = int(P[P_AX + 1])
    ax3 = int(P[P_AX + 2])
    Rt = (T[t, 0, 0], T[t, 0, 1], T[t, 0, 2], T[t, 1, 0], T[t, 1, 1], T[t, 1, 2],
          T[t, 2, 0], T[t, 2, 1], T[t, 2, 2])
    X = _mul(_mat(P, P_R0T), _mul(Rt, _mat(P, P_K)))
    post1t = _mat(P, P_POST1T)
    post2t = _mat(P, P_POST2T)
    c3m = _mat(P, P_C3)

    # axis 1: shoulder front (+kappa) / back (-kappa); cos and sin of psi - alpha and of
    # kappa from the wrist centre's coordinates (no trigonometry per shoulder)
    # hypot, not sqrt(x*x + y*y): coordinates of 1e-193 square to 0, and cos/sin of psi
    # then said psi = 0 while atan2 said -90 deg (a wrist solved for another q1)
    rr = math.hypot(cx0, cy0)
    psi = atan2(cy0, cx0)
    if rr > 0.0:
        ratio = b / rr
        cpsi = cx0 / rr
        spsi = cy0 / rr
    else:
        ratio = math.inf if b > 0.0 else (-math.inf if b < 0.0 else 0.0)
        psi = 0.0  # atan2(0, 0) = 0
        cpsi = 1.0
        spsi = 0.0
    ck = min(max(ratio, -1.0), 1.0)
    kappa = math.acos(ck)
    shoulder_unreach = rr < abs(b) - reach
    off_plane = math.sqrt(max(rr * rr - b * b, 0.0))
    shoulder_singular = off_plane < P[P_SING]
    # off_plane / rr is the precise sine near rr = |b|; where rr * rr underflows (a wrist
    # centre 1e-193 off axis 1) it is 0/rr: the identity instead (0 or 1 for rr = b = 0)
    sk = off_plane / rr if rr > abs(b) and off_plane > 0.0 else \
        math.sqrt(max(1.0 - ck * ck, 0.0))
    cpa = cpsi * P[P_CALPHA] + spsi * P[P_SALPHA]  # cos(psi - alpha)
    spa = spsi * P[P_CALPHA] - cpsi * P[P_SALPHA]  # sin(psi - alpha)
    q5_plain = P[P_Q5PLAIN] != 0.0

    for s in range(2):
        side = 1.0 if s == 0 else -1.0
        m1 = psi - P[P_ALPHA] + side * kappa
        cs = cpa * ck - side * spa * sk
        sn = spa * ck + side * cpa * sk
        cx = cs * cx0 + sn * cy0
        cy = -sn * cx0 + cs * cy0
        d0 = cz0 - P[P_P2]
        d1 = (cx * P[P_E0] + cy * P[P_E0 + 1]) - P[P_P2 + 1]
        D = math.sqrt(d0 * d0 + d1 * d1)
        elbow_unreach = D > l2 + l3 + reach or D < abs(l2 - l3) - reach
        # exterior elbow angle acos_e = pi - gamma, precise when nearly flat
        gamma, cg, sg = sssa_cs(D, l2, l3)
        acos_e = math.pi - gamma
        elbow_singular = abs(sg) < ELBOW_TOL  # |sin(acos_e)|
        X1 = _mul(post1t, _turn(X, ax1, cs, sn))
        for e in range(2):
            up = 1.0 if e == 0 else -1.0
            sigma = side * up
            phi = sigma * acos_e - P[P_DELTA]
            # cos, sin of phi: cos(acos_e) = -cg, sin(acos_e) = sg
            cp = -cg * P[P_CDELTA] + sigma * sg * P[P_SDELTA]
            sp = sigma * sg * P[P_CDELTA] + cg * P[P_SDELTA]
            V0 = P[P_L2V] + cp * P[P_L3V] - sp * P[P_L3V + 1]
            V1 = P[P_L2V + 1] + sp * P[P_L3V] + cp * P[P_L3V + 1]
            # m2 = angle(d) - angle(V): one atan2 of their cross and dot products, which
            # also give its cosine and sine
            dot = d0 * V0 + d1 * V1
            cross = d1 * V0 - d0 * V1
            m2 = s2 * atan2(cross, dot)
            m3 = s3 * phi
            nv = D * math.sqrt(V0 * V0 + V1 * V1)
            if nv > 0.0:
                c_2 = dot / nv
                s_2 = s2 * (cross / nv)
            else:
                c_2 = 1.0  # atan2(0, 0) = 0
                s_2 = 0.0
            Z = _turn(_mul(post2t, _turn(X1, ax2, c_2, s_2)), ax3, cp, s3 * sp)
            # Y = c3m Z, only the entries the angles need (all of rows 0, 1 next to lock)
            y6 = _ye(c3m, Z, 2, 0)
            y7 = _ye(c3m, Z, 2, 1)
            if zyz:
                y2 = _ye(c3m, Z, 0, 2)
                y5 = _ye(c3m, Z, 1, 2)
                y8 = _ye(c3m, Z, 2, 2)
                sb = math.sqrt(y2 * y2 + y5 * y5)
                m5 = atan2(sb, y8)
                m4 = atan2(y5, y2)
                m6 = atan2(y7, -y6)
            else:
                y0 = _ye(c3m, Z, 0, 0)
                y3 = _ye(c3m, Z, 1, 0)
                y8 = _ye(c3m, Z, 2, 2)
                sb = math.sqrt(y0 * y0 + y3 * y3)
                m5 = atan2(-y6, sb)
                m4 = atan2(y3, y0)
                m6 = atan2(y7, y8)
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
                Y = _mul(c3m, Z)
                m4 = atan2(Y[3] * r0 + Y[4] * r1 + Y[5] * r2,
                           Y[0] * r0 + Y[1] * r1 + Y[2] * r2)
            m6 = s6 * m6
            # |sin q5| (ZYZ) or |cos q5| (ZYX) below SINGULAR_TOL: sb is that value
            wrist_singular = sb < SINGULAR_TOL
            f5 = -m5 if zyz else math.pi - m5
            # the arm's joints are the same in both wrist configurations: once
            a0, ok0 = _rw(wrap1(_joint(P, 0, m1)), P[P_LO], P[P_HI])
            a1, ok1 = _rw(wrap1(_joint(P, 1, m2)), P[P_LO + 1], P[P_HI + 1])
            a2, ok2 = _rw(wrap1(_joint(P, 2, m3)), P[P_LO + 2], P[P_HI + 2])
            arm_inside = ok0 & ok1 & ok2
            j5 = _joint(P, 4, m5)
            unreach = shoulder_unreach or elbow_unreach
            singular = shoulder_singular or elbow_singular or wrist_singular
            # wrist bit 0 = no flip: sin(q5) >= 0
            k_nf = 4 * s + 2 * e
            k_f = k_nf + 1
            # sin(dir * m5) < 0 exactly when dir * m5 < 0: m5 lies in [0, pi] (ZYZ) or
            # [-pi/2, pi/2] (ZYX)
            flip = j5 < 0.0 if q5_plain else math.sin(j5) < 0.0
            if flip:
                k_nf, k_f = k_f, k_nf
            _put(P, q, w, i, k_nf, a0, a1, a2, _joint(P, 3, m4), j5, _joint(P, 5, m6),
                 arm_inside, unreach, singular)
            _put(P, q, w, i, k_f, a0, a1, a2, _joint(P, 3, m4 + math.pi),
                 _joint(P, 4, f5), _joint(P, 5, m6 + math.pi * s6), arm_inside, unreach,
                 singular)


@numba.njit(cache=True, inline="always")
def _joint(P: np.ndarray, j: int, mj: float) -> float:
    """Joint value of motion value mj: ``q = direction * (m - bias + offset)``."""
    return P[P_DIR + j] * ((mj - P[P_BIAS + j]) + P[P_OFF + j])


@numba.njit(cache=True, inline="always")
def _rw(v: float, lo: float, hi: float) -> tuple[float, bool]:
    """``range1(v, lo, hi, True)`` of a wrapped value v in [-pi, pi): no +-360 deg
    alternative can lie inside a range within (-pi, pi), which most are."""
    if v >= lo - RANGE_EPS and v <= hi + RANGE_EPS:
        return v, True
    if lo - RANGE_EPS > -math.pi and hi + RANGE_EPS < math.pi:
        return v, False
    return range1(v, lo, hi, True)


@numba.njit(cache=True, inline="always")
def _put(P: np.ndarray, q: np.ndarray, w: np.ndarray, i: int, k: int, a0: float, a1: float,
         a2: float, v3: float, v4: float, v5: float, arm_inside: bool, unreach: bool,
         singular: bool) -> None:
    """Configuration k of target i: the arm's joints a0..a2 (wrapped and in range
    already), the wrist's joints v3..v5 wrapped and in range, and its warning."""
    q[i, k, 0] = a0
    q[i, k, 1] = a1
    q[i, k, 2] = a2
    j3, ok3 = _rw(wrap1(v3), P[P_LO + 3], P[P_HI + 3])
    j4, ok4 = _rw(wrap1(v4), P[P_LO + 4], P[P_HI + 4])
    j5, ok5 = _rw(wrap1(v5), P[P_LO + 5], P[P_HI + 5])
    q[i, k, 3] = j3
    q[i, k, 4] = j4
    q[i, k, 5] = j5
    w[i, k] = rank(unreach, arm_inside & ok3 & ok4 & ok5, singular)


@numba.njit(BLOCK_SIG, cache=True, error_model="numpy")
def _block(T: np.ndarray, P: np.ndarray, d: int, i0: int, i1: int, q: np.ndarray,
           w: np.ndarray) -> None:
    """The 8 configurations of targets i0..i1-1 into q, w (target i read from T[i - d])."""
    for i in range(i0, i1):
        _one(T, P, i - d, i, q, w)


@numba.njit(SOLVER_SIG, cache=True, nogil=True)
def solve(T: np.ndarray, P: np.ndarray, q: np.ndarray, w: np.ndarray) -> None:
    """``T (n, 4, 4)`` base -> TIP targets, ``P`` the geometry -> ``q (n, 8, 6)`` joint
    values, ``w (n, 8)`` warning codes, written into the caller's arrays (numpy
    allocates them: its large arrays start on huge pages, numba's would fault in page by
    page). One thread; :func:`solve_range` is the entry point of threaded batches."""
    n = T.shape[0]
    if q.shape[0] != n or q.shape[1] != 8 or q.shape[2] != 6 or w.shape[0] != n \
            or w.shape[1] != 8:
        raise ValueError("opw.solve: q must be (n, 8, 6) and w (n, 8)")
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

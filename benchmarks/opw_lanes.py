"""An experiment, not the SDK's kernel: benchmarks/opw_ref.c's vectorised block
(``opw_simd``, KR 125/2 layout) written in numba, to see whether numba puts 17's math in
SIMD lanes the way gcc does. The block runs in three stages with the targets innermost
(per target, per shoulder, per configuration; scratch arrays between them), the
parameters as a tuple. ``bench.py simd`` times it beside the C and the kernel; its
answers are the C's (fast-math, ~1e-10 rad from the kernel), not the kernel's 1e-12.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from er_dvlp._kernels import _scalar
from er_dvlp._kernels import opw as K  # noqa: N812  (the kernel's P_* offsets)

G = _scalar._G
B = 64
PI = math.pi
TWO_PI = 2.0 * math.pi
FM = True


# P and the flags as tuples inside the block: loads from arrays that LLVM cannot prove
# apart from the stores into Qs, Ws and the scratch (numba passes no "noalias") would
# need run-time overlap checks for every one of them
_src = "def _ptuple(P):\n    return (" + ", ".join(f"P[{i}]" for i in range(K.NP)) + ")\n"
_ns: dict = {}
exec(_src, _ns)  # the 126-tuple written out
_ptuple = numba.njit(inline="always")(_ns["_ptuple"])


@numba.njit(fastmath=FM, inline="always")
def _atan2(y, x):
    ax = abs(x)
    ay = abs(y)
    swap = ay > ax
    num = ax if swap else ay
    den = ay if swap else ax
    mid = num > 0.41421356237309503 * den
    nn = num - den if mid else num
    dd = num + den if mid else den
    dd = dd if dd > 0.0 else 1.0
    u = nn / dd
    s = u * u
    s2 = s * s
    s4 = s2 * s2
    q0 = (G[0] + G[1] * s) + (G[2] + G[3] * s) * s2
    q1 = (G[4] + G[5] * s) + (G[6] + G[7] * s) * s2
    q2 = (G[8] + G[9] * s) + G[10] * s2
    r = u + u * (s * (q0 + (q1 + q2 * s4) * s4))
    r = r + (0.7853981633974483 if mid else 0.0)
    r = 1.5707963267948966 - r if swap else r
    r = PI - r if x < 0.0 else r
    return math.copysign(r, y)


@numba.njit(fastmath=FM, inline="always")
def _f(c):
    return 1.0 if c else 0.0


@numba.njit(fastmath=FM, inline="always")
def _wrap(x):
    return x - TWO_PI * math.floor((x + PI) * (0.5 / PI))


@numba.njit(fastmath=FM, inline="always")
def _rw(v, lo, hi, wide):
    eps = 1e-9
    inside = _f(v >= lo - eps) * _f(v <= hi + eps)
    d = v - lo
    alt = lo + (d - TWO_PI * math.floor(d * (1.0 / TWO_PI)))
    alt = alt - TWO_PI if alt - TWO_PI >= lo - eps else alt
    altin = wide * _f(alt <= hi + eps)
    val = v if inside != 0.0 else (alt if altin != 0.0 else v)
    return val, max(inside, altin)


@numba.njit(fastmath=FM, inline="always")
def _rwj(P, j, v, wide):
    return _rw(_wrap(v), P[K.P_LO + j], P[K.P_HI + j], wide[j])


@numba.njit(fastmath=FM, inline="always")
def _rank(unreach, inside, singular):
    if unreach != 0.0:
        return 1.0
    return 3.0 if inside == 0.0 else (2.0 if singular != 0.0 else 0.0)


@numba.njit(fastmath=FM, inline="always")
def _joint(P, j, m):
    return P[K.P_DIR + j] * ((m - P[K.P_BIAS + j]) + P[K.P_OFF + j])


@numba.njit(fastmath=FM, inline="always")
def _mul(a, b):
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8], a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
            a[3] * b[1] + a[4] * b[4] + a[5] * b[7], a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@numba.njit(fastmath=FM, inline="always")
def _mat(P, at):
    return (P[at], P[at + 1], P[at + 2], P[at + 3], P[at + 4], P[at + 5], P[at + 6],
            P[at + 7], P[at + 8])


@numba.njit(fastmath=FM, inline="always")
def _turn_z(M, c, s):
    return (c * M[0] + s * M[3], c * M[1] + s * M[4], c * M[2] + s * M[5],
            c * M[3] - s * M[0], c * M[4] - s * M[1], c * M[5] - s * M[2], M[6], M[7], M[8])


@numba.njit(fastmath=FM, inline="always")
def _turn_y(M, c, s):
    return (c * M[0] - s * M[6], c * M[1] - s * M[7], c * M[2] - s * M[8], M[3], M[4], M[5],
            c * M[6] + s * M[0], c * M[7] + s * M[1], c * M[8] + s * M[2])


@numba.njit(fastmath=FM, error_model="numpy")
def _lanes(Ts, Pa, Qs, Ws, widea, A, Bs):
    """One block in stages, targets innermost: A the per-target values, Bs those of
    each shoulder (scratch, structure-of-arrays)."""
    P = _ptuple(Pa)
    wide = (widea[0], widea[1], widea[2], widea[3], widea[4], widea[5])
    nb = Ts.shape[1]
    b = P[K.P_B]
    reach = P[K.P_REACH]
    s2 = P[K.P_S2]
    s3 = P[K.P_S3]
    s6 = P[K.P_S6]
    l2 = P[K.P_L2]
    l3 = P[K.P_L3]
    R0T = _mat(P, K.P_R0T)
    PK = _mat(P, K.P_K)
    post1t = _mat(P, K.P_POST1T)
    post2t = _mat(P, K.P_POST2T)
    c3m = _mat(P, K.P_C3)
    c0 = P[K.P_CTIP]
    c1 = P[K.P_CTIP + 1]
    c2 = P[K.P_CTIP + 2]
    for j in range(nb):
        wb0 = Ts[0, j] * c0 + Ts[1, j] * c1 + Ts[2, j] * c2 + Ts[3, j]
        wb1 = Ts[4, j] * c0 + Ts[5, j] * c1 + Ts[6, j] * c2 + Ts[7, j]
        wb2 = Ts[8, j] * c0 + Ts[9, j] * c1 + Ts[10, j] * c2 + Ts[11, j]
        cx0 = P[0] * wb0 + P[1] * wb1 + P[2] * wb2 + P[3]
        cy0 = P[4] * wb0 + P[5] * wb1 + P[6] * wb2 + P[7]
        cz0 = P[8] * wb0 + P[9] * wb1 + P[10] * wb2 + P[11]
        Rt = (Ts[0, j], Ts[1, j], Ts[2, j], Ts[4, j], Ts[5, j], Ts[6, j], Ts[8, j],
              Ts[9, j], Ts[10, j])
        X = _mul(R0T, _mul(Rt, PK))
        rr = math.sqrt(cx0 * cx0 + cy0 * cy0)
        pos = rr > 0.0
        rs = rr if pos else 1.0
        psi = _atan2(cy0, cx0) if pos else 0.0
        ck0 = 1.0 if b > 0.0 else (-1.0 if b < 0.0 else 0.0)
        ck = min(max(b / rs, -1.0), 1.0) if pos else ck0
        cpsi = cx0 / rs if pos else 1.0
        spsi = cy0 / rs if pos else 0.0
        kappa = _atan2(math.sqrt(max((1.0 - ck) * (1.0 + ck), 0.0)), ck)
        sh_unreach = _f(rr < abs(b) - reach)
        off_plane = math.sqrt(max(rr * rr - b * b, 0.0))
        sh_sing = _f(off_plane < P[K.P_SING])
        sk0 = math.sqrt(max(1.0 - ck * ck, 0.0))
        sk = off_plane / rs if (rr > abs(b)) and (off_plane > 0.0) else sk0
        cpa = cpsi * P[K.P_CALPHA] + spsi * P[K.P_SALPHA]
        spa = spsi * P[K.P_CALPHA] - cpsi * P[K.P_SALPHA]
        A[0, j] = psi
        A[1, j] = kappa
        A[2, j] = ck
        A[3, j] = sk
        A[4, j] = cpa
        A[5, j] = spa
        A[6, j] = cx0
        A[7, j] = cy0
        A[8, j] = cz0
        A[9, j] = sh_unreach
        A[10, j] = sh_sing
        A[11, j] = X[0]
        A[12, j] = X[1]
        A[13, j] = X[2]
        A[14, j] = X[3]
        A[15, j] = X[4]
        A[16, j] = X[5]
        A[17, j] = X[6]
        A[18, j] = X[7]
        A[19, j] = X[8]
    for s in range(2):
        side = 1.0 - 2.0 * s
        for j in range(nb):
            psi = A[0, j]
            kappa = A[1, j]
            ck = A[2, j]
            sk = A[3, j]
            cpa = A[4, j]
            spa = A[5, j]
            cx0 = A[6, j]
            cy0 = A[7, j]
            cz0 = A[8, j]
            sh_unreach = A[9, j]
            sh_sing = A[10, j]
            X = (A[11, j], A[12, j], A[13, j], A[14, j], A[15, j], A[16, j], A[17, j],
                 A[18, j], A[19, j])
            m1 = psi - P[K.P_ALPHA] + side * kappa
            cs = cpa * ck - side * spa * sk
            sn = spa * ck + side * cpa * sk
            cx = cs * cx0 + sn * cy0
            cy = -sn * cx0 + cs * cy0
            d0 = cz0 - P[K.P_P2]
            d1 = (cx * P[K.P_E0] + cy * P[K.P_E0 + 1]) - P[K.P_P2 + 1]
            D = math.sqrt(d0 * d0 + d1 * d1)
            el_unreach = max(_f(D > l2 + l3 + reach), _f(D < abs(l2 - l3) - reach))
            lo_deg = D <= abs(l2 - l3)
            hi_deg = D >= l2 + l3
            big = max(l2, l3)
            small = min(l2, l3)
            mu = D - (big - small) if small >= D else small - (big - D)
            num = ((big - small) + D) * mu
            den = (big + (small + D)) * ((big - D) + small)
            tt = math.sqrt(max(num, 0.0) / (1.0 if (lo_deg or hi_deg) else den))
            t2 = tt * tt
            gamma = 0.0 if lo_deg else (PI if hi_deg else 2.0 * _atan2(tt, 1.0))
            cg = 1.0 if lo_deg else (-1.0 if hi_deg else (1.0 - t2) / (1.0 + t2))
            sg = 0.0 if (lo_deg or hi_deg) else (2.0 * tt) / (1.0 + t2)
            acos_e = PI - gamma
            el_sing = _f(abs(sg) < 1e-5)
            X1 = _mul(post1t, _turn_z(X, cs, sn))
            Bs[s, 0, j] = m1
            Bs[s, 1, j] = d0
            Bs[s, 2, j] = d1
            Bs[s, 3, j] = D
            Bs[s, 4, j] = acos_e
            Bs[s, 5, j] = cg
            Bs[s, 6, j] = sg
            Bs[s, 7, j] = max(sh_unreach, el_unreach)
            Bs[s, 8, j] = max(sh_sing, el_sing)
            Bs[s, 9, j] = X1[0]
            Bs[s, 10, j] = X1[1]
            Bs[s, 11, j] = X1[2]
            Bs[s, 12, j] = X1[3]
            Bs[s, 13, j] = X1[4]
            Bs[s, 14, j] = X1[5]
            Bs[s, 15, j] = X1[6]
            Bs[s, 16, j] = X1[7]
            Bs[s, 17, j] = X1[8]
    for s in range(2):
        side = 1.0 - 2.0 * s
        for e in range(2):
            for j in range(nb):
                m1 = Bs[s, 0, j]
                d0 = Bs[s, 1, j]
                d1 = Bs[s, 2, j]
                D = Bs[s, 3, j]
                acos_e = Bs[s, 4, j]
                cg = Bs[s, 5, j]
                sg = Bs[s, 6, j]
                unreach_s = Bs[s, 7, j]
                sing_s = Bs[s, 8, j]
                X1 = (Bs[s, 9, j], Bs[s, 10, j], Bs[s, 11, j], Bs[s, 12, j], Bs[s, 13, j],
                      Bs[s, 14, j], Bs[s, 15, j], Bs[s, 16, j], Bs[s, 17, j])
                sigma = side * (1.0 - 2.0 * e)
                phi = sigma * acos_e - P[K.P_DELTA]
                cp = -cg * P[K.P_CDELTA] + sigma * sg * P[K.P_SDELTA]
                sp = sigma * sg * P[K.P_CDELTA] + cg * P[K.P_SDELTA]
                V0 = P[K.P_L2V] + cp * P[K.P_L3V] - sp * P[K.P_L3V + 1]
                V1 = P[K.P_L2V + 1] + sp * P[K.P_L3V] + cp * P[K.P_L3V + 1]
                dot = d0 * V0 + d1 * V1
                cross = d1 * V0 - d0 * V1
                m2 = s2 * _atan2(cross, dot)
                m3 = s3 * phi
                nv = D * math.sqrt(V0 * V0 + V1 * V1)
                nz = nv > 0.0
                nvs = nv if nz else 1.0
                c_2 = dot / nvs if nz else 1.0
                s_2 = s2 * (cross / nvs) if nz else 0.0
                Z = _turn_y(_mul(post2t, _turn_y(X1, c_2, s_2)), cp, s3 * sp)
                Y = _mul(c3m, Z)
                sb = math.sqrt(Y[2] * Y[2] + Y[5] * Y[5])
                m5 = _atan2(sb, Y[8])
                m4 = _atan2(Y[5], Y[2])
                m6 = _atan2(Y[7], -Y[6])
                lock = sb < 1e-12
                near = sb < 1e-6
                h5 = math.sqrt(sb * sb + Y[8] * Y[8])
                h6 = math.sqrt(Y[7] * Y[7] + Y[6] * Y[6])
                free6 = (not lock) and (h6 > 0.0)
                h5s = h5 if h5 > 0.0 else 1.0
                h6s = h6 if free6 else 1.0
                cb = Y[8] / h5s if h5 > 0.0 else 1.0
                sbb = sb / h5s if h5 > 0.0 else 0.0
                cc = -Y[6] / h6s if free6 else 1.0
                sc = Y[7] / h6s if free6 else 0.0
                r0 = cb * cc
                r1 = -cb * sc
                m4l = _atan2(Y[3] * r0 + Y[4] * r1 + Y[5] * sbb,
                             Y[0] * r0 + Y[1] * r1 + Y[2] * sbb)
                m4 = m4l if near else m4
                m6 = s6 * (0.0 if lock else m6)
                a0, ok0 = _rwj(P, 0, _joint(P, 0, m1), wide)
                a1, ok1 = _rwj(P, 1, _joint(P, 1, m2), wide)
                a2, ok2 = _rwj(P, 2, _joint(P, 2, m3), wide)
                arm = ok0 * ok1 * ok2
                j5 = _joint(P, 4, m5)
                unreach = unreach_s
                singular = max(sing_s, _f(near))
                flip = j5 < 0.0
                v3, ok3 = _rwj(P, 3, _joint(P, 3, m4), wide)
                v4, ok4 = _rwj(P, 4, j5, wide)
                v5, ok5 = _rwj(P, 5, _joint(P, 5, m6), wide)
                f3, ok3f = _rwj(P, 3, _joint(P, 3, m4 + PI), wide)
                f4, ok4f = _rwj(P, 4, _joint(P, 4, -m5), wide)
                f6, ok5f = _rwj(P, 5, _joint(P, 5, m6 + PI * s6), wide)
                wn = _rank(unreach, arm * ok3 * ok4 * ok5, singular)
                wf = _rank(unreach, arm * ok3f * ok4f * ok5f, singular)
                k = 4 * s + 2 * e
                Qs[6 * k, j] = a0
                Qs[6 * k + 1, j] = a1
                Qs[6 * k + 2, j] = a2
                Qs[6 * k + 6, j] = a0
                Qs[6 * k + 7, j] = a1
                Qs[6 * k + 8, j] = a2
                Qs[6 * k + 3, j] = f3 if flip else v3
                Qs[6 * k + 4, j] = f4 if flip else v4
                Qs[6 * k + 5, j] = f6 if flip else v5
                Qs[6 * k + 9, j] = v3 if flip else f3
                Qs[6 * k + 10, j] = v4 if flip else f4
                Qs[6 * k + 11, j] = v5 if flip else f6
                Ws[k, j] = wf if flip else wn
                Ws[k + 1, j] = wn if flip else wf





@numba.njit(error_model="numpy")
def solve(T, P, q, w):
    """The 8 configurations of T (n, 4, 4) into q (n, 8, 6), w (n, 8), block by block."""
    n = T.shape[0]
    wide = np.empty(6)
    for j in range(6):
        wide[j] = 0.0 if (P[K.P_LO + j] - 1e-9 > -PI and P[K.P_HI + j] + 1e-9 < PI) else 1.0
    Ts = np.empty((12, B))
    Qs = np.empty((48, B))
    Ws = np.empty((8, B))
    A = np.empty((20, B))
    Bs = np.empty((2, 18, B))
    for i0 in range(0, n, B):
        m = min(B, n - i0)
        for j in range(B):
            t = i0 + min(j, m - 1)
            for r in range(3):
                for c in range(4):
                    Ts[4 * r + c, j] = T[t, r, c]
        _lanes(Ts, P, Qs, Ws, wide, A, Bs)
        for j in range(m):
            for k in range(8):
                for d in range(6):
                    q[i0 + j, k, d] = Qs[6 * k + d, j]
                w[i0 + j, k] = np.int64(Ws[k, j])

"""Kernel of solver 18: all 8 configurations of N targets of a 6R arm whose axes 2, 3
and 4 are parallel and whose axes 5 and 6 meet (the UR family).

One compiled function, :func:`solve`, serves one target (a batch of one) and batches; it
writes each answer straight into the caller's result arrays. The geometry comes in as
one float array built by ``er_dvlp.solvers.ur`` (the layout is the ``P_*`` offsets
below); the solution and its rules are documented there and in docs/solvers.md. All
vectors are in the base frame at zero motion (every m_i = 0); the motion m_i of axis i
turns everything after it about the line through that axis (right-handed about its
direction h_i).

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
    RANGE_SIG,
    SOLVER_SIG,
    _cross,
    _dot,
    _rot,
    _v,
    atan2,
    range1,
    rank,
    sssa_cs,
    wrap1,
)
from .host import CHUNK, check_chunk

__all__ = ["CONFIGS", "DOFS", "GRAIN", "NP", "check_solve", "solve", "solve_range"]

# --- layout of the parameter array P -------------------------------------------------
P_CTIP = 0      # O5 (axes 5 and 6 meet there) in the TIP frame (3)
P_K = 3         # R_tip0^T, 3 x 3 row-major: R06 = R_t K (R_tip0 the TIP rotation at zero)
P_O1 = 12       # a point on axis 1 (3)
P_H1 = 15       # axis 1 direction (3)
P_N = 18        # n: the common direction of axes 2, 3, 4 (3)
P_HN = 21       # h1 . n
P_HXN = 22      # h1 x n (3)
P_D1 = 25       # n . (O5 - O1) at zero motion: what the shoulder equation must give
P_O21 = 26      # O2 - O1 (3): O2 on axis 2, O3 and O4 in the plane through O2 normal to n
P_T45 = 29      # O5 - O4 at zero motion (3)
P_A = 32        # a, b: the arm plane's basis (a, b, n right-handed) (3 + 3)
P_B = 35
P_L2V = 38      # O2 -> O3, O3 -> O4 in (a, b) (2 + 2)
P_L3V = 40
P_L2 = 42
P_L3 = 43
P_DELTA = 44    # angle(L3v) - angle(L2v), its cosine and sine
P_CDELTA = 45
P_SDELTA = 46
P_H5 = 47       # axis 5 direction (3)
P_H6 = 50       # axis 6 direction (3)
P_A5 = 53       # the wrist equation n . rot(h5, m5) h6 = A5 cos m5 + B5 sin m5 + C5
P_B5 = 54
P_C5 = 55
P_SIG1 = 56     # +-1: the shoulder root phi1 + SIG1 * kappa1 is "front"
P_SIG5 = 57     # +-1: the wrist root phi5 + SIG5 * kappa5 is "no flip"
P_S2 = 58       # axis i = S_i * n (i = 2, 3, 4)
P_S3 = 59
P_S4 = 60
P_SING = 61     # shoulder singularity distance [mm]
P_REACH = 62    # reach tolerance [mm]
P_OREACH = 63   # orientation reach tolerance (the wrist equation, dimensionless)
P_AL5 = 64      # |eta - gamma|, eta + gamma: the angles between n and the nearest and
P_AL5B = 65     # farthest direction of axis 6 as axis 5 turns (eta = angle(n, h5),
#                 gamma = angle(h5, h6))
P_DIR = 66      # joint directions, offsets, DH bias, travel ranges (6 each)
P_OFF = 72
P_BIAS = 78
P_LO = 84
P_HI = 90
NP = 96         # length of P

#: The Singular rules of er_dvlp.solvers.ur (the same values: tested).
SINGULAR_TOL = 1e-6
ELBOW_TOL = 1e-5
#: Configurations and joints of one answer.
CONFIGS = 8
DOFS = 6
#: Targets per chunk of a threaded batch (er_dvlp._kernels._parallel).
GRAIN = 4096


@numba.njit(cache=True, inline="always")
def _angles(A: float, B: float, rhs: float, off: float) -> tuple[float, float]:
    """``(phi, kappa)`` of the roots ``phi +- kappa`` of ``A cos m + B sin m = rhs`` (rhs
    clamped into reach), given ``off = sqrt(A^2 + B^2 - rhs^2)`` (0 beyond reach): kappa
    = atan2(off, rhs) is as precise as off, which the caller may have without
    cancellation (acos(rhs / R) loses half the digits where the roots merge)."""
    R = math.sqrt(A * A + B * B)
    return atan2(B, A), atan2(off, min(max(rhs, -R), R))


@numba.njit(cache=True, inline="always")
def _root(A: float, B: float, rhs: float, off: float, side: float, phi: float,
          kappa: float) -> tuple[float, float, float]:
    """The root ``phi + side * kappa`` of ``A cos m + B sin m = rhs`` (:func:`_angles`):
    ``(m, cos m, sin m)``, the cosine and sine without trigonometry; m = 0 where A = B =
    0."""
    R2 = A * A + B * B
    if R2 == 0.0:
        return 0.0, 1.0, 0.0
    R = math.sqrt(R2)
    r = min(max(rhs, -R), R)
    c = (A * r - side * B * off) / R2
    s = (B * r + side * A * off) / R2
    return phi + side * kappa, c, s


@numba.njit(cache=True, inline="always")
def _o2_o4(pa: float, pb: float, ta: float, tb: float, c: float, s: float
           ) -> tuple[float, float]:
    """O2 -> O4 in the arm plane's (a, b): O2 -> O5 (pa, pb) less rot(n, theta) t45, with
    t45 = (ta, tb) and theta's cosine c and sine s."""
    return pa - (c * ta - s * tb), pb - (s * ta + c * tb)


@numba.njit(cache=True, inline="always")
def _theta_at(pa: float, pb: float, ta: float, tb: float, rho2: float, near: float
              ) -> tuple[float, float, float]:
    """The theta nearest to ``near`` with ``|O2 -> O4|^2 = rho2`` (O4 on the circle of
    radius |t45| about O5), or the nearest approach where no theta gives rho2 exactly:
    ``(theta, cos, sin)``; theta NaN where t45 lies along n."""
    At = pa * ta + pb * tb
    Bt = pb * ta - pa * tb
    if At == 0.0 and Bt == 0.0:
        return math.nan, 1.0, 0.0
    rhs = 0.5 * ((pa * pa + pb * pb) + (ta * ta + tb * tb) - rho2)
    R2 = At * At + Bt * Bt
    off = math.sqrt(max(R2 - rhs * rhs, 0.0))
    phi, kappa = _angles(At, Bt, rhs, off)
    t1, c1, s1 = _root(At, Bt, rhs, off, 1.0, phi, kappa)
    t2, c2, s2 = _root(At, Bt, rhs, off, -1.0, phi, kappa)
    if abs(wrap1(t1 - near)) <= abs(wrap1(t2 - near)):
        return t1, c1, s1
    return t2, c2, s2


@numba.njit(cache=True, error_model="numpy")
def _one(T: np.ndarray, P: np.ndarray, t: int, i: int, q: np.ndarray,
         w: np.ndarray) -> None:
    """The 8 configurations of target i into q[i], w[i].

    Shoulder: ``n . rot(h1, -m1) (O5 - O1) = D1`` (two roots). Wrist:
    ``n . rot(h5, m5) h6 = n . R16 h6`` (two roots), m6 turns ``R16^T n`` into
    ``rot(h5, -m5) n`` about h6, the sum theta of the motions about n is what is left.
    Arm: the triangle O2 -> O3 -> O4 in the plane normal to n (two roots).
    """
    reach = P[P_REACH]
    size = P[P_SING] / SINGULAR_TOL  # the robot's size [mm]
    # R06 = R_t K as its three rows: X[r] = row r of R_t times K
    k = (P[P_K], P[P_K + 1], P[P_K + 2], P[P_K + 3], P[P_K + 4], P[P_K + 5], P[P_K + 6],
         P[P_K + 7], P[P_K + 8])
    t00, t01, t02 = T[t, 0, 0], T[t, 0, 1], T[t, 0, 2]
    t10, t11, t12 = T[t, 1, 0], T[t, 1, 1], T[t, 1, 2]
    t20, t21, t22 = T[t, 2, 0], T[t, 2, 1], T[t, 2, 2]
    x00 = t00 * k[0] + t01 * k[3] + t02 * k[6]
    x01 = t00 * k[1] + t01 * k[4] + t02 * k[7]
    x02 = t00 * k[2] + t01 * k[5] + t02 * k[8]
    x10 = t10 * k[0] + t11 * k[3] + t12 * k[6]
    x11 = t10 * k[1] + t11 * k[4] + t12 * k[7]
    x12 = t10 * k[2] + t11 * k[5] + t12 * k[8]
    x20 = t20 * k[0] + t21 * k[3] + t22 * k[6]
    x21 = t20 * k[1] + t21 * k[4] + t22 * k[7]
    x22 = t20 * k[2] + t21 * k[5] + t22 * k[8]
    # O5 = p_t + R_t c_tip, relative to O1
    c0, c1, c2 = P[P_CTIP], P[P_CTIP + 1], P[P_CTIP + 2]
    p = (t00 * c0 + t01 * c1 + t02 * c2 + T[t, 0, 3] - P[P_O1],
         t10 * c0 + t11 * c1 + t12 * c2 + T[t, 1, 3] - P[P_O1 + 1],
         t20 * c0 + t21 * c1 + t22 * c2 + T[t, 2, 3] - P[P_O1 + 2])
    h1 = _v(P, P_H1)
    n = _v(P, P_N)
    hxn = _v(P, P_HXN)
    h5 = _v(P, P_H5)
    h6 = _v(P, P_H6)
    a = _v(P, P_A)
    b = _v(P, P_B)
    o21 = _v(P, P_O21)
    t45 = _v(P, P_T45)
    hn = P[P_HN]
    A5 = P[P_A5]
    B5 = P[P_B5]
    R5 = math.sqrt(A5 * A5 + B5 * B5)
    l2 = P[P_L2]
    l3 = P[P_L3]

    # shoulder: p . rot(h1, m1) n = A1 cos m1 + B1 sin m1 + C1
    ph = _dot(p, h1)
    A1 = _dot(p, n) - ph * hn
    B1 = _dot(p, hxn)
    rhs1 = P[P_D1] - ph * hn
    R1 = math.sqrt(A1 * A1 + B1 * B1)
    shoulder_unreach = abs(rhs1) > R1 + reach
    off1 = math.sqrt(max(R1 * R1 - rhs1 * rhs1, 0.0))
    shoulder_singular = off1 < P[P_SING]
    al5 = P[P_AL5]
    al5b = P[P_AL5B]
    perp5 = al5 < 1e-15 and abs(al5b - math.pi) < 1e-15  # h5 normal to n and to h6

    phi1, kap1 = _angles(A1, B1, rhs1, off1)
    for s in range(2):
        side1 = P[P_SIG1] if s == 0 else -P[P_SIG1]
        m1, cs1, sn1 = _root(A1, B1, rhs1, off1, side1, phi1, kap1)
        n1 = _rot(h1, cs1, sn1, n)  # axis 2 after axis 1
        # u = R06^T n1 (R16^T n), d = u . h6
        u = (x00 * n1[0] + x10 * n1[1] + x20 * n1[2],
             x01 * n1[0] + x11 * n1[1] + x21 * n1[2],
             x02 * n1[0] + x12 * n1[1] + x22 * n1[2])
        d = _dot(u, h6)
        rhs5 = d - P[P_C5]
        wrist_unreach = abs(rhs5) > R5 + P[P_OREACH]
        uh = d
        ux = _cross(u, h6)
        u_perp = math.sqrt(_dot(ux, ux))  # |u across h6|, without cancellation
        # R5^2 - rhs5^2 = (cos al5 - cos beta)(cos beta - cos al5b), beta = angle(n, axis 6
        # seen from link 1) = angle(u, h6), as products of sines: no cancellation where
        # the roots merge (sqrt(R5^2 - rhs5^2) would leave them ~1e-8 apart)
        if perp5:  # the UR family: the product is sin(beta)^2
            off5 = u_perp
        else:
            beta = atan2(u_perp, uh)
            off5 = math.sqrt(max(4.0 * math.sin(0.5 * (al5 + beta))
                                 * math.sin(0.5 * (beta - al5)) * math.sin(0.5 * (al5b + beta))
                                 * math.sin(0.5 * (al5b - beta)), 0.0))
        wrist_merge = off5 < SINGULAR_TOL
        # the wrist point in frame 1: rot(h1, -m1) p
        pr = _rot(h1, cs1, -sn1, p)
        phi5, kap5 = _angles(A5, B5, rhs5, off5)
        for f in range(2):
            side5 = P[P_SIG5] if f == 0 else -P[P_SIG5]
            m5, cs5, sn5 = _root(A5, B5, rhs5, off5, side5, phi5, kap5)
            # v = rot(h5, -m5) n
            v = _rot(h5, cs5, -sn5, n)
            # m6: rot(h6, m6) u = v
            vh = _dot(v, h6)
            # the turn between u x h6 and v x h6 (their parts across h6, without the
            # cancellation of u . v - uh vh next to the wrist singularity)
            vx = _cross(v, h6)
            y6 = _dot(h6, _cross(ux, vx))
            x6 = _dot(ux, vx)
            if u_perp < GIMBAL_EPS:
                m6, cs6, sn6 = 0.0, 1.0, 0.0
            else:
                m6 = atan2(y6, x6)
                r6 = math.sqrt(x6 * x6 + y6 * y6)
                if r6 > 0.0:
                    cs6, sn6 = x6 / r6, y6 / r6
                else:
                    cs6, sn6 = 1.0, 0.0
            # theta about n: rot(n, theta) a = rot(h1, -m1) R06 rot(h6, -m6) rot(h5, -m5) a
            z = _rot(h6, cs6, -sn6, _rot(h5, cs5, -sn5, a))
            z = (x00 * z[0] + x01 * z[1] + x02 * z[2], x10 * z[0] + x11 * z[1] + x12 * z[2],
                 x20 * z[0] + x21 * z[1] + x22 * z[2])
            z = _rot(h1, cs1, -sn1, z)
            za = _dot(z, a)
            zb = _dot(z, b)
            theta = atan2(zb, za)
            rz = math.sqrt(za * za + zb * zb)
            if rz > 0.0:
                cth, sth = za / rz, zb / rz
            else:
                cth, sth = 1.0, 0.0
            pa = _dot(pr, a) - _dot(o21, a)  # O2 -> O5 in (a, b)
            pb = _dot(pr, b) - _dot(o21, b)
            ta = _dot(t45, a)
            tb = _dot(t45, b)
            vs = 1.0 if vh >= 0.0 else -1.0
            if u_perp < GIMBAL_EPS:
                # axis 6 along n: theta and m6 share one turn (theta + vs m6 is fixed),
                # and O4 = O5 - rot(n, theta) t45 may lie anywhere on a circle; take the
                # theta that bends the elbow to 90 deg (|O2 -> O4|^2 = l2^2 + l3^2), or
                # nearest to it, so that a reachable target is reached
                th, cth2, sth2 = _theta_at(pa, pb, ta, tb, l2 * l2 + l3 * l3, theta)
                if th == th:
                    m6 = m6 + vs * (theta - th)
                    theta, cth, sth = th, cth2, sth2
            # the arm: D = O2 -> O4 in frame 1, in (a, b)
            d0, d1 = _o2_o4(pa, pb, ta, tb, cth, sth)
            Dn = math.sqrt(d0 * d0 + d1 * d1)
            elbow_unreach = Dn > l2 + l3 + reach or Dn < abs(l2 - l3) - reach
            if elbow_unreach and u_perp < SINGULAR_TOL:
                # next to the wrist singularity theta is known only to ~eps / u_perp: the
                # nearest theta that closes the triangle (the turn moved to m6, which
                # changes the TIP's rotation by ~u_perp times as much)
                rho = l2 + l3 if Dn > l2 + l3 else abs(l2 - l3)
                th, cth2, sth2 = _theta_at(pa, pb, ta, tb, rho * rho, theta)
                # (or the nearest approach), only where that turns the TIP by less than
                # the reach tolerance
                if th == th and abs(wrap1(th - theta)) * u_perp * size <= reach:
                    m6 = m6 + vs * (theta - th)
                    theta, cth, sth = th, cth2, sth2
                    d0, d1 = _o2_o4(pa, pb, ta, tb, cth, sth)
                    Dn = math.sqrt(d0 * d0 + d1 * d1)
                    elbow_unreach = Dn > l2 + l3 + reach or Dn < abs(l2 - l3) - reach
            gamma, cg, sg = sssa_cs(Dn, l2, l3)
            acos_e = math.pi - gamma
            elbow_singular = abs(sg) < ELBOW_TOL
            wrist_singular = wrist_merge or u_perp < SINGULAR_TOL
            unreach = shoulder_unreach or wrist_unreach or elbow_unreach
            singular = shoulder_singular or wrist_singular or elbow_singular
            j0 = _joint(P, 0, m1)
            j4 = _joint(P, 4, m5)
            j5 = _joint(P, 5, m6)
            for e in range(2):
                # elbow up: the bend tau = side1 * (+1 up, -1 down), side1 relative to n
                tau = side1 if e == 0 else -side1
                phi3 = tau * acos_e - P[P_DELTA]
                cp = -cg * P[P_CDELTA] + tau * sg * P[P_SDELTA]
                sp = tau * sg * P[P_CDELTA] + cg * P[P_SDELTA]
                V0 = P[P_L2V] + cp * P[P_L3V] - sp * P[P_L3V + 1]
                V1 = P[P_L2V + 1] + sp * P[P_L3V] + cp * P[P_L3V + 1]
                phi2 = atan2(V0 * d1 - V1 * d0, V0 * d0 + V1 * d1)
                phi4 = theta - phi2 - phi3
                kk = 4 * s + 2 * e + f
                _put(P, q, w, i, kk, j0, _joint(P, 1, P[P_S2] * phi2),
                     _joint(P, 2, P[P_S3] * phi3), _joint(P, 3, P[P_S4] * phi4), j4, j5,
                     unreach, singular)


@numba.njit(cache=True, inline="always")
def _joint(P: np.ndarray, j: int, mj: float) -> float:
    """Joint value of motion value mj: ``q = direction * (m - bias + offset)``."""
    return P[P_DIR + j] * ((mj - P[P_BIAS + j]) + P[P_OFF + j])


@numba.njit(cache=True, inline="always")
def _put(P: np.ndarray, q: np.ndarray, w: np.ndarray, i: int, k: int, v0: float, v1: float,
         v2: float, v3: float, v4: float, v5: float, unreach: bool, singular: bool) -> None:
    """Configuration k of target i: the joints wrapped into [-pi, pi), inside the travel
    ranges where a +-360 deg alternative allows, and its warning."""
    inside = True
    for j, v in enumerate((v0, v1, v2, v3, v4, v5)):
        x, ok = range1(wrap1(v), P[P_LO + j], P[P_HI + j], True)
        q[i, k, j] = x
        inside &= ok
    w[i, k] = rank(unreach, inside, singular)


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
        raise ValueError("ur.solve: q must be (n, 8, 6) and w (n, 8)")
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

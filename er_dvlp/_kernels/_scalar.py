"""Scalar building blocks shared by the solver kernels (numba, compiled into their callers).

Each mirrors one documented numpy helper of :mod:`er_dvlp.frames` for one value, with the
same operations in the same order, so that a kernel gives the answers of the helper:
:func:`sssa_cs` is ``frames.sssa`` (with the angle's cosine and sine), :func:`wrap1` the
solvers' wrap into [-pi, pi), :func:`range1` ``frames.travel_range_alternative`` for one
joint; :func:`rank` is the warning of a configuration.

Import this module only from kernel modules (which :func:`er_dvlp._kernels.load` imports):
it imports numba. :data:`er_dvlp._kernels.DEPENDS` names the kernel modules compiled with
these functions, so that their cache is rebuilt when this file changes.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import float64, int64, types

__all__ = ["BLOCK_SIG", "CHECK_SIG", "GIMBAL_EPS", "RANGE_EPS", "RANGE_SIG", "SOLVER_SIG", "Vec",
           "_cross", "_dot", "_rot", "_v", "atan2", "range1", "rank", "sssa_cs", "wrap1"]

#: Signature of a solver kernel: targets (n, 4, 4) in any layout, read-only or not, the
#: read-only parameter array, and the arrays it writes: joint values (n, configs, dofs),
#: warnings (n, configs), C-contiguous.
SOLVER_SIG = types.void(
    types.Array(float64, 3, "A", readonly=True), types.Array(float64, 1, "C", readonly=True),
    float64[:, :, ::1], int64[:, ::1])
#: Signatures of a solver kernel's range entry points, ``solve_range(T, P, q, w, i0, i1)``
#: and ``check_solve(A, tol, P, q, w, i0, i1)`` (GIL released: er_dvlp._kernels._parallel
#: runs them on several threads at once, each on its own chunk of the batch).
RANGE_SIG = int64(*SOLVER_SIG.args, int64, int64)
CHECK_SIG = int64(SOLVER_SIG.args[0], float64, *SOLVER_SIG.args[1:], int64, int64)
#: Signature of a kernel's ``_block(T, P, d, i0, i1, q, w)``, which its three entry points
#: share: given, it is compiled once (without it numba compiled one copy per entry point,
#: for the literal 0s some of them pass: ~4 s each for 17).
BLOCK_SIG = types.void(SOLVER_SIG.args[0], SOLVER_SIG.args[1], int64, int64, int64,
                       *SOLVER_SIG.args[2:])

#: The values of er_dvlp.frames (kept here so that kernels never import numpy helpers).
GIMBAL_EPS = 1e-12
RANGE_EPS = 1e-9
TWO_PI = 2.0 * math.pi
HALF_INV_PI = 0.5 / math.pi


# atan(u) = u + u s g(s), s = u^2, |u| <= tan(pi/8): g's coefficients (lowest first), a
# Chebyshev fit on s in [0, 0.175] in extended precision (scripts/atan_coefficients.py)
_G = (-0.3333333333333333, 0.19999999999994977, -0.14285714284521767, 0.11111111002659595,
      -0.0909090404796585, 0.07692170664936131, -0.06664333687613365, 0.0585660155701294,
      -0.05077362985221576, 0.038998845951337874, -0.018893174843096012)
_TAN_PI_8 = 0.41421356237309503
_PI_2 = 0.5 * math.pi
_PI_4 = 0.25 * math.pi
# what the doubles pi, pi/2, pi/4 lack of the true values
_PI_LO = 1.2246467991473532e-16
_PI_2_LO = 6.123233995736766e-17
_PI_4_LO = 3.061616997868383e-17


@numba.njit(cache=True)
def _atan_small(u: float) -> float:
    """atan(u) for |u| <= tan(pi/8) (+ rounding): the polynomial in pairs (Estrin), so
    that its multiplications overlap."""
    s = u * u
    s2 = s * s
    s4 = s2 * s2
    q0 = (_G[0] + _G[1] * s) + (_G[2] + _G[3] * s) * s2
    q1 = (_G[4] + _G[5] * s) + (_G[6] + _G[7] * s) * s2
    q2 = (_G[8] + _G[9] * s) + _G[10] * s2
    return u + u * (s * (q0 + (q1 + q2 * s4) * s4))


@numba.njit(cache=True)
def atan2(y: float, x: float) -> float:
    """``math.atan2(y, x)`` [rad] to within 2.5 ulp for ~60 % of its cost (``bench.py
    opw``): the solver kernels take a dozen per target. Zeros, infinities and NaN go to
    ``math.atan2`` (the same signs and special values); otherwise the octant is reduced
    to ``|u| <= tan(pi/8)`` with one division and :func:`_atan_small` evaluated there
    (tests/test_kernels_solvers.py holds it to extended-precision references)."""
    ax = abs(x)
    ay = abs(y)
    if not (ax < math.inf and ay < math.inf) or (ax == 0.0 and ay == 0.0):
        return math.atan2(y, x)
    if ay <= _TAN_PI_8 * ax:
        r = _atan_small(ay / ax)
    elif ax <= _TAN_PI_8 * ay:
        r = _PI_2 - (_atan_small(ax / ay) - _PI_2_LO)
    else:
        r = _PI_4 + (_atan_small((ay - ax) / (ay + ax)) + _PI_4_LO)
    if x < 0.0:
        r = math.pi - (r - _PI_LO)
    return math.copysign(r, y)


@numba.njit(cache=True, inline="always")
def sssa_cs(x: float, y: float, z: float) -> tuple[float, float, float]:
    """``frames.sssa(x, y, z)``, the angle [rad] opposite side x of the triangle (x, y, z)
    by Kahan's formula (0 or pi where the sides form no triangle, NaN for a NaN side),
    and its cosine and sine from the half-angle tangent t (no further trigonometry):
    ``(angle, cos, sin)``."""
    if x != x or y != y or z != z:
        return math.nan, math.nan, math.nan
    if x <= abs(y - z):
        return 0.0, 1.0, 0.0
    if x >= y + z:
        return math.pi, -1.0, 0.0
    big = max(y, z)
    small = min(y, z)
    if small >= x:
        mu = x - (big - small)
    else:
        mu = small - (big - x)
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    t = math.sqrt(max(num, 0.0) / den)
    if t > 1e100:
        return 2.0 * math.atan(t), -1.0, 2.0 / t
    t2 = t * t
    return 2.0 * math.atan(t), (1.0 - t2) / (1.0 + t2), (2.0 * t) / (1.0 + t2)


@numba.njit(cache=True, inline="always")
def wrap1(x: float) -> float:
    """Angle x [rad] into [-pi, pi). Without a branch: x itself, bit for bit, where it
    lies there already (x - 2 pi * 0.0); a branch on that was mispredicted for half of a
    solver's wrist angles (~6 % of a 17 target in an A/B run)."""
    return x - TWO_PI * math.floor((x + math.pi) * HALF_INV_PI)


@numba.njit(cache=True, inline="always")
def range1(v: float, lo: float, hi: float, rotary: bool) -> tuple[float, bool]:
    """Joint value v inside [lo, hi] (within RANGE_EPS), else its +-360 deg alternative
    nearest above lo if that one is inside (rotary joints): ``(value, inside)``."""
    if v >= lo - RANGE_EPS and v <= hi + RANGE_EPS:
        return v, True
    if not rotary or not math.isfinite(lo):
        return v, False
    alt = lo + (v - lo) % TWO_PI
    if alt - TWO_PI >= lo - RANGE_EPS:
        alt -= TWO_PI
    if alt <= hi + RANGE_EPS:
        return alt, True
    return v, False


OK, UNREACH, SINGULAR, SWE_EXCEED = 0, 1, 2, 3


@numba.njit(cache=True, inline="always")
def rank(unreach: bool, inside: bool, singular: bool) -> int:
    """The warning of a configuration: Unreach > SWE Exceed > Singular > OK."""
    if unreach:
        return UNREACH
    if not inside:
        return SWE_EXCEED
    if singular:
        return SINGULAR
    return OK


# --- 3-vectors as tuples (solver 18's kernel) -------------------------------------

Vec = tuple[float, float, float]


@numba.njit(cache=True, inline="always")
def _v(P: np.ndarray, at: int) -> Vec:
    return (P[at], P[at + 1], P[at + 2])


@numba.njit(cache=True, inline="always")
def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@numba.njit(cache=True, inline="always")
def _cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@numba.njit(cache=True, inline="always")
def _rot(k: Vec, c: float, s: float, v: Vec) -> Vec:
    """``rot(k, angle) v`` (Rodrigues) for a unit axis k and the angle's cosine c and
    sine s."""
    kv = _dot(k, v)
    x = _cross(k, v)
    f = kv * (1.0 - c)
    return (c * v[0] + s * x[0] + f * k[0], c * v[1] + s * x[1] + f * k[1],
            c * v[2] + s * x[2] + f * k[2])

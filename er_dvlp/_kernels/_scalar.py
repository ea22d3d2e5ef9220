"""Scalar building blocks shared by the solver kernels (numba, compiled into their callers).

Each mirrors one documented numpy helper of :mod:`er_dvlp.frames` for one value, with the
same operations in the same order, so that a kernel gives the answers of the helper:
:func:`sssa1` is ``frames.sssa``, :func:`wrap1` the solvers' wrap into [-pi, pi),
:func:`range1` ``frames.travel_range_alternative`` for one joint.

Import this module only from kernel modules (which :func:`er_dvlp._kernels.load` imports):
it imports numba. :data:`er_dvlp._kernels.DEPENDS` names the kernel modules compiled with
these functions, so that their cache is rebuilt when this file changes.
"""

from __future__ import annotations

import math

import numba

__all__ = ["GIMBAL_EPS", "RANGE_EPS", "range1", "sssa1", "sssa_cs", "wrap1"]

#: The values of er_dvlp.frames (kept here so that kernels never import numpy helpers).
GIMBAL_EPS = 1e-12
RANGE_EPS = 1e-9
TWO_PI = 2.0 * math.pi
HALF_INV_PI = 0.5 / math.pi


@numba.njit(cache=True, inline="always")
def sssa1(x: float, y: float, z: float) -> float:
    """Angle [rad] opposite side x of the triangle (x, y, z), Kahan's formula; 0 or pi
    where the sides form no triangle, NaN for NaN sides (``frames.sssa``)."""
    if x != x or y != y or z != z:
        return math.nan
    if x <= abs(y - z):
        return 0.0
    if x >= y + z:
        return math.pi
    big = max(y, z)
    small = min(y, z)
    if small >= x:
        mu = x - (big - small)
    else:
        mu = small - (big - x)
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    return 2.0 * math.atan(math.sqrt(max(num, 0.0) / den))


@numba.njit(cache=True, inline="always")
def sssa_cs(x: float, y: float, z: float) -> tuple[float, float, float]:
    """:func:`sssa1` and the cosine and sine of the angle, from the half-angle tangent
    t of Kahan's formula (no further trigonometry): ``(angle, cos, sin)``."""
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
    """Angle x [rad] into [-pi, pi)."""
    y = (x + math.pi) * HALF_INV_PI
    if y >= 0.0 and y < 1.0:
        return x  # floor(y) == 0
    return x - TWO_PI * math.floor(y)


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

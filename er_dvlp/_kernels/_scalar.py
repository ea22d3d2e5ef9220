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
from numba import float64, int64, types

__all__ = ["GIMBAL_EPS", "RANGE_EPS", "SOLVER_SIG", "range1", "rank", "sssa_cs", "wrap1"]

#: Signature of a solver kernel: targets (n, 4, 4) in any layout, read-only or not, the
#: read-only parameter array, and the arrays it writes: joint values (n, configs, dofs),
#: warnings (n, configs), C-contiguous.
SOLVER_SIG = types.void(
    types.Array(float64, 3, "A", readonly=True), types.Array(float64, 1, "C", readonly=True),
    float64[:, :, ::1], int64[:, ::1])

#: The values of er_dvlp.frames (kept here so that kernels never import numpy helpers).
GIMBAL_EPS = 1e-12
RANGE_EPS = 1e-9
TWO_PI = 2.0 * math.pi
HALF_INV_PI = 0.5 / math.pi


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

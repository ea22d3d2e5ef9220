"""Triangle and travel-range helpers of EASY-ROB (``sssa``, ``ssa``, ``sas``,
``parallel_trapezoid``, ``vec_angle``, ``travel_range_alternative``): angles in radians,
lengths in mm, batched over leading axes, with a plain-``math`` shortcut for one triangle.
Re-exported by :mod:`er_dvlp.frames`; NaN in gives NaN out.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["RANGE_EPS", "parallel_trapezoid", "sas", "ssa", "sssa",
           "travel_range_alternative", "vec_angle"]

Array = NDArray[np.float64]
#: Types of one number that the scalar shortcuts take (np.float64 is a float subclass,
#: but its arithmetic is slower than float's: it is converted first).
_NUM = frozenset({float, int, np.float64, np.float32, np.int64, np.int32})


def _f64(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=np.float64)


# --- triangle helpers --------------------------------------------------------------


def _scalars(*xs: object) -> bool:
    """True if every x is one finite Python or numpy number (the ``math`` shortcut)."""
    for x in xs:
        if type(x) not in _NUM or not math.isfinite(x):  # type: ignore[arg-type]
            return False
    return True


def _sssa1(x: float, y: float, z: float) -> float:
    """:func:`sssa` for one finite triangle, the same operations in Python floats."""
    if x <= abs(y - z):
        return 0.0
    if x >= y + z:
        return math.pi
    big, small = (y, z) if y >= z else (z, y)
    mu = x - (big - small) if small >= x else small - (big - x)
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    if den == 0.0:  # sides below ~1e-154 underflow: NaN, as the array path
        return math.nan
    return 2.0 * math.atan(math.sqrt(max(num, 0.0) / den))


def sssa(a: ArrayLike, b: ArrayLike, c: ArrayLike) -> Array:
    """Angle [rad] opposite side ``a`` of the triangle with sides a, b, c.

    Kahan's formula for needle-like triangles, accurate to rounding also where the
    triangle is nearly flat (a stretched or folded arm), where the law of cosines,
    ``acos((b^2 + c^2 - a^2) / 2bc)``, loses half the digits. Sides that form no
    triangle give 0 (``a <= |b - c|``, folded; this rule wins) or pi (``a >= b + c``,
    stretched), as EASY-ROB does: the caller checks reach first and flags
    ``WARN_UNREACH`` (tutorial stage 01). A NaN side gives NaN. Three scalars give a
    Python float (plain ``math``, < 1 us), arrays an array.
    """
    if _scalars(a, b, c):
        return _sssa1(float(a), float(b), float(c))  # type: ignore[arg-type,return-value]
    x, y, z = np.broadcast_arrays(_f64(a), _f64(b), _f64(c))
    big, small = np.maximum(y, z), np.minimum(y, z)  # Kahan: angle C opposite c = x
    mu = np.where(small >= x, x - (big - small), small - (big - x))
    num = ((big - small) + x) * mu
    den = (big + (small + x)) * ((big - x) + small)
    with np.errstate(divide="ignore", invalid="ignore"):
        ang = 2.0 * np.arctan(np.sqrt(np.maximum(num, 0.0) / den))
    ang = np.where(x >= y + z, np.pi, ang)  # no triangle: stretched
    ang = np.where(x <= np.abs(y - z), 0.0, ang)  # no triangle: folded
    return np.where(np.isnan(x) | np.isnan(y) | np.isnan(z), np.nan, ang)


def ssa(a: ArrayLike, b: ArrayLike, alpha: ArrayLike) -> Array:
    """Angle [rad] opposite side ``b``, from sides a, b and the angle ``alpha`` opposite a.

    Law of sines, the acute solution (the ambiguous case's other answer is pi minus it);
    the sine ``b sin(alpha) / a`` is clipped to [-1, 1] (no such triangle: +-pi/2; a = 0
    and b sin(alpha) = 0: 0). A NaN input gives NaN. Scalars in, a Python float out.
    """
    if _scalars(a, b, alpha):
        num = float(b) * math.sin(alpha)  # type: ignore[arg-type]
        if a != 0:
            sv = num / float(a)  # type: ignore[arg-type]
        elif num == 0:
            sv = 0.0
        else:
            sv = math.copysign(math.inf, num) * math.copysign(1.0, a)  # type: ignore[arg-type]
        return math.asin(min(1.0, max(-1.0, sv)))  # type: ignore[return-value]
    a, b, alpha = _f64(a), _f64(b), _f64(alpha)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = b * np.sin(alpha) / a
    s = np.where(np.isnan(a) | np.isnan(b) | np.isnan(alpha), np.nan,
                 np.nan_to_num(s, nan=0.0))
    return np.arcsin(np.clip(s, -1.0, 1.0))


def sas(b: ArrayLike, c: ArrayLike, alpha: ArrayLike) -> Array:
    """Side opposite the angle ``alpha`` [rad] enclosed by sides b and c (law of cosines,
    never below 0). A NaN input gives NaN. Scalars in, a Python float out."""
    if _scalars(b, c, alpha):
        b1, c1 = float(b), float(c)  # type: ignore[arg-type]
        return math.sqrt(max(0.0, b1 * b1 + c1 * c1 - 2.0 * b1 * c1 * math.cos(alpha)))  # type: ignore[arg-type,return-value]
    b, c, alpha = _f64(b), _f64(c), _f64(alpha)
    return np.sqrt(np.maximum(0.0, b * b + c * c - 2.0 * b * c * np.cos(alpha)))


def parallel_trapezoid(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike
                       ) -> tuple[Array, Array, Array]:
    """Angles and height of the trapezoid with parallel sides ``a`` (base) and ``c`` and
    legs ``b``, ``d`` (the linkage of a parallelogram-driven arm when a == c).

    Returns ``(alpha, delta, h)``: the base angles [rad] between a and b and between a
    and d, and the height. From the triangle (a - c, b, d) with :func:`sssa`; for
    a == c (a parallelogram) the angles are not fixed by the sides: NaN.
    """
    a, b, c, d = (_f64(x) for x in (a, b, c, d))
    e = a - c
    with np.errstate(invalid="ignore"):
        alpha = np.where(np.abs(e) > 0, sssa(d, np.abs(e), b), np.nan)
        delta = np.where(np.abs(e) > 0, sssa(b, np.abs(e), d), np.nan)
    flip = e < 0  # the top is longer: the legs lean outward
    alpha = np.where(flip, np.pi - alpha, alpha)
    delta = np.where(flip, np.pi - delta, delta)
    return alpha, delta, b * np.sin(alpha)


def vec_angle(u: ArrayLike, v: ArrayLike) -> Array:
    """Angle [rad] between vectors ``(..., 3)``, 0..pi, precise near 0 and pi."""
    u, v = _f64(u), _f64(v)
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), (u * v).sum(axis=-1))


# --- travel ranges -------------------------------------------------------------------

RANGE_EPS = 1e-9


def travel_range_alternative(
    q: ArrayLike, lo: ArrayLike, hi: ArrayLike, rotary: ArrayLike
) -> tuple[Array, NDArray[np.bool_]]:
    """Bring joint values into their travel ranges where a +-360 deg alternative allows.

    ``q`` is ``(..., dofs)`` joint values [rad or mm]; ``lo``, ``hi`` and ``rotary`` are
    ``(dofs,)``. A value already inside its range is kept. A rotary value outside is
    replaced by the alternative ``q + k*2pi`` nearest to ``lo`` from above if that one
    lies inside (a 270 deg range admits 135 deg as +135 or -225). Returns the adjusted
    values and a bool ``(..., dofs)`` array, True where the joint lies inside its range.
    """
    q = _f64(q)
    lo = _f64(lo)
    hi = _f64(hi)
    rot_mask = np.asarray(rotary, dtype=bool)
    inside = (q >= lo - RANGE_EPS) & (q <= hi + RANGE_EPS)
    if inside.all():
        return q, inside
    out = q.copy()
    idx = np.nonzero(~inside & rot_mask & np.isfinite(lo))  # rotary joints outside
    if idx[0].size:
        v = q[idx]
        low = np.broadcast_to(lo, q.shape)[idx]
        high = np.broadcast_to(hi, q.shape)[idx]
        two_pi = 2.0 * np.pi
        alt = low + np.mod(v - low, two_pi)
        # a value a hair below lo + 2pi*k wraps to ~lo + 2pi: also try that one - 2pi
        alt = np.where(alt - two_pi >= low - RANGE_EPS, alt - two_pi, alt)
        ok = alt <= high + RANGE_EPS
        sel = tuple(i[ok] for i in idx)
        out[sel] = alt[ok]
        inside = inside.copy()
        inside[sel] = True
    return out, inside

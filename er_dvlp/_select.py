"""Choosing among solutions: each configuration's +-360 deg turn nearest a seed, every
turn inside the travel ranges, and the configuration nearest the seed overall (private
to :mod:`er_dvlp.host`; :meth:`InverseResult.turns` uses :func:`turn_variants`).

Units: rad for rotary joints, mm for linear ones. The rule, the same for built-in
solvers and plugins because the host applies it to their answers:

- a rotary joint value ``q`` has the variants ``q + 2 pi m`` (m integer) that lie inside
  the joint's travel range (tolerance :data:`RANGE_TOL`); a linear joint has one;
- a configuration's representative nearest the seed takes, per joint, the variant
  nearest the seed's value (the distance is separable, so this is the nearest joint
  vector for any weights); a joint with no variant inside its range keeps its value;
- the distance of a joint vector from the seed is ``sum(w_i * (q_i - seed_i)**2)``
  (weights 1 by default; a linear joint's difference counts in mm);
- the nearest configuration is the one of least distance among those marked OK or
  Singular (reached inside the ranges); none (``None``, ``-1`` in a batch) if no
  configuration is.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import KinematicsError
from .warnings import Warn

__all__ = ["ELIGIBLE", "RANGE_TOL", "Limits", "check_seed", "check_weights", "distance",
           "near_turns", "nearest_index", "turn_variants"]

Array = NDArray[np.float64]
Limits = tuple[NDArray[np.bool_], Array, Array]  # rotary, lower, upper [rad/mm]
_TWO_PI = 2.0 * math.pi
#: Tolerance [rad/mm] at the travel range limits (as ``rob_kin_chk_travel_range``).
RANGE_TOL = 1e-9
#: The warnings a configuration must carry to be chosen as the nearest one.
ELIGIBLE = (int(Warn.OK), int(Warn.SINGULAR))


def _turn_bounds(q: Array, limits: Limits) -> tuple[Array, Array]:
    """Smallest and largest m with ``q + 2 pi m`` inside the range (rotary joints; 0, 0
    for linear ones and NaN joints)."""
    rot, lo, hi = limits
    with np.errstate(invalid="ignore"):
        m_lo = np.ceil((lo - RANGE_TOL - q) / _TWO_PI)
        m_hi = np.floor((hi + RANGE_TOL - q) / _TWO_PI)
    keep = ~rot | ~np.isfinite(m_lo) | ~np.isfinite(m_hi)
    return np.where(keep, 0.0, m_lo), np.where(keep, 0.0, m_hi)


def near_turns(q: Array, seed: Array, limits: Limits) -> Array:
    """``q (..., dofs)`` with each rotary joint moved by the multiple of 360 deg that
    brings it nearest ``seed`` (broadcast against ``q``) inside its travel range."""
    m_lo, m_hi = _turn_bounds(q, limits)
    with np.errstate(invalid="ignore"):
        m = np.round((seed - q) / _TWO_PI)
    m = np.where(np.isfinite(m), m, 0.0)
    inside = m_lo <= m_hi
    m = np.where(inside, np.clip(m, m_lo, m_hi), 0.0)  # none inside: the value stays
    return q + _TWO_PI * m


def turn_variants(q: Array, limits: Limits) -> Array:
    """``(V, dofs)`` every joint vector ``q + 2 pi m`` (per rotary joint) inside the
    travel ranges, in increasing m (the last joint fastest). A joint with no variant
    inside keeps its value; NaN joints give no variant (``(0, dofs)``)."""
    q = np.asarray(q, dtype=np.float64)
    if not np.all(np.isfinite(q)):
        return np.zeros((0, q.shape[-1]))
    m_lo, m_hi = _turn_bounds(q, limits)
    per_joint = []
    for j in range(q.shape[-1]):
        if m_lo[j] > m_hi[j]:
            per_joint.append([q[j]])
        else:
            per_joint.append([q[j] + _TWO_PI * m for m in range(int(m_lo[j]),
                                                                   int(m_hi[j]) + 1)])
    return np.array(list(itertools.product(*per_joint)), dtype=np.float64)


def check_seed(seed: ArrayLike, dofs: int, batch: tuple[int, ...], what: str = "near"
               ) -> Array:
    """The seed as float64 ``(dofs,)`` or ``batch + (dofs,)``; KinematicsError if not."""
    try:
        a = np.asarray(seed, dtype=np.float64)
    except (TypeError, ValueError):
        raise KinematicsError(f"{what} must be {dofs} joint values [rad/mm], got "
                              f"{seed!r}") from None
    if a.shape not in ((dofs,), (*batch, dofs)) or not np.all(np.isfinite(a)):
        want = f"({dofs},)" + (f" or {(*batch, dofs)}" if batch else "")
        raise KinematicsError(f"{what} must be finite joint values [rad/mm] of shape {want}, "
                              f"got shape {a.shape}")
    return a


def check_weights(weights: ArrayLike | None, dofs: int) -> Array:
    """Weights ``(dofs,)``, finite and >= 0, not all 0 (default: all 1)."""
    if weights is None:
        return np.ones(dofs)
    try:
        w = np.asarray(weights, dtype=np.float64)
    except (TypeError, ValueError):
        raise KinematicsError(f"weights must be {dofs} numbers >= 0, got {weights!r}"
                              ) from None
    if w.shape != (dofs,) or not np.all(np.isfinite(w)) or (w < 0).any() or not w.any():
        raise KinematicsError(f"weights must be {dofs} finite numbers >= 0, not all 0, got "
                              f"{np.asarray(weights).tolist()!r}")
    return w


def distance(q: Array, seed: Array, weights: Array) -> Array:
    """``sum(w * (q - seed)**2)`` over the last axis (NaN where q has a NaN)."""
    return np.sum(weights * (q - seed) ** 2, axis=-1)  # type: ignore[no-any-return]


def nearest_index(q: Array, warnings: NDArray[np.int64], seed: Array, weights: Array
                  ) -> NDArray[np.int64]:
    """Index of the eligible configuration nearest the seed, per target (-1: none).
    ``q (..., configs, dofs)``, ``warnings (..., configs)``, ``seed (..., dofs)``."""
    d = distance(q, seed[..., None, :], weights)
    ok = np.isin(warnings, ELIGIBLE) & np.isfinite(d)
    d = np.where(ok, d, np.inf)
    k = np.argmin(d, axis=-1)
    return np.where(ok.any(axis=-1), k, -1)

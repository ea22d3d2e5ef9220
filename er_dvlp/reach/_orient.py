"""Orientation sets of a reachability map: the TCP rotations tried at every voxel.

A rotation ``R (3, 3)`` is the TCP's orientation in base coordinates, columns n o a (the
tool axis is ``a``). Three deterministic sets, each written out here:

``cone:AXIS,DEG,N``
    N tool axes spread evenly (equal area, a Fibonacci spiral on the spherical cap) within
    DEG degrees of AXIS (``x``, ``-z``, ... or a vector ``X/Y/Z``). The first point lies
    nearest the axis; with N = 1 the tool axis is AXIS itself. About its own axis the tool
    is not turned: each rotation tilts the reference frame (whose ``a`` is AXIS) by the
    shortest rotation, so ``n`` and ``o`` follow the tilt.
``uniform:N``
    N rotations spread evenly over all of SO(3): the Super-Fibonacci spiral of quaternions
    (Alexa, "Super-Fibonacci Spirals", CVPR 2022), point ``i`` at ``s = i + 1/2``.
``fixed:A,B,C``
    One rotation, KUKA's ``R = Rz(A) Ry(B) Rx(C)`` in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..frames import RAD, abc_to_frame
from ._grid import ReachError

__all__ = ["OrientationSet", "cone", "fixed", "parse_orientations", "uniform"]

Array = NDArray[np.float64]

_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))
#: Super-Fibonacci constants: phi = sqrt(2) and psi, the real root of psi^4 = psi + 4.
_PHI = math.sqrt(2.0)
_PSI = 1.533751168755204288118041
_NAMED_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
#: Largest orientation count of one map (the counts are stored as uint16).
MAX_ORIENTATIONS = 65535


@dataclass(frozen=True)
class OrientationSet:
    """``rotations (M, 3, 3)``: TCP orientations in base coordinates; ``spec``: how to
    make the set again (``cone:-z,30,16``, ``uniform:64``, ``fixed:0,90,0``, ``custom``)."""

    spec: str
    rotations: Array

    def __len__(self) -> int:
        return int(self.rotations.shape[0])

    @property
    def tool_axes(self) -> Array:
        """``(M, 3)`` the tool axis ``a`` of every rotation."""
        return self.rotations[:, :, 2].copy()

    @classmethod
    def custom(cls, rotations: ArrayLike, spec: str = "custom") -> OrientationSet:
        """Any rotations ``(M, 3, 3)`` (or frames ``(M, 4, 4)``: their rotation part)."""
        R = np.array(rotations, dtype=np.float64)
        if R.ndim == 2:
            R = R[None]
        if R.ndim != 3 or R.shape[1:] not in ((3, 3), (4, 4)):
            raise ReachError(f"orientations: expected (M, 3, 3) rotations, got {R.shape}")
        R = np.ascontiguousarray(R[:, :3, :3])
        err = np.abs(np.swapaxes(R, 1, 2) @ R - np.eye(3)).max() if len(R) else 0.0
        if not len(R) or not np.isfinite(R).all() or err > 1e-6 \
                or (np.linalg.det(R) < 0).any():
            raise ReachError("orientations: need at least one finite rotation matrix "
                             "(R^T R = I, det R = +1)")
        _check_count(len(R))
        return cls(spec, R)


def _check_count(n: int) -> None:
    if not 1 <= n <= MAX_ORIENTATIONS:
        raise ReachError(f"orientation count {n}: give 1 .. {MAX_ORIENTATIONS}")


def _unit(axis: ArrayLike | str) -> Array:
    if isinstance(axis, str):
        s = axis.strip().lower()
        sign = -1.0 if s.startswith("-") else 1.0
        name = s.lstrip("+-")
        if name in _NAMED_AXES:
            return sign * np.array(_NAMED_AXES[name])
        try:
            v = np.array([float(t) for t in s.split("/")])
        except ValueError:
            v = np.array([])
        if v.shape != (3,):
            raise ReachError(f"cone axis {axis!r}: give x, y, z, -x, -y, -z or a vector "
                             "X/Y/Z such as 0/0/-1")
    else:
        v = np.asarray(axis, dtype=np.float64).reshape(-1)
    n = float(np.linalg.norm(v)) if v.shape == (3,) else 0.0
    if not math.isfinite(n) or n < 1e-12:
        raise ReachError(f"cone axis {axis!r}: need a finite non-zero 3-vector")
    return v / n


def _frame_with_a(a: Array) -> Array:
    """A rotation whose third column is ``a``: the shortest turn of +z onto ``a``
    (for ``a = -z`` the half turn about y, the usual tool-down frame)."""
    z = np.array([0.0, 0.0, 1.0])
    c = float(a @ z)
    if c < -1.0 + 1e-12:
        return np.diag([-1.0, 1.0, -1.0])
    return _rodrigues_to(z, a, c)


def _rodrigues_to(u: Array, v: Array, c: float) -> Array:
    """Shortest rotation taking unit ``u`` onto unit ``v`` (``c = u . v > -1``)."""
    k = np.cross(u, v)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + K + K @ K / (1.0 + c)


def cone(axis: ArrayLike | str, half_angle: float, count: int) -> OrientationSet:
    """``count`` tool axes within ``half_angle`` [rad] of ``axis`` (see the module doc)."""
    d = _unit(axis)
    count = int(count)
    _check_count(count)
    if not (math.isfinite(half_angle) and 0.0 <= half_angle <= math.pi):
        raise ReachError(f"cone half-angle {half_angle / RAD:g} deg: give 0 .. 180 deg")
    if half_angle == 0.0 and count > 1:
        raise ReachError("a cone of 0 deg holds one tool axis; give N = 1 or an angle > 0")
    Rc = _frame_with_a(d)
    if count == 1:
        tilt = np.zeros(1)
    else:
        frac = (np.arange(count) + 0.5) / count
        tilt = np.arccos(1.0 - (1.0 - math.cos(half_angle)) * frac)
    turn = _GOLDEN_ANGLE * np.arange(count)
    # tilt about k = cos(turn) n + sin(turn) o of the reference frame (k is normal to d)
    k = np.cos(turn)[:, None] * Rc[:, 0] + np.sin(turn)[:, None] * Rc[:, 1]
    K = np.zeros((count, 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K -= np.swapaxes(K, 1, 2)
    s, c = np.sin(tilt)[:, None, None], np.cos(tilt)[:, None, None]
    Rtilt = np.eye(3) + s * K + (1.0 - c) * (K @ K)
    spec = f"cone:{_axis_name(axis, d)},{half_angle / RAD:g},{count}"
    return OrientationSet(spec, Rtilt @ Rc)


def _axis_name(axis: ArrayLike | str, d: Array) -> str:
    if isinstance(axis, str) and axis.strip().lstrip("+-").lower() in _NAMED_AXES:
        return axis.strip().lower().lstrip("+")
    return "/".join(f"{v:.17g}" for v in d)


def uniform(count: int) -> OrientationSet:
    """``count`` rotations spread evenly over SO(3) (Super-Fibonacci spiral)."""
    count = int(count)
    _check_count(count)
    s = np.arange(count) + 0.5
    r = np.sqrt(s / count)
    R = np.sqrt(1.0 - s / count)
    alpha = 2.0 * math.pi * s / _PHI
    beta = 2.0 * math.pi * s / _PSI
    x, y, z, w = r * np.sin(alpha), r * np.cos(alpha), R * np.sin(beta), R * np.cos(beta)
    M = np.empty((count, 3, 3))
    M[:, 0, 0] = 1 - 2 * (y * y + z * z)
    M[:, 0, 1] = 2 * (x * y - z * w)
    M[:, 0, 2] = 2 * (x * z + y * w)
    M[:, 1, 0] = 2 * (x * y + z * w)
    M[:, 1, 1] = 1 - 2 * (x * x + z * z)
    M[:, 1, 2] = 2 * (y * z - x * w)
    M[:, 2, 0] = 2 * (x * z - y * w)
    M[:, 2, 1] = 2 * (y * z + x * w)
    M[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return OrientationSet(f"uniform:{count}", M)


def fixed(a: float, b: float, c: float) -> OrientationSet:
    """One rotation ``Rz(a) Ry(b) Rx(c)``, angles in rad."""
    v = np.array([a, b, c], dtype=np.float64)
    if not np.isfinite(v).all():
        raise ReachError(f"fixed orientation {v.tolist()}: angles must be finite")
    R = abc_to_frame(v)[:3, :3]
    return OrientationSet("fixed:" + ",".join(f"{x / RAD:g}" for x in v), R[None].copy())


def parse_orientations(spec: str) -> OrientationSet:
    """``cone:AXIS,DEG,N`` | ``uniform:N`` | ``fixed:A,B,C`` (degrees) -> the set."""
    kind, sep, rest = spec.strip().partition(":")
    parts = [p.strip() for p in rest.split(",")] if sep else []
    usage = ("give cone:AXIS,DEG,N (e.g. cone:-z,30,16), uniform:N (e.g. uniform:64) or "
             "fixed:A,B,C (deg, e.g. fixed:0,180,0)")
    try:
        if kind == "cone" and len(parts) == 3:
            return cone(parts[0], float(parts[1]) * RAD, _count(parts[2]))
        if kind == "uniform" and len(parts) == 1:
            return uniform(_count(parts[0]))
        if kind == "fixed" and len(parts) == 3:
            return fixed(*(float(p) * RAD for p in parts))
    except ValueError as exc:
        if isinstance(exc, ReachError):
            raise ReachError(f"orientations {spec!r}: {exc}") from None
        raise ReachError(f"orientations {spec!r}: {exc}; {usage}") from None
    raise ReachError(f"orientations {spec!r}: unknown set; {usage}")


def _count(text: str) -> int:
    n = int(text)
    _check_count(n)
    return n
